//! The stick diagram of Arai's Fig. 8: the arm superimposed over a move, at adaptive spacing
//! (a new pose once the arm has moved visibly, and at every brake command), links in their
//! colours and the elbow in the brake's state, the target arm dashed.

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, Window, chart, plot_dims, rgb};
use crate::brake::BrakeState;
use crate::kinematics::joints;
use crate::record::Trace;
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The most poses a diagram shows (Arai's Fig. 8 has about twenty).
pub(crate) const MAX_POSES: usize = 30;

/// The reach circle's colour: light, behind the arm.
const REACH: style::Rgb = [170, 170, 170];

/// One drawn pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct StickPose {
    pub(crate) t: f64,
    pub(crate) phi: f64,
    pub(crate) psi: f64,
    pub(crate) brake: BrakeState,
}

/// The arm drawn at instants of a run.
#[derive(Clone, Debug)]
pub struct StickDiagram {
    pub(crate) title: String,
    /// Link lengths `[L, l2_total]`, m.
    pub(crate) lengths: [f64; 2],
    pub(crate) poses: Vec<StickPose>,
    /// The target `(phi, psi)`, drawn dashed.
    pub(crate) target: Option<(f64, f64)>,
    /// How far the plane turns in the picture, rad: `-pi/2 - down` (`[plant] down`), so that
    /// gravity points to the bottom; 0 for the default `down`.
    pub(crate) turn: f64,
}

/// Indices of the samples every `interval` seconds from the first, and the last one.
pub(crate) fn sample_every(trace: &Trace, interval: f64) -> Vec<usize> {
    let n = trace.samples.len();
    if n == 0 {
        return Vec::new();
    }
    let every = ((interval / trace.control_period).round() as usize).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(every).collect();
    if !(n - 1).is_multiple_of(every) {
        idx.push(n - 1);
    }
    idx
}

/// The samples of `ks` a readable diagram draws: the first, the last, each brake command
/// change, and a pose whenever the elbow or the end point has moved `spacing` from the last
/// drawn pose. `spacing` starts at a twelfth of the reach and doubles until at most
/// `MAX_POSES` remain, so a long run in place gives few poses and a fast move many.
pub(crate) fn adaptive_poses(
    trace: &Trace,
    lengths: [f64; 2],
    ks: std::ops::Range<usize>,
) -> Vec<usize> {
    if ks.is_empty() {
        return Vec::new();
    }
    let s = &trace.samples;
    let at = |k: usize| joints(lengths, s[k].truth.phi, s[k].truth.psi);
    let moved = |a: [(f64, f64); 3], b: [(f64, f64); 3]| {
        (1..3)
            .map(|i| (a[i].0 - b[i].0).hypot(a[i].1 - b[i].1))
            .fold(0.0, f64::max)
    };
    let mut spacing = (lengths[0] + lengths[1]) / 12.0;
    loop {
        let mut out = vec![ks.start];
        let mut last = at(ks.start);
        for k in ks.start + 1..ks.end {
            let switch = s[k].brake_cmd != s[k - 1].brake_cmd;
            let here = at(k);
            if switch || moved(here, last) >= spacing || k + 1 == ks.end {
                out.push(k);
                last = here;
            }
        }
        if out.len() <= MAX_POSES || spacing > 4.0 * (lengths[0] + lengths[1]) {
            return out;
        }
        spacing *= 2.0;
    }
}

/// `p` turned by `a` about the base (`p` itself, untouched, for `a = 0`).
fn turned(p: (f64, f64), a: f64) -> (f64, f64) {
    if a == 0.0 {
        return p;
    }
    let (s, c) = a.sin_cos();
    (c * p.0 - s * p.1, s * p.0 + c * p.1)
}

/// `x` and `y` widened (one of them, about its centre) so that their spans have the ratio of a
/// plotting area `w` x `h` pixels: equal scales on both axes.
fn fit_aspect(x: Range, y: Range, w: f64, h: f64) -> (Range, Range) {
    let grow = |r: Range, span: f64| {
        let c = 0.5 * (r.lo + r.hi);
        Range::exact(c - 0.5 * span, c + 0.5 * span)
    };
    let (sx, sy) = (x.hi - x.lo, y.hi - y.lo);
    if sx * h >= sy * w {
        (x, grow(y, sx * h / w))
    } else {
        (grow(x, sy * w / h), y)
    }
}

impl StickDiagram {
    /// The true poses `adaptive_poses` picks in `window`, the plane turned so that `down`
    /// (rad, as `phi`) points to the bottom.
    pub(crate) fn from_trace(
        title: &str,
        lengths: [f64; 2],
        down: f64,
        trace: &Trace,
        window: Window,
        target: Option<(f64, f64)>,
    ) -> StickDiagram {
        let poses = adaptive_poses(trace, lengths, window.samples(trace))
            .into_iter()
            .map(|k| {
                let s = &trace.samples[k];
                StickPose {
                    t: trace.time(k),
                    phi: s.truth.phi,
                    psi: s.truth.psi,
                    brake: s.brake,
                }
            })
            .collect();
        StickDiagram {
            title: title.to_string(),
            lengths,
            poses,
            target,
            turn: -std::f64::consts::FRAC_PI_2 - down,
        }
    }

    /// The arm's reach, `L + l2`, m.
    fn reach(&self) -> f64 {
        self.lengths[0] + self.lengths[1]
    }

    /// The axes: the disc the arm can reach, about the base (padded), the same for every run
    /// of an arm.
    fn frame(&self) -> (Range, Range) {
        let r = self.reach();
        (Range::of([-r, r]), Range::of([-r, r]))
    }

