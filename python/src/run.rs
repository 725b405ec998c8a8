//! `underarm.run`: one scene run to its end, and the `Run` it gives back.

use crate::controller::{Failure, PyController};
use crate::errors;
use crate::kind::PythonSpec;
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
        if result.scene.output.plots {
            underarm::plot::write_run_plots(
                staging.path(),
                result,
                underarm::plot::Window::default(),
            )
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
            "Run({:?}, steps={}, stopped={})",
            self.result.scene.name,
            self.result.trace.samples.len(),
            self.result.stopped.is_some()
        )
    }
}

/// Control periods a built-in controller runs between two looks for a signal (Ctrl-C): about
/// a millisecond of wall time on a Rapier arm.
const SIGNAL_EVERY: usize = 64;

/// Runs `scene` with `controller` (a Python callable `step(m) -> (torque, brake[, torque2])`) or,
/// without one, the scene's own (a `kind = "python"` one as if given here); writes into `out`
/// when given. An exception the controller raises (Ctrl-C's `KeyboardInterrupt` included) stops
/// the run and is raised again, with the step it was raised at; nothing is written then. A run
/// that diverged is written, then raised as `Diverged` with the `Run` as its `run`, unless
/// `raise_on_diverge` is false.
#[pyfunction]
#[pyo3(signature = (scene, controller = None, out = None, raise_on_diverge = true))]
pub fn run(
    py: Python<'_>,
    scene: &Scene,
    controller: Option<Py<PyAny>>,
    out: Option<PathBuf>,
    raise_on_diverge: bool,
) -> PyResult<Py<Run>> {
    let s = &scene.scene;
    let result = match controller {
        Some(step) => run_python(py, s, PyController::new(step, None))?,
        None => match s.controller.settings::<PythonSpec>() {
            Some(spec) => run_python(py, s, spec.controller(py)?)?,
            None => {
                let e = Experiment::new(s).map_err(|e| errors::plan_refused(py, &e))?;
                run_builtin(py, e)?
            }
        },
    };
    if let Some(dir) = out {
        write(py, &dir, &result)?;
    }
    let stopped = result.stopped.clone();
    let file = result.scene.file.clone();
    let run = Py::new(py, Run::new(result))?;
    match stopped {
        Some(why) if raise_on_diverge => Err(errors::run_stopped(
            py,
            format!("{file}: {why}"),
            &why,
            run.clone_ref(py).into_any(),
        )),
        _ => Ok(run),
    }
}

/// The control loop with a built-in controller, the GIL released but for a look at the signals
/// every [`SIGNAL_EVERY`] periods (Ctrl-C raises `KeyboardInterrupt` there).
fn run_builtin(py: Python<'_>, mut e: Experiment) -> PyResult<RunResult> {
    let start = std::time::Instant::now();
    let mut stopped = None;
    while !e.is_done() && stopped.is_none() {
        stopped = py.detach(|| {
            for _ in 0..SIGNAL_EVERY {
                if e.is_done() {
                    break;
                }
                if let Err(s) = e.step() {
                    return Some(s);
                }
            }
            None
        });
        py.check_signals()?;
    }
    Ok(e.finish(start.elapsed().as_secs_f64(), stopped))
}

/// The control loop with a Python controller in it, the GIL held throughout (a signal is seen
/// by the controller's own code, and every [`SIGNAL_EVERY`] periods besides).
fn run_python(
    py: Python<'_>,
    scene: &underarm::scene::Scene,
    (controller, failure): (PyController, Failure),
) -> PyResult<RunResult> {
    let mut e = Experiment::builder(scene)
        .controller(Box::new(controller))
        .build()
        .map_err(|e| errors::plan_refused(py, &e))?;
    let start = std::time::Instant::now();
    let mut stopped = None;
    while !e.is_done() {
        let stepped = e.step();
        if let Some((err, k)) = failure.lock().expect("never poisoned").take() {
            let value = err.value(py);
            value.setattr("step", k)?;
            let t = k as f64 * scene.timing.control_period;
            value.call_method1(
                "add_note",
                (format!(
                    "raised by the controller at step {k} (t = {t} s) of {}",
                    scene.file
                ),),
            )?;
            return Err(err);
        }
        if let Err(s) = stepped {
            stopped = Some(s);
            break;
        }
        if e.steps_taken().is_multiple_of(SIGNAL_EVERY) {
            py.check_signals()?;
        }
    }
    Ok(e.finish(start.elapsed().as_secs_f64(), stopped))
}
