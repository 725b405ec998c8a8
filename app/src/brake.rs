//! The holding brake (on joint 2 unless `[brake] joint` says otherwise): a state machine with
//! release and engage lags and a finite holding torque.

use crate::limits::{self, FieldError, at_most, non_negative, positive};
use underarm_control::BrakeCommand;

/// The `[brake]` table: the brake's parameters and how it starts (a scene without the table has
/// no brake).
#[derive(serde::Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(from = "Table")]
pub struct Settings {
    /// The brake's parameters (holding torque, release and engage lags).
    pub params: BrakeParams,
    /// `initially`; default: released.
    pub initially: BrakeInitially,
    /// `joint`: the undriven joint it sits on, 1 or 2; default: 2.
    pub joint: usize,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            params: BrakeParams {
                holding_torque: 12.0,
                release_lag: 0.015,
                engage_lag: 0.035,
            },
            initially: BrakeInitially::Released,
            joint: 2,
        }
    }
}

impl Settings {
    /// Checks the values against a run of `duration` s (a lag at least as long never ends).
    pub(crate) fn check(&self, duration: f64) -> Result<(), FieldError> {
        if !(1..=2).contains(&self.joint) {
            return Err(FieldError::new(
                "brake.joint",
                format!("expected 1 or 2, got {}", self.joint),
            ));
        }
        let p = &self.params;
        at_most(
            "brake.holding_torque",
            positive("brake.holding_torque", p.holding_torque)?,
            limits::MAX_TORQUE,
        )?;
        for (k, v) in [("release_lag", p.release_lag), ("engage_lag", p.engage_lag)] {
            let v = non_negative(&format!("brake.{k}"), v)?;
            if v >= duration {
                return Err(FieldError::new(
                    format!("brake.{k}"),
                    format!("expected a lag shorter than the run ({duration} s), got {v} s"),
                ));
            }
        }
        Ok(())
    }
}

/// `[brake]` as written: every key optional.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    holding_torque: Option<f64>,
    release_lag: Option<f64>,
    engage_lag: Option<f64>,
    #[serde(default)]
    initially: BrakeInitially,
    joint: Option<u64>,
}

impl From<Table> for Settings {
    fn from(t: Table) -> Self {
        let d = Settings::default().params;
        Settings {
            params: BrakeParams {
                holding_torque: t.holding_torque.unwrap_or(d.holding_torque),
                release_lag: t.release_lag.unwrap_or(d.release_lag),
                engage_lag: t.engage_lag.unwrap_or(d.engage_lag),
            },
            initially: t.initially,
            joint: t.joint.map_or(Settings::default().joint, |j| {
                usize::try_from(j).unwrap_or(usize::MAX)
            }),
        }
    }
}

/// How the brake starts (`[brake] initially`).
#[derive(serde::Deserialize, Debug, Default, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BrakeInitially {
    /// Released at the start (default).
    #[default]
    Released,
    /// Holding at the start.
    Holding,
}

/// What the brake is doing during a control period.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BrakeState {
    /// No torque.
    #[default]
    Released,
    /// Engage commanded, the lag still running: no torque yet.
    Engaging,
    /// Engaged and its joint at rest.
    Holding,
    /// Engaged but the torque it must transmit exceeds its holding torque: its joint slides.
    Slipping,
    /// Release commanded, the lag still running: still holding.
    Releasing,
}

impl BrakeState {
    /// The state's name in the trace's `brake` column.
    pub fn as_str(self) -> &'static str {
        match self {
            BrakeState::Released => "released",
            BrakeState::Engaging => "engaging",
            BrakeState::Holding => "holding",
            BrakeState::Slipping => "slipping",
            BrakeState::Releasing => "releasing",
        }
    }

    /// Whether the disk is pressed (the brake transmits up to its holding torque).
    pub(crate) fn is_engaged(self) -> bool {
        matches!(
            self,
            BrakeState::Holding | BrakeState::Slipping | BrakeState::Releasing
        )
    }
}

/// Brake parameters (Arai Table I: 12 N m, release 10-20 ms, engage 20-50 ms).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BrakeParams {
    /// `holding_torque`, N m; default: 12.0.
    pub holding_torque: f64,
    /// `release_lag`, s; default: 0.015.
    pub release_lag: f64,
    /// `engage_lag`, s; default: 0.035.
    pub engage_lag: f64,
}

/// The brake's state machine. Lags are counted in control periods from the command's change.
#[derive(Clone, Debug)]
pub(crate) struct Brake {
    pub params: BrakeParams,
    command: BrakeCommand,
    /// Time since the command last changed.
    since: f64,
    engaged: bool,
}

impl Brake {
    pub(crate) fn new(params: BrakeParams, initially_engaged: bool) -> Self {
        let command = if initially_engaged {
            BrakeCommand::Engage
        } else {
            BrakeCommand::Release
        };
        Brake {
            params,
            command,
            since: f64::INFINITY,
            engaged: initially_engaged,
        }
    }

    /// Takes the command for the next period of length `dt`; returns whether the disk is
    /// pressed during it.
    pub(crate) fn update(&mut self, command: BrakeCommand, dt: f64) -> bool {
        if command != self.command {
            self.command = command;
            self.since = 0.0;
        }
        let lag = match self.command {
            BrakeCommand::Engage => self.params.engage_lag,
            BrakeCommand::Release => self.params.release_lag,
        };
        // The disk changes over at the first period boundary at or after the lag.
        if self.since >= lag - 1e-12 {
            self.engaged = self.command == BrakeCommand::Engage;
        }
        self.since += dt;
        self.engaged
    }

    /// The state for the period just updated, given whether its joint is sliding.
    pub(crate) fn state(&self, sliding: bool) -> BrakeState {
        match (self.command, self.engaged) {
            (BrakeCommand::Engage, false) => BrakeState::Engaging,
            (BrakeCommand::Release, false) => BrakeState::Released,
            (BrakeCommand::Release, true) => BrakeState::Releasing,
            (BrakeCommand::Engage, true) if sliding => BrakeState::Slipping,
            (BrakeCommand::Engage, true) => BrakeState::Holding,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lags_delay_the_disk() {
        let p = BrakeParams {
            holding_torque: 12.0,
            release_lag: 0.015,
            engage_lag: 0.035,
        };
        let mut b = Brake::new(p, true);
        let dt = 0.001;
        let mut pressed = Vec::new();
        for k in 0..100 {
            let cmd = if k < 50 {
                BrakeCommand::Release
            } else {
                BrakeCommand::Engage
            };
            pressed.push(b.update(cmd, dt));
        }
        assert_eq!(pressed.iter().take(50).filter(|p| **p).count(), 15);
        assert_eq!(pressed.iter().skip(50).filter(|p| !**p).count(), 35);
        assert_eq!(b.state(false), BrakeState::Holding);
    }
}
