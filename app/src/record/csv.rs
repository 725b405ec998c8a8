//! `trace.csv`: its columns and the text of each row, from a whole trace or row by row
//! ([`super::stream`]).

use super::trace::{Sample, Trace};
use rayon::prelude::*;
use std::io::{self, Write};

/// The fixed trace columns (`tau1`, `tau2`: what each motor applies, `tau1` equal to `tau`);
/// the controller's channels follow.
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
    "tau1",
    "tau2",
];

/// Last columns of a trace whose arm was pulled from outside (`Experiment::perturb`): the
/// joint torques, N m.
const DISTURBANCE_COLUMNS: [&str; 2] = ["disturbance1", "disturbance2"];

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
    for x in [s.tau, s.tau2] {
        line.push(',');
        line.push_str(num.format(x));
    }
    for x in values {
        line.push(',');
        line.push_str(num.format(*x));
    }
    line.push('\n');
}
