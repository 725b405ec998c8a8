//! A run's files: `trace.csv` and `summary.json`, each written under a temporary name and
//! renamed into place, so a reader never sees half a file.

use crate::experiment::RunResult;
use crate::record::{Sample, Trace};
use rayon::prelude::*;
use serde_json::{Map, Value, json};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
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
pub const DISTURBANCE_COLUMNS: [&str; 2] = ["disturbance1", "disturbance2"];

/// Writes `path` through `path.tmp`, renamed when complete.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let mut w = BufWriter::new(std::fs::File::create(&tmp)?);
        write(&mut w)?;
        w.into_inner().map_err(|e| e.into_error())?.sync_all()
    })();
    match result {
        Ok(()) => std::fs::rename(&tmp, path),
        Err(e) => {
            let _ = std::fs::remove_file(&tmp);
            Err(e)
        }
    }
}

pub fn write_trace(w: &mut dyn Write, trace: &Trace) -> io::Result<()> {
    let mut header: Vec<&str> = TRACE_COLUMNS.to_vec();
    header.extend(trace.channels.iter().map(String::as_str));
    let perturbed = !trace.disturbance.is_empty();
    if perturbed {
        header.extend(DISTURBANCE_COLUMNS);
    }
    writeln!(w, "{}", header.join(","))?;
    // Rows are formatted in parallel, block by block, and written in order.
    let blocks: Vec<String> = (0..trace.samples.len())
        .step_by(ROWS_PER_BLOCK)
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|start| {
            let end = (start + ROWS_PER_BLOCK).min(trace.samples.len());
            let mut block = String::with_capacity((end - start) * 256);
            for k in start..end {
                if perturbed {
                    let mut values = trace.values_at(k).to_vec();
                    values.extend(trace.disturbance[k]);
                    push_row(&mut block, &trace.samples[k], &values);
                } else {
                    push_row(&mut block, &trace.samples[k], trace.values_at(k));
                }
            }
            block
        })
        .collect();
    for block in blocks {
        w.write_all(block.as_bytes())?;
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

pub fn state_json(s: &ArmState) -> Value {
    json!({ "phi": s.phi, "psi": s.psi, "phi_dot": s.phi_dot, "psi_dot": s.psi_dot })
}

pub fn report_json(r: &Report) -> Map<String, Value> {
    r.0.iter()
        .map(|(k, v)| (k.clone(), value_json(v)))
        .collect()
}

fn value_json(v: &ReportValue) -> Value {
    match v {
        ReportValue::Number(x) => json!(x),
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
        json!(format!("{:?}", scene.engine).to_lowercase()),
    );
    m.insert("controller".into(), json!(scene.controller.kind()));
    m.insert("steps".into(), json!(result.trace.samples.len()));
    m.insert("control_period".into(), json!(scene.control_period));
    m.insert(
        "duration".into(),
        json!(result.trace.samples.len() as f64 * scene.control_period),
    );
    m.insert("final_state".into(), state_json(&result.final_state));
    m.insert("peak_torque".into(), json!(result.peak_torque));
    m.insert("torque_limit".into(), json!(scene.torque_limit));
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

/// Writes `trace.csv` and `summary.json` into `dir` (created if needed).
pub fn write_run(dir: &Path, result: &RunResult) -> io::Result<()> {
    std::fs::create_dir_all(dir)?;
    write_atomically(&dir.join("trace.csv"), |w| write_trace(w, &result.trace))?;
    let summary = summary(result);
    write_atomically(&dir.join("summary.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, &summary)?;
        writeln!(w)
    })
}
