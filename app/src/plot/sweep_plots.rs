//! The plots `underarm sweep` writes: for a one-key grid the error line of each final error,
//! for a two-key grid its error map, and for several runs its histogram (Arai's grid and 100
//! repetitions).

use super::{ErrorLine, ErrorMap, Histogram, PlotError, Sizing, write_sized};
use crate::scene::sweep::GridValue;
use crate::sweep::SweepResult;
use std::path::{Path, PathBuf};

/// The columns plotted, with the names their files take.
const ERRORS: &[(&str, &str)] = &[("final_error.psi", "psi"), ("final_error.phi", "phi")];

/// Writes `error_line_<joint>` (one-key grids of two values or more), `error_map_<joint>`
/// (two-key grids) and `histogram_<joint>` (five runs or more), PNG and SVG, for each final
/// error the runs report; returns the paths written.
pub fn write_sweep_plots(dir: &Path, r: &SweepResult) -> Result<Vec<PathBuf>, PlotError> {
    write_sweep_plots_sized(dir, r, &Sizing::default())
}

/// [`write_sweep_plots`] sized as `sizing` asks (the scene's `[output] figure_width`).
pub fn write_sweep_plots_sized(
    dir: &Path,
    r: &SweepResult,
    sizing: &Sizing,
) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = Vec::new();
    for (column, joint) in ERRORS {
        if !r.columns.iter().any(|c| c == column) {
            continue;
        }
        let errors: Vec<f64> = r
            .rows
            .iter()
            .map(|row| row.value(column).map_or(f64::NAN, f64::abs))
            .collect();
        if let Some(line) = error_line(r, &errors, column) {
            out.extend(write_sized(
                &line,
                dir,
                &format!("error_line_{joint}"),
                sizing,
            )?);
        }
        if let Some(map) = error_map(r, &errors, column) {
            out.extend(write_sized(
                &map,
                dir,
                &format!("error_map_{joint}"),
                sizing,
            )?);
        }
        if errors.len() >= 5 {
            let finite: Vec<f64> = errors.iter().copied().filter(|e| e.is_finite()).collect();
            let mean = finite.iter().sum::<f64>() / finite.len().max(1) as f64;
            let hist = Histogram {
                title: format!("{}: |{column}| over {} runs", r.scene, errors.len()),
                x_label: format!("|{column}| [rad]"),
                values: errors,
                bins: 20,
                marks: vec![(mean, format!("mean {mean:.2e}"))],
            };
            out.extend(write_sized(
                &hist,
                dir,
                &format!("histogram_{joint}"),
                sizing,
            )?);
        }
    }
    Ok(out)
}

/// The grid as cells, when the sweep varies exactly two keys with one run per point.
fn error_map(r: &SweepResult, errors: &[f64], column: &str) -> Option<ErrorMap> {
    let first = r.rows.first()?;
    if first.point.len() != 2 {
        return None;
    }
    let (x, y) = (GridAxis::of(r, 0), GridAxis::of(r, 1));
    if x.centres.len() * y.centres.len() != r.rows.len() {
        return None;
    }
    let mut error = vec![f64::NAN; r.rows.len()];
    for (row, e) in r.rows.iter().zip(errors) {
        let col = x.position(&row.point[0].1)?;
        let line = y.position(&row.point[1].1)?;
        error[line * x.centres.len() + col] = *e;
    }
    let floor = errors
        .iter()
        .copied()
        .filter(|e| e.is_finite() && *e > 0.0)
        .fold(f64::INFINITY, f64::min);
    Some(ErrorMap {
        title: format!("{}: |{column}|", r.scene),
        x_label: first.point[0].0.clone(),
        y_label: first.point[1].0.clone(),
        x_categories: x.labels(),
        y_categories: y.labels(),
        x: x.centres,
        y: y.centres,
        error,
        floor: if floor.is_finite() { floor } else { 1e-9 },
    })
}

/// Each run's error against the key, when the sweep varies exactly one key over two values or
/// more (several runs a value where it has seeds).
fn error_line(r: &SweepResult, errors: &[f64], column: &str) -> Option<ErrorLine> {
    let first = r.rows.first()?;
    if first.point.len() != 1 {
        return None;
    }
    let x = GridAxis::of(r, 0);
    if x.centres.len() < 2 {
        return None;
    }
    let mut runs = vec![Vec::new(); x.centres.len()];
    for (row, e) in r.rows.iter().zip(errors) {
        runs[x.position(&row.point[0].1)?].push(*e);
    }
    Some(ErrorLine {
        title: format!("{}: |{column}|", r.scene),
        x_label: first.point[0].0.clone(),
        x_categories: x.labels(),
        x: x.centres,
        errors: runs,
    })
}

/// One grid key's axis in a plot: its values as numbers, ascending, where all are numbers;
/// else its values as categories, in the grid's order, at `0, 1, 2, ...`.
struct GridAxis {
    /// Where each value is drawn, in the axis's order.
    centres: Vec<f64>,
    /// The categories, in the axis's order (empty for numbers).
    categories: Vec<GridValue>,
}

