//! `kind = "open_loop"`: torque as a function of time, and a brake schedule.

use super::{Context, ControllerSettings};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, finite, limits, non_negative, positive};
use serde::Deserialize;
use std::path::Path;
use underarm_control::open_loop::{BrakeEvent, OpenLoop, Signal};
use underarm_control::{BrakeCommand, Controller};

/// `[controller]` for `kind = "open_loop"`: a joint-1 torque signal and a brake schedule.
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct OpenLoopSpec {
    /// `[controller.torque]`: the joint-1 torque signal, N m.
    pub torque: SignalSpec,
    /// `[[controller.brake_schedule]]`: timed brake commands (default: none).
    #[serde(default)]
    pub brake_schedule: Vec<BrakeEventSpec>,
}

/// A torque signal `tau(t)`, N m, chosen by `[controller.torque] kind`.
#[derive(Deserialize, Clone, Debug)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SignalSpec {
    /// `kind = "sine"`: `amplitude sin(2 pi f t + phase)`.
    Sine {
        /// N m.
        amplitude: f64,
        /// `f`, Hz (not negative).
        frequency_hz: f64,
        /// rad or `{ deg = .. }` (default: 0).
        #[serde(default)]
        phase: Angle,
    },
    /// `kind = "step"`: `amplitude` from `start` on, until `end` if given.
    Step {
        /// N m.
        amplitude: f64,
        /// s (default: 0).
        #[serde(default)]
        start: f64,
        /// s; absent: on to the end of the run.
        end: Option<f64>,
    },
    /// `kind = "square"`: `amplitude sgn(sin(2 pi f t))`, a bang-bang drive.
    Square {
        /// N m.
        amplitude: f64,
        /// `f`, Hz (positive).
        frequency_hz: f64,
    },
    /// `kind = "chirp"`: a linear chirp from `f0` to `f1` over `duration`.
    Chirp {
        /// N m.
        amplitude: f64,
        /// The frequency at `t = 0`, Hz.
        f0: f64,
        /// The frequency at `duration` and after, Hz.
        f1: f64,
        /// The sweep's length, s (positive).
        duration: f64,
    },
    /// `t`, `tau` arrays, or a CSV `file` (relative to the scene) with a `t,tau` header.
    Table {
        /// A CSV file with a `t,tau` header, relative to the scene's folder.
        file: Option<String>,
        /// Sample times, s (default: empty; filled from `file` when given).
        #[serde(default)]
        t: Vec<f64>,
        /// Torques at `t`, N m (default: empty; filled from `file` when given).
        #[serde(default)]
        tau: Vec<f64>,
    },
}

/// One `[[controller.brake_schedule]]` entry: a brake command at a time.
#[derive(Deserialize, Clone, Copy, Debug)]
#[serde(deny_unknown_fields)]
pub struct BrakeEventSpec {
    /// When it takes effect, s (not negative).
    pub t: f64,
    /// What the brake does from then on.
    pub command: CommandSpec,
}

/// `[[controller.brake_schedule]] command`: what the brake does.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CommandSpec {
    /// `"release"`: the brake lets joint 2 move.
    Release,
    /// `"engage"`: the brake holds joint 2.
    Engage,
}

