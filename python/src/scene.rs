//! `underarm.Scene`: a checked scene, its keys read and set by dotted path.

use crate::errors;
use crate::{external, resolved};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use std::path::{Path, PathBuf};

#[pyclass(module = "underarm._underarm", name = "Scene")]
#[derive(Clone)]
pub struct Scene {
    pub scene: underarm::scene::Scene,
}

/// A TOML value as Python's (tables as dicts, arrays as lists).
pub(crate) fn to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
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

impl Scene {
    /// Reads `text` with this module's kinds; a text without `[controller]` gets
    /// `kind = "external"` (the caller's controller).
    fn parse(py: Python<'_>, file: &str, text: &str, dir: &Path) -> PyResult<Scene> {
        let has_controller = text
            .parse::<toml::Table>()
            .map_or(true, |t| t.contains_key("controller"));
        let text = if has_controller {
            text.to_string()
        } else {
            format!("{text}{}", external::TABLE)
        };
        let scene = underarm::scene::Scene::parse_with(file, &text, dir, crate::kinds())
            .map_err(|e| errors::scene_error(py, &e))?;
        Ok(Scene { scene })
    }

    /// The scene's text as the user gave it (without the `[controller]` the bindings added).
    fn text(&self) -> String {
        let text = self.scene.to_toml();
        match text.strip_suffix(external::TABLE) {
            Some(given) if self.scene.controller.kind() == "external" => given.to_string(),
            _ => text,
        }
    }
}

#[pymethods]
impl Scene {
    /// Reads and checks a scene file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
        let kinds = crate::kinds();
        match underarm::scene::Scene::load_with(&path, kinds) {
            Ok(scene) => Ok(Scene { scene }),
            // Read (within the loader's limits) and without `[controller]`: the caller's.
            Err(e) if e.key.as_deref() == Some("controller") => {
                let text =
                    std::fs::read_to_string(&path).map_err(|_| errors::scene_error(py, &e))?;
                let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
                Scene::parse(py, &e.file, &text, &dir)
            }
            Err(e) => Err(errors::scene_error(py, &e)),
        }
    }

    /// Parses and checks a scene's text; `base_dir` resolves the relative paths inside it.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = PathBuf::from("."), file = "<toml>".to_string()))]
    fn from_toml(py: Python<'_>, text: &str, base_dir: PathBuf, file: String) -> PyResult<Scene> {
        Scene::parse(py, &file, text, &base_dir)
    }

    /// The scene as TOML text, the keys `set` so far included.
    fn to_toml(&self) -> String {
        self.text()
    }

    /// The value in force at a dotted key (`"brake.holding_torque"`): the file's, else the
    /// default, in SI units (angles in rad); None where the scene has none (`brake.*` without
    /// a `[brake]`). The keys of `[controller]` (but `kind`), `[sweep]` and the runners' tables
    /// are the text's (None where the file leaves them to their defaults). `is_set` says
    /// whether the file sets a key.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        let value = match resolved::value(&self.scene, key) {
            Some(v) => v,
            None => self.scene.get(key),
        };
        value.map(|v| to_py(py, &v)).transpose()
    }

    /// Whether the scene's text sets the dotted key (`set` counts as setting it).
    fn is_set(&self, key: &str) -> bool {
        let added = self.scene.controller.kind() == "external"
            && self.scene.to_toml().ends_with(external::TABLE)
            && (key == "controller" || key.starts_with("controller."));
        !added && self.scene.get(key).is_some()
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
            (self.text(), self.scene.dir.clone(), self.scene.file.clone()),
        ))
    }

    fn __repr__(&self) -> String {
        format!("Scene({:?}, file={:?})", self.scene.name, self.scene.file)
    }
}
