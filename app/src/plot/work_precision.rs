//! A work-precision diagram: each engine setting's error against an exact reference and its
//! cost per simulated second, log-log, one panel per case, every point labelled with its
//! setting and coloured by its family, each engine's Pareto frontier drawn through it.

use super::legend::{self, Entry, Swatch};
use super::{DrawError, FONT, Figure, Layers, Range, TickLabels, chart_with, rgb};
use crate::style::Rgb;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One setting of one engine.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkPoint {
    /// Whose frontier it counts towards (`"underarm"`, `"MuJoCo"`).
    pub engine: String,
    /// Its family, one colour each (`"MuJoCo RK4"`, `"underarm Rapier"`).
    pub family: String,
    /// The setting, written beside the point (`"1 ms"`, `"s4 i2"`).
    pub label: String,
    /// Max |psi error| against the reference, rad.
    pub error: f64,
    /// Seconds (of CPU or wall clock) per simulated second.
    pub cost: f64,
}

/// One case: its caption and points.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkPanel {
    /// The case, above its panel.
    pub caption: String,
    /// Every setting measured.
    pub points: Vec<WorkPoint>,
}

/// The diagram: its title and one panel per case, side by side.
#[derive(Clone, Debug, PartialEq)]
pub struct WorkPrecision {
    /// The figure's title.
    pub title: String,
    /// The cases.
    pub panels: Vec<WorkPanel>,
    /// The accuracies shaded on every panel `(lo, hi)`, rad, and their legend entry (an aim's
    /// range), if any.
    pub band: Option<(f64, f64, String)>,
}

/// The indices of `points`' Pareto frontier, cheapest first: each point no other is both
/// cheaper and at least as accurate as (non-finite or non-positive points are left out).
pub fn pareto(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| {
            let (e, c) = points[i];
            e.is_finite() && c.is_finite() && e > 0.0 && c > 0.0
        })
        .collect();
    order.sort_by(|&a, &b| {
        let (pa, pb) = (points[a], points[b]);
        pa.1.total_cmp(&pb.1).then(pa.0.total_cmp(&pb.0))
    });
    let mut best = f64::INFINITY;
    order
        .into_iter()
        .filter(|&i| {
            let keep = points[i].0 < best;
            best = best.min(points[i].0);
            keep
        })
        .collect()
}

/// The families' colours, in order of first appearance.
const FAMILIES: [Rgb; 6] = [
    [31, 90, 180],
    [0, 150, 150],
    [220, 110, 20],
    [200, 30, 60],
    [120, 60, 160],
    [110, 110, 110],
];

/// The shaded band's colour and opacity.
const BAND: Rgb = [120, 160, 120];
const BAND_ALPHA: f64 = 0.18;

/// The frontiers' colours, by engine in order of first appearance.
const FRONTIERS: [Rgb; 2] = [[20, 40, 90], [150, 20, 40]];

impl WorkPrecision {
    /// The families and engines, in order of first appearance.
    fn names(&self) -> (Vec<&str>, Vec<&str>) {
        let (mut families, mut engines) = (Vec::new(), Vec::new());
        for p in self.panels.iter().flat_map(|p| &p.points) {
            if !families.contains(&p.family.as_str()) {
                families.push(&p.family);
            }
            if !engines.contains(&p.engine.as_str()) {
                engines.push(&p.engine);
            }
        }
        (families, engines)
    }

    fn entries(&self) -> Vec<Entry> {
        let (families, engines) = self.names();
        let mut e: Vec<Entry> = families
            .iter()
            .enumerate()
            .map(|(i, f)| Entry::new(*f, Swatch::Dot(FAMILIES[i % FAMILIES.len()])))
            .collect();
        if let Some((_, _, label)) = &self.band {
            e.push(Entry::new(label.as_str(), Swatch::Band(BAND, BAND_ALPHA)));
        }
        for (i, engine) in engines.iter().enumerate() {
            let c = FRONTIERS[i % FRONTIERS.len()];
            let swatch = if i == 0 {
                Swatch::Line(c)
            } else {
                Swatch::Dashed(c)
            };
            e.push(Entry::new(format!("{engine}'s Pareto frontier"), swatch));
        }
        e
    }
}

