//! The pattern state machine: what amplitude and frequency the next vibration period gets,
//! decided once per period from the joint's state at the period boundary (Hong's conditions
//! on `theta2` must be read there: within a period it carries a ripple at `omega`).

use super::averaging::{Averaged, Phase, amplitude, invariant};
use super::compensation::TargetOrbit;
use super::error::PlanError;
use super::estimate::Tracking;
use super::landing::{self, Joint1Offset, Joint2};
use super::patterns::{Base, Pattern, approach_direction, crosses_centre};
use super::reach::{Crossing, REACH};
use super::vibration::whole_period;
use crate::model::sign;
use std::f64::consts::{FRAC_PI_2, PI};

/// A step of a pattern; each sets the amplitude of the periods it lasts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    /// `alpha1` at `omega1`, until the first centre crossing.
    Alpha1,
    /// `alpha2` under `alpha(pi, 0)`, to carry the joint over the saddle (#3, #4).
    Escape,
    /// `alpha_max` after a centre crossing, until the joint turns.
    AlphaMax,
    /// `alpha3` (#1) or `alpha4` (#3) after the turn, until the centre is crossed again.
    TurnBack,
    /// The cruising quarter: the amplitude law every period.
    Cruise,
    /// Within `delta` of the target: `omega2`, the amplitude law every period.
    Fine,
    Done,
}

impl Step {
    pub fn name(self) -> &'static str {
        match self {
            Step::Alpha1 => "alpha1",
            Step::Escape => "escape",
            Step::AlphaMax => "alpha_max",
            Step::TurnBack => "turn_back",
            Step::Cruise => "cruise",
            Step::Fine => "fine",
            Step::Done => "done",
        }
    }
}

/// The amplitude law of the cruising quarter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compensation {
    /// The amplitude of Hong eq. 34 at the start of the cruise, held.
    None,
    /// Hong eq. 34 every period.
    Eq34,
    /// Hong eq. 40 every period (aim above the target by `e'`, eq. 39).
    Eq40,
}

#[derive(Clone, Copy, Debug, PartialEq)]
/// The pattern machine's settings (Hong Sec. III-B, Table I); amplitudes `alpha` are of joint
/// 1's rate `theta1' = alpha sin(omega t)` (Hong eq. 23), rad/s.
pub struct Settings {
    /// The first step's amplitude, until the first centre crossing.
    pub alpha1: f64,
    /// The amplitude after a centre crossing, until the joint turns; the cruise's ceiling.
    pub alpha_max: f64,
    /// `alpha2 / alpha(pi, 0)` for the escape over a saddle (under 1).
    pub alpha2_ratio: f64,
    /// Pattern #1's amplitude after the turn.
    pub alpha3: f64,
    /// Pattern #3's amplitude after the turn.
    pub alpha4: f64,
    /// The frequency far from the target, rad/s.
    pub omega1: f64,
    /// The frequency within `delta` of the target, rad/s.
    pub omega2: f64,
    /// The distance from the target where `omega2` takes over, rad.
    pub delta: f64,
    /// The largest miss a landing accepts (measured, at the stopping boundary), rad.
    pub tolerance: f64,
    /// The cruise's amplitude law.
    pub compensation: Compensation,
    /// The controller's model: `d`, `f_v`, `f_c`.
    pub d: f64,
    /// Joint 2's viscous friction over `M22`, 1/s.
    pub f_v: f64,
    /// Joint 2's Coulomb friction over `M22`, rad/s^2.
    pub f_c: f64,
    /// s.
    pub control_period: f64,
    /// Attempts after an overshoot or a short turn before giving up.
    pub max_rounds: usize,
    /// The largest averaged rate a landing at rest accepts, rad/s.
    pub rest_rate: f64,
    /// What the machine learns while it runs.
    pub feedback: Feedback,
    /// How far from its set point joint 1 stays once held: the hold's PD torque `kp M11 e1`
    /// falls to joint 1's Coulomb friction at `f_c1 / (kp M11)` (3.5e-4 rad on Hong's arm), rad.
    pub joint1_stick: f64,
}

/// What the vibration learns from the arm while it runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Feedback {
    /// Hong's open loop: the model as given.
    None,
    /// Once per period, the drive and friction scales fitted to the readings correct the
    /// model the amplitudes are planned on.
    PerPeriod,
}

/// Amplitudes tried from 0 up to the re-aim's for the one that carries a passive joint furthest
/// ([`Machine::coast_on_friction`]), and bisection passes onto the target from there.
const COAST_AMPLITUDES: usize = 40;
const COAST_BISECTIONS: usize = 30;

/// How many times the way left the friction alone must slide joint 2 for eq. 40's braking to
/// stand ([`Machine::coast_on_friction`]): at 1 the cruise of 1.0 -> 2.9 was still braked short
/// (0.25 rad of slide for 0.22 left at 0.17 rad/s), Fig. 11's cruise (2.1 rad for 0.78) is
/// left to eq. 40.
const SLIDE_PAST: f64 = 2.0;

/// Bisection passes for [`Machine::brake`]'s amplitude (2^-30 of `alpha_max`).
const BRAKE_BISECTIONS: usize = 30;

/// The most periods a landing plan looks ahead (at `omega2 = 30 pi`, 1.3 s).
const LANDING_PERIODS: usize = 20;

