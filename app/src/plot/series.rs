//! Time series of a run in the style of Arai's Figs. 6-8: `psi` and `psi_d`, `phi` and `phi_d`,
//! the joint-1 torque and, when the controller has desired angles, the tracking error; one panel
//! each over a shared time axis, the legends beside them. Marked: the target, the torque limit,
//! the brake's commands and engaged periods, and the arrival.

use super::legend::{self, Entry, Swatch};
use super::{DrawError, Figure, Layers, Range, chart, decimate, rgb};
use crate::brake::BrakeState;
use crate::record::Trace;
use crate::style::{self, Rgb};
use plotters::coord::Shift;
use plotters::prelude::*;
use underarm_control::BrakeCommand;

/// Points per curve kept for drawing (extremes preserved).
const MAX_POINTS: usize = 2000;
/// A curve reversing direction more often than once per this many pixels of the axis is drawn
/// as its envelope (a band from each pixel's lowest to highest value) instead of a solid smear.
const PX_PER_REVERSAL: f64 = 3.0;
/// The opacity of a dense curve's envelope.
const BAND: f64 = 0.8;
/// The opacity of the brake's shading while it holds.
const SHADE: f64 = 0.12;
/// The opacity of the shading while it slips: darker than holding's, and of another hue.
const SLIP_SHADE: f64 = 0.35;
/// A limit further than this multiple of the data's reach from zero is noted, not drawn.
const LIMIT_SCALE: f64 = 2.5;

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Line {
    Solid,
    Dashed,
}

/// One curve of a panel.
#[derive(Clone, Debug)]
pub(crate) struct Curve {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) color: Rgb,
    pub(crate) line: Line,
}

/// The plotting width, px, a curve's density is judged against.
const PLOT_PX: f64 = 900.0;

impl Curve {
    /// Whether the curve reverses too often to be read as a line (drawn as its envelope).
    pub(crate) fn dense(&self) -> bool {
        let reversals = self
            .points
            .windows(3)
            .filter(|w| (w[1].1 - w[0].1) * (w[2].1 - w[1].1) < 0.0)
            .count();
        self.line == Line::Solid && reversals as f64 * PX_PER_REVERSAL > PLOT_PX
    }
}

/// A horizontal reference line (a target, a limit), dotted.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Level {
    pub(crate) label: String,
    pub(crate) values: Vec<f64>,
}

/// One panel: its y-axis label, curves and reference lines, and notes for its legend.
#[derive(Clone, Debug)]
pub(crate) struct Panel {
    pub(crate) y_label: String,
    pub(crate) curves: Vec<Curve>,
    pub(crate) levels: Vec<Level>,
    pub(crate) notes: Vec<String>,
}

/// An interval during which the brake was engaged.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Span {
    pub(crate) t0: f64,
    pub(crate) t1: f64,
    pub(crate) slipping: bool,
}

/// What the time series marks besides the curves.
#[derive(Clone, Debug, PartialEq)]
pub struct Marks {
    /// The target `[phi, psi]`, rad.
    pub target: [Option<f64>; 2],
    /// The actuator's limit, N m.
    pub torque_limit: Option<f64>,
    /// When the arm arrived (settled at the target for good), s.
    pub arrival: Option<f64>,
    /// Which joints have a motor, `[joint 1, joint 2]`: the torque panel draws theirs
    /// (default: joint 1's alone, the papers' arm).
    pub motors: [bool; 2],
}

impl Default for Marks {
    fn default() -> Marks {
        Marks {
            target: [None; 2],
            torque_limit: None,
            arrival: None,
            motors: [true, false],
        }
    }
}

/// A time window `[from, to]`, s (either end open).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Window {
    /// The window's start (s); `None`: from the first sample.
    pub from: Option<f64>,
    /// The window's end (s); `None`: to the last sample.
    pub to: Option<f64>,
}

impl Window {
    pub(crate) fn contains(&self, t: f64) -> bool {
        self.from.is_none_or(|a| t >= a - 1e-12) && self.to.is_none_or(|b| t <= b + 1e-12)
    }

    /// The indices of the trace's samples inside the window.
    pub(crate) fn samples(&self, trace: &Trace) -> std::ops::Range<usize> {
        let n = trace.samples.len();
        let start = (0..n).find(|&k| self.contains(trace.time(k))).unwrap_or(n);
        let end = (start..n)
            .find(|&k| !self.contains(trace.time(k)))
            .unwrap_or(n);
        start..end
    }
}

