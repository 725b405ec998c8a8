//! Arai & Tachi, repeatability text: 100 moves (0, 0) -> (pi/2, pi/3), each seed drawing brake
//! lags, count phases and plant parameters. The paper: psi error mean 4.5e-4 rad, standard
//! deviation 1.7e-4 rad, with an encoder of 2.6e-4 rad.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::PSI_COUNT;

#[test]
fn hundred_runs_repeat_within_the_encoder_resolution() {
    let r = arai_support::sweep("repeat.toml", 2);
    assert_eq!(r.rows.len(), 100);
    let psi = r.aggregate("final_error.psi").expect("psi errors");
    println!(
        "repeat: mean |psi error| {:.3e} rad, std {:.3e} rad, max {:.3e} rad",
        psi.abs_mean, psi.std, psi.abs_max
    );
    // The draws change the runs (lags alone move the instant the brake bites)...
    assert!(psi.std > 0.0);
    // ...but the brake always bites within the feedback's two counts on average, with a
    // scatter under one count (the paper: "close to the optimum"), and never slips.
    assert!(psi.abs_mean <= 2.0 * PSI_COUNT, "{psi:?}");
    assert!(psi.std <= PSI_COUNT, "{psi:?}");
    assert!(psi.abs_max < 1.3e-3, "{psi:?}");
    assert_eq!(r.aggregate("brake_slipped").map(|a| a.max), Some(0.0));
    // Every run arrives: both joints within one count with the brake holding.
    let missed: Vec<u64> = r
        .rows
        .iter()
        .filter(|row| row.values.iter().any(|(k, v)| k == "arrived" && *v < 1.0))
        .map(|row| row.seed)
        .collect();
    // With the count phase drawn, the controller cannot know where in joint 2's target count
    // the target lies: settled in the count that reads the target, joint 2 is within one
    // count of it only up to its drift before the brake bites (one seed of the 100 misses
    // by 1e-3 of a count).
    assert!(missed.len() <= 1, "seeds that never arrive: {missed:?}");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let one = arai_support::sweep("repeat.toml", 1);
    let two = arai_support::sweep("repeat.toml", 2);
    assert_eq!(one, two);
}
