//! One final error per grid point for several controllers, on a log scale, with a band: Hong's
//! open loop against `feedback = "per_period"` over the corners of `model_error_grid.toml`
//! (`examples/hong_model_error_grid.rs`), and `per_period` on a free joint over those of
//! `model_error_grid_free.toml` (`examples/hong_model_error_grid_free.rs`).

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, TickLabels, chart_with, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The smallest error drawn, rad: the log scale's floor (a smaller error is drawn on it).
const FLOOR: f64 = 1e-6;

/// The errors at the corner points of a grid, controller by controller, on a log scale.
#[derive(Clone, Debug, Default)]
pub struct CornerErrors {
    /// The figure's title.
    pub title: String,
    /// The x axis's label.
    pub x_label: String,
    /// Each controller's caption and, per grid point, `|error|` (rad) and whether the point
    /// meets the figure's test (at rest, say); a point that does not is drawn hollow.
    pub series: Vec<(String, Vec<(f64, bool)>)>,
    /// What a hollow point has failed, for the legend ("not at rest": "hollow: not at rest").
    pub hollow: String,
    /// The band an error must be within, rad (a dashed line).
    pub band: f64,
}

/// The series' colours, in order.
const COLOURS: [style::Rgb; 2] = [style::TORQUE, style::PHI];

impl CornerErrors {
    fn points(&self) -> usize {
        self.series.iter().map(|(_, v)| v.len()).max().unwrap_or(0)
    }

    /// `log10 |error|` of a point, floored.
    fn y(e: f64) -> f64 {
        if e.is_finite() {
            e.max(FLOOR).log10()
        } else {
            1.0
        }
    }

    fn ranges(&self) -> (Range, Range) {
        let x = Range::exact(-0.5, self.points() as f64 - 0.5);
        let ys = self
            .series
            .iter()
            .flat_map(|(_, v)| v.iter().map(|p| Self::y(p.0)))
            .chain([Self::y(self.band)]);
        let y = Range::of(ys);
        (x, Range::exact(y.lo.floor(), y.hi.ceil()))
    }

    fn entries(&self) -> Vec<Entry> {
        let mut e: Vec<Entry> = self
            .series
            .iter()
            .enumerate()
            .map(|(i, (caption, _))| {
                Entry::new(caption.as_str(), Swatch::Dot(COLOURS[i % COLOURS.len()]))
            })
            .collect();
        e.push(Entry::new(format!("hollow: {}", self.hollow), Swatch::None));
        e.push(Entry::new(
            format!("band {:.0e} rad", self.band),
            Swatch::Dashed(style::MARK),
        ));
        e
    }
}

impl Figure for CornerErrors {
    fn size(&self) -> (u32, u32) {
        (1200, 560)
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
        // corners are numbered; the y axis is log10 of the error, labelled in powers of ten
        let index = |v: &f64| format!("{v:.0}");
        let power = |v: &f64| format!("1e{v:.0}");
        let labels = TickLabels {
            x: Some(&index),
            y: Some(&power),
        };
        let axes = ((&x, self.x_label.as_str()), (&y, "|error| [rad]"));
        let mut c = chart_with(&plot, "", axes.0, axes.1, &layers.text, labels)?;
        legend::draw_placed(&side, &entries, (0.6 * layers.text.small) as i32, layers)?;
        if !layers.data {
            return Ok(());
        }
        let band = Self::y(self.band);
        c.draw_series(DashedLineSeries::new(
            [(x.lo, band), (x.hi, band)],
            7,
            5,
            rgb(style::MARK).stroke_width(2),
        ))?;
        let r = (0.4 * layers.text.small) as i32;
        let n = self.series.len().max(1) as f64;
        for (i, (_, points)) in self.series.iter().enumerate() {
            let colour = rgb(COLOURS[i % COLOURS.len()]);
            // side by side within a grid point
            let dx = 0.25 * (i as f64 - 0.5 * (n - 1.0));
            c.draw_series(points.iter().enumerate().map(|(k, &(e, met))| {
                let style = if met {
                    colour.filled()
                } else {
                    colour.stroke_width(2)
                };
                Circle::new((k as f64 + dx, Self::y(e)), r, style)
            }))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_drawn_on_a_floored_log_scale() {
        assert_eq!(CornerErrors::y(1e-3), -3.0);
        assert_eq!(CornerErrors::y(0.0), FLOOR.log10());
        let f = CornerErrors {
            series: vec![("a".into(), vec![(2e-5, true), (0.5, false)])],
            band: 1e-3,
            hollow: "not at rest".into(),
            ..Default::default()
        };
        let (x, y) = f.ranges();
        assert_eq!((x.lo, x.hi), (-0.5, 1.5));
        assert_eq!((y.lo, y.hi), (-5.0, 0.0));
        assert_eq!(super::super::lint(&f), Vec::<String>::new());
    }
}
