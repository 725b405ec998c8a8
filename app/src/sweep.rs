//! `underarm sweep SCENE`: one scene over a grid of values (`[sweep] grid = {...}`) or over seeds
//! (`[sweep] seeds = N`, with `[sweep.draw]` saying what each seed draws), run in parallel. The
//! runs are independent and collected in order, so results do not depend on the thread count.

use crate::experiment::{Experiment, ExperimentError, RunResult};
use crate::lockstep;
use crate::output::report_json;
use crate::progress::Progress;
use crate::safe_write::write_new;
use crate::scene::sweep::DrawSpec;
pub use crate::scene::sweep::GridValue;
use crate::scene::{FieldError, Override, Scene, SceneError};
pub use crate::shard::Shard;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use rayon::prelude::*;
use serde_json::{Map, Value, json};
use std::io;
use std::path::Path;

/// One run of a sweep: its grid values, its seed, what it drew, how it ended and its numbers.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    /// The run's index in the whole sweep (a shard runs some of them).
    pub run: usize,
    /// The run's grid values, key by key, each as its scene was given it (an integer where the
    /// key is one, a word, a boolean).
    pub point: Vec<(String, GridValue)>,
    /// The run's seed.
    pub seed: u64,
    /// The values `[sweep.draw]` drew for this run (`draw.release_lag`, ...).
    pub drawn: Vec<(String, f64)>,
    /// How the run ended.
    pub status: Status,
    /// The run's numbers by column (`peak_torque`, `brake_slipped`, `diverged`, ...).
    pub values: Vec<(String, f64)>,
}

impl Row {
    /// The run's number in `column`: a grid key's (where it is a number), a draw's or a
    /// result's (`final_error.psi`, ...); `None` where the run has none.
    pub fn value(&self, column: &str) -> Option<f64> {
        match grid_value(self, column) {
            Some(v) => v.as_f64(),
            None => self
                .drawn
                .iter()
                .chain(&self.values)
                .find(|(k, _)| k == column)
                .map(|(_, v)| *v),
        }
    }
}

/// How a sweep's run ended. Only `Ok` runs enter the statistics; the others are counted.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum Status {
    /// The run ended normally.
    #[default]
    Ok,
    /// The controller refused the point's plan (the run did not start).
    Refused(Why),
    /// The plant diverged (the numbers are those up to the divergence).
    Diverged(Why),
}

/// Why a run did not end `ok`: a machine-readable code (e.g. `torque_limit`, `runaway`) and the
/// sentence.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Why {
    /// The machine-readable code (`reason_code`).
    pub code: String,
    /// The sentence (`reason`).
    pub reason: String,
}

impl Why {
    fn new(code: &str, reason: impl std::fmt::Display) -> Why {
        Why {
            code: code.to_string(),
            reason: reason.to_string(),
        }
    }
}

impl Status {
    /// The status's name: `ok`, `refused` or `diverged` (`summary.csv`'s `status`).
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Refused(_) => "refused",
            Status::Diverged(_) => "diverged",
        }
    }

    /// The reason's sentence (`summary.csv`'s `reason`); empty for an `ok` run.
    pub fn reason(&self) -> &str {
        self.why().map_or("", |w| &w.reason)
    }

    /// The reason's code (`summary.csv`'s `reason_code`); empty for an `ok` run.
    pub fn code(&self) -> &str {
        self.why().map_or("", |w| &w.code)
    }

    fn why(&self) -> Option<&Why> {
        match self {
            Status::Ok => None,
            Status::Refused(w) | Status::Diverged(w) => Some(w),
        }
    }

    /// The status that [`Status::as_str`] names, with its reason and code; None for another
    /// name.
    pub fn from_parts(status: &str, code: String, reason: String) -> Option<Status> {
        let why = Why { code, reason };
        match status {
            "ok" => Some(Status::Ok),
            "refused" => Some(Status::Refused(why)),
            "diverged" => Some(Status::Diverged(why)),
            _ => None,
        }
    }
}

/// Statistics of one column over the runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aggregate {
    /// The smallest value.
    pub min: f64,
    /// The largest value.
    pub max: f64,
    /// The mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub std: f64,
    /// The largest magnitude.
    pub abs_max: f64,
    /// The mean magnitude.
    pub abs_mean: f64,
}

