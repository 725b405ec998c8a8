//! The three-period PTP controller (Arai Sec. III-D): (i) brake on, joint 1 to
//! `phi_d(T1), phi'_d(T1)`; (ii) brake off, joint 2 along eq. 14 under law A(8) (or another)
//! with the tables of Sec. III-C, engage commanded at `T2'`; (iii) brake on, joint 1 to
//! `phi_end`; then hold.

use super::braked::{BangBang, Braked};
use super::computed_torque;
use super::feedback::{Desired, Law, PassiveFeedback};
use super::gains::GainSchedule;
use super::joint1::Joint1Feedback;
use super::plan::{Joint1Path, PtpPlan};
use super::profile::{PhiPoint, Transfer};
use super::report::final_error;
use super::search::root;
use super::settle::Settle;
use crate::interface::{
    Aim, BrakeCommand, Command, Controller, Measurement, Report, ReportValue, TruthRead,
};
use crate::model::{ArmModel, ArmState};

/// Arai's PTP move (Sec. III-D, Fig. 8) along a [`PtpPlan`]; `kind = "arai_ptp"`.
pub struct PtpController {
    plan: PtpPlan,
    model: ArmModel,
    passive: PassiveFeedback,
    joint1: Joint1Feedback,
    /// Joint 1's last counts against its Coulomb friction, once period (iii) is over (`None`
    /// for an ideal drive: the joint-1 PID holds it).
    settle: Option<Settle>,
    /// Period (iii) from the measured `phi(T2)`, with the step it starts at: joint 1 drifts
    /// from `phi_d` while only joint 2 is under feedback, and a step in `phi_d` would kick
    /// the arm.
    period_iii: Option<Joint1Path>,
    /// When period (iii) starts, the desired rate there, and whether the engage was late.
    iii_start: Option<(usize, f64, bool)>,
    /// The step the brake's engage was commanded at.
    engaged: Option<usize>,
    /// Consecutive periods joint 2 has read its target count.
    settled: usize,
    /// `phi_d, phi'_d` past the table's end, while the engage waits for joint 2.
    beyond: Option<(f64, f64)>,
    /// The last period's `phi_d, psi_d` in period (ii).
    last_desired: Option<(f64, f64)>,
    period: Period,
    record: [f64; 5],
    band: [f64; 2],
    /// The torque the bound clipped off the last command, owed to the next (see [`CARRY`]).
    carry: f64,
}

/// The most torque the bound's clipping carries into the next period, N m. Law A(8)'s
/// `phi'` term swings by about 1.5 N m each time joint 1's 200 000 P/R encoder steps, so a plan
/// near the bound has its feedback clipped on one side only: on the 42-target grid at 19.3 N m
/// that bias left joint 2 up to a count past its target after short moves. Carried over, the
/// clipped part keeps the feedback's impulse (the arm integrates torque over far more than a
/// period); capped at two swings, so a demand that stays over the bound owes no more than that.
pub(super) const CARRY: f64 = 3.0;

/// Periods joint 2 must read its target count before the engage is commanded: the brake bites
/// 20-50 ms later, and joint 2 must not be on its way out of the count by then.
pub(super) const SETTLED_PERIODS: usize = 2;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Period {
    I,
    Ii,
    Iii,
    Hold,
}

impl PtpController {
    /// `pole` places the triple poles of both the passive-joint law and joint-1 feedback;
    /// `band` is the arrival band `[phi, psi]`, and half of it the count the controller
    /// settles each joint into.
    pub fn new(
        model: ArmModel,
        plan: PtpPlan,
        law: Law,
        schedule: GainSchedule,
        pole: f64,
        band: [f64; 2],
    ) -> Self {
        let r = plan.request;
        let dt = r.dt;
        let joint = Braked {
            m11: model.m11(r.psi_end),
            viscous: model.joint1.viscous,
            coulomb: model.joint1.coulomb,
        };
        // The pulses keep the plan's bound on the whole torque, or the actuator's limit.
        let level = plan
            .torque_bound
            .or(r.torque_limit)
            .unwrap_or(r.tau_max + joint.coulomb);
        PtpController {
            settle: Settle::new(joint, level, dt, 0.5 * band[0]),
            passive: PassiveFeedback::new(model, law, schedule, 1.0, dt),
            joint1: Joint1Feedback::new(model, pole, dt),
            model,
            plan,
            period_iii: None,
            iii_start: None,
            engaged: None,
            settled: 0,
            beyond: None,
            last_desired: None,
            period: Period::I,
            record: [0.0; 5],
            band,
            carry: 0.0,
        }
    }

