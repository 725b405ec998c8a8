//! Iterative LQR (Li & Todorov 2004) for a four-state, one-input discrete system, with a box on
//! the input and the final state as an equality constraint.
//!
//! The box is the one-input case of Tassa, Mansard & Todorov 2014's box-QP: where the
//! unconstrained step would leave the box the input is clamped and its feedback gain is zero.
//! The final-state constraint `x_N = goal` is an augmented Lagrangian (multiplier `lambda`,
//! penalty `rho`), updated between iLQR solves until it holds to
//! [`Settings::final_tolerance`]. The dynamics' derivatives are central finite differences of the
//! step function (an offline optimizer: truncation about `h^2`, rounding about `eps / h`, `h` =
//! [`Settings::fd_step`]; they steer the iterations, the trajectory is the exact rollout).
//! Everything is deterministic: no randomness, a fixed order of operations.

use nalgebra::{Matrix4, RowVector4, Vector4};

/// A fixed-horizon problem: minimise `sum_k dt/2 ((x_k - goal)^T Q (x_k - goal) + r u_k^2)`
/// subject to `x_{k+1} = step(x_k, u_k)`, `|u_k| <= u_limit` and `x_N = goal`.
pub struct Problem<'a> {
    /// One step of the discrete dynamics: the next state from a state and a held input.
    pub step: &'a dyn Fn(&Vector4<f64>, f64) -> Vector4<f64>,
    /// The initial state `x_0`.
    pub start: Vector4<f64>,
    /// The final state the solution must reach, and the running cost's reference.
    pub goal: Vector4<f64>,
    /// Number of steps `N`.
    pub steps: usize,
    /// Step length, s (scales the running cost only).
    pub dt: f64,
    /// The running cost's state weights (the diagonal of `Q`).
    pub q: Vector4<f64>,
    /// The running cost's input weight `r`.
    pub r: f64,
    /// The box on the input: `|u| <= u_limit`.
    pub u_limit: f64,
}

/// The solver's iteration limits and tolerances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Finite-difference step for the dynamics' derivatives; default: 1e-6.
    pub fd_step: f64,
    /// iLQR iterations per augmented-Lagrangian round at most; default: 500.
    pub iterations: usize,
    /// Augmented-Lagrangian rounds at most; default: 30.
    pub rounds: usize,
    /// An iLQR solve stops when an accepted step lowers the cost by less than this fraction;
    /// default: 1e-10.
    pub cost_tolerance: f64,
    /// The largest component of `x_N - goal` accepted, rad and rad/s; default: 1e-8.
    pub final_tolerance: f64,
    /// The first penalty `rho`; default: 10.
    pub penalty: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            fd_step: 1e-6,
            iterations: 500,
            rounds: 30,
            cost_tolerance: 1e-10,
            final_tolerance: 1e-8,
            penalty: 10.0,
        }
    }
}

/// A locally optimal trajectory and its feedback.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// The states `x_0 .. x_N` (`N + 1` of them).
    pub states: Vec<Vector4<f64>>,
    /// The inputs `u_0 .. u_{N-1}`, each within the box.
    pub inputs: Vec<f64>,
    /// The feedback gains about the solution (a backward pass on it): `u = u_k + K_k (x - x_k)`
    /// near the trajectory; zero where the input is clamped.
    pub gains: Vec<RowVector4<f64>>,
    /// The feedforward steps `k_k` of that backward pass (near zero at convergence).
    pub feedforward: Vec<f64>,
    /// iLQR iterations, all rounds together.
    pub iterations: usize,
    /// Augmented-Lagrangian rounds.
    pub rounds: usize,
}

/// Why no solution was found.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum Error {
    /// The final state stayed too far from the goal.
    #[error(
        "the final state stayed {error:e} from the goal after {rounds} rounds (tolerance {tolerance:e})"
    )]
    FinalState {
        /// The largest component of `x_N - goal` reached.
        error: f64,
        /// The rounds run.
        rounds: usize,
        /// [`Settings::final_tolerance`].
        tolerance: f64,
    },
    /// The problem is malformed (no steps, a non-positive limit or weight).
    #[error("bad problem: {0}")]
    Problem(&'static str),
}

