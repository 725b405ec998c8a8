//! Phase portraits in the style of Hong's Figs. 2-4, 9 and 10: the full motion of joint 2 (thin),
//! its once-per-period samples (dots), and averaged orbits (curves) on the `(y1, y2)` plane,
//! the legend beside the plot.

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, chart, decimate, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

const MAX_POINTS: usize = 4000;

/// A phase portrait: the full system's motion, its periodic samples and the averaged trajectories.
#[derive(Clone, Debug, Default)]
pub struct PhasePortrait {
    /// The figure's title.
    pub title: String,
    /// The x axis's label.
    pub x_label: String,
    /// The y axis's label.
    pub y_label: String,
    /// The full system's continuous motion.
    pub full: Vec<(f64, f64)>,
    /// The full system sampled once per vibration period.
    pub samples: Vec<(f64, f64)>,
    /// Averaged trajectories or orbits, each a polyline.
    pub averaged: Vec<Vec<(f64, f64)>>,
    /// The target point, if any.
    pub target: Option<(f64, f64)>,
    /// Axes to use instead of the data's (to compare two portraits on the same axes).
    pub axes: Option<(Range, Range)>,
}

/// Indices of the samples nearest each whole vibration period: the phase `int omega dt` is
/// accumulated while `alpha != 0` (the vibration runs) and a sample is taken each time it passes
/// a multiple of `2 pi`, and at the vibration's start.
pub(crate) fn once_per_period(t: &[f64], omega: &[f64], alpha: &[f64]) -> Vec<usize> {
    let n = t.len().min(omega.len()).min(alpha.len());
    let mut out = Vec::new();
    // `phase` is the vibration's phase at `t[k]`; `last` the previous vibrating sample's.
    let (mut phase, mut next) = (0.0, 0.0);
    let mut last: Option<(usize, f64)> = None;
    for k in 0..n {
        if alpha[k] == 0.0 {
            continue;
        }
        if phase >= next - 1e-9 {
            let pick = match last {
                Some((j, pj)) if next - pj < phase - next => j,
                _ => k,
            };
            out.push(pick);
            next += std::f64::consts::TAU;
        }
        last = Some((k, phase));
        phase += omega[k] * t.get(k + 1).map_or(0.0, |t1| t1 - t[k]);
    }
    out
}

/// The averaged free motion's orbit through `(y1, y2)` at amplitude `alpha`: the level set of
/// Hong's invariant H(33), `(d^2 alpha^2 / 2) cos^2 y1 + y2^2 = const`, over `y1` in `x`, as
/// polylines (both signs of `y2`, split where the orbit does not exist).
pub(crate) fn averaged_orbit(
    d: f64,
    alpha: f64,
    through: (f64, f64),
    x: Range,
) -> Vec<Vec<(f64, f64)>> {
    let k = 0.5 * d * d * alpha * alpha;
    let c = k * through.0.cos().powi(2) + through.1 * through.1;
    let n = 600;
    let mut out = Vec::new();
    for sign in [1.0, -1.0] {
        let mut seg = Vec::new();
        for i in 0..=n {
            let y1 = x.lo + (x.hi - x.lo) * i as f64 / n as f64;
            let r = c - k * y1.cos().powi(2);
            if r >= 0.0 {
                seg.push((y1, sign * r.sqrt()));
            } else if !seg.is_empty() {
                out.push(std::mem::take(&mut seg));
            }
        }
        if !seg.is_empty() {
            out.push(seg);
        }
    }
    out
}

impl PhasePortrait {
    fn ranges(&self) -> (Range, Range) {
        self.axes.unwrap_or_else(|| self.data_ranges())
    }

    /// The axes holding the full motion, the samples, the target and (when there is nothing
    /// else) the averaged curves.
    pub(crate) fn data_ranges(&self) -> (Range, Range) {
        if self.full.is_empty() && self.samples.is_empty() {
            let pts: Vec<(f64, f64)> = self.averaged.iter().flatten().copied().collect();
            return (
                Range::of(pts.iter().map(|p| p.0)),
                Range::of(pts.iter().map(|p| p.1)),
            );
        }
        let pts = self
            .full
            .iter()
            .chain(&self.samples)
            .chain(self.target.iter());
        let pts: Vec<(f64, f64)> = pts.copied().collect();
        (
            Range::of(pts.iter().map(|p| p.0)),
            Range::of(pts.iter().map(|p| p.1)),
        )
    }
}

