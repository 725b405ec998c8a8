//! `underarm.Scene`: a scene file's text and the checked scene it gives.

use crate::errors;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

#[pyclass(module = "underarm._underarm", name = "Scene")]
#[derive(Clone)]
pub struct Scene {
    /// The TOML text the scene was read from (with the overrides `set` made).
    pub text: String,
    /// Resolves relative paths inside the scene.
    pub dir: PathBuf,
    pub scene: underarm::scene::Scene,
}

impl Scene {
    pub fn parse(py: Python<'_>, file: &str, text: String, dir: PathBuf) -> PyResult<Scene> {
        let scene = underarm::scene::Scene::parse(file, &text, &dir)
            .map_err(|e| errors::scene_error(py, &e))?;
        Ok(Scene { text, dir, scene })
    }
}

#[pymethods]
impl Scene {
    /// Reads and checks a scene file.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Scene> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(&path).map_err(|e| {
            let e = underarm::scene::SceneError {
                file: file.clone(),
                line: None,
                key: None,
                message: format!("cannot read the scene: {e}"),
            };
            errors::scene_error(py, &e)
        })?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Scene::parse(py, &file, text, dir)
    }

    /// Parses and checks a scene's text; `base_dir` resolves the relative paths inside it.
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = PathBuf::from(".")))]
    fn from_toml(py: Python<'_>, text: String, base_dir: PathBuf) -> PyResult<Scene> {
        Scene::parse(py, "<toml>", text, base_dir)
    }

    /// The scene as TOML text, overrides included.
    fn to_toml(&self) -> String {
        self.text.clone()
    }

    #[getter]
    fn name(&self) -> String {
        self.scene.name.clone()
    }

    #[getter]
    fn file(&self) -> String {
        self.scene.file.clone()
    }

    /// Seconds.
    #[getter]
    fn duration(&self) -> f64 {
        self.scene.duration
    }

    /// Seconds between controller calls.
    #[getter]
    fn control_period(&self) -> f64 {
        self.scene.control_period
    }

    /// Control periods in a full run.
    #[getter]
    fn steps(&self) -> usize {
        self.scene.steps()
    }

    /// N m: the actuator clips the commanded torque here.
    #[getter]
    fn torque_limit(&self) -> f64 {
        self.scene.torque_limit
    }

    /// The controller kind the file names.
    #[getter]
    fn controller_kind(&self) -> &'static str {
        self.scene.controller.kind()
    }

    fn __repr__(&self) -> String {
        format!("Scene({:?}, file={:?})", self.scene.name, self.scene.file)
    }
}
