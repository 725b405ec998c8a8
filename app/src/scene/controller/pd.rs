//! `kind = "pd"`: joint-1 PD to a set point.

use super::{Context, ControllerSettings, Goal, Targets};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, finite, non_negative};
use serde::Deserialize;
use underarm_control::pd::Pd;
use underarm_control::{BrakeCommand, Controller};

/// `[controller]` for `kind = "pd"`: joint-1 PD to a set point.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct PdSpec {
    /// Joint 1's set point `phi_d`, rad.
    pub setpoint: Angle,
    /// Position gain, N m/rad (not negative).
    pub kp: f64,
    /// Rate gain, N m s/rad (not negative).
    pub kd: f64,
    /// Hold joint 2 with the brake throughout (default: released).
    #[serde(default)]
    pub hold: bool,
}

impl ControllerSettings for PdSpec {
    fn check(&mut self, _: &Context) -> Result<(), FieldError> {
        finite("setpoint", self.setpoint.0)?;
        non_negative("kp", self.kp)?;
        non_negative("kd", self.kd)?;
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::joint1_driven(scene, "pd")?;
        let brake = if self.hold {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        };
        Ok(Box::new(Pd {
            phi_d: self.setpoint.0,
            kp: self.kp,
            kd: self.kd,
            brake,
        }))
    }

    fn targets(&self) -> Targets {
        Targets {
            phi: Some("setpoint"),
            psi: None,
        }
    }

    fn goal(&self) -> Goal {
        Goal {
            joints: [Some(self.setpoint.0), None],
            phase: None,
        }
    }
}
