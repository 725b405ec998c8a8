//! The `[output]` table: where a run's files go and which are drawn.

use super::figure::{PAPER_FIGURES, PaperFigure};
use crate::limits::FieldError;
use serde::Deserialize;
use std::path::{Component, Path, PathBuf};

/// What a run writes besides `trace.csv` and `summary.json`.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Table {
    /// `dir`: a folder inside `out/`; default: `out/<name>`.
    pub dir: Option<String>,
    /// `plots`: draw the run's plots; default: true.
    pub plots: Option<bool>,
    /// `figure`: the paper figure the scene reproduces (`arai_fig8`, ...), drawn as the paper
    /// lays it out; default: none.
    pub figure: Option<String>,
    /// `animation`: also draw `animation.gif` (needs the `render` feature and a graphics
    /// adapter); default: false.
    pub animation: Option<bool>,
    /// `trace_every`: write every N-th row of `trace.csv` (from `t = 0`), N >= 1; default: 1.
    pub trace_every: Option<u64>,
}

/// The checked `[output]` table (see [`Table`] for each key's default).
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// `[output] dir`, as `out/<dir>`.
    pub dir: Option<PathBuf>,
    /// `[output] plots`: draw the run's plots.
    pub plots: bool,
    /// The paper figure the run is drawn as, besides the usual plots.
    pub figure: Option<PaperFigure>,
    /// `underarm run` also draws `animation.gif`.
    pub animation: bool,
    /// `trace.csv` keeps every N-th row (`t = 0, N T, 2 N T, ...`).
    pub trace_every: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            dir: None,
            plots: true,
            figure: None,
            animation: false,
            trace_every: 1,
        }
    }
}

impl Table {
    /// Checks the table and gives its settings.
    pub(crate) fn check(&self) -> Result<Settings, FieldError> {
        let d = Settings::default();
        Ok(Settings {
            dir: self.dir.as_deref().map(inside_out).transpose()?,
            plots: self.plots.unwrap_or(d.plots),
            figure: self.figure.as_deref().map(figure).transpose()?,
            animation: self.animation.unwrap_or(d.animation),
            trace_every: match self.trace_every {
                None => d.trace_every,
                Some(0) => {
                    return Err(FieldError::new(
                        "output.trace_every",
                        "expected an integer >= 1 (every N-th row is written), got 0",
                    ));
                }
                Some(n) => usize::try_from(n).unwrap_or(usize::MAX),
            },
        })
    }
}

fn figure(name: &str) -> Result<PaperFigure, FieldError> {
    PaperFigure::parse(name).ok_or_else(|| {
        let names: Vec<&str> = PAPER_FIGURES.iter().map(|f| f.0).collect();
        FieldError::new(
            "output.figure",
            format!(
                "unknown figure `{}`: expected one of {}",
                crate::limits::shown(name),
                names.join(", ")
            ),
        )
    })
}

/// `[output] dir`: a relative path inside `out/` (a scene names no folder elsewhere; `--out`
/// does).
fn inside_out(dir: &str) -> Result<PathBuf, FieldError> {
    let path = Path::new(dir);
    let normal = path.components().all(|c| matches!(c, Component::Normal(_)));
    if dir.is_empty() || !normal || dir.contains('\0') {
        return Err(FieldError::new(
            "output.dir",
            format!(
                "expected a folder inside out/ (relative, without `..`; give --out to write \
                 elsewhere), got {}",
                crate::limits::shown(&format!("{dir:?}"))
            ),
        ));
    }
    Ok(Path::new("out").join(path))
}
