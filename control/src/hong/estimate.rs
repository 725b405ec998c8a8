//! Joint 2's state at a period boundary, fitted to every reading of the last whole periods at
//! the current frequency. A once-per-period difference of a 24 000-count encoder is 4e-3 rad/s
//! coarse at `omega2`, and the averaged system (first order in `1/omega`) misplaces the curvature
//! by 1 %; landing at rest needs the rate to 1e-4 rad/s.
//!
//! The fit shoots the model's joint-2 dynamics ([`Joint2`], Hong eq. 35b) through the window
//! from a start state chosen by least squares (Gauss-Newton) against the readings. Joint 1 moves
//! as the reference plus its tracking error `e1 = theta1 - theta1_ref`, fitted as an offset, a
//! drift and the vibration's harmonic: 1.6e-5 rad on the analytic plant, yet in phase with the
//! vibration it shifts the averaged drive enough to miss joint 2's rate by 2.7e-4 rad/s over a
//! second. What the fit leaves of `e1` moves joint 2 by `-(1 + d cos theta2) e1` (the kinematic
//! part of Hong eq. 21b) and is taken off the readings. With `feedback = "per_period"` the
//! coupling `d` and the scale of the friction are fitted too (the ripple alone fixes `d`).
//!
//! Open loop on a passive joint, where joint 1 follows its reference as the model says, two
//! departures of the Rapier plant are read off the fit and corrected
//! (docs/hong.md#what-lands-the-last-eight): an acceleration of joint 2 the model lacks,
//! which bends the readings off the fitted motion at the window's end ([`EndResidual`]), and
//! joint 1's error at the boundary, which follows the amplitude ([`Joint1Offset`]).

use super::landing::{Joint1Error, Joint1Offset, Joint2};
use crate::model::sign;
use std::collections::VecDeque;

/// One control period's reading and the reference the plant is following at it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Sample {
    pub psi: f64,
    /// Joint 1's tracking error `theta1 - theta1_ref`, measured.
    pub e1: f64,
    pub at: Reference,
}

/// Joint 1's reference at one control instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Reference {
    /// The reference's `theta1'`, the vibration's amplitude, phase `omega t` and frequency.
    pub rate: f64,
    pub alpha: f64,
    pub phase: f64,
    pub omega: f64,
    /// Whether a vibration period starts here.
    pub boundary: bool,
}

/// The fit at a boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Fit {
    /// `(theta2, theta2')` at the boundary (joint 1 at rest there).
    pub x: [f64; 2],
    /// The coupling and friction scale fitted (or the model's).
    pub d: f64,
    pub friction_scale: f64,
    /// RMS of the readings about the fitted motion, rad.
    pub rms: f64,
    /// Joint 1's tracking loop as fitted (with `free` only).
    pub tracking: Option<Tracking>,
    /// Joint 1's error at the boundary per unit amplitude at the last period's frequency (open
    /// loop, where joint 1 follows its reference as the model says: [`TRACKS`]).
    pub joint1: Option<Joint1Offset>,
    /// The readings' end residual.
    end: EndResidual,
}

/// The readings' departure from the fitted motion over the window's last [`END_SPAN`]: a line
/// fitted to the residuals there, at the last reading, and the residuals' RMS about it.
#[derive(Clone, Copy, Debug, PartialEq)]
struct EndResidual {
    offset: f64,
    rms: f64,
}

/// The span of readings at the window's end whose residuals [`EndResidual`] reads, s: a steady
/// acceleration `a` the model lacks leaves the fitted angle `a T^2 / 12` off at the end of a
/// window of `T`, and a line over the last `w` reads that end to within `a w^2 / 12`, 36 times
/// less at `w = T / 6`.
const END_SPAN: f64 = 0.5;

/// Where joint 1 misses its reference's amplitude `alpha / omega` at the boundary by no more than
/// this fraction, joint 1 moves as the model says and the fit reads what is left in joint 2's
/// readings as joint 2's own motion. A delay or a torque lag the model lacks misses by several
/// times more, and the fit's misfit of it is not joint 2's (measured:
/// docs/hong.md#what-lands-the-last-eight).
const TRACKS: f64 = 0.02;

