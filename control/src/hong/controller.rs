//! `HongVibration`: joint 1 to its set point, then vibrated by the pattern machine until joint 2
//! lands (Hong Sec. III), everything through the partial feedback linearization.

use super::averaging::{Phase, frequency_warning};
use super::error::PlanError;
use super::estimate::{BoundaryFit, Reference, Sample, Tracking};
use super::landing::{Joint1Offset, Joint2};
use super::linearization::torque;
use super::machine::{Decision, Feedback, Machine, Settings, Step};
use super::unfilter::Unfilter;
use super::vibration::Vibration;
use crate::interface::{BrakeCommand, Command, Controller, Measurement, Report, ReportValue};
use crate::model::{ArmModel, ArmState};
use crate::rest;
use std::collections::VecDeque;
use std::f64::consts::{PI, TAU};

/// Joint-1 tracking `u = theta1d'' + kv (theta1d' - theta1') + kp (theta1d - theta1)`
/// (Hong Sec. III-A).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// `kp`, 1/s^2.
    pub kp: f64,
    /// `kv`, 1/s.
    pub kv: f64,
}

#[derive(Clone, Debug, PartialEq)]
/// What [`HongVibration`] does: where it holds joint 1, where it lands joint 2, and how.
pub struct Plan {
    /// The controller's model (it may differ from the plant).
    pub model: ArmModel,
    /// Joint 1's tracking gains.
    pub gains: Gains,
    /// Joint 1's set point `theta1d`, rad.
    pub phi_d: f64,
    /// Joint 2's target angle, rad.
    pub target_psi: f64,
    /// Joint 2's rate at the target: 0 for a landing, else a phase-plane point (Hong Fig. 10).
    pub target_psi_dot: f64,
    /// When the vibration starts (joint 1 is held at `phi_d` before).
    pub t_start: f64,
    /// The pattern machine's settings.
    pub settings: Settings,
    /// Joint 2 has friction in the plant: final errors are read once it has come to rest.
    pub passive: bool,
    /// The cut-off of a first-order low-pass on the angle sensors that the controller undoes
    /// (`None`: readings are taken as they come).
    pub unfilter_hz: Option<f64>,
    /// Control periods from a command to its application on the plant (the scene's `[actuator]
    /// delay`, known to the controller): the boundary fit reads the plant against the reference
    /// this many periods back (`BoundaryFit::fit`).
    pub delay: usize,
    /// Joint 2's encoder count, rad (the default encoder's where the scene's is ideal): the
    /// boundary fit reads its readings' scatter against it.
    pub psi_count: f64,
}

#[derive(Clone, Debug, PartialEq)]
struct Switch {
    t: f64,
    step: Step,
    alpha: f64,
    omega: f64,
}

/// Joint 1's reference at rest (before the vibration and after it stops).
const REST: Reference = Reference {
    rate: 0.0,
    alpha: 0.0,
    phase: 0.0,
    omega: 0.0,
    boundary: false,
};

/// How long after the vibration stops the summary watches joint 2 stay put, s.
const HOLD: f64 = 10.0;

/// The span after the stop over which the landing velocity is averaged, s.
const SETTLE: f64 = 0.1;

/// The longest span of readings a boundary's fit takes (see [`super::estimate`]).
const FIT_SPAN: f64 = 3.0;

/// How long joint 2's reading must stay on one count after a landing for the joint to be at
/// rest, s: a 24 000-count encoder's count (2.6e-4 rad) unchanged over it bounds the rate by
/// 8.7e-4 rad/s, which the slip ring's Coulomb friction (0.05 rad/s^2) stops within 8e-6 rad.
const REST_WAIT: f64 = 0.3;