    /// The plan it follows.
    pub fn plan(&self) -> &PtpPlan {
        &self.plan
    }

    /// When the engage was commanded, s (`T2'` unless joint 2 was not yet in its count).
    pub fn engage_commanded(&self) -> Option<f64> {
        self.engaged.map(|k| k as f64 * self.plan.request.dt)
    }

    /// Joint-1 feedback along `path` at `t`, its desired rate taken as the encoder's backward
    /// difference sees it.
    fn joint1_torque(&mut self, path: Joint1Path, t: f64, m: &Measurement) -> f64 {
        let dt = self.plan.request.dt;
        let mut d = path.at(t);
        if let Joint1Path::BangBang(_) = path {
            // The arcs switch inside a period, but the command is held over the whole of it:
            // its acceleration is the plan's mean over the period (its change of rate), so
            // the held torque gives the arm the plan's impulse. The first arc's alone left
            // joint 1 up to 0.03 rad/s fast at T1 (Fig. 8 at 21.8 N m), a kick to joint 2 when
            // the brake lets go early in the release window.
            d.phi_dd = (path.at(t + dt).phi_dot - d.phi_dot) / dt;
        }
        let rate_seen = if t >= dt {
            (d.phi - path.at(t - dt).phi) / dt
        } else {
            d.phi_dot
        };
        let psi = if self.period == Period::I {
            self.plan.request.psi0
        } else {
            self.plan.request.psi_end
        };
        self.record = [d.phi, psi, d.phi_dot, 0.0, 0.0];
        self.joint1.torque(&d, rate_seen, m)
    }

    /// The desired values of period (ii) at `row`: the table's, then, past its end, joint 2
    /// at rest at its target and joint 1 on the motion that keeps it there (Arai eq. 3 with
    /// `psi''_d = 0`: `phi'' = -D211 phi'^2 / M21`).
    fn period_ii_desired(&mut self, row: usize) -> (f64, Desired) {
        let t = &self.plan.table;
        if row < t.len() {
            let d = Desired {
                psi: t.psi_d[row],
                psi_dot: t.psi_dot_d[row],
                phi_dot: t.phi_dot_d[row],
                tau: t.tau[row],
            };
            return (t.phi_d[row], d);
        }
        let psi = self.plan.request.psi_end;
        let dt = self.plan.request.dt;
        let k = self.model.d211(psi) / self.model.m21(psi);
        let (x, v) = self.beyond.unwrap_or_else(|| t.end());
        let grow = k * v * dt;
        let phi = x + if k == 0.0 { v * dt } else { grow.ln_1p() / k };
        let v = v / (1.0 + grow);
        self.beyond = Some((phi, v));
        let s = ArmState {
            phi,
            psi,
            phi_dot: v,
            psi_dot: 0.0,
        };
        let tau = computed_torque::torque(&self.model, &s, 0.0);
        (
            phi,
            Desired {
                psi,
                psi_dot: 0.0,
                phi_dot: v,
                tau,
            },
        )
    }

