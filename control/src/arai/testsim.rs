//! A small plant for the controllers' unit tests: the rigid arm (or with a compliant gear)
//! by RK4 substeps, zero-order hold, quantized encoders with backward differences, joint-1
//! Coulomb friction with stiction, and a brake with lags that locks joint 2.

use crate::interface::{BrakeCommand, Controller, Measurement};
use crate::model::{ArmModel, ArmState};
use nalgebra::Vector2;

pub struct Gear {
    pub stiffness: f64,
    pub damping: f64,
    pub rotor_inertia: f64,
}

pub struct Sim {
    pub model: ArmModel,
    pub dt: f64,
    pub substeps: usize,
    /// Encoder resolution, rad per count (0: exact).
    pub counts: (f64, f64),
    pub release_lag: f64,
    pub engage_lag: f64,
    pub holding: f64,
    pub gear: Option<Gear>,
}

pub struct Run {
    pub truth: Vec<ArmState>,
    pub slipped: bool,
}

impl Sim {
    pub fn table1() -> Self {
        Sim {
            model: crate::model::ArmParams::arai_table1().model(),
            dt: 1e-3,
            substeps: 20,
            counts: (
                std::f64::consts::TAU / 200_000.0,
                std::f64::consts::TAU / 24_000.0,
            ),
            release_lag: 0.015,
            engage_lag: 0.035,
            holding: 12.0,
            gear: None,
        }
    }

    /// Runs `steps` control periods from `start` (at rest) with the brake initially `engaged`.
    pub fn run(&self, c: &mut dyn Controller, start: ArmState, engaged: bool, steps: usize) -> Run {
        let m = &self.model;
        let q = |x: f64, r: f64| if r > 0.0 { (x / r).floor() * r } else { x };
        let mut s = start;
        // Rotor angle and rate (gear side), link-side inertia reduced by the rotor's.
        let (mut th, mut th_dot) = (s.phi, s.phi_dot);
        let jr = self.gear.as_ref().map_or(0.0, |g| g.rotor_inertia);
        let mut link = *m;
        link.m11_0 -= jr;
        let mut pressed = engaged;
        let mut locked = engaged;
        let mut cmd = if engaged {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        };
        let mut since = f64::INFINITY;
        let mut prev = (q(s.phi, self.counts.0), q(s.psi, self.counts.1));
        let mut run = Run {
            truth: Vec::new(),
            slipped: false,
        };
        let h = self.dt / self.substeps as f64;
        let c_phi = m.joint1;
        for k in 0..steps {
            let t = k as f64 * self.dt;
            let (phi_m, psi_m) = (q(s.phi, self.counts.0), q(s.psi, self.counts.1));
            let meas = Measurement {
                step: k,
                t,
                phi: phi_m,
                psi: psi_m,
                phi_dot: (phi_m - prev.0) / self.dt,
                psi_dot: (psi_m - prev.1) / self.dt,
            };
            prev = (phi_m, psi_m);
            run.truth.push(s);
            let command = c.step(&meas);
            let tau = command.torque;
            if command.brake != cmd {
                cmd = command.brake;
                since = 0.0;
            }
            let lag = if cmd == BrakeCommand::Engage {
                self.engage_lag
            } else {
                self.release_lag
            };
            if since >= lag - 1e-12 {
                pressed = cmd == BrakeCommand::Engage;
                if !pressed {
                    locked = false;
                }
            }
            since += self.dt;
            for _ in 0..self.substeps {
                // Joint-1 torque: the motor directly, or the gear's spring and damper.
                let (tau_link, rotor) = match &self.gear {
                    None => (tau, None),
                    Some(g) => {
                        let spring = g.stiffness * (th - s.phi) + g.damping * (th_dot - s.phi_dot);
                        (spring, Some((g, spring)))
                    }
                };
                // Friction acts where the motor turns: the rotor with a gear, else joint 1.
                let f1 = match rotor {
                    None => c_phi.torque(s.phi_dot),
                    Some(_) => 0.0,
                };
                if locked {
                    let m11 = link.m11(s.psi);
                    let phi_dd = (tau_link - f1) / m11;
                    let load = m.m21(s.psi) * phi_dd + m.d211(s.psi) * s.phi_dot * s.phi_dot;
                    run.slipped |= load.abs() > self.holding;
                    s.phi += h * s.phi_dot + 0.5 * h * h * phi_dd;
                    s.phi_dot += h * phi_dd;
                } else {
                    let brake = if pressed {
                        -self.holding * s.psi_dot.signum()
                    } else {
                        0.0
                    };
                    let f = |x: &ArmState| {
                        let fr = if rotor.is_none() {
                            c_phi.torque(x.phi_dot)
                        } else {
                            0.0
                        };
                        let tl = match &self.gear {
                            None => tau,
                            Some(g) => {
                                g.stiffness * (th - x.phi) + g.damping * (th_dot - x.phi_dot)
                            }
                        };
                        link.accelerations(x, Vector2::new(tl - fr, brake))
                    };
                    let before = s.psi_dot;
                    s = rk4(s, h, &f);
                    if pressed && before * s.psi_dot <= 0.0 {
                        s.psi_dot = 0.0;
                        locked = true;
                    }
                }
                if let Some((g, spring)) = rotor {
                    let th_dd = (tau - spring - c_phi.torque(th_dot)) / g.rotor_inertia;
                    th += h * th_dot + 0.5 * h * h * th_dd;
                    th_dot += h * th_dd;
                }
            }
        }
        run
    }
}

fn rk4(s: ArmState, h: f64, f: &dyn Fn(&ArmState) -> Vector2<f64>) -> ArmState {
    crate::integrate::rk4(0.0, s.into(), h, |_, x| {
        let s = ArmState::from(*x);
        let a = f(&s);
        [s.phi_dot, s.psi_dot, a.x, a.y]
    })
    .into()
}
