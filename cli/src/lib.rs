//! The command line of underarm, a front end of the library `underarm`: `run`, `check`,
//! `sweep`, `merge`, `robustness`, `bench`, and with the `render` feature `render` and `view`.
//! [`start`] gives a binary of one's own every verb with its own controller kinds.

mod bar;
mod bench;
mod error;
mod flags;
mod headline;
#[cfg(unix)]
mod interrupt;
#[cfg(feature = "render")]
mod render;

use bar::Bar;
use clap::{Parser, Subcommand};
use error::Error;
use rayon::prelude::*;
#[cfg(feature = "render")]
use render::{RenderArgs, ViewArgs};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use underarm::experiment::{Experiment, RunResult};
use underarm::record::Kept;
use underarm::scene::{Override, Registry, Scene};
use underarm::staging::Staging;
use underarm::sweep::{Shard, SweepResult};
use underarm::{output, plot};

#[derive(Parser, Debug)]
#[command(
    name = "underarm",
    version,
    about = "Experiments on underactuated planar arms"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
    /// Run a scene (the embedded default if none) and write trace.csv and summary.json.
    Run {
        scene: Option<PathBuf>,
        /// Output folder (default: the scene's `[output] dir`, else out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        window: PlotWindow,
        /// Exit 3 when the controller's goal failed or it warned (after writing the results).
        #[arg(long)]
        strict: bool,
        #[command(flatten)]
        edits: SceneEdits,
    },
    /// Run a scene over its `[sweep]` grid or seeds, in parallel, and write summary.csv and
    /// summary.json.
    Sweep {
        scene: PathBuf,
        /// Output folder (default: out/<scene name>-sweep).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads, at most 256 (default, or 0: one per core); the results do not
        /// depend on it.
        #[arg(long, value_parser = flags::threads)]
        threads: Option<usize>,
        /// Run only every N-th run, from the K-th (`--shard 2/4`); `underarm merge` joins them.
        #[arg(long)]
        shard: Option<Shard>,
        #[command(flatten)]
        edits: SceneEdits,
    },
    /// Join the output folders of a sweep's shards into the whole sweep's files.
    Merge {
        scene: PathBuf,
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder (default: out/<scene name>-sweep).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The edits the shards ran with.
        #[command(flatten)]
        edits: SceneEdits,
    },
    /// Benchmark a scene's controller under perturbations of the plant (its `[robustness]`
    /// table) and write robustness.csv, robustness.json, robustness.md and robustness.png.
    Robustness {
        scene: PathBuf,
        /// Output folder (default: out/<scene name>-robustness).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Runs per level, 1 to 2000 (default: the table's `runs`, else 20).
        #[arg(long, value_parser = flags::runs)]
        runs: Option<usize>,
        /// Worker threads, at most 256 (default, or 0: one per core); the results do not
        /// depend on it.
        #[arg(long, value_parser = flags::threads)]
        threads: Option<usize>,
        #[command(flatten)]
        edits: SceneEdits,
    },
    /// Check scenes without running them.
    Check {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
        #[command(flatten)]
        edits: SceneEdits,
    },
    /// Measure plant and end-to-end speed.
    Bench {
        /// Shorter runs (a smoke check of the benchmark itself).
        #[arg(long)]
        quick: bool,
        /// Output folder for the bench's files (default: out/bench).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Run a scene and render it off-screen: frames/, an animation and stick.png (plus the run's
    /// files and plots).
    #[cfg(feature = "render")]
    Render(RenderArgs),
    /// Open a window on a scene running live.
    #[cfg(feature = "render")]
    View(ViewArgs),
}

/// The time window the plots cover (the whole run by default).
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub(crate) struct PlotWindow {
    /// Plot from this time on, s (before `--to` and the run's end).
    #[arg(long, value_parser = flags::time)]
    pub(crate) from: Option<f64>,
    /// Plot up to this time, s (after `--from`).
    #[arg(long, value_parser = flags::time)]
    pub(crate) to: Option<f64>,
}