/// Hong's vibrational control of a free or passive joint 2 (Hong Sec. III); `kind =
/// "hong_vibration"`.
pub struct HongVibration {
    plan: Plan,
    unfilter: Option<Unfilter>,
    vibration: Vibration,
    fit: BoundaryFit,
    /// The drive and friction scales last fitted (1 until then, and without feedback).
    scales: [f64; 2],
    /// Joint 1's tracking error last fitted (feedback only).
    tracking: Option<Tracking>,
    /// Joint 1's error at the boundary last fitted (the machine takes it open loop only).
    joint1: Option<Joint1Offset>,
    machine: Option<Machine>,
    /// Control periods so far.
    k: usize,
    k_start: usize,
    boundary_due: bool,
    /// Joint 2's averaged state estimated at the last boundary (for the trace).
    y: [f64; 2],
    stopped: Option<(usize, f64)>,
    /// Since the stop (feedback only, passive joint): joint 2's reading and the control period
    /// it was first seen, and whether the machine has been told the rest.
    still: Option<(f64, usize)>,
    told: bool,
    started: Option<f64>,
    schedule: Vec<Switch>,
    warnings: Vec<String>,
    /// Why the machine could not start (the report's `failure`).
    failure: Option<PlanError>,
    /// Joint 1's reference offset `theta1 - theta1d` and reference at each of the last
    /// `delay + 1` control instants, oldest first: the one the plant follows now, then those
    /// it has yet to.
    followed: VecDeque<(f64, Reference)>,
    /// The reference offset and its backward-difference rate the tracking loop gave at each of
    /// the last `delay + 1` control instants, oldest first.
    tracked: VecDeque<[f64; 2]>,
    // the last step's values, for the trace
    phi_ref: f64,
    u: f64,
    at_boundary: bool,
}

impl HongVibration {
    /// Follows `plan` at `control_period`, s.
    pub fn new(plan: Plan, control_period: f64) -> Self {
        let k_start = (plan.t_start / control_period).round() as usize;
        HongVibration {
            unfilter: plan.unfilter_hz.map(|fc| Unfilter::new(fc, control_period)),
            vibration: Vibration::new(control_period),
            fit: BoundaryFit::new(
                control_period,
                FIT_SPAN,
                plan.psi_count,
                plan.model.d(),
                [plan.gains.kp, plan.gains.kv],
            ),
            scales: [1.0, 1.0],
            tracking: None,
            joint1: None,
            machine: None,
            k: 0,
            k_start,
            boundary_due: false,
            // The averaged state is first known at the first boundary of the vibration.
            y: [f64::NAN; 2],
            stopped: None,
            still: None,
            told: false,
            started: None,
            schedule: Vec::new(),
            warnings: Vec::new(),
            failure: None,
            followed: std::iter::repeat_n((0.0, REST), plan.delay).collect(),
            tracked: std::iter::repeat_n([0.0; 2], plan.delay).collect(),
            phi_ref: plan.phi_d,
            u: 0.0,
            at_boundary: false,
            plan,
        }
    }

    fn d(&self) -> f64 {
        self.plan.model.d()
    }

    fn joint2(&self) -> Joint2 {
        let s = &self.plan.settings;
        Joint2 {
            d: self.d(),
            f_v: s.f_v,
            f_c: s.f_c,
        }
    }

    /// Records this instant's reference (a period starting here with `boundary`) and returns
    /// the one the plant follows now, `delay` periods back.
    fn follow(&mut self, boundary: bool) -> (f64, Reference) {
        let v = &self.vibration;
        let at = Reference {
            rate: v.rate(),
            alpha: v.alpha,
            phase: v.phase(),
            omega: v.omega,
            boundary,
        };
        self.followed.push_back((v.offset(), at));
        if self.followed.len() > self.plan.delay + 1 {
            self.followed.pop_front();
        }
        self.followed[0]
    }

    /// The reading the boundary fit takes at this instant (see [`super::estimate`]).
    fn sample(&mut self, m: &Measurement, boundary: bool) -> Sample {
        let (offset, at) = self.follow(boundary);
        Sample {
            psi: m.psi,
            e1: m.phi - (self.plan.phi_d + offset),
            at,
        }
    }

    /// Joint 2's state `(theta2, theta2')` at a boundary, from the fit of the readings; with
    /// feedback, the fitted coupling and friction scale go to the machine.
    fn boundary_state(&mut self, m: &Measurement) -> [f64; 2] {
        let per_period = self.plan.settings.feedback == Feedback::PerPeriod;
        let j2 = self.joint2();
        let ahead: Vec<Reference> = self.followed.iter().skip(1).map(|f| f.1).collect();
        match self.fit.fit(&j2, per_period, &ahead) {
            Some(fit) => {
                if per_period {
                    self.scales = [(fit.d / self.d()).powi(2), fit.friction_scale];
                    self.tracking = fit.tracking;
                }
                self.joint1 = fit.joint1;
                fit.x
            }
            None => {
                self.joint1 = None;
                [m.psi, m.psi_dot]
            }
        }
    }

