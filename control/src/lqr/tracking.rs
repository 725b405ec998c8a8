//! Tracking a reference trajectory (`kind = "trajectory"`): its feedforward torques plus
//! `u = tau + K (x - x_ref) + k`, the gains from the file, from time-varying LQR, or none; an
//! LQR at the last state after the end, if asked.
//!
//! The gain convention is the dfki double-pendulum platform's: its `TrajectoryController`
//! (github.com/dfki-ric-underactuated-lab/double_pendulum,
//! src/python/double_pendulum/controller/trajectory_following/trajectory_controller.py) reads
//! the `K11..K24, k1, k2` columns with `utils/csv_trajectory.py` and applies
//! `u = u_ff + k - K (x_des - x)`, that is `tau + K (x - x_ref) + k` (it sets `k` to 0 there,
//! in comments; this reads the file's `k` as given). A stabilizing `K` is thus minus the usual
//! LQR gain.

use super::balance::{Lqr, Weights, command, measured, nearest_equilibrium};
use super::riccati::riccati_backward;
use super::{LqrError, state_error};
use crate::dynamics::Actuation;
use crate::interface::{Aim, Command, Controller, Measurement, Report, ReportValue};
use crate::model::{ArmModel, ArmState};
use nalgebra::{DMatrix, Matrix2x4, Matrix4, Vector2, Vector4};

/// One sample's file gains: `u = tau + K (x - x_ref) + k`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FileGains {
    /// `[[K11, K12, K13, K14], [K21, K22, K23, K24]]`, N m per rad and per rad/s.
    pub k_matrix: [[f64; 4]; 2],
    /// `[k1, k2]`, N m.
    pub k: [f64; 2],
}

/// A reference trajectory: samples at increasing times (at least one).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Reference {
    /// The samples' times, s (`time`).
    pub t: Vec<f64>,
    /// The states `[pos1, pos2, vel1, vel2]`, rad and rad/s.
    pub x: Vec<[f64; 4]>,
    /// The feedforward torques `[tau1, tau2]`, N m.
    pub tau: Vec<[f64; 2]>,
    /// The file's gains at each sample, if it has them.
    pub gains: Option<Vec<FileGains>>,
}

impl Reference {
    /// The segment `k` and the weight of sample `k + 1` at time `t` (held before the first
    /// sample and after the last).
    fn locate(&self, t: f64) -> (usize, f64) {
        let n = self.t.len();
        let k = self.t.partition_point(|&s| s <= t);
        if k == 0 {
            return (0, 0.0);
        }
        if k >= n {
            return (n - 1, 0.0);
        }
        let (a, b) = (self.t[k - 1], self.t[k]);
        (k - 1, (t - a) / (b - a))
    }

    /// The last sample's time, s.
    pub fn end(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }
}

/// Where the feedback gains come from (`gains = ...`).
#[derive(Clone, Debug, PartialEq)]
pub enum Feedback {
    /// `"none"`: the feedforward alone.
    None,
    /// `"file"`: the file's `K`, `k` columns.
    File,
    /// `"tvlqr"`: the Riccati differential equation integrated backwards along the reference
    /// from `P(T) = diag(qf)`.
    Tvlqr {
        /// The running cost's weights.
        weights: Weights,
        /// The final cost's weights `[phi, psi, phi', psi']`.
        qf: [f64; 4],
    },
}

/// The longest step of the backward Riccati integration, s: 0.5 ms resolves closed-loop modes
/// of some 100 /s (the dfki arm's fastest at its LQR weights) to RK4's accuracy.
const RICCATI_STEP: f64 = 5e-4;

/// One sample's `K` (rows per joint) and `k`, the file's convention.
type Gain = (Matrix2x4<f64>, Vector2<f64>);

/// The tracking controller (`kind = "trajectory"`).
#[derive(Clone, Debug)]
pub struct Tracking {
    reference: Reference,
    act: Actuation,
    /// `K`, `k` at each sample, the file's convention (rows per joint).
    gains: Vec<Gain>,
    name: &'static str,
    then: Option<Lqr>,
    /// The last step's reference `[x_ref, tau_ref]` and wrapped error.
    last: ([f64; 6], [f64; 4]),
    holding: bool,
}

impl Tracking {
    /// Tracks `reference` with `feedback` for `model` driven at `act`; with `then`, an LQR
    /// holds the equilibrium nearest the last sample ([`nearest_equilibrium`]) after the end
    /// (refused where its linearization is not stabilizable). `gains = File` needs the file's
    /// gains (the caller checks).
    pub fn new(
        model: &ArmModel,
        act: Actuation,
        reference: Reference,
        feedback: Feedback,
        then: Option<Weights>,
        band: f64,
    ) -> Result<Self, LqrError> {
        let n = reference.t.len();
        let (gains, name) = match &feedback {
            Feedback::None => (vec![(Matrix2x4::zeros(), Vector2::zeros()); n], "none"),
            Feedback::File => {
                let g = reference.gains.as_deref().unwrap_or(&[]);
                let gains = (0..n)
                    .map(|i| {
                        let f = g.get(i).copied().unwrap_or_default();
                        let k = Matrix2x4::from_fn(|r, c| f.k_matrix[r][c]);
                        (k, Vector2::from(f.k))
                    })
                    .collect();
                (gains, "file")
            }
            Feedback::Tvlqr { weights, qf } => {
                (tvlqr(model, act, &reference, weights, qf)?, "tvlqr")
            }
        };
        let then = match then {
            Some(w) => {
                let goal = nearest_equilibrium(model, act, &reference.x[n - 1].into());
                Some(Lqr::new(model, act, goal, &w, band)?)
            }
            None => None,
        };
        Ok(Tracking {
            reference,
            act,
            gains,
            name,
            then,
            last: ([0.0; 6], [0.0; 4]),
            holding: false,
        })
    }

