//! Rapier arms stepped together in one world (`RapierBatch`), and sweeps stepped in lockstep on
//! such worlds: every arm, and every sweep row, bit for bit as on a plant of its own, whichever
//! arms leave (ended, refused, diverged) and whatever the thread count.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use underarm::plant::batch::RapierBatch;
use underarm::plant::rapier::RapierPlant;
use underarm::plant::{Gear, Plant, PlantConfig, PlantInput};
use underarm::progress::Silent;
use underarm::scene::Scene;
use underarm::sweep::{Row, run_point, run_scenes, scenes_of};
use underarm_control::ArmState;

fn scene(text: &str) -> Scene {
    Scene::parse("t.toml", text, ".".as_ref()).unwrap()
}

fn bits(s: ArmState) -> [u64; 4] {
    [s.phi, s.psi, s.phi_dot, s.psi_dot].map(f64::to_bits)
}

/// What drives an arm at step `k`.
type Drive = fn(usize) -> PlantInput;

/// Five arms unlike each other, and what drives each.
fn arms() -> Vec<(PlantConfig, Drive)> {
    let base = scene(BANG_BANG).plant_config();
    let mut heavy = base;
    heavy.arm.link2.mass *= 1.7;
    heavy.arm.joint1.viscous = 2.2;
    heavy.arm.joint1.coulomb = 4.3;
    heavy.arm.joint2.coulomb = 0.2;
    heavy.initial.phi_dot = -0.4;
    let mut geared = base;
    geared.gear = Some(Gear {
        stiffness: 3.0e4,
        damping: 5.0,
    });
    geared.arm.rotor_inertia = 0.02;
    let mut runaway = base;
    runaway.initial.psi = -1.0;
    fn sine(k: usize) -> PlantInput {
        PlantInput {
            torque: 0.5 * (std::f64::consts::TAU * 1.5 * k as f64 * 1e-3).sin(),
            ..Default::default()
        }
    }
    vec![
        (base, sine),
        // The brake pressed and let go, a square torque.
        (heavy, |k| PlantInput {
            torque: if (k / 150) % 2 == 0 { 8.0 } else { -8.0 },
            brake_engaged: (k / 200) % 2 == 1,
            ..Default::default()
        }),
        (geared, sine),
        // A pull from outside on both joints.
        (base, |k| PlantInput {
            torque: 0.3,
            disturbance: [0.1 * (k as f64 * 1e-2).cos(), -0.05],
            ..Default::default()
        }),
        // Runs away until its state is no longer finite.
        (runaway, |_| PlantInput {
            torque: f64::MAX,
            ..Default::default()
        }),
    ]
}

#[test]
fn every_arm_of_a_batch_moves_as_in_a_world_of_its_own() {
    let arms = arms();
    let mut batch = RapierBatch::new(&arms[0].0);
    let ids: Vec<_> = arms.iter().map(|(c, _)| batch.add(c).unwrap()).collect();
    let mut alone: Vec<RapierPlant> = arms.iter().map(|(c, _)| RapierPlant::new(c)).collect();
    let mut live = vec![true; arms.len()];
    let mut diverged_at = None;
    for k in 0..1000 {
        for (i, (_, drive)) in arms.iter().enumerate() {
            if live[i] {
                batch.set_input(ids[i], &drive(k)).unwrap();
                alone[i].step(&drive(k));
            }
        }
        batch.step();
        for i in 0..arms.len() {
            if !live[i] {
                continue;
            }
            let state = batch.state(ids[i]).unwrap();
            if i == 4 && diverged_at.is_some() {
                continue; // NaN, whatever its bits
            }
            assert_eq!(bits(state), bits(alone[i].state()), "arm {i} at step {k}");
            assert_eq!(
                batch.motor_angle(ids[i]).unwrap().to_bits(),
                alone[i].motor_angle().to_bits()
            );
            let finite = [state.phi, state.psi, state.phi_dot, state.psi_dot]
                .iter()
                .all(|x| x.is_finite());
            if !finite && diverged_at.is_none() {
                diverged_at = Some(k);
            }
            // The run-away arm leaves 10 steps after it went non-finite; arm 3 half-way.
            if (i == 4 && diverged_at.is_some_and(|d| k == d + 10)) || (i == 3 && k == 500) {
                batch.remove(ids[i]).unwrap();
                live[i] = false;
            }
        }
    }
    assert!(diverged_at.is_some(), "the run-away arm diverged");
    assert!(batch.state(ids[3]).is_err(), "a removed arm is gone");
    let mut other = arms[0].0;
    other.solver_iterations = 1;
    assert!(
        batch.add(&other).is_err(),
        "an arm stepping otherwise does not join"
    );
}