/// The end residual is joint 2's own motion only where the readings scatter about its line no
/// more than this times their quantization does (one count over `sqrt 12`); noise on the
/// readings would otherwise move the fitted angle by the line's own error.
const QUIET: f64 = 1.5;

/// Joint 1's tracking error at a boundary and the disturbance that drives it
/// (`BoundaryFit::tracked_joint1`), for the landing to predict it by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Tracking {
    /// `(e1, e1')` of the loop's part of the error.
    pub state: [f64; 2],
    /// `(kp, kv)`.
    pub loop_gains: [f64; 2],
    /// `(omega, (b_s, b_c))` for each frequency the window saw (`omega = 0`: none).
    pub disturbance: [(f64, [f64; 2]); 2],
}

impl Tracking {
    /// The error the landing at `omega` starts from (no disturbance where it was not seen), with
    /// joint 1 held `stick` short of its set point.
    pub(super) fn at(&self, omega: f64, stick: f64) -> Joint1Error {
        let seen = self
            .disturbance
            .iter()
            .find(|(w, _)| (w - omega).abs() < 1e-9);
        Joint1Error {
            state: self.state,
            disturbance: seen.map_or([0.0; 2], |d| d.1),
            loop_gains: self.loop_gains,
            stick,
        }
    }
}

/// RK4 steps per control period in the fit's shots and the landing's periods. Joint 1's
/// acceleration is held over a control period, so joint 2's motion within one is smooth on its
/// own slow scale (rates of a few rad/s), but for the jump of Coulomb friction where its rate
/// reverses, where the step is split ([`Joint2::step`]). One step of 1 ms then misses sixteen
/// by under 1e-8 rad over 3 s at `alpha_max` (unit test): a thousandth of the fit's error on
/// the angle.
pub(super) const STEPS: usize = 1;

/// Joint 2's state `(theta2, theta2', theta1')` with the sensitivities `tx`, `tv` of `theta2`,
/// `theta2'` to the first `N` of the fit's parameters `(theta2(0), theta2'(0), d, friction
/// scale)`, those it fits (each sensitivity is carried on its own, so the held ones are left out).
#[derive(Clone, Copy, Debug)]
struct Tangent<const N: usize> {
    s: [f64; 3],
    tx: [f64; N],
    tv: [f64; N],
}

impl<const N: usize> Tangent<N> {
    /// The derivative under Hong eq. 35b with the coupling `d` and the friction of `j2` scaled
    /// by `fs`, joint 1 accelerating at `acc`, Coulomb friction's sign held at `sgn`.
    fn derivative(&self, j2: &Joint2, d: f64, fs: f64, acc: f64, sgn: f64) -> Self {
        let [x, v, w] = self.s;
        let (sn, cs) = x.sin_cos();
        let friction = j2.f_v * v + j2.f_c * sgn;
        let g = -(1.0 + d * cs) * acc - d * w * w * sn - fs * friction;
        let (gx, gv) = (d * sn * acc - d * w * w * cs, -fs * j2.f_v);
        let gp = [0.0, 0.0, -cs * acc - w * w * sn, -friction];
        Tangent {
            s: [v, g, acc],
            tx: self.tv,
            tv: std::array::from_fn(|i| gx * self.tx[i] + gv * self.tv[i] + gp[i]),
        }
    }

    fn add(&self, k: &Self, c: f64) -> Self {
        Tangent {
            s: std::array::from_fn(|i| self.s[i] + c * k.s[i]),
            tx: std::array::from_fn(|i| self.tx[i] + c * k.tx[i]),
            tv: std::array::from_fn(|i| self.tv[i] + c * k.tv[i]),
        }
    }

    fn rk4(&self, j2: &Joint2, d: f64, fs: f64, acc: f64, h: f64, sgn: f64) -> Self {
        let k1 = self.derivative(j2, d, fs, acc, sgn);
        let k2 = self.add(&k1, h / 2.0).derivative(j2, d, fs, acc, sgn);
        let k3 = self.add(&k2, h / 2.0).derivative(j2, d, fs, acc, sgn);
        let k4 = self.add(&k3, h).derivative(j2, d, fs, acc, sgn);
        let sum = k1.add(&k2, 2.0).add(&k3, 2.0).add(&k4, 1.0);
        self.add(&sum, h / 6.0)
    }

