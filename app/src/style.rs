//! Colours shared by the plots and the renderer, so a brake state looks the same everywhere.

use crate::brake::BrakeState;

/// An sRGB colour.
pub type Rgb = [u8; 3];

pub const BACKGROUND: Rgb = [250, 250, 247];
pub const LINK1: Rgb = [31, 90, 180];
pub const LINK2: Rgb = [220, 110, 20];
pub const JOINT: Rgb = [30, 30, 30];
pub const DESIRED: Rgb = [150, 150, 150];
pub const TRAIL: Rgb = [120, 60, 160];
pub const TORQUE: Rgb = [200, 30, 60];
pub const PSI: Rgb = [31, 90, 180];
pub const PSI_D: Rgb = [20, 20, 20];
pub const PHI: Rgb = [220, 110, 20];

/// The brake disk's colour for each state: green released, amber while a command's lag runs,
/// red holding, magenta slipping.
pub fn brake(state: BrakeState) -> Rgb {
    match state {
        BrakeState::Released => [60, 170, 90],
        BrakeState::Engaging | BrakeState::Releasing => [240, 180, 20],
        BrakeState::Holding => [210, 40, 40],
        BrakeState::Slipping => [200, 40, 200],
    }
}
