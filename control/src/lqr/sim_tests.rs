//! LQR and trajectory tracking on the model: the dfki double pendulum (design C.1) balanced as
//! a pendubot and as an acrobot, the horizontal arm refused, a generated file replayed.

use super::{Feedback, Lqr, LqrError, Reference, Tracking, Weights, wrap};
use crate::dynamics::Actuation;
use crate::interface::{Controller, Measurement};
use crate::model::{ArmModel, ArmParams, ArmState, Friction, Gravity, Link};
use nalgebra::Vector2;
use std::f64::consts::PI;

/// The dfki double pendulum, design C.1, as identified (github.com/dfki-ric-underactuated-lab/
/// double_pendulum, data/system_identification/identified_parameters/design_C.1/model_1.1/
/// model_parameters.yml): m1 0.5235 kg, m2 0.6256 kg, l1 0.2 m, l2 0.3 m, COMs r1 0.2 m,
/// r2 0.2557 m, inertias about the joints I1 0.03189, I2 0.05087 kg m^2 (about the COM here:
/// `I - m r^2`), no friction, no rotor, g 9.81; angles from the hanging arm (`down = 0`).
fn dfki_c1() -> ArmModel {
    let (m1, m2, r1, r2) = (
        0.5234602302310271,
        0.6255677234174437,
        0.2,
        0.25569305436052964,
    );
    ArmParams {
        link1: Link {
            length: 0.2,
            mass: m1,
            com: r1,
            inertia: 0.031887199591513114 - m1 * r1 * r1,
        },
        link2: Link {
            length: 0.3,
            mass: m2,
            com: r2,
            inertia: 0.05086984812807257 - m2 * r2 * r2,
        },
        rotor_inertia: 0.0,
        joint1: Friction::default(),
        joint2: Friction::default(),
        gravity: Gravity { g: 9.81, down: 0.0 },
    }
    .model()
}

/// The platform's torque limit, N m.
const LIMIT: f64 = 5.0;
/// The control period, s.
const DT: f64 = 1e-3;

/// Runs `c` on `m` from `s0` for `duration`: the motors' torques clamped to [`LIMIT`] and held
/// for a control period (4 RK4 substeps), ideal encoders and backward-difference rates (the
/// first period reads the true rates). The true state at every control period.
fn run(m: &ArmModel, c: &mut dyn Controller, s0: ArmState, duration: f64) -> Vec<ArmState> {
    let mut s = s0;
    let mut prev = (s.phi - s.phi_dot * DT, s.psi - s.psi_dot * DT);
    let mut truth = Vec::new();
    for k in 0..(duration / DT).round() as usize {
        truth.push(s);
        let meas = Measurement {
            step: k,
            t: k as f64 * DT,
            phi: s.phi,
            psi: s.psi,
            phi_dot: (s.phi - prev.0) / DT,
            psi_dot: (s.psi - prev.1) / DT,
        };
        prev = (s.phi, s.psi);
        let cmd = c.step(&meas);
        let tau = Vector2::new(cmd.torque, cmd.torque2).map(|u| u.clamp(-LIMIT, LIMIT));
        for _ in 0..4 {
            s = m.step(&s, tau, DT / 4.0);
        }
    }
    truth
}

/// LQR weights for design C.1. The pendubot's are dfki's (data/controller_parameters/
/// design_C.1/model_1.1/pendubot/lqr/controller_par.csv: Q's diagonal, then R). dfki's acrobot
/// weights (Q = diag(0.97, 0.93, 0.39, 0.26), R = 0.11) ask for 16 N m at 0.05 rad off: the
/// 5 N m limit then swings link 2 1.1 rad out, and the slowest closed-loop mode (-1.9 /s)
/// leaves 6e-3 rad after 3 s. R = 10 keeps the torque under the limit (slowest mode -3.9 /s).
fn weights(act: Actuation) -> Weights {
    if act == Actuation::PENDUBOT {
        Weights {
            q: [1.92, 1.92, 0.3, 0.3],
            r: vec![0.82],
        }
    } else {
        Weights {
            q: [10.0, 10.0, 1.0, 1.0],
            r: vec![10.0],
        }
    }
}