/// A finished sweep: its rows, its columns and their statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepResult {
    /// The scene's name.
    pub scene: String,
    /// One row per run, in run order.
    pub rows: Vec<Row>,
    /// The numeric columns, in `summary.csv`'s order.
    pub columns: Vec<String>,
    /// Each column's statistics over the `ok` runs.
    pub aggregates: Vec<(String, Aggregate)>,
}

/// `summary.csv`'s leading columns; a sweep with a refused or diverged run has `reason_code`
/// after `reason` (a sweep whose runs all ended `ok` has no such column).
const HEAD: [&str; 4] = ["run", "seed", "status", "reason"];
const HEAD_WITH_CODE: [&str; 5] = ["run", "seed", "status", "reason", "reason_code"];

impl SweepResult {
    /// `summary.csv`'s columns before the grid keys: `run`, `seed`, `status`, `reason`, and
    /// `reason_code` where some run was refused or diverged.
    pub fn lead_columns(&self) -> &'static [&'static str] {
        if self.rows.iter().any(|r| r.status != Status::Ok) {
            &HEAD_WITH_CODE
        } else {
            &HEAD
        }
    }

    /// The statistics of `column`, if it is one.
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
    Point {
        /// The point, `key = value, ...`.
        point: String,
        /// Why its scene does not load.
        error: Box<SceneError>,
    },
    /// The scene has no `[sweep]` table.
    #[error("{0}: no [sweep] table (expected `grid = {{...}}` or `seeds = N`)")]
    NoSweep(String),
}

