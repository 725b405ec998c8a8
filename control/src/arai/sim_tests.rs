//! The controllers on the test plant: the paper's experiments in miniature. The integration
//! tests in `tests/` repeat them on the real plants.

use super::testsim::{Gear, Sim};
use super::*;
use crate::interface::{Controller, ReportValue};
use crate::model::{ArmParams, ArmState};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_3, TAU};

const PSI_COUNT: f64 = TAU / 24_000.0;

fn number(r: &crate::interface::Report, key: &str) -> f64 {
    match r.get(key) {
        Some(ReportValue::Number(x)) => *x,
        other => panic!("{key}: {other:?}"),
    }
}

fn psi_error(r: &crate::interface::Report) -> f64 {
    match r.get("final_error") {
        Some(ReportValue::Map(m)) => number(m, "psi"),
        other => panic!("final_error: {other:?}"),
    }
}

#[test]
fn ptp_reaches_pi_3_within_two_counts() {
    let sim = Sim::table1();
    let m = ArmParams::arai_table1().model();
    let r = PtpRequest {
        phi0: 0.0,
        psi0: 0.0,
        phi_end: FRAC_PI_2,
        psi_end: FRAC_PI_3,
        tau_max: 12.0,
        dt: sim.dt,
        torque_limit: None,
        holding_torque: Some(sim.holding),
    };
    let p = plan(&m, &r).unwrap();
    let t3 = p.positioning_time();
    let mut c = PtpController::new(
        m,
        p,
        Law::A8,
        GainSchedule::Scheduled { pole: 41.5 },
        41.5,
        [1e-4; 2],
    );
    let run = sim.run(&mut c, ArmState::default(), true, 1500);
    let rep = c.report(&run.truth, sim.dt);
    assert!(t3 <= 1.06 && number(&rep, "positioning_time") == t3);
    assert!(!run.slipped);
    // The brake holds joint 2 from T2 on: its error is set when the brake bites, within the
    // 24 000 P/R encoder's two counts.
    assert!(
        psi_error(&rep).abs() <= 2.0 * PSI_COUNT,
        "{}",
        psi_error(&rep)
    );
    let at_t3 = run.truth[(t3 / sim.dt).round() as usize];
    assert!((at_t3.phi - FRAC_PI_2).abs() < 2e-3, "{at_t3:?}");
}

#[test]
fn tracking_of_fig_7_stays_within_1e_3() {
    let sim = Sim::table1();
    let m = ArmParams::arai_table1().model();
    let tr = PsiTrajectory {
        psi0: 0.0,
        psi_end: 1.0,
        motion: 0.5 - trajectory::RELEASE_WINDOW - trajectory::ENGAGE_WINDOW,
    };
    let mut c = TrackController::new(
        m,
        Law::A8,
        GainSchedule::Scheduled { pole: 41.5 },
        sim.dt,
        &ArmState::default(),
        tr,
    );
    let run = sim.run(&mut c, ArmState::default(), false, 800);
    let rep = c.report(&run.truth, sim.dt);
    let worst = number(&rep, "max_tracking_error");
    assert!(worst < 1e-3, "{worst}");
}

#[test]
fn with_a_compliant_gear_a5_oscillates_and_a8_settles() {
    // A compliant gear (stiffness 1e4 N m/rad, damping 3 N m s/rad, rotor 0.025 kg m^2) with
    // the joint-1 encoder on link 1, torque limit lifted: A(5)'s differentiated psi counts ring
    // the gear, A(8) does not. The tail's ringing (peak-to-peak about its trend line) of psi,
    // in encoder counts. (The Fig. 6 scenes read joint 1 on the motor instead: docs/arai.md.)
    let mut sim = Sim::table1();
    sim.gear = Some(Gear {
        stiffness: 1e4,
        damping: 3.0,
        rotor_inertia: 0.025,
    });
    let m = ArmParams::arai_table1().model();
    let tail = |law| {
        let cfg = StepConfig {
            law,
            schedule: GainSchedule::Scheduled { pole: 34.2 },
            kp_factor: 1.0,
            psi_step: 0.5,
            t_step: 0.0,
        };
        let mut c = StepController::new(m, cfg, sim.dt, &ArmState::default());
        let run = sim.run(&mut c, ArmState::default(), false, 3000);
        number(&c.report(&run.truth, sim.dt), "psi_ringing_tail") / PSI_COUNT
    };
    let (a5, a8) = (tail(Law::A5), tail(Law::A8));
    assert!(a5 >= 1.5 && a8 <= 0.5, "A(5) {a5} counts, A(8) {a8} counts");
}

#[test]
fn without_the_gear_a5_does_not_oscillate() {
    // SPEC §6: a rigid model with quantized encoders shows torque chatter but no oscillation.
    let sim = Sim::table1();
    let m = ArmParams::arai_table1().model();
    let cfg = StepConfig {
        law: Law::A5,
        schedule: GainSchedule::Scheduled { pole: 34.2 },
        kp_factor: 1.0,
        psi_step: 0.5,
        t_step: 0.0,
    };
    let mut c = StepController::new(m, cfg, sim.dt, &ArmState::default());
    let run = sim.run(&mut c, ArmState::default(), false, 3000);
    let pp = number(&c.report(&run.truth, sim.dt), "psi_peak_to_peak_tail") / PSI_COUNT;
    assert!(pp <= 0.5, "{pp} counts");
}
