//! Axis ranges chosen from the data, tick labels that tell ticks apart, and decimation that
//! keeps a curve's extremes.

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
    pub(crate) fn of(values: impl IntoIterator<Item = f64>) -> Range {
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
    pub(crate) fn exact(lo: f64, hi: f64) -> Range {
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

/// Decimals past which plotters' own tick labels (at most 5) no longer tell ticks apart.
const PLOTTERS_DECIMALS: i32 = 5;

/// How an axis of at most `labels` ticks over a range labels them. Plotters' ticks are
/// multiples of a step of 1, 2 or 5 times `10^e` with `10^e >= span / labels`, so `-e`
/// decimals tell them apart; plotters prints at most 5, and a range narrower than that
/// (a joint held by its brake: psi within 1e-7 rad of 0.5236) would label every tick alike.
/// Such an axis labels each tick by its offset from a round value inside the range
/// (`+2e-8`), and shows that value once ([`Ticks::offset`], `+0.5235988`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Ticks {
    /// The offset's value, and the exponent of the ticks' unit `10^e`; `None`: plotters'
    /// labels.
    offset: Option<(f64, i32)>,
    /// The decimals of the offset's label.
    offset_decimals: i32,
}

impl Ticks {
    pub(crate) fn new(range: Range, labels: usize) -> Ticks {
        let span = range.hi - range.lo;
        let unit = (span / labels.max(1) as f64).log10().floor() as i32;
        if !(span > 0.0 && span.is_finite()) || -unit <= PLOTTERS_DECIMALS {
            return Ticks {
                offset: None,
                offset_decimals: 0,
            };
        }
        // The middle rounded to the span's decade: few digits, a tick or two from the ticks.
        let decade = span.log10().floor() as i32;
        let round = 10f64.powi(decade);
        let base = (0.5 * (range.lo + range.hi) / round).round() * round;
        Ticks {
            offset: Some((base, unit)),
            offset_decimals: (-decade).max(0),
        }
    }

    /// The text shown once beside the axis: what every tick label is added to.
    pub(crate) fn offset(&self) -> Option<String> {
        match self.offset {
            Some((base, _)) if base != 0.0 => {
                Some(format!("{base:+.*}", self.offset_decimals as usize))
            }
            _ => None,
        }
    }

    /// The label of the tick at `v`; `None`: plotters' own.
    pub(crate) fn label(&self, v: f64) -> Option<String> {
        let (base, unit) = self.offset?;
        let count = ((v - base) / 10f64.powi(unit)).round() as i64;
        Some(if count == 0 {
            "0".into()
        } else {
            scientific(count, unit)
        })
    }
}

/// A tick label without the sign of a zero: `-0.0` as `0.0`.
pub(crate) fn no_negative_zero(label: String) -> String {
    match label.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => label,
    }
}

/// `count * 10^exp` as `+1.5e-7`: the shortest mantissa, signed.
fn scientific(count: i64, exp: i32) -> String {
    let digits = count.unsigned_abs().to_string();
    let (lead, rest) = digits.split_at(1);
    let rest = rest.trim_end_matches('0');
    let exp = exp + digits.len() as i32 - 1;
    let sign = if count < 0 { '-' } else { '+' };
    if rest.is_empty() {
        format!("{sign}{lead}e{exp}")
    } else {
        format!("{sign}{lead}.{rest}e{exp}")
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
    fn ticks_of_a_narrow_range_are_labelled_apart() {
        // psi held at pi/6 within 1e-7 rad: the range plotters would label "0.5236" five times.
        let c = std::f64::consts::FRAC_PI_6;
        let r = Range::of([c - 5e-8, c + 5e-8]);
        let ticks = Ticks::new(r, 5);
        assert_eq!(ticks.offset().as_deref(), Some("+0.5235988"));
        // Plotters' ticks for this range, 2e-8 apart: each labelled by its offset.
        use plotters::coord::{ranged1d::Ranged, types::RangedCoordf64};
        let values = RangedCoordf64::from(r.lo..r.hi).key_points(5);
        let labels: Vec<String> = values.iter().map(|&v| ticks.label(v).unwrap()).collect();
        assert_eq!(labels, ["-6e-8", "-4e-8", "-2e-8", "0", "+2e-8"]);
        let base = 5_235_988e-7;
        assert_eq!(ticks.label(base + 1.5e-7).unwrap(), "+1.5e-7");
        // Near zero: no offset, the ticks in scientific notation.
        let small = Ticks::new(Range::of([-3e-7, 3e-7]), 5);
        assert_eq!(small.offset(), None);
        assert_eq!(small.label(-2e-7).unwrap(), "-2e-7");
        // A range plotters labels apart keeps its labels.
        for r in [
            Range::of([0.0, 1.0]),
            Range::of([c, c + 1e-4]),
            Range::exact(0.0, 1e4),
        ] {
            assert_eq!(Ticks::new(r, 5).label(0.5), None, "{r:?}");
        }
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
