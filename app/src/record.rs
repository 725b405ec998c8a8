//! The run's record: one sample per control period, kept in memory and written as
//! `trace.csv`. The experiment writes through one `Recorder`.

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
    pub fn values_at(&self, k: usize) -> &[f64] {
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

/// What an experiment records as it runs: the trace, and the true state at every control-period
/// boundary (one more than the samples, for the controller's report).
#[derive(Clone, Debug)]
pub(crate) struct Recorder {
    trace: Trace,
    truth: Vec<ArmState>,
}

impl Recorder {
    /// An empty record of a run starting at `initial`, sized for `steps` samples (at most
    /// [`crate::experiment::PREALLOCATED`] up front).
    pub(crate) fn new(
        control_period: f64,
        channels: Vec<String>,
        initial: ArmState,
        steps: usize,
    ) -> Self {
        let reserved = steps.min(crate::experiment::PREALLOCATED);
        let mut truth = Vec::with_capacity(reserved + 1);
        truth.push(initial);
        Recorder {
            trace: Trace {
                control_period,
                channels,
                samples: Vec::with_capacity(reserved),
                values: Vec::new(),
                disturbance: Vec::new(),
            },
            truth,
        }
    }

    /// One control period: its sample, the controller's values (one per channel) and the true
    /// state it ended in.
    pub(crate) fn push(&mut self, sample: Sample, values: &[f64], next: ArmState) {
        debug_assert_eq!(values.len(), self.trace.channels.len());
        self.trace.samples.push(sample);
        self.trace.values.extend_from_slice(values);
        self.truth.push(next);
    }

    /// The disturbance of the sample just pushed: kept from the first nonzero one on (with
    /// zeros for the samples before it).
    pub(crate) fn push_disturbance(&mut self, d: [f64; 2]) {
        let t = &mut self.trace;
        if t.disturbance.is_empty() && d == [0.0; 2] {
            return;
        }
        t.disturbance.resize(t.samples.len() - 1, [0.0; 2]);
        t.disturbance.push(d);
    }

    /// Samples recorded.
    pub(crate) fn len(&self) -> usize {
        self.trace.samples.len()
    }

    pub(crate) fn trace(&self) -> &Trace {
        &self.trace
    }

    /// The true state now (at the end of the last sample).
    pub(crate) fn current(&self) -> ArmState {
        *self
            .truth
            .last()
            .expect("the record holds the initial state")
    }

    /// Replaces the true state now (the plant was set to another state).
    pub(crate) fn set_current(&mut self, state: ArmState) {
        *self
            .truth
            .last_mut()
            .expect("the record holds the initial state") = state;
    }

    /// The true state at every boundary so far.
    pub(crate) fn truth(&self) -> &[ArmState] {
        &self.truth
    }

    pub(crate) fn into_trace(self) -> Trace {
        self.trace
    }
}
