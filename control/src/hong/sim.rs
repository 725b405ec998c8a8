//! A small full-arm simulation for the unit tests: RK4 of the model's equations with a held
//! torque per control period, ideal angle sensors and backward-difference rates.

use crate::interface::{Controller, Measurement};
use crate::model::{ArmModel, ArmParams, ArmState, Friction, Gravity, Link};
use nalgebra::Vector2;

/// Hong's arm as the scenes build it: a uniform 0.3 m, 1 kg link 2 on a 0.2 m link 1 (`d = 1`).
pub fn hong_arm() -> ArmParams {
    ArmParams {
        link1: Link {
            length: 0.2,
            mass: 1.0,
            com: 0.1,
            inertia: 1.0 * 0.04 / 12.0,
        },
        link2: Link {
            length: 0.3,
            mass: 1.0,
            com: 0.15,
            inertia: 1.0 * 0.09 / 12.0,
        },
        rotor_inertia: 0.0,
        joint1: Friction {
            viscous: 0.05,
            coulomb: 0.0,
        },
        joint2: Friction::default(),
        gravity: Gravity::default(),
    }
}

fn derivative(m: &ArmModel, s: &ArmState, tau: f64) -> [f64; 4] {
    let friction = Vector2::new(m.joint1.torque(s.phi_dot), m.joint2.torque(s.psi_dot));
    let acc = m.accelerations(s, Vector2::new(tau, 0.0) - friction);
    [s.phi_dot, s.psi_dot, acc.x, acc.y]
}

fn rk4(m: &ArmModel, s: &ArmState, tau: f64, h: f64) -> ArmState {
    crate::integrate::rk4_mean(0.0, (*s).into(), h, |_, x| derivative(m, &(*x).into(), tau)).into()
}

/// Runs `c` on the plant `m` for `duration`; the true state at every control period.
pub fn run(
    m: &ArmModel,
    c: &mut dyn Controller,
    s0: ArmState,
    dt: f64,
    duration: f64,
) -> Vec<ArmState> {
    let mut s = s0;
    let mut prev = (s.phi, s.psi);
    let mut truth = Vec::new();
    for k in 0..(duration / dt).round() as usize {
        truth.push(s);
        let meas = Measurement {
            step: k,
            t: k as f64 * dt,
            phi: s.phi,
            psi: s.psi,
            phi_dot: (s.phi - prev.0) / dt,
            psi_dot: (s.psi - prev.1) / dt,
        };
        prev = (s.phi, s.psi);
        let tau = c.step(&meas).torque;
        for _ in 0..4 {
            s = rk4(m, &s, tau, dt / 4.0);
        }
    }
    truth
}