    /// One step of `h`, split where joint 2's rate reverses as [`Joint2::step`] splits it (the
    /// sensitivities' jump there is left out: they only steer the Gauss-Newton steps).
    fn step(&self, j2: &Joint2, d: f64, fs: f64, acc: f64, h: f64) -> Self {
        let sgn = sign(self.s[1]);
        let end = self.rk4(j2, d, fs, acc, h, sgn);
        let scaled = Joint2 {
            d,
            f_v: j2.f_v * fs,
            f_c: j2.f_c * fs,
        };
        match scaled.reversal(self.s, end.s, acc, h) {
            None => end,
            Some(t) => self
                .rk4(j2, d, fs, acc, t, sgn)
                .rk4(j2, d, fs, acc, h - t, -sgn),
        }
    }
}

/// The normal equations `A^T A c = A^T b` of a linear least-squares fit, summed row by row.
struct Normal {
    cols: usize,
    /// `A^T A`, row-major.
    ata: Vec<f64>,
    atb: Vec<f64>,
}

impl Normal {
    fn new(cols: usize) -> Normal {
        Normal {
            cols,
            ata: vec![0.0; cols * cols],
            atb: vec![0.0; cols],
        }
    }

    /// Adds the row `r` of `A` with its `b`.
    fn add(&mut self, r: &[f64], b: f64) {
        let rows = self.ata.chunks_exact_mut(self.cols).zip(&mut self.atb);
        for ((ata, atb), ri) in rows.zip(r) {
            *atb += ri * b;
            for (a, rj) in ata.iter_mut().zip(r) {
                *a += ri * rj;
            }
        }
    }

    /// The least-squares `c`, if `A^T A` is positive definite.
    fn solve(self) -> Option<nalgebra::DVector<f64>> {
        let ata = nalgebra::DMatrix::from_row_slice(self.cols, self.cols, &self.ata);
        let atb = nalgebra::DVector::from_vec(self.atb);
        Some(ata.cholesky()?.solve(&atb))
    }
}

/// How far the fitted coupling may be from the model's, relatively, for the model to stand:
/// the Rapier plant's drive follows its own model to 1 % (the landing's `MARGIN`), the fit on
/// the right model stays well within that, and refitting `d` there would cost the boundary rate
/// more than the landing's band; a coupling off by more is a wrong model (measured:
/// docs/hong.md#the-closed-loops-constants-measured).
pub(super) const D_BAND: f64 = 0.01;

/// The same for the friction scale (a passive joint): about five times what the fit keeps on
/// the right model.
pub(super) const FRICTION_BAND: f64 = 0.05;

pub(super) struct BoundaryFit {
    samples: VecDeque<Sample>,
    /// The state at the window's first reading, from the last fit.
    start: Option<[f64; 2]>,
    /// `(theta2, theta2' + (1 + d cos theta2) theta1')` at each boundary of the window, from
    /// the last fit (the free fit's guess).
    boundaries: Vec<[f64; 2]>,
    /// The fitted parameters, carried from fit to fit.
    d: f64,
    friction_scale: f64,
    max_samples: usize,
    dt: f64,
    /// Joint 2's encoder count, rad.
    count: f64,
    /// Joint 1's tracking gains `(kp, kv)`.
    loop_gains: [f64; 2],
    /// The reference the plant has yet to follow, after the last reading's, up to the boundary
    /// the fit is asked for (empty without a delay; see [`BoundaryFit::fit`]).
    ahead: Vec<Reference>,
}

impl BoundaryFit {
    /// Keeps the whole periods of at most `span` seconds of readings from joint 2's encoder of
    /// `count` rad; joint 1 tracks its reference with the gains `(kp, kv)`.
    pub(super) fn new(dt: f64, span: f64, count: f64, d: f64, loop_gains: [f64; 2]) -> Self {
        BoundaryFit {
            samples: VecDeque::new(),
            start: None,
            boundaries: Vec::new(),
            d,
            friction_scale: 1.0,
            max_samples: (span / dt).round() as usize,
            dt,
            count,
            loop_gains,
            ahead: Vec::new(),
        }
    }

