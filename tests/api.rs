//! The library API: split steps, a caller's controller, state set and reset, typed overrides,
//! located refusals, and the check of a controller's recorded values against its channels.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use underarm::experiment::{Experiment, StepError};
use underarm::scene::{Override, Scene};
use underarm_control::pd::Pd;
use underarm_control::{ArmState, BrakeCommand, Command, Controller, Measurement};

fn scene(path: &str) -> Scene {
    Scene::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(path)).expect("scene loads")
}

/// The PD scene, shortened (0.2 s is 200 control periods).
fn pd_scene() -> Scene {
    let mut s = scene("scenes/pd_setpoint.toml");
    s.set("duration", 0.2).unwrap();
    s
}

#[test]
fn sense_then_apply_is_a_step() {
    let s = pd_scene();
    let mut whole = Experiment::new(&s).unwrap();
    let mut split = Experiment::new(&s).unwrap();
    let mut gains = Pd {
        phi_d: 1.0,
        kp: 60.0,
        kd: 8.0,
        brake: BrakeCommand::Engage,
    };
    while !whole.is_done() {
        whole.step().unwrap();
        let m = split.sense();
        assert_eq!(m, split.sense(), "sensing twice reads once");
        assert_eq!(m.step, split.steps_taken());
        assert_eq!(m.t, split.t());
        split.apply(gains.step(&m)).unwrap();
    }
    assert!(split.is_done());
    let (a, b) = (whole.trace(), split.trace());
    assert_eq!(a.samples.len(), 200);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        assert_eq!((x.truth, x.measured, x.tau), (y.truth, y.measured, y.tau));
        assert_eq!(y.phase, "external");
    }
    assert_eq!(whole.state(), split.state());
}

#[test]
fn a_callers_controller_runs_like_the_scenes() {
    let s = pd_scene();
    let builtin = Experiment::new(&s).unwrap().run();
    let pd = Pd {
        phi_d: 1.0,
        kp: 60.0,
        kd: 8.0,
        brake: BrakeCommand::Engage,
    };
    let mine = Experiment::builder(&s)
        .controller(Box::new(pd))
        .build()
        .unwrap()
        .run();
    assert_eq!(builtin.trace.samples, mine.trace.samples);
    assert_eq!(builtin.final_state, mine.final_state);
}

#[test]
fn set_state_and_reset() {
    let s = pd_scene();
    let mut e = Experiment::new(&s).unwrap();
    for _ in 0..50 {
        e.step().unwrap();
    }
    let there = ArmState {
        phi: 0.2,
        psi: 0.4,
        phi_dot: 0.0,
        psi_dot: 0.0,
    };
    e.set_state(there);
    assert_eq!(e.state(), there);
    assert_eq!(e.sense().step, 50);
    e.step().unwrap();
    assert_eq!(e.trace().samples[50].truth, there);
    // Reset: time 0, empty record, the same run again from the scene's start.
    e.reset(None).unwrap();
    assert_eq!((e.t(), e.trace().samples.len()), (0.0, 0));
    assert_eq!(e.state(), s.initial);
    let again = e.run();
    let fresh = Experiment::new(&s).unwrap().run();
    assert_eq!(again.trace.samples, fresh.trace.samples);
    // Reset to a given state starts there.
    let mut e = Experiment::new(&s).unwrap();
    e.reset(Some(there)).unwrap();
    assert_eq!(e.state(), there);
    assert_eq!(e.scene().initial, there);
}

#[test]
fn overrides_keep_types_lines_and_checks() {
    let mut s = scene("scenes/pd_setpoint.toml");
    assert_eq!(s.get("controller.kp"), Some(toml::Value::Float(60.0)));
    assert_eq!(s.get("arm.link1.mass"), None, "left to its default");
    s.apply(&[
        "controller.kp=30".parse().unwrap(),
        "controller.setpoint=pi/4".parse().unwrap(),
        "seed=7".parse().unwrap(),
    ])
    .unwrap();
    assert_eq!(s.get("controller.kp"), Some(toml::Value::Float(30.0)));
    assert_eq!(
        s.get("controller.setpoint"),
        Some(toml::Value::String("pi/4".into()))
    );
    assert_eq!(s.timing.seed, 7);
    assert!(
        s.to_toml().contains("# Joint 1 to 1 rad by PD"),
        "comments kept"
    );
    // A bad value is refused by the loader at the key's line, and the scene is unchanged.
    let line = s
        .to_toml()
        .lines()
        .position(|l| l.starts_with("kd"))
        .unwrap()
        + 1;
    let e = s.set("controller.kd", -1.0).unwrap_err();
    assert_eq!(e.line, Some(line));
    assert_eq!(e.key.as_deref(), Some("controller.kd"));
    assert!(e.to_string().contains("pd_setpoint.toml:"), "{e}");
    assert_eq!(s.get("controller.kd"), Some(toml::Value::Float(8.0)));
    // A key the file lacks gets no line of the edited text; an unknown key is named.
    let e = s
        .apply(&[Override::new("arm.link1.mass", -2.0)])
        .unwrap_err();
    assert_eq!((e.line, e.key.as_deref()), (None, Some("arm.link1.mass")));
    let e = s.apply(&["arm.lnik1.mass=2".parse().unwrap()]).unwrap_err();
    assert!(e.to_string().contains("lnik1"), "{e}");
}

#[test]
fn a_refused_plan_names_its_line_once() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/hong/pattern1.toml"),
    )
    .unwrap();
    let mut s = Scene::parse("pattern1.toml", &text, Path::new(".")).unwrap();
    s.set("controller.target.psi", "pi/2").unwrap();
    let e = Experiment::new(&s)
        .err()
        .expect("a centre is refused")
        .to_string();
    let line = text.lines().position(|l| l.starts_with("target")).unwrap() + 1;
    assert!(
        e.starts_with(&format!(
            "pattern1.toml:{line}: `controller.target.psi`: plan refused: 1.5708 rad"
        )),
        "{e}"
    );
    assert_eq!(e.matches("pattern1.toml").count(), 1, "{e}");
}

/// A controller whose `record` writes one value fewer than its channels.
struct Short;

impl Controller for Short {
    fn channels(&self) -> Vec<String> {
        vec!["a".into(), "b".into()]
    }
    fn step(&mut self, _: &Measurement) -> Command {
        Command::default()
    }
    fn record(&self, values: &mut Vec<f64>) {
        values.push(1.0);
    }
}

#[test]
fn recorded_values_are_checked_against_the_channels() {
    let mut e = Experiment::builder(&pd_scene())
        .controller(Box::new(Short))
        .build()
        .unwrap();
    let err = e.step().unwrap_err();
    assert_eq!(
        err,
        StepError::Record {
            step: 0,
            got: 1,
            channels: vec!["a".into(), "b".into()]
        }
    );
    assert!(
        err.to_string()
            .contains("recorded 1 values for its 2 channels (a, b)")
    );
    assert_eq!(e.trace().samples.len(), 0, "the bad step is not recorded");
    let r = e.run();
    assert!(matches!(r.stopped, Some(StepError::Record { .. })));
}
