//! What a run says when it ends: the controller's headline result and its warnings, read off
//! its report (Arai: the plan, arrival and final errors; Hong: landed or not, the error, the
//! landing velocity and the rounds), the arrival measured on the arm where the run had an aim,
//! and whether its goal failed (for `--strict`).

use underarm::experiment::RunResult;
use underarm_control::{Report, ReportValue};

#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Verdict {
    /// One line, or none for a controller without a goal (open loop, PD).
    pub(crate) headline: Option<String>,
    /// The controller's warnings (model mismatch, frequency, ...).
    pub(crate) warnings: Vec<String>,
    /// Why the goal was not reached, if it was not.
    pub(crate) failed: Option<String>,
}

fn number(r: &Report, key: &str) -> Option<f64> {
    match r.get(key)? {
        ReportValue::Number(x) => Some(*x),
        _ => None,
    }
}

fn flag(r: &Report, key: &str) -> Option<bool> {
    match r.get(key)? {
        ReportValue::Bool(b) => Some(*b),
        _ => None,
    }
}

fn text(r: &Report, key: &str) -> Option<String> {
    match r.get(key)? {
        ReportValue::Text(s) => Some(s.clone()),
        _ => None,
    }
}

fn map<'a>(r: &'a Report, key: &str) -> Option<&'a Report> {
    match r.get(key)? {
        ReportValue::Map(m) => Some(m),
        _ => None,
    }
}

/// `final error phi = ..., psi = ... rad` from the report's `final_error`.
fn final_error(r: &Report) -> Option<String> {
    let e = map(r, "final_error")?;
    let parts: Vec<String> =
        e.0.iter()
            .filter_map(|(k, v)| match v {
                ReportValue::Number(x) => Some(format!("{k} = {x:.3e}")),
                _ => None,
            })
            .collect();
    (!parts.is_empty()).then(|| format!("final error {} rad", parts.join(", ")))
}

/// The report's `arrival`, however the controller states it.
fn arrival(r: &Report) -> Option<String> {
    match r.get("arrival")? {
        ReportValue::Number(t) => Some(format!("arrival at {t:.3} s")),
        ReportValue::Text(s) => Some(format!("arrival: {s}")),
        ReportValue::Bool(b) => Some(format!("arrival: {}", if *b { "yes" } else { "no" })),
        ReportValue::Map(m) => {
            let parts: Vec<String> =
                m.0.iter()
                    .filter_map(|(k, v)| match v {
                        ReportValue::Number(x) => Some(format!("{k} = {x:.3}")),
                        ReportValue::Text(s) => Some(format!("{k}: {s}")),
                        ReportValue::Bool(b) => Some(format!("{k}: {b}")),
                        _ => None,
                    })
                    .collect();
            Some(format!("arrival {}", parts.join(", ")))
        }
        ReportValue::List(_) | ReportValue::Null => None,
    }
}

/// [`verdict`] of the run's report, with the arrival measured on the arm when the controller
/// aimed at a target: not arriving within the band is a failed goal.
pub(crate) fn of_run(result: &RunResult) -> Verdict {
    let mut v = verdict(&result.report);
    if result.aim.is_some() && result.stopped.is_none() {
        let said = match result.arrival {
            Some(t) => format!("arrived at {t:.3} s (measured)"),
            None => {
                v.failed.get_or_insert_with(|| NOT_ARRIVED.into());
                NOT_ARRIVED.to_string()
            }
        };
        v.headline = Some(match v.headline {
            Some(h) => format!("{said}; {h}"),
            None => said,
        });
    }
    v
}

/// What a run with an aim says when its state never stayed within the band to the end.
const NOT_ARRIVED: &str = "did not arrive within the arrival band";

pub(crate) fn verdict(r: &Report) -> Verdict {
    let warnings = match r.get("warnings") {
        Some(ReportValue::List(l)) => l
            .iter()
            .filter_map(|w| match w {
                ReportValue::Text(s) => Some(s.clone()),
                _ => None,
            })
            .collect(),
        _ => Vec::new(),
    };
    let mut parts = Vec::new();
    let mut failed = None;
    if let Some(landed) = flag(r, "landed") {
        let failure = text(r, "failure");
        parts.push(match (&failure, landed) {
            (_, true) => "landed".to_string(),
            (Some(f), false) => format!("did not land: {f}"),
            (None, false) => "did not land".to_string(),
        });
        if !landed {
            failed = Some(failure.unwrap_or_else(|| "did not land".into()));
        }
        parts.extend(final_error(r));
        if let Some(v) = number(r, "landing_velocity") {
            parts.push(format!("landing velocity {v:.3e} rad/s"));
        }
        if let Some(n) = number(r, "rounds") {
            parts.push(format!("{n} rounds"));
        }
    } else if let Some(holds) = flag(r, "averaged_model_holds") {
        parts.extend(text(r, "verdict"));
        if !holds {
            failed = Some("the averaged model does not hold".into());
        }
    } else {
        if let Some(p) = map(r, "periods") {
            let t: Vec<String> =
                p.0.iter()
                    .filter_map(|(k, v)| match v {
                        ReportValue::Number(x) => Some(format!("{} = {x:.3} s", k.to_uppercase())),
                        _ => None,
                    })
                    .collect();
            parts.push(format!("plan {}", t.join(", ")));
        }
        parts.extend(arrival(r));
        if let Some(e) = number(r, "max_tracking_error") {
            parts.push(format!("max tracking error {e:.3e} rad"));
        }
        parts.extend(final_error(r));
    }
    Verdict {
        headline: (!parts.is_empty()).then(|| parts.join("; ")),
        warnings,
        failed,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hong_run_that_did_not_land_says_so() {
        let mut e = Report::default();
        e.number("psi", 0.25);
        let mut r = Report::default();
        r.push("landed", ReportValue::Bool(false))
            .text("failure", "the torque stayed at its limit")
            .push("final_error", ReportValue::Map(e))
            .number("landing_velocity", -0.5)
            .number("rounds", 2.0)
            .push(
                "warnings",
                ReportValue::List(vec![ReportValue::Text("d = 3 off the plant's 1".into())]),
            );
        let v = verdict(&r);
        assert_eq!(
            v.headline.as_deref(),
            Some(
                "did not land: the torque stayed at its limit; final error psi = 2.500e-1 rad; \
                 landing velocity -5.000e-1 rad/s; 2 rounds"
            )
        );
        assert_eq!(v.failed.as_deref(), Some("the torque stayed at its limit"));
        assert_eq!(v.warnings, ["d = 3 off the plant's 1"]);
    }

    #[test]
    fn an_open_loop_run_has_no_headline() {
        assert_eq!(verdict(&Report::default()), Verdict::default());
    }
}
