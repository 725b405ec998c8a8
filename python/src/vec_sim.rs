//! `underarm.VecSim`: many arms of one scene, stepped together in Rust: in lockstep on shared
//! Rapier worlds (one a thread, in parallel, the GIL released), each arm bit for bit as a `Sim`
//! of its own given the same calls.

use crate::controller::PyMeasurement;
use crate::scene::Scene;
use crate::sim::{External, arm_state, variant};
use crate::trace;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use underarm::commanded::{World, world_sizes};
use underarm::experiment::Experiment;
use underarm_control::{BrakeCommand, Command, Measurement};

/// Every arm's measurement `(n, 4)` and whether it has diverged.
type Stepped<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// What the bindings keep of an arm beside its experiment.
#[derive(Clone, Copy)]
struct Arm {
    measured: Measurement,
    diverged: bool,
}

/// Arms on one world: the world's runs and, in the same order, what is kept of each.
struct Group {
    world: World,
    arms: Vec<Arm>,
}

impl Group {
    fn new(scene: &underarm::scene::Scene, n: usize) -> Group {
        let mut world = World::new(scene);
        let arms = (0..n)
            .map(|i| {
                world
                    .push(scene, Box::new(External))
                    .expect("a caller's controller refuses no plan");
                Arm {
                    measured: world.get_mut(i).sense(),
                    diverged: false,
                }
            })
            .collect();
        Group { world, arms }
    }

    /// Restarts arm `i` from `initial` with `seed`.
    fn restart(
        &mut self,
        i: usize,
        scene: &underarm::scene::Scene,
        initial: [f64; 4],
        seed: Option<u64>,
    ) {
        let s = variant(
            scene,
            Some(arm_state((initial[0], initial[1], initial[2], initial[3]))),
            seed,
        );
        self.world
            .replace(i, &s, Box::new(External))
            .expect("a caller's controller refuses no plan");
        self.arms[i] = Arm {
            measured: self.world.get_mut(i).sense(),
            diverged: false,
        };
    }

    /// One period for the arms given a command; the others held where they are.
    fn apply(&mut self, commands: &[Option<Command>]) {
        let results = self.world.apply(commands);
        for (i, (result, cmd)) in results.into_iter().zip(commands).enumerate() {
            match result {
                Ok(()) if cmd.is_some() => self.arms[i].measured = self.world.get_mut(i).sense(),
                Ok(()) => {}
                Err(_) => self.arms[i].diverged = true,
            }
        }
    }
}

#[pyclass(module = "underarm._underarm", name = "VecSim", unsendable)]
pub struct VecSim {
    scene: Scene,
    /// The arms in order, in worlds of consecutive arms.
    groups: Vec<Group>,
    n: usize,
}

