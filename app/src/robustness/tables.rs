//! The benchmark's files: `robustness.csv` (one row per run, written as runs are decided),
//! `robustness.json` (rates and score) and `robustness.md` (a table for a README or a paper).

use super::{Benchmark, Family, Run};
use crate::scene::Scene;
use serde_json::{Map, Value, json};
use std::io::{self, Write};

/// The plant's values each row records (scene keys), whether or not its family drew them.
pub(crate) const PLANT_COLUMNS: [&str; 20] = [
    "arm.link1.mass",
    "arm.link1.com",
    "arm.link1.inertia",
    "arm.link2.mass",
    "arm.link2.com",
    "arm.link2.inertia",
    "arm.joint1.viscous",
    "arm.joint1.coulomb",
    "arm.joint2.viscous",
    "arm.joint2.coulomb",
    "brake.release_lag",
    "brake.engage_lag",
    "brake.holding_torque",
    "sensors.phi_noise",
    "sensors.psi_noise",
    "actuator.torque_noise",
    "actuator.torque_lag",
    "actuator.delay",
    "initial.phi",
    "initial.psi",
];

/// The values of [`PLANT_COLUMNS`] for `s` (`None`: the brake's, without a brake).
pub(super) fn plant_values(s: &Scene) -> [Option<f64>; PLANT_COLUMNS.len()] {
    let a = &s.arm;
    let b = s.brake.map(|b| b.params);
    [
        Some(a.link1.mass),
        Some(a.link1.com),
        Some(a.link1.inertia),
        Some(a.link2.mass),
        Some(a.link2.com),
        Some(a.link2.inertia),
        Some(a.joint1.viscous),
        Some(a.joint1.coulomb),
        Some(a.joint2.viscous),
        Some(a.joint2.coulomb),
        b.map(|b| b.release_lag),
        b.map(|b| b.engage_lag),
        b.map(|b| b.holding_torque),
        Some(s.sensors.noise[0]),
        Some(s.sensors.noise[1]),
        Some(s.actuator.response.torque_noise),
        Some(s.actuator.response.torque_lag),
        Some(s.actuator.response.delay as f64),
        Some(s.initial.phi),
        Some(s.initial.psi),
    ]
}

pub(super) fn write_header(w: &mut dyn Write) -> io::Result<()> {
    let mut header = vec![
        "family",
        "level",
        "run",
        "seed",
        "success",
        "failure",
        "error_phi",
        "error_psi",
    ];
    header.extend(PLANT_COLUMNS);
    header.push("detail");
    writeln!(w, "{}", header.join(","))
}

pub(super) fn write_row(
    w: &mut dyn Write,
    family: Family,
    level: f64,
    run: usize,
    r: &Run,
) -> io::Result<()> {
    let mut num = ryu::Buffer::new();
    let mut line = format!("{},{},{run},{},", family.name(), num.format(level), r.seed);
    let (kind, detail) = match &r.verdict.failure {
        None => ("", ""),
        Some((kind, detail)) => (*kind, detail.as_str()),
    };
    line.push_str(if kind.is_empty() { "1," } else { "0," });
    line.push_str(kind);
    for v in r.verdict.error.iter().chain(&r.plant) {
        line.push(',');
        if let Some(v) = v {
            line.push_str(num.format(*v));
        }
    }
    line.push(',');
    if !detail.is_empty() {
        line.push('"');
        line.push_str(&detail.replace('"', "\"\""));
        line.push('"');
    }
    writeln!(w, "{line}")
}

/// `robustness.json`: the rate per family and level, and the score.
pub(crate) fn write_json(w: &mut dyn Write, b: &Benchmark, wall_time: f64) -> io::Result<()> {
    let families: Vec<Value> = b
        .plan
        .families
        .iter()
        .map(|(family, _)| {
            let (unit, _) = family.unit();
            let levels: Vec<Value> = b
                .family(*family)
                .map(|c| {
                    let failures: Map<String, Value> = c
                        .failures
                        .iter()
                        .map(|(k, n)| (k.to_string(), json!(n)))
                        .collect();
                    json!({ "level": c.level, "runs": c.runs, "successes": c.successes,
                            "success_rate": c.rate(), "failures": failures })
                })
                .collect();
            json!({ "family": family.name(), "perturbs": family.description(),
                    "unit": unit, "levels": levels })
        })
        .collect();
    let skipped: Vec<Value> = b
        .plan
        .skipped
        .iter()
        .map(|(f, why)| json!({ "family": f.name(), "why": why }))
        .collect();
    let out = json!({
        "scene": b.scene,
        "file": b.file,
        "controller": b.controller,
        "criterion": b.criterion.description(),
        "runs_per_level": b.plan.runs,
        "score": b.score(),
        "families": families,
        "skipped": skipped,
        "wall_time_s": wall_time,
    });
    serde_json::to_writer_pretty(&mut *w, &out)?;
    writeln!(w)
}

/// A level in its family's display unit.
pub(super) fn shown(family: Family, level: f64) -> String {
    let (_, scale) = family.unit();
    // rounded to a millionth of the unit: `0.1` shown in % is 10, not 10.000000000000002
    format!("{}", (level * scale * 1e6).round() / 1e6)
}

/// "1 run", "20 runs".
pub(super) fn runs_shown(runs: usize) -> String {
    match runs {
        1 => "1 run".to_string(),
        n => format!("{n} runs"),
    }
}

/// `robustness.md`: one row per family, the success at each level, then the score.
pub(crate) fn write_markdown(w: &mut dyn Write, b: &Benchmark) -> io::Result<()> {
    writeln!(
        w,
        "Robustness of `{}` (`{}`), {} per level; success: {}.\n",
        b.scene,
        b.controller,
        runs_shown(b.plan.runs),
        b.criterion.description()
    )?;
    writeln!(w, "| family | unit | success at each level |")?;
    writeln!(w, "|---|---|---|")?;
    for (family, _) in &b.plan.families {
        let cells: Vec<String> = b
            .family(*family)
            .map(|c| format!("{}: {:.0} %", shown(*family, c.level), 100.0 * c.rate()))
            .collect();
        writeln!(
            w,
            "| {} ({}) | {} | {} |",
            family.name(),
            family.description(),
            family.unit().0,
            cells.join(", ")
        )?;
    }
    writeln!(
        w,
        "\nScore (mean success over every family and level): **{:.1} %**.",
        100.0 * b.score()
    )?;
    if !b.plan.skipped.is_empty() {
        let skipped: Vec<String> = b
            .plan
            .skipped
            .iter()
            .map(|(f, why)| format!("`{}` ({why})", f.name()))
            .collect();
        writeln!(w, "Not applicable: {}.", skipped.join(", "))?;
    }
    Ok(())
}
