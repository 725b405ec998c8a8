//! Speed at equal accuracy (issue 25, item 5): a work-precision diagram. For two cases (the
//! papers' horizontal arm under a sine, and the pendubot's vertical free swing) every engine
//! setting's max |psi error| against an exact reference, against its cost per simulated second:
//! underarm's Rapier plant (1, 2, 4, 8 substeps x 1, 2, 4, 8 solver iterations) and analytic
//! plant (RK4 at several steps), and MuJoCo's Euler, implicitfast and RK4 at several steps
//! through its C `rollout` on one thread (the fastest path MuJoCo offers a user: no Python in
//! the loop). Cost is CPU time (both engines run on one thread), steadier than the wall clock
//! on a shared machine. The torque is held over [`HOLD`] on every engine, so all integrate the same
//! problem; psi is compared at the end of every hold.

use super::{mujoco, rapier_patch};
use std::path::Path;
use std::time::Instant;
use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Plant, PlantConfig, PlantInput};
use underarm::plot::{WorkPanel, WorkPoint, WorkPrecision, pareto};
use underarm::scene::Scene;
use underarm_control::ArmState;

/// The torque's hold, s: every engine's step divides it (8 ms down to 1/64 of it).
pub(crate) const HOLD: f64 = 8e-3;

/// The reference: the analytic plant's RK4 at [`HOLD`] / this (31.25 us); its own error is
/// estimated by Richardson against half as many steps.
const REFERENCE_STEPS: usize = 256;

/// One case: the plant (its control period [`HOLD`]), the torque of each hold, a caption.
pub(crate) struct Case {
    pub(crate) name: &'static str,
    pub(crate) caption: String,
    pub(crate) cfg: PlantConfig,
    pub(crate) torque: Vec<f64>,
}

impl Case {
    fn seconds(&self) -> f64 {
        HOLD * self.torque.len() as f64
    }

    fn input(&self, k: usize) -> PlantInput {
        PlantInput {
            torque: self.torque[k],
            ..Default::default()
        }
    }

    /// psi at the end of every hold.
    fn psi(&self, plant: &mut impl Plant) -> Vec<f64> {
        (0..self.torque.len())
            .map(|k| {
                plant.step(&self.input(k));
                plant.state().psi
            })
            .collect()
    }
}

/// The two cases over `seconds`: the free elbow of the sine scene (Table I arm, horizontal,
/// from psi = 0.3, 0.5 sin(3 pi t) N m held over each [`HOLD`]) and the pendubot's free swing
/// (`pendubot`: its arm, gravity on, no torque, from phi = 1 rad at rest).
pub(crate) fn cases(sine: &Scene, pendubot: &Scene, seconds: f64) -> Vec<Case> {
    let holds = (seconds / HOLD).round() as usize;
    let plant = |s: &Scene, initial: ArmState| {
        let mut cfg = s.plant_config();
        cfg.control_period = HOLD;
        cfg.initial = initial;
        cfg
    };
    let amplitude = 0.5;
    let omega = 3.0 * std::f64::consts::PI;
    vec![
        Case {
            name: "free_elbow",
            caption: format!(
                "free elbow: Table I arm, horizontal, {amplitude} sin(3 pi t) N m, {seconds} s"
            ),
            cfg: plant(sine, sine.initial),
            torque: (0..holds)
                .map(|k| amplitude * (omega * k as f64 * HOLD).sin())
                .collect(),
        },
        Case {
            name: "vertical_swing",
            caption: format!("vertical swing: pendubot, gravity on, from phi = 1 rad, {seconds} s"),
            cfg: plant(
                pendubot,
                ArmState {
                    phi: 1.0,
                    ..Default::default()
                },
            ),
            torque: vec![0.0; holds],
        },
    ]
}

/// One engine setting measured on one case.
pub(crate) struct Measured {
    pub(crate) point: WorkPoint,
    /// The integrator's step, s.
    pub(crate) step: f64,
}

/// How long and how often each setting is timed.
#[derive(Clone, Copy)]
pub(crate) struct Timing {
    /// Runs are repeated to take at least this much CPU time, s.
    pub(crate) min_cpu: f64,
    /// The best of this many such batches.
    pub(crate) batches: usize,
}

