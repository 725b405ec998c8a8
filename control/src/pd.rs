//! Joint-1 PD control to a set point: `tau = kp (phi_d - phi) - kd phi'`.

use crate::interface::{BrakeCommand, Command, Controller, Measurement, TruthRead};

/// PD on joint 1 (`kind = "pd"`), the brake held as set.
pub struct Pd {
    /// The set point `phi_d`, rad.
    pub phi_d: f64,
    /// Position gain, N m/rad.
    pub kp: f64,
    /// Rate gain, N m s/rad.
    pub kd: f64,
    /// The brake's command throughout.
    pub brake: BrakeCommand,
}

impl Controller for Pd {
    fn channels(&self) -> Vec<String> {
        vec!["phi_d".into()]
    }

    fn step(&mut self, m: &Measurement) -> Command {
        Command {
            torque: self.kp * (self.phi_d - m.phi) - self.kd * m.phi_dot,
            torque2: 0.0,
            brake: self.brake,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.push(self.phi_d);
    }

    fn reads_truth(&self) -> TruthRead {
        TruthRead::Nothing
    }
}
