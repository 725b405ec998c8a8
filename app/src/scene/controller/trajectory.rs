//! `kind = "trajectory"`: tracking a reference trajectory from a CSV file
//! (read by `trajectory_file.rs`), with the file's gains, time-varying LQR or
//! none, and optionally an LQR holding the last state after the end.

use super::lqr::{actuation, check_weights, weights};
use super::{Context, ControllerSettings, Goal, Scoring, trajectory_file};
use crate::scene::{FieldError, Refusal, Scene, non_negative, positive};
use serde::Deserialize;
use underarm_control::lqr::{Feedback, LqrError, Reference, Tracking};
use underarm_control::{ArmState, Controller};

/// `[controller]` for `kind = "trajectory"`.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct TrajectorySpec {
    /// `file`: the reference's CSV file, relative to the scene's folder.
    pub file: String,
    /// `gains`: where the feedback gains come from; default: `"none"`.
    #[serde(default)]
    pub gains: GainsKind,
    /// `q`: the state's weights `[phi, psi, phi', psi']` for `gains = "tvlqr"` and
    /// `then = "lqr"` (not negative; no default: they need it).
    pub q: Option<[f64; 4]>,
    /// `r`: one weight per motor, for the same (positive; no default).
    pub r: Option<Vec<f64>>,
    /// `qf`: the final cost's weights for `gains = "tvlqr"`; default: `q`.
    pub qf: Option<[f64; 4]>,
    /// `then`: what follows the reference's end; default: its last sample held (feedforward
    /// and gains).
    pub then: Option<Then>,
    /// `band`: the half-width of the arrival band on both angles for `then = "lqr"`, rad;
    /// default: 1e-3.
    #[serde(default = "default_band")]
    pub band: f64,
    /// The file's samples, read by `check`.
    #[serde(skip)]
    pub reference: Reference,
}

/// `gains = "file" | "tvlqr" | "none"`.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GainsKind {
    /// `"file"`: the file's `K`, `k` columns, `u = tau + K (x - x_ref) + k`.
    File,
    /// `"tvlqr"`: time-varying LQR along the reference from `q`, `r`, `qf`.
    Tvlqr,
    /// `"none"` (the default): the feedforward alone.
    #[default]
    None,
}

/// `then = "lqr"`: an LQR holds the reference's last state after its end.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Then {
    /// `"lqr"`, with `q` and `r`.
    Lqr,
}

fn default_band() -> f64 {
    1e-3
}

impl TrajectorySpec {
    fn needs_weights(&self) -> bool {
        self.gains == GainsKind::Tvlqr || self.then.is_some()
    }
}

impl ControllerSettings for TrajectorySpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        self.reference = trajectory_file::read(&ctx.dir.join(&self.file))
            .map_err(|e| FieldError::new("file", e))?;
        if self.gains == GainsKind::File && self.reference.gains.is_none() {
            return Err(FieldError::new(
                "gains",
                "`gains = \"file\"` needs the file's K11..K24, k1, k2 columns, and it has none",
            ));
        }
        if self.needs_weights() {
            let (Some(q), Some(r)) = (&self.q, &self.r) else {
                let key = if self.q.is_none() { "q" } else { "r" };
                return Err(FieldError::new(
                    key,
                    "`gains = \"tvlqr\"` and `then = \"lqr\"` need the weights `q` and `r`",
                ));
            };
            check_weights("", q, r)?;
        }
        if let Some(qf) = &self.qf {
            for (i, v) in qf.iter().enumerate() {
                non_negative(&format!("qf[{i}]"), *v)?;
            }
        }
        positive("band", self.band)?;
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        let act = actuation(scene);
        for j in 0..2 {
            if act.0[j] {
                continue;
            }
            if let Some(i) = self.reference.tau.iter().position(|t| t[j] != 0.0) {
                return Err(Refusal::at(
                    "controller.file",
                    "torque_on_undriven_joint",
                    format!(
                        "sample {} of the file gives joint {} a torque of {} N m, and it has no \
                         motor",
                        i + 1,
                        j + 1,
                        self.reference.tau[i][j]
                    ),
                ));
            }
        }
        let w = match (&self.q, &self.r) {
            (Some(q), Some(r)) => Some(weights(scene, *q, r)?),
            _ if self.needs_weights() => {
                return Err(Refusal::at(
                    "controller.q",
                    "missing_weights",
                    "`gains = \"tvlqr\"` and `then = \"lqr\"` need the weights `q` and `r`",
                ));
            }
            _ => None,
        };
        let feedback = match (self.gains, &w) {
            (GainsKind::File, _) => Feedback::File,
            (GainsKind::Tvlqr, Some(w)) => Feedback::Tvlqr {
                weights: w.clone(),
                qf: self.qf.unwrap_or(w.q),
            },
            _ => Feedback::None,
        };
        let then = self.then.and(w);
        let model = scene.arm.model();
        let c = Tracking::new(
            &model,
            act,
            self.reference.clone(),
            feedback,
            then,
            self.band,
        )
        .map_err(|e| {
            let key = match e {
                LqrError::NoSolution => "controller.q",
                _ => "controller.then",
            };
            Refusal::new(Some(key.into()), e)
        })?;
        Ok(Box::new(c))
    }

    fn scoring(&self) -> Scoring {
        if self.then.is_some() {
            let [phi, psi, phi_dot, psi_dot] = self.reference.x.last().copied().unwrap_or_default();
            Scoring::Goal(ArmState {
                phi,
                psi,
                phi_dot,
                psi_dot,
            })
        } else {
            Scoring::Reference
        }
    }

    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        match key {
            "gains" => Some(&["file", "tvlqr", "none"]),
            "then" => Some(&["lqr"]),
            _ => None,
        }
    }

    fn goal(&self) -> Goal {
        let last = self.reference.x.last().copied().unwrap_or_default();
        Goal {
            joints: [Some(last[0]), Some(last[1])],
            phase: None,
        }
    }
}