/// The process's CPU time, s (on a shared machine steadier than the wall clock: the runs timed
/// are single-threaded, on both engines); the wall clock where there is none.
#[cfg(unix)]
// `unsafe`: the libc clock call, with its SAFETY below; std has no CPU clock.
#[allow(unsafe_code)]
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `t` is a valid timespec to write; the clock id is a constant libc defines.
    if unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut t) } != 0 {
        return wall_seconds();
    }
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

#[cfg(not(unix))]
fn cpu_seconds() -> f64 {
    wall_seconds()
}

/// Seconds of wall clock since the first call.
fn wall_seconds() -> f64 {
    static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_secs_f64()
}

/// CPU seconds per simulated second of `make()`'s plant on `case`, the best of the batches.
fn cost<P: Plant>(case: &Case, timing: Timing, make: impl Fn() -> P) -> f64 {
    let run = || {
        let mut p = make();
        for k in 0..case.torque.len() {
            p.step(&case.input(k));
        }
        std::hint::black_box(p.state());
    };
    let start = cpu_seconds();
    run();
    let once = cpu_seconds() - start;
    let copies = ((timing.min_cpu / once.max(1e-9)).ceil() as usize).clamp(1, 1000);
    let best = (0..timing.batches)
        .map(|_| {
            let start = cpu_seconds();
            for _ in 0..copies {
                run();
            }
            cpu_seconds() - start
        })
        .fold(f64::INFINITY, f64::min);
    best / (copies as f64 * case.seconds())
}

