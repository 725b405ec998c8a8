//! The averaged joint-2 dynamics under `theta1' = alpha sin(omega t)` (Hong eq. 32, 38), their
//! invariant (Hong eq. 33) and amplitude law (Hong eq. 34), the frequency bound, and the
//! change of variables between the full state and the averaged one.

use crate::model::sign;
use std::f64::consts::FRAC_2_PI;

/// `K0` of the frequency bound `omega_0 >> K0 d alpha` ("bigger than ten from experience").
pub(super) const K0: f64 = 10.0;

/// The averaged system in real time (Hong eq. 32; eq. 38 with friction):
/// `y1' = y2`, `y2' = (d^2 alpha^2 / 4) sin 2 y1 - f_v y2 - f_c <sgn(theta2')>`.
///
/// Coulomb friction is the physical `f_c sgn(theta2')` averaged over one period: joint 2's
/// rate is `y2 - alpha (1 + d cos y1) sin(omega t)` (Hong eq. 29), so while the ripple is the
/// larger the mean sign is `(2/pi) asin(y2 / ripple)`, not Hong's constant `f_c`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Averaged {
    pub d: f64,
    pub alpha: f64,
    /// `b_v / (m2 l2c^2 + I2)`, 1/s.
    pub f_v: f64,
    /// `b_C / (m2 l2c^2 + I2)`, rad/s^2.
    pub f_c: f64,
}

impl Averaged {
    pub(super) fn derivative(&self, y: [f64; 2]) -> [f64; 2] {
        let ripple = (self.alpha * (1.0 + self.d * y[0].cos())).abs();
        let mean_sign = if ripple <= y[1].abs() {
            sign(y[1])
        } else {
            FRAC_2_PI * (y[1] / ripple).asin()
        };
        let drive = 0.25 * (self.d * self.alpha).powi(2) * (2.0 * y[0]).sin();
        [y[1], drive - self.f_v * y[1] - self.f_c * mean_sign]
    }

    /// One RK4 step of length `h`.
    pub(super) fn step(&self, y: [f64; 2], h: f64) -> [f64; 2] {
        crate::integrate::rk4(0.0, y, h, |_, y| self.derivative(*y))
    }
}

/// `(d^2 alpha^2 / 2) cos^2 y1 + y2^2`, constant along the free averaged motion (Hong eq. 33).
pub(super) fn invariant(d: f64, alpha: f64, y: [f64; 2]) -> f64 {
    0.5 * (d * alpha * y[0].cos()).powi(2) + y[1] * y[1]
}

/// The amplitude whose averaged orbit joins `y` to `yd` (Hong eq. 34):
/// `alpha = sqrt(2 (y2^2 - y2d^2) / (d^2 (cos^2 y1d - cos^2 y1)))`; `None` where no orbit does.
pub(super) fn amplitude(d: f64, y: [f64; 2], yd: [f64; 2]) -> Option<f64> {
    let num = 2.0 * (y[1] * y[1] - yd[1] * yd[1]);
    let den = d * d * (yd[0].cos().powi(2) - y[0].cos().powi(2));
    let a2 = num / den;
    (den != 0.0 && a2.is_finite() && a2 > 0.0).then(|| a2.sqrt())
}

/// A warning when `omega` is under the bound `K0 d alpha` below which the averaged system
/// stops describing the motion (Hong Sec. III-B; Fig. 4).
pub(super) fn frequency_warning(d: f64, alpha: f64, omega: f64) -> Option<String> {
    let bound = K0 * d * alpha;
    (omega < bound).then(|| {
        format!(
            "omega = {omega:.4} rad/s is under K0 d alpha = {bound:.4} rad/s (K0 = {K0}, d = {d:.4}, \
             alpha = {alpha:.4}): the averaged model does not describe this motion"
        )
    })
}

/// The vibration a change of variables is taken for: amplitude, frequency and the phase
/// `omega t` (mod 2 pi) at the instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Phase {
    pub d: f64,
    pub alpha: f64,
    pub omega: f64,
    pub tau: f64,
}

impl Phase {
    /// `w(y, tau)`: the zero-mean antiderivative of the fast part of Hong eq. 31, so that the
    /// transformed state is `p = y + w / omega` to first order in `1/omega`.
    fn w(&self, y: [f64; 2]) -> [f64; 2] {
        let (a, d, t) = (self.alpha, self.d, self.tau);
        let (s1, c1) = y[0].sin_cos();
        [
            a * (1.0 + d * c1) * t.cos(),
            a * d * y[1] * s1 * t.cos() - 0.25 * (a * d).powi(2) * s1 * c1 * (2.0 * t).sin(),
        ]
    }