/// log10 of the panel's finite, positive errors and costs, padded.
fn ranges(panel: &WorkPanel) -> (Range, Range) {
    let logs = |f: fn(&WorkPoint) -> f64| {
        Range::of(
            panel
                .points
                .iter()
                .map(f)
                .filter(|v| *v > 0.0)
                .map(f64::log10),
        )
    };
    (logs(|p| p.error), logs(|p| p.cost))
}

/// A tick at `log10(v)` labelled as `v` (`3e-4`).
fn power(v: &f64) -> String {
    format!("{:.0e}", 10f64.powf(*v))
}

/// A point's radius, px.
const MARKER: i32 = 5;

/// A box of pixels, `[left, top, right, bottom]`.
type PixelBox = [i32; 4];

/// The pixels two boxes share.
fn overlap(a: PixelBox, b: PixelBox) -> i64 {
    let w = (a[2].min(b[2]) - a[0].max(b[0])).max(0);
    let h = (a[3].min(b[3]) - a[1].max(b[1])).max(0);
    i64::from(w) * i64::from(h)
}

/// Where the labels of the points at `at` (px) go, as the offset of each label's box (`sizes[i]`
/// px) from its point: each in turn takes the first place free of the labels placed before it,
/// of every point (`marker` px about it) and of the outside of `inside`: at `right` (where a
/// label goes when nothing is near), level with it on the left of the point, one label higher
/// or lower on the right, then on the left, then over or under the point; where none is free,
/// the one that overlaps least.
fn place_labels(
    at: &[(i32, i32)],
    sizes: &[(i32, i32)],
    right: (i32, i32),
    marker: i32,
    inside: PixelBox,
) -> Vec<(i32, i32)> {
    let markers: Vec<PixelBox> = at
        .iter()
        .map(|&(x, y)| [x - marker, y - marker, x + marker, y + marker])
        .collect();
    let mut placed: Vec<PixelBox> = Vec::new();
    let mut offsets = Vec::new();
    for (&(x, y), &(w, h)) in at.iter().zip(sizes) {
        let (r, dy) = right;
        let l = -r - w;
        let candidates = [
            (r, dy),
            (l, dy),
            (r, dy - h),
            (r, dy + h),
            (l, dy - h),
            (l, dy + h),
            (-w / 2, -marker - h),
            (-w / 2, marker),
        ];
        let cost = |&(dx, dy): &(i32, i32)| {
            let b = [x + dx, y + dy, x + dx + w, y + dy + h];
            let outside = i64::from(w) * i64::from(h) - overlap(b, inside);
            outside
                + placed
                    .iter()
                    .chain(&markers)
                    .map(|&o| overlap(b, o))
                    .sum::<i64>()
        };
        let (dx, dy) = candidates
            .iter()
            .copied()
            .min_by_key(cost)
            .unwrap_or(candidates[0]);
        placed.push([x + dx, y + dy, x + dx + w, y + dy + h]);
        offsets.push((dx, dy));
    }
    offsets
}

