//! `kind = "lqr"` and `kind = "trajectory"` in a vertical plane, on Rapier with encoders: the
//! dfki double pendulum (design C.1) balanced at the top as a pendubot and as an acrobot.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use underarm::experiment::Experiment;
use underarm::scene::Scene;

/// The dfki platform's design C.1 as identified (data/system_identification/
/// identified_parameters/design_C.1/model_1.1/model_parameters.yml of
/// github.com/dfki-ric-underactuated-lab/double_pendulum), inertias about the COMs
/// (`I - m r^2`), angles from the hanging arm, 5 N m, the Arai encoders (the defaults).
fn arm(joints: &str, engine: &str) -> String {
    format!(
        r#"
name = "lqr-gravity"
duration = 3.0
control_period = 0.001

[plant]
engine = "{engine}"
gravity = 9.81
down = 0

[arm.link1]
length = 0.2
mass = 0.5234602302310271
com = 0.2
inertia = 0.01094879038227203
[arm.link2]
length = 0.3
mass = 0.6255677234174437
com = 0.25569305436052964
inertia = 0.009970894693799519
{joints}
[actuator]
torque_limit = 5.0

[initial]
phi = 3.19159265358979
psi = -0.05
"#
    )
}

/// Encoders of 200000 counts a turn on both joints (Arai's joint-1 encoder): the default
/// 24000 on joint 2 (2.6e-4 rad a count, 0.26 rad/s a count in the backward-difference rate)
/// leaves the acrobot 2e-3 rad off after 3 s.
const ENCODERS: &str = "[sensors]\nphi_counts_per_rev = 200000\npsi_counts_per_rev = 200000\n";

const PENDUBOT: &str = "[arm.joint2]\nmode = \"free\"\n";
const ACROBOT: &str = "[arm.joint1]\nmode = \"free\"\n[arm.joint2]\nmode = \"motor\"\n";

fn balance(joints: &str, engine: &str, q: &str, r: &str) -> f64 {
    let text = format!(
        "{}\n{ENCODERS}\n[controller]\nkind = \"lqr\"\ngoal = {{ phi = \"pi\", psi = 0.0 }}\nq = {q}\nr = {r}\n",
        arm(joints, engine)
    );
    let s = Scene::parse("balance.toml", &text, Path::new(".")).unwrap();
    let run = Experiment::new(&s).unwrap().run();
    let e = run.final_state;
    (e.phi - std::f64::consts::PI).abs().max(e.psi.abs())
}

#[test]
fn lqr_balances_the_pendubot_and_the_acrobot_on_both_plants() {
    for engine in ["rapier", "analytic"] {
        let p = balance(PENDUBOT, engine, "[1.92, 1.92, 0.3, 0.3]", "[0.82]");
        let a = balance(ACROBOT, engine, "[10.0, 10.0, 1.0, 1.0]", "[10.0]");
        assert!(
            p < 1e-3 && a < 1e-3,
            "{engine}: pendubot {p:.2e}, acrobot {a:.2e}"
        );
    }
}

#[test]
fn tvlqr_then_lqr_tracks_a_reference_near_the_top_on_rapier() {
    // A reference the control crate's model of the same arm runs: its LQR bringing the
    // pendubot from 0.1 rad off the top, 1 ms samples. Rapier, started 0.02 rad off the
    // reference, tracks it with TVLQR and holds its end with LQR.
    use std::fmt::Write;
    use underarm_control::dynamics::Actuation;
    use underarm_control::lqr::{Lqr, Weights};
    use underarm_control::nalgebra::Vector2;
    use underarm_control::{ArmState, Controller, Measurement};
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("lqr-gravity");
    std::fs::create_dir_all(&dir).unwrap();
    let probe = format!(
        "{}\n[controller]\nkind = \"pd\"\nsetpoint = 0.0\nkp = 0.0\nkd = 0.0\n",
        arm(PENDUBOT, "rapier")
    );
    let m = Scene::parse("probe.toml", &probe, &dir)
        .unwrap()
        .arm
        .model();
    let w = Weights {
        q: [1.92, 1.92, 0.3, 0.3],
        r: vec![0.82],
    };
    let top = ArmState::from([std::f64::consts::PI, 0.0, 0.0, 0.0]);
    let mut lqr = Lqr::new(&m, Actuation::PENDUBOT, top, &w, 1e-3).unwrap();
    let mut x = ArmState::from([std::f64::consts::PI + 0.1, -0.1, 0.0, 0.0]);
    let mut csv = String::from("time,pos1,pos2,vel1,vel2,tau1,tau2\n");
    for k in 0..=2000 {
        let t = k as f64 * 1e-3;
        let meas = Measurement {
            step: k,
            t,
            phi: x.phi,
            psi: x.psi,
            phi_dot: x.phi_dot,
            psi_dot: x.psi_dot,
        };
        let u = lqr.step(&meas).torque.clamp(-5.0, 5.0);
        writeln!(
            csv,
            "{t:e},{:e},{:e},{:e},{:e},{u:e},0",
            x.phi, x.psi, x.phi_dot, x.psi_dot
        )
        .unwrap();
        for _ in 0..4 {
            x = m.step(&x, Vector2::new(u, 0.0), 1e-3 / 4.0);
        }
    }
    std::fs::write(dir.join("near_top.csv"), csv).unwrap();
    let text = format!(
        "{}\n{ENCODERS}\n[controller]\nkind = \"trajectory\"\nfile = \"near_top.csv\"\ngains = \"tvlqr\"\nq = [1.92, 1.92, 0.3, 0.3]\nr = [0.82]\nqf = [100.0, 100.0, 10.0, 10.0]\nthen = \"lqr\"\n",
        arm(PENDUBOT, "rapier")
    )
    .replace("duration = 3.0", "duration = 4.0")
    .replace("phi = 3.19159265358979", "phi = 3.26159265358979")
    .replace("psi = -0.05", "psi = -0.1");
    let s = Scene::parse("track.toml", &text, &dir).unwrap();
    let run = Experiment::new(&s).unwrap().run();
    // The LQR holds the equilibrium nearest the reference's end (link 2 upright, 2.4e-4 rad
    // from the top after the reference's 2 s).
    let aim = run.aim.unwrap();
    let e = run.final_state;
    let err = (e.phi - aim.phi).abs().max((e.psi - aim.psi).abs());
    assert!(err < 1e-3, "{err:.2e} off {aim:?}");
    assert!(run.arrival.is_some());
    assert!((aim.phi - std::f64::consts::PI).abs() < 1e-3);
}
