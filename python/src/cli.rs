//! `python -m underarm`: the command line (`underarm_cli`), every verb, with this module's kinds
//! (`python` included).

use pyo3::prelude::*;
use std::ffi::OsString;
use std::io::Write;
use std::process::ExitCode;

/// Runs the command line `args` (the program's name first) as the `underarm` binary does and
/// returns its exit status; the GIL is released meanwhile (a Python controller takes it for
/// each of its steps, from whichever worker runs it).
#[pyfunction]
pub fn cli(py: Python<'_>, args: Vec<OsString>) -> u8 {
    let kinds = crate::kinds().clone();
    let code = py.detach(|| underarm_cli::start_from(args, kinds));
    let _ = std::io::stdout().flush();
    // `ExitCode` has no accessor on stable Rust: find the status it was made from.
    (0..=u8::MAX)
        .find(|&n| ExitCode::from(n) == code)
        .unwrap_or(1)
}
