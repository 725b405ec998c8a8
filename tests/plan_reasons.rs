//! A refused plan keeps its typed reason: a program matches on it and walks its `source()` chain
//! from the experiment's error down to the control crate's (or a user's kind's) own error.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::error::Error;
use std::path::Path;
use underarm::experiment::{Experiment, ExperimentError};
use underarm::scene::{ControllerSettings, Reason, Refusal, Registry, Scene, SceneError};
use underarm_control::{BrakeCommand, Command, Controller, Measurement, arai, hong};

const PTP: &str = include_str!("../scenes/arai/ptp.toml");
const PATTERN1: &str = include_str!("../scenes/hong/pattern1.toml");

fn refused(scene: &Scene) -> ExperimentError {
    Experiment::new(scene).err().expect("refused")
}

/// The chain under `e`: each error's `source()`, in turn.
fn chain<'a>(e: &'a (dyn Error + 'static)) -> Vec<&'a (dyn Error + 'static)> {
    std::iter::successors(e.source(), |&c| c.source()).collect()
}

#[test]
fn an_arai_refusal_is_the_control_crates_plan_error_under_the_scene_error() {
    let text = PTP.replace("torque_limit = 25.0", "torque_limit = 5.0");
    assert_ne!(text, PTP, "ptp.toml's torque limit moved");
    let scene = Scene::parse("ptp.toml", &text, Path::new(".")).unwrap();
    let e = refused(&scene);
    assert_eq!(e.code(), "torque_limit");
    let ExperimentError::Refused(scene_error) = &e;
    assert_eq!(scene_error.key.as_deref(), Some("actuator.torque_limit"));
    assert_eq!(scene_error.code(), Some("torque_limit"));

    let causes = chain(&e);
    assert_eq!(causes.len(), 2, "{causes:?}");
    assert!(causes[0].downcast_ref::<SceneError>().is_some());
    match causes[1].downcast_ref::<arai::PlanError>() {
        Some(&arai::PlanError::TorqueLimit { limit, needed, .. }) => {
            assert_eq!(limit, 5.0);
            assert!(needed > 5.0);
        }
        other => panic!("expected a torque limit, got {other:?}"),
    }
    // the texts are those the command line prints
    assert_eq!(scene_error.message, format!("plan refused: {}", causes[1]));
    assert!(e.to_string().starts_with("ptp.toml:"), "{e}");
}

#[test]
fn a_hong_refusal_is_hongs_plan_error() {
    let scene = Scene::parse(
        "saddle.toml",
        &PATTERN1.replace("psi = 0.5", "psi = 0.01"),
        Path::new("."),
    )
    .unwrap();
    let e = refused(&scene);
    assert_eq!(e.code(), "near_saddle");
    let reason = chain(&e)
        .into_iter()
        .find_map(|c| c.downcast_ref::<hong::PlanError>())
        .expect("hong's error in the chain");
    assert_eq!(*reason, hong::PlanError::NearSaddle { psi: 0.01 });
}

/// A user's kind that refuses with an error type of its own, which has a source of its own.
#[derive(Debug, thiserror::Error)]
#[error("the setpoint {setpoint} is out of the lab's range")]
struct OutOfRange {
    setpoint: f64,
    #[source]
    cause: std::num::TryFromIntError,
}

impl Reason for OutOfRange {
    fn code(&self) -> &str {
        "lab_range"
    }
}

#[derive(serde::Deserialize, Clone, Debug)]
struct Hold {
    setpoint: f64,
}

impl Controller for Hold {
    fn step(&mut self, _: &Measurement) -> Command {
        Command {
            torque: 0.0,
            torque2: 0.0,
            brake: BrakeCommand::Engage,
        }
    }
}

impl ControllerSettings for Hold {
    fn build(&self, _: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        if self.setpoint > 1.0 {
            let cause = u8::try_from(300_u32).unwrap_err();
            let e = OutOfRange {
                setpoint: self.setpoint,
                cause,
            };
            return Err(Refusal::new(Some("controller.setpoint".into()), e));
        }
        Ok(Box::new(self.clone()))
    }
}

#[test]
fn a_users_kind_refuses_with_its_own_error_and_code() {
    let mut kinds = Registry::builtin();
    kinds.register::<Hold>("hold");
    let text =
        "name = \"hold\"\nduration = 0.1\n[brake]\n[controller]\nkind = \"hold\"\nsetpoint = 2.0\n";
    let scene = Scene::parse_with("hold.toml", text, Path::new("."), &kinds).unwrap();
    let e = refused(&scene);
    assert_eq!(e.code(), "lab_range");
    assert_eq!(
        e.to_string(),
        "hold.toml:6: `controller.setpoint`: plan refused: the setpoint 2 is out of the lab's range"
    );
    let causes = chain(&e);
    assert_eq!(causes.len(), 3, "{causes:?}");
    assert_eq!(
        causes[1].downcast_ref::<OutOfRange>().map(|o| o.setpoint),
        Some(2.0)
    );
    assert!(
        causes[2]
            .downcast_ref::<std::num::TryFromIntError>()
            .is_some()
    );
}

#[test]
fn a_refusal_in_words_has_its_code() {
    let text = PTP.replace("initially = \"holding\"", "initially = \"released\"");
    assert_ne!(text, PTP);
    let scene = Scene::parse("ptp.toml", &text, Path::new(".")).unwrap();
    let e = refused(&scene);
    assert_eq!(e.code(), "needs_brake");
    let ExperimentError::Refused(s) = &e;
    assert_eq!(s.key.as_deref(), Some("brake"));
    let words = chain(&e)[1]
        .downcast_ref::<underarm::scene::Refused>()
        .expect("a refusal in words");
    assert_eq!(words.code, "needs_brake");
}
