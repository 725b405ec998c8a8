//! The copy of a streamed run's trace that the plots read: every sample while the run has at
//! most [`MAX_SAMPLES`] periods; past that, the samples are grouped in buckets of `2^j`
//! consecutive periods, and each bucket keeps its first and last sample, the samples where each
//! plotted quantity is lowest and highest, and its first and last change of brake command,
//! brake state or phase. A curve drawn from the copy reaches every peak of the run.
//!
//! The selection of a bucket is the same whether it is made at once or from the selections of
//! its halves (an extreme of the whole is an extreme of a half), so the copy does not depend on
//! when it was thinned.

use super::trace::Trace;

/// Samples the copy holds at most (it halves its resolution when it would hold more).
pub const MAX_SAMPLES: usize = 1 << 18;

/// The thinning state beside the kept samples (in the [`Trace`] it is given).
#[derive(Clone, Debug)]
pub(crate) struct Decimation {
    /// The step of each kept sample.
    steps: Vec<usize>,
    /// Whether each kept sample changed the brake command, brake state or phase.
    events: Vec<bool>,
    /// Periods per bucket (a power of two).
    bucket: usize,
    /// The first kept sample of the bucket being filled.
    open: usize,
    /// The psi_d and phi_d channels (their errors are plotted).
    desired: [Option<usize>; 2],
}

impl Decimation {
    pub(crate) fn new(channels: &[String]) -> Decimation {
        let find = |name: &str| channels.iter().position(|c| c == name);
        Decimation {
            steps: Vec::new(),
            events: Vec::new(),
            bucket: 1,
            open: 0,
            desired: [find("psi_d"), find("phi_d")],
        }
    }

    /// Periods per bucket now (1 while every sample is kept).
    #[cfg(test)]
    fn bucket(&self) -> usize {
        self.bucket
    }

    /// Records that the sample just pushed onto `trace` (with its values and disturbance) is
    /// step `step`, and thins the copy as needed.
    pub(crate) fn pushed(&mut self, trace: &mut Trace, step: usize) {
        let n = trace.samples.len();
        let event = n >= 2 && {
            let (a, b) = (&trace.samples[n - 2], &trace.samples[n - 1]);
            (a.brake_cmd, a.brake, a.phase) != (b.brake_cmd, b.brake, b.phase)
        };
        self.steps.push(step);
        self.events.push(event);
        if step / self.bucket != self.steps[self.open] / self.bucket {
            self.open = n - 1;
        } else if n - self.open > 2 * self.most_kept(trace) {
            self.thin(trace, self.open);
        }
        while trace.samples.len() > MAX_SAMPLES {
            self.bucket *= 2;
            self.thin(trace, 0);
        }
    }

    /// Samples a bucket keeps at most.
    fn most_kept(&self, trace: &Trace) -> usize {
        4 + 2 * self.quantities(trace)
    }

    fn quantities(&self, trace: &Trace) -> usize {
        let pulled = if trace.disturbance.is_empty() { 0 } else { 2 };
        FIXED + trace.channels.len() + self.desired.iter().flatten().count() + pulled
    }

    /// The plotted quantities of kept sample `k`, into `q`.
    fn quantities_at(&self, trace: &Trace, k: usize, q: &mut Vec<f64>) {
        let s = &trace.samples[k];
        let values = trace.values_at(k);
        q.clear();
        q.extend([
            s.truth.phi,
            s.truth.psi,
            s.truth.phi_dot,
            s.truth.psi_dot,
            s.tau,
            s.tau_cmd,
        ]);
        q.extend_from_slice(values);
        let truth = [s.truth.psi, s.truth.phi];
        for (i, d) in self.desired.iter().enumerate() {
            if let Some(c) = d {
                q.push(truth[i] - values[*c]);
            }
        }
        if let Some(d) = trace.disturbance.get(k) {
            q.extend(d);
        }
    }

    /// Keeps the selection of each bucket from kept sample `from` on.
    fn thin(&mut self, trace: &mut Trace, from: usize) {
        let n = trace.samples.len();
        let mut keep = vec![false; n];
        let mut start = from;
        let mut scratch = Scratch::default();
        while start < n {
            let b = self.steps[start] / self.bucket;
            let end = (start..n)
                .find(|&k| self.steps[k] / self.bucket != b)
                .unwrap_or(n);
            self.select(trace, start..end, &mut keep, &mut scratch);
            self.open = start;
            start = end;
        }
        keep[..from].fill(true);
        let mut kept = 0;
        let channels = trace.channels.len();
        let pulled = !trace.disturbance.is_empty();
        for k in (0..n).filter(|&k| keep[k]) {
            if kept < k {
                trace.samples.swap(kept, k);
                trace
                    .values
                    .copy_within(k * channels..(k + 1) * channels, kept * channels);
                if pulled {
                    trace.disturbance[kept] = trace.disturbance[k];
                }
                self.steps[kept] = self.steps[k];
                self.events[kept] = self.events[k];
            }
            if k == self.open {
                self.open = kept;
            }
            kept += 1;
        }
        trace.samples.truncate(kept);
        trace.values.truncate(kept * channels);
        if pulled {
            trace.disturbance.truncate(kept);
        }
        self.steps.truncate(kept);
        self.events.truncate(kept);
    }

