//! underarm's Rust module with this crate's controller kinds: the module `underarm_python::init`
//! fills, its scenes read with `underarm_brake_pd::registry()` (the built-in kinds and
//! `brake_pd`, with the bindings' `python` and `external`). The package `underarm` loads it in
//! place of its own `underarm._underarm` (the entry point in pyproject.toml).

use pyo3::prelude::*;

/// The module `underarm_brake_pd` (the name the entry point and maturin's `module-name` give).
#[pymodule]
#[pyo3(name = "underarm_brake_pd")]
fn with_kinds(m: &Bound<'_, PyModule>) -> PyResult<()> {
    underarm_python::init(m, underarm_brake_pd::registry())
}
