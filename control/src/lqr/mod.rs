//! Linear-quadratic regulation on the arm's linearization ([`crate::dynamics`]): LQR to a goal
//! state (`kind = "lqr"`) and the tracking of a reference trajectory with file, time-varying
//! LQR or no feedback gains (`kind = "trajectory"`).

mod balance;
pub mod riccati;
mod tracking;

#[cfg(test)]
mod sim_tests;

pub use balance::{Design, Lqr, Weights, design, nearest_equilibrium};
pub use tracking::{Feedback, FileGains, Reference, Tracking};

use std::f64::consts::TAU;

/// Why an LQR plan is refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LqrError {
    /// Some mode of the linearization that no motor reaches does not decay.
    #[error(
        "the linearization is not stabilizable: {uncontrollable} of its 4 modes are out of the \
         motors' reach, among them the eigenvalue {re:.3e} {im:+.3e}i, which does not decay"
    )]
    NotStabilizable {
        /// The real part of the worst unreachable eigenvalue, 1/s.
        re: f64,
        /// Its imaginary part, rad/s.
        im: f64,
        /// How many of the state's dimensions the motors cannot reach.
        uncontrollable: usize,
    },
    /// The Riccati equation has no stabilizing solution (for example `q` leaves an unstable
    /// mode unweighted).
    #[error("the Riccati equation has no stabilizing solution for these weights")]
    NoSolution,
    /// The goal is no equilibrium: an undriven joint would need a torque to stay there.
    #[error(
        "the goal is no equilibrium of the arm: joint {joint} would need {torque:.3e} N m to \
         stay there and has no motor"
    )]
    NotEquilibrium {
        /// The joint, 1 or 2.
        joint: usize,
        /// The torque it would need, N m.
        torque: f64,
    },
}

impl LqrError {
    /// A stable snake_case name of the reason.
    pub fn code(&self) -> &'static str {
        match self {
            LqrError::NotStabilizable { .. } => "not_stabilizable",
            LqrError::NoSolution => "no_riccati_solution",
            LqrError::NotEquilibrium { .. } => "not_equilibrium",
        }
    }
}

/// `a` wrapped into `[-pi, pi]`: the error of an angle, whichever turn it is measured on.
pub fn wrap(a: f64) -> f64 {
    a - TAU * (a / TAU).round()
}

/// The state error `x - x_ref` with both angle errors wrapped ([`wrap`]).
pub(crate) fn state_error(x: &[f64; 4], x_ref: &[f64; 4]) -> [f64; 4] {
    [
        wrap(x[0] - x_ref[0]),
        wrap(x[1] - x_ref[1]),
        x[2] - x_ref[2],
        x[3] - x_ref[3],
    ]
}
