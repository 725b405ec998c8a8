//! Ordinary joint-1 feedback for the periods with the brake engaged (Arai Sec. III-D periods
//! (i), (iii)): inverse dynamics of the one-joint arm of inertia `M11(psi)` plus PID with a
//! triple pole.

use super::profile::PhiPoint;
use crate::interface::Measurement;
use crate::model::ArmModel;

#[derive(Clone, Debug)]
pub(super) struct Joint1Feedback {
    model: ArmModel,
    pole: f64,
    dt: f64,
    integral: f64,
}

impl Joint1Feedback {
    pub(super) fn new(model: ArmModel, pole: f64, dt: f64) -> Self {
        Joint1Feedback {
            model,
            pole,
            dt,
            integral: 0.0,
        }
    }

    /// `tau = M11 phi''_d + c_phi phi'_d + C_phis sgn(phi'_d) + Kv e' + Kp e + Ki int e` with
    /// `Kv = 3 p M11, Kp = 3 p^2 M11, Ki = p^3 M11`. `e'` compares the measured rate with
    /// `rate_seen`, the desired rate as the backward difference sees it (half a period behind
    /// when joint 1 accelerates).
    pub(super) fn torque(&mut self, d: &PhiPoint, rate_seen: f64, m: &Measurement) -> f64 {
        self.model.m11(m.psi) * d.phi_dd
            + self.model.joint1.torque(d.phi_dot)
            + self.pid(d.phi - m.phi, rate_seen - m.phi_dot, m.psi)
    }

    fn pid(&mut self, e: f64, e_dot: f64, psi: f64) -> f64 {
        let m11 = self.model.m11(psi);
        let p = self.pole;
        self.integral += e * self.dt;
        3.0 * p * m11 * e_dot + 3.0 * p * p * m11 * e + p.powi(3) * m11 * self.integral
    }
}
