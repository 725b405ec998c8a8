//! The first-order low-pass of the angle sensors, sampled once per control period:
//! `y_k = y_k-1 + a (x_k - y_k-1)`. One definition, shared by the sensors that apply it and the
//! controllers that undo it.

use std::f64::consts::TAU;

/// The per-sample gain `a = 1 - exp(-2 pi fc dt)` of a first-order low-pass at `cutoff_hz`.
pub fn lowpass_gain(cutoff_hz: f64, dt: f64) -> f64 {
    1.0 - (-TAU * cutoff_hz * dt).exp()
}