impl GridAxis {
    /// The axis of the `i`-th grid key of `r`'s rows.
    fn of(r: &SweepResult, i: usize) -> GridAxis {
        let all: Vec<&GridValue> = r
            .rows
            .iter()
            .filter_map(|row| row.point.get(i))
            .map(|(_, v)| v)
            .collect();
        let numbers: Option<Vec<f64>> = all.iter().map(|v| v.as_f64()).collect();
        if let Some(mut v) = numbers {
            v.sort_by(f64::total_cmp);
            v.dedup();
            return GridAxis {
                centres: v,
                categories: Vec::new(),
            };
        }
        let mut categories: Vec<GridValue> = Vec::new();
        for v in all {
            if !categories.contains(v) {
                categories.push(v.clone());
            }
        }
        GridAxis {
            centres: (0..categories.len()).map(|i| i as f64).collect(),
            categories,
        }
    }

    /// The categories' tick labels.
    fn labels(&self) -> Vec<String> {
        self.categories.iter().map(category_label).collect()
    }

    /// Where `v` falls on the axis.
    fn position(&self, v: &GridValue) -> Option<usize> {
        if self.categories.is_empty() {
            let x = v.as_f64()?;
            self.centres.iter().position(|c| *c == x)
        } else {
            self.categories.iter().position(|c| c == v)
        }
    }
}

/// A category's label: a word as it is (clipped), a boolean or a number as written.
fn category_label(v: &GridValue) -> String {
    match v {
        GridValue::Word(w) if w.chars().count() > 24 => {
            format!("{}...", w.chars().take(21).collect::<String>())
        }
        GridValue::Word(w) => w.clone(),
        v => v.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::Row;

    #[test]
    fn a_two_key_grid_gives_a_map_and_a_histogram() {
        let mut rows = Vec::new();
        for i in 0..3 {
            for j in 0..2 {
                rows.push(Row {
                    point: vec![
                        ("controller.target.phi".into(), GridValue::Float(i as f64)),
                        ("controller.target.psi".into(), GridValue::Integer(j)),
                    ],
                    values: vec![("final_error.psi".into(), -1e-4 * (1 + i + 3 * j) as f64)],
                    ..Row::default()
                });
            }
        }
        let r = SweepResult {
            scene: "grid".into(),
            rows,
            columns: vec!["final_error.psi".into()],
            aggregates: vec![],
        };
        let map = error_map(&r, &[1e-4, 4e-4, 2e-4, 5e-4, 3e-4, 6e-4], "final_error.psi").unwrap();
        assert_eq!(
            (map.x.clone(), map.y.clone()),
            (vec![0.0, 1.0, 2.0], vec![0.0, 1.0])
        );
        // Row-major over psi: the cell (phi = 2, psi = 1) holds run 5's error.
        assert_eq!(map.error, vec![1e-4, 2e-4, 3e-4, 4e-4, 5e-4, 6e-4]);
        assert_eq!(map.floor, 1e-4);
        let dir = std::env::temp_dir().join(format!("underarm-sweep-plots-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = write_sweep_plots(&dir, &r).unwrap();
        let names: Vec<_> = files
            .iter()
            .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(
            names,
            [
                "error_map_psi.png",
                "error_map_psi.svg",
                "histogram_psi.png",
                "histogram_psi.svg"
            ]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_word_or_boolean_key_is_an_axis_of_categories_in_the_grids_order() {
        let mut rows = Vec::new();
        for (i, word) in ["per_period", "none"].into_iter().enumerate() {
            for (j, held) in [true, false].into_iter().enumerate() {
                rows.push(Row {
                    point: vec![
                        ("controller.feedback".into(), GridValue::Word(word.into())),
                        ("controller.hold".into(), GridValue::Bool(held)),
                    ],
                    values: vec![("final_error.psi".into(), (1 + i + 2 * j) as f64)],
                    ..Row::default()
                });
            }
        }
        let r = SweepResult {
            scene: "words".into(),
            rows,
            columns: vec!["final_error.psi".into()],
            aggregates: vec![],
        };
        let map = error_map(&r, &[1.0, 3.0, 2.0, 4.0], "final_error.psi").unwrap();
        assert_eq!(
            (map.x.clone(), map.y.clone()),
            (vec![0.0, 1.0], vec![0.0, 1.0])
        );
        assert_eq!(map.x_categories, ["per_period", "none"]);
        assert_eq!(map.y_categories, ["true", "false"]);
        assert_eq!(map.error, vec![1.0, 2.0, 3.0, 4.0]);
    }

    #[test]
    fn a_one_key_grid_gives_a_line_of_each_values_runs() {
        let rows = ["none", "per_period", "none", "per_period"]
            .iter()
            .enumerate()
            .map(|(i, word)| Row {
                point: vec![(
                    "controller.feedback".into(),
                    GridValue::Word(word.to_string()),
                )],
                values: vec![("final_error.psi".into(), 1e-4 * (1 + i) as f64)],
                ..Row::default()
            })
            .collect();
        let r = SweepResult {
            scene: "feedback".into(),
            rows,
            columns: vec!["final_error.psi".into()],
            aggregates: vec![],
        };
        let line = error_line(&r, &[1e-4, 2e-4, 3e-4, 4e-4], "final_error.psi").unwrap();
        assert_eq!(line.x, [0.0, 1.0]);
        assert_eq!(line.x_categories, ["none", "per_period"]);
        assert_eq!(line.errors, [vec![1e-4, 3e-4], vec![2e-4, 4e-4]]);
        assert!(error_map(&r, &[1e-4; 4], "final_error.psi").is_none());
        let dir = std::env::temp_dir().join(format!("underarm-sweep-line-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files = write_sweep_plots(&dir, &r).unwrap();
        let names: Vec<_> = files
            .iter()
            .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["error_line_psi.png", "error_line_psi.svg"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
