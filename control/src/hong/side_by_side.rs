//! `HongAveraging`: a fixed vibration with the averaged system (Hong eq. 32, 38) integrated
//! beside the arm, for the phase portraits of Hong Figs. 2-4 and 9 and a measure of how far the
//! once-per-period samples of the full motion stray from the averaged prediction.

use super::averaging::{Averaged, Phase, frequency_warning};
use super::controller::Gains;
use super::linearization::torque;
use super::vibration::Vibration;
use crate::interface::{BrakeCommand, Command, Controller, Measurement, Report, ReportValue};
use crate::model::{ArmModel, ArmState};

/// A fixed vibration of joint 1 beside the averaged system (Hong eq. 32, 38); `kind =
/// "hong_averaging"`.
pub struct HongAveraging {
    model: ArmModel,
    gains: Gains,
    phi_d: f64,
    vibration: Vibration,
    averaged: Averaged,
    dt: f64,
    /// The averaged state now (`None` until the first step).
    y: Option<[f64; 2]>,
    /// The averaged state at each period boundary, with its control period.
    at_boundaries: Vec<(usize, [f64; 2])>,
    k: usize,
    /// The deviation over which the run says the averaged model fails, rad.
    bound: f64,
    phi_ref: f64,
    /// This step's trace values (see `channels`).
    recorded: [f64; 6],
}

impl HongAveraging {
    /// Holds joint 1 at `phi_d` (rad) under `gains` and vibrates it at `alpha` (rad/s) and `omega`
    /// (rad/s) from the first step; `dt` is the control period (s), `bound` the deviation of the
    /// once-per-period samples from the averaged prediction over which the averaged model fails
    /// (rad).
    pub fn new(
        model: ArmModel,
        gains: Gains,
        phi_d: f64,
        alpha: f64,
        omega: f64,
        dt: f64,
        bound: f64,
    ) -> Self {
        let mut vibration = Vibration::new(dt);
        vibration.set(alpha, omega);
        let f = |b: f64| b / model.m22;
        let averaged = Averaged {
            d: model.d(),
            alpha,
            f_v: f(model.joint2.viscous),
            f_c: f(model.joint2.coulomb),
        };
        HongAveraging {
            model,
            gains,
            phi_d,
            vibration,
            averaged,
            dt,
            y: None,
            at_boundaries: Vec::new(),
            k: 0,
            bound,
            phi_ref: phi_d,
            recorded: [0.0; 6],
        }
    }

    fn phase(&self) -> Phase {
        let v = &self.vibration;
        Phase {
            d: self.model.d(),
            alpha: v.alpha,
            omega: v.omega,
            tau: v.phase(),
        }
    }
}

impl Controller for HongAveraging {
    fn channels(&self) -> Vec<String> {
        ["phi_ref", "boundary", "y1", "y2", "avg_psi", "avg_psi_dot"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let y = match self.y {
            // the averaged state the measured one stands for (SPEC §6's initial correction)
            None => self.phase().to_averaged([m.psi, m.psi_dot]),
            Some(y) => y,
        };
        self.y = Some(y);
        let boundary = self.vibration.j == 0;
        if boundary {
            self.at_boundaries.push((self.k, y));
        }
        let x = self.phase().to_full(y);
        let v = &self.vibration;
        let g = self.gains;
        self.phi_ref = self.phi_d + v.offset();
        let u = v.acceleration()
            + g.kv * (v.rate_backward() - m.phi_dot)
            + g.kp * (self.phi_ref - m.phi);
        let s = ArmState {
            phi: m.phi,
            psi: m.psi,
            phi_dot: m.phi_dot,
            psi_dot: m.psi_dot,
        };
        let tau = torque(&self.model, &s, u, v.rate());
        self.recorded = [
            self.phi_ref,
            if boundary { 1.0 } else { 0.0 },
            y[0],
            y[1],
            x[0],
            x[1],
        ];
        self.vibration.advance();
        self.y = Some(self.averaged.step(y, self.dt));
        self.k += 1;
        Command {
            torque: tau,
            torque2: 0.0,
            brake: BrakeCommand::Release,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        values.extend(self.recorded);
    }

    fn phase(&self) -> &'static str {
        "vibrate"
    }

    fn report(&self, truth: &[ArmState], _control_period: f64) -> Report {
        let mut r = Report::default();
        let ph = Phase {
            tau: 0.0,
            ..self.phase()
        };
        let (mut worst, mut worst_raw, mut worst_t) = (0.0f64, 0.0f64, 0.0);
        for &(k, y) in &self.at_boundaries {
            let Some(s) = truth.get(k) else { continue };
            let e = (s.psi - ph.to_full(y)[0]).abs();
            if e > worst {
                worst = e;
                worst_t = k as f64 * self.dt;
            }
            worst_raw = worst_raw.max((s.psi - y[0]).abs());
        }
        r.number("averaging_deviation", worst);
        r.number("averaging_deviation_at", worst_t);
        r.number("averaging_deviation_uncorrected", worst_raw);
        r.number("periods", self.at_boundaries.len() as f64);
        let holds = worst <= self.bound;
        r.push("averaged_model_holds", ReportValue::Bool(holds));
        let warning = frequency_warning(self.model.d(), self.averaged.alpha, self.vibration.omega);
        let verdict = match (holds, &warning) {
            (true, None) => {
                format!("the averaged model holds: once-per-period samples within {worst:.4} rad")
            }
            (true, Some(w)) => format!("the averaged model held ({worst:.4} rad) although {w}"),
            (false, w) => format!(
                "the averaged model fails: once-per-period samples stray {worst:.4} rad (over {:.4}) at t = {worst_t:.3} s{}",
                self.bound,
                w.as_ref().map_or(String::new(), |w| format!("; {w}"))
            ),
        };
        r.text("verdict", verdict);
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hong::sim;
    use std::f64::consts::PI;

    fn deviation(alpha: f64, omega: f64, psi0: f64, duration: f64) -> (f64, f64) {
        let model = sim::hong_arm().model();
        let gains = Gains {
            kp: 400.0,
            kv: 40.0,
        };
        let mut c = HongAveraging::new(model, gains, 0.0, alpha, omega, 1e-3, 0.05);
        let truth = sim::run(
            &model,
            &mut c,
            ArmState {
                psi: psi0,
                ..Default::default()
            },
            1e-3,
            duration,
        );
        let r = c.report(&truth, 1e-3);
        let n = |k| match r.get(k) {
            Some(ReportValue::Number(x)) => *x,
            _ => panic!(),
        };
        (
            n("averaging_deviation"),
            n("averaging_deviation_uncorrected"),
        )
    }

    #[test]
    fn fig2_averaging_holds_at_4pi_and_fig4_fails_at_2_rad_s() {
        let (good, raw) = deviation(0.5, 4.0 * PI, 0.5, 20.0);
        println!("4 pi: {good} (uncorrected {raw})");
        assert!(good < 0.05);
        let (bad, _) = deviation(1.0, 2.0, -1.0, 20.0);
        println!("2 rad/s: {bad}");
        assert!(bad > 0.3);
    }
}
