//! A run's files: `trace.csv` and `summary.json`, written as new files into the run's staging
//! folder ([`crate::staging`]).

use crate::experiment::RunResult;
use crate::record::{Sample, Trace};
use rayon::prelude::*;
use serde_json::{Map, Value, json};
use std::io::{self, BufWriter, Write};
use std::path::Path;
use underarm_control::{ArmState, Report, ReportValue};

/// The fixed trace columns; the controller's channels follow.
pub const TRACE_COLUMNS: &[&str] = &[
    "t",
    "phi",
    "psi",
    "phi_dot",
    "psi_dot",
    "phi_meas",
    "psi_meas",
    "phi_dot_meas",
    "psi_dot_meas",
    "tau_cmd",
    "tau",
    "brake_cmd",
    "brake_state",
    "phase",
];

/// Last columns of a trace whose arm was pulled from outside (`Experiment::perturb`): the
/// joint torques, N m.
pub(crate) const DISTURBANCE_COLUMNS: [&str; 2] = ["disturbance1", "disturbance2"];

/// Writes a new file at `path` (failing if anything, a link included, is already there), to the
/// disk before it returns. Runs write into a [`crate::staging::Staging`] folder, which makes the
/// whole set appear at once.
pub(crate) fn write_new(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)?;
    let mut w = BufWriter::new(file);
    write(&mut w)?;
    w.into_inner().map_err(|e| e.into_error())?.sync_all()
}

/// Replaces the file at `path` whole (the viewer's saves): written as a new private file beside
/// it ([`write_new`]: never through a link, never a name another writer shares), then renamed
/// over it, which replaces a link at `path` rather than writing its target.
pub(crate) fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    static WRITES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = WRITES.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let tmp = path.with_file_name(format!(".{name}.{}-{n}.tmp", std::process::id()));
    let written = write_new(&tmp, write).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Writes `trace` as `trace.csv`, every `every`-th row from the first (`[output] trace_every`).
/// Rows are formatted in parallel, a few blocks at a time, and written in order: the text held
/// does not grow with the trace.
pub fn write_trace(w: &mut dyn Write, trace: &Trace, every: usize) -> io::Result<()> {
    let mut header: Vec<&str> = TRACE_COLUMNS.to_vec();
    header.extend(trace.channels.iter().map(String::as_str));
    let perturbed = !trace.disturbance.is_empty();
    if perturbed {
        header.extend(DISTURBANCE_COLUMNS);
    }
    writeln!(w, "{}", header.join(","))?;
    let every = every.max(1);
    let rows = trace.samples.len().div_ceil(every);
    let blocks = rows.div_ceil(ROWS_PER_BLOCK);
    let group = 2 * rayon::current_num_threads();
    for first in (0..blocks).step_by(group) {
        let text: Vec<String> = (first..blocks.min(first + group))
            .into_par_iter()
            .map(|b| {
                let end = rows.min((b + 1) * ROWS_PER_BLOCK);
                let mut block = String::with_capacity((end - b * ROWS_PER_BLOCK) * 256);
                let mut values = Vec::new();
                for k in (b * ROWS_PER_BLOCK..end).map(|r| r * every) {
                    values.clear();
                    values.extend_from_slice(trace.values_at(k));
                    if perturbed {
                        values.extend(trace.disturbance[k]);
                    }
                    push_row(&mut block, &trace.samples[k], &values);
                }
                block
            })
            .collect();
        for block in text {
            w.write_all(block.as_bytes())?;
        }
    }
    Ok(())
}

const ROWS_PER_BLOCK: usize = 8192;

