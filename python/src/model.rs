//! `underarm.Model`: a scene's arm model (the control crate's [`ArmModel`], its forward and
//! inverse dynamics and linearization), vectorized over numpy arrays of states.

use crate::scene::Scene;
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use underarm_control::dynamics::Actuation;
use underarm_control::nalgebra::Vector2;
use underarm_control::{ArmModel, ArmState};

/// `Model(scene)`: the model of the scene's arm, its links, joint-1 rotor inertia, friction,
/// `[plant]` gravity and `down`, and its motors (the joints with `mode = "motor"`), defaults
/// included. Every method takes numpy arrays of one state or `N` (docs/python.md, "The
/// model"). A ValueError for an arm the model does not describe: a compliant gear
/// (`[arm.gear]`, a third degree of freedom) or a joint-2 rotor (`[arm.joint2]
/// rotor_inertia`).
#[pyclass(module = "underarm._underarm", name = "Model", frozen)]
pub struct Model {
    model: ArmModel,
    act: Actuation,
    name: String,
}

/// An argument as rows of `width` numbers: `(width,)` (one, `n` None) or `(N, width)`.
struct Rows {
    data: Vec<f64>,
    width: usize,
    n: Option<usize>,
}

impl Rows {
    /// `v` (anything `numpy.asarray` takes) as rows; a ValueError naming `name` and the shape
    /// expected (`what` says what a row is) for any other shape.
    fn read(v: &Bound<'_, PyAny>, name: &str, width: usize, what: &str) -> PyResult<Rows> {
        let py = v.py();
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", "float64")?;
        let array = py
            .import("numpy")?
            .call_method("asarray", (v,), Some(&kwargs))?;
        let array: PyReadonlyArrayDyn<'_, f64> = array.extract()?;
        let shape = array.shape().to_vec();
        let n = match shape[..] {
            [w] if w == width => None,
            [n, w] if w == width => Some(n),
            _ => {
                let got = match &shape[..] {
                    [one] => format!("({one},)"),
                    dims => format!(
                        "({})",
                        dims.iter()
                            .map(usize::to_string)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                };
                return Err(PyValueError::new_err(format!(
                    "expected `{name}` of shape ({width},) or (N, {width}) ({what}), got shape \
                     {got}"
                )));
            }
        };
        Ok(Rows {
            data: array.as_array().iter().copied().collect(),
            width,
            n,
        })
    }

    fn row(&self, i: usize) -> &[f64] {
        let i = if self.n.is_some() { i } else { 0 };
        &self.data[i * self.width..(i + 1) * self.width]
    }
}

/// The batch size of arguments read together: the `N` they share (None when none is
/// batched); an unbatched one goes with every row.
fn batch(args: &[(&str, &Rows)]) -> PyResult<Option<usize>> {
    let mut found: Option<(&str, usize)> = None;
    for &(name, rows) in args {
        match (found, rows.n) {
            (Some((first, n)), Some(m)) if n != m => {
                return Err(PyValueError::new_err(format!(
                    "expected `{first}` and `{name}` with the same number of rows N (or one of \
                     them a single row), got {n} and {m}"
                )));
            }
            (None, Some(m)) => found = Some((name, m)),
            _ => {}
        }
    }
    Ok(found.map(|(_, n)| n))
}

/// `f` of every row, as an array of shape `(N, *each)` (or `each` for one unbatched row).
fn map<'py>(
    py: Python<'py>,
    n: Option<usize>,
    each: &[usize],
    f: impl Fn(usize) -> Vec<f64>,
) -> Bound<'py, PyAny> {
    let rows = n.unwrap_or(1);
    let data: Vec<f64> = (0..rows).flat_map(f).collect();
    let shape: Vec<usize> = n.into_iter().chain(each.iter().copied()).collect();
    ArrayD::from_shape_vec(IxDyn(&shape), data)
        .expect("every row has the shape's size")
        .into_pyarray(py)
        .into_any()
}

fn state(x: &[f64]) -> ArmState {
    ArmState::from([x[0], x[1], x[2], x[3]])
}

fn pair(q: &[f64], q_dot: &[f64]) -> ArmState {
    ArmState::from([q[0], q[1], q_dot[0], q_dot[1]])
}

const STATE: &str = "the state [phi, psi, phi_dot, psi_dot]";
const ANGLES: &str = "the joint angles [phi, psi]";
const RATES: &str = "the joint rates [phi_dot, psi_dot]";
const ACCELERATIONS: &str = "the joint accelerations [phi_ddot, psi_ddot]";

impl Model {
    /// `u` as rows of one torque per motor.
    fn inputs(&self, v: &Bound<'_, PyAny>) -> PyResult<Rows> {
        let m = self.act.motors();
        Rows::read(
            v,
            "u",
            m,
            &format!("one torque per motor, N m: the arm has {m}"),
        )
    }
}

#[pymethods]
impl Model {
    /// The model of `scene`'s arm (the class's doc says what it holds and refuses).
    #[new]
    fn new(scene: PyRef<'_, Scene>) -> PyResult<Model> {
        let s = &scene.scene;
        if s.gear.is_some() {
            return Err(PyValueError::new_err(format!(
                "{}: the arm has a compliant gear (`[arm.gear]`), a degree of freedom \
                 underarm.Model does not have",
                s.file
            )));
        }
        if s.joint2_rotor_inertia != 0.0 {
            return Err(PyValueError::new_err(format!(
                "{}: the arm has a joint-2 rotor (`arm.joint2.rotor_inertia`), which \
                 underarm.Model does not have",
                s.file
            )));
        }
        Ok(Model {
            model: s.arm.model(),
            act: Actuation(s.joints.map(|m| m.is_driven())),
            name: s.name.clone(),
        })
    }

