//! The plots every `underarm run` writes, chosen from what the trace holds, and the paper
//! figure the scene names.

use super::ErrorMap;
use super::paper_plot::PaperPlot;
use super::run_info::{RunInfo, vibration_portrait};
use super::series::Window;
use super::{
    AmplitudeSchedule, DrawError, Figure, Histogram, Layers, PhasePortrait, PlotError, Range,
    StickDiagram, TimeSeries, write_sized,
};
use crate::experiment::RunResult;
use crate::record::Trace;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// Any figure a run or a sweep writes.
#[derive(Clone, Debug)]
pub enum AnyFigure {
    /// Quantities over time.
    Series(TimeSeries),
    /// The arm drawn at instants.
    Stick(StickDiagram),
    /// A phase portrait.
    Phase(PhasePortrait),
    /// The vibration amplitude's schedule.
    Schedule(AmplitudeSchedule),
    /// A figure of a paper.
    Paper(Box<PaperPlot>),
    /// A histogram.
    Histogram(Histogram),
    /// An error map over a grid.
    Map(ErrorMap),
}

impl Figure for AnyFigure {
    fn size(&self) -> (u32, u32) {
        match self {
            AnyFigure::Series(f) => f.size(),
            AnyFigure::Stick(f) => f.size(),
            AnyFigure::Phase(f) => f.size(),
            AnyFigure::Schedule(f) => f.size(),
            AnyFigure::Paper(f) => f.size(),
            AnyFigure::Histogram(f) => f.size(),
            AnyFigure::Map(f) => f.size(),
        }
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        match self {
            AnyFigure::Series(f) => f.panels(),
            AnyFigure::Stick(f) => f.panels(),
            AnyFigure::Phase(f) => f.panels(),
            AnyFigure::Schedule(f) => f.panels(),
            AnyFigure::Paper(f) => f.panels(),
            AnyFigure::Histogram(f) => f.panels(),
            AnyFigure::Map(f) => f.panels(),
        }
    }

    fn print_ems(&self, wide: f64) -> f64 {
        match self {
            AnyFigure::Series(f) => f.print_ems(wide),
            AnyFigure::Stick(f) => f.print_ems(wide),
            AnyFigure::Phase(f) => f.print_ems(wide),
            AnyFigure::Schedule(f) => f.print_ems(wide),
            AnyFigure::Paper(f) => f.print_ems(wide),
            AnyFigure::Histogram(f) => f.print_ems(wide),
            AnyFigure::Map(f) => f.print_ems(wide),
        }
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        match self {
            AnyFigure::Series(f) => f.draw(root, layers),
            AnyFigure::Stick(f) => f.draw(root, layers),
            AnyFigure::Phase(f) => f.draw(root, layers),
            AnyFigure::Schedule(f) => f.draw(root, layers),
            AnyFigure::Paper(f) => f.draw(root, layers),
            AnyFigure::Histogram(f) => f.draw(root, layers),
            AnyFigure::Map(f) => f.draw(root, layers),
        }
    }
}

/// The figures of a run with their file stems: `timeseries` and `stick_diagram` (always), for
/// a vibrating controller (a `boundary` channel flagging whole periods, or `alpha` and `omega`)
/// `phase` (once-per-period samples over the averaged orbits H(33) at each amplitude, and the
/// `y1`, `y2` channels when recorded), with `alpha` and `omega` `amplitude`, and the paper
/// figure the scene names.
pub fn run_figures(info: &RunInfo, trace: &Trace) -> Vec<(String, AnyFigure)> {
    let mut out = vec![
        (
            "timeseries".to_string(),
            AnyFigure::Series(TimeSeries::from_trace(
                &info.title,
                trace,
                &info.marks,
                info.window,
            )),
        ),
        (
            "stick_diagram".to_string(),
            AnyFigure::Stick(StickDiagram::from_trace(
                &format!("{}: stick diagram", info.title),
                info.lengths,
                info.down,
                trace,
                info.window,
                match info.marks.target {
                    [Some(phi), Some(psi)] => Some((phi, psi)),
                    _ => None,
                },
            )),
        ),
    ];
    let portrait = vibration_portrait(info, trace);
    if !portrait.samples.is_empty() {
        out.push(("phase".to_string(), AnyFigure::Phase(portrait)));
    }
    if let (Some(alpha), Some(omega)) = (trace.channel("alpha"), trace.channel("omega")) {
        let ks = info.window.samples(trace);
        let at = |v: &[f64]| ks.clone().map(|k| (trace.time(k), v[k])).collect();
        let schedule = AmplitudeSchedule {
            title: format!("{}: amplitude schedule", info.title),
            alpha: at(&alpha),
            omega: at(&omega),
        };
        out.push(("amplitude".to_string(), AnyFigure::Schedule(schedule)));
    }
    if let Some(f) = info.figure {
        out.push((
            f.name().to_string(),
            AnyFigure::Paper(Box::new(PaperPlot::new(f, info, trace))),
        ));
    }
    out
}

/// Writes a run's figures ([`run_figures`]) into `dir`, each as PNG and SVG; returns the paths.
pub fn write_run_plots(
    dir: &Path,
    result: &RunResult,
    window: Window,
) -> Result<Vec<PathBuf>, PlotError> {
    write_plots(dir, &RunInfo::of_run(result, window), &result.trace)
}

