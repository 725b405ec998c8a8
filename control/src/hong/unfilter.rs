//! Undoing a known first-order low-pass on the angle sensors (Hong's 10 Hz potentiometer
//! filter): `y_k = y_k-1 + a (x_k - y_k-1)` gives back `x_k = y_k-1 + (y_k - y_k-1) / a`.
//! Exact for noise-free readings; noise is amplified by `1/a`.

use crate::filter::lowpass_gain;
use crate::interface::Measurement;

#[derive(Clone, Debug, PartialEq)]
pub(super) struct Unfilter {
    a: f64,
    dt: f64,
    /// The last filtered and reconstructed angles.
    last: Option<([f64; 2], [f64; 2])>,
}

impl Unfilter {
    pub(super) fn new(cutoff_hz: f64, dt: f64) -> Self {
        Unfilter {
            a: lowpass_gain(cutoff_hz, dt),
            dt,
            last: None,
        }
    }

    /// The measurement the unfiltered sensors would have given (rates by backward difference).
    pub(super) fn apply(&mut self, m: &Measurement) -> Measurement {
        let y = [m.phi, m.psi];
        let (x, prev) = match self.last {
            // the filter starts at its first reading
            None => (y, y),
            Some((y0, x0)) => (std::array::from_fn(|i| y0[i] + (y[i] - y0[i]) / self.a), x0),
        };
        self.last = Some((y, x));
        Measurement {
            step: m.step,
            t: m.t,
            phi: x[0],
            psi: x[1],
            phi_dot: (x[0] - prev[0]) / self.dt,
            psi_dot: (x[1] - prev[1]) / self.dt,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn undoes_the_sensors_filter() {
        let (fc, dt) = (10.0, 1e-3);
        let a = lowpass_gain(fc, dt);
        let mut u = Unfilter::new(fc, dt);
        let truth = |k: usize| {
            [
                (k as f64 * 0.01).sin(),
                0.3 + 0.5 * (k as f64 * 0.037).cos(),
            ]
        };
        let mut y = truth(0);
        for k in 0..2000 {
            let x = truth(k);
            if k > 0 {
                y = std::array::from_fn(|i| y[i] + a * (x[i] - y[i]));
            }
            let m = u.apply(&Measurement {
                t: k as f64 * dt,
                phi: y[0],
                psi: y[1],
                ..Default::default()
            });
            assert!(
                (m.phi - x[0]).abs() < 1e-9 && (m.psi - x[1]).abs() < 1e-9,
                "{k}"
            );
        }
    }
}
