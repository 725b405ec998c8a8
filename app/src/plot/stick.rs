//! The stick diagram of Arai's Fig. 8: the arm superimposed at fixed intervals, the passive link
//! drawn in the brake's colour (green while free, red while held).

use super::{DrawError, FONT, Figure, Range, chart, rgb};
use crate::kinematics::joints;
use crate::record::Trace;
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One drawn pose.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StickPose {
    pub t: f64,
    pub phi: f64,
    pub psi: f64,
    pub brake: crate::brake::BrakeState,
}

#[derive(Clone, Debug)]
pub struct StickDiagram {
    pub title: String,
    /// Link lengths `[L, l2_total]`, m.
    pub lengths: [f64; 2],
    pub poses: Vec<StickPose>,
}

/// Indices of the samples every `interval` seconds from the first, and the last one.
pub fn sample_every(trace: &Trace, interval: f64) -> Vec<usize> {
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

impl StickDiagram {
    /// The true pose every `interval` seconds, plus the last one.
    pub fn from_trace(
        title: &str,
        lengths: [f64; 2],
        trace: &Trace,
        interval: f64,
    ) -> StickDiagram {
        let poses = sample_every(trace, interval)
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
        }
    }

    fn ranges(&self) -> (Range, Range) {
        let pts: Vec<(f64, f64)> = self
            .poses
            .iter()
            .flat_map(|p| joints(self.lengths, p.phi, p.psi))
            .collect();
        Range::of(pts.iter().map(|p| p.0)).equalize(Range::of(pts.iter().map(|p| p.1)))
    }
}

impl Figure for StickDiagram {
    fn size(&self) -> (u32, u32) {
        // Equal pixel scales: the y label area is 26 px wider than the x one, the caption ~30 px.
        (726, 730)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        vec![self.ranges()]
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&rgb(style::BACKGROUND))?;
        let (x, y) = self.ranges();
        let mut c = chart(root, &self.title, &x, &y)?;
        c.configure_mesh()
            .x_desc("x [m]")
            .y_desc("y [m]")
            .light_line_style(WHITE)
            .draw()?;
        let last = self.poses.len().saturating_sub(1);
        for (i, p) in self.poses.iter().enumerate() {
            let [base, elbow, end] = joints(self.lengths, p.phi, p.psi);
            let emphasis = i == 0 || i == last;
            let (w, alpha) = if emphasis { (3, 1.0) } else { (1, 0.55) };
            c.draw_series(std::iter::once(PathElement::new(
                vec![base, elbow],
                rgb(style::LINK1).mix(alpha).stroke_width(w),
            )))?;
            c.draw_series(std::iter::once(PathElement::new(
                vec![elbow, end],
                rgb(style::brake(p.brake)).mix(alpha).stroke_width(w),
            )))?;
            c.draw_series(std::iter::once(Circle::new(
                end,
                2,
                rgb(style::JOINT).filled(),
            )))?;
        }
        c.draw_series(std::iter::once(Circle::new(
            (0.0, 0.0),
            5,
            rgb(style::JOINT).filled(),
        )))?;
        if let (Some(first), Some(last)) = (self.poses.first(), self.poses.last()) {
            let note = format!(
                "{} poses, t = {:.2}..{:.2} s; link 2 green: brake released, red: held",
                self.poses.len(),
                first.t,
                last.t
            );
            root.draw_text(&note, &(FONT, 13).into_text_style(root), (70, 36))?;
        }
        Ok(())
    }
}
