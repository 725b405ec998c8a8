//! `underarm bench`: plant and end-to-end speed, measured in one run on this machine.

mod mujoco;
mod rapier_patch;
mod swing_up;
mod work_precision;

use crate::error::Error;
use std::f64::consts::TAU;
use std::path::Path;
use std::time::Instant;
use underarm::experiment::Experiment;
use underarm::output;
use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Plant, PlantInput};
use underarm::progress::Silent;
use underarm::scene::{Engine, Scene};
use underarm::staging::Staging;
use underarm::sweep::{self, Row};

/// The free elbow under a sine: the former default scene.
fn sine_scene() -> Scene {
    Scene::parse(
        "scenes/open_loop_sine.toml",
        include_str!("../../../scenes/open_loop_sine.toml"),
        Path::new("."),
    )
    .expect("the shipped sine scene parses")
}

/// Measures everything, with `quick` on shorter runs, and writes the bench's files (the
/// MuJoCo model and log of the swing-up) into `out`.
pub(crate) fn run(quick: bool, out: &Path) -> Result<(), Error> {
    let staging = Staging::new(out)?;
    let scratch = std::env::temp_dir().join(format!("underarm-bench-{}", std::process::id()));
    let scene = sine_scene();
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

    let three = end_to_end(&scene, &scratch.join("sine"));
    println!(
        "end to end, the 3 s sine scene with its files written: {:.4} s",
        three
    );
    let mut long = scene.clone();
    long.timing.duration = if quick { 30.0 } else { 300.0 };
    let mut rows = Vec::new();
    for engine in [Engine::Rapier, Engine::Analytic] {
        long.plant.engine = engine;
        rows.push((engine, end_to_end(&long, &scratch.join("sine"))));
    }
    println!(
        "end to end, a {} s free-elbow run at 1 ms, every step written:",
        long.timing.duration
    );
    let mujoco = mujoco_sine(&long, &scratch.join("mujoco-sine.csv"));
    if let Ok((version, seconds)) = &mujoco {
        for (integrator, secs) in seconds {
            println!(
                "  MuJoCo {version} {integrator:<5} {secs:.3} s  (a Python loop, as its users write it)"
            );
        }
    }
    for (engine, secs) in &rows {
        let name = format!("{engine:?}").to_lowercase();
        match &mujoco {
            Ok((_, seconds)) => {
                let of = seconds
                    .iter()
                    .map(|(i, m)| format!("{:.2} of {i}'s", secs / m))
                    .collect::<Vec<_>>()
                    .join(", ");
                println!("  {name:<8} {secs:.3} s  ({of}; aim: under 0.5)");
            }
            Err(e) => println!("  {name:<8} {secs:.3} s  (no MuJoCo to compare: {e})"),
        }
    }

    sweep_against_mujoco(&scene, if quick { 20 } else { 200 });
    let mut failed = Vec::new();
    failed.extend(swing_up::run(quick, staging.path(), out, &scratch).err());
    work_precision::run(&scene, &swing_up::scene(&scratch), quick, staging.path())?;
    let _ = std::fs::remove_dir_all(&scratch);
    staging.commit()?;
    println!("the bench's files: {}", out.display());
    match failed.is_empty() {
        true => Ok(()),
        false => Err(Error::BenchCheck(failed.join("; "))),
    }
}

/// The sweep work of issue 10 in one run: `runs` open-loop runs of the 3 s default scene (free
/// elbow, 1 ms) through the sweep's path (in lockstep, chunks of runs on one Rapier world per
/// thread), each reduced to its row, on the Rapier plant at the scene's 4 solver iterations and
/// at 1, and at 1 with a world per run; then MuJoCo's C `rollout` on the same arm, torque and
/// threads, with its Euler and RK4 integrators. Every time is the best of three. Each line gives run 0's max |psi| error against the
/// analytic plant, so speed is read beside accuracy.
fn sweep_against_mujoco(scene: &Scene, runs: usize) {
    let threads = rayon::current_num_threads();
    println!(
        "the sweep work: {runs} open-loop runs x {} s at 1 ms, free elbow, {threads} threads:",
        scene.timing.duration
    );
    let reference = trajectory(
        &mut AnalyticPlant::new(&scene.plant_config()),
        scene.steps(),
    );
    let error = |psi: &[f64]| {
        psi.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max)
    };
    let mut rapier = Vec::new();
    for (iterations, alone) in [
        (scene.plant.solver_iterations, false),
        (1, false),
        (1, true),
    ] {
        let mut s = scene.clone();
        s.plant.solver_iterations = iterations;
        // The best of three, as MuJoCo's rollout is timed.
        let secs = (0..3)
            .map(|_| sweep_seconds(&s, runs, alone))
            .fold(f64::INFINITY, f64::min);
        let psi = trajectory(&mut RapierPlant::new(&s.plant_config()), s.steps());
        rapier.push((iterations, alone, secs, error(&psi)));
    }
    let mujoco = mujoco_rollout(runs, scene.steps(), threads);
    for (iterations, alone, secs, err) in &rapier {
        let mut line = format!(
            "  rapier, {iterations} solver iteration{}, {:<15}  {secs:>7.3} s   max |psi error| {err:.1e}",
            if *iterations == 1 { " " } else { "s" },
            if *alone {
                "a world per run"
            } else {
                "lockstep"
            }
        );
        if let Ok(m) = &mujoco {
            line += &format!(
                "   MuJoCo Euler / rapier = {:.2}  (aim: 2)   MuJoCo RK4 / rapier = {:.2}",
                m.euler.0 / secs,
                m.rk4.0 / secs
            );
        }
        println!("{line}");
    }
    match mujoco {
        Ok(m) => {
            for (name, (secs, psi)) in [("Euler", &m.euler), ("RK4", &m.rk4)] {
                println!(
                    "  MuJoCo {} rollout, {name:<5}  {secs:>7.3} s   max |psi error| {:.1e}",
                    m.version,
                    error(psi)
                );
            }
        }
        Err(why) => println!("  MuJoCo: not measured: {why}"),
    }
}

