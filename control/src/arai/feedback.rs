//! The passive-joint feedback laws: PID on `psi` with `psi'` feedback (Arai eq. 5), with
//! `phi'` feedback instead (Arai eq. 8), or with an observed `psi'` (Arai eq. 10-13).

use super::gains::GainSchedule;
use super::observer::Observer;
use crate::interface::Measurement;
use crate::model::ArmModel;

/// Which velocity the law feeds back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Law {
    /// Arai eq. 5: the measured `psi'`.
    A5,
    /// Arai eq. 8: `-(M21/M22) Kv (phi'_d - phi')` replaces `Kv (psi'_d - psi')`.
    A8,
    /// Arai eq. 5 with `psi'` from the observer of eq. 12 (pole `-h2`).
    Observer {
        /// The observer's pole, rad/s.
        h2: f64,
    },
}

/// The desired values for one control period.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(super) struct Desired {
    pub psi: f64,
    pub psi_dot: f64,
    /// `phi'_d`, the integral of Arai eq. 3 along the plan (used by A(8)).
    pub phi_dot: f64,
    /// The feedforward torque of Arai eq. 4.
    pub tau: f64,
}

/// Arai eq. 5 / 8 with its integral state and, for `Law::Observer`, the observer.
#[derive(Clone, Debug)]
pub(super) struct PassiveFeedback {
    model: ArmModel,
    schedule: GainSchedule,
    /// Multiplies `Kp` (the paper's "ten times the position gain" test).
    kp_factor: f64,
    dt: f64,
    integral: f64,
    velocity: Velocity,
    /// Errors within it count as none (see [`PassiveFeedback::hold_within`]).
    deadband: f64,
}

/// The law's velocity source, with the observer's state where it has one.
#[derive(Clone, Debug)]
enum Velocity {
    Psi,
    Phi,
    Observed(Observer),
}

impl PassiveFeedback {
    pub(super) fn new(
        model: ArmModel,
        law: Law,
        schedule: GainSchedule,
        kp_factor: f64,
        dt: f64,
    ) -> Self {
        let velocity = match law {
            Law::A5 => Velocity::Psi,
            Law::A8 => Velocity::Phi,
            Law::Observer { h2 } => Velocity::Observed(Observer::new(h2)),
        };
        PassiveFeedback {
            model,
            schedule,
            kp_factor,
            dt,
            integral: 0.0,
            velocity,
            deadband: 0.0,
        }
    }

    /// From now on, treat a `psi` error within `deadband` as none: once joint 2 reads its
    /// target count the position and integral terms stop pushing it out of it.
    pub(super) fn hold_within(&mut self, deadband: f64) {
        self.deadband = deadband;
    }

    /// The torque for this period: feedforward plus feedback.
    pub(super) fn torque(&mut self, d: &Desired, m: &Measurement) -> f64 {
        let g = self.schedule.at(&self.model, m.psi);
        let e = d.psi - m.psi;
        let e = if e.abs() <= self.deadband { 0.0 } else { e };
        self.integral += e * self.dt;
        let velocity_term = match &mut self.velocity {
            Velocity::Psi => g.kv * (d.psi_dot - m.psi_dot),
            Velocity::Phi => {
                -(self.model.m21(m.psi) / self.model.m22) * g.kv * (d.phi_dot - m.phi_dot)
            }
            Velocity::Observed(o) => {
                let psi_dot_hat = o.estimate(&self.model, m.psi, m.psi_dot, m.phi_dot, self.dt);
                g.kv * (d.psi_dot - psi_dot_hat)
            }
        };
        d.tau + velocity_term + self.kp_factor * g.kp * e + g.ki * self.integral
    }
}
