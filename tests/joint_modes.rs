//! `[plant] gravity`, `down` and `[arm.jointN] mode`: the keys with their defaults and located
//! errors, the kinds that refuse an arm they were not written for, and a joint-2 motor on both
//! plants.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use underarm::experiment::Experiment;
use underarm::scene::{Scene, SceneError};
use underarm_control::{BrakeCommand, Command, Controller, Measurement};

/// A scene of `extra` tables under a PD on joint 1.
fn scene(extra: &str) -> Result<Scene, SceneError> {
    let text = format!(
        "name = \"modes\"\nduration = 0.5\n{extra}\n[controller]\nkind = \"pd\"\nsetpoint = 0.5\n\
         kp = 10.0\nkd = 1.0\n"
    );
    Scene::parse("modes.toml", &text, Path::new("."))
}

fn error(extra: &str) -> SceneError {
    scene(extra).expect_err("refused")
}

#[test]
fn gravity_and_down_default_to_the_horizontal_plane_and_read_angles() {
    let s = scene("").unwrap();
    assert_eq!(s.arm.gravity.g, 0.0);
    assert_eq!(s.arm.gravity.down, -std::f64::consts::FRAC_PI_2);
    let s = scene("[plant]\ngravity = 9.81\ndown = \"pi/4\"").unwrap();
    assert_eq!(s.arm.gravity.g, 9.81);
    assert_eq!(s.arm.gravity.down, std::f64::consts::FRAC_PI_4);
    assert_eq!(scene("[plant]\ndown = 0").unwrap().arm.gravity.down, 0.0);
}

#[test]
fn bad_gravity_and_down_are_located() {
    let e = error("[plant]\ngravity = -9.81");
    assert_eq!((e.line, e.key.as_deref()), (Some(4), Some("plant.gravity")));
    assert!(e.message.contains("expected 0 to 1000"), "{}", e.message);
    let e = error("[plant]\ndown = \"south\"");
    assert_eq!(e.line, Some(4), "{e}");
    assert!(e.to_string().contains("down"), "{e}");
    assert!(
        e.message.contains("cannot read `south` as an angle"),
        "{}",
        e.message
    );
}

#[test]
fn an_arm_needs_a_driven_joint_and_keys_fit_their_modes() {
    let s = scene("").unwrap();
    assert!(s.joints[0].is_driven() && !s.joints[1].is_driven());
    let e = error("[arm.joint1]\nmode = \"free\"");
    assert_eq!(e.key.as_deref(), Some("arm.joint1.mode"));
    assert!(
        e.message.contains("at least one driven joint"),
        "{}",
        e.message
    );
    let e = error(
        "[arm.joint1]\nmode = \"passive\"\nrotor_inertia = 0.01\n[arm.joint2]\nmode = \"motor\"",
    );
    assert_eq!(
        (e.line, e.key.as_deref()),
        (Some(5), Some("arm.joint1.rotor_inertia"))
    );
    let e = error("[arm.joint1]\nmode = \"free\"\ncoulomb = 1.0\n[arm.joint2]\nmode = \"motor\"");
    assert_eq!(e.key.as_deref(), Some("arm.joint1.coulomb"));
    let e = error(
        "[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"\n\
         [arm.gear]\nstiffness = 1e4\ndamping = 1.0\nrotor_inertia = 0.01",
    );
    assert_eq!(e.key.as_deref(), Some("arm.gear"));
    let e = error("[arm.joint2]\nmode = \"brake\"");
    assert!(e.message.contains("motor"), "{}", e.message);
    let s = scene(
        "[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"\nrotor_inertia = 0.002",
    )
    .unwrap();
    assert_eq!(s.joint2_rotor_inertia, 0.002);
}

