//! "At rest", as a user checks it on the arm: the joint's position within `tolerance` of its
//! target at every control period of the last [`WINDOW`] of the run. A rate threshold is not
//! what anyone sees: under one count of encoder noise a held joint 1 dithers by about 6e-5 rad,
//! and a passive joint 2 moves with it at up to 1e-2 rad/s while staying within 1.3e-4 rad.

use crate::model::ArmState;

/// The span the position must hold, s (default: 0.3): as long as Hong's controller watches joint
/// 2's reading stay on one count before it takes the joint for stopped (`REST_WAIT`), and within
/// the hold that the papers' scenes leave after their moves (Fig. 8's minimum-time plan: 0.31 s).
pub const WINDOW: f64 = 0.3;

/// Whether `error(s)` stays within `tolerance` over the last [`WINDOW`] of `truth` (one state
/// per control period of `control_period` s); false for a run shorter than the window.
pub fn held(
    truth: &[ArmState],
    control_period: f64,
    tolerance: f64,
    error: impl Fn(&ArmState) -> f64,
) -> bool {
    let n = (WINDOW / control_period).round() as usize + 1;
    truth.len() >= n
        && truth[truth.len() - n..]
            .iter()
            .all(|s| error(s).abs() <= tolerance)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(psi: f64) -> ArmState {
        ArmState {
            psi,
            ..ArmState::default()
        }
    }

    #[test]
    fn a_dither_within_the_tolerance_is_rest_a_slow_drift_past_it_is_not() {
        let dt = 1e-3;
        // 1.3e-4 rad of dither at 1e-2 rad/s, within a 2e-4 tolerance: at rest.
        let dither: Vec<_> = (0..1000)
            .map(|k| at(1.3e-4 * (k as f64 * 0.077).sin()))
            .collect();
        assert!(held(&dither, dt, 2e-4, |s| s.psi));
        assert!(!held(&dither, dt, 1e-4, |s| s.psi));
        // 1e-3 rad/s of drift leaves a 1e-4 band within the window.
        let drift: Vec<_> = (0..1000).map(|k| at(1e-6 * (k as f64 - 800.0))).collect();
        assert!(!held(&drift, dt, 1e-4, |s| s.psi));
        assert!(held(&drift[..800], dt, 3.1e-4, |s| s.psi));
        assert!(!held(&drift[..800], dt, 2.9e-4, |s| s.psi));
        assert!(!held(&drift[..100], dt, 1.0, |s| s.psi));
    }
}
