//! The pendubot's arm swinging freely in gravity (scenes/pendubot/free_swing.toml) on both
//! plants: the analytic plant keeps its energy to RK4's accuracy, Rapier's first-order step
//! loses it, and the two plants' traces side by side (`target/tmp/figures/vertical_swing.png`,
//! docs/images/vertical_swing.png, the README's plant-accuracy table).

#![allow(clippy::unwrap_used)] // a test crate may unwrap

use std::path::Path;
use underarm::experiment::{Experiment, RunResult};
use underarm::plot::{self, Comparison};
use underarm::scene::{Engine, Scene};

fn scene(engine: Engine, substeps: usize) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/pendubot/free_swing.toml");
    let mut s = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    s.plant.engine = engine;
    s.plant.substeps = substeps;
    s
}

fn run(scene: &Scene) -> RunResult {
    let r = Experiment::new(scene).unwrap().run();
    assert!(r.stopped.is_none(), "{:?}", r.stopped);
    r
}

/// The largest total-energy departure from the start, J.
fn energy_drift(r: &RunResult) -> f64 {
    let model = r.scene.arm.model();
    let e0 = model.energy(&r.trace.samples[0].truth);
    r.trace
        .samples
        .iter()
        .map(|s| (model.energy(&s.truth) - e0).abs())
        .fold(0.0, f64::max)
}

/// The largest `|phi|`, `|psi|` difference over the first `seconds`, rad.
fn difference(a: &RunResult, b: &RunResult, seconds: f64) -> f64 {
    let n = (seconds / a.trace.control_period).round() as usize;
    a.trace.samples[..=n]
        .iter()
        .zip(&b.trace.samples)
        .map(|(a, b)| {
            (a.truth.phi - b.truth.phi)
                .abs()
                .max((a.truth.psi - b.truth.psi).abs())
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_pendubots_free_swing_on_both_plants() {
    let analytic = run(&scene(Engine::Analytic, 1));
    let rapier = run(&scene(Engine::Rapier, 1));
    let e0 = analytic
        .scene
        .arm
        .model()
        .energy(&analytic.trace.samples[0].truth);
    // 10 s, 1 ms. Measured: the analytic plant (RK4) 1.6e-8 J; Rapier at its default 1 x 4
    // up to 3.5e-2 J (8 % of the 0.46 J the swing starts with above the hanging rest). The
    // swing is chaotic (the two plants part by radians after about 3 s), so Rapier's energy
    // error follows its own path: 1.9e-2 J at 4 substeps, 4.3e-4 J at 64.
    let (ea, er) = (energy_drift(&analytic), energy_drift(&rapier));
    println!("energy above rest {e0:.4} J; drift in 10 s: analytic {ea:.2e} J, rapier {er:.2e} J");
    assert!(ea < 3e-8, "analytic: {ea:e} J");
    assert!(er > 1e-2 && er < 0.1, "rapier 1 x 4: {er:e} J");
    let finer = run(&scene(Engine::Rapier, 4));
    let er4 = energy_drift(&finer);
    println!("rapier 4 x 4: {er4:.2e} J");
    assert!(er4 < er, "4 x 4: {er4:e} J");
    // The two plants over the first 2 s, first order in the step: measured 1.35e-2 rad at
    // 1 x 4, 3.39e-3 at 4 x 4 (0.25 ms, the "about 3e-3 rad"), 2.1e-4 at 64 x 4.
    let (d1, d4) = (
        difference(&analytic, &rapier, 2.0),
        difference(&analytic, &finer, 2.0),
    );
    let mut short = scene(Engine::Rapier, 64);
    short.timing.duration = 2.0;
    let d64 = difference(&analytic, &run(&short), 2.0);
    println!(
        "max |phi|, |psi| difference in 2 s: 1 x 4 {d1:.2e}, 4 x 4 {d4:.2e}, 64 x 4 {d64:.2e} rad"
    );
    assert!(d1 > 1e-2 && d1 < 2e-2, "1 x 4: {d1:e} rad");
    assert!((d4 / d1 - 0.25).abs() < 0.01, "4 x 4: {d4:e} rad");
    assert!((d64 / d1 - 1.0 / 64.0).abs() < 0.002, "64 x 4: {d64:e} rad");

    let mut shown = [analytic, rapier];
    for r in &mut shown {
        r.scene.timing.duration = 2.0;
        r.trace.samples.truncate(2001);
    }
    let figure = Comparison::new(
        "The pendubot's free swing from (pi/2, 0.3), 2 s: the two plants side by side",
        &[
            ("(a) analytic plant, RK4 at 1 ms", &shown[0]),
            ("(b) Rapier, 1 ms, 1 substep x 4 iterations", &shown[1]),
        ],
    );
    assert!(plot::lint(&figure).is_empty(), "{:?}", plot::lint(&figure));
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures");
    std::fs::create_dir_all(&out).unwrap();
    for ext in ["png", "svg"] {
        let _ = std::fs::remove_file(out.join(format!("vertical_swing.{ext}")));
    }
    let files = plot::write(&figure, &out, "vertical_swing").unwrap();
    assert!(files.iter().all(|f| f.exists()), "{files:?}");
}
