//! Model mismatch (ours): the PTP move on a plant with the text's m2 = 1.1 kg, the controller on
//! Table I. The feedforward of eq. 4 is off by the mass ratio; the feedback must absorb it.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::{PSI_COUNT, final_error, number, run, scene};

#[test]
fn a_ten_percent_heavier_link_2_costs_less_than_a_count() {
    let matched = run(&scene("ptp.toml"));
    let heavy = run(&scene("mismatch.toml"));
    let (e0, e1) = (
        final_error(&matched.report, "psi"),
        final_error(&heavy.report, "psi"),
    );
    let (t0, t1) = (
        number(&matched.report, "max_tracking_error"),
        number(&heavy.report, "max_tracking_error"),
    );
    println!("psi error: matched {e0:.3e}, m2 = 1.1 kg {e1:.3e}; tracking {t0:.3e} vs {t1:.3e}");
    assert!(heavy.first_slip.is_none());
    assert!(e1.abs() <= 2.0 * PSI_COUNT, "{e1}");
    assert!(t1 < 1e-3, "{t1}");
    assert!((t1 - t0).abs() < PSI_COUNT, "tracking {t0} -> {t1}");
}
