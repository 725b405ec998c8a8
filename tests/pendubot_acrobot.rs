//! The shipped scenes/pendubot/ and scenes/acrobot/ scenes on Rapier with their encoders: the
//! LQR balance from 0.05 rad off the top back within 1e-3 rad in 3 s, and the swing-up from
//! hanging at rest to within 0.01 rad of the top, held there for 5 s (issue 22's Must show).
//!
//! Every number is read off the true state of the simulated run (the trace's `phi`, `psi`),
//! measured from the top, `phi = pi`, `psi = 0`, without wrapping. The bands are the issue's;
//! they lie well above what the encoders resolve: the coarsest encoder here, joint 2's default
//! 24000 counts a turn, reads 2.6e-4 rad a count, so 1e-3 rad is about four counts and 0.01 rad
//! about forty (the acrobot's 200000-count encoders read 3.1e-5 rad a count).

#![allow(clippy::unwrap_used)] // a test crate may unwrap

use std::f64::consts::PI;
use std::path::Path;
use underarm::experiment::{Experiment, RunResult};
use underarm::plant::Engine;
use underarm::scene::Scene;

fn run(file: &str) -> RunResult {
    let scene = Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
    assert_eq!(scene.plant.engine, Engine::Rapier, "{file}");
    assert!(
        scene.sensors.counts_per_rev.iter().all(|&c| c > 0),
        "{file}: the scene reads encoders"
    );
    Experiment::new(&scene).unwrap().run()
}

/// The largest distance of the two joints from the top.
fn off_top(phi: f64, psi: f64) -> f64 {
    (phi - PI).abs().max(psi.abs())
}

/// The time from which the arm stays within `band` of the top to the run's end (None: it ends
/// outside the band).
fn settled(run: &RunResult, band: f64) -> Option<f64> {
    let samples = &run.trace.samples;
    let last_out = samples
        .iter()
        .rposition(|s| off_top(s.truth.phi, s.truth.psi) > band);
    match last_out {
        None => Some(0.0),
        Some(k) if k + 1 < samples.len() => Some(run.trace.time(k + 1)),
        Some(_) => None,
    }
}

fn balance(file: &str) -> f64 {
    let run = run(file);
    let x0 = run.scene.initial;
    assert!(
        ((PI - x0.phi) - 0.05).abs() < 1e-12 && (x0.psi - 0.05).abs() < 1e-12,
        "{file}: starts 0.05 rad off the top on each joint"
    );
    assert!(run.scene.timing.duration <= 3.0 + 1e-12, "{file}");
    let e = run.final_state;
    assert!(off_top(e.phi, e.psi) < 1e-3, "{file}: ends {e:?}");
    let t = settled(&run, 1e-3).unwrap();
    assert!(t < 3.0, "{file}: within 1e-3 rad from {t} s");
    t
}

#[test]
fn the_pendubot_lqr_balances_within_a_milliradian_in_3_s() {
    // Measured: within 1e-3 rad from 1.63 s.
    let t = balance("scenes/pendubot/balance.toml");
    assert!(t > 1.0, "{t}");
}

#[test]
fn the_acrobot_lqr_balances_within_a_milliradian_in_3_s() {
    // Measured: within 1e-3 rad from 2.34 s.
    let t = balance("scenes/acrobot/balance.toml");
    assert!(t > 1.0, "{t}");
}

/// The swing-up from hanging at rest: the time from which it stays within 0.01 rad of the top.
fn swing_up(file: &str) -> f64 {
    let run = run(file);
    let first = run.trace.samples[0].truth;
    assert_eq!(
        [first.phi, first.psi, first.phi_dot, first.psi_dot],
        [0.0; 4],
        "{file}: starts hanging at rest (down = 0)"
    );
    let g = run.scene.plant.gravity;
    assert!(g.g == 9.81 && g.down == 0.0, "{file}: {g:?}");
    // The trajectory was planned within the actuator's limit (the run's torque is clamped to
    // it by the actuator).
    let limit = run.scene.actuator.torque_limit;
    let csv = Path::new(file).with_file_name("swingup_trajectory.csv");
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(csv)).unwrap();
    for line in text.lines().skip(1) {
        let cols: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        assert!(
            cols[5].abs() <= limit && cols[6].abs() <= limit,
            "{file}: {line}"
        );
    }
    let t = settled(&run, 0.01).unwrap();
    let end = run.trace.time(run.trace.samples.len() - 1) + run.trace.control_period;
    assert!(
        end - t >= 5.0,
        "{file}: within 0.01 rad from {t} s to {end} s"
    );
    t
}

#[test]
fn the_pendubot_swings_up_and_holds_the_top_for_5_s() {
    // Measured: within 0.01 rad from 1.66 s of 8 s.
    let t = swing_up("scenes/pendubot/swingup.toml");
    assert!(t > 1.0, "{t}");
}

#[test]
fn the_acrobot_swings_up_and_holds_the_top_for_5_s() {
    // Measured: within 0.01 rad from 2.59 s of 8 s.
    let t = swing_up("scenes/acrobot/swingup.toml");
    assert!(t > 1.0, "{t}");
}
