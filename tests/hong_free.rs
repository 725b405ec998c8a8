//! Hong Figs. 7, 8 and his potentiometers: a free joint steered by Pattern #1 on the Rapier
//! plant (this is about the plant's response to the vibration).

mod hong_support;
use hong_support::*;

fn landed_run(path: &str) -> (f64, f64, f64, f64) {
    let r = run(path);
    assert!(flag(&r, &["landed"]), "{path} did not land");
    assert_eq!(text(&r, &["pattern"]), "#1");
    let (psi, phi) = (
        number(&r, &["final_error", "psi"]),
        number(&r, &["final_error", "phi"]),
    );
    let (v, t) = (
        number(&r, &["landing_velocity"]),
        number(&r, &["time_to_target"]),
    );
    println!(
        "{path}: psi error {psi:.2e}, phi error {phi:.2e}, landing rate {v:.4} rad/s, {t:.2} s"
    );
    (psi, phi, v, t)
}

#[test]
fn pattern1_lands_at_pi_over_4_fig7() {
    let (psi, phi, _, t) = landed_run("scenes/hong/pattern1.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}

#[test]
fn free_from_0p4_lands_fig8() {
    let (psi, phi, _, t) = landed_run("scenes/hong/free_0p4.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}

/// Hong's 10 Hz filtered potentiometers: the filter delays and shrinks the ripple in the
/// boundary samples the pattern reads and lags the joint-1 feedback. Read as they come, the run
/// does not land; undone by a controller that knows the filter, it lands as with encoders.
#[test]
fn potentiometer_filter_costs_fig8_its_landing_unless_undone() {
    let r = run("scenes/hong/potentiometer.toml");
    let psi = number(&r, &["final_error", "psi"]);
    let rounds = number(&r, &["rounds"]);
    let landed = flag(&r, &["landed"]);
    println!(
        "10 Hz low-pass, read as is: landed {landed}, psi error {psi:.3e} rad, rounds {rounds}, \
         rate {:.3} rad/s",
        number(&r, &["landing_velocity"])
    );
    // The cost, as measured: no landing in the run, after starting over twice.
    assert!(
        !landed && rounds >= 2.0 && psi.abs() > 0.1,
        "the filter cost nothing?"
    );
    let (psi, phi, _, t) = landed_run("scenes/hong/potentiometer_unfiltered.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}

/// What model error does to an open-loop method: the plant's `d` is 1.1, the controller's 1.
/// The once-per-period readings still steer joint 2 onto the target, after starting over, but
/// the vibration was planned for the wrong coupling: joint 2 arrives still moving and joint 1's
/// linearization misses its set point. With the matched model (Fig. 7) both are 30 times
/// smaller: 2.7e-3 rad/s and 2.9e-5 rad.
#[test]
fn model_mismatch_lands_but_coasts_and_misses_joint_1() {
    let r = run("scenes/hong/model_mismatch.toml");
    assert!(flag(&r, &["landed"]));
    let psi = number(&r, &["final_error", "psi"]);
    let phi = number(&r, &["final_error", "phi"]);
    let v = number(&r, &["landing_velocity"]);
    let rounds = number(&r, &["rounds"]);
    println!("model mismatch: psi {psi:.2e}, phi {phi:.2e}, rate {v:.3}, rounds {rounds}");
    assert!(
        psi.abs() < 1e-3,
        "the landing itself is still within 1e-3 rad: {psi}"
    );
    assert!(rounds >= 1.0, "the first pass misjudges the orbit");
    assert!(v.abs() > 0.05, "joint 2 keeps coasting at {v} rad/s");
    assert!(
        phi.abs() > 1e-3,
        "joint 1 misses its set point by {phi} rad"
    );
}
