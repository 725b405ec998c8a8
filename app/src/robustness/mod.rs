//! `underarm robustness SCENE`: success rates of a scene's controller while one thing at a time
//! departs from its model, at several levels (the dfki `double_pendulum` benchmark's scheme).
//!
//! Each [`Family`] perturbs the plant only: the controller is built from the scene as written,
//! so it keeps its model and plan (`known_delay` alone gives its delay to the controller too). Every run is scored by its kind's [`Criterion`]; refused
//! plans, divergences and panics are failures with their reason, never an abort. Runs go to the
//! rayon pool in chunks (Rapier runs in lockstep worlds, `runs`) and their rows are written in
//! order as each chunk finishes: memory stays flat in the number of runs, and `robustness.csv`
//! does not depend on the thread count.

mod family;
mod plot;
mod reuse;
mod runs;
mod spec;
mod success;
mod tables;

pub use family::Family;
pub(crate) use plot::SuccessCurves;
pub use spec::{Band, Plan, RobustnessSpec};
pub(crate) use success::Verdict;
pub use success::{Criterion, GOAL_BAND};
pub(crate) use tables::{PLANT_COLUMNS, write_json, write_markdown};

use crate::plot::PlotError;
use crate::progress::Progress;
use crate::safe_write::write_new;
use crate::scene::Scene;
use reuse::RunKey;
use runs::Job;
use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use underarm_control::ArmState;

/// The success of one family at one level.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    /// The perturbation family.
    pub family: Family,
    /// In the family's SI unit (fraction, s, counts, N m, periods, rad).
    pub level: f64,
    /// Runs made at this level.
    pub runs: usize,
    /// Runs that met the success criterion.
    pub successes: usize,
    /// Failures by kind.
    pub failures: BTreeMap<&'static str, usize>,
}

impl Cell {
    /// The success rate, `successes / runs` (0 when no run was made).
    pub fn rate(&self) -> f64 {
        self.successes as f64 / self.runs.max(1) as f64
    }
}

/// A finished benchmark.
#[derive(Clone, Debug)]
pub struct Benchmark {
    /// The scene's name.
    pub scene: String,
    /// The scene's file.
    pub file: String,
    /// The controller's name.
    pub controller: &'static str,
    /// What counts as a success.
    pub criterion: Criterion,
    /// The families and their levels.
    pub plan: Plan,
    /// Family by family, level by level, in the plan's order.
    pub cells: Vec<Cell>,
    /// The runs made: one per distinct plant, and one per row that draws noise.
    pub runs_made: usize,
}

impl Benchmark {
    /// The composite score: the mean success rate over every family and level.
    pub fn score(&self) -> f64 {
        self.cells.iter().map(Cell::rate).sum::<f64>() / self.cells.len().max(1) as f64
    }

    /// The cells of one family, in level order.
    pub fn family(&self, family: Family) -> impl Iterator<Item = &Cell> {
        self.cells.iter().filter(move |c| c.family == family)
    }
}

