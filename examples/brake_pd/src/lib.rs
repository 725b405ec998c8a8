//! A controller kind written outside underarm: `kind = "brake_pd"`, a joint-1 PD to a set point
//! with a brake schedule on joint 2 (released in one time window, held otherwise).
//!
//! [`BrakePdSettings`] is the `[controller]` table; [`registry`] adds the kind to the project's
//! own. `src/main.rs` starts the project's command line with it; `tests/library.rs` runs it
//! through the library.

use serde::Deserialize;
use underarm::scene::angle::Angle;
use underarm::scene::controller::{Context, Goal, Targets};
use underarm::scene::{ControllerSettings, FieldError, Refusal, Registry, Scene};
use underarm::scene::{finite, non_negative};
use underarm_control::{BrakeCommand, Command, Controller, Measurement};

/// The project's kinds and `brake_pd`.
pub fn registry() -> Registry {
    let mut kinds = Registry::builtin();
    kinds.register::<BrakePdSettings>("brake_pd");
    kinds
}

/// `[controller] kind = "brake_pd"`.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct BrakePdSettings {
    /// Joint 1's set point (`"pi/4"`, `"1 rad"`, or radians).
    pub setpoint: Angle,
    /// Gains of `tau = kp (setpoint - phi) - kd phi'`.
    pub kp: f64,
    /// The damping gain of the same law, N m s/rad.
    pub kd: f64,
    /// `[from, to]`, s: the brake is released from `from` until `to` (none: held throughout).
    #[serde(default)]
    pub release: Option<[f64; 2]>,
}

impl ControllerSettings for BrakePdSettings {
    fn check(&mut self, _: &Context) -> Result<(), FieldError> {
        finite("setpoint", self.setpoint.0)?;
        non_negative("kp", self.kp)?;
        non_negative("kd", self.kd)?;
        if let Some([from, to]) = self.release {
            non_negative("release", from)?;
            if finite("release", to)? < from {
                return Err(FieldError::new(
                    "release",
                    format!("expected [from, to] with 0 <= from <= to, got [{from}, {to}]"),
                ));
            }
        }
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        if self.release.is_some() && scene.brake.is_none() {
            return Err(Refusal::at(
                "controller.release",
                "needs_brake",
                "a brake schedule needs a [brake] table",
            ));
        }
        Ok(Box::new(BrakePd {
            phi_d: self.setpoint.0,
            kp: self.kp,
            kd: self.kd,
            release: self.release,
            brake: BrakeCommand::Engage,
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

/// The controller: sees only the measurement, as on the hardware.
pub struct BrakePd {
    phi_d: f64,
    kp: f64,
    kd: f64,
    release: Option<[f64; 2]>,
    /// The brake command of the step just taken.
    brake: BrakeCommand,
}

impl Controller for BrakePd {
    fn channels(&self) -> Vec<String> {
        vec!["phi_d".into(), "released".into()]
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let released = self
            .release
            .is_some_and(|[from, to]| from <= m.t && m.t < to);
        self.brake = if released {
            BrakeCommand::Release
        } else {
            BrakeCommand::Engage
        };
        Command {
            torque: self.kp * (self.phi_d - m.phi) - self.kd * m.phi_dot,
            torque2: 0.0,
            brake: self.brake,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.push(self.phi_d);
        values.push(f64::from(u8::from(self.brake == BrakeCommand::Release)));
    }

    fn phase(&self) -> &'static str {
        match self.brake {
            BrakeCommand::Release => "swing",
            BrakeCommand::Engage => "hold",
        }
    }
}