/// Quantities of a trace over time, in panels.
#[derive(Clone, Debug)]
pub struct TimeSeries {
    pub(crate) title: String,
    pub(crate) t: Range,
    pub(crate) panels: Vec<Panel>,
    pub(crate) brake: Vec<Span>,
    /// Brake command changes: time and the new command.
    pub(crate) switches: Vec<(f64, BrakeCommand)>,
    pub(crate) arrival: Option<f64>,
}

impl TimeSeries {
    /// The run's `psi` (with the `psi_d` channel when the controller records one), `phi` (with
    /// `phi_d`), applied torque (with the commanded one when the limit cut it) and, with desired
    /// angles, the error; over the samples in `window`.
    pub(crate) fn from_trace(
        title: &str,
        trace: &Trace,
        marks: &Marks,
        window: Window,
    ) -> TimeSeries {
        let ks = window.samples(trace);
        let t: Vec<f64> = ks.clone().map(|k| trace.time(k)).collect();
        let column = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            ks.clone().map(|k| (trace.time(k), f(k))).collect()
        };
        let channel = |name: &str| {
            trace.channel(name).map(|v| {
                ks.clone()
                    .map(|k| (trace.time(k), v[k]))
                    .collect::<Vec<_>>()
            })
        };
        let curve = |label: &str, points, color, line| Curve {
            label: label.into(),
            points,
            color,
            line,
        };
        let target = |label: &str, v: Option<f64>| {
            v.map(|v| Level {
                label: label.into(),
                values: vec![v],
            })
        };
        let s = &trace.samples;

