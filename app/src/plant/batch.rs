//! Many Rapier arms in one world, stepped together: each is its own multibody (they share no
//! DoF and have no colliders), so each moves bit for bit as in a world of its own, while the
//! pipeline's fixed cost per step (user changes, broad and narrow phase, islands, the solver's
//! staging) is paid once for all of them.

use super::rapier::{Arm, gravity_vector, world_for};
use super::{Plant, PlantConfig, PlantInput};
use rapier2d_f64::prelude::PhysicsWorld;
use std::sync::{Arc, Mutex, MutexGuard};
use underarm_control::ArmState;

/// Arms sharing one Rapier world: one [`RapierBatch::step`] advances all of them one control
/// period. Every arm has the batch's control period, substeps, solver iterations and gravity; its
/// arm, friction, gear, brake and state are its own.
pub struct RapierBatch {
    world: PhysicsWorld,
    /// The arms by id; `None` once removed.
    arms: Vec<Option<Arm>>,
    steps: StepSettings,
}

/// What arms must share to step in one world.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StepSettings {
    /// The control period's bits (one step of the batch advances it).
    control_period: u64,
    substeps: usize,
    solver_iterations: usize,
    /// The world's gravity vector's bits.
    gravity: [u64; 2],
}

impl StepSettings {
    pub(crate) fn of(cfg: &PlantConfig) -> StepSettings {
        let g = gravity_vector(cfg);
        StepSettings {
            control_period: cfg.control_period.to_bits(),
            substeps: cfg.substeps,
            solver_iterations: cfg.solver_iterations,
            gravity: [g.x.to_bits(), g.y.to_bits()],
        }
    }
}

/// An arm of a batch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArmId(usize);

/// Why an arm does not join a batch, or a call names no arm of it.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BatchError {
    /// The arm's step settings differ from the batch's.
    #[error("the arm's plant steps as {got:?}, the batch's as {batch:?}")]
    Settings {
        /// The arm's step settings.
        got: StepSettings,
        /// The batch's step settings.
        batch: StepSettings,
    },
    /// No arm of the batch has this index.
    #[error("arm {0} is not in the batch")]
    NoArm(usize),
}

impl RapierBatch {
    /// An empty batch whose arms step as `cfg`'s plant does.
    pub fn new(cfg: &PlantConfig) -> RapierBatch {
        RapierBatch {
            world: world_for(cfg),
            arms: Vec::new(),
            steps: StepSettings::of(cfg),
        }
    }

    /// Adds `cfg`'s arm in its initial state.
    pub fn add(&mut self, cfg: &PlantConfig) -> Result<ArmId, BatchError> {
        let got = StepSettings::of(cfg);
        if got != self.steps {
            return Err(BatchError::Settings {
                got,
                batch: self.steps,
            });
        }
        self.arms.push(Some(Arm::insert(&mut self.world, cfg)));
        Ok(ArmId(self.arms.len() - 1))
    }

    fn arm(&self, id: ArmId) -> Result<&Arm, BatchError> {
        self.arms
            .get(id.0)
            .and_then(Option::as_ref)
            .ok_or(BatchError::NoArm(id.0))
    }

    /// The arm's state now.
    pub fn state(&self, id: ArmId) -> Result<ArmState, BatchError> {
        Ok(self.arm(id)?.state(&self.world))
    }

    /// The arm's joint 1 as its motor encoder reads it ([`Plant::motor_angle`]).
    pub fn motor_angle(&self, id: ArmId) -> Result<f64, BatchError> {
        Ok(self.arm(id)?.motor_angle(&self.world))
    }

    /// What acts on the arm over the next steps (torque, brake, disturbance).
    pub fn set_input(&mut self, id: ArmId, input: &PlantInput) -> Result<(), BatchError> {
        let arm = self
            .arms
            .get_mut(id.0)
            .and_then(Option::as_mut)
            .ok_or(BatchError::NoArm(id.0))?;
        arm.set_input(&mut self.world, input);
        Ok(())
    }

    /// Puts the arm in `state` (the gear's spring relaxed), its brake as it was.
    pub(crate) fn set_state(&mut self, id: ArmId, state: ArmState) -> Result<(), BatchError> {
        let slot = self.arms.get_mut(id.0).ok_or(BatchError::NoArm(id.0))?;
        let arm = slot.take().ok_or(BatchError::NoArm(id.0))?;
        *slot = Some(arm.rebuilt(&mut self.world, state));
        Ok(())
    }

    /// Takes the arm out of the world; the others step on as before.
    pub fn remove(&mut self, id: ArmId) -> Result<(), BatchError> {
        let arm = self
            .arms
            .get_mut(id.0)
            .and_then(Option::take)
            .ok_or(BatchError::NoArm(id.0))?;
        arm.remove(&mut self.world);
        Ok(())
    }

    /// Advances every arm one control period.
    pub fn step(&mut self) {
        for _ in 0..self.steps.substeps {
            self.world.step();
        }
    }

    /// Advances every arm but those of `held` one control period; the held arms stay exactly
    /// as they were (bit for bit, their next step as if this one had not been).
    pub fn step_holding(&mut self, held: &[ArmId]) -> Result<(), BatchError> {
        let kept = held
            .iter()
            .map(|&id| Ok((id, self.arm(id)?.hold(&self.world))))
            .collect::<Result<Vec<_>, BatchError>>()?;
        self.step();
        for (id, h) in kept {
            let arm = self.arms[id.0].as_ref().ok_or(BatchError::NoArm(id.0))?;
            arm.put_back(&mut self.world, h);
        }
        Ok(())
    }
}

/// A batch shared by the experiments whose arms it steps (on one thread).
pub(crate) type SharedBatch = Arc<Mutex<RapierBatch>>;

pub(crate) fn lock(batch: &SharedBatch) -> MutexGuard<'_, RapierBatch> {
    // A poisoned lock only follows a panic, which has already ended the run.
    batch.lock().unwrap_or_else(|e| e.into_inner())
}

/// One arm of a shared batch as a plant: [`Plant::step`] puts the input on the arm, and the
/// batch's next step moves it (with every other arm). Dropping it takes the arm out.
pub(crate) struct BatchArm {
    batch: SharedBatch,
    id: ArmId,
}

impl BatchArm {
    pub(crate) fn join(batch: &SharedBatch, cfg: &PlantConfig) -> Result<BatchArm, BatchError> {
        let id = lock(batch).add(cfg)?;
        Ok(BatchArm {
            batch: Arc::clone(batch),
            id,
        })
    }

    /// The arm's id in its batch.
    pub(crate) fn id(&self) -> ArmId {
        self.id
    }
}

impl Plant for BatchArm {
    fn state(&self) -> ArmState {
        lock(&self.batch).state(self.id).unwrap_or(NOWHERE)
    }

    fn motor_angle(&self) -> f64 {
        lock(&self.batch).motor_angle(self.id).unwrap_or(f64::NAN)
    }

    fn step(&mut self, input: &PlantInput) {
        // The id is the batch's from `join` until dropped.
        let _ = lock(&self.batch).set_input(self.id, input);
    }

    fn set_state(&mut self, state: ArmState) {
        let _ = lock(&self.batch).set_state(self.id, state);
    }
}

impl Drop for BatchArm {
    fn drop(&mut self) {
        let _ = lock(&self.batch).remove(self.id);
    }
}

/// The state of an arm no longer in its batch (never, while its `BatchArm` lives).
const NOWHERE: ArmState = ArmState {
    phi: f64::NAN,
    psi: f64::NAN,
    phi_dot: f64::NAN,
    psi_dot: f64::NAN,
};
