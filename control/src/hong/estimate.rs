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

use super::landing::Joint2;
use std::collections::VecDeque;

/// One control period's reading and reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    pub psi: f64,
    /// Joint 1's tracking error `theta1 - theta1_ref`, measured.
    pub e1: f64,
    /// The reference's `theta1'`, the vibration's phase `omega t` and frequency.
    pub rate: f64,
    pub phase: f64,
    pub omega: f64,
    /// Whether a vibration period starts here.
    pub boundary: bool,
}

/// The fit at a boundary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// `(theta2, theta2')` at the boundary (joint 1 at rest there).
    pub x: [f64; 2],
    /// The coupling and friction scale fitted (or the model's).
    pub d: f64,
    pub friction_scale: f64,
    /// RMS of the readings about the fitted motion, rad.
    pub rms: f64,
}

pub struct BoundaryFit {
    samples: VecDeque<Sample>,
    /// The state at the window's first reading, from the last fit.
    start: Option<[f64; 2]>,
    /// The fitted parameters, carried from fit to fit.
    d: f64,
    friction_scale: f64,
    max_samples: usize,
    dt: f64,
}

impl BoundaryFit {
    /// Keeps the whole periods of at most `span` seconds of readings.
    pub fn new(dt: f64, span: f64, d: f64) -> Self {
        BoundaryFit {
            samples: VecDeque::new(),
            start: None,
            d,
            friction_scale: 1.0,
            max_samples: (span / dt).round() as usize,
            dt,
        }
    }

    /// Starts a window at the last reading (a boundary whose state is `x`).
    pub fn restart(&mut self, x: [f64; 2]) {
        let last = self.samples.back().copied();
        self.samples.clear();
        self.samples.extend(last);
        self.start = Some(x);
    }

    pub fn push(&mut self, s: Sample) {
        self.samples.push_back(s);
    }

    pub fn span(&self) -> f64 {
        self.samples.len().saturating_sub(1) as f64 * self.dt
    }

    /// The model `j2` shot from `x0` through the window, joint 1 at the rates `rates`: the
    /// simulated angle at each reading and the state `(theta2, theta2', theta1')` at each boundary.
    fn shoot(&self, j2: &Joint2, x0: [f64; 2], rates: &[f64], out: &mut Vec<f64>) -> Vec<[f64; 3]> {
        out.clear();
        let mut boundaries = Vec::new();
        let mut s = [x0[0], x0[1], rates[0]];
        let h = self.dt / 4.0;
        for (k, sample) in self.samples.iter().enumerate() {
            out.push(s[0]);
            if sample.boundary {
                boundaries.push(s);
            }
            if k + 1 == self.samples.len() {
                break;
            }
            s = j2.rk4(s, (rates[k + 1] - rates[k]) / self.dt, h, 4);
        }
        boundaries
    }

    /// Joint 1's rate at each reading, and what is left of its tracking error: the reference
    /// plus the least-squares `e1 = c0 + c1 tau + a sin(omega t) + b cos(omega t)`, with `a`
    /// and `b` for each frequency in the window.
    fn joint1(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let mut omegas: Vec<f64> = Vec::new();
        for s in &self.samples {
            if s.rate != 0.0 && !omegas.contains(&s.omega) {
                omegas.push(s.omega);
            }
        }
        let cols = 2 + 2 * omegas.len();
        let t_end = (self.samples.len() - 1) as f64 * self.dt;
        let row = |k: usize, s: &Sample| {
            let mut r = nalgebra::DVector::<f64>::zeros(cols);
            r[0] = 1.0;
            r[1] = k as f64 * self.dt - t_end;
            if let Some(j) = omegas.iter().position(|&w| w == s.omega) {
                let (sn, cs) = s.phase.sin_cos();
                r[2 + 2 * j] = sn;
                r[3 + 2 * j] = cs;
            }
            r
        };
        let mut ata = nalgebra::DMatrix::<f64>::zeros(cols, cols);
        let mut atb = nalgebra::DVector::<f64>::zeros(cols);
        for (k, s) in self.samples.iter().enumerate() {
            let r = row(k, s);
            ata += &r * r.transpose();
            atb += &r * s.e1;
        }
        let c = ata.cholesky()?.solve(&atb);
        let mut rates = Vec::with_capacity(self.samples.len());
        let mut left = Vec::with_capacity(self.samples.len());
        for (k, s) in self.samples.iter().enumerate() {
            let r = row(k, s);
            let harmonic = omegas.iter().position(|&w| w == s.omega).map_or(0.0, |j| {
                let (sn, cs) = s.phase.sin_cos();
                s.omega * (c[2 + 2 * j] * cs - c[3 + 2 * j] * sn)
            });
            rates.push(s.rate + c[1] + harmonic);
            left.push(s.e1 - r.dot(&c));
        }
        Some((rates, left))
    }

