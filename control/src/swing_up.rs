//! A swing-up from hanging at rest to the top at rest, computed by [`ilqr`] on the
//! arm's model with gravity, for the pendubot (joint 1 driven, joint 2 free) and the acrobot
//! (joint 2 driven, joint 1 free).
//!
//! Angles are measured from the hanging arm (`down = 0`): the start is `phi = psi = 0`, the top
//! `phi = pi, psi = 0`. The discrete dynamics is one [`rk4_mean`](crate::integrate::rk4_mean)
//! step of the control period with the torque held, as the analytic plant steps.

use crate::ilqr::{self, Problem, Settings};
use crate::integrate;
use crate::model::{ArmModel, ArmParams, ArmState, Friction, Gravity, Link};
use nalgebra::{Vector2, Vector4};
use std::f64::consts::PI;

/// Which joint the one motor drives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Driven {
    /// The pendubot: joint 1 driven, joint 2 free.
    Joint1,
    /// The acrobot: joint 2 driven, joint 1 free.
    Joint2,
}

impl Driven {
    /// The joint torques `[tau1, tau2]` of a motor torque `u`.
    pub fn torques(self, u: f64) -> [f64; 2] {
        match self {
            Driven::Joint1 => [u, 0.0],
            Driven::Joint2 => [0.0, u],
        }
    }
}

/// The dfki Underactuated Lab's double pendulum, design C.1, identified model 1.1
/// (`data/system_identification/identified_parameters/design_C.1/model_1.1/model_parameters.yml`
/// of github.com/dfki-ric-underactuated-lab/double_pendulum at commit 1e8544e6): `m1 = 0.5235`,
/// `m2 = 0.6256` kg, `l1 = 0.2`, `l2 = 0.3` m, COMs `r1 = 0.2`, `r2 = 0.2557` m, inertias about
/// the joints `I1 = 0.03189`, `I2 = 0.05087` kg m^2 (here about the COMs: `I - m r^2`), no motor
/// inertia and no friction (model 1.1: model 1.0's friction and rotor inertia compensated),
/// `g = 9.81` m/s^2 pulling along `phi = 0` (`down = 0`, their convention).
pub fn design_c1() -> ArmParams {
    let (m1, r1, i1) = (0.5234602302310271, 0.2, 0.031887199591513114);
    let (m2, r2, i2) = (0.6255677234174437, 0.25569305436052964, 0.05086984812807257);
    ArmParams {
        link1: Link {
            length: 0.2,
            mass: m1,
            com: r1,
            inertia: i1 - m1 * r1 * r1,
        },
        link2: Link {
            length: 0.3,
            mass: m2,
            com: r2,
            inertia: i2 - m2 * r2 * r2,
        },
        rotor_inertia: 0.0,
        joint1: Friction::default(),
        joint2: Friction::default(),
        gravity: Gravity { g: 9.81, down: 0.0 },
    }
}

/// The design C.1 platform's torque limit for a swing-up, N m (dfki's trajectory files for it).
pub const DESIGN_C1_TORQUE_LIMIT: f64 = 5.0;

/// How close the last state comes to the top, rad and rad/s: close enough that the top's
/// holding torque on the undriven joint stays a rounding error (about 1e-11 N m here), so that
/// an LQR may hold the file's last state as an equilibrium.
pub const FINAL_TOLERANCE: f64 = 1e-12;

/// A swing-up problem: the arm, its motor, the horizon and the cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwingUp {
    /// The arm (its gravity must pull along `phi = 0`).
    pub arm: ArmParams,
    /// The driven joint.
    pub driven: Driven,
    /// `|tau| <=` this, N m.
    pub torque_limit: f64,
    /// The horizon, s (a whole number of periods).
    pub duration: f64,
    /// The control period, s: the torque is held over each.
    pub period: f64,
    /// Running-cost weights on `phi - pi`, `psi`, `phi'`, `psi'` (per second).
    pub q: [f64; 4],
    /// Running-cost weight on the torque (per second).
    pub r: f64,
}

impl SwingUp {
    /// The design C.1 swing-up for `driven`: 5 N m, 1 ms, the horizon and weights below.
    pub fn design_c1(driven: Driven) -> Self {
        SwingUp {
            arm: design_c1(),
            driven,
            torque_limit: DESIGN_C1_TORQUE_LIMIT,
            duration: 3.0,
            period: 1e-3,
            q: [1.0, 1.0, 0.0, 0.0],
            r: 1.0,
        }
    }

