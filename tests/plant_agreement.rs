//! The Rapier multibody against the analytic reference: same arm, same zero-order-hold torque,
//! 1 ms control period.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::f64::consts::TAU;
use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Plant, PlantConfig, PlantInput, SLIDING_SPEED};
use underarm_control::{ArmParams, ArmState, Friction};

const T: f64 = 1e-3;

fn config(joint2: Friction, substeps: usize) -> PlantConfig {
    let mut arm = ArmParams::arai_table1();
    arm.joint1 = Friction::default();
    arm.joint2 = joint2;
    PlantConfig {
        arm,
        holding_torque: 12.0,
        brake_joint: 1,
        initial: ArmState {
            psi: 0.3,
            ..Default::default()
        },
        control_period: T,
        substeps,
        solver_iterations: 4,
        gear: None,
        joint2_rotor_inertia: 0.0,
    }
}

/// Runs both plants under `input(t)` and returns their joint-2 histories.
fn run_both(
    cfg: &PlantConfig,
    steps: usize,
    input: impl Fn(f64) -> PlantInput,
) -> (Vec<ArmState>, Vec<ArmState>) {
    let mut a = AnalyticPlant::new(cfg);
    let mut r = RapierPlant::new(cfg);
    let (mut ha, mut hr) = (vec![a.state()], vec![r.state()]);
    for k in 0..steps {
        let u = input(k as f64 * T);
        a.step(&u);
        r.step(&u);
        ha.push(a.state());
        hr.push(r.state());
    }
    (ha, hr)
}

fn sine(t: f64) -> PlantInput {
    PlantInput {
        torque: 0.5 * (TAU * 1.5 * t).sin(),
        brake_engaged: false,
        ..Default::default()
    }
}

fn max_psi_error(a: &[ArmState], r: &[ArmState]) -> f64 {
    a.iter()
        .zip(r)
        .map(|(a, r)| (a.psi - r.psi).abs())
        .fold(0.0, f64::max)
}

#[test]
fn free_joint_follows_the_analytic_arm() {
    // Rapier's multibody integrator is first order; at 1 ms with four solver iterations it was
    // measured at about 1e-4 rad here; the bound is 3e-4 rad.
    let (a, r) = run_both(&config(Friction::default(), 1), 3000, sine);
    let e1 = max_psi_error(&a, &r);
    assert!(e1 <= 3e-4, "max |psi error| {e1:.3e} rad");
    // And the error is the integrator's: a first-order method quarters it at a quarter step.
    let (a4, r4) = run_both(&config(Friction::default(), 4), 3000, sine);
    let e4 = max_psi_error(&a4, &r4);
    let ratio = e1 / e4;
    assert!(
        (3.0..5.0).contains(&ratio),
        "error ratio for h/4: {ratio:.2} ({e1:.3e} / {e4:.3e})"
    );
}

/// Joint-2 motion events: breakaway from rest, sticking, reversal, at the sample where each is
/// seen. A joint counts as at rest below `SLIDING_SPEED`, for both plants alike; a rest shorter
/// than `MIN_REST` samples is a reversal through zero, not a stick.
#[derive(Debug, PartialEq, Clone, Copy)]
enum Event {
    Breakaway,
    Stick,
    Reversal,
}

const MIN_REST: usize = 5;

fn events(h: &[ArmState]) -> Vec<(Event, usize)> {
    let class: Vec<i8> = h
        .iter()
        .map(|s| {
            if s.psi_dot.abs() < SLIDING_SPEED {
                0
            } else {
                s.psi_dot.signum() as i8
            }
        })
        .collect();
    let mut out = Vec::new();
    let mut last_sign = 0i8;
    let mut rest_start = Some(0usize);
    for (k, &c) in class.iter().enumerate() {
        match (c, rest_start) {
            (0, None) => rest_start = Some(k),
            (0, Some(start)) if k - start == MIN_REST && last_sign != 0 => {
                out.push((Event::Stick, start))
            }
            (0, Some(_)) => {}
            (s, Some(start)) => {
                let long = k - start >= MIN_REST;
                if long || last_sign == 0 {
                    out.push((Event::Breakaway, k));
                } else if s != last_sign {
                    out.push((Event::Reversal, k));
                }
                rest_start = None;
                last_sign = s;
            }
            (s, None) => {
                if s != last_sign {
                    out.push((Event::Reversal, k));
                }
                last_sign = s;
            }
        }
    }
    out
}

