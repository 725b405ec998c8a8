//! Plants: what the controller's torque moves. Two engines behind one interface: the Rapier
//! multibody (`rapier`) and the papers' equations integrated exactly (`analytic`), the
//! yardstick the first is checked against.

pub mod analytic;
pub mod arm;
pub mod batch;
pub mod rapier;

use crate::angle::Angle;
use crate::limits::{self, FieldError};
use underarm_control::{ArmParams, ArmState, Gravity};

/// A joint rate past which the plant has run away (rad/s): the experiment stops there, and a
/// scene's initial rates must stay under it.
pub(crate) const RUNAWAY_SPEED: f64 = 1e4;

/// Which engine integrates the arm (`[plant] engine`).
#[derive(serde::Deserialize, Debug, Default, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Engine {
    /// default
    #[default]
    Rapier,
    /// The analytic plant ([`AnalyticPlant`](analytic::AnalyticPlant)).
    Analytic,
}

/// Gravity's magnitude past which a scene is refused, m/s^2 (a hundred times the Earth's).
const MAX_GRAVITY: f64 = 1e3;

/// The `[plant]` table: the engine, its step and gravity in the arm's plane.
#[derive(serde::Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(from = "Table")]
pub struct Settings {
    /// `engine`; default: rapier.
    pub engine: Engine,
    /// `substeps`: physics steps per control period; default: 1.
    pub substeps: usize,
    /// `solver_iterations`: Rapier's per physics step (the analytic plant ignores it);
    /// default: 4.
    pub solver_iterations: usize,
    /// `gravity` (m/s^2) and `down` (the direction it pulls in, an angle measured as `phi` is);
    /// default: 0 (the horizontal plane of both papers) and `"-pi/2"` (the screen's down).
    pub gravity: Gravity,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            engine: Engine::Rapier,
            substeps: 1,
            solver_iterations: 4,
            gravity: Gravity::default(),
        }
    }
}

impl Settings {
    /// Checks the values for a run of `steps` control periods.
    pub(crate) fn check(&self, steps: f64) -> Result<(), FieldError> {
        let substeps = limits::count("plant.substeps", self.substeps as u64, limits::MAX_SUBSTEPS)?;
        if steps * substeps as f64 > limits::MAX_PHYSICS_STEPS {
            return Err(FieldError::new(
                "plant.substeps",
                format!(
                    "expected at most {:e} physics steps in the run ({steps} control periods \
                     times substeps), got {:e}",
                    limits::MAX_PHYSICS_STEPS,
                    steps * substeps as f64
                ),
            ));
        }
        limits::count(
            "plant.solver_iterations",
            self.solver_iterations as u64,
            limits::MAX_SOLVER_ITERATIONS,
        )?;
        limits::within(
            "plant.gravity",
            self.gravity.g,
            [0.0, MAX_GRAVITY],
            " m/s^2 (its direction is `down`)",
        )?;
        limits::within(
            "plant.down",
            self.gravity.down,
            [-limits::MAX_ANGLE, limits::MAX_ANGLE],
            " rad",
        )?;
        Ok(())
    }
}

/// `[plant]` as written: every key optional.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    #[serde(default)]
    engine: Engine,
    substeps: Option<u64>,
    solver_iterations: Option<u64>,
    gravity: Option<f64>,
    down: Option<Angle>,
}

impl From<Table> for Settings {
    fn from(t: Table) -> Self {
        let d = Settings::default();
        let count =
            |n: Option<u64>, d: usize| n.map_or(d, |n| usize::try_from(n).unwrap_or(usize::MAX));
        Settings {
            engine: t.engine,
            substeps: count(t.substeps, d.substeps),
            solver_iterations: count(t.solver_iterations, d.solver_iterations),
            gravity: Gravity {
                g: t.gravity.unwrap_or(d.gravity.g),
                down: t.down.map_or(d.gravity.down, |a| a.0),
            },
        }
    }
}

/// Everything a plant is built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlantConfig {
    /// The arm: its links, the rotor's inertia and the joints' friction.
    pub arm: ArmParams,
    /// The brake's holding torque (the dry friction it adds to its joint while engaged).
    pub holding_torque: f64,
    /// The joint the brake sits on: 0 (joint 1) or 1 (joint 2, the papers').
    pub brake_joint: usize,
    /// The state the plant starts in.
    pub initial: ArmState,
    /// Control period, s: one `Plant::step` advances by this much.
    pub control_period: f64,
    /// Physics steps per control period.
    pub substeps: usize,
    /// Rapier's solver iterations per physics step (the analytic plant ignores it).
    pub solver_iterations: usize,
    /// A compliant gear between the motor and link 1, if modelled.
    pub gear: Option<Gear>,
    /// A joint-2 motor's rotor inertia reflected to joint 2, kg m^2 (the DoF's armature: it adds
    /// to `M22` only); 0 without one.
    pub joint2_rotor_inertia: f64,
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
    /// Joint-1 motor torque, N m (after the actuator's limit); 0 where joint 1 has no motor.
    pub torque: f64,
    /// Joint-2 motor torque, N m (after the actuator's limit); 0 where joint 2 has no motor.
    pub torque2: f64,
    /// Whether the brake disk is pressed.
    pub brake_engaged: bool,
    /// Torques from outside the arm on joints 1 and 2, N m (generalized forces, for example the
    /// viewer's mouse pull): zero unless a caller perturbs the arm.
    pub disturbance: [f64; 2],
}

/// A simulated arm: it steps one control period at a time under a [`PlantInput`].
pub trait Plant: Send {
    /// The arm's true state now.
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

    /// Whether joint `i` (0: joint 1, 1: joint 2) slides (for telling a holding brake from a
    /// slipping one).
    fn joint_sliding(&self, i: usize) -> bool {
        let s = self.state();
        [s.phi_dot, s.psi_dot][i].abs() > SLIDING_SPEED
    }
}

/// A joint counts as sliding above this rate, rad/s: below it the 24 000 P/R encoder would
/// need over 2 s to see one count.
pub const SLIDING_SPEED: f64 = 1e-4;

/// Joint `i`'s dry friction: its Coulomb level (joint 2's: the slip ring), plus the brake's
/// holding torque on the braked joint.
pub(crate) fn dry_friction(cfg: &PlantConfig, i: usize, brake_engaged: bool) -> f64 {
    let coulomb = [cfg.arm.joint1.coulomb, cfg.arm.joint2.coulomb][i];
    if i != cfg.brake_joint {
        return coulomb;
    }
    coulomb
        + if brake_engaged {
            cfg.holding_torque
        } else {
            0.0
        }
}