/// `key = value, ...` of a grid point.
fn label(point: &[(String, GridValue)]) -> String {
    point
        .iter()
        .map(|(k, v)| format!("{k} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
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
    let mut points: Vec<Vec<(String, GridValue)>> = vec![Vec::new()];
    for (key, axis) in &spec.grid {
        // Each value as the point's scene text holds it: typed as the value it replaces.
        let values: Vec<GridValue> = axis
            .values()
            .into_iter()
            .map(|v| {
                let written = base.written(&Override::new(key, v.to_toml()));
                GridValue::from_toml(&written).unwrap_or(v)
            })
            .collect();
        points = points
            .into_iter()
            .flat_map(|p| {
                values.iter().map(move |v| {
                    let mut p = p.clone();
                    p.push((key.clone(), v.clone()));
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
            let overrides: Vec<Override> = point
                .iter()
                .map(|(k, v)| Override::new(k, v.to_toml()))
                .collect();
            scene.apply(&overrides).map_err(|error| SweepError::Point {
                point: label(&point),
                error: Box::new(base.at_sweep_point(error, &point)),
            })?;
        }
        scene.sweep = None;
        for i in 0..seeds {
            let seed = base.timing.seed.wrapping_add(i);
            let mut s = scene.clone();
            let drawn = if spec.seeds.is_some() {
                draw(&mut s, &spec.draw, seed)
            } else {
                Vec::new()
            };
            out.push((
                s,
                Row {
                    run: out.len(),
                    point: point.clone(),
                    seed,
                    drawn,
                    ..Row::default()
                },
            ));
        }
    }
    Ok(out)
}

/// Applies one seed's draws to a scene: the sensors' noise seed, brake lags, count phases and
/// the plant's parameters (the controller keeps its own model where the scene says so).
/// Returns what was drawn, as `draw.<name>` columns.
fn draw(s: &mut Scene, d: &DrawSpec, seed: u64) -> Vec<(String, f64)> {
    s.timing.seed = seed;
    let mut drawn = Vec::new();
    let mut note = |key: &str, v: f64| drawn.push((format!("draw.{key}"), v));
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1);
    let uniform = |[lo, hi]: [f64; 2], rng: &mut ChaCha8Rng| lo + (hi - lo) * rng.random::<f64>();
    if let Some(b) = s.brake.as_mut() {
        if let Some(r) = d.release_lag {
            b.params.release_lag = uniform(r, &mut rng);
            note("release_lag", b.params.release_lag);
        }
        if let Some(r) = d.engage_lag {
            b.params.engage_lag = uniform(r, &mut rng);
            note("engage_lag", b.params.engage_lag);
        }
    }
    if d.count_phase {
        s.sensors.count_phase = [rng.random::<f64>(), rng.random::<f64>()];
        note("phi_count_phase", s.sensors.count_phase[0]);
        note("psi_count_phase", s.sensors.count_phase[1]);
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
    if d.inertia_sigma > 0.0 {
        note("link1.mass", a.link1.mass);
        note("link1.inertia", a.link1.inertia);
        note("link2.mass", a.link2.mass);
        note("link2.inertia", a.link2.inertia);
        note("rotor_inertia", a.rotor_inertia);
    }
    if d.friction_sigma > 0.0 {
        note("joint1.viscous", a.joint1.viscous);
        note("joint1.coulomb", a.joint1.coulomb);
    }
    drawn
}

/// Runs every scene of the sweep in the scene file `path` on the current rayon pool.
pub fn run(path: &Path, progress: &dyn Progress) -> Result<SweepResult, SweepError> {
    run_shard(&Scene::load(path)?, None, progress)
}

/// Runs the scenes of `base`'s sweep (those of `shard`, if given) on the current rayon pool.
pub fn run_shard(
    base: &Scene,
    shard: Option<Shard>,
    progress: &dyn Progress,
) -> Result<SweepResult, SweepError> {
    let mut scenes = scenes_of(base)?;
    if let Some(Shard { k, n }) = shard {
        scenes.retain(|(_, row)| row.run % n == k - 1);
    }
    Ok(run_scenes(scenes, progress))
}

/// Runs scenes of a sweep ([`scenes_of`]) on the current rayon pool, collected in order.
pub fn run_scenes(scenes: Vec<(Scene, Row)>, progress: &dyn Progress) -> SweepResult {
    let name = scenes
        .first()
        .map(|(s, _)| s.name.clone())
        .unwrap_or_default();
    progress.start(scenes.len() as u64);
    // Each chunk is built, run and reduced to its rows on a worker: a sweep holds a chunk's
    // traces per thread and a row per run, never all the runs. Every run's numbers are those
    // of the run on a plant of its own, whatever the chunks.
    let mut rows: Vec<(usize, Row)> = chunks(scenes, rayon::current_num_threads())
        .into_par_iter()
        .flat_map_iter(|chunk| {
            let rows = run_chunk(chunk);
            progress.advance(rows.len() as u64);
            rows
        })
        .collect();
    progress.finish();
    rows.sort_by_key(|(i, _)| *i);
    collect(name, rows.into_iter().map(|(_, row)| row).collect())
}

/// The scenes, each with its place in the sweep, in chunks that run together: Rapier runs with
/// the same step settings, split into worlds by [`lockstep::world_sizes`]; every other run
/// alone.
fn chunks(scenes: Vec<(Scene, Row)>, threads: usize) -> Vec<Vec<(usize, Scene, Row)>> {
    let mut groups: Vec<Vec<(usize, Scene, Row)>> = Vec::new();
    let mut group_of = std::collections::HashMap::new();
    for (i, (scene, row)) in scenes.into_iter().enumerate() {
        match lockstep::settings(&scene) {
            Some(key) => {
                let g = *group_of.entry(key).or_insert_with(|| {
                    groups.push(Vec::new());
                    groups.len() - 1
                });
                groups[g].push((i, scene, row));
            }
            None => groups.push(vec![(i, scene, row)]),
        }
    }
    let mut out = Vec::new();
    for group in groups {
        let n = group.len();
        let steps = group.iter().map(|(_, s, _)| s.steps()).max().unwrap_or(0);
        let mut group = group.into_iter();
        for size in lockstep::world_sizes(n, steps, threads) {
            out.push(group.by_ref().take(size).collect());
        }
    }
    out
}

/// One chunk's rows, each with its place in the sweep.
fn run_chunk(chunk: Vec<(usize, Scene, Row)>) -> Vec<(usize, Row)> {
    if let [(i, scene, row)] = &chunk[..] {
        return vec![(*i, run_point(scene, row.clone()))];
    }
    let scenes: Vec<&Scene> = chunk.iter().map(|(_, s, _)| s).collect();
    let results = lockstep::run(&scenes);
    chunk
        .into_iter()
        .zip(results)
        .map(|((i, _, row), result)| (i, row_of(row, result)))
        .collect()
}

/// The sweep's result from its rows, in order: the columns (in order of first appearance) and
/// the statistics of its `ok` rows.
pub fn collect(name: String, rows: Vec<Row>) -> SweepResult {
    let mut columns: Vec<String> = Vec::new();
    for row in &rows {
        let grid = row.point.iter().map(|(k, _)| k);
        for k in grid.chain(row.drawn.iter().chain(&row.values).map(|(k, _)| k)) {
            if !columns.contains(k) {
                columns.push(k.clone());
            }
        }
    }
    let aggregates = columns
        .iter()
        .filter(|c| {
            // A grid key of words or booleans has no statistics.
            rows.iter()
                .all(|r| grid_value(r, c).is_none_or(|v| v.as_f64().is_some()))
        })
        .filter_map(|c| {
            let xs: Vec<f64> = rows
                .iter()
                .filter(|r| r.status == Status::Ok)
                .filter_map(|r| r.value(c))
                .collect();
            aggregate(&xs).map(|a| (c.clone(), a))
        })
        .collect();
    SweepResult {
        scene: name,
        rows,
        columns,
        aggregates,
    }
}

/// One point's run, as a row: refused and diverged runs are marked, not fatal.
pub fn run_point(scene: &Scene, row: Row) -> Row {
    row_of(row, Experiment::new(scene).map(Experiment::run))
}

/// A run's row: its status and numbers, or the refusal of its plan.
fn row_of(row: Row, result: Result<RunResult, ExperimentError>) -> Row {
    match result {
        Err(why) => Row {
            status: Status::Refused(Why::new(why.code(), &why)),
            ..row
        },
        Ok(r) => Row {
            status: r
                .stopped
                .as_ref()
                .map_or(Status::Ok, |e| Status::Diverged(Why::new(e.code(), e))),
            values: numbers(&r),
            ..row
        },
    }
}

/// The run's value of a grid key, if `column` is one.
fn grid_value<'a>(r: &'a Row, column: &str) -> Option<&'a GridValue> {
    r.point.iter().find(|(k, _)| k == column).map(|(_, v)| v)
}

/// A run's numbers: the runner's (how the run ended: its final state and, where an aim is
/// named, its error to it and its arrival), then the controller's report flattened to dotted
/// keys.
fn numbers(r: &RunResult) -> Vec<(String, f64)> {
    let end = r.final_state;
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
        ("final_state.phi".to_string(), end.phi),
        ("final_state.psi".to_string(), end.psi),
        ("final_state.phi_dot".to_string(), end.phi_dot),
        ("final_state.psi_dot".to_string(), end.psi_dot),
    ];
    if r.aim.is_some() {
        out.push((
            "arrived".to_string(),
            if r.arrival.is_some() { 1.0 } else { 0.0 },
        ));
        out.extend(r.arrival.map(|t| ("arrival".to_string(), t)));
    }
    let [phi, psi] = aim_of(r);
    out.extend(phi.map(|a| ("aim_error.phi".to_string(), end.phi - a)));
    out.extend(psi.map(|a| ("aim_error.psi".to_string(), end.psi - a)));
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

/// The joint angles a run aims at, rad: the controller's [`Aim`](underarm_control::Aim), else
/// the targets its scene's `[controller]` names ([`Goal`](crate::scene::controller::Goal));
/// None on a joint neither names.
fn aim_of(r: &RunResult) -> [Option<f64>; 2] {
    match r.aim {
        Some(aim) => [Some(aim.phi), Some(aim.psi)],
        None => r.scene.controller.goal().joints,
    }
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

/// Joins the `summary.csv` files of a sweep's shards (in `dirs`) into the whole sweep's result:
/// `base`'s sweep gives every run's point, seed and draws, the shards its status and numbers.
pub fn merge(base: &Scene, dirs: &[std::path::PathBuf]) -> Result<SweepResult, String> {
    let scenes = scenes_of(base).map_err(|e| e.to_string())?;
    let name = scenes
        .first()
        .map(|(s, _)| s.name.clone())
        .unwrap_or_default();
    let mut rows: Vec<Option<Row>> = vec![None; scenes.len()];
    let mut shards: Vec<Shard> = Vec::new();
    for dir in dirs {
        let (shard, text) = crate::shard::read(dir, base)?;
        if let Some(other) = shards.iter().find(|s| s.n != shard.n || s.k == shard.k) {
            return Err(format!(
                "{}: shard {}/{} does not go with shard {}/{} (one split, each shard once)",
                dir.display(),
                shard.k,
                shard.n,
                other.k,
                other.n
            ));
        }
        shards.push(shard);
        let file = dir.join("summary.csv");
        let at = |line: usize, what: String| format!("{}:{line}: {what}", file.display());
        let mut lines = text.lines();
        let header = csv_fields(lines.next().unwrap_or_default());
        let lead = if header.get(..5).is_some_and(|h| h == HEAD_WITH_CODE) {
            HEAD_WITH_CODE.len()
        } else if header.get(..4).is_some_and(|h| h == HEAD) {
            HEAD.len()
        } else {
            return Err(at(1, "expected the header of a sweep's summary.csv".into()));
        };
        for (i, line) in lines.enumerate() {
            let f = csv_fields(line);
            if f.len() != header.len() {
                return Err(at(
                    i + 2,
                    format!("expected {} fields, got {}", header.len(), f.len()),
                ));
            }
            let run: usize = f[0]
                .parse()
                .map_err(|_| at(i + 2, format!("bad run `{}`", crate::limits::shown(&f[0]))))?;
            let Some((_, base)) = scenes.get(run) else {
                return Err(at(i + 2, format!("run {run} is not in {}", base.file)));
            };
            if rows[run].is_some() {
                return Err(at(i + 2, format!("run {run} is in two shards")));
            }
            let reason = f.get(3).cloned().unwrap_or_default();
            let code = f.get(4).filter(|_| lead > HEAD.len()).cloned();
            let name = f.get(2).map(String::as_str).unwrap_or_default();
            let status =
                Status::from_parts(name, code.unwrap_or_default(), reason).ok_or_else(|| {
                    at(
                        i + 2,
                        format!("bad status `{}`", crate::limits::shown(name)),
                    )
                })?;
            let known: Vec<&String> = base
                .point
                .iter()
                .map(|(k, _)| k)
                .chain(base.drawn.iter().map(|(k, _)| k))
                .collect();
            let mut values = Vec::new();
            for (key, cell) in header.iter().zip(&f).skip(lead) {
                if cell.is_empty() || known.contains(&key) {
                    continue;
                }
                let v = cell.parse().map_err(|_| {
                    at(
                        i + 2,
                        format!("bad number `{}`", crate::limits::shown(cell)),
                    )
                })?;
                values.push((key.clone(), v));
            }
            rows[run] = Some(Row {
                status,
                values,
                ..base.clone()
            });
        }
    }
    let missing: Vec<String> = (0..rows.len())
        .filter(|&i| rows[i].is_none())
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(format!("the shards lack runs {}", missing.join(", ")));
    }
    Ok(collect(name, rows.into_iter().flatten().collect()))
}

/// The fields of one `summary.csv` line (a quoted field may hold commas and doubled quotes).
fn csv_fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        let field = fields.last_mut().expect("one field at least");
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            _ => field.push(c),
        }
    }
    fields
}