/// A free joint's landing comes in two stages ([`Stage`]). The boundary fit shoots the model
/// through 3 s of readings, and what the plant's drive does beyond the model's over them, an
/// acceleration `a` (on Rapier at 4 solver iterations about 1e-4 rad/s^2 per (rad/s)^2 of
/// `alpha^2` near 1.3 rad, 2e-4 rad/s^2 at `alpha_max`: docs/hong.md#landing-at-rest), the fit
/// puts into the start state: its rate at the window's end is `a T / 2` off, 3e-4 rad/s over
/// `T = 3` s, three times `rest_rate`. The drive scales with `alpha^2`, so that excess is
/// negligible at the amplitudes that stop a joint already slow (under 0.15: 2e-6 rad/s^2). The
/// first stage therefore stops short of the target by `SHORT`, rad, still moving on towards it at
/// `SHORT_RATE` (the fit's error on the rate there, 3e-4 rad/s, cannot turn it back towards the
/// centre, where the drive cannot brake it: the averaged drive, Hong eq. 32, always points at the
/// centre); the second starts the fit's window afresh and lands from there on small amplitudes,
/// its fit free of the first stage's large ones.
const SHORT: f64 = 2e-3;

/// The rate the first stage leaves, rad/s (see [`SHORT`]); with feedback, doubled for the next
/// rounds after a second stage turned back short of the target (`Machine::short_rate`).
const SHORT_RATE: f64 = 2e-3;

/// With feedback, the fastest joint the second stage starts on (a faster one is landed in one
/// stage) and brakes rather than starts over while its window settles; half of it is the first
/// stage's end rate after a short turn (`Machine::short_rate`), rad/s. Four times `SHORT_RATE`:
/// stopped over `2 SHORT` by amplitudes under 0.25, where the plant's excess drive, with
/// `alpha^2`, is under 1e-5 rad/s^2.
const TRIM_RATE: f64 = 8e-3;

/// The periods of the fit's fresh window before the second stage may stop: a window of a few
/// small-amplitude periods fixes the rate to no better than `rest_rate`.
const SETTLE: usize = 6;

/// The most periods the second stage's plan looks ahead (at `omega2 = 30 pi`, 2.7 s).
const TRIM_PERIODS: usize = 40;

/// Where a free joint's landing is ([`Machine::fine`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage {
    /// On the way to `SHORT` before the target at `SHORT_RATE`.
    Approach,
    /// The approach's last period is under way.
    Last,
    /// From there onto the target, this many periods since the boundary fit's window started
    /// afresh (at `SHORT_RATE` over `SHORT`, 2 s of uniform braking, 30 `omega2` periods).
    Trim(usize),
}

/// The share of the miss a nudge from rest aims to take ([`Machine::nudge`]): the plant's
/// Coulomb friction may be half the model's, and a slide on it goes as `1 / f_c`, so a nudge
/// aimed at the whole miss may slide past the target to where the drive cannot push back; aimed
/// at half, it lands short at worst, and the next one goes on from there (measured:
/// docs/hong.md#the-closed-loops-constants-measured).
const NUDGE_AIM: f64 = 0.5;

/// The most nudges from rest after a landing ([`Machine::nudge`]): each aims at half the miss
/// ([`NUDGE_AIM`]), so six take a miss of up to 64 `tolerance`s to under `tolerance` if each
/// does as planned (measured: docs/hong.md#the-closed-loops-constants-measured).
const NUDGES: usize = 6;

/// The shortest slide after a landing, in tolerances, that the Coulomb friction is learned from
/// ([`Machine::nudge`]): a shorter one is mostly the fit's error on the angle at the last
/// boundary and the reading's count, not friction (measured:
/// docs/hong.md#the-closed-loops-constants-measured).
const LEARN_SLIDE: f64 = 10.0;

/// What the next period does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Decision {
    Vibrate { alpha: f64, omega: f64 },
    Stop,
}

/// Why the machine started over or gave up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Event {
    Overshoot,
    ShortTurn,
}

impl Event {
    pub fn name(self) -> &'static str {
        match self {
            Event::Overshoot => "overshoot",
            Event::ShortTurn => "short_turn",
        }
    }
}

pub struct Machine {
    s: Settings,
    /// The angle to land on (unwrapped) and the rate to arrive with (0: at rest).
    target: [f64; 2],
    pattern: Option<Pattern>,
    sequence: &'static [Step],
    index: usize,
    /// Which way the target is approached.
    approach: f64,
    alpha: f64,
    omega: f64,
    last: f64,
    crossing_direction: f64,
    orbit: Option<TargetOrbit>,
    /// The drive, viscous and Coulomb friction scales the model is corrected by (1 without
    /// feedback).
    scales: [f64; 3],
    /// Joint 1's tracking error as last fitted (feedback `per_period` only).
    tracking: Option<Tracking>,
    /// Joint 1's error at the boundary as last fitted (open loop only).
    joint1: Option<Joint1Offset>,
    /// The landing plan of the period under way.
    pub landing: Option<landing::Landing>,
    /// A free joint's landing stage, and the boundary state the fit's window is to start afresh
    /// from (taken by the controller, [`Machine::take_restart`]).
    stage: Stage,
    restart: Option<[f64; 2]>,
    /// The rate the first stage plans to leave: [`SHORT_RATE`], with feedback twice that after
    /// a second stage turned back short of the target ([`Machine::fine`]).
    short_rate: f64,
    /// Joint 2 as the last boundary of the landing found it, once joint 1 has returned (the
    /// slide to rest starts there).
    stop: Option<[f64; 2]>,
    /// Nudges from rest so far, whether the period under way is one, and the last one as planned.
    nudges: usize,
    nudging: bool,
    nudged: Option<landing::Nudged>,
    /// The period under way brakes a free joint's #1 onto its turn ([`Machine::before_turn`]):
    /// the turn back starts at its end.
    braked: bool,
    /// The patterns followed, the Table I one first and one more for each start-over.
    pub history: Vec<Pattern>,
    pub rounds: usize,
    pub events: Vec<(Event, f64)>,
}

