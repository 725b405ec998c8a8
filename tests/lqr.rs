//! `kind = "lqr"` and `kind = "trajectory"` through the scene: the horizontal arm's LQR
//! refused with its reason, a trajectory file's feedforward replayed on the analytic plant,
//! located errors for bad files. (The balance at the top needs gravity in the scene: the
//! control crate's `lqr::sim_tests` show it on the model.)

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::fmt::Write;
use std::path::{Path, PathBuf};
use underarm::experiment::Experiment;
use underarm::scene::Scene;
use underarm_control::ArmState;
use underarm_control::lqr::LqrError;
use underarm_control::nalgebra::Vector2;

/// The horizontal arm of both papers (Table I, joint 2 free), frictionless joint 1.
const ARM: &str = r#"
name = "lqr-test"
duration = 1.0
control_period = 0.001

[plant]
engine = "analytic"
substeps = 4
"#;

fn scene(controller: &str, dir: &Path) -> Result<Scene, underarm::scene::SceneError> {
    Scene::parse(
        "lqr.toml",
        &format!("{ARM}\n[controller]\n{controller}"),
        dir,
    )
}

/// A fresh folder under the target directory for this test's files.
fn folder(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("lqr-{name}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_horizontal_arm_with_a_free_joint_is_refused() {
    // No gravity, joint 2 free: psi is out of the linearization's reach (Hong), whatever q.
    let s = scene(
        r#"kind = "lqr"
goal = { phi = 0.5, psi = 0.0 }
q = [1.0, 1.0, 0.1, 0.1]
r = [1.0]"#,
        Path::new("."),
    )
    .unwrap();
    let e = Experiment::new(&s).err().expect("refused");
    assert_eq!(e.code(), "not_stabilizable");
    let underarm::experiment::ExperimentError::Refused(se) = &e;
    assert_eq!(se.key.as_deref(), Some("controller.goal"));
    let reason = std::error::Error::source(se)
        .and_then(|r| r.downcast_ref::<LqrError>())
        .expect("the control crate's error under the scene's");
    assert!(matches!(
        reason,
        LqrError::NotStabilizable {
            uncontrollable: 2,
            ..
        }
    ));
    assert!(se.message.contains("not stabilizable"), "{}", se.message);
}

#[test]
fn r_needs_one_weight_per_motor() {
    let s = scene(
        r#"kind = "lqr"
goal = { phi = 0.0, psi = 0.0 }
q = [1.0, 1.0, 0.1, 0.1]
r = [1.0, 2.0]"#,
        Path::new("."),
    )
    .unwrap();
    let e = Experiment::new(&s).err().expect("refused");
    assert_eq!(e.code(), "weights_per_motor");
}

/// Writes a reference the control crate's model of `scene`'s arm runs itself: joint 1 driven
/// by a smooth torque, held over each control period, 4 RK4 substeps (the analytic plant's).
fn write_reference(path: &Path, s: &Scene) -> Vec<[f64; 4]> {
    let m = s.arm.model();
    let dt = s.timing.control_period;
    let mut x = ArmState::default();
    let mut csv = String::from("time,pos1,pos2,vel1,vel2,tau1,tau2\n");
    let mut states = Vec::new();
    for k in 0..=1000 {
        let t = k as f64 * dt;
        let u = 0.8 * (4.0 * t).sin() + 0.3 * (11.0 * t).cos();
        writeln!(
            csv,
            "{t:e},{:e},{:e},{:e},{:e},{u:e},0",
            x.phi, x.psi, x.phi_dot, x.psi_dot
        )
        .unwrap();
        states.push(x.into());
        for _ in 0..4 {
            x = m.step(&x, Vector2::new(u, 0.0), dt / 4.0);
        }
    }
    std::fs::write(path, csv).unwrap();
    states
}

#[test]
fn the_feedforward_alone_replays_a_file_the_model_wrote() {
    // Same arm, same holds, same integrator: the analytic plant retraces the file to rounding
    // (the issue asks 1e-5 rad over the first second; `{:e}` keeps every digit of the file).
    let dir = folder("replay");
    // The scene reads the file when it is parsed: write it first, from the arm's values.
    let probe = scene("kind = \"pd\"\nsetpoint = 0.0\nkp = 0.0\nkd = 0.0", &dir).unwrap();
    let states = write_reference(&dir.join("ref.csv"), &probe);
    let s = scene(
        "kind = \"trajectory\"\nfile = \"ref.csv\"\ngains = \"none\"",
        &dir,
    )
    .unwrap();
    let run = Experiment::new(&s).unwrap().run();
    let mut worst: f64 = 0.0;
    for (sample, x) in run.trace.samples.iter().zip(&states) {
        worst = worst
            .max((sample.truth.phi - x[0]).abs())
            .max((sample.truth.psi - x[1]).abs());
    }
    assert_eq!(run.trace.samples.len(), 1000);
    assert!(worst < 1e-9, "{worst:.2e} rad off the file");
    assert!(states[1000][1].abs() > 0.05, "the reference moves joint 2");
    // The reference and the error are traced: the measured error is the psi encoder's
    // rounding (24000 counts a turn, read at the middle of a count: half a count at most).
    let e_psi = run.trace.channel("e_psi").unwrap();
    let half_count = std::f64::consts::PI / 24000.0;
    let e_max = e_psi.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    assert!(e_max <= half_count * (1.0 + 1e-9), "{e_max:.3e}");
    assert_eq!(run.trace.channel("psi_ref").unwrap()[500], states[500][1]);
}

#[test]
fn bad_files_are_located_errors() {
    let dir = folder("bad");
    let h = "time,pos1,pos2,vel1,vel2,tau1,tau2\n";
    std::fs::write(
        dir.join("bad.csv"),
        format!("{h}0,0,0,0,0,0,0\n0.001,0,0,nan,0,0,0\n"),
    )
    .unwrap();
    let e = scene("kind = \"trajectory\"\nfile = \"bad.csv\"", &dir).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("controller.file"));
    assert!(
        e.message.contains("bad.csv:3: column 4 (`vel1`)"),
        "{}",
        e.message
    );
    // gains = "file" without the gain columns.
    std::fs::write(dir.join("plain.csv"), format!("{h}0,0,0,0,0,0,0\n")).unwrap();
    let e = scene(
        "kind = \"trajectory\"\nfile = \"plain.csv\"\ngains = \"file\"",
        &dir,
    )
    .unwrap_err();
    assert_eq!(e.key.as_deref(), Some("controller.gains"));
    // A torque on the joint that has no motor is refused.
    std::fs::write(dir.join("tau2.csv"), format!("{h}0,0,0,0,0,0,0.5\n")).unwrap();
    let s = scene("kind = \"trajectory\"\nfile = \"tau2.csv\"", &dir).unwrap();
    let e = Experiment::new(&s).err().expect("refused");
    assert_eq!(e.code(), "torque_on_undriven_joint");
}
