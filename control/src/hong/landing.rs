//! The landing: the last vibration periods, their amplitudes chosen so that joint 2 ends the last
//! one on the target at rest (Hong gives no stopping rule, SPEC §6). One amplitude over the
//! approach (eq. 34) fixes the orbit but not when the turning point comes, which is then up to
//! half a period from a boundary: 3e-3 rad/s of drift at `omega2` on Fig. 7. Two amplitudes, one
//! for the next period and one for the rest, fix both; the plan is made again at every boundary.
//! The periods are predicted by the full joint-2 dynamics of the model, not the averaged ones.

use super::vibration::whole_period;
use crate::model::sign;
use std::f64::consts::TAU;

/// Joint 2 under the partial feedback linearization (Hong eq. 35b; eq. 21b without friction):
/// `theta2'' = -(1 + d cos theta2) theta1'' - d theta1'^2 sin theta2 - f_v theta2' - f_c sgn(theta2')`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint2 {
    pub d: f64,
    pub f_v: f64,
    pub f_c: f64,
}

impl Joint2 {
    /// `theta2''` with Coulomb friction's sign held at `sgn`.
    pub(super) fn acceleration(&self, x: [f64; 3], theta1_ddot: f64, sgn: f64) -> f64 {
        let (psi, psi_dot, phi_dot) = (x[0], x[1], x[2]);
        -(1.0 + self.d * psi.cos()) * theta1_ddot
            - self.d * phi_dot * phi_dot * psi.sin()
            - self.f_v * psi_dot
            - self.f_c * sgn
    }

    /// One RK4 step of `h` with Coulomb friction's sign held at `sgn`.
    fn rk4_signed(&self, s: [f64; 3], acc: f64, h: f64, sgn: f64) -> [f64; 3] {
        crate::integrate::rk4(0.0, s, h, |_, s| {
            [s[1], self.acceleration(*s, acc, sgn), acc]
        })
    }

    /// Where within a step of `h` from `s` (ending at `end` with the sign of `s` held) joint 2's
    /// rate changes sign, if it does on a passive joint: there Coulomb friction jumps, and an
    /// RK4 step over the jump errs by up to `f_c h` in the rate at every reversal (twice a
    /// vibration period; 4e-5 rad over 3 s at `omega1` with 1 ms steps). Newton on the rate.
    pub(super) fn reversal(&self, s: [f64; 3], end: [f64; 3], acc: f64, h: f64) -> Option<f64> {
        let sgn = sign(s[1]);
        if self.f_c == 0.0 || sgn == 0.0 || sign(end[1]) == sgn {
            return None;
        }
        let mut t = h * s[1] / (s[1] - end[1]);
        for _ in 0..2 {
            let m = self.rk4_signed(s, acc, t, sgn);
            let slope = self.acceleration(m, acc, sgn);
            if slope == 0.0 {
                break;
            }
            t = (t - m[1] / slope).clamp(0.0, h);
        }
        Some(t)
    }

    /// One step of `h`, split at a reversal of joint 2 (`Joint2::reversal`).
    pub fn step(&self, s: [f64; 3], acc: f64, h: f64) -> [f64; 3] {
        let sgn = sign(s[1]);
        let end = self.rk4_signed(s, acc, h, sgn);
        match self.reversal(s, end, acc, h) {
            None => end,
            Some(t) => {
                let m = self.rk4_signed(s, acc, t, sgn);
                self.rk4_signed(m, acc, h - t, -sgn)
            }
        }
    }

    /// The size of the averaged drive at `psi` per unit amplitude squared, `d^2 |sin 2 psi| / 4`
    /// (Hong eq. 32).
    pub fn drive_per_alpha2(&self, psi: f64) -> f64 {
        0.25 * self.d * self.d * (2.0 * psi).sin().abs()
    }

    /// How far joint 2 slides from the rate `v` once joint 1 is held, on its friction alone
    /// (`theta2'' = -f_v theta2' - f_c sgn(theta2')`); infinite for a free joint.
    pub fn coast(&self, v: f64) -> f64 {
        let v = v.abs();
        match (self.f_v > 0.0, self.f_c > 0.0) {
            (true, true) => {
                v / self.f_v - self.f_c / self.f_v.powi(2) * (self.f_v * v / self.f_c).ln_1p()
            }
            (true, false) => v / self.f_v,
            (false, true) => 0.5 * v * v / self.f_c,
            (false, false) => f64::INFINITY,
        }
    }

