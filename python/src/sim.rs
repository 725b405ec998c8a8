//! `underarm.Sim`: a scene stepped from Python, one control period at a time, split as MuJoCo's
//! `mj_step1`/`mj_step2`: `sense()`, then `apply(torque, brake)`.

use crate::controller::PyMeasurement;
use crate::errors;
use crate::scene::Scene;
use crate::trace;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use underarm::brake::BrakeInitially;
use underarm::experiment::{Experiment, StepError};
use underarm_control::{ArmState, BrakeCommand, Command, Controller, Measurement};

/// The controller slot of a stepped experiment: the caller commands every step.
pub struct External;

impl Controller for External {
    fn step(&mut self, _: &Measurement) -> Command {
        Command::default()
    }
}

/// A fresh experiment on `scene` from `initial` (default: its `[initial]`) with `seed` (default:
/// its `seed`), commanded from outside.
pub fn experiment(
    scene: &underarm::scene::Scene,
    initial: Option<ArmState>,
    seed: Option<u64>,
) -> Experiment {
    Experiment::builder(&variant(scene, initial, seed))
        .controller(Box::new(External))
        .build()
        .expect("a caller's controller refuses no plan")
}

/// `scene` started from `initial` (default: its `[initial]`) with `seed` (default: its `seed`).
pub fn variant(
    scene: &underarm::scene::Scene,
    initial: Option<ArmState>,
    seed: Option<u64>,
) -> underarm::scene::Scene {
    let mut s = scene.clone();
    if let Some(state) = initial {
        s.initial = state;
    }
    if let Some(seed) = seed {
        s.timing.seed = seed;
    }
    s
}

/// The brake command a scene starts with: engage where its brake starts holding.
fn scene_brake(scene: &underarm::scene::Scene) -> BrakeCommand {
    match scene.brake {
        Some(b) if b.initially == BrakeInitially::Holding => BrakeCommand::Engage,
        _ => BrakeCommand::Release,
    }
}

pub fn state_tuple(s: ArmState) -> (f64, f64, f64, f64) {
    (s.phi, s.psi, s.phi_dot, s.psi_dot)
}

pub fn arm_state((phi, psi, phi_dot, psi_dot): (f64, f64, f64, f64)) -> ArmState {
    ArmState {
        phi,
        psi,
        phi_dot,
        psi_dot,
    }
}

#[pyclass(module = "underarm._underarm", name = "Sim", unsendable)]
pub struct Sim {
    scene: Scene,
    exp: Experiment,
    /// Why the plant stopped, once it has.
    diverged: Option<StepError>,
    /// Seconds spent stepping since the last reset (the summary's wall time).
    wall_time: f64,
}

impl Sim {
    /// The experiment being stepped (for the renderer).
    pub(crate) fn experiment(&self) -> &Experiment {
        &self.exp
    }
}

#[pymethods]
impl Sim {
    #[new]
    fn new(scene: PyRef<'_, Scene>) -> Sim {
        let scene = scene.clone();
        let exp = experiment(&scene.scene, None, None);
        Sim {
            scene,
            exp,
            diverged: None,
            wall_time: 0.0,
        }
    }

    /// Starts again at t = 0 from `state` (default: the scene's `[initial]`), the sensors
    /// seeded with `seed` (default: the scene's `seed`); returns the first measurement.
    #[pyo3(signature = (state = None, seed = None))]
    fn reset(&mut self, state: Option<(f64, f64, f64, f64)>, seed: Option<u64>) -> PyMeasurement {
        self.exp = experiment(&self.scene.scene, state.map(arm_state), seed);
        self.diverged = None;
        self.wall_time = 0.0;
        PyMeasurement::from(&self.exp.sense())
    }

    /// What the sensors read at the start of this control period.
    fn sense(&mut self) -> PyMeasurement {
        PyMeasurement::from(&self.exp.sense())
    }

    /// Holds `torque` (joint 1's, N m, before the actuator's limit), `torque2` (joint 2's motor,
    /// default 0) and the brake command (`"engage"` or `"release"`; default: the scene's,
    /// "engage" where `brake.initially = "holding"`, else "release") for one control period; a
    /// torque for an undriven joint is not applied. Raises `underarm.Diverged` when the plant
    /// runs away.
    #[pyo3(signature = (torque, brake = None, torque2 = 0.0))]
    fn apply(
        &mut self,
        py: Python<'_>,
        torque: f64,
        brake: Option<&Bound<'_, PyAny>>,
        torque2: f64,
    ) -> PyResult<()> {
        if let Some(e) = &self.diverged {
            return Err(errors::diverged(py, e.to_string()));
        }
        let brake = brake
            .map(crate::controller::brake)
            .transpose()?
            .unwrap_or_else(|| scene_brake(&self.scene.scene));
        let start = std::time::Instant::now();
        let applied = self.exp.apply(Command {
            torque,
            torque2,
            brake,
        });
        self.wall_time += start.elapsed().as_secs_f64();
        applied.map_err(|e| {
            let err = errors::diverged(py, e.to_string());
            self.diverged = Some(e);
            err
        })
    }

    /// `apply` then `sense`: the measurement at the start of the next period (the brake's
    /// default as `apply`'s).
    #[pyo3(signature = (torque, brake = None, torque2 = 0.0))]
    fn step(
        &mut self,
        py: Python<'_>,
        torque: f64,
        brake: Option<&Bound<'_, PyAny>>,
        torque2: f64,
    ) -> PyResult<PyMeasurement> {
        self.apply(py, torque, brake, torque2)?;
        Ok(self.sense())
    }

    /// The true state `(phi, psi, phi_dot, psi_dot)`; setting it moves the plant there.
    #[getter]
    fn state(&self) -> (f64, f64, f64, f64) {
        state_tuple(self.exp.state())
    }

    #[setter]
    fn set_state(&mut self, state: (f64, f64, f64, f64)) {
        self.exp.set_state(arm_state(state));
    }

    /// The scene's `[initial]` state.
    #[getter]
    fn initial(&self) -> (f64, f64, f64, f64) {
        state_tuple(self.scene.scene.initial)
    }

    /// The brake command the scene starts with: `"engage"` where `[brake] initially =
    /// "holding"`, else `"release"` (a scene without `[brake]` included).
    #[getter]
    fn initial_brake(&self) -> &'static str {
        let holding = self
            .scene
            .scene
            .brake
            .is_some_and(|b| b.initially == underarm::brake::BrakeInitially::Holding);
        if holding { "engage" } else { "release" }
    }

    /// s: the start of the next control period.
    #[getter]
    fn t(&self) -> f64 {
        self.exp.t()
    }

    /// Whether the scene's duration has been run (or the plant diverged).
    #[getter]
    fn done(&self) -> bool {
        self.exp.is_done() || self.diverged.is_some()
    }

    #[getter]
    fn scene(&self) -> Scene {
        self.scene.clone()
    }

    /// `summary.json`'s content for the steps run so far.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let result = self
            .exp
            .results_so_far(self.wall_time, self.diverged.clone());
        trace::json(py, &underarm::output::summary(&result))
    }

    /// `trace.csv`'s columns for the steps run so far.
    fn trace<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        trace::columns(py, self.exp.trace())
    }
}
