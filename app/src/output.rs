//! A run's files: `trace.csv` and `summary.json`, written as new files into the run's staging
//! folder ([`crate::staging`]).

use crate::experiment::RunResult;
use crate::record::write_trace;
use crate::safe_write::write_new;
use serde_json::{Map, Value, json};
use std::io;
use std::path::Path;
use underarm_control::{ArmState, Report, ReportValue};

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
        ReportValue::Null => Value::Null,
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
    m.insert("joints".into(), json!(scene.joints.map(|j| j.as_str())));
    m.insert(
        "gravity".into(),
        json!({ "g": scene.arm.gravity.g, "down": scene.arm.gravity.down }),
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
