//! The scene's settings the window offers, typed by their key: a slider with the unit and range
//! of its quantity (angle, frequency, gain, length, mass, ...), or a combo box for a setting
//! that is one of a few words.

use crate::scene::angle;
use std::f64::consts::PI;
use toml::{Table, Value};

/// What a number is, read from its key's last part.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Quantity {
    /// A joint angle or target, rad: a slider over a full turn about zero.
    Angle,
    /// An amplitude, step or noise of an angle, rad: from zero up.
    AngleSize,
    /// rad/s (`omega*`), or Hz (`*_hz`).
    Frequency,
    FrequencyHz,
    /// A feedback gain or pole: a logarithmic slider over two decades.
    Gain,
    Length,
    Mass,
    Inertia,
    /// N m s/rad.
    Viscous,
    /// N m.
    Torque,
    /// N m/rad.
    Stiffness,
    Time,
    Number,
}

impl Quantity {
    pub(crate) fn of(key: &str) -> Quantity {
        let k = key.rsplit('.').next().unwrap_or(key);
        match k {
            "phi" | "psi" | "setpoint" | "phi_end" | "psi_end" => Quantity::Angle,
            _ if k.starts_with("alpha") || k == "delta" || k.ends_with("_noise") => {
                Quantity::AngleSize
            }
            "psi_step" | "phi_step" => Quantity::AngleSize,
            _ if k.starts_with("omega") => Quantity::Frequency,
            _ if k.ends_with("_hz") => Quantity::FrequencyHz,
            "kp" | "kd" | "ki" | "pole" | "gain" => Quantity::Gain,
            "length" | "com" => Quantity::Length,
            "mass" => Quantity::Mass,
            "inertia" | "rotor_inertia" => Quantity::Inertia,
            "viscous" | "damping" => Quantity::Viscous,
            "coulomb" | "holding_torque" | "torque_limit" | "tau_max" | "torque_bound"
            | "amplitude" => Quantity::Torque,
            "stiffness" => Quantity::Stiffness,
            "duration" | "control_period" | "t_start" => Quantity::Time,
            _ if k.ends_with("_lag") => Quantity::Time,
            _ => Quantity::Number,
        }
    }

    pub(crate) fn unit(self) -> &'static str {
        match self {
            Quantity::Angle | Quantity::AngleSize => "rad",
            Quantity::Frequency => "rad/s",
            Quantity::FrequencyHz => "Hz",
            Quantity::Gain | Quantity::Number => "",
            Quantity::Length => "m",
            Quantity::Mass => "kg",
            Quantity::Inertia => "kg m²",
            Quantity::Viscous => "N m s/rad",
            Quantity::Torque => "N m",
            Quantity::Stiffness => "N m/rad",
            Quantity::Time => "s",
        }
    }

    pub(crate) fn logarithmic(self) -> bool {
        self == Quantity::Gain
    }

    /// The slider's range for a setting now at `value`.
    pub(crate) fn range(self, value: f64) -> (f64, f64) {
        match self {
            Quantity::Angle => {
                let r = PI.max(1.5 * value.abs());
                (-r, r)
            }
            Quantity::Gain if value > 0.0 => (value / 10.0, value * 10.0),
            _ if value > 0.0 => (0.0, 2.0 * value),
            _ if value < 0.0 => (2.0 * value, 0.0),
            _ => (0.0, 1.0),
        }
    }
}

/// A number of the scene offered as a slider.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Param {
    /// Dotted key, for example `controller.target.psi` or `arm.joint1.viscous`.
    pub(crate) key: String,
    pub(crate) value: f64,
    pub(crate) min: f64,
    pub(crate) max: f64,
    pub(crate) quantity: Quantity,
}

impl Param {
    pub(crate) fn new(key: &str, value: f64) -> Param {
        let quantity = Quantity::of(key);
        let (min, max) = quantity.range(value);
        Param {
            key: key.into(),
            value,
            min,
            max,
            quantity,
        }
    }
}

/// A setting that is one of a few words, offered as a combo box.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Choice {
    pub(crate) key: String,
    pub(crate) value: String,
    pub(crate) options: &'static [&'static str],
}