/// Why the benchmark's files could not be written (a run's failure is never an error).
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// A file could not be written.
    #[error("{0}")]
    Io(#[from] io::Error),
    /// A plot could not be drawn.
    #[error("{0}")]
    Plot(#[from] PlotError),
}

/// Runs the benchmark `spec` of `scene` (its [`RobustnessSpec::of`]) and writes `robustness.csv`
/// (streamed), `robustness.json`, `robustness.md` and the plot `robustness.png` (and `.svg`)
/// into `dir`; returns the benchmark and the files written.
pub fn write(
    scene: &Scene,
    spec: &RobustnessSpec,
    runs: Option<usize>,
    dir: &Path,
    progress: &dyn Progress,
) -> Result<(Benchmark, Vec<PathBuf>), WriteError> {
    std::fs::create_dir_all(dir)?;
    let start = std::time::Instant::now();
    let csv = dir.join("robustness.csv");
    let mut bench = None;
    write_new(&csv, |w| {
        bench = Some(run(scene, spec, runs, w, progress)?);
        Ok(())
    })?;
    let bench = bench.expect("the benchmark ran when its file was written");
    let wall_time = start.elapsed().as_secs_f64();
    let json = dir.join("robustness.json");
    write_new(&json, |w| write_json(w, &bench, wall_time))?;
    let md = dir.join("robustness.md");
    write_new(&md, |w| write_markdown(w, &bench))?;
    let mut files = vec![csv, json, md];
    files.extend(crate::plot::write_sized(
        &SuccessCurves::of(&bench),
        dir,
        "robustness",
        &crate::plot::Sizing::of(&scene.output),
    )?);
    Ok((bench, files))
}

/// One run: its seed, score, final state and the plant it ran on.
#[derive(Clone, Debug)]
struct Run {
    seed: u64,
    verdict: Verdict,
    end: Option<ArmState>,
    plant: [Option<f64>; PLANT_COLUMNS.len()],
}

/// Where a row's run comes from.
enum Source {
    /// The unperturbed run with this run number.
    Base(usize),
    /// This chunk's job with this index (a run that draws noise: its own).
    Job(usize),
    /// The shared run in this slot, made in this chunk or an earlier one.
    Shared(usize),
}

/// Runs the benchmark `spec` of `scene` (its [`RobustnessSpec::of`], `runs` overriding its run
/// count) on the current rayon pool, writing `robustness.csv`'s rows to `csv` as they are
/// decided.
pub fn run(
    scene: &Scene,
    spec: &RobustnessSpec,
    runs: Option<usize>,
    csv: &mut dyn Write,
    progress: &dyn Progress,
) -> io::Result<Benchmark> {
    let nominal = scene;
    let plan = spec.plan(nominal, runs);
    let criterion = Criterion::of(nominal, plan.band);
    let runs = plan.runs;
    let cells: Vec<(Family, f64)> = plan
        .families
        .iter()
        .flat_map(|(f, levels)| levels.iter().map(move |&l| (*f, l)))
        .collect();
    let seed = |i: usize| nominal.timing.seed.wrapping_add(i as u64);
    let total = cells.len() * runs;
    // Row `j` is run `j % runs` of cell `j / runs`; its key, if perturbed (level 0 is the base).
    let perturbation = |j: usize| {
        let (family, level) = cells[j / runs];
        (level != 0.0).then_some((family, level))
    };
    let key = |j: usize| perturbation(j).map(|p| RunKey::of_run(nominal, Some(p), seed(j % runs)));
    let nominal_key = RunKey::of_run(nominal, None, seed(0));
    let base_runs = if nominal_key.is_noisy() { runs } else { 1 };
    // The runs to make, decided before any is made: the base, then every noisy row and the
    // first row of every other key.
    let mut distinct: HashSet<RunKey> = HashSet::new();
    if !nominal_key.is_noisy() {
        distinct.insert(nominal_key.clone());
    }
    let to_run = base_runs
        + (0..total)
            .filter_map(key)
            .filter(|k| k.is_noisy() || distinct.insert(k.clone()))
            .count();
    drop(distinct);
    progress.start(to_run as u64);
    let with_seed = |r: &Run, i: usize| Run {
        seed: seed(i),
        ..r.clone()
    };
    // The unperturbed runs: every family's level 0, and the reference criterion's reference.
    let base_jobs = (0..base_runs).map(|i| Job {
        perturbation: None,
        seed: seed(i),
        reference: None,
    });
    let base = runs::make(nominal, base_jobs.collect(), &criterion, progress);
    let base_run = |i: usize| with_seed(&base[i.min(base_runs - 1)], i);
    // The runs of noise-free keys, each made once into its slot (as many as there are
    // distinct plants, not runs).
    let mut slot_of: HashMap<RunKey, usize> = HashMap::new();
    let mut shared: Vec<Option<Run>> = Vec::new();
    if !nominal_key.is_noisy() {
        slot_of.insert(nominal_key, 0);
        shared.push(Some(base[0].clone()));
    }
    tables::write_header(csv)?;
    let mut out: Vec<Cell> = cells
        .iter()
        .map(|&(family, level)| Cell {
            family,
            level,
            runs,
            successes: 0,
            failures: BTreeMap::new(),
        })
        .collect();
    // A chunk ends as its last world does, the other threads idle: few chunks, few such tails
    // (a chunk holds its runs' rows only; a world's runs their traces).
    let chunk = 256 * rayon::current_num_threads();
    let mut next = 0;
    while next < total {
        // this chunk's rows: up to `chunk` new runs, or 16 chunks of rows
        let start = next;
        // (row, slot where the run is shared)
        let mut jobs: Vec<(usize, Option<usize>)> = Vec::new();
        let mut sources: Vec<Source> = Vec::new();
        while next < total && jobs.len() < chunk && sources.len() < 16 * chunk {
            sources.push(match key(next) {
                None => Source::Base(next % runs),
                Some(k) if k.is_noisy() => {
                    jobs.push((next, None));
                    Source::Job(jobs.len() - 1)
                }
                Some(k) => Source::Shared(*slot_of.entry(k).or_insert_with(|| {
                    shared.push(None);
                    jobs.push((next, Some(shared.len() - 1)));
                    shared.len() - 1
                })),
            });
            next += 1;
        }
        let to_make = jobs.iter().map(|&(j, _)| Job {
            perturbation: perturbation(j),
            seed: seed(j % runs),
            reference: base_run(j % runs).end,
        });
        let made = runs::make(nominal, to_make.collect(), &criterion, progress);
        let mut done: Vec<Option<Run>> = made.into_iter().map(Some).collect();
        for ((_, slot), r) in jobs.into_iter().zip(&mut done) {
            if let Some(slot) = slot {
                shared[slot] = r.take();
            }
        }
        for (j, source) in (start..next).zip(sources) {
            let i = j % runs;
            let r = match source {
                Source::Base(i) => base_run(i),
                Source::Job(n) => done[n].take().expect("a noisy run is its row's alone"),
                Source::Shared(slot) => with_seed(
                    shared[slot]
                        .as_ref()
                        .expect("a shared run is made before its rows"),
                    i,
                ),
            };
            let cell = &mut out[j / runs];
            tables::write_row(csv, cell.family, cell.level, i, &r)?;
            match &r.verdict.failure {
                None => cell.successes += 1,
                Some((kind, _)) => *cell.failures.entry(kind).or_default() += 1,
            }
        }
    }
    progress.finish();
    Ok(Benchmark {
        scene: nominal.name.clone(),
        file: nominal.file.clone(),
        controller: nominal.controller.kind(),
        criterion,
        plan,
        cells: out,
        runs_made: to_run,
    })
}
