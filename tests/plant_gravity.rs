//! The arm in a vertical plane on both plants: a frictionless free swing keeps its energy, and
//! the Rapier multibody follows the analytic plant.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Plant, PlantConfig, PlantInput};
use underarm_control::{ArmParams, ArmState, Friction, Gravity};

const T: f64 = 1e-3;

/// Arai's Table I arm without friction, hanging in Earth's gravity (down `-pi/2`), released
/// from link 1 horizontal and link 2 at `psi = 0.3`, at rest.
fn swing(substeps: usize, solver_iterations: usize) -> PlantConfig {
    let mut arm = ArmParams::arai_table1();
    arm.joint1 = Friction::default();
    arm.gravity = Gravity {
        g: 9.81,
        ..Gravity::default()
    };
    PlantConfig {
        arm,
        holding_torque: 0.0,
        brake_joint: 1,
        initial: ArmState {
            psi: 0.3,
            ..Default::default()
        },
        control_period: T,
        substeps,
        solver_iterations,
        gear: None,
        joint2_rotor_inertia: 0.0,
    }
}

fn run(plant: &mut dyn Plant, steps: usize) -> Vec<ArmState> {
    let mut h = vec![plant.state()];
    for _ in 0..steps {
        plant.step(&PlantInput::default());
        h.push(plant.state());
    }
    h
}

/// The largest total-energy departure from the start over `h`, J.
fn energy_drift(cfg: &PlantConfig, h: &[ArmState]) -> f64 {
    let model = cfg.arm.model();
    let e0 = model.energy(&cfg.initial);
    h.iter()
        .map(|s| (model.energy(s) - e0).abs())
        .fold(0.0, f64::max)
}

/// The largest `|phi|`, `|psi|` difference between two histories, rad.
fn max_difference(a: &[ArmState], b: &[ArmState]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a.phi - b.phi).abs().max((a.psi - b.psi).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_frictionless_free_swing_keeps_its_energy_on_both_plants() {
    // 10 s of swinging with 0.435 J above the hanging rest. RK4 at 1 ms: measured 6.5e-10 J
    // (its error is fifth order per step); Rapier's semi-implicit Euler at 1 ms with 4 solver
    // iterations strays to first order: measured up to 9.3e-3 J (2 % of it) in 10 s.
    let cfg = swing(1, 4);
    let model = cfg.arm.model();
    assert!((model.energy(&cfg.initial) - 0.43486).abs() < 1e-5);
    let analytic = energy_drift(&cfg, &run(&mut AnalyticPlant::new(&cfg), 10_000));
    assert!(analytic < 1e-8, "analytic: {analytic:e} J in 10 s");
    let rapier = energy_drift(&cfg, &run(&mut RapierPlant::new(&cfg), 10_000));
    assert!(
        rapier > 1e-3 && rapier < 1.5e-2,
        "rapier: {rapier:e} J in 10 s"
    );
    // A quarter of the step, a quarter of the loss (first order).
    let finer = swing(4, 4);
    let rapier4 = energy_drift(&finer, &run(&mut RapierPlant::new(&finer), 10_000));
    assert!(
        (rapier4 / rapier - 0.25).abs() < 0.03,
        "rapier at 4 substeps: {rapier4:e} J vs {rapier:e} J"
    );
}

#[test]
fn the_rapier_swing_follows_the_analytic_one_to_first_order() {
    // 2 s of the same swing: at the default 1 x 4 Rapier strays 3.4e-3 rad (measured); the
    // error is first order in the physics step (substeps x solver iterations act alike), and
    // 64 x 4 reaches 5.4e-5 rad, under 1e-4.
    let cfg = swing(1, 4);
    let analytic = run(&mut AnalyticPlant::new(&cfg), 2000);
    let error = |substeps, iterations| {
        let c = swing(substeps, iterations);
        max_difference(&analytic, &run(&mut RapierPlant::new(&c), 2000))
    };
    let default = error(1, 4);
    assert!(default > 2e-3 && default < 5e-3, "1 x 4: {default:e} rad");
    let finer = error(4, 4);
    assert!(
        (finer / default - 0.25).abs() < 0.01,
        "4 x 4: {finer:e} rad vs 1 x 4: {default:e}"
    );
    let fine = error(64, 4);
    assert!(fine < 1e-4, "64 x 4: {fine:e} rad");
}

#[test]
fn zero_gravity_pulls_nowhere() {
    // `g = 0` in any direction is the horizontal arm, bit for bit.
    let cfg = swing(1, 4);
    let flat = |down| PlantConfig {
        arm: ArmParams {
            gravity: Gravity { g: 0.0, down },
            ..cfg.arm
        },
        initial: ArmState {
            phi_dot: 1.0,
            ..cfg.initial
        },
        ..cfg
    };
    let (a, b) = (flat(-std::f64::consts::FRAC_PI_2), flat(0.7));
    assert_eq!(
        run(&mut AnalyticPlant::new(&a), 500),
        run(&mut AnalyticPlant::new(&b), 500)
    );
    assert_eq!(
        run(&mut RapierPlant::new(&a), 500),
        run(&mut RapierPlant::new(&b), 500)
    );
    let s = run(&mut AnalyticPlant::new(&a), 500);
    assert!(s.last().unwrap().phi > 0.4, "it turned freely");
}