#[test]
fn lqr_balances_the_pendubot_and_the_acrobot_at_the_top() {
    let m = dfki_c1();
    let top = ArmState::from([PI, 0.0, 0.0, 0.0]);
    for act in [Actuation::PENDUBOT, Actuation::ACROBOT] {
        let mut lqr = Lqr::new(&m, act, top, &weights(act), 1e-3).unwrap();
        assert!(lqr.design().closed_loop.iter().all(|l| l.re < 0.0));
        for (d1, d2) in [(0.05, 0.0), (0.0, 0.05), (-0.05, 0.05), (0.05, -0.05)] {
            let s0 = ArmState::from([PI + d1, d2, 0.0, 0.0]);
            let truth = run(&m, &mut lqr, s0, 3.0);
            let end = truth.last().unwrap();
            let err = wrap(end.phi - PI).abs().max(end.psi.abs());
            assert!(
                err < 1e-3,
                "{act:?} from ({d1}, {d2}): {err:.2e} rad after 3 s"
            );
            // The wrapped goal: the same start a turn away comes back to the same top.
            let turned = ArmState::from([PI + d1 - 2.0 * PI, d2, 0.0, 0.0]);
            let end2 = *run(&m, &mut lqr, turned, 3.0).last().unwrap();
            assert!(wrap(end2.phi - PI).abs().max(end2.psi.abs()) < 1e-3);
        }
    }
}