    /// The fit at the last reading (a boundary), on the model `j2`; with `free`, `d` and the
    /// friction scale are fitted as well.
    pub fn fit(&mut self, j2: &Joint2, free: bool) -> Option<Fit> {
        let n = self.samples.len();
        if n < 8 {
            return None;
        }
        // drop whole periods from the front beyond the span
        let mut guess = self.start.unwrap_or([self.samples[0].psi, 0.0]);
        if n > self.max_samples {
            let model = self.model(j2, [self.d, self.friction_scale]);
            let mut sim = Vec::new();
            let rates: Vec<f64> = self.samples.iter().map(|s| s.rate).collect();
            let states = self.shoot(&model, guess, &rates, &mut sim);
            let excess = n - self.max_samples;
            let mut b = 0;
            for k in 1..=excess {
                if self.samples[k].boundary {
                    b = k;
                }
            }
            if b > 0 {
                let count = self
                    .samples
                    .iter()
                    .take(b + 1)
                    .filter(|s| s.boundary)
                    .count();
                guess = [states[count - 1][0], states[count - 1][1]];
                self.samples.drain(..b);
            }
        }
        let n = self.samples.len();
        let (rates, left) = self.joint1()?;
        let q: Vec<f64> = self
            .samples
            .iter()
            .zip(&left)
            .map(|(s, e)| s.psi + (1.0 + j2.d * s.psi.cos()) * e)
            .collect();
        let friction = j2.f_v > 0.0 || j2.f_c > 0.0;
        let np = match (free, friction) {
            (false, _) => 2,
            (true, false) => 3,
            (true, true) => 4,
        };
        let mut p = [guess[0], guess[1], self.d, self.friction_scale];
        let steps = [1e-6, 1e-5, 1e-4 * self.d.max(1e-3), 1e-3];
        let (mut sim, mut sim_h) = (Vec::new(), Vec::new());
        let residuals =
            |sim: &[f64]| -> Vec<f64> { q.iter().zip(sim).map(|(q, y)| q - y).collect() };
        for _ in 0..3 {
            let model = self.model(j2, [p[2], p[3]]);
            self.shoot(&model, [p[0], p[1]], &rates, &mut sim);
            let r = residuals(&sim);
            let mut cols = Vec::with_capacity(np);
            for i in 0..np {
                let mut q = p;
                q[i] += steps[i];
                let model = self.model(j2, [q[2], q[3]]);
                self.shoot(&model, [q[0], q[1]], &rates, &mut sim_h);
                cols.push(
                    sim_h
                        .iter()
                        .zip(&sim)
                        .map(|(a, b)| (a - b) / steps[i])
                        .collect::<Vec<_>>(),
                );
            }
            let mut ata = nalgebra::DMatrix::<f64>::zeros(np, np);
            let mut atr = nalgebra::DVector::<f64>::zeros(np);
            for i in 0..np {
                atr[i] = cols[i].iter().zip(&r).map(|(a, b)| a * b).sum();
                for j in 0..np {
                    ata[(i, j)] = cols[i].iter().zip(&cols[j]).map(|(a, b)| a * b).sum();
                }
            }
            let delta = ata.cholesky()?.solve(&atr);
            for i in 0..np {
                p[i] += delta[i];
            }
            if delta.iter().zip(&steps).all(|(d, s)| d.abs() < 0.01 * s) {
                break;
            }
        }
        if !p.iter().all(|v| v.is_finite()) || p[2] <= 0.0 {
            return None;
        }
        let model = self.model(j2, [p[2], p[3]]);
        let states = self.shoot(&model, [p[0], p[1]], &rates, &mut sim);
        let r = residuals(&sim);
        let rms = (r.iter().map(|e| e * e).sum::<f64>() / n as f64).sqrt();
        // the last reading is a boundary; joint 2 keeps the momentum `theta2' + (1 + d cos
        // theta2) theta1'` once joint 1 is held there
        let end = *states.last()?;
        let end = [end[0], end[1] + (1.0 + model.d * end[0].cos()) * end[2]];
        self.start = Some([p[0], p[1]]);
        if free {
            self.d = p[2];
            self.friction_scale = p[3].max(0.0);
        }
        Some(Fit {
            x: end,
            d: self.d,
            friction_scale: self.friction_scale,
            rms,
        })
    }

    fn model(&self, j2: &Joint2, p: [f64; 2]) -> Joint2 {
        Joint2 {
            d: p[0],
            f_v: j2.f_v * p[1],
            f_c: j2.f_c * p[1],
        }
    }
}
