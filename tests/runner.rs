//! The runner end to end: brake lags and slips as the trace shows them, divergence, PD.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use underarm::brake::BrakeState;
use underarm::experiment::Experiment;
use underarm::scene::Scene;

fn scene(path: &str) -> Scene {
    Scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).expect("scene loads")
}

/// The first time at or after `from` that the brake is in `state`.
fn first(trace: &underarm::record::Trace, state: BrakeState, from: f64) -> Option<f64> {
    trace
        .samples
        .iter()
        .find(|s| s.measured.t >= from - 1e-9 && s.brake == state)
        .map(|s| s.measured.t)
}

#[test]
fn brake_lags_show_in_the_trace() {
    let result = Experiment::new(&scene("scenes/brake_bang_bang.toml"))
        .unwrap()
        .run();
    let tr = &result.trace;
    assert_eq!(tr.samples[0].brake, BrakeState::Holding);
    assert_eq!(first(tr, BrakeState::Releasing, 0.0), Some(0.5));
    let released = first(tr, BrakeState::Released, 0.0).unwrap();
    assert!((released - 0.515).abs() < 1e-9, "released at {released}");
    assert_eq!(first(tr, BrakeState::Engaging, 0.0), Some(0.8));
    // The disk grips at 0.835 s a joint still swinging: it slips until friction stops it.
    let gripped = tr
        .samples
        .iter()
        .find(|s| s.measured.t > 0.8 && s.brake != BrakeState::Engaging)
        .unwrap();
    assert!((gripped.measured.t - 0.835).abs() < 1e-9 && gripped.brake == BrakeState::Slipping);
    let holding = first(tr, BrakeState::Holding, 0.8).unwrap();
    assert!(
        tr.samples
            .iter()
            .filter(|s| s.measured.t >= holding)
            .all(|s| s.brake == BrakeState::Holding)
    );
    assert_eq!(
        result.first_slip,
        Some(0.835),
        "it held the 40 N m drive until released"
    );
    // Held: joint 2 does not move until the disk lets go.
    let psi_at = |t: f64| {
        tr.samples[(t / tr.control_period).round() as usize]
            .truth
            .psi
    };
    assert!((psi_at(0.515) - 0.3).abs() < 1e-6);
    assert!(
        (psi_at(0.8) - 0.3).abs() > 1e-3,
        "joint 2 swings while released"
    );
}

#[test]
fn a_weak_brake_slips_and_the_run_says_so() {
    let mut s = scene("scenes/brake_bang_bang.toml");
    s.brake.as_mut().unwrap().params.holding_torque = 2.0;
    for engine in [
        underarm::scene::Engine::Rapier,
        underarm::scene::Engine::Analytic,
    ] {
        s.plant.engine = engine;
        let result = Experiment::new(&s).unwrap().run();
        let slip = result.first_slip.expect("the brake slips");
        assert!(slip < 0.5, "{engine:?}: first slip at {slip}");
        assert!(
            result
                .trace
                .samples
                .iter()
                .any(|x| x.brake == BrakeState::Slipping)
        );
    }
}

#[test]
fn a_runaway_plant_stops_the_run_and_keeps_the_trace() {
    let mut s = scene("scenes/brake_bang_bang.toml");
    s.actuator.torque_limit = 1e9;
    s.brake = None;
    s.controller = scene("scenes/open_loop_sine.toml").controller;
    if let Some(o) = s
        .controller
        .settings_mut::<underarm::scene::controller::OpenLoopSpec>()
    {
        o.torque = underarm::scene::controller::SignalSpec::Step {
            amplitude: 1e9,
            start: 0.0,
            end: None,
        };
    }
    let result = Experiment::new(&s).unwrap().run();
    let d = result.divergence().expect("the plant runs away");
    assert!(d.t < 0.01, "{d}");
    assert!(!result.trace.samples.is_empty() && result.trace.samples.len() < s.steps());
}

#[test]
fn pd_brings_joint_1_to_its_setpoint() {
    let result = Experiment::new(&scene("scenes/pd_setpoint.toml"))
        .unwrap()
        .run();
    let f = result.final_state;
    // Joint-1 Coulomb friction (4.3 N m) leaves a dead band of 4.3 / kp = 0.07 rad at most.
    assert!((f.phi - 1.0).abs() < 4.3 / 60.0, "phi = {}", f.phi);
    assert!(
        (f.psi - std::f64::consts::FRAC_PI_6).abs() < 1e-6,
        "the brake held psi = {}",
        f.psi
    );
}
