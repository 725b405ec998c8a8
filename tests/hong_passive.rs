//! Hong Figs. 9-11: a passive joint (slip-ring friction) on the Rapier plant (this is about the
//! plant's friction).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::Scene;
use underarm::scene::controller::{CompensationSpec, HongVibrationSpec};
use underarm_control::ReportValue;

fn compensation(scene: &mut Scene) -> &mut CompensationSpec {
    let kind = scene.controller.kind();
    match scene.controller.settings_mut::<HongVibrationSpec>() {
        Some(s) => &mut s.compensation,
        None => panic!("not a hong_vibration scene: {kind}"),
    }
}

/// Fig. 10: to the phase-plane point (pi/2, 0.5) from rest at 0.3 rad (alpha0 = 0.7402). The
/// arrival is read at the period boundary nearest pi/2, up to half a period (0.1 s at
/// `omega = 10 pi`) and 0.05 rad from it; there the drive `(d^2 alpha^2 / 4) sin 2 y1` (alpha
/// under 1.2) and the friction `f_v |y2| + f_c` (0.05 1/s, 0.05 rad/s^2) change `y2` by at most
/// 0.0036 + 0.0078 rad/s: that is how far from 0.5 a run that reaches the point can read.
#[test]
fn compensation_reaches_fig10s_point_and_its_absence_falls_short() {
    const RATE_TOLERANCE: f64 = 0.012;
    let arrival = |path: &str| {
        let r = run(path);
        let (psi, rate) = (
            number(&r, &["landing_psi"]),
            number(&r, &["landing_velocity"]),
        );
        println!("{path}: arrives at ({psi:.4}, {rate:.4})");
        assert!(
            (psi - std::f64::consts::FRAC_PI_2).abs() < 0.05,
            "{path}: {psi}"
        );
        rate
    };
    let with = arrival("scenes/hong/passive_compensated.toml");
    let without = arrival("scenes/hong/passive_uncompensated.toml");
    assert!((with - 0.5).abs() < RATE_TOLERANCE, "compensated: {with}");
    assert!(
        without < 0.5 - 5.0 * RATE_TOLERANCE,
        "uncompensated: {without}"
    );
}

/// Lands and comes to rest on its friction; the error is read at rest.
fn lands_at_rest(path: &str, scene: &Scene) -> f64 {
    let r = run_scene(scene, path);
    assert!(flag(&r, &["landed"]) && flag(&r, &["at_rest"]), "{path}");
    let e = number(&r, &["final_error", "psi"]);
    println!(
        "{path}: psi error {e:.2e} rad at rest, phi error {:.2e}, {:.2} s",
        number(&r, &["final_error", "phi"]),
        number(&r, &["time_to_target"])
    );
    e
}

/// Fig. 11: 20 deg to 30 deg with the cruise amplitudes modulated by eq. 40, within the scene's
/// tolerance (1e-4 rad; the stop waits until the predicted slide on the friction ends within
/// half of it); eq. 34 re-aimed every period lands too at this friction.
#[test]
fn passive_joint_lands_20_to_30_deg_by_eq40_fig11() {
    let path = "scenes/hong/passive_20_30.toml";
    let mut scene = load(path);
    assert_eq!(*compensation(&mut scene), CompensationSpec::Eq40);
    let e = lands_at_rest(path, &scene);
    assert!(e.abs() <= 1e-4, "{e}");
    let path = "scenes/hong/passive_20_30_eq34.toml";
    let e = lands_at_rest(path, &load(path));
    assert!(e.abs() <= 1e-4, "{e}");
}

/// A held-out move near the centre, 0.6 rad to 1.2 rad (the orbit through the target is small,
/// and the first pass turns short of it).
#[test]
fn passive_joint_lands_0p6_to_1p2() {
    let path = "scenes/hong/passive_0p6_1p2.toml";
    let e = lands_at_rest(path, &load(path));
    assert!(e.abs() <= 1e-4, "{e}");
}

