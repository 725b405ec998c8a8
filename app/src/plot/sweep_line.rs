//! A one-key sweep's error line: each run's final error against the key's value, on a log
//! scale, the mean of each value's runs joined by a line (a gain, a count, or words such as
//! `feedback = ["none", "per_period"]` as categories).

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, TickLabels, Y_LABELS, chart_counted, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Each run's error against the one key a sweep varies.
#[derive(Clone, Debug, Default)]
pub struct ErrorLine {
    /// The figure's title.
    pub title: String,
    /// The x axis's label (the key).
    pub x_label: String,
    /// The key's values, ascending numbers, or the categories' places `0, 1, 2, ...`.
    pub x: Vec<f64>,
    /// An axis of categories (words, booleans): one label per value; empty for numbers.
    pub x_categories: Vec<String>,
    /// `|error|` of each run at each value (NaN: a failed run, not drawn).
    pub errors: Vec<Vec<f64>>,
}

impl ErrorLine {
    /// The log scale's floor: the smallest positive error (1e-9 without one).
    fn floor(&self) -> f64 {
        let floor = self
            .errors
            .iter()
            .flatten()
            .copied()
            .filter(|e| e.is_finite() && *e > 0.0)
            .fold(f64::INFINITY, f64::min);
        if floor.is_finite() { floor } else { 1e-9 }
    }

    /// `log10 |error|`, floored; None for a failed run.
    fn y(&self, e: f64) -> Option<f64> {
        e.is_finite().then(|| e.max(self.floor()).log10())
    }

    /// The mean error of each value's runs that did not fail.
    fn means(&self) -> Vec<Option<f64>> {
        self.errors
            .iter()
            .map(|es| {
                let ok: Vec<f64> = es.iter().copied().filter(|e| e.is_finite()).collect();
                (!ok.is_empty()).then(|| ok.iter().sum::<f64>() / ok.len() as f64)
            })
            .collect()
    }

    fn ranges(&self) -> (Range, Range) {
        let x = if self.x_categories.is_empty() {
            Range::of(self.x.iter().copied())
        } else {
            Range::exact(-0.5, self.x.len() as f64 - 0.5)
        };
        let y = Range::of(self.errors.iter().flatten().filter_map(|&e| self.y(e)));
        (x, Range::exact(y.lo.floor(), y.hi.ceil()))
    }
}

impl Figure for ErrorLine {
    fn size(&self) -> (u32, u32) {
        (1000, 600)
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
        let entries = [
            Entry::new("run", Swatch::Dot(style::PSI)),
            Entry::new("mean of the runs", Swatch::Line(style::TORQUE)),
        ];
        let (plot, side) = legend::split(&root, &entries, layers);
        let (x, y) = self.ranges();
        let names = |v: &f64| super::sweep_map::category(&self.x_categories, *v);
        // Ticks at whole decades only, labelled as powers of ten.
        let power = |v: &f64| {
            if (v - v.round()).abs() < 1e-9 {
                format!("1e{v:.0}")
            } else {
                String::new()
            }
        };
        let categories = !self.x_categories.is_empty();
        let labels = TickLabels {
            x: categories.then_some(&names as &dyn Fn(&f64) -> String),
            y: Some(&power),
        };
        let x_count = if categories {
            self.x_categories.len()
        } else {
            super::X_LABELS
        };
        let mut c = chart_counted(
            &plot,
            "",
            (&x, &self.x_label),
            (&y, "|error| [rad]"),
            &layers.text,
            labels,
            (x_count, ((y.hi - y.lo) as usize + 1).clamp(2, Y_LABELS + 3)),
            super::Y_AREA_EM * layers.text.small,
        )?;
        legend::draw_placed(&side, &entries, (0.6 * layers.text.small) as i32, layers)?;
        if !layers.data {
            return Ok(());
        }
        let line: Vec<(f64, f64)> = self
            .x
            .iter()
            .zip(self.means())
            .filter_map(|(&x, m)| Some((x, self.y(m?)?)))
            .collect();
        c.draw_series(LineSeries::new(line, rgb(style::TORQUE).stroke_width(2)))?;
        let r = (0.35 * layers.text.small) as i32;
        for (&x, es) in self.x.iter().zip(&self.errors) {
            c.draw_series(
                es.iter()
                    .filter_map(|&e| self.y(e))
                    .map(|y| Circle::new((x, y), r, rgb(style::PSI).filled())),
            )?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_drawn_on_a_log_scale_from_the_smallest() {
        let f = ErrorLine {
            x: vec![0.0, 1.0],
            x_categories: vec!["none".into(), "per_period".into()],
            errors: vec![vec![2e-5, 6e-5], vec![3e-3, f64::NAN]],
            ..Default::default()
        };
        assert_eq!(f.floor(), 2e-5);
        assert_eq!(f.means(), [Some(4e-5), Some(3e-3)]);
        let (x, y) = f.ranges();
        assert_eq!((x.lo, x.hi), (-0.5, 1.5));
        assert_eq!((y.lo, y.hi), (-5.0, -2.0));
        assert_eq!(super::super::lint(&f), Vec::<String>::new());
    }
}
