//! The `[sweep]` table: what `underarm sweep` varies over a scene (see [`crate::sweep`], which
//! runs it).

use super::error::FieldError;
use serde::Deserialize;
use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use std::collections::BTreeMap;
use std::fmt;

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

/// One value of a grid key, as the scene file gives it to the key: the key's own type decides
/// whether it fits (a word for a number key is refused where the point's scene is read).
#[derive(Clone, Debug, PartialEq)]
pub enum GridValue {
    /// An integer (`2`): a count, or a number where the key is a float.
    Integer(i64),
    /// A float (`0.5`), or an angle written in a string (`"pi/4"`, `"60 deg"`, `"0.5 rad"`) read
    /// as radians.
    Float(f64),
    /// `true` or `false`.
    Bool(bool),
    /// Any other string (`"per_period"`, `"8"`), given to the key as it is.
    Word(String),
}

impl GridValue {
    /// The value as a number, for an integer or a float.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            GridValue::Integer(i) => Some(i as f64),
            GridValue::Float(f) => Some(f),
            GridValue::Bool(_) | GridValue::Word(_) => None,
        }
    }

    /// The TOML value the point's scene is given.
    pub fn to_toml(&self) -> toml::Value {
        match self {
            GridValue::Integer(i) => toml::Value::Integer(*i),
            GridValue::Float(f) => toml::Value::Float(*f),
            GridValue::Bool(b) => toml::Value::Boolean(*b),
            GridValue::Word(w) => toml::Value::String(w.clone()),
        }
    }

    /// The grid value a TOML value is (None for arrays, tables and dates).
    pub fn from_toml(v: &toml::Value) -> Option<GridValue> {
        Some(match v {
            toml::Value::Integer(i) => GridValue::Integer(*i),
            toml::Value::Float(f) => GridValue::Float(*f),
            toml::Value::Boolean(b) => GridValue::Bool(*b),
            toml::Value::String(s) => GridValue::Word(s.clone()),
            _ => return None,
        })
    }
}

impl fmt::Display for GridValue {
    /// A number as Rust writes it, a boolean as `true`/`false`, a word in quotes (clipped).
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        match self {
            GridValue::Integer(i) => write!(f, "{i}"),
            GridValue::Float(x) => write!(f, "{x}"),
            GridValue::Bool(b) => write!(f, "{b}"),
            GridValue::Word(w) => write!(f, "\"{}\"", crate::limits::shown(w)),
        }
    }
}

/// A string is an angle where it reads as one and is not a bare number (`"8"` stays a word).
fn angle_in(s: &str) -> Option<f64> {
    if s.trim().parse::<f64>().is_ok() {
        return None;
    }
    super::angle::parse(s)
}

impl<'de> Deserialize<'de> for GridValue {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(GridValueVisitor)
    }
}

struct GridValueVisitor;

