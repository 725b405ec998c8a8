//! Plants: what the controller's torque moves. Two engines behind one interface: the Rapier
//! multibody (`rapier`) and the papers' equations integrated exactly (`analytic`), the
//! yardstick the first is checked against.

pub mod analytic;
pub mod batch;
pub mod rapier;

use underarm_control::{ArmParams, ArmState};

/// Everything a plant is built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantConfig {
    pub arm: ArmParams,
    /// The brake's holding torque (the dry friction it adds to joint 2 while engaged).
    pub holding_torque: f64,
    pub initial: ArmState,
    /// Control period, s: one `Plant::step` advances by this much.
    pub control_period: f64,
    /// Physics steps per control period.
    pub substeps: usize,
    /// Rapier's solver iterations per physics step (the analytic plant ignores it).
    pub solver_iterations: usize,
    /// A compliant gear between the motor and link 1, if modelled.
    pub gear: Option<Gear>,
}

/// The harmonic drive as a torsional spring and damper between the motor's rotor (where the
/// torque acts and joint-1 friction sits, reflected to the output) and link 1 (where the
/// encoder sits). The rotor's inertia is `arm.rotor_inertia`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gear {
    /// N m/rad.
    pub stiffness: f64,
    /// N m s/rad.
    pub damping: f64,
}

/// What acts on the arm during one control period (held constant over it).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInput {
    /// Joint-1 motor torque, N m (after the actuator's limit).
    pub torque: f64,
    /// Whether the brake disk is pressed.
    pub brake_engaged: bool,
    /// Torques from outside the arm on joints 1 and 2, N m (generalized forces, for example the
    /// viewer's mouse pull): zero unless a caller perturbs the arm.
    pub disturbance: [f64; 2],
}

pub trait Plant: Send {
    fn state(&self) -> ArmState;

    /// Joint 1 as the motor's side of the gear sees it: the rotor's angle referred to the
    /// output behind a compliant gear, link 1's without one (where a motor encoder reads).
    fn motor_angle(&self) -> f64 {
        self.state().phi
    }

    /// Advances one control period.
    fn step(&mut self, input: &PlantInput);

    /// Puts the arm in `state`, at rest relative to a compliant gear's rotor (the spring
    /// relaxed, as at the start of a run).
    fn set_state(&mut self, state: ArmState);

    /// Whether joint 2 slides relative to link 1 (for telling a holding brake from a slipping one).
    fn joint2_sliding(&self) -> bool {
        self.state().psi_dot.abs() > SLIDING_SPEED
    }
}

/// Joint 2 counts as sliding above this rate, rad/s: below it the 24 000 P/R encoder would
/// need over 2 s to see one count.
pub const SLIDING_SPEED: f64 = 1e-4;

/// Joint-2 dry friction: the slip ring's Coulomb level plus the brake's holding torque.
pub(crate) fn joint2_dry_friction(cfg: &PlantConfig, brake_engaged: bool) -> f64 {
    cfg.arm.joint2.coulomb
        + if brake_engaged {
            cfg.holding_torque
        } else {
            0.0
        }
}