        let (psi_d, phi_d) = (channel("psi_d"), channel("phi_d"));
        let mut psi = vec![curve(
            "psi",
            column(&|k| s[k].truth.psi),
            style::PSI,
            Line::Solid,
        )];
        if let Some(p) = &psi_d {
            psi.push(curve("psi_d", p.clone(), style::REFERENCE, Line::Dashed));
        }
        let mut phi = vec![curve(
            "phi",
            column(&|k| s[k].truth.phi),
            style::PHI,
            Line::Solid,
        )];
        if let Some(p) = &phi_d {
            phi.push(curve("phi_d", p.clone(), style::REFERENCE, Line::Dashed));
        }
        // Joint 1's motor alone keeps the papers' label, `tau`; with a joint-2 motor each is
        // named for its joint.
        let mut torque = Vec::new();
        if marks.motors[0] {
            let label = if marks.motors[1] { "tau1" } else { "tau" };
            torque.push(curve(
                label,
                column(&|k| s[k].tau),
                style::TORQUE,
                Line::Solid,
            ));
            if ks.clone().any(|k| s[k].tau_cmd != s[k].tau) {
                torque.push(curve(
                    "tau_cmd",
                    column(&|k| s[k].tau_cmd),
                    style::REFERENCE,
                    Line::Dashed,
                ));
            }
        }
        if marks.motors[1] {
            torque.push(curve(
                "tau2",
                column(&|k| s[k].tau2),
                style::TORQUE2,
                Line::Solid,
            ));
        }
        let mut torque_panel = Panel {
            y_label: "torque [N m]".into(),
            curves: torque,
            levels: Vec::new(),
            notes: Vec::new(),
        };
        if let Some(limit) = marks.torque_limit {
            let reach = ks
                .clone()
                .map(|k| s[k].tau_cmd.abs().max(s[k].tau.abs()).max(s[k].tau2.abs()))
                .fold(0.0, f64::max);
            if limit <= LIMIT_SCALE * reach {
                torque_panel.levels.push(Level {
                    label: "limit".into(),
                    values: vec![-limit, limit],
                });
            } else {
                torque_panel
                    .notes
                    .push(format!("limit ±{limit} N m off the scale"));
            }
        }
        let mut panels = vec![
            Panel {
                y_label: "psi [rad]".into(),
                curves: psi,
                levels: target("target", marks.target[1]).into_iter().collect(),
                notes: Vec::new(),
            },
            Panel {
                y_label: "phi [rad]".into(),
                curves: phi,
                levels: target("target", marks.target[0]).into_iter().collect(),
                notes: Vec::new(),
            },
            torque_panel,
        ];
        // The tracking error, in mrad: the true angle minus the desired one.
        let error = |d: &[(f64, f64)], truth: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
            ks.clone()
                .zip(d)
                .map(|(k, p)| (p.0, 1e3 * (truth(k) - p.1)))
                .collect()
        };
        let mut errors = Vec::new();
        if let Some(d) = &psi_d {
            let e = error(d, &|k| s[k].truth.psi);
            errors.push(curve("psi - psi_d", e, style::PSI, Line::Solid));
        }
        if let Some(d) = &phi_d {
            let e = error(d, &|k| s[k].truth.phi);
            errors.push(curve("phi - phi_d", e, style::PHI, Line::Solid));
        }
        if !errors.is_empty() {
            panels.push(Panel {
                y_label: "error [mrad]".into(),
                curves: errors,
                levels: Vec::new(),
                notes: Vec::new(),
            });
        }

        let in_window = |time: f64| window.contains(time);
        let mut switches = Vec::new();
        for k in ks.clone().skip(1) {
            if s[k].brake_cmd != s[k - 1].brake_cmd {
                switches.push((trace.time(k), s[k].brake_cmd));
            }
        }
        TimeSeries {
            title: title.to_string(),
            t: Range::exact(
                t.first().copied().unwrap_or(0.0),
                t.last().copied().unwrap_or(1.0),
            ),
            panels,
            brake: brake_spans(trace)
                .into_iter()
                .filter(|sp| in_window(sp.t0) || in_window(sp.t1))
                .collect(),
            switches,
            arrival: marks.arrival.filter(|a| in_window(*a)),
        }
    }

    /// Only the named panels (by y label), in that order.
    pub(crate) fn keep(mut self, labels: &[&str]) -> TimeSeries {
        let mut kept = Vec::new();
        for l in labels {
            if let Some(i) = self.panels.iter().position(|p| p.y_label == *l) {
                kept.push(self.panels.remove(i));
            }
        }
        self.panels = kept;
        self
    }

    fn y_range(panel: &Panel) -> Range {
        let curves = panel
            .curves
            .iter()
            .flat_map(|c| c.points.iter().map(|p| p.1));
        Range::of(curves.chain(panel.levels.iter().flat_map(|l| l.values.iter().copied())))
    }

    /// The entries shared by every panel (brake, switches, arrival), shown beside the first.
    fn shared_entries(&self) -> Vec<Entry> {
        let mut e = Vec::new();
        if self.brake.iter().any(|s| !s.slipping) {
            e.push(Entry::new(
                "brake held",
                Swatch::Band(style::brake(BrakeState::Holding), SHADE),
            ));
        }
        if self.brake.iter().any(|s| s.slipping) {
            e.push(Entry::new(
                "brake slipping",
                Swatch::Band(style::brake(BrakeState::Slipping), SLIP_SHADE),
            ));
        }
        if self.switches.iter().any(|s| s.1 == BrakeCommand::Release) {
            e.push(Entry::new(
                "release cmd",
                Swatch::Line(style::brake(BrakeState::Released)),
            ));
        }
        if self.switches.iter().any(|s| s.1 == BrakeCommand::Engage) {
            e.push(Entry::new(
                "engage cmd",
                Swatch::Line(style::brake(BrakeState::Holding)),
            ));
        }
        if self.arrival.is_some() {
            e.push(Entry::new("arrival", Swatch::Line(style::MARK)));
        }
        e
    }

    fn entries(&self, i: usize) -> Vec<Entry> {
        let p = &self.panels[i];
        let mut e: Vec<Entry> = p
            .curves
            .iter()
            .map(|c| match c.line {
                _ if c.dense() => {
                    Entry::new(format!("{} (range)", c.label), Swatch::Band(c.color, BAND))
                }
                Line::Solid => Entry::new(c.label.as_str(), Swatch::Line(c.color)),
                Line::Dashed => Entry::new(c.label.as_str(), Swatch::Dashed(c.color)),
            })
            .collect();
        e.extend(
            p.levels
                .iter()
                .map(|l| Entry::new(l.label.as_str(), Swatch::Dotted(style::MARK))),
        );
        e.extend(p.notes.iter().map(|n| Entry::new(n.as_str(), Swatch::None)));
        if i == 0 {
            e.extend(self.shared_entries());
        }
        e
    }

    /// Every panel's entries, each once (a legend for all the panels).
    pub(crate) fn all_entries(&self) -> Vec<Entry> {
        let mut all: Vec<Entry> = Vec::new();
        for e in (0..self.panels.len()).flat_map(|i| self.entries(i)) {
            if !all.contains(&e) {
                all.push(e);
            }
        }
        all
    }

    /// Draws the panels into `area` (no title, no background): each panel's legend beside it
    /// where the legends fit beside ([`legend::fits_beside`]), else one legend for all below.
    pub(crate) fn draw_panels<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let (w, h) = area.dim_in_pixel();
        let all = self.all_entries();
        let n = self.panels.len();
        let top = (0.6 * layers.text.small) as i32;
        let beside = legend::fits_beside(&all, layers, w);
        let (plots, legends) = if beside {
            let everything: Vec<Entry> = (0..n).flat_map(|i| self.entries(i)).collect();
            let legend_w = legend::width(&everything, layers).min(w / 2);
            area.split_horizontally(w - legend_w)
        } else {
            let below = legend::height_below(&all, layers, w).min(h / 2);
            area.split_vertically(h - below)
        };
        if !beside {
            let columns = (w / legend::width(&all, layers).max(1)).max(1) as usize;
            legend::draw_columns(&legends, &all, top, columns, layers)?;
        }
        let plot_areas = plots.split_evenly((n, 1));
        let legend_areas = legends.split_evenly((n, 1));
        for (i, panel) in self.panels.iter().enumerate() {
            let y = Self::y_range(panel);
            let shared = layers.print && i + 1 < n;
            let mut c = chart(
                &plot_areas[i],
                "",
                (&self.t, if shared { "" } else { "t [s]" }),
                (&y, &panel.y_label),
                &layers.text,
            )?;
            if beside {
                legend::draw(&legend_areas[i], &self.entries(i), top, layers)?;
            }
            if !layers.data {
                continue;
            }
            let px = c.plotting_area().dim_in_pixel().0 as usize;
            c.draw_series(shading(&self.brake, self.t, px).into_iter().map(|s| {
                let (state, shade) = if s.slipping {
                    (BrakeState::Slipping, SLIP_SHADE)
                } else {
                    (BrakeState::Holding, SHADE)
                };
                Rectangle::new(
                    [(s.t0.max(self.t.lo), y.lo), (s.t1.min(self.t.hi), y.hi)],
                    rgb(style::brake(state)).mix(shade).filled(),
                )
            }))?;
            for &(t, cmd) in &self.switches {
                let state = match cmd {
                    BrakeCommand::Release => BrakeState::Released,
                    BrakeCommand::Engage => BrakeState::Holding,
                };
                c.draw_series(std::iter::once(PathElement::new(
                    vec![(t, y.lo), (t, y.hi)],
                    rgb(style::brake(state)).stroke_width(2),
                )))?;
            }
            if let Some(t) = self.arrival {
                c.draw_series(std::iter::once(PathElement::new(
                    vec![(t, y.lo), (t, y.hi)],
                    rgb(style::MARK).stroke_width(2),
                )))?;
            }
            for level in &panel.levels {
                for &v in &level.values {
                    c.draw_series(DashedLineSeries::new(
                        [(self.t.lo, v), (self.t.hi, v)],
                        3,
                        4,
                        rgb(style::MARK).stroke_width(2),
                    ))?;
                }
            }
            for curve in &panel.curves {
                draw_curve(&mut c, curve, px)?;
            }
        }
        Ok(())
    }
}

