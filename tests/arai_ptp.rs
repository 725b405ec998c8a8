//! Arai & Tachi Fig. 8: the PTP move (0, 0) -> (pi/2, pi/3) on both plants.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::{PHI_COUNT, PSI_COUNT, final_error, number, on, run, scene};
use underarm::scene::Engine;
use underarm::scene::Scene;

#[test]
fn ptp_positions_within_1_06_s_and_two_counts_without_slip() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let r = run(&on(scene("ptp.toml"), engine));
        let t3 = number(&r.report, "positioning_time");
        let e_psi = final_error(&r.report, "psi");
        // The paper: 1.05 s on the hardware.
        assert!(t3 <= 1.06, "{engine:?}: positioning time {t3} s");
        // The brake sets joint 2's error when it bites; the feedback before it sees psi only
        // through the 24 000 P/R encoder: two counts.
        assert!(
            e_psi.abs() <= 2.0 * PSI_COUNT,
            "{engine:?}: psi error {e_psi}"
        );
        assert!(
            r.first_slip.is_none(),
            "{engine:?}: the brake slipped at {:?}",
            r.first_slip
        );
        // Measured on the arm: from some instant on both joints stay within one count of
        // their encoders (the default band) with the brake holding, by the plan's T3.
        let arrival = r.arrival.expect("arrives within one count");
        assert!(arrival <= t3 + 0.02, "{engine:?}: arrival {arrival} s");
        assert_eq!(r.aim.map(|a| a.band), Some([PHI_COUNT, PSI_COUNT]));
        // The plan never asks for more than the actuator gives (the applied torque is clipped,
        // so the commanded one is what shows a saturating plan).
        let peak_cmd = r
            .trace
            .samples
            .iter()
            .map(|s| s.tau_cmd.abs())
            .fold(0.0, f64::max);
        assert!(
            peak_cmd <= r.scene.actuator.torque_limit,
            "{engine:?}: {peak_cmd} N m commanded"
        );
    }
}

#[test]
fn plans_near_the_singular_configuration_are_refused() {
    let mut s = scene("ptp.toml");
    let Some(spec) = s
        .controller
        .settings_mut::<underarm::scene::controller::AraiPtpSpec>()
    else {
        panic!("ptp.toml is an arai_ptp scene");
    };
    spec.target.psi.0 = 2.25;
    let why = underarm::experiment::Experiment::new(&s)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        why.contains("M21") && why.contains("below the controllability margin"),
        "{why}"
    );
    let mut s = scene("ptp.toml");
    s.actuator.torque_limit = 15.0;
    let why = underarm::experiment::Experiment::new(&s)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        why.contains("over the actuator's limit of 15.000 N m by"),
        "{why}"
    );
}

#[test]
fn min_time_arrives_at_every_corner_of_the_lags_without_slip() {
    // Issue 11's limits (direct multiple shooting; control/src/arai/min_time.rs checks that the
    // planner's own limit matches them): 0.675 s at 19.3 N m, 0.625 s at 21.8 N m (underarm's
    // Fig. 8 peak), 0.971 s at 12 N m.
    for (bound, limit) in [(19.3, 0.675), (21.8, 0.625), (12.0, 0.971)] {
        for release_lag in [0.010, 0.020] {
            for engage_lag in [0.020, 0.050] {
                let mut s = scene("ptp_min_time.toml");
                s.timing.duration = 1.3;
                let b = s.brake.as_mut().expect("a brake");
                b.params.release_lag = release_lag;
                b.params.engage_lag = engage_lag;
                let Some(spec) = s
                    .controller
                    .settings_mut::<underarm::scene::controller::AraiPtpSpec>()
                else {
                    panic!("an arai_ptp scene");
                };
                spec.torque_bound = Some(bound);
                let r = run(&s);
                let at = format!("{bound} N m, lags {release_lag} / {engage_lag} s");
                let arrival = r.arrival.unwrap_or_else(|| panic!("{at}: never arrives"));
                // The plan: within the feedback's 3 % headroom and the rounding to periods.
                let plan = number(&r.report, "positioning_time");
                assert!(plan <= 1.05 * limit, "{at}: plan {plan} s");
                // Issues 11 and 24: arrival measured on the arm within 1.10 x the limit.
                // Measured: 1.02 x at 19.3 N m, 1.02-1.03 x at 21.8 N m (1.22-1.25 x at the
                // 10 ms release lag before period (i)'s arcs were held per period by their
                // mean), 1.05 x at 12 N m.
                assert!(arrival <= 1.10 * limit, "{at}: arrival {arrival} s");
                println!(
                    "{at}: plan {plan} s, arrival {arrival} s ({:.3} x)",
                    arrival / limit
                );
                assert!(r.first_slip.is_none(), "{at}: the brake slipped");
                assert!(r.peak_torque <= bound + 1e-9, "{at}: {} N m", r.peak_torque);
            }
        }
    }
}

