//! Computed torque for the passive joint (Arai eq. 3, 4).

use crate::model::{ArmModel, ArmState};

/// The joint-1 acceleration that gives joint 2 the acceleration `psi_dd` (Arai eq. 3):
/// `phi'' = -(M22 psi''_d + D211 phi'^2) / M21`.
pub(super) fn phi_dd(model: &ArmModel, psi: f64, phi_dot: f64, psi_dd: f64) -> f64 {
    -(model.m22 * psi_dd + model.d211(psi) * phi_dot * phi_dot) / model.m21(psi)
}

/// The joint-1 torque that gives joint 2 the acceleration `psi_dd` (Arai eq. 4), with the
/// paper's viscous and Coulomb terms:
/// `tau = A psi''_d - (M11 D211 / M21) phi'^2 + D112 phi' psi' + D122 psi'^2 + c_phi phi' + C_phis sgn(phi')`.
pub(super) fn torque(model: &ArmModel, s: &ArmState, psi_dd: f64) -> f64 {
    let psi = s.psi;
    model.a(psi) * psi_dd
        - model.m11(psi) * model.d211(psi) * s.phi_dot * s.phi_dot / model.m21(psi)
        + model.d112(psi) * s.phi_dot * s.psi_dot
        + model.d122(psi) * s.psi_dot * s.psi_dot
        + model.joint1.torque(s.phi_dot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::ArmParams;
    use nalgebra::Vector2;

    #[test]
    fn the_torque_gives_the_asked_joint_2_acceleration() {
        let m = ArmParams::arai_table1().model();
        for (s, psi_dd) in [
            (
                ArmState {
                    phi: 0.0,
                    psi: 0.3,
                    phi_dot: 1.2,
                    psi_dot: -0.7,
                },
                25.0,
            ),
            (
                ArmState {
                    phi: 1.0,
                    psi: -1.1,
                    phi_dot: -2.0,
                    psi_dot: 3.0,
                },
                -8.0,
            ),
        ] {
            let tau = torque(&m, &s, psi_dd);
            let friction = m.joint1.torque(s.phi_dot);
            let acc = m.accelerations(&s, Vector2::new(tau - friction, 0.0));
            assert!((acc.y - psi_dd).abs() < 1e-9, "psi'' {} vs {psi_dd}", acc.y);
            assert!((acc.x - phi_dd(&m, s.psi, s.phi_dot, psi_dd)).abs() < 1e-9);
        }
    }
}
