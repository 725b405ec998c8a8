//! Settings shared by the Arai controllers: the feedback law, the gain schedule and the arm
//! the controller's model is built from.

use crate::scene::{FieldError, Scene, non_negative, positive};
use serde::Deserialize;
use underarm_control::ArmParams;
use underarm_control::arai::{GainSchedule, Law};
use underarm_control::model::ArmModel;

/// `law = "5" | "8" | "observer"` (Arai eq. 5, eq. 8, eq. 5 with the observer of eq. 12).
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
pub enum LawSpec {
    /// `"5"`: Arai eq. 5, with the measured `psi'`.
    #[serde(rename = "5")]
    A5,
    /// `"8"` (the default): Arai eq. 8, `-(M21/M22) Kv (phi'_d - phi')` for `Kv (psi'_d - psi')`.
    #[default]
    #[serde(rename = "8")]
    A8,
    /// `"observer"`: Arai eq. 5 with `psi'` from the observer of Arai eq. 12 (pole `-h2`).
    #[serde(rename = "observer")]
    Observer,
}

/// `gains = "scheduled"` (with `A(psi)`, the default) or `"fixed"` (at the start's `psi`).
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum GainsSpec {
    /// `"scheduled"`: recomputed each period from `A(psi)` at the measured `psi` (the default).
    #[default]
    Scheduled,
    /// `"fixed"`: taken from `A` at the start's `psi`.
    Fixed,
}

/// `model = "plant"` (the scene's arm, the default) or `"arai_table1"` (Table I, whatever the
/// plant is: a model-mismatch experiment).
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum ModelSpec {
    /// `"plant"`: the scene's arm (the default).
    #[default]
    Plant,
    /// `"arai_table1"`: Arai's Table I arm, whatever the plant is.
    AraiTable1,
}

impl ModelSpec {
    pub(crate) fn model(self, scene: &Scene) -> ArmModel {
        match self {
            ModelSpec::Plant => scene.arm.model(),
            ModelSpec::AraiTable1 => ArmParams::arai_table1().model(),
        }
    }
}

pub(crate) fn law(spec: LawSpec, h2: f64) -> Law {
    match spec {
        LawSpec::A5 => Law::A5,
        LawSpec::A8 => Law::A8,
        LawSpec::Observer => Law::Observer { h2 },
    }
}

pub(crate) fn schedule(spec: GainsSpec, model: &ArmModel, psi0: f64, pole: f64) -> GainSchedule {
    match spec {
        GainsSpec::Scheduled => GainSchedule::Scheduled { pole },
        GainsSpec::Fixed => GainSchedule::fixed_at(model, psi0, pole),
    }
}

pub(crate) fn check_pole(pole: f64) -> Result<(), FieldError> {
    positive("pole", pole).map(|_| ())
}

pub(crate) fn check_h2(h2: f64) -> Result<(), FieldError> {
    non_negative("h2", h2).map(|_| ())
}

/// The paper's observer pole when none is given, rad/s: a 100 rad/s (16 Hz) cut-off sits above
/// the closed loop's -34.2 and below the 1 kHz sampling.
pub(crate) fn default_h2() -> f64 {
    100.0
}

/// The words of the keys the Arai kinds share (`law`, `gains`, `model`), as the loader spells
/// them.
pub(super) fn choices(key: &str) -> Option<&'static [&'static str]> {
    match key {
        "law" => Some(&["5", "8", "observer"]),
        "gains" => Some(&["scheduled", "fixed"]),
        "model" => Some(&["plant", "arai_table1"]),
        _ => None,
    }
}
