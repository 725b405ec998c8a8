//! Ordinary joint-1 feedback for the periods with the brake engaged (Arai Sec. III-D periods
//! (i), (iii)): inverse dynamics of the one-joint arm of inertia `M11(psi)` plus PID with a
//! triple pole.

use super::profile::PhiPoint;
use crate::interface::Measurement;
use crate::model::ArmModel;

#[derive(Clone, Debug)]
pub struct Joint1Feedback {
    model: ArmModel,
    pole: f64,
    dt: f64,
    integral: f64,
    settling: bool,
}

impl Joint1Feedback {
    pub fn new(model: ArmModel, pole: f64, dt: f64) -> Self {
        Joint1Feedback {
            model,
            pole,
            dt,
            integral: 0.0,
            settling: false,
        }
    }

    /// `tau = M11 phi''_d + c_phi phi'_d + C_phis sgn(phi'_d) + Kv e' + Kp e + Ki int e` with
    /// `Kv = 3 p M11, Kp = 3 p^2 M11, Ki = p^3 M11`. `e'` compares the measured rate with
    /// `rate_seen`, the desired rate as the backward difference sees it (half a period behind
    /// when joint 1 accelerates).
    pub fn torque(&mut self, d: &PhiPoint, rate_seen: f64, m: &Measurement) -> f64 {
        self.model.m11(m.psi) * d.phi_dd
            + self.model.joint1.torque(d.phi_dot)
            + self.pid(d.phi - m.phi, rate_seen - m.phi_dot, m.psi)
    }

    /// Holds joint 1 at `target`, at rest, against its Coulomb friction: nothing while the
    /// reading is within `deadband` of it (friction holds the joint there), else the PID with
    /// the Coulomb level added toward the target, so that the joint creeps in instead of
    /// sticking short of it. The integral starts from zero, and again where the joint passes the
    /// target.
    pub fn settle(&mut self, target: f64, deadband: f64, m: &Measurement) -> f64 {
        if !self.settling {
            self.settling = true;
            self.integral = 0.0;
        }
        let e = target - m.phi;
        if e.abs() <= deadband {
            return 0.0;
        }
        // Past the target the integral of the approach would hold the joint there.
        if e * self.integral < 0.0 {
            self.integral = 0.0;
        }
        self.model.joint1.coulomb * e.signum() + self.pid(e, -m.phi_dot, m.psi)
    }

    fn pid(&mut self, e: f64, e_dot: f64, psi: f64) -> f64 {
        let m11 = self.model.m11(psi);
        let p = self.pole;
        self.integral += e * self.dt;
        3.0 * p * m11 * e_dot + 3.0 * p * p * m11 * e + p.powi(3) * m11 * self.integral
    }
}
