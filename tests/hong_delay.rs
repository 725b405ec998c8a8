//! Hong's closed loop (`feedback = "per_period"`) under a control delay known to the
//! controller (`[actuator] delay`): it tracks and fits against the reference the plant follows,
//! `delay` periods back, and carries the fitted state to the boundary its decision acts at.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::controller::HongVibrationSpec;

/// Fig. 11 (20 deg to 30 deg, eq. 40) with 1 and 2 control periods of delay lands at rest within
/// the scene's tolerance, as without one. Fitted against the current reference, the closed loop
/// came to rest 6.7e-4 and 1.8e-3 rad off (joint 1 lags the reference by `alpha D dt` at a
/// vibration's phase, which the fit took for joint 2's motion and its coupling).
#[test]
fn closed_loop_lands_under_a_known_delay() {
    let path = "scenes/hong/passive_20_30_per_period.toml";
    for delay in [1_i64, 2] {
        let mut scene = load(path);
        scene.set("actuator.delay", delay).unwrap();
        let tolerance = scene
            .controller
            .settings_mut::<HongVibrationSpec>()
            .unwrap()
            .tolerance;
        let r = run_scene(&scene, path);
        let e = number(&r, &["final_error", "psi"]);
        println!(
            "delay {delay}: landed {}, at rest {}, psi error {e:.2e} rad, {:.2} s",
            flag(&r, &["landed"]),
            flag(&r, &["at_rest"]),
            number(&r, &["time_to_target"])
        );
        assert!(
            flag(&r, &["landed"]) && flag(&r, &["at_rest"]),
            "delay {delay}"
        );
        assert!(e.abs() <= tolerance, "delay {delay}: {e} > {tolerance}");
    }
}
