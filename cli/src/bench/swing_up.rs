//! The pendubot swing-up against MuJoCo (issue 22, item 8): `scenes/pendubot/swingup.toml` (the
//! iLQR trajectory tracked with time-varying LQR, then LQR at the top, gravity on) end to end
//! with its files written, against a MuJoCo Python loop of the same arm
//! (`scripts/mujoco_arm.py`: the MJCF made from the scene's values, RK4 at the control
//! period, the same feedforward and gains applied every step, every step logged). Both arms
//! must reach the top: a wrong MJCF would not.

use super::mujoco;
use std::path::Path;
use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::arm::JointMode;
use underarm::plant::{Engine, Plant, PlantInput};
use underarm::scene::Scene;
use underarm::scene::controller::TrajectorySpec;
use underarm_control::ArmState;
use underarm_control::dynamics::Actuation;
use underarm_control::lqr::{Feedback, Lqr, Tracking, Weights, nearest_equilibrium, wrap};

const SCENE: &str = include_str!("../../../scenes/pendubot/swingup.toml");
const TRAJECTORY: &str = include_str!("../../../scenes/pendubot/swingup_trajectory.csv");

/// "At the top": both angles within this of the upright arm, rad (issue 22's swing-up band).
const TOP: f64 = 0.01;

/// The scene, read from a copy of its files in `scratch`.
pub(super) fn scene(scratch: &Path) -> Scene {
    let dir = scratch.join("pendubot");
    std::fs::create_dir_all(&dir).expect("the temporary folder is writable");
    std::fs::write(dir.join("swingup_trajectory.csv"), TRAJECTORY)
        .expect("the temporary folder is writable");
    Scene::parse("scenes/pendubot/swingup.toml", SCENE, &dir)
        .expect("the shipped swing-up scene parses")
}

/// The first time from which both angles stay within [`TOP`] of the top to the end, s, and
/// the largest angle error over the last second, rad.
fn at_top(phi: &[f64], psi: &[f64], dt: f64, up: [f64; 2]) -> (Option<f64>, f64) {
    let off: Vec<f64> = phi
        .iter()
        .zip(psi)
        .map(|(a, b)| wrap(a - up[0]).abs().max(wrap(b - up[1]).abs()))
        .collect();
    let from = off.iter().rposition(|&e| e > TOP).map_or(0, |k| k + 1);
    let reached = (from < off.len()).then(|| (from + 1) as f64 * dt);
    let last = (1.0 / dt) as usize;
    let tail = off[off.len().saturating_sub(last)..]
        .iter()
        .copied()
        .fold(0.0, f64::max);
    (reached, tail)
}

/// The MuJoCo model's and log's file names in the bench's folder.
const MJCF: &str = "pendubot.xml";
const LOG: &str = "mujoco_swingup.csv";

/// How far MuJoCo's arm may stray from underarm's analytic plant in the same loop, rad: both
/// integrate the same equations by the same RK4 at the same step, so they differ by rounding
/// (3e-14 rad over the 8 s, through the unstable top), and a wrong mass, length, COM or
/// inertia in the MJCF by far more (a 1 % error moves the swing by over 1e-3 rad).
const SAME_ARM: f64 = 1e-9;