    /// The Coulomb friction under which joint 2, with this viscous friction, slides `slide` from
    /// the rate `v` ([`Joint2::coast`] solved for `f_c` by bisection: the slide falls as `f_c`
    /// grows, from `v / f_v` at none); `None` where no Coulomb friction gives that slide.
    pub fn coulomb_for(&self, v: f64, slide: f64) -> Option<f64> {
        let v = v.abs();
        if slide <= 0.0 || v == 0.0 || (self.f_v > 0.0 && slide >= v / self.f_v) {
            return None;
        }
        // pure Coulomb friction slides `v^2 / (2 f_c)`, viscous friction only shortens that
        let hi = v * v / (2.0 * slide);
        Some(bisect(0.0, hi, 60, |f_c| {
            Joint2 { f_c, ..*self }.coast(v) > slide
        }))
    }

    /// Whether joint 2 has friction (a passive joint).
    pub fn passive(&self) -> bool {
        self.f_v > 0.0 || self.f_c > 0.0
    }

    /// `steps` steps of `h` ([`Joint2::step`]) of `(theta2, theta2', theta1')` under the joint-1
    /// acceleration `acc`.
    pub fn rk4(&self, mut s: [f64; 3], acc: f64, h: f64, steps: usize) -> [f64; 3] {
        for _ in 0..steps {
            s = self.step(s, acc, h);
        }
        s
    }

    /// `(theta2, theta2')` after one period of `n` control periods of `dt` at amplitude `alpha`,
    /// from `x` at its start, joint 1 following the held accelerations of
    /// [`super::vibration::Vibration`] (one step per control period, see
    /// `estimate::STEPS`).
    #[cfg(test)]
    pub fn period(&self, x: [f64; 2], alpha: f64, n: usize, dt: f64) -> [f64; 2] {
        self.tracked_period(x, alpha, n, dt, None).0
    }

    /// [`Joint2::period`] with joint 1 off its reference by `e1` ([`Joint1Error`]): `x` and the
    /// result are joint 2's momentum form `theta2' + (1 + d cos theta2) theta1'`, the rate joint
    /// 2 keeps once joint 1 is held.
    fn tracked_period(
        &self,
        x: [f64; 2],
        alpha: f64,
        n: usize,
        dt: f64,
        mut e1: Option<Joint1Error>,
    ) -> ([f64; 2], Option<Joint1Error>) {
        let k = |psi: f64| 1.0 + self.d * psi.cos();
        let w0 = e1.map_or(0.0, |e| e.state[1]);
        let mut s = [x[0], x[1] - k(x[0]) * w0, w0];
        for j in 0..n {
            let (a0, a1) = (TAU * j as f64 / n as f64, TAU * (j + 1) as f64 / n as f64);
            let mut acc = alpha * (a1.sin() - a0.sin()) / dt;
            if let Some(e) = &mut e1 {
                acc += e.step(alpha, a0, dt);
            }
            s = self.step(s, acc, dt);
        }
        match e1 {
            Some(_) => ([s[0], s[1] + k(s[0]) * s[2]], e1),
            None => ([s[0], s[1]], None),
        }
    }

    /// Where joint 2 ends once joint 1, held from here, has returned from `e1` towards its set
    /// point, stopping `stick` short of it: the kinematic part of Hong eq. 21b,
    /// `-(1 + d cos theta2)` times joint 1's move.
    pub fn returned(&self, psi: f64, e1: Option<Joint1Error>) -> f64 {
        psi + e1.map_or(0.0, |e| (1.0 + self.d * psi.cos()) * e.held_move())
    }

    /// After `first` for one period and `rest` for `m` more (amplitudes squared), and where
    /// joint 2 is once joint 1 has returned to its set point.
    fn periods(
        &self,
        x: [f64; 2],
        a2: [f64; 2],
        m: usize,
        n: usize,
        dt: f64,
        e1: Option<Joint1Error>,
    ) -> [f64; 2] {
        let (mut x, mut e1) = self.tracked_period(x, a2[0].max(0.0).sqrt(), n, dt, e1);
        for _ in 0..m {
            (x, e1) = self.tracked_period(x, a2[1].max(0.0).sqrt(), n, dt, e1);
        }
        [self.returned(x[0], e1), x[1]]
    }
}