    /// The reference at every reading of the window, then [`BoundaryFit::ahead`].
    fn references(&self) -> impl Iterator<Item = &Reference> {
        self.samples.iter().map(|s| &s.at).chain(&self.ahead)
    }

    /// Starts a window at the last reading (a boundary whose state is `x`).
    pub(super) fn restart(&mut self, x: [f64; 2]) {
        let last = self.samples.back().copied();
        self.samples.clear();
        self.samples.extend(last);
        self.start = Some(x);
        self.boundaries.clear();
    }

    pub(super) fn push(&mut self, s: Sample) {
        self.samples.push_back(s);
    }

    /// The model `j2` shot from `x0` through the window's first `rates.len()` references (its
    /// readings', then those ahead), joint 1 at the rates `rates`: the simulated angle at each
    /// and the state `(theta2, theta2', theta1')` at each boundary. One RK4 step per control period (see [`STEPS`]).
    fn shoot(&self, j2: &Joint2, x0: [f64; 2], rates: &[f64], out: &mut Vec<f64>) -> Vec<[f64; 3]> {
        out.clear();
        let mut boundaries = Vec::new();
        let mut s = [x0[0], x0[1], rates[0]];
        let h = self.dt / STEPS as f64;
        for (k, at) in self.references().take(rates.len()).enumerate() {
            out.push(s[0]);
            if at.boundary {
                boundaries.push(s);
            }
            if k + 1 == rates.len() {
                break;
            }
            s = j2.rk4(s, (rates[k + 1] - rates[k]) / self.dt, h, STEPS);
        }
        boundaries
    }

    /// [`BoundaryFit::shoot`] of the model `j2` scaled by `p = (theta2(0), theta2'(0), d,
    /// friction scale)`, with the angle's sensitivity to the first `N` of `p` at each reading
    /// (`jac`), from the variational equations of Hong eq. 35b carried through the same RK4
    /// steps: one pass for what a finite-difference Jacobian took a shot per parameter for.
    fn shoot_with_sensitivities<const N: usize>(
        &self,
        j2: &Joint2,
        p: [f64; 4],
        rates: &[f64],
        out: &mut Vec<f64>,
        jac: &mut Vec<[f64; N]>,
    ) {
        out.clear();
        jac.clear();
        let mut y = Tangent::<N> {
            s: [p[0], p[1], rates[0]],
            tx: std::array::from_fn(|i| if i == 0 { 1.0 } else { 0.0 }),
            tv: std::array::from_fn(|i| if i == 1 { 1.0 } else { 0.0 }),
        };
        let h = self.dt / STEPS as f64;
        for k in 0..self.samples.len() {
            out.push(y.s[0]);
            jac.push(y.tx);
            if k + 1 == self.samples.len() {
                break;
            }
            let acc = (rates[k + 1] - rates[k]) / self.dt;
            for _ in 0..STEPS {
                y = y.step(j2, p[2], p[3], acc, h);
            }
        }
    }

