//! The vibration of joint 1 (Hong eq. 23-25): `theta1' = alpha sin(omega t)` about the set
//! point, in whole periods of whole control periods, so that amplitude and frequency change
//! only where `theta1 = theta1d` and `theta1' = 0`, and the vibration can stop there.

use std::f64::consts::TAU;

/// The most control periods a vibration period holds (10 s at 1 ms, where Hong's run 67 and
/// 333): every plan simulates whole periods, so a frequency near zero (issue 25: `omega2 =
/// 3e-9`, 2e12 steps a period) would never finish planning. Scenes are refused beyond it.
pub const MAX_PERIOD_STEPS: usize = 10_000;

/// The period as a whole number of control periods (4 to [`MAX_PERIOD_STEPS`]), and the
/// frequency that makes it exact.
pub(super) fn whole_period(omega: f64, dt: f64) -> (usize, f64) {
    let n = ((TAU / (omega * dt)).round() as usize).clamp(4, MAX_PERIOD_STEPS);
    (n, TAU / (n as f64 * dt))
}

/// Joint 1's reference under a zero-order hold: each control period holds the acceleration
/// that takes `theta1'` exactly from `alpha sin(omega t_k)` to `alpha sin(omega t_k+1)`, so the
/// rate is exact at every control instant and the angle returns to the set point after every
/// whole period (Hong eq. 24 up to the hold's `O(dt^2)`).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Vibration {
    pub alpha: f64,
    /// The frequency of a whole period (see [`whole_period`]), rad/s.
    pub omega: f64,
    /// Control periods per vibration period.
    pub n: usize,
    /// Control periods into the current vibration period.
    pub j: usize,
    dt: f64,
    /// `theta1 - theta1d` at this control instant and at the one before.
    offset: f64,
    previous_offset: f64,
}

impl Vibration {
    /// At rest (amplitude zero) until [`Vibration::set`].
    pub(super) fn new(dt: f64) -> Self {
        Vibration {
            alpha: 0.0,
            omega: 0.0,
            n: 1,
            j: 0,
            dt,
            offset: 0.0,
            previous_offset: 0.0,
        }
    }

    /// Sets amplitude and frequency; only at a period boundary.
    pub(super) fn set(&mut self, alpha: f64, omega: f64) {
        debug_assert_eq!(self.j, 0, "the vibration changes only at whole periods");
        let (n, omega) = whole_period(omega, self.dt);
        self.alpha = alpha;
        self.omega = omega;
        self.n = n;
    }

    pub(super) fn stop(&mut self) {
        debug_assert_eq!(self.j, 0, "the vibration stops only at whole periods");
        self.alpha = 0.0;
        // at rest from here: no backward difference either
        self.previous_offset = self.offset;
    }

    /// `omega t` of the current control instant, in [0, 2 pi).
    pub(super) fn phase(&self) -> f64 {
        TAU * self.j as f64 / self.n as f64
    }

    /// `theta1 - theta1d` now.
    pub(super) fn offset(&self) -> f64 {
        self.offset
    }

    /// `theta1'` of the reference now: `alpha sin(omega t)` (Hong eq. 23).
    pub(super) fn rate(&self) -> f64 {
        self.alpha * self.phase().sin()
    }

    /// The reference's backward difference, to compare with a backward-difference rate.
    pub(super) fn rate_backward(&self) -> f64 {
        (self.offset - self.previous_offset) / self.dt
    }

    /// The acceleration held over this control period, the hold's `alpha omega cos(omega t)`
    /// (Hong eq. 25).
    pub(super) fn acceleration(&self) -> f64 {
        let next = TAU * (self.j + 1) as f64 / self.n as f64;
        self.alpha * (next.sin() - self.phase().sin()) / self.dt
    }

    /// Moves to the next control instant; true when a whole period has just ended.
    pub(super) fn advance(&mut self) -> bool {
        let (rate, acc) = (self.rate(), self.acceleration());
        self.previous_offset = self.offset;
        self.offset += rate * self.dt + 0.5 * acc * self.dt * self.dt;
        self.j += 1;
        if self.j == self.n {
            self.j = 0;
            // exactly zero in exact arithmetic (the sums of a whole period cancel)
            self.offset = 0.0;
            return true;
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn the_reference_follows_hong_eq_24_and_returns_after_each_period() {
        let dt = 1e-3;
        let mut v = Vibration::new(dt);
        v.set(1.3, 6.0 * PI);
        assert_eq!(v.n, 333);
        let (mut theta, mut rate) = (0.0, 0.0);
        for k in 1..=3 * v.n {
            // integrate the held acceleration exactly
            let acc = v.acceleration();
            theta += rate * dt + 0.5 * acc * dt * dt;
            rate += acc * dt;
            let ended = v.advance();
            assert_eq!(ended, k % v.n == 0);
            assert!((rate - v.rate()).abs() < 1e-12);
            let t = (k % v.n) as f64 * dt;
            let eq24 = v.alpha / v.omega * (1.0 - (v.omega * t).cos());
            assert!((theta - eq24).abs() < 1e-5, "{theta} vs {eq24}");
            if ended {
                assert!(theta.abs() < 1e-12 && rate.abs() < 1e-12);
            }
        }
    }

    #[test]
    fn after_a_stop_the_reference_is_at_rest() {
        let mut v = Vibration::new(1e-3);
        v.set(0.8, 30.0 * PI);
        while !v.advance() {}
        v.stop();
        let r = (v.offset(), v.rate(), v.acceleration(), v.rate_backward());
        assert_eq!(r, (0.0, 0.0, 0.0, 0.0));
    }

    #[test]
    fn whole_periods_round_the_frequency() {
        let (n, w) = whole_period(30.0 * PI, 1e-3);
        assert_eq!(n, 67);
        assert!((w - 30.0 * PI).abs() / (30.0 * PI) < 6e-3);
        // A frequency near zero plans a bounded period (its scene is refused by `check`).
        assert_eq!(whole_period(3e-9, 1e-3).0, MAX_PERIOD_STEPS);
        assert_eq!(whole_period(0.0, 1e-3).0, MAX_PERIOD_STEPS);
    }
}
