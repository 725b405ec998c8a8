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
    /// `figure_width`: the width the figures are printed at, a number and its unit (`"3.4in"`
    /// for one IEEE column, `"7in"` for two; `in`, `cm`, `mm` or `pt`), 1 to 20 in; each
    /// figure is laid out for it, its smallest text 8 pt times `font_scale`; default: none
    /// (sized in pixels for the screen).
    pub figure_width: Option<String>,
    /// `font_scale`: the figures' text this many times its size, 1 to 3; default: 1.
    pub font_scale: Option<f64>,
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
    /// `[output] figure_width`, inches.
    pub figure_width: Option<f64>,
    /// `[output] font_scale`.
    pub font_scale: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            dir: None,
            plots: true,
            figure: None,
            animation: false,
            trace_every: 1,
            figure_width: None,
            font_scale: 1.0,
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
            figure_width: self.figure_width.as_deref().map(inches).transpose()?,
            font_scale: match self.font_scale {
                None => d.font_scale,
                Some(s) if (1.0..=3.0).contains(&s) => s,
                Some(s) => {
                    return Err(FieldError::new(
                        "output.font_scale",
                        format!("expected a number from 1 to 3 (times the text's size), got {s}"),
                    ));
                }
            },
        })
    }
}

/// `[output] figure_width`: a length with its unit, in inches.
fn inches(width: &str) -> Result<f64, FieldError> {
    const UNITS: [(&str, f64); 4] = [
        ("in", 1.0),
        ("cm", 1.0 / 2.54),
        ("mm", 1.0 / 25.4),
        ("pt", 1.0 / 72.0),
    ];
    let bad = |why: &str| {
        FieldError::new(
            "output.figure_width",
            format!(
                "expected a width with its unit (in, cm, mm or pt), from 1 to 20 in, such as \
                 \"3.4in\" (one IEEE column) or \"7in\" (two): {why}, got {width:?}"
            ),
        )
    };
    let trimmed = width.trim();
    let (number, per_unit) = UNITS
        .iter()
        .find_map(|(unit, k)| trimmed.strip_suffix(unit).map(|n| (n.trim_end(), *k)))
        .ok_or_else(|| bad("no unit"))?;
    let value: f64 = number.parse().map_err(|_| bad("not a number"))?;
    let inches = value * per_unit;
    if !(1.0..=20.0).contains(&inches) {
        return Err(bad("out of range"));
    }
    Ok(inches)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_widths_are_read_in_their_units() {
        for (width, expected) in [
            ("3.4in", 3.4),
            ("7 in", 7.0),
            ("8.636cm", 3.4),
            ("86.36mm", 3.4),
            ("244.8pt", 3.4),
        ] {
            let got = inches(width).unwrap();
            assert!((got - expected).abs() < 1e-12, "{width}: {got}");
        }
    }

    #[test]
    fn bad_figure_widths_and_font_scales_say_what_is_expected() {
        for (width, why) in [
            ("3.4", "no unit"),
            ("3.4 inches", "no unit"),
            ("in", "not a number"),
            ("three in", "not a number"),
            ("NaNin", "out of range"),
            ("0.5in", "out of range"),
            ("30in", "out of range"),
            ("-3.4in", "out of range"),
        ] {
            let e = inches(width).unwrap_err();
            assert_eq!(e.key, "output.figure_width");
            assert!(
                e.message.contains(why) && e.message.contains("in, cm, mm or pt"),
                "{width}: {}",
                e.message
            );
        }
        for scale in [0.5, 3.5, f64::NAN] {
            let t = Table {
                font_scale: Some(scale),
                ..Table::default()
            };
            let e = t.check().unwrap_err();
            assert_eq!(e.key, "output.font_scale");
            assert!(e.message.contains("from 1 to 3"), "{}", e.message);
        }
        let t = Table {
            figure_width: Some("7in".into()),
            font_scale: Some(1.5),
            ..Table::default()
        };
        let s = t.check().unwrap();
        assert_eq!((s.figure_width, s.font_scale), (Some(7.0), 1.5));
    }
}