    fn apply(&mut self, t: f64, decision: Decision) {
        let Some(machine) = &self.machine else { return };
        let step = machine.step();
        match decision {
            Decision::Stop => {
                self.vibration.stop();
                self.stopped = Some((self.k, t));
                (self.still, self.told) = (None, false);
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
    }

    fn vibrating(&self) -> bool {
        self.machine.is_some() && self.stopped.is_none()
    }

    /// After a landing on a passive joint (feedback `per_period`): once joint 2 is at rest
    /// ([`REST_WAIT`]), the machine may nudge it onto the target ([`Machine::nudge`]).
    fn after_stop(&mut self, m: &Measurement) {
        let watch = self.plan.passive
            && self.plan.settings.feedback == Feedback::PerPeriod
            && self.failure.is_none()
            && self.stopped.is_some()
            && !self.told;
        if !watch {
            return;
        }
        match self.still {
            Some((psi, since)) if psi == m.psi => {
                let wait = (REST_WAIT / self.plan.settings.control_period).round() as usize;
                if self.k - since < wait {
                    return;
                }
            }
            _ => {
                self.still = Some((m.psi, self.k));
                return;
            }
        }
        self.told = true;
        let Some(machine) = self.machine.as_mut() else {
            return;
        };
        let decision = machine.nudge(m.psi, m.phi - self.plan.phi_d);
        if let Decision::Vibrate { .. } = decision {
            self.stopped = None;
            self.fit.restart([m.psi, 0.0]);
            self.apply(m.t, decision);
            self.at_boundary = true;
        }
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
            let s = self.sample(m, true);
            self.fit.push(s);
            self.fit.restart([m.psi, m.psi_dot]);
            self.at_boundary = true;
        } else if self.vibrating() {
            let s = self.sample(m, self.boundary_due);
            self.fit.push(s);
            if self.boundary_due {
                // a nudge starts at rest and needs no fit: the landing has ended
                let nudging = self.machine.as_ref().is_some_and(Machine::nudging);
                let x = if nudging {
                    [m.psi, m.psi_dot]
                } else {
                    self.boundary_state(m)
                };
                let machine = self.machine.as_mut().expect("vibrating");
                if !nudging {
                    machine.learn(self.scales[0], self.scales[1], self.tracking);
                    machine.learn_joint1(self.joint1);
                }
                let decision = machine.on_boundary(m.t, x);
                if let Some(x) = machine.take_restart() {
                    self.fit.restart(x);
                }
                let v = &self.vibration;
                self.y = Phase {
                    d: self.plan.model.d(),
                    alpha: v.alpha,
                    omega: v.omega,
                    tau: 0.0,
                }
                .to_averaged(x);
                self.apply(m.t, decision);
                self.at_boundary = true;
            }
        } else {
            self.follow(false);
            self.after_stop(m);
        }
        let v = &self.vibration;
        let g = self.plan.gains;
        self.phi_ref = self.plan.phi_d + v.offset();
        // A plant `D` periods behind receives this feedforward `D` periods late, at the
        // reference it then follows, so its joint 1 reads against the reference `D` periods
        // back. Compared with the current one instead, the loop would read the lag `alpha D dt
        // sin(omega t)` as an error and drive joint 1 with `kv alpha omega D dt cos(omega t)`
        // (5.6 rad/s^2 at `omega2`, 2 ms: 8 % of the vibration's acceleration). Against the
        // delayed reference the error `e = theta1 - theta1_ref(t - D)` follows `e'' = -kv e'(t -
        // D) - kp e(t - D)`, the undelayed loop with its feedback `D` late (the 2/kv = 50 ms time
        // constant loses under 10 degrees of phase at 3 ms), driven by the model's error alone.
        self.tracked.push_back([v.offset(), v.rate_backward()]);
        if self.tracked.len() > self.plan.delay + 1 {
            self.tracked.pop_front();
        }
        let [offset, rate] = self.tracked[0];
        self.u = v.acceleration()
            + g.kv * (rate - m.phi_dot)
            + g.kp * (self.plan.phi_d + offset - m.phi);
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
            torque2: 0.0,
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

    fn report(&self, truth: &[ArmState], control_period: f64) -> Report {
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
        let ended = self.stopped.is_some()
            && self.failure.is_none()
            && self
                .machine
                .as_ref()
                .is_some_and(|m| m.rounds <= self.plan.settings.max_rounds);
        // the plant's vibration ends `delay` periods after the controller's stop
        let (k_stop, t_stop) = match self.stopped {
            Some((k, t)) => (k + self.plan.delay, t),
            None => (truth.len().saturating_sub(1), f64::NAN),
        };
        let mut landed = ended;
        let mut fields = Report::default();
        if let Some(at_stop) = truth.get(k_stop) {
            // a passive joint coasts to rest on its friction, read where it stays at rest to the
            // end of the run (joint 1's return can turn it on the way: a first zero of its rate
            // read 6.8e-5 rad off where it came to rest 1.8e-3 off); a free one keeps its rate;
            // a moving target (Hong Fig. 10) is scored where it is reached
            let moving_target = self.plan.target_psi_dot != 0.0;
            let k_rest = if self.plan.passive && !moving_target {
                (k_stop..truth.len())
                    .rev()
                    .find(|&k| truth[k].psi_dot.abs() >= 1e-4)
                    .map_or(k_stop, |k| (k + 1).min(truth.len() - 1))
            } else {
                k_stop
            };
            let end = truth[k_rest];
            let wrap = |e: f64| (e + PI).rem_euclid(TAU) - PI;
            let psi_error = wrap(end.psi - landing);
            let mut fe = Report::default();
            fe.number("phi", end.phi - self.plan.phi_d);
            fe.number("psi", psi_error);
            if moving_target {
                fe.number("psi_dot", end.psi_dot - self.plan.target_psi_dot);
            }
            fields.push("final_error", ReportValue::Map(fe));
            // a moving target's rate where it is reached; a rest target's, the mean over the
            // SETTLE after the stop, once joint 1 is held: the rate a free joint keeps
            let settle = (SETTLE / control_period).round() as usize;
            let velocity = match truth.get(k_stop + settle) {
                Some(s) if !moving_target => {
                    (s.psi - at_stop.psi) / (settle as f64 * control_period)
                }
                _ => at_stop.psi_dot,
            };
            fields.number("landing_velocity", velocity);
            fields.number("landing_psi", at_stop.psi);
            if !moving_target {
                let s = &self.plan.settings;
                landed &= psi_error.abs() <= s.tolerance;
                if self.plan.passive {
                    // at rest as a user checks it on the arm (crate::rest): within the
                    // tolerance of the landing over the run's last window
                    let at_rest = rest::held(truth, control_period, s.tolerance, |x| {
                        wrap(x.psi - landing)
                    });
                    landed &= at_rest;
                    fields.push("at_rest", ReportValue::Bool(at_rest));
                } else {
                    landed &= velocity.abs() <= s.rest_rate;
                }
                // how well the arm stays put once the vibration has stopped
                let hold = &truth[k_stop
                    ..truth
                        .len()
                        .min(k_stop + (HOLD / control_period).round() as usize + 1)];
                let worst = hold
                    .iter()
                    .map(|s| wrap(s.psi - landing).abs())
                    .fold(0.0, f64::max);
                fields.number(
                    "hold_error",
                    if self.stopped.is_some() {
                        worst
                    } else {
                        f64::NAN
                    },
                );
                fields.number(
                    "hold_time",
                    (hold.len().saturating_sub(1)) as f64 * control_period,
                );
            }
        }
        r.push("landed", ReportValue::Bool(landed));
        if let Some(f) = &self.failure {
            r.text("failure", f.to_string());
        }
        r.0.extend(fields.0);
        // Null where the vibration never stopped (docs/hong.md), or never started.
        let time_to_target = t_stop - self.started.unwrap_or(f64::NAN);
        r.push(
            "time_to_target",
            if time_to_target.is_finite() {
                ReportValue::Number(time_to_target)
            } else {
                ReportValue::Null
            },
        );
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
            rest_rate: 1e-4,
            feedback: crate::hong::machine::Feedback::None,
            joint1_stick: 0.0,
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
        land_from([psi0, 0.0], target, duration, settings)
    }

    /// From joint 2 at `x0 = (theta2, theta2')`.
    pub fn land_from(x0: [f64; 2], target: f64, duration: f64, settings: Settings) -> Report {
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
            delay: 0,
            psi_count: std::f64::consts::TAU / 24_000.0,
        };
        let mut c = HongVibration::new(plan, 1e-3);
        let truth = sim::run(
            &model,
            &mut c,
            ArmState {
                psi: x0[0],
                psi_dot: x0[1],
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

    /// From 0.5 moving at 0.8 rad/s, joint 2 crosses the centre too fast for `alpha_max = 1.3`
    /// to stop it at 2.2, whatever `alpha1` is (by eq. 33 it reaches the centre at 0.8 rad/s even
    /// with `alpha1 = 0`, and stopping at 2.2 takes under 0.49): it runs past, and goes round
    /// again by #1'.
    #[test]
    fn overshoot_goes_round_again() {
        let mut s = settings(1.0);
        s.alpha_max = 1.3;
        let r = land_from([0.5, 0.8], 2.2, 60.0, s);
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