fn max_error(psi: &[f64], reference: &[f64]) -> f64 {
    if psi.len() != reference.len() || psi.iter().any(|v| !v.is_finite()) {
        return f64::NAN;
    }
    psi.iter()
        .zip(reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

/// The step's label: `8 ms`, `125 us`.
fn step_label(step: f64) -> String {
    if step >= 1e-3 {
        format!("{} ms", step * 1e3)
    } else {
        format!("{} us", step * 1e6)
    }
}

/// The reference psi of `case`, and its own error estimated by Richardson (RK4: the difference
/// with half as many steps, over 2^4 - 1).
pub(crate) fn reference(case: &Case) -> (Vec<f64>, f64) {
    let at = |substeps: usize| {
        let mut cfg = case.cfg;
        cfg.substeps = substeps;
        case.psi(&mut AnalyticPlant::new(&cfg))
    };
    let fine = at(REFERENCE_STEPS);
    let coarse = at(REFERENCE_STEPS / 2);
    let estimate = max_error(&coarse, &fine) / 15.0;
    (fine, estimate)
}

/// Every underarm setting on `case`: Rapier at 1, 2, 4, 8 substeps x 1, 2, 4, 8 solver
/// iterations, the analytic plant at 1 to 16 steps a hold.
pub(crate) fn underarm(case: &Case, reference: &[f64], timing: Timing) -> Vec<Measured> {
    let mut out = Vec::new();
    for substeps in [1, 2, 4, 8] {
        for iterations in [1, 2, 4, 8] {
            let mut cfg = case.cfg;
            cfg.substeps = substeps;
            cfg.solver_iterations = iterations;
            let psi = case.psi(&mut RapierPlant::new(&cfg));
            out.push(Measured {
                point: WorkPoint {
                    engine: "underarm".into(),
                    family: "underarm Rapier (substeps x iterations)".into(),
                    label: format!("{substeps}x{iterations}"),
                    error: max_error(&psi, reference),
                    cost: cost(case, timing, || RapierPlant::new(&cfg)),
                },
                step: HOLD / substeps as f64,
            });
        }
    }
    for substeps in [1, 2, 4, 8, 16] {
        let mut cfg = case.cfg;
        cfg.substeps = substeps;
        let psi = case.psi(&mut AnalyticPlant::new(&cfg));
        let step = HOLD / substeps as f64;
        out.push(Measured {
            point: WorkPoint {
                engine: "underarm".into(),
                family: "underarm analytic (RK4)".into(),
                label: step_label(step),
                error: max_error(&psi, reference),
                cost: cost(case, timing, || AnalyticPlant::new(&cfg)),
            },
            step,
        });
    }
    out
}

/// MuJoCo's integrators and the steps a hold each runs at.
const MUJOCO: [(&str, &[usize]); 3] = [
    ("Euler", &[1, 2, 4, 8, 16, 32, 64]),
    ("implicitfast", &[1, 2, 4, 8, 16, 32, 64]),
    ("RK4", &[1, 2, 4, 8, 16]),
];

/// Every MuJoCo setting on every case (in `cases`' order), and MuJoCo's version.
pub(crate) fn mujoco(
    cases: &[Case],
    references: &[Vec<f64>],
    timing: Timing,
) -> Result<(String, Vec<Vec<Measured>>), String> {
    let settings: Vec<(&str, usize)> = MUJOCO
        .iter()
        .flat_map(|(name, ns)| ns.iter().map(move |&n| (*name, n)))
        .collect();
    let json_cases: Vec<serde_json::Value> = cases
        .iter()
        .map(|c| {
            let i = c.cfg.initial;
            mujoco::arm(
                &c.cfg.arm,
                f64::MAX,
                serde_json::json!({
                    "initial": [i.phi, i.psi, i.phi_dot, i.psi_dot],
                    "hold": HOLD,
                    "torque": c.torque,
                }),
            )
        })
        .collect();
    let input = serde_json::json!({
        "job": "work_precision",
        "cases": json_cases,
        "settings": settings
            .iter()
            .map(|(integrator, n)| serde_json::json!({"integrator": integrator, "n": n}))
            .collect::<Vec<_>>(),
        "min_cpu": timing.min_cpu,
        "batches": timing.batches,
    });
    let v = mujoco::run("work-precision", mujoco::ARM, &[], &input)?;
    let version = v["version"].as_str().unwrap_or("?").to_string();
    let all = v["cases"]
        .as_array()
        .ok_or("no `cases` in MuJoCo's output")?;
    let mut out = Vec::new();
    for (results, reference) in all.iter().zip(references) {
        let results = results.as_array().ok_or("a case without results")?;
        let mut measured = Vec::new();
        for ((integrator, n), r) in settings.iter().zip(results) {
            let step = HOLD / *n as f64;
            measured.push(Measured {
                point: WorkPoint {
                    engine: "MuJoCo".into(),
                    family: format!("MuJoCo {version} {integrator}"),
                    label: step_label(step),
                    error: max_error(&mujoco::numbers(r, "psi")?, reference),
                    cost: mujoco::number(r, "cost")?,
                },
                step,
            });
        }
        out.push(measured);
    }
    if out.len() != cases.len() {
        return Err("MuJoCo's output misses a case".into());
    }
    Ok((version, out))
}

/// The cheapest measured point of `engine` at most `accuracy` off, if any.
fn cheapest<'a>(points: &'a [Measured], engine: &str, accuracy: f64) -> Option<&'a Measured> {
    points
        .iter()
        .filter(|m| m.point.engine == engine && m.point.error <= accuracy)
        .min_by(|a, b| a.point.cost.total_cmp(&b.point.cost))
}

/// The accuracies the aim is judged at, rad.
const ACCURACIES: [f64; 6] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8];

/// Underarm's lead over MuJoCo the aim asks for at every accuracy in [`ACCURACIES`].
const AIM: f64 = 2.0;

