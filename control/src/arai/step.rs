//! The step test of Fig. 6: joint 2 from rest to `psi0 + psi_step`, brake released, under law
//! A(5), A(8) or the observer.

use super::feedback::{Desired, Law, PassiveFeedback};
use super::gains::GainSchedule;
use super::report::{TAIL, final_error, tail_peak_to_peak, tail_ringing};
use crate::interface::{BrakeCommand, Command, Controller, Measurement, Report};
use crate::model::{ArmModel, ArmState};

#[derive(Clone, Copy, Debug, PartialEq)]
/// The step test's settings.
pub struct StepConfig {
    /// The passive-joint law.
    pub law: Law,
    /// How its gains follow `psi`.
    pub schedule: GainSchedule,
    /// Multiplies `Kp` (the paper's "ten times the position gain").
    pub kp_factor: f64,
    /// The step in `psi_d`, rad.
    pub psi_step: f64,
    /// When the step is applied, s.
    pub t_step: f64,
}

/// The step response of Fig. 6 under a feedback law; `kind = "arai_step"`.
pub struct StepController {
    config: StepConfig,
    feedback: PassiveFeedback,
    psi0: f64,
    psi_d: f64,
}

impl StepController {
    /// From rest at `start`, control period `dt` (s).
    pub fn new(model: ArmModel, config: StepConfig, dt: f64, start: &ArmState) -> Self {
        StepController {
            config,
            feedback: PassiveFeedback::new(
                model,
                config.law,
                config.schedule,
                config.kp_factor,
                dt,
            ),
            psi0: start.psi,
            psi_d: start.psi,
        }
    }
}

impl Controller for StepController {
    fn channels(&self) -> Vec<String> {
        vec!["psi_d".into()]
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let stepped = m.t + 1e-9 >= self.config.t_step;
        self.psi_d = self.psi0 + if stepped { self.config.psi_step } else { 0.0 };
        // A rest-to-rest step: psi''_d = 0 and, integrating eq. 3 from rest, phi'_d = 0, so
        // eq. 4 gives no feedforward.
        let d = Desired {
            psi: self.psi_d,
            psi_dot: 0.0,
            phi_dot: 0.0,
            tau: 0.0,
        };
        Command {
            torque: self.feedback.torque(&d, m),
            torque2: 0.0,
            brake: BrakeCommand::Release,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.push(self.psi_d);
    }

    fn report(&self, truth: &[ArmState], control_period: f64) -> Report {
        let mut r = Report::default();
        r.push(
            "final_error",
            final_error(truth, None, self.psi0 + self.config.psi_step),
        );
        r.number(
            "psi_peak_to_peak_tail",
            tail_peak_to_peak(truth, control_period, 0),
        );
        r.number(
            "psi_peak_to_peak_prior",
            tail_peak_to_peak(truth, control_period, 1),
        );
        r.number("psi_ringing_tail", tail_ringing(truth, control_period, 0));
        r.number("psi_ringing_prior", tail_ringing(truth, control_period, 1));
        r.number("tail_window", TAIL);
        r
    }
}