/// A CSV field on one line: quoted when it holds a comma or a quote.
fn csv_text(s: &str) -> String {
    // One row per line: a line break in a reason becomes a space.
    let s = s.replace(['\n', '\r'], " ");
    if s.contains([',', '"']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s
    }
}

/// `summary.csv`: a header, then one row per run (an empty field where a run lacks a column).
pub fn write_csv(w: &mut dyn io::Write, r: &SweepResult) -> io::Result<()> {
    let lead = r.lead_columns();
    let mut header: Vec<String> = lead.iter().map(|c| c.to_string()).collect();
    header.extend(r.columns.iter().cloned());
    writeln!(w, "{}", header.join(","))?;
    let mut num = ryu::Buffer::new();
    for row in &r.rows {
        let mut line = format!(
            "{},{},{},{}",
            row.run,
            row.seed,
            row.status.as_str(),
            csv_text(row.status.reason())
        );
        if lead.len() > HEAD.len() {
            line.push(',');
            line.push_str(&csv_text(row.status.code()));
        }
        for c in &r.columns {
            line.push(',');
            match grid_value(row, c) {
                Some(GridValue::Float(v)) => line.push_str(num.format(*v)),
                Some(GridValue::Integer(i)) => line.push_str(&i.to_string()),
                Some(GridValue::Bool(b)) => line.push_str(if *b { "true" } else { "false" }),
                Some(GridValue::Word(w)) => line.push_str(&csv_text(w)),
                None => {
                    if let Some(v) = row.value(c) {
                        line.push_str(num.format(v));
                    }
                }
            }
        }
        writeln!(w, "{line}")?;
    }
    Ok(())
}

