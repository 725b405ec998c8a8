//! `kind = "arai_step"`: the step response of Fig. 6 (joint 2 by `psi_step` from rest, brake
//! released) under law A(5), A(8) or the observer.

use super::arai_common::{
    GainsSpec, LawSpec, ModelSpec, check_h2, check_pole, default_h2, law, schedule,
};
use super::{Context, ControllerSettings, Goal, Scoring};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, finite, non_negative, positive};
use serde::Deserialize;
use underarm_control::Controller;
use underarm_control::arai::{StepConfig, StepController};

/// `[controller]` for `kind = "arai_step"`: joint 2's step response from rest (Arai Fig. 6).
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct AraiStepSpec {
    /// The step of joint 2's set point, rad.
    pub psi_step: Angle,
    /// `[controller] law`: the passive-joint feedback law (default: `"8"`, Arai eq. 8).
    #[serde(default)]
    pub law: LawSpec,
    /// Closed-loop triple pole, rad/s (the paper: 34.2).
    #[serde(default = "default_pole")]
    pub pole: f64,
    /// `[controller] gains`: scheduled or fixed gains (default: `"scheduled"`).
    #[serde(default)]
    pub gains: GainsSpec,
    /// Multiplies the position gain `Kp` (the paper's "ten times").
    #[serde(default = "one")]
    pub kp_factor: f64,
    /// The observer's pole (`law = "observer"`), rad/s.
    #[serde(default = "default_h2")]
    pub h2: f64,
    /// When the step is applied, s.
    #[serde(default)]
    pub t_step: f64,
    /// `[controller] model`: the arm the controller's model is built from (default: `"plant"`).
    #[serde(default)]
    pub model: ModelSpec,
}

fn default_pole() -> f64 {
    34.2
}

fn one() -> f64 {
    1.0
}

impl ControllerSettings for AraiStepSpec {
    fn check(&mut self, _: &Context) -> Result<(), FieldError> {
        finite("psi_step", self.psi_step.0)?;
        check_pole(self.pole)?;
        positive("kp_factor", self.kp_factor)?;
        check_h2(self.h2)?;
        non_negative("t_step", self.t_step)?;
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::papers_arm(scene, "arai_step")?;
        let model = self.model.model(scene);
        let psi0 = scene.initial.psi;
        underarm_control::arai::trajectory::check_controllable(
            &model,
            psi0,
            psi0 + self.psi_step.0,
        )?;
        let config = StepConfig {
            law: law(self.law, self.h2),
            schedule: schedule(self.gains, &model, psi0, self.pole),
            kp_factor: self.kp_factor,
            psi_step: self.psi_step.0,
            t_step: self.t_step,
        };
        Ok(Box::new(StepController::new(
            model,
            config,
            scene.timing.control_period,
            &scene.initial,
        )))
    }

    fn scoring(&self) -> Scoring {
        Scoring::AraiFinal
    }

    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        super::arai_common::choices(key)
    }

    fn goal(&self) -> Goal {
        Goal {
            joints: [None, Some(self.psi_step.0)],
            phase: None,
        }
    }
}
