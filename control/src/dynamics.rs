//! The arm's model as a design tool: friction, forward and inverse dynamics, an RK4 step and the
//! linearization `x' = A dx + B du` with analytic derivatives, for any choice of driven joints.
//!
//! The state is `x = [phi, psi, phi', psi']`; the equations are `M(psi) q'' + bias(q, q') +
//! dV/dq + friction(q') = tau` ([`ArmModel`], Arai eq. 1-2 with gravity).

use crate::model::{ArmModel, ArmState, solve2};
use nalgebra::{DMatrix, Matrix2, Matrix4, Vector2};

/// Which joints have a motor: `[joint 1, joint 2]`. The pendubot drives joint 1, the acrobot
/// joint 2; the fully actuated double pendulum both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Actuation(pub [bool; 2]);

impl Actuation {
    /// Joint 1 driven, joint 2 not (both papers' arm and the pendubot).
    pub const PENDUBOT: Actuation = Actuation([true, false]);
    /// Joint 2 driven, joint 1 not.
    pub const ACROBOT: Actuation = Actuation([false, true]);
    /// Both joints driven.
    pub const BOTH: Actuation = Actuation([true, true]);

    /// The number of motors (the columns of `B`).
    pub fn motors(&self) -> usize {
        self.0.iter().filter(|&&d| d).count()
    }

    /// The driven joints' indices (0: joint 1, 1: joint 2), from the base out: motor `i` is the
    /// `i`-th of them.
    pub fn driven(&self) -> Vec<usize> {
        (0..2).filter(|&j| self.0[j]).collect()
    }

    /// The joint torques of one input per motor (an undriven joint gets 0).
    pub fn torques(&self, u: &[f64]) -> Vector2<f64> {
        let mut tau = Vector2::zeros();
        for (&j, &ui) in self.driven().iter().zip(u) {
            tau[j] = ui;
        }
        tau
    }

    /// The motors' inputs out of joint torques (the driven joints' entries).
    pub fn inputs(&self, tau: &Vector2<f64>) -> Vec<f64> {
        self.driven().iter().map(|&j| tau[j]).collect()
    }
}

/// The linearization of `x' = f(x, u)` at a state and input: `A = df/dx` (4x4) and
/// `B = df/du` (4 x motors).
#[derive(Clone, Debug, PartialEq)]
pub struct Linearization {
    /// `df/dx`.
    pub a: Matrix4<f64>,
    /// `df/du`, one column per motor (as [`Actuation::driven`] orders them).
    pub b: DMatrix<f64>,
}

impl ArmModel {
    /// Friction torques at both joints, `viscous q' + coulomb sgn(q')` ([`Friction::torque`](
    /// crate::Friction::torque), with `sgn(0) = 0`).
    pub fn friction(&self, s: &ArmState) -> Vector2<f64> {
        Vector2::new(self.joint1.torque(s.phi_dot), self.joint2.torque(s.psi_dot))
    }

    /// Forward dynamics: `q'' = M^-1 (tau - bias - dV/dq - friction)` for the motors' torques
    /// `tau` at both joints.
    pub fn forward(&self, s: &ArmState, tau: Vector2<f64>) -> Vector2<f64> {
        self.accelerations(s, tau - self.friction(s))
    }

    /// Inverse dynamics: the joint torques `M q'' + bias + dV/dq + friction` that give the
    /// accelerations `acc` at `s`.
    pub fn inverse(&self, s: &ArmState, acc: Vector2<f64>) -> Vector2<f64> {
        self.mass_matrix(s.psi) * acc + self.bias(s) + self.gravity(s.phi, s.psi) + self.friction(s)
    }

    /// `x' = [phi', psi', q'']` with the motors' torques `tau` at both joints.
    pub fn derivative(&self, s: &ArmState, tau: Vector2<f64>) -> [f64; 4] {
        let acc = self.forward(s, tau);
        [s.phi_dot, s.psi_dot, acc.x, acc.y]
    }

    /// One RK4 step of `h` with `tau` held ([`rk4_mean`](crate::integrate::rk4_mean), as the
    /// analytic plant steps).
    pub fn step(&self, s: &ArmState, tau: Vector2<f64>, h: f64) -> ArmState {
        crate::integrate::rk4_mean(0.0, (*s).into(), h, |_, x| {
            self.derivative(&(*x).into(), tau)
        })
        .into()
    }

