//! The plots every `underarm run` writes, chosen from what the trace holds.

use super::{
    AmplitudeSchedule, PhasePortrait, PlotError, Range, StickDiagram, TimeSeries, once_per_period,
    phase::averaged_orbit, write,
};
use crate::record::Trace;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// What the plots need to know of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RunInfo {
    /// Shown in every title (the scene's name).
    pub title: String,
    /// `[L, link 2 length]`, m.
    pub lengths: [f64; 2],
    /// Hong's `d = m2 l1 l2c / (m2 l2c^2 + I2)`, for the averaged orbits.
    pub d: f64,
}

/// Time between the stick diagram's poses, s (Arai's Fig. 8 spacing is of this order).
const STICK_INTERVAL: f64 = 0.05;

impl RunInfo {
    pub fn of_scene(scene: &Scene) -> RunInfo {
        RunInfo {
            title: scene.name.clone(),
            lengths: [scene.arm.link1.length, scene.arm.link2.length],
            d: scene.arm.model().d(),
        }
    }
}

/// Writes into `dir`: `timeseries` (always), `stick_diagram` (always), for a vibrating
/// controller (a `boundary` channel flagging whole periods, or `alpha` and `omega`) `phase`
/// (once-per-period samples over the averaged orbits H(33) at each amplitude, and the `y1`,
/// `y2` channels when recorded), and with `alpha` and `omega` `amplitude`. Each as PNG and SVG;
/// returns the paths written.
pub fn write_run_plots(
    dir: &Path,
    scene: &Scene,
    trace: &Trace,
) -> Result<Vec<PathBuf>, PlotError> {
    write_plots(dir, &RunInfo::of_scene(scene), trace)
}

/// [`write_run_plots`] from the plots' own description of the scene.
pub fn write_plots(dir: &Path, info: &RunInfo, trace: &Trace) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = write(
        &TimeSeries::from_trace(&info.title, trace),
        dir,
        "timeseries",
    )?;
    let stick = StickDiagram::from_trace(
        &format!("{}: stick diagram", info.title),
        info.lengths,
        trace,
        STICK_INTERVAL,
    );
    out.extend(write(&stick, dir, "stick_diagram")?);
    let t: Vec<f64> = (0..trace.samples.len()).map(|k| trace.time(k)).collect();
    let (alpha, omega) = (trace.channel("alpha"), trace.channel("omega"));
    // Whole vibration periods: the controller's `boundary` flags, else counted from `omega`.
    let periods = match (trace.channel("boundary"), &alpha, &omega) {
        (Some(b), _, _) => Some(
            b.iter()
                .enumerate()
                .filter(|(_, v)| **v != 0.0)
                .map(|(k, _)| k)
                .collect(),
        ),
        (None, Some(a), Some(w)) => Some(once_per_period(&t, w, a)),
        _ => None,
    };
    if let Some(periods) = periods {
        let portrait = vibration_portrait(info, trace, &periods, alpha.as_deref());
        out.extend(write(&portrait, dir, "phase")?);
    }
    if let (Some(alpha), Some(omega)) = (alpha, omega) {
        let schedule = AmplitudeSchedule {
            title: format!("{}: amplitude schedule", info.title),
            alpha: t.iter().copied().zip(alpha).collect(),
            omega: t.into_iter().zip(omega).collect(),
        };
        out.extend(write(&schedule, dir, "amplitude")?);
    }
    Ok(out)
}

