//! `underarm.Renderer`: frames of stepped arms drawn off-screen by the library's renderer
//! (wgpu: a GPU, or Mesa's lavapipe on the CPU), for the Gymnasium environments' `render()`.

use crate::sim::Sim;
use crate::vec_sim::VecSim;
use numpy::{PyArray3, PyReadonlyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use underarm::brake::{BrakeInitially, BrakeState};
use underarm::experiment::Experiment;
use underarm::kinematics::joints;
use underarm::render::{ArmPose, Frame, Offscreen};

/// How much of the end point's past the trail shows, s (as `underarm render` draws it).
const TRAIL_SECONDS: f64 = 1.0;
/// Points in the trail over that time.
const TRAIL_POINTS: usize = 100;

#[pyclass(module = "underarm._underarm", name = "Renderer", unsendable)]
pub struct Renderer {
    gpu: Offscreen,
    /// `[width, height]`, pixels.
    size: [u32; 2],
}

/// The arm of `exp` as it is now: the true angles, the brake's state and the torque of the last
/// period (before the first: as the scene starts them), `desired` as the ghost arm.
fn pose(exp: &Experiment, desired: Option<(f64, f64)>) -> ArmPose {
    let scene = exp.scene();
    let s = exp.state();
    let last = exp.trace().samples.last();
    let starts_holding = scene
        .brake
        .is_some_and(|b| b.initially == BrakeInitially::Holding);
    let brake = match last {
        Some(sample) => sample.brake,
        None if starts_holding => BrakeState::Holding,
        None => BrakeState::Released,
    };
    ArmPose {
        lengths: [scene.arm.link1.length, scene.arm.link2.length],
        phi: s.phi,
        psi: s.psi,
        brake,
        torque: last.map_or(0.0, |x| x.tau),
        torque_limit: scene.actuator.torque_limit,
        torque2: last.map_or(0.0, |x| x.tau2),
        motors: scene.joints.map(|j| j.is_driven()),
        brake_joint: scene.brake.map_or(2, |b| b.joint),
        desired,
        t: exp.t(),
        phase: last.map_or("", |x| x.phase).to_string(),
        down: scene.arm.gravity.down,
        energy: {
            let model = scene.arm.model();
            model.has_gravity().then(|| model.energy(&s))
        },
    }
}

/// The end point over the last [`TRAIL_SECONDS`] of `exp`'s samples, oldest first, ending where
/// the arm is now.
fn trail(exp: &Experiment, pose: &ArmPose) -> Vec<(f64, f64)> {
    let samples = &exp.trace().samples;
    let span = (TRAIL_SECONDS / exp.scene().timing.control_period).round() as usize;
    let start = samples.len().saturating_sub(span);
    let every = (span / TRAIL_POINTS).max(1);
    samples[start..]
        .iter()
        .step_by(every)
        .map(|x| joints(pose.lengths, x.truth.phi, x.truth.psi)[2])
        .chain(std::iter::once(pose.joints()[2]))
        .collect()
}

fn image<'py>(
    py: Python<'py>,
    frame: &Frame,
    size: [u32; 2],
) -> PyResult<Bound<'py, PyArray3<u8>>> {
    let [w, h] = size.map(|x| x as usize);
    let rgb = numpy::ndarray::Array3::from_shape_vec((h, w, 3), frame.rgb())
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(PyArray3::from_owned_array(py, rgb))
}

impl Renderer {
    fn draw<'py>(
        &mut self,
        py: Python<'py>,
        exp: &Experiment,
        desired: Option<(f64, f64)>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let pose = pose(exp, desired);
        let frame = self
            .gpu
            .render(&pose, &trail(exp, &pose))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        image(py, &frame, self.size)
    }
}

#[pymethods]
impl Renderer {
    /// A `width` x `height` off-screen renderer on the first graphics adapter found (no display
    /// needed). Raises `RuntimeError` saying what to install where there is none.
    #[new]
    #[pyo3(signature = (width = 640, height = 480))]
    fn new(width: u32, height: u32) -> PyResult<Renderer> {
        let gpu =
            Offscreen::new(width, height).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(Renderer {
            gpu,
            size: [width, height],
        })
    }

    /// `sim`'s arm now, as an RGB array `(height, width, 3)` of `uint8`: the arm, its brake's
    /// state, the torque, the end point's last second; `target` `(phi, psi)` as a ghost arm.
    #[pyo3(signature = (sim, target = None))]
    fn frame<'py>(
        &mut self,
        py: Python<'py>,
        sim: PyRef<'_, Sim>,
        target: Option<(f64, f64)>,
    ) -> PyResult<Bound<'py, PyArray3<u8>>> {
        self.draw(py, sim.experiment(), target)
    }

    /// Each arm of `sims` as [`Renderer::frame`] draws one; `targets` `(n, 2)` as ghosts.
    #[pyo3(signature = (sims, targets = None))]
    fn frames<'py>(
        &mut self,
        py: Python<'py>,
        sims: PyRef<'_, VecSim>,
        targets: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Vec<Bound<'py, PyArray3<u8>>>> {
        let exps = sims.experiments();
        let targets = targets.map(|t| t.as_array().to_owned());
        if let Some(t) = &targets
            && (t.nrows() != exps.len() || t.ncols() != 2)
        {
            return Err(PyValueError::new_err(format!(
                "expected targets of shape ({}, 2), got {:?}",
                exps.len(),
                t.shape()
            )));
        }
        exps.iter()
            .enumerate()
            .map(|(i, exp)| {
                let desired = targets.as_ref().map(|t| (t[[i, 0]], t[[i, 1]]));
                self.draw(py, exp, desired)
            })
            .collect()
    }

    /// `(width, height)` of the frames, pixels.
    #[getter]
    fn shape(&self) -> (u32, u32) {
        let [w, h] = self.size;
        (w, h)
    }
}
