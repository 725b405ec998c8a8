//! The `[controller]` table: one variant per `kind`, each in its own file, each turning its
//! settings into a [`Controller`] for a scene.

mod arai_common;
mod arai_ptp;
mod arai_step;
mod arai_track;
mod hong_averaging;
mod hong_model;
mod hong_vibration;
mod open_loop;
mod pd;

use super::Scene;
use super::error::{FieldError, Refusal, SceneError, Source};
use serde::de::DeserializeOwned;
use std::path::Path;
use toml::Spanned;
use toml::de::DeTable;
use underarm_control::Controller;

pub use arai_common::{GainsSpec, LawSpec, ModelSpec};
pub use arai_ptp::AraiPtpSpec;
pub use arai_step::AraiStepSpec;
pub use arai_track::AraiTrackSpec;
pub use hong_averaging::HongAveragingSpec;
pub use hong_vibration::{CompensationSpec, FeedbackSpec, HongVibrationSpec};
pub use open_loop::{OpenLoopSpec, SignalSpec};
pub use pd::PdSpec;

/// What a controller's settings may need while they are checked.
pub struct Context<'a> {
    /// The scene file's folder (for tables a setting names).
    pub dir: &'a Path,
}

/// One kind of controller's settings.
pub trait ControllerSettings: DeserializeOwned {
    /// Checks values (and loads any file they name); keys are relative to `[controller]`.
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError>;

    /// The controller for a run of `scene`, or why the plan is refused.
    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal>;
}

#[derive(Clone, Debug)]
pub enum ControllerSpec {
    OpenLoop(OpenLoopSpec),
    Pd(PdSpec),
    AraiPtp(AraiPtpSpec),
    AraiTrack(AraiTrackSpec),
    AraiStep(AraiStepSpec),
    HongVibration(HongVibrationSpec),
    HongAveraging(HongAveragingSpec),
}

impl ControllerSpec {
    pub const KINDS: &[&str] = &[
        "open_loop",
        "pd",
        "arai_ptp",
        "arai_track",
        "arai_step",
        "hong_vibration",
        "hong_averaging",
    ];

    pub fn kind(&self) -> &'static str {
        match self {
            ControllerSpec::OpenLoop(_) => "open_loop",
            ControllerSpec::Pd(_) => "pd",
            ControllerSpec::AraiPtp(_) => "arai_ptp",
            ControllerSpec::AraiTrack(_) => "arai_track",
            ControllerSpec::AraiStep(_) => "arai_step",
            ControllerSpec::HongVibration(_) => "hong_vibration",
            ControllerSpec::HongAveraging(_) => "hong_averaging",
        }
    }

    pub fn parse(
        kind: &str,
        table: Spanned<DeTable<'_>>,
        ctx: &Context,
        src: &Source,
    ) -> Result<Self, SceneError> {
        match kind {
            "open_loop" => settings(table, ctx, src).map(ControllerSpec::OpenLoop),
            "pd" => settings(table, ctx, src).map(ControllerSpec::Pd),
            "arai_ptp" => settings(table, ctx, src).map(ControllerSpec::AraiPtp),
            "arai_track" => settings(table, ctx, src).map(ControllerSpec::AraiTrack),
            "arai_step" => settings(table, ctx, src).map(ControllerSpec::AraiStep),
            "hong_vibration" => settings(table, ctx, src).map(ControllerSpec::HongVibration),
            "hong_averaging" => settings(table, ctx, src).map(ControllerSpec::HongAveraging),
            other => Err(src.error(FieldError::new(
                "controller.kind",
                format!(
                    "unknown controller `{other}`: expected one of {}",
                    Self::KINDS.join(", ")
                ),
            ))),
        }
    }

    pub fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        match self {
            ControllerSpec::OpenLoop(s) => s.build(scene),
            ControllerSpec::Pd(s) => s.build(scene),
            ControllerSpec::AraiPtp(s) => s.build(scene),
            ControllerSpec::AraiTrack(s) => s.build(scene),
            ControllerSpec::AraiStep(s) => s.build(scene),
            ControllerSpec::HongVibration(s) => s.build(scene),
            ControllerSpec::HongAveraging(s) => s.build(scene),
        }
    }
}

fn settings<T: ControllerSettings>(
    table: Spanned<DeTable<'_>>,
    ctx: &Context,
    src: &Source,
) -> Result<T, SceneError> {
    let mut s: T = serde_path_to_error::deserialize(toml::Deserializer::from(table))
        .map_err(|e| src.serde_error("controller", e))?;
    s.check(ctx).map_err(|e| {
        src.error(FieldError {
            key: format!("controller.{}", e.key),
            message: e.message,
        })
    })?;
    Ok(s)
}