impl Machine {
    /// The plan from the state `x0 = (theta2, theta2')` where the vibration starts. A rest
    /// target (`target_rate = 0`) follows Hong's Table I; a moving one (Hong Fig. 10) is cruised
    /// to directly.
    pub fn new(
        s: Settings,
        x0: [f64; 2],
        target_psi: f64,
        target_rate: f64,
    ) -> Result<Self, PlanError> {
        let mut m = Machine {
            s,
            target: [target_psi, target_rate],
            pattern: None,
            sequence: &[Step::Cruise, Step::Fine, Step::Done],
            index: 0,
            approach: sign(target_rate),
            alpha: s.alpha1,
            omega: s.omega1,
            last: x0[0],
            crossing_direction: 0.0,
            orbit: None,
            scales: [1.0; 3],
            tracking: None,
            joint1: None,
            landing: None,
            stage: Stage::Approach,
            restart: None,
            short_rate: SHORT_RATE,
            stop: None,
            nudges: 0,
            nudging: false,
            nudged: None,
            braked: false,
            history: Vec::new(),
            rounds: 0,
            events: Vec::new(),
        };
        if target_rate == 0.0 {
            m.plan(x0);
        } else {
            m.start_cruise(x0)?;
        }
        Ok(m)
    }

    fn plan(&mut self, x: [f64; 2]) {
        let psi = x[0];
        let p = Pattern::table1(psi, self.target[0]);
        self.target[0] = p.landing_angle(psi, self.target[0]);
        self.approach = approach_direction(self.target[0]);
        self.sequence = match p.base {
            Base::One => &[
                Step::Alpha1,
                Step::AlphaMax,
                Step::TurnBack,
                Step::Cruise,
                Step::Fine,
                Step::Done,
            ],
            Base::Two => &[Step::Alpha1, Step::Cruise, Step::Fine, Step::Done],
            Base::Three => &[
                Step::Alpha1,
                Step::Escape,
                Step::AlphaMax,
                Step::TurnBack,
                Step::Cruise,
                Step::Fine,
                Step::Done,
            ],
            Base::Four => &[
                Step::Alpha1,
                Step::Escape,
                Step::Cruise,
                Step::Fine,
                Step::Done,
            ],
        };
        self.pattern = Some(p);
        self.history.push(p);
        self.index = 0;
        self.stage = Stage::Approach;
        self.braked = false;
        self.omega = self.s.omega1;
        // #2 crosses the centre once, on `alpha1`, before the cruise
        self.alpha = if p.base == Base::Two && self.friction() != [0.0; 2] {
            self.reachable_on_friction(x, self.s.alpha1)
        } else if p.base == Base::Two {
            self.reachable(x, self.s.alpha1)
        } else {
            self.s.alpha1
        };
    }

    pub fn step(&self) -> Step {
        self.sequence[self.index]
    }

    /// The angle the plan lands on (the target, unwrapped into the well it is reached in).
    pub fn landing_angle(&self) -> f64 {
        self.target[0]
    }

    pub fn decision(&self) -> Decision {
        match self.step() {
            Step::Done => Decision::Stop,
            _ => Decision::Vibrate {
                alpha: self.alpha,
                omega: self.omega,
            },
        }
    }

    /// The coupling the amplitudes are planned with: the model's, times the square root of the
    /// fitted drive scale (the averaged drive goes with `d^2`).
    fn d(&self) -> f64 {
        self.s.d * self.scales[0].sqrt()
    }

    fn friction(&self) -> [f64; 2] {
        [self.s.f_v * self.scales[1], self.s.f_c * self.scales[2]]
    }

    /// Corrects the model by the scales fitted at this boundary, and takes joint 1's tracking
    /// error into the landing (feedback `per_period`).
    pub fn learn(&mut self, drive: f64, friction: f64, tracking: Option<Tracking>) {
        if self.s.feedback == Feedback::PerPeriod && drive > 0.0 {
            self.scales = [drive, friction.max(0.0), friction.max(0.0)];
            self.tracking = tracking;
        }
    }

    /// Takes joint 1's error at the boundary into the passive joint's landing (open loop).
    pub fn learn_joint1(&mut self, joint1: Option<Joint1Offset>) {
        if self.s.feedback == Feedback::None {
            self.joint1 = joint1;
        }
    }

    /// The boundary state from which the fit's window is to start afresh, once.
    pub fn take_restart(&mut self) -> Option<[f64; 2]> {
        self.restart.take()
    }

    /// Whether the period under way is a nudge from rest (no boundary fit: it starts at rest).
    pub fn nudging(&self) -> bool {
        self.nudging
    }

