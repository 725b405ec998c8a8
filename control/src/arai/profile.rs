//! The sinusoidal acceleration patterns of periods (i) and (iii) (Arai Sec. III-D): a transfer
//! of joint 1 from `(x0, v0)` to `(x1, v1)` in time `T` with
//! `phi'' = c1 sin(pi s) + c2 sin(2 pi s)`, `s = t / T`. Two terms are the fewest that meet
//! both end conditions; the acceleration starts and ends at zero.

use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
/// `phi'' = c1 sin(pi t / T) + c2 sin(2 pi t / T)` from `(x0, v0)` for `T = duration`.
pub struct Transfer {
    /// `phi` at the start, rad.
    pub x0: f64,
    /// `phi'` at the start, rad/s.
    pub v0: f64,
    /// rad/s^2.
    pub c1: f64,
    /// rad/s^2.
    pub c2: f64,
    /// `T`, s.
    pub duration: f64,
}

/// `phi_d`, `phi'_d`, `phi''_d` at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PhiPoint {
    /// rad.
    pub phi: f64,
    /// rad/s.
    pub phi_dot: f64,
    /// rad/s^2.
    pub phi_dd: f64,
}

impl Transfer {
    /// The pattern that meets `(x0, v0) -> (x1, v1)` in `duration`:
    /// `v1 - v0 = 2 T c1 / pi`, `x1 - x0 - v0 T = T^2 (c1 / pi + c2 / (2 pi))`.
    pub(crate) fn between(x0: f64, v0: f64, x1: f64, v1: f64, duration: f64) -> Self {
        let t = duration;
        let c1 = PI * (v1 - v0) / (2.0 * t);
        let c2 = 2.0 * PI * (x1 - x0 - v0 * t) / (t * t) - 2.0 * c1;
        Transfer {
            x0,
            v0,
            c1,
            c2,
            duration,
        }
    }

    /// The pattern at `t` from its start (clamped to `[0, T]`).
    pub fn at(&self, t: f64) -> PhiPoint {
        let tt = self.duration;
        let t = t.clamp(0.0, tt);
        let (w1, w2) = (PI / tt, 2.0 * PI / tt);
        PhiPoint {
            phi: self.x0
                + self.v0 * t
                + self.c1 / w1 * (t - (w1 * t).sin() / w1)
                + self.c2 / w2 * (t - (w2 * t).sin() / w2),
            phi_dot: self.v0
                + self.c1 / w1 * (1.0 - (w1 * t).cos())
                + self.c2 / w2 * (1.0 - (w2 * t).cos()),
            phi_dd: self.c1 * (w1 * t).sin() + self.c2 * (w2 * t).sin(),
        }
    }

    /// The largest `|phi''|` on the way, rad/s^2.
    pub fn peak_acceleration(&self) -> f64 {
        peak(self.c1, self.c2)
    }
}

/// `max over s in [0, 1] of |c1 sin(pi s) + c2 sin(2 pi s)|`, in closed form: with
/// `c = cos(pi s)` the stationary points solve `4 c2 c^2 + c1 c - 2 c2 = 0`.
pub(super) fn peak(c1: f64, c2: f64) -> f64 {
    let f = |c: f64| (1.0 - c * c).max(0.0).sqrt() * (c1 + 2.0 * c2 * c);
    if c2 == 0.0 {
        return c1.abs();
    }
    let root = (c1 * c1 + 32.0 * c2 * c2).sqrt();
    [(-c1 + root) / (8.0 * c2), (-c1 - root) / (8.0 * c2)]
        .into_iter()
        .filter(|c| c.abs() <= 1.0)
        .map(|c| f(c).abs())
        .fold(0.0, f64::max)
}

/// The largest `|c2|` with `peak(c1, c2) <= a_max` (the set is an interval symmetric about 0,
/// since `s -> 1 - s` flips the sign of `c2`); `None` when `|c1| > a_max`.
#[cfg(test)]
pub fn c2_bound(c1: f64, a_max: f64) -> Option<f64> {
    if c1.abs() > a_max {
        return None;
    }
    Some(a_max * bound_unit(c1.abs() / a_max))
}

/// [`c2_bound`] from a table of the unit case over `|c1| / a_max` in `[0, 1]`, taking the
/// smaller neighbour, so that it never exceeds the exact bound: for the planner's search.
pub(super) fn c2_bound_fast(c1: f64, a_max: f64) -> Option<f64> {
    const N: usize = 4096;
    static TABLE: std::sync::OnceLock<Vec<f64>> = std::sync::OnceLock::new();
    let u = c1.abs() / a_max;
    if u > 1.0 {
        return None;
    }
    let table = TABLE.get_or_init(|| (0..=N).map(|i| bound_unit(i as f64 / N as f64)).collect());
    let i = ((u * N as f64).floor() as usize).min(N - 1);
    Some(a_max * table[i].min(table[i + 1]))
}

/// `c2_bound(u, 1)` by bisection: `peak(u, c2)` grows with `|c2|` and exceeds 1 by
/// `|c2| = 1 + u`.
fn bound_unit(u: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, 1.0 + u);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if peak(u, mid) <= 1.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transfer_meets_its_end_conditions() {
        let tr = Transfer::between(0.3, 0.0, 1.1, 2.5, 0.27);
        let a = tr.at(0.0);
        let b = tr.at(0.27);
        assert!((a.phi - 0.3).abs() < 1e-12 && a.phi_dot.abs() < 1e-12 && a.phi_dd.abs() < 1e-12);
        assert!(
            (b.phi - 1.1).abs() < 1e-12 && (b.phi_dot - 2.5).abs() < 1e-12 && b.phi_dd.abs() < 1e-9
        );
    }

    #[test]
    fn closed_form_peak_matches_sampling() {
        for (c1, c2) in [
            (1.0, 0.0),
            (1.0, 0.3),
            (-2.0, 5.0),
            (0.0, -1.0),
            (3.0, -0.7),
        ] {
            let sampled = (0..=100_000)
                .map(|i| {
                    let s = i as f64 / 100_000.0;
                    (c1 * (PI * s).sin() + c2 * (2.0 * PI * s).sin()).abs()
                })
                .fold(0.0, f64::max);
            assert!((peak(c1, c2) - sampled).abs() < 1e-8, "{c1} {c2}");
        }
        let h = c2_bound(0.4, 1.0).unwrap();
        assert!((peak(0.4, h) - 1.0).abs() < 1e-9 && (peak(0.4, -h) - 1.0).abs() < 1e-9);
        assert!(c2_bound(1.2, 1.0).is_none());
        // The table never allows more than the exact bound, and little less.
        for i in 0..=1000 {
            let c1 = -2.0 + 4.0 * i as f64 / 1000.0;
            let (fast, exact) = (c2_bound_fast(c1, 2.0).unwrap(), c2_bound(c1, 2.0).unwrap());
            assert!(fast <= exact + 1e-12 && peak(c1, fast) <= 2.0 + 1e-12);
            assert!(exact - fast < 0.02 * 2.0, "{c1}: {fast} {exact}");
        }
    }
}