/// Scene keys set on the command line, after the file is read and through all its checks.
#[derive(clap::Args, Debug, Clone, Default)]
pub(crate) struct SceneEdits {
    /// Set a scene key (repeatable): `--set controller.kp=40`, `--set plant.engine=analytic`;
    /// a number keeps the type of the one it replaces.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(crate) set: Vec<Override>,
    /// The scene's `duration`, s.
    #[arg(long, value_name = "S")]
    pub(crate) duration: Option<f64>,
    /// The scene's `seed` (sensor and actuator noise, sweep draws).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(..=i64::MAX as u64))]
    pub(crate) seed: Option<u64>,
}

impl SceneEdits {
    /// Each edit with the flag that asked for it.
    fn overrides(&self) -> Vec<(String, Override)> {
        let mut out: Vec<(String, Override)> = self
            .set
            .iter()
            .map(|o| (format!("--set {o}"), o.clone()))
            .collect();
        if let Some(d) = self.duration {
            out.push((format!("--duration {d}"), Override::new("duration", d)));
        }
        if let Some(n) = self.seed {
            // The parser keeps it within a TOML integer.
            out.push((format!("--seed {n}"), Override::new("seed", n as i64)));
        }
        out
    }

    /// Sets the edits in `scene` together; an error names the flag whose key it is about.
    pub(crate) fn apply(&self, scene: &mut Scene) -> Result<(), Error> {
        let edits = self.overrides();
        if edits.is_empty() {
            return Ok(());
        }
        let overrides: Vec<_> = edits.iter().map(|(_, o)| o.clone()).collect();
        scene.apply(&overrides).map_err(|e| {
            let about = |key: &str| {
                e.key.as_deref().is_some_and(|k| {
                    k == key
                        || k.strip_prefix(key).is_some_and(|r| r.starts_with('.'))
                        || key.strip_prefix(k).is_some_and(|r| r.starts_with('.'))
                })
            };
            Error::Edit(match edits.iter().rev().find(|(_, o)| about(&o.key)) {
                Some((flag, _)) => format!("{flag}: {}", e.message),
                None => {
                    let flags: Vec<&str> = edits.iter().map(|(f, _)| f.as_str()).collect();
                    format!("{e} (with {})", flags.join(", "))
                }
            })
        })
    }
}

impl PlotWindow {
    /// The window on a run of `duration` s, refused when it is empty: `--from` at or after
    /// `--to` or the run's end.
    pub(crate) fn window(self, duration: f64) -> Result<plot::Window, Error> {
        if let (Some(from), Some(to)) = (self.from, self.to)
            && from >= to
        {
            return Err(Error::Flag(format!(
                "--from {from} --to {to}: expected --from before --to"
            )));
        }
        if let Some(from) = self.from
            && from >= duration
        {
            return Err(Error::Flag(format!(
                "--from {from}: expected a time before the run's end ({duration} s)"
            )));
        }
        Ok(plot::Window {
            from: self.from,
            to: self.to,
        })
    }
}

/// The whole command line with `registry`'s controller kinds: what a `main` of a few lines
/// calls to give every verb (`run`, `check`, `sweep`, `render`, `view`, ...) kinds of its own.
///
/// ```no_run
/// # use underarm::scene::{ControllerSettings, Refusal, Scene, controller::PdSpec};
/// # // A kind of one's own; here it only wraps the built-in PD (see `examples/brake_pd`).
/// # #[derive(serde::Deserialize, Clone, Debug)]
/// # #[serde(transparent)]
/// # struct MySettings(PdSpec);
/// # impl ControllerSettings for MySettings {
/// #     fn build(&self, scene: &Scene)
/// #         -> Result<Box<dyn underarm_control::Controller>, Refusal> {
/// #         self.0.build(scene)
/// #     }
/// # }
/// fn main() -> std::process::ExitCode {
///     let mut kinds = underarm::scene::Registry::builtin();
///     kinds.register::<MySettings>("my_kind");
///     underarm_cli::start(kinds)
/// }
/// ```
pub fn start(registry: Registry) -> ExitCode {
    start_from(std::env::args_os(), registry)
}