impl ControllerSettings for OpenLoopSpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        match &mut self.torque {
            SignalSpec::Sine {
                amplitude,
                frequency_hz,
                phase,
            } => {
                finite("torque.amplitude", *amplitude)?;
                non_negative("torque.frequency_hz", *frequency_hz)?;
                finite("torque.phase", phase.0)?;
            }
            SignalSpec::Step {
                amplitude,
                start,
                end,
            } => {
                finite("torque.amplitude", *amplitude)?;
                finite("torque.start", *start)?;
                if let Some(end) = end {
                    finite("torque.end", *end)?;
                }
            }
            SignalSpec::Square {
                amplitude,
                frequency_hz,
            } => {
                finite("torque.amplitude", *amplitude)?;
                positive("torque.frequency_hz", *frequency_hz)?;
            }
            SignalSpec::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => {
                finite("torque.amplitude", *amplitude)?;
                non_negative("torque.f0", *f0)?;
                non_negative("torque.f1", *f1)?;
                positive("torque.duration", *duration)?;
            }
            SignalSpec::Table { file, t, tau } => {
                if let Some(name) = file {
                    if !t.is_empty() || !tau.is_empty() {
                        return Err(FieldError::new(
                            "torque.file",
                            "give either `file` or `t` and `tau`, not both",
                        ));
                    }
                    (*t, *tau) = read_table(&ctx.dir.join(name.as_str()))
                        .map_err(|e| FieldError::new("torque.file", e))?;
                }
                check_table(t, tau)?;
            }
        }
        for (i, e) in self.brake_schedule.iter().enumerate() {
            non_negative(&format!("brake_schedule[{i}].t"), e.t)?;
        }
        Ok(())
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::joint1_driven(scene, "open_loop")?;
        let signal = match &self.torque {
            SignalSpec::Sine {
                amplitude,
                frequency_hz,
                phase,
            } => Signal::Sine {
                amplitude: *amplitude,
                frequency_hz: *frequency_hz,
                phase: phase.0,
            },
            SignalSpec::Step {
                amplitude,
                start,
                end,
            } => Signal::Step {
                amplitude: *amplitude,
                start: *start,
                end: *end,
            },
            SignalSpec::Square {
                amplitude,
                frequency_hz,
            } => Signal::Square {
                amplitude: *amplitude,
                frequency_hz: *frequency_hz,
            },
            SignalSpec::Chirp {
                amplitude,
                f0,
                f1,
                duration,
            } => Signal::Chirp {
                amplitude: *amplitude,
                f0: *f0,
                f1: *f1,
                duration: *duration,
            },
            SignalSpec::Table { t, tau, .. } => Signal::Table {
                t: t.clone(),
                tau: tau.clone(),
            },
        };
        let schedule = self
            .brake_schedule
            .iter()
            .map(|e| BrakeEvent {
                t: e.t,
                command: command(e.command),
            })
            .collect();
        let initial = match scene.brake.map(|b| b.initially) {
            Some(crate::brake::BrakeInitially::Holding) => BrakeCommand::Engage,
            _ => BrakeCommand::Release,
        };
        Ok(Box::new(OpenLoop::new(signal, schedule, initial)))
    }
}

fn command(c: CommandSpec) -> BrakeCommand {
    match c {
        CommandSpec::Release => BrakeCommand::Release,
        CommandSpec::Engage => BrakeCommand::Engage,
    }
}

fn check_table(t: &[f64], tau: &[f64]) -> Result<(), FieldError> {
    if t.is_empty() || t.len() != tau.len() {
        return Err(FieldError::new(
            "torque.t",
            format!(
                "expected `t` and `tau` of the same, non-zero length, got {} and {}",
                t.len(),
                tau.len()
            ),
        ));
    }
    for (i, (a, b)) in t.iter().zip(tau).enumerate() {
        finite(&format!("torque.t[{i}]"), *a)?;
        finite(&format!("torque.tau[{i}]"), *b)?;
    }
    for (i, w) in t.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(FieldError::new(
                format!("torque.t[{}]", i + 1),
                "expected increasing times",
            ));
        }
    }
    Ok(())
}

/// Reads a `t,tau` CSV (header row first); errors name the file and line.
fn read_table(path: &Path) -> Result<(Vec<f64>, Vec<f64>), String> {
    let text = limits::read_text(path, limits::MAX_TABLE_BYTES)?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, header)) if header.replace(' ', "") == "t,tau" => {}
        _ => return Err(format!("{}:1: expected the header `t,tau`", path.display())),
    }
    let (mut t, mut tau) = (Vec::new(), Vec::new());
    for (i, line) in lines {
        let mut cells = line.split(',').map(|c| c.trim().parse::<f64>());
        match (cells.next(), cells.next(), cells.next()) {
            (Some(Ok(a)), Some(Ok(b)), None) => {
                t.push(a);
                tau.push(b);
            }
            _ => {
                return Err(format!(
                    "{}:{}: expected two numbers `t,tau`, got `{}`",
                    path.display(),
                    i + 1,
                    limits::shown(line)
                ));
            }
        }
    }
    Ok((t, tau))
}
