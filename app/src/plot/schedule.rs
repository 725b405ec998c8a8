//! The amplitude schedule of Hong's Fig. 10(c): `alpha(t)` as the controller switched it, with
//! the frequency `omega(t)` below when given.

use super::{DrawError, Figure, Layers, Range, chart, decimate, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The vibration amplitude alpha over time.
#[derive(Clone, Debug, Default)]
pub struct AmplitudeSchedule {
    /// The figure's title.
    pub title: String,
    /// `(t, alpha)` in rad/s.
    pub alpha: Vec<(f64, f64)>,
    /// `(t, omega)` in rad/s.
    pub omega: Vec<(f64, f64)>,
}

/// A piecewise-constant signal drawn as steps: each value held until the next sample.
fn steps(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(2 * points.len());
    for (i, p) in points.iter().enumerate() {
        if i > 0 && points[i - 1].1 != p.1 {
            out.push((p.0, points[i - 1].1));
        }
        out.push(*p);
    }
    out
}

/// A panel: label, points and colour.
type Series<'a> = (&'static str, &'a [(f64, f64)], style::Rgb);

impl AmplitudeSchedule {
    fn series(&self) -> Vec<Series<'_>> {
        let mut v = vec![("alpha [rad/s]", self.alpha.as_slice(), style::PHI)];
        if !self.omega.is_empty() {
            v.push(("omega [rad/s]", self.omega.as_slice(), style::REFERENCE));
        }
        v
    }

    fn t_range(&self) -> Range {
        let t = self.alpha.iter().chain(&self.omega).map(|p| p.0);
        let (lo, hi) = t.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
            (a.min(t), b.max(t))
        });
        if lo <= hi {
            Range::exact(lo, hi)
        } else {
            Range::exact(0.0, 1.0)
        }
    }
}

impl AmplitudeSchedule {
    /// Draws the panels into `area` (no title, no background).
    pub(crate) fn draw_panels<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let series = self.series();
        let areas = area.split_evenly((series.len(), 1));
        for (((label, points, color), area), (t, y)) in series.iter().zip(&areas).zip(self.panels())
        {
            let mut c = chart(area, "", (&t, "t [s]"), (&y, label), &layers.text)?;
            if layers.data {
                c.draw_series(LineSeries::new(
                    decimate(&steps(points), 4000),
                    rgb(*color).stroke_width(2),
                ))?;
            }
        }
        Ok(())
    }
}

impl Figure for AmplitudeSchedule {
    fn size(&self) -> (u32, u32) {
        (1000, 260 * self.series().len() as u32 + 60)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        let t = self.t_range();
        self.series()
            .iter()
            .map(|(_, p, _)| (t, Range::of(p.iter().map(|p| p.1))))
            .collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        self.draw_panels(&root, layers)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn steps_hold_each_value() {
        let s = super::steps(&[(0.0, 1.0), (1.0, 1.0), (2.0, 3.0)]);
        assert_eq!(s, vec![(0.0, 1.0), (1.0, 1.0), (2.0, 1.0), (2.0, 3.0)]);
    }
}
