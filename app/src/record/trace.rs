//! The trace in memory: one [`Sample`] per control period and the controller's named values.

use crate::brake::BrakeState;
use underarm_control::{ArmState, BrakeCommand, Measurement};

/// One control period: the true state at its start, what the sensors gave, and what was done.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub truth: ArmState,
    pub measured: Measurement,
    /// The controller's torque, and the torque the actuator applied (after its limit).
    pub tau_cmd: f64,
    pub tau: f64,
    pub brake_cmd: BrakeCommand,
    pub brake: BrakeState,
    pub phase: &'static str,
}

/// A whole run: the samples and the controller's named values (`channels`, stored flat with
/// `channels.len()` values per sample).
#[derive(Clone, Debug, Default)]
pub struct Trace {
    pub control_period: f64,
    pub channels: Vec<String>,
    pub samples: Vec<Sample>,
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

    pub fn time(&self, k: usize) -> f64 {
        self.samples[k].measured.t
    }
}