#[test]
fn a_minimal_scene_plans_under_the_default_limits() {
    // Issue 14: the default actuator limit once made the paper's plan refuse itself.
    let text = "name = \"minimal\"\nduration = 2.0\n[brake]\ninitially = \"holding\"\n[controller]\n\
                kind = \"arai_ptp\"\ntarget = { phi = \"pi/2\", psi = \"pi/3\" }\n";
    for plan in ["", "plan = \"min_time\"\n"] {
        let s = Scene::parse(
            "minimal.toml",
            &format!("{text}{plan}"),
            std::path::Path::new("."),
        )
        .unwrap_or_else(|e| panic!("{e}"));
        let limit = s.actuator.torque_limit;
        let r = run(&s);
        assert!(r.arrival.is_some(), "{plan}: never arrives");
        assert!(
            r.peak_torque <= limit + 1e-9,
            "{plan}: {} N m",
            r.peak_torque
        );
    }
}

#[test]
fn a_tiny_tau_max_is_refused_cleanly() {
    // Issue 10's reproducer 05_ptp_tau_max_tiny.toml once panicked in the table.
    let text = "name = \"tiny\"\nduration = 3.0\n[brake]\ninitially = \"holding\"\n[actuator]\n\
                torque_limit = 25.0\n[controller]\nkind = \"arai_ptp\"\n\
                target = { phi = \"pi/2\", psi = \"pi/3\" }\ntau_max = 1e-100\n";
    let s = Scene::parse("tiny.toml", text, std::path::Path::new(".")).expect("parses");
    let why = underarm::experiment::Experiment::new(&s)
        .err()
        .expect("refused");
    assert!(why.to_string().contains("raise tau_max"), "{why}");
}

/// Runs `scene`'s controller, planned for its `[initial]` state, on a plant started at
/// `start` (as the robustness benchmark's `initial_state` family does).
fn run_from(scene: &Scene, start: underarm_control::ArmState) -> underarm::experiment::RunResult {
    let mut e = underarm::experiment::Experiment::new(scene).unwrap();
    e.set_state(start);
    let r = e.run();
    assert!(r.stopped.is_none(), "{:?}", r.stopped);
    r
}

#[test]
fn ptp_plans_from_the_measured_start() {
    use underarm_control::{ArmState, ReportValue};
    // The plan made for (0, 0) with the arm 0.01 or 0.03 rad off lost the move (0 % of the
    // robustness benchmark's initial-angle family at these levels): the first reading is a
    // count or more off the nominal start, and the move is planned from it.
    for name in ["ptp.toml", "ptp_min_time.toml"] {
        for (phi, psi) in [(0.01, -0.01), (-0.03, 0.03)] {
            let start = ArmState {
                phi,
                psi,
                ..ArmState::default()
            };
            let r = run_from(&scene(name), start);
            let arrival = r.arrival;
            assert!(
                arrival.is_some() && r.first_slip.is_none(),
                "{name} from ({phi}, {psi}): arrival {arrival:?}, slip {:?}",
                r.first_slip
            );
            let Some(ReportValue::Map(from)) = r.report.get("replanned_from") else {
                panic!("{name} from ({phi}, {psi}): not re-planned");
            };
            assert!((number(from, "phi") - phi).abs() <= PHI_COUNT);
            assert!((number(from, "psi") - psi).abs() <= PSI_COUNT);
        }
    }
    // From the nominal start the nominal plan is kept.
    let r = run(&scene("ptp.toml"));
    assert!(r.report.get("replanned_from").is_none());
    // A start whose move cannot be made is refused with the reason, the arm left where it is:
    // joint 2 at 2.25 rad starts where |M21| is under the controllability margin (M21 vanishes
    // at 2.30 rad).
    let start = ArmState {
        psi: 2.25,
        ..ArmState::default()
    };
    let r = run_from(&scene("ptp.toml"), start);
    match r.report.get("refused") {
        Some(ReportValue::Text(why)) => assert!(why.contains("controllability margin"), "{why}"),
        other => panic!("not refused: {other:?}"),
    }
    assert!(r.arrival.is_none() && r.first_slip.is_none());
    assert!(r.trace.samples.iter().all(|s| s.phase == "refused"));
    let end = r.final_state;
    assert!(
        end.phi.abs() < 1e-9 && (end.psi - 2.25).abs() < 1e-9,
        "{end:?}"
    );
}