/// Joint 1's error at the boundary that ends a period at `omega`, in proportion to its amplitude
/// (the open loop's fit of joint 1's harmonic, [`super::estimate`]): where the next periods'
/// amplitude differs, joint 1 ends them elsewhere, and joint 2 moves by `-(1 + d cos theta2)`
/// times that (the kinematic part of Hong eq. 21b).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint1Offset {
    pub omega: f64,
    /// rad per rad of amplitude.
    pub per_alpha: f64,
    /// The amplitude of the period that ended at the boundary.
    pub alpha: f64,
}

impl Joint1Offset {
    /// Joint 2's move at `psi` once a period at `last` ends the landing.
    fn shift(&self, j2: &Joint2, psi: f64, last: f64) -> f64 {
        -(1.0 + j2.d * psi.cos()) * self.per_alpha * (last - self.alpha)
    }
}

/// Joint 1's tracking error `e1 = theta1 - theta1_ref` as the boundary fit found it
/// ([`super::estimate`]): the loop `e1'' + kv e1' + kp e1 = alpha (b_s sin(omega t) + b_c
/// cos(omega t))` at the landing's frequency, stepped as the fit steps it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint1Error {
    /// `(e1, e1')` now, less the fit's constant offset (the loop holds that one).
    pub state: [f64; 2],
    /// `(b_s, b_c)`, zero where the fit has not seen the frequency.
    pub disturbance: [f64; 2],
    /// `(kp, kv)`.
    pub loop_gains: [f64; 2],
    /// How far short of its set point joint 1 stops once held ([`super::machine::Settings`]).
    pub stick: f64,
}

impl Joint1Error {
    /// How far joint 1 moves once held: back towards its set point, to where its Coulomb
    /// friction holds it against the loop (none from within `stick`).
    fn held_move(&self) -> f64 {
        let e = self.state[0];
        e - sign(e) * e.abs().min(self.stick)
    }

    /// One control period at amplitude `alpha` from the phase `phase`: joint 1's acceleration
    /// over it, beyond the reference's.
    fn step(&mut self, alpha: f64, phase: f64, dt: f64) -> f64 {
        let ([kp, kv], [bs, bc]) = (self.loop_gains, self.disturbance);
        let (sn, cs) = phase.sin_cos();
        let [e, w] = self.state;
        let w1 = w + dt * (alpha * (bs * sn + bc * cs) - kv * w - kp * e);
        self.state = [e + dt * w1, w1];
        (w1 - w) / dt
    }
}

/// The amplitude of the next period, and how many periods the plan has left (this one included).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    pub alpha: f64,
    pub periods: usize,
}

/// What of the rate a landing leaves, on purpose: the drive can only slow joint 2 on its way
/// to a turning point, never push it back, so a landing aims to leave this fraction of the rate
/// it removes (the model's drive is good to 1 % on the Rapier plant) and a last short period
/// takes the rest.
const MARGIN: f64 = 0.03;

