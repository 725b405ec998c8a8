//! Rust errors raised as the package's Python exceptions (defined in `underarm/errors.py`).

use pyo3::BoundObject;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `underarm.errors.<class>(message, **attributes)`.
fn raise(py: Python<'_>, class: &str, message: String, attrs: &[(&str, Py<PyAny>)]) -> PyErr {
    let made = || -> PyResult<PyErr> {
        let kwargs = PyDict::new(py);
        for (k, v) in attrs {
            kwargs.set_item(k, v)?;
        }
        let class = py.import("underarm.errors")?.getattr(class)?;
        Ok(PyErr::from_value(class.call((message,), Some(&kwargs))?))
    };
    made().unwrap_or_else(|e| e)
}

fn object<'py, T: IntoPyObject<'py>>(py: Python<'py>, v: T) -> Py<PyAny> {
    v.into_pyobject(py)
        .map(|o| o.into_any().unbind())
        .unwrap_or_else(|_| py.None())
}

/// The attributes of a located scene error.
fn located(py: Python<'_>, e: &underarm::scene::SceneError) -> [(&'static str, Py<PyAny>); 4] {
    [
        ("file", object(py, e.file.as_str())),
        ("line", object(py, e.line)),
        ("key", object(py, e.key.as_deref())),
        ("reason", object(py, e.message.as_str())),
    ]
}

/// A scene that does not parse or check: `underarm.SceneError` with `file`, `line`, `key` and
/// `reason` (what was expected).
pub fn scene_error(py: Python<'_>, e: &underarm::scene::SceneError) -> PyErr {
    raise(py, "SceneError", e.to_string(), &located(py, e))
}

/// A controller refused the plan its scene asks for: `underarm.PlanRefused`, located as a
/// `SceneError` is, its `reason` an `underarm.errors.RefusalReason` (the text, with the code).
pub fn plan_refused(py: Python<'_>, e: &underarm::experiment::ExperimentError) -> PyErr {
    let underarm::experiment::ExperimentError::Refused(e) = e;
    let mut attrs = located(py, e);
    attrs[3].1 = refusal_reason(py, e).unwrap_or_else(|_| object(py, e.message.as_str()));
    raise(py, "PlanRefused", e.to_string(), &attrs)
}

/// `underarm.errors.RefusalReason(text, code, key, message, causes)`: the located error's
/// message, the reason's code, the key, the reason's own message and the messages of its
/// `source()` chain (the reason's first).
fn refusal_reason(py: Python<'_>, e: &underarm::scene::SceneError) -> PyResult<Py<PyAny>> {
    let causes: Vec<String> = std::iter::successors(std::error::Error::source(e), |c| c.source())
        .map(|c| c.to_string())
        .collect();
    let class = py.import("underarm.errors")?.getattr("RefusalReason")?;
    let args = (
        e.message.as_str(),
        e.code(),
        e.key.as_deref(),
        causes.first(),
        causes.clone(),
    );
    Ok(class.call1(args)?.unbind())
}

/// The plant ran away (`underarm.Diverged`).
pub fn diverged(py: Python<'_>, why: String) -> PyErr {
    raise(py, "Diverged", why, &[])
}

/// A run that stopped before its end: `underarm.Diverged` (or, for a controller's record of the
/// wrong length, `underarm.UnderarmError`) with the partial `Run` as `run`, and `t` and `code`.
pub fn run_stopped(
    py: Python<'_>,
    message: String,
    why: &underarm::experiment::StepError,
    run: Py<PyAny>,
) -> PyErr {
    use underarm::experiment::{Cause, StepError};
    let (class, t, code) = match why {
        StepError::Diverged(d) => (
            "Diverged",
            Some(d.t),
            match d.cause {
                Cause::State => "runaway",
                Cause::Reading(_) => "bad_reading",
                Cause::Torque(_) => "bad_torque",
            },
        ),
        StepError::Record { .. } => ("UnderarmError", None, "record_mismatch"),
    };
    let err = raise(py, class, message, &[]);
    let value = err.value(py);
    for (k, v) in [
        ("t", object(py, t)),
        ("code", object(py, code)),
        ("run", run),
    ] {
        let _ = value.setattr(k, v);
    }
    err
}

/// A run's files could not be written.
pub fn output_error(py: Python<'_>, dir: &std::path::Path, e: impl std::fmt::Display) -> PyErr {
    let message = format!("cannot write the results to {}: {e}", dir.display());
    raise(py, "OutputError", message, &[])
}