    /// The reference `[x_ref, tau_ref]` and the gains `K`, `k` at time `t`, linear between
    /// samples.
    pub fn at(&self, t: f64) -> ([f64; 6], Matrix2x4<f64>, Vector2<f64>) {
        let r = &self.reference;
        let (k, w) = r.locate(t);
        let j = (k + 1).min(r.t.len() - 1);
        let mix = |a: f64, b: f64| a + w * (b - a);
        let x: [f64; 6] = std::array::from_fn(|i| {
            if i < 4 {
                mix(r.x[k][i], r.x[j][i])
            } else {
                mix(r.tau[k][i - 4], r.tau[j][i - 4])
            }
        });
        let (ka, kb) = (&self.gains[k], &self.gains[j]);
        (x, ka.0 + (kb.0 - ka.0) * w, ka.1 + (kb.1 - ka.1) * w)
    }
}

/// The time-varying LQR gains along `r`, in the file's convention (`K = -R^-1 B^T P`, `k = 0`).
fn tvlqr(
    model: &ArmModel,
    act: Actuation,
    r: &Reference,
    w: &Weights,
    qf: &[f64; 4],
) -> Result<Vec<Gain>, LqrError> {
    let r_inv = w.r().try_inverse().ok_or(LqrError::NoSolution)?;
    let lin: Vec<_> =
        r.x.iter()
            .zip(&r.tau)
            .map(|(x, tau)| {
                let tau = act.torques(&act.inputs(&Vector2::from(*tau)));
                model.linearize(&(*x).into(), tau, act)
            })
            .collect();
    let ag: Vec<_> = lin
        .iter()
        .map(|l| {
            let g = &l.b * &r_inv * l.b.transpose();
            (l.a, Matrix4::from_fn(|i, j| g[(i, j)]))
        })
        .collect();
    let q = Matrix4::from_diagonal(&Vector4::from(w.q));
    let qf = Matrix4::from_diagonal(&Vector4::from(*qf));
    let p = riccati_backward(&r.t, &ag, &q, &qf, RICCATI_STEP);
    if p.iter().any(|p| p.iter().any(|v| !v.is_finite())) {
        return Err(LqrError::NoSolution);
    }
    Ok(p.iter()
        .zip(&lin)
        .map(|(p, l)| {
            let k = &r_inv * l.b.transpose() * DMatrix::from_column_slice(4, 4, p.as_slice());
            let mut kj = Matrix2x4::zeros();
            for (i, &j) in act.driven().iter().enumerate() {
                for c in 0..4 {
                    kj[(j, c)] = -k[(i, c)];
                }
            }
            (kj, Vector2::zeros())
        })
        .collect())
}

impl Controller for Tracking {
    fn channels(&self) -> Vec<String> {
        [
            "phi_ref",
            "psi_ref",
            "phi_dot_ref",
            "psi_dot_ref",
            "tau1_ref",
            "tau2_ref",
            "e_phi",
            "e_psi",
            "e_phi_dot",
            "e_psi_dot",
        ]
        .map(String::from)
        .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let x = measured(m);
        self.holding = self.then.is_some() && m.t > self.reference.end();
        if let (true, Some(lqr)) = (self.holding, &self.then) {
            let (u, e) = lqr.law(&x);
            let g: [f64; 4] = lqr.goal().into();
            let u_goal = lqr.goal_torques();
            self.last = ([g[0], g[1], g[2], g[3], u_goal.x, u_goal.y], e);
            return command(self.act, u);
        }
        let (r, k, k0) = self.at(m.t);
        let x_ref = [r[0], r[1], r[2], r[3]];
        let e = state_error(&x, &x_ref);
        let u = Vector2::new(r[4], r[5]) + k * Vector4::from(e) + k0;
        self.last = (r, e);
        command(self.act, u)
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.extend_from_slice(&self.last.0);
        values.extend_from_slice(&self.last.1);
    }

    fn phase(&self) -> &'static str {
        if self.holding { "hold" } else { "track" }
    }

    fn aim(&self) -> Option<Aim> {
        self.then.as_ref().and_then(Controller::aim)
    }

    fn report(&self, truth: &[ArmState], control_period: f64) -> Report {
        let mut r = Report::default();
        r.text("gains", self.name);
        let mut worst = [0.0f64; 2];
        for (k, s) in truth.iter().enumerate() {
            let t = k as f64 * control_period;
            if t > self.reference.end() {
                break;
            }
            let (x, _, _) = self.at(t);
            let e = state_error(&(*s).into(), &[x[0], x[1], x[2], x[3]]);
            worst = [worst[0].max(e[0].abs()), worst[1].max(e[1].abs())];
        }
        r.push(
            "max_tracking_error",
            ReportValue::List(worst.iter().map(|&v| ReportValue::Number(v)).collect()),
        );
        if let Some(lqr) = &self.then {
            r.push("then", ReportValue::Map(lqr.report(truth, control_period)));
        }
        r
    }
}
