//! The scene's `[robustness]` table: which families, at which levels, how many runs.

use super::family::Family;
use crate::scene::{FieldError, Scene, SceneError, Section};
use serde::Deserialize;
use std::collections::BTreeMap;

/// Runs per level unless `[robustness] runs` or `--runs` says otherwise: the Hong scenes'
/// 15-20 s runs then finish within a minute on two cores (docs/robustness.md#speed).
pub(crate) const DEFAULT_RUNS: usize = 20;

/// `[robustness]`, every key optional.
#[derive(Deserialize, Clone, Debug, Default, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RobustnessSpec {
    /// Runs per level, each with its own seed (`seed`, `seed + 1`, ...).
    pub runs: Option<usize>,
    /// The families run, in this order (default: those that apply of [`Family::DFKI`] for the
    /// kinds scored as dfki's, of [`Family::PAPERS`] for the others).
    pub families: Option<Vec<Family>>,
    /// Levels per family, replacing its defaults.
    #[serde(default)]
    pub levels: BTreeMap<Family, Vec<f64>>,
    /// The band of the reference criterion (kinds without a target of their own), rad.
    pub band: Option<Band>,
}

/// A band on the final joint errors, rad.
#[derive(Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Band {
    pub(crate) phi: f64,
    pub(crate) psi: f64,
}

/// The benchmark a scene asks for, resolved: families and their levels, in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Runs per level.
    pub runs: usize,
    /// The families and their levels, in order.
    pub families: Vec<(Family, Vec<f64>)>,
    /// Families left out because they do not apply to the scene, with why.
    pub skipped: Vec<(Family, &'static str)>,
    /// The band on the final errors, if the scene gives one.
    pub band: Option<Band>,
}

impl RobustnessSpec {
    /// The scene's `[robustness]` table (every key at its default where the scene has none).
    pub fn of(scene: &Scene) -> Result<RobustnessSpec, SceneError> {
        Ok(scene.section()?.unwrap_or_default())
    }

    /// The families and levels to run on `scene` (those that apply), `runs` overriding the
    /// table's run count.
    pub(crate) fn plan(&self, scene: &Scene, runs: Option<usize>) -> Plan {
        let mut families = Vec::new();
        let mut skipped = Vec::new();
        for &family in self.families.as_deref().unwrap_or(Family::defaults(scene)) {
            if let Some(why) = family.inapplicable(scene) {
                skipped.push((family, why));
                continue;
            }
            let levels = self
                .levels
                .get(&family)
                .cloned()
                .unwrap_or_else(|| family.default_levels());
            families.push((family, levels));
        }
        Plan {
            runs: runs.or(self.runs).unwrap_or(DEFAULT_RUNS),
            families,
            skipped,
            band: self.band,
        }
    }
}

/// `[robustness]`, read by the loader through the registry ([`crate::scene::Registry::section`]).
impl Section for RobustnessSpec {
    const NAME: &'static str = "robustness";
    const EXPECTED: &'static str = "[robustness] with `runs`, `families` or `levels`";

    fn check(&self) -> Result<(), FieldError> {
        if let Some(n) = self.runs {
            crate::limits::count("runs", n as u64, crate::limits::MAX_ROBUSTNESS_RUNS)?;
        }
        for (family, levels) in &self.levels {
            let key = format!("levels.{}", family.name());
            if levels.is_empty() {
                return Err(FieldError::new(key, "expected at least one level"));
            }
            for &level in levels {
                family
                    .check_level(level)
                    .map_err(|m| FieldError::new(key.clone(), m))?;
            }
        }
        if let Some(families) = &self.families {
            if families.is_empty() {
                return Err(FieldError::new("families", "expected at least one family"));
            }
            for (i, f) in families.iter().enumerate() {
                if families[..i].contains(f) {
                    return Err(FieldError::new(
                        "families",
                        format!("`{}` is listed twice", f.name()),
                    ));
                }
            }
        }
        if let Some(b) = self.band
            && !(b.phi > 0.0 && b.psi > 0.0 && b.phi.is_finite() && b.psi.is_finite())
        {
            return Err(FieldError::new(
                "band",
                format!(
                    "expected positive angles, got phi = {}, psi = {}",
                    b.phi, b.psi
                ),
            ));
        }
        Ok(())
    }

    /// A family named in `families` that does not apply to `scene` is an error.
    fn applies_to(&self, scene: &Scene) -> Result<(), FieldError> {
        for family in self.families.iter().flatten() {
            if let Some(why) = family.inapplicable(scene) {
                return Err(FieldError::new(
                    "robustness.families",
                    format!("`{}` does not apply: {why}", family.name()),
                ));
            }
        }
        Ok(())
    }
}
