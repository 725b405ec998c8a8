//! Hong Figs. 7, 8 and his potentiometers: a free joint steered by Pattern #1 on the Rapier
//! plant (this is about the plant's response to the vibration), and its landing at rest: the
//! arm must stay put for the 10 s after the vibration stops.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;

/// Runs the scene at `path` and checks that its free joint landed and stayed at rest ([`HOLD`]).
pub fn landed_at_rest(path: &str) -> RunResult {
    let r = run(path);
    let (psi, v, hold) = (
        number(&r, &["final_error", "psi"]),
        number(&r, &["landing_velocity"]),
        number(&r, &["hold_error"]),
    );
    println!(
        "{path}: psi error {psi:.2e} rad, phi error {:.2e}, landing rate {v:.2e} rad/s, \
         {hold:.2e} rad off over the {} s after, {:.2} s",
        number(&r, &["final_error", "phi"]),
        number(&r, &["hold_time"]),
        number(&r, &["time_to_target"])
    );
    assert!(flag(&r, &["landed"]), "{path} did not land at rest");
    assert!(psi.abs() <= 1e-4 && v.abs() <= 9e-5, "{path}");
    assert!(
        number(&r, &["hold_time"]) >= 10.0,
        "{path}: the run ends too soon"
    );
    assert!(hold <= HOLD, "{path}: drifts {hold} rad");
    let bound = free_hold_bound(&r);
    println!("{path}: hold {hold:.2e} rad against {bound:.2e} from the stop state");
    assert!(
        hold <= bound,
        "{path}: {hold} rad off, the stop says {bound}"
    );
    // the same read off the trace: the true angle over the 10 s after the phase turns to `hold`
    let (worst, after) = held_on_trace(&r, number(&r, &["landing_angle"]), 10.0);
    assert!(after >= 10.0, "{path}: {after} s after the stop");
    assert!(worst <= HOLD, "{path}: {worst} rad off on the trace");
    r
}

#[test]
fn pattern1_lands_at_rest_at_pi_over_4_fig7() {
    let r = landed_at_rest("scenes/hong/pattern1.toml");
    assert_eq!(text(&r, &["pattern"]), "#1");
    // joint 1 is held on its encoder: within one count (2 pi / 200 000 = 3.1e-5 rad; measured
    // 1.2e-5)
    assert!(number(&r, &["final_error", "phi"]).abs() < std::f64::consts::TAU / 200_000.0);
}

/// Moves of our own over a well (#1) and into the neighbouring quarter (#2').
#[test]
fn free_joint_moves_stay_put_for_10_s() {
    for (path, pattern) in [
        ("scenes/hong/free_0p2_1p0.toml", "#1"),
        ("scenes/hong/free_0p3_2p6.toml", "#2'"),
    ] {
        let r = landed_at_rest(path);
        assert_eq!(text(&r, &["pattern"]), pattern, "{path}");
    }
}

#[test]
fn free_from_0p4_lands_at_rest_fig8() {
    let r = landed_at_rest("scenes/hong/free_0p4.toml");
    assert_eq!(text(&r, &["pattern"]), "#1");
}

/// Hong's 10 Hz filtered potentiometers: the filter delays and shrinks the ripple in the
/// readings and lags the joint-1 feedback. Read as they come, the run does not land. Undone by
/// a controller that knows the filter, joint 2 reaches the target, but the potentiometers'
/// 1e-4 rad of noise, amplified 16 times by the undoing, leaves the fitted state too coarse for
/// the landing's bands: it came to rest 1.5e-4 rad off, at 3.0e-5 rad/s (measured; 1.4e-4 rad/s
/// before the one-step shots); with the landing's second stage 1.7e-5 rad off, joint 1 8.4e-5 rad
/// off its set point, which moves joint 2 at 4.0e-4 rad/s as it settles, 3.0e-4 rad off over 10 s.
/// The angle's bound sits at twice the first; the rest is the hold of every free landing.
#[test]
fn potentiometer_filter_costs_fig8_its_landing() {
    let r = run("scenes/hong/potentiometer.toml");
    let psi = number(&r, &["final_error", "psi"]);
    println!(
        "10 Hz low-pass, read as is: landed {}, psi error {psi:.3e}",
        flag(&r, &["landed"])
    );
    assert!(!flag(&r, &["landed"]), "the filter cost nothing?");
    let r = run("scenes/hong/potentiometer_unfiltered.toml");
    let (psi, v) = (
        number(&r, &["final_error", "psi"]),
        number(&r, &["landing_velocity"]),
    );
    let (hold, phi) = (
        number(&r, &["hold_error"]),
        number(&r, &["final_error", "phi"]),
    );
    println!(
        "undone: psi error {psi:.2e} rad, rate {v:.2e} rad/s, joint 1 {phi:.2e} rad off, \
         {hold:.2e} rad off over the 10 s after"
    );
    assert!(psi.abs() < 3e-4, "{psi}");
    // Joint 1's return from its error at the stop moves joint 2 by up to `(1 + d cos psi)`
    // times that (Hong eq. 21b) within the 0.1 s `landing_velocity` is read over (up to
    // 1.4e-3 rad/s here), so the rate there is not joint 2's own: what a user checks is the
    // hold, at rest as for every free landing (the HOLD of 1e-3 rad over 10 s).
    assert!(
        hold <= HOLD,
        "{hold} rad off over the 10 s after, rate {v}, joint 1 {phi} off"
    );
}

