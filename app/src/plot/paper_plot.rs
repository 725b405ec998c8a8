//! The papers' figures laid out as published (the same panels and axes), each from the run of
//! the scene that reproduces it (`[output] figure`), and named after it (`arai_fig8.png`).

use super::run_info::{RunInfo, vibration_portrait};
use super::series::Line;
use super::{
    AmplitudeSchedule, DrawError, FONT, Figure, Layers, PhasePortrait, Range, StickDiagram,
    TimeSeries,
};
use crate::record::Trace;
use crate::scene::PaperFigure;
use plotters::coord::Shift;
use plotters::prelude::*;

/// One panel of a paper figure, with its sub-caption.
#[derive(Clone, Debug)]
pub(crate) enum Cell {
    Series(String, TimeSeries),
    Stick(StickDiagram),
    Phase(String, PhasePortrait),
    Schedule(String, AmplitudeSchedule),
}

/// A paper figure drawn from a run: its panels on a grid of `columns`.
#[derive(Clone, Debug)]
pub struct PaperPlot {
    pub(crate) title: String,
    pub(crate) cells: Vec<Cell>,
    pub(crate) columns: usize,
    pub(crate) size: (u32, u32),
}

/// Joint 2 and joint 1 in Hong's symbols.
const THETA2: &str = "theta2 = psi [rad]";
const THETA1: &str = "theta1 = phi [rad]";

impl PaperPlot {
    /// `figure` from the run `trace` of the scene `info` describes.
    pub(crate) fn new(figure: PaperFigure, info: &RunInfo, trace: &Trace) -> PaperPlot {
        use PaperFigure::*;
        let title = format!("{} ({})", figure.caption(), info.title);
        let series = || TimeSeries::from_trace("", trace, &info.marks, info.window);
        let only = |mut s: TimeSeries, panel: &str, curves: &[&str], y_label: &str| {
            s = s.keep(&[panel]);
            for p in &mut s.panels {
                p.curves.retain(|c| curves.contains(&c.label.as_str()));
                if !y_label.is_empty() {
                    p.y_label = y_label.to_string();
                }
            }
            s
        };
        let (cells, columns, size) = match figure {
            AraiFig6a | AraiFig6b => {
                let s = only(series(), "psi [rad]", &["psi", "psi_d"], "");
                (vec![Cell::Series(String::new(), s)], 1, (1200, 560))
            }
            AraiFig7 => {
                let mut b = only(series(), "psi [rad]", &["psi_d"], "psi_d [rad]");
                for c in b.panels.iter_mut().flat_map(|p| &mut p.curves) {
                    c.line = Line::Solid;
                }
                (
                    vec![
                        Cell::Series(
                            "(a) result".into(),
                            only(series(), "psi [rad]", &["psi"], ""),
                        ),
                        Cell::Series("(b) desired trajectory".into(), b),
                    ],
                    1,
                    (1200, 900),
                )
            }
            AraiFig8 => {
                let target = match info.marks.target {
                    [Some(phi), Some(psi)] => Some((phi, psi)),
                    _ => None,
                };
                let stick = StickDiagram::from_trace(
                    "",
                    info.lengths,
                    info.down,
                    trace,
                    info.window,
                    target,
                );
                (vec![Cell::Stick(stick)], 1, (1060, 800))
            }
            HongFig2 | HongFig4 | HongFig9 => {
                let (full, averaged) = phase_pair(info, trace);
                (
                    vec![
                        Cell::Phase("(a) full system".into(), full),
                        Cell::Phase("(b) averaged system".into(), averaged),
                    ],
                    2,
                    (1800, 760),
                )
            }
            HongFig7 | HongFig8 | HongFig11 => {
                let a = only(series(), "psi [rad]", &["psi"], THETA2);
                let b = only(series(), "phi [rad]", &["phi"], THETA1);
                (
                    vec![
                        Cell::Series("(a) position of joint 2".into(), a),
                        Cell::Series("(b) motion of joint 1: the control input".into(), b),
                    ],
                    1,
                    (1200, 900),
                )
            }
            HongFig10 => {
                let mut cells = Vec::new();
                let (mut portrait, _) = phase_pair(info, trace);
                portrait.averaged.clear();
                portrait.target = info.phase_target;
                cells.push(Cell::Phase("(b) trajectory to the target".into(), portrait));
                if let (Some(alpha), ks) = (trace.channel("alpha"), info.window.samples(trace)) {
                    cells.push(Cell::Schedule(
                        "(c) input amplitudes".into(),
                        AmplitudeSchedule {
                            title: String::new(),
                            alpha: ks.map(|k| (trace.time(k), alpha[k])).collect(),
                            omega: Vec::new(),
                        },
                    ));
                }
                (cells, 2, (1800, 760))
            }
        };
        PaperPlot {
            title,
            cells,
            columns,
            size,
        }
    }
}

