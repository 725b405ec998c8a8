//! LQR to a goal state: `u = u_goal - K (x - x_goal)`, `K = R^-1 B^T P` from the CARE on the
//! linearization at the goal.

use super::riccati::{care, eigenvalues, stabilizable};
use super::{LqrError, state_error};
use crate::dynamics::Actuation;
use crate::interface::{
    Aim, BrakeCommand, Command, Controller, Measurement, Report, ReportValue, TruthRead,
};
use crate::model::{ArmModel, ArmState};
use nalgebra::{Complex, DMatrix, DVector, Matrix2x4, Vector2, Vector4};
use std::f64::consts::PI;

/// The quadratic cost's weights: `Q = diag(q)`, `R = diag(r)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Weights {
    /// The state's weights `[phi, psi, phi', psi']`.
    pub q: [f64; 4],
    /// One weight per motor, from the base out.
    pub r: Vec<f64>,
}

impl Weights {
    pub(crate) fn q(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_column_slice(&self.q))
    }

    pub(crate) fn r(&self) -> DMatrix<f64> {
        DMatrix::from_diagonal(&DVector::from_column_slice(&self.r))
    }
}

/// An infinite-horizon LQR design at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Design {
    /// `K = R^-1 B^T P`, one row per motor: `u = u_goal - K dx`.
    pub k: DMatrix<f64>,
    /// The CARE's stabilizing solution.
    pub p: DMatrix<f64>,
    /// The eigenvalues of `A - B K`, sorted by real part.
    pub closed_loop: Vec<Complex<f64>>,
}

impl Design {
    /// `K` as a 2x4 matrix, one row per joint (an undriven joint's row zero).
    pub fn joint_gains(&self, act: Actuation) -> Matrix2x4<f64> {
        let mut k = Matrix2x4::zeros();
        for (i, &j) in act.driven().iter().enumerate() {
            for c in 0..4 {
                k[(j, c)] = self.k[(i, c)];
            }
        }
        k
    }

    /// The gains (one list per motor) and the closed loop's eigenvalues (`[re, im]` pairs)
    /// for a summary.
    pub fn report(&self, r: &mut Report) {
        let rows = self
            .k
            .row_iter()
            .map(|row| ReportValue::List(row.iter().map(|&v| ReportValue::Number(v)).collect()))
            .collect();
        r.push("gains", ReportValue::List(rows));
        let eig = self
            .closed_loop
            .iter()
            .map(|l| ReportValue::List(vec![ReportValue::Number(l.re), ReportValue::Number(l.im)]))
            .collect();
        r.push("closed_loop_eigenvalues", ReportValue::List(eig));
    }
}

/// The LQR design for `model` driven at `act`, linearized at `x` with the motors' torques
/// `tau` at both joints; refused where the linearization is not stabilizable.
pub fn design(
    model: &ArmModel,
    act: Actuation,
    x: &ArmState,
    tau: Vector2<f64>,
    w: &Weights,
) -> Result<Design, LqrError> {
    let lin = model.linearize(x, tau, act);
    let a = DMatrix::from_column_slice(4, 4, lin.a.as_slice());
    stabilizable(&a, &lin.b)?;
    let r = w.r();
    let p = care(&a, &lin.b, &w.q(), &r)?;
    let r_inv = r.try_inverse().ok_or(LqrError::NoSolution)?;
    let k = r_inv * lin.b.transpose() * &p;
    let closed_loop = eigenvalues(&(&a - &lin.b * &k));
    Ok(Design { k, p, closed_loop })
}

/// The torques at both joints that hold `goal` (inverse dynamics at zero acceleration), or
/// why it is no equilibrium: an undriven joint that would need more than `1e-6` of the arm's
/// gravity torques `|g1| + |g2|` (a goal about a microradian off an equilibrium), or `1e-12`
/// N m without gravity.
pub(crate) fn holding_torques(
    model: &ArmModel,
    act: Actuation,
    goal: &ArmState,
) -> Result<Vector2<f64>, LqrError> {
    let tau = model.inverse(goal, Vector2::zeros());
    let tol = 1e-6 * (model.g1.abs() + model.g2.abs()) + 1e-12;
    for j in 0..2 {
        if !act.0[j] && tau[j].abs() > tol {
            return Err(LqrError::NotEquilibrium {
                joint: j + 1,
                torque: tau[j],
            });
        }
    }
    Ok(act.torques(&act.inputs(&tau)))
}

