//! `kind = "hong_vibration"`: Hong's vibrational steering of joint 2 (patterns of his Table I,
//! or a phase-plane point as in his Fig. 10).

use super::hong_model::{ModelSpec, vibration_frequency};
use super::{Context, ControllerSettings, Goal, Scoring, Targets};
use crate::scene::angle::Angle;
use crate::scene::{FieldError, JointMode, Refusal, Scene, finite, non_negative, positive};
use serde::Deserialize;
use std::f64::consts::{FRAC_PI_2, PI};
use underarm_control::Controller;
use underarm_control::hong::error::REST_MARGIN;
use underarm_control::hong::{
    Compensation, Feedback, Gains, HongVibration, Plan, PlanError, Settings, out_of_reach,
};

/// `[controller]` for `kind = "hong_vibration"`: Hong's vibrational steering of joint 2
/// (Hong Sec. III-B, Table I).
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct HongVibrationSpec {
    /// `[controller.target]`: where joint 2 lands and joint 1 is held.
    pub target: TargetSpec,
    /// The first step's amplitude of joint 1's rate (Hong eq. 23), until the first centre
    /// crossing, rad/s.
    pub alpha1: f64,
    /// The amplitude after a centre crossing, until the joint turns; the cruise's ceiling, rad/s.
    pub alpha_max: f64,
    /// Pattern #1's amplitude after the turn, rad/s.
    pub alpha3: f64,
    /// Pattern #3's amplitude after the turn (default `alpha3`).
    pub alpha4: Option<f64>,
    /// `alpha2 / alpha(pi, 0)` for the escape over a saddle (#3, #4).
    #[serde(default = "default_alpha2_ratio")]
    pub alpha2_ratio: f64,
    /// rad/s; a number or a multiple of pi (`"6pi"`).
    pub omega1: Angle,
    /// The frequency within `delta` of the target, rad/s; a number or a multiple of pi.
    pub omega2: Angle,
    /// The distance from the target where `omega2` takes over, rad.
    #[serde(default = "default_delta")]
    pub delta: f64,
    /// The largest measured miss a landing accepts; a worse one goes round again, rad.
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// The largest averaged rate of joint 2 a landing at rest accepts, rad/s.
    #[serde(default = "default_rest_rate")]
    pub rest_rate: f64,
    /// The cruise's amplitude law: `"none"`, `"eq34"` (Hong eq. 34, the default) or `"eq40"`
    /// (Hong eq. 40).
    #[serde(default)]
    pub compensation: CompensationSpec,
    /// `"none"` (Hong's open loop) or `"per_period"` (the model corrected once per period).
    #[serde(default)]
    pub feedback: FeedbackSpec,
    /// When the vibration starts; joint 1 is held at its set point before, s.
    #[serde(default)]
    pub t_start: f64,
    /// Joint 1's hold gain `kp`, 1/s^2 (default: 400).
    #[serde(default = "default_kp")]
    pub kp: f64,
    /// Joint 1's hold gain `kv`, 1/s (default: 40).
    #[serde(default = "default_kv")]
    pub kv: f64,
    /// Attempts after an overshoot or a short turn before giving up (default: 3).
    #[serde(default = "default_max_rounds")]
    pub max_rounds: usize,
    /// `[controller.model]`: the controller's model where it differs from the plant's (default:
    /// the plant's).
    #[serde(default)]
    pub model: ModelSpec,
    /// Undo the sensors' first-order low-pass (`[sensors] lowpass_hz`) before using readings.
    #[serde(default)]
    pub unfilter: bool,
}

/// `[controller.target]`: joint 2's target, and joint 1's set point.
#[derive(Deserialize, Clone, Copy, Debug)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Joint 2's target angle, rad.
    pub psi: Angle,
    /// Joint 1's set point (default: where it starts).
    pub phi: Option<Angle>,
    /// Joint 2's rate at the target: 0 lands at rest; otherwise a point of the phase plane.
    #[serde(default)]
    pub psi_dot: f64,
}

