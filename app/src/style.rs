//! Colours shared by the plots, the renderer and the window: one colour per quantity, so joint 1
//! (`phi`, link 1), joint 2 (`psi`, link 2), the torque and each brake state look the same
//! everywhere.

use crate::brake::BrakeState;

/// An sRGB colour.
pub type Rgb = [u8; 3];

/// The figures' background.
pub const BACKGROUND: Rgb = [250, 250, 247];
/// Link 1 and everything of joint 1 (`phi`, its rate, its error).
pub const LINK1: Rgb = [31, 90, 180];
/// Link 2 and everything of joint 2 (`psi`, its rate, its error).
pub const LINK2: Rgb = [220, 110, 20];
/// The joints and the text.
pub const JOINT: Rgb = [30, 30, 30];
/// The controller's desired arm (the ghost) and desired curves.
pub(crate) const DESIRED: Rgb = [150, 150, 150];
pub(crate) const TRAIL: Rgb = [120, 60, 160];
/// The joint-1 torque.
pub(crate) const TORQUE: Rgb = [200, 30, 60];
/// The joint-2 torque (the acrobot's motor, or the second of two).
pub(crate) const TORQUE2: Rgb = [130, 20, 90];
pub(crate) const PHI: Rgb = LINK1;
pub(crate) const PSI: Rgb = LINK2;
/// Desired curves in plots (dashed), darker than the ghost arm to read on white.
pub(crate) const REFERENCE: Rgb = [90, 90, 90];
/// Targets and limits (dotted lines), and the arrival mark.
pub(crate) const MARK: Rgb = [20, 20, 20];
/// The mouse perturbation in the window.
pub(crate) const PERTURB: Rgb = [0, 150, 150];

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
