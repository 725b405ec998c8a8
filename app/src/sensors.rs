//! Joint sensors as the hardware has them: optional seeded noise, an optional first-order
//! low-pass (Hong's 10 Hz potentiometer filter), encoder quantization, and velocities by
//! backward difference.

use crate::limits::{self, FieldError, at_most, finite, within};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::TAU;
use underarm_control::filter::lowpass_gain;
use underarm_control::{ArmState, Measurement};

/// The `[sensors]` table: encoder resolution (0 = ideal), count phase, low-pass filter, noise;
/// `[phi, psi]` pairs of the `phi_*` and `psi_*` keys.
#[derive(serde::Deserialize, Clone, Copy, Debug, PartialEq)]
#[serde(from = "Table")]
pub struct Settings {
    /// Counts per revolution; default: `[200_000, 24_000]` (Arai's encoders).
    pub counts_per_rev: [u64; 2],
    /// Where, within one count, the encoder's edges fall (0.5: rounds to the nearest count);
    /// default: `[0.5, 0.5]`.
    pub count_phase: [f64; 2],
    /// First-order low-pass cut-off, Hz (0 = none); default: 0.
    pub lowpass_hz: f64,
    /// Gaussian noise standard deviation on each angle, rad; default: `[0, 0]`.
    pub noise: [f64; 2],
    /// Which side of the gear the joint-1 encoder reads; default: link.
    pub phi_encoder: PhiEncoder,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            counts_per_rev: [200_000, 24_000],
            count_phase: [0.5; 2],
            lowpass_hz: 0.0,
            noise: [0.0; 2],
            phi_encoder: PhiEncoder::Link,
        }
    }
}

/// The joints' key prefixes, in the order of the pairs.
const JOINTS: [&str; 2] = ["phi", "psi"];

impl Settings {
    /// Joint `joint`'s encoder count, rad (0: `phi`, 1: `psi`): the default encoder's where the
    /// scene's is ideal.
    pub fn count_or_default(&self, joint: usize) -> f64 {
        let counts = match self.counts_per_rev[joint] {
            0 => Settings::default().counts_per_rev[joint],
            n => n,
        };
        TAU / counts as f64
    }

    /// Checks the values for a run sampled every `control_period` s.
    pub(crate) fn check(&self, control_period: f64) -> Result<(), FieldError> {
        for (j, n) in JOINTS.iter().zip(self.counts_per_rev) {
            if n > limits::MAX_COUNTS {
                return Err(FieldError::new(
                    format!("sensors.{j}_counts_per_rev"),
                    format!(
                        "expected at most {} counts per revolution, got {n}",
                        limits::MAX_COUNTS
                    ),
                ));
            }
        }
        for (j, v) in JOINTS.iter().zip(self.count_phase) {
            let key = format!("sensors.{j}_count_phase");
            if !(0.0..1.0).contains(&finite(&key, v)?) {
                return Err(FieldError::new(
                    key,
                    format!("expected 0 <= phase < 1, got {v}"),
                ));
            }
        }
        within(
            "sensors.lowpass_hz",
            self.lowpass_hz,
            [0.0, 0.5 / control_period],
            " Hz (at most the Nyquist frequency 1 / (2 control_period))",
        )?;
        for (j, v) in JOINTS.iter().zip(self.noise) {
            at_most(&format!("sensors.{j}_noise"), v, limits::MAX_NOISE)?;
        }
        Ok(())
    }
}

/// `[sensors]` as written: every key optional.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Table {
    phi_counts_per_rev: Option<u64>,
    psi_counts_per_rev: Option<u64>,
    phi_count_phase: Option<f64>,
    psi_count_phase: Option<f64>,
    lowpass_hz: Option<f64>,
    phi_noise: Option<f64>,
    psi_noise: Option<f64>,
    phi_encoder: Option<PhiEncoder>,
}

/// A pair from its two keys, each left out taking its default.
fn pair<T: Copy>(a: Option<T>, b: Option<T>, d: [T; 2]) -> [T; 2] {
    [a.unwrap_or(d[0]), b.unwrap_or(d[1])]
}

impl From<Table> for Settings {
    fn from(t: Table) -> Self {
        let d = Settings::default();
        Settings {
            counts_per_rev: pair(t.phi_counts_per_rev, t.psi_counts_per_rev, d.counts_per_rev),
            count_phase: pair(t.phi_count_phase, t.psi_count_phase, d.count_phase),
            lowpass_hz: t.lowpass_hz.unwrap_or(d.lowpass_hz),
            noise: pair(t.phi_noise, t.psi_noise, d.noise),
            phi_encoder: t.phi_encoder.unwrap_or(d.phi_encoder),
        }
    }
}