    /// After a landing on a passive joint, joint 2 at rest at `psi` and joint 1 held `e1` off
    /// its set point (feedback `per_period`): at rest past the target by more than `tolerance`,
    /// one period at `omega2` pushes it back, aimed at half the miss (`NUDGE_AIM`)
    /// ([`landing::nudge`], joint 1's tracking error as last fitted), up to six times
    /// (`NUDGES`). The first time, a slide since the landing's last boundary longer than ten
    /// tolerances (`LEARN_SLIDE`) sets the Coulomb friction the nudges are planned with
    /// ([`Joint2::coulomb_for`]): at `omega2` the ripple's rate (amplitude `R`, 10-50 times the
    /// slow rate) hides it, Coulomb friction there averages to a damping `2 f_c / (pi R)` as
    /// viscous friction is one, and the fit finds one scale for the two, while the slide at rest
    /// is mostly Coulomb friction's. After a nudge, the Coulomb friction is the one under which
    /// that nudge moved joint 2 as far as it did ([`landing::Nudged::coulomb_for`]). Measured on
    /// the model-error grid: docs/hong.md#the-closed-loops-constants-measured.
    pub fn nudge(&mut self, psi: f64, e1: f64) -> Decision {
        let [f_v, f_c] = self.friction();
        let mut j2 = Joint2 {
            d: self.d(),
            f_v,
            f_c,
        };
        if self.s.feedback != Feedback::PerPeriod
            || !j2.passive()
            || self.target[1] != 0.0
            || self.step() != Step::Done
            || self.rounds > self.s.max_rounds
            || self.nudges >= NUDGES
        {
            return Decision::Stop;
        }
        let slide = self.stop.take();
        let learned = self
            .nudged
            .take()
            .and_then(|n| n.coulomb_for(&j2, psi, self.s.control_period));
        if self.s.f_c > 0.0
            && let Some(f) = learned.or_else(|| {
                let [from, v] = slide?;
                (sign(psi - from) == sign(v) && (psi - from).abs() > LEARN_SLIDE * self.s.tolerance)
                    .then(|| j2.coulomb_for(v, (psi - from).abs()))
                    .flatten()
            })
        {
            j2.f_c = f;
            self.scales[2] = f / self.s.f_c;
        }
        let past = self.approach * (self.target[0] - psi) < -self.s.tolerance;
        let omega = whole_period(self.s.omega2, self.s.control_period).1;
        // joint 1 at rest `e1` off its set point is held there: it stops there again
        let e1 = self.tracking.map(|t| landing::Joint1Error {
            state: [e1, 0.0],
            ..t.at(omega, self.s.joint1_stick.max(e1.abs()))
        });
        let alpha = past
            .then(|| {
                landing::nudge(
                    &j2,
                    psi,
                    psi + NUDGE_AIM * (self.target[0] - psi),
                    self.s.omega2,
                    self.s.control_period,
                    self.s.alpha_max,
                    e1,
                )
            })
            .flatten();
        let Some(alpha) = alpha else {
            return Decision::Stop;
        };
        self.nudged = Some(landing::Nudged {
            psi,
            alpha,
            omega: self.s.omega2,
            e1,
        });
        self.nudges += 1;
        self.nudging = true;
        // back to the landing's step, for one period
        self.index -= 1;
        self.alpha = alpha;
        self.omega = self.s.omega2;
        self.decision()
    }

    fn phase(&self, alpha: f64, omega: f64) -> Phase {
        Phase {
            d: self.d(),
            alpha,
            omega: whole_period(omega, self.s.control_period).1,
            tau: 0.0,
        }
    }

    /// The amplitude that puts the averaged orbit through the target, with the change of
    /// variables at a period boundary taken for that amplitude (a few fixed-point passes).
    /// The amplitude is limited to `alpha_max` (the orbit then runs past the target).
    fn aim(
        &self,
        x: [f64; 2],
        to: [f64; 2],
        omega: f64,
        compensation: Compensation,
    ) -> Option<f64> {
        let mut alpha = self.alpha;
        for _ in 0..4 {
            let ph = self.phase(alpha, omega);
            let (y, yd) = (ph.to_averaged(x), ph.to_averaged(to));
            let next = match (compensation, self.orbit) {
                (Compensation::Eq40, Some(orbit)) => orbit.amplitude(y, yd),
                _ => amplitude(self.d(), y, yd),
            }?;
            alpha = next.min(self.s.alpha_max);
        }
        Some(alpha)
    }

    /// `alpha`, or less: the largest amplitude under which joint 2, from the boundary state `x`,
    /// crosses the centre slowly enough for the cruise to stop it on the target with
    /// `REACH * alpha_max`. Free, the averaged motion keeps the invariant of Hong eq. 33 across the
    /// crossing, and an amplitude switch at the centre (`cos y1 = 0`) leaves it unchanged, so the
    /// condition is `I(y; alpha) <= I((y1d, 0); REACH alpha_max)`. From a turn point at
    /// `y1` the cap is `alpha_max REACH |cos y1d / cos y1|`: a target near the centre needs a slow
    /// crossing (0.5 -> 1.3 by #1 turns at 2.32 rad and may come back on at most 0.65, not
    /// `alpha3 = 1.3`). Where no amplitude reaches (the joint already too fast), `alpha` is kept
    /// and the cruise starts over.
    fn reachable(&self, x: [f64; 2], alpha: f64) -> f64 {
        let reach = REACH * self.s.alpha_max;
        self.capped(
            x,
            alpha,
            invariant(self.d(), reach, self.target_image(reach)),
        )
        .unwrap_or(alpha)
    }

    /// `alpha`, or less: the largest amplitude whose averaged orbit from the boundary state `x`
    /// has eq. 33's invariant at most `bound` (the square of its rate over the centre); `None`
    /// where the rate at `x` alone exceeds it. The change of variables moves with the amplitude:
    /// a few fixed-point passes.
    fn capped(&self, x: [f64; 2], alpha: f64, bound: f64) -> Option<f64> {
        let mut cap = alpha;
        for _ in 0..3 {
            let y = self.phase(cap, self.omega).to_averaged(x);
            let budget = bound - y[1] * y[1];
            if budget <= 0.0 {
                return None;
            }
            cap = alpha.min((2.0 * budget).sqrt() / (self.d() * y[0].cos().abs()));
        }
        Some(cap)
    }

