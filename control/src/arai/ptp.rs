//! The three-period PTP controller (Arai Sec. III-D): (i) brake on, joint 1 to
//! `phi_d(T1), phi'_d(T1)`; (ii) brake off, joint 2 along eq. 14 under law A(8) (or another)
//! with the tables of Sec. III-C, engage commanded at `T2'`; (iii) brake on, joint 1 to
//! `phi_end`; then hold.

use super::feedback::{Desired, Law, PassiveFeedback};
use super::gains::GainSchedule;
use super::joint1::Joint1Feedback;
use super::plan::PtpPlan;
use super::profile::{PhiPoint, Transfer};
use super::report::final_error;
use crate::interface::{Aim, BrakeCommand, Command, Controller, Measurement, Report, ReportValue};
use crate::model::{ArmModel, ArmState};

pub struct PtpController {
    plan: PtpPlan,
    passive: PassiveFeedback,
    joint1: Joint1Feedback,
    /// Period (iii) from the measured `phi(T2)`: joint 1 drifts from `phi_d` while only
    /// joint 2 is under feedback, and a step in `phi_d` would kick the arm.
    period_iii: Option<Transfer>,
    period: Period,
    record: [f64; 5],
    band: [f64; 2],
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Period {
    I,
    Ii,
    Iii,
    Hold,
}

impl PtpController {
    /// `pole` places the triple poles of both the passive-joint law and joint-1 feedback.
    pub fn new(
        model: ArmModel,
        plan: PtpPlan,
        law: Law,
        schedule: GainSchedule,
        pole: f64,
        band: [f64; 2],
    ) -> Self {
        let dt = plan.request.dt;
        PtpController {
            passive: PassiveFeedback::new(model, law, schedule, 1.0, dt),
            joint1: Joint1Feedback::new(model, pole, dt),
            plan,
            period_iii: None,
            period: Period::I,
            record: [0.0; 5],
            band,
        }
    }

    pub fn plan(&self) -> &PtpPlan {
        &self.plan
    }

    fn joint1_torque(&mut self, d: PhiPoint, m: &Measurement) -> f64 {
        let psi = if self.period == Period::I {
            self.plan.request.psi0
        } else {
            self.plan.request.psi_end
        };
        self.record = [d.phi, psi, d.phi_dot, 0.0, 0.0];
        self.joint1.torque(&d, m)
    }
}

impl Controller for PtpController {
    fn channels(&self) -> Vec<String> {
        ["phi_d", "psi_d", "phi_dot_d", "psi_dot_d", "tau_ff"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let dt = self.plan.request.dt;
        let k = (m.t / dt).round() as usize;
        let [ni, nii, niii] = self.plan.steps;
        self.period = if k < ni {
            Period::I
        } else if k < ni + nii {
            Period::Ii
        } else if k < ni + nii + niii {
            Period::Iii
        } else {
            Period::Hold
        };
        match self.period {
            Period::I => {
                let d = self.plan.period_i.at(k as f64 * dt);
                Command {
                    torque: self.joint1_torque(d, m),
                    brake: BrakeCommand::Engage,
                }
            }
            Period::Ii => {
                let (t, row) = (&self.plan.table, k - ni);
                let d = Desired {
                    psi: t.psi_d[row],
                    psi_dot: t.psi_dot_d[row],
                    phi_dot: t.phi_dot_d[row],
                    tau: t.tau[row],
                };
                self.record = [t.phi_d[row], d.psi, d.phi_dot, d.psi_dot, d.tau];
                let engage = row as f64 * dt + 1e-9 >= t.trajectory.t2p();
                let brake = if engage {
                    BrakeCommand::Engage
                } else {
                    BrakeCommand::Release
                };
                Command {
                    torque: self.passive.torque(&d, m),
                    brake,
                }
            }
            Period::Hold => Command {
                torque: {
                    let phi_end = self.plan.request.phi_end;
                    self.record = [phi_end, self.plan.request.psi_end, 0.0, 0.0, 0.0];
                    self.joint1.settle(phi_end, 0.5 * self.band[0], m)
                },
                brake: BrakeCommand::Engage,
            },
            Period::Iii => {
                let p = &self.plan.period_iii;
                let tr = *self.period_iii.get_or_insert_with(|| {
                    Transfer::between(m.phi, p.v0, self.plan.request.phi_end, 0.0, p.duration)
                });
                let d = tr.at((k - ni - nii) as f64 * dt);
                Command {
                    torque: self.joint1_torque(d, m),
                    brake: BrakeCommand::Engage,
                }
            }
        }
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