/// Measures both cases, prints the table and the aim's outcome, and writes
/// `work_precision.{csv,png,svg}` into `dir`, and `work_precision_rapier_patch.{png,svg}`:
/// the points measured with Rapier patched ([`rapier_patch`]).
pub(crate) fn run(
    sine: &Scene,
    pendubot: &Scene,
    quick: bool,
    dir: &Path,
) -> Result<(), underarm::plot::PlotError> {
    let seconds = if quick { 0.4 } else { 3.0 };
    let timing = if quick {
        Timing {
            min_cpu: 1e-3,
            batches: 1,
        }
    } else {
        Timing {
            min_cpu: 0.03,
            batches: 5,
        }
    };
    let cases = cases(sine, pendubot, seconds);
    let references: Vec<(Vec<f64>, f64)> = cases.iter().map(reference).collect();
    let mut measured: Vec<Vec<Measured>> = cases
        .iter()
        .zip(&references)
        .map(|(c, (r, _))| underarm(c, r, timing))
        .collect();
    let refs: Vec<Vec<f64>> = references.iter().map(|(r, _)| r.clone()).collect();
    match mujoco(&cases, &refs, timing) {
        Ok((_, theirs)) => {
            for (ours, theirs) in measured.iter_mut().zip(theirs) {
                ours.extend(theirs);
            }
        }
        Err(why) => println!("  MuJoCo: not measured: {why}"),
    }
    let mut csv =
        String::from("case,engine,family,setting,step_s,max_psi_error,cost_s_per_s,pareto\n");
    for ((case, (_, estimate)), points) in cases.iter().zip(&references).zip(&measured) {
        println!(
            "work-precision, {} (torque held {} ms; reference: the analytic plant's RK4 at \
             {} us, its own error {estimate:.0e} rad by Richardson):",
            case.caption,
            HOLD * 1e3,
            HOLD / REFERENCE_STEPS as f64 * 1e6
        );
        let frontier = frontier_of(points);
        println!(
            "  {:<56} {:>8}  {:>13}  {:>12}  frontier",
            "engine, setting", "step", "max |psi err|", "CPU [s/s]"
        );
        for (i, m) in points.iter().enumerate() {
            let p = &m.point;
            let on = frontier.contains(&i);
            println!(
                "  {:<56} {:>8}  {:>13.2e}  {:>12.2e}  {}",
                format!("{}, {}", p.family, p.label),
                step_label(m.step),
                p.error,
                p.cost,
                if on { "*" } else { "" }
            );
            csv += &format!(
                "{},{},{},{},{},{:e},{:e},{}\n",
                case.name, p.engine, p.family, p.label, m.step, p.error, p.cost, on
            );
        }
        aim(points);
        rapier_order(points);
    }
    let figure = diagram(&cases, &measured, quick);
    let path = dir.join("work_precision.csv");
    std::fs::write(&path, csv).map_err(|source| underarm::plot::PlotError::Io { path, source })?;
    underarm::plot::write(&figure, dir, "work_precision")?;
    match patched_diagram(sine, pendubot) {
        Ok(patched) => {
            underarm::plot::write(&patched, dir, "work_precision_rapier_patch")?;
            println!(
                "  Rapier + patch (docs/upstream/rapier-second-order-multibody.patch), as \
                 scripts/rapier-patch-bench measured it: work_precision_rapier_patch.png"
            );
        }
        Err(why) => println!("  Rapier + patch: not drawn: {why}"),
    }
    Ok(())
}

