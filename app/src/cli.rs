//! The command line: `run`, `check`, `bench`, and with the `render` feature `render` and `view`.

use crate::experiment::{Experiment, RunResult};
use crate::scene::{Registry, Scene};
use crate::{output, plot};
use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "underarm",
    version,
    about = "Experiments on underactuated planar arms"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Run a scene (the embedded default if none) and write trace.csv and summary.json.
    Run {
        scene: Option<PathBuf>,
        /// Output folder (default: the scene's `[output] dir`, else out/<scene name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        window: PlotWindow,
    },
    /// Run a scene over its `[sweep]` grid or seeds, in parallel, and write summary.csv and
    /// summary.json.
    Sweep {
        scene: PathBuf,
        /// Output folder (default: out/<scene name>-sweep).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Worker threads (default: all cores); the results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Run only every N-th run, from the K-th (`--shard 2/4`); `underarm merge` joins them.
        #[arg(long)]
        shard: Option<crate::sweep::Shard>,
    },
    /// Join the output folders of a sweep's shards into the whole sweep's files.
    Merge {
        scene: PathBuf,
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder (default: out/<scene name>-sweep).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Benchmark a scene's controller under perturbations of the plant (its `[robustness]`
    /// table) and write robustness.csv, robustness.json, robustness.md and robustness.png.
    Robustness {
        scene: PathBuf,
        /// Output folder (default: out/<scene name>-robustness).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Runs per level (default: the table's `runs`, else 20).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: Option<u64>,
        /// Worker threads (default: all cores); the results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
    },
    /// Check scenes without running them.
    Check {
        #[arg(required = true)]
        scenes: Vec<PathBuf>,
    },
    /// Measure plant and end-to-end speed.
    Bench {
        /// Shorter runs (a smoke check of the benchmark itself).
        #[arg(long)]
        quick: bool,
    },
    /// Run a scene and render it off-screen: frames/, an animation and stick.png (plus the run's
    /// files and plots).
    #[cfg(feature = "render")]
    Render(crate::render::cli::RenderArgs),
    /// Open a window on a scene running live.
    #[cfg(feature = "render")]
    View(crate::render::cli::ViewArgs),
}

/// The time window the plots cover (the whole run by default).
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct PlotWindow {
    /// Plot from this time on, s.
    #[arg(long)]
    pub from: Option<f64>,
    /// Plot up to this time, s.
    #[arg(long)]
    pub to: Option<f64>,
}

impl PlotWindow {
    pub fn window(self) -> plot::Window {
        plot::Window {
            from: self.from,
            to: self.to,
        }
    }
}

/// Exit status for bad input (a scene that does not parse or check, or a refused plan).
pub const EXIT_BAD_INPUT: u8 = 2;

/// The whole command line with `registry`'s controller kinds: what a `main` of a few lines
/// calls to give every verb (`run`, `check`, `sweep`, `render`, `view`, ...) kinds of its own.
///
/// ```no_run
/// # #[derive(serde::Deserialize, Clone, Debug)]
/// # struct MySettings;
/// # impl underarm::scene::ControllerSettings for MySettings {
/// #     fn build(&self, _: &underarm::scene::Scene)
/// #         -> Result<Box<dyn underarm_control::Controller>, underarm::scene::Refusal> {
/// #         unimplemented!()
/// #     }
/// # }
/// fn main() -> std::process::ExitCode {
///     let mut kinds = underarm::scene::Registry::builtin();
///     kinds.register::<MySettings>("my_kind");
///     underarm::cli::start(kinds)
/// }
/// ```
pub fn start(registry: Registry) -> ExitCode {
    // Die quietly on a closed pipe (`underarm run ... | head`), as command-line tools do,
    // instead of panicking in `println!`.
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE, before this process's code starts
    // any thread.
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
    registry.install();
    main_with(Cli::parse())
}

