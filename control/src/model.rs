//! The arm's equations of motion (Arai eq. 1-2, Hong eq. 20), on nalgebra.
//!
//! `phi` is joint 1 (the papers' theta1), `psi` is joint 2 relative to link 1 (theta2).

use nalgebra::{Matrix2, Vector2};

/// One link: length, mass, centre of mass (distance from its proximal joint) and inertia about
/// the centre of mass.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Link {
    /// Length, joint to joint, m.
    pub length: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Centre of mass from the proximal joint, m.
    pub com: f64,
    /// Inertia about the centre of mass, kg m^2.
    pub inertia: f64,
}

/// Viscous and Coulomb friction at a joint: `viscous * q' + coulomb * sgn(q')`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Friction {
    /// Viscous coefficient, N m s/rad.
    pub viscous: f64,
    /// Coulomb (dry) friction, N m.
    pub coulomb: f64,
}

impl Friction {
    /// Sliding friction torque for a joint velocity (the Coulomb term takes `sgn(0) = 0`).
    pub fn torque(&self, q_dot: f64) -> f64 {
        self.viscous * q_dot + self.coulomb * sign(q_dot)
    }
}

/// `x` with `m x = r`, by Cramer's rule (the one 2x2 solve of the crate and the app).
pub fn solve2(m: &Matrix2<f64>, r: &Vector2<f64>) -> Vector2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Vector2::new(
        (m[(1, 1)] * r.x - m[(0, 1)] * r.y) / det,
        (m[(0, 0)] * r.y - m[(1, 0)] * r.x) / det,
    )
}

/// `sgn` with `sgn(0) = 0`, as the papers' friction terms use it.
pub(crate) fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Gravity in the arm's plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gravity {
    /// Its magnitude, m/s^2; default: 0 (the horizontal plane of both papers).
    pub g: f64,
    /// The direction it pulls in, an angle measured as `phi` is, rad; default: `-pi/2` (the
    /// screen's down). With `down = 0` angles are measured from the hanging arm.
    pub down: f64,
}

impl Default for Gravity {
    fn default() -> Self {
        Gravity {
            g: 0.0,
            down: -std::f64::consts::FRAC_PI_2,
        }
    }
}

/// The physical arm: two links, reflected motor inertia at joint 1, friction at both joints,
/// gravity in its plane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    /// Link 1, from joint 1 (driven) to joint 2.
    pub link1: Link,
    /// Link 2, from joint 2 (free or braked).
    pub link2: Link,
    /// Motor rotor inertia reflected through the gear to joint 1 (`J_M`).
    pub rotor_inertia: f64,
    /// Joint 1 friction (`c_phi`, `C_phis`).
    pub joint1: Friction,
    /// Joint 2 friction (`b_v`, `b_C`: the slip ring; zero for a free joint).
    pub joint2: Friction,
    /// Gravity in the arm's plane.
    pub gravity: Gravity,
}

impl ArmParams {
    /// The Arai & Tachi Table I arm: `M11 = 0.61 + 0.090 cos psi`, `M12 = 0.030 + 0.045 cos psi`,
    /// `M22 = 0.030`, `c_phi = 2.2`, `C_phis = 4.3`, free joint 2.
    pub fn arai_table1() -> Self {
        ArmParams {
            link1: Link {
                length: 0.3,
                mass: 1.0,
                com: 0.15,
                inertia: 0.4675,
            },
            link2: Link {
                length: 0.3,
                mass: 1.0,
                com: 0.15,
                inertia: 0.0075,
            },
            rotor_inertia: 0.0,
            joint1: Friction {
                viscous: 2.2,
                coulomb: 4.3,
            },
            joint2: Friction::default(),
            gravity: Gravity::default(),
        }
    }

    /// The model of this arm ([`ArmModel::new`]).
    pub fn model(&self) -> ArmModel {
        ArmModel::new(self)
    }
}

/// Joint angles and rates.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmState {
    /// Joint 1's angle, rad.
    pub phi: f64,
    /// Joint 2's angle relative to link 1, rad.
    pub psi: f64,
    /// Joint 1's rate, rad/s.
    pub phi_dot: f64,
    /// Joint 2's rate, rad/s.
    pub psi_dot: f64,
}

impl From<ArmState> for [f64; 4] {
    /// `[phi, psi, phi', psi']`, as the integrators take it.
    fn from(s: ArmState) -> [f64; 4] {
        [s.phi, s.psi, s.phi_dot, s.psi_dot]
    }
}

