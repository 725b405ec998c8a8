//! `HongVibration`: joint 1 to its set point, then vibrated by the pattern machine until joint 2
//! lands (Hong Sec. III), everything through the partial feedback linearization.

use super::averaging::{Averaged, Phase, frequency_warning};
use super::linearization::torque;
use super::machine::{Decision, Machine, Settings, Step};
use super::unfilter::Unfilter;
use super::vibration::Vibration;
use crate::interface::{BrakeCommand, Command, Controller, Measurement, Report, ReportValue};
use crate::model::{ArmModel, ArmState};
use std::f64::consts::{PI, TAU};

/// Joint-1 tracking `u = theta1d'' + kv (theta1d' - theta1') + kp (theta1d - theta1)`
/// (Hong Sec. III-A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    pub kp: f64,
    pub kv: f64,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// The controller's model (it may differ from the plant).
    pub model: ArmModel,
    pub gains: Gains,
    pub phi_d: f64,
    pub target_psi: f64,
    /// Joint 2's rate at the target: 0 for a landing, else a phase-plane point (Hong Fig. 10).
    pub target_psi_dot: f64,
    /// When the vibration starts (joint 1 is held at `phi_d` before).
    pub t_start: f64,
    pub settings: Settings,
    /// Joint 2 has friction in the plant: final errors are read once it has come to rest.
    pub passive: bool,
    /// The cut-off of a first-order low-pass on the angle sensors that the controller undoes
    /// (`None`: readings are taken as they come).
    pub unfilter_hz: Option<f64>,
}

#[derive(Clone, Debug, PartialEq)]
struct Switch {
    t: f64,
    step: Step,
    alpha: f64,
    omega: f64,
}

pub struct HongVibration {
    plan: Plan,
    unfilter: Option<Unfilter>,
    vibration: Vibration,
    machine: Option<Machine>,
    /// Control periods so far.
    k: usize,
    k_start: usize,
    boundary_due: bool,
    /// `theta2` at the last period boundary.
    last_psi: f64,
    /// Joint 2's averaged state estimated at the last boundary (for the trace).
    y: [f64; 2],
    stopped: Option<(usize, f64)>,
    started: Option<f64>,
    schedule: Vec<Switch>,
    warnings: Vec<String>,
    failure: Option<String>,
    // the last step's values, for the trace
    phi_ref: f64,
    u: f64,
    at_boundary: bool,
}

impl HongVibration {
    pub fn new(plan: Plan, control_period: f64) -> Self {
        let k_start = (plan.t_start / control_period).round() as usize;
        HongVibration {
            unfilter: plan.unfilter_hz.map(|fc| Unfilter::new(fc, control_period)),
            vibration: Vibration::new(control_period),
            machine: None,
            k: 0,
            k_start,
            boundary_due: false,
            last_psi: 0.0,
            // The averaged state is first known at the first boundary of the vibration.
            y: [f64::NAN; 2],
            stopped: None,
            started: None,
            schedule: Vec::new(),
            warnings: Vec::new(),
            failure: None,
            phi_ref: plan.phi_d,
            u: 0.0,
            at_boundary: false,
            plan,
        }
    }

    fn d(&self) -> f64 {
        self.plan.model.d()
    }

    /// Joint 2's state at a boundary: the angle as measured, the rate from the angle's change
    /// over the period just ended (a backward difference over 1 ms is far too coarse for the
    /// encoder). Over a period the mean of `theta2'` is `y2 (1 - (alpha d / omega) sin y1)`: the
    /// ripple `alpha (1 + d cos theta2) sin(omega t)` of Hong eq. 29 correlates with the drift
    /// of `theta2` across the period. The mean stands for the period's middle; the averaged
    /// system carries it to the end.
    fn boundary_state(&self, m: &Measurement) -> [f64; 2] {
        let v = &self.vibration;
        let period = v.period();
        let ph = Phase {
            d: self.d(),
            alpha: v.alpha,
            omega: v.omega,
            tau: 0.0,
        };
        let y1 = ph.to_averaged([m.psi, 0.0])[0];
        let mean = (m.psi - self.last_psi) / period;
        let y2_mid = mean / (1.0 - v.alpha * self.d() / v.omega * y1.sin());
        let sys = Averaged {
            d: self.d(),
            alpha: v.alpha,
            f_v: self.plan.settings.f_v,
            f_c: self.plan.settings.f_c,
        };
        let y2 = y2_mid + 0.5 * period * sys.derivative([y1, y2_mid])[1];
        [m.psi, ph.to_full([y1, y2])[1]]
    }

