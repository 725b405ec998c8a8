//! Shared by the Hong tests: run a scene, read the controller's report.
// Each test file uses a subset of these helpers.
#![allow(dead_code)]

pub use underarm::experiment::{Experiment, RunResult};
use underarm::scene::Scene;
use underarm_control::ReportValue;

/// What a free joint's landing is held to after its stop: the scene's `tolerance` (1e-4 rad) plus
/// `rest_rate` (9e-5 rad/s) over the 10 s watched, rounded up.
pub const HOLD: f64 = 1e-3;

pub fn load(path: &str) -> Scene {
    Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).expect("scene loads")
}

pub fn run(path: &str) -> RunResult {
    run_scene(&load(path), path)
}

pub fn run_scene(scene: &Scene, path: &str) -> RunResult {
    let result = Experiment::new(scene).expect("plan accepted").run();
    assert!(result.stopped.is_none(), "{path}: {:?}", result.stopped);
    result
}

/// A report entry by path (`["final_error", "psi"]`).
pub fn value<'a>(r: &'a RunResult, path: &[&str]) -> &'a ReportValue {
    let mut v = r
        .report
        .get(path[0])
        .unwrap_or_else(|| panic!("no `{}` in the report", path[0]));
    for p in &path[1..] {
        let ReportValue::Map(m) = v else {
            panic!("`{p}`: not a map")
        };
        v = m.get(p).unwrap_or_else(|| panic!("no `{p}` in the report"));
    }
    v
}

pub fn number(r: &RunResult, path: &[&str]) -> f64 {
    match value(r, path) {
        ReportValue::Number(x) => *x,
        other => panic!("{path:?}: {other:?}"),
    }
}

pub fn text(r: &RunResult, path: &[&str]) -> String {
    match value(r, path) {
        ReportValue::Text(s) => s.clone(),
        other => panic!("{path:?}: {other:?}"),
    }
}

pub fn flag(r: &RunResult, path: &[&str]) -> bool {
    match value(r, path) {
        ReportValue::Bool(b) => *b,
        other => panic!("{path:?}: {other:?}"),
    }
}

/// Read off the trace, not the report: the largest `|psi - target|` of the true state over the
/// `span` seconds after the vibration stops (the controller's phase turns to `hold`), and how
/// many seconds of the run there are after the stop.
pub fn held_on_trace(r: &RunResult, target: f64, span: f64) -> (f64, f64) {
    let samples = &r.trace.samples;
    let stop = samples
        .iter()
        .position(|s| s.phase == "hold")
        .expect("the vibration stops");
    let t_stop = r.trace.time(stop);
    let worst = samples[stop..]
        .iter()
        .take_while(|s| s.measured.t <= t_stop + span + 1e-9)
        .map(|s| (s.truth.psi - target).abs())
        .fold(0.0, f64::max);
    let after = r.trace.time(samples.len() - 1) - t_stop;
    (worst, after)
}

/// What the watched hold of a free joint can be, from its stop: joint 2 keeps its momentum
/// `theta2' + (1 + d cos theta2) theta1'` once joint 1 is held, the rate `landing_velocity`
/// reads, and shifts by `(1 + d cos theta2) e1` while joint 1 settles from its error at the stop
/// (Hong eq. 21b's kinematic part; `1 + d cos <= 2` on Hong's arm, `d = 1`). Over `hold_time`:
/// `|psi error| + |landing rate| hold_time + 2 |phi error|`. A hold within it moved only as the
/// stop state says.
pub fn free_hold_bound(r: &RunResult) -> f64 {
    number(r, &["final_error", "psi"]).abs()
        + number(r, &["landing_velocity"]).abs() * number(r, &["hold_time"])
        + 2.0 * number(r, &["final_error", "phi"]).abs()
}
