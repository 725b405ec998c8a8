//! The scene's settings the window offers: a slider with the unit and range of its quantity
//! (angle, frequency, gain, length, mass, ...), or a combo box for a setting that is one of a
//! few words. The controller's kind types its own keys ([`ControllerSettings::slider`],
//! [`ControllerSettings::choices`]); the components' keys are typed here.
//!
//! [`ControllerSettings::slider`]: crate::scene::ControllerSettings::slider
//! [`ControllerSettings::choices`]: crate::scene::ControllerSettings::choices

use crate::scene::ControllerSpec;
use crate::scene::angle;
use crate::scene::controller::{Quantity, Slider};
use toml::{Table, Value};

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
    /// A component's number, typed by its key's last part ([`Quantity::of`]).
    pub(crate) fn new(key: &str, value: f64) -> Param {
        Param::with(key, value, Slider::new(Quantity::of(key)))
    }

    /// A number offered as `slider` says.
    pub(crate) fn with(key: &str, value: f64, slider: Slider) -> Param {
        let (min, max) = slider.range_at(value);
        Param {
            key: key.into(),
            value,
            min,
            max,
            quantity: slider.quantity,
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

/// The components' settings that take one of a few words, and their words (as the scene loader
/// spells them).
pub(crate) const CHOICES: &[(&str, &[&str])] = &[
    ("arm.joint1.mode", &["motor", "free", "passive"]),
    ("arm.joint2.mode", &["free", "passive", "motor"]),
    ("plant.engine", &["rapier", "analytic"]),
    ("brake.initially", &["released", "holding"]),
];

pub(crate) fn choices_of(key: &str) -> Option<&'static [&'static str]> {
    CHOICES.iter().find(|(k, _)| *k == key).map(|(_, o)| *o)
}

/// Every number (or number written as text, such as `"6pi"` or `"60 deg"`) under `t` as a
/// slider, and every word setting of [`CHOICES`] or of `controller`'s kind as a choice.
pub(crate) fn collect(
    t: &Table,
    prefix: &str,
    controller: &ControllerSpec,
    params: &mut Vec<Param>,
    choices: &mut Vec<Choice>,
) {
    for (k, v) in t {
        let key = format!("{prefix}.{k}");
        let own = key.strip_prefix("controller.");
        let options = match own {
            Some(k) => controller.choices(k),
            None => choices_of(&key),
        };
        if let (Some(options), Value::String(s)) = (options, v) {
            choices.push(Choice {
                key,
                value: s.clone(),
                options,
            });
            continue;
        }
        let value = match v {
            Value::Table(inner) => {
                collect(inner, &key, controller, params, choices);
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
        params.push(match own {
            Some(k) => Param::with(&key, value, controller.slider(k)),
            None => Param::new(&key, value),
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Scene;
    use std::f64::consts::PI;

    /// An Arai PTP move that leaves its plan's bound to the defaults.
    fn arai() -> Scene {
        Scene::parse(
            "ptp.toml",
            "name = \"ptp\"\nduration = 2.0\n[brake]\ninitially = \"holding\"\n[controller]\n\
             kind = \"arai_ptp\"\ntarget = { phi = \"pi/2\", psi = \"pi/3\" }\n",
            std::path::Path::new("."),
        )
        .unwrap()
    }

    #[test]
    fn a_frequency_written_as_text_is_a_frequency() {
        let t: Table = toml::from_str("omega1 = \"6pi\"\nlaw = \"8\"\nkp = 400.0\n").unwrap();
        let (mut p, mut c) = (Vec::new(), Vec::new());
        collect(&t, "controller", &arai().controller, &mut p, &mut c);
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
            ("plant.gravity", Quantity::Acceleration),
            ("plant.down", Quantity::Angle),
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
        let arai = arai();
        // A joint's mode is taken where the other joint's suits it: joint 1 free on the
        // acrobot, joint 2 a motor there too.
        let acrobot = Scene::load(&root.join("acrobot/balance.toml")).unwrap();
        for (key, options) in CHOICES {
            for option in *options {
                let taken = [&arai, &acrobot]
                    .iter()
                    .any(|scene| (*scene).clone().set(key, *option).is_ok());
                assert!(taken, "{key} = {option}: refused on every scene");
            }
        }
        let mut offered: Vec<(&Scene, String, &[&str])> = Vec::new();
        for (scene, keys) in [
            (&arai, &["law", "gains", "model", "plan"][..]),
            (&hong, &["compensation", "feedback"][..]),
        ] {
            for key in keys {
                let options = scene.controller.choices(key).expect("a word setting");
                offered.push((scene, format!("controller.{key}"), options));
            }
        }
        for (scene, key, options) in offered {
            for option in options {
                let mut s = scene.clone();
                s.set(&key, *option)
                    .unwrap_or_else(|e| panic!("{key} = {option} on {}: {e}", scene.name));
            }
        }
    }

    /// A user's kind types its own keys: a torque its name does not say, a word setting.
    #[test]
    fn a_users_kind_types_its_keys() {
        use crate::scene::{ControllerSettings, Refusal, Registry};
        use underarm_control::Controller;

        #[derive(serde::Deserialize, Clone, Debug)]
        #[allow(dead_code)] // read by serde only: the window reads the scene's text
        struct Own {
            push: f64,
            style: String,
        }
        impl ControllerSettings for Own {
            fn build(&self, _: &Scene) -> Result<Box<dyn Controller>, Refusal> {
                unreachable!("not run")
            }
            fn slider(&self, key: &str) -> Slider {
                match key {
                    "push" => Slider::new(Quantity::Torque).within(0.0, 3.0),
                    _ => Slider::new(Quantity::Number),
                }
            }
            fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
                (key == "style").then_some(&["soft", "hard"][..])
            }
        }
        let mut kinds = Registry::builtin();
        kinds.register::<Own>("own");
        let text = "name = \"own\"\nduration = 1.0\n[controller]\nkind = \"own\"\npush = 1.0\n\
                    style = \"soft\"\n";
        let scene = Scene::parse_with("own.toml", text, std::path::Path::new("."), &kinds).unwrap();
        let t: Table = toml::from_str("push = 1.0\nstyle = \"soft\"\n").unwrap();
        let (mut p, mut c) = (Vec::new(), Vec::new());
        collect(&t, "controller", &scene.controller, &mut p, &mut c);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].quantity, Quantity::Torque);
        assert_eq!((p[0].min, p[0].max), (0.0, 3.0));
        assert_eq!(c[0].key, "controller.style");
        assert_eq!(c[0].options, &["soft", "hard"]);
    }
}