/// Seconds for `runs` seeded copies of `scene` through the sweep's own path (in lockstep on
/// one Rapier world per chunk of runs), or with `alone` each on a plant of its own.
fn sweep_seconds(scene: &Scene, runs: usize, alone: bool) -> f64 {
    use rayon::prelude::*;
    let scenes: Vec<(Scene, Row)> = (0..runs)
        .map(|run| {
            let mut s = scene.clone();
            s.timing.seed = run as u64;
            let row = Row {
                run,
                seed: s.timing.seed,
                ..Row::default()
            };
            (s, row)
        })
        .collect();
    let start = Instant::now();
    let rows = if alone {
        scenes
            .into_par_iter()
            .map(|(s, row)| sweep::run_point(&s, row))
            .collect()
    } else {
        sweep::run_scenes(scenes, &Silent).rows
    };
    assert!(
        rows.iter().all(|r| r.status == sweep::Status::Ok),
        "the default scene's runs end well"
    );
    std::hint::black_box(rows);
    start.elapsed().as_secs_f64()
}

/// psi after each of `steps` steps of the sine drive.
fn trajectory(plant: &mut impl Plant, steps: usize) -> Vec<f64> {
    (0..steps)
        .map(|k| {
            plant.step(&sine(k));
            plant.state().psi
        })
        .collect()
}

/// MuJoCo's timings (best of three) and run 0's psi, for Euler and RK4.
struct MuJoCo {
    version: String,
    euler: (f64, Vec<f64>),
    rk4: (f64, Vec<f64>),
}

fn mujoco_rollout(runs: usize, steps: usize, threads: usize) -> Result<MuJoCo, String> {
    let args = [runs, steps, threads, 3].map(|n| n.to_string());
    let v = mujoco::run("rollout", MUJOCO_SCRIPT, &args, &serde_json::Value::Null)?;
    let run = |key: &str| -> Result<(f64, Vec<f64>), String> {
        Ok((
            mujoco::number(&v, &format!("{key}_s"))?,
            mujoco::numbers(&v, &format!("{key}_psi"))?,
        ))
    };
    Ok(MuJoCo {
        version: v["version"].as_str().unwrap_or("?").to_string(),
        euler: run("euler")?,
        rk4: run("rk4")?,
    })
}

/// MuJoCo's version and seconds (best of three, per integrator) for `scene`'s free-elbow sine run
/// in a Python loop, every step logged and written as CSV to `log`.
fn mujoco_sine(scene: &Scene, log: &Path) -> Result<(String, Vec<(String, f64)>), String> {
    let _ = std::fs::create_dir_all(log.parent().unwrap_or(Path::new(".")));
    let initial = scene.initial;
    let input = mujoco::arm(
        &scene.arm,
        scene.actuator.torque_limit,
        serde_json::json!({
            "job": "sine",
            "dt": scene.timing.control_period,
            "steps": scene.steps(),
            "amplitude": 0.5,
            "frequency_hz": 1.5,
            "initial": [initial.phi, initial.psi, initial.phi_dot, initial.psi_dot],
            "integrators": ["Euler", "RK4"],
            "repeats": 3,
            "log": log,
        }),
    );
    let v = mujoco::run("sine", mujoco::ARM, &[], &input)?;
    let seconds = ["Euler", "RK4"]
        .into_iter()
        .map(|i| {
            v["seconds"][i]
                .as_f64()
                .map(|s| (i.to_string(), s))
                .ok_or_else(|| format!("no `seconds.{i}` in MuJoCo's output"))
        })
        .collect::<Result<_, _>>()?;
    Ok((v["version"].as_str().unwrap_or("?").to_string(), seconds))
}

const MUJOCO_SCRIPT: &str = include_str!("../../../scripts/mujoco_rollout.py");

fn steps_per_second(mut plant: impl Plant, steps: usize) -> f64 {
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        plant.step(&PlantInput {
            torque: 0.5 * (TAU * 1.5 * t).sin(),
            brake_engaged: false,
            ..Default::default()
        });
    }
    std::hint::black_box(plant.state());
    steps as f64 / start.elapsed().as_secs_f64()
}

/// Max |psi| difference between the Rapier and analytic plants over 3 s of the sine drive.
fn psi_error(cfg: &underarm::plant::PlantConfig) -> f64 {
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
        ..Default::default()
    }
}

/// Seconds to run `scene` and write its files into `out`.
fn end_to_end(scene: &Scene, out: &std::path::Path) -> f64 {
    let start = Instant::now();
    let result = Experiment::new(scene)
        .expect("the bench scenes' plans are accepted")
        .run();
    let staging = underarm::staging::Staging::new(out).expect("the temporary folder is writable");
    output::write_run(staging.path(), &result).expect("the temporary folder is writable");
    staging.commit().expect("the temporary folder is writable");
    start.elapsed().as_secs_f64()
}