impl From<[f64; 4]> for ArmState {
    /// From `[phi, psi, phi', psi']`.
    fn from([phi, psi, phi_dot, psi_dot]: [f64; 4]) -> ArmState {
        ArmState {
            phi,
            psi,
            phi_dot,
            psi_dot,
        }
    }
}

/// The arm's inertial coefficients and friction, the form both papers' controllers use.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmModel {
    /// `J1 + m1 l1^2 + J2 + m2 l2^2 + m2 L^2 + J_M`: the constant part of `M11`.
    pub m11_0: f64,
    /// `m2 L l2`: the coupling constant.
    pub coupling: f64,
    /// `J2 + m2 l2^2`: `M22`, link 2's inertia about joint 2.
    pub m22: f64,
    /// Joint 1's friction.
    pub joint1: Friction,
    /// Joint 2's friction.
    pub joint2: Friction,
    /// `(m1 l1 + m2 L) g`: link 1's and link 2's weight acting about joint 1 through link 1.
    pub g1: f64,
    /// `m2 l2 g`: link 2's weight about joint 2.
    pub g2: f64,
    /// The direction gravity pulls in, rad (as `phi`).
    pub down: f64,
}

impl ArmModel {
    /// The coefficients of `p`'s equations of motion (Arai eq. 2).
    pub fn new(p: &ArmParams) -> Self {
        let (l1, l2) = (&p.link1, &p.link2);
        let m22 = l2.inertia + l2.mass * l2.com * l2.com;
        let m11_0 = l1.inertia
            + l1.mass * l1.com * l1.com
            + p.rotor_inertia
            + m22
            + l2.mass * l1.length * l1.length;
        let g = p.gravity.g;
        ArmModel {
            m11_0,
            coupling: l2.mass * l1.length * l2.com,
            m22,
            joint1: p.joint1,
            joint2: p.joint2,
            g1: (l1.mass * l1.com + l2.mass * l1.length) * g,
            g2: l2.mass * l2.com * g,
            down: p.gravity.down,
        }
    }

    /// `M11 = m11_0 + 2 m2 L l2 cos psi` (Arai eq. 2).
    pub fn m11(&self, psi: f64) -> f64 {
        self.m11_0 + 2.0 * self.coupling * psi.cos()
    }

    /// `M12 = M21 = J2 + m2 l2^2 + m2 L l2 cos psi` (Arai eq. 2).
    pub fn m12(&self, psi: f64) -> f64 {
        self.m22 + self.coupling * psi.cos()
    }

    /// `M21`, equal to [`M12`](Self::m12) (Arai eq. 2); named for where the equations use it.
    pub fn m21(&self, psi: f64) -> f64 {
        self.m12(psi)
    }

    /// `D112 = -2 m2 L l2 sin psi`.
    pub fn d112(&self, psi: f64) -> f64 {
        -2.0 * self.coupling * psi.sin()
    }

    /// `D122 = -m2 L l2 sin psi`.
    pub fn d122(&self, psi: f64) -> f64 {
        -self.coupling * psi.sin()
    }

    /// `D211 = m2 L l2 sin psi`.
    pub fn d211(&self, psi: f64) -> f64 {
        self.coupling * psi.sin()
    }

    /// Hong's `d = m2 l1 l2c / (m2 l2c^2 + I2)`.
    pub fn d(&self) -> f64 {
        self.coupling / self.m22
    }

    /// `A = M12 - M11 M22 / M21` (Arai eq. 6): the gain from `psi''_d` to torque; negative for
    /// the Table I arm.
    pub fn a(&self, psi: f64) -> f64 {
        self.m12(psi) - self.m11(psi) * self.m22 / self.m21(psi)
    }

    /// The uncontrollable configurations, where `M21(psi) = 0`: `|psi| = acos(-M22 / (m2 L l2))`,
    /// or `None` where `M21` never vanishes.
    pub fn uncontrollable_psi(&self) -> Option<f64> {
        let c = -self.m22 / self.coupling;
        (c.abs() <= 1.0).then(|| c.acos())
    }

    /// `M(psi) = [[M11, M12], [M21, M22]]` (Arai eq. 1).
    pub fn mass_matrix(&self, psi: f64) -> Matrix2<f64> {
        let m12 = self.m12(psi);
        Matrix2::new(self.m11(psi), m12, m12, self.m22)
    }

    /// Coriolis and centrifugal terms: `[D112 phi' psi' + D122 psi'^2, D211 phi'^2]`.
    pub fn bias(&self, s: &ArmState) -> Vector2<f64> {
        Vector2::new(
            self.d112(s.psi) * s.phi_dot * s.psi_dot + self.d122(s.psi) * s.psi_dot * s.psi_dot,
            self.d211(s.psi) * s.phi_dot * s.phi_dot,
        )
    }

