//! `underarm.run`: one scene run to its end, and the `Run` it gives back.

use crate::errors;
use crate::scene::Scene;
use crate::trace;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use underarm::experiment::{Experiment, RunResult};

#[pyclass(module = "underarm._underarm", name = "Run", frozen)]
pub struct Run {
    result: RunResult,
    trace: std::sync::OnceLock<Py<PyDict>>,
}

impl Run {
    pub fn new(result: RunResult) -> Run {
        Run {
            result,
            trace: std::sync::OnceLock::new(),
        }
    }
}

/// Writes what `underarm run` writes: `trace.csv`, `summary.json` and (unless the scene turns
/// them off) the plots.
pub fn write(py: Python<'_>, dir: &Path, result: &RunResult) -> PyResult<()> {
    py.detach(|| -> Result<(), String> {
        // As the command line does: into a staging folder, put in place as one set.
        let staging = underarm::staging::Staging::new(dir).map_err(|e| e.to_string())?;
        underarm::output::write_run(staging.path(), result).map_err(|e| e.to_string())?;
        if result.scene.plots {
            underarm::plot::write_run_plots(staging.path(), &result.scene, &result.trace)
                .map_err(|e| e.to_string())?;
        }
        staging.commit().map_err(|e| e.to_string())
    })
    .map_err(|e| errors::output_error(py, dir, e))
}

#[pymethods]
impl Run {
    /// `trace.csv`'s columns: `{name: numpy array}`, one entry per control period.
    #[getter]
    fn trace(&self, py: Python<'_>) -> PyResult<Py<PyDict>> {
        if let Some(t) = self.trace.get() {
            return Ok(t.clone_ref(py));
        }
        let t = trace::columns(py, &self.result.trace)?.unbind();
        Ok(self.trace.get_or_init(|| t).clone_ref(py))
    }

    /// `summary.json`'s content, as a dict.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        trace::json(py, &underarm::output::summary(&self.result))
    }

    /// Writes `trace.csv`, `summary.json` and the plots into `dir`, as `underarm run --out`.
    fn write(&self, py: Python<'_>, dir: PathBuf) -> PyResult<()> {
        write(py, &dir, &self.result)
    }

    fn __repr__(&self) -> String {
        format!(
            "Run({:?}, steps={}, diverged={})",
            self.result.scene.name,
            self.result.trace.samples.len(),
            self.result.divergence.is_some()
        )
    }
}

/// Runs `scene` with its own controller; writes into `out` when given.
#[pyfunction]
#[pyo3(signature = (scene, out = None))]
pub fn run(py: Python<'_>, scene: &Scene, out: Option<PathBuf>) -> PyResult<Run> {
    let experiment = Experiment::new(&scene.scene)
        .map_err(|why| errors::plan_refused(py, &scene.scene.file, why))?;
    let result = py.detach(|| experiment.run());
    if let Some(dir) = out {
        write(py, &dir, &result)?;
    }
    Ok(Run::new(result))
}
