//! `underarm sweep SCENE`: one scene over a grid of values (`[sweep] grid = {...}`) or over seeds
//! (`[sweep] seeds = N`, with `[sweep.draw]` saying what each seed draws), run in parallel. The
//! runs are independent and collected in order, so results do not depend on the thread count.

use crate::experiment::{Experiment, ExperimentError, RunResult};
use crate::output::{report_json, write_atomically};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Override, Scene, SceneError};
use indicatif::{ProgressBar, ProgressStyle};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde::Deserialize;
use serde_json::{Map, Value, json};
use std::collections::BTreeMap;
use std::io;
use std::path::Path;

/// The `[sweep]` table.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Scene keys (dotted, e.g. `controller.target.psi`) and the values each takes; the runs
    /// are every combination, keys in sorted order.
    #[serde(default)]
    pub grid: BTreeMap<String, Axis>,
    /// Runs per grid point, each with its own seed and draws.
    pub seeds: Option<u64>,
    #[serde(default)]
    pub draw: DrawSpec,
}

/// The values of one grid key: a list, or `{ from, to, step }` (both ends included).
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(untagged)]
pub enum Axis {
    Values(Vec<Angle>),
    Range { from: Angle, to: Angle, step: Angle },
}

/// What each seed draws (nothing unless named).
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DrawSpec {
    /// Brake release lag, uniform in `[lo, hi]`, s.
    pub release_lag: Option<[f64; 2]>,
    /// Brake engage lag, uniform in `[lo, hi]`, s.
    pub engage_lag: Option<[f64; 2]>,
    /// Both encoders' count phase, uniform in `[0, 1)`.
    #[serde(default)]
    pub count_phase: bool,
    /// Relative standard deviation of the plant's masses and inertias (links, rotor).
    #[serde(default)]
    pub inertia_sigma: f64,
    /// Relative standard deviation of the plant's friction coefficients.
    #[serde(default)]
    pub friction_sigma: f64,
}

impl Axis {
    pub fn values(&self) -> Vec<f64> {
        match self {
            Axis::Values(v) => v.iter().map(|a| a.0).collect(),
            Axis::Range { from, to, step } => {
                let n = ((to.0 - from.0) / step.0).round() as usize;
                (0..=n).map(|i| from.0 + i as f64 * step.0).collect()
            }
        }
    }
}

impl SweepSpec {
    pub fn check(&self) -> Result<(), FieldError> {
        for (key, axis) in &self.grid {
            let k = format!("grid.{key}");
            match axis {
                Axis::Values(v) if v.is_empty() => {
                    return Err(FieldError::new(k, "expected at least one value"));
                }
                Axis::Range { from, to, step } => {
                    let n = (to.0 - from.0) / step.0;
                    if !(0.0..1e6).contains(&n) {
                        return Err(FieldError::new(
                            k,
                            format!(
                                "expected a step that goes from {} to {} in fewer than a million points, got {}",
                                from.0, to.0, step.0
                            ),
                        ));
                    }
                }
                Axis::Values(_) => {}
            }
        }
        if self.seeds == Some(0) {
            return Err(FieldError::new("seeds", "expected at least 1, got 0"));
        }
        let d = &self.draw;
        for (k, range) in [("release_lag", d.release_lag), ("engage_lag", d.engage_lag)] {
            if let Some([lo, hi]) = range
                && !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi)
            {
                return Err(FieldError::new(
                    format!("draw.{k}"),
                    format!("expected [lo, hi] with 0 <= lo <= hi, got [{lo}, {hi}]"),
                ));
            }
        }
        for (k, v) in [
            ("inertia_sigma", d.inertia_sigma),
            ("friction_sigma", d.friction_sigma),
        ] {
            if !(v.is_finite() && (0.0..0.3).contains(&v)) {
                return Err(FieldError::new(
                    format!("draw.{k}"),
                    format!("expected a relative deviation in [0, 0.3), got {v}"),
                ));
            }
        }
        Ok(())
    }
}

/// One run of a sweep: its grid values, its seed, and its numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub point: Vec<(String, f64)>,
    pub seed: u64,
    pub values: Vec<(String, f64)>,
}

/// Statistics of one column over the runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aggregate {
    pub min: f64,
    pub max: f64,
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std: f64,
    pub abs_max: f64,
    pub abs_mean: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct SweepResult {
    pub scene: String,
    pub rows: Vec<Row>,
    pub columns: Vec<String>,
    pub aggregates: Vec<(String, Aggregate)>,
}

impl SweepResult {
    pub fn aggregate(&self, column: &str) -> Option<&Aggregate> {
        self.aggregates
            .iter()
            .find(|(c, _)| c == column)
            .map(|(_, a)| a)
    }
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// The scene does not load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// A grid point's scene does not load.
    #[error("{error} (at sweep point [{point}])")]
    Point { point: String, error: SceneError },
    /// A point's plan was refused (before any run).
    #[error("{error} (at sweep point [{point}], seed {seed})")]
    Refused {
        point: String,
        seed: u64,
        error: ExperimentError,
    },
    /// The scene has no `[sweep]` table.
    #[error("{0}: no [sweep] table (expected `grid = {{...}}` or `seeds = N`)")]
    NoSweep(String),
}

