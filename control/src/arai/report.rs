//! Scores shared by the Arai controllers' reports.

use crate::interface::{Report, ReportValue};
use crate::model::ArmState;

/// The window at the end of a run over which oscillation is measured, s.
pub const TAIL: f64 = 1.0;

/// `final_error = { phi, psi }`: true minus target at the last recorded period (rad); `phi`
/// is left out where the controller has no joint-1 target.
pub fn final_error(truth: &[ArmState], phi_end: Option<f64>, psi_end: f64) -> ReportValue {
    let last = truth.last().copied().unwrap_or_default();
    let mut e = Report::default();
    if let Some(phi_end) = phi_end {
        e.number("phi", last.phi - phi_end);
    }
    e.number("psi", last.psi - psi_end);
    ReportValue::Map(e)
}

/// Peak-to-peak of the true `psi` over a [`TAIL`]-second window, `back` windows before the end
/// of the run: a sustained oscillation keeps it large in consecutive windows, a settled joint
/// brings it to zero.
pub fn tail_peak_to_peak(truth: &[ArmState], control_period: f64, back: usize) -> f64 {
    let n = (TAIL / control_period).round() as usize;
    let end = truth.len().saturating_sub(back * n);
    let tail = &truth[end.saturating_sub(n)..end];
    let n = tail.len();
    let (lo, hi) = tail
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), s| {
            (lo.min(s.psi), hi.max(s.psi))
        });
    if n == 0 { 0.0 } else { hi - lo }
}
