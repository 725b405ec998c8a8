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
    assert!(!landed || psi.abs() > 1e-3, "the filter cost nothing?");
    let (psi, phi, _, t) = landed_run("scenes/hong/potentiometer_unfiltered.toml");
    assert!(psi.abs() < 1e-3 && phi.abs() < 1e-3 && t < 15.0);
}
