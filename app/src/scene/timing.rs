//! The run's clock: `duration`, `control_period` and `seed`, keys at the scene's root.

use crate::limits::{self, FieldError, positive};

/// How long the run is, how often the controller steps, and the seed of its random draws.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// `duration`, s (required).
    pub duration: f64,
    /// `control_period`, s; default: 1e-3.
    pub control_period: f64,
    /// `seed` of the sensors', actuator's and sweeps' draws; default: 0.
    pub seed: u64,
}

impl Settings {
    /// A run of `duration` s, the other keys at their defaults.
    pub(crate) fn new(duration: f64) -> Self {
        Settings {
            duration,
            control_period: 1e-3,
            seed: 0,
        }
    }

    /// Control periods in the run.
    pub(crate) fn steps(&self) -> usize {
        (self.duration / self.control_period).round() as usize
    }

    /// `duration` and `control_period`: positive, a whole number of periods in the run (to
    /// [`limits::PERIOD_TOLERANCE`]), and at most [`limits::MAX_STEPS`] of them.
    pub(crate) fn check(&self) -> Result<(), FieldError> {
        let duration = positive("duration", self.duration)?;
        let control_period = positive("control_period", self.control_period)?;
        if control_period > duration {
            return Err(FieldError::new(
                "control_period",
                format!("expected at most the duration ({duration} s), got {control_period} s"),
            ));
        }
        let steps = duration / control_period;
        if steps > limits::MAX_STEPS {
            return Err(FieldError::new(
                "duration",
                format!(
                    "expected at most {:e} control periods in the run, got {steps:e} \
                     ({duration} s / {control_period} s)",
                    limits::MAX_STEPS
                ),
            ));
        }
        if (steps - steps.round()).abs() > limits::PERIOD_TOLERANCE * steps {
            return Err(FieldError::new(
                "control_period",
                format!(
                    "expected a period that divides the duration ({duration} s) a whole number \
                     of times, got {control_period} s ({steps} periods)"
                ),
            ));
        }
        Ok(())
    }
}