/// As [`start`], the command line given as `args` (the program's name first) rather than read
/// from the process: the entry point of a front end that is itself a program's (the Python
/// package's `python -m underarm`).
// `unsafe`: libc::signal and env::set_var (unsafe in edition 2024), each with its SAFETY below;
// std has no safe form of either.
#[allow(unsafe_code)]
pub fn start_from<I, T>(args: I, registry: Registry) -> ExitCode
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    // Die quietly on a closed pipe (`underarm run ... | head`), as command-line tools do,
    // instead of panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    // Mesa's Vulkan and EGL drivers look for a Wayland compositor through libwayland, which
    // prints "error: XDG_RUNTIME_DIR is invalid or not set" when that variable is missing (a
    // headless machine, a container): any absolute folder lets the look-up fail quietly.
    #[cfg(target_os = "linux")]
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        // SAFETY: no other thread exists yet to read the environment.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir()) };
    }
    #[cfg(unix)]
    interrupt::clean_up_on_signal();
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // As `Cli::parse` does, without leaving the process: help and usage errors.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(2));
        }
    };
    match main_with(cli, &registry) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => e.report(),
    }
}

/// Runs one parsed command line, its scenes read with `registry`'s kinds.
fn main_with(cli: Cli, registry: &Registry) -> Result<(), Error> {
    match cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
        window: PlotWindow::default(),
        strict: false,
        edits: SceneEdits::default(),
    }) {
        Command::Run {
            scene,
            out,
            window,
            strict,
            edits,
        } => run(registry, scene.as_deref(), &edits, out, window, strict),
        Command::Check { scenes, edits } => check(registry, &scenes, &edits),
        Command::Sweep {
            scene,
            out,
            threads,
            shard,
            edits,
        } => sweep(registry, &scene, &edits, out, threads, shard),
        Command::Merge {
            scene,
            shards,
            out,
            edits,
        } => merge(registry, &scene, &edits, &shards, out),
        Command::Robustness {
            scene,
            out,
            runs,
            threads,
            edits,
        } => robustness(registry, &scene, &edits, out, runs, threads),
        Command::Bench { quick, out } => {
            bench::run(quick, &out.unwrap_or_else(|| PathBuf::from("out/bench")))
        }
        #[cfg(feature = "render")]
        Command::Render(args) => render::render(registry, args),
        #[cfg(feature = "render")]
        Command::View(args) => render::view(registry, args),
    }
}

/// The scene file at `scene` (the embedded default if none), read with `registry`'s kinds, with
/// the command line's edits.
fn load(registry: &Registry, scene: Option<&Path>, edits: &SceneEdits) -> Result<Scene, Error> {
    let mut scene = match scene {
        None => Scene::default_scene_with(registry),
        Some(path) => Scene::load_with(path, registry)?,
    };
    edits.apply(&mut scene)?;
    Ok(scene)
}

fn run(
    registry: &Registry,
    path: Option<&Path>,
    edits: &SceneEdits,
    out: Option<PathBuf>,
    window: PlotWindow,
    strict: bool,
) -> Result<(), Error> {
    let scene = load(registry, path, edits)?;
    if path.is_none() {
        println!(
            "running the default scene `{}` (give a scene file to run another)",
            scene.name
        );
    }
    let window = window.window(scene.timing.duration)?;
    let dir = output_dir(&scene, out);
    let staged = run_staged(&scene, &dir, window, Kept::ForPlots)?;
    let animation = if scene.output.animation {
        animate(&scene, staged.staging.path(), &staged.result)
    } else {
        None
    };
    let result = commit(staged)?;
    if let Some(name) = animation {
        println!("animation: {}", dir.join(name).display());
    }
    run_status(&result, strict)
}