/// With the slip ring at twice the friction, eq. 40 still lands; re-aiming by eq. 34 alone
/// falls short and never lands in the run.
#[test]
fn eq40_compensates_twice_the_friction_where_eq34_does_not() {
    let path = "scenes/hong/passive_20_30_friction2x.toml";
    let mut scene = load(path);
    assert_eq!(*compensation(&mut scene), CompensationSpec::Eq40);
    let e = lands_at_rest(path, &scene);
    assert!(e.abs() <= 1e-4, "{e}");
    *compensation(&mut scene) = CompensationSpec::Eq34;
    let r = run_scene(&scene, path);
    println!(
        "{path} by eq. 34: landed {}, psi error {:.2e}",
        flag(&r, &["landed"]),
        number(&r, &["final_error", "psi"])
    );
    assert!(!flag(&r, &["landed"]));
}

/// Passive moves of our own over the reachable range, on the scene's arm and friction (eq. 40),
/// both ways, near the centre and across it: each lands at rest within the scene's tolerance
/// (1e-4 rad). Across the centre the target lies beyond it, where the averaged drive only
/// brakes: a landing that arrives short of energy stays short (0.5 -> 1.9 and 0.5 -> 2.0 stalled
/// 7.2e-3 and 5.5e-3 rad short while the landing re-planned itself a constant 17-19 periods out).
#[test]
fn passive_moves_over_the_reachable_range_land_at_rest() {
    const MOVES: [(f64, f64); 13] = [
        (0.3, 0.9),
        (0.8, 1.5),
        (1.0, 0.4),
        (1.2, 0.6),
        (2.0, 1.2),
        (2.5, 1.8),
        (1.2, 2.0),
        (0.8, 2.4),
        (2.2, 1.0),
        (0.5, 2.1),
        (2.6, 1.0),
        (0.5, 1.9),
        (0.5, 2.0),
    ];
    let path = "scenes/hong/passive_0p6_1p2.toml";
    let mut missed = Vec::new();
    for (from, to) in MOVES {
        let mut scene = load(path);
        for (key, value) in [
            ("initial.psi", from),
            ("controller.target.psi", to),
            ("duration", 40.0),
        ] {
            scene.set(key, value).expect("the key is the scene's");
        }
        let r = run_scene(&scene, path);
        let e = number(&r, &["final_error", "psi"]);
        let landed = flag(&r, &["landed"]) && flag(&r, &["at_rest"]);
        println!(
            "{from:.1} -> {to:.1}: landed {landed}, psi error {e:.2e} rad at rest, {} rounds, {:.2} s",
            number(&r, &["rounds"]),
            number(&r, &["time_to_target"])
        );
        if !landed || e.abs() > 1e-4 {
            missed.push((from, to, e));
        }
    }
    assert!(missed.is_empty(), "{missed:?}");
}

/// What a passive move must do: land at rest within the scene's tolerance, or be refused up
/// front with this reason.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Outcome {
    Lands,
    Refused(&'static str),
}

