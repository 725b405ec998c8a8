//! Friction compensation for a passive joint (Hong eq. 39, 40): aim at a fictitious point `C`
//! above the target `B`, lifted by the energy friction has taken from the target orbit.

use super::averaging::{amplitude, invariant};

/// The target orbit: the frictionless averaged orbit of the amplitude `alpha0` the cruise was
/// set on (Hong eq. 34 from the departure point `A` to `B`), so it runs through `A` and `B`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct TargetOrbit {
    pub d: f64,
    pub alpha0: f64,
}

impl TargetOrbit {
    /// How far the current point `y = (y1r, y2r)` is below the target orbit, as the invariant
    /// of Hong eq. 33 at `alpha0`: `I(B) - I(y)`. Hong eq. 39's radicand is this difference
    /// taken at `A` (`I(A) = I(B)`). It is taken at `target`, given in the coordinates of the
    /// current boundary: the averaged image of the target moves with `alpha` and `omega`, so an
    /// orbit anchored where `A` was seen no longer ends at `B`. Negative once a modulated
    /// amplitude has put the joint above the orbit: no deficit then, 0 (SPEC §6's guard).
    pub(super) fn deficit(&self, y: [f64; 2], target: [f64; 2]) -> f64 {
        (invariant(self.d, self.alpha0, target) - invariant(self.d, self.alpha0, y)).max(0.0)
    }

    /// `e'` (Hong eq. 39): the vertical distance at the target between the target orbit and
    /// the orbit the deficit above it, `sqrt(y2f^2 + deficit) - |y2f|`. For a rest target
    /// (`y2f = 0`) this is eq. 39 as printed; for a moving one it is the "error along the
    /// vertical direction" of the text, carried along the orbits to `B` (at `y1r -> y1f` the
    /// two agree).
    pub(super) fn e_prime(&self, y: [f64; 2], target: [f64; 2]) -> f64 {
        (target[1] * target[1] + self.deficit(y, target)).sqrt() - target[1].abs()
    }

    /// `alpha_n` (Hong eq. 40): the amplitude law (Hong eq. 34) aimed at
    /// `C = (y1f, y2f + e')`, `e'` taken in the direction of motion at `B`. `C`'s orbit lies
    /// the deficit above `B`'s, which is what friction will take on the way.
    pub(super) fn amplitude(&self, y: [f64; 2], target: [f64; 2]) -> Option<f64> {
        let e = self.e_prime(y, target);
        let c2 = if target[1] < 0.0 {
            target[1] - e
        } else {
            target[1] + e
        };
        amplitude(self.d, y, [target[0], c2])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hong::averaging::Averaged;
    use std::f64::consts::FRAC_PI_2;

    /// Hong eq. 39 as printed, from the departure point `o = A`.
    fn eq39(d: f64, alpha0: f64, o: [f64; 2], y: [f64; 2]) -> f64 {
        (0.5 * (d * alpha0).powi(2) * (o[0].cos().powi(2) - y[0].cos().powi(2)) + o[1] * o[1]
            - y[1] * y[1])
            .max(0.0)
            .sqrt()
    }

    #[test]
    fn on_the_orbit_there_is_no_deficit_and_above_it_the_radicand_is_guarded() {
        let target = [FRAC_PI_2, 0.5];
        let o = TargetOrbit {
            d: 1.0,
            alpha0: amplitude(1.0, [0.3, 0.0], target).unwrap(),
        };
        let free = Averaged {
            d: 1.0,
            alpha: o.alpha0,
            f_v: 0.0,
            f_c: 0.0,
        };
        let mut y = [0.3, 0.0];
        for _ in 0..1500 {
            y = free.step(y, 1e-3);
        }
        assert!(o.e_prime(y, target) < 1e-9);
        assert_eq!(o.e_prime([y[0], y[1] + 0.2], target), 0.0);
        assert!(o.e_prime([y[0], 0.5 * y[1]], target) > 0.0);
    }

    #[test]
    fn for_a_rest_target_e_prime_is_eq39_as_printed() {
        // Fig. 11's cruise: from the centre towards 30 deg, joint 2 moving down
        let (d, a, b) = (1.0, [FRAC_PI_2, -0.5], [30f64.to_radians(), 0.0]);
        let o = TargetOrbit {
            d,
            alpha0: amplitude(d, a, b).unwrap(),
        };
        for y in [[1.2, -0.45], [0.9, -0.3], [0.6, -0.1]] {
            let printed = eq39(d, o.alpha0, a, y);
            assert!(printed > 0.0);
            assert!((o.e_prime(y, b) - printed).abs() < 1e-12, "{y:?}");
        }
    }

    #[test]
    fn for_a_moving_target_e_prime_is_the_vertical_gap_at_the_target() {
        let (d, b) = (1.0, [FRAC_PI_2, 0.5]);
        let o = TargetOrbit {
            d,
            alpha0: amplitude(d, [0.3, 0.0], b).unwrap(),
        };
        // near B, 0.01 rad/s below the target orbit: e' is that gap, where eq. 39 as printed
        // reads sqrt(2 y2 0.01) = 0.1
        let y1 = FRAC_PI_2 - 1e-3;
        let on_orbit = (invariant(d, o.alpha0, b) - invariant(d, o.alpha0, [y1, 0.0])).sqrt();
        let e = o.e_prime([y1, on_orbit - 0.01], b);
        assert!((e - 0.01).abs() < 2e-4, "{e}");
        assert!(eq39(d, o.alpha0, [0.3, 0.0], [y1, on_orbit - 0.01]) > 0.09);
    }

    #[test]
    fn compensation_reaches_fig10s_target_through_friction() {
        let (d, target) = (1.0, [FRAC_PI_2, 0.5]);
        let orbit = TargetOrbit {
            d,
            alpha0: amplitude(d, [0.3, 0.0], target).unwrap(),
        };
        // averaged passive motion, amplitude re-computed every 0.1 s, until y1 reaches pi/2
        let run = |compensate: bool| {
            let mut y = [0.3, 0.0];
            let mut alpha = orbit.alpha0;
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
        println!("averaged, to (pi/2, 0.5): {with:.4} compensated, {without:.4} not");
        assert!((with - 0.5).abs() < 0.01, "compensated arrives at {with}");
        assert!(without < 0.45, "uncompensated arrives at {without}");
    }
}
