//! Joint sensors as the hardware has them: optional seeded noise, an optional first-order
//! low-pass (Hong's 10 Hz potentiometer filter), encoder quantization, and velocities by
//! backward difference.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::f64::consts::TAU;
use underarm_control::filter::lowpass_gain;
use underarm_control::{ArmState, Measurement};

/// Joint sensors: encoder resolution (0 = ideal), count phase, low-pass filter, noise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorSpec {
    pub counts_per_rev: [u64; 2],
    /// Where, within one count, the encoder's edges fall (0.5: rounds to the nearest count).
    pub count_phase: [f64; 2],
    /// First-order low-pass cut-off, Hz (0 = none).
    pub lowpass_hz: f64,
    /// Gaussian noise standard deviation on each angle, rad.
    pub noise: [f64; 2],
    /// Which side of the gear the joint-1 encoder reads.
    pub phi_encoder: PhiEncoder,
}

/// Where the joint-1 encoder sits: on link 1 (the output, behind the gear) or on the motor
/// (its counts referred to the output through the gear ratio).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PhiEncoder {
    #[default]
    Link,
    Motor,
}

pub struct Sensors {
    spec: SensorSpec,
    period: f64,
    /// Low-pass coefficient per period: `y += a (x - y)`, `a = 1 - exp(-2 pi fc T)`.
    lowpass: Option<f64>,
    filtered: Option<[f64; 2]>,
    previous: Option<[f64; 2]>,
    rng: ChaCha8Rng,
}

impl Sensors {
    pub fn new(spec: SensorSpec, period: f64, seed: u64) -> Self {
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
    pub fn resolution(&self, i: usize) -> Option<f64> {
        (self.spec.counts_per_rev[i] > 0).then(|| TAU / self.spec.counts_per_rev[i] as f64)
    }

    /// The readings at the start of control period `step` (time `step` periods).
    pub fn measure(&mut self, step: usize, s: &ArmState) -> Measurement {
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

    fn spec(counts: u64) -> SensorSpec {
        SensorSpec {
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
