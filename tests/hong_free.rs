//! Hong Figs. 7, 8 and his potentiometers: a free joint steered by Pattern #1 on the Rapier
//! plant (this is about the plant's response to the vibration).

mod hong_support;
use hong_support::*;

fn landed(path: &str) -> (f64, f64, f64, f64) {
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
    let (psi, phi, _, t) = landed("scenes/hong/pattern1.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}

#[test]
fn free_from_0p4_lands_fig8() {
    let (psi, phi, _, t) = landed("scenes/hong/free_0p4.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}

/// Hong's 10 Hz filtered potentiometers: the filter delays the boundary samples the pattern
/// reads and the joint-1 feedback, so the run pays in landings.
#[test]
fn potentiometer_filter_costs_fig8_its_landing() {
    let r = run("scenes/hong/potentiometer.toml");
    let psi = number(&r, &["final_error", "psi"]);
    let rounds = number(&r, &["rounds"]);
    println!(
        "10 Hz low-pass: landed {}, psi error {psi:.3e} rad, rounds {rounds}, landing rate {:.3} rad/s",
        flag(&r, &["landed"]),
        number(&r, &["landing_velocity"])
    );
    // the same run with encoders lands within 1e-3 in one pass
    assert!(psi.abs() > 1e-3 || rounds > 0.0, "the filter cost nothing?");
}
