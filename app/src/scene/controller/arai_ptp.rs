//! `kind = "arai_ptp"`: the three-period PTP move of Arai Sec. III-D (Fig. 8), with
//! `phi_d(T1), phi'_d(T1)` chosen to minimise the positioning time.

use super::arai_common::{
    GainsSpec, LawSpec, ModelSpec, check_h2, check_pole, default_h2, law, schedule,
};
use super::{Context, ControllerSettings, Goal, Scoring, Targets};
use crate::brake::BrakeInitially;
use crate::scene::angle::Angle;
use crate::scene::{FieldError, Refusal, Scene, finite, positive};
use serde::Deserialize;
use std::f64::consts::TAU;
use underarm_control::Controller;
use underarm_control::arai::{
    MeasuredStart, PlanError, PtpController, PtpPlan, PtpRequest, Replan, min_time, plan,
};
use underarm_control::model::ArmModel;

/// `[controller.target]`: where the PTP move ends.
#[derive(Deserialize, Clone, Copy, Debug)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Joint 1's target angle, rad.
    pub phi: Angle,
    /// Joint 2's target angle, rad.
    pub psi: Angle,
}

/// `arrival_band = { phi, psi }`: how close to the target counts as arrived.
#[derive(Deserialize, Clone, Copy, Debug)]
#[serde(deny_unknown_fields)]
pub struct Band {
    /// Joint 1's half-width, rad.
    pub phi: Angle,
    /// Joint 2's half-width, rad.
    pub psi: Angle,
}

/// `plan = "paper" | "min_time"`.
#[derive(Deserialize, Clone, Copy, Debug, Default, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum PlanSpec {
    /// Sec. III-D: sinusoidal patterns and eq. 14, under `tau_max`.
    #[default]
    Paper,
    /// The fastest move under `torque_bound` on the whole joint-1 torque.
    MinTime,
}

/// `[controller]` for `kind = "arai_ptp"`: Arai's three-period PTP move (Arai Sec. III-D, Fig. 8).
#[derive(Deserialize, Clone, Debug)]
#[serde(deny_unknown_fields)]
pub struct AraiPtpSpec {
    /// `[controller.target]`: the move's end point.
    pub target: Target,
    /// `[controller] plan`: how the move is planned (default: `"paper"`).
    #[serde(default)]
    pub plan: PlanSpec,
    /// `plan = "min_time"`: the bound on the whole joint-1 torque, friction included, N m
    /// (default: the actuator's limit).
    pub torque_bound: Option<f64>,
    /// Bound on the inertial part of the joint-1 torque (Arai eq. 15), N m. Default: the
    /// paper's 12 N m, or the largest below it whose plan fits the actuator and the brake.
    pub tau_max: Option<f64>,
    /// Triple pole of the passive-joint law and of joint-1 feedback, rad/s.
    #[serde(default = "default_pole")]
    pub pole: f64,
    /// `[controller] law`: the passive-joint feedback law (default: `"8"`, Arai eq. 8).
    #[serde(default)]
    pub law: LawSpec,
    /// `[controller] gains`: scheduled or fixed gains (default: `"scheduled"`).
    #[serde(default)]
    pub gains: GainsSpec,
    /// The observer's pole (`law = "observer"`, Arai eq. 12), rad/s (default: 100).
    #[serde(default = "default_h2")]
    pub h2: f64,
    /// `[controller] model`: the arm the controller's model is built from (default: `"plant"`).
    #[serde(default)]
    pub model: ModelSpec,
    /// Default: one count of each joint's encoder.
    pub arrival_band: Option<Band>,
}

/// The paper's `tau_max`, N m.
const PAPER_TAU_MAX: f64 = 12.0;

/// The paper's plan at `tau_max`, or, with none given, at the largest `tau_max` up to the
/// paper's whose plan the actuator and the brake allow (bisection to 1/256 of it).
fn paper_plan(
    model: &ArmModel,
    request: &PtpRequest,
    tau_max: Option<f64>,
) -> Result<PtpPlan, PlanError> {
    let at = |tau_max: f64| {
        plan(
            model,
            &PtpRequest {
                tau_max,
                ..*request
            },
        )
    };
    if let Some(t) = tau_max {
        return at(t);
    }
    let first = at(PAPER_TAU_MAX);
    if !matches!(
        first,
        Err(PlanError::TorqueLimit { .. } | PlanError::BrakeSlip { .. })
    ) {
        return first;
    }
    let (mut lo, mut hi) = (0.0, PAPER_TAU_MAX);
    let mut best = None;
    for _ in 0..8 {
        let mid = 0.5 * (lo + hi);
        match at(mid) {
            Ok(p) => {
                best = Some(p);
                lo = mid
            }
            Err(_) => hi = mid,
        }
    }
    best.map_or(first, Ok)
}

/// How far a first reading may lie from the scene's start before the move is planned from the
/// reading, `[phi, psi]` rad: one count of each encoder (a reading puts the joint within a count
/// of it, so a start within a count is as good as the reading), or, for an ideal encoder, which
/// reads the angle itself, 1e-9 rad (rounding).
fn encoder_counts(scene: &Scene) -> [f64; 2] {
    scene
        .sensors
        .counts_per_rev
        .map(|c| if c > 0 { TAU / c as f64 } else { 1e-9 })
}

fn default_pole() -> f64 {
    41.5
}

