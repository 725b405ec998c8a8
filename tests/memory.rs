//! Bounded memory: a streamed trace is the file a whole run writes, with the same summary, and
//! a long streamed run holds at most the plots' copy, however long it is.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::{Path, PathBuf};
use underarm::experiment::{Experiment, RunResult};
use underarm::output::summary;
use underarm::record::{Kept, MAX_SAMPLES, write_trace};
use underarm::scene::Scene;

fn scene(path: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).expect("scene loads")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("underarm-memory-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The summary without its one wall-clock field.
fn summary_of(r: &RunResult) -> serde_json::Value {
    let mut s = summary(r);
    s.as_object_mut().unwrap().remove("wall_time_s");
    s
}

#[test]
fn a_streamed_run_writes_the_whole_runs_trace_and_summary() {
    let dir = scratch("same");
    // Arai's and a pd controller (which read the true history and do not), an open loop with
    // brake events, a tracking law; Rapier and the analytic plant.
    let mut scenes: Vec<Scene> = [
        "scenes/default.toml",
        "scenes/pd_setpoint.toml",
        "scenes/brake_bang_bang.toml",
        "scenes/arai/track.toml",
    ]
    .into_iter()
    .map(scene)
    .collect();
    let mut analytic = scene("scenes/pd_setpoint.toml");
    analytic.plant.engine = underarm::scene::Engine::Analytic;
    scenes.push(analytic);
    for (i, s) in scenes.iter().enumerate() {
        let whole = Experiment::new(s).unwrap().run();
        let mut csv = Vec::new();
        write_trace(&mut csv, &whole.trace, 1).unwrap();

        let path = dir.join(format!("trace-{i}.csv"));
        let mut e = Experiment::new(s).unwrap();
        e.stream_trace(&path, 1, Kept::ForPlots).unwrap();
        let streamed = e.run();
        assert!(matches!(streamed.streamed, Some(Ok(()))), "{}", s.name);
        assert!(std::fs::read(&path).unwrap() == csv, "{}: trace", s.name);
        assert_eq!(summary_of(&streamed), summary_of(&whole), "{}", s.name);
        // A short run's plots see every sample.
        assert_eq!(streamed.trace.samples, whole.trace.samples, "{}", s.name);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_default_scene_run_long_gives_the_whole_runs_summary() {
    // Arai's PTP move, then 20 s of the brake holding (and slipping): the streamed run keeps
    // period II's boundaries and the last one of the true history, the whole run every one.
    let dir = scratch("default");
    let mut s = scene("scenes/default.toml");
    s.timing.duration = 20.0;
    let whole = Experiment::new(&s).unwrap().run();
    let mut e = Experiment::new(&s).unwrap();
    e.stream_trace(&dir.join("trace.csv"), 1, Kept::ForPlots)
        .unwrap();
    let streamed = e.run();
    assert!(matches!(streamed.streamed, Some(Ok(()))));
    assert_eq!(summary_of(&streamed), summary_of(&whole));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_long_streamed_run_holds_a_bounded_copy_that_keeps_the_peaks() {
    // 3 x the copy of PD on the analytic plant, released: the arm swings on joint 2 all along.
    let dir = scratch("long");
    let mut s = scene("scenes/pd_setpoint.toml");
    s.plant.engine = underarm::scene::Engine::Analytic;
    s.brake = None;
    let steps = 3 * MAX_SAMPLES + 7;
    s.timing.duration = steps as f64 * s.timing.control_period;
    let path = dir.join("trace.csv");
    let mut e = Experiment::new(&s).unwrap();
    e.stream_trace(&path, 1, Kept::ForPlots).unwrap();
    let mut held = 0;
    while !e.is_done() {
        e.step().unwrap();
        held = held.max(e.trace().samples.len());
    }
    assert!(held <= MAX_SAMPLES, "{held} samples held");
    let r = e.finish(0.0, None);
    assert!(matches!(r.streamed, Some(Ok(()))));
    assert_eq!(r.steps, steps);

    // The file has every row; the copy's extremes and the summary's peak are the file's.
    let text = std::fs::read_to_string(&path).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(11).map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), steps);
    let extremes = |x: &mut dyn Iterator<Item = f64>| {
        x.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
    };
    let samples = &r.trace.samples;
    let (t_last, psi, psi_dot, tau) = (rows[steps - 1][0], 2, 4, 10);
    assert_eq!(samples.last().unwrap().measured.t, t_last);
    assert_eq!(
        extremes(&mut samples.iter().map(|s| s.truth.psi)),
        extremes(&mut rows.iter().map(|r| r[psi]))
    );
    assert_eq!(
        extremes(&mut samples.iter().map(|s| s.truth.psi_dot)),
        extremes(&mut rows.iter().map(|r| r[psi_dot]))
    );
    let peak = rows.iter().map(|r| r[tau].abs()).fold(0.0, f64::max);
    assert_eq!(r.peak_torque, peak);
    std::fs::remove_dir_all(&dir).unwrap();
}
