//! `underarm._underarm`: the Rust side of the Python package. The Python package (`underarm/`)
//! wraps it; everything here is a thin caller of the `underarm` library.

mod controller;
mod errors;
mod render;
mod run;
mod scene;
mod sim;
mod sweep;
mod trace;
mod vec_sim;

use pyo3::prelude::*;

#[pymodule]
fn _underarm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<controller::PyMeasurement>()?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<vec_sim::VecSim>()?;
    m.add_class::<sweep::Sweep>()?;
    m.add_class::<render::Renderer>()?;
    m.add_function(wrap_pyfunction!(run::run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_local, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_len, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_rows, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_collect, m)?)?;
    Ok(())
}
