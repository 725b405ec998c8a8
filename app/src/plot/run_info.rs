//! What the plots know of the scene and the run ([`RunInfo`]), and joint 2's phase portrait
//! with the averaged orbits that the run's plots and the paper figures both draw.

use super::series::{Marks, Window};
use super::{PhasePortrait, Range, Sizing, once_per_period, phase::averaged_orbit};
use crate::experiment::RunResult;
use crate::record::Trace;
use crate::scene::PaperFigure;
use crate::scene::Scene;
use crate::scene::controller::Goal;

/// What the plots need to know of the scene and the run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// Shown in every title (the scene's name).
    pub(crate) title: String,
    /// `[L, link 2 length]`, m.
    pub(crate) lengths: [f64; 2],
    /// `[plant] down`, rad: the stick diagram turns it to the bottom.
    pub(crate) down: f64,
    /// Hong's `d = m2 l1 l2c / (m2 l2c^2 + I2)`, for the averaged orbits.
    pub(crate) d: f64,
    pub(crate) marks: Marks,
    /// A phase-plane target `(psi, psi')` (Hong's Fig. 10).
    pub(crate) phase_target: Option<(f64, f64)>,
    pub(crate) window: Window,
    /// The paper figure the scene reproduces.
    pub(crate) figure: Option<PaperFigure>,
    /// How large the figures are drawn (`[output] figure_width`, `font_scale`).
    pub(crate) sizing: Sizing,
}

impl RunInfo {
    /// The scene's description, the run's arrival and the controller's aim (its target, when
    /// it has one) and the plots' time window.
    pub fn of_run(result: &RunResult, window: Window) -> RunInfo {
        let mut info = RunInfo::of_scene(&result.scene, window);
        info.marks.arrival = result.arrival;
        if let Some(aim) = result.aim {
            info.marks.target = [Some(aim.phi), Some(aim.psi)];
        }
        info
    }

    pub(crate) fn of_scene(scene: &Scene, window: Window) -> RunInfo {
        let Goal {
            joints: target,
            phase: phase_target,
        } = scene.controller.goal();
        RunInfo {
            title: scene.name.clone(),
            lengths: [scene.arm.link1.length, scene.arm.link2.length],
            down: scene.arm.gravity.down,
            d: scene.arm.model().d(),
            marks: Marks {
                target,
                torque_limit: Some(scene.actuator.torque_limit),
                arrival: None,
                motors: scene.joints.map(|j| j.is_driven()),
            },
            phase_target,
            window,
            figure: scene.output.figure,
            sizing: Sizing::of(&scene.output),
        }
    }
}

/// The sample indices of whole vibration periods in the window: the controller's `boundary`
/// flags, else counted from `omega` while `alpha` runs; none for other controllers.
fn periods(trace: &Trace, window: Window) -> Vec<usize> {
    let ks = window.samples(trace);
    let t: Vec<f64> = (0..trace.samples.len()).map(|k| trace.time(k)).collect();
    let all = match (
        trace.channel("boundary"),
        trace.channel("alpha"),
        trace.channel("omega"),
    ) {
        (Some(b), _, _) => (0..b.len()).filter(|&k| b[k] != 0.0).collect(),
        (None, Some(a), Some(w)) => once_per_period(&t, &w, &a),
        _ => Vec::new(),
    };
    all.into_iter().filter(|k| ks.contains(k)).collect()
}

/// Joint 2's `(psi, psi')`; at whole periods `psi' = y2` (H(29) with `sin(omega t) = 0`), so the
/// once-per-period samples lie on the averaged orbits.
pub(super) fn vibration_portrait(info: &RunInfo, trace: &Trace) -> PhasePortrait {
    let periods = periods(trace, info.window);
    let alpha = trace.channel("alpha");
    let state = |k: usize| (trace.samples[k].truth.psi, trace.samples[k].truth.psi_dot);
    let full: Vec<(f64, f64)> = info.window.samples(trace).map(state).collect();
    let samples: Vec<(f64, f64)> = periods.iter().map(|&k| state(k)).collect();
    // For each stretch of periods at one amplitude (two or more), the orbit through its first
    // sample, over the angles and on the side(s) of psi' = 0 those samples visit.
    let mut averaged = Vec::new();
    if let Some(alpha) = &alpha {
        for run in periods.chunk_by(|a, b| alpha[*a] == alpha[*b]) {
            let a = alpha[run[0]];
            if a == 0.0 || run.len() < 2 {
                continue;
            }
            let pts: Vec<(f64, f64)> = run.iter().map(|&k| state(k)).collect();
            let x = Range::of(pts.iter().map(|p| p.0));
            let sides = |up: bool| pts.iter().any(|p| (p.1 >= 0.0) == up);
            averaged.extend(
                averaged_orbit(info.d, a, pts[0], x)
                    .into_iter()
                    .filter(|seg| sides(seg[0].1 >= 0.0)),
            );
        }
    }
    if let (Some(y1), Some(y2)) = (trace.channel("y1"), trace.channel("y2")) {
        // Until the controller knows the averaged state its channels are NaN.
        let known = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
        let ks = info.window.samples(trace);
        averaged.push(ks.map(|k| (y1[k], y2[k])).filter(known).collect());
    }
    PhasePortrait {
        title: format!("{}: phase portrait of joint 2", info.title),
        x_label: "psi = y1 [rad]".into(),
        y_label: "psi' (y2 at whole periods) [rad/s]".into(),
        full,
        samples,
        averaged,
        target: info.phase_target,
        axes: None,
    }
}