/// `[controller] compensation`: the cruise's amplitude law.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum CompensationSpec {
    /// `"none"`: the amplitude of Hong eq. 34 at the start of the cruise, held.
    None,
    /// `"eq34"`: Hong eq. 34 every period (the default).
    #[default]
    Eq34,
    /// `"eq40"`: Hong eq. 40 every period (aim above the target by `e'`, Hong eq. 39).
    Eq40,
}

/// `[controller] feedback`: what the vibration learns from the arm while it runs.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FeedbackSpec {
    /// `"none"`: Hong's open loop, the model as given (the default).
    #[default]
    None,
    /// `"per_period"`: once per period, the drive and friction scales fitted to the readings
    /// correct the model.
    PerPeriod,
}

/// With `tolerance`, what keeps a free joint within 1e-3 rad for 10 s after the stop:
/// `1e-4 + 10 s * 9e-5 rad/s`.
fn default_rest_rate() -> f64 {
    9e-5
}
fn default_alpha2_ratio() -> f64 {
    0.8
}
/// Where `omega2` takes over, rad, argued from the averaged approach to a rest target at
/// `alpha_max`: its rate at a distance `s` is `sqrt(k s)`, `k = (d alpha_max)^2 |sin 2 y1d| / 2`
/// (eq. 33), so joint 2 spends `2 sqrt(delta / k)` in the band. An `omega1` boundary must fall in
/// it (`delta >= k T1^2 / 4`), and the band must hold the `omega1` ripple's offset of the
/// boundary samples, `(alpha_max / omega1)(1 + d cos y1d)`, which the first-order change of
/// variables removes only to `O(1/omega1^2)`: on Hong's arm (`d = 1`, `omega1 = 6 pi`, `y1d`
/// near `pi/4`) 0.04 rad and 0.15 rad. From the band, the landing plan must reach the target
/// within its 20 `omega2` periods `T2`, `delta <= k (10 T2)^2`: 0.62 rad. 0.2 sits between.
fn default_delta() -> f64 {
    0.2
}
/// Four times the fit's error on the angle (2.5e-5 rad), a third of an encoder count.
fn default_tolerance() -> f64 {
    1e-4
}
pub(super) fn default_kp() -> f64 {
    400.0
}
pub(super) fn default_kv() -> f64 {
    40.0
}

fn default_max_rounds() -> usize {
    3
}

/// Distance from the nearest multiple of `step` offset by `offset`.
fn distance_to_grid(x: f64, offset: f64, step: f64) -> f64 {
    let r = (x - offset).rem_euclid(step);
    r.min(step - r)
}

impl HongVibrationSpec {
    /// Joint 2 at rest on a saddle of the averaged system stays there, and no amplitude holds
    /// it at rest on a centre: a rest start `psi0` or target near either is refused.
    fn check_rest(&self, psi0: f64) -> Result<(), Refusal> {
        for (what, x) in [
            ("initial.psi", psi0),
            ("controller.target.psi", self.target.psi.0),
        ] {
            if distance_to_grid(x, 0.0, PI) < REST_MARGIN {
                return Err(Refusal::new(
                    Some(what.into()),
                    PlanError::NearSaddle { psi: x },
                ));
            }
        }
        let psi = self.target.psi.0;
        if distance_to_grid(psi, FRAC_PI_2, PI) < REST_MARGIN {
            let e = PlanError::NearCentre { psi };
            return Err(Refusal::new(Some("controller.target.psi".into()), e));
        }
        Ok(())
    }
}

