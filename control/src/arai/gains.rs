//! PID gains on `psi` from a closed-loop pole (Arai eq. 6).

use crate::model::ArmModel;

/// Gains of Arai eq. 5 / 8.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// `Kv`, on the rate error, N m s/rad.
    pub kv: f64,
    /// `Kp`, on the angle error, N m/rad.
    pub kp: f64,
    /// `Ki`, on the angle error's integral, N m/(rad s).
    pub ki: f64,
}

impl Gains {
    /// A triple root at `-pole` of `A s^3 + Kv s^2 + Kp s + Ki` (the derivative of Arai eq. 6):
    /// `Kv = 3 p A, Kp = 3 p^2 A, Ki = p^3 A` (negative where `A` is).
    pub fn triple_pole(a: f64, pole: f64) -> Self {
        Gains {
            kv: 3.0 * pole * a,
            kp: 3.0 * pole * pole * a,
            ki: pole.powi(3) * a,
        }
    }
}

/// How the gains follow the arm's configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GainSchedule {
    /// Recomputed each period from `A(psi)` at the measured `psi`, which keeps the poles put.
    Scheduled {
        /// The triple pole, rad/s.
        pole: f64,
    },
    /// Fixed gains (for example set from `A` at the start).
    Fixed(Gains),
}

impl GainSchedule {
    /// Fixed gains for a triple pole, taken at `psi`.
    pub fn fixed_at(model: &ArmModel, psi: f64, pole: f64) -> Self {
        GainSchedule::Fixed(Gains::triple_pole(model.a(psi), pole))
    }

    /// The gains at joint 2's angle `psi`.
    pub fn at(&self, model: &ArmModel, psi: f64) -> Gains {
        match *self {
            GainSchedule::Scheduled { pole } => Gains::triple_pole(model.a(psi), pole),
            GainSchedule::Fixed(g) => g,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gains_place_a_triple_root() {
        let (a, p) = (-0.205, 34.2);
        let g = Gains::triple_pole(a, p);
        let poly = |s: f64| a * s.powi(3) + g.kv * s * s + g.kp * s + g.ki;
        let d1 = |s: f64| 3.0 * a * s * s + 2.0 * g.kv * s + g.kp;
        let d2 = |s: f64| 6.0 * a * s + 2.0 * g.kv;
        for f in [poly(-p), d1(-p), d2(-p)] {
            assert!(f.abs() < 1e-9 * g.ki.abs(), "{f}");
        }
        assert!(g.kv < 0.0 && g.kp < 0.0 && g.ki < 0.0);
    }
}