impl Figure for WorkPrecision {
    fn size(&self) -> (u32, u32) {
        (1100 * self.panels.len().max(1) as u32 + 420, 1000)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.panels.iter().map(ranges).collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        let entries = self.entries();
        let (plots, side) = legend::split(&root, &entries, layers);
        legend::draw_placed(&side, &entries, (2.0 * layers.text.small) as i32, layers)?;
        let (families, engines) = self.names();
        let cells = plots.split_evenly((1, self.panels.len().max(1)));
        for (panel, area) in self.panels.iter().zip(&cells) {
            let (x, y) = ranges(panel);
            let area = area.titled(&panel.caption, (FONT, layers.text.label))?;
            let mut c = chart_with(
                &area,
                "",
                (&x, "max |psi error| against the reference [rad]"),
                (&y, "CPU time [s per simulated s]"),
                &layers.text,
                TickLabels {
                    x: Some(&power),
                    y: Some(&power),
                },
            )?;
            if !layers.data {
                continue;
            }
            if let Some((lo, hi, _)) = &self.band {
                let (lo, hi) = (lo.log10().max(x.lo), hi.log10().min(x.hi));
                if lo < hi {
                    c.draw_series([Rectangle::new(
                        [(lo, y.lo), (hi, y.hi)],
                        rgb(BAND).mix(BAND_ALPHA).filled(),
                    )])?;
                }
            }
            let log = |p: &WorkPoint| (p.error.log10(), p.cost.log10());
            for (i, engine) in engines.iter().enumerate() {
                let points: Vec<&WorkPoint> = panel
                    .points
                    .iter()
                    .filter(|p| p.engine == *engine)
                    .collect();
                let pairs: Vec<(f64, f64)> = points.iter().map(|p| (p.error, p.cost)).collect();
                let line: Vec<(f64, f64)> =
                    pareto(&pairs).into_iter().map(|k| log(points[k])).collect();
                let style = rgb(FRONTIERS[i % FRONTIERS.len()]).stroke_width(3);
                if i == 0 {
                    c.draw_series(LineSeries::new(line, style))?;
                } else {
                    c.draw_series(DashedLineSeries::new(line, 10, 6, style))?;
                }
            }
            let font = (FONT, layers.text.small).into_font().color(&BLACK);
            let em = super::Text::em(layers.text.small);
            let shown: Vec<&WorkPoint> = panel
                .points
                .iter()
                .filter(|p| p.error > 0.0 && p.cost > 0.0)
                .collect();
            // A label's box is its ink: a digit's, as this font draws it, from 0.15 em above
            // the text's anchor to 0.65 em below (measured); labels are digits and units.
            let (lift, ink) = ((0.15 * em) as i32, (0.8 * em) as i32);
            let gap = (0.5 * em) as i32;
            let mut at = Vec::new();
            let mut sizes = Vec::new();
            for p in &shown {
                let k = families.iter().position(|f| *f == p.family).unwrap_or(0);
                let colour = rgb(FAMILIES[k % FAMILIES.len()]);
                c.draw_series([Circle::new(log(p), MARKER, colour.filled())])?;
                at.push(c.backend_coord(&log(p)));
                let (w, _) = area.estimate_text_size(&p.label, &font)?;
                sizes.push((w as i32, ink));
            }
            let (xs, ys) = c.plotting_area().get_pixel_range();
            let inside = [xs.start, ys.start, xs.end, ys.end];
            let right = (gap, -gap - lift);
            let offsets = place_labels(&at, &sizes, right, MARKER + 1, inside);
            for (p, (dx, dy)) in shown.iter().zip(offsets) {
                c.draw_series([EmptyElement::at(log(p))
                    + plotters::element::Text::new(
                        p.label.clone(),
                        (dx, dy + lift),
                        font.clone(),
                    )])?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_frontier_keeps_what_nothing_beats() {
        // (error, cost): 1 is beaten by 0 (cheaper and more accurate), 4 is not finite.
        let points = [
            (1e-3, 1.0),
            (2e-3, 2.0),
            (1e-5, 3.0),
            (1e-5, 2.5),
            (f64::NAN, 0.1),
        ];
        assert_eq!(pareto(&points), vec![0, 3]);
    }

    #[test]
    fn labels_of_coinciding_points_do_not_overlap() {
        // Two points 3 px apart (MuJoCo's Euler and implicitfast at one step), a third alone,
        // and one at the right edge: the lone label stays right of its point, the second of
        // the pair goes left of its own, the edge's goes left.
        let at = [(100, 100), (100, 97), (300, 100), (395, 200)];
        let sizes = [(40, 16); 4];
        let offsets = place_labels(&at, &sizes, (8, -8), 6, [0, 0, 400, 300]);
        assert_eq!(offsets, [(8, -8), (-48, -8), (8, -8), (-48, -8)]);
        let boxes: Vec<PixelBox> = at
            .iter()
            .zip(&offsets)
            .map(|(&(x, y), &(dx, dy))| [x + dx, y + dy, x + dx + 40, y + dy + 16])
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            for b in &boxes[i + 1..] {
                assert_eq!(overlap(*a, *b), 0, "{a:?} {b:?}");
            }
            for &(x, y) in &at {
                assert_eq!(
                    overlap(*a, [x - 6, y - 6, x + 6, y + 6]),
                    0,
                    "{a:?} ({x}, {y})"
                );
            }
        }
    }
}