impl ControllerSettings for HongVibrationSpec {
    fn check(&mut self, ctx: &Context) -> Result<(), FieldError> {
        for (k, v) in [
            ("alpha1", self.alpha1),
            ("alpha_max", self.alpha_max),
            ("alpha3", self.alpha3),
        ] {
            positive(k, v)?;
        }
        if let Some(a) = self.alpha4 {
            positive("alpha4", a)?;
        }
        let r = positive("alpha2_ratio", self.alpha2_ratio)?;
        if r >= 1.0 {
            return Err(FieldError::new(
                "alpha2_ratio",
                format!(
                    "expected under 1 (alpha2 < alpha(pi, 0) carries the joint over the saddle), got {r}"
                ),
            ));
        }
        vibration_frequency("omega1", self.omega1.0, ctx.control_period)?;
        vibration_frequency("omega2", self.omega2.0, ctx.control_period)?;
        positive("delta", self.delta)?;
        positive("tolerance", self.tolerance)?;
        positive("rest_rate", self.rest_rate)?;
        non_negative("t_start", self.t_start)?;
        positive("kp", self.kp)?;
        positive("kv", self.kv)?;
        finite("target.psi", self.target.psi.0)?;
        finite("target.psi_dot", self.target.psi_dot)?;
        if let Some(phi) = self.target.phi {
            finite("target.phi", phi.0)?;
        }
        self.model.check()
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        super::arm_needs::papers_arm(scene, "hong_vibration")?;
        let model = self.model.model(scene);
        if self.target.psi_dot == 0.0 {
            self.check_rest(scene.initial.psi)?;
        }
        let dt = scene.timing.control_period;
        let settings = Settings {
            alpha1: self.alpha1,
            alpha_max: self.alpha_max,
            alpha2_ratio: self.alpha2_ratio,
            alpha3: self.alpha3,
            alpha4: self.alpha4.unwrap_or(self.alpha3),
            omega1: self.omega1.0,
            omega2: self.omega2.0,
            delta: self.delta,
            tolerance: self.tolerance,
            compensation: match self.compensation {
                CompensationSpec::None => Compensation::None,
                CompensationSpec::Eq34 => Compensation::Eq34,
                CompensationSpec::Eq40 => Compensation::Eq40,
            },
            d: model.d(),
            f_v: model.joint2.viscous / model.m22,
            f_c: model.joint2.coulomb / model.m22,
            control_period: dt,
            max_rounds: self.max_rounds,
            rest_rate: self.rest_rate,
            feedback: match self.feedback {
                FeedbackSpec::None => Feedback::None,
                FeedbackSpec::PerPeriod => Feedback::PerPeriod,
            },
            joint1_stick: model.joint1.coulomb / (self.kp * model.m11(self.target.psi.0)),
        };
        if self.target.psi_dot == 0.0
            && matches!(scene.joints[1], JointMode::Passive | JointMode::Free)
        {
            let time = scene.timing.duration - self.t_start;
            out_of_reach::check(&settings, scene.initial.psi, self.target.psi.0, time)
                .map_err(|e| Refusal::new(Some("controller.target.psi".into()), e))?;
        }
        let plan = Plan {
            model,
            gains: Gains {
                kp: self.kp,
                kv: self.kv,
            },
            phi_d: self.target.phi.map_or(scene.initial.phi, |a| a.0),
            target_psi: self.target.psi.0,
            target_psi_dot: self.target.psi_dot,
            t_start: self.t_start,
            settings,
            passive: scene.joints[1] == JointMode::Passive,
            delay: scene.actuator.response.delay,
            psi_count: scene.sensors.count_or_default(1),
            unfilter_hz: match (self.unfilter, scene.sensors.lowpass_hz) {
                (false, _) => None,
                (true, fc) if fc > 0.0 => Some(fc),
                (true, _) => {
                    return Err(Refusal::at(
                        "controller.unfilter",
                        "no_lowpass",
                        "true, but the sensors have no low-pass (set [sensors] lowpass_hz)",
                    ));
                }
            },
        };
        Ok(Box::new(HongVibration::new(plan, dt)))
    }

    fn scoring(&self) -> Scoring {
        Scoring::HongLanded
    }

    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        match key {
            "compensation" => Some(&["none", "eq34", "eq40"]),
            "feedback" => Some(&["none", "per_period"]),
            _ => None,
        }
    }

    fn targets(&self) -> Targets {
        Targets {
            phi: Some("target.phi"),
            psi: Some("target.psi"),
        }
    }

    fn goal(&self) -> Goal {
        let t = &self.target;
        Goal {
            joints: [t.phi.map(|a| a.0), Some(t.psi.0)],
            phase: (t.psi_dot != 0.0).then_some((t.psi.0, t.psi_dot)),
        }
    }
}
