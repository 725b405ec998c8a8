//! Success, as each controller kind reports it, read off the run (the plant's trace and the
//! controller's report of it), never off the plan.

use super::spec::Band;
use crate::experiment::RunResult;
use crate::scene::Scene;
use crate::scene::controller::{Finished, Score, Scoring};
use std::f64::consts::{PI, TAU};
use std::sync::Arc;
use underarm_control::{ArmState, ReportValue};

/// How a kind's runs are scored.
#[derive(Clone, Debug)]
pub enum Criterion {
    /// `arai_ptp`: the run's `arrival` (both joints within the controller's arrival band, the
    /// brake holding, from some instant to the end of the run) and no brake slip; a move
    /// re-planned from the measured start and refused there (`refused`) fails with its reason.
    Arrival,
    /// `arai_step`, `arai_track` (no arrival of their own): the final errors within `band`
    /// (joint 1 only where the controller has a joint-1 target) and no brake slip.
    Arai {
        /// The band on the final errors, rad.
        band: Band,
    },
    /// `hong_vibration`: the controller's `landed`, and the true final joint-2 error within
    /// `psi` rad.
    Hong {
        /// The band on the final joint-2 error, rad.
        psi: f64,
    },
    /// `hong_averaging`: the controller's `averaged_model_holds`.
    Averaging,
    /// `lqr`, and `trajectory` with `then = "lqr"`: the final state within [`GOAL_BAND`] of the
    /// goal, angles wrapped (dfki's criterion).
    Goal {
        /// The state the controller brings the arm to and holds.
        goal: ArmState,
    },
    /// Any other kind (`open_loop`, `pd`): the final angles within `band` of the unperturbed
    /// run with the same seed.
    Reference {
        /// The band on the final angles' difference from the reference run, rad.
        band: Band,
    },
    /// A kind's own ([`Scoring::Custom`]).
    Custom(Arc<dyn Score>),
}

/// One run's score.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Verdict {
    /// `None` for a success, else its kind (`refused`, `diverged`, `panicked`, `slipped`,
    /// `missed`, `not_arrived`, `not_landed`, `model_fails`, `no_reference`) and a sentence.
    pub(crate) failure: Option<(&'static str, String)>,
    /// The final errors the criterion reads, rad (`None` where it reads none).
    pub(crate) error: [Option<f64>; 2],
}

impl Verdict {
    pub(crate) fn failed(kind: &'static str, detail: impl Into<String>) -> Verdict {
        Verdict {
            failure: Some((kind, detail.into())),
            error: [None, None],
        }
    }
}

/// The joint-2 band of the Hong tests: the landing Hong reports, 1e-3 rad.
const HONG_PSI_BAND: f64 = 1e-3;

/// dfki's tolerance on the final state's error from the goal, `[phi, psi, phi', psi']` (rad,
/// rad/s): `eps = [0.1, 0.1, 0.5, 0.5]` of their benchmark
/// (`leaderboard/pendubot/robustness_v1/benchmark_controller.py`, `benchmarker.check_goal_success`
/// in `src/python/double_pendulum/analysis/benchmark.py`, github.com/dfki-ric-underactuated-lab/
/// double_pendulum at commit 1e8544e6), read on the final state as their
/// `check_only_final_state = True` does.
pub const GOAL_BAND: [f64; 4] = [0.1, 0.1, 0.5, 0.5];

impl Criterion {
    /// The criterion for `scene`'s controller; `band` replaces the reference band's default of
    /// one count of each encoder.
    pub(crate) fn of(scene: &Scene, band: Option<Band>) -> Criterion {
        match scene.controller.scoring() {
            Scoring::Arrival => Criterion::Arrival,
            Scoring::AraiFinal => {
                // The Fig. 8 test's bands: joint 2 set by the brake within two psi counts,
                // joint 1 settled by its integral within 5e-4 rad.
                Criterion::Arai {
                    band: Band {
                        phi: 5e-4,
                        psi: 2.0 * scene.sensors.count_or_default(1),
                    },
                }
            }
            Scoring::HongLanded => Criterion::Hong { psi: HONG_PSI_BAND },
            Scoring::AveragedModel => Criterion::Averaging,
            Scoring::Goal(goal) => Criterion::Goal { goal },
            Scoring::Reference => Criterion::Reference {
                band: band.unwrap_or(Band {
                    phi: scene.sensors.count_or_default(0),
                    psi: scene.sensors.count_or_default(1),
                }),
            },
            Scoring::Custom(score) => Criterion::Custom(score),
        }
    }

    /// A sentence for the outputs.
    pub(crate) fn description(&self) -> String {
        match self {
            Criterion::Arrival => {
                "`arrival` (both joints within the controller's arrival band, brake holding, to \
                 the end of the run) and no brake slip"
                    .into()
            }
            Criterion::Arai { band } => format!(
                "final errors |phi| <= {:.3e} rad and |psi| <= {:.3e} rad, no brake slip",
                band.phi, band.psi
            ),
            Criterion::Hong { psi } => {
                format!(
                    "the controller's `landed`, and the true final |psi| error <= {psi:.0e} rad"
                )
            }
            Criterion::Averaging => "the controller's `averaged_model_holds`".into(),
            Criterion::Goal { .. } => {
                let [p, q, v, w] = GOAL_BAND;
                format!(
                    "the final state within |phi| < {p} rad, |psi| < {q} rad, |phi'| < {v} rad/s, \
                     |psi'| < {w} rad/s of the goal, angles wrapped (dfki's benchmark)"
                )
            }
            Criterion::Reference { band } => format!(
                "final angles within |phi| <= {:.3e} rad, |psi| <= {:.3e} rad of the unperturbed run",
                band.phi, band.psi
            ),
            Criterion::Custom(score) => score.description(),
        }
    }

