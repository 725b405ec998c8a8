//! Trajectory tracking of Fig. 7: joint 2 along Arai eq. 14 from rest, brake released
//! throughout, feedforward from the tables of Sec. III-C plus a feedback law.

use super::feedback::{Desired, Law, PassiveFeedback};
use super::gains::GainSchedule;
use super::report::final_error;
use super::table::PassiveTable;
use super::trajectory::PsiTrajectory;
use crate::interface::{BrakeCommand, Command, Controller, Measurement, Report};
use crate::model::{ArmModel, ArmState};

/// Joint 2 along Arai eq. 14 with the brake released (Fig. 7); `kind = "arai_track"`.
pub struct TrackController {
    table: PassiveTable,
    feedback: PassiveFeedback,
    row: usize,
}

impl TrackController {
    /// Tracks `trajectory` (starting at `T1 = 0`) from the rest state `start`.
    pub fn new(
        model: ArmModel,
        law: Law,
        schedule: GainSchedule,
        dt: f64,
        start: &ArmState,
        trajectory: PsiTrajectory,
    ) -> Self {
        TrackController {
            table: PassiveTable::build(&model, trajectory, start.phi, 0.0, dt),
            feedback: PassiveFeedback::new(model, law, schedule, 1.0, dt),
            row: 0,
        }
    }

    /// The feedforward table it follows.
    pub fn table(&self) -> &PassiveTable {
        &self.table
    }
}

impl Controller for TrackController {
    fn channels(&self) -> Vec<String> {
        ["psi_d", "psi_dot_d", "phi_d", "phi_dot_d", "tau_ff"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        // Past T2 the last row holds.
        self.row = ((m.t / self.table.dt).round() as usize).min(self.table.len() - 1);
        let t = &self.table;
        let k = self.row;
        let d = Desired {
            psi: t.psi_d[k],
            psi_dot: t.psi_dot_d[k],
            phi_dot: t.phi_dot_d[k],
            tau: t.tau[k],
        };
        Command {
            torque: self.feedback.torque(&d, m),
            torque2: 0.0,
            brake: BrakeCommand::Release,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        let (t, k) = (&self.table, self.row);
        values.extend([
            t.psi_d[k],
            t.psi_dot_d[k],
            t.phi_d[k],
            t.phi_dot_d[k],
            t.tau[k],
        ]);
    }

    fn phase(&self) -> &'static str {
        if self.row + 1 < self.table.len() {
            "track"
        } else {
            "hold"
        }
    }

    fn report(&self, truth: &[ArmState], _control_period: f64) -> Report {
        let t = &self.table;
        let worst = truth
            .iter()
            .enumerate()
            .map(|(k, s)| (s.psi - t.psi_d[k.min(t.len() - 1)]).abs())
            .fold(0.0, f64::max);
        let mut r = Report::default();
        r.number("max_tracking_error", worst);
        r.push(
            "final_error",
            final_error(truth, None, t.trajectory.psi_end),
        );
        r
    }
}