/// The settings that take one of a few words, and their words (as the scene loader spells
/// them).
pub(crate) const CHOICES: &[(&str, &[&str])] = &[
    ("controller.law", &["5", "8", "observer"]),
    ("controller.gains", &["scheduled", "fixed"]),
    ("controller.model", &["plant", "arai_table1"]),
    ("controller.plan", &["paper", "min_time"]),
    ("controller.compensation", &["none", "eq34", "eq40"]),
    ("controller.feedback", &["none", "per_period"]),
    ("arm.joint2.mode", &["free", "passive"]),
    ("plant.engine", &["rapier", "analytic"]),
    ("brake.initially", &["released", "holding"]),
];

pub(crate) fn choices_of(key: &str) -> Option<&'static [&'static str]> {
    CHOICES.iter().find(|(k, _)| *k == key).map(|(_, o)| *o)
}

/// Every number (or number written as text, such as `"6pi"` or `"60 deg"`) under `t` as a
/// slider, and every word setting of [`CHOICES`] as a choice.
pub(crate) fn collect(t: &Table, prefix: &str, params: &mut Vec<Param>, choices: &mut Vec<Choice>) {
    for (k, v) in t {
        let key = format!("{prefix}.{k}");
        if let (Some(options), Value::String(s)) = (choices_of(&key), v) {
            choices.push(Choice {
                key,
                value: s.clone(),
                options,
            });
            continue;
        }
        let value = match v {
            Value::Table(inner) => {
                collect(inner, &key, params, choices);
                continue;
            }
            Value::Float(x) => *x,
            Value::Integer(i) => *i as f64,
            Value::String(s) => match angle::parse(s) {
                Some(x) => x,
                None => continue,
            },
            _ => continue,
        };
        params.push(Param::new(&key, value));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;

    #[test]
    fn a_frequency_written_as_text_is_a_frequency() {
        let t: Table = toml::from_str("omega1 = \"6pi\"\nlaw = \"8\"\nkp = 400.0\n").unwrap();
        let (mut p, mut c) = (Vec::new(), Vec::new());
        collect(&t, "controller", &mut p, &mut c);
        let omega = p.iter().find(|p| p.key == "controller.omega1").unwrap();
        assert_eq!(omega.quantity, Quantity::Frequency);
        assert!((omega.value - 6.0 * PI).abs() < 1e-12);
        assert!(omega.min <= omega.value && omega.value <= omega.max);
        assert_eq!(omega.quantity.unit(), "rad/s");
        // The categorical law is a choice, not a slider.
        assert!(p.iter().all(|p| p.key != "controller.law"));
        assert_eq!(c[0].key, "controller.law");
        assert_eq!(c[0].value, "8");
        let kp = p.iter().find(|p| p.key == "controller.kp").unwrap();
        assert!(kp.quantity.logarithmic());
        assert_eq!((kp.min, kp.max), (40.0, 4000.0));
    }

    #[test]
    fn quantities_by_key() {
        for (key, q) in [
            ("controller.target.psi", Quantity::Angle),
            ("controller.alpha_max", Quantity::AngleSize),
            ("controller.omega2", Quantity::Frequency),
            ("sensors.lowpass_hz", Quantity::FrequencyHz),
            ("arm.link2.length", Quantity::Length),
            ("arm.link2.com", Quantity::Length),
            ("arm.link1.mass", Quantity::Mass),
            ("arm.link1.inertia", Quantity::Inertia),
            ("arm.joint1.viscous", Quantity::Viscous),
            ("arm.joint2.coulomb", Quantity::Torque),
            ("brake.engage_lag", Quantity::Time),
            ("plant.substeps", Quantity::Number),
        ] {
            assert_eq!(Quantity::of(key), q, "{key}");
        }
    }

    /// Every word a combo box offers is one the scene loader takes, set on a scene that has
    /// the key.
    #[test]
    fn every_choice_loads() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes");
        let hong = Scene::load(&root.join("hong/passive_20_30.toml")).unwrap();
        // An Arai PTP move that leaves its plan's bound to the defaults.
        let arai = Scene::parse(
            "ptp.toml",
            "name = \"ptp\"\nduration = 2.0\n[brake]\ninitially = \"holding\"\n[controller]\n\
             kind = \"arai_ptp\"\ntarget = { phi = \"pi/2\", psi = \"pi/3\" }\n",
            std::path::Path::new("."),
        )
        .unwrap();
        for (key, options) in CHOICES {
            let scene = match *key {
                "controller.compensation" | "controller.feedback" => &hong,
                _ => &arai,
            };
            for option in *options {
                let mut s = scene.clone();
                s.set(key, *option)
                    .unwrap_or_else(|e| panic!("{key} = {option} on {}: {e}", scene.name));
            }
        }
    }
}
