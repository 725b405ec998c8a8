//! `underarm bench`: plant and end-to-end speed, measured in one run on this machine.

use crate::experiment::Experiment;
use crate::output;
use crate::plant::analytic::AnalyticPlant;
use crate::plant::rapier::RapierPlant;
use crate::plant::{Plant, PlantInput};
use crate::scene::{Engine, Scene};
use std::f64::consts::TAU;
use std::time::Instant;

/// What MuJoCo's Python bindings took here for the 300 s free-elbow run, written every step (s).
const MUJOCO_300S_RUN: f64 = 2.75;

pub fn run(quick: bool) {
    let scene = Scene::default_scene();
    let cfg = scene.plant_config();
    let scale = if quick { 10 } else { 1 };
    let rapier = steps_per_second(RapierPlant::new(&cfg), 300_000 / scale);
    let analytic = steps_per_second(AnalyticPlant::new(&cfg), 3_000_000 / scale);
    println!("plant steps per second (Table I arm, free elbow, 1 ms, sine torque):");
    println!(
        "  rapier   {:>12.0}  (aim: 150000; {} substep, {} solver iterations)",
        rapier, cfg.substeps, cfg.solver_iterations
    );
    println!("  analytic {:>12.0}  (aim: 3000000)", analytic);
    println!("  analytic / rapier = {:.1}", analytic / rapier);

    println!("rapier accuracy against cost (3 s from psi0 = 0.3, against the analytic plant):");
    println!("  substeps x iterations   max |psi error|   steps per second   cost");
    let mut base = None;
    for (substeps, iterations) in [(1, 1), (2, 1), (1, 4), (4, 1)] {
        let mut c = cfg;
        c.substeps = substeps;
        c.solver_iterations = iterations;
        let error = psi_error(&c);
        let speed = steps_per_second(RapierPlant::new(&c), 30_000 / scale);
        let base = *base.get_or_insert(speed);
        println!(
            "  {substeps} x {iterations}                   {error:.2e}          {speed:>9.0}          {:.1}x",
            base / speed
        );
    }

    let out = std::env::temp_dir().join(format!("underarm-bench-{}", std::process::id()));
    let three = end_to_end(&scene, &out);
    println!(
        "end to end, the 3 s default scene with its files written: {:.4} s",
        three
    );
    let mut long = scene.clone();
    long.duration = if quick { 30.0 } else { 300.0 };
    let mut rows = Vec::new();
    for engine in [Engine::Rapier, Engine::Analytic] {
        long.engine = engine;
        rows.push((engine, end_to_end(&long, &out)));
    }
    println!(
        "end to end, a {} s free-elbow run at 1 ms, every step written:",
        long.duration
    );
    for (engine, secs) in &rows {
        let per_300 = secs * 300.0 / long.duration;
        println!(
            "  {:<8} {:.3} s  ({:.2} of MuJoCo's {MUJOCO_300S_RUN} s for 300 s; aim: under 0.5)",
            format!("{engine:?}").to_lowercase(),
            secs,
            per_300 / MUJOCO_300S_RUN
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

fn steps_per_second(mut plant: impl Plant, steps: usize) -> f64 {
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        plant.step(&PlantInput {
            torque: 0.5 * (TAU * 1.5 * t).sin(),
            brake_engaged: false,
        });
    }
    std::hint::black_box(plant.state());
    steps as f64 / start.elapsed().as_secs_f64()
}

/// Max |psi| difference between the Rapier and analytic plants over 3 s of the sine drive.
fn psi_error(cfg: &crate::plant::PlantConfig) -> f64 {
    let mut r = RapierPlant::new(cfg);
    let mut a = AnalyticPlant::new(cfg);
    (0..3000)
        .map(|k| {
            let u = sine(k);
            r.step(&u);
            a.step(&u);
            (r.state().psi - a.state().psi).abs()
        })
        .fold(0.0, f64::max)
}

fn sine(k: usize) -> PlantInput {
    PlantInput {
        torque: 0.5 * (TAU * 1.5 * k as f64 * 1e-3).sin(),
        brake_engaged: false,
    }
}

fn end_to_end(scene: &Scene, out: &std::path::Path) -> f64 {
    let start = Instant::now();
    let result = Experiment::new(scene)
        .expect("the default scene's plan is accepted")
        .run();
    let staging = crate::staging::Staging::new(out).expect("the temporary folder is writable");
    output::write_run(staging.path(), &result).expect("the temporary folder is writable");
    staging.commit().expect("the temporary folder is writable");
    start.elapsed().as_secs_f64()
}
