//! The `[sweep]` table: what `underarm sweep` varies over a scene (see [`crate::sweep`], which
//! runs it).

use super::angle::Angle;
use super::error::FieldError;
use serde::Deserialize;
use std::collections::BTreeMap;

/// The `[sweep]` table.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Scene keys (dotted, e.g. `controller.target.psi`) and the values each takes; the runs
    /// are every combination, keys in sorted order.
    #[serde(default)]
    pub grid: BTreeMap<String, Axis>,
    /// Runs per grid point, each with its own seed and draws.
    pub seeds: Option<u64>,
    /// `[sweep.draw]`: what each seed draws (default: nothing).
    #[serde(default)]
    pub draw: DrawSpec,
}

/// The values of one grid key: a list, or `{ from, to, step }` (both ends included).
#[derive(Deserialize, Clone, Debug, PartialEq)]
#[serde(untagged)]
pub enum Axis {
    /// A list of values, each a number or an angle read as radians (`[0.1, "pi/4"]`).
    Values(Vec<Angle>),
    /// `{ from, to, step }`: `from` to `to` by `step`, both ends included.
    Range {
        /// The first value.
        from: Angle,
        /// The last value.
        to: Angle,
        /// The spacing between values.
        step: Angle,
    },
}

/// What each seed draws (nothing unless named).
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DrawSpec {
    /// Brake release lag, uniform in `[lo, hi]`, s.
    pub release_lag: Option<[f64; 2]>,
    /// Brake engage lag, uniform in `[lo, hi]`, s.
    pub engage_lag: Option<[f64; 2]>,
    /// Both encoders' count phase, uniform in `[0, 1)`.
    #[serde(default)]
    pub count_phase: bool,
    /// Relative standard deviation of the plant's masses and inertias (links, rotor).
    #[serde(default)]
    pub inertia_sigma: f64,
    /// Relative standard deviation of the plant's friction coefficients.
    #[serde(default)]
    pub friction_sigma: f64,
}

impl Axis {
    /// How many values the axis takes (checked by [`SweepSpec::check`] first for a range).
    pub(crate) fn count(&self) -> usize {
        match self {
            Axis::Values(v) => v.len(),
            Axis::Range { from, to, step } => ((to.0 - from.0) / step.0).round() as usize + 1,
        }
    }

    pub(crate) fn values(&self) -> Vec<f64> {
        match self {
            Axis::Values(v) => v.iter().map(|a| a.0).collect(),
            Axis::Range { from, to, step } => {
                let n = ((to.0 - from.0) / step.0).round() as usize;
                (0..=n).map(|i| from.0 + i as f64 * step.0).collect()
            }
        }
    }
}

impl SweepSpec {
    pub(crate) fn check(&self) -> Result<(), FieldError> {
        for (key, axis) in &self.grid {
            let k = format!("grid.{key}");
            match axis {
                Axis::Values(v) if v.is_empty() => {
                    return Err(FieldError::new(k, "expected at least one value"));
                }
                Axis::Range { from, to, step }
                    if ![from.0, to.0, step.0].iter().all(|v| v.is_finite()) =>
                {
                    return Err(FieldError::new(
                        k,
                        format!(
                            "expected finite `from`, `to` and `step`, got from = {}, to = {}, step = {}",
                            from.0, to.0, step.0
                        ),
                    ));
                }
                Axis::Range { from, to, step } => {
                    let n = (to.0 - from.0) / step.0;
                    if !(0.0..1e6).contains(&n) {
                        return Err(FieldError::new(
                            k,
                            format!(
                                "expected a step that goes from {} to {} in fewer than a million points, got {}",
                                from.0, to.0, step.0
                            ),
                        ));
                    }
                }
                Axis::Values(_) => {}
            }
        }
        if self.seeds == Some(0) {
            return Err(FieldError::new("seeds", "expected at least 1, got 0"));
        }
        let points: f64 = self.grid.values().map(|a| a.count() as f64).product();
        let runs = points * self.seeds.unwrap_or(1) as f64;
        if runs > super::limits::MAX_SWEEP_RUNS {
            let key = if self.seeds.is_some() {
                "seeds"
            } else {
                "grid"
            };
            return Err(FieldError::new(
                key,
                format!(
                    "expected at most {:e} runs in the sweep, got {runs:e}",
                    super::limits::MAX_SWEEP_RUNS
                ),
            ));
        }
        let d = &self.draw;
        for (k, range) in [("release_lag", d.release_lag), ("engage_lag", d.engage_lag)] {
            if let Some([lo, hi]) = range
                && !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo <= hi)
            {
                return Err(FieldError::new(
                    format!("draw.{k}"),
                    format!("expected [lo, hi] with 0 <= lo <= hi, got [{lo}, {hi}]"),
                ));
            }
        }
        for (k, v) in [
            ("inertia_sigma", d.inertia_sigma),
            ("friction_sigma", d.friction_sigma),
        ] {
            if !(v.is_finite() && (0.0..0.3).contains(&v)) {
                return Err(FieldError::new(
                    format!("draw.{k}"),
                    format!("expected a relative deviation in [0, 0.3), got {v}"),
                ));
            }
        }
        Ok(())
    }
}