    /// At a boundary of a free joint's #1 under `alpha_max` before the turn is seen: the boundary
    /// that sees it (by the samples' `moved`) comes up to two periods after it (0.2 -> 1.46), and
    /// joint 2 comes back under `alpha_max` meanwhile; from there eq. 33's invariant
    /// under any turn-back amplitude is at least `y2^2`, the rate at which it crosses the centre
    /// again. Where the next boundary (predicted on the averaged motion) would find it too fast
    /// for [`Machine::reachable`]'s cap (2.6 -> 1.74 came back at 0.116 rad/s where 0.11 stops at
    /// the target's `omega1` image), the turn back starts now if joint 2 already comes back, and
    /// otherwise this period is braked so that the turn falls on the next boundary
    /// ([`Machine::brake`]), where the turn back starts from rest.
    fn before_turn(&mut self, x: [f64; 2]) {
        let way = self.crossing_direction;
        let next = self.predict(x, self.alpha);
        let reach = REACH * self.s.alpha_max;
        let bound = invariant(self.d(), reach, self.target_image(reach));
        if next[1] * way >= 0.0 || self.capped(next, self.s.alpha3, bound).is_some() {
            return;
        }
        if x[1] * way <= 0.0 {
            return self.next_step(x);
        }
        self.alpha = self.brake(x);
        self.braked = true;
    }

    /// Whether this is a free joint's Pattern #1.
    fn free_one(&self) -> bool {
        self.friction() == [0.0; 2] && self.pattern.is_some_and(|p| p.base == Base::One)
    }

    /// At a boundary of a free joint's turn back at `omega1`: where the next one (predicted on the
    /// averaged motion) is past the centre and within `delta` of the target, the period starts at
    /// `omega2`, on the same amplitude. The crossing is seen at the boundary after it, and the
    /// landing's amplitude switched on there, off the centre, adds `(d alpha cos y1)^2 / 2` to
    /// eq. 33's invariant that the turn back's cap left for `REACH * alpha_max` to stop; an
    /// `omega2` period is a fifth as long (docs/hong.md#free-moves-near-the-centre-land-or-are-refused).
    fn cross_at_omega2(&mut self, x: [f64; 2]) {
        let next = self.predict(x, self.alpha);
        if crosses_centre(x[0], next[0]) && (self.target[0] - next[0]).abs() < self.s.delta {
            self.omega = self.s.omega2;
        }
    }

