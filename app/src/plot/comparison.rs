//! Runs of the same move side by side on one time axis, one column per run: each run's torque,
//! joints and brake (the panels, brake spans, switches and arrival of [`TimeSeries`]), e.g.
//! Arai's Fig. 8 move by the published scheme and by the minimum-time plan
//! (`arai_fig8_min_time.png`).

use super::run_info::RunInfo;
use super::{DrawError, FONT, Figure, Layers, Range, TimeSeries, Window};
use crate::experiment::RunResult;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The panels each column shows, by y label, top to bottom.
const PANELS: [&str; 3] = ["torque [N m]", "phi [rad]", "psi [rad]"];

/// Runs of the same move side by side, one column per run: torque, phi and psi over time.
#[derive(Clone, Debug)]
pub struct Comparison {
    pub(crate) title: String,
    /// Each run's caption and time series.
    pub(crate) runs: Vec<(String, TimeSeries)>,
}

impl Comparison {
    /// `runs` (caption, result) on the time axis of the longest.
    pub fn new(title: &str, runs: &[(&str, &RunResult)]) -> Comparison {
        let mut series: Vec<(String, TimeSeries)> = runs
            .iter()
            .map(|(caption, r)| {
                let info = RunInfo::of_run(r, Window::default());
                let s = TimeSeries::from_trace("", &r.trace, &info.marks, info.window);
                (caption.to_string(), s.keep(&PANELS))
            })
            .collect();
        let t = Range {
            lo: series
                .iter()
                .map(|(_, s)| s.t.lo)
                .fold(f64::INFINITY, f64::min),
            hi: series
                .iter()
                .map(|(_, s)| s.t.hi)
                .fold(f64::NEG_INFINITY, f64::max),
        };
        for (_, s) in &mut series {
            s.t = t;
        }
        Comparison {
            title: title.to_string(),
            runs: series,
        }
    }
}

impl Figure for Comparison {
    fn size(&self) -> (u32, u32) {
        (
            1000 * self.runs.len() as u32,
            260 * PANELS.len() as u32 + 120,
        )
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.runs.iter().flat_map(|(_, s)| s.panels()).collect()
    }

    fn print_ems(&self, wide: f64) -> f64 {
        let columns = super::columns_for(self.runs.len(), wide);
        let cells: Vec<f64> = self
            .runs
            .iter()
            .map(|(_, s)| super::CAPTION_EMS + s.panels_ems(wide / columns as f64))
            .collect();
        super::PRINT_TITLE_EMS + super::rows_ems(&cells, columns)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        let wide = f64::from(root.dim_in_pixel().0) / super::Text::em(layers.text.small);
        let columns = if layers.print {
            super::columns_for(self.runs.len(), wide)
        } else {
            self.runs.len().max(1)
        };
        let cells = root.split_evenly((self.runs.len().div_ceil(columns).max(1), columns));
        for ((caption, s), area) in self.runs.iter().zip(&cells) {
            s.draw_panels(&area.titled(caption, (FONT, layers.text.label))?, layers)?;
        }
        Ok(())
    }
}