/// A curve as a line, or as its envelope over `px` columns when it is [`Curve::dense`].
fn draw_curve<DB: DrawingBackend>(
    c: &mut super::Chart<'_, DB>,
    curve: &Curve,
    px: usize,
) -> Result<(), DrawError> {
    let color = rgb(curve.color);
    if curve.dense() {
        let band = envelope(&curve.points, px);
        let mut outline: Vec<(f64, f64)> = band.iter().map(|b| (b.0, b.2)).collect();
        outline.extend(band.iter().rev().map(|b| (b.0, b.1)));
        c.draw_series(std::iter::once(Polygon::new(outline, color.mix(BAND))))?;
        return Ok(());
    }
    let pts = decimate(&curve.points, MAX_POINTS);
    let style = color.stroke_width(2);
    match curve.line {
        Line::Dashed => c.draw_series(DashedLineSeries::new(pts, 7, 5, style))?,
        Line::Solid => c.draw_series(LineSeries::new(pts, style))?,
    };
    Ok(())
}

/// Per bucket of consecutive points (`buckets` of them): its mid time, lowest and highest value.
pub(crate) fn envelope(points: &[(f64, f64)], buckets: usize) -> Vec<(f64, f64, f64)> {
    let size = points.len().div_ceil(buckets.max(1)).max(1);
    points
        .chunks(size)
        .map(|chunk| {
            let (lo, hi) = chunk
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p.1), b.max(p.1))
                });
            (0.5 * (chunk[0].0 + chunk[chunk.len() - 1].0), lo, hi)
        })
        .collect()
}

