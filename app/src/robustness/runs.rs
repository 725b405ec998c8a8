//! The benchmark's runs, made on the rayon pool. Rapier runs go in lockstep worlds
//! ([`crate::lockstep`]): each arm moves bit for bit as on a plant of its own, so a run's row
//! does not depend on which runs share its world (nor on the thread count). A run whose
//! controller refuses its plan or panics, at its build or at any period, fails alone; a world
//! whose own step panics has its runs still in it made again, each alone.

use super::success::Verdict;
use super::tables::plant_values;
use super::{Criterion, Family, Run, reuse};
use crate::experiment::{Experiment, RunResult};
use crate::lockstep::{self, Panic};
use crate::plant::batch::{BatchArm, RapierBatch, SharedBatch};
use crate::progress::Progress;
use crate::scene::Scene;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex};
use std::time::Instant;
use underarm_control::{ArmState, Controller};

/// A run to make.
pub(super) struct Job {
    pub perturbation: Option<(Family, f64)>,
    pub seed: u64,
    /// The reference criterion's reference (the unperturbed run's final state).
    pub reference: Option<ArmState>,
}

/// How a run went: its results, a refused plan's reason, or a panic.
type Outcome = Result<Result<RunResult, String>, Panic>;

/// The runs of `jobs`, in order, each of the plant `nominal` perturbed as its job says, its
/// controller built from `nominal` itself ([`reuse::model`]: with the delay of `known_delay`).
pub(super) fn make(
    nominal: &Scene,
    jobs: Vec<Job>,
    criterion: &Criterion,
    progress: &dyn Progress,
) -> Vec<Run> {
    let n = jobs.len();
    let mut jobs = jobs.into_iter();
    let worlds: Vec<Vec<Job>> = if lockstep::settings(nominal).is_some() {
        let threads = rayon::current_num_threads();
        lockstep::world_sizes(n, nominal.steps(), threads)
            .map(|size| jobs.by_ref().take(size).collect())
            .collect()
    } else {
        jobs.map(|j| vec![j]).collect()
    };
    let runs: Vec<Vec<Run>> = worlds
        .into_par_iter()
        .map(|world| together(nominal, world, criterion, progress))
        .collect();
    runs.into_iter().flatten().collect()
}

/// The runs of `jobs` on one world where their plants step alike (Rapier's), else each alone.
fn together(
    nominal: &Scene,
    jobs: Vec<Job>,
    criterion: &Criterion,
    progress: &dyn Progress,
) -> Vec<Run> {
    let plants: Vec<Scene> = jobs
        .iter()
        .map(|j| reuse::plant(nominal, j.perturbation, j.seed))
        .collect();
    let mut ends: Vec<Option<(Verdict, Option<ArmState>)>> = jobs.iter().map(|_| None).collect();
    if let Some(first) = plants.first().filter(|p| lockstep::settings(p).is_some()) {
        let batch: SharedBatch = Arc::new(Mutex::new(RapierBatch::new(&first.plant_config())));
        let start = Instant::now();
        let mut live = Vec::with_capacity(jobs.len());
        for ((job, plant), end) in jobs.iter().zip(&plants).zip(&mut ends) {
            let experiment = match catch_unwind(AssertUnwindSafe(|| controller(nominal, job))) {
                Ok(Ok(c)) => BatchArm::join(&batch, &plant.plant_config())
                    .ok()
                    .and_then(|arm| {
                        let e = Experiment::builder(plant)
                            .controller(c)
                            .plant(Box::new(arm));
                        e.build().ok()
                    }),
                Ok(Err(why)) => {
                    *end = Some(judge(Ok(Err(why)), job, criterion));
                    None
                }
                Err(panic) => {
                    *end = Some(judge(Err(panic), job, criterion));
                    None
                }
            };
            live.push(experiment);
        }
        // a world whose step panicked leaves its runs without an end: they are made alone below
        let _ = lockstep::step_together(&batch, live, start, |i, end| {
            ends[i] = Some(judge(end.map(Ok), &jobs[i], criterion));
        });
    }
    jobs.iter()
        .zip(&plants)
        .zip(ends)
        .map(|((job, plant), end)| {
            let (verdict, end) = end.unwrap_or_else(|| alone(nominal, job, plant, criterion));
            progress.advance(1);
            Run {
                seed: job.seed,
                verdict,
                end,
                plant: plant_values(plant),
            }
        })
        .collect()
}