/// The landing from the boundary state `x` onto `target` at rest, in periods at `omega`, if one
/// within `max_periods` and `alpha_max` exists. Within `tolerance` of the target, a joint still
/// moving is stopped in one period wherever that takes it.
///
/// `left` is what the previous boundary's plan had left after its first period: the plan keeps
/// that end where it can, while it is two periods or more out (one period fixes only one end
/// condition, see `solve`, and is planned afresh). Planned afresh at every boundary, the
/// uniform deceleration's count `2 s / (v T)` hardly falls: the front-loaded braking of each
/// plan shrinks `s` and `v` alike, and the joint closes in geometrically. On a passive joint
/// beyond the centre that is a stall: the drive there only brakes, and the friction outgrows the
/// ever smaller deceleration wanted (measured: docs/hong.md#landing-at-rest).
///
/// `sooner`: the braking is at its bound (a free joint's first stage, eq. 34 past `REACH *
/// alpha_max`), and the counts under uniform deceleration's are tried too, where the drive grows
/// along the way (docs/hong.md#free-moves-near-the-centre-land-or-are-refused).
///
/// `offset`: joint 1's error at the boundary: the landing ends where joint 1's error at its last
/// amplitude leaves joint 2.
#[allow(clippy::too_many_arguments)]
pub fn plan(
    j2: &Joint2,
    x: [f64; 2],
    target: f64,
    omega: f64,
    dt: f64,
    max_periods: usize,
    alpha_max: f64,
    tolerance: f64,
    e1: Option<Joint1Error>,
    left: Option<usize>,
    end_rate: Option<f64>,
    sooner: bool,
    offset: Option<Joint1Offset>,
) -> Option<Landing> {
    let (n, omega) = whole_period(omega, dt);
    let period = TAU / omega;
    // a free joint's way left is from where it ends once joint 1 is held (a passive one slides)
    let from = if j2.passive() {
        x[0]
    } else {
        j2.returned(x[0], e1)
    };
    let (s, v) = (target - from, x[1]);
    let toward = v * sign(s) > 0.0 || (s.abs() <= tolerance && v != 0.0);
    if !toward {
        return None;
    }
    let s = if s * v > 0.0 { s } else { 0.0 };
    // the drive near the target per unit amplitude squared, for the first guess
    let c = j2.drive_per_alpha2(target);
    let uniform = ((2.0 * s / (v * period)).abs().round() as usize).max(1);
    let kept = left.filter(|&k| k >= 2);
    let fresh = (uniform <= max_periods).then_some([uniform, uniform + 1]);
    // `sooner`, on a way where the drive grows (Hong eq. 32, `|sin 2 psi|`, away from the
    // centre): under a bounded amplitude the braking comes late and the landing takes fewer
    // periods than uniform deceleration's; the counts under it, nearest first
    let sooner = if sooner && j2.drive_per_alpha2(from) < j2.drive_per_alpha2(target) {
        2..uniform.min(max_periods + 1)
    } else {
        0..0
    };
    if kept.is_none() && fresh.is_none() && sooner.is_empty() {
        return None;
    }
    let (s, v) = (s.abs(), v.abs());
    let counts = kept
        .into_iter()
        .chain(fresh.into_iter().flatten())
        .chain(sooner.rev());
    for periods in counts {
        let m = periods - 1;
        let guess = if m == 0 {
            [v / period / c, 0.0]
        } else {
            let mf = m as f64;
            let a_rest = ((2.0 * s - v * period) / (period * period * mf * (mf + 1.0))).max(0.0);
            [(v / period - mf * a_rest).max(0.0) / c, a_rest / c]
        };
        if let Some(a2) = solve(j2, x, target, guess, m, n, dt, e1, end_rate, offset) {
            if m == 0 && periods == 1 && a2[0] < 0.0 {
                return None;
            }
            let alpha = a2[0].sqrt();
            if a2.iter().all(|&a| a >= 0.0 && a.sqrt() <= alpha_max) {
                return Some(Landing { alpha, periods });
            }
        }
    }
    None
}

/// The amplitude of one period at `omega` that takes a passive joint at rest at `psi` to slide
/// to rest at `aim`, if one under `alpha_max` does: the averaged drive pushes joint 2 one way
/// only (towards the focus, Hong eq. 38), so a joint that came to rest past the target, the
/// approach being against the drive, is pushed back, and one short of it is not.
pub fn nudge(
    j2: &Joint2,
    psi: f64,
    aim: f64,
    omega: f64,
    dt: f64,
    alpha_max: f64,
    e1: Option<Joint1Error>,
) -> Option<f64> {
    let (n, omega) = whole_period(omega, dt);
    let period = TAU / omega;
    let s = (aim - psi).abs();
    // the first guess: the rate that slides `s` (Coulomb friction alone, or viscous), gained in
    // one period of the drive near the target
    let v = (2.0 * j2.f_c * s).sqrt() + j2.f_v * s;
    let c = j2.drive_per_alpha2(aim);
    let a2 = solve(
        j2,
        [psi, 0.0],
        aim,
        [v / period / c, 0.0],
        0,
        n,
        dt,
        e1,
        None,
        None,
    )?;
    (a2[0] > 0.0 && a2[0].sqrt() <= alpha_max).then(|| a2[0].sqrt())
}

/// How far from the friction it was planned on a nudge's move may set the Coulomb friction
/// ([`Nudged::coulomb_for`]): plant and model 50 % off either way are up to 3x apart. A move
/// that only a friction beyond that explains is not friction's, but joint 1's return from where
/// it rests (measured: docs/hong.md#the-closed-loops-constants-measured).
const NUDGE_FRICTION: f64 = 4.0;

/// A nudge as it was planned: from rest at `psi` (the reading), one period at `alpha` and
/// `omega`, joint 1 off its reference by `e1`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Nudged {
    pub psi: f64,
    pub alpha: f64,
    pub omega: f64,
    pub e1: Option<Joint1Error>,
}

