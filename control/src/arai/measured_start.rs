//! Arai's PTP move planned from where the encoders put the arm at the first control period,
//! not from the scene's nominal start: a real controller knows only its readings.

use super::ptp::PtpController;
use super::report::final_error;
use crate::interface::{
    Aim, BrakeCommand, Command, Controller, Measurement, Report, ReportValue, TruthRead,
};
use crate::model::ArmState;

/// Plans the move from a measured start `(phi0, psi0)`, or says in a sentence why it cannot.
pub type Replan = Box<dyn Fn(f64, f64) -> Result<PtpController, String> + Send>;

/// A [`PtpController`] planned for the nominal start, re-planned at the first control period
/// where a reading is a whole `tolerance` or more off that start (an encoder's reading puts
/// the joint within one count of it, so a nominal start within a count is as good as the
/// reading, and its plan is kept). A refused re-plan leaves the arm where it is, the brake
/// holding and no torque, and the report says why (`refused`).
pub struct MeasuredStart {
    ptp: PtpController,
    replan: Option<Replan>,
    tolerance: [f64; 2],
    /// The start re-planned from, where it was.
    replanned: Option<[f64; 2]>,
    /// The re-plan's refusal and the reading it was asked for.
    refused: Option<(String, [f64; 2])>,
}

impl MeasuredStart {
    /// `nominal` is planned for the scene's start; `tolerance` is `[phi, psi]`, rad (one count
    /// of each encoder).
    pub fn new(nominal: PtpController, tolerance: [f64; 2], replan: Replan) -> Self {
        MeasuredStart {
            ptp: nominal,
            replan: Some(replan),
            tolerance,
            replanned: None,
            refused: None,
        }
    }

    /// The controller that runs the move (the nominal one until a re-plan replaces it).
    pub fn ptp(&self) -> &PtpController {
        &self.ptp
    }

    /// The start the move was re-planned from, if it was.
    pub fn replanned_from(&self) -> Option<[f64; 2]> {
        self.replanned
    }

    /// Why the re-plan was refused, if it was.
    pub fn refusal(&self) -> Option<&str> {
        self.refused.as_ref().map(|(why, _)| why.as_str())
    }

    fn first(&mut self, m: &Measurement) {
        let Some(replan) = self.replan.take() else {
            return;
        };
        let r = self.ptp.plan().request;
        let off = [(m.phi - r.phi0).abs(), (m.psi - r.psi0).abs()];
        if off[0] < self.tolerance[0] && off[1] < self.tolerance[1] {
            return;
        }
        match replan(m.phi, m.psi) {
            Ok(c) => {
                self.ptp = c;
                self.replanned = Some([m.phi, m.psi]);
            }
            Err(why) => self.refused = Some((why, [m.phi, m.psi])),
        }
    }
}

impl Controller for MeasuredStart {
    fn channels(&self) -> Vec<String> {
        self.ptp.channels()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        self.first(m);
        if self.refused.is_some() {
            return Command {
                torque: 0.0,
                torque2: 0.0,
                brake: BrakeCommand::Engage,
            };
        }
        self.ptp.step(m)
    }

    fn record(&self, values: &mut Vec<f64>) {
        match self.refused {
            Some((_, [phi, psi])) => values.extend([phi, psi, 0.0, 0.0, 0.0]),
            None => self.ptp.record(values),
        }
    }

    fn phase(&self) -> &'static str {
        if self.refused.is_some() {
            "refused"
        } else {
            self.ptp.phase()
        }
    }

    fn aim(&self) -> Option<Aim> {
        self.ptp.aim()
    }

    /// Every boundary: a re-plan may lengthen periods (i) and (ii).
    fn reads_truth(&self) -> TruthRead {
        TruthRead::All
    }

    fn report(&self, truth: &[ArmState], control_period: f64) -> Report {
        let r = self.ptp.plan().request;
        if let Some((why, _)) = &self.refused {
            let mut report = Report::default();
            report.text("refused", why.clone());
            report.push(
                "final_error",
                final_error(truth, Some(r.phi_end), r.psi_end),
            );
            return report;
        }
        let mut report = self.ptp.report(truth, control_period);
        if let Some([phi, psi]) = self.replanned {
            let mut start = Report::default();
            start.number("phi", phi).number("psi", psi);
            report.push("replanned_from", ReportValue::Map(start));
        }
        report
    }
}