/// `key = value, ...` of a grid point.
fn label(point: &[(String, f64)]) -> String {
    point
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The scenes of a sweep, in order, each with its grid values and seed.
pub fn scenes(path: &Path) -> Result<Vec<(Scene, Row)>, SweepError> {
    scenes_of(&Scene::load(path)?)
}

/// The scenes of `base`'s sweep, in order, each with its grid values and seed.
pub fn scenes_of(base: &Scene) -> Result<Vec<(Scene, Row)>, SweepError> {
    let spec = base
        .sweep
        .clone()
        .ok_or_else(|| SweepError::NoSweep(base.file.clone()))?;
    if base.brake.is_none() {
        let lags = [
            ("release_lag", spec.draw.release_lag),
            ("engage_lag", spec.draw.engage_lag),
        ];
        if let Some((key, _)) = lags.iter().find(|(_, range)| range.is_some()) {
            return Err(base
                .error_at(FieldError::new(
                    format!("sweep.draw.{key}"),
                    "draws a brake lag, but the scene has no [brake]",
                ))
                .into());
        }
    }
    let mut points: Vec<Vec<(String, f64)>> = vec![Vec::new()];
    for (key, axis) in &spec.grid {
        points = points
            .into_iter()
            .flat_map(|p| {
                axis.values().into_iter().map(move |v| {
                    let mut p = p.clone();
                    p.push((key.clone(), v));
                    p
                })
            })
            .collect();
    }
    let seeds = spec.seeds.unwrap_or(1);
    let mut out = Vec::with_capacity(points.len() * seeds as usize);
    for point in points {
        let mut scene = base.clone();
        if !point.is_empty() {
            let overrides: Vec<Override> =
                point.iter().map(|(k, v)| Override::new(k, *v)).collect();
            scene.apply(&overrides).map_err(|error| SweepError::Point {
                point: label(&point),
                error,
            })?;
        }
        scene.sweep = None;
        for i in 0..seeds {
            let seed = base.seed.wrapping_add(i);
            let mut s = scene.clone();
            if spec.seeds.is_some() {
                draw(&mut s, &spec.draw, seed);
            }
            out.push((
                s,
                Row {
                    point: point.clone(),
                    seed,
                    values: Vec::new(),
                },
            ));
        }
    }
    Ok(out)
}

/// Applies one seed's draws to a scene: the sensors' noise seed, brake lags, count phases and
/// the plant's parameters (the controller keeps its own model where the scene says so).
fn draw(s: &mut Scene, d: &DrawSpec, seed: u64) {
    s.seed = seed;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let uniform = |[lo, hi]: [f64; 2], rng: &mut ChaCha8Rng| lo + (hi - lo) * rng.random::<f64>();
    if let Some(b) = s.brake.as_mut() {
        if let Some(r) = d.release_lag {
            b.params.release_lag = uniform(r, &mut rng);
        }
        if let Some(r) = d.engage_lag {
            b.params.engage_lag = uniform(r, &mut rng);
        }
    }
    if d.count_phase {
        s.sensors.count_phase = [rng.random::<f64>(), rng.random::<f64>()];
    }
    let scale = |sigma: f64, rng: &mut ChaCha8Rng| {
        let z: f64 = StandardNormal.sample(rng);
        (1.0 + sigma * z).max(0.0)
    };
    let a = &mut s.arm;
    for link in [&mut a.link1, &mut a.link2] {
        link.mass *= scale(d.inertia_sigma, &mut rng);
        link.inertia *= scale(d.inertia_sigma, &mut rng);
    }
    a.rotor_inertia *= scale(d.inertia_sigma, &mut rng);
    a.joint1.viscous *= scale(d.friction_sigma, &mut rng);
    a.joint1.coulomb *= scale(d.friction_sigma, &mut rng);
}

/// Runs every scene of the sweep on the current rayon pool.
pub fn run(path: &Path, progress: bool) -> Result<SweepResult, SweepError> {
    run_scenes(scenes(path)?, progress)
}

/// Runs the scenes of a sweep ([`scenes_of`]) on the current rayon pool, collected in order.
pub fn run_scenes(scenes: Vec<(Scene, Row)>, progress: bool) -> Result<SweepResult, SweepError> {
    let name = scenes
        .first()
        .map(|(s, _)| s.name.clone())
        .unwrap_or_default();
    let experiments: Vec<Result<Experiment, ExperimentError>> =
        scenes.par_iter().map(|(s, _)| Experiment::new(s)).collect();
    let mut ready = Vec::with_capacity(experiments.len());
    for (e, (_, row)) in experiments.into_iter().zip(&scenes) {
        match e {
            Ok(e) => ready.push(e),
            Err(error) => {
                return Err(SweepError::Refused {
                    point: label(&row.point),
                    seed: row.seed,
                    error,
                });
            }
        }
    }
    let bar = if progress {
        ProgressBar::new(ready.len() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs, {elapsed} ({eta} left)")
            .expect("the template is valid"),
    );
    let results: Vec<RunResult> = ready
        .into_par_iter()
        .map(|e| {
            let r = e.run();
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let rows = results
        .iter()
        .zip(scenes)
        .map(|(r, (_, row))| measured(row, r))
        .collect();
    Ok(collect(name, rows))
}

/// A run's row: its grid values and seed, with the run's numbers.
pub fn measured(row: Row, r: &RunResult) -> Row {
    Row {
        values: numbers(r),
        ..row
    }
}

/// The sweep's table from its rows, in order: the columns in the order they first appear,
/// and each column's aggregate.
pub fn collect(scene: String, rows: Vec<Row>) -> SweepResult {
    let mut columns: Vec<String> = Vec::new();
    for row in &rows {
        for (k, _) in row.point.iter().chain(&row.values) {
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    let aggregates = columns
        .iter()
        .filter_map(|c| {
            let xs: Vec<f64> = rows.iter().filter_map(|r| value(r, c)).collect();
            aggregate(&xs).map(|a| (c.clone(), a))
        })
        .collect();
    SweepResult {
        scene,
        rows,
        columns,
        aggregates,
    }
}

fn value(r: &Row, column: &str) -> Option<f64> {
    r.point
        .iter()
        .chain(&r.values)
        .find(|(k, _)| k == column)
        .map(|(_, v)| *v)
}

/// A run's numbers: the runner's, then the controller's report flattened to dotted keys.
fn numbers(r: &RunResult) -> Vec<(String, f64)> {
    let mut out = vec![
        ("peak_torque".to_string(), r.peak_torque),
        (
            "brake_slipped".to_string(),
            if r.first_slip.is_some() { 1.0 } else { 0.0 },
        ),
        (
            "diverged".to_string(),
            if r.divergence().is_some() { 1.0 } else { 0.0 },
        ),
    ];
    if r.aim.is_some() {
        out.push((
            "arrived".to_string(),
            if r.arrival.is_some() { 1.0 } else { 0.0 },
        ));
        out.extend(r.arrival.map(|t| ("arrival".to_string(), t)));
    }
    fn flatten(prefix: &str, v: &Value, out: &mut Vec<(String, f64)>) {
        match v {
            Value::Number(n) => out.push((prefix.to_string(), n.as_f64().unwrap_or(f64::NAN))),
            Value::Bool(b) => out.push((prefix.to_string(), if *b { 1.0 } else { 0.0 })),
            Value::Object(m) => {
                for (k, v) in m {
                    flatten(&format!("{prefix}.{k}"), v, out);
                }
            }
            _ => {}
        }
    }
    for (k, v) in report_json(&r.report) {
        flatten(&k, &v, &mut out);
    }
    out
}

fn aggregate(xs: &[f64]) -> Option<Aggregate> {
    let n = xs.len();
    if n == 0 {
        return None;
    }
    let mean = xs.iter().sum::<f64>() / n as f64;
    let var = if n > 1 {
        xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64
    } else {
        0.0
    };
    Some(Aggregate {
        min: xs.iter().copied().fold(f64::INFINITY, f64::min),
        max: xs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        mean,
        std: var.sqrt(),
        abs_max: xs.iter().map(|x| x.abs()).fold(0.0, f64::max),
        abs_mean: xs.iter().map(|x| x.abs()).sum::<f64>() / n as f64,
    })
}

/// `summary.csv`: a header, then one row per run (an empty field where a run lacks a column).
pub fn write_csv(w: &mut dyn io::Write, r: &SweepResult) -> io::Result<()> {
    let mut header = vec!["run".to_string(), "seed".to_string()];
    header.extend(r.columns.iter().cloned());
    writeln!(w, "{}", header.join(","))?;
    let mut num = ryu::Buffer::new();
    for (i, row) in r.rows.iter().enumerate() {
        let mut line = format!("{i},{}", row.seed);
        for c in &r.columns {
            line.push(',');
            if let Some(v) = value(row, c) {
                line.push_str(num.format(v));
            }
        }
        writeln!(w, "{line}")?;
    }
    Ok(())
}

/// Writes `summary.csv` (one row per run) and `summary.json` (the aggregates) into `dir`.
pub fn write(dir: &Path, r: &SweepResult) -> io::Result<()> {
    std::fs::create_dir_all(dir)?;
    write_atomically(&dir.join("summary.csv"), |w| write_csv(w, r))?;
    let mut aggregates = Map::new();
    for (c, a) in &r.aggregates {
        aggregates.insert(
            c.clone(),
            json!({ "min": a.min, "max": a.max, "mean": a.mean, "std": a.std,
                    "abs_max": a.abs_max, "abs_mean": a.abs_mean }),
        );
    }
    let summary = json!({ "scene": r.scene, "runs": r.rows.len(), "aggregates": aggregates });
    write_atomically(&dir.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })
}