/// The diagram of the points `scripts/rapier-patch-bench` measured with Rapier patched, on the
/// cases at that run's length.
fn patched_diagram(sine: &Scene, pendubot: &Scene) -> Result<WorkPrecision, String> {
    let panels = cases(sine, pendubot, rapier_patch::SECONDS)
        .iter()
        .map(|c| {
            Ok(WorkPanel {
                caption: c.caption.clone(),
                points: rapier_patch::points(c.name)?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    Ok(WorkPrecision {
        title:
            "Work-precision: Rapier + patch against MuJoCo (one run of scripts/rapier-patch-bench)"
                .into(),
        panels,
        band: Some(aim_band()),
    })
}

/// The band the aim's accuracies span, shaded on both diagrams.
fn aim_band() -> (f64, f64, String) {
    (
        ACCURACIES[ACCURACIES.len() - 1],
        ACCURACIES[0],
        "the aim's accuracies".into(),
    )
}

/// The diagram of `measured` (one list per case).
fn diagram(cases: &[Case], measured: &[Vec<Measured>], quick: bool) -> WorkPrecision {
    WorkPrecision {
        title: format!(
            "Work-precision: underarm against MuJoCo ({})",
            if quick {
                "--quick"
            } else {
                "one run of underarm bench"
            }
        ),
        panels: cases
            .iter()
            .zip(measured)
            .map(|(c, points)| WorkPanel {
                caption: c.caption.clone(),
                points: points.iter().map(|m| m.point.clone()).collect(),
            })
            .collect(),
        band: Some(aim_band()),
    }
}

/// The indices of the points on their engine's Pareto frontier.
fn frontier_of(points: &[Measured]) -> Vec<usize> {
    let mut on = Vec::new();
    for engine in ["underarm", "MuJoCo"] {
        let idx: Vec<usize> = (0..points.len())
            .filter(|&i| points[i].point.engine == engine)
            .collect();
        let pairs: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| (points[i].point.error, points[i].point.cost))
            .collect();
        on.extend(pareto(&pairs).into_iter().map(|k| idx[k]));
    }
    on
}

/// The aim's outcome at each accuracy: underarm's cheapest setting, Rapier's, MuJoCo's, and
/// MuJoCo's cost over underarm's.
fn aim(points: &[Measured]) {
    let name = |m: Option<&Measured>| {
        m.map_or("none reaches it".to_string(), |m| {
            format!(
                "{}, {}: {:.1e} s/s",
                m.point.family, m.point.label, m.point.cost
            )
        })
    };
    let mujoco_measured = points.iter().any(|m| m.point.engine == "MuJoCo");
    println!("  the aim: underarm at least {AIM}x cheaper than MuJoCo's best at every accuracy:");
    for accuracy in ACCURACIES {
        let ours = cheapest(points, "underarm", accuracy);
        let rapier: Option<&Measured> = points
            .iter()
            .filter(|m| m.point.family.contains("Rapier") && m.point.error <= accuracy)
            .min_by(|a, b| a.point.cost.total_cmp(&b.point.cost));
        let theirs = cheapest(points, "MuJoCo", accuracy);
        let ratio = match (ours, theirs) {
            (Some(o), Some(t)) => {
                let r = t.point.cost / o.point.cost;
                format!("{r:.1}x ({})", if r >= AIM { "met" } else { "NOT met" })
            }
            (Some(_), None) if mujoco_measured => "MuJoCo does not reach it".into(),
            _ => "-".into(),
        };
        println!("    {accuracy:.0e} rad: MuJoCo / underarm = {ratio}");
        println!("      underarm: {}", name(ours));
        println!("      MuJoCo:   {}", name(theirs));
        println!("      Rapier:   {}", name(rapier));
    }
}

/// Rapier's order of accuracy, fitted to its points at 1 iteration over the substeps (log
/// error against log step, least squares), and the cost of one of its solves.
fn rapier_order(points: &[Measured]) {
    let fit: Vec<(f64, f64)> = points
        .iter()
        .filter(|m| m.point.family.contains("Rapier") && m.point.label.ends_with("x1"))
        .filter(|m| m.point.error > 0.0 && m.point.error.is_finite())
        .map(|m| (m.step.ln(), m.point.error.ln()))
        .collect();
    if fit.len() < 2 {
        return;
    }
    let n = fit.len() as f64;
    let (mx, my) = (
        fit.iter().map(|p| p.0).sum::<f64>() / n,
        fit.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let slope = fit.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>()
        / fit.iter().map(|p| (p.0 - mx).powi(2)).sum::<f64>();
    println!(
        "  Rapier's error falls as step^{slope:.2} (1 iteration, 1 to 8 substeps; RK4's as step^4)"
    );
    let best = points
        .iter()
        .filter(|m| m.point.family.contains("Rapier") && m.point.error > 0.0)
        .min_by(|a, b| a.point.error.total_cmp(&b.point.error));
    if let Some(b) = best {
        let (e, c) = (b.point.error, b.point.cost);
        for target in [1e-6, 1e-8] {
            if e > target && slope > 0.0 {
                println!(
                    "  at that order Rapier would reach {target:.0e} rad at about {:.1e} s/s \
                     (from its most accurate point, {}: {e:.1e} rad at {c:.1e} s/s)",
                    c * (e / target).powf(1.0 / slope),
                    b.point.label
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error a family's setting reaches.
    fn error(points: &[Measured], family: &str, label: &str) -> f64 {
        points
            .iter()
            .find(|m| m.point.family.contains(family) && m.point.label == label)
            .map(|m| m.point.error)
            .unwrap()
    }

    /// `figure` passes the plot lint and is written as `name` into `dir`, each file more than a
    /// header.
    fn assert_drawn(figure: &WorkPrecision, dir: &Path, name: &str) {
        assert_eq!(underarm::plot::lint(figure), Vec::<String>::new());
        for path in underarm::plot::write(figure, dir, name).unwrap() {
            assert!(
                std::fs::metadata(&path).unwrap().len() > 1000,
                "{}",
                path.display()
            );
        }
    }

    /// The error of the patched Rapier's setting `label` in `points`.
    fn patched(points: &[WorkPoint], label: &str) -> f64 {
        points
            .iter()
            .find(|p| p.family.starts_with("Rapier + patch") && p.label == label)
            .map(|p| p.error)
            .unwrap()
    }

    #[test]
    fn the_patched_rapier_points_are_second_order_and_drawn() {
        let dir = std::env::temp_dir().join(format!("underarm-wp-patch-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let figure = patched_diagram(
            &super::super::sine_scene(),
            &super::super::swing_up::scene(&dir),
        )
        .unwrap();
        assert_eq!(figure.panels.len(), 2);
        for panel in &figure.panels {
            let p = &panel.points;
            // What scripts/rapier-patch-bench measured: with the patch, doubling the substeps
            // (1 iteration) divides Rapier's error by 4, second order; and its solver iterations
            // still act as substeps (s x 2i has the error of 2s x i).
            for s in [1, 2, 4] {
                let ratio = patched(p, &format!("{s}x1")) / patched(p, &format!("{}x1", 2 * s));
                assert!(
                    (3.6..4.4).contains(&ratio),
                    "{}: {s}x1 {ratio}",
                    panel.caption
                );
                for i in [1, 2, 4] {
                    let (a, b) = (
                        patched(p, &format!("{s}x{}", 2 * i)),
                        patched(p, &format!("{}x{i}", 2 * s)),
                    );
                    assert!((a / b - 1.0).abs() < 1e-2, "{}: {a:e} {b:e}", panel.caption);
                }
            }
        }
        assert_drawn(&figure, &dir, "work_precision_rapier_patch");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn errors_fall_at_each_integrators_order_and_the_diagram_is_drawn() {
        let dir = std::env::temp_dir().join(format!("underarm-wp-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let cases = cases(
            &super::super::sine_scene(),
            &super::super::swing_up::scene(&dir),
            0.4,
        );
        let timing = Timing {
            min_cpu: 0.0,
            batches: 1,
        };
        let mut measured = Vec::new();
        for case in &cases {
            let (r, estimate) = reference(case);
            // The reference's own error, far below the smallest accuracy judged (1e-8 rad).
            assert!(estimate < 1e-13, "{}: {estimate:e}", case.name);
            let points = underarm(case, &r, timing);
            // RK4 is fourth order: halving the step divides the error by 16, where it stands
            // clear of rounding (1e-11 rad: 1e-16 a step over 50 to 800 steps, amplified).
            let rk4: Vec<f64> = ["8 ms", "4 ms", "2 ms", "1 ms", "500 us"]
                .iter()
                .map(|l| error(&points, "analytic", l))
                .collect();
            for w in rk4.windows(2) {
                if w[0] > 1e-11 {
                    let ratio = w[0] / w[1];
                    assert!((14.0..18.0).contains(&ratio), "{}: {rk4:?}", case.name);
                } else {
                    assert!(w[1] <= w[0] || w[1] < 1e-14, "{}: {rk4:?}", case.name);
                }
            }
            // Rapier's multibody is first order, and its solver iterations are substeps:
            // doubling either halves the error.
            for s in [1, 2, 4, 8] {
                for i in [1, 2, 4, 8] {
                    let e = error(&points, "Rapier", &format!("{s}x{i}"));
                    for next in [(2 * s, i), (s, 2 * i)] {
                        if next.0 > 8 || next.1 > 8 {
                            continue;
                        }
                        let f = error(&points, "Rapier", &format!("{}x{}", next.0, next.1));
                        let ratio = e / f;
                        assert!(
                            (1.8..2.2).contains(&ratio),
                            "{}: {s}x{i} {e:e}, {next:?} {f:e}",
                            case.name
                        );
                    }
                }
            }
            measured.push(points);
        }
        let figure = diagram(&cases, &measured, true);
        assert_drawn(&figure, &dir, "work_precision");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