#[test]
fn the_horizontal_arm_with_a_free_joint_is_refused() {
    // Zero gravity, joint 1 driven, joint 2 free (Hong's arm): psi is out of the linearization's
    // reach (Hong: the arm is not linearly controllable at rest), the double zero undamped.
    let m = crate::hong::sim::hong_arm().model();
    let w = Weights {
        q: [1.0; 4],
        r: vec![1.0],
    };
    let err = Lqr::new(&m, Actuation::PENDUBOT, ArmState::default(), &w, 1e-3).unwrap_err();
    match err {
        LqrError::NotStabilizable {
            uncontrollable, re, ..
        } => {
            assert_eq!(uncontrollable, 2);
            assert!(re.abs() < 1e-9);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(err.code(), "not_stabilizable");
    // With both joints driven it is a pair of damped double integrators: stabilizable.
    let w2 = Weights {
        q: [1.0; 4],
        r: vec![1.0, 1.0],
    };
    assert!(Lqr::new(&m, Actuation::BOTH, ArmState::default(), &w2, 1e-3).is_ok());
}

#[test]
fn a_goal_that_is_no_equilibrium_is_refused() {
    // The pendubot cannot hold link 2 off the vertical.
    let m = dfki_c1();
    let w = weights(Actuation::PENDUBOT);
    let goal = ArmState::from([PI, 0.3, 0.0, 0.0]);
    let err = Lqr::new(&m, Actuation::PENDUBOT, goal, &w, 1e-3).unwrap_err();
    assert!(
        matches!(err, LqrError::NotEquilibrium { joint: 2, .. }),
        "{err:?}"
    );
}

/// A reference written by the model itself: the pendubot from hanging driven by a smooth
/// torque, sampled every control period (the torque held over each, as the run holds it).
fn generated(m: &ArmModel, act: Actuation, seconds: f64) -> Reference {
    let mut r = Reference::default();
    let mut s = ArmState::default();
    for k in 0..=(seconds / DT).round() as usize {
        let t = k as f64 * DT;
        let u = 1.5 * (3.0 * t).sin() + 0.5 * (7.0 * t).cos();
        let tau = act.torques(&[u]);
        r.t.push(t);
        r.x.push(s.into());
        r.tau.push([tau.x, tau.y]);
        for _ in 0..4 {
            s = m.step(&s, tau, DT / 4.0);
        }
    }
    r
}

#[test]
fn feedforward_alone_replays_a_file_the_model_wrote() {
    // Same model, same holds, same integrator: the replay is the file to rounding (1e-12 is
    // far under the 1e-5 rad over the first second).
    let m = dfki_c1();
    for act in [Actuation::PENDUBOT, Actuation::ACROBOT] {
        let r = generated(&m, act, 1.0);
        let mut c = Tracking::new(&m, act, r.clone(), Feedback::None, None, 1e-3).unwrap();
        let truth = run(&m, &mut c, ArmState::default(), 1.0);
        for (s, x) in truth.iter().zip(&r.x) {
            assert!((s.phi - x[0]).abs() < 1e-12 && (s.psi - x[1]).abs() < 1e-12);
        }
        assert!(r.x.last().unwrap()[0].abs() > 0.1, "the reference moves");
    }
}

/// A reference the model ran itself: the pendubot's LQR bringing it to the top from `offset`
/// off, the applied torques the feedforward.
fn balanced(m: &ArmModel, offset: f64, seconds: f64) -> Reference {
    let act = Actuation::PENDUBOT;
    let top = ArmState::from([PI, 0.0, 0.0, 0.0]);
    let mut lqr = Lqr::new(m, act, top, &weights(act), 1e-3).unwrap();
    let mut r = Reference::default();
    let mut s = ArmState::from([PI + offset, -offset, 0.0, 0.0]);
    for k in 0..=(seconds / DT).round() as usize {
        let t = k as f64 * DT;
        let meas = Measurement {
            step: k,
            t,
            phi: s.phi,
            psi: s.psi,
            phi_dot: s.phi_dot,
            psi_dot: s.psi_dot,
        };
        let u = lqr.step(&meas).torque.clamp(-LIMIT, LIMIT);
        r.t.push(t);
        r.x.push(s.into());
        r.tau.push([u, 0.0]);
        for _ in 0..4 {
            s = m.step(&s, Vector2::new(u, 0.0), DT / 4.0);
        }
    }
    r
}

#[test]
fn tvlqr_holds_an_unstable_reference_the_feedforward_loses() {
    // Near the top the feedforward alone diverges from the reference (the upright arm's
    // unstable modes, +4.7 and +9.3 /s, grow 0.02 rad to order 1 within the 3 s); the
    // time-varying LQR brings the same start onto the reference. Its error first grows to
    // 0.08 rad while the torque saturates, then decays at about the closed loop's slowest
    // rate (3.3 /s at the top): to about 1e-5 rad after 3 s. 1e-4 is a factor of ten over.
    let m = dfki_c1();
    let act = Actuation::PENDUBOT;
    let r = balanced(&m, 0.1, 3.0);
    let s0 = ArmState::from([PI + 0.12, -0.1, 0.0, 0.0]);
    let error = |feedback: Feedback| {
        let mut c = Tracking::new(&m, act, r.clone(), feedback, None, 1e-3).unwrap();
        let truth = run(&m, &mut c, s0, 3.0);
        let e = truth.last().unwrap();
        let x = r.x[truth.len() - 1];
        wrap(e.phi - x[0]).abs().max(wrap(e.psi - x[1]).abs())
    };
    let open = error(Feedback::None);
    let tvlqr = error(Feedback::Tvlqr {
        weights: weights(act),
        qf: [100.0, 100.0, 10.0, 10.0],
    });
    assert!(
        open > 0.1,
        "the feedforward alone stays within {open:.2e} rad"
    );
    assert!(tvlqr < 1e-4, "tvlqr ends {tvlqr:.2e} rad off the reference");
}

#[test]
fn tvlqr_on_an_equilibrium_tends_to_the_lqr_gains() {
    // Held at the top for 5 s: far from the end (at the start) the Riccati equation has
    // settled on the CARE (at the slowest closed-loop rate, 3.3 /s: e^-16 of the way), and the
    // file-convention gain is minus the LQR's.
    let m = dfki_c1();
    let act = Actuation::PENDUBOT;
    let top = ArmState::from([PI, 0.0, 0.0, 0.0]);
    let lqr = Lqr::new(&m, act, top, &weights(act), 1e-3).unwrap();
    let n = 501;
    let r = Reference {
        t: (0..n).map(|k| k as f64 * 0.01).collect(),
        x: vec![top.into(); n],
        tau: vec![[0.0; 2]; n],
        gains: None,
    };
    let feedback = Feedback::Tvlqr {
        weights: weights(act),
        qf: [0.0; 4],
    };
    let c = Tracking::new(&m, act, r, feedback, None, 1e-3).unwrap();
    let (_, k, k0) = c.at(0.0);
    for j in 0..4 {
        let want = -lqr.design().k[(0, j)];
        assert!(
            (k[(0, j)] - want).abs() < 1e-6 * want.abs(),
            "{k} vs {}",
            lqr.design().k
        );
        assert_eq!(k[(1, j)], 0.0);
    }
    assert_eq!(k0, Vector2::zeros());
}

#[test]
fn the_nearest_equilibrium_zeroes_the_undriven_joints_gravity_torque() {
    let m = dfki_c1();
    let s = ArmState::from([PI + 0.01, -0.03, 0.2, -0.1]);
    for act in [Actuation::PENDUBOT, Actuation::ACROBOT] {
        let e = super::nearest_equilibrium(&m, act, &s);
        let tau = m.inverse(&e, Vector2::zeros());
        let j = if act == Actuation::PENDUBOT { 1 } else { 0 };
        assert!(tau[j].abs() < 1e-12, "{act:?}: {tau}");
        assert_eq!((e.phi_dot, e.psi_dot), (0.0, 0.0));
        // The driven joint's angle kept, the undriven one moved by about the offset.
        let (kept, moved) = if j == 1 {
            (e.phi - s.phi, e.psi - s.psi)
        } else {
            (e.psi - s.psi, e.phi - s.phi)
        };
        assert_eq!(kept, 0.0);
        assert!(moved.abs() < 0.05, "{act:?} moved {moved}");
    }
}

#[test]
fn file_gains_minus_the_lqr_gain_balance_like_the_lqr() {
    // The file convention u = tau + K (x - x_ref) + k: a file holding the top with
    // K = -K_lqr and the holding torque (0 at the top) runs as the LQR does, step for step.
    let m = dfki_c1();
    let act = Actuation::PENDUBOT;
    let top = ArmState::from([PI, 0.0, 0.0, 0.0]);
    let mut lqr = Lqr::new(&m, act, top, &weights(act), 1e-3).unwrap();
    let k = &lqr.design().k;
    let gains = super::FileGains {
        k_matrix: [[-k[(0, 0)], -k[(0, 1)], -k[(0, 2)], -k[(0, 3)]], [0.0; 4]],
        k: [0.0; 2],
    };
    let r = Reference {
        t: vec![0.0, 3.0],
        x: vec![top.into(); 2],
        tau: vec![[0.0; 2]; 2],
        gains: Some(vec![gains; 2]),
    };
    let mut file = Tracking::new(&m, act, r, Feedback::File, None, 1e-3).unwrap();
    let s0 = ArmState::from([PI + 0.05, -0.05, 0.0, 0.0]);
    let a = run(&m, &mut file, s0, 3.0);
    let b = run(&m, &mut lqr, s0, 3.0);
    for (x, y) in a.iter().zip(&b) {
        assert!((x.phi - y.phi).abs() < 1e-12 && (x.psi - y.psi).abs() < 1e-12);
    }
    assert!(wrap(a[2999].phi - PI).abs() < 1e-3);
}