    /// The number of control periods in the horizon.
    pub fn steps(&self) -> usize {
        (self.duration / self.period).round() as usize
    }
}

/// The arm's state one period on from `s` with the motor torque `u` held.
pub fn step(
    model: &ArmModel,
    arm: &ArmParams,
    driven: Driven,
    s: &ArmState,
    u: f64,
    h: f64,
) -> ArmState {
    let [t1, t2] = driven.torques(u);
    integrate::rk4_mean(0.0, (*s).into(), h, |_, x| {
        let s = ArmState::from(*x);
        let tau = Vector2::new(
            t1 - arm.joint1.torque(s.phi_dot),
            t2 - arm.joint2.torque(s.psi_dot),
        );
        let acc = model.accelerations(&s, tau);
        [s.phi_dot, s.psi_dot, acc.x, acc.y]
    })
    .into()
}

/// A computed swing-up, sampled at the control period.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times `k T`, s, `k = 0 .. N`.
    pub time: Vec<f64>,
    /// The states at those times (the last one the top).
    pub states: Vec<ArmState>,
    /// The joint torques `[tau1, tau2]` held from each sample to the next; the last sample's is
    /// zero (the top needs none).
    pub torques: Vec<[f64; 2]>,
    /// iLQR iterations taken.
    pub iterations: usize,
}

/// Computes the swing-up of `problem` from zero torque (deterministic).
pub fn swing_up(problem: &SwingUp) -> Result<Trajectory, ilqr::Error> {
    let model = problem.arm.model();
    let arm = problem.arm;
    let (driven, h) = (problem.driven, problem.period);
    let dynamics = move |x: &Vector4<f64>, u: f64| -> Vector4<f64> {
        let s = step(
            &model,
            &arm,
            driven,
            &ArmState::from([x[0], x[1], x[2], x[3]]),
            u,
            h,
        );
        Vector4::new(s.phi, s.psi, s.phi_dot, s.psi_dot)
    };
    let n = problem.steps();
    let ilqr_problem = Problem {
        step: &dynamics,
        start: Vector4::zeros(),
        goal: Vector4::new(PI, 0.0, 0.0, 0.0),
        steps: n,
        dt: h,
        q: Vector4::from(problem.q),
        r: problem.r,
        u_limit: problem.torque_limit,
    };
    let settings = Settings {
        final_tolerance: FINAL_TOLERANCE,
        ..Settings::default()
    };
    let solution = ilqr::solve(&ilqr_problem, &vec![0.0; n], &settings)?;
    let mut torques: Vec<[f64; 2]> = solution.inputs.iter().map(|&u| driven.torques(u)).collect();
    torques.push([0.0; 2]);
    Ok(Trajectory {
        time: (0..=n).map(|i| i as f64 * h).collect(),
        states: solution
            .states
            .iter()
            .map(|x| ArmState::from([x[0], x[1], x[2], x[3]]))
            .collect(),
        torques,
        iterations: solution.iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// dfki's mass matrix (`plant.py`, "UnderactuatedLecture" formulas) with their inertias about
    /// the joints: `M11 = I1 + I2 + m2 l1^2 + 2 m2 l1 r2 cos q2`, `M12 = I2 + m2 l1 r2 cos q2`,
    /// `M22 = I2`, gravity `(m1 r1 + m2 l1) g sin q1 + m2 r2 g sin(q1 + q2)`.
    #[test]
    fn design_c1_has_dfkis_coefficients() {
        let m = design_c1().model();
        let (m1, m2, l1, r1, r2) = (
            0.5234602302310271,
            0.6255677234174437,
            0.2,
            0.2,
            0.25569305436052964,
        );
        let (i1, i2, g) = (0.031887199591513114, 0.05086984812807257, 9.81);
        assert!((m.m11_0 - (i1 + i2 + m2 * l1 * l1)).abs() < 1e-15);
        assert!((m.m22 - i2).abs() < 1e-15);
        assert!((m.coupling - m2 * l1 * r2).abs() < 1e-15);
        let (q1, q2) = (0.7, -1.9);
        let gravity = m.gravity(q1, q2);
        let g2 = m2 * r2 * g * (q1 + q2).sin();
        assert!((gravity.x - ((m1 * r1 + m2 * l1) * g * q1.sin() + g2)).abs() < 1e-14);
        assert!((gravity.y - g2).abs() < 1e-14);
    }
}
