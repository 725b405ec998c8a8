//! The scene file's TOML layout, as read: the root keys, each table read by the settings type
//! of the component it configures (defaults filled, values not yet checked).

use super::angle::Angle;
use crate::plant::arm::Chain;
use serde::Deserialize;

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(crate) struct SceneFile {
    pub name: String,
    pub duration: f64,
    pub control_period: Option<f64>,
    #[serde(default)]
    pub seed: u64,
    #[serde(default)]
    pub arm: Chain,
    pub brake: Option<crate::brake::Settings>,
    #[serde(default)]
    pub actuator: crate::actuator::Settings,
    #[serde(default)]
    pub sensors: crate::sensors::Settings,
    #[serde(default)]
    pub initial: InitialFile,
    #[serde(default)]
    pub plant: crate::plant::Settings,
    #[serde(default)]
    pub output: super::output::Table,
}

#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(crate) struct InitialFile {
    pub phi: Option<Angle>,
    pub psi: Option<Angle>,
    pub phi_dot: Option<f64>,
    pub psi_dot: Option<f64>,
}