    /// Marks in `keep` the samples bucket `range` keeps.
    fn select(
        &self,
        trace: &Trace,
        range: std::ops::Range<usize>,
        keep: &mut [bool],
        scratch: &mut Scratch,
    ) {
        keep[range.start] = true;
        keep[range.end - 1] = true;
        let event = |k: &usize| self.events[*k];
        if let Some(k) = range.clone().find(event) {
            keep[k] = true;
        }
        if let Some(k) = range.clone().rfind(event) {
            keep[k] = true;
        }
        // The first lowest and first highest sample of each quantity (NaN never is either).
        let m = self.quantities(trace);
        let Scratch { q, low, high } = scratch;
        low.clear();
        low.resize(m, (f64::INFINITY, None));
        high.clear();
        high.resize(m, (f64::NEG_INFINITY, None));
        for k in range {
            self.quantities_at(trace, k, q);
            for (i, &x) in q.iter().enumerate() {
                if x < low[i].0 {
                    low[i] = (x, Some(k));
                }
                if x > high[i].0 {
                    high[i] = (x, Some(k));
                }
            }
        }
        for &(_, k) in low.iter().chain(high.iter()) {
            if let Some(k) = k {
                keep[k] = true;
            }
        }
    }
}

/// Buffers reused across buckets: a sample's quantities, and each quantity's lowest and
/// highest value so far with the sample it is at.
#[derive(Default)]
struct Scratch {
    q: Vec<f64>,
    low: Vec<(f64, Option<usize>)>,
    high: Vec<(f64, Option<usize>)>,
}

/// Quantities of every sample: the four true states, the torque and the torque commanded.
const FIXED: usize = 6;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake::BrakeState;
    use crate::record::Sample;
    use underarm_control::{ArmState, BrakeCommand, Measurement};

    fn sample(k: usize) -> Sample {
        let t = k as f64 * 1e-3;
        // A slow wave with one sharp spike every 9973 periods (a prime, so spikes fall anywhere
        // in the buckets).
        let spike = if k % 9973 == 5000 { 3.0 } else { 0.0 };
        Sample {
            truth: ArmState {
                phi: (0.01 * t).sin() + spike,
                psi: (0.7 * t).cos(),
                phi_dot: 0.0,
                psi_dot: -spike,
            },
            measured: Measurement {
                step: k,
                t,
                ..Default::default()
            },
            tau_cmd: 0.0,
            tau: (k % 1000) as f64,
            tau2: 0.0,
            brake_cmd: BrakeCommand::Release,
            brake: if k % 100_000 < 10 {
                BrakeState::Holding
            } else {
                BrakeState::Released
            },
            phase: "run",
        }
    }

    fn streamed(n: usize) -> (Trace, Decimation) {
        let channels = vec!["psi_d".to_string()];
        let mut trace = Trace {
            control_period: 1e-3,
            channels: channels.clone(),
            ..Default::default()
        };
        let mut d = Decimation::new(&channels);
        for k in 0..n {
            trace.samples.push(sample(k));
            trace.values.push(0.5);
            d.pushed(&mut trace, k);
            assert!(trace.samples.len() <= MAX_SAMPLES);
        }
        (trace, d)
    }

    #[test]
    fn a_short_run_keeps_every_sample() {
        let (trace, d) = streamed(MAX_SAMPLES);
        assert_eq!(d.bucket(), 1);
        assert!((0..MAX_SAMPLES).all(|k| trace.samples[k] == sample(k)));
    }

    #[test]
    fn a_long_run_keeps_its_peaks_its_ends_and_its_brake_changes_in_bounded_memory() {
        // 3x the copy: buckets of 2^j periods, the copy never over MAX_SAMPLES.
        let n = 3 * MAX_SAMPLES + 123;
        let (trace, d) = streamed(n);
        assert!(d.bucket() > 1 && trace.samples.len() <= MAX_SAMPLES);
        let steps: Vec<usize> = trace.samples.iter().map(|s| s.measured.step).collect();
        assert!(
            steps.windows(2).all(|w| w[0] < w[1]),
            "in order, no repeats"
        );
        assert_eq!((steps[0], *steps.last().unwrap()), (0, n - 1));
        for k in 0..n {
            let s = sample(k);
            if s.truth.psi_dot != 0.0 || k % 100_000 == 0 || k % 100_000 == 10 {
                assert!(steps.binary_search(&k).is_ok(), "step {k} dropped");
            }
        }
        // Each bucket's highest torque is kept exactly.
        let buckets = n.div_ceil(d.bucket());
        let (mut kept, mut all) = (vec![0.0f64; buckets], vec![0.0f64; buckets]);
        for s in &trace.samples {
            let b = s.measured.step / d.bucket();
            kept[b] = kept[b].max(s.tau);
        }
        for k in 0..n {
            let b = k / d.bucket();
            all[b] = all[b].max(sample(k).tau);
        }
        assert_eq!(kept, all);
    }
}
