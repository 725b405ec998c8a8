//! Open-loop control: joint-1 torque as a function of time, and a timed brake schedule.

use crate::interface::{BrakeCommand, Command, Controller, Measurement, TruthRead};
use std::f64::consts::TAU;

/// A torque signal `tau(t)`, N m.
#[derive(Clone, Debug, PartialEq)]
pub enum Signal {
    /// `amplitude sin(2 pi f t + phase)`.
    Sine {
        /// N m.
        amplitude: f64,
        /// `f`, Hz.
        frequency_hz: f64,
        /// rad.
        phase: f64,
    },
    /// `amplitude` from `start` on (until `end`, if given), zero otherwise.
    Step {
        /// N m.
        amplitude: f64,
        /// s.
        start: f64,
        /// s; `None`: on to the end of the run.
        end: Option<f64>,
    },
    /// `amplitude sgn(sin(2 pi f t))`: a bang-bang drive.
    Square {
        /// N m.
        amplitude: f64,
        /// `f`, Hz.
        frequency_hz: f64,
    },
    /// A linear chirp from `f0` to `f1` over `duration`: `amplitude sin(2 pi (f0 t + k t^2 / 2))`.
    Chirp {
        /// N m.
        amplitude: f64,
        /// The frequency at `t = 0`, Hz.
        f0: f64,
        /// The frequency at `duration` and after, Hz.
        f1: f64,
        /// The sweep's length, s.
        duration: f64,
    },
    /// Piecewise linear through `(t, tau)` points (times increasing); held outside them.
    Table {
        /// The points' times, s.
        t: Vec<f64>,
        /// The torque at each time, N m.
        tau: Vec<f64>,
    },
}

impl Signal {
    /// `tau(t)`, N m.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Signal::Sine {
                amplitude,
                frequency_hz,
                phase,
            } => amplitude * (TAU * frequency_hz * t + phase).sin(),
            Signal::Step {
                amplitude,
                start,
                end,
            } => {
                let on = t >= *start && end.is_none_or(|e| t < e);
                if on { *amplitude } else { 0.0 }
            }
            Signal::Square {
                amplitude,
                frequency_hz,
            } => {
                let s = (TAU * frequency_hz * t).sin();
                if s >= 0.0 { *amplitude } else { -amplitude }
            }
            Signal::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => {
                let k = (f1 - f0) / duration;
                let tc = t.min(*duration);
                let phase = TAU * (f0 * tc + 0.5 * k * tc * tc) + TAU * f1 * (t - tc);
                amplitude * phase.sin()
            }
            Signal::Table { t: ts, tau } => interpolate(ts, tau, t),
        }
    }
}

fn interpolate(ts: &[f64], ys: &[f64], t: f64) -> f64 {
    match ts.iter().position(|&ti| ti > t) {
        None => ys.last().copied().unwrap_or(0.0),
        Some(0) => ys[0],
        Some(i) => {
            let s = (t - ts[i - 1]) / (ts[i] - ts[i - 1]);
            ys[i - 1] + s * (ys[i] - ys[i - 1])
        }
    }
}

/// A brake command that takes effect at time `t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrakeEvent {
    /// When, s.
    pub t: f64,
    /// What the brake does from then on.
    pub command: BrakeCommand,
}

/// Torque from a [`Signal`], brake from a schedule.
pub struct OpenLoop {
    signal: Signal,
    /// Sorted by time.
    schedule: Vec<BrakeEvent>,
    brake: BrakeCommand,
    next_event: usize,
}

impl OpenLoop {
    /// `signal` on joint 1; the brake starts as `initial` and follows `schedule` (any order).
    pub fn new(signal: Signal, mut schedule: Vec<BrakeEvent>, initial: BrakeCommand) -> Self {
        schedule.sort_by(|a, b| a.t.total_cmp(&b.t));
        OpenLoop {
            signal,
            schedule,
            brake: initial,
            next_event: 0,
        }
    }
}

impl Controller for OpenLoop {
    fn step(&mut self, m: &Measurement) -> Command {
        // Events due by now; a half-period tolerance keeps `t = 1.0` from missing the step at
        // 0.999999... (time is accumulated as k * T).
        while let Some(e) = self.schedule.get(self.next_event) {
            if e.t > m.t + 1e-9 {
                break;
            }
            self.brake = e.command;
            self.next_event += 1;
        }
        Command {
            torque: self.signal.at(m.t),
            torque2: 0.0,
            brake: self.brake,
        }
    }

    fn reads_truth(&self) -> TruthRead {
        TruthRead::Nothing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_interpolates_and_holds() {
        let s = Signal::Table {
            t: vec![0.0, 1.0, 2.0],
            tau: vec![0.0, 2.0, -2.0],
        };
        assert_eq!(s.at(-1.0), 0.0);
        assert_eq!(s.at(0.5), 1.0);
        assert_eq!(s.at(1.5), 0.0);
        assert_eq!(s.at(3.0), -2.0);
    }

    #[test]
    fn schedule_switches_the_brake_at_its_times() {
        let events = vec![
            BrakeEvent {
                t: 1.0,
                command: BrakeCommand::Engage,
            },
            BrakeEvent {
                t: 0.5,
                command: BrakeCommand::Release,
            },
        ];
        let mut c = OpenLoop::new(
            Signal::Step {
                amplitude: 1.0,
                start: 0.0,
                end: None,
            },
            events,
            BrakeCommand::Engage,
        );
        let at = |c: &mut OpenLoop, t| {
            c.step(&Measurement {
                t,
                ..Default::default()
            })
            .brake
        };
        assert_eq!(at(&mut c, 0.0), BrakeCommand::Engage);
        assert_eq!(at(&mut c, 0.5), BrakeCommand::Release);
        assert_eq!(at(&mut c, 0.999), BrakeCommand::Release);
        assert_eq!(at(&mut c, 1.0), BrakeCommand::Engage);
    }
}
