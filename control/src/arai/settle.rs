//! Joint 1's last counts with the brake holding (after period (iii)). Against Coulomb friction a
//! PID creeps in (the joint sticks and breaks away by turns), so the joint is moved in pulses
//! planned on the exact braked model ([`Braked`]): `U` toward the target for `n` whole control
//! periods, then a braking torque under the Coulomb level, which decelerates the joint at
//! `(C + |u| + c |phi'|) / M11` and leaves friction holding it where it stops. `U` is solved so
//! that the stop lands on the target, with the fewest periods `|U|` within the level allows;
//! the error is judged on the mean of the readings at rest.

use super::braked::Braked;
use super::search::root;
use crate::interface::Measurement;

/// The braking torque as a share of the Coulomb level: under it, friction holds the joint once
/// it has stopped.
pub(super) const BRAKING: f64 = 0.9;
/// Readings at rest averaged before the joint's error is judged (encoder noise averages out
/// while friction holds the joint).
const AVERAGE: usize = 3;
/// The longest pulse planned, in control periods.
const MAX_PULSE: usize = 100;

#[derive(Clone, Debug)]
pub(super) struct Settle {
    joint: Braked,
    /// The largest pulse torque, N m.
    level: f64,
    dt: f64,
    /// A mean reading within it of the target needs nothing more.
    deadband: f64,
    /// The pulse (or braking) in progress.
    pulse: Option<Pulse>,
    /// The readings since the joint came to rest: their count and their sum, added in the
    /// order they came from -0.0 (as `Iterator::sum` adds a slice of them: the same mean, bit
    /// for bit, at O(1) a period).
    at_rest: usize,
    at_rest_sum: f64,
    started: bool,
}

/// `torque` for `periods`, then braking against the motion for `braking` periods (the model's
/// time to stop, and one more).
#[derive(Clone, Copy, Debug)]
struct Pulse {
    torque: f64,
    periods: usize,
    braking: usize,
    done: usize,
}

impl Settle {
    /// `None` without Coulomb friction: nothing would hold the joint where a pulse stops it.
    pub(super) fn new(joint: Braked, level: f64, dt: f64, deadband: f64) -> Option<Self> {
        (joint.coulomb > 0.0).then(|| Settle {
            joint,
            level,
            dt,
            deadband,
            pulse: None,
            at_rest: 0,
            at_rest_sum: -0.0,
            started: false,
        })
    }

    /// This period's torque toward `target`.
    pub(super) fn torque(&mut self, target: f64, m: &Measurement) -> f64 {
        if !self.started {
            // Period (iii) ends near rest: brake whatever motion is left.
            self.started = true;
            self.pulse = Some(Pulse {
                torque: m.phi_dot,
                periods: 0,
                braking: self.stopping(m.phi_dot.abs()),
                done: 0,
            });
        }
        if let Some(p) = &mut self.pulse {
            p.done += 1;
            if p.done <= p.periods {
                return p.torque;
            }
            if p.done <= p.periods + p.braking {
                return -BRAKING * self.joint.coulomb * p.torque.signum();
            }
            self.pulse = None;
            self.at_rest = 0;
            self.at_rest_sum = -0.0;
        }
        self.at_rest += 1;
        self.at_rest_sum += m.phi;
        if self.at_rest < AVERAGE {
            return 0.0;
        }
        let mean = self.at_rest_sum / self.at_rest as f64;
        let e = target - mean;
        // A target on a count's edge reads half a count off from either side (rounding).
        if e.abs() <= self.deadband * (1.0 + 1e-9) {
            return 0.0;
        }
        let mut p = self.plan(e);
        p.done = 1;
        self.pulse = Some(p);
        p.torque
    }

    /// Periods braking takes to stop the joint from `speed`, and one more.
    fn stopping(&self, speed: f64) -> usize {
        let decel = (1.0 + BRAKING) * self.joint.coulomb / self.joint.m11;
        (speed / decel / self.dt).ceil() as usize + 1
    }

    /// The pulse that moves the joint from rest by `e` and stops it there.
    fn plan(&self, e: f64) -> Pulse {
        let s = e.signum();
        let brake = -s * BRAKING * self.joint.coulomb;
        // Where the joint stops after `U` for `n` periods, then braking (friction then holds it).
        let reach = |u: f64, n: usize| self.joint.advance((0.0, 0.0), s * u, n as f64 * self.dt);
        let travel = |u: f64, n: usize| {
            let a = reach(u, n);
            let stop = self.stopping(a.1.abs()) as f64 * self.dt;
            s * self.joint.advance(a, brake, stop).0
        };
        let c = self.joint.coulomb;
        let n = (1..=MAX_PULSE)
            .find(|&n| travel(self.level, n) >= e.abs())
            .unwrap_or(MAX_PULSE);
        let u = if travel(self.level, n) <= e.abs() {
            self.level
        } else {
            root(|u| Some(travel(u, n) - e.abs()), c, self.level, 1e-9)
        };
        Pulse {
            torque: s * u,
            periods: n,
            braking: self.stopping(reach(u, n).1.abs()),
            done: 0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const J: Braked = Braked {
        m11: 0.7,
        viscous: 2.2,
        coulomb: 4.3,
    };
    const COUNT: f64 = std::f64::consts::TAU / 200_000.0;

    #[test]
    fn a_pulse_stops_the_joint_on_the_target() {
        // The joint at rest 1 to 40 counts off, on the exact model, with the controller seeing
        // a 200 000 P/R encoder: it lands within half a count and stays.
        for counts in [1.0, 2.5, 7.0, 40.0] {
            for sign in [1.0, -1.0] {
                let target = sign * counts * COUNT;
                let mut s = Settle::new(J, 19.3, 1e-3, 0.5 * COUNT).unwrap();
                let (mut x, mut v, mut last) = (0.0, 0.0, 0.0);
                for k in 0..80 {
                    let phi = (x / COUNT).round() * COUNT;
                    let m = Measurement {
                        step: k,
                        t: k as f64 * 1e-3,
                        phi,
                        psi: 0.0,
                        phi_dot: (phi - last) / 1e-3,
                        psi_dot: 0.0,
                    };
                    last = phi;
                    let u = s.torque(target, &m);
                    assert!(u.abs() <= 19.3, "{u}");
                    (x, v) = J.advance((x, v), u, 1e-3);
                }
                assert!(v == 0.0 && (x - target).abs() < COUNT, "{counts}: {x} {v}");
            }
        }
        // Nothing holds a joint without Coulomb friction.
        let ideal = Braked { coulomb: 0.0, ..J };
        assert!(Settle::new(ideal, 19.3, 1e-3, 0.5 * COUNT).is_none());
    }
}