    fn apply(&mut self, t: f64, decision: Decision) {
        let Some(machine) = &self.machine else { return };
        let step = machine.step();
        match decision {
            Decision::Stop => {
                self.vibration.stop();
                self.stopped = Some((self.k, t));
                self.schedule.push(Switch {
                    t,
                    step,
                    alpha: 0.0,
                    omega: 0.0,
                });
            }
            Decision::Vibrate { alpha, omega } => {
                self.vibration.set(alpha, omega);
                let changed = self.schedule.last().is_none_or(|s| {
                    s.step != step || s.alpha != alpha || s.omega != self.vibration.omega
                });
                if changed {
                    self.schedule.push(Switch {
                        t,
                        step,
                        alpha,
                        omega: self.vibration.omega,
                    });
                }
                if let Some(w) = frequency_warning(self.d(), alpha, self.vibration.omega)
                    && self.warnings.len() < 8
                {
                    self.warnings
                        .push(format!("t = {t:.3} s ({}): {w}", step.name()));
                }
            }
        }
    }

    fn start(&mut self, m: &Measurement) {
        self.started = Some(m.t);
        let x0 = [m.psi, m.psi_dot];
        match Machine::new(
            self.plan.settings,
            x0,
            self.plan.target_psi,
            self.plan.target_psi_dot,
        ) {
            Ok(machine) => {
                let decision = machine.decision();
                self.machine = Some(machine);
                self.apply(m.t, decision);
            }
            Err(e) => {
                self.failure = Some(e);
                self.stopped = Some((self.k, m.t));
            }
        }
        self.last_psi = m.psi;
    }

    fn vibrating(&self) -> bool {
        self.machine.is_some() && self.stopped.is_none()
    }
}

impl Controller for HongVibration {
    fn channels(&self) -> Vec<String> {
        ["phi_ref", "u", "alpha", "omega", "boundary", "y1", "y2"]
            .map(String::from)
            .to_vec()
    }

    fn step(&mut self, m: &Measurement) -> Command {
        let m = &match &mut self.unfilter {
            Some(u) => u.apply(m),
            None => *m,
        };
        self.at_boundary = false;
        if self.started.is_none() && self.k >= self.k_start {
            self.start(m);
            self.at_boundary = true;
        } else if self.boundary_due && self.vibrating() {
            let x = self.boundary_state(m);
            let machine = self.machine.as_mut().expect("vibrating");
            let decision = machine.on_boundary(m.t, x);
            let v = &self.vibration;
            self.y = Phase {
                d: self.plan.model.d(),
                alpha: v.alpha,
                omega: v.omega,
                tau: 0.0,
            }
            .to_averaged(x);
            self.apply(m.t, decision);
            self.last_psi = m.psi;
            self.at_boundary = true;
        }
        let v = &self.vibration;
        let g = self.plan.gains;
        self.phi_ref = self.plan.phi_d + v.offset();
        self.u = v.acceleration()
            + g.kv * (v.rate_backward() - m.phi_dot)
            + g.kp * (self.phi_ref - m.phi);
        let s = ArmState {
            phi: m.phi,
            psi: m.psi,
            phi_dot: m.phi_dot,
            psi_dot: m.psi_dot,
        };
        let tau = torque(&self.plan.model, &s, self.u, v.rate());
        self.boundary_due = self.vibrating() && self.vibration.advance();
        self.k += 1;
        Command {
            torque: tau,
            brake: BrakeCommand::Release,
        }
    }