/// `[output] animation`: a short `animation.gif` of the run drawn into `dir` (the run's staging
/// folder), its name returned; or a note saying why not (a missing graphics adapter is no error
/// of the run's).
fn animate(scene: &Scene, dir: &Path, result: &RunResult) -> Option<PathBuf> {
    if result.trace.samples.len() < result.steps {
        println!(
            "note: no animation: the run's {} periods are more than the {} kept whole in memory \
             (`underarm render` draws long runs)",
            result.steps,
            underarm::record::MAX_SAMPLES
        );
        return None;
    }
    #[cfg(feature = "render")]
    match underarm::render::render_animation(dir, scene, &result.trace) {
        Ok(path) => return path.file_name().map(PathBuf::from),
        Err(underarm::render::RenderError::NoAdapter(why)) => println!(
            "note: no animation: no graphics adapter ({why}); on Debian or Ubuntu \
             `apt-get install mesa-vulkan-drivers` gives a CPU one"
        ),
        Err(e) => eprintln!("error: {e}"),
    }
    #[cfg(not(feature = "render"))]
    {
        let _ = (scene, dir, result);
        println!("note: no animation: this build has no `render` feature");
    }
    None
}

/// The folder a run writes to: `--out`, else the scene's `[output] dir`, else out/<name>.
pub(crate) fn output_dir(scene: &Scene, out: Option<PathBuf>) -> PathBuf {
    out.or_else(|| scene.output.dir.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name))
}

/// A run whose files are written into its staging folder but not yet in place.
struct Staged {
    result: RunResult,
    staging: Staging,
    plots: Vec<PathBuf>,
}

/// Runs `scene` and writes `trace.csv` (streamed as the run goes), `summary.json` and (unless
/// the scene turns them off) the plots into a staging folder for `dir`, keeping what `kept`
/// says of the trace in memory; nothing is created before the plan is accepted.
fn run_staged(
    scene: &Scene,
    dir: &Path,
    window: plot::Window,
    kept: Kept,
) -> Result<Staged, Error> {
    let mut experiment = Experiment::new(scene)?;
    let staging = Staging::new(dir)?;
    let cannot_write = |source: std::io::Error| Error::Write {
        dir: dir.to_path_buf(),
        source,
    };
    let trace = staging.path().join("trace.csv");
    experiment
        .stream_trace(&trace, scene.output.trace_every, kept)
        .map_err(cannot_write)?;
    let mut result = experiment.run_with(&Bar::new("control periods"));
    if let Some(Err(e)) = result.streamed.take_if(|s| s.is_err()) {
        return Err(cannot_write(e));
    }
    output::write_summary(staging.path(), &result).map_err(cannot_write)?;
    let s = &result.final_state;
    println!(
        "{}: {} steps in {:.3} s wall; final phi = {:.6} rad, psi = {:.6} rad; peak torque {:.3} N m{}",
        scene.name,
        result.steps,
        result.wall_time,
        s.phi,
        s.psi,
        result.peak_torque,
        if result.first_slip.is_some() {
            "; the brake slipped"
        } else {
            ""
        }
    );
    let verdict = headline::of_run(&result);
    if let Some(h) = &verdict.headline {
        println!("{}: {h}", scene.controller.kind());
    }
    for w in &verdict.warnings {
        eprintln!("warning: {}: {w}", scene.file);
    }
    let plots = if scene.output.plots {
        plot::write_run_plots(staging.path(), &result, window)?
    } else {
        Vec::new()
    };
    Ok(Staged {
        result,
        staging,
        plots,
    })
}

/// Puts a staged run's files in place, saying where.
fn commit(staged: Staged) -> Result<RunResult, Error> {
    let dir = staged.staging.target().to_path_buf();
    staged.staging.commit()?;
    println!(
        "results: {}, {}",
        dir.join("trace.csv").display(),
        dir.join("summary.json").display()
    );
    if !staged.plots.is_empty() {
        println!("plots: {}", file_names(&staged.plots));
    }
    Ok(staged.result)
}

/// The files' names, comma-separated.
fn file_names(files: &[PathBuf]) -> String {
    let names: Vec<String> = files
        .iter()
        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    names.join(", ")
}

