//! The run's record: one sample per control period, kept in memory and written as
//! `trace.csv`, or streamed to it as the run goes. The experiment writes through one
//! `Recorder`.

use crate::brake::BrakeState;
use crate::decimation::Decimation;
use crate::trace_stream::TraceStream;
use std::io;
use std::path::Path;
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

/// What stays in memory of a streamed trace ([`crate::experiment::Experiment::stream_trace`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kept {
    /// Every sample (a render draws its frames from them).
    Whole,
    /// The plots' copy: every sample of a short run, the extremes of each bucket of a long one
    /// (at most [`crate::decimation::MAX_SAMPLES`]).
    ForPlots,
}

/// What an experiment records as it runs: the trace (or, streamed to a file, what is kept of
/// it), the true state at every control-period boundary (one more than the samples, for the
/// controller's report) unless the controller does not read it, and the peak torque.
pub(crate) struct Recorder {
    trace: Trace,
    /// On a run streamed for plots only: `trace` is the decimated copy.
    decimation: Option<Decimation>,
    stream: Option<TraceStream>,
    /// Every boundary so far, or only the last one when `keep_truth` is false.
    truth: Vec<ArmState>,
    keep_truth: bool,
    /// Samples recorded.
    len: usize,
    peak_torque: f64,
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
            decimation: None,
            stream: None,
            truth,
            keep_truth: true,
            len: 0,
            peak_torque: 0.0,
        }
    }

    /// From the first sample on, writes the rows to `path` (a new file; every `every`-th row)
    /// and keeps what `kept` says, and the truth history only if `keep_truth`.
    pub(crate) fn stream(
        &mut self,
        path: &Path,
        every: usize,
        kept: Kept,
        keep_truth: bool,
    ) -> io::Result<()> {
        if self.len > 0 {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                "a trace is streamed from the first step on",
            ));
        }
        self.stream = Some(TraceStream::create(path, &self.trace.channels, every)?);
        if kept == Kept::ForPlots {
            self.decimation = Some(Decimation::new(&self.trace.channels));
        }
        self.keep_truth = keep_truth;
        Ok(())
    }

    /// One control period: its sample, the controller's values (one per channel), the joint
    /// torques from outside the arm and the true state it ended in. The disturbance is kept
    /// from the first nonzero one on (with zeros for the samples before it).
    pub(crate) fn push(&mut self, sample: Sample, values: &[f64], d: [f64; 2], next: ArmState) {
        debug_assert_eq!(values.len(), self.trace.channels.len());
        if let Some(s) = &mut self.stream {
            s.push(&sample, values);
        }
        self.peak_torque = self.peak_torque.max(sample.tau.abs());
        let t = &mut self.trace;
        t.samples.push(sample);
        t.values.extend_from_slice(values);
        if !t.disturbance.is_empty() || d != [0.0; 2] {
            t.disturbance.resize(t.samples.len() - 1, [0.0; 2]);
            t.disturbance.push(d);
        }
        if let Some(dec) = &mut self.decimation {
            dec.pushed(t, self.len);
        }
        self.len += 1;
        if self.keep_truth {
            self.truth.push(next);
        } else {
            self.truth[0] = next;
        }
    }

    /// Samples recorded.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The trace, or on a run streamed for plots the copy kept of it.
    pub(crate) fn trace(&self) -> &Trace {
        &self.trace
    }

    /// N m: the largest torque the actuator delivered.
    pub(crate) fn peak_torque(&self) -> f64 {
        self.peak_torque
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

    /// The true state at every boundary so far; empty when it is not kept.
    pub(crate) fn truth(&self) -> &[ArmState] {
        if self.keep_truth { &self.truth } else { &[] }
    }

    /// Writes the rest of a streamed trace and syncs it; `None` when the trace is not streamed.
    pub(crate) fn finish_stream(&mut self) -> Option<io::Result<()>> {
        self.stream.take().map(TraceStream::finish)
    }

    pub(crate) fn into_trace(self) -> Trace {
        self.trace
    }
}
