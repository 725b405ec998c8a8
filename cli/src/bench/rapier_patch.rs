//! Rapier with `docs/upstream/rapier-second-order-multibody.patch` (issue 25, item 5): the
//! work-precision points `scripts/rapier-patch-bench` measured in one run of this bench built
//! against the patched crate, beside the analytic plant's and MuJoCo's of the same run. This
//! build runs crates.io's Rapier, so it draws them; it cannot measure them.

use underarm::plot::WorkPoint;

/// The file's name in the repository, for its errors.
const FILE: &str = "docs/data/rapier-patch-work-precision.csv";

/// The points as the script writes them, a header and then
/// `case,engine,family,setting,step_s,max_psi_error,cost_s_per_s,pareto`.
const MEASURED: &str = include_str!("../../../docs/data/rapier-patch-work-precision.csv");

/// The simulated seconds of each case in the script's run (the full bench's).
pub(crate) const SECONDS: f64 = 3.0;

/// The measured points of the case named `case`, in the file's order; a row that does not
/// parse is an error naming its line.
pub(crate) fn points(case: &str) -> Result<Vec<WorkPoint>, String> {
    let mut out = Vec::new();
    for (i, line) in MEASURED.lines().enumerate().skip(1) {
        let bad = || {
            format!(
                "{FILE}, line {}: expected case,engine,family,setting,step_s,max_psi_error,\
                 cost_s_per_s,pareto",
                i + 1
            )
        };
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != 8 {
            return Err(bad());
        }
        if f[0] != case {
            continue;
        }
        let number = |s: &str| s.parse::<f64>().map_err(|_| bad());
        out.push(WorkPoint {
            engine: f[1].into(),
            family: f[2].into(),
            label: f[3].into(),
            error: number(f[5])?,
            cost: number(f[6])?,
        });
    }
    Ok(out)
}
