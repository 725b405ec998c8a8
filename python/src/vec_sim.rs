//! `underarm.VecSim`: many arms of one scene, stepped together in Rust (in parallel, the GIL
//! released), for vectorized environments.

use crate::controller::PyMeasurement;
use crate::scene::Scene;
use crate::sim::{arm_state, experiment};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use underarm::experiment::Experiment;
use underarm_control::{BrakeCommand, Command, Measurement};

/// Every arm's measurement `(n, 4)` and whether it has diverged.
type Stepped<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

struct Arm {
    exp: Experiment,
    measured: Measurement,
    diverged: bool,
}

impl Arm {
    fn new(scene: &underarm::scene::Scene, initial: Option<[f64; 4]>, seed: Option<u64>) -> Arm {
        let mut exp = experiment(
            scene,
            initial.map(|s| arm_state((s[0], s[1], s[2], s[3]))),
            seed,
        );
        let measured = exp.sense();
        Arm {
            exp,
            measured,
            diverged: false,
        }
    }
}

#[pyclass(module = "underarm._underarm", name = "VecSim", unsendable)]
pub struct VecSim {
    scene: Scene,
    arms: Vec<Arm>,
}

fn check_len(name: &str, got: usize, n: usize) -> PyResult<()> {
    if got == n {
        Ok(())
    } else {
        Err(PyValueError::new_err(format!(
            "expected {n} values in `{name}` (one per arm), got {got}"
        )))
    }
}

#[pymethods]
impl VecSim {
    #[new]
    fn new(scene: PyRef<'_, Scene>, n: usize) -> VecSim {
        let scene = scene.clone();
        let arms = (0..n).map(|_| Arm::new(&scene.scene, None, None)).collect();
        VecSim { scene, arms }
    }

    fn __len__(&self) -> usize {
        self.arms.len()
    }

    #[getter]
    fn scene(&self) -> Scene {
        self.scene.clone()
    }

    /// The scene's `[initial]` state for every arm, `(n, 4)`.
    fn initial_states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = self.scene.scene.initial;
        let row = vec![s.phi, s.psi, s.phi_dot, s.psi_dot];
        PyArray2::from_vec2(py, &vec![row; self.arms.len()]).expect("rows of equal length")
    }

    /// Restarts the arms where `which` is true from `states` (`(n, 4)`), their sensors seeded
    /// by `seeds` (default: the scene's seed); returns every arm's measurement, `(n, 4)`.
    #[pyo3(signature = (states, which, seeds = None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        states: PyReadonlyArray2<'py, f64>,
        which: PyReadonlyArray1<'py, bool>,
        seeds: Option<PyReadonlyArray1<'py, i64>>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let n = self.arms.len();
        let states = states.as_array();
        let which = which.as_slice()?;
        check_len("states", states.nrows(), n)?;
        check_len("which", which.len(), n)?;
        let seeds: Option<Vec<i64>> = seeds
            .map(|s| s.as_slice().map(<[i64]>::to_vec))
            .transpose()?;
        if let Some(s) = &seeds {
            check_len("seeds", s.len(), n)?;
        }
        let rows: Vec<[f64; 4]> = states
            .rows()
            .into_iter()
            .map(|r| [r[0], r[1], r[2], r[3]])
            .collect();
        let scene = &self.scene.scene;
        py.detach(|| {
            self.arms.par_iter_mut().enumerate().for_each(|(i, arm)| {
                if which[i] {
                    *arm = Arm::new(scene, Some(rows[i]), seeds.as_ref().map(|s| s[i] as u64));
                }
            })
        });
        Ok(self.measurements(py))
    }

    /// One control period for the arms where `active` is true: `torques` (joint 1's motor, N m),
    /// `brakes` (true: engage) and `torques2` (joint 2's motor, N m; default: 0 for every arm),
    /// as `Sim.apply` takes them. Returns every arm's measurement `(n, 4)` and whether it has
    /// diverged.
    #[pyo3(signature = (torques, brakes, active, torques2 = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        torques: PyReadonlyArray1<'py, f64>,
        brakes: PyReadonlyArray1<'py, bool>,
        active: PyReadonlyArray1<'py, bool>,
        torques2: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Stepped<'py>> {
        let n = self.arms.len();
        let (torques, brakes, active) =
            (torques.as_slice()?, brakes.as_slice()?, active.as_slice()?);
        check_len("torques", torques.len(), n)?;
        check_len("brakes", brakes.len(), n)?;
        check_len("active", active.len(), n)?;
        let zeros = vec![0.0; n];
        let torques2 = match &torques2 {
            Some(t) => t.as_slice()?,
            None => &zeros[..],
        };
        check_len("torques2", torques2.len(), n)?;
        py.detach(|| {
            self.arms.par_iter_mut().enumerate().for_each(|(i, arm)| {
                if !active[i] || arm.diverged {
                    return;
                }
                let brake = if brakes[i] {
                    BrakeCommand::Engage
                } else {
                    BrakeCommand::Release
                };
                match arm.exp.apply(Command {
                    torque: torques[i],
                    torque2: torques2[i],
                    brake,
                }) {
                    Ok(()) => arm.measured = arm.exp.sense(),
                    Err(_) => arm.diverged = true,
                }
            })
        });
        let diverged: Vec<bool> = self.arms.iter().map(|a| a.diverged).collect();
        Ok((self.measurements(py), PyArray1::from_vec(py, diverged)))
    }

    /// Every arm's true state, `(n, 4)`.
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .arms
            .iter()
            .map(|a| {
                let s = a.exp.state();
                vec![s.phi, s.psi, s.phi_dot, s.psi_dot]
            })
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows of equal length")
    }

    /// Whether each arm has run the scene's duration.
    fn done<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_iter(py, self.arms.iter().map(|a| a.exp.is_done()))
    }

    /// The measurement of arm `i`.
    fn measurement(&self, i: usize) -> PyResult<PyMeasurement> {
        self.arms
            .get(i)
            .map(|a| PyMeasurement::from(&a.measured))
            .ok_or_else(|| PyValueError::new_err(format!("no arm {i} of {}", self.arms.len())))
    }
}

impl VecSim {
    /// The arms' experiments, in order (for the renderer).
    pub(crate) fn experiments(&self) -> Vec<&Experiment> {
        self.arms.iter().map(|a| &a.exp).collect()
    }

    fn measurements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .arms
            .iter()
            .map(|a| {
                let m = a.measured;
                vec![m.phi, m.psi, m.phi_dot, m.psi_dot]
            })
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows of equal length")
    }
}