/// What model error does to the open loop: the plant's `d` is 1.1, the controller's 1. The
/// amplitudes are planned for the wrong coupling and the fitted rates are read against the
/// wrong curvature: no round ends at rest on the target.
#[test]
fn model_mismatch_misses_open_loop() {
    let r = run("scenes/hong/model_mismatch.toml");
    println!(
        "model mismatch: landed {}, psi {:.2e}, rounds {}",
        flag(&r, &["landed"]),
        number(&r, &["final_error", "psi"]),
        number(&r, &["rounds"])
    );
    assert!(!flag(&r, &["landed"]));
}

/// A target 0.27 rad short of the centre, 0.5 -> 1.3 by #1: from the turn on the far side
/// (2.32 rad), `alpha3 = 1.3` would bring joint 2 back over the centre at 0.63 rad/s, where
/// stopping at 1.3 takes under 0.32 with `alpha_max`; the turn-back amplitude is capped by
/// eq. 33 (`reachable` in control/src/hong/machine.rs) and it lands in one pass, at rest, on the
/// analytic plant and on Rapier at the scene's 8 solver iterations. At Rapier's default 4 it
/// does not (joint 2 keeps 2.9e-4 rad/s after the stop: the scene's comment).
#[test]
fn a_target_near_the_centre_lands_in_one_pass() {
    let path = "scenes/hong/free_0p5_1p3.toml";
    let r = landed_at_rest(path);
    assert_eq!(text(&r, &["pattern"]), "#1");
    assert_eq!(number(&r, &["rounds"]), 0.0, "{path}: went round again");
    let mut scene = load(path);
    scene
        .apply(&[underarm::scene::Override::text("plant.engine", "analytic")])
        .expect("engine is a key");
    let r = run_scene(&scene, path);
    let (psi, v) = (
        number(&r, &["final_error", "psi"]),
        number(&r, &["landing_velocity"]),
    );
    println!("{path} (analytic): psi error {psi:.2e} rad, rate {v:.2e} rad/s");
    assert_eq!(number(&r, &["rounds"]), 0.0, "{path}: went round again");
    assert!(flag(&r, &["landed"]), "{path} did not land at rest");
    let (worst, after) = held_on_trace(&r, 1.3, 10.0);
    println!("{path} (analytic): {worst:.2e} rad off over the {after:.1} s after");
    assert!(after >= 10.0 && worst <= HOLD, "{path}: {worst} rad off");
}

#[test]
fn a_run_that_never_lands_writes_time_to_target_as_null() {
    // Issue 25, reproducer 09c: docs/hong.md says null; summary.json said "NaN". Fig. 7's run
    // cut to 8 s ends vibrating (it lands at 10.5 s; cut under its first pass, 6.3 s, `check`
    // refuses it: `slow_turn_back`).
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/hong/pattern1.toml");
    let mut scene = underarm::scene::Scene::load(&path).unwrap();
    scene.timing.duration = 8.0;
    scene.plant.engine = underarm::scene::Engine::Analytic;
    let r = underarm::experiment::Experiment::new(&scene).unwrap().run();
    let summary = underarm::output::summary(&r);
    assert_eq!(summary["landed"], serde_json::json!(false), "{summary}");
    assert_eq!(
        summary["time_to_target"],
        serde_json::Value::Null,
        "{summary}"
    );
}