    /// Joint 1's rate at each reading and ahead, and what is left of its tracking error at each
    /// reading: the reference plus the least-squares `e1 = c0 + c1 tau + sum_i c_i g_i`, where each `g_i` is the
    /// tracking loop's response (`g'' + kv g' + kp g = w`) to a disturbance `w`: the vibration's
    /// `alpha sin(omega t)` and `alpha cos(omega t)` at each frequency in the window (the
    /// partial feedback linearization of a wrong model errs in proportion to the reference's
    /// acceleration), and the loop's own transient from the window's first reading (`w = 0`
    /// from the states (1, 0) and (0, 1)). A harmonic with fixed coefficients is the steady
    /// state of the same response, but the landing changes the amplitude every period at
    /// `omega2`, one loop time constant `2 / kv`, so the harmonic leaves far more of `e1` than
    /// the filtered responses do (measured: docs/hong.md#the-closed-loops-constants-measured).
    fn tracked_joint1(&self) -> Option<(Vec<f64>, Vec<f64>, Tracking)> {
        let mut omegas: Vec<f64> = Vec::new();
        for s in &self.samples {
            if s.at.rate != 0.0 && !omegas.contains(&s.at.omega) {
                omegas.push(s.at.omega);
            }
        }
        let n = self.samples.len();
        let total = n + self.ahead.len();
        let cols = 4 + 2 * omegas.len();
        let t_end = (n - 1) as f64 * self.dt;
        let [kp, kv] = self.loop_gains;
        // each column's value and rate at each reading and ahead, the loop stepped
        // semi-implicitly
        let mut g = vec![[0.0; 2]; cols];
        g[2] = [1.0, 0.0];
        g[3] = [0.0, 1.0];
        let (mut value, mut rate) = (vec![0.0; total * cols], vec![0.0; total * cols]);
        let rows = value
            .chunks_exact_mut(cols)
            .zip(rate.chunks_exact_mut(cols));
        for ((k, at), (value, rate)) in self.references().enumerate().zip(rows) {
            g[0] = [1.0, 0.0];
            g[1] = [k as f64 * self.dt - t_end, 1.0];
            for ((v, r), gi) in value.iter_mut().zip(rate.iter_mut()).zip(&g) {
                (*v, *r) = (gi[0], gi[1]);
            }
            let (sn, cs) = at.phase.sin_cos();
            let j = omegas.iter().position(|&w| w == at.omega);
            for (i, gi) in g.iter_mut().enumerate().skip(2) {
                let w = match j {
                    Some(j) if i == 4 + 2 * j => at.alpha * sn,
                    Some(j) if i == 5 + 2 * j => at.alpha * cs,
                    _ => 0.0,
                };
                gi[1] += self.dt * (w - kv * gi[1] - kp * gi[0]);
                gi[0] += self.dt * gi[1];
            }
        }
        let mut normal = Normal::new(cols);
        for (r, s) in value.chunks_exact(cols).zip(&self.samples) {
            normal.add(r, s.e1);
        }
        let c = normal.solve()?;
        let dot = |r: &[f64]| r.iter().zip(c.iter()).map(|(a, b)| a * b).sum::<f64>();
        let rates = self
            .references()
            .zip(rate.chunks_exact(cols))
            .map(|(at, r)| at.rate + dot(r))
            .collect();
        let left = self
            .samples
            .iter()
            .zip(value.chunks_exact(cols))
            .map(|(s, r)| s.e1 - dot(r))
            .collect();
        // the loop's part of `e1` at the boundary, and the disturbance at each frequency
        let end = |r: &[f64]| {
            r[2..]
                .iter()
                .zip(c.iter().skip(2))
                .map(|(a, b)| a * b)
                .sum()
        };
        let mut disturbance = [(0.0, [0.0; 2]); 2];
        for (d, (j, &w)) in disturbance.iter_mut().zip(omegas.iter().enumerate()) {
            *d = (w, [c[4 + 2 * j], c[5 + 2 * j]]);
        }
        let tracking = Tracking {
            state: [
                end(&value[(total - 1) * cols..]),
                end(&rate[(total - 1) * cols..]),
            ],
            loop_gains: self.loop_gains,
            disturbance,
        };
        Some((rates, left, tracking))
    }

