//! Sweeps: a scene's `[sweep]` run here in parallel, or cut into ranges of runs that Ray tasks
//! run (`underarm/sweep.py`) and collect back into the same table.

use crate::errors;
use crate::scene::Scene;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use underarm::plot::Sizing;
use underarm::sweep::{self, GridValue, Row, Status, SweepError, SweepResult};

/// A grid value in Python: a bool, an int, a float or a str.
#[derive(FromPyObject, IntoPyObject)]
pub enum PyGridValue {
    Bool(bool),
    Integer(i64),
    Float(f64),
    Word(String),
}

impl From<GridValue> for PyGridValue {
    fn from(v: GridValue) -> Self {
        match v {
            GridValue::Bool(b) => PyGridValue::Bool(b),
            GridValue::Integer(i) => PyGridValue::Integer(i),
            GridValue::Float(f) => PyGridValue::Float(f),
            GridValue::Word(w) => PyGridValue::Word(w),
        }
    }
}

impl From<PyGridValue> for GridValue {
    fn from(v: PyGridValue) -> Self {
        match v {
            PyGridValue::Bool(b) => GridValue::Bool(b),
            PyGridValue::Integer(i) => GridValue::Integer(i),
            PyGridValue::Float(f) => GridValue::Float(f),
            PyGridValue::Word(w) => GridValue::Word(w),
        }
    }
}

/// One run's row as Python values: `(run, [(key, value)], seed, [(draw.key, value)], status,
/// (reason, reason_code), [(column, value)])`.
type PyRow = (
    usize,
    Vec<(String, PyGridValue)>,
    u64,
    Vec<(String, f64)>,
    String,
    (String, String),
    Vec<(String, f64)>,
);

fn to_py(row: Row) -> PyRow {
    let status = row.status.as_str().to_string();
    let why = (row.status.reason().into(), row.status.code().into());
    let point = row.point.into_iter().map(|(k, v)| (k, v.into())).collect();
    (row.run, point, row.seed, row.drawn, status, why, row.values)
}

fn from_py((run, point, seed, drawn, status, (reason, code), values): PyRow) -> PyResult<Row> {
    let status = Status::from_parts(&status, code, reason).ok_or_else(|| {
        PyValueError::new_err(format!(
            "run {run}: expected status ok, refused or diverged, got {status:?}"
        ))
    })?;
    Ok(Row {
        run,
        point: point.into_iter().map(|(k, v)| (k, v.into())).collect(),
        seed,
        drawn,
        status,
        values,
    })
}

fn sweep_error(py: Python<'_>, e: &SweepError) -> PyErr {
    match e {
        SweepError::Scene(s) => errors::scene_error(py, s),
        SweepError::Point { point, error } => {
            let mut s = (**error).clone();
            s.message = format!("{} (at sweep point [{point}])", s.message);
            errors::scene_error(py, &s)
        }
        SweepError::NoSweep(file) => errors::scene_error(
            py,
            &underarm::scene::SceneError {
                file: file.clone(),
                line: None,
                key: Some("sweep".into()),
                message: "no [sweep] table (expected `grid = {...}` or `seeds = N`)".into(),
                reason: None,
            },
        ),
    }
}

fn scenes(py: Python<'_>, scene: &Scene) -> PyResult<Vec<(underarm::scene::Scene, Row)>> {
    sweep::scenes_of(&scene.scene).map_err(|e| sweep_error(py, &e))
}

/// Every run of `scene`'s sweep on `threads` threads (default: all cores), as `underarm sweep`.
#[pyfunction]
#[pyo3(signature = (scene, threads = None))]
pub fn sweep_local(py: Python<'_>, scene: &Scene, threads: Option<usize>) -> PyResult<Sweep> {
    let runs = scenes(py, scene)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start the worker threads: {e}")))?;
    let result =
        py.detach(|| pool.install(|| sweep::run_scenes(runs, &underarm::progress::Silent)));
    Ok(Sweep {
        result,
        sizing: Sizing::of(&scene.scene.output),
    })
}