/// Where the joint-1 encoder sits: on link 1 (the output, behind the gear) or on the motor
/// (its counts referred to the output through the gear ratio).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhiEncoder {
    /// On link 1 (default).
    #[default]
    Link,
    /// On the motor.
    Motor,
}

pub(crate) struct Sensors {
    spec: Settings,
    period: f64,
    /// Low-pass coefficient per period: `y += a (x - y)`, `a = 1 - exp(-2 pi fc T)`.
    lowpass: Option<f64>,
    filtered: Option<[f64; 2]>,
    previous: Option<[f64; 2]>,
    rng: ChaCha8Rng,
}

impl Sensors {
    pub(crate) fn new(spec: Settings, period: f64, seed: u64) -> Self {
        let lowpass = (spec.lowpass_hz > 0.0).then(|| lowpass_gain(spec.lowpass_hz, period));
        Sensors {
            spec,
            period,
            lowpass,
            filtered: None,
            previous: None,
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// Encoder resolution of joint `i`, rad per count (`None`: ideal).
    pub(crate) fn resolution(&self, i: usize) -> Option<f64> {
        (self.spec.counts_per_rev[i] > 0).then(|| TAU / self.spec.counts_per_rev[i] as f64)
    }

    /// The readings at the start of control period `step` (time `step` periods).
    pub(crate) fn measure(&mut self, step: usize, s: &ArmState) -> Measurement {
        let mut angles = [s.phi, s.psi];
        for (i, a) in angles.iter_mut().enumerate() {
            let std = self.spec.noise[i];
            if std > 0.0 {
                *a += Normal::new(0.0, std)
                    .expect("noise std is checked finite")
                    .sample(&mut self.rng);
            }
        }
        if let Some(a) = self.lowpass {
            let y = self.filtered.get_or_insert(angles);
            for i in 0..2 {
                y[i] += a * (angles[i] - y[i]);
            }
            angles = *y;
        }
        for (i, a) in angles.iter_mut().enumerate() {
            if let Some(res) = self.resolution(i) {
                *a = res * (*a / res + self.spec.count_phase[i]).floor();
            }
        }
        let prev = self.previous.replace(angles).unwrap_or(angles);
        Measurement {
            step,
            t: step as f64 * self.period,
            phi: angles[0],
            psi: angles[1],
            phi_dot: (angles[0] - prev[0]) / self.period,
            psi_dot: (angles[1] - prev[1]) / self.period,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(counts: u64) -> Settings {
        Settings {
            counts_per_rev: [counts, counts],
            count_phase: [0.5; 2],
            lowpass_hz: 0.0,
            noise: [0.0; 2],
            phi_encoder: Default::default(),
        }
    }

    #[test]
    fn encoders_round_to_the_nearest_count() {
        let mut s = Sensors::new(spec(24_000), 1e-3, 0);
        let res = TAU / 24_000.0;
        for k in 0..1000 {
            let psi = 0.3 + 1e-5 * k as f64;
            let m = s.measure(
                0,
                &ArmState {
                    psi,
                    ..Default::default()
                },
            );
            assert!((m.psi - psi).abs() <= res / 2.0 + 1e-15);
            assert!((m.psi / res - (m.psi / res).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn backward_difference_velocity() {
        let mut s = Sensors::new(spec(0), 1e-3, 0);
        s.measure(
            0,
            &ArmState {
                phi: 1.0,
                ..Default::default()
            },
        );
        let m = s.measure(
            1,
            &ArmState {
                phi: 1.002,
                ..Default::default()
            },
        );
        assert!((m.phi_dot - 2.0).abs() < 1e-9);
    }

    #[test]
    fn lowpass_settles_with_its_time_constant() {
        let mut spec = spec(0);
        spec.lowpass_hz = 10.0;
        let mut s = Sensors::new(spec, 1e-3, 0);
        s.measure(0, &ArmState::default());
        let tau_ms = (1000.0 / (TAU * 10.0)).round() as usize;
        let mut m = Measurement::default();
        for k in 1..=tau_ms {
            m = s.measure(
                k,
                &ArmState {
                    phi: 1.0,
                    ..Default::default()
                },
            );
        }
        // One time constant: 1 - 1/e of a unit step.
        assert!((m.phi - (1.0 - (-1.0f64).exp())).abs() < 0.02, "{}", m.phi);
    }
}
