//! Experiments stepped in lockstep on one Rapier world: every period, each run senses, its
//! controller commands and the command is put on its arm; one batch step moves every arm; each
//! run records its period. A run that ends, refuses its plan, diverges or panics leaves the
//! world and the others step on, each bit for bit as on a plant of its own.

use crate::experiment::{Experiment, ExperimentError, Prepared, RunResult, StepError};
use crate::plant::batch::{BatchArm, RapierBatch, SharedBatch, StepSettings, lock};
use crate::scene::{Engine, Scene};
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Runs stepped on one Rapier world at most: the fixed cost of its step is shared (per arm and
/// 1 ms step with 1 solver iteration, the world's step takes 25 300 instructions for one arm
/// alone, 13 900 each for 8, 13 000 each for 32).
pub(crate) const BATCH: usize = 32;

/// Samples the runs of one world keep at most between them (each keeps its whole trace): the
/// plots' copy of one long run, so that a world of long runs holds no more than one run did.
pub(crate) const WORLD_SAMPLES: usize = crate::record::MAX_SAMPLES;

/// The sizes of the worlds that `n` runs of at most `steps` control periods each go to: even,
/// of at most [`BATCH`] runs and [`WORLD_SAMPLES`] samples, a multiple of `threads` of them
/// where there are enough runs.
pub(crate) fn world_sizes(n: usize, steps: usize, threads: usize) -> impl Iterator<Item = usize> {
    let most = BATCH.min(WORLD_SAMPLES / steps.max(1)).max(1);
    let count = n.div_ceil(most).next_multiple_of(threads.max(1)).min(n);
    (0..count).map(move |c| n / count + usize::from(c < n % count))
}

/// Whether `scene` can run on a batch, and with which others: the step settings its plant
/// shares with them. `None` for a plant that is not Rapier's.
pub(crate) fn settings(scene: &Scene) -> Option<StepSettings> {
    (scene.plant.engine == Engine::Rapier).then(|| StepSettings::of(&scene.plant_config()))
}

/// A panic's payload.
pub(crate) type Panic = Box<dyn Any + Send>;

/// How a run on a shared world ended: its results (its duration run, or stopped by a step
/// error), or a panic in its own part of a period (sensing, its controller, its record, its
/// results).
pub(crate) type End = Result<RunResult, Panic>;

/// Steps `live` (experiments on arms of `batch`, `None` for an index without one) together,
/// each to its end, which `end` is given with the run's index as it comes; the wall time runs
/// from `start`. A panic of the world's own step is returned: the runs still in it are
/// dropped, and `end` never hears of them.
pub(crate) fn step_together(
    batch: &SharedBatch,
    mut live: Vec<Option<Experiment>>,
    start: Instant,
    mut end: impl FnMut(usize, End),
) -> Result<(), Panic> {
    let finish = |e: Experiment, why: Option<StepError>| -> End {
        catch_unwind(AssertUnwindSafe(|| {
            e.finish(start.elapsed().as_secs_f64(), why)
        }))
    };
    // The experiments stay where they are (each is large): a slot empties when its run ends.
    let mut periods: Vec<Option<Prepared>> = live.iter().map(|_| None).collect();
    while live.iter().any(Option::is_some) {
        for (i, (slot, period)) in live.iter_mut().zip(&mut periods).enumerate() {
            let Some(e) = slot.as_mut() else { continue };
            let first = catch_unwind(AssertUnwindSafe(|| {
                (!e.is_done()).then(|| {
                    let cmd = e.command();
                    let p = e.prepare(cmd)?;
                    e.input_to_plant(&p);
                    Ok(p)
                })
            }));
            match first {
                Ok(Some(Ok(p))) => *period = Some(p),
                Ok(stopped) => {
                    if let Some(e) = slot.take() {
                        end(i, finish(e, stopped.and_then(Result::err)));
                    }
                }
                Err(panic) => {
                    leave(slot);
                    end(i, Err(panic));
                }
            }
        }
        if let Err(panic) = catch_unwind(AssertUnwindSafe(|| lock(batch).step())) {
            // the arms leave a world that may be broken: nothing of it is kept
            let _ = catch_unwind(AssertUnwindSafe(|| drop(live)));
            return Err(panic);
        }
        for (i, (slot, period)) in live.iter_mut().zip(&mut periods).enumerate() {
            let (Some(e), Some(p)) = (slot.as_mut(), period.take()) else {
                continue;
            };
            match catch_unwind(AssertUnwindSafe(|| e.conclude(p))) {
                Ok(Ok(())) => {}
                Ok(Err(why)) => {
                    if let Some(e) = slot.take() {
                        end(i, finish(e, Some(why)));
                    }
                }
                Err(panic) => {
                    leave(slot);
                    end(i, Err(panic));
                }
            }
        }
    }
    Ok(())
}

/// Takes a run that panicked out of the world (its arm as well; a panic there is the run's own,
/// already told).
fn leave(slot: &mut Option<Experiment>) {
    let _ = catch_unwind(AssertUnwindSafe(|| drop(slot.take())));
}

/// Runs `scenes` (whose [`settings`] are all the same `Some`) on one world, each to its end;
/// the results in order, a refused plan as its error. A panic in a run goes on as a panic.
pub(crate) fn run(scenes: &[&Scene]) -> Vec<Result<RunResult, ExperimentError>> {
    let Some(first) = scenes.first() else {
        return Vec::new();
    };
    let batch: SharedBatch = Arc::new(Mutex::new(RapierBatch::new(&first.plant_config())));
    let start = Instant::now();
    let mut results: Vec<Option<Result<RunResult, ExperimentError>>> =
        scenes.iter().map(|_| None).collect();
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
    let stepped = step_together(&batch, live, start, |i, end| match end {
        Ok(result) => results[i] = Some(Ok(result)),
        Err(panic) => resume_unwind(panic),
    });
    if let Err(panic) = stepped {
        resume_unwind(panic);
    }
    results.into_iter().flatten().collect()
}
