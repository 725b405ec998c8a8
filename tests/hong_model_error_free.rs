//! Hong's closed loop (`feedback = "per_period"`) on a free joint against a wrong plant: the 32
//! corners of `scenes/hong/model_error_grid_free.toml` (0.5 rad -> pi/4; link-2 inertia, mass
//! and COM each 20 % off and joint 1's viscous and Coulomb friction each 50 % off, in the plant
//! only; Rapier at its default solver settings). Prints the table docs/hong.md shows and holds
//! every corner to land within 1e-3 rad and stay there for 10 s after the stop.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use underarm::progress::Silent;
use underarm::scene::Scene;
use underarm::sweep::{self, Row, Status};

const SCENE: &str = "scenes/hong/model_error_grid_free.toml";

/// The band for a wrong model: within 1e-3 rad of the target at the stop and over the
/// 10 s after it.
const BAND: f64 = 1e-3;

/// How long a landing is held to the band after the stop, s.
const HOLD: f64 = 10.0;

/// The corner's plant value under `key`, in percent off the controller's model.
fn off(row: &Row, key: &str, nominal: f64) -> f64 {
    100.0 * (row.value(key).unwrap() / nominal - 1.0)
}

#[test]
fn per_period_feedback_lands_free_joint_corners_of_the_grid() {
    let scene = Scene::load(Path::new(SCENE)).unwrap();
    let nominal = [
        ("arm.link2.inertia", scene.arm.link2.inertia),
        ("arm.link2.mass", scene.arm.link2.mass),
        ("arm.link2.com", scene.arm.link2.com),
        ("arm.joint1.viscous", scene.arm.joint1.viscous),
        ("arm.joint1.coulomb", scene.arm.joint1.coulomb),
    ];
    let rows = sweep::run_scenes(sweep::scenes_of(&scene).unwrap(), &Silent).rows;
    assert_eq!(rows.len(), 32);
    println!(
        "| corner | I2 % | m2 % | c2 % | b_v1 % | b_C1 % | abs(error) rad | drift in 10 s rad | rate at the stop rad/s | rounds | holds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut holding = Vec::new();
    for row in &rows {
        assert!(matches!(row.status, Status::Ok), "corner {}", row.run);
        let value = |key: &str| row.value(key).unwrap_or(f64::NAN);
        let e = value("final_error.psi").abs();
        let drift = value("hold_error");
        let held = value("hold_time") >= HOLD - 1e-9;
        let ok = e <= BAND && drift <= BAND && held;
        if ok {
            holding.push(row.run);
        }
        let pct: Vec<String> = nominal
            .iter()
            .map(|(k, v)| format!("{:+.0}", off(row, k, *v)))
            .collect();
        println!(
            "| {} | {} | {e:.1e} | {drift:.1e} | {:.1e} | {} | {} |",
            row.run,
            pct.join(" | "),
            value("landing_velocity"),
            value("rounds"),
            if ok { "✓" } else { "" }
        );
    }
    println!("holding: {} of {}: {holding:?}", holding.len(), rows.len());
    for c in 0..rows.len() {
        assert!(holding.contains(&c), "corner {c} does not hold");
    }
}
