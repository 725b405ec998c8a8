//! Why a plan is refused before the run.

use thiserror::Error;

/// Why Arai's planner refuses a move; [`PlanError::code`] names the reason for programs.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PlanError {
    /// Joint 2's path passes where `|M21|` is under the controllability margin.
    #[error(
        "joint 2 would pass psi = {psi:.4} rad, where |M21| = {m21:.5} kg m^2 is below the \
         controllability margin {margin:.5} kg m^2 by {short:.5} (M21 = 0 at |psi| = {singular:.4} rad)",
        short = margin - m21.abs()
    )]
    NearUncontrollable {
        /// Where joint 2 would pass, rad.
        psi: f64,
        /// `M21` there, kg m^2 (Arai eq. 2).
        m21: f64,
        /// The controllability margin on `|M21|`, kg m^2.
        margin: f64,
        /// The `|psi|` where `M21 = 0`, rad.
        singular: f64,
    },
    /// The plan needs more joint-1 torque than the actuator gives.
    #[error(
        "the plan needs {needed:.3} N m of joint-1 torque at t = {t:.3} s ({period}), over the \
         actuator's limit of {limit:.3} N m by {excess:.3} N m",
        excess = needed.abs() - limit
    )]
    TorqueLimit {
        /// The torque the plan needs, N m.
        needed: f64,
        /// The actuator's limit, N m.
        limit: f64,
        /// When, s from the start.
        t: f64,
        /// The PTP period it falls in.
        period: &'static str,
    },
    /// The plan loads the brake over its holding torque.
    #[error(
        "the plan loads the brake with {needed:.3} N m at t = {t:.3} s ({period}), over its \
         holding torque of {limit:.3} N m by {excess:.3} N m: joint 2 would slip",
        excess = needed.abs() - limit
    )]
    BrakeSlip {
        /// The torque the plan loads the brake with, N m.
        needed: f64,
        /// The brake's holding torque, N m.
        limit: f64,
        /// When, s from the start.
        t: f64,
        /// The PTP period it falls in.
        period: &'static str,
    },
    /// The run is too short for joint 2's motion and the brake windows.
    #[error(
        "the motion of joint 2 from {psi0:.4} to {psi_end:.4} rad would take {motion:.3} s, leaving no time for it within {duration:.3} s (the brake windows take {windows:.3} s)"
    )]
    TooShort {
        /// Joint 2's start, rad.
        psi0: f64,
        /// Joint 2's target, rad.
        psi_end: f64,
        /// How long joint 2's motion takes, s.
        motion: f64,
        /// The run's length, s.
        duration: f64,
        /// How long the brake windows take, s.
        windows: f64,
    },
    /// No plan reaches the joint-1 target within the periods allowed.
    #[error(
        "no plan reaches phi = {phi_end:.4} rad with periods (i) and (iii) of at most \
         {max_period} s each under tau_max"
    )]
    Unreachable {
        /// Joint 1's target, rad.
        phi_end: f64,
        /// The longest period (i) or (iii) allowed, s.
        max_period: f64,
    },
    /// `tau_max` is too small for joint 2 to move in the time the planner considers.
    #[error(
        "tau_max = {tau_max} N m would move joint 2 in {motion:.3e} s, longer than the {max} s \
         the planner considers: raise tau_max"
    )]
    TooSlow {
        /// The torque the trajectory may use, N m.
        tau_max: f64,
        /// How long joint 2 would take, s.
        motion: f64,
        /// The longest motion the planner considers, s.
        max: f64,
    },
    /// No minimum-time plan keeps the brake windows' torque under the bound.
    #[error(
        "no minimum-time plan under torque_bound = {bound} N m: at no joint-1 rate at T1 up to \
         8 rad/s can joint 2 be brought from rest to rest at its target within 5 s with the \
         brake windows' torque under the bound"
    )]
    NoMinTimePlan {
        /// The bound on the whole joint-1 torque, N m.
        bound: f64,
    },
    /// A parameter of the request is out of its range.
    #[error("{what} must be {expected}, got {got}")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// Its range, in words.
        expected: &'static str,
        /// The value given.
        got: f64,
    },
}

impl PlanError {
    /// A stable, machine-readable name of the reason (snake_case), e.g. `torque_limit`.
    pub fn code(&self) -> &'static str {
        match self {
            PlanError::NearUncontrollable { .. } => "near_uncontrollable",
            PlanError::TorqueLimit { .. } => "torque_limit",
            PlanError::BrakeSlip { .. } => "brake_slip",
            PlanError::TooShort { .. } => "too_short",
            PlanError::Unreachable { .. } => "unreachable",
            PlanError::TooSlow { .. } => "too_slow",
            PlanError::NoMinTimePlan { .. } => "no_min_time_plan",
            PlanError::BadParameter { .. } => "bad_parameter",
        }
    }
}
