//! Experiments stepped in lockstep on one Rapier world: every period, each run senses, its
//! controller commands and the command is put on its arm; one batch step moves every arm; each
//! run records its period. A run that ends, refuses its plan or diverges leaves the world and
//! the others step on, each bit for bit as on a plant of its own.

use crate::experiment::{Experiment, ExperimentError, Prepared, RunResult, StepError};
use crate::plant::batch::{BatchArm, RapierBatch, SharedBatch, StepSettings, lock};
use crate::scene::{Engine, Scene};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Whether `scene` can run on a batch, and with which others: the step settings its plant
/// shares with them. `None` for a plant that is not Rapier's.
pub(crate) fn settings(scene: &Scene) -> Option<StepSettings> {
    (scene.engine == Engine::Rapier).then(|| StepSettings::of(&scene.plant_config()))
}

/// Runs `scenes` (whose [`settings`] are all the same `Some`) on one world, each to its end;
/// the results in order, a refused plan as its error.
pub(crate) fn run(scenes: &[&Scene]) -> Vec<Result<RunResult, ExperimentError>> {
    let Some(first) = scenes.first() else {
        return Vec::new();
    };
    let batch: SharedBatch = Arc::new(Mutex::new(RapierBatch::new(&first.plant_config())));
    let start = Instant::now();
    let mut results: Vec<Option<Result<RunResult, ExperimentError>>> =
        scenes.iter().map(|_| None).collect();
    // The experiments stay where they are (each is large): a slot empties when its run ends.
    let mut live: Vec<Option<Experiment>> = Vec::with_capacity(scenes.len());
    for (i, scene) in scenes.iter().enumerate() {
        let built = match BatchArm::join(&batch, &scene.plant_config()) {
            Ok(arm) => Experiment::builder(scene).plant(Box::new(arm)).build(),
            // `settings` is the batch's: a scene that steps otherwise runs on its own plant.
            Err(_) => Experiment::new(scene),
        };
        match built {
            Ok(e) => live.push(Some(e)),
            Err(why) => {
                live.push(None);
                results[i] = Some(Err(why));
            }
        }
    }
    let mut periods: Vec<Option<Prepared>> = live.iter().map(|_| None).collect();
    let end = |slot: &mut Option<Experiment>, why: Option<StepError>| {
        slot.take()
            .map(|e| Ok(e.finish(start.elapsed().as_secs_f64(), why)))
    };
    while live.iter().any(Option::is_some) {
        for (i, (slot, period)) in live.iter_mut().zip(&mut periods).enumerate() {
            let Some(e) = slot.as_mut() else { continue };
            if e.is_done() {
                results[i] = end(slot, None);
                continue;
            }
            let cmd = e.command();
            match e.prepare(cmd) {
                Ok(p) => {
                    e.input_to_plant(&p);
                    *period = Some(p);
                }
                Err(why) => results[i] = end(slot, Some(why)),
            }
        }
        lock(&batch).step();
        for (i, (slot, period)) in live.iter_mut().zip(&mut periods).enumerate() {
            let (Some(e), Some(p)) = (slot.as_mut(), period.take()) else {
                continue;
            };
            if let Err(why) = e.conclude(p) {
                results[i] = end(slot, Some(why));
            }
        }
    }
    results.into_iter().flatten().collect()
}
