//! A sweep's error map: one cell per target of the grid (Arai's `phi_end` x `psi_end` grid),
//! coloured by the error on a log scale.

use super::{DrawError, FONT, Figure, Layers, Range, chart};
use plotters::coord::Shift;
use plotters::prelude::*;

/// A map of errors over a two-key grid.
#[derive(Clone, Debug, Default)]
pub struct ErrorMap {
    /// The figure's title.
    pub title: String,
    /// The x axis's label.
    pub x_label: String,
    /// The y axis's label.
    pub y_label: String,
    /// Cell centres along x (columns) and y (rows), each ascending and evenly spaced.
    pub x: Vec<f64>,
    /// See `x`.
    pub y: Vec<f64>,
    /// `|error|` per cell, row-major (`error[row * x.len() + col]`); NaN marks a failed run.
    pub error: Vec<f64>,
    /// Errors at or below this are drawn in the coolest colour (for example the encoder step).
    pub floor: f64,
}

/// Half the spacing of evenly spaced centres (0.5 for a single one).
fn half_step(c: &[f64]) -> f64 {
    if c.len() > 1 {
        0.5 * (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
    } else {
        0.5
    }
}

fn cells(c: &[f64]) -> Range {
    let h = half_step(c);
    match (c.first(), c.last()) {
        (Some(a), Some(b)) => Range::exact(a - h, b + h),
        _ => Range::exact(0.0, 1.0),
    }
}

impl ErrorMap {
    /// The colour scale: `log10` of the floor and of the largest error.
    pub(crate) fn scale(&self) -> (f64, f64) {
        let floor = self.floor.max(1e-12);
        let top = self
            .error
            .iter()
            .copied()
            .filter(|e| e.is_finite())
            .fold(floor, f64::max);
        let (lo, hi) = (floor.log10(), top.log10());
        (lo, if hi > lo { hi } else { lo + 1.0 })
    }
}

impl Figure for ErrorMap {
    fn size(&self) -> (u32, u32) {
        (1000, 720)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        vec![(cells(&self.x), cells(&self.y))]
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        let (w, _) = root.dim_in_pixel();
        let (map, bar) = root.split_horizontally(w - (8.0 * layers.text.small) as u32);
        let (xr, yr) = (cells(&self.x), cells(&self.y));
        let mut c = chart(
            &map,
            "",
            (&xr, &self.x_label),
            (&yr, &self.y_label),
            &layers.text,
        )?;
        let (lo, hi) = self.scale();
        let colour = |e: f64| -> RGBColor {
            if !e.is_finite() {
                return RGBColor(60, 60, 60);
            }
            let s = ((e.max(1e-300).log10() - lo) / (hi - lo)).clamp(0.0, 1.0);
            let c = ViridisRGB::get_color(s);
            RGBColor(c.0, c.1, c.2)
        };
        let (hx, hy) = (half_step(&self.x), half_step(&self.y));
        let rows: &[f64] = if layers.data { &self.y } else { &[] };
        for (row, yc) in rows.iter().enumerate() {
            for (col, xc) in self.x.iter().enumerate() {
                let e = self
                    .error
                    .get(row * self.x.len() + col)
                    .copied()
                    .unwrap_or(f64::NAN);
                c.draw_series(std::iter::once(Rectangle::new(
                    [(xc - hx, yc - hy), (xc + hx, yc + hy)],
                    colour(e).filled(),
                )))?;
                let label = if e.is_finite() {
                    format!("{e:.1e}")
                } else {
                    "fail".into()
                };
                c.draw_series(std::iter::once(Text::new(
                    label,
                    (xc - 0.8 * hx, *yc),
                    (FONT, layers.text.small).into_font().color(&WHITE),
                )))?;
            }
        }
        if !layers.legend {
            return Ok(());
        }
        // The colour bar (the map's legend): log10 of the error.
        let mut b = ChartBuilder::on(&bar)
            .margin_top(0.6 * layers.text.small)
            .margin_bottom(3.2 * layers.text.small)
            .margin_left(0.6 * layers.text.small)
            .y_label_area_size(5.0 * layers.text.small)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        b.configure_mesh()
            .disable_x_axis()
            .disable_mesh()
            .y_desc("log10 |error|")
            .y_label_style((FONT, layers.text.small))
            .axis_desc_style((FONT, layers.text.label))
            .draw()?;
        let n = 64;
        b.draw_series((0..n).map(|i| {
            let (a, z) = (
                lo + (hi - lo) * i as f64 / n as f64,
                lo + (hi - lo) * (i + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, z)],
                colour(10f64.powf(0.5 * (a + z))).filled(),
            )
        }))?;
        Ok(())
    }
}