    fn entries(&self) -> Vec<Entry> {
        let mut e = vec![
            Entry::new("link 1", Swatch::Line(style::LINK1)),
            Entry::new("link 2", Swatch::Line(style::LINK2)),
            Entry::new("reach", Swatch::Dotted(REACH)),
        ];
        for (states, label) in [
            (&[BrakeState::Released][..], "elbow: released"),
            (
                &[BrakeState::Engaging, BrakeState::Releasing][..],
                "elbow: lag running",
            ),
            (&[BrakeState::Holding][..], "elbow: held"),
            (&[BrakeState::Slipping][..], "elbow: slipping"),
        ] {
            if self.poses.iter().any(|p| states.contains(&p.brake)) {
                e.push(Entry::new(label, Swatch::Dot(style::brake(states[0]))));
            }
        }
        if self.target.is_some() {
            e.push(Entry::new("target", Swatch::Dashed(style::MARK)));
        }
        if let (Some(a), Some(b)) = (self.poses.first(), self.poses.last()) {
            e.push(Entry::new(
                format!("{} poses", self.poses.len()),
                Swatch::None,
            ));
            e.push(Entry::new(
                format!("t = {:.2}..{:.2} s", a.t, b.t),
                Swatch::None,
            ));
        }
        e
    }

    /// Draws the diagram into `area` (no title, no background).
    pub(crate) fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let entries = self.entries();
        let (plot, side) = legend::split(area, &entries, layers);
        // Equal scales: the ranges are widened to the plotting area's aspect.
        let (px, py) = plot_dims(&plot, &layers.text)?;
        let (x, y) = self.frame();
        let (x, y) = fit_aspect(x, y, f64::from(px), f64::from(py));
        let mut c = chart(&plot, "", (&x, "x [m]"), (&y, "y [m]"), &layers.text)?;
        legend::draw_placed(&side, &entries, (0.6 * layers.text.small) as i32, layers)?;
        if !layers.data {
            return Ok(());
        }
        let n = 360;
        c.draw_series(DottedLineSeries::new(
            (0..=n).map(|i| {
                let a = std::f64::consts::TAU * f64::from(i) / f64::from(n);
                (self.reach() * a.cos(), self.reach() * a.sin())
            }),
            0,
            4,
            |p| Circle::new(p, 1, rgb(REACH).filled()),
        ))?;
        let at = |phi, psi| joints(self.lengths, phi, psi).map(|p| turned(p, self.turn));
        if let Some((phi, psi)) = self.target {
            let [b, e, p] = at(phi, psi);
            c.draw_series(DashedLineSeries::new(
                [b, e, p],
                8,
                5,
                rgb(style::MARK).stroke_width(2),
            ))?;
        }
        let last = self.poses.len().saturating_sub(1);
        for (i, p) in self.poses.iter().enumerate() {
            let [base, elbow, end] = at(p.phi, p.psi);
            let emphasis = i == 0 || i == last;
            let (w, alpha) = if emphasis { (4, 1.0) } else { (2, 0.6) };
            c.draw_series(std::iter::once(PathElement::new(
                vec![base, elbow],
                rgb(style::LINK1).mix(alpha).stroke_width(w),
            )))?;
            c.draw_series(std::iter::once(PathElement::new(
                vec![elbow, end],
                rgb(style::LINK2).mix(alpha).stroke_width(w),
            )))?;
            c.draw_series(std::iter::once(Circle::new(
                elbow,
                if emphasis { 6 } else { 4 },
                rgb(style::brake(p.brake)).filled(),
            )))?;
        }
        c.draw_series(std::iter::once(Circle::new(
            (0.0, 0.0),
            7,
            rgb(style::JOINT).filled(),
        )))?;
        Ok(())
    }
}

impl Figure for StickDiagram {
    fn size(&self) -> (u32, u32) {
        (1060, 800)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        vec![self.frame()]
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

impl StickDiagram {
    /// Laid out for print `wide` ems wide, the ems of [`StickDiagram::draw_panel`]: a square
    /// plot (no taller than the screen's figure) and its legend.
    pub(crate) fn panel_ems(&self, wide: f64) -> f64 {
        let (side, below) = legend::side_and_below_ems(&self.entries(), wide);
        let square = wide - side - super::AXES_WIDE_EMS + super::AXES_TALL_EMS + below;
        let screen = super::narrowed_ems(self.size(), f64::INFINITY) - super::PRINT_TITLE_EMS;
        square.min(screen)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plane_turns_so_that_down_is_at_the_bottom() {
        let diagram = |down: f64| {
            StickDiagram::from_trace(
                "t",
                [0.2, 0.3],
                down,
                &Trace::default(),
                Window::default(),
                None,
            )
        };
        // The default down (the screen's): no turn, the points untouched.
        let screen = diagram(-std::f64::consts::FRAC_PI_2);
        assert_eq!(screen.turn, 0.0);
        assert_eq!(turned((0.2, 0.1), screen.turn), (0.2, 0.1));
        // down = 0: the hanging arm (phi = 0, along +x) drawn pointing down, the upright one up.
        let hanging = diagram(0.0);
        let [_, elbow, end] = joints([0.2, 0.3], 0.0, 0.0).map(|p| turned(p, hanging.turn));
        assert!(
            elbow.0.abs() < 1e-15 && (elbow.1 + 0.2).abs() < 1e-15,
            "{elbow:?}"
        );
        assert!(
            end.0.abs() < 1e-15 && (end.1 + 0.5).abs() < 1e-15,
            "{end:?}"
        );
        let [_, _, top] =
            joints([0.2, 0.3], std::f64::consts::PI, 0.0).map(|p| turned(p, hanging.turn));
        assert!(
            top.0.abs() < 1e-15 && (top.1 - 0.5).abs() < 1e-15,
            "{top:?}"
        );
    }
}
