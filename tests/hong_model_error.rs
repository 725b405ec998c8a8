//! Hong's open loop against a wrong model, and `feedback = "per_period"` (Rapier plant, passive
//! joint: Fig. 11's move). The controller keeps Hong's arm in `[controller.model]`; only the
//! plant is wrong.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::Override;

/// What a landing on a passive joint is held to here: the arm at rest within 1e-3 rad of the
/// target (the band for a wrong model).
const BAND: f64 = 1e-3;

fn with_feedback(path: &str, feedback: &str) -> RunResult {
    let mut scene = load(path);
    scene
        .apply(&[Override::text("controller.feedback", feedback)])
        .expect("feedback is a key");
    run_scene(&scene, path)
}

/// At rest within the band of the target at the end of the run, read off the trace (the
/// controller's `landed` asks for its own `tolerance`, 1e-4 rad).
fn lands_within_band(r: &RunResult) -> (bool, f64) {
    let end = r.trace.samples.last().expect("a trace").truth;
    let e = (end.psi - number(r, &["landing_angle"])).abs();
    (end.psi_dot.abs() < 1e-4 && e <= BAND, e)
}

/// On the right model the closed loop lands as precisely as the open loop: `landed` (within the
/// controller's `tolerance`, 1e-4 rad, and at rest: `rest_rate` on the free joint, stopped on the
/// passive one). The free fit finds the model right there (`d` within 4e-4, the friction scale
/// within 1.1 %), so the boundary is fitted as without feedback. Measured: Fig. 7 3.2e-5 rad at
/// 2.1e-6 rad/s (open loop the same), Fig. 11 -2.6e-5 rad (open loop -1.1e-5); before, Fig. 7
/// ran past the target three times and Fig. 11 stopped 1.6e-4 rad off.
#[test]
fn per_period_feedback_on_the_right_model_lands_as_the_open_loop_does() {
    for path in [
        "scenes/hong/pattern1_per_period.toml",
        "scenes/hong/passive_20_30_per_period.toml",
    ] {
        let r = run(path);
        let e = number(&r, &["final_error", "psi"]);
        let v = number(&r, &["landing_velocity"]);
        println!("{path}: {e:.2e} rad, {v:.2e} rad/s");
        assert!(flag(&r, &["landed"]), "{path}: {e:.2e} rad, {v:.2e} rad/s");
        assert_eq!(number(&r, &["rounds"]), 0.0, "{path}");
    }
}

/// Link-2 inertia 20 % over and the slip ring at half its friction, in the plant only: the open
/// loop misses, the closed loop lands.
#[test]
fn per_period_feedback_lands_where_the_open_loop_misses() {
    let path = "scenes/hong/inertia_friction_error.toml";
    let open = with_feedback(path, "none");
    let closed = with_feedback(path, "per_period");
    let (open_ok, open_e) = lands_within_band(&open);
    let (closed_ok, closed_e) = lands_within_band(&closed);
    println!(
        "{path}: open loop landed {open_ok}, {open_e:.2e} rad; per_period landed {closed_ok}, \
         {closed_e:.2e} rad, {:.2} s",
        number(&closed, &["time_to_target"])
    );
    assert!(!open_ok, "the open loop landed");
    assert!(closed_ok, "per_period missed by {closed_e}");
}

/// Corners of `model_error_grid.toml` the closed loop once missed: the first three lost in whole
/// rounds before joint 1's tracking error entered the landing (0.02-1.8 rad off), the other six
/// at rest 1.1e-3-0.92 rad off while the landing took joint 1 back to its set point rather than
/// to where its Coulomb friction holds it (corners 1, 5, 10, 15, 17, 25 of docs/hong.md's table);
/// corner 19 (link-2 inertia and mass +20 %, COM -20 %, `d` +9.6 %) 0.85 rad off after the
/// boundary fit diverged (`d` fitted 1e2-1e10) once its window first shortened; corners 8 and 16
/// at rest 2.5e-3 and 1.1e-3 rad past the target where the viscous and Coulomb friction are off
/// in opposite directions and the fit's one scale for the two mispredicted the slide after the
/// stop (now nudged back from rest); corners 3, 11 and 27 (`d` +9.6 % as 19) 1.5e-3, 4.7e-3
/// and 1.8e-3 rad off at rest, 11 short after three nudges planned on the Coulomb friction of
/// the slide (now on that of the last nudge); corner 14 (`d` -18 %) 1.0e-3 rad short after a
/// nudge aimed at the whole miss slid twice as far (now at half). Each lands within the band.
#[test]
fn per_period_feedback_lands_hard_corners_of_the_grid() {
    let path = "scenes/hong/model_error_grid.toml";
    // (inertia, mass, COM, viscous, Coulomb) of link 2 and joint 2, in the plant
    let corners = [
        [0.006, 0.8, 0.12, 0.00075, 0.00075],
        [0.006, 1.2, 0.18, 0.00075, 0.00225],
        [0.009, 0.8, 0.18, 0.00075, 0.00225],
        [0.006, 1.2, 0.12, 0.00075, 0.00075],
        [0.006, 1.2, 0.18, 0.00075, 0.00075],
        [0.009, 0.8, 0.12, 0.00225, 0.00075],
        [0.009, 1.2, 0.18, 0.00225, 0.00075],
        [0.006, 1.2, 0.12, 0.00075, 0.00225],
        [0.006, 1.2, 0.12, 0.00225, 0.00225],
        [0.009, 1.2, 0.12, 0.00075, 0.00225],
        [0.006, 0.8, 0.12, 0.00225, 0.00075],
        [0.006, 0.8, 0.12, 0.00075, 0.00225],
        [0.009, 1.2, 0.12, 0.00075, 0.00075],
        [0.009, 1.2, 0.12, 0.00225, 0.00075],
        [0.009, 1.2, 0.12, 0.00225, 0.00225],
        [0.009, 0.8, 0.18, 0.00225, 0.00075],
    ];
    for c in corners {
        let mut scene = load(path);
        let keys = [
            "arm.link2.inertia",
            "arm.link2.mass",
            "arm.link2.com",
            "arm.joint2.viscous",
            "arm.joint2.coulomb",
        ];
        let mut set: Vec<Override> = keys
            .iter()
            .zip(c)
            .map(|(k, v)| Override::new(*k, v))
            .collect();
        set.push(Override::text("controller.feedback", "per_period"));
        scene.apply(&set).expect("grid keys");
        let r = run_scene(&scene, path);
        let (ok, e) = lands_within_band(&r);
        println!("{c:?}: {e:.2e} rad, at rest {ok}");
        assert!(ok, "{c:?}: missed by {e}");
    }
}