/// The engaged intervals, each sample covering the time up to the next one (the last, one
/// control period): on the plots' copy of a long run, a kept sample stands for the periods up
/// to the next kept one.
pub(crate) fn brake_spans(trace: &Trace) -> Vec<Span> {
    let mut spans: Vec<Span> = Vec::new();
    let n = trace.samples.len();
    for (k, s) in trace.samples.iter().enumerate() {
        if !s.brake.is_engaged() {
            continue;
        }
        let t0 = trace.time(k);
        let t1 = if k + 1 < n {
            trace.time(k + 1)
        } else {
            t0 + trace.control_period
        };
        let slipping = s.brake == BrakeState::Slipping;
        match spans.last_mut() {
            Some(last) if last.slipping == slipping && (last.t1 - t0).abs() < 1e-9 => last.t1 = t1,
            _ => spans.push(Span { t0, t1, slipping }),
        }
    }
    spans
}

/// The brake's shading over `t` drawn `columns` pixels wide: each column takes the engaged
/// state that covers most of it (none when the brake is engaged for less than half of it), and
/// neighbouring columns of one state make one span. A long run whose brake flicks between
/// holding and slipping many times a pixel is drawn with at most one rectangle a column.
pub(crate) fn shading(spans: &[Span], t: Range, columns: usize) -> Vec<Span> {
    let columns = columns.max(1);
    let width = (t.hi - t.lo) / columns as f64;
    // Per column: the time held and the time slipping.
    let mut cover = vec![[0.0f64; 2]; columns];
    for s in spans {
        let (a, b) = (s.t0.max(t.lo), s.t1.min(t.hi));
        if b <= a {
            continue;
        }
        let first = (((a - t.lo) / width) as usize).min(columns - 1);
        let last = (((b - t.lo) / width).ceil() as usize).clamp(first + 1, columns);
        for (c, cell) in cover.iter_mut().enumerate().take(last).skip(first) {
            let lo = t.lo + c as f64 * width;
            cell[usize::from(s.slipping)] += (b.min(lo + width) - a.max(lo)).max(0.0);
        }
    }
    let state =
        |[held, slipping]: [f64; 2]| (held + slipping >= 0.5 * width).then_some(slipping > held);
    let mut out: Vec<Span> = Vec::new();
    let mut open: Option<(usize, bool)> = None;
    for c in 0..=columns {
        let now = cover.get(c).copied().and_then(state);
        if open.map(|o| o.1) != now {
            if let Some((c0, slipping)) = open {
                out.push(Span {
                    t0: t.lo + c0 as f64 * width,
                    t1: t.lo + c as f64 * width,
                    slipping,
                });
            }
            open = now.map(|slipping| (c, slipping));
        }
    }
    out
}

impl Figure for TimeSeries {
    fn size(&self) -> (u32, u32) {
        (1200, 230 * self.panels.len() as u32 + 60)
    }

    fn panels(&self) -> Vec<(Range, Range)> {
        self.panels
            .iter()
            .map(|p| (self.t, Self::y_range(p)))
            .collect()
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        layers: &Layers,
    ) -> Result<(), DrawError> {
        let root = super::page(root, &self.title, layers)?;
        self.draw_panels(&root, layers)
    }

    fn print_ems(&self, wide: f64) -> f64 {
        super::PRINT_TITLE_EMS + self.panels_ems(wide)
    }
}