/// [`divergence_status`], and under `strict` a failed goal or a warning (exit 3).
fn run_status(result: &RunResult, strict: bool) -> Result<(), Error> {
    if result.stopped.is_some() || !strict {
        return divergence_status(result);
    }
    let verdict = headline::of_run(result);
    let file = || result.scene.file.clone();
    if let Some(why) = verdict.failed {
        return Err(Error::GoalFailed { file: file(), why });
    }
    if !verdict.warnings.is_empty() {
        return Err(Error::Warned {
            file: file(),
            count: verdict.warnings.len(),
        });
    }
    Ok(())
}

/// Success, or the divergence as the error.
fn divergence_status(result: &RunResult) -> Result<(), Error> {
    match &result.stopped {
        Some(d) => Err(Error::Diverged {
            file: result.scene.file.clone(),
            source: d.clone(),
        }),
        None => Ok(()),
    }
}

fn sweep(
    registry: &Registry,
    path: &Path,
    edits: &SceneEdits,
    out: Option<PathBuf>,
    threads: Option<usize>,
    shard: Option<Shard>,
) -> Result<(), Error> {
    let scene = load(registry, Some(path), edits)?;
    let pool = worker_pool(threads)?;
    // The folder's lock is taken before the runs: a second sweep into it is refused at once.
    let staging = Staging::new(&sweep_dir(&scene, out))?;
    let bar = Bar::new("runs");
    let result = pool.install(|| underarm::sweep::run_shard(&scene, shard, &bar))?;
    write_sweep(
        path,
        staging,
        &result,
        shard.map(|s| (&scene, s)),
        &plot::Sizing::of(&scene.output),
    )
}

/// A sweep's folder: `--out`, else out/<scene name>-sweep.
fn sweep_dir(scene: &Scene, out: Option<PathBuf>) -> PathBuf {
    out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-sweep", scene.name)))
}

fn merge(
    registry: &Registry,
    path: &Path,
    edits: &SceneEdits,
    shards: &[PathBuf],
    out: Option<PathBuf>,
) -> Result<(), Error> {
    let scene = load(registry, Some(path), edits)?;
    let staging = Staging::new(&sweep_dir(&scene, out))?;
    let result = underarm::sweep::merge(&scene, shards).map_err(Error::Merge)?;
    write_sweep(
        path,
        staging,
        &result,
        None,
        &plot::Sizing::of(&scene.output),
    )
}

/// Writes a sweep's files and plots into `staging` (and a shard's identity, `shard.json`, for
/// `shard` of the scene's sweep), puts them in place and says what they hold.
fn write_sweep(
    path: &Path,
    staging: Staging,
    result: &SweepResult,
    shard: Option<(&Scene, Shard)>,
    sizing: &plot::Sizing,
) -> Result<(), Error> {
    let dir = staging.target().to_path_buf();
    let cannot_write = |source| Error::Write {
        dir: dir.clone(),
        source,
    };
    underarm::sweep::write(staging.path(), result).map_err(cannot_write)?;
    if let Some((scene, shard)) = shard {
        underarm::shard::write(staging.path(), scene, shard).map_err(cannot_write)?;
    }
    println!("{}: {} runs", result.scene, result.rows.len());
    let refused = result
        .rows
        .iter()
        .filter(|r| matches!(r.status, underarm::sweep::Status::Refused(_)))
        .count();
    if refused > 0 {
        eprintln!(
            "warning: {}: {refused} of {} runs refused their plan (marked in summary.csv, left out of the statistics)",
            path.display(),
            result.rows.len()
        );
    }
    for key in [
        "final_error.psi",
        "final_error.phi",
        "positioning_time",
        "brake_slipped",
    ] {
        if let Some(a) = result.aggregate(key) {
            println!(
                "  {key}: max |x| {:.3e}, mean |x| {:.3e}, mean {:.3e}, std {:.3e}",
                a.abs_max, a.abs_mean, a.mean, a.std
            );
        }
    }
    let plots = plot::write_sweep_plots_sized(staging.path(), result, sizing)?;
    staging.commit()?;
    println!(
        "results: {}, {}",
        dir.join("summary.csv").display(),
        dir.join("summary.json").display()
    );
    if !plots.is_empty() {
        println!("plots: {}", file_names(&plots));
    }
    if result
        .rows
        .iter()
        .any(|r| matches!(r.status, underarm::sweep::Status::Diverged(_)))
    {
        return Err(Error::SweepDiverged {
            scene: path.to_path_buf(),
        });
    }
    Ok(())
}

