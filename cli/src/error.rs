//! Why a verb failed: what [`crate::start`] prints after `error: ` and the exit status it gives
//! (1: the work failed; 2: bad input, or no graphics adapter or display; 3: `--strict`).

use std::path::PathBuf;
use std::process::ExitCode;
use underarm::experiment::{ExperimentError, StepError};
use underarm::plot::PlotError;
#[cfg(feature = "render")]
use underarm::render::{RenderError, ViewError};
use underarm::scene::SceneError;
use underarm::staging::OutputError;
use underarm::sweep::SweepError;

/// Exit status for bad input (a scene that does not parse or check, or a refused plan).
pub(crate) const EXIT_BAD_INPUT: u8 = 2;
/// Exit status under `--strict` for a run whose controller failed its goal or warned.
pub(crate) const EXIT_STRICT: u8 = 3;
/// Exit status when there is no graphics adapter or display (the run's files and plots are
/// written).
pub(crate) const EXIT_NO_ADAPTER: u8 = 2;

/// A verb's failure.
#[derive(Debug, thiserror::Error)]
pub(crate) enum Error {
    /// A scene file that does not load (exit 2).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A command-line edit the scene refused, naming its flag (exit 2).
    #[error("{0}")]
    Edit(String),
    /// The controller refused its plan (exit 2).
    #[error(transparent)]
    Plan(#[from] ExperimentError),
    /// A sweep that cannot be laid out (exit 2).
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A flag's value refused (exit 2).
    #[error("{0}")]
    Flag(String),
    /// Shards that cannot be merged (exit 2).
    #[error("{0}")]
    Merge(String),
    /// An output folder refused (exit 2), busy or not writable (exit 1).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// Results that cannot be written (exit 1).
    #[error("cannot write the results to {}: {source}", dir.display())]
    Write {
        dir: PathBuf,
        source: std::io::Error,
    },
    /// A robustness benchmark's files that cannot be written (exit 1).
    #[error("cannot write the results to {}: {source}", dir.display())]
    WriteBenchmark {
        dir: PathBuf,
        source: underarm::robustness::WriteError,
    },
    /// A plot that cannot be drawn or written (exit 1).
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The run went non-finite or ran away (exit 1); its trace up to that point is kept.
    #[error("{file}: {source}; the trace up to that point is kept")]
    Diverged { file: String, source: StepError },
    /// Some of a sweep's runs diverged (exit 1).
    #[error(
        "{}: some runs diverged (marked in summary.csv, left out of the statistics)",
        scene.display()
    )]
    SweepDiverged { scene: PathBuf },
    /// Under `--strict`, the controller's goal failed (exit 3).
    #[error("{file}: the goal failed ({why}) under --strict")]
    GoalFailed { file: String, why: String },
    /// Under `--strict`, the controller warned (exit 3).
    #[error("{file}: {count} warning(s) under --strict")]
    Warned { file: String, count: usize },
    /// The worker threads cannot start (exit 1).
    #[error("cannot start the worker threads: {0}")]
    Threads(#[from] rayon::ThreadPoolBuildError),
    /// `render` options out of range (exit 2).
    #[cfg(feature = "render")]
    #[error("--width and --height must be positive")]
    RenderOptions,
    /// Frames the adapter cannot draw (exit 2) or a renderer that fails before the run (exit 1).
    #[cfg(feature = "render")]
    #[error(transparent)]
    RenderSetup(RenderError),
    /// Rendering a run that failed (exit 1).
    #[cfg(feature = "render")]
    #[error(transparent)]
    Render(RenderError),
    /// No graphics adapter to render the run on; its files and plots are written (exit 2).
    #[cfg(feature = "render")]
    #[error("{source}; the run's files and plots are in {}", dir.display())]
    RenderedNoAdapter { source: RenderError, dir: PathBuf },
    /// No display to open a window on (exit 2).
    #[cfg(feature = "render")]
    #[error("{0}")]
    NoDisplay(String),
    /// The window refused its scene (exit 2), found no adapter (exit 2) or failed (exit 1).
    #[cfg(feature = "render")]
    #[error(transparent)]
    View(#[from] ViewError),
    /// A physics check of `bench` failed (exit 1): its files are written.
    #[error("bench: {0}")]
    BenchCheck(String),
    /// Scenes that failed `check` (exit 2); each one's errors are printed as it is checked.
    #[error("{failed} scene(s) failed their checks")]
    Checks { failed: usize },
}

impl Error {
    /// The exit status (the README's "The command line" lists them).
    pub(crate) fn status(&self) -> ExitCode {
        let bad = ExitCode::from(EXIT_BAD_INPUT);
        match self {
            Error::Scene(_)
            | Error::Edit(_)
            | Error::Flag(_)
            | Error::Plan(_)
            | Error::Sweep(_)
            | Error::Merge(_)
            | Error::Output(OutputError::Refused { .. })
            | Error::Checks { .. } => bad,
            Error::Output(OutputError::Busy { .. } | OutputError::Io { .. })
            | Error::Write { .. }
            | Error::WriteBenchmark { .. }
            | Error::Plot(_)
            | Error::Diverged { .. }
            | Error::SweepDiverged { .. }
            | Error::Threads(_)
            | Error::BenchCheck(_) => ExitCode::FAILURE,
            Error::GoalFailed { .. } | Error::Warned { .. } => ExitCode::from(EXIT_STRICT),
            #[cfg(feature = "render")]
            Error::RenderOptions => bad,
            #[cfg(feature = "render")]
            Error::RenderSetup(RenderError::Size(_)) => bad,
            #[cfg(feature = "render")]
            Error::RenderSetup(_) | Error::Render(_) => ExitCode::FAILURE,
            #[cfg(feature = "render")]
            Error::RenderedNoAdapter { .. }
            | Error::NoDisplay(_)
            | Error::View(ViewError::Render(RenderError::NoAdapter(_))) => {
                ExitCode::from(EXIT_NO_ADAPTER)
            }
            #[cfg(feature = "render")]
            Error::View(ViewError::Refused(_)) => bad,
            #[cfg(feature = "render")]
            Error::View(ViewError::Render(_)) => ExitCode::FAILURE,
        }
    }

    /// Prints the error on stderr (`check`'s are printed as they are found) and gives its status.
    pub(crate) fn report(&self) -> ExitCode {
        if !matches!(self, Error::Checks { .. }) {
            eprintln!("error: {self}");
        }
        self.status()
    }
}
