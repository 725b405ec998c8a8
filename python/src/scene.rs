//! `underarm.Scene`: a checked scene, its keys read and set by dotted path.

use crate::errors;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::PathBuf;

#[pyclass(module = "underarm._underarm", name = "Scene")]
#[derive(Clone)]
pub struct Scene {
    pub scene: underarm::scene::Scene,
}

/// A TOML value as Python's (tables as dicts, arrays as lists).
fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => PyFloat::new(py, *f).into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// A Python value as TOML's: bool, int, float, str, lists and tuples, dicts.
fn to_toml(v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(b) = v.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_str()?.to_string()));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let items = v
            .try_iter()?
            .map(|x| to_toml(&x?))
            .collect::<PyResult<_>>()?;
        return Ok(toml::Value::Array(items));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut t = toml::Table::new();
        for (k, x) in d.iter() {
            t.insert(k.extract()?, to_toml(&x)?);
        }
        return Ok(toml::Value::Table(t));
    }
    // numpy scalars and other numbers.
    if let Ok(f) = v.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err(PyTypeError::new_err(format!(
        "expected a bool, int, float, str, list or dict for a scene value, got {}",
        v.get_type().name()?
    )))
}

#[pymethods]
impl Scene {
    /// Reads and checks a scene file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
        let scene = underarm::scene::Scene::load(&path).map_err(|e| errors::scene_error(py, &e))?;
        Ok(Scene { scene })
    }

    /// Parses and checks a scene's text; `base_dir` resolves the relative paths inside it.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = PathBuf::from("."), file = "<toml>".to_string()))]
    fn from_toml(py: Python<'_>, text: &str, base_dir: PathBuf, file: String) -> PyResult<Scene> {
        let scene = underarm::scene::Scene::parse(&file, text, &base_dir)
            .map_err(|e| errors::scene_error(py, &e))?;
        Ok(Scene { scene })
    }

    /// The scene as TOML text, the keys `set` so far included.
    fn to_toml(&self) -> String {
        self.scene.to_toml()
    }

    /// The value the scene's text gives a dotted key (`"controller.kp"`), or None where the
    /// text leaves it to its default.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.scene.get(key).map(|v| to_py(py, &v)).transpose()
    }

    /// Sets a dotted key and checks the scene again as a file is checked; a number keeps the
    /// type of the one it replaces. Raises `SceneError` naming the key (the scene is then
    /// left as it was).
    fn set(&mut self, py: Python<'_>, key: &str, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let value = to_toml(value)?;
        self.scene
            .set(key, value)
            .map_err(|e| errors::scene_error(py, &e))
    }

    #[getter]
    fn name(&self) -> String {
        self.scene.name.clone()
    }

    /// Where the scene came from (a path, or `<toml>`).
    #[getter]
    fn file(&self) -> String {
        self.scene.file.clone()
    }

    /// The folder relative paths inside the scene are read from.
    #[getter]
    fn base_dir(&self) -> PathBuf {
        self.scene.dir.clone()
    }

    /// s.
    #[getter]
    fn duration(&self) -> f64 {
        self.scene.timing.duration
    }

    /// s between controller calls.
    #[getter]
    fn control_period(&self) -> f64 {
        self.scene.timing.control_period
    }

    /// Control periods in a full run.
    #[getter]
    fn steps(&self) -> usize {
        self.scene.steps()
    }

    /// N m: the actuator clips the commanded torque here.
    #[getter]
    fn torque_limit(&self) -> f64 {
        self.scene.actuator.torque_limit
    }

    /// The `kind` of the scene's `[controller]`.
    #[getter]
    fn controller_kind(&self) -> String {
        self.scene.controller.kind().to_string()
    }

    /// Pickles as its text, folder and name (for Ray and multiprocessing).
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, PathBuf, String))> {
        let from_toml = py.get_type::<Scene>().getattr("from_toml")?;
        Ok((
            from_toml,
            (
                self.scene.to_toml(),
                self.scene.dir.clone(),
                self.scene.file.clone(),
            ),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Scene({:?}, file={:?})", self.scene.name, self.scene.file)
    }
}