impl Nudged {
    /// Where the nudge leaves joint 2 at rest on `j2`.
    fn rest(&self, j2: &Joint2, dt: f64) -> f64 {
        let n = whole_period(self.omega, dt).0;
        let e = j2.periods(
            [self.psi, 0.0],
            [self.alpha * self.alpha, 0.0],
            0,
            n,
            dt,
            self.e1,
        );
        e[0] + sign(e[1]) * j2.coast(e[1])
    }

    /// The Coulomb friction under which this nudge, on `j2`'s drive and viscous friction, moved
    /// joint 2 to rest at `psi`, within a factor `NUDGE_FRICTION` (4) of `j2`'s (bisection: the
    /// move falls as `f_c` grows); `None` where none there gives that move.
    pub fn coulomb_for(&self, j2: &Joint2, psi: f64, dt: f64) -> Option<f64> {
        let moved = psi - self.psi;
        let at = |f_c: f64| sign(moved) * (self.rest(&Joint2 { f_c, ..*j2 }, dt) - self.psi);
        let hi = NUDGE_FRICTION * j2.f_c;
        if moved == 0.0 || at(j2.f_c / NUDGE_FRICTION) < moved.abs() || at(hi) > moved.abs() {
            return None;
        }
        let lo = j2.f_c / NUDGE_FRICTION;
        Some(bisect(lo, hi, 40, |f_c| at(f_c) > moved.abs()))
    }
}

