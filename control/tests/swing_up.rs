//! The committed design C.1 swing-ups (`scenes/pendubot/swingup_trajectory.csv`,
//! `scenes/acrobot/swingup_trajectory.csv`, docs/swingup.md): what
//! `cargo run --release --example swing_up` writes, within the torque limit, from hanging at rest
//! to the top at rest, and replayed on the model.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use nalgebra::Vector2;
use std::f64::consts::PI;
use std::path::Path;
use underarm_control::swing_up::{self, DESIGN_C1_TORQUE_LIMIT, Driven, SwingUp};
use underarm_control::{ArmState, integrate};

const FILES: [(&str, Driven); 2] = [
    ("scenes/pendubot/swingup_trajectory.csv", Driven::Joint1),
    ("scenes/acrobot/swingup_trajectory.csv", Driven::Joint2),
];

/// The file writes 12 decimals: each number is off by at most 5e-13.
const ROUNDING: f64 = 5e-13;

/// The rows `time,pos1,pos2,vel1,vel2,tau1,tau2` of a committed file.
fn rows(path: &str) -> Vec<[f64; 7]> {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path))
        .unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time,pos1,pos2,vel1,vel2,tau1,tau2"),
        "{path}"
    );
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            v.try_into().unwrap()
        })
        .collect()
}

fn state(r: &[f64; 7]) -> ArmState {
    ArmState::from([r[1], r[2], r[3], r[4]])
}

#[test]
fn the_files_are_what_the_generator_writes() {
    for (path, driven) in FILES {
        let t = swing_up::swing_up(&SwingUp::design_c1(driven)).unwrap();
        let file = rows(path);
        assert_eq!(file.len(), t.time.len(), "{path}");
        let mut worst = 0.0f64;
        for (i, r) in file.iter().enumerate() {
            let s = t.states[i];
            let computed = [
                t.time[i],
                s.phi,
                s.psi,
                s.phi_dot,
                s.psi_dot,
                t.torques[i][0],
                t.torques[i][1],
            ];
            for (a, b) in r.iter().zip(computed) {
                worst = worst.max((a - b).abs());
            }
        }
        // The rounding on this machine; 1e-9 leaves room for another libm's last bits of sin
        // and cos, carried through some 200 iterations.
        eprintln!("{path}: {worst:e} from the generator");
        assert!(worst <= 1e-9, "{path}: {worst:e}");
    }
}

#[test]
fn the_files_swing_up_within_the_torque_limit() {
    for (path, driven) in FILES {
        let file = rows(path);
        let undriven = match driven {
            Driven::Joint1 => 6,
            Driven::Joint2 => 5,
        };
        assert!(
            file.iter().all(|r| r[undriven] == 0.0),
            "{path}: the free joint's torque"
        );
        let peak = file
            .iter()
            .map(|r| r[5].abs().max(r[6].abs()))
            .fold(0.0, f64::max);
        assert!(peak <= DESIGN_C1_TORQUE_LIMIT, "{path}: {peak}");
        assert_eq!(file[0][1..5], [0.0; 4], "{path}: hanging at rest");
        let last = file.last().unwrap();
        assert!((last[0] - 3.0).abs() < 1e-12, "{path}: 3 s");
        // The optimizer's tolerance and the rounding.
        let miss = [last[1] - PI, last[2], last[3], last[4]].map(f64::abs);
        let band = swing_up::FINAL_TOLERANCE + ROUNDING;
        assert!(miss.iter().all(|&m| m <= band), "{path}: {miss:?}");
    }
}

/// Integrating the file's torques (held over each 1 ms) on the model from its first row: its
/// own states over the first second, and the motor's work `sum tau_k (q_{k+1} - q_k)` (exact
/// for a held torque) equals the energy gained, frictionless.
#[test]
fn the_feedforward_reproduces_the_files_states_on_the_model() {
    let arm = swing_up::design_c1();
    let model = arm.model();
    for (path, driven) in FILES {
        let file = rows(path);
        let h = file[1][0] - file[0][0];
        let mut s = state(&file[0]);
        let (mut worst, mut whole) = (0.0f64, 0.0f64);
        let mut work = 0.0;
        for k in 0..file.len() - 1 {
            let tau = Vector2::new(file[k][5], file[k][6]);
            s = integrate::rk4_mean(0.0, s.into(), h, |_, x| {
                let s = ArmState::from(*x);
                let acc = model.accelerations(&s, tau);
                [s.phi_dot, s.psi_dot, acc.x, acc.y]
            })
            .into();
            let (a, b) = (state(&file[k]), state(&file[k + 1]));
            work += match driven {
                Driven::Joint1 => tau.x * (b.phi - a.phi),
                Driven::Joint2 => tau.y * (b.psi - a.psi),
            };
            let e = (s.phi - b.phi).abs().max((s.psi - b.psi).abs());
            whole = whole.max(e);
            if file[k + 1][0] <= 1.0 + 1e-9 {
                worst = worst.max(e);
            }
        }
        eprintln!("{path}: replay {worst:e} rad over 1 s, {whole:e} rad over all");
        // The file's rounding of the start and of each torque, grown by the swing: 6.5e-13 rad
        // measured (pendubot), 7.2e-13 (acrobot).
        assert!(worst < 1e-11, "{path}: {worst:e} rad");
        let gained = model.energy(&state(file.last().unwrap())) - model.energy(&state(&file[0]));
        // Rising from hanging to upright: 2 (m1 r1 + m2 l1) g + 2 m2 r2 g = 7.65 J.
        assert!(
            (gained - 2.0 * (model.g1 + model.g2)).abs() < 1e-7,
            "{path}: {gained}"
        );
        eprintln!("{path}: work {work} J, energy gained {gained} J");
        // The held torque's work is exact; what is left is RK4's energy error (and the file's
        // rounding of the angles): 2.6e-10 J measured (pendubot), 5.2e-10 J (acrobot).
        assert!(
            (work - gained).abs() < 1e-6,
            "{path}: work {work}, gained {gained}"
        );
    }
}