/// How many runs `scene`'s sweep has.
#[pyfunction]
pub fn sweep_len(py: Python<'_>, scene: &Scene) -> PyResult<usize> {
    Ok(scenes(py, scene)?.len())
}

/// Runs `start..end` of the sweep's runs on one thread (a Ray task's share), as `underarm
/// sweep` runs them: Rapier runs in lockstep on shared worlds, each row that of the run on a
/// plant of its own; a refused or diverged run is a row with its status.
#[pyfunction]
pub fn sweep_rows(py: Python<'_>, scene: &Scene, start: usize, end: usize) -> PyResult<Vec<PyRow>> {
    let mut runs = scenes(py, scene)?;
    let n = runs.len();
    if start > end || end > n {
        return Err(PyValueError::new_err(format!(
            "runs {start}..{end} of a sweep of {n}"
        )));
    }
    let share: Vec<_> = runs.drain(start..end).collect();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| PyValueError::new_err(format!("cannot start the worker thread: {e}")))?;
    let result =
        py.detach(|| one.install(|| sweep::run_scenes(share, &underarm::progress::Silent)));
    Ok(result.rows.into_iter().map(to_py).collect())
}

/// The sweep's table from the rows of all its runs, in order.
#[pyfunction]
pub fn sweep_collect(scene: &Scene, rows: Vec<PyRow>) -> PyResult<Sweep> {
    let rows = rows.into_iter().map(from_py).collect::<PyResult<_>>()?;
    Ok(Sweep {
        result: sweep::collect(scene.scene.name.clone(), rows),
        sizing: Sizing::of(&scene.scene.output),
    })
}

/// A sweep's results, as `underarm sweep` writes them.
#[pyclass(module = "underarm._underarm", name = "SweepResult", frozen)]
pub struct Sweep {
    result: SweepResult,
    /// How the plots are drawn (the scene's `[output] figure_width`, `font_scale`).
    sizing: Sizing,
}

/// The run's value in `column`: a grid key's as its type, else a number.
fn value(row: &Row, column: &str) -> Option<PyGridValue> {
    if let Some((_, v)) = row.point.iter().find(|(k, _)| k == column) {
        return Some(v.clone().into());
    }
    row.drawn
        .iter()
        .chain(&row.values)
        .find(|(k, _)| k == column)
        .map(|(_, v)| PyGridValue::Float(*v))
}

#[pymethods]
impl Sweep {
    #[getter]
    fn scene(&self) -> String {
        self.result.scene.clone()
    }

    /// `summary.csv`'s first columns: `run`, `seed`, `status`, `reason`, and `reason_code` where
    /// a run was refused or diverged.
    #[getter]
    fn lead_columns(&self) -> Vec<&'static str> {
        self.result.lead_columns().to_vec()
    }

    /// The columns after the lead columns: the grid's keys, the draws, then the runs' numbers.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.result.columns.clone()
    }

    /// `summary.csv`'s rows: one dict per run (`run`, `seed`, `status`, `reason`, `reason_code`
    /// where the table has it, then the columns; None where a run lacks one).
    fn table<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let r = &self.result;
        let coded = r.lead_columns().contains(&"reason_code");
        r.rows
            .iter()
            .map(|row| {
                let d = PyDict::new(py);
                d.set_item("run", row.run)?;
                d.set_item("seed", row.seed)?;
                d.set_item("status", row.status.as_str())?;
                d.set_item("reason", row.status.reason())?;
                if coded {
                    d.set_item("reason_code", row.status.code())?;
                }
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
            // As `underarm sweep` writes: into a private staging folder, committed whole.
            let staging = underarm::staging::Staging::new(&dir).map_err(|e| e.to_string())?;
            sweep::write(staging.path(), &self.result).map_err(|e| e.to_string())?;
            underarm::plot::write_sweep_plots_sized(staging.path(), &self.result, &self.sizing)
                .map_err(|e| e.to_string())?;
            staging.commit().map_err(|e| e.to_string())
        })
        .map_err(|e| errors::output_error(py, &dir, e))
    }
}