#[test]
fn the_kinds_refuse_an_arm_they_were_not_written_for() {
    // pd drives joint 1 and leaves joint 2 alone.
    let acrobot = scene("[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"").unwrap();
    let Err(e) = Experiment::new(&acrobot) else {
        panic!("pd on an acrobot")
    };
    assert_eq!(e.code(), "joint_modes");
    assert!(
        e.to_string().starts_with("modes.toml:4: `arm.joint1.mode`"),
        "{e}"
    );
    let both = scene("[arm.joint2]\nmode = \"motor\"").unwrap();
    let e = Experiment::new(&both).err().unwrap();
    assert!(e.to_string().contains("`arm.joint2.mode`"), "{e}");
    // pd runs in gravity; the papers' kinds do not.
    assert!(Experiment::new(&scene("[plant]\ngravity = 9.81").unwrap()).is_ok());
    let hong =
        include_str!("../scenes/hong/pattern1.toml").to_string() + "\n[plant]\ngravity = 9.81\n";
    let s = Scene::parse("pattern1.toml", &hong, Path::new(".")).unwrap();
    let e = Experiment::new(&s).err().unwrap();
    assert_eq!(e.code(), "gravity");
    assert!(e.to_string().contains("`plant.gravity`"), "{e}");
    let hong = include_str!("../scenes/hong/pattern1.toml")
        .replace("[initial]", "[arm.joint2]\nmode = \"motor\"\n\n[initial]");
    let s = Scene::parse("pattern1.toml", &hong, Path::new(".")).unwrap();
    assert_eq!(Experiment::new(&s).err().unwrap().code(), "joint_modes");
    let ptp = include_str!("../scenes/arai/ptp.toml").to_string() + "\n[plant]\ngravity = 1.0\n";
    let s = Scene::parse("ptp.toml", &ptp, Path::new(".")).unwrap();
    assert_eq!(Experiment::new(&s).err().unwrap().code(), "gravity");
}

/// Commands the same torque to both joints.
struct Both(f64);

impl Controller for Both {
    fn step(&mut self, _: &Measurement) -> Command {
        Command {
            torque: self.0,
            torque2: self.0,
            brake: BrakeCommand::Release,
        }
    }
}

fn run(s: &Scene, torque: f64) -> underarm::experiment::RunResult {
    let e = Experiment::builder(s)
        .controller(Box::new(Both(torque)))
        .build()
        .unwrap();
    e.run()
}

#[test]
fn each_motor_gets_its_torque_limited_and_an_undriven_joint_none() {
    let limited = "[actuator]\ntorque_limit = 0.3\n";
    // Joint 1 only: joint 2's command is not applied.
    let s = scene(limited).unwrap();
    let r = run(&s, 0.5);
    assert!(
        r.trace
            .samples
            .iter()
            .all(|s| s.tau == 0.3 && s.tau2 == 0.0)
    );
    // Joint 2 only (an acrobot): joint 1's command is not applied.
    let acrobot = format!("{limited}[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"");
    let r = run(&scene(&acrobot).unwrap(), 0.5);
    assert!(
        r.trace
            .samples
            .iter()
            .all(|s| s.tau == 0.0 && s.tau2 == 0.3)
    );
    assert!(r.final_state.psi > 0.1, "{:?}", r.final_state);
}

/// Commands `torque` to joint 1 and `torque2` to joint 2.
struct Split(f64, f64);

impl Controller for Split {
    fn step(&mut self, _: &Measurement) -> Command {
        Command {
            torque: self.0,
            torque2: self.1,
            brake: BrakeCommand::Release,
        }
    }
}

#[test]
fn a_non_finite_command_stops_a_run_only_on_a_driven_joint() {
    let acrobot = "[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"";
    let run = |extra: &str, torque: f64, torque2: f64| {
        let s = scene(extra).unwrap();
        Experiment::builder(&s)
            .controller(Box::new(Split(torque, torque2)))
            .build()
            .unwrap()
            .run()
    };
    // what an undriven joint is told is never applied, a NaN included
    for (extra, t1, t2) in [("", 0.1, f64::NAN), (acrobot, f64::NAN, 0.1)] {
        let r = run(extra, t1, t2);
        assert!(r.stopped.is_none(), "{extra:?}: {:?}", r.stopped);
        assert_eq!(r.steps, 500);
    }
    // on a driven joint it ends the run at once
    for (extra, t1, t2) in [("", f64::NAN, 0.0), (acrobot, 0.0, f64::INFINITY)] {
        let r = run(extra, t1, t2);
        let d = r.divergence().expect("diverged");
        assert_eq!(d.t, 0.0, "{extra:?}");
        assert_eq!(r.steps, 0);
    }
}

#[test]
fn a_joint2_motor_moves_both_plants_alike() {
    // The acrobot in gravity under a constant 0.2 N m at joint 2 (a rotor on its DoF) for 0.5 s:
    // the Rapier couple and armature against the analytic generalized force and `M22`. At 1 ms
    // and 16 substeps Rapier's first-order error stays under 1e-4 rad (measured 5.7e-5).
    let arm = "[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"\n\
               rotor_inertia = 0.002\n[plant]\ngravity = 9.81\nsubsteps = 16\n";
    let rapier = run(&scene(arm).unwrap(), 0.2);
    let analytic = run(
        &scene(&format!("{arm}engine = \"analytic\"\n")).unwrap(),
        0.2,
    );
    let err = rapier
        .trace
        .samples
        .iter()
        .zip(&analytic.trace.samples)
        .map(|(r, a)| {
            (r.truth.phi - a.truth.phi)
                .abs()
                .max((r.truth.psi - a.truth.psi).abs())
        })
        .fold(0.0, f64::max);
    assert!(err < 1e-4, "{err:e}");
    assert!(
        analytic.final_state.psi.abs() > 0.05,
        "{:?}",
        analytic.final_state
    );
}

/// Commands `torque2` at joint 2 with the brake engaged.
struct Braked(f64);

impl Controller for Braked {
    fn step(&mut self, _: &Measurement) -> Command {
        Command {
            torque: 0.0,
            torque2: self.0,
            brake: BrakeCommand::Engage,
        }
    }
}

#[test]
fn the_brake_sits_on_an_undriven_joint() {
    let e = error("[brake]\njoint = 1");
    assert_eq!((e.line, e.key.as_deref()), (Some(4), Some("brake.joint")));
    assert!(e.message.contains("joint 1 is a motor"), "{}", e.message);
    let e = error("[brake]\njoint = 3");
    assert_eq!(e.key.as_deref(), Some("brake.joint"));
    // An acrobot whose joint 1 is braked: joint 2's motor swings link 2 while link 1 is held
    // (the reaction, under 0.3 N m, is far within the 12 N m holding torque), on both plants.
    let acrobot = "[arm.joint1]\nmode = \"passive\"\n[arm.joint2]\nmode = \"motor\"\n\
                   [brake]\njoint = 1\ninitially = \"holding\"\n";
    for engine in ["rapier", "analytic"] {
        let s = scene(&format!("{acrobot}[plant]\nengine = \"{engine}\"\n")).unwrap();
        let r = Experiment::builder(&s)
            .controller(Box::new(Braked(0.3)))
            .build()
            .unwrap()
            .run();
        let f = r.final_state;
        assert!(f.phi.abs() < 1e-8 && f.psi > 0.5, "{engine}: {f:?}");
        assert!(r.first_slip.is_none(), "{engine}");
        let summary = underarm::output::summary(&r);
        assert_eq!(summary["joints"], serde_json::json!(["passive", "motor"]));
        assert_eq!(summary["gravity"]["g"], 0.0);
    }
}
