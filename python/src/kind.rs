//! `kind = "python"`: a controller written in Python, named in a scene by
//! `callable = "module:attribute"`, the table's other keys passed to it.

use crate::controller::{Failure, PyController};
use crate::scene::to_py;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use std::fmt;
use std::path::Path;
use std::sync::Arc;
use underarm::scene::{ControllerSettings, FieldError, Refusal, Scene, controller::Context};
use underarm_control::{ArmState, Command, Controller, Measurement, Report};

/// `[controller]` with `kind = "python"`: `callable` names a function `f(m, **keys)`, a class
/// `C(**keys)` (one instance a run, `reset()` then `step(m)`), or an object with `step(m,
/// **keys)` (a deep copy a run, `reset()` first if it has one); `keys` are the table's other
/// keys.
#[derive(serde::Deserialize, Clone)]
pub struct PythonSpec {
    /// `"module:attribute"` (the attribute may be dotted: `"pkg.mod:Class.method"`).
    callable: String,
    /// The table's other keys, passed to the callable as keyword arguments.
    #[serde(flatten)]
    keys: toml::Table,
    /// What `callable` names, imported when the scene is checked.
    #[serde(skip)]
    target: Option<Arc<Py<PyAny>>>,
}

impl fmt::Debug for PythonSpec {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.debug_struct("PythonSpec")
            .field("callable", &self.callable)
            .field("keys", &self.keys)
            .finish()
    }
}

/// Imports `module` (the scene's folder on `sys.path` while it does) and follows the dotted
/// `attribute`.
fn import<'py>(py: Python<'py>, name: &str, dir: &Path) -> Result<Bound<'py, PyAny>, String> {
    let Some((module, attribute)) = name.split_once(':') else {
        return Err(format!(
            "expected \"module:attribute\" (for example \"my_controllers:pd\"), got {name:?}"
        ));
    };
    let text = |e: PyErr| e.to_string();
    let path = py
        .import("sys")
        .and_then(|s| s.getattr("path"))
        .map_err(text)?;
    let dir = if dir.as_os_str().is_empty() {
        Path::new(".")
    } else {
        dir
    };
    let dir = dir.to_string_lossy().into_owned();
    path.call_method1("insert", (0, &dir)).map_err(text)?;
    let imported = py.import(module);
    path.call_method1("remove", (&dir,)).map_err(text)?;
    let mut found = imported
        .map_err(|e| format!("cannot import {module:?}: {e}"))?
        .into_any();
    for part in attribute.split('.') {
        found = found
            .getattr(part)
            .map_err(|_| format!("module {module:?} has no attribute {attribute:?}"))?;
    }
    let usable = found.is_callable() || found.hasattr("step").unwrap_or(false);
    if !usable {
        return Err(format!(
            "{name:?} is neither callable nor an object with step(m)"
        ));
    }
    Ok(found)
}

impl PythonSpec {
    /// The keys as keyword arguments (None when there are none).
    fn keywords<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        if self.keys.is_empty() {
            return Ok(None);
        }
        let d = PyDict::new(py);
        for (k, v) in &self.keys {
            d.set_item(k, to_py(py, v)?)?;
        }
        Ok(Some(d))
    }

    /// A fresh controller for one run, and the slot its first error goes to: a class is
    /// instantiated with the keys, an object deep-copied; either is `reset()` when it has
    /// `reset`.
    pub fn controller(&self, py: Python<'_>) -> PyResult<(PyController, Failure)> {
        let target = self
            .target
            .as_ref()
            .expect("a checked scene has imported its callable")
            .bind(py);
        let keys = self.keywords(py)?;
        let reset = |o: &Bound<'_, PyAny>| -> PyResult<()> {
            if let Ok(r) = o.getattr("reset")
                && r.is_callable()
            {
                r.call0()?;
            }
            Ok(())
        };
        if target.is_instance_of::<PyType>() {
            let object = target.call((), keys.as_ref())?;
            reset(&object)?;
            return Ok(PyController::new(object.getattr("step")?.unbind(), None));
        }
        if let Ok(step) = target.getattr("step")
            && step.is_callable()
        {
            let object = py.import("copy")?.call_method1("deepcopy", (target,))?;
            reset(&object)?;
            let step = object.getattr("step")?.unbind();
            return Ok(PyController::new(step, keys.map(Bound::unbind)));
        }
        Ok(PyController::new(
            target.clone().unbind(),
            keys.map(Bound::unbind),
        ))
    }
}

impl ControllerSettings for PythonSpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        let target = Python::attach(|py| import(py, &self.callable, ctx.dir).map(Bound::unbind))
            .map_err(|message| FieldError::new("callable", message))?;
        self.target = Some(Arc::new(target));
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        let (inner, failure) = Python::attach(|py| self.controller(py)).map_err(|e| {
            Refusal::at(
                "controller.callable",
                "python_error",
                format!("{} raised {e}", self.callable),
            )
        })?;
        Ok(Box::new(Watched {
            inner,
            failure,
            file: scene.file.clone(),
            told: false,
        }))
    }
}

/// A scene's Python controller where no caller watches its failure (the command line's runs,
/// sweeps, robustness): the exception's traceback goes to stderr, once, the NaN torque the
/// controller then answers stops the run as a divergence, and the summary's `python_error`
/// says what was raised, and at which step.
struct Watched {
    inner: PyController,
    failure: Failure,
    file: String,
    told: bool,
}

impl Controller for Watched {
    fn step(&mut self, m: &Measurement) -> Command {
        let cmd = self.inner.step(m);
        if !self.told
            && let Some((e, k)) = &*self.failure.lock().expect("never poisoned")
        {
            self.told = true;
            Python::attach(|py| {
                eprintln!(
                    "error: {}: the Python controller raised at step {k}:",
                    self.file
                );
                e.display(py);
            });
        }
        cmd
    }

    fn report(&self, _: &[ArmState], _: f64) -> Report {
        let mut report = Report::default();
        if let Some((e, k)) = &*self.failure.lock().expect("never poisoned") {
            report.text("python_error", format!("at step {k}: {e}"));
        }
        report
    }
}
