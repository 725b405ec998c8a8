//! The scene file's TOML layout, as read (before defaults are resolved and values checked).

use super::angle::Angle;
use serde::Deserialize;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    pub name: String,
    pub duration: f64,
    pub control_period: Option<f64>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub arm: ArmFile,
    pub brake: Option<BrakeFile>,
    #[serde(default)]
    pub actuator: ActuatorFile,
    #[serde(default)]
    pub sensors: SensorsFile,
    #[serde(default)]
    pub initial: InitialFile,
    #[serde(default)]
    pub plant: PlantFile,
    #[serde(default)]
    pub output: OutputFile,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct ArmFile {
    #[serde(default)]
    pub link1: LinkFile,
    #[serde(default)]
    pub link2: LinkFile,
    #[serde(default)]
    pub joint1: Joint1File,
    #[serde(default)]
    pub joint2: Joint2File,
    pub gear: Option<GearFile>,
}

/// `[arm.gear]`: a compliant gear between the motor and link 1.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct GearFile {
    pub stiffness: f64,
    pub damping: f64,
    pub rotor_inertia: f64,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct LinkFile {
    pub length: Option<f64>,
    pub mass: Option<f64>,
    pub com: Option<f64>,
    pub inertia: Option<f64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct Joint1File {
    pub viscous: Option<f64>,
    pub coulomb: Option<f64>,
    pub rotor_inertia: Option<f64>,
}

#[derive(Deserialize, Debug, Default, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Joint2Mode {
    #[default]
    Free,
    Passive,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct Joint2File {
    #[serde(default)]
    pub mode: Joint2Mode,
    pub viscous: Option<f64>,
    pub coulomb: Option<f64>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct BrakeFile {
    pub holding_torque: Option<f64>,
    pub release_lag: Option<f64>,
    pub engage_lag: Option<f64>,
    #[serde(default)]
    pub initially: crate::brake::BrakeInitially,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct ActuatorFile {
    pub torque_limit: Option<f64>,
    pub delay: Option<u64>,
    pub torque_lag: Option<f64>,
    pub torque_noise: Option<f64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct SensorsFile {
    pub phi_counts_per_rev: Option<u64>,
    pub psi_counts_per_rev: Option<u64>,
    pub phi_count_phase: Option<f64>,
    pub psi_count_phase: Option<f64>,
    pub lowpass_hz: Option<f64>,
    pub phi_noise: Option<f64>,
    pub psi_noise: Option<f64>,
    pub phi_encoder: Option<crate::sensors::PhiEncoder>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    pub phi: Option<Angle>,
    pub psi: Option<Angle>,
    pub phi_dot: Option<f64>,
    pub psi_dot: Option<f64>,
}

#[derive(Deserialize, Debug, Default, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    #[default]
    Rapier,
    Analytic,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct PlantFile {
    #[serde(default)]
    pub engine: Engine,
    pub substeps: Option<u64>,
    pub solver_iterations: Option<u64>,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct OutputFile {
    pub dir: Option<String>,
    pub plots: Option<bool>,
    /// The paper figure the scene reproduces (`arai_fig8`, ...), drawn as the paper lays it out.
    pub figure: Option<String>,
    /// Also draw `animation.gif` (needs the `render` feature and a graphics adapter).
    pub animation: Option<bool>,
    /// Write every N-th row of `trace.csv` (from `t = 0`), N >= 1; default 1.
    pub trace_every: Option<u64>,
}
