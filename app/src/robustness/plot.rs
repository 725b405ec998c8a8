//! The benchmark's plot: success rate against level, one panel per family.

use super::Benchmark;
use super::tables::{runs_shown, shown};
use crate::plot::{DrawError, Figure, Layers, Range, TickLabels, chart_with, rgb};
use crate::style;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Panels side by side in rows of at most [`COLUMNS`] (one a row in a figure laid out for a
/// printed column).
const COLUMNS: usize = 3;

/// One panel's data: its title, the x label and the points (level shown in its unit, success %).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Panel {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) points: Vec<(f64, f64)>,
}

/// The success curves of a benchmark.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SuccessCurves {
    pub(crate) title: String,
    pub(crate) panels: Vec<Panel>,
}

impl SuccessCurves {
    pub(crate) fn of(b: &Benchmark) -> SuccessCurves {
        let panels = b
            .plan
            .families
            .iter()
            .map(|(family, _)| Panel {
                title: family.description().to_string(),
                x_label: format!("{} [{}]", family.name(), family.unit().0),
                points: b
                    .family(*family)
                    .map(|c| {
                        let x = shown(*family, c.level).parse().unwrap_or(f64::NAN);
                        (x, 100.0 * c.rate())
                    })
                    .collect(),
            })
            .collect();
        SuccessCurves {
            title: format!(
                "{} ({}): success rate, {} per level; score {:.1} %",
                b.scene,
                b.controller,
                runs_shown(b.plan.runs),
                100.0 * b.score()
            ),
            panels,
        }
    }

    /// Columns for the families present: [`COLUMNS`], or fewer where there are fewer panels.
    fn columns(&self) -> usize {
        self.panels.len().clamp(1, COLUMNS)
    }

    fn rows(&self) -> usize {
        self.panels.len().div_ceil(self.columns()).max(1)
    }
}

impl Figure for SuccessCurves {
    fn size(&self) -> (u32, u32) {
        (1200, 40 + 300 * self.rows() as u32)
    }

    fn print_ems(&self, wide: f64) -> f64 {
        let columns = crate::plot::columns_for(self.columns(), wide);
        let rows = self.panels.len().div_ceil(columns).max(1);
        crate::plot::PRINT_TITLE_EMS
            + rows as f64 * (crate::plot::CAPTION_EMS + crate::plot::PRINT_PANEL_EMS)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.panels
            .iter()
            .map(|p| {
                (
                    Range::of(p.points.iter().map(|q| q.0)),
                    Range::exact(0.0, 105.0),
                )
            })
            .collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let body = crate::plot::page(root, &self.title, layers)?;
        let wide = f64::from(body.dim_in_pixel().0) / crate::plot::Text::em(layers.text.small);
        let columns = if layers.print {
            crate::plot::columns_for(self.columns(), wide)
        } else {
            self.columns()
        };
        let rows = self.panels.len().div_ceil(columns).max(1);
        let areas = body.split_evenly((rows, columns));
        for ((p, (x, y)), area) in self.panels.iter().zip(self.panels()).zip(&areas) {
            let labels = TickLabels {
                x: Some(&short),
                y: Some(&short),
            };
            let mut c = chart_with(
                area,
                &p.title,
                (&x, &p.x_label),
                (&y, "success [%]"),
                &layers.text,
                labels,
            )?;
            if !layers.data {
                continue;
            }
            let color = rgb(style::PSI);
            c.draw_series(LineSeries::new(
                p.points.iter().copied(),
                color.stroke_width(2),
            ))?;
            c.draw_series(p.points.iter().map(|&q| Circle::new(q, 4, color.filled())))?;
        }
        Ok(())
    }
}

/// A tick label without trailing zeros ("20", "0.02"), so that the levels' ticks stay apart.
fn short(v: &f64) -> String {
    let s = format!("{v:.6}");
    match s.trim_end_matches('0').trim_end_matches('.') {
        "-0" => "0".to_string(),
        t => t.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn curves(panels: usize) -> SuccessCurves {
        let panel = Panel {
            title: "a family".into(),
            x_label: "level".into(),
            points: vec![(0.0, 100.0), (1.0, 50.0)],
        };
        SuccessCurves {
            title: "success".into(),
            panels: vec![panel; panels],
        }
    }

    #[test]
    fn the_panels_fill_their_columns() {
        // Two families take two columns (no blank third), four take two rows of three.
        let layout = |n: usize| (curves(n).columns(), curves(n).rows());
        assert_eq!(layout(1), (1, 1));
        assert_eq!(layout(2), (2, 1));
        assert_eq!(layout(4), (3, 2));
        assert_eq!(crate::plot::lint(&curves(2)), Vec::<String>::new());
    }
}