    /// Period (iii) from the measured `phi` and the desired rate `v0` at its start. The paper's
    /// pattern keeps the planned duration, or, where the start was delayed, takes the shortest
    /// no shorter that stays under the planned peak acceleration (or `tau_max / M11`); the
    /// minimum-time arcs are found afresh at the planned level.
    fn plan_period_iii(&self, phi: f64, v0: f64, delayed: bool) -> Joint1Path {
        let r = &self.plan.request;
        let phi_end = r.phi_end;
        match self.plan.period_iii {
            Joint1Path::Sinusoid(p) => {
                let mut tr = Transfer::between(phi, v0, phi_end, 0.0, p.duration);
                if delayed {
                    let a_max = p
                        .peak_acceleration()
                        .max(r.tau_max / self.model.m11(r.psi_end));
                    let n0 = (p.duration / r.dt).round() as usize;
                    let mut n = n0;
                    while tr.peak_acceleration() > a_max && n < 10 * n0 {
                        n += 1;
                        tr = Transfer::between(phi, v0, phi_end, 0.0, n as f64 * r.dt);
                    }
                }
                Joint1Path::Sinusoid(tr)
            }
            Joint1Path::BangBang(p) => {
                // The planned level, unless that ends later than planned (joint 1 ahead of the
                // plan must turn back): then the lowest level up to the bound that ends in time.
                let level = p.arcs[0].torque.abs();
                let bound = self.plan.torque_bound.unwrap_or(level).max(level);
                let arcs = |l: f64| p.joint.fastest((phi, v0), (phi_end, 0.0), l);
                let late = |l: f64| arcs(l).map(|a| a[0].duration + a[1].duration - p.duration());
                let level = match (late(level), late(bound)) {
                    (Some(d), _) if d <= 0.5 * r.dt => level,
                    (_, Some(d)) if d < 0.0 => -root(|x| late(-x), -bound, -level, 1e-9),
                    _ => bound,
                };
                match arcs(level) {
                    Some(arcs) => Joint1Path::BangBang(BangBang {
                        start: (phi, v0),
                        arcs,
                        ..p
                    }),
                    None => {
                        Joint1Path::Sinusoid(Transfer::between(phi, v0, phi_end, 0.0, p.duration()))
                    }
                }
            }
        }
    }

    /// This period's command, before the torque bound.
    fn command(&mut self, m: &Measurement) -> Command {
        let dt = self.plan.request.dt;
        let k = (m.t / dt).round() as usize;
        let [ni, nii, _] = self.plan.steps;
        self.period = match self.iii_start {
            _ if k < ni => Period::I,
            None => Period::Ii,
            Some((start, v0, delayed)) => {
                let path = match self.period_iii {
                    Some(p) => p,
                    None => *self
                        .period_iii
                        .insert(self.plan_period_iii(m.phi, v0, delayed)),
                };
                if (k - start) as f64 * dt < path.duration() - 1e-9 {
                    Period::Iii
                } else {
                    Period::Hold
                }
            }
        };
        match self.period {
            Period::I => {
                let path = self.plan.period_i;
                Command {
                    torque: self.joint1_torque(path, k as f64 * dt, m),
                    torque2: 0.0,
                    brake: BrakeCommand::Engage,
                }
            }
            Period::Ii => {
                let row = k - ni;
                let last = self.last_desired;
                let (phi_d, mut d) = self.period_ii_desired(row);
                let phi_dot_d = d.phi_dot;
                self.record = [phi_d, d.psi, d.phi_dot, d.psi_dot, d.tau];
                self.last_desired = Some((phi_d, d.psi));
                // The desired rates as the encoders' backward differences see them.
                if let Some((phi, psi)) = last.filter(|_| row > 0) {
                    d.phi_dot = (phi_d - phi) / dt;
                    d.psi_dot = (d.psi - psi) / dt;
                }
                let t2p = self.plan.table.trajectory.t2p();
                let psi_end = self.plan.request.psi_end;
                let deadband = 0.5 * self.band[1];
                let in_count = (psi_end - m.psi).abs() <= deadband;
                self.settled = if in_count { self.settled + 1 } else { 0 };
                if row as f64 * dt + 1e-9 >= t2p {
                    self.passive.hold_within(deadband);
                    if self.engaged.is_none() && self.settled >= SETTLED_PERIODS {
                        self.engaged = Some(k);
                    }
                }
                let torque = self.passive.torque(&d, m);
                // Period (iii) follows the engage window, the planned `T2 - T2'`.
                let window = nii - (t2p / dt - 1e-9).ceil() as usize;
                if let Some(e) = self.engaged
                    && k + 1 >= e + window
                {
                    let delayed = k + 1 > ni + nii;
                    let v0 = if delayed {
                        phi_dot_d
                    } else {
                        self.planned_v2()
                    };
                    self.iii_start = Some((k + 1, v0, delayed));
                }
                Command {
                    torque,
                    torque2: 0.0,
                    brake: if self.engaged.is_some() {
                        BrakeCommand::Engage
                    } else {
                        BrakeCommand::Release
                    },
                }
            }
            Period::Iii => {
                let (start, path) = match (self.iii_start, self.period_iii) {
                    (Some((start, ..)), Some(path)) => (start, path),
                    _ => unreachable!("period (iii) is planned as it starts"),
                };
                Command {
                    torque: self.joint1_torque(path, (k - start) as f64 * dt, m),
                    torque2: 0.0,
                    brake: BrakeCommand::Engage,
                }
            }
            Period::Hold => {
                let r = self.plan.request;
                self.record = [r.phi_end, r.psi_end, 0.0, 0.0, 0.0];
                Command {
                    torque: match &mut self.settle {
                        Some(s) => s.torque(r.phi_end, m),
                        None => {
                            let hold = PhiPoint {
                                phi: r.phi_end,
                                phi_dot: 0.0,
                                phi_dd: 0.0,
                            };
                            self.joint1.torque(&hold, 0.0, m)
                        }
                    },
                    torque2: 0.0,
                    brake: BrakeCommand::Engage,
                }
            }
        }
    }

