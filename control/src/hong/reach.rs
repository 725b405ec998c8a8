//! Where one centre crossing takes a passive joint (Hong's Pattern #2): the averaged motion of
//! eq. 38 with the model's friction, from rest on one side of a centre `pi/2 + k pi` over it to a
//! rest target on the other. Free, eq. 33's invariant carries the crossing's energy to the
//! target; with friction the crossing must be faster (the friction takes its share on both
//! sides).

use super::averaging::Averaged;
use crate::model::sign;

/// The share of `alpha_max` the cruise may need to stop joint 2 on the target (see
/// `Machine::reachable`); the rest is headroom for the cruise's re-aims and the landing's braking.
pub(super) const REACH: f64 = 0.9;

/// The averaged motion's integration step (RK4), s: the slow motion takes seconds.
const H: f64 = 0.01;

/// The longest averaged motion followed, s: a crossing slower than this is a creep no run waits
/// for (the papers' runs are 20-40 s).
pub(super) const HORIZON: f64 = 60.0;

/// Bisection passes (2^-40 of the bracket).
const BISECTIONS: usize = 40;

/// Amplitudes tried, from 0 to `alpha_max`, for the furthest turn.
const AMPLITUDES: usize = 40;

/// Joint 2's averaged dynamics (eq. 38) at the model's coupling and friction, followed over a
/// centre crossing.
#[derive(Clone, Copy, Debug)]
pub(super) struct Crossing {
    pub d: f64,
    pub f_v: f64,
    pub f_c: f64,
}

impl Crossing {
    fn at(self, alpha: f64) -> Averaged {
        Averaged {
            d: self.d,
            alpha,
            f_v: self.f_v,
            f_c: self.f_c,
        }
    }

    /// The rate at which joint 2, from the averaged state `y`, crosses `centre` under `alpha`;
    /// `None` if it does not within [`HORIZON`].
    pub(super) fn crossing_rate(self, alpha: f64, y: [f64; 2], centre: f64) -> Option<f64> {
        self.crossing(alpha, y, centre).map(|(rate, _)| rate)
    }

    /// [`Crossing::crossing_rate`] and the time it takes, s.
    pub(super) fn crossing(self, alpha: f64, mut y: [f64; 2], centre: f64) -> Option<(f64, f64)> {
        let sys = self.at(alpha);
        let side = sign(y[0] - centre);
        for k in 1..=(HORIZON / H) as usize {
            y = sys.step(y, H);
            if sign(y[0] - centre) != side {
                return Some((y[1].abs(), k as f64 * H));
            }
        }
        None
    }

    /// Where joint 2 turns after crossing `centre` at `rate` (signed: the way it moves) under
    /// `alpha`.
    pub(super) fn turn(self, alpha: f64, centre: f64, rate: f64) -> f64 {
        self.turn_from(alpha, [centre, rate])
    }

    /// Where joint 2, from the averaged state `y`, turns under `alpha` held.
    pub(super) fn turn_from(self, alpha: f64, y: [f64; 2]) -> f64 {
        self.turn_timed(alpha, y).0
    }

    /// [`Crossing::turn_from`] and the time it takes, s (at most [`HORIZON`]).
    pub(super) fn turn_timed(self, alpha: f64, mut y: [f64; 2]) -> (f64, f64) {
        let sys = self.at(alpha);
        let rate = y[1];
        for k in 1..=(HORIZON / H) as usize {
            let next = sys.step(y, H);
            if next[1] * rate <= 0.0 {
                return (next[0], k as f64 * H);
            }
            y = next;
        }
        (y[0], HORIZON)
    }

    /// The furthest turn from the averaged state `y` under one amplitude held, of
    /// [`AMPLITUDES`] + 1 from 0 to `alpha_max`, and that amplitude. Beyond the centre the drive
    /// only brakes, but under a ripple `R = alpha (1 + d cos y1)` larger than the rate Coulomb
    /// friction averages to `(2/pi) asin(y2 / R)` of itself (eq. 38), so a small amplitude
    /// carries joint 2 further than none (0.21 on Hong's passive arm near the centre).
    pub(super) fn furthest(self, alpha_max: f64, y: [f64; 2]) -> (f64, f64) {
        let way = sign(y[1]);
        (0..=AMPLITUDES)
            .map(|i| {
                let alpha = alpha_max * i as f64 / AMPLITUDES as f64;
                (self.turn_from(alpha, y), alpha)
            })
            .fold(
                (y[0], 0.0),
                |a, b| if way * (b.0 - a.0) > 0.0 { b } else { a },
            )
    }

    /// The crossing rate at which `alpha` turns joint 2 at `yd` beyond `centre`.
    pub(super) fn stop_rate(self, alpha: f64, centre: f64, yd: f64) -> f64 {
        let way = sign(yd - centre);
        let past = |rate: f64| way * (self.turn(alpha, centre, way * rate) - yd) > 0.0;
        let mut hi = 1.0;
        while !past(hi) && hi < 1e3 {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        for _ in 0..BISECTIONS {
            let m = 0.5 * (lo + hi);
            if past(m) { hi = m } else { lo = m }
        }
        lo
    }

    /// The largest amplitude up to `ceiling` whose crossing of `centre`, from the averaged
    /// state `start(alpha)`, is no faster than `rate`.
    pub(super) fn cap(
        self,
        ceiling: f64,
        rate: f64,
        centre: f64,
        start: impl Fn(f64) -> [f64; 2],
    ) -> f64 {
        let fast = |a: f64| {
            self.crossing_rate(a, start(a), centre)
                .is_some_and(|r| r > rate)
        };
        if !fast(ceiling) {
            return ceiling;
        }
        let (mut lo, mut hi) = (0.0, ceiling);
        for _ in 0..BISECTIONS {
            let m = 0.5 * (lo + hi);
            if fast(m) { hi = m } else { lo = m }
        }
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    /// Free, the rate that turns joint 2 at `yd` is eq. 33's: `I = (d^2 alpha^2 / 2) cos^2 yd`
    /// at the turn is `rate^2` at the centre. With friction the crossing must be faster.
    #[test]
    fn the_stop_rate_is_eq33s_without_friction_and_faster_with_it() {
        let (alpha, centre) = (1.5, FRAC_PI_2);
        for yd in [1.7f64, 2.2, 1.2, 0.4] {
            let free = Crossing {
                d: 1.0,
                f_v: 0.0,
                f_c: 0.0,
            };
            let eq33 = alpha * yd.cos().abs() / 2f64.sqrt();
            let rate = free.stop_rate(alpha, centre, yd);
            assert!((rate - eq33).abs() < 1e-4 * eq33, "{yd}: {rate} vs {eq33}");
            let passive = Crossing {
                d: 1.0,
                f_v: 0.05,
                f_c: 0.05,
            };
            assert!(passive.stop_rate(alpha, centre, yd) > rate, "{yd}");
        }
    }
}