/// The dynamics' Jacobians `A = df/dx`, `B = df/du` at `(x, u)` by central differences.
fn jacobians(problem: &Problem, x: &Vector4<f64>, u: f64, h: f64) -> (Matrix4<f64>, Vector4<f64>) {
    let mut a = Matrix4::zeros();
    for j in 0..4 {
        let mut up = *x;
        let mut down = *x;
        up[j] += h;
        down[j] -= h;
        let column = ((problem.step)(&up, u) - (problem.step)(&down, u)) / (2.0 * h);
        a.set_column(j, &column);
    }
    let b = ((problem.step)(x, u + h) - (problem.step)(x, u - h)) / (2.0 * h);
    (a, b)
}

/// The Jacobians along a trajectory.
fn linearize(
    problem: &Problem,
    states: &[Vector4<f64>],
    inputs: &[f64],
    h: f64,
) -> Vec<(Matrix4<f64>, Vector4<f64>)> {
    (0..problem.steps)
        .map(|k| jacobians(problem, &states[k], inputs[k], h))
        .collect()
}

/// The augmented-Lagrangian terms of the final state.
#[derive(Clone, Copy)]
struct Terminal {
    lambda: Vector4<f64>,
    rho: f64,
}

impl Problem<'_> {
    fn running(&self, x: &Vector4<f64>, u: f64) -> f64 {
        let d = x - self.goal;
        0.5 * self.dt * (d.component_mul(&self.q).dot(&d) + self.r * u * u)
    }

    fn terminal(&self, x: &Vector4<f64>, t: &Terminal) -> f64 {
        let c = x - self.goal;
        t.lambda.dot(&c) + 0.5 * t.rho * c.dot(&c)
    }

    fn cost(&self, states: &[Vector4<f64>], inputs: &[f64], t: &Terminal) -> f64 {
        let run: f64 = states
            .iter()
            .zip(inputs)
            .map(|(x, &u)| self.running(x, u))
            .sum();
        run + self.terminal(&states[self.steps], t)
    }

    fn rollout(&self, inputs: &[f64]) -> Vec<Vector4<f64>> {
        let mut states = Vec::with_capacity(self.steps + 1);
        states.push(self.start);
        for (k, &u) in inputs.iter().enumerate() {
            let next = (self.step)(&states[k], u);
            states.push(next);
        }
        states
    }
}

/// A backward pass's result.
struct Pass {
    /// The feedforward steps `k_k`.
    steps: Vec<f64>,
    /// The feedback gains `K_k`.
    gains: Vec<RowVector4<f64>>,
    /// The predicted cost change's terms linear and quadratic in the line search's step:
    /// `sum k Qu`, `sum k Quu k / 2`.
    linear: f64,
    quadratic: f64,
}

/// One backward pass, or `None` where `Quu` is not positive.
fn backward(
    problem: &Problem,
    derivatives: &[(Matrix4<f64>, Vector4<f64>)],
    states: &[Vector4<f64>],
    inputs: &[f64],
    t: &Terminal,
    mu: f64,
) -> Option<Pass> {
    let n = problem.steps;
    let mut k_ff = vec![0.0; n];
    let mut gains = vec![RowVector4::zeros(); n];
    let c = states[n] - problem.goal;
    let mut vx = t.lambda + t.rho * c;
    let mut vxx = Matrix4::identity() * t.rho;
    let q_diag = Matrix4::from_diagonal(&(problem.q * problem.dt));
    let (mut d1, mut d2) = (0.0, 0.0);
    for k in (0..n).rev() {
        let (a, b) = &derivatives[k];
        let x = &states[k];
        let u = inputs[k];
        let lx = (x - problem.goal).component_mul(&problem.q) * problem.dt;
        let lu = problem.r * problem.dt * u;
        let luu = problem.r * problem.dt;
        let qx = lx + a.transpose() * vx;
        let qu = lu + b.dot(&vx);
        let vxx_b = vxx * b;
        let qxx = q_diag + a.transpose() * vxx * a;
        let quu = luu + b.dot(&vxx_b);
        let qux = (a.transpose() * vxx_b).transpose();
        let quu_reg = quu + mu;
        if quu_reg.is_nan() || quu_reg <= 0.0 {
            return None;
        }
        let free = -qu / quu_reg;
        let target = u + free;
        let (kk, gain) = if target.abs() > problem.u_limit {
            (
                target.clamp(-problem.u_limit, problem.u_limit) - u,
                RowVector4::zeros(),
            )
        } else {
            (free, -qux / quu_reg)
        };
        k_ff[k] = kk;
        gains[k] = gain;
        d1 += kk * qu;
        d2 += 0.5 * kk * quu * kk;
        vx = qx + gain.transpose() * (quu * kk + qu) + qux.transpose() * kk;
        let vxx_new =
            qxx + gain.transpose() * quu * gain + gain.transpose() * qux + qux.transpose() * gain;
        vxx = 0.5 * (vxx_new + vxx_new.transpose());
    }
    Some(Pass {
        steps: k_ff,
        gains,
        linear: d1,
        quadratic: d2,
    })
}