/// Runs one parsed command line, with the process-wide [`Registry::global`]'s kinds.
pub fn main_with(cli: Cli) -> ExitCode {
    match cli.command.unwrap_or(Command::Run {
        scene: None,
        out: None,
        window: PlotWindow::default(),
    }) {
        Command::Run { scene, out, window } => run(scene.as_deref(), out, window),
        Command::Check { scenes } => check(&scenes),
        Command::Sweep {
            scene,
            out,
            threads,
            shard,
        } => sweep(&scene, out, threads, shard),
        Command::Merge { scene, shards, out } => match crate::sweep::merge(&scene, &shards) {
            Ok(result) => write_sweep(&scene, out, &result),
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::from(EXIT_BAD_INPUT)
            }
        },
        Command::Robustness {
            scene,
            out,
            runs,
            threads,
        } => robustness(&scene, out, runs.map(|n| n as usize), threads),
        Command::Bench { quick } => {
            crate::bench::run(quick);
            ExitCode::SUCCESS
        }
        #[cfg(feature = "render")]
        Command::Render(args) => crate::render::cli::render(args),
        #[cfg(feature = "render")]
        Command::View(args) => crate::render::cli::view(args),
    }
}

pub fn load(scene: Option<&Path>) -> Result<Scene, ExitCode> {
    match scene {
        None => Ok(Scene::default_scene()),
        Some(path) => Scene::load(path).map_err(|e| {
            eprintln!("error: {e}");
            ExitCode::from(EXIT_BAD_INPUT)
        }),
    }
}

fn run(path: Option<&Path>, out: Option<PathBuf>, window: PlotWindow) -> ExitCode {
    let scene = match load(path) {
        Ok(s) => s,
        Err(code) => return code,
    };
    if path.is_none() {
        println!(
            "running the default scene `{}` (give a scene file to run another)",
            scene.name
        );
    }
    let dir = output_dir(&scene, out);
    match run_and_write(&scene, &dir, window.window()) {
        Ok(result) => {
            if scene.animation {
                animate(&scene, &dir, &result);
            }
            divergence_status(&result)
        }
        Err(code) => code,
    }
}