/// The `(n, 4)` array of `rows`.
fn rows_array<'py>(
    py: Python<'py>,
    rows: impl Iterator<Item = [f64; 4]>,
) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = rows.flatten().collect();
    let n = flat.len() / 4;
    PyArray1::from_vec(py, flat)
        .reshape([n, 4])
        .expect("4 values a row")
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
    fn new(py: Python<'_>, scene: PyRef<'_, Scene>, n: usize) -> VecSim {
        let scene = scene.clone();
        let sizes: Vec<usize> = world_sizes(n, rayon::current_num_threads()).collect();
        let groups = py.detach(|| {
            sizes
                .into_par_iter()
                .map(|size| Group::new(&scene.scene, size))
                .collect()
        });
        VecSim { scene, groups, n }
    }

    fn __len__(&self) -> usize {
        self.n
    }

    #[getter]
    fn scene(&self) -> Scene {
        self.scene.clone()
    }

    /// The scene's `[initial]` state for every arm, `(n, 4)`.
    fn initial_states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let s = self.scene.scene.initial;
        let row = [s.phi, s.psi, s.phi_dot, s.psi_dot];
        rows_array(py, std::iter::repeat_n(row, self.n))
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
        let n = self.n;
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
        let starts = starts(&self.groups);
        py.detach(|| {
            self.groups
                .par_iter_mut()
                .zip(starts)
                .for_each(|(group, start)| {
                    for j in 0..group.arms.len() {
                        let i = start + j;
                        if which[i] {
                            let seed = seeds.as_ref().map(|s| s[i] as u64);
                            group.restart(j, scene, rows[i], seed);
                        }
                    }
                })
        });
        Ok(self.measurements(py))
    }

    /// One control period for the arms where `active` is true: `torques` (joint 1's motor, N m),
    /// `brakes` (true: engage) and `torques2` (joint 2's motor, N m; default: 0 for every arm),
    /// as `Sim.apply` takes them; every other arm (and one that has diverged) stays exactly
    /// where it is. Returns every arm's measurement `(n, 4)` and whether it has diverged.
    #[pyo3(signature = (torques, brakes, active, torques2 = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        torques: PyReadonlyArray1<'py, f64>,
        brakes: PyReadonlyArray1<'py, bool>,
        active: PyReadonlyArray1<'py, bool>,
        torques2: Option<PyReadonlyArray1<'py, f64>>,
    ) -> PyResult<Stepped<'py>> {
        let n = self.n;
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
        let starts = starts(&self.groups);
        py.detach(|| {
            self.groups
                .par_iter_mut()
                .zip(starts)
                .for_each(|(group, start)| {
                    let commands: Vec<Option<Command>> = (start..start + group.arms.len())
                        .map(|i| {
                            (active[i] && !group.arms[i - start].diverged)
                                .then(|| command(torques[i], torques2[i], brakes[i]))
                        })
                        .collect();
                    group.apply(&commands);
                })
        });
        let diverged = PyArray1::from_iter(py, self.arms().map(|a| a.diverged));
        Ok((self.measurements(py), diverged))
    }

    /// Every arm's true state, `(n, 4)`.
    fn states<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows = self.experiments().into_iter().map(|e| {
            let s = e.state();
            [s.phi, s.psi, s.phi_dot, s.psi_dot]
        });
        rows_array(py, rows)
    }

    /// Whether each arm has run the scene's duration.
    fn done<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<bool>> {
        PyArray1::from_iter(py, self.experiments().into_iter().map(Experiment::is_done))
    }

    /// The measurement of arm `i`.
    fn measurement(&self, i: usize) -> PyResult<PyMeasurement> {
        self.arms()
            .nth(i)
            .map(|a| PyMeasurement::from(&a.measured))
            .ok_or_else(|| no_arm(i, self.n))
    }

    /// `trace.csv`'s columns for arm `i`'s steps since its last reset (`Sim.trace`'s).
    fn trace<'py>(&self, py: Python<'py>, i: usize) -> PyResult<Bound<'py, PyDict>> {
        let exps = self.experiments();
        let exp = exps.get(i).ok_or_else(|| no_arm(i, self.n))?;
        trace::columns(py, exp.trace())
    }
}

fn no_arm(i: usize, n: usize) -> PyErr {
    PyValueError::new_err(format!("no arm {i} of {n}"))
}

/// The command of a period: `torque` held, the brake engaged where `brake`.
fn command(torque: f64, torque2: f64, brake: bool) -> Command {
    Command {
        torque,
        torque2,
        brake: if brake {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        },
    }
}

/// The index of each group's first arm.
fn starts(groups: &[Group]) -> Vec<usize> {
    groups
        .iter()
        .scan(0, |next, g| {
            let start = *next;
            *next += g.arms.len();
            Some(start)
        })
        .collect()
}

impl VecSim {
    /// The arms' experiments, in order (for the renderer).
    pub(crate) fn experiments(&self) -> Vec<&Experiment> {
        self.groups
            .iter()
            .flat_map(|g| (0..g.arms.len()).map(|j| g.world.get(j)))
            .collect()
    }

    fn arms(&self) -> impl Iterator<Item = &Arm> {
        self.groups.iter().flat_map(|g| &g.arms)
    }

    fn measurements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows = self.arms().map(|a| {
            let m = a.measured;
            [m.phi, m.psi, m.phi_dot, m.psi_dot]
        });
        rows_array(py, rows)
    }
}
