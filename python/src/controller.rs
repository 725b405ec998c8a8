//! A controller written in Python, called inside the Rust control loop once per control period.

use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString, PyTuple};
use std::sync::{Arc, Mutex};
use underarm_control::{BrakeCommand, Command, Controller, Measurement};

/// What a Python controller sees: the sensors' readings, exactly as a built-in controller's.
#[pyclass(module = "underarm._underarm", name = "Measurement", frozen, get_all)]
#[derive(Clone, Copy)]
pub struct PyMeasurement {
    /// The control period's index (0 for the first).
    pub step: usize,
    /// s: `step` control periods.
    pub t: f64,
    /// rad: the joint-1 angle and the joint-2 angle relative to link 1, as measured.
    pub phi: f64,
    pub psi: f64,
    /// rad/s: backward differences of the measured angles.
    pub phi_dot: f64,
    pub psi_dot: f64,
}

impl From<&Measurement> for PyMeasurement {
    fn from(m: &Measurement) -> Self {
        PyMeasurement {
            step: m.step,
            t: m.t,
            phi: m.phi,
            psi: m.psi,
            phi_dot: m.phi_dot,
            psi_dot: m.psi_dot,
        }
    }
}

#[pymethods]
impl PyMeasurement {
    fn __repr__(&self) -> String {
        format!(
            "Measurement(step={}, t={}, phi={}, psi={}, phi_dot={}, psi_dot={})",
            self.step, self.t, self.phi, self.psi, self.phi_dot, self.psi_dot
        )
    }
}

/// `"engage"` or `"release"` (also `True`/`False` for engage/release); anything else (None
/// included) is an error.
pub fn brake(v: &Bound<'_, PyAny>) -> PyResult<BrakeCommand> {
    if let Ok(s) = v.cast::<PyString>() {
        return match s.to_str()? {
            "engage" => Ok(BrakeCommand::Engage),
            "release" => Ok(BrakeCommand::Release),
            other => Err(PyValueError::new_err(format!(
                "expected the brake command \"engage\" or \"release\", got {other:?}"
            ))),
        };
    }
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(if b.is_true() {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        });
    }
    Err(PyTypeError::new_err(format!(
        "expected the brake command \"engage\" or \"release\" (or True/False), got {}",
        shown(v)
    )))
}

/// A value as a message shows it: its repr and its type.
fn shown(v: &Bound<'_, PyAny>) -> String {
    let repr = v.repr().map(|r| r.to_string()).unwrap_or_default();
    let kind = v
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_default();
    format!("{repr} ({kind})")
}

/// A torque: a real number (an int, a float or a numpy number), never a bool; `what` names it
/// in the message.
fn torque(v: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let number = !v.is_instance_of::<PyBool>() && !v.is_instance_of::<PyString>();
    match v.extract::<f64>() {
        Ok(t) if number => Ok(t),
        _ => Err(PyTypeError::new_err(format!(
            "expected {what} to be a number (N m), got {}",
            shown(v)
        ))),
    }
}

/// A controller's answer at step `k`: exactly `(torque, brake)` or `(torque, brake, torque2)`
/// (joint 2's motor torque; 0 when not given); anything else is an error naming the step.
fn command(out: &Bound<'_, PyAny>, k: usize) -> PyResult<Command> {
    let at = |e: PyErr| {
        let v = e.value(out.py());
        let message = format!(
            "at step {k} the controller returned {}: {}",
            shown(out),
            v.str().map(|s| s.to_string()).unwrap_or_default()
        );
        if e.is_instance_of::<PyValueError>(out.py()) {
            PyValueError::new_err(message)
        } else {
            PyTypeError::new_err(message)
        }
    };
    const EXPECTED: &str = "expected a tuple (torque, brake) or (torque, brake, torque2)";
    let Ok(t) = out.cast::<PyTuple>() else {
        return Err(at(PyTypeError::new_err(EXPECTED)));
    };
    if !(2..=3).contains(&t.len()) {
        return Err(at(PyTypeError::new_err(format!(
            "{EXPECTED}, got {} items",
            t.len()
        ))));
    }
    let torque2 = match t.len() {
        3 => torque(&t.get_item(2)?, "torque2").map_err(at)?,
        _ => 0.0,
    };
    Ok(Command {
        torque: torque(&t.get_item(0)?, "the torque").map_err(at)?,
        torque2,
        brake: brake(&t.get_item(1)?).map_err(at)?,
    })
}

/// The first error the Python controller raised, and at which step.
pub type Failure = Arc<Mutex<Option<(PyErr, usize)>>>;

/// A Python callable `step(m, **keys) -> (torque, brake[, torque2])` as a [`Controller`]. After an
/// exception it answers a NaN torque, which stops the run as a divergence (`bad_torque`) where
/// no caller watches its [`Failure`]; a caller that does (`underarm.run`) raises the exception
/// itself.
pub struct PyController {
    step: Py<PyAny>,
    /// The scene's keys for it (`[controller]` less `kind` and `callable`), as keywords.
    keys: Option<Py<PyDict>>,
    failure: Failure,
}

impl PyController {
    /// The controller calling `step(m, **keys)`, and the slot its first error goes to.
    pub fn new(step: Py<PyAny>, keys: Option<Py<PyDict>>) -> (PyController, Failure) {
        let failure = Failure::default();
        (
            PyController {
                step,
                keys,
                failure: failure.clone(),
            },
            failure,
        )
    }
}

impl Controller for PyController {
    fn step(&mut self, m: &Measurement) -> Command {
        let mut failure = self
            .failure
            .lock()
            .expect("the failure slot is never poisoned");
        let nan = Command {
            torque: f64::NAN,
            ..Command::default()
        };
        if failure.is_some() {
            return nan;
        }
        Python::attach(|py| {
            let keys = self.keys.as_ref().map(|k| k.bind(py));
            let called = Bound::new(py, PyMeasurement::from(m))
                .and_then(|m| self.step.bind(py).call((m,), keys))
                .and_then(|out| command(&out, m.step));
            called.unwrap_or_else(|e| {
                *failure = Some((e, m.step));
                nan
            })
        })
    }
}
