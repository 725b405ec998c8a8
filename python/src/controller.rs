//! A controller written in Python, called inside the Rust control loop once per control period.

use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};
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

/// `"engage"` or `"release"` (also `True`/`False` for engage/release).
pub fn brake(v: &Bound<'_, PyAny>) -> PyResult<BrakeCommand> {
    if let Ok(s) = v.cast::<PyString>() {
        return match s.to_str()? {
            "engage" => Ok(BrakeCommand::Engage),
            "release" => Ok(BrakeCommand::Release),
            other => Err(pyo3::exceptions::PyValueError::new_err(format!(
                "expected the brake command \"engage\" or \"release\", got {other:?}"
            ))),
        };
    }
    Ok(if v.is_truthy()? {
        BrakeCommand::Engage
    } else {
        BrakeCommand::Release
    })
}

/// A controller's answer: `(torque, brake)`, or a bare torque (brake released).
fn command(out: &Bound<'_, PyAny>) -> PyResult<Command> {
    if let Ok(t) = out.cast::<PyTuple>() {
        if t.len() != 2 {
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "a controller returns (torque, brake), got a tuple of {}",
                t.len()
            )));
        }
        return Ok(Command {
            torque: t.get_item(0)?.extract()?,
            torque2: 0.0,
            brake: brake(&t.get_item(1)?)?,
        });
    }
    Ok(Command {
        torque: out.extract().map_err(|_| {
            pyo3::exceptions::PyTypeError::new_err(format!(
                "a controller returns (torque, brake) or a torque, got {}",
                out.get_type()
                    .name()
                    .map(|n| n.to_string())
                    .unwrap_or_default()
            ))
        })?,
        torque2: 0.0,
        brake: BrakeCommand::Release,
    })
}

/// The first error the Python controller raised, and at which step.
pub type Failure = Arc<Mutex<Option<(PyErr, usize)>>>;

/// A Python callable `step(m) -> (torque, brake)` as a [`Controller`]. After an exception it
/// answers nothing but zero torque; the loop that runs it stops at the step the failure names.
pub struct PyController {
    step: Py<PyAny>,
    failure: Failure,
}

impl PyController {
    pub fn new(step: Py<PyAny>) -> (PyController, Failure) {
        let failure = Failure::default();
        (
            PyController {
                step,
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
        if failure.is_some() {
            return Command::default();
        }
        Python::attach(|py| {
            let called = Bound::new(py, PyMeasurement::from(m))
                .and_then(|m| self.step.bind(py).call1((m,)))
                .and_then(|out| command(&out));
            called.unwrap_or_else(|e| {
                *failure = Some((e, m.step));
                Command::default()
            })
        })
    }
}