impl PhasePortrait {
    fn entries(&self) -> Vec<Entry> {
        let mut e = Vec::new();
        if !self.full.is_empty() {
            e.push(Entry::new("full system", Swatch::Line(FULL)));
        }
        if !self.averaged.is_empty() {
            e.push(Entry::new("averaged", Swatch::Line(style::REFERENCE)));
        }
        if !self.samples.is_empty() {
            e.push(Entry::new("once per period", Swatch::Dot(style::PSI)));
        }
        if self.target.is_some() {
            e.push(Entry::new("target", Swatch::Dot(style::MARK)));
        }
        e
    }

    /// Draws the portrait into `area` (no title, no background), its legend beside it.
    pub(crate) fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let entries = self.entries();
        let (plot, side) = legend::split(area, &entries, layers);
        let (x, y) = self.ranges();
        let mut c = chart(
            &plot,
            "",
            (&x, &self.x_label),
            (&y, &self.y_label),
            &layers.text,
        )?;
        legend::draw_placed(&side, &entries, (0.6 * layers.text.small) as i32, layers)?;
        if !layers.data {
            return Ok(());
        }
        if !self.full.is_empty() {
            c.draw_series(LineSeries::new(
                decimate(&self.full, MAX_POINTS),
                rgb(FULL).stroke_width(1),
            ))?;
        }
        let inside = |p: &&(f64, f64)| p.0 >= x.lo && p.0 <= x.hi && p.1 >= y.lo && p.1 <= y.hi;
        for orbit in &self.averaged {
            let pts: Vec<(f64, f64)> = orbit.iter().filter(inside).copied().collect();
            c.draw_series(LineSeries::new(
                decimate(&pts, MAX_POINTS),
                rgb(style::REFERENCE).stroke_width(2),
            ))?;
        }
        c.draw_series(
            self.samples
                .iter()
                .map(|p| Circle::new(*p, 4, rgb(style::PSI).filled())),
        )?;
        if let Some(t) = self.target {
            c.draw_series(std::iter::once(Circle::new(
                t,
                7,
                rgb(style::MARK).filled(),
            )))?;
        }
        Ok(())
    }
}

/// The full motion's colour: joint 2's, light, under the samples and orbits.
const FULL: style::Rgb = [240, 190, 150];

impl Figure for PhasePortrait {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    /// The axes hold the full motion, the samples and the target; averaged orbits are clipped.
    fn panels(&self) -> Vec<(Range, Range)> {
        vec![self.ranges()]
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        self.draw_panel(&root, layers)
    }

    fn print_ems(&self, wide: f64) -> f64 {
        super::PRINT_TITLE_EMS + self.panel_ems(wide)
    }
}

impl PhasePortrait {
    /// Laid out for print `wide` ems wide, the ems of [`PhasePortrait::draw_panel`]: a plot
    /// of the screen's aspect (7 tall to 10 wide) and its legend.
    pub(crate) fn panel_ems(&self, wide: f64) -> f64 {
        let (side, below) = legend::side_and_below_ems(&self.entries(), wide);
        0.7 * (wide - side - super::AXES_WIDE_EMS) + super::AXES_TALL_EMS + below
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn samples_fall_on_whole_periods() {
        let dt = 0.001;
        let omega = 6.0 * std::f64::consts::PI; // period 1/3 s
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * dt).collect();
        let alpha: Vec<f64> = t
            .iter()
            .map(|&t| if t >= 0.1 { 1.3 } else { 0.0 })
            .collect();
        let idx = once_per_period(&t, &vec![omega; t.len()], &alpha);
        let times: Vec<f64> = idx.iter().map(|&k| t[k]).collect();
        assert_eq!(times.len(), 6, "{times:?}");
        for (i, ti) in times.iter().enumerate() {
            assert!(
                (ti - (0.1 + i as f64 / 3.0)).abs() <= 0.5 * dt + 1e-12,
                "{times:?}"
            );
        }
    }

    #[test]
    fn orbit_keeps_the_invariant() {
        let (d, alpha) = (1.0, 0.5);
        let orbits = averaged_orbit(d, alpha, (0.5, 0.1), Range { lo: 0.0, hi: 3.0 });
        let c = 0.5 * d * d * alpha * alpha * 0.5f64.cos().powi(2) + 0.01;
        for p in orbits.iter().flatten() {
            let h = 0.5 * d * d * alpha * alpha * p.0.cos().powi(2) + p.1 * p.1;
            assert!((h - c).abs() < 1e-12);
        }
        assert_eq!(orbits.len(), 2); // an open orbit: y2 never reaches 0
    }
}