/// Writes `summary.csv` (one row per run) and `summary.json` (the aggregates) into `dir` (a
/// staging folder).
pub fn write(dir: &Path, r: &SweepResult) -> io::Result<()> {
    write_new(&dir.join("summary.csv"), |w| write_csv(w, r))?;
    let mut aggregates = Map::new();
    for (c, a) in &r.aggregates {
        aggregates.insert(
            c.clone(),
            json!({ "min": a.min, "max": a.max, "mean": a.mean, "std": a.std,
                    "abs_max": a.abs_max, "abs_mean": a.abs_mean }),
        );
    }
    let count = |status: &str| {
        r.rows
            .iter()
            .filter(|x| x.status.as_str() == status)
            .count()
    };
    // The aggregates are over the `ok` runs only.
    let summary = json!({ "scene": r.scene, "runs": r.rows.len(), "ok": count("ok"),
                          "refused": count("refused"), "diverged": count("diverged"),
                          "aggregates": aggregates });
    write_new(&dir.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(name: &str, sweep: &str) -> SweepResult {
        let dir =
            std::env::temp_dir().join(format!("underarm-sweep-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.toml");
        let text = format!(
            "name = \"s\"\nduration = 0.05\n[brake]\n[actuator]\ntorque_limit = 1e9\n\
             [plant]\nengine = \"analytic\"\n[controller]\nkind = \"open_loop\"\n\
             torque = {{ kind = \"step\", amplitude = 0.1 }}\n{sweep}"
        );
        std::fs::write(&path, text).unwrap();
        let r = run(&path, &crate::progress::Silent).unwrap();
        std::fs::remove_dir_all(&dir).unwrap();
        r
    }

    #[test]
    fn a_diverged_run_is_a_marked_row_kept_out_of_the_statistics() {
        let r = sweep(
            "diverged",
            "[sweep]\ngrid = { \"controller.torque.amplitude\" = [0.1, 1e9] }\n",
        );
        let status: Vec<&str> = r.rows.iter().map(|x| x.status.as_str()).collect();
        assert_eq!(status, ["ok", "diverged"]);
        assert!(r.rows[1].status.reason().contains("diverged"));
        assert_eq!(
            (r.rows[0].status.code(), r.rows[1].status.code()),
            ("", "runaway")
        );
        let peak = r.aggregate("peak_torque").unwrap();
        assert_eq!((peak.min, peak.max), (0.1, 0.1));
    }

    #[test]
    fn the_reason_code_is_a_column_beside_the_reason_only_where_a_run_did_not_end_ok() {
        let csv = |r: &SweepResult| {
            let mut out = Vec::new();
            write_csv(&mut out, r).unwrap();
            String::from_utf8(out).unwrap()
        };
        let r = sweep(
            "coded",
            "[sweep]\ngrid = { \"controller.torque.amplitude\" = [0.1, 1e9] }\n",
        );
        let text = csv(&r);
        let lines: Vec<&str> = text.lines().collect();
        assert!(
            lines[0].starts_with("run,seed,status,reason,reason_code,controller.torque"),
            "{text}"
        );
        assert!(lines[1].starts_with("0,0,ok,,,0.1,"), "{text}");
        assert!(lines[2].contains(",runaway,1000000000.0,"), "{text}");
        let ok = sweep(
            "uncoded",
            "[sweep]\ngrid = { \"controller.torque.amplitude\" = [0.1, 0.2] }\n",
        );
        assert!(csv(&ok).starts_with("run,seed,status,reason,controller.torque"));
    }

    fn column(r: &SweepResult, row: usize, key: &str) -> Option<f64> {
        r.rows[row].value(key)
    }

    #[test]
    fn a_pd_sweeps_rows_say_how_each_run_ended_its_final_state_and_error_to_the_set_point() {
        // Joint 1 by PD to 1 rad against a drive with Coulomb friction, joint 2 held: joint 1
        // stalls where the friction holds the PD's torque, within coulomb / kp of the set point.
        let dir = std::env::temp_dir().join(format!("underarm-sweep-{}-pd", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("s.toml");
        let text = "name = \"pd\"\nduration = 2.0\n[arm.joint1]\nviscous = 2.2\ncoulomb = 4.3\n\
                    [brake]\ninitially = \"holding\"\n[initial]\npsi = \"pi/6\"\n\
                    [plant]\nengine = \"analytic\"\n[controller]\nkind = \"pd\"\n\
                    setpoint = \"1 rad\"\nkp = 60.0\nkd = 8.0\nhold = true\n\
                    [sweep]\ngrid = { \"controller.kp\" = [40.0, 80.0] }\n";
        std::fs::write(&path, text).unwrap();
        let r = run(&path, &crate::progress::Silent).unwrap();
        let mut csv = Vec::new();
        write_csv(&mut csv, &r).unwrap();
        let csv = String::from_utf8(csv).unwrap();
        assert!(
            csv.lines().next().unwrap().starts_with(
                "run,seed,status,reason,controller.kp,peak_torque,brake_slipped,diverged,\
                 final_state.phi,final_state.psi,final_state.phi_dot,final_state.psi_dot,\
                 aim_error.phi"
            ),
            "{csv}"
        );
        // PD names joint 1's target only, and no arrival band.
        for absent in ["aim_error.psi", "arrived", "arrival"] {
            assert!(!r.columns.iter().any(|c| c == absent), "{absent}: {csv}");
        }
        let scenes = scenes_of(&Scene::load(&path).unwrap()).unwrap();
        for (i, kp) in [40.0, 80.0].into_iter().enumerate() {
            let phi = column(&r, i, "final_state.phi").unwrap();
            let error = column(&r, i, "aim_error.phi").unwrap();
            assert_eq!(error, phi - 1.0);
            assert!(error.abs() <= 4.3 / kp, "kp {kp}: stalled {error} rad off");
            assert!(column(&r, i, "final_state.phi_dot").unwrap().abs() < 1e-6);
            // The brake held joint 2 where it started.
            let psi = column(&r, i, "final_state.psi").unwrap();
            assert!((psi - std::f64::consts::FRAC_PI_6).abs() < 1e-9, "{psi}");
            // The row's state is the run's own.
            let end = Experiment::new(&scenes[i].0).unwrap().run().final_state;
            let row = ["phi", "psi", "phi_dot", "psi_dot"]
                .map(|k| column(&r, i, &format!("final_state.{k}")).unwrap());
            assert_eq!(row, [end.phi, end.psi, end.phi_dot, end.psi_dot]);
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn an_aim_gives_the_error_on_both_joints_beside_the_arrival() {
        // Arai's PTP move aims at (pi/2, pi/3) with a band: the runner's error on the true final
        // state is the paper's final error, which the controller reports from the same state.
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/arai/ptp.toml");
        let row = run_point(&Scene::load(&path).unwrap(), Row::default());
        let keys: Vec<&str> = row.values.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(
            keys[..10],
            [
                "peak_torque",
                "brake_slipped",
                "diverged",
                "final_state.phi",
                "final_state.psi",
                "final_state.phi_dot",
                "final_state.psi_dot",
                "arrived",
                "arrival",
                "aim_error.phi",
            ]
        );
        assert_eq!(keys[10], "aim_error.psi");
        for joint in ["phi", "psi"] {
            let ours = row.value(&format!("aim_error.{joint}")).unwrap();
            let paper = row.value(&format!("final_error.{joint}")).unwrap();
            assert_eq!(ours, paper, "{joint}");
        }
        // Open loop aims at nothing: the final state only.
        let r = sweep(
            "aimless",
            "[sweep]\ngrid = { \"controller.torque.amplitude\" = [0.1] }\n",
        );
        assert!(r.columns.iter().any(|c| c == "final_state.psi_dot"));
        assert!(!r.columns.iter().any(|c| c.starts_with("aim_error")));
    }

    #[test]
    fn drawn_values_are_columns() {
        let r = sweep(
            "drawn",
            "[sweep]\nseeds = 2\n[sweep.draw]\nrelease_lag = [0.01, 0.02]\ncount_phase = true\n",
        );
        for row in &r.rows {
            let keys: Vec<&str> = row.drawn.iter().map(|(k, _)| k.as_str()).collect();
            assert_eq!(
                keys,
                [
                    "draw.release_lag",
                    "draw.phi_count_phase",
                    "draw.psi_count_phase"
                ]
            );
            assert!((0.01..=0.02).contains(&row.drawn[0].1));
        }
        assert_ne!(r.rows[0].drawn, r.rows[1].drawn, "each seed draws its own");
        assert!(r.columns.iter().any(|c| c == "draw.release_lag"));
    }
}