    fn record(&self, values: &mut Vec<f64>) {
        let v = &self.vibration;
        values.extend([
            self.phi_ref,
            self.u,
            v.alpha,
            v.omega,
            if self.at_boundary { 1.0 } else { 0.0 },
            self.y[0],
            self.y[1],
        ]);
    }

    fn phase(&self) -> &'static str {
        match (&self.machine, self.stopped) {
            (_, Some(_)) => "hold",
            (Some(m), None) => m.step().name(),
            (None, None) => "position",
        }
    }

    fn report(&self, truth: &[ArmState], _control_period: f64) -> Report {
        let mut r = Report::default();
        let landing = self
            .machine
            .as_ref()
            .map_or(self.plan.target_psi, Machine::landing_angle);
        let history = self
            .machine
            .as_ref()
            .map(|m| m.history.clone())
            .unwrap_or_default();
        r.text("pattern", history.first().map_or("direct", |p| p.name()));
        r.push(
            "patterns",
            ReportValue::List(
                history
                    .iter()
                    .map(|p| ReportValue::Text(p.name().into()))
                    .collect(),
            ),
        );
        r.number("landing_angle", landing);
        let landed = self.stopped.is_some()
            && self.failure.is_none()
            && self
                .machine
                .as_ref()
                .is_some_and(|m| m.rounds <= self.plan.settings.max_rounds);
        r.push("landed", ReportValue::Bool(landed));
        if let Some(f) = &self.failure {
            r.text("failure", f.clone());
        }
        let (k_stop, t_stop) = match self.stopped {
            Some(s) => s,
            None => (truth.len().saturating_sub(1), f64::NAN),
        };
        if let Some(at_stop) = truth.get(k_stop) {
            // a passive joint coasts to rest on its friction; a free one keeps its rate
            // a moving target (Hong Fig. 10) is scored where it is reached
            let moving_target = self.plan.target_psi_dot != 0.0;
            let k_rest = if self.plan.passive && !moving_target {
                (k_stop..truth.len())
                    .find(|&k| truth[k].psi_dot.abs() < 1e-4)
                    .unwrap_or(truth.len() - 1)
            } else {
                k_stop
            };
            let end = truth[k_rest];
            let wrap = |e: f64| (e + PI).rem_euclid(TAU) - PI;
            let mut fe = Report::default();
            fe.number("phi", end.phi - self.plan.phi_d);
            fe.number("psi", wrap(end.psi - self.plan.target_psi));
            if moving_target {
                fe.number("psi_dot", end.psi_dot - self.plan.target_psi_dot);
            }
            r.push("final_error", ReportValue::Map(fe));
            r.number("landing_velocity", at_stop.psi_dot);
            r.number("landing_psi", at_stop.psi);
            if self.plan.passive && !moving_target {
                r.push("at_rest", ReportValue::Bool(end.psi_dot.abs() < 1e-4));
            }
        }
        r.number("time_to_target", t_stop - self.started.unwrap_or(f64::NAN));
        if let Some(m) = &self.machine {
            r.number("rounds", m.rounds as f64);
            let start_overs = m
                .events
                .iter()
                .map(|&(why, t)| {
                    let mut e = Report::default();
                    e.number("t", t).text("why", why.name());
                    ReportValue::Map(e)
                })
                .collect();
            r.push("start_overs", ReportValue::List(start_overs));
        }
        let schedule = self
            .schedule
            .iter()
            .map(|s| {
                let mut e = Report::default();
                e.number("t", s.t)
                    .text("step", s.step.name())
                    .number("alpha", s.alpha)
                    .number("omega", s.omega);
                ReportValue::Map(e)
            })
            .collect();
        r.push("amplitude_schedule", ReportValue::List(schedule));
        r.push(
            "warnings",
            ReportValue::List(
                self.warnings
                    .iter()
                    .cloned()
                    .map(ReportValue::Text)
                    .collect(),
            ),
        );
        r
    }
}

#[cfg(test)]
pub(super) mod tests_support {
    use super::*;
    use crate::hong::machine::Compensation;
    use crate::hong::sim;
    use crate::interface::ReportValue;
    use std::f64::consts::PI;

