//! What an experiment records as it runs, through one [`Recorder`]: the trace in memory, or
//! streamed to `trace.csv` with a decimated copy kept for the plots.

use super::decimation::Decimation;
use super::stream::TraceStream;
use super::trace::{Sample, Trace};
use std::io;
use std::path::Path;
use underarm_control::{ArmState, TruthRead};

/// Samples reserved up front (a longer run grows its record as it goes, so that building an
/// experiment, as `check` does, never claims a long run's memory).
const PREALLOCATED: usize = 1 << 16;

/// What stays in memory of a streamed trace ([`crate::experiment::Experiment::stream_trace`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kept {
    /// Every sample (a render draws its frames from them).
    Whole,
    /// The plots' copy: every sample of a short run, the extremes of each bucket of a long one
    /// (at most [`MAX_SAMPLES`](super::MAX_SAMPLES)).
    ForPlots,
}

/// What an experiment records as it runs: the trace (or, streamed to a file, what is kept of
/// it), the true states at the control-period boundaries (one more than the samples) that the
/// controller's report reads, and the peak torque.
pub(crate) struct Recorder {
    trace: Trace,
    /// On a run streamed for plots only: `trace` is the decimated copy.
    decimation: Option<Decimation>,
    stream: Option<TraceStream>,
    /// The boundaries `keep_truth` says, the last one always at the end.
    truth: Vec<ArmState>,
    keep_truth: TruthRead,
    /// Samples recorded.
    len: usize,
    peak_torque: f64,
}

impl Recorder {
    /// An empty record of a run starting at `initial`, sized for `steps` samples (at most
    /// [`PREALLOCATED`] up front).
    pub(crate) fn new(
        control_period: f64,
        channels: Vec<String>,
        initial: ArmState,
        steps: usize,
    ) -> Self {
        let reserved = steps.min(PREALLOCATED);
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
            keep_truth: TruthRead::All,
            len: 0,
            peak_torque: 0.0,
        }
    }

    /// From the first sample on, writes the rows to `path` (a new file; every `every`-th row)
    /// and keeps what `kept` says, and of the true history what `keep_truth` says.
    pub(crate) fn stream(
        &mut self,
        path: &Path,
        every: usize,
        kept: Kept,
        keep_truth: TruthRead,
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
        let kept = match self.keep_truth {
            TruthRead::Nothing => 0,
            TruthRead::All => usize::MAX,
            TruthRead::FirstAndLast(n) => n,
        };
        if self.truth.len() <= kept {
            self.truth.push(next);
        } else {
            *self
                .truth
                .last_mut()
                .expect("the record holds the initial state") = next;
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

    /// The true states the controller reads ([`TruthRead`]); empty when it reads none.
    pub(crate) fn truth(&self) -> &[ArmState] {
        match self.keep_truth {
            TruthRead::Nothing => &[],
            _ => &self.truth,
        }
    }

    /// Writes the rest of a streamed trace and syncs it; `None` when the trace is not streamed.
    pub(crate) fn finish_stream(&mut self) -> Option<io::Result<()>> {
        self.stream.take().map(TraceStream::finish)
    }

    pub(crate) fn into_trace(self) -> Trace {
        self.trace
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake::BrakeState;
    use underarm_control::{BrakeCommand, Measurement};

    /// A recorder streamed with `read`, after `n` periods whose boundary `k` has `phi = k`.
    fn held(read: TruthRead, n: usize) -> Vec<f64> {
        let dir = std::env::temp_dir().join(format!("underarm-record-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{read:?}-{n}.csv"));
        let _ = std::fs::remove_file(&path);
        let state = |k: usize| ArmState {
            phi: k as f64,
            ..ArmState::default()
        };
        let mut r = Recorder::new(1e-3, Vec::new(), state(0), n);
        r.stream(&path, 1, Kept::ForPlots, read).unwrap();
        for k in 0..n {
            let sample = Sample {
                truth: state(k),
                measured: Measurement::default(),
                tau_cmd: 0.0,
                tau: 0.0,
                tau2: 0.0,
                brake_cmd: BrakeCommand::Release,
                brake: BrakeState::Released,
                phase: "run",
            };
            r.push(sample, &[], [0.0; 2], state(k + 1));
        }
        assert_eq!(r.current(), state(n));
        let truth = r.truth().iter().map(|s| s.phi).collect();
        r.finish_stream().unwrap().unwrap();
        std::fs::remove_file(&path).unwrap();
        truth
    }

    #[test]
    fn a_streamed_record_keeps_the_boundaries_the_report_reads() {
        assert_eq!(held(TruthRead::All, 5), [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        assert_eq!(held(TruthRead::Nothing, 5), Vec::<f64>::new());
        assert_eq!(held(TruthRead::FirstAndLast(3), 9), [0.0, 1.0, 2.0, 9.0]);
        // A run no longer than the prefix and the last: every boundary.
        assert_eq!(held(TruthRead::FirstAndLast(3), 3), [0.0, 1.0, 2.0, 3.0]);
        assert_eq!(held(TruthRead::FirstAndLast(3), 1), [0.0, 1.0]);
    }
}