/// [`write_run_plots`] from the plots' own description of the run.
pub fn write_plots(dir: &Path, info: &RunInfo, trace: &Trace) -> Result<Vec<PathBuf>, PlotError> {
    let mut out = Vec::new();
    for (stem, figure) in run_figures(info, trace) {
        out.extend(write_sized(&figure, dir, &stem, &info.sizing)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brake::BrakeState;
    use crate::plot::{Figure, Marks, axis::PAD, lint, once_per_period};
    use crate::record::Sample;
    use crate::scene::PaperFigure;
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
                tau2: 0.0,
                brake_cmd: if t < 0.08 {
                    BrakeCommand::Engage
                } else {
                    BrakeCommand::Release
                },
                brake,
                phase: "vibrate",
            });
            trace.values.extend([alpha, omega]);
            for i in 0..sub {
                let ti = t + i as f64 * h;
                x = underarm_control::integrate::rk4(ti, x, h, |t, x| f(t, *x));
            }
        }
        trace
    }

    fn info(title: &str) -> RunInfo {
        RunInfo {
            title: title.into(),
            lengths: [0.2, 0.3],
            down: -std::f64::consts::FRAC_PI_2,
            d: 1.0,
            marks: Marks {
                target: [None, Some(0.6)],
                torque_limit: Some(1.5),
                arrival: Some(2.5),
                motors: [true, false],
            },
            phase_target: None,
            window: Window::default(),
            figure: Some(PaperFigure::HongFig2),
            sizing: crate::plot::Sizing::default(),
        }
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
        let info = info("test");
        let files = write_plots(&dir, &info, &trace).unwrap();
        let names: Vec<String> = files
            .iter()
            .map(|p| p.file_name().unwrap().to_string_lossy().into())
            .collect();
        for (stem, figure) in run_figures(&info, &trace) {
            assert_eq!(lint(&figure), Vec::<String>::new(), "{stem}");
        }
        for stem in [
            "timeseries",
            "stick_diagram",
            "phase",
            "amplitude",
            "hong_fig2",
        ] {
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

        let series = TimeSeries::from_trace("test", &trace, &info.marks, info.window);
        let panels = series.panels();
        let s = &trace.samples;
        let t_last = trace.time(s.len() - 1);
        for (x, _) in &panels {
            assert_eq!((x.lo, x.hi), (0.0, t_last));
        }
        // The psi axis holds the target too.
        let psi = min_max(s.iter().map(|s| s.truth.psi));
        assert_axis_fits(panels[0].1, (psi.0.min(0.6), psi.1.max(0.6)), "psi");
        assert_axis_fits(panels[1].1, min_max(s.iter().map(|s| s.truth.phi)), "phi");
        // Torque panel: tau and, since the limit cut it, tau_cmd, and the limit's lines.
        assert_axis_fits(
            panels[2].1,
            min_max(s.iter().flat_map(|s| [s.tau, s.tau_cmd])),
            "torque",
        );
        assert_eq!(series.panels[2].curves.len(), 2);
        assert_eq!(series.panels[2].levels[0].values, vec![-1.5, 1.5]);
        // No psi_d channel: no psi_d curve and no error panel.
        assert_eq!(series.panels[0].curves.len(), 1);
        assert_eq!(series.panels.len(), 3);
        let brake = &series.brake;
        assert_eq!(brake.len(), 1, "{brake:?}");
        assert!(brake[0].t0 == 0.0 && (brake[0].t1 - 0.1).abs() < 1.5e-3 && !brake[0].slipping);
        assert_eq!(series.switches, vec![(0.08, BrakeCommand::Release)]);
        assert_eq!(series.arrival, Some(2.5));

        // A window keeps its samples, its switches and its marks only.
        let window = Window {
            from: Some(1.0),
            to: Some(2.0),
        };
        let part = TimeSeries::from_trace("w", &trace, &info.marks, window);
        assert_eq!((part.t.lo, part.t.hi), (1.0, 2.0));
        assert_eq!(part.panels[0].curves[0].points.len(), 1001);
        assert!(part.switches.is_empty() && part.brake.is_empty() && part.arrival.is_none());

        // The stick diagram: the first and last poses, the brake's switch, at most MAX_POSES.
        let stick = StickDiagram::from_trace(
            "s",
            info.lengths,
            info.down,
            &trace,
            Window::default(),
            None,
        );
        let times: Vec<f64> = stick.poses.iter().map(|p| p.t).collect();
        assert!(times.len() <= crate::plot::stick::MAX_POSES, "{times:?}");
        assert_eq!((times[0], *times.last().unwrap()), (0.0, t_last));
        assert!(times.contains(&0.08), "{times:?}");
        // A quarter turn of the stretched arm (end point on a 0.5 m circle) at uniform speed:
        // a pose per chord of a twelfth of the reach, 2 asin(1/24) = 0.0834 rad, so 18 of them
        // after the first, plus the switch and the last.
        let mut turn = trace.clone();
        for (k, s) in turn.samples.iter_mut().enumerate() {
            s.truth.phi = std::f64::consts::FRAC_PI_2 * k as f64 / 2999.0;
            s.truth.psi = 0.0;
        }
        let stick =
            StickDiagram::from_trace("q", info.lengths, info.down, &turn, Window::default(), None);
        assert!(
            (20..=21).contains(&stick.poses.len()),
            "{}",
            stick.poses.len()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn once_per_period_samples_lie_on_the_averaged_orbit() {
        // Hong Fig. 2: alpha = 0.5, omega = 4 pi, d = 1, free joint. The samples taken at whole
        // periods are (y1, y2) to O(1/omega); over 3 s they stay on the orbit H(33) through
        // the first sample (its value C within a few percent of its size).
        let trace = vibrating_trace(1.0, 0.5, 4.0 * std::f64::consts::PI, 3.0);
        let p = vibration_portrait(&info("t"), &trace);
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
        let files = write_plots(&dir, &info("avg"), &trace).unwrap();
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
