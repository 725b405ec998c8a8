//! Joint 1 alone, with the brake holding joint 2 (periods (i) and (iii)): its exact motion under
//! a constant torque against viscous and Coulomb friction, `M11 phi'' = u - c phi' - C sgn(phi')`
//! (sticking while `|u| <= C` at rest), and the fastest transfer between two states under
//! `|u| <= bound`: bang-bang with one switch.

use super::profile::PhiPoint;
use super::search::root;

/// Joint 1 with joint 2 held: inertia `M11(psi)` and its friction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Braked {
    /// `M11(psi)` at the held `psi` (Arai eq. 2), kg m^2.
    pub m11: f64,
    /// Joint 1's viscous friction, N m s/rad.
    pub viscous: f64,
    /// Joint 1's Coulomb friction, N m.
    pub coulomb: f64,
}

/// `(phi, phi')`.
pub type State1 = (f64, f64);

/// A constant-torque arc: `torque` for `duration`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arc {
    /// N m.
    pub torque: f64,
    /// s.
    pub duration: f64,
}

impl Braked {
    /// The state after `t` under `u`, exact (the friction's sign changes where `phi'` crosses 0).
    pub fn advance(&self, s: State1, u: f64, t: f64) -> State1 {
        let (mut x, mut v) = s;
        let mut left = t;
        // At most two pieces: up to a stop, then from rest.
        for _ in 0..3 {
            if left <= 0.0 {
                break;
            }
            let dir = if v != 0.0 {
                v.signum()
            } else {
                self.breakaway(u)
            };
            if dir == 0.0 {
                return (x, 0.0);
            }
            let stop = if v != 0.0 {
                self.time_to(v, 0.0, u, dir)
            } else {
                None
            };
            let piece = stop.map_or(left, |ts| ts.min(left));
            (x, v) = self.piece(x, v, u, dir, piece);
            if stop.is_some_and(|ts| ts <= left) {
                v = 0.0;
            }
            left -= piece;
        }
        (x, v)
    }

    /// The direction a joint at rest starts in under `u`, or 0 while friction holds it.
    fn breakaway(&self, u: f64) -> f64 {
        if u.abs() > self.coulomb {
            u.signum()
        } else {
            0.0
        }
    }

    /// Motion with the friction's sign fixed to `dir`.
    fn piece(&self, x: f64, v: f64, u: f64, dir: f64, t: f64) -> State1 {
        let f = u - self.coulomb * dir;
        if self.viscous == 0.0 {
            let a = f / self.m11;
            return (x + v * t + 0.5 * a * t * t, v + a * t);
        }
        let k = self.viscous / self.m11;
        let v_inf = f / self.viscous;
        let decay = -(-k * t).exp_m1(); // 1 - e^{-kt}
        (
            x + v_inf * t + (v - v_inf) * decay / k,
            v_inf + (v - v_inf) * (1.0 - decay),
        )
    }

    /// The time for `phi'` to go from `v` to `target` under `u` with the friction's sign `dir`,
    /// if it gets there.
    fn time_to(&self, v: f64, target: f64, u: f64, dir: f64) -> Option<f64> {
        let f = u - self.coulomb * dir;
        if self.viscous == 0.0 {
            let t = (target - v) * self.m11 / f;
            return (t.is_finite() && t >= 0.0).then_some(t);
        }
        let k = self.viscous / self.m11;
        let v_inf = f / self.viscous;
        let ratio = (v - v_inf) / (target - v_inf);
        (ratio >= 1.0 && ratio.is_finite()).then(|| ratio.ln() / k)
    }

    /// The time for `phi'` to go from `v` to `target` under `u`, through rest if need be.
    pub(crate) fn time_to_rate(&self, v: f64, target: f64, u: f64) -> Option<f64> {
        if v == target {
            return Some(0.0);
        }
        let dir = if v != 0.0 {
            v.signum()
        } else {
            self.breakaway(u)
        };
        if dir == 0.0 {
            return None;
        }
        if target * dir >= 0.0 {
            return self.time_to(v, target, u, dir);
        }
        // Through rest, then on from it in the other direction.
        let t0 = self.time_to(v, 0.0, u, dir)?;
        let dir2 = self.breakaway(u);
        if target * dir2 <= 0.0 {
            return None;
        }
        Some(t0 + self.time_to(0.0, target, u, dir2)?)
    }