/// Runs the comparison; the MuJoCo model and its log go into `staging`, the bench's folder
/// `out` once committed. Fails where an arm does not reach the top or MuJoCo's arm is not
/// underarm's ([`SAME_ARM`]).
pub(super) fn run(quick: bool, staging: &Path, out: &Path, scratch: &Path) -> Result<(), String> {
    let scene = scene(scratch);
    let dt = scene.timing.control_period;
    let repeats = if quick { 1 } else { 3 };
    println!(
        "the pendubot swing-up ({}: {} s at {} ms, TVLQR then LQR, gravity on), end to end with \
         every step written, best of {repeats}:",
        scene.name,
        scene.timing.duration,
        dt * 1e3
    );
    let mut default_rapier = scene.clone();
    default_rapier.plant.substeps = 1;
    let mut analytic = scene.clone();
    analytic.plant.engine = Engine::Analytic;
    analytic.plant.substeps = 1;
    let rapier = |s: &Scene| {
        format!(
            "underarm, rapier {} substep{} x {} iterations",
            s.plant.substeps,
            if s.plant.substeps == 1 { "" } else { "s" },
            s.plant.solver_iterations
        )
    };
    let runs = [
        (rapier(&scene) + " (the scene's)", &scene),
        (rapier(&default_rapier), &default_rapier),
        ("underarm, analytic, RK4 at 1 ms".to_string(), &analytic),
    ];
    let up = [std::f64::consts::PI, 0.0];
    let mut ours = Vec::new();
    for (name, s) in runs {
        let secs = (0..repeats)
            .map(|_| super::end_to_end(s, &scratch.join("swingup")))
            .fold(f64::INFINITY, f64::min);
        let result = underarm::experiment::Experiment::new(s)
            .expect("the swing-up's plan is accepted")
            .run();
        let after: Vec<ArmState> = result
            .trace
            .samples
            .iter()
            .skip(1)
            .map(|x| x.truth)
            .chain([result.final_state])
            .collect();
        let phi: Vec<f64> = after.iter().map(|s| s.phi).collect();
        let psi: Vec<f64> = after.iter().map(|s| s.psi).collect();
        ours.push((name, secs, at_top(&phi, &psi, dt, up)));
    }
    let mut failed: Vec<String> = ours
        .iter()
        .filter(|(_, _, (reached, _))| reached.is_none())
        .map(|(name, _, _)| format!("{name}: the swing-up does not reach the top"))
        .collect();
    let law = Law::of(&scene);
    let mujoco = law
        .as_ref()
        .map_err(Clone::clone)
        .and_then(|law| mujoco_swing(&scene, law, repeats, staging));
    println!("  (with the scene's encoders and backward-difference rates)");
    for (name, secs, (reached, tail)) in &ours {
        let mut line = format!("  {name:<58} {secs:>7.3} s");
        if let Ok(m) = &mujoco {
            line += &format!("  {:.2} of MuJoCo's (aim: at most 0.5)", secs / m.total_s);
        }
        println!("{line}");
        println!("      {}", top_line(*reached, *tail));
    }
    let (m, law) = match (mujoco, law) {
        (Ok(m), Ok(law)) => (m, law),
        (Err(why), _) | (_, Err(why)) => {
            println!("  MuJoCo: not measured: {why}");
            return checked(failed);
        }
    };
    let (reached, tail) = at_top(&m.phi, &m.psi, dt, up);
    println!("  (from the exact state, the gains above computed once by underarm)");
    println!(
        "  {:<58} {:>7.3} s  (the loop alone {:.3} s; the model: {})",
        format!("MuJoCo {} Python loop, RK4 at 1 ms", m.version),
        m.total_s,
        m.loop_s,
        out.join(MJCF).display()
    );
    println!("      {}", top_line(reached, tail));
    if reached.is_none() {
        failed.push("MuJoCo's arm does not reach the top".into());
    }
    let (phi, psi) = analytic_swing(&scene, &law);
    let differ = phi
        .iter()
        .zip(&m.phi)
        .chain(psi.iter().zip(&m.psi))
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let (reached, tail) = at_top(&phi, &psi, dt, up);
    println!(
        "  underarm's analytic plant in the same loop: {}; its angles and MuJoCo's differ by at \
         most {differ:.1e} rad",
        top_line(reached, tail)
    );
    let whole = m.phi.len() == phi.len() && m.phi.iter().chain(&m.psi).all(|v| v.is_finite());
    if !whole || differ > SAME_ARM {
        failed.push(format!(
            "MuJoCo's arm strays {differ:.1e} rad from underarm's in the same loop (at most \
             {SAME_ARM:.0e}): its MJCF is not the scene's arm"
        ));
    }
    checked(failed)
}

fn checked(failed: Vec<String>) -> Result<(), String> {
    match failed.is_empty() {
        true => Ok(()),
        false => Err(failed.join("; ")),
    }
}

fn top_line(reached: Option<f64>, tail: f64) -> String {
    match reached {
        Some(t) => format!(
            "within {TOP} rad of the top from {t:.3} s on; at most {tail:.1e} rad off in the \
             last second"
        ),
        None => format!("NOT at the top at the end ({tail:.2} rad off in the last second)"),
    }
}

/// The scene's controller as the Python loop applies it, from the exact state: the
/// feedforward and time-varying LQR gains at each step while tracking, then the LQR at the top.
struct Law {
    /// One row a step while tracking: `[x_ref (4), tau_ref, K (4), k]` of joint 1's motor,
    /// `u = tau_ref + K (x - x_ref) + k`.
    track: Vec<[f64; 10]>,
    /// The top: `u = u_goal - K (x - goal)`.
    goal: [f64; 4],
    u_goal: f64,
    k_hold: [f64; 4],
    torque_limit: f64,
}