/// Solves `problem` from the initial inputs `guess` (`N` of them, clamped into the box).
pub fn solve(problem: &Problem, guess: &[f64], settings: &Settings) -> Result<Solution, Error> {
    if problem.steps == 0 || guess.len() != problem.steps {
        return Err(Error::Problem(
            "the guess must have one input per step, and N >= 1",
        ));
    }
    if !(problem.u_limit > 0.0 && problem.r > 0.0 && problem.dt > 0.0) {
        return Err(Error::Problem("u_limit, r and dt must be positive"));
    }
    let n = problem.steps;
    let mut inputs: Vec<f64> = guess
        .iter()
        .map(|u| u.clamp(-problem.u_limit, problem.u_limit))
        .collect();
    let mut states = problem.rollout(&inputs);
    let mut t = Terminal {
        lambda: Vector4::zeros(),
        rho: settings.penalty,
    };
    let mut gains = vec![RowVector4::zeros(); n];
    let mut k_ff = vec![0.0; n];
    let mut iterations = 0;
    let mut last_violation = f64::INFINITY;
    for round in 1..=settings.rounds {
        let mut mu = 0.0;
        let mut cost = problem.cost(&states, &inputs, &t);
        for _ in 0..settings.iterations {
            iterations += 1;
            let derivatives = linearize(problem, &states, &inputs, settings.fd_step);
            let pass = loop {
                match backward(problem, &derivatives, &states, &inputs, &t, mu) {
                    Some(p) => break Some(p),
                    None if mu < 1e10 => mu = (mu * 10.0).max(1e-6),
                    None => break None,
                }
            };
            let Some(Pass {
                steps: kk,
                gains: kg,
                linear: d1,
                quadratic: d2,
            }) = pass
            else {
                break;
            };
            k_ff = kk;
            gains = kg;
            let mut accepted = None;
            let mut alpha = 1.0;
            while alpha > 1e-4 {
                let mut new_states = Vec::with_capacity(n + 1);
                let mut new_inputs = Vec::with_capacity(n);
                new_states.push(problem.start);
                for k in 0..n {
                    let dx = new_states[k] - states[k];
                    let u = (inputs[k] + alpha * k_ff[k] + (gains[k] * dx)[0])
                        .clamp(-problem.u_limit, problem.u_limit);
                    new_inputs.push(u);
                    let next = (problem.step)(&new_states[k], u);
                    new_states.push(next);
                }
                let new_cost = problem.cost(&new_states, &new_inputs, &t);
                let expected = -(alpha * d1 + alpha * alpha * d2);
                if new_cost.is_finite()
                    && new_cost < cost
                    && (expected <= 0.0 || (cost - new_cost) > 1e-4 * expected)
                {
                    accepted = Some((new_states, new_inputs, new_cost));
                    break;
                }
                alpha *= 0.5;
            }
            match accepted {
                Some((s, u, c)) => {
                    let drop = cost - c;
                    states = s;
                    inputs = u;
                    cost = c;
                    mu = if mu > 1e-6 { mu / 10.0 } else { 0.0 };
                    if drop < settings.cost_tolerance * cost.abs().max(1.0) {
                        break;
                    }
                }
                None if mu < 1e10 => mu = (mu * 10.0).max(1e-6),
                None => break,
            }
        }
        let c = states[n] - problem.goal;
        let violation = c.amax();
        if violation <= settings.final_tolerance {
            // The feedback about the final trajectory itself.
            let derivatives = linearize(problem, &states, &inputs, settings.fd_step);
            if let Some(pass) = backward(problem, &derivatives, &states, &inputs, &t, 0.0) {
                k_ff = pass.steps;
                gains = pass.gains;
            }
            return Ok(Solution {
                states,
                inputs,
                gains,
                feedforward: k_ff,
                iterations,
                rounds: round,
            });
        }
        t.lambda += t.rho * c;
        if violation > 0.25 * last_violation {
            t.rho *= 10.0;
        }
        last_violation = violation;
    }
    Err(Error::FinalState {
        error: (states[n] - problem.goal).amax(),
        rounds: settings.rounds,
        tolerance: settings.final_tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn double_integrator(dt: f64) -> impl Fn(&Vector4<f64>, f64) -> Vector4<f64> {
        move |x: &Vector4<f64>, u: f64| {
            Vector4::new(
                x[0] + dt * x[2] + 0.5 * dt * dt * u,
                x[1] + dt * x[3],
                x[2] + dt * u,
                x[3],
            )
        }
    }

    /// The tests' step, s.
    const DT: f64 = 0.01;

    /// The driven cart 1 m from rest to rest in `steps` of [`DT`], effort alone costed, its
    /// input within `u_limit`.
    fn one_metre(
        step: &dyn Fn(&Vector4<f64>, f64) -> Vector4<f64>,
        steps: usize,
        u_limit: f64,
    ) -> Problem<'_> {
        Problem {
            step,
            start: Vector4::zeros(),
            goal: Vector4::new(1.0, 0.0, 0.0, 0.0),
            steps,
            dt: DT,
            q: Vector4::zeros(),
            r: 1.0,
            u_limit,
        }
    }

    /// With the box active: 1 m in 2.5 s needs a peak of 0.96 without it (`6 x / T^2`) and a
    /// bang-bang 0.64 (`4 x / T^2`); a limit of 0.7 leaves a plan, saturated at both ends.
    #[test]
    fn clamps_to_the_box_where_it_binds() {
        let step = double_integrator(DT);
        let problem = one_metre(&step, 250, 0.7);
        let s = solve(&problem, &vec![0.0; 250], &Settings::default()).unwrap();
        assert!((s.states[250] - problem.goal).amax() < 1e-8);
        assert!(s.inputs.iter().all(|u| u.abs() <= 0.7));
        let at_limit = s.inputs.iter().filter(|u| u.abs() == 0.7).count();
        assert!(at_limit > 10, "{at_limit} inputs at the limit");
        assert!(s.inputs[0] == 0.7 && s.inputs[249] == -0.7);
    }

    /// A double integrator pair (two decoupled carts, one driven): the driven one must travel
    /// to the goal and stop; the other starts and stays at rest.
    #[test]
    fn moves_a_double_integrator_to_rest_within_the_box() {
        let step = double_integrator(DT);
        let problem = one_metre(&step, 300, 1.0);
        let s = solve(&problem, &vec![0.0; 300], &Settings::default()).unwrap();
        assert!((s.states[300] - problem.goal).amax() < 1e-8);
        assert!(s.inputs.iter().all(|u| u.abs() <= 1.0));
        // Reaching 1 m in 3 s needs at least 4/9 m/s^2 of bang-bang; the minimum-effort plan
        // (a linear ramp, peak 6 x / T^2 = 2/3) fits in the box, so no input saturates.
        let peak = s.inputs.iter().fold(0.0f64, |m, u| m.max(u.abs()));
        assert!((peak - 2.0 / 3.0).abs() < 0.02, "peak {peak}");
    }
}