    /// The linearization at `s` with the motors' torques `tau` at both joints (an undriven
    /// joint's entry 0), `B`'s columns the joints `act` drives. Analytic: `d q''/dx_j =
    /// M^-1 (dr/dx_j - dM/dx_j q'')` with `r = tau - bias - dV/dq - friction`. The Coulomb term
    /// `sgn(q')` is piecewise constant: its derivative is taken as 0, exact wherever `q' != 0`.
    pub fn linearize(&self, s: &ArmState, tau: Vector2<f64>, act: Actuation) -> Linearization {
        let m = self.mass_matrix(s.psi);
        let acc = self.forward(s, tau);
        let (sin, cos) = s.psi.sin_cos();
        let c = self.coupling;
        let (w1, w2) = (s.phi_dot, s.psi_dot);
        // dM/dpsi (dM/dphi = 0).
        let dm = Matrix2::new(-2.0 * c * sin, -c * sin, -c * sin, 0.0);
        // d bias / d(psi, phi', psi').
        let dbias_psi = Vector2::new(
            -2.0 * c * cos * w1 * w2 - c * cos * w2 * w2,
            c * cos * w1 * w1,
        );
        let dbias_w1 = Vector2::new(self.d112(s.psi) * w2, 2.0 * self.d211(s.psi) * w1);
        let dbias_w2 = Vector2::new(self.d112(s.psi) * w1 + 2.0 * self.d122(s.psi) * w2, 0.0);
        // d(dV/dq) / d(phi, psi).
        let g12 = self.g2 * (s.phi + s.psi - self.down).cos();
        let dg_phi = Vector2::new(self.g1 * (s.phi - self.down).cos() + g12, g12);
        let dg_psi = Vector2::new(g12, g12);
        // d friction / d(phi', psi'): the viscous part.
        let df_w1 = Vector2::new(self.joint1.viscous, 0.0);
        let df_w2 = Vector2::new(0.0, self.joint2.viscous);
        let columns = [
            solve2(&m, &(-dg_phi)),
            solve2(&m, &(-dbias_psi - dg_psi - dm * acc)),
            solve2(&m, &(-dbias_w1 - df_w1)),
            solve2(&m, &(-dbias_w2 - df_w2)),
        ];
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for (j, col) in columns.iter().enumerate() {
            a[(2, j)] = col.x;
            a[(3, j)] = col.y;
        }
        let driven = act.driven();
        let mut b = DMatrix::zeros(4, driven.len());
        for (i, &j) in driven.iter().enumerate() {
            let col = solve2(&m, &Vector2::from_fn(|r, _| if r == j { 1.0 } else { 0.0 }));
            b[(2, i)] = col.x;
            b[(3, i)] = col.y;
        }
        Linearization { a, b }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ArmParams, Friction, Gravity, Link};

    /// The dfki double pendulum, design C.1 ([`crate::lqr`]'s tests hold the source), with
    /// friction on both joints so that every term is exercised.
    fn arm(down: f64) -> ArmModel {
        ArmParams {
            link1: Link {
                length: 0.2,
                mass: 0.5234602302310271,
                com: 0.2,
                inertia: 0.031887199591513114 - 0.5234602302310271 * 0.04,
            },
            link2: Link {
                length: 0.3,
                mass: 0.6255677234174437,
                com: 0.25569305436052964,
                inertia: 0.05086984812807257
                    - 0.6255677234174437 * 0.25569305436052964 * 0.25569305436052964,
            },
            rotor_inertia: 0.0,
            joint1: Friction {
                viscous: 0.05,
                coulomb: 0.1,
            },
            joint2: Friction {
                viscous: 0.02,
                coulomb: 0.05,
            },
            gravity: Gravity { g: 9.81, down },
        }
        .model()
    }

    #[test]
    fn inverse_dynamics_inverts_forward_dynamics() {
        let m = arm(0.0);
        let s = ArmState::from([0.3, -1.1, 2.0, -0.7]);
        let tau = Vector2::new(0.4, -1.3);
        let back = m.inverse(&s, m.forward(&s, tau));
        assert!((back - tau).norm() < 1e-12, "{back} vs {tau}");
    }

    #[test]
    fn linearization_matches_central_differences() {
        // Central differences err by h^2 f''' / 6: with h = 1e-6 and third derivatives of
        // order 1e3 (gravity over the small inertias), about 1e-9; rounding adds eps |f| / h,
        // about 1e-8. The analytic derivatives must agree to 1e-6 relative.
        for down in [0.0, -std::f64::consts::FRAC_PI_2] {
            let m = arm(down);
            for (x, tau) in [
                ([0.3, -1.1, 2.0, -0.7], [0.4, -1.3]),
                ([std::f64::consts::PI, 0.0, 0.1, 0.2], [0.0, 0.5]),
                ([-2.0, 2.5, -3.0, 4.0], [1.0, 0.0]),
            ] {
                let s = ArmState::from(x);
                let tau = Vector2::from(tau);
                let lin = m.linearize(&s, tau, Actuation::BOTH);
                let h = 1e-6;
                let f = |x: [f64; 4], tau: Vector2<f64>| m.derivative(&x.into(), tau);
                for j in 0..4 {
                    let (mut xp, mut xm) = (x, x);
                    xp[j] += h;
                    xm[j] -= h;
                    let (fp, fm) = (f(xp, tau), f(xm, tau));
                    for i in 0..4 {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        let err = (lin.a[(i, j)] - fd).abs();
                        assert!(
                            err < 1e-6 * (1.0 + fd.abs()),
                            "A[{i}{j}] {} vs {fd}",
                            lin.a[(i, j)]
                        );
                    }
                }
                for k in 0..2 {
                    let e = Vector2::from_fn(|r, _| if r == k { h } else { 0.0 });
                    let (fp, fm) = (f(x, tau + e), f(x, tau - e));
                    for i in 0..4 {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        assert!((lin.b[(i, k)] - fd).abs() < 1e-6 * (1.0 + fd.abs()));
                    }
                }
                // One motor: B is the matching column.
                let acro = m.linearize(&s, tau, Actuation::ACROBOT);
                assert_eq!(acro.b.ncols(), 1);
                assert_eq!(acro.b.column(0), lin.b.column(1));
                assert_eq!(acro.a, lin.a);
            }
        }
    }

    #[test]
    fn actuation_maps_inputs_to_joints() {
        assert_eq!(Actuation::ACROBOT.torques(&[2.0]), Vector2::new(0.0, 2.0));
        assert_eq!(
            Actuation::PENDUBOT.inputs(&Vector2::new(1.0, 3.0)),
            vec![1.0]
        );
        assert_eq!(Actuation::BOTH.motors(), 2);
    }
}