    /// Joint 1's rate at each reading and ahead, what is left of its tracking error at each
    /// reading, and its error at a boundary per unit amplitude (`b` at the last reading's
    /// frequency) where it is within [`TRACKS`]: the reference plus the least-squares `e1 = c0 +
    /// c1 tau + alpha (a sin(omega t) + b cos(omega t))`, with `a` and `b` for each frequency in
    /// the window. The harmonic is the tracking loop's response to the vibration, linear in its
    /// amplitude: a window whose amplitude changes at one frequency (a turn back at 0.25, a
    /// cruise at 1.2) misfits it with a fixed `a`, `b`.
    fn joint1(&self) -> Option<(Vec<f64>, Vec<f64>, Option<Joint1Offset>)> {
        let mut omegas: Vec<f64> = Vec::new();
        for s in &self.samples {
            if s.at.rate != 0.0 && !omegas.contains(&s.at.omega) {
                omegas.push(s.at.omega);
            }
        }
        let cols = 2 + 2 * omegas.len();
        let t_end = (self.samples.len() - 1) as f64 * self.dt;
        let mut r = vec![0.0; cols];
        let row = |k: usize, at: &Reference, r: &mut [f64]| {
            r.fill(0.0);
            r[0] = 1.0;
            r[1] = k as f64 * self.dt - t_end;
            if let Some(j) = omegas.iter().position(|&w| w == at.omega) {
                let (sn, cs) = at.phase.sin_cos();
                r[2 + 2 * j] = at.alpha * sn;
                r[3 + 2 * j] = at.alpha * cs;
            }
        };
        let mut normal = Normal::new(cols);
        for (k, s) in self.samples.iter().enumerate() {
            row(k, &s.at, &mut r);
            normal.add(&r, s.e1);
        }
        let c = normal.solve()?;
        let mut rates = Vec::with_capacity(self.samples.len() + self.ahead.len());
        let mut left = Vec::with_capacity(self.samples.len());
        for (k, at) in self.references().enumerate() {
            row(k, at, &mut r);
            let harmonic = omegas.iter().position(|&w| w == at.omega).map_or(0.0, |j| {
                let (sn, cs) = at.phase.sin_cos();
                at.alpha * at.omega * (c[2 + 2 * j] * cs - c[3 + 2 * j] * sn)
            });
            rates.push(at.rate + c[1] + harmonic);
            if let Some(s) = self.samples.get(k) {
                left.push(s.e1 - r.iter().zip(c.iter()).map(|(a, b)| a * b).sum::<f64>());
            }
        }
        let last = self.samples.back()?.at;
        let joint1 = omegas
            .iter()
            .position(|&w| w == last.omega)
            .map(|j| Joint1Offset {
                omega: last.omega,
                per_alpha: c[3 + 2 * j],
                alpha: last.alpha,
            })
            .filter(|o| o.per_alpha.abs() * o.omega <= TRACKS);
        Some((rates, left, joint1))
    }

    /// The fit at the boundary that ends the references `ahead` (at the last reading where
    /// there are none), on the model `j2`; with `free`, `d` and the friction scale are fitted as
    /// well, and joint 1's tracking error is taken as its loop's response. Where the free fit
    /// finds the model right to within what the fit tells on the right model ([`D_BAND`],
    /// [`FRICTION_BAND`]), the model stands and the boundary is fitted as without feedback (the
    /// open loop's estimate, from the same readings).
    ///
    /// A plant that applies each command `D` control periods after it is given follows the
    /// reference `D` periods late: each reading is paired with the reference the plant is
    /// following then, and the decision made now starts the plant's next period `D` periods
    /// from now, at the boundary that ends `ahead` (the reference's last `D` instants). Joint 1
    /// moves there as the reference plus the fitted tracking error, both known, so the fitted
    /// state is carried to that boundary by the same model. Paired with the current reference
    /// instead, joint 1 reads `alpha D dt sin(omega t)` off it at a vibration's phase, which
    /// the fit takes for tracking error and for joint 2's motion, and the state it returns is
    /// `D` periods short of the boundary where its decision acts.
    pub(super) fn fit(&mut self, j2: &Joint2, free: bool, ahead: &[Reference]) -> Option<Fit> {
        self.ahead.clear();
        self.ahead.extend_from_slice(ahead);
        let n = self.samples.len();
        if n < 8 {
            return None;
        }
        // drop whole periods from the front beyond the span
        let mut guess = self.start.unwrap_or([self.samples[0].psi, 0.0]);
        if n > self.max_samples {
            let excess = n - self.max_samples;
            // the last boundary among them, the new first reading
            if let Some(b) = (1..=excess).rev().find(|&k| self.samples[k].at.boundary) {
                let count = self
                    .samples
                    .iter()
                    .take(b + 1)
                    .filter(|s| s.at.boundary)
                    .count();
                // the free fit takes its state from its own last motion (`boundaries`); the
                // open loop shoots the model to it from the old one on the reference's rates
                if !free {
                    let model = self.model(j2, [self.d, self.friction_scale]);
                    let rates: Vec<f64> =
                        self.samples.iter().take(b + 1).map(|s| s.at.rate).collect();
                    let [x, v, _] = *self.shoot(&model, guess, &rates, &mut Vec::new()).last()?;
                    guess = [x, v];
                }
                self.samples.drain(..b);
                self.boundaries
                    .drain(..(count - 1).min(self.boundaries.len()));
                self.start = Some(guess);
            }
        }
        let model = [j2.d, 1.0];
        let (fit, start, boundaries) = if free {
            let guess = self.boundaries.first().copied().unwrap_or(guess);
            let (fitted, start, boundaries) =
                self.solve(j2, guess, [self.d, self.friction_scale], true)?;
            // carried to the next boundary's free fit, whichever fit is used here
            self.d = fitted.d;
            self.friction_scale = fitted.friction_scale;
            let friction = j2.f_v > 0.0 || j2.f_c > 0.0;
            let stands = (fitted.d / j2.d - 1.0).abs() <= D_BAND
                && (!friction || (fitted.friction_scale - 1.0).abs() <= FRICTION_BAND);
            if stands {
                self.solve(j2, start, model, false)?
            } else {
                (fitted, start, boundaries)
            }
        } else {
            let (mut fit, start, boundaries) = self.solve(j2, guess, model, false)?;
            let quiet = fit.end.rms <= QUIET * self.count / 12f64.sqrt();
            if j2.passive() && fit.joint1.is_some() && quiet {
                fit.x[0] += fit.end.offset;
            }
            (fit, start, boundaries)
        };
        self.start = Some(start);
        self.boundaries = boundaries;
        Some(fit)
    }