    /// The number of motors `m`: the width of every input `u` and of `B`.
    #[getter]
    fn motors(&self) -> usize {
        self.act.motors()
    }

    /// The driven joints (1: joint 1, 2: joint 2), from the base out: motor `i` drives
    /// `driven[i]`.
    #[getter]
    fn driven(&self) -> Vec<usize> {
        self.act.driven().iter().map(|j| j + 1).collect()
    }

    /// `M(q)`, kg m^2: `q` `(2,)` or `(N, 2)`, out `(2, 2)` or `(N, 2, 2)`.
    fn mass_matrix<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q_rows = Rows::read(q, "q", 2, ANGLES)?;
        Ok(map(q.py(), q_rows.n, &[2, 2], |i| {
            let m = self.model.mass_matrix(q_rows.row(i)[1]);
            vec![m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
        }))
    }

    /// The Coriolis and centrifugal torques `C(q, q') q'`, N m: `(2,)` or `(N, 2)`.
    fn coriolis<'py>(
        &self,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q_rows = Rows::read(q, "q", 2, ANGLES)?;
        let qd = Rows::read(qdot, "qdot", 2, RATES)?;
        let n = batch(&[("q", &q_rows), ("qdot", &qd)])?;
        Ok(map(q.py(), n, &[2], |i| {
            let b = self.model.bias(&pair(q_rows.row(i), qd.row(i)));
            vec![b.x, b.y]
        }))
    }

    /// The gravity torques `dV/dq` (what holds the arm still), N m: `(2,)` or `(N, 2)`.
    fn gravity<'py>(&self, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let q_rows = Rows::read(q, "q", 2, ANGLES)?;
        Ok(map(q.py(), q_rows.n, &[2], |i| {
            let r = q_rows.row(i);
            let g = self.model.gravity(r[0], r[1]);
            vec![g.x, g.y]
        }))
    }

    /// The joints' friction torques `viscous q' + coulomb sgn(q')` (`sgn(0) = 0`), N m:
    /// `(2,)` or `(N, 2)`.
    fn friction<'py>(&self, qdot: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let qd = Rows::read(qdot, "qdot", 2, RATES)?;
        Ok(map(qdot.py(), qd.n, &[2], |i| {
            let f = self.model.friction(&pair(&[0.0, 0.0], qd.row(i)));
            vec![f.x, f.y]
        }))
    }

    /// `q'' = M^-1 (tau(u) - C q' - dV/dq - friction)`, rad/s^2, for the motors' torques `u`:
    /// `(2,)` or `(N, 2)`.
    fn forward_dynamics<'py>(
        &self,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let xs = Rows::read(x, "x", 4, STATE)?;
        let us = self.inputs(u)?;
        let n = batch(&[("x", &xs), ("u", &us)])?;
        Ok(map(x.py(), n, &[2], |i| {
            let acc = self
                .model
                .forward(&state(xs.row(i)), self.act.torques(us.row(i)));
            vec![acc.x, acc.y]
        }))
    }

    /// The torques at both joints `M q'' + C q' + dV/dq + friction`, N m, that give the
    /// accelerations `qddot`: `(2,)` or `(N, 2)`.
    fn inverse_dynamics<'py>(
        &self,
        q: &Bound<'py, PyAny>,
        qdot: &Bound<'py, PyAny>,
        qddot: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let q_rows = Rows::read(q, "q", 2, ANGLES)?;
        let qd = Rows::read(qdot, "qdot", 2, RATES)?;
        let qdd = Rows::read(qddot, "qddot", 2, ACCELERATIONS)?;
        let n = batch(&[("q", &q_rows), ("qdot", &qd), ("qddot", &qdd)])?;
        Ok(map(q.py(), n, &[2], |i| {
            let a = qdd.row(i);
            let tau = self
                .model
                .inverse(&pair(q_rows.row(i), qd.row(i)), Vector2::new(a[0], a[1]));
            vec![tau.x, tau.y]
        }))
    }

    /// Kinetic plus potential energy, J: a float, or `(N,)`.
    fn energy<'py>(&self, x: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let xs = Rows::read(x, "x", 4, STATE)?;
        let e = |i| self.model.energy(&state(xs.row(i)));
        match xs.n {
            None => Ok(e(0).into_pyobject(x.py())?.into_any()),
            n => Ok(map(x.py(), n, &[], |i| vec![e(i)])),
        }
    }

    /// The linearization `x' = A dx + B du` at `x` and `u`: `A` `(4, 4)` and `B` `(4, m)`, or
    /// `(N, 4, 4)` and `(N, 4, m)`. Analytic; the Coulomb friction's derivative is taken as 0.
    fn linearize<'py>(
        &self,
        x: &Bound<'py, PyAny>,
        u: &Bound<'py, PyAny>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let xs = Rows::read(x, "x", 4, STATE)?;
        let us = self.inputs(u)?;
        let n = batch(&[("x", &xs), ("u", &us)])?;
        let m = self.act.motors();
        let lin: Vec<_> = (0..n.unwrap_or(1))
            .map(|i| {
                self.model
                    .linearize(&state(xs.row(i)), self.act.torques(us.row(i)), self.act)
            })
            .collect();
        // Row-major, as numpy lays them out.
        let a = map(x.py(), n, &[4, 4], |i| {
            (0..16).map(|k| lin[i].a[(k / 4, k % 4)]).collect()
        });
        let b = map(x.py(), n, &[4, m], |i| {
            (0..4 * m).map(|k| lin[i].b[(k / m, k % m)]).collect()
        });
        Ok((a, b))
    }

    fn __repr__(&self) -> String {
        format!("Model({:?}, driven={:?})", self.name, self.driven())
    }
}