/// What the Rapier plant does that the controller's model does not, at its default 4 solver
/// iterations (substeps of `h = 0.25` ms), measured at the same joint-1 torque against the
/// analytic plant, both put in the state the Rapier run of 0.5 -> 1.3 had at the start of each
/// `omega2` period of its landing (joint 1 at rest there) and driven through the period by the
/// torque that run applied:
/// - both joints' angles lead by `(h/2)` times their rate change since the period's start, to
///   5e-6 rad where the lead at `theta1'`'s peak is 1.8e-4 rad: Rapier's semi-implicit substeps
///   put the angles half a substep ahead of the rates. It is one time shift of both readings, so the boundary
///   fit (which sees joint 1 and joint 2 through it alike) is blind to it: removed from both
///   readings, or from joint 1's alone, the landing's rate after the stop moved from 2.9e-4 to
///   2.6-2.7e-4 rad/s (measured with a one-off build).
/// - joint 2's momentum `theta2' + (1 + d cos theta2) theta1'` gains 1.3e-5-1.8e-5 rad/s a
///   period more than the model's at `alpha` 1.44-1.61 (2.1e-4 rad/s^2, whatever `theta2`
///   between 1.30 and 1.47, where the drive itself changes threefold): over the landing's 17
///   periods 2.4e-4 rad/s, against which the fit, shooting the model, ended 3.3e-4 rad/s off at
///   the stop, and joint 2 kept 2.9e-4 rad/s after it, before the landing came in two stages.
/// - the excess goes with `alpha^2`: in the landing's second stage (`alpha` under 0.2, the fit's
///   window started afresh) it is under 1e-6 rad/s a period, which is why that stage lands.
#[test]
fn rapier_at_4_iterations_leads_by_half_a_substep_and_drives_joint_2_harder() {
    use underarm::plant::{Plant, PlantInput, analytic::AnalyticPlant, rapier::RapierPlant};
    use underarm_control::ArmState;
    let path = "scenes/hong/free_0p5_1p3.toml";
    let mut scene = load(path);
    scene.plant.solver_iterations = 4;
    let r = run_scene(&scene, path);
    let cfg = scene.plant_config();
    let h = cfg.control_period / cfg.solver_iterations as f64;
    let s = &r.trace.samples;
    let channel = |name: &str| r.trace.channel(name).expect("a Hong channel");
    let (boundary, alpha, omega) = (channel("boundary"), channel("alpha"), channel("omega"));
    let starts: Vec<usize> = (0..s.len() - 1)
        .filter(|&k| boundary[k] == 1.0 && omega[k + 1] > 90.0)
        .collect();
    let p = |x: &ArmState| x.psi_dot + (1.0 + x.psi.cos()) * x.phi_dot;
    let (mut rapier, mut analytic) = (RapierPlant::new(&cfg), AnalyticPlant::new(&cfg));
    let (mut excess, mut periods, mut small) = (0.0, 0, 0);
    for w in starts.windows(2) {
        let start = s[w[0]].truth;
        rapier.set_state(start);
        analytic.set_state(start);
        let (mut worst, mut peak): (f64, f64) = (0.0, 0.0);
        for sample in &s[w[0]..w[1]] {
            let input = PlantInput {
                torque: sample.tau,
                ..Default::default()
            };
            rapier.step(&input);
            analytic.step(&input);
            let (x, y) = (rapier.state(), analytic.state());
            let lead = [
                0.5 * h * (y.phi_dot - start.phi_dot),
                0.5 * h * (y.psi_dot - start.psi_dot),
            ];
            worst = worst
                .max((x.phi - y.phi - lead[0]).abs())
                .max((x.psi - y.psi - lead[1]).abs());
            peak = peak.max(lead[0].abs());
        }
        let alpha = alpha[w[0] + 1];
        let gained = p(&rapier.state()) - p(&analytic.state());
        println!(
            "t {:.3} alpha {alpha:.3} psi {:.4}: angles off the lead by {worst:.1e} rad (lead \
             {peak:.1e}), momentum {gained:+.2e} rad/s",
            r.trace.time(w[0]),
            start.psi
        );
        if alpha < 0.2 {
            // the landing's second stage: the excess goes with `alpha^2`, under 1e-6 rad/s a
            // period (measured: -7.8e-7 at 0.14, the first of them)
            assert!(gained.abs() < 1e-6, "{gained} at {alpha}");
            small += 1;
        }
        if alpha > 1.4 {
            // the lead's residue: 3.6e-6-5.0e-6 rad, a fiftieth of a joint-2 count
            assert!(worst < 6e-6, "{worst} against {peak}");
            // the lead at `theta1'`'s peak, `alpha`
            assert!((peak / (0.5 * h * alpha) - 1.0).abs() < 0.03, "{peak}");
            assert!((1.2e-5..2.0e-5).contains(&gained), "{gained}");
            excess += gained;
            periods += 1;
        }
    }
    println!("{periods} periods at alpha > 1.4: {excess:.2e} rad/s");
    assert!(periods >= 15 && excess > 2e-4, "{periods}: {excess}");
    assert!(small >= 10, "{small} periods under alpha 0.2");
}
