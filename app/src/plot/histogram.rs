//! A histogram of repeated results (Arai's 100 repetitions of one PTP move), with reference
//! lines (for example the encoder resolution).

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, chart, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A histogram of values.
#[derive(Clone, Debug, Default)]
pub struct Histogram {
    /// The figure's title.
    pub title: String,
    /// The x axis's label.
    pub x_label: String,
    /// The values counted.
    pub values: Vec<f64>,
    /// The number of bins.
    pub bins: usize,
    /// Vertical lines: `(x, label)`.
    pub marks: Vec<(f64, String)>,
}

impl Histogram {
    /// Bin edges spanning the values (and the marks) and the count in each bin.
    pub(crate) fn counts(&self) -> (Range, Vec<usize>) {
        let bins = self.bins.max(1);
        let finite = self.values.iter().copied().filter(|v| v.is_finite());
        let (lo, hi) = finite
            .clone()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let x = if lo <= hi {
            Range::exact(lo, hi)
        } else {
            Range::exact(0.0, 1.0)
        };
        let width = (x.hi - x.lo) / bins as f64;
        let mut counts = vec![0; bins];
        for v in finite {
            let i = (((v - x.lo) / width) as usize).min(bins - 1);
            counts[i] += 1;
        }
        (x, counts)
    }

    fn ranges(&self) -> (Range, Range) {
        let (x, counts) = self.counts();
        let x = Range::of(
            [x.lo, x.hi]
                .into_iter()
                .chain(self.marks.iter().map(|m| m.0)),
        );
        let top = counts.iter().copied().max().unwrap_or(0) as f64;
        (x, Range::exact(0.0, (1.1 * top).max(1.0)))
    }
}

/// The marks' colours, in order.
const MARKS: [style::Rgb; 3] = [style::MARK, style::TORQUE, style::PHI];

impl Histogram {
    fn entries(&self) -> Vec<Entry> {
        let mut e = vec![Entry::new("runs", Swatch::Band(style::PSI, 0.7))];
        for (i, (_, label)) in self.marks.iter().enumerate() {
            e.push(Entry::new(
                label.as_str(),
                Swatch::Dashed(MARKS[i % MARKS.len()]),
            ));
        }
        e
    }
}

impl Figure for Histogram {
    fn size(&self) -> (u32, u32) {
        (1000, 560)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        vec![self.ranges()]
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        let entries = self.entries();
        let (plot, side) = legend::split(&root, &entries, layers);
        let (x, y) = self.ranges();
        let (edges, counts) = self.counts();
        let mut c = chart(&plot, "", (&x, &self.x_label), (&y, "count"), &layers.text)?;
        legend::draw_placed(&side, &entries, (0.6 * layers.text.small) as i32, layers)?;
        if !layers.data {
            return Ok(());
        }
        let w = (edges.hi - edges.lo) / counts.len() as f64;
        c.draw_series(counts.iter().enumerate().map(|(i, &n)| {
            let x0 = edges.lo + i as f64 * w;
            Rectangle::new(
                [(x0, 0.0), (x0 + w, n as f64)],
                rgb(style::PSI).mix(0.7).filled(),
            )
        }))?;
        for (i, (m, _)) in self.marks.iter().enumerate() {
            c.draw_series(DashedLineSeries::new(
                [(*m, 0.0), (*m, y.hi)],
                7,
                5,
                rgb(MARKS[i % MARKS.len()]).stroke_width(2),
            ))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_is_counted_once() {
        let h = Histogram {
            values: vec![0.0, 0.1, 0.5, 1.0, 1.0, f64::NAN],
            bins: 4,
            ..Default::default()
        };
        let (x, counts) = h.counts();
        assert_eq!((x.lo, x.hi), (0.0, 1.0));
        assert_eq!(counts, vec![2, 0, 1, 2]);
    }
}
