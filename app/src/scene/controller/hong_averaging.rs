//! `kind = "hong_averaging"`: a fixed vibration with the averaged system integrated beside the
//! arm (Hong Figs. 2-4, 9): both are in the trace, the summary says how far they part.

use super::hong_model::ModelSpec;
use super::hong_vibration::{default_kp, default_kv};
use super::{Context, ControllerSettings, Scoring};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, positive};
use serde::Deserialize;
use underarm_control::Controller;
use underarm_control::hong::{Gains, HongAveraging};

#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct HongAveragingSpec {
    pub alpha: f64,
    /// rad/s; a number or a multiple of pi (`"4pi"`).
    pub omega: Angle,
    /// The deviation of the once-per-period samples over which the run says the averaged model
    /// fails, rad.
    #[serde(default = "default_bound")]
    pub bound: f64,
    #[serde(default = "default_kp")]
    pub kp: f64,
    #[serde(default = "default_kv")]
    pub kv: f64,
    #[serde(default)]
    pub model: ModelSpec,
}

fn default_bound() -> f64 {
    0.05
}

impl ControllerSettings for HongAveragingSpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        positive("alpha", self.alpha)?;
        super::hong_model::vibration_frequency("omega", self.omega.0, ctx.control_period)?;
        positive("bound", self.bound)?;
        positive("kp", self.kp)?;
        positive("kv", self.kv)?;
        self.model.check()
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::papers_arm(scene, "hong_averaging")?;
        let model = self.model.model(scene);
        let gains = Gains {
            kp: self.kp,
            kv: self.kv,
        };
        let (phi_d, dt) = (scene.initial.phi, scene.timing.control_period);
        Ok(Box::new(HongAveraging::new(
            model,
            gains,
            phi_d,
            self.alpha,
            self.omega.0,
            dt,
            self.bound,
        )))
    }

    fn scoring(&self) -> Scoring {
        Scoring::AveragedModel
    }
}
