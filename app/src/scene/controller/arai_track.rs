//! `kind = "arai_track"`: joint 2 along Arai eq. 14 from rest to `psi_end` in `duration`
//! (`T2 - T1`), brake released, feedforward from the tables of Sec. III-C (Fig. 7).

use super::arai_common::{
    GainsSpec, LawSpec, ModelSpec, check_h2, check_pole, default_h2, law, schedule,
};
use super::{Context, ControllerSettings, Goal, Scoring};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, finite, limits, positive};
use serde::Deserialize;
use underarm_control::Controller;
use underarm_control::arai::trajectory::{ENGAGE_WINDOW, RELEASE_WINDOW, check_controllable};
use underarm_control::arai::{PlanError, PsiTrajectory, TrackController};

#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct AraiTrackSpec {
    pub psi_end: Angle,
    /// `T2 - T1`, s, brake windows included.
    pub duration: f64,
    #[serde(default)]
    pub law: LawSpec,
    /// Closed-loop triple pole, rad/s (the paper: 41.5).
    #[serde(default = "default_pole")]
    pub pole: f64,
    #[serde(default)]
    pub gains: GainsSpec,
    #[serde(default = "default_h2")]
    pub h2: f64,
    #[serde(default)]
    pub model: ModelSpec,
}

fn default_pole() -> f64 {
    41.5
}

impl ControllerSettings for AraiTrackSpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        finite("psi_end", self.psi_end.0)?;
        let rows = positive("duration", self.duration)? / ctx.control_period;
        if rows > limits::MAX_PLAN_ROWS {
            return Err(FieldError::new(
                "duration",
                format!(
                    "expected a plan of at most {:e} control periods (its precomputed table), \
                     got {rows:e}",
                    limits::MAX_PLAN_ROWS
                ),
            ));
        }
        check_pole(self.pole)?;
        check_h2(self.h2)
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::papers_arm(scene, "arai_track")?;
        let model = self.model.model(scene);
        let start = scene.initial;
        let windows = RELEASE_WINDOW + ENGAGE_WINDOW;
        let motion = self.duration - windows;
        if motion <= 0.0 {
            return Err(PlanError::TooShort {
                psi0: start.psi,
                psi_end: self.psi_end.0,
                motion,
                duration: self.duration,
                windows,
            }
            .into());
        }
        check_controllable(&model, start.psi, self.psi_end.0)?;
        let trajectory = PsiTrajectory {
            psi0: start.psi,
            psi_end: self.psi_end.0,
            motion,
        };
        let controller = TrackController::new(
            model,
            law(self.law, self.h2),
            schedule(self.gains, &model, start.psi, self.pole),
            scene.timing.control_period,
            &start,
            trajectory,
        );
        let (row, needed) = controller.table().peak_torque();
        if needed > scene.actuator.torque_limit {
            return Err(PlanError::TorqueLimit {
                needed,
                limit: scene.actuator.torque_limit,
                t: row as f64 * scene.timing.control_period,
                period: "the feedforward of eq. 4",
            }
            .into());
        }
        Ok(Box::new(controller))
    }

    fn scoring(&self) -> Scoring {
        Scoring::AraiFinal
    }

    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        super::arai_common::choices(key)
    }

    fn goal(&self) -> Goal {
        Goal {
            joints: [None, Some(self.psi_end.0)],
            phase: None,
        }
    }
}