/// `[output] animation`: a short `animation.gif` of the run, or a note saying why not (a
/// missing graphics adapter is no error of the run's).
fn animate(scene: &Scene, dir: &Path, result: &RunResult) {
    #[cfg(feature = "render")]
    match crate::render::render_animation(dir, scene, &result.trace) {
        Ok(path) => println!("animation: {}", path.display()),
        Err(crate::render::RenderError::NoAdapter(why)) => println!(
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
}

/// The folder a run writes to: `--out`, else the scene's `[output] dir`, else out/<name>.
pub fn output_dir(scene: &Scene, out: Option<PathBuf>) -> PathBuf {
    out.or_else(|| scene.output_dir.clone())
        .unwrap_or_else(|| PathBuf::from("out").join(&scene.name))
}

/// Runs `scene` and writes `trace.csv`, `summary.json` and (unless the scene turns them off)
/// the plots into `dir`, saying where.
pub fn run_and_write(
    scene: &Scene,
    dir: &Path,
    window: plot::Window,
) -> Result<RunResult, ExitCode> {
    let experiment = match Experiment::new(scene) {
        Ok(e) => e,
        Err(why) => {
            eprintln!("error: {why}");
            return Err(ExitCode::from(EXIT_BAD_INPUT));
        }
    };
    let result = experiment.run();
    if let Err(e) = output::write_run(dir, &result) {
        eprintln!("error: cannot write the results to {}: {e}", dir.display());
        return Err(ExitCode::FAILURE);
    }
    let s = &result.final_state;
    println!(
        "{}: {} steps in {:.3} s wall; final phi = {:.6} rad, psi = {:.6} rad; peak torque {:.3} N m{}",
        scene.name,
        result.trace.samples.len(),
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
    println!(
        "results: {}/trace.csv, {}/summary.json",
        dir.display(),
        dir.display()
    );
    if scene.plots {
        match plot::write_run_plots(dir, &result, window) {
            Ok(files) => println!("plots: {}", file_names(&files)),
            Err(e) => {
                eprintln!("error: {e}");
                return Err(ExitCode::FAILURE);
            }
        }
    }
    Ok(result)
}

/// The files' names, comma-separated.
pub fn file_names(files: &[PathBuf]) -> String {
    let names: Vec<String> = files
        .iter()
        .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    names.join(", ")
}

/// Success, or the divergence reported and a failure status.
pub fn divergence_status(result: &RunResult) -> ExitCode {
    match &result.stopped {
        Some(d) => {
            eprintln!(
                "error: {}: {d}; the trace up to that point is kept",
                result.scene.file
            );
            ExitCode::FAILURE
        }
        None => ExitCode::SUCCESS,
    }
}

fn sweep(
    path: &Path,
    out: Option<PathBuf>,
    threads: Option<usize>,
    shard: Option<crate::sweep::Shard>,
) -> ExitCode {
    let pool = match worker_pool(threads) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let result = match pool.install(|| crate::sweep::run_shard(path, true, shard)) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(EXIT_BAD_INPUT);
        }
    };
    write_sweep(path, out, &result)
}

/// Writes a sweep's files and plots and says what they hold.
fn write_sweep(path: &Path, out: Option<PathBuf>, result: &crate::sweep::SweepResult) -> ExitCode {
    let dir = out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-sweep", result.scene)));
    if let Err(e) = crate::sweep::write(&dir, result) {
        eprintln!("error: cannot write the results to {}: {e}", dir.display());
        return ExitCode::FAILURE;
    }
    println!("{}: {} runs", result.scene, result.rows.len());
    let refused = result
        .rows
        .iter()
        .filter(|r| matches!(r.status, crate::sweep::Status::Refused(_)))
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
    println!(
        "results: {}/summary.csv, {}/summary.json",
        dir.display(),
        dir.display()
    );
    match plot::write_sweep_plots(&dir, result) {
        Ok(files) if !files.is_empty() => println!("plots: {}", file_names(&files)),
        Ok(_) => {}
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    }
    if result
        .rows
        .iter()
        .any(|r| matches!(r.status, crate::sweep::Status::Diverged(_)))
    {
        eprintln!(
            "error: {}: some runs diverged (marked in summary.csv, left out of the statistics)",
            path.display()
        );
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}

fn robustness(
    path: &Path,
    out: Option<PathBuf>,
    runs: Option<usize>,
    threads: Option<usize>,
) -> ExitCode {
    let scene = match load(Some(path)) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let pool = match worker_pool(threads) {
        Ok(p) => p,
        Err(code) => return code,
    };
    let dir =
        out.unwrap_or_else(|| PathBuf::from("out").join(format!("{}-robustness", scene.name)));
    let start = std::time::Instant::now();
    let files = pool.install(|| crate::robustness::write(&scene, runs, &dir, true));
    let (bench, files) = match files {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: cannot write the results to {}: {e}", dir.display());
            return ExitCode::FAILURE;
        }
    };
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
    ExitCode::SUCCESS
}

fn check(paths: &[PathBuf]) -> ExitCode {
    let mut bad = 0;
    for path in paths {
        let outcome = Scene::load(path)
            .map_err(|e| e.to_string())
            .and_then(|scene| {
                Experiment::new(&scene)
                    .map(|_| ())
                    .map_err(|why| why.to_string())
            });
        match outcome {
            Ok(()) => println!("ok: {}", path.display()),
            Err(e) => {
                eprintln!("error: {e}");
                bad += 1;
            }
        }
    }
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(EXIT_BAD_INPUT)
    }
}

/// The rayon pool for `--threads` (0 or none: one worker per core).
fn worker_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, ExitCode> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| {
            eprintln!("error: cannot start the worker threads: {e}");
            ExitCode::FAILURE
        })
}