/// A grid of passive moves on Fig. 11's arm and friction, both ways, near the centre and across
/// it, the five and 1.35 -> 2.75 among them: each lands at rest within the scene's
/// tolerance or is refused up front by the plan with its reason (`out_of_reach::check`, on the
/// averaged motion of eq. 38 with the model's friction of the crossing the plan makes), and
/// none does neither. Refused: 1.7 -> 0.3, 1.7 -> 1.45 and 0.1 -> 2.0 (`no_crossing`: from 1.7
/// the crossing turns back within the samples' lead of the centre, from 0.1 the start's image
/// lies over the saddle); 1.35 -> 2.75, 1.8 -> 0.8, 1.8 -> 0.35, 1.4 -> 2.2 and 0.2 -> 1.65
/// (`out_of_reach`: the first pass turns short of the target; 1.8 -> 0.8 and 1.4 -> 2.2 landed on
/// a second pass, which the rule does not count on); 3.0 -> 1.45 (`out_of_time`: its crossing,
/// capped for a target near the centre, comes after 44 s of the 40 s run); 0.2 -> 1.7
/// (`landing_band`: the landing takes over at the crossing, whose rate slides joint 2 on the
/// friction alone 0.043 of the 0.115 rad out to the target). 0.4 -> 1.8 lands (its crossing
/// slides it 0.31 of 0.22 rad: the landing only brakes). Across the centre, 2.9 -> 1.45 and
/// 2.7 -> 1.4 land on the crossing capped by the friction (under eq. 33's frictionless cap on
/// `alpha1` they crept or turned short); 1.0 -> 2.9 on the cruise's coast near the saddle
/// (`Machine::coast_on_friction`: eq. 40 braked it short three rounds running); 0.85 -> 2.9
/// on a short turn once its landing has stalled at rest short of the target (it waited there to
/// the end of the run).
#[test]
fn passive_moves_land_or_are_refused_with_the_reason() {
    use Outcome::*;
    const GRID: [(f64, f64, Outcome); 27] = [
        (0.2, 1.7, Refused("landing_band")),
        (2.9, 1.45, Lands),
        (0.4, 1.8, Lands),
        (2.7, 1.4, Lands),
        (1.7, 0.3, Refused("no_crossing")),
        (1.35, 2.75, Refused("out_of_reach")),
        (1.8, 0.35, Refused("out_of_reach")),
        (1.8, 0.8, Refused("out_of_reach")),
        (1.4, 2.2, Refused("out_of_reach")),
        (0.2, 1.65, Refused("out_of_reach")),
        (1.7, 1.45, Refused("no_crossing")),
        (0.1, 2.0, Refused("no_crossing")),
        (3.0, 1.45, Refused("out_of_time")),
        (0.3, 1.85, Lands),
        (0.3, 2.75, Lands),
        (0.9, 2.3, Lands),
        (1.35, 1.85, Lands),
        (1.3, 2.3, Lands),
        (1.0, 2.6, Lands),
        (0.2, 2.0, Lands),
        (1.8, 1.3, Lands),
        (2.25, 0.35, Lands),
        (2.8, 1.3, Lands),
        (2.7, 1.5, Lands),
        (2.9, 0.85, Lands),
        (1.0, 2.9, Lands),
        (0.85, 2.9, Lands),
    ];
    let path = "scenes/hong/passive_20_30.toml";
    let mut wrong = Vec::new();
    println!("| move | outcome | final psi error (rad) or reason |\n|---|---|---|");
    for (from, to, expected) in GRID {
        let mut scene = load(path);
        for (key, value) in [
            ("initial.psi", from),
            ("controller.target.psi", to),
            ("duration", 40.0),
        ] {
            scene.set(key, value).expect("the key is the scene's");
        }
        let (got, what) = match underarm::experiment::Experiment::new(&scene) {
            Err(e) => {
                let underarm::experiment::ExperimentError::Refused(scene_error) = &e;
                // located: the file, the line and the key
                assert_eq!(
                    scene_error.key.as_deref(),
                    Some("controller.target.psi"),
                    "{e}"
                );
                assert!(e.to_string().contains(&format!("{path}:37:")), "{e}");
                let reason = e.to_string();
                let reason = reason.split("plan refused: ").last().unwrap_or(&reason);
                (e.code().to_string(), reason.to_string())
            }
            Ok(experiment) => {
                let r = experiment.run();
                let e = number(&r, &["final_error", "psi"]);
                let landed = flag(&r, &["landed"]) && flag(&r, &["at_rest"]) && e.abs() <= 1e-4;
                let what = match value(&r, &["time_to_target"]) {
                    ReportValue::Number(t) => {
                        format!("{e:.1e}, {} start-overs, {t:.1} s", number(&r, &["rounds"]))
                    }
                    _ => format!("{e:.1e}, not landed"),
                };
                let got = if landed { "lands" } else { "NEITHER" };
                (got.to_string(), what)
            }
        };
        println!("| {from:.2} -> {to:.2} | {got} | {what} |");
        let expected = match expected {
            Lands => "lands",
            Refused(code) => code,
        };
        if got != expected {
            wrong.push((from, to, got));
        }
    }
    assert!(wrong.is_empty(), "{wrong:?}");
}
