//! The per-step seam between a plant and a controller: what the sensors give, what the
//! controller answers, and what it reports after the run.

use crate::model::ArmState;

/// What the controller sees each control period: the step index, time and the sensors'
/// readings.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurement {
    /// The control period's index (0 for the first); `t` is `step` control periods.
    pub step: usize,
    /// Time at the start of the period, s.
    pub t: f64,
    /// Joint 1's measured angle, rad.
    pub phi: f64,
    /// Joint 2's measured angle relative to link 1, rad.
    pub psi: f64,
    /// Joint 1's backward difference of the measured angle, rad/s, as on the hardware.
    pub phi_dot: f64,
    /// Joint 2's backward difference, rad/s.
    pub psi_dot: f64,
}

/// The holding brake on joint 2.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BrakeCommand {
    #[default]
    /// Joint 2 free to move (the brake off).
    Release,
    /// Joint 2 held by the brake's holding torque.
    Engage,
}

impl BrakeCommand {
    /// The command as a trace writes it: `"release"` or `"engage"`.
    pub fn as_str(self) -> &'static str {
        match self {
            BrakeCommand::Release => "release",
            BrakeCommand::Engage => "engage",
        }
    }
}

/// The controller's answer for one control period (held for the whole period).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// Joint-1 torque, N m (before the actuator's limit).
    pub torque: f64,
    /// Joint-2 torque, N m (before the actuator's limit), for an arm with a motor at joint 2;
    /// an undriven joint 2 ignores it.
    pub torque2: f64,
    /// The brake on joint 2.
    pub brake: BrakeCommand,
}

/// A value in a controller's end-of-run report.
#[derive(Clone, Debug, PartialEq)]
pub enum ReportValue {
    /// A number (in the unit its key names).
    Number(f64),
    /// A sentence or a name.
    Text(String),
    /// A yes or no.
    Bool(bool),
    /// A sequence of values.
    List(Vec<ReportValue>),
    /// A nested report.
    Map(Report),
    /// No value: what the run never came to (JSON `null`), e.g. the time to a target never
    /// reached.
    Null,
}

/// An ordered set of named results (ordered so that summaries are deterministic).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report(pub Vec<(String, ReportValue)>);

impl Report {
    /// Appends `key = value`, a number.
    pub fn number(&mut self, key: &str, value: f64) -> &mut Self {
        self.push(key, ReportValue::Number(value))
    }

    /// Appends `key = value`, a text.
    pub fn text(&mut self, key: &str, value: impl Into<String>) -> &mut Self {
        self.push(key, ReportValue::Text(value.into()))
    }

    /// Appends `key = value`.
    pub fn push(&mut self, key: &str, value: ReportValue) -> &mut Self {
        self.0.push((key.to_string(), value));
        self
    }

    /// The first value under `key`, if any.
    pub fn get(&self, key: &str) -> Option<&ReportValue> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

/// Where a controller means to bring the arm and hold it, and how close counts as there: the
/// runner measures `arrival` on the true state against it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aim {
    /// Joint 1's target, rad.
    pub phi: f64,
    /// Joint 2's target, rad.
    pub psi: f64,
    /// Half-widths of the arrival band, rad: `[phi, psi]`.
    pub band: [f64; 2],
}

impl Aim {
    /// Whether `s` is within the band on both joints.
    pub fn holds(&self, s: &ArmState) -> bool {
        (s.phi - self.phi).abs() <= self.band[0] && (s.psi - self.psi).abs() <= self.band[1]
    }
}

/// The true states a controller's [`Controller::report`] reads, so that a streamed run keeps
/// no more of the history than that.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TruthRead {
    /// None: `report` is given an empty history.
    Nothing,
    /// Every boundary of the run (index = step).
    All,
    /// The first `n` boundaries and the last one: `report` is given them in that order (a run
    /// of at most `n + 1` boundaries: all of them, index = step).
    FirstAndLast(usize),
}

/// A controller: a per-step system that sees measurements and returns a command.
///
/// Its plan (tables, schedules) is built before the run. It never sees the true state while it
/// runs; `report` receives the recorded true states afterwards, to score the run.
pub trait Controller: Send {
    /// Names of the values `record` writes each step (trace columns after the fixed ones).
    fn channels(&self) -> Vec<String> {
        Vec::new()
    }

    /// One control period.
    fn step(&mut self, m: &Measurement) -> Command;

    /// The values named by `channels`, for the step just taken.
    fn record(&self, _values: &mut Vec<f64>) {}

    /// The controller's phase for the step just taken (for example a PTP period).
    fn phase(&self) -> &'static str {
        "run"
    }

    /// The state it aims at, if it has one (fixed for the run).
    fn aim(&self) -> Option<Aim> {
        None
    }

    /// Which true states `report` reads. A runner that streams its trace keeps only those
    /// (32 bytes a boundary); see [`TruthRead`] for what `report` is then given.
    fn reads_truth(&self) -> TruthRead {
        TruthRead::All
    }

    /// End-of-run results, given the true state at every control period (index = step).
    fn report(&self, _truth: &[ArmState], _control_period: f64) -> Report {
        Report::default()
    }
}