    /// The amplitude under which joint 2, from the boundary state `x` moving away from the
    /// centre, comes to rest at the next boundary (predicted on the averaged motion; bisection
    /// between none and `alpha_max`, which turns it within the period).
    fn brake(&self, x: [f64; 2]) -> f64 {
        let [mut lo, mut hi] = [0.0, self.s.alpha_max];
        for _ in 0..BRAKE_BISECTIONS {
            let mid = 0.5 * (lo + hi);
            if self.predict(x, mid)[1] * self.crossing_direction > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The target's averaged image under `alpha`: it moves with the frequency (by the ripple's
    /// offset, 0.1 rad at `omega1` near 1.3), so the one nearer the centre, the harder to stop
    /// at.
    fn target_image(&self, alpha: f64) -> [f64; 2] {
        [self.omega, self.s.omega2]
            .map(|w| self.phase(alpha, w).to_averaged([self.target[0], 0.0]))
            .into_iter()
            .min_by(|a, b| a[0].cos().abs().total_cmp(&b[0].cos().abs()))
            .expect("two images")
    }

    /// [`Machine::reachable`] on a joint with friction (#2's one crossing): the friction takes
    /// energy on the way to the centre and beyond it, so eq. 33's cap leaves the crossing too
    /// slow, a creep (0.2 -> 1.7 on Hong's passive arm: `alpha1` 0.09, 0.18 rad in 40 s). The cap
    /// is the largest amplitude whose averaged crossing (eq. 38, the model's friction) is no
    /// faster than the one from which `REACH * alpha_max` turns joint 2 on the target's nearer
    /// image (aimed at `omega2`'s, where the landing stops it, the crossings came too fast:
    /// 0.4 -> 1.8, 0.5 -> 1.9 and 0.5 -> 2.0 ran past the target under `alpha_max`).
    fn reachable_on_friction(&self, x: [f64; 2], alpha: f64) -> f64 {
        let reach = REACH * self.s.alpha_max;
        let yd = self.target_image(reach)[0];
        let centre = (yd / PI).floor() * PI + FRAC_PI_2;
        let [f_v, f_c] = self.friction();
        let j = Crossing {
            d: self.d(),
            f_v,
            f_c,
        };
        let rate = j.stop_rate(reach, centre, yd);
        j.cap(alpha, rate, centre, |a| {
            self.phase(a, self.omega).to_averaged(x)
        })
    }

    fn start_cruise(&mut self, x: [f64; 2]) -> Result<(), PlanError> {
        let alpha0 = self
            .aim(x, self.target, self.omega, Compensation::Eq34)
            .ok_or(PlanError::NoOrbit {
                from: x,
                to: self.target,
            })?;
        self.alpha = alpha0;
        self.orbit = Some(TargetOrbit {
            d: self.d(),
            alpha0,
        });
        Ok(())
    }

    /// The boundary state one period of `alpha` ahead, by the averaged system (with the model's
    /// friction).
    fn predict(&self, x: [f64; 2], alpha: f64) -> [f64; 2] {
        let ph = self.phase(alpha, self.omega);
        let [f_v, f_c] = self.friction();
        let sys = Averaged {
            d: self.d(),
            alpha,
            f_v,
            f_c,
        };
        let period = 2.0 * PI / ph.omega;
        let mut y = ph.to_averaged(x);
        for _ in 0..20 {
            y = sys.step(y, period / 20.0);
        }
        ph.to_full(y)
    }

    fn next_step(&mut self, x: [f64; 2]) {
        self.index += 1;
        self.alpha = match self.step() {
            Step::Escape => {
                let saddle = if self.crossing_direction > 0.0 {
                    (x[0] / PI).ceil()
                } else {
                    (x[0] / PI).floor()
                } * PI;
                let y = self.phase(self.alpha, self.omega).to_averaged(x);
                amplitude(self.d(), y, [saddle, 0.0])
                    .map_or(self.s.alpha1, |a| self.s.alpha2_ratio * a)
            }
            Step::AlphaMax => self.s.alpha_max,
            Step::TurnBack if self.pattern.is_some_and(|p| p.base == Base::Three) => {
                self.reachable(x, self.s.alpha4)
            }
            Step::TurnBack => self.reachable(x, self.s.alpha3),
            _ => self.alpha,
        };
        if self.step() == Step::Cruise && self.start_cruise(x).is_err() {
            // no orbit from here: keep the amplitude; the cruise's checks will start over
            self.orbit = None;
        }
    }

    fn start_over(&mut self, x: [f64; 2], t: f64, why: Event) {
        self.events.push((why, t));
        self.rounds += 1;
        if self.rounds > self.s.max_rounds {
            self.index = self.sequence.len() - 1;
        } else {
            self.plan(x);
        }
    }

    /// The decision at a period boundary at time `t`, given the joint's state `x` there.
    pub fn on_boundary(&mut self, t: f64, x: [f64; 2]) -> Decision {
        let moved = x[0] - self.last;
        let crossed = crosses_centre(self.last, x[0]);
        self.last = x[0];
        let rest_target = self.target[1] == 0.0;
        match self.step() {
            Step::Alpha1 | Step::Escape | Step::TurnBack if crossed => {
                self.crossing_direction = sign(moved);
                self.next_step(x);
                if self.step() == Step::Cruise
                    && self.omega == self.s.omega2
                    && (self.target[0] - x[0]).abs() < self.s.delta
                {
                    // crossed at `omega2` ([`Machine::cross_at_omega2`]), already within `delta`
                    self.index += 1;
                    self.fine(t, x);
                }
            }
            Step::TurnBack if rest_target && self.free_one() => self.cross_at_omega2(x),
            Step::AlphaMax if moved * self.crossing_direction < 0.0 || self.braked => {
                self.braked = false;
                self.next_step(x);
            }
            Step::AlphaMax if self.free_one() => self.before_turn(x),
            Step::Cruise => {
                let remaining = self.approach * (self.target[0] - x[0]);
                if rest_target && remaining < 0.0 {
                    self.start_over(x, t, Event::Overshoot);
                } else if rest_target && moved * self.approach < 0.0 && remaining > self.s.delta {
                    self.start_over(x, t, Event::ShortTurn);
                } else if remaining.abs() < self.s.delta {
                    self.index += 1;
                    self.omega = self.s.omega2;
                    self.fine(t, x);
                } else {
                    self.reaim(x);
                }
            }
            Step::Fine if self.nudging => {
                self.nudging = false;
                self.index += 1;
            }
            Step::Fine => self.fine(t, x),
            _ => {}
        }
        if self.step() != Step::Fine {
            self.landing = None;
        }
        self.decision()
    }

    /// Re-computes the amplitude, unless it is held.
    fn reaim(&mut self, x: [f64; 2]) {
        self.reaim_at(x, self.target);
    }

    /// [`Machine::reaim`] onto `to`.
    fn reaim_at(&mut self, x: [f64; 2], to: [f64; 2]) {
        if self.s.compensation != Compensation::None {
            // no orbit through the target from here: the amplitude is kept
            let alpha = self
                .aim(x, to, self.omega, self.s.compensation)
                .unwrap_or(self.alpha);
            self.alpha = self.coast_on_friction(x, to[0], alpha);
        }
    }

    /// Eq. 40's `alpha`, or less, on a passive joint beyond the centre on its way out to a rest
    /// target, where the averaged drive only brakes it (Hong eq. 32), open loop, once its
    /// friction alone would slide it less than [`SLIDE_PAST`] times the way left: the amplitude
    /// whose averaged turn with the model's friction (eq. 38, held) comes on the target's image,
    /// where `alpha`'s turns short of it; where none reaches it, the one that carries joint 2
    /// furthest. Eq. 40's frictionless orbit through the lifted point brakes it from the start,
    /// and near a saddle, where the ripple `alpha (1 + d cos theta2)` is under the rate and no
    /// longer relieves the Coulomb friction, what it braked is not given back: 1.0 -> 2.9 was
    /// braked to 0.14 rad/s 0.17 rad out and turned 0.014 rad short three rounds running; coasting
    /// it lands (docs/hong.md#passive-moves-land-or-are-refused). The coast leans on the model's
    /// friction: with `feedback = "per_period"` on the model-error grid (one fitted scale for
    /// both frictions) it left a corner with the Coulomb friction +50 % 0.011 rad off, so the
    /// closed loop keeps eq. 40.
    fn coast_on_friction(&self, x: [f64; 2], target: f64, alpha: f64) -> f64 {
        let [f_v, f_c] = self.friction();
        if (f_v == 0.0 && f_c == 0.0)
            || self.s.compensation != Compensation::Eq40
            || self.s.feedback != Feedback::None
            || self.target[1] != 0.0
            || self.approach * x[1] <= 0.0
            || !braked_by_drive(target, x[1])
        {
            return alpha;
        }
        // a joint its friction alone slides well past the target is eq. 40's to brake
        let slide = Joint2 {
            d: self.d(),
            f_v,
            f_c,
        }
        .coast(x[1]);
        if slide >= SLIDE_PAST * self.approach * (target - x[0]) {
            return alpha;
        }
        let j = Crossing {
            d: self.d(),
            f_v,
            f_c,
        };
        // how far past the target's image joint 2 turns under `a` held (negative: short)
        let past = |a: f64| {
            let ph = self.phase(a, self.omega);
            let image = ph.to_averaged([target, 0.0])[0];
            self.approach * (j.turn_from(a, ph.to_averaged(x)) - image)
        };
        if past(alpha) >= -self.s.tolerance {
            return alpha;
        }
        let (mut lo, mut best) = (0.0, f64::NEG_INFINITY);
        for i in 0..=COAST_AMPLITUDES {
            let a = alpha * i as f64 / COAST_AMPLITUDES as f64;
            let p = past(a);
            if p > best {
                (lo, best) = (a, p);
            }
        }
        if best <= 0.0 {
            return lo;
        }
        let mut hi = alpha;
        for _ in 0..COAST_BISECTIONS {
            let m = 0.5 * (lo + hi);
            if past(m) > 0.0 { lo = m } else { hi = m }
        }
        lo
    }

    /// Within `delta`, at `omega2`. A rest target is landed on: the periods are planned to end on
    /// it at rest ([`landing::plan`]), re-planned every boundary, until a boundary finds joint 2
    /// within `tolerance` and `rest_rate`; far out, eq. 34 re-aims. A free joint is landed in two
    /// stages (see [`SHORT`]). A joint that has run past the target, or turned short of it,
    /// starts over.
    fn fine(&mut self, t: f64, x: [f64; 2]) {
        if self.target[1] != 0.0 {
            return self.fine_moving(x);
        }
        let toward = self.approach * x[1];
        let tol = self.s.tolerance;
        let [f_v, f_c] = self.friction();
        let j2 = Joint2 {
            d: self.d(),
            f_v,
            f_c,
        };
        // the fit's error on the rate (up to 5e-5 rad/s) takes half the rate band;
        // a passive joint slides to rest on its friction, no farther than half the tolerance (the
        // friction model's error on the slide stays small); joint 1 off its reference moves joint 2
        // as it returns to it (feedback only)
        let e1 = self.tracking.map(|t| {
            t.at(
                whole_period(self.omega, self.s.control_period).1,
                self.s.joint1_stick,
            )
        });
        let returned = j2.returned(x[0], e1);
        let remaining = self.approach * (self.target[0] - returned);
        self.stop = Some([returned, x[1]]);
        let rest = returned + sign(x[1]) * j2.coast(x[1]);
        let settling =
            self.stage == Stage::Last || matches!(self.stage, Stage::Trim(k) if k < SETTLE);
        let at_rest = if j2.passive() {
            toward >= 0.0
                && j2.coast(x[1]) <= 0.5 * tol
                && (self.target[0] - rest).abs() <= 0.5 * tol
        } else {
            !settling && remaining.abs() <= tol && x[1].abs() <= 0.5 * self.s.rest_rate
        };
        if at_rest {
            self.index += 1;
            return;
        }
        if !j2.passive() {
            match self.stage {
                Stage::Approach => {
                    let aim = self.target[0] - self.approach * SHORT;
                    // eq. 34 onto the approach's end past `REACH * alpha_max`: the braking is at
                    // its bound, and comes late (`landing::plan`'s `sooner`)
                    let bound = self
                        .aim(x, [aim, 0.0], self.omega, Compensation::Eq34)
                        .is_none_or(|a| a > REACH * self.s.alpha_max);
                    let l = landing::plan(
                        &j2,
                        x,
                        aim,
                        self.omega,
                        self.s.control_period,
                        LANDING_PERIODS,
                        self.s.alpha_max,
                        tol,
                        e1,
                        self.landing.map(|l| l.periods - 1),
                        Some(self.approach * self.short_rate),
                        bound,
                        None,
                    );
                    if let Some(l) = l {
                        self.landing = Some(l);
                        self.alpha = l.alpha;
                        if l.periods == 1 {
                            self.stage = Stage::Last;
                        }
                        return;
                    }
                    if toward > 0.0 && remaining > 2.0 * SHORT {
                        // too far out for a plan yet: on the orbit through the approach's end
                        return self.reaim_at(x, [aim, 0.0]);
                    }
                    if toward > 0.0 && remaining > 0.0 && (e1.is_none() || x[1].abs() <= TRIM_RATE)
                    {
                        // nearer than the approach's end: on to the target on a fresh window,
                        // open loop however fast, whose bias `a T / 2` is over its few periods,
                        // not the 3 s of amplitudes near `alpha_max` a one-stage stop kept
                        // (-2.6 -> -1.70, 0.023 rad/s 3.8e-3 rad out: 5.1e-4 rad/s left); with
                        // feedback one faster than `TRIM_RATE` lands in one stage (on to the
                        // second, model_error_grid_free.toml's corner 19 ran out of rounds)
                        self.stage = Stage::Trim(0);
                        self.restart = Some(x);
                        self.landing = None;
                    }
                }
                Stage::Last => {
                    self.stage = Stage::Trim(0);
                    self.restart = Some(x);
                    self.landing = None;
                }
                Stage::Trim(k) => self.stage = Stage::Trim(k + 1),
            }
        }
        let periods = if j2.passive() {
            LANDING_PERIODS
        } else {
            TRIM_PERIODS
        };
        let omega = whole_period(self.omega, self.s.control_period).1;
        let offset = self
            .joint1
            .filter(|o| j2.passive() && (o.omega - omega).abs() < 1e-9);
        self.landing = landing::plan(
            &j2,
            x,
            self.target[0],
            self.omega,
            self.s.control_period,
            periods,
            self.s.alpha_max,
            tol,
            e1,
            self.landing.map(|l| l.periods - 1),
            None,
            false,
            offset,
        );
        if let Some(l) = self.landing {
            self.alpha = l.alpha;
        } else if e1.is_some() && (self.target[0] - rest).abs() <= 10.0 * tol {
            // with feedback, a landing the plan cannot finish but that comes to rest within ten
            // tolerances (the 1e-3 rad band at the scenes' 1e-4) is kept: a round more
            // ends on the same last periods of the same model, and misses as far (the grid:
            // 4 of 32 corners within 1e-3 rad with the start-over, 19 without)
            self.index += 1;
        } else if e1.is_some()
            && matches!(self.stage, Stage::Trim(k) if k < SETTLE)
            && remaining.abs() <= 2.0 * SHORT
            && x[1].abs() <= TRIM_RATE
            && (remaining < -tol
                || (toward <= 0.0 && remaining > tol)
                || (toward > 0.0 && remaining <= tol))
        {
            // with feedback, a free joint near the target read past it or turned back while the
            // fit's fresh window is unsettled: no start-over yet. The second stage's first
            // boundary reads the first stage's window, whose joint-1 fit has just seen the
            // amplitude fall 6-25 times, and the next few a window of one to five small periods
            // (model_error_grid_free.toml, COM -20 %: corner 2 read +2.4e-4 rad/s for the true
            // -4.9e-4, corner 27 -3.5e-3 for -6.3e-4 and joint 2 about 2e-3 rad nearer the
            // target than it was, both still moving on towards it); braked gently meanwhile,
            // as over `SHORT` at least
            self.alpha = braking_amplitude(&j2, self.target[0], x[1], remaining.abs().max(SHORT))
                .min(self.s.alpha_max);
        } else if e1.is_some()
            && !j2.passive()
            && toward > 0.0
            && remaining >= -2.0 * tol
            && remaining <= tol
            && x[1].abs() <= self.s.rest_rate
        {
            // with feedback, a free joint on the target (or read past it by no more than a
            // tolerance more: at the second stage's amplitudes the fitted angle jumps by up to
            // 1.6e-4 rad between boundaries, model_error_grid_free.toml's corner 3), too slow
            // for a plan within `TRIM_PERIODS` and not yet under `rest_rate / 2`: braked over
            // the tolerance, not started over
            self.alpha = braking_amplitude(&j2, self.target[0], x[1], tol).min(self.s.alpha_max);
        } else if remaining < -tol || (toward > 0.0 && remaining <= tol) {
            // past the target, or on it too fast for `alpha_max` to stop it
            self.start_over(x, t, Event::Overshoot);
        } else if toward <= 0.0 && remaining > tol {
            if e1.is_some() && matches!(self.stage, Stage::Trim(_)) {
                // with feedback, a second stage that finds joint 2 turned back short of the
                // target had it left too slow by the first: under a wrong model the first
                // stage's fit may read joint 2 faster towards the target than it is by more
                // than `SHORT_RATE` (by 1e-3-3e-3 rad/s on model_error_grid_free.toml's COM
                // -20 % corners). The next rounds' first stage leaves twice as much,
                // `TRIM_RATE / 2`, which the second stage stops over `SHORT` at uniform
                // deceleration on an amplitude of about 0.13 / d
                self.short_rate = 0.5 * TRIM_RATE;
            }
            self.start_over(x, t, Event::ShortTurn);
        } else if toward <= 0.0 && settling && !j2.passive() && e1.is_none() {
            // turned within the tolerance on a window that may hold the large amplitudes'
            // excess drive: joint 1 held, the fit's window starts afresh on periods with no drive
            // (open loop only: with feedback, model_error_grid_free.toml's corner 28 ran away)
            if self.alpha != 0.0 {
                self.stage = Stage::Trim(0);
                self.restart = Some(x);
            }
            self.alpha = 0.0;
        } else if toward <= 0.0 {
            // turned within the tolerance: as near rest as a one-way flow allows
            self.index += 1;
        } else if e1.is_some()
            && !j2.passive()
            && remaining <= 2.0 * SHORT
            && braked_by_drive(self.target[0], x[1])
        {
            // with feedback, a free joint near the target that no plan lands within
            // `TRIM_PERIODS`: braked onto it at the rate the drive allows, not on the last
            // (large) amplitude, which turns it within a period (model_error_grid_free.toml's
            // corner 17: from 1.2e-3 rad/s 1.3e-3 rad out, 1.42 kept took it to 0.037 rad/s the
            // other way)
            self.alpha = braking_amplitude(&j2, self.target[0], x[1], remaining.max(tol))
                .min(self.s.alpha_max);
        } else if j2.passive()
            && e1.is_none()
            && braked_by_drive(self.target[0], x[1])
            && x[1].abs() <= 0.5 * self.s.rest_rate
        {
            // open loop, a passive joint more than the tolerance short, read under half
            // `rest_rate` (over the fit's error on the rate), where the drive only
            // brakes it and no plan moves it on: it has turned short of the target, however long
            // the vibration goes on (docs/hong.md#passive-moves-land-or-are-refused)
            self.start_over(x, t, Event::ShortTurn);
        } else {
            self.reaim(x);
        }
    }

    /// A moving target (Hong Fig. 10): re-aim every period and end at the boundary nearest it
    /// (the next one, predicted by the averaged system, would be no nearer).
    fn fine_moving(&mut self, x: [f64; 2]) {
        self.reaim(x);
        let remaining = self.approach * (self.target[0] - x[0]);
        let next = self.approach * (self.target[0] - self.predict(x, self.alpha)[0]);
        if next.abs() >= remaining.abs() {
            self.index += 1;
        }
    }
}

/// Whether the averaged drive brakes joint 2 moving at `v` near `target`: it points at the
/// centre `pi/2` (Hong eq. 32), so it brakes a joint moving away from it.
fn braked_by_drive(target: f64, v: f64) -> bool {
    let centre = ((target - FRAC_PI_2) / PI).round() * PI + FRAC_PI_2;
    v * (centre - target) < 0.0
}

/// The amplitude whose averaged drive near `target` (Hong eq. 32 at the target) stops joint 2
/// from the rate `v` over `s` at uniform deceleration.
fn braking_amplitude(j2: &Joint2, target: f64, v: f64, s: f64) -> f64 {
    (v * v / (2.0 * s * j2.drive_per_alpha2(target))).sqrt()
}
