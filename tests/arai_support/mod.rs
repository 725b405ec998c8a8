//! Helpers for the Arai reproductions: load a scene under `scenes/arai/`, run it, read the
//! controller's report.
#![allow(dead_code)]

use std::path::Path;
use underarm::experiment::{Experiment, RunResult};
use underarm::scene::{Engine, Scene};
use underarm_control::{Report, ReportValue};

/// The 200 000 P/R joint-1 encoder's count, rad.
pub const PHI_COUNT: f64 = std::f64::consts::TAU / 200_000.0;

/// The 24 000 P/R encoder's count, rad.
pub const PSI_COUNT: f64 = std::f64::consts::TAU / 24_000.0;

pub fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/arai")
        .join(name);
    Scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

pub fn run(scene: &Scene) -> RunResult {
    let result = Experiment::new(scene)
        .unwrap_or_else(|e| panic!("{}: {e}", scene.name))
        .run();
    assert!(result.stopped.is_none(), "{:?}", result.stopped);
    result
}

pub fn on(mut scene: Scene, engine: Engine) -> Scene {
    scene.plant.engine = engine;
    scene
}

pub fn number(r: &Report, key: &str) -> f64 {
    match r.get(key) {
        Some(ReportValue::Number(x)) => *x,
        other => panic!("{key}: {other:?}"),
    }
}

pub fn final_error(r: &Report, joint: &str) -> f64 {
    match r.get("final_error") {
        Some(ReportValue::Map(m)) => number(m, joint),
        other => panic!("final_error: {other:?}"),
    }
}

pub fn scene_path(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/arai")
        .join(name)
}

/// Runs a sweep scene on a pool of `threads` workers.
pub fn sweep(name: &str, threads: usize) -> underarm::sweep::SweepResult {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("a pool");
    pool.install(|| underarm::sweep::run(&scene_path(name), &underarm::progress::Silent))
        .unwrap_or_else(|e| panic!("{e}"))
}