fn robustness(
    registry: &Registry,
    path: &Path,
    edits: &SceneEdits,
    out: Option<PathBuf>,
    runs: Option<usize>,
    threads: Option<usize>,
) -> Result<(), Error> {
    let scene = load(registry, Some(path), edits)?;
    let spec = underarm::robustness::RobustnessSpec::of(&scene)?;
    let pool = worker_pool(threads)?;
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-robustness", scene.name)));
    let start = std::time::Instant::now();
    let staging = Staging::new(&dir)?;
    let (bench, files) = pool
        .install(|| {
            underarm::robustness::write(&scene, &spec, runs, staging.path(), &Bar::new("runs"))
        })
        .map_err(|source| Error::WriteBenchmark {
            dir: dir.clone(),
            source,
        })?;
    staging.commit()?;
    println!(
        "{}: {} families, {} runs per level, score {:.1} % ({:.1} s wall)",
        bench.scene,
        bench.plan.families.len(),
        bench.plan.runs,
        100.0 * bench.score(),
        start.elapsed().as_secs_f64()
    );
    for (family, why) in &bench.plan.skipped {
        println!("  skipped {}: {why}", family.name());
    }
    println!("results: {}: {}", dir.display(), file_names(&files));
    Ok(())
}

fn check(registry: &Registry, paths: &[PathBuf], edits: &SceneEdits) -> Result<(), Error> {
    let mut failed = 0;
    for path in paths {
        match check_scene(registry, path, edits) {
            Ok(()) => println!("ok: {}", path.display()),
            Err(errors) => {
                for e in errors.iter().take(SHOWN_ERRORS) {
                    eprintln!("error: {e}");
                }
                if errors.len() > SHOWN_ERRORS {
                    eprintln!("error: ... and {} more", errors.len() - SHOWN_ERRORS);
                }
                failed += 1;
            }
        }
    }
    if failed == 0 {
        Ok(())
    } else {
        Err(Error::Checks { failed })
    }
}

/// Errors `check` prints for one scene before it counts the rest.
const SHOWN_ERRORS: usize = 10;

/// Loads a scene, with the edits, and builds its controller, and for a sweep every point's.
fn check_scene(registry: &Registry, path: &Path, edits: &SceneEdits) -> Result<(), Vec<String>> {
    let mut scene = Scene::load_with(path, registry).map_err(|e| vec![e.to_string()])?;
    edits
        .apply(&mut scene)
        .map_err(|e| vec![format!("{}: {e}", path.display())])?;
    Experiment::new(&scene).map_err(|why| vec![why.to_string()])?;
    if scene.sweep.is_none() {
        return Ok(());
    }
    let points = underarm::sweep::scenes_of(&scene).map_err(|e| vec![e.to_string()])?;
    let refused: Vec<String> = points
        .par_iter()
        .filter_map(|(s, row)| {
            let underarm::experiment::ExperimentError::Refused(why) = Experiment::new(s).err()?;
            let why = scene.at_sweep_point(why, &row.point);
            let label: Vec<String> = row
                .point
                .iter()
                .map(|(k, v)| format!("{k} = {v}"))
                .collect();
            Some(format!(
                "at sweep point [{}] seed {}: {why}",
                label.join(", "),
                row.seed
            ))
        })
        .collect();
    if refused.is_empty() {
        Ok(())
    } else {
        Err(refused)
    }
}

/// The rayon pool for `--threads` (0 or none: one worker per core).
fn worker_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, Error> {
    Ok(rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()?)
}