/// The equilibrium at rest nearest `s` along the undriven joint's angle: the angle at which
/// gravity's torque on that joint vanishes (`phi + psi - down` a multiple of `pi` for an
/// undriven joint 2; `tan(phi - down) = -g2 sin psi / (g1 + g2 cos psi)` for an undriven
/// joint 1), the driven joints' angles kept. Without gravity, or with both joints driven, `s`
/// at rest.
pub fn nearest_equilibrium(model: &ArmModel, act: Actuation, s: &ArmState) -> ArmState {
    let mut e = ArmState {
        phi_dot: 0.0,
        psi_dot: 0.0,
        ..*s
    };
    if !model.has_gravity() {
        return e;
    }
    let nearest = |target: f64, x: f64| target + PI * ((x - target) / PI).round();
    match act.0 {
        [true, false] => {
            // phi + psi - down = k pi.
            let a = nearest(0.0, s.phi + s.psi - model.down);
            e.psi = a - s.phi + model.down;
        }
        [false, true] => {
            let a0 = (-model.g2 * s.psi.sin()).atan2(model.g1 + model.g2 * s.psi.cos());
            e.phi = nearest(a0, s.phi - model.down) + model.down;
        }
        _ => {}
    }
    e
}

/// LQR to a goal state (`kind = "lqr"`): `u = u_goal - K (x - x_goal)` with the angle errors
/// wrapped into `[-pi, pi]`, `u_goal` the torques that hold the goal.
#[derive(Clone, Debug)]
pub struct Lqr {
    goal: ArmState,
    act: Actuation,
    u_goal: Vector2<f64>,
    k: Matrix2x4<f64>,
    design: Design,
    band: f64,
    error: [f64; 4],
}

impl Lqr {
    /// The LQR for `model` driven at `act` to `goal` (an equilibrium), `band` the half-width
    /// of the arrival band on both angles, rad.
    pub fn new(
        model: &ArmModel,
        act: Actuation,
        goal: ArmState,
        w: &Weights,
        band: f64,
    ) -> Result<Self, LqrError> {
        let u_goal = holding_torques(model, act, &goal)?;
        let design = design(model, act, &goal, u_goal, w)?;
        Ok(Lqr {
            goal,
            act,
            u_goal,
            k: design.joint_gains(act),
            design,
            band,
            error: [0.0; 4],
        })
    }

    /// The design (gains and closed-loop eigenvalues).
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The goal state.
    pub fn goal(&self) -> ArmState {
        self.goal
    }

    /// The torques at both joints that hold the goal.
    pub fn goal_torques(&self) -> Vector2<f64> {
        self.u_goal
    }

    /// The joint torques for the state `x`, and the wrapped error it is answering.
    pub(crate) fn law(&self, x: &[f64; 4]) -> (Vector2<f64>, [f64; 4]) {
        let e = state_error(x, &self.goal.into());
        (self.u_goal - self.k * Vector4::from(e), e)
    }
}

/// The state `[phi, psi, phi', psi']` a measurement gives.
pub(crate) fn measured(m: &Measurement) -> [f64; 4] {
    [m.phi, m.psi, m.phi_dot, m.psi_dot]
}

/// The command of joint torques `u`, an undriven joint's entry dropped.
pub(crate) fn command(act: Actuation, u: Vector2<f64>) -> Command {
    Command {
        torque: if act.0[0] { u.x } else { 0.0 },
        torque2: if act.0[1] { u.y } else { 0.0 },
        brake: BrakeCommand::Release,
    }
}

impl Controller for Lqr {
    fn channels(&self) -> Vec<String> {
        ["e_phi", "e_psi", "e_phi_dot", "e_psi_dot"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let (u, e) = self.law(&measured(m));
        self.error = e;
        command(self.act, u)
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.extend_from_slice(&self.error);
    }

    fn aim(&self) -> Option<Aim> {
        Some(Aim {
            phi: self.goal.phi,
            psi: self.goal.psi,
            band: [self.band; 2],
        })
    }

    fn reads_truth(&self) -> TruthRead {
        TruthRead::FirstAndLast(0)
    }

    fn report(&self, truth: &[ArmState], _: f64) -> Report {
        let mut r = Report::default();
        self.design.report(&mut r);
        if let Some(last) = truth.last() {
            let e = state_error(&(*last).into(), &self.goal.into());
            r.push(
                "final_error",
                ReportValue::List(vec![ReportValue::Number(e[0]), ReportValue::Number(e[1])]),
            );
        }
        r
    }
}
