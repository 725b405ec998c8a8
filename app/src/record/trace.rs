//! The trace in memory: one [`Sample`] per control period and the controller's named values.

use crate::brake::BrakeState;
use underarm_control::{ArmState, BrakeCommand, Measurement};

/// One control period: the true state at its start, what the sensors gave, and what was done.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// The plant's true state at the period's start.
    pub truth: ArmState,
    /// What the sensors gave the controller.
    pub measured: Measurement,
    /// The controller's torque, and the torque the actuator applied (after its limit).
    pub tau_cmd: f64,
    /// The torque the actuator applied, after its limit (N m): joint 1's motor's (`tau1`), 0
    /// where joint 1 has no motor.
    pub tau: f64,
    /// Joint 2's motor's applied torque (N m), 0 where joint 2 has no motor.
    pub tau2: f64,
    /// The brake command the controller gave.
    pub brake_cmd: BrakeCommand,
    /// The brake's state over the period.
    pub brake: BrakeState,
    /// The controller's phase name (the trace's `phase` column).
    pub phase: &'static str,
}

/// A whole run: the samples and the controller's named values (`channels`, stored flat with
/// `channels.len()` values per sample).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// The control period (s).
    pub control_period: f64,
    /// The names of the controller's recorded values.
    pub channels: Vec<String>,
    /// One sample per control period.
    pub samples: Vec<Sample>,
    /// The controller's values, `channels.len()` per sample, sample by sample.
    pub values: Vec<f64>,
    /// Joint torques from outside the arm for each sample (`Experiment::perturb`): empty while
    /// nothing has pulled on the arm, one pair per sample from the first pull on.
    pub disturbance: Vec<[f64; 2]>,
}

impl Trace {
    /// The controller's values for sample `k`.
    pub(crate) fn values_at(&self, k: usize) -> &[f64] {
        let n = self.channels.len();
        &self.values[k * n..(k + 1) * n]
    }

    /// A controller channel as a column, if it exists.
    pub fn channel(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.channels.iter().position(|c| c == name)?;
        let n = self.channels.len();
        Some(self.values.iter().skip(i).step_by(n).copied().collect())
    }

    /// The measured time of sample `k` (s).
    pub fn time(&self, k: usize) -> f64 {
        self.samples[k].measured.t
    }
}