    /// Gauss-Newton from `guess` and the parameters `p = (d, friction scale)` (fitted with
    /// `free`, else held), joint 1 by [`BoundaryFit::tracked_joint1`] with `free`, else by
    /// [`BoundaryFit::joint1`]; the fit, the state at the window's first reading, and joint 2's
    /// momentum form at each boundary of the window. With `free`, `guess` is in momentum form:
    /// joint 1 runs up to 0.16 rad/s off its reference at a boundary on a wrong model (link-2
    /// inertia, mass +20 %, COM -20 %), and `theta2'` there depends on how the window's fit of
    /// joint 1 places that rate, the momentum does not.
    fn solve(
        &self,
        j2: &Joint2,
        guess: [f64; 2],
        params: [f64; 2],
        free: bool,
    ) -> Option<(Fit, [f64; 2], Vec<[f64; 2]>)> {
        let n = self.samples.len();
        let (rates, left, tracking, joint1) = if free {
            let (rates, left, tracking) = self.tracked_joint1()?;
            (rates, left, Some(tracking), None)
        } else {
            let (rates, left, joint1) = self.joint1()?;
            (rates, left, None, joint1)
        };
        let q: Vec<f64> = self
            .samples
            .iter()
            .zip(&left)
            .map(|(s, e)| s.psi + (1.0 + j2.d * s.psi.cos()) * e)
            .collect();
        let friction = j2.f_v > 0.0 || j2.f_c > 0.0;
        let mut p = [guess[0], guess[1], params[0], params[1]];
        if free {
            p[1] -= (1.0 + params[0] * guess[0].cos()) * rates[0];
        }
        match (free, friction) {
            (false, _) => self.gauss_newton::<2>(j2, &mut p, &rates, &q),
            (true, false) => self.gauss_newton::<3>(j2, &mut p, &rates, &q),
            (true, true) => self.gauss_newton::<4>(j2, &mut p, &rates, &q),
        }?;
        if !p.iter().all(|v| v.is_finite()) || p[2] <= 0.0 {
            return None;
        }
        let model = self.model(j2, [p[2], p[3]]);
        let mut sim = Vec::new();
        let states = self.shoot(&model, [p[0], p[1]], &rates, &mut sim);
        let squares = q.iter().zip(&sim).map(|(q, y)| (q - y) * (q - y));
        let rms = (squares.sum::<f64>() / n as f64).sqrt();
        // the last reading is a boundary; joint 2 keeps the momentum `theta2' + (1 + d cos
        // theta2) theta1'` once joint 1 is held there
        let momentum = |s: &[f64; 3]| [s[0], s[1] + (1.0 + model.d * s[0].cos()) * s[2]];
        let end = momentum(states.last()?);
        let fit = Fit {
            x: end,
            d: p[2],
            friction_scale: if free { p[3].max(0.0) } else { p[3] },
            rms,
            tracking,
            joint1,
            end: self.end_residual(&q, &sim),
        };
        let boundaries = states.iter().map(momentum).collect();
        Some((fit, [p[0], p[1]], boundaries))
    }