    /// The averaged state for a full state `x = (theta2, theta2')`: Hong eq. 29 gives
    /// `p2 = theta2' + alpha (1 + d cos theta2) sin(omega t)` (the initial-condition correction),
    /// then `y = p - w(p) / omega`.
    pub(super) fn to_averaged(self, x: [f64; 2]) -> [f64; 2] {
        let p = [
            x[0],
            x[1] + self.alpha * (1.0 + self.d * x[0].cos()) * self.tau.sin(),
        ];
        let w = self.w(p);
        [p[0] - w[0] / self.omega, p[1] - w[1] / self.omega]
    }

    /// The full state the averaged state `y` stands for at this phase (inverse of
    /// [`Phase::to_averaged`] to first order).
    pub(super) fn to_full(self, y: [f64; 2]) -> [f64; 2] {
        let w = self.w(y);
        let p = [y[0] + w[0] / self.omega, y[1] + w[1] / self.omega];
        [
            p[0],
            p[1] - self.alpha * (1.0 + self.d * p[0].cos()) * self.tau.sin(),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

    #[test]
    fn the_free_averaged_motion_keeps_its_invariant() {
        let a = Averaged {
            d: 1.0,
            alpha: 1.3,
            f_v: 0.0,
            f_c: 0.0,
        };
        let mut y = [0.5, 0.0];
        let c0 = invariant(a.d, a.alpha, y);
        for _ in 0..20_000 {
            y = a.step(y, 1e-3);
            assert!((invariant(a.d, a.alpha, y) - c0).abs() < 1e-10);
        }
    }

    #[test]
    fn the_centres_are_at_plus_minus_half_pi() {
        let a = Averaged {
            d: 1.5,
            alpha: 0.8,
            f_v: 0.0,
            f_c: 0.0,
        };
        for c in [FRAC_PI_2, -FRAC_PI_2] {
            let f = a.derivative([c, 0.0]);
            assert!(f[0].abs() < 1e-15 && f[1].abs() < 1e-12);
            // A small displacement is pulled back: a centre.
            assert!(a.derivative([c + 0.01, 0.0])[1] < 0.0);
        }
        assert!(a.derivative([0.01, 0.0])[1] > 0.0, "0 is a saddle");
    }

    #[test]
    fn amplitude_law_reproduces_hongs_fig10_amplitude() {
        // Hong Fig. 10: from (0.3, 0) to (pi/2, 0.5) takes alpha0 = 0.7402 with d = 1.
        let a = amplitude(1.0, [0.3, 0.0], [FRAC_PI_2, 0.5]).unwrap();
        assert!((a - 0.7402).abs() < 5e-4, "{a}");
        // and the orbit of that amplitude joins the two points
        let c = invariant(1.0, a, [0.3, 0.0]);
        assert!((c - invariant(1.0, a, [FRAC_PI_2, 0.5])).abs() < 1e-12);
        assert_eq!(amplitude(1.0, [0.5, 0.0], [FRAC_PI_4, 0.0]), None);
    }

    #[test]
    fn friction_drains_the_invariant() {
        let a = Averaged {
            d: 1.0,
            alpha: 1.0,
            f_v: 0.05,
            f_c: 0.1,
        };
        let mut y = [0.3, 0.0];
        let mut c = invariant(a.d, a.alpha, y);
        for _ in 0..200 {
            for _ in 0..10 {
                y = a.step(y, 1e-3);
            }
            let next = invariant(a.d, a.alpha, y);
            assert!(next <= c + 1e-12);
            c = next;
        }
    }

    #[test]
    fn frequency_bound_warns_only_below_k0_d_alpha() {
        assert!(frequency_warning(1.0, 1.0, 2.0).is_some());
        assert!(frequency_warning(1.0, 0.5, 4.0 * std::f64::consts::PI).is_none());
        assert!(frequency_warning(1.0, 1.67, 6.0 * std::f64::consts::PI).is_none());
        assert!(frequency_warning(1.5, 1.67, 6.0 * std::f64::consts::PI).is_some());
    }

    #[test]
    fn change_of_variables_inverts_to_second_order() {
        let x = [0.6, 0.4];
        let residual = |omega: f64| {
            let ph = Phase {
                d: 1.0,
                alpha: 1.3,
                omega,
                tau: 0.7,
            };
            let back = ph.to_full(ph.to_averaged(x));
            (back[0] - x[0]).hypot(back[1] - x[1])
        };
        // a first-order inverse leaves O(1/omega^2): doubling omega quarters the residual
        let (r1, r2) = (
            residual(6.0 * std::f64::consts::PI),
            residual(12.0 * std::f64::consts::PI),
        );
        assert!(r1 < 0.02 && (r1 / r2 - 4.0).abs() < 0.5, "{r1} {r2}");
    }
}