impl AraiPtpSpec {
    /// The arrival band, `[phi, psi]`: as given, or one count of each encoder (of the paper's
    /// encoders, 200 000 and 24 000 P/R, where the scene's are ideal).
    fn band(&self, scene: &Scene) -> [f64; 2] {
        if let Some(b) = self.arrival_band {
            return [b.phi.0, b.psi.0];
        }
        [0, 1].map(|j| scene.sensors.count_or_default(j))
    }

    /// The move from the scene's `[initial]` state (which the encoders' first reading may
    /// replace: [`MeasuredStart`]).
    fn ptp(&self, scene: &Scene) -> Result<PtpController, Refusal> {
        super::arm_needs::papers_arm(scene, "arai_ptp")?;
        let brake = match scene.brake {
            Some(b) if b.initially == BrakeInitially::Holding => b,
            _ => {
                return Err(Refusal::at(
                    "brake",
                    "needs_brake",
                    "arai_ptp starts with joint 2 held: the scene needs a [brake] with \
                     initially = \"holding\"",
                ));
            }
        };
        let s = scene.initial;
        if s.phi_dot != 0.0 || s.psi_dot != 0.0 {
            return Err(Refusal::at(
                "initial",
                "not_at_rest",
                format!(
                    "arai_ptp starts from rest: [initial] has phi_dot = {}, psi_dot = {}",
                    s.phi_dot, s.psi_dot
                ),
            ));
        }
        let model = self.model.model(scene);
        let request = PtpRequest {
            phi0: s.phi,
            psi0: s.psi,
            phi_end: self.target.phi.0,
            psi_end: self.target.psi.0,
            tau_max: self.tau_max.unwrap_or(PAPER_TAU_MAX),
            dt: scene.timing.control_period,
            torque_limit: Some(scene.actuator.torque_limit),
            holding_torque: Some(brake.params.holding_torque),
        };
        let plan = match self.plan {
            PlanSpec::Paper => paper_plan(&model, &request, self.tau_max),
            PlanSpec::MinTime => min_time::plan(
                &model,
                &request,
                self.torque_bound.unwrap_or(scene.actuator.torque_limit),
            ),
        }
        .map_err(|e| Refusal::new(Some(plan_error_key(&e).into()), e))?;
        if plan.positioning_time() > scene.timing.duration {
            return Err(Refusal::at(
                "duration",
                "too_long",
                format!(
                    "the move takes {:.3} s, longer than the run's duration of {} s",
                    plan.positioning_time(),
                    scene.timing.duration
                ),
            ));
        }
        Ok(PtpController::new(
            model,
            plan,
            law(self.law, self.h2),
            schedule(self.gains, &model, s.psi, self.pole),
            self.pole,
            self.band(scene),
        ))
    }
}

impl ControllerSettings for AraiPtpSpec {
    fn check(&mut self, _: &Context) -> Result<(), FieldError> {
        finite("target.phi", self.target.phi.0)?;
        finite("target.psi", self.target.psi.0)?;
        if let Some(t) = self.tau_max {
            if self.plan != PlanSpec::Paper {
                return Err(FieldError::new(
                    "tau_max",
                    "expected only with plan = \"paper\" (the minimum-time plan bounds \
                     torque_bound)",
                ));
            }
            positive("tau_max", t)?;
        }
        check_pole(self.pole)?;
        if let Some(b) = self.torque_bound {
            if self.plan != PlanSpec::MinTime {
                return Err(FieldError::new(
                    "torque_bound",
                    "expected only with plan = \"min_time\" (the paper's plan bounds tau_max)",
                ));
            }
            positive("torque_bound", b)?;
        }
        if let Some(b) = self.arrival_band {
            positive("arrival_band.phi", b.phi.0)?;
            positive("arrival_band.psi", b.psi.0)?;
        }
        check_h2(self.h2)
    }

    fn build(&self, scene: &Scene) -> Result<Box<dyn Controller>, Refusal> {
        let nominal = self.ptp(scene)?;
        let (spec, from) = (self.clone(), scene.clone());
        let replan: Replan = Box::new(move |phi, psi| {
            let mut from = from.clone();
            from.initial.phi = phi;
            from.initial.psi = psi;
            spec.ptp(&from).map_err(|r| r.reason().to_string())
        });
        Ok(Box::new(MeasuredStart::new(
            nominal,
            encoder_counts(scene),
            replan,
        )))
    }

    fn scoring(&self) -> Scoring {
        Scoring::Arrival
    }

    fn choices(&self, key: &str) -> Option<&'static [&'static str]> {
        match key {
            "plan" => Some(&["paper", "min_time"]),
            _ => super::arai_common::choices(key),
        }
    }

    fn targets(&self) -> Targets {
        Targets {
            phi: Some("target.phi"),
            psi: Some("target.psi"),
        }
    }

    fn goal(&self) -> Goal {
        Goal {
            joints: [Some(self.target.phi.0), Some(self.target.psi.0)],
            phase: None,
        }
    }
}

/// The scene key a refused plan founders on.
fn plan_error_key(e: &PlanError) -> &'static str {
    match e {
        PlanError::NearUncontrollable { .. } => "controller.target.psi",
        PlanError::TorqueLimit { .. } => "actuator.torque_limit",
        PlanError::BrakeSlip { .. } => "brake.holding_torque",
        PlanError::TooShort { .. } => "duration",
        PlanError::Unreachable { .. } => "controller.target.phi",
        PlanError::TooSlow { .. } => "controller.tau_max",
        PlanError::BadParameter { what, .. } => match *what {
            "torque_bound" => "controller.torque_bound",
            "tau_max" => "controller.tau_max",
            _ => "control_period",
        },
        PlanError::NoMinTimePlan { .. } => "controller.torque_bound",
    }
}