    /// The planned rate at `T2`.
    fn planned_v2(&self) -> f64 {
        self.plan.period_iii.at(0.0).phi_dot
    }
}

impl Controller for PtpController {
    fn channels(&self) -> Vec<String> {
        ["phi_d", "psi_d", "phi_dot_d", "psi_dot_d", "tau_ff"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let mut c = self.command(m);
        if let Some(b) = self.plan.torque_bound {
            let wanted = c.torque + self.carry;
            c.torque = wanted.clamp(-b, b);
            self.carry = (wanted - c.torque).clamp(-CARRY, CARRY);
        }
        c
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.extend(self.record);
    }

    fn phase(&self) -> &'static str {
        match self.period {
            Period::I => "i",
            Period::Ii => "ii",
            Period::Iii => "iii",
            Period::Hold => "hold",
        }
    }

    fn aim(&self) -> Option<Aim> {
        let r = &self.plan.request;
        Some(Aim {
            phi: r.phi_end,
            psi: r.psi_end,
            band: self.band,
        })
    }

    /// Period II's boundaries (the tracking error) and the last one (the final error).
    fn reads_truth(&self) -> TruthRead {
        let [ni, nii, _] = self.plan.steps;
        TruthRead::FirstAndLast(ni + nii)
    }

    fn report(&self, truth: &[ArmState], _control_period: f64) -> Report {
        let p = &self.plan;
        let (phi_t1, phi_dot_t1) = p.phi_t1();
        let [ni, nii, _] = p.steps;
        let tracking = truth
            .iter()
            .enumerate()
            .skip(ni)
            .take(nii)
            .map(|(k, s)| (s.psi - p.table.psi_d[k - ni]).abs())
            .fold(0.0, f64::max);
        let mut r = Report::default();
        r.number("positioning_time", p.positioning_time());
        match p.torque_bound {
            Some(b) => r.number("torque_bound", b),
            None => r.number("tau_max", p.request.tau_max),
        };
        r.number("max_tracking_error", tracking);
        r.push(
            "final_error",
            final_error(truth, Some(p.request.phi_end), p.request.psi_end),
        );
        let mut choice = Report::default();
        choice.number("phi", phi_t1).number("phi_dot", phi_dot_t1);
        r.push("chosen_t1_state", ReportValue::Map(choice));
        let mut times = Report::default();
        times
            .number("t1", p.t1())
            .number("t2", p.t2())
            .number("t3", p.positioning_time());
        r.push("periods", ReportValue::Map(times));
        r
    }
}
