//! Experiments commanded from outside (a vectorized environment's arms), stepped in lockstep on
//! one Rapier world: each period every commanded run's input is put on its arm, one batch step
//! moves them, and a run given no command is held where it is. Each run moves bit for bit as on
//! a plant of its own that is stepped only when commanded.

use crate::experiment::{Experiment, ExperimentError, StepError};
use crate::lockstep;
use crate::plant::batch::{ArmId, BatchArm, RapierBatch, SharedBatch, lock};
use crate::scene::Scene;
use std::sync::{Arc, Mutex};
use underarm_control::{Command, Controller};

/// Experiments on one world; a scene whose plant is not Rapier's (or steps otherwise than the
/// world) runs on a plant of its own beside them.
pub struct World {
    batch: SharedBatch,
    runs: Vec<Run>,
}

struct Run {
    exp: Experiment,
    /// The run's arm in the world; `None` on a plant of its own.
    arm: Option<ArmId>,
}

/// How many runs each world of `n` runs on `threads` threads takes: at most 32 (where sharing a
/// world stops paying), a multiple of `threads` worlds where there are enough runs.
pub fn world_sizes(n: usize, threads: usize) -> impl Iterator<Item = usize> {
    lockstep::world_sizes(n, 1, threads)
}

fn build(
    batch: &SharedBatch,
    scene: &Scene,
    controller: Box<dyn Controller>,
) -> Result<Run, ExperimentError> {
    let joined =
        lockstep::settings(scene).and_then(|_| BatchArm::join(batch, &scene.plant_config()).ok());
    let arm = joined.as_ref().map(BatchArm::id);
    let builder = Experiment::builder(scene).controller(controller);
    let exp = match joined {
        Some(plant) => builder.plant(Box::new(plant)).build()?,
        None => builder.build()?,
    };
    Ok(Run { exp, arm })
}

impl World {
    /// An empty world stepping as `scene`'s plant does.
    pub fn new(scene: &Scene) -> World {
        World {
            batch: Arc::new(Mutex::new(RapierBatch::new(&scene.plant_config()))),
            runs: Vec::new(),
        }
    }

    /// Adds a run of `scene` with `controller` (whose commands [`World::apply`] is given).
    pub fn push(
        &mut self,
        scene: &Scene,
        controller: Box<dyn Controller>,
    ) -> Result<(), ExperimentError> {
        let run = build(&self.batch, scene, controller)?;
        self.runs.push(run);
        Ok(())
    }

    /// Replaces run `i` with a fresh run of `scene` (its arm leaves the world, a new one joins).
    pub fn replace(
        &mut self,
        i: usize,
        scene: &Scene,
        controller: Box<dyn Controller>,
    ) -> Result<(), ExperimentError> {
        let run = build(&self.batch, scene, controller)?;
        self.runs[i] = run;
        Ok(())
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.runs.len()
    }

    /// Whether the world has no run.
    pub fn is_empty(&self) -> bool {
        self.runs.is_empty()
    }

    /// Run `i`.
    pub fn get(&self, i: usize) -> &Experiment {
        &self.runs[i].exp
    }

    /// Run `i`, to sense or read.
    pub fn get_mut(&mut self, i: usize) -> &mut Experiment {
        &mut self.runs[i].exp
    }

    /// One control period: run `i` applies `commands[i]` ([`Experiment::apply`]), or is held
    /// where it is where that is `None` (then its result is `Ok`). A run whose command is
    /// refused (a non-finite torque or reading) is held too. Panics unless `commands` has one
    /// slot a run.
    pub fn apply(&mut self, commands: &[Option<Command>]) -> Vec<Result<(), StepError>> {
        assert_eq!(commands.len(), self.runs.len(), "one command slot a run");
        let mut results: Vec<Result<(), StepError>> = Vec::with_capacity(self.runs.len());
        let mut periods = Vec::with_capacity(self.runs.len());
        for (run, cmd) in self.runs.iter_mut().zip(commands) {
            let prepared = cmd.map(|c| run.exp.prepare(c)).transpose();
            match prepared {
                Ok(p) => {
                    if let Some(p) = &p {
                        run.exp.input_to_plant(p);
                    }
                    periods.push(p);
                    results.push(Ok(()));
                }
                Err(why) => {
                    periods.push(None);
                    results.push(Err(why));
                }
            }
        }
        let on_world = |(run, p): (&Run, &Option<_>)| run.arm.map(|id| (id, p.is_some()));
        let arms: Vec<(ArmId, bool)> = self
            .runs
            .iter()
            .zip(&periods)
            .filter_map(on_world)
            .collect();
        if arms.iter().any(|&(_, moves)| moves) {
            let held: Vec<ArmId> = arms
                .iter()
                .filter(|&&(_, moves)| !moves)
                .map(|&(id, _)| id)
                .collect();
            lock(&self.batch)
                .step_holding(&held)
                .expect("every run's arm is in the world");
        }
        for ((run, p), result) in self.runs.iter_mut().zip(periods).zip(&mut results) {
            if let Some(p) = p {
                *result = run.exp.conclude(p);
            }
        }
        results
    }
}