impl Law {
    /// As the scene's controller is built (app/src/scene/controller/trajectory.rs), sampled at
    /// the scene's steps.
    fn of(scene: &Scene) -> Result<Law, String> {
        let spec = scene
            .controller
            .settings::<TrajectorySpec>()
            .ok_or("the swing-up scene's controller is not a trajectory")?;
        let (Some(q), Some(r)) = (spec.q, spec.r.clone()) else {
            return Err("the swing-up scene has no weights".into());
        };
        let weights = Weights { q, r };
        let model = scene.arm.model();
        let act = Actuation(scene.joints.map(|m| m == JointMode::Motor));
        if act != Actuation::PENDUBOT {
            return Err("the swing-up scene's arm is not a pendubot".into());
        }
        let reference = spec.reference.clone();
        let last = reference.x[reference.x.len() - 1];
        let end = reference.end();
        let tracking = Tracking::new(
            &model,
            act,
            reference,
            Feedback::Tvlqr {
                weights: weights.clone(),
                qf: spec.qf.unwrap_or(q),
            },
            None,
            spec.band,
        )
        .map_err(|e| e.to_string())?;
        let goal = nearest_equilibrium(&model, act, &last.into());
        let hold = Lqr::new(&model, act, goal, &weights, spec.band).map_err(|e| e.to_string())?;
        let dt = scene.timing.control_period;
        let track = (0..scene.steps())
            .map(|k| k as f64 * dt)
            .take_while(|&t| t <= end)
            .map(|t| {
                let (x, k, k0) = tracking.at(t);
                [
                    x[0],
                    x[1],
                    x[2],
                    x[3],
                    x[4],
                    k[(0, 0)],
                    k[(0, 1)],
                    k[(0, 2)],
                    k[(0, 3)],
                    k0[0],
                ]
            })
            .collect();
        let kh = hold.design().joint_gains(act);
        Ok(Law {
            track,
            goal: goal.into(),
            u_goal: hold.goal_torques()[0],
            k_hold: [kh[(0, 0)], kh[(0, 1)], kh[(0, 2)], kh[(0, 3)]],
            torque_limit: scene.actuator.torque_limit,
        })
    }

    /// Joint 1's torque at step `k` in the state `x`, limited as the actuator limits it.
    fn torque(&self, k: usize, x: &[f64; 4]) -> f64 {
        let e = |r: &[f64]| {
            [
                wrap(x[0] - r[0]),
                wrap(x[1] - r[1]),
                x[2] - r[2],
                x[3] - r[3],
            ]
        };
        let dot = |a: &[f64], b: [f64; 4]| a.iter().zip(b).map(|(a, b)| a * b).sum::<f64>();
        let u = match self.track.get(k) {
            Some(row) => row[4] + dot(&row[5..9], e(&row[..4])) + row[9],
            None => self.u_goal - dot(&self.k_hold, e(&self.goal)),
        };
        u.clamp(-self.torque_limit, self.torque_limit)
    }
}

/// The same loop as the Python one on underarm's analytic plant (RK4 at the control period,
/// exact state): phi and psi after every step.
fn analytic_swing(scene: &Scene, law: &Law) -> (Vec<f64>, Vec<f64>) {
    let mut cfg = scene.plant_config();
    cfg.substeps = 1;
    let mut plant = AnalyticPlant::new(&cfg);
    (0..scene.steps())
        .map(|k| {
            let torque = law.torque(k, &plant.state().into());
            plant.step(&PlantInput {
                torque,
                ..Default::default()
            });
            let s = plant.state();
            (s.phi, s.psi)
        })
        .unzip()
}

/// MuJoCo's timings and its arm's angles after every step.
struct Swing {
    version: String,
    loop_s: f64,
    total_s: f64,
    phi: Vec<f64>,
    psi: Vec<f64>,
}

/// The scene's arm, the law and the timing for the script, and its answer.
fn mujoco_swing(scene: &Scene, law: &Law, repeats: usize, out: &Path) -> Result<Swing, String> {
    let i = scene.initial;
    let input = mujoco::arm(
        &scene.arm,
        law.torque_limit,
        serde_json::json!({
            "job": "swing",
            "dt": scene.timing.control_period,
            "steps": scene.steps(),
            "initial": [i.phi, i.psi, i.phi_dot, i.psi_dot],
            "track": law.track,
            "hold": {"goal": law.goal, "u": law.u_goal, "k": law.k_hold},
            "repeats": repeats,
            "mjcf": out.join(MJCF),
            "log": out.join(LOG),
        }),
    );
    let v = mujoco::run("pendubot", mujoco::ARM, &[], &input)?;
    Ok(Swing {
        version: v["version"].as_str().unwrap_or("?").to_string(),
        loop_s: mujoco::number(&v, "loop_s")?,
        total_s: mujoco::number(&v, "total_s")?,
        phi: mujoco::numbers(&v, "phi")?,
        psi: mujoco::numbers(&v, "psi")?,
    })
}
