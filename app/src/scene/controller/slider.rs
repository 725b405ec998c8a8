//! What the window offers for a kind's `[controller]` settings: a slider typed by its
//! [`Quantity`] (unit, scale, range), or a combo box of the words a setting takes. A kind says
//! so through [`ControllerSettings::slider`](super::ControllerSettings::slider) and
//! [`ControllerSettings::choices`](super::ControllerSettings::choices).

use std::f64::consts::PI;

/// What a number is: its unit and its slider's scale and range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// A joint angle or target, rad: a slider over a full turn about zero.
    Angle,
    /// An amplitude, step or noise of an angle, rad: from zero up.
    AngleSize,
    /// rad/s (`omega*`).
    Frequency,
    /// Hz.
    FrequencyHz,
    /// A feedback gain or pole: a logarithmic slider over two decades.
    Gain,
    /// m.
    Length,
    /// kg.
    Mass,
    /// kg m².
    Inertia,
    /// N m s/rad.
    Viscous,
    /// N m.
    Torque,
    /// N m/rad.
    Stiffness,
    /// s.
    Time,
    /// m/s² (`gravity`): from zero to twice Earth's at least.
    Acceleration,
    /// A plain number, no unit.
    Number,
}

impl Quantity {
    /// The quantity a key's last part names (`omega*` a frequency, `mass` a mass, ...;
    /// default: [`Quantity::Number`]).
    pub fn of(key: &str) -> Quantity {
        let k = key.rsplit('.').next().unwrap_or(key);
        match k {
            "phi" | "psi" | "setpoint" | "phi_end" | "psi_end" | "down" => Quantity::Angle,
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
            "gravity" => Quantity::Acceleration,
            _ if k.ends_with("_lag") => Quantity::Time,
            _ => Quantity::Number,
        }
    }

    /// The unit shown beside the slider (`""` for none).
    pub fn unit(self) -> &'static str {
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
            Quantity::Acceleration => "m/s²",
        }
    }

    /// Whether the slider is logarithmic (a gain's).
    pub fn logarithmic(self) -> bool {
        self == Quantity::Gain
    }

    /// The slider's range for a setting now at `value`.
    pub fn range(self, value: f64) -> (f64, f64) {
        match self {
            Quantity::Angle => {
                let r = PI.max(1.5 * value.abs());
                (-r, r)
            }
            Quantity::Gain if value > 0.0 => (value / 10.0, value * 10.0),
            Quantity::Acceleration => (0.0, 20.0f64.max(2.0 * value)),
            _ if value > 0.0 => (0.0, 2.0 * value),
            _ if value < 0.0 => (2.0 * value, 0.0),
            _ => (0.0, 1.0),
        }
    }
}

/// How the window offers one number of a kind's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slider {
    /// Its unit and scale.
    pub quantity: Quantity,
    /// The slider's range; default: the quantity's about the setting's value
    /// ([`Quantity::range`]).
    pub range: Option<(f64, f64)>,
}

impl Slider {
    /// A slider of `quantity` over its default range.
    pub fn new(quantity: Quantity) -> Slider {
        Slider {
            quantity,
            range: None,
        }
    }

    /// The same slider over `[min, max]`.
    pub fn within(self, min: f64, max: f64) -> Slider {
        Slider {
            range: Some((min, max)),
            ..self
        }
    }

    /// The range for a setting now at `value`.
    pub fn range_at(&self, value: f64) -> (f64, f64) {
        self.range.unwrap_or_else(|| self.quantity.range(value))
    }
}
