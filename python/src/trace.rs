//! A run's record as Python values: `trace.csv`'s columns as numpy arrays, `summary.json` as a
//! dict.

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use underarm::record::{Sample, TRACE_COLUMNS, Trace};

type Number = fn(&Sample) -> f64;
type Word = fn(&Sample) -> &'static str;

/// `{column: numpy array}` in `trace.csv`'s order: numbers as float64, words as str arrays.
pub fn columns<'py>(py: Python<'py>, trace: &Trace) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    let s = &trace.samples;
    let number = |f: fn(&Sample) -> f64| PyArray1::from_iter(py, s.iter().map(f));
    let numbers: [(&str, Number); 11] = [
        ("t", |s| s.measured.t),
        ("phi", |s| s.truth.phi),
        ("psi", |s| s.truth.psi),
        ("phi_dot", |s| s.truth.phi_dot),
        ("psi_dot", |s| s.truth.psi_dot),
        ("phi_meas", |s| s.measured.phi),
        ("psi_meas", |s| s.measured.psi),
        ("phi_dot_meas", |s| s.measured.phi_dot),
        ("psi_dot_meas", |s| s.measured.psi_dot),
        ("tau_cmd", |s| s.tau_cmd),
        ("tau", |s| s.tau),
    ];
    let words: [(&str, Word); 3] = [
        ("brake_cmd", |s| s.brake_cmd.as_str()),
        ("brake_state", |s| s.brake.as_str()),
        ("phase", |s| s.phase),
    ];
    let motors: [(&str, Number); 2] = [("tau1", |s| s.tau), ("tau2", |s| s.tau2)];
    debug_assert_eq!(
        numbers.len() + words.len() + motors.len(),
        TRACE_COLUMNS.len()
    );
    for (name, f) in numbers {
        out.set_item(name, number(f))?;
    }
    let array = py.import("numpy")?.getattr("array")?;
    for (name, f) in words {
        // The few distinct words as an array, indexed by each row's (one numpy gather).
        let mut distinct: Vec<&str> = Vec::new();
        let codes: Vec<usize> = s
            .iter()
            .map(|sample| {
                let w = f(sample);
                distinct.iter().position(|d| *d == w).unwrap_or_else(|| {
                    distinct.push(w);
                    distinct.len() - 1
                })
            })
            .collect();
        let words = array.call1((PyList::new(py, &distinct)?, "U"))?;
        out.set_item(name, words.get_item(PyArray1::from_vec(py, codes))?)?;
    }
    for (name, f) in motors {
        out.set_item(name, number(f))?;
    }
    for (i, name) in trace.channels.iter().enumerate() {
        let n = trace.channels.len();
        let column = trace.values.iter().skip(i).step_by(n).copied();
        out.set_item(name, PyArray1::from_iter(py, column))?;
    }
    Ok(out)
}

/// A JSON value as the Python value `json.loads` gives.
pub fn json<'py>(py: Python<'py>, v: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).expect("a JSON value serializes");
    py.import("json")?.getattr("loads")?.call1((text,))
}
