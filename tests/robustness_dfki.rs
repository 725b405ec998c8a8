//! `underarm robustness` on the vertical arm (scenes/pendubot, scenes/acrobot): dfki's families
//! by default, every run scored by dfki's criterion (the final state within
//! `[0.1, 0.1, 0.5, 0.5]` of the top), and what docs/robustness.md measures on the balance
//! scenes, on their own plant (Rapier, encoders), one run per level where the plant draws no
//! noise.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;
use underarm::robustness::{Benchmark, Criterion, Family, RobustnessSpec};
use underarm::scene::Scene;

fn scene(path: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).unwrap_or_else(|e| panic!("{e}"))
}

/// `s` benchmarked at `levels` (`families`: None for the scene's default), `runs` per level.
fn bench(
    s: &Scene,
    families: Option<Vec<Family>>,
    levels: &[(Family, &[f64])],
    runs: usize,
) -> Benchmark {
    let spec = RobustnessSpec {
        runs: Some(runs),
        families,
        levels: levels
            .iter()
            .map(|(f, l)| (*f, l.to_vec()))
            .collect::<BTreeMap<_, _>>(),
        band: None,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    pool.install(|| {
        underarm::robustness::run(s, &spec, None, &mut Vec::new(), &underarm::progress::Silent)
    })
    .unwrap()
}

fn rates(b: &Benchmark, family: Family) -> Vec<f64> {
    b.family(family).map(|c| c.rate()).collect()
}

/// An LQR balance runs dfki's seven families by default, and unperturbed it ends at the top: one
/// run, shared by every family's level 0 (the scene draws no noise).
#[test]
fn the_balance_runs_dfkis_families_scored_at_the_top() {
    let s = scene("scenes/pendubot/balance.toml");
    let zero: Vec<(Family, &[f64])> = Family::DFKI.iter().map(|&f| (f, &[0.0][..])).collect();
    let b = bench(&s, None, &zero, 2);
    let families: Vec<Family> = b.plan.families.iter().map(|(f, _)| *f).collect();
    assert_eq!(families, Family::DFKI);
    assert!(b.plan.skipped.is_empty());
    match b.criterion {
        Criterion::Goal { goal } => assert_eq!([goal.phi, goal.psi], [PI, 0.0]),
        ref other => panic!("expected dfki's criterion, got {other:?}"),
    }
    assert_eq!(b.score(), 1.0, "{:?}", b.cells);
    assert_eq!(b.runs_made, 1);
}

/// The LQR's fastest closed-loop pole is at about 34 rad/s (the summary's eigenvalues): a
/// delay of 20 ms costs it 0.68 rad of phase there and the arm still ends at the top, 30 ms
/// (1.02 rad) loses it, on both arms, with the motor at either joint.
#[test]
fn the_balance_survives_20_ms_of_delay_and_not_30() {
    for path in [
        "scenes/pendubot/balance.toml",
        "scenes/acrobot/balance.toml",
    ] {
        let b = bench(
            &scene(path),
            Some(vec![Family::ControlDelay]),
            &[(Family::ControlDelay, &[20.0, 30.0])],
            1,
        );
        assert_eq!(
            rates(&b, Family::ControlDelay),
            [1.0, 0.0],
            "{path}: {:?}",
            b.cells
        );
    }
}

/// Torque noise reaches the acrobot's motor, at joint 2: with seeds 0 to 2, 1 N m each period
/// (1 ms) leaves the arm at the top, 3 N m throws it off (over 20 seeds: 90 % and 45 %,
/// docs/robustness.md).
#[test]
fn the_acrobots_torque_noise_at_joint_2_fails_it_at_3_n_m() {
    let b = bench(
        &scene("scenes/acrobot/balance.toml"),
        Some(vec![Family::TorqueNoise]),
        &[(Family::TorqueNoise, &[0.0, 1.0, 3.0])],
        3,
    );
    assert_eq!(
        rates(&b, Family::TorqueNoise),
        [1.0, 1.0, 0.0],
        "{:?}",
        b.cells
    );
}
