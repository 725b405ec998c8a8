//! Sweeps: a scene's `[sweep]` run here in parallel, or cut into ranges of runs that Ray tasks
//! run (`underarm/sweep.py`) and collect back into the same table.

use crate::errors;
use crate::scene::Scene;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use underarm::experiment::Experiment;
use underarm::sweep::{self, Row, SweepError, SweepResult};

/// One run's row as Python values: `([(key, value)], seed, [(column, value)])`.
type PyRow = (Vec<(String, f64)>, u64, Vec<(String, f64)>);

fn sweep_error(py: Python<'_>, e: &SweepError) -> PyErr {
    match e {
        SweepError::Scene(s) | SweepError::Point { error: s, .. } => {
            let mut s = s.clone();
            s.message = e.to_string();
            errors::scene_error(py, &s)
        }
        SweepError::Refused { error, .. } => errors::plan_refused(py, error),
        other => errors::scene_error(
            py,
            &underarm::scene::SceneError {
                file: String::new(),
                line: None,
                key: Some("sweep".into()),
                message: other.to_string(),
            },
        ),
    }
}

fn scenes(py: Python<'_>, scene: &Scene) -> PyResult<Vec<(underarm::scene::Scene, Row)>> {
    sweep::scenes_of(&scene.scene).map_err(|e| sweep_error(py, &e))
}

/// Every run of `scene`'s sweep on `threads` threads (default: all cores).
#[pyfunction]
#[pyo3(signature = (scene, threads = None))]
pub fn sweep_local(py: Python<'_>, scene: &Scene, threads: Option<usize>) -> PyResult<Sweep> {
    let runs = scenes(py, scene)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start the worker threads: {e}")))?;
    let result = py.detach(|| pool.install(|| sweep::run_scenes(runs, false)));
    result
        .map(|result| Sweep { result })
        .map_err(|e| sweep_error(py, &e))
}

/// How many runs `scene`'s sweep has.
#[pyfunction]
pub fn sweep_len(py: Python<'_>, scene: &Scene) -> PyResult<usize> {
    Ok(scenes(py, scene)?.len())
}

/// Runs `start..end` of the sweep's runs one after another (a Ray task's share).
#[pyfunction]
pub fn sweep_rows(py: Python<'_>, scene: &Scene, start: usize, end: usize) -> PyResult<Vec<PyRow>> {
    let runs = scenes(py, scene)?;
    let runs = runs.get(start..end).ok_or_else(|| {
        PyValueError::new_err(format!("runs {start}..{end} of a sweep of {}", runs.len()))
    })?;
    let mut out = Vec::with_capacity(runs.len());
    for (s, row) in runs {
        let e = Experiment::new(s).map_err(|e| errors::plan_refused(py, &e))?;
        let row = sweep::measured(row.clone(), &py.detach(|| e.run()));
        out.push((row.point, row.seed, row.values));
    }
    Ok(out)
}

/// The sweep's table from the rows of all its runs, in order.
#[pyfunction]
pub fn sweep_collect(scene: &Scene, rows: Vec<PyRow>) -> Sweep {
    let rows = rows
        .into_iter()
        .map(|(point, seed, values)| Row {
            point,
            seed,
            values,
        })
        .collect();
    Sweep {
        result: sweep::collect(scene.scene.name.clone(), rows),
    }
}

/// A sweep's results, as `underarm sweep` writes them.
#[pyclass(module = "underarm._underarm", name = "SweepResult", frozen)]
pub struct Sweep {
    result: SweepResult,
}

fn value(row: &Row, column: &str) -> Option<f64> {
    row.point
        .iter()
        .chain(&row.values)
        .find(|(k, _)| k == column)
        .map(|(_, v)| *v)
}

#[pymethods]
impl Sweep {
    #[getter]
    fn scene(&self) -> String {
        self.result.scene.clone()
    }

    /// The columns after `run` and `seed`: the grid's keys, then the runs' numbers.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.result.columns.clone()
    }

    /// `summary.csv`'s rows: one dict per run (`run`, `seed`, then the columns; None where a
    /// run lacks one).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let r = &self.result;
        r.rows
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let d = PyDict::new(py);
                d.set_item("run", i)?;
                d.set_item("seed", row.seed)?;
                for c in &r.columns {
                    d.set_item(c, value(row, c))?;
                }
                Ok(d)
            })
            .collect()
    }

    /// `summary.json`'s aggregates: `{column: {min, max, mean, std, abs_max, abs_mean}}`.
    fn aggregates<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (c, a) in &self.result.aggregates {
            let d = PyDict::new(py);
            for (k, v) in [
                ("min", a.min),
                ("max", a.max),
                ("mean", a.mean),
                ("std", a.std),
                ("abs_max", a.abs_max),
                ("abs_mean", a.abs_mean),
            ] {
                d.set_item(k, v)?;
            }
            out.set_item(c, d)?;
        }
        Ok(out)
    }

    /// `summary.csv`'s text.
    fn to_csv(&self) -> String {
        let mut out = Vec::new();
        sweep::write_csv(&mut out, &self.result).expect("writing to memory does not fail");
        String::from_utf8(out).expect("the table is UTF-8")
    }

    /// Writes `summary.csv`, `summary.json` and the sweep's plots into `dir`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        py.detach(|| -> Result<(), String> {
            sweep::write(&dir, &self.result).map_err(|e| e.to_string())?;
            underarm::plot::write_sweep_plots(&dir, &self.result).map_err(|e| e.to_string())?;
            Ok(())
        })
        .map_err(|e| errors::output_error(py, &dir, e))
    }
}