/// Joint 2's motion (with its once-per-period samples) and the averaged system's `(y1, y2)`,
/// on the same axes.
fn phase_pair(info: &RunInfo, trace: &Trace) -> (PhasePortrait, PhasePortrait) {
    let mut full = vibration_portrait(info, trace);
    let mut averaged = PhasePortrait {
        title: String::new(),
        x_label: "y1 [rad]".into(),
        y_label: "y2 [rad/s]".into(),
        ..Default::default()
    };
    // The averaged system's state, when the controller integrates it; else the orbits H(33).
    let known = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    if let (Some(y1), Some(y2)) = (trace.channel("y1"), trace.channel("y2")) {
        let ks = info.window.samples(trace);
        averaged.averaged = vec![ks.map(|k| (y1[k], y2[k])).filter(known).collect::<Vec<_>>()];
    } else {
        averaged.averaged = std::mem::take(&mut full.averaged);
    }
    full.averaged.clear();
    full.x_label = THETA2.into();
    full.y_label = "theta2' [rad/s]".into();
    // Both panels on the full motion's axes, as the paper compares them.
    averaged.axes = Some(full.axes.unwrap_or_else(|| full.data_ranges()));
    (full, averaged)
}

impl Figure for PaperPlot {
    fn size(&self) -> (u32, u32) {
        self.size
    }

    fn print_ems(&self, wide: f64) -> f64 {
        let columns = super::columns_for(self.columns, wide);
        let cell = wide / columns as f64;
        let caption = |c: &str| {
            if c.is_empty() {
                0.0
            } else {
                super::CAPTION_EMS
            }
        };
        let cells: Vec<f64> = self
            .cells
            .iter()
            .map(|c| match c {
                Cell::Series(c, s) => caption(c) + s.panels_ems(cell),
                Cell::Stick(s) => s.panel_ems(cell),
                Cell::Phase(c, p) => caption(c) + p.panel_ems(cell),
                Cell::Schedule(c, s) => {
                    caption(c) + s.panels().len() as f64 * super::PRINT_PANEL_EMS
                }
            })
            .collect();
        super::PRINT_TITLE_EMS + super::rows_ems(&cells, columns)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.cells
            .iter()
            .flat_map(|c| match c {
                Cell::Series(_, s) => s.panels(),
                Cell::Stick(s) => s.panels(),
                Cell::Phase(_, p) => p.panels(),
                Cell::Schedule(_, s) => s.panels(),
            })
            .collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        let wide = f64::from(root.dim_in_pixel().0) / super::Text::em(layers.text.small);
        let columns = if layers.print {
            super::columns_for(self.columns, wide)
        } else {
            self.columns.max(1)
        };
        let rows = self.cells.len().div_ceil(columns);
        let areas = root.split_evenly((rows, columns));
        for (cell, area) in self.cells.iter().zip(&areas) {
            let sub = |caption: &str| -> Result<DrawingArea<DB, Shift>, DrawError> {
                if caption.is_empty() {
                    Ok(area.clone())
                } else {
                    Ok(area.titled(caption, (FONT, layers.text.label))?)
                }
            };
            match cell {
                Cell::Series(c, s) => s.draw_panels(&sub(c)?, layers)?,
                Cell::Stick(s) => s.draw_panel(area, layers)?,
                Cell::Phase(c, p) => p.draw_panel(&sub(c)?, layers)?,
                Cell::Schedule(c, s) => s.draw_panels(&sub(c)?, layers)?,
            }
        }
        Ok(())
    }
}
