//! Friction compensation for a passive joint (Hong eq. 39, 40): aim at a fictitious point
//! above the target by the current shortfall from the target orbit.

use super::averaging::amplitude;

/// The departure point and amplitude of the orbit the joint was set on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetOrbit {
    pub d: f64,
    pub alpha0: f64,
    /// `(y1o, y2o)`, where the orbit was started.
    pub origin: [f64; 2],
}

impl TargetOrbit {
    /// `e'`, the vertical distance from `y` up to the target orbit (Hong eq. 39):
    /// `sqrt((d^2 alpha0^2 / 2)(cos^2 y1o - cos^2 y1r) + y2o^2 - y2r^2)`. The radicand turns
    /// negative once the joint is above the orbit; then there is no shortfall and `e' = 0`.
    pub fn shortfall(&self, y: [f64; 2]) -> f64 {
        let o = self.origin;
        let radicand =
            0.5 * (self.d * self.alpha0).powi(2) * (o[0].cos().powi(2) - y[0].cos().powi(2))
                + o[1] * o[1]
                - y[1] * y[1];
        radicand.max(0.0).sqrt()
    }

    /// `alpha_n` (Hong eq. 40): the amplitude law (Hong eq. 34) aimed at `(y1f, y2f + e')`.
    pub fn amplitude(&self, y: [f64; 2], target: [f64; 2]) -> Option<f64> {
        amplitude(self.d, y, [target[0], target[1] + self.shortfall(y)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hong::averaging::Averaged;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn on_the_orbit_there_is_no_shortfall() {
        let o = TargetOrbit {
            d: 1.0,
            alpha0: 0.7402,
            origin: [0.3, 0.0],
        };
        let free = Averaged {
            d: 1.0,
            alpha: 0.7402,
            f_v: 0.0,
            f_c: 0.0,
        };
        let mut y = o.origin;
        for _ in 0..1500 {
            y = free.step(y, 1e-3);
        }
        assert!(o.shortfall(y) < 1e-6);
        // above the orbit: the radicand is negative and guarded
        assert_eq!(o.shortfall([y[0], y[1] + 0.2]), 0.0);
        assert!(o.shortfall([y[0], 0.5 * y[1]]) > 0.0);
    }

    #[test]
    fn compensation_reaches_fig10s_target_through_friction() {
        let (d, target) = (1.0, [FRAC_PI_2, 0.5]);
        let alpha0 = amplitude(d, [0.3, 0.0], target).unwrap();
        let orbit = TargetOrbit {
            d,
            alpha0,
            origin: [0.3, 0.0],
        };
        // averaged passive motion, amplitude re-computed every 0.1 s, until y1 reaches pi/2
        let run = |compensate: bool| {
            let mut y = [0.3, 0.0];
            let mut alpha = alpha0;
            while y[0] < FRAC_PI_2 {
                if compensate {
                    // the amplitude limit a scene sets (alpha_max)
                    alpha = orbit.amplitude(y, target).unwrap_or(alpha).min(1.67);
                }
                let sys = Averaged {
                    d,
                    alpha,
                    f_v: 0.1,
                    f_c: 0.05,
                };
                for _ in 0..100 {
                    y = sys.step(y, 1e-3);
                }
                assert!(y[1] > 0.0, "stalled at {y:?}");
            }
            y[1]
        };
        let (with, without) = (run(true), run(false));
        assert!((with - 0.5).abs() < 0.03, "compensated arrives at {with}");
        assert!(without < 0.45, "uncompensated arrives at {without}");
    }
}
