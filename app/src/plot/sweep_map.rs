//! A sweep's error map: one cell per target of the grid (Arai's `phi_end` x `psi_end` grid),
//! coloured by the error on a log scale.

use super::{DrawError, FONT, Figure, Layers, Range, Text, TickLabels, Y_LABELS, chart_counted};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Black or white, whichever contrasts more with `fill` (by its relative luminance, WCAG 2:
/// black from 0.179 up).
pub(crate) fn readable_on(fill: RGBColor) -> RGBColor {
    let linear = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let l = 0.2126 * linear(fill.0) + 0.7152 * linear(fill.1) + 0.0722 * linear(fill.2);
    if l > 0.179 { BLACK } else { WHITE }
}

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
    /// An axis of categories (words, booleans): one label per centre, the centres `0, 1, 2,
    /// ...`; empty for an axis of numbers.
    pub x_categories: Vec<String>,
    /// See `x_categories`.
    pub y_categories: Vec<String>,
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

/// The tick label at `v` on an axis of `names`: the name at a centre, nothing between.
pub(crate) fn category(names: &[String], v: f64) -> String {
    let i = v.round();
    if (v - i).abs() < 1e-6 && i >= 0.0 {
        names.get(i as usize).cloned().unwrap_or_default()
    } else {
        String::new()
    }
}

/// A cell's label: the error to two digits, or `fail` for a failed run.
fn label(e: f64) -> String {
    if e.is_finite() {
        format!("{e:.1e}")
    } else {
        "fail".into()
    }
}

/// `label` on `lines` lines: on two, the mantissa over the exponent (`1.3`, `e-4`).
fn split(label: &str, lines: usize) -> Vec<String> {
    match (lines, label.split_once('e')) {
        (2, Some((mantissa, exp))) => vec![mantissa.to_string(), format!("e{exp}")],
        _ => vec![label.to_string()],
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
        let (map, bar) = root.split_horizontally(w - (7.0 * layers.text.small) as u32);
        let (xr, yr) = (cells(&self.x), cells(&self.y));
        let x_names = |v: &f64| category(&self.x_categories, *v);
        let y_names = |v: &f64| category(&self.y_categories, *v);
        let labels = TickLabels {
            x: (!self.x_categories.is_empty()).then_some(&x_names as &dyn Fn(&f64) -> String),
            y: (!self.y_categories.is_empty()).then_some(&y_names as &dyn Fn(&f64) -> String),
        };
        let count = |names: &[String], numbers: usize| {
            if names.is_empty() {
                numbers
            } else {
                names.len()
            }
        };
        // A label area wide enough for the longest category on y, beside the axis's name.
        let font = TextStyle::from((FONT, layers.text.small).into_font());
        let mut widest = 0u32;
        for name in &self.y_categories {
            widest = widest.max(root.estimate_text_size(name, &font)?.0);
        }
        let y_area =
            (super::Y_AREA_EM * layers.text.small).max(f64::from(widest) + 2.2 * layers.text.small);
        let mut c = chart_counted(
            &map,
            "",
            (&xr, &self.x_label),
            (&yr, &self.y_label),
            &layers.text,
            labels,
            (
                count(&self.x_categories, super::X_LABELS),
                count(&self.y_categories, Y_LABELS),
            ),
            y_area,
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
        let (pw, ph) = c.plotting_area().dim_in_pixel();
        let cell = (
            f64::from(pw) / self.x.len().max(1) as f64,
            f64::from(ph) / self.y.len().max(1) as f64,
        );
        let fits = |text: &str, lines: f64| -> Result<bool, DrawError> {
            let (w, h) = root.estimate_text_size(text, &font)?;
            Ok(f64::from(w) <= 0.92 * cell.0 && lines * 1.15 * f64::from(h) <= 0.92 * cell.1)
        };
        // A label on one line ("1.3e-4"), on two ("1.3" over "e-4") where one is too wide, or
        // none where neither fits the cells (the colour bar still reads the value).
        let labels: Vec<String> = self.error.iter().map(|&e| label(e)).collect();
        let all_fit = |lines: usize| -> Result<bool, DrawError> {
            for l in &labels {
                for part in split(l, lines) {
                    if !fits(&part, lines as f64)? {
                        return Ok(false);
                    }
                }
            }
            Ok(true)
        };
        let lines = if all_fit(1)? {
            1
        } else if all_fit(2)? {
            2
        } else {
            0
        };
        let rows: &[f64] = if layers.data { &self.y } else { &[] };
        for (row, yc) in rows.iter().enumerate() {
            for (col, xc) in self.x.iter().enumerate() {
                let e = self
                    .error
                    .get(row * self.x.len() + col)
                    .copied()
                    .unwrap_or(f64::NAN);
                let fill = colour(e);
                c.draw_series(std::iter::once(Rectangle::new(
                    [(xc - hx, yc - hy), (xc + hx, yc + hy)],
                    fill.filled(),
                )))?;
                let parts = if lines == 0 {
                    Vec::new()
                } else {
                    split(&label(e), lines)
                };
                let ink = readable_on(fill);
                let style = font.color(&ink).pos(Pos::new(HPos::Center, VPos::Center));
                let (x_px, y_px) = c.backend_coord(&(*xc, *yc));
                let (x0, y0) = root.get_base_pixel();
                let line_px = 1.15 * Text::em(layers.text.small);
                for (i, part) in parts.iter().enumerate() {
                    let dy = (i as f64 - 0.5 * (parts.len() as f64 - 1.0)) * line_px;
                    root.draw(&plotters::element::Text::new(
                        part.clone(),
                        (x_px - x0, y_px - y0 + dy.round() as i32),
                        style.clone(),
                    ))?;
                }
            }
        }
        if !layers.legend {
            return Ok(());
        }
        // The colour bar (the map's legend): the error on its log scale, labelled right of it.
        let mut b = ChartBuilder::on(&bar)
            .caption("|error|", (FONT, layers.text.small))
            .margin_top(0.6 * layers.text.small)
            .margin_bottom(3.2 * layers.text.small)
            .margin_left(0.6 * layers.text.small)
            .set_label_area_size(LabelAreaPosition::Right, 4.6 * layers.text.small)
            .build_cartesian_2d(0.0..1.0, lo..hi)?;
        let tick = |v: &f64| format!("{:.1e}", 10f64.powf(*v));
        b.configure_mesh()
            .disable_x_axis()
            .disable_mesh()
            .y_labels(6)
            .y_label_formatter(&tick)
            .set_tick_mark_size(LabelAreaPosition::Right, 0.25 * layers.text.small)
            .y_label_style((FONT, layers.text.small))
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
