//! Hong Figs. 9-11: a passive joint (slip-ring friction) on the Rapier plant (this is about the
//! plant's friction).

mod hong_support;
use hong_support::*;

/// Fig. 10: to the phase-plane point (pi/2, 0.5) from rest at 0.3 rad (alpha0 = 0.7402).
#[test]
fn compensation_reaches_fig10s_point_and_its_absence_falls_short() {
    let arrival = |path: &str| {
        let r = run(path);
        let (psi, rate) = (
            number(&r, &["landing_psi"]),
            number(&r, &["landing_velocity"]),
        );
        println!("{path}: arrives at ({psi:.4}, {rate:.4})");
        assert!(
            (psi - std::f64::consts::FRAC_PI_2).abs() < 0.05,
            "{path}: {psi}"
        );
        rate
    };
    let with = arrival("scenes/hong/passive_compensated.toml");
    let without = arrival("scenes/hong/passive_uncompensated.toml");
    assert!((0.5..0.6).contains(&with), "compensated: {with}");
    assert!(without < 0.45, "uncompensated: {without}");
}

/// Fig. 11: 20 deg to 30 deg, read once joint 2 has come to rest on its friction.
#[test]
fn passive_joint_lands_20_to_30_deg_fig11() {
    let r = run("scenes/hong/passive_20_30.toml");
    assert!(flag(&r, &["landed"]) && flag(&r, &["at_rest"]));
    let e = number(&r, &["final_error", "psi"]);
    println!(
        "20 -> 30 deg: psi error {e:.2e} rad at rest, phi error {:.2e}",
        number(&r, &["final_error", "phi"])
    );
    assert!(e.abs() < 2e-3, "{e}");
}