    pub fn settings(d: f64) -> Settings {
        Settings {
            alpha1: 1.3,
            alpha_max: 1.67,
            alpha2_ratio: 0.8,
            alpha3: 1.3,
            alpha4: 1.3,
            omega1: 6.0 * PI,
            omega2: 30.0 * PI,
            delta: 0.1,
            tolerance: 5e-4,
            compensation: Compensation::Eq34,
            d,
            f_v: 0.0,
            f_c: 0.0,
            control_period: 1e-3,
            max_rounds: 2,
        }
    }

    pub fn number(r: &Report, path: &[&str]) -> f64 {
        let mut v = r.get(path[0]).unwrap();
        for p in &path[1..] {
            let ReportValue::Map(m) = v else { panic!() };
            v = m.get(p).unwrap();
        }
        match v {
            ReportValue::Number(x) => *x,
            other => panic!("{other:?}"),
        }
    }

    pub fn land(psi0: f64, target: f64, duration: f64) -> Report {
        land_with(psi0, target, duration, settings(1.0))
    }

    pub fn land_with(psi0: f64, target: f64, duration: f64, settings: Settings) -> Report {
        let arm = sim::hong_arm();
        let model = arm.model();
        assert_eq!(model.d(), settings.d);
        let plan = Plan {
            model,
            gains: Gains {
                kp: 400.0,
                kv: 40.0,
            },
            phi_d: 0.0,
            target_psi: target,
            target_psi_dot: 0.0,
            t_start: 0.0,
            settings,
            passive: false,
            unfilter_hz: None,
        };
        let mut c = HongVibration::new(plan, 1e-3);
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
        c.report(&truth, 1e-3)
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::*;
    use crate::interface::ReportValue;
    use std::f64::consts::FRAC_PI_4;

    /// From 0.5 the centre is crossed too fast for `alpha_max = 1.3` to stop joint 2 at 2.2
    /// (eq. 34 asks for about 1.9): it runs past, and goes round again by #1'.
    #[test]
    fn overshoot_goes_round_again() {
        let mut s = settings(1.0);
        s.alpha_max = 1.3;
        let r = land_with(0.5, 2.2, 60.0, s);
        let names = |k| match r.get(k) {
            Some(ReportValue::List(l)) => l.clone(),
            other => panic!("{other:?}"),
        };
        let patterns = names("patterns");
        assert_eq!(patterns[0], ReportValue::Text("#2'".into()));
        assert!(
            patterns[1..]
                .iter()
                .all(|p| *p == ReportValue::Text("#1'".into())),
            "{patterns:?}"
        );
        assert!(number(&r, &["rounds"]) >= 1.0);
    }

    #[test]
    fn pattern1_lands_fig7() {
        let r = land(0.5, FRAC_PI_4, 15.0);
        println!("{r:#?}");
        assert_eq!(r.get("pattern"), Some(&ReportValue::Text("#1".into())));
        assert!(number(&r, &["final_error", "psi"]).abs() < 1e-3);
        assert!(number(&r, &["final_error", "phi"]).abs() < 1e-3);
    }
}

#[cfg(test)]
mod table1_tests {
    use super::tests_support::*;

    #[test]
    fn every_cell_of_table1_lands() {
        let starts = [0.5, 2.5, 3.64, 5.68];
        let targets = [0.9, 2.2, 4.0, 5.3];
        let mut worst: f64 = 0.0;
        for &t in &targets {
            for &s in &starts {
                let r = land(s, t, 60.0);
                let e = number(&r, &["final_error", "psi"]);
                println!(
                    "{s} -> {t}: {:?} err {e:.2e} phi {:.1e} v {:.3} in {:.2} s rounds {}",
                    r.get("pattern"),
                    number(&r, &["final_error", "phi"]),
                    number(&r, &["landing_velocity"]),
                    number(&r, &["time_to_target"]),
                    number(&r, &["rounds"])
                );
                worst = worst.max(e.abs());
            }
        }
        assert!(worst < 5e-3, "{worst}");
    }
}