impl TimeSeries {
    /// Laid out for print `wide` ems wide, the ems of [`TimeSeries::draw_panels`]: the panels
    /// and a legend below them when it does not fit beside.
    pub(crate) fn panels_ems(&self, wide: f64) -> f64 {
        self.panels.len() as f64 * super::PRINT_PANEL_EMS
            + legend::below_ems(&self.all_entries(), wide)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::Sample;
    use underarm_control::{ArmState, Measurement};

    /// `n` samples `dt` apart with the brake holding, slipping every `slip_every`-th sample;
    /// `psi` creeps by a tenth of a microradian about pi/6.
    fn held_trace(n: usize, dt: f64, slip_every: usize) -> Trace {
        let samples = (0..n)
            .map(|k| Sample {
                truth: ArmState {
                    phi: 1.0,
                    psi: std::f64::consts::FRAC_PI_6 + 1e-7 * (k as f64 * 0.37).sin(),
                    ..ArmState::default()
                },
                measured: Measurement {
                    t: k as f64 * dt,
                    ..Measurement::default()
                },
                tau_cmd: 0.1,
                tau: 0.1,
                tau2: 0.0,
                brake_cmd: BrakeCommand::Engage,
                brake: if k % slip_every == 0 {
                    BrakeState::Slipping
                } else {
                    BrakeState::Holding
                },
                phase: "hold",
            })
            .collect();
        Trace {
            control_period: 1e-3,
            samples,
            ..Trace::default()
        }
    }

    #[test]
    fn a_long_runs_flicking_brake_is_shaded_per_pixel_column() {
        // The plots' copy of a 3 h run (2^18 samples), its brake slipping every other sample:
        // 131 072 spans of each state, drawn as at most one rectangle a pixel column.
        let n = crate::record::MAX_SAMPLES;
        let trace = held_trace(n, 10_800.0 / n as f64, 2);
        let series = TimeSeries::from_trace("3 h", &trace, &Marks::default(), Window::default());
        assert_eq!(series.brake.len(), n);
        let svg = super::super::svg(&series, &super::super::Sizing::default()).unwrap();
        let rects = svg.matches("<rect").count();
        let columns = 1200 * series.panels.len();
        assert!(rects < columns, "{rects} rectangles");
        assert!(svg.len() < 1 << 20, "{} bytes", svg.len());
        // And it prints: psi's axis, 2e-7 rad wide, is labelled by offsets from 0.5235988.
        assert_eq!(super::super::lint(&series), Vec::<String>::new());
        assert!(svg.contains("+0.5235988") && svg.contains("-5e-8"));
        // Slipping half the time and holding half: each column is one or the other, all shaded.
        let shade = shading(&series.brake, series.t, 900);
        assert!(!shade.is_empty() && shade.len() <= 900);
        assert_eq!((shade[0].t0, shade.last().unwrap().t1), (0.0, series.t.hi));
        assert!(shade.windows(2).all(|w| w[0].t1 == w[1].t0));
    }

    #[test]
    fn the_torque_panel_draws_each_motors_torque() {
        let mut trace = held_trace(100, 1e-3, 1000);
        for (k, s) in trace.samples.iter_mut().enumerate() {
            s.tau2 = -0.01 * k as f64;
        }
        let labels = |motors| {
            let marks = Marks {
                motors,
                ..Marks::default()
            };
            let series = TimeSeries::from_trace("", &trace, &marks, Window::default());
            let panel = series
                .panels
                .iter()
                .find(|p| p.y_label == "torque [N m]")
                .expect("a torque panel");
            let last = |label: &str| {
                let c = panel.curves.iter().find(|c| c.label == label).unwrap();
                c.points.last().unwrap().1
            };
            for (label, value) in [("tau", 0.1), ("tau1", 0.1), ("tau2", -0.99)] {
                if panel.curves.iter().any(|c| c.label == label) {
                    assert_eq!(last(label), value, "{label}");
                }
            }
            panel
                .curves
                .iter()
                .map(|c| c.label.clone())
                .collect::<Vec<_>>()
        };
        assert_eq!(labels([true, false]), ["tau"]);
        assert_eq!(labels([false, true]), ["tau2"]);
        assert_eq!(labels([true, true]), ["tau1", "tau2"]);
    }

    #[test]
    fn wide_spans_keep_their_edges_to_a_column() {
        // Held 0.1..0.5 s, slipping 0.5..0.6 s, released after: 900 columns of 1.11 ms.
        let spans = [
            Span {
                t0: 0.1,
                t1: 0.5,
                slipping: false,
            },
            Span {
                t0: 0.5,
                t1: 0.6,
                slipping: true,
            },
        ];
        let t = Range::exact(0.0, 1.0);
        let width = 1.0 / 900.0;
        let shade = shading(&spans, t, 900);
        assert_eq!(shade.len(), 2, "{shade:?}");
        for (a, b) in shade.iter().zip(&spans) {
            assert_eq!(a.slipping, b.slipping);
            assert!(
                (a.t0 - b.t0).abs() <= width && (a.t1 - b.t1).abs() <= width,
                "{a:?}"
            );
        }
        // A slip of a tenth of a column inside a hold is held; a lone one is not drawn.
        let blip = |t0: f64, slipping| Span {
            t0,
            t1: t0 + 0.1 * width,
            slipping,
        };
        let shade = shading(&[spans[0], blip(0.3, true)], t, 900);
        assert!(shade.len() == 1 && !shade[0].slipping, "{shade:?}");
        assert!(shading(&[blip(0.8, true)], t, 900).is_empty());
    }
}
