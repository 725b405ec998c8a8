//! Angles as the papers write them: `"pi/3"`, `"-2pi/3"`, `"60 deg"`, `"0.5 rad"`, or a number
//! (radians).

use serde::de::{self, Deserializer, Visitor};
use std::f64::consts::PI;
use std::fmt;

/// An angle in radians.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Angle(pub f64);

impl<'de> serde::Deserialize<'de> for Angle {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(AngleVisitor)
    }
}

struct AngleVisitor;

impl Visitor<'_> for AngleVisitor {
    type Value = Angle;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(r#"an angle: radians as a number, or a string like "pi/3", "60 deg""#)
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Angle, E> {
        Ok(Angle(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Angle, E> {
        Ok(Angle(v as f64))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Angle, E> {
        parse(v).map(Angle).ok_or_else(|| {
            E::custom(format!(
                r#"cannot read `{}` as an angle: expected radians, "pi/3", "-2pi/3", "3*pi/4", "60 deg" or "0.5 rad""#,
                crate::limits::shown(v)
            ))
        })
    }
}

/// Parses `[-][a][*]pi[/b]`, `x deg`, `x rad` or `x`.
pub(crate) fn parse(text: &str) -> Option<f64> {
    let s: String = text.chars().filter(|c| !c.is_whitespace()).collect();
    if let Some(deg) = s.strip_suffix("deg").or_else(|| s.strip_suffix('°')) {
        return number(deg).map(f64::to_radians);
    }
    if let Some(rad) = s.strip_suffix("rad") {
        return number(rad);
    }
    let Some(at) = s.find("pi") else {
        return number(&s);
    };
    let (coef, rest) = (&s[..at], &s[at + 2..]);
    let coef = coef.strip_suffix('*').unwrap_or(coef);
    let a = match coef {
        "" | "+" => 1.0,
        "-" => -1.0,
        c => number(c)?,
    };
    let b = match rest {
        "" => 1.0,
        r => number(r.strip_prefix('/')?)?,
    };
    (b != 0.0).then_some(a * PI / b)
}

fn number(s: &str) -> Option<f64> {
    s.parse::<f64>().ok().filter(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_papers_notations() {
        let close = |t: &str, v: f64| assert!((parse(t).unwrap() - v).abs() < 1e-15, "{t}");
        close("pi/3", PI / 3.0);
        close("-pi/4", -PI / 4.0);
        close("2pi/3", 2.0 * PI / 3.0);
        close("3*pi/4", 0.75 * PI);
        close("pi", PI);
        close("60 deg", PI / 3.0);
        close("0.5 rad", 0.5);
        close("0.25", 0.25);
        for bad in ["pie", "pi/0", "deg", "1/3", "pi/x", ""] {
            assert!(parse(bad).is_none(), "{bad}");
        }
    }
}
