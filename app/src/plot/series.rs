//! Time series of a run in the style of Arai's Figs. 6-8: `psi` and `psi_d`, `phi`, and the
//! joint-1 torque, one panel each over a shared time axis, with the brake's engaged periods
//! shaded (grey holding, magenta slipping).

use super::{DrawError, FONT, Figure, Range, chart, decimate, rgb};
use crate::record::Trace;
use crate::style::{self, Rgb};
use plotters::coord::Shift;
use plotters::prelude::*;

/// Points per curve kept for drawing (extremes preserved).
const MAX_POINTS: usize = 2000;

/// One curve of a panel.
#[derive(Clone, Debug)]
pub struct Curve {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    pub color: Rgb,
    pub dashed: bool,
}

/// One panel: its y-axis label and curves.
#[derive(Clone, Debug)]
pub struct Panel {
    pub y_label: String,
    pub curves: Vec<Curve>,
}

/// An interval during which the brake was engaged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    pub t0: f64,
    pub t1: f64,
    pub slipping: bool,
}

#[derive(Clone, Debug)]
pub struct TimeSeries {
    pub title: String,
    pub t: Range,
    pub panels: Vec<Panel>,
    pub brake: Vec<Span>,
}

impl TimeSeries {
    /// The run's `psi` (with the `psi_d` channel when the controller records one), `phi` (with
    /// `phi_d`) and applied torque (with the commanded one when the limit cut it).
    pub fn from_trace(title: &str, trace: &Trace) -> TimeSeries {
        let n = trace.samples.len();
        let t: Vec<f64> = (0..n).map(|k| trace.time(k)).collect();
        let column = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            (0..n).map(|k| (t[k], f(k))).collect()
        };
        let channel = |name: &str| {
            trace
                .channel(name)
                .map(|v| t.iter().copied().zip(v).collect::<Vec<_>>())
        };
        let curve = |label: &str, points, color, dashed| Curve {
            label: label.into(),
            points,
            color,
            dashed,
        };

        let mut psi = vec![curve(
            "psi",
            column(&|k| trace.samples[k].truth.psi),
            style::PSI,
            false,
        )];
        if let Some(p) = channel("psi_d") {
            psi.push(curve("psi_d", p, style::PSI_D, true));
        }
        let mut phi = vec![curve(
            "phi",
            column(&|k| trace.samples[k].truth.phi),
            style::PHI,
            false,
        )];
        if let Some(p) = channel("phi_d") {
            phi.push(curve("phi_d", p, style::PSI_D, true));
        }
        let mut torque = vec![curve(
            "tau",
            column(&|k| trace.samples[k].tau),
            style::TORQUE,
            false,
        )];
        if trace.samples.iter().any(|s| s.tau_cmd != s.tau) {
            torque.push(curve(
                "tau_cmd",
                column(&|k| trace.samples[k].tau_cmd),
                style::PSI_D,
                true,
            ));
        }
        TimeSeries {
            title: format!("{title} (shaded: brake engaged, magenta while slipping)"),
            t: Range::exact(
                t.first().copied().unwrap_or(0.0),
                t.last().copied().unwrap_or(1.0),
            ),
            panels: vec![
                Panel {
                    y_label: "psi [rad]".into(),
                    curves: psi,
                },
                Panel {
                    y_label: "phi [rad]".into(),
                    curves: phi,
                },
                Panel {
                    y_label: "torque [N m]".into(),
                    curves: torque,
                },
            ],
            brake: brake_spans(trace),
        }
    }

    fn y_range(panel: &Panel) -> Range {
        Range::of(
            panel
                .curves
                .iter()
                .flat_map(|c| c.points.iter().map(|p| p.1)),
        )
    }
}

/// The engaged intervals, each sample covering one control period from its time.
pub fn brake_spans(trace: &Trace) -> Vec<Span> {
    let mut spans: Vec<Span> = Vec::new();
    for (k, s) in trace.samples.iter().enumerate() {
        if !s.brake.is_engaged() {
            continue;
        }
        let (t0, t1) = (trace.time(k), trace.time(k) + trace.control_period);
        let slipping = s.brake == crate::brake::BrakeState::Slipping;
        match spans.last_mut() {
            Some(last) if last.slipping == slipping && (last.t1 - t0).abs() < 1e-9 => last.t1 = t1,
            _ => spans.push(Span { t0, t1, slipping }),
        }
    }
    spans
}

impl Figure for TimeSeries {
    fn size(&self) -> (u32, u32) {
        (900, 260 * self.panels.len() as u32 + 40)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.panels
            .iter()
            .map(|p| (self.t, Self::y_range(p)))
            .collect()
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawError> {
        root.fill(&rgb(style::BACKGROUND))?;
        let root = root.titled(&self.title, (FONT, 22))?;
        let areas = root.split_evenly((self.panels.len(), 1));
        for (panel, area) in self.panels.iter().zip(&areas) {
            let y = Self::y_range(panel);
            let mut c = chart(area, "", &self.t, &y)?;
            c.configure_mesh()
                .x_desc("t [s]")
                .y_desc(panel.y_label.as_str())
                .light_line_style(WHITE)
                .draw()?;
            c.draw_series(self.brake.iter().map(|s| {
                let color = if s.slipping {
                    rgb(style::brake(crate::brake::BrakeState::Slipping))
                } else {
                    BLACK
                };
                Rectangle::new([(s.t0, y.lo), (s.t1, y.hi)], color.mix(0.12).filled())
            }))?;
            for curve in &panel.curves {
                let color = rgb(curve.color);
                let pts = decimate(&curve.points, MAX_POINTS);
                let style = color.stroke_width(2);
                let series = if curve.dashed {
                    c.draw_series(DashedLineSeries::new(pts, 6, 4, style))?
                } else {
                    c.draw_series(LineSeries::new(pts, style))?
                };
                series.label(curve.label.as_str()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font((FONT, 14))
                .draw()?;
        }
        Ok(())
    }
}