/// Joint 2's `(psi, psi')`; at whole periods `psi' = y2` (H(29) with `sin(omega t) = 0`), so the
/// once-per-period samples lie on the averaged orbits.
fn vibration_portrait(
    info: &RunInfo,
    trace: &Trace,
    periods: &[usize],
    alpha: Option<&[f64]>,
) -> PhasePortrait {
    let state = |k: usize| (trace.samples[k].truth.psi, trace.samples[k].truth.psi_dot);
    let full: Vec<(f64, f64)> = (0..trace.samples.len()).map(state).collect();
    let samples: Vec<(f64, f64)> = periods.iter().map(|&k| state(k)).collect();
    // For each stretch of periods at one amplitude (two or more), the orbit through its first
    // sample, over the angles and on the side(s) of psi' = 0 those samples visit.
    let mut averaged = Vec::new();
    if let Some(alpha) = alpha {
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
        averaged.push(y1.into_iter().zip(y2).filter(known).collect());
    }
    PhasePortrait {
        title: format!("{}: phase portrait of joint 2", info.title),
        x_label: "psi = y1 [rad]".into(),
        y_label: "psi' (y2 at whole periods) [rad/s]".into(),
        full,
        samples,
        averaged,
        target: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake::BrakeState;
    use crate::plot::{Figure, axis::PAD};
    use crate::record::Sample;
    use underarm_control::{ArmState, BrakeCommand, Measurement};

    /// Hong's free joint under `phi' = alpha sin(omega t)` (H(21b) with `u = phi''`), RK4 at
    /// 0.1 ms, recorded every 1 ms, with a brake period at the start.
    fn vibrating_trace(d: f64, alpha: f64, omega: f64, seconds: f64) -> Trace {
        let dt = 1e-3;
        let sub = 10;
        let h = dt / sub as f64;
        let f = |t: f64, x: [f64; 2]| {
            let (s, c) = (omega * t).sin_cos();
            let u = alpha * omega * c;
            [
                x[1],
                -(1.0 + d * x[0].cos()) * u - d * (alpha * s).powi(2) * x[0].sin(),
            ]
        };
        let mut x = [0.5, 0.0];
        let mut trace = Trace {
            control_period: dt,
            channels: vec!["alpha".into(), "omega".into()],
            ..Default::default()
        };
        let steps = (seconds / dt) as usize;
        for k in 0..steps {
            let t = k as f64 * dt;
            let phi = -(alpha / omega) * (omega * t).cos();
            let truth = ArmState {
                phi,
                psi: x[0],
                phi_dot: alpha * (omega * t).sin(),
                psi_dot: x[1],
            };
            let brake = if t < 0.1 {
                BrakeState::Holding
            } else {
                BrakeState::Released
            };
            trace.samples.push(Sample {
                truth,
                measured: Measurement {
                    step: k,
                    t,
                    phi,
                    psi: x[0],
                    phi_dot: truth.phi_dot,
                    psi_dot: x[1],
                },
                tau_cmd: 2.0 * (omega * t).cos(),
                tau: (2.0 * (omega * t).cos()).clamp(-1.5, 1.5),
                brake_cmd: BrakeCommand::Release,
                brake,
                phase: "vibrate",
            });
            trace.values.extend([alpha, omega]);
            for i in 0..sub {
                let ti = t + i as f64 * h;
                let add = |a: [f64; 2], b: [f64; 2], s: f64| [a[0] + s * b[0], a[1] + s * b[1]];
                let k1 = f(ti, x);
                let k2 = f(ti + 0.5 * h, add(x, k1, 0.5 * h));
                let k3 = f(ti + 0.5 * h, add(x, k2, 0.5 * h));
                let k4 = f(ti + h, add(x, k3, h));
                x = [
                    x[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
                    x[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
                ];
            }
        }
        trace
    }

    fn min_max(v: impl Iterator<Item = f64>) -> (f64, f64) {
        v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        })
    }

    /// The axis holds `[lo, hi]` and adds no more than the padding on either side.
    fn assert_axis_fits(axis: Range, (lo, hi): (f64, f64), what: &str) {
        let slack = PAD * (hi - lo) + 1e-12;
        assert!(
            axis.lo <= lo && axis.hi >= hi,
            "{what}: axis {axis:?} misses data [{lo}, {hi}]"
        );
        assert!(
            lo - axis.lo <= slack && axis.hi - hi <= slack,
            "{what}: axis {axis:?} too wide for [{lo}, {hi}]"
        );
    }

    #[test]
    fn run_plots_are_written_with_the_traces_range() {
        let dir = std::env::temp_dir().join(format!("underarm-plot-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let trace = vibrating_trace(1.0, 0.5, 4.0 * std::f64::consts::PI, 3.0);
        let info = RunInfo {
            title: "test".into(),
            lengths: [0.2, 0.3],
            d: 1.0,
        };
        let files = write_plots(&dir, &info, &trace).unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into())
            .collect();
        for stem in ["timeseries", "stick_diagram", "phase", "amplitude"] {
            for ext in ["png", "svg"] {
                let name = format!("{stem}.{ext}");
                assert!(names.contains(&name), "{name} missing from {names:?}");
                let bytes = std::fs::read(dir.join(&name)).unwrap();
                assert!(bytes.len() > 1000, "{name} has {} bytes", bytes.len());
                if ext == "png" {
                    let image = png::Decoder::new(std::io::Cursor::new(bytes))
                        .read_info()
                        .unwrap();
                    assert!(image.info().width >= 640);
                } else {
                    let svg = String::from_utf8(bytes).unwrap();
                    assert!(svg.contains("<polyline"), "{name} has no curve");
                    assert!(svg.contains("<text"), "{name} has no text");
                }
            }
        }

        let series = TimeSeries::from_trace("test", &trace);
        let panels = series.panels();
        let s = &trace.samples;
        let t_last = trace.time(s.len() - 1);
        for (x, _) in &panels {
            assert_eq!((x.lo, x.hi), (0.0, t_last));
        }
        assert_axis_fits(panels[0].1, min_max(s.iter().map(|s| s.truth.psi)), "psi");
        assert_axis_fits(panels[1].1, min_max(s.iter().map(|s| s.truth.phi)), "phi");
        // Torque panel: tau and, since the limit cut it, tau_cmd.
        assert_axis_fits(
            panels[2].1,
            min_max(s.iter().flat_map(|s| [s.tau, s.tau_cmd])),
            "torque",
        );
        assert_eq!(series.panels[2].curves.len(), 2);
        // No psi_d channel: no psi_d curve.
        assert_eq!(series.panels[0].curves.len(), 1);
        let brake = &series.brake;
        assert_eq!(brake.len(), 1, "{brake:?}");
        assert!(brake[0].t0 == 0.0 && (brake[0].t1 - 0.1).abs() < 1.5e-3 && !brake[0].slipping);

        let stick = StickDiagram::from_trace("s", info.lengths, &trace, STICK_INTERVAL);
        assert_eq!(stick.poses.len(), 61);
        let (sx, sy) = stick.panels()[0];
        assert!(sx.lo <= 0.0 && sx.hi >= 0.2 && sy.lo < sy.hi);
        assert!(
            ((sx.hi - sx.lo) - (sy.hi - sy.lo)).abs() < 1e-12,
            "equal aspect"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn once_per_period_samples_lie_on_the_averaged_orbit() {
        // Hong Fig. 2: alpha = 0.5, omega = 4 pi, d = 1, free joint. The samples taken at whole
        // periods are (y1, y2) to O(1/omega); over 3 s they stay on the orbit H(33) through
        // the first sample (its value C within a few percent of its size).
        let trace = vibrating_trace(1.0, 0.5, 4.0 * std::f64::consts::PI, 3.0);
        let info = RunInfo {
            title: "t".into(),
            lengths: [0.2, 0.3],
            d: 1.0,
        };
        let t: Vec<f64> = (0..trace.samples.len()).map(|k| trace.time(k)).collect();
        let alpha = trace.channel("alpha").unwrap();
        let periods = once_per_period(&t, &trace.channel("omega").unwrap(), &alpha);
        let p = vibration_portrait(&info, &trace, &periods, Some(&alpha));
        assert_eq!(p.samples.len(), 6); // 2 periods per second, from t = 0 to 3 s (t = 3 excluded)
        let h = |(y1, y2): (f64, f64)| 0.125 * y1.cos().powi(2) + y2 * y2;
        let c = h(p.samples[0]);
        for s in &p.samples {
            assert!(
                (h(*s) - c).abs() < 0.05 * c,
                "sample {s:?}: {} vs {c}",
                h(*s)
            );
        }
    }

    #[test]
    fn a_boundary_channel_gives_the_portrait_without_a_schedule() {
        // The averaging scene's channels: period flags and the averaged state, no alpha/omega.
        let mut trace = vibrating_trace(1.0, 0.5, 4.0 * std::f64::consts::PI, 2.0);
        let t: Vec<f64> = (0..trace.samples.len()).map(|k| trace.time(k)).collect();
        let periods = once_per_period(
            &t,
            &trace.channel("omega").unwrap(),
            &trace.channel("alpha").unwrap(),
        );
        trace.channels = vec!["boundary".into(), "y1".into(), "y2".into()];
        trace.values = (0..t.len())
            .flat_map(|k| {
                [
                    f64::from(u8::from(periods.contains(&k))),
                    trace.samples[k].truth.psi,
                    0.0,
                ]
            })
            .collect();
        let dir =
            std::env::temp_dir().join(format!("underarm-plot-boundary-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let info = RunInfo {
            title: "avg".into(),
            lengths: [0.2, 0.3],
            d: 1.0,
        };
        let files = write_plots(&dir, &info, &trace).unwrap();
        let names: Vec<_> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
            .collect();
        assert!(
            names.contains(&"phase.png".to_string())
                && !names.contains(&"amplitude.png".to_string()),
            "{names:?}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