/// One trace row: the sample's fixed columns, then the controller's `values`.
pub(crate) fn push_row(line: &mut String, s: &Sample, values: &[f64]) {
    let mut num = ryu::Buffer::new();
    let numbers = [
        s.measured.t,
        s.truth.phi,
        s.truth.psi,
        s.truth.phi_dot,
        s.truth.psi_dot,
        s.measured.phi,
        s.measured.psi,
        s.measured.phi_dot,
        s.measured.psi_dot,
        s.tau_cmd,
        s.tau,
    ];
    for x in numbers {
        line.push_str(num.format(x));
        line.push(',');
    }
    line.push_str(s.brake_cmd.as_str());
    line.push(',');
    line.push_str(s.brake.as_str());
    line.push(',');
    line.push_str(s.phase);
    for x in values {
        line.push(',');
        line.push_str(num.format(*x));
    }
    line.push('\n');
}

pub(crate) fn state_json(s: &ArmState) -> Value {
    json!({ "phi": number(s.phi), "psi": number(s.psi), "phi_dot": number(s.phi_dot),
            "psi_dot": number(s.psi_dot) })
}

/// A number as JSON; JSON has no NaN or infinity, so those are written as the strings `"NaN"`,
/// `"inf"` and `"-inf"` rather than silently as `null`.
pub(crate) fn number(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        json!(x.to_string())
    }
}

pub(crate) fn report_json(r: &Report) -> Map<String, Value> {
    r.0.iter()
        .map(|(k, v)| (k.clone(), value_json(v)))
        .collect()
}

fn value_json(v: &ReportValue) -> Value {
    match v {
        ReportValue::Number(x) => number(*x),
        ReportValue::Text(s) => json!(s),
        ReportValue::Bool(b) => json!(b),
        ReportValue::List(l) => Value::Array(l.iter().map(value_json).collect()),
        ReportValue::Map(m) => Value::Object(report_json(m)),
    }
}

/// The run's summary: the runner's fields, then the controller's own results.
pub fn summary(result: &RunResult) -> Value {
    let scene = &result.scene;
    let mut m = Map::new();
    m.insert("scene".into(), json!(scene.name));
    m.insert("file".into(), json!(scene.file));
    m.insert(
        "engine".into(),
        json!(format!("{:?}", scene.plant.engine).to_lowercase()),
    );
    m.insert("controller".into(), json!(scene.controller.kind()));
    m.insert("steps".into(), json!(result.steps));
    m.insert("control_period".into(), json!(scene.timing.control_period));
    m.insert(
        "duration".into(),
        json!(result.steps as f64 * scene.timing.control_period),
    );
    m.insert("final_state".into(), state_json(&result.final_state));
    m.insert("peak_torque".into(), number(result.peak_torque));
    m.insert("torque_limit".into(), json!(scene.actuator.torque_limit));
    m.insert("brake_slipped".into(), json!(result.first_slip.is_some()));
    m.insert("brake_first_slip".into(), json!(result.first_slip));
    if let Some(aim) = &result.aim {
        m.insert("arrival".into(), json!(result.arrival));
        m.insert(
            "arrival_band".into(),
            json!({ "phi": aim.band[0], "psi": aim.band[1] }),
        );
    }
    m.insert(
        "diverged".into(),
        json!(result.divergence().map(|d| d.to_string())),
    );
    m.insert("wall_time_s".into(), json!(result.wall_time));
    for (k, v) in report_json(&result.report) {
        m.insert(k, v);
    }
    Value::Object(m)
}

/// Writes `trace.csv` (every `[output] trace_every`-th row) and `summary.json` into `dir`
/// (created if needed; neither file may exist: the command line writes into a
/// [`crate::staging::Staging`] folder).
pub fn write_run(dir: &Path, result: &RunResult) -> io::Result<()> {
    if result.streamed.is_some() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "the run's trace was streamed to its file as it ran: write only its summary",
        ));
    }
    std::fs::create_dir_all(dir)?;
    write_new(&dir.join("trace.csv"), |w| {
        write_trace(w, &result.trace, result.scene.output.trace_every)
    })?;
    write_summary(dir, result)
}

/// Writes `summary.json` into `dir` (beside a trace streamed there as the run went).
pub fn write_summary(dir: &Path, result: &RunResult) -> io::Result<()> {
    let summary = summary(result);
    write_new(&dir.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })
}