#[test]
fn passive_joint_sticks_and_slips_when_the_analytic_arm_does() {
    let cfg = config(
        Friction {
            viscous: 0.05,
            coulomb: 0.02,
        },
        1,
    );
    let (a, r) = run_both(&cfg, 3000, sine);
    let (ea, er) = (events(&a), events(&r));
    assert!(ea.len() >= 3, "the experiment shows stick/slip: {ea:?}");
    let kinds = |e: &[(Event, usize)]| e.iter().map(|e| e.0).collect::<Vec<_>>();
    assert_eq!(kinds(&ea), kinds(&er), "analytic {ea:?}, rapier {er:?}");
    // Each plant sees an event at the first sample past it: two samples apart at most.
    for (x, y) in ea.iter().zip(&er) {
        assert!(x.1.abs_diff(y.1) <= 2, "analytic {ea:?}, rapier {er:?}");
    }
    assert!(max_psi_error(&a, &r) <= 3e-4);
}

#[test]
fn brake_holds_slips_and_releases() {
    let mut arm_cfg = config(Friction::default(), 1);
    arm_cfg.arm = ArmParams::arai_table1();
    let bang_bang = |engaged_until: f64| {
        move |t: f64| PlantInput {
            torque: if (TAU * 2.0 * t).sin() >= 0.0 {
                40.0
            } else {
                -40.0
            },
            brake_engaged: t < engaged_until,
            ..Default::default()
        }
    };
    // Holding: the brake must transmit |M21 phi'' + D211 phi'^2|, at most about 5 N m here.
    let (a, r) = run_both(&arm_cfg, 1000, bang_bang(f64::INFINITY));
    for h in [&a, &r] {
        let drift = h.iter().map(|s| (s.psi - 0.3).abs()).fold(0.0, f64::max);
        assert!(
            drift < 1e-6,
            "joint 2 drifted {drift:.3e} rad under a holding brake"
        );
    }
    // Slipping: a 2 N m brake cannot hold it; both plants slide the same way.
    let mut weak = arm_cfg;
    weak.holding_torque = 2.0;
    let (a, r) = run_both(&weak, 1000, bang_bang(f64::INFINITY));
    let moved = |h: &[ArmState]| h.iter().map(|s| (s.psi - 0.3).abs()).fold(0.0, f64::max);
    assert!(
        moved(&a) > 0.01 && moved(&r) > 0.01,
        "a weak brake slips: {} {}",
        moved(&a),
        moved(&r)
    );
    assert!(
        max_psi_error(&a, &r) < 0.02 * moved(&a),
        "slip agrees: {}",
        max_psi_error(&a, &r)
    );
    // Releasing at 0.5 s, with link 1 turning fast: joint 2 then swings freely as the analytic
    // arm does. A stale inertia or velocity would leave an error that does not shrink with the
    // step; the integrator's own error is first order, a quarter at a quarter step.
    let (a, r) = run_both(&arm_cfg, 1000, bang_bang(0.5));
    assert!((a[499].psi - 0.3).abs() < 1e-6 && (r[499].psi - 0.3).abs() < 1e-6);
    let swing = (a[1000].psi - 0.3).abs();
    assert!(swing > 0.05, "joint 2 swings once released: {swing}");
    let e1 = max_psi_error(&a, &r);
    let mut fine = arm_cfg;
    fine.substeps = 4;
    let (a4, r4) = run_both(&fine, 1000, bang_bang(0.5));
    let e4 = max_psi_error(&a4, &r4);
    assert!(
        e1 < 0.02 * swing,
        "released swing error {e1:.3e} of {swing:.3}"
    );
    assert!(
        (3.0..5.0).contains(&(e1 / e4)),
        "error ratio for h/4: {e1:.3e} / {e4:.3e}"
    );
}

#[test]
fn a_disturbance_on_both_joints_moves_both_plants_alike() {
    // The viewer's mouse pull enters as joint torques: couples on the links in Rapier, the
    // generalized forces in the equations. Both joints driven from outside, no motor torque.
    let pull = |t: f64| PlantInput {
        disturbance: [0.3 * (TAU * t).sin(), -0.2 * (TAU * 1.5 * t).cos()],
        ..Default::default()
    };
    let (a, r) = run_both(&config(Friction::default(), 1), 2000, pull);
    let moved = a.last().unwrap().psi - a[0].psi;
    assert!(moved.abs() > 0.05, "joint 2 moved {moved} rad");
    // The same first-order bound as for the motor's sine.
    let e = max_psi_error(&a, &r);
    assert!(e <= 3e-4, "max |psi error| {e:.3e} rad");
    let e_phi = a
        .iter()
        .zip(&r)
        .map(|(a, r)| (a.phi - r.phi).abs())
        .fold(0.0, f64::max);
    assert!(e_phi <= 3e-4, "max |phi error| {e_phi:.3e} rad");
}