/// The point of `[lo, hi]` where `below` turns from true to false, after `halvings` bisections.
fn bisect(mut lo: f64, mut hi: f64, halvings: usize, below: impl Fn(f64) -> bool) -> f64 {
    for _ in 0..halvings {
        let mid = 0.5 * (lo + hi);
        if below(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Newton on the amplitudes squared: the end at `(target, end_rate)` (for `m = 0`, one of the
/// two); `end_rate` by default the `MARGIN` of the rate at `x`.
#[allow(clippy::too_many_arguments)]
fn solve(
    j2: &Joint2,
    x: [f64; 2],
    target: f64,
    mut a2: [f64; 2],
    m: usize,
    n: usize,
    dt: f64,
    e1: Option<Joint1Error>,
    end_rate: Option<f64>,
    offset: Option<Joint1Offset>,
) -> Option<[f64; 2]> {
    let end_rate = end_rate.unwrap_or(MARGIN * x[1]);
    // a passive joint slides on after the stop
    let slide = |v: f64| {
        if j2.passive() {
            sign(v) * j2.coast(v)
        } else {
            0.0
        }
    };
    let residual = |a2: [f64; 2]| {
        let e = j2.periods(x, a2, m, n, dt, e1);
        let last = if m == 0 { a2[0] } else { a2[1] };
        let moved = offset.map_or(0.0, |o| o.shift(j2, e[0], last.max(0.0).sqrt()));
        [e[0] + moved + slide(e[1]) - target, e[1] - end_rate]
    };
    // one period fixes one of the two: a free joint keeps its rate, so that; a passive joint
    // keeps where it slides to, so that (its rate then goes in the slide)
    let k = if j2.passive() { 0 } else { 1 };
    let scale = a2[0].max(a2[1]).max(1e-4);
    for _ in 0..8 {
        let r = residual(a2);
        let h = 1e-4 * scale;
        if m == 0 {
            let r1 = residual([a2[0] + h, 0.0]);
            let slope = (r1[k] - r[k]) / h;
            if slope == 0.0 {
                return None;
            }
            let step = r[k] / slope;
            a2[0] -= step;
            if step.abs() < 1e-10 * scale {
                break;
            }
            continue;
        }
        let ra = residual([a2[0] + h, a2[1]]);
        let rb = residual([a2[0], a2[1] + h]);
        let j = [
            [(ra[0] - r[0]) / h, (rb[0] - r[0]) / h],
            [(ra[1] - r[1]) / h, (rb[1] - r[1]) / h],
        ];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let mut da = (j[1][1] * r[0] - j[0][1] * r[1]) / det;
        let mut db = (j[0][0] * r[1] - j[1][0] * r[0]) / det;
        // joint 1's transient bends the amplitudes' map: a full step may leave the amplitudes
        // (a negative square flattens it), so a step is halved until it stays there
        if e1.is_some() {
            for _ in 0..8 {
                if a2[0] - da >= 0.0 && a2[1] - db >= 0.0 {
                    break;
                }
                (da, db) = (0.5 * da, 0.5 * db);
            }
        }
        a2 = [a2[0] - da, a2[1] - db];
        if da.abs().max(db.abs()) < 1e-10 * scale {
            break;
        }
    }
    a2.iter().all(|a| a.is_finite()).then_some(a2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_4, PI};

    /// On the model itself, re-planned every period as the controller does, the landing ends on
    /// the target with the rate the margin leaves, and a touch-up period takes most of that.
    #[test]
    fn the_plan_lands_the_model_at_rest() {
        let j2 = Joint2 {
            d: 1.0,
            f_v: 0.0,
            f_c: 0.0,
        };
        let (omega, dt, target) = (30.0 * PI, 1e-3, FRAC_PI_4);
        let n = whole_period(omega, dt).0;
        // approaching from the centre's side, moving left, 0.05 rad out
        let mut x = [target + 0.05, -0.2];
        let mut periods = 0;
        while let Some(l) = plan(
            &j2, x, target, omega, dt, 20, 1.67, 1e-4, None, None, None, false, None,
        ) {
            x = j2.period(x, l.alpha, n, dt);
            periods += 1;
            if (x[0] - target).abs() < 1e-4 && x[1].abs() < 1e-6 {
                break;
            }
            assert!(periods < 30, "{x:?}");
        }
        assert!(
            (x[0] - target).abs() < 1e-5 && x[1].abs() < 1e-6,
            "{x:?} after {periods}"
        );
    }

    /// A passive joint beyond the centre (the drive only brakes), on the model itself as the
    /// controller re-plans it (the state of 0.5 -> 1.9 on the Rapier plant as its landing began):
    /// keeping the previous plan's end, it comes to rest on the target; planned afresh every
    /// period, it closes in geometrically and its friction stops it short.
    #[test]
    fn a_passive_joint_beyond_the_centre_lands_on_the_plans_end() {
        let j2 = Joint2 {
            d: 1.0,
            f_v: 0.05,
            f_c: 0.05,
        };
        let (omega, dt, target, tol) = (30.0 * PI, 1e-3, 1.9, 1e-4);
        let n = whole_period(omega, dt).0;
        // `Ok(miss)` at rest, or `Err(state)` where no plan is left
        let land = |keep: bool| -> Result<f64, [f64; 2]> {
            let mut x = [1.81, 0.139];
            let mut last: Option<Landing> = None;
            loop {
                let rest = x[0] + sign(x[1]) * j2.coast(x[1]);
                if x[1] >= 0.0 && j2.coast(x[1]) <= 0.5 * tol && (target - rest).abs() <= 0.5 * tol
                {
                    return Ok(target - rest);
                }
                let left = last.filter(|_| keep).map(|l| l.periods - 1);
                last = plan(
                    &j2, x, target, omega, dt, 20, 1.67, tol, None, left, None, false, None,
                );
                x = j2.period(x, last.ok_or(x)?.alpha, n, dt);
            }
        };
        let (kept, afresh) = (land(true), land(false));
        println!("kept: {kept:?}, afresh: {afresh:?}");
        assert!(kept.is_ok_and(|e| e.abs() <= 0.5 * tol), "{kept:?}");
        // afresh, no plan is left while the joint, still moving on, is millimetres short
        assert!(afresh.is_err_and(|x| target - x[0] > 1e-3), "{afresh:?}");
    }

    /// One RK4 step per control period (the fit's shots and the landing's periods) against
    /// sixteen: 3 s of vibration at `alpha_max`, at `omega1` and `omega2`, free and passive.
    #[test]
    fn one_rk4_step_per_control_period_is_enough() {
        let dt = 1e-3;
        for f in [0.0, 0.05] {
            let j2 = Joint2 {
                d: 1.0,
                f_v: f,
                f_c: f,
            };
            for omega in [6.0 * PI, 30.0 * PI] {
                let n = whole_period(omega, dt).0;
                let (mut a, mut b) = ([0.5, 0.3, 0.0], [0.5, 0.3, 0.0]);
                let mut worst: f64 = 0.0;
                for j in 0..3000 {
                    let phase = |j: usize| TAU * (j % n) as f64 / n as f64;
                    let acc = 1.67 * (phase(j + 1).sin() - phase(j).sin()) / dt;
                    a = j2.rk4(a, acc, dt, 1);
                    b = j2.rk4(b, acc, dt / 16.0, 16);
                    worst = worst.max((a[0] - b[0]).abs());
                }
                println!(
                    "f = {f}, omega = {omega:.1}: {worst:.2e} rad, rate {:.2e}",
                    (a[1] - b[1]).abs()
                );
                // measured: 1.1e-9 rad at most (free, omega2)
                assert!(worst < 2e-9, "f = {f}, omega = {omega}: {worst}");
            }
        }
    }

    /// On the model itself (corner 8's joint 2 of `model_error_grid.toml`), a nudge from rest
    /// past Fig. 11's target slides to rest on it; from short of it (the drive pushes away) there
    /// is none.
    #[test]
    fn a_nudge_from_rest_past_the_target_slides_onto_it() {
        let j2 = Joint2 {
            d: 1.096,
            f_v: 0.128,
            f_c: 0.043,
        };
        let (omega, dt, target) = (30.0 * PI, 1e-3, 30f64.to_radians());
        let n = whole_period(omega, dt).0;
        for miss in [2.5e-3, 2.6e-4] {
            let psi = target - miss;
            let alpha = nudge(&j2, psi, target, omega, dt, 1.67, None).expect("a nudge");
            let x = j2.period([psi, 0.0], alpha, n, dt);
            let rest = x[0] + sign(x[1]) * j2.coast(x[1]);
            println!(
                "{miss:.1e} rad: alpha {alpha:.3}, at rest {:.1e} off",
                rest - target
            );
            assert!((rest - target).abs() < 1e-9, "{miss}: {}", rest - target);
            assert_eq!(
                nudge(&j2, target + miss, target, omega, dt, 1.67, None),
                None
            );
        }
    }

    /// The Coulomb friction learned from a slide is the one that slid it, viscous friction
    /// given; a slide no Coulomb friction gives (longer than viscous friction alone) has none.
    #[test]
    fn the_coulomb_friction_of_a_slide_is_found_again() {
        for (f_v, f_c, v) in [
            (0.128, 0.043, 0.012),
            (0.043, 0.128, 0.012),
            (0.05, 0.05, 0.2),
        ] {
            let j2 = Joint2 { d: 1.0, f_v, f_c };
            let guess = Joint2 { f_c: 1.0, ..j2 };
            let found = guess.coulomb_for(v, j2.coast(v)).expect("a slide");
            assert!((found / f_c - 1.0).abs() < 1e-9, "{found} for {f_c}");
            assert_eq!(guess.coulomb_for(v, 1.01 * v / f_v), None);
        }
    }

    /// The Coulomb friction learned from a nudge is the one it moved under, viscous friction
    /// and drive given; a move no friction within a factor `NUDGE_FRICTION` gives sets none.
    #[test]
    fn the_coulomb_friction_of_a_nudge_is_found_again() {
        let (omega, dt, target) = (30.0 * PI, 1e-3, 30f64.to_radians());
        let j2 = Joint2 {
            d: 1.096,
            f_v: 0.086,
            f_c: 0.029,
        };
        let planned = Joint2 { f_c: 0.016, ..j2 };
        let psi = target - 4.7e-3;
        let alpha = nudge(&planned, psi, target, omega, dt, 1.67, None).expect("a nudge");
        let n = Nudged {
            psi,
            alpha,
            omega,
            e1: None,
        };
        let found = n
            .coulomb_for(&planned, n.rest(&j2, dt), dt)
            .expect("a friction");
        assert!(
            (found / j2.f_c - 1.0).abs() < 1e-6,
            "{found} for {}",
            j2.f_c
        );
        assert_eq!(n.coulomb_for(&planned, psi + 1e-5, dt), None);
    }

    #[test]
    fn a_passive_joint_slides_as_its_friction_says() {
        let j2 = Joint2 {
            d: 1.0,
            f_v: 0.05,
            f_c: 0.05,
        };
        let mut s = [0.0, 0.01, 0.0];
        // (RK4 stalls on the sign's jump at rest: stop just short of it)
        while s[1] > 1e-6 {
            s = j2.rk4(s, 0.0, 1e-4, 1);
        }
        assert!(
            (s[0] - j2.coast(0.01)).abs() < 1e-6,
            "{} {}",
            s[0],
            j2.coast(0.01)
        );
    }
}