#[test]
fn a_held_arm_stays_where_it_is_and_steps_on_as_alone() {
    // Each arm is held for some periods (the brake and the gear's spring mid-motion included),
    // one joins half-way: each against a plant of its own that is not stepped while held.
    let arms = arms();
    let mut batch = RapierBatch::new(&arms[0].0);
    let mut ids: Vec<_> = arms.iter().map(|(c, _)| batch.add(c).unwrap()).collect();
    let mut alone: Vec<RapierPlant> = arms.iter().map(|(c, _)| RapierPlant::new(c)).collect();
    let mut taken = vec![0usize; arms.len()];
    for k in 0..600 {
        if k == 300 {
            batch.remove(ids[1]).unwrap();
            ids[1] = batch.add(&arms[1].0).unwrap();
            alone[1] = RapierPlant::new(&arms[1].0);
            taken[1] = 0;
        }
        let held: Vec<_> = (0..arms.len())
            .filter(|i| (k + 13 * i) % 9 < 3)
            .map(|i| ids[i])
            .collect();
        let before: Vec<_> = ids.iter().map(|&id| batch.state(id).unwrap()).collect();
        for (i, (_, drive)) in arms.iter().enumerate() {
            if !held.contains(&ids[i]) {
                batch.set_input(ids[i], &drive(taken[i])).unwrap();
                alone[i].step(&drive(taken[i]));
                taken[i] += 1;
            }
        }
        batch.step_holding(&held).unwrap();
        // The run-away arm is left out once it is not finite.
        for i in 0..arms.len() - 1 {
            let state = batch.state(ids[i]).unwrap();
            assert_eq!(bits(state), bits(alone[i].state()), "arm {i} at step {k}");
            if held.contains(&ids[i]) {
                assert_eq!(bits(state), bits(before[i]), "held arm {i} at step {k}");
            }
        }
    }
}

/// The sweep's rows, and each point run on a plant of its own, as text (NaN equal to NaN).
fn rows(text: &str, threads: usize) -> (String, String) {
    let base = scene(text);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let swept = pool.install(|| run_scenes(scenes_of(&base).unwrap(), &Silent));
    let alone: Vec<Row> = scenes_of(&base)
        .unwrap()
        .into_iter()
        .map(|(s, row)| run_point(&s, row))
        .collect();
    (format!("{:?}", swept.rows), format!("{alone:?}"))
}

const BANG_BANG: &str = include_str!("../scenes/brake_bang_bang.toml");

#[test]
fn a_sweep_in_lockstep_gives_every_run_its_own_numbers() {
    // Drawn arms and brakes, a diverged point among them, over 1 to 3 threads.
    let text = format!(
        "{}\n[sweep]\nseeds = 7\ngrid = {{ \"controller.torque.amplitude\" = [40.0, 1e9] }}\n\
         [sweep.draw]\nrelease_lag = [0.01, 0.02]\ninertia_sigma = 0.1\nfriction_sigma = 0.1\n",
        BANG_BANG
            .replace("duration = 1.2", "duration = 0.4")
            .replace("torque_limit = 40.0", "torque_limit = 1e9")
    );
    for threads in [1, 3] {
        let (swept, alone) = rows(&text, threads);
        assert_eq!(swept, alone, "{threads} threads");
        assert!(swept.contains("Diverged"), "a point diverged: {swept}");
    }
}

#[test]
fn refused_points_leave_the_lockstep_the_others_run_on() {
    let grid = include_str!("../scenes/arai/grid.toml").replace(
        r#"{ from = 0, to = "pi/2", step = "pi/12" }, "controller.target.psi" = { from = "pi/12", to = "pi/2", step = "pi/12" } }"#,
        r#"[0, "pi/2"], "controller.target.psi" = [0.1, 2.26, 2.3, "pi/3"] }"#,
    );
    let (swept, alone) = rows(&grid.replace("duration = 1.6", "duration = 0.3"), 1);
    assert_eq!(swept, alone);
    assert!(swept.contains("Refused") && swept.contains("Ok"), "{swept}");
}
