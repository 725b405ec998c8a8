//! The plants' physics against SPEC §2: energy conservation and the mass matrix.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Plant, PlantConfig, PlantInput};
use underarm_control::{ArmParams, ArmState, Friction};

fn frictionless(initial: ArmState, substeps: usize) -> PlantConfig {
    let mut arm = ArmParams::arai_table1();
    arm.joint1 = Friction::default();
    PlantConfig {
        arm,
        holding_torque: 0.0,
        brake_joint: 1,
        initial,
        control_period: 1e-3,
        substeps,
        solver_iterations: 4,
        gear: None,
        joint2_rotor_inertia: 0.0,
    }
}

#[test]
fn analytic_free_arm_conserves_energy() {
    // RK4's energy error at 1 ms on this motion (rates of a few rad/s) is about (w h)^4 per unit
    // time, well under 1e-9 over 10 s.
    let cfg = frictionless(
        ArmState {
            phi: 0.0,
            psi: 0.3,
            phi_dot: 1.0,
            psi_dot: -2.0,
        },
        1,
    );
    let model = cfg.arm.model();
    let mut p = AnalyticPlant::new(&cfg);
    let e0 = model.kinetic_energy(&p.state());
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        p.step(&PlantInput::default());
        worst = worst.max((model.kinetic_energy(&p.state()) - e0).abs() / e0);
    }
    assert!(worst < 1e-9, "relative energy error {worst:.3e}");
    assert!((p.state().psi - 0.3).abs() > 1.0, "the arm moved");
}

/// SPEC §2 for the Table I arm, with `j_m` of reflected rotor inertia added at joint 1.
fn spec_mass_matrix(psi: f64, j_m: f64) -> [[f64; 2]; 2] {
    let m12 = 0.030 + 0.045 * psi.cos();
    [[0.61 + j_m + 0.090 * psi.cos(), m12], [m12, 0.030]]
}

#[test]
fn both_plants_have_the_spec_mass_matrix() {
    // From rest the bias terms vanish, so one step's velocity change is h M^-1 tau exactly for
    // Rapier's (semi-implicit Euler) integrator and to O(h^2) for RK4.
    for (psi, j_m) in [
        (0.0, 0.0),
        (0.5, 0.0),
        (1.2, 0.0),
        (2.0, 0.0),
        (-1.0, 0.0),
        (0.7, 0.25),
    ] {
        for tau in [1.0, -3.0] {
            let m = spec_mass_matrix(psi, j_m);
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            let expect = [m[1][1] * tau / det, -m[1][0] * tau / det];
            let mut cfg = frictionless(
                ArmState {
                    psi,
                    ..Default::default()
                },
                1,
            );
            cfg.arm.rotor_inertia = j_m;
            let h = cfg.control_period;
            let plants: [Box<dyn Plant>; 2] = [
                Box::new(AnalyticPlant::new(&cfg)),
                Box::new(RapierPlant::new(&cfg)),
            ];
            for (name, mut p) in ["analytic", "rapier"].into_iter().zip(plants) {
                p.step(&PlantInput {
                    torque: tau,
                    brake_engaged: false,
                    ..Default::default()
                });
                let s = p.state();
                let acc = [s.phi_dot / h, s.psi_dot / h];
                for i in 0..2 {
                    let rel = (acc[i] - expect[i]).abs() / expect[i].abs();
                    assert!(
                        rel < 1e-5,
                        "{name}, psi {psi}, j_m {j_m}: acceleration {i} {} vs {}",
                        acc[i],
                        expect[i]
                    );
                }
            }
        }
    }
}

#[test]
fn analytic_coulomb_joint_sticks_below_its_level_and_slides_above() {
    let mut cfg = frictionless(ArmState::default(), 1);
    cfg.arm.joint1 = Friction {
        viscous: 0.0,
        coulomb: 4.3,
    };
    cfg.holding_torque = 12.0;
    let mut below = AnalyticPlant::new(&cfg);
    for _ in 0..500 {
        below.step(&PlantInput {
            torque: 4.2,
            brake_engaged: true,
            ..Default::default()
        });
    }
    assert_eq!(
        below.state(),
        cfg.initial,
        "4.2 N m cannot break 4.3 N m of friction"
    );
    let mut above = AnalyticPlant::new(&cfg);
    for _ in 0..500 {
        above.step(&PlantInput {
            torque: 5.3,
            brake_engaged: true,
            ..Default::default()
        });
    }
    // Locked by the brake, the arm is one body of inertia M11(0) = 0.70 driven by 1 N m net.
    let expect = 0.5 * (1.0 / 0.70) * 0.5f64.powi(2);
    assert!(
        (above.state().phi - expect).abs() < 1e-9,
        "{} vs {expect}",
        above.state().phi
    );
    assert_eq!(above.state().psi, 0.0);
}
