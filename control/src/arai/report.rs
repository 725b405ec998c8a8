//! Scores shared by the Arai controllers' reports.

use crate::interface::{Report, ReportValue};
use crate::model::ArmState;

/// The window at the end of a run over which oscillation is measured, s.
pub(super) const TAIL: f64 = 1.0;

/// `final_error = { phi, psi }`: true minus target at the last recorded period (rad); `phi`
/// is left out where the controller has no joint-1 target.
pub(super) fn final_error(truth: &[ArmState], phi_end: Option<f64>, psi_end: f64) -> ReportValue {
    let last = truth.last().copied().unwrap_or_default();
    let mut e = Report::default();
    if let Some(phi_end) = phi_end {
        e.number("phi", last.phi - phi_end);
    }
    e.number("psi", last.psi - psi_end);
    ReportValue::Map(e)
}

/// The [`TAIL`]-second window `back` windows before the end of the run.
fn window(truth: &[ArmState], control_period: f64, back: usize) -> &[ArmState] {
    let n = (TAIL / control_period).round() as usize;
    let end = truth.len().saturating_sub(back * n);
    &truth[end.saturating_sub(n)..end]
}

fn peak_to_peak(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
        (lo.min(x), hi.max(x))
    });
    if lo <= hi { hi - lo } else { 0.0 }
}

/// Peak-to-peak of the true `psi` over a [`TAIL`]-second window, `back` windows before the end
/// of the run: a sustained oscillation keeps it large in consecutive windows, a settled joint
/// brings it to zero.
pub(super) fn tail_peak_to_peak(truth: &[ArmState], control_period: f64, back: usize) -> f64 {
    peak_to_peak(window(truth, control_period, back).iter().map(|s| s.psi))
}

/// Peak-to-peak of the true `psi` about its least-squares straight line over the same window:
/// the oscillation without a slow monotone convergence (a creep is no oscillation).
pub(super) fn tail_ringing(truth: &[ArmState], control_period: f64, back: usize) -> f64 {
    let w = window(truth, control_period, back);
    let n = w.len() as f64;
    if w.len() < 2 {
        return 0.0;
    }
    let mid = (n - 1.0) / 2.0;
    let mean = w.iter().map(|s| s.psi).sum::<f64>() / n;
    let (sxy, sxx) = w.iter().enumerate().fold((0.0, 0.0), |(sxy, sxx), (k, s)| {
        let x = k as f64 - mid;
        (sxy + x * (s.psi - mean), sxx + x * x)
    });
    let slope = sxy / sxx;
    peak_to_peak(
        w.iter()
            .enumerate()
            .map(|(k, s)| s.psi - mean - slope * (k as f64 - mid)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn psi(f: impl Fn(f64) -> f64) -> Vec<ArmState> {
        (0..3000)
            .map(|k| ArmState {
                psi: f(k as f64 * 1e-3),
                ..Default::default()
            })
            .collect()
    }

    #[test]
    fn ringing_ignores_a_ramp_and_keeps_an_oscillation() {
        let ramp = psi(|t| 0.5 + 0.01 * t);
        assert!((tail_peak_to_peak(&ramp, 1e-3, 0) - 0.01).abs() < 1e-4);
        assert!(tail_ringing(&ramp, 1e-3, 0) < 1e-12);
        let ringing = psi(|t| 0.5 + 0.01 * t + 1e-3 * (std::f64::consts::TAU * 20.0 * t).sin());
        let r = tail_ringing(&ringing, 1e-3, 1);
        assert!((r - 2e-3).abs() < 1e-4, "{r}");
    }
}