    /// Whether gravity acts in the arm's plane.
    pub fn has_gravity(&self) -> bool {
        self.g1 != 0.0 || self.g2 != 0.0
    }

    /// Gravity's torques `dV/dq` (what the joints must supply to hold the arm still), with
    /// `V` the [`potential_energy`](Self::potential_energy); exactly zero without gravity.
    pub fn gravity(&self, phi: f64, psi: f64) -> Vector2<f64> {
        if !self.has_gravity() {
            return Vector2::zeros();
        }
        let g2 = self.g2 * (phi + psi - self.down).sin();
        Vector2::new(self.g1 * (phi - self.down).sin() + g2, g2)
    }

    /// Potential energy `V = -(m1 l1 + m2 L) g cos(phi - down) - m2 l2 g cos(phi + psi - down)`,
    /// J: zero with both centres of mass on the line through joint 1 across `down`.
    pub fn potential_energy(&self, phi: f64, psi: f64) -> f64 {
        -self.g1 * (phi - self.down).cos() - self.g2 * (phi + psi - self.down).cos()
    }

    /// Joint accelerations for joint torques `tau` (everything that acts at each joint: motor,
    /// friction, brake), from `M q'' + bias + gravity = tau`.
    pub fn accelerations(&self, s: &ArmState, tau: Vector2<f64>) -> Vector2<f64> {
        let m = self.mass_matrix(s.psi);
        solve2(&m, &(tau - self.bias(s) - self.gravity(s.phi, s.psi)))
    }

    /// Kinetic energy `q'^T M q' / 2`.
    pub fn kinetic_energy(&self, s: &ArmState) -> f64 {
        let v = Vector2::new(s.phi_dot, s.psi_dot);
        0.5 * v.dot(&(self.mass_matrix(s.psi) * v))
    }

    /// Total mechanical energy: kinetic plus potential, J.
    pub fn energy(&self, s: &ArmState) -> f64 {
        self.kinetic_energy(s) + self.potential_energy(s.phi, s.psi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_arm_has_the_papers_coefficients() {
        let m = ArmParams::arai_table1().model();
        for psi in [0.0, 0.4, 1.0, 2.0, -2.5] {
            assert!((m.m11(psi) - (0.61 + 0.090 * f64::cos(psi))).abs() < 1e-12);
            assert!((m.m12(psi) - (0.030 + 0.045 * f64::cos(psi))).abs() < 1e-12);
            assert!((m.m22 - 0.030).abs() < 1e-12);
        }
        assert!((m.d() - 1.5).abs() < 1e-12);
        assert!((m.a(0.0) - (-0.205)).abs() < 1e-3);
        assert!((m.uncontrollable_psi().unwrap() - (-2.0f64 / 3.0).acos()).abs() < 1e-12);
    }

    #[test]
    fn accelerations_invert_the_mass_matrix() {
        let m = ArmParams::arai_table1().model();
        let s = ArmState {
            phi: 0.1,
            psi: 0.7,
            phi_dot: 1.3,
            psi_dot: -2.0,
        };
        let tau = Vector2::new(0.8, -0.1);
        let acc = m.accelerations(&s, tau);
        let back = m.mass_matrix(s.psi) * acc + m.bias(&s);
        assert!((back - tau).norm() < 1e-12);
    }

    #[test]
    fn gravity_is_the_gradient_of_the_potential() {
        let mut p = ArmParams::arai_table1();
        p.gravity = Gravity { g: 9.81, down: 0.3 };
        let m = p.model();
        let h = 1e-6;
        for (phi, psi) in [(0.0, 0.0), (0.4, -1.2), (2.0, 2.5)] {
            let g = m.gravity(phi, psi);
            let d_phi =
                (m.potential_energy(phi + h, psi) - m.potential_energy(phi - h, psi)) / (2.0 * h);
            let d_psi =
                (m.potential_energy(phi, psi + h) - m.potential_energy(phi, psi - h)) / (2.0 * h);
            assert!((g.x - d_phi).abs() < 1e-8 && (g.y - d_psi).abs() < 1e-8);
        }
        // Hanging straight down is the potential's minimum.
        let rest = m.potential_energy(0.3, 0.0);
        assert!(m.gravity(0.3, 0.0).norm() < 1e-12);
        assert!(m.potential_energy(0.4, 0.1) > rest && m.potential_energy(0.2, -0.1) > rest);
        assert!(ArmParams::arai_table1().model().gravity(0.4, 1.0) == Vector2::zeros());
    }
}
