//! `kind = "lqr"`: LQR to a goal state on the linearization of the scene's arm.

use super::{Context, ControllerSettings, Goal, Scoring, Targets};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, JointMode, Refusal, Scene, finite, non_negative, positive};
use serde::Deserialize;
use underarm_control::dynamics::Actuation;
use underarm_control::lqr::{Lqr, LqrError, Weights};
use underarm_control::{ArmState, Controller};

/// `[controller]` for `kind = "lqr"`: LQR to `goal`.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct LqrSpec {
    /// `goal = { phi, psi }`: the state to bring the arm to and hold (an equilibrium).
    pub goal: GoalSpec,
    /// `q`: the state's weights `[phi, psi, phi', psi']` (not negative).
    pub q: [f64; 4],
    /// `r`: one weight per motor, from the base out (positive).
    pub r: Vec<f64>,
    /// `band`: the half-width of the arrival band on both angles, rad; default: 1e-3.
    #[serde(default = "default_band")]
    pub band: f64,
}

/// The goal state: angles, rates zero unless given.
#[derive(Deserialize, Clone, Copy, Debug)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// Joint 1's angle, rad or `"pi"`-like.
    pub phi: Angle,
    /// Joint 2's angle relative to link 1.
    pub psi: Angle,
    /// Joint 1's rate, rad/s; default: 0.
    #[serde(default)]
    pub phi_dot: f64,
    /// Joint 2's rate, rad/s; default: 0.
    #[serde(default)]
    pub psi_dot: f64,
}

impl GoalSpec {
    fn state(&self) -> ArmState {
        ArmState {
            phi: self.phi.0,
            psi: self.psi.0,
            phi_dot: self.phi_dot,
            psi_dot: self.psi_dot,
        }
    }
}

/// The arrival band's default half-width, rad: the issue's balance criterion.
fn default_band() -> f64 {
    1e-3
}

/// The scene's driven joints (`mode = "motor"`).
pub(super) fn actuation(scene: &Scene) -> Actuation {
    Actuation(scene.joints.map(|m| m == JointMode::Motor))
}

/// Checks `q` (not negative) and `r` (positive), keys `q[i]`, `r[i]` under `prefix`.
pub(super) fn check_weights(prefix: &str, q: &[f64; 4], r: &[f64]) -> Result<(), FieldError> {
    for (i, v) in q.iter().enumerate() {
        non_negative(&format!("{prefix}q[{i}]"), *v)?;
    }
    for (i, v) in r.iter().enumerate() {
        positive(&format!("{prefix}r[{i}]"), *v)?;
    }
    Ok(())
}

/// The weights for `scene`'s motors, refused where `r` has not one weight per motor.
pub(super) fn weights(scene: &Scene, q: [f64; 4], r: &[f64]) -> Result<Weights, Refusal> {
    let motors = actuation(scene).motors();
    if r.len() != motors {
        return Err(Refusal::at(
            "controller.r",
            "weights_per_motor",
            format!(
                "expected one weight per motor: the arm has {motors}, `r` has {}",
                r.len()
            ),
        ));
    }
    Ok(Weights { q, r: r.to_vec() })
}

/// The scene key an LQR refusal is about.
pub(super) fn refusal(e: LqrError) -> Refusal {
    let key = match e {
        LqrError::NoSolution => "controller.q",
        LqrError::NotStabilizable { .. } | LqrError::NotEquilibrium { .. } => "controller.goal",
    };
    Refusal::new(Some(key.into()), e)
}

impl ControllerSettings for LqrSpec {
    fn check(&mut self, _: &Context) -> Result<(), FieldError> {
        finite("goal.phi", self.goal.phi.0)?;
        finite("goal.psi", self.goal.psi.0)?;
        finite("goal.phi_dot", self.goal.phi_dot)?;
        finite("goal.psi_dot", self.goal.psi_dot)?;
        check_weights("", &self.q, &self.r)?;
        positive("band", self.band)?;
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        let w = weights(scene, self.q, &self.r)?;
        let model = scene.arm.model();
        let lqr = Lqr::new(&model, actuation(scene), self.goal.state(), &w, self.band)
            .map_err(refusal)?;
        Ok(Box::new(lqr))
    }

    fn scoring(&self) -> Scoring {
        Scoring::Goal(self.goal.state())
    }

    fn targets(&self) -> Targets {
        Targets {
            phi: Some("goal.phi"),
            psi: Some("goal.psi"),
        }
    }

    fn goal(&self) -> Goal {
        Goal {
            joints: [Some(self.goal.phi.0), Some(self.goal.psi.0)],
            phase: None,
        }
    }
}
