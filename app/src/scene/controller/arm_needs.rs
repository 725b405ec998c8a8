//! What a kind assumes of the arm, checked when its plan is built: the papers' kinds (and `pd`,
//! `open_loop`) drive joint 1 and leave joint 2 unactuated; the papers' kinds are for the
//! horizontal plane.

use crate::scene::{Refusal, Scene};

/// Joint 1 a motor, joint 2 none: the papers' arm, and what `pd` and `open_loop` drive.
pub(crate) fn joint1_driven(scene: &Scene, kind: &str) -> Result<(), Refusal> {
    if !scene.joints[0].is_driven() {
        return Err(Refusal::at(
            "arm.joint1.mode",
            "joint_modes",
            format!("{kind} drives joint 1: `[arm.joint1] mode` must be \"motor\""),
        ));
    }
    if scene.joints[1].is_driven() {
        return Err(Refusal::at(
            "arm.joint2.mode",
            "joint_modes",
            format!(
                "{kind} leaves joint 2 unactuated: `[arm.joint2] mode` must be \"free\" or \
                 \"passive\""
            ),
        ));
    }
    Ok(())
}

/// The papers' arm ([`joint1_driven`]) in the horizontal plane (Arai's and Hong's equations
/// have no gravity).
pub(crate) fn papers_arm(scene: &Scene, kind: &str) -> Result<(), Refusal> {
    joint1_driven(scene, kind)?;
    let g = scene.arm.gravity.g;
    if g != 0.0 {
        return Err(Refusal::at(
            "plant.gravity",
            "gravity",
            format!(
                "{kind} is for the horizontal arm (its model has no gravity): `[plant] gravity` \
                 must be 0, got {g} m/s^2"
            ),
        ));
    }
    Ok(())
}