    /// The fastest transfer from `a` to `b` under `|u| <= bound`: `+-bound` then `-+bound`,
    /// the switch found by bisection on where the second arc ends; `None` where neither order
    /// reaches `b`.
    pub(crate) fn fastest(&self, a: State1, b: State1, bound: f64) -> Option<[Arc; 2]> {
        let mut best: Option<[Arc; 2]> = None;
        for sigma in [1.0, -1.0] {
            let (u1, u2) = (sigma * bound, -sigma * bound);
            // After the first arc of length s, the second must bring phi' to b's rate; the
            // position it then reaches grows with s (in the direction sigma).
            let end = |s: f64| -> Option<(f64, f64)> {
                let m = self.advance(a, u1, s);
                let t2 = self.time_to_rate(m.1, b.1, u2)?;
                Some((self.advance(m, u2, t2).0, t2))
            };
            // The shortest first arc after which the second can reach b's rate.
            let s0 = if end(0.0).is_some() {
                0.0
            } else {
                match self.time_to_rate(a.1, b.1, u1) {
                    Some(t) => t,
                    None => continue,
                }
            };
            let miss = |s: f64| end(s).map(|(x, _)| sigma * (x - b.0));
            let Some(m0) = miss(s0) else { continue };
            if m0 > 0.0 {
                continue;
            }
            let mut hi = s0 + 0.05;
            loop {
                match miss(hi) {
                    Some(m) if m >= 0.0 => break,
                    Some(_) if hi < MAX_ARC => hi = s0 + 2.0 * (hi - s0),
                    _ => break,
                }
            }
            if !miss(hi).is_some_and(|m| m >= 0.0) {
                continue;
            }
            let hi = root(miss, s0, hi, 1e-13);
            let Some((_, t2)) = end(hi) else { continue };
            let arcs = [
                Arc {
                    torque: u1,
                    duration: hi,
                },
                Arc {
                    torque: u2,
                    duration: t2,
                },
            ];
            let total = hi + t2;
            if best.is_none_or(|b| b[0].duration + b[1].duration > total) {
                best = Some(arcs);
            }
        }
        best
    }
}

/// The longest arc the search considers, s.
const MAX_ARC: f64 = 10.0;

/// A braked transfer: two arcs from `start`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BangBang {
    /// The joint the arcs drive.
    pub joint: Braked,
    /// The state the first arc starts from.
    pub start: State1,
    /// The arcs before and after the switch.
    pub arcs: [Arc; 2],
}

impl BangBang {
    /// Both arcs' length, s.
    pub fn duration(&self) -> f64 {
        self.arcs[0].duration + self.arcs[1].duration
    }

    /// The switch's state.
    fn middle(&self) -> State1 {
        let a = self.arcs[0];
        self.joint.advance(self.start, a.torque, a.duration)
    }

    /// `phi_d, phi'_d, phi''_d` at `t` from the start (held at the end state after it).
    pub fn at(&self, t: f64) -> PhiPoint {
        let [a, b] = self.arcs;
        let t = t.clamp(0.0, self.duration());
        let (from, arc, dt) = if t < a.duration {
            (self.start, a, t)
        } else {
            (self.middle(), b, t - a.duration)
        };
        let (phi, phi_dot) = self.joint.advance(from, arc.torque, dt);
        let j = &self.joint;
        let dir = if phi_dot != 0.0 {
            phi_dot.signum()
        } else {
            j.breakaway(arc.torque)
        };
        let phi_dd = if t >= self.duration() || (phi_dot == 0.0 && dir == 0.0) {
            0.0
        } else {
            (arc.torque - j.viscous * phi_dot - j.coulomb * dir) / j.m11
        };
        PhiPoint {
            phi,
            phi_dot,
            phi_dd,
        }
    }

    /// The state after the second arc.
    pub fn end(&self) -> State1 {
        let b = self.arcs[1];
        self.joint.advance(self.middle(), b.torque, b.duration)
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

    #[test]
    fn arcs_match_a_fine_integration_through_a_stop() {
        // From 2 rad/s under -10 N m: through rest, then backwards.
        let (mut x, mut v) = (0.3, 2.0);
        let h = 1e-6;
        for _ in 0..500_000 {
            let f = J.viscous * v + J.coulomb * v.signum();
            v += h * (-10.0 - f) / J.m11;
            x += h * v;
        }
        let (xa, va) = J.advance((0.3, 2.0), -10.0, 0.5);
        assert!(
            (xa - x).abs() < 1e-5 && (va - v).abs() < 1e-4,
            "{xa} {x} {va} {v}"
        );
        // Friction holds a joint at rest under less than its Coulomb level.
        assert_eq!(J.advance((1.0, 0.0), 4.0, 1.0), (1.0, 0.0));
        let t = J.time_to_rate(2.0, -1.0, -10.0).unwrap();
        assert!((J.advance((0.0, 2.0), -10.0, t).1 + 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_fastest_transfer_arrives_and_nothing_shorter_does() {
        for (a, b) in [
            ((0.0, 0.0), (0.4, 2.5)),
            ((0.2, 3.0), (1.5, 0.0)),
            ((0.0, 1.0), (-0.3, 0.0)),
        ] {
            let arcs = J.fastest(a, b, 19.0).unwrap();
            let p = BangBang {
                joint: J,
                start: a,
                arcs,
            };
            let e = p.end();
            assert!(
                (e.0 - b.0).abs() < 1e-9 && (e.1 - b.1).abs() < 1e-9,
                "{a:?} {b:?} {e:?}"
            );
            // A lower bound takes longer.
            let slow = J.fastest(a, b, 15.0).unwrap();
            assert!(slow[0].duration + slow[1].duration > p.duration());
        }
    }
}
