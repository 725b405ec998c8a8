//! Hong's closed loop (`feedback = "per_period"`) under a control delay known to the
//! controller (`[actuator] delay`): it tracks and fits against the reference the plant follows,
//! `delay` periods back, and carries the fitted state to the boundary its decision acts at.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::controller::HongVibrationSpec;

/// Fig. 11 (20 deg to 30 deg, eq. 40, a passive joint) and Fig. 7 (Pattern #1, a free joint)
/// with 1 and 2 control periods of delay land within the scene's tolerance, at rest (passive) or
/// under `rest_rate` (free), as without one; the plant's stop, `delay` periods after the
/// controller's, is where the landing is read. Fitted and tracked against the current
/// reference, Fig. 11's closed loop came to rest 6.7e-4 and 1.8e-3 rad off (joint 1 lags the
/// reference by `alpha D dt` at a vibration's phase, which the fit took for joint 2's motion).
#[test]
fn closed_loop_lands_under_a_known_delay() {
    for path in [
        "scenes/hong/passive_20_30_per_period.toml",
        "scenes/hong/pattern1_per_period.toml",
    ] {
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
                "{path}, delay {delay}: landed {}, psi error {e:.2e} rad, landing velocity \
                 {:.1e} rad/s, {:.2} s",
                flag(&r, &["landed"]),
                number(&r, &["landing_velocity"]),
                number(&r, &["time_to_target"])
            );
            assert!(flag(&r, &["landed"]), "{path}, delay {delay}");
            assert!(
                e.abs() <= tolerance,
                "{path}, delay {delay}: {e} > {tolerance}"
            );
        }
    }
}
