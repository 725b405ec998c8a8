//! `brake_pd` through the library: its scene loads with the registry, runs, writes the same
//! files as a built-in kind, and the same law as `pd` gives the same trace.

#![allow(clippy::unwrap_used)] // a test crate (with its helpers in support/) may unwrap

mod support;
use std::path::Path;
use support::*;
use underarm::brake::BrakeState;
use underarm::experiment::Experiment;
use underarm::scene::Scene;
use underarm_brake_pd::{BrakePdSettings, registry};
use underarm_control::BrakeCommand;

#[test]
fn the_scene_runs_its_schedule() {
    let scene = Scene::load_with(&here("scenes/swing_and_hold.toml"), &registry()).unwrap();
    assert_eq!(scene.controller.kind(), "brake_pd");
    let settings = scene.controller.settings::<BrakePdSettings>().unwrap();
    assert_eq!(settings.release, Some([0.0, 0.3]));
    let r = Experiment::new(&scene).unwrap().run();
    assert!(r.stopped.is_none());
    let trace = &r.trace;
    assert_eq!(trace.channels, ["phi_d", "released"]);
    for (k, s) in trace.samples.iter().enumerate() {
        let t = trace.time(k);
        let released = (0.0..0.3).contains(&t);
        assert_eq!(s.brake_cmd == BrakeCommand::Release, released, "t = {t}");
        assert_eq!(s.phase, if released { "swing" } else { "hold" });
    }
    // Let go while joint 1 accelerates, joint 2 lags behind it (psi falls, by 1.18 rad here);
    // the brake catches it (slipping while it engages on a swinging joint) and holds it from
    // 0.4 s to the end.
    let psi0 = scene.initial.psi;
    let caught = trace.samples[1000].truth.psi;
    assert!(caught - psi0 < -1.0, "psi {psi0} -> {caught}");
    let from = (0.4 / scene.timing.control_period) as usize;
    assert!(
        trace.samples[from..]
            .iter()
            .all(|s| s.brake == BrakeState::Holding)
    );
    assert!((r.final_state.psi - caught).abs() < 1e-6);
    // Joint 1 stalls where the PD torque no longer beats joint 1's Coulomb friction: within
    // coulomb / kp of the set point.
    let stall = scene.arm.joint1.coulomb / settings.kp;
    let error = (r.final_state.phi - 1.0).abs();
    assert!(error <= stall, "{error} > {stall}");
}

#[test]
fn the_pd_law_gives_the_pd_trace() {
    let registry = registry();
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let builtin = Scene::load_with(&repo("scenes/pd_setpoint.toml"), &registry).unwrap();
    let mine = Scene::parse_with("mine.toml", &pd_as_brake_pd(), dir, &registry).unwrap();
    let out = scratch("library-pd");
    for (scene, name) in [(&builtin, "pd"), (&mine, "brake_pd")] {
        let r = Experiment::new(scene).unwrap().run();
        // write_run writes new files into a folder that exists (the CLI's staging folder).
        std::fs::create_dir_all(out.join(name)).unwrap();
        underarm::output::write_run(&out.join(name), &r).unwrap();
    }
    assert_eq!(
        file_names(&out.join("pd")),
        file_names(&out.join("brake_pd"))
    );
    let (a, b) = (
        fixed_columns(&out.join("pd/trace.csv")),
        fixed_columns(&out.join("brake_pd/trace.csv")),
    );
    assert_eq!(a.len(), 2001, "a header and 2000 rows");
    assert!(a == b, "the fixed columns differ");
}

#[test]
fn a_bad_value_is_placed_like_a_builtin_kinds() {
    let text = std::fs::read_to_string(here("scenes/swing_and_hold.toml")).unwrap();
    let line = text.lines().position(|l| l.starts_with("release")).unwrap() + 1;
    let bad = text.replace("release = [0.0, 0.3]", "release = [0.3, 0.0]");
    let e = Scene::parse_with("s.toml", &bad, Path::new("."), &registry()).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "s.toml:{line}: `controller.release`: expected [from, to] with 0 <= from <= to, got [0.3, 0]"
        )
    );
    // An override reads the scene again with the kinds it was loaded with.
    let mut scene = Scene::parse_with("s.toml", &text, Path::new("."), &registry()).unwrap();
    let e = scene.set("controller.kd", -1.0).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("controller.kd"));
    scene.set("controller.kp", 30.0).unwrap();
    assert_eq!(
        scene.controller.settings::<BrakePdSettings>().unwrap().kp,
        30.0
    );
    // Without the kind registered, the scene names the kinds there are.
    let e = Scene::parse("s.toml", &text, Path::new(".")).unwrap_err();
    assert!(
        e.to_string().contains(
            "`controller.kind`: unknown controller `brake_pd`: expected one of arai_ptp, \
             arai_step, arai_track, hong_averaging, hong_vibration, lqr, open_loop, pd, trajectory"
        ),
        "{e}"
    );
}
