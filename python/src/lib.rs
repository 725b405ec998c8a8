//! `underarm._underarm`: the Rust side of the Python package. The Python package (`underarm/`)
//! wraps it; everything here is a thin caller of the `underarm` library.
//!
//! A crate with controller kinds of its own gives Python those kinds by building this module
//! itself: a `cdylib` depending on this crate whose `#[pymodule]` calls [`init`] with its
//! [`Registry`], which the Python package loads in place of `underarm._underarm` (see
//! docs/python.md, "Your own Rust kinds").

mod cli;
mod controller;
mod errors;
mod external;
mod kind;
mod model;
mod render;
mod resolved;
mod run;
mod scene;
mod sim;
mod sweep;
mod trace;
mod vec_sim;

use pyo3::prelude::*;
use std::sync::OnceLock;
use underarm::scene::Registry;

/// The kinds this module's scenes are read with, set once by [`init`].
static KINDS: OnceLock<Registry> = OnceLock::new();

/// The controller kinds scenes are read with: those given to [`init`], with `python` and
/// `external`.
pub(crate) fn kinds() -> &'static Registry {
    KINDS.get_or_init(|| with_python(Registry::builtin()))
}

fn with_python(mut kinds: Registry) -> Registry {
    kinds
        .register::<kind::PythonSpec>("python")
        .register::<external::External>("external");
    kinds
}

/// Fills `m` (the module `underarm._underarm`) with the package's classes and functions, its
/// scenes read with `kinds` (and the kinds `python` and `external`).
pub fn init(m: &Bound<'_, PyModule>, kinds: Registry) -> PyResult<()> {
    // A second initialization of the module in one process (a subinterpreter) keeps the first
    // kinds.
    let _ = KINDS.set(with_python(kinds));
    m.add_class::<scene::Scene>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<controller::PyMeasurement>()?;
    m.add_class::<model::Model>()?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<vec_sim::VecSim>()?;
    m.add_class::<sweep::Sweep>()?;
    m.add_class::<render::Renderer>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(cli::cli, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_local, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_len, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_rows, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_collect, m)?)?;
    Ok(())
}

/// The package's module with the built-in kinds.
#[pymodule]
fn _underarm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    init(m, Registry::builtin())
}
