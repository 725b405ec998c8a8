//! `[controller.model]`: the arm the Hong controllers' model is built from, where it differs
//! from the plant's (an open-loop method meets model error).

use crate::scene::{FieldError, Scene, non_negative, positive};
use serde::Deserialize;
use underarm_control::{ArmModel, Friction, Link};

/// `[controller.model]`: overrides of the plant's arm for the controller's model (default: none).
#[derive(Deserialize, Clone, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct ModelSpec {
    /// `[controller.model.link1]` overrides.
    #[serde(default)]
    pub link1: LinkOverride,
    /// `[controller.model.link2]` overrides.
    #[serde(default)]
    pub link2: LinkOverride,
    /// `[controller.model.joint1]` friction overrides.
    #[serde(default)]
    pub joint1: FrictionOverride,
    /// `[controller.model.joint2]` friction overrides.
    #[serde(default)]
    pub joint2: FrictionOverride,
}

/// A link's parameters for the model; each absent one is the plant's.
#[derive(Deserialize, Clone, Copy, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct LinkOverride {
    /// Length, joint to joint, m (positive).
    pub length: Option<f64>,
    /// Mass, kg (positive).
    pub mass: Option<f64>,
    /// Centre of mass from the proximal joint, m.
    pub com: Option<f64>,
    /// Inertia about the centre of mass, kg m^2 (not negative).
    pub inertia: Option<f64>,
}

/// A joint's friction for the model, `viscous * q' + coulomb * sgn(q')`; absent: the plant's.
#[derive(Deserialize, Clone, Copy, Debug, Default)]
#[serde(deny_unknown_fields)]
pub struct FrictionOverride {
    /// Viscous friction, N m s/rad (not negative).
    pub viscous: Option<f64>,
    /// Coulomb friction, N m (not negative).
    pub coulomb: Option<f64>,
}

impl ModelSpec {
    pub(crate) fn check(&self) -> Result<(), FieldError> {
        for (name, l) in [("link1", &self.link1), ("link2", &self.link2)] {
            let key = |k: &str| format!("model.{name}.{k}");
            for (k, v) in [("length", l.length), ("mass", l.mass)] {
                v.map(|v| positive(&key(k), v)).transpose()?;
            }
            l.inertia
                .map(|v| non_negative(&key("inertia"), v))
                .transpose()?;
            l.com
                .map(|v| crate::scene::finite(&key("com"), v))
                .transpose()?;
        }
        for (name, f) in [("joint1", &self.joint1), ("joint2", &self.joint2)] {
            for (k, v) in [("viscous", f.viscous), ("coulomb", f.coulomb)] {
                v.map(|v| non_negative(&format!("model.{name}.{k}"), v))
                    .transpose()?;
            }
        }
        Ok(())
    }

    /// The plant's arm with these overrides.
    pub(crate) fn model(&self, scene: &Scene) -> ArmModel {
        let mut arm = scene.arm;
        let link = |l: &mut Link, o: &LinkOverride| {
            l.length = o.length.unwrap_or(l.length);
            l.mass = o.mass.unwrap_or(l.mass);
            l.com = o.com.unwrap_or(l.com);
            l.inertia = o.inertia.unwrap_or(l.inertia);
        };
        let friction = |f: &mut Friction, o: &FrictionOverride| {
            f.viscous = o.viscous.unwrap_or(f.viscous);
            f.coulomb = o.coulomb.unwrap_or(f.coulomb);
        };
        link(&mut arm.link1, &self.link1);
        link(&mut arm.link2, &self.link2);
        friction(&mut arm.joint1, &self.joint1);
        friction(&mut arm.joint2, &self.joint2);
        arm.model()
    }
}

/// A vibration frequency (`omega`, rad/s) at the control period `dt`: positive, and with a
/// period of at most [`MAX_PERIOD_STEPS`](underarm_control::hong::MAX_PERIOD_STEPS) control
/// periods (each plan simulates whole periods: near zero one would never finish).
pub(super) fn vibration_frequency(key: &str, omega: f64, dt: f64) -> Result<f64, FieldError> {
    let steps = underarm_control::hong::MAX_PERIOD_STEPS;
    let min = std::f64::consts::TAU / (steps as f64 * dt);
    if positive(key, omega)? < min {
        return Err(FieldError::new(
            key,
            format!(
                "expected at least {min:.4} rad/s (a vibration period of at most {steps} \
                 control periods), got {}",
                omega
            ),
        ));
    }
    Ok(omega)
}