/// The controller of `job`: built from `nominal` (with a known delay, [`reuse::model`]), which
/// may refuse its plan.
fn controller(nominal: &Scene, job: &Job) -> Result<Box<dyn Controller>, String> {
    let model = reuse::model(nominal, job.perturbation, job.seed);
    model
        .controller
        .build(&model)
        .map_err(|r| r.reason().to_string())
}

/// The run of `job` on a plant of its own, `plant`.
fn alone(
    nominal: &Scene,
    job: &Job,
    plant: &Scene,
    criterion: &Criterion,
) -> (Verdict, Option<ArmState>) {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let controller = controller(nominal, job)?;
        Ok(Experiment::with_controller(plant, controller).run())
    }));
    judge(outcome, job, criterion)
}

/// The verdict on a run and its final state.
fn judge(outcome: Outcome, job: &Job, criterion: &Criterion) -> (Verdict, Option<ArmState>) {
    match outcome {
        Ok(Ok(result)) => {
            // the run's own final state is its reference when it is the unperturbed run
            let own = job.perturbation.is_none().then_some(&result.final_state);
            (
                criterion.judge(&result, job.reference.as_ref().or(own)),
                Some(result.final_state),
            )
        }
        Ok(Err(why)) => (
            Verdict::failed("refused", format!("plan refused: {why}")),
            None,
        ),
        Err(panic) => {
            let why = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic without a message".into());
            (Verdict::failed("panicked", why), None)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Silent;

    /// A noise-free PD hold with a brake on the Rapier plant.
    fn scene() -> Scene {
        let text = "name = \"x\"\nduration = 0.3\n[arm.joint1]\nviscous = 0.05\ncoulomb = 0.02\n\
                    [arm.joint2]\nmode = \"passive\"\nviscous = 0.01\ncoulomb = 0.01\n[brake]\n\
                    [controller]\nkind = \"pd\"\nsetpoint = 0.1\nkp = 20.0\nkd = 1.0\n";
        Scene::parse("x.toml", text, std::path::Path::new(".")).unwrap()
    }

    /// Runs in one world end bit for bit as each alone, whatever their families.
    #[test]
    fn a_world_s_runs_are_each_run_alone() {
        let nominal = scene();
        let criterion = Criterion::of(&nominal, None);
        let perturbations = [
            None,
            Some((Family::Masses, 0.3)),
            Some((Family::TorqueNoise, 3.0)),
            Some((Family::EncoderNoise, 5.0)),
            Some((Family::ControlDelay, 2.0)),
            Some((Family::KnownDelay, 2.0)),
            Some((Family::BrakeLag, 0.03)),
        ];
        let base = Job {
            perturbation: None,
            seed: 7,
            reference: None,
        };
        let (_, reference) = alone(&nominal, &base, &nominal, &criterion);
        let jobs = || {
            perturbations
                .iter()
                .enumerate()
                .map(|(i, &perturbation)| Job {
                    perturbation,
                    seed: 7 + i as u64,
                    reference,
                })
        };
        let world = together(&nominal, jobs().collect(), &criterion, &Silent);
        assert_eq!(world.len(), perturbations.len());
        let bits = |s: &Option<ArmState>| {
            s.map(|s| [s.phi, s.psi, s.phi_dot, s.psi_dot].map(f64::to_bits))
        };
        for (run, job) in world.iter().zip(jobs()) {
            let plant = reuse::plant(&nominal, job.perturbation, job.seed);
            let (verdict, end) = alone(&nominal, &job, &plant, &criterion);
            assert_eq!(run.verdict, verdict, "{:?}", job.perturbation);
            assert_eq!(bits(&run.end), bits(&end), "{:?}", job.perturbation);
        }
        let kinds: Vec<_> = world
            .iter()
            .map(|r| r.verdict.failure.as_ref().map(|f| f.0))
            .collect();
        assert!(
            kinds.contains(&None) && kinds.contains(&Some("missed")),
            "{kinds:?}"
        );
    }
}