    /// The residuals `q - sim` over the window's last [`END_SPAN`], as [`EndResidual`].
    fn end_residual(&self, q: &[f64], sim: &[f64]) -> EndResidual {
        let n = q.len();
        let w = ((END_SPAN / self.dt).round() as usize).clamp(2, n);
        let points = || (n - w..n).map(|k| ((k as f64 - (n - 1) as f64) * self.dt, q[k] - sim[k]));
        let wf = w as f64;
        let (st, sr) = points().fold((0.0, 0.0), |(a, b), (t, r)| (a + t, b + r));
        let (stt, str_) = points().fold((0.0, 0.0), |(a, b), (t, r)| (a + t * t, b + t * r));
        let slope = (wf * str_ - st * sr) / (wf * stt - st * st);
        let offset = (sr - slope * st) / wf;
        let squares: f64 = points()
            .map(|(t, r)| (r - offset - slope * t).powi(2))
            .sum();
        EndResidual {
            offset,
            rms: (squares / wf).sqrt(),
        }
    }

    /// Up to three Gauss-Newton steps of the first `N` of `p = (theta2(0), theta2'(0), d,
    /// friction scale)` (the others held) against the readings `q`, joint 1 at `rates`; `None`
    /// where the normal equations are singular.
    fn gauss_newton<const N: usize>(
        &self,
        j2: &Joint2,
        p: &mut [f64; 4],
        rates: &[f64],
        q: &[f64],
    ) -> Option<()> {
        // what a step of each parameter must be under for the fit to have converged
        let scales = [1e-6, 1e-5, 1e-4 * p[2].max(1e-3), 1e-3];
        let (mut sim, mut jac) = (Vec::new(), Vec::<[f64; N]>::new());
        for _ in 0..3 {
            self.shoot_with_sensitivities(j2, *p, rates, &mut sim, &mut jac);
            let mut normal = Normal::new(N);
            for ((g, y), q) in jac.iter().zip(&sim).zip(q) {
                normal.add(g, q - y);
            }
            let delta = normal.solve()?;
            for (p, d) in p.iter_mut().zip(delta.iter()) {
                *p += d;
            }
            if delta.iter().zip(&scales).all(|(d, s)| d.abs() < 0.01 * s) {
                break;
            }
        }
        Some(())
    }

    fn model(&self, j2: &Joint2, p: [f64; 2]) -> Joint2 {
        Joint2 {
            d: p[0],
            f_v: j2.f_v * p[1],
            f_c: j2.f_c * p[1],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A steady acceleration `a` the fit lacks leaves the readings `(a / 2)(t^2 - T t + T^2 / 6)`
    /// off its best line over a window of `T`: at the end `a T^2 / 12`, of which the line over
    /// the last `w` reads all but `a w^2 / 12` (the same bend over `w`).
    #[test]
    fn end_residual_reads_a_steady_accelerations_bend() {
        let (dt, span, a) = (1e-3, 3.0, 1e-4);
        let fit = BoundaryFit::new(dt, span, TAU / 24_000.0, 1.0, [400.0, 40.0]);
        let n = (span / dt).round() as usize + 1;
        let t_end = (n - 1) as f64 * dt;
        let q: Vec<f64> = (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                0.5 * a * (t * t - t_end * t + t_end * t_end / 6.0)
            })
            .collect();
        let end = fit.end_residual(&q, &vec![0.0; n]);
        let expected = a * (t_end * t_end - END_SPAN * END_SPAN) / 12.0;
        assert!(
            (end.offset - expected).abs() < 1e-3 * expected,
            "{end:?} {expected}"
        );
        // a parabola's scatter about its best line over `w`: `(a / 2) w^2 / sqrt 180`
        let scatter = 0.5 * a * END_SPAN * END_SPAN / 180f64.sqrt();
        assert!(
            (end.rms - scatter).abs() < 1e-2 * scatter,
            "{end:?} {scatter}"
        );
    }
}
