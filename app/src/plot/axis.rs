//! Axis ranges chosen from the data, and decimation that keeps a curve's extremes.

/// A closed axis interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub(crate) lo: f64,
    pub(crate) hi: f64,
}

/// Fraction of the data's span added on each side of an axis.
pub(crate) const PAD: f64 = 0.05;

/// The largest magnitude an axis shows (an eighth of `f64::MAX`: the span and padding of
/// `±LARGEST` are finite; plotters never returns from an infinite span).
pub(crate) const LARGEST: f64 = f64::MAX / 8.0;

impl Range {
    /// The smallest interval holding every finite value, padded by `PAD`; a flat or empty set
    /// gets a unit-wide interval around its value (or zero). Values are clamped to
    /// `±LARGEST` so that the span and its padding stay finite.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Range {
        let (lo, hi) = values
            .into_iter()
            .filter(|v| v.is_finite())
            .map(|v| v.clamp(-LARGEST, LARGEST))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
        if lo > hi {
            return Range { lo: -0.5, hi: 0.5 };
        }
        let span = hi - lo;
        if span <= 1e-12 * lo.abs().max(1.0) {
            return Range {
                lo: lo - 0.5,
                hi: hi + 0.5,
            };
        }
        Range {
            lo: lo - PAD * span,
            hi: hi + PAD * span,
        }
    }

    /// An interval exactly as given (for time axes and fixed scales).
    pub fn exact(lo: f64, hi: f64) -> Range {
        if hi > lo {
            Range { lo, hi }
        } else {
            Range {
                lo: lo - 0.5,
                hi: lo + 0.5,
            }
        }
    }
}

/// At most about `max_points` points of a curve: each bucket of consecutive points is replaced
/// by its first, lowest, highest and last points (in their order), so peaks survive.
pub(crate) fn decimate(points: &[(f64, f64)], max_points: usize) -> Vec<(f64, f64)> {
    let buckets = (max_points / 4).max(1);
    if points.len() <= max_points {
        return points.to_vec();
    }
    let size = points.len().div_ceil(buckets);
    let mut out = Vec::with_capacity(4 * buckets);
    for chunk in points.chunks(size) {
        let (mut i_lo, mut i_hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[i_lo].1 {
                i_lo = i;
            }
            if p.1 > chunk[i_hi].1 {
                i_hi = i;
            }
        }
        let mut keep = [0, i_lo.min(i_hi), i_lo.max(i_hi), chunk.len() - 1];
        keep.sort_unstable();
        let mut last = usize::MAX;
        for i in keep {
            if i != last {
                out.push(chunk[i]);
                last = i;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_pads_the_data() {
        let r = Range::of([1.0, 3.0, f64::NAN, 2.0]);
        assert!((r.lo - 0.9).abs() < 1e-12 && (r.hi - 3.1).abs() < 1e-12);
        assert_eq!(Range::of([2.0, 2.0]), Range { lo: 1.5, hi: 2.5 });
    }

    #[test]
    fn decimation_keeps_extremes_and_order() {
        let pts: Vec<(f64, f64)> = (0..10_000)
            .map(|i| {
                (
                    i as f64,
                    (i as f64 * 0.01).sin() + if i == 4321 { 5.0 } else { 0.0 },
                )
            })
            .collect();
        let d = decimate(&pts, 400);
        assert!(d.len() <= 400);
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0));
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        let max = d.iter().map(|p| p.1).fold(f64::MIN, f64::max);
        assert_eq!(max, pts[4321].1);
    }
}
