//! The compliant gear (`[arm.gear]`) in both plants: the rotor DoF carries the motor torque and
//! joint-1 friction (and a motor-side encoder reads it), link 1 follows through the spring and
//! damper.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use underarm::plant::analytic::AnalyticPlant;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Gear, Plant, PlantConfig, PlantInput};
use underarm_control::{ArmParams, ArmState};

/// Table I with 0.025 kg m^2 of the joint-1 inertia on the rotor.
fn geared(substeps: usize) -> PlantConfig {
    let mut arm = ArmParams::arai_table1();
    arm.link1.inertia -= 0.025;
    arm.rotor_inertia = 0.025;
    PlantConfig {
        arm,
        holding_torque: 0.0,
        brake_joint: 1,
        initial: ArmState::default(),
        control_period: 1e-3,
        substeps,
        solver_iterations: 4,
        gear: Some(Gear {
            stiffness: 1e4,
            damping: 3.0,
        }),
        joint2_rotor_inertia: 0.0,
    }
}

/// 2 s of a +-8 N m square torque at 2 Hz (it excites the gear's mode at each switch): the
/// arm's state, with the motor's angle in place of link 1's rate.
fn drive(p: &mut dyn Plant) -> Vec<ArmState> {
    (0..2000)
        .map(|k| {
            let torque = if (k / 250) % 2 == 0 { 8.0 } else { -8.0 };
            p.step(&PlantInput {
                torque,
                brake_engaged: false,
                ..Default::default()
            });
            ArmState {
                phi_dot: p.motor_angle(),
                ..p.state()
            }
        })
        .collect()
}

/// The largest gaps in phi, psi and the motor's angle.
fn max_gap(a: &[ArmState], b: &[ArmState]) -> (f64, f64, f64) {
    a.iter().zip(b).fold((0.0, 0.0, 0.0), |(p, q, m), (x, y)| {
        (
            f64::max(p, (x.phi - y.phi).abs()),
            f64::max(q, (x.psi - y.psi).abs()),
            f64::max(m, (x.phi_dot - y.phi_dot).abs()),
        )
    })
}

#[test]
fn the_plants_agree_on_a_geared_arm() {
    // The reference: the analytic plant at 300 substeps (its splitting converges at first order
    // through the rotor's stick/slip: 30 substeps are within 1.5e-4 rad of it). Rapier at the
    // scenes' 10 substeps must be within the psi encoder's count, 2.6e-4 rad.
    let reference = drive(&mut AnalyticPlant::new(&geared(300)));
    let (phi, psi, motor) = max_gap(&drive(&mut RapierPlant::new(&geared(10))), &reference);
    assert!(
        phi < 2.6e-4 && psi < 2.6e-4 && motor < 2.6e-4,
        "Rapier: phi {phi}, psi {psi}, motor {motor}"
    );
    let (phi, psi, motor) = max_gap(&drive(&mut AnalyticPlant::new(&geared(30))), &reference);
    assert!(
        phi < 1.5e-4 && psi < 1.5e-4 && motor < 1.5e-4,
        "analytic at 30 substeps: phi {phi}, psi {psi}, motor {motor}"
    );
}

#[test]
fn the_gear_twists_under_load_and_rings_at_its_mode() {
    // A torque step on the arm at rest: link 1 lags the rotor, and the twist rings at the
    // gear's mode sqrt(k (1/J_rotor + 1/J_link)) with J_link the rest of the joint-1 inertia
    // seen with link 2 free (M11 - M12^2/M22 - J_rotor = 0.4875 kg m^2 at psi = 0): about
    // 648 rad/s, a period of 9.7 ms.
    let cfg = geared(20);
    let mut arm = cfg.arm;
    arm.joint1 = Default::default();
    let mut p = AnalyticPlant::new(&PlantConfig { arm, ..cfg });
    let (mut phi, mut twist) = (Vec::new(), Vec::new());
    for _ in 0..60 {
        p.step(&PlantInput {
            torque: 5.0,
            brake_engaged: false,
            ..Default::default()
        });
        phi.push(p.state().phi_dot);
        twist.push(p.motor_angle() - p.state().phi);
    }
    // The twist (what a motor-side encoder adds to link 1's angle) rings about the torque that
    // accelerates link 1, over the stiffness: 5 N m x 0.4875 / 0.5125 / 1e4 = 4.76e-4 rad.
    let late = &twist[20..];
    let mean_twist = late.iter().sum::<f64>() / late.len() as f64;
    assert!(
        (mean_twist - 4.76e-4).abs() < 0.5e-4,
        "mean twist {mean_twist} rad"
    );
    // Link 1's acceleration rings about its mean: two crossings of the mean per period.
    let acc: Vec<f64> = phi.windows(2).map(|w| w[1] - w[0]).collect();
    let mean = acc.iter().sum::<f64>() / acc.len() as f64;
    let crossings = acc
        .windows(2)
        .filter(|w| (w[0] - mean) * (w[1] - mean) < 0.0)
        .count();
    let period = 2.0 * 0.059 / crossings as f64;
    assert!(
        (period - 0.0097).abs() < 0.0015,
        "period {period} s ({crossings} crossings)"
    );
}