    /// Scores a finished run; `reference` is the unperturbed run's final state with the same
    /// seed (read by [`Criterion::Reference`] only).
    pub(crate) fn judge(&self, r: &RunResult, reference: Option<&ArmState>) -> Verdict {
        if let Some(d) = r.divergence() {
            return Verdict::failed("diverged", d.to_string());
        }
        match *self {
            Criterion::Custom(ref score) => custom(r, &**score),
            Criterion::Arrival => arrival(r),
            Criterion::Arai { band } => arai(r, band),
            Criterion::Hong { psi } => hong(r, psi),
            Criterion::Averaging => averaging(r),
            Criterion::Goal { goal } => at_goal(r, &goal),
            Criterion::Reference { band } => match reference {
                Some(end) => near_reference(r, end, band),
                None => Verdict::failed("no_reference", "the unperturbed run did not finish"),
            },
        }
    }
}

fn final_error(r: &RunResult, joint: &str) -> Option<f64> {
    match r.report.get("final_error")? {
        ReportValue::Map(m) => match m.get(joint)? {
            ReportValue::Number(x) => Some(*x),
            _ => None,
        },
        _ => None,
    }
}

fn flag(r: &RunResult, key: &str) -> Option<bool> {
    match r.report.get(key)? {
        ReportValue::Bool(b) => Some(*b),
        _ => None,
    }
}

/// Errors against a band: the first joint outside it, if any.
fn outside(error: [Option<f64>; 2], band: Band) -> Option<String> {
    let names = ["phi", "psi"];
    (0..2).find_map(|i| {
        let limit = [band.phi, band.psi][i];
        error[i]
            .filter(|e| e.is_nan() || e.abs() > limit)
            .map(|e| format!("|{} error| {:.3e} rad > {limit:.3e}", names[i], e.abs()))
    })
}

fn custom(r: &RunResult, score: &dyn Score) -> Verdict {
    let run = Finished {
        end: &r.final_state,
        report: &r.report,
        first_slip: r.first_slip,
        arrival: r.arrival,
    };
    Verdict {
        failure: score.judge(&run),
        error: [final_error(r, "phi"), final_error(r, "psi")],
    }
}

fn arrival(r: &RunResult) -> Verdict {
    let error = [final_error(r, "phi"), final_error(r, "psi")];
    let failure = if let Some(ReportValue::Text(why)) = r.report.get("refused") {
        Some((
            "refused",
            format!("plan refused at the measured start: {why}"),
        ))
    } else if let Some(t) = r.first_slip {
        Some(("slipped", format!("the brake slipped at t = {t:.3} s")))
    } else if r.arrival.is_none() {
        let band = r.aim.map_or(String::new(), |a| {
            format!(
                " (|phi| <= {:.3e}, |psi| <= {:.3e} rad)",
                a.band[0], a.band[1]
            )
        });
        Some((
            "not_arrived",
            format!("the arm did not stay within the arrival band{band} to the end"),
        ))
    } else {
        None
    };
    Verdict { failure, error }
}

fn arai(r: &RunResult, band: Band) -> Verdict {
    let error = [final_error(r, "phi"), final_error(r, "psi")];
    let failure = if let Some(t) = r.first_slip {
        Some(("slipped", format!("the brake slipped at t = {t:.3} s")))
    } else {
        outside(error, band).map(|why| ("missed", why))
    };
    Verdict { failure, error }
}

fn hong(r: &RunResult, band: f64) -> Verdict {
    let error = [final_error(r, "phi"), final_error(r, "psi")];
    let failure = if flag(r, "landed") != Some(true) {
        let why = match r.report.get("failure") {
            Some(ReportValue::Text(t)) => t.clone(),
            _ => "the controller did not land joint 2".into(),
        };
        Some(("not_landed", why))
    } else {
        outside(
            [None, error[1]],
            Band {
                phi: f64::INFINITY,
                psi: band,
            },
        )
        .map(|why| ("missed", why))
    };
    Verdict { failure, error }
}

fn averaging(r: &RunResult) -> Verdict {
    let failure = match flag(r, "averaged_model_holds") {
        Some(true) => None,
        _ => {
            let why = match r.report.get("verdict") {
                Some(ReportValue::Text(t)) => t.clone(),
                _ => "the averaged model fails".into(),
            };
            Some(("model_fails", why))
        }
    };
    Verdict {
        failure,
        error: [None, None],
    }
}

fn near_reference(r: &RunResult, end: &ArmState, band: Band) -> Verdict {
    let s = r.final_state;
    let error = [Some(s.phi - end.phi), Some(s.psi - end.psi)];
    Verdict {
        failure: outside(error, band).map(|why| ("missed", why)),
        error,
    }
}

/// `x` to [-pi, pi).
fn wrapped(x: f64) -> f64 {
    (x + PI).rem_euclid(TAU) - PI
}

fn at_goal(r: &RunResult, goal: &ArmState) -> Verdict {
    let s = r.final_state;
    let e = [
        wrapped(s.phi - goal.phi),
        wrapped(s.psi - goal.psi),
        s.phi_dot - goal.phi_dot,
        s.psi_dot - goal.psi_dot,
    ];
    let names = ["phi", "psi", "phi'", "psi'"];
    let units = ["rad", "rad", "rad/s", "rad/s"];
    let failure = (0..4)
        .find(|&i| e[i].is_nan() || e[i].abs() >= GOAL_BAND[i])
        .map(|i| {
            let why = format!(
                "|{} error| {:.3e} {} >= {} at the end",
                names[i],
                e[i].abs(),
                units[i],
                GOAL_BAND[i]
            );
            ("missed", why)
        });
    Verdict {
        failure,
        error: [Some(e[0]), Some(e[1])],
    }
}