impl Visitor<'_> for GridValueVisitor {
    type Value = GridValue;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(r#"a number, a boolean, a word or an angle like "pi/4""#)
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<GridValue, E> {
        Ok(GridValue::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<GridValue, E> {
        Ok(GridValue::Integer(v))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<GridValue, E> {
        i64::try_from(v)
            .map(GridValue::Integer)
            .map_err(|_| E::custom(format!("expected an integer up to {}, got {v}", i64::MAX)))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<GridValue, E> {
        Ok(GridValue::Float(v))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<GridValue, E> {
        Ok(angle_in(v).map_or_else(|| GridValue::Word(v.to_string()), GridValue::Float))
    }
}

/// The values of one grid key: a list, or `{ from, to, step }` (both ends included).
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// A list of values, each as its key takes it (`[1, 2]`, `[0.1, "pi/4"]`, `["none",
    /// "per_period"]`, `[true, false]`).
    Values(Vec<GridValue>),
    /// `{ from, to, step }`: `from` to `to` by `step`, both ends included; integers where all
    /// three are, else floats (angles read as radians).
    Range {
        /// The first value.
        from: GridValue,
        /// The last value.
        to: GridValue,
        /// The spacing between values.
        step: GridValue,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RangeSpec {
    from: GridValue,
    to: GridValue,
    step: GridValue,
}

impl<'de> Deserialize<'de> for Axis {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(AxisVisitor)
    }
}

struct AxisVisitor;

impl<'de> Visitor<'de> for AxisVisitor {
    type Value = Axis;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of values or `{ from, to, step }`")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Axis, A::Error> {
        let mut values = Vec::new();
        while let Some(v) = seq.next_element()? {
            values.push(v);
        }
        Ok(Axis::Values(values))
    }

    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Axis, A::Error> {
        let r = RangeSpec::deserialize(de::value::MapAccessDeserializer::new(map))?;
        Ok(Axis::Range {
            from: r.from,
            to: r.to,
            step: r.step,
        })
    }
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
    /// A range's `from`, `to` and `step` as numbers (None where one is a word or a boolean).
    fn bounds(&self) -> Option<[f64; 3]> {
        match self {
            Axis::Values(_) => None,
            Axis::Range { from, to, step } => Some([from.as_f64()?, to.as_f64()?, step.as_f64()?]),
        }
    }

    /// How many values the axis takes (checked by [`SweepSpec::check`] first for a range).
    pub(crate) fn count(&self) -> usize {
        match (self, self.bounds()) {
            (Axis::Values(v), _) => v.len(),
            (_, Some([from, to, step])) => ((to - from) / step).round() as usize + 1,
            (_, None) => 0,
        }
    }

    /// The values, in order.
    pub(crate) fn values(&self) -> Vec<GridValue> {
        match self {
            Axis::Values(v) => v.clone(),
            Axis::Range {
                from: GridValue::Integer(from),
                step: GridValue::Integer(step),
                to: GridValue::Integer(_),
            } => (0..self.count() as i64)
                .map(|i| GridValue::Integer(from.saturating_add(i.saturating_mul(*step))))
                .collect(),
            Axis::Range { .. } => {
                let Some([from, _, step]) = self.bounds() else {
                    return Vec::new();
                };
                (0..self.count())
                    .map(|i| GridValue::Float(from + i as f64 * step))
                    .collect()
            }
        }
    }
}

impl SweepSpec {
    pub(crate) fn check(&self) -> Result<(), FieldError> {
        for (key, axis) in &self.grid {
            let k = format!("grid.{key}");
            if let Axis::Values(v) = axis {
                if v.is_empty() {
                    return Err(FieldError::new(k, "expected at least one value"));
                }
                continue;
            }
            let Some([from, to, step]) = axis.bounds() else {
                return Err(FieldError::new(
                    k,
                    "expected numbers or angles (\"pi/12\") for `from`, `to` and `step` \
                     (a list sweeps words and booleans)",
                ));
            };
            if ![from, to, step].iter().all(|v| v.is_finite()) {
                return Err(FieldError::new(
                    k,
                    format!(
                        "expected finite `from`, `to` and `step`, got from = {from}, to = {to}, step = {step}"
                    ),
                ));
            }
            let n = (to - from) / step;
            if !(0.0..1e6).contains(&n) {
                return Err(FieldError::new(
                    k,
                    format!(
                        "expected a step that goes from {from} to {to} in fewer than a million points, got {step}"
                    ),
                ));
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

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(text: &str) -> Vec<GridValue> {
        let spec: SweepSpec = toml::from_str(&format!("grid = {{ k = {text} }}")).unwrap();
        spec.check().unwrap();
        spec.grid["k"].values()
    }

    #[test]
    fn each_value_keeps_its_type_and_an_angle_is_radians() {
        use GridValue::*;
        assert_eq!(grid("[1, 2]"), [Integer(1), Integer(2)]);
        assert_eq!(
            grid(r#"[0.5, "pi/2", "8", true, "per_period"]"#),
            [
                Float(0.5),
                Float(std::f64::consts::FRAC_PI_2),
                Word("8".into()),
                Bool(true),
                Word("per_period".into())
            ]
        );
        assert_eq!(
            grid("{ from = 1, to = 7, step = 3 }"),
            [Integer(1), Integer(4), Integer(7)]
        );
        assert_eq!(
            grid(r#"{ from = 0, to = "pi/2", step = "pi/4" }"#),
            [
                Float(0.0),
                Float(std::f64::consts::FRAC_PI_4),
                Float(std::f64::consts::FRAC_PI_2)
            ]
        );
        let words: SweepSpec =
            toml::from_str(r#"grid = { k = { from = "a", to = 1, step = 1 } }"#).unwrap();
        assert!(
            words
                .check()
                .unwrap_err()
                .message
                .contains("expected numbers")
        );
    }
}
