//! Partial feedback linearization (Hong eq. 3, 4): the joint-1 torque that makes
//! `theta1'' = u`, and the joint-2 dynamics that then remain (Hong eq. 21b, 35b).

use crate::model::{ArmModel, ArmState};

/// `tau = (M11 - M12 M22^-1 M21) u + (C1 - M12 M22^-1 C2)` (Hong eq. 3), where `C1` holds
/// joint 1's Coriolis terms and friction and `C2` joint 2's centrifugal term and friction, all
/// from the controller's model. `phi_dot_friction` is the joint-1 rate the friction
/// compensation is evaluated at (the reference rate, so that a held joint does not chatter).
pub(super) fn torque(model: &ArmModel, s: &ArmState, u: f64, phi_dot_friction: f64) -> f64 {
    let (m12, m22) = (model.m12(s.psi), model.m22);
    let c1 = model.d112(s.psi) * s.phi_dot * s.psi_dot
        + model.d122(s.psi) * s.psi_dot * s.psi_dot
        + model.joint1.torque(phi_dot_friction);
    let c2 = model.d211(s.psi) * s.phi_dot * s.phi_dot + model.joint2.torque(s.psi_dot);
    (model.m11(s.psi) - m12 * m12 / m22) * u + c1 - m12 / m22 * c2
}

/// Joint 2's acceleration under `theta1'' = u` (Hong eq. 21b; eq. 35b with the model's joint-2
/// friction): `theta2'' = -(1 + d cos theta2) u - d theta1'^2 sin theta2 - f_v theta2' - f_c`.
#[cfg(test)]
pub fn psi_acceleration(model: &ArmModel, s: &ArmState, u: f64) -> f64 {
    let d = model.d();
    -(1.0 + d * s.psi.cos()) * u
        - d * s.phi_dot * s.phi_dot * s.psi.sin()
        - model.joint2.torque(s.psi_dot) / model.m22
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ArmParams, Friction};
    use nalgebra::Vector2;

    #[test]
    fn linearizing_torque_gives_the_commanded_joint1_acceleration() {
        let mut p = ArmParams::arai_table1();
        p.joint2 = Friction {
            viscous: 0.01,
            coulomb: 0.02,
        };
        let m = p.model();
        for (s, u) in [
            (
                ArmState {
                    phi: 0.1,
                    psi: 0.7,
                    phi_dot: 1.3,
                    psi_dot: -2.0,
                },
                25.0,
            ),
            (
                ArmState {
                    phi: -1.0,
                    psi: 2.0,
                    phi_dot: -0.4,
                    psi_dot: 0.6,
                },
                -7.0,
            ),
        ] {
            let tau = torque(&m, &s, u, s.phi_dot);
            let friction = Vector2::new(m.joint1.torque(s.phi_dot), m.joint2.torque(s.psi_dot));
            let acc = m.accelerations(&s, Vector2::new(tau, 0.0) - friction);
            assert!((acc.x - u).abs() < 1e-9, "{} vs {u}", acc.x);
            assert!((acc.y - psi_acceleration(&m, &s, u)).abs() < 1e-9);
        }
    }
}
