//! Why Hong's vibrational steering refuses a plan, or cannot start the one it has.

use thiserror::Error;

/// How near (rad) a rest end of joint 2 may come to a saddle `k pi` or, for a target, a centre
/// `pi/2 + k pi` of the averaged system (default: 0.05).
pub const REST_MARGIN: f64 = 0.05;

/// Why a plan of Hong's is refused; [`PlanError::code`] names the reason for programs.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PlanError {
    /// Joint 2 would start or land at rest within [`REST_MARGIN`] of a saddle.
    #[error(
        "{psi:.4} rad is within {REST_MARGIN} rad of a saddle (k pi) of the averaged system, \
         where joint 2 cannot be started or landed"
    )]
    NearSaddle {
        /// Joint 2's rest end, rad.
        psi: f64,
    },
    /// A rest target within [`REST_MARGIN`] of a centre, where no amplitude holds joint 2.
    #[error(
        "{psi:.4} rad is within {REST_MARGIN} rad of a centre (pi/2 + k pi): no vibration \
         amplitude brings joint 2 to rest there"
    )]
    NearCentre {
        /// The rest target, rad.
        psi: f64,
    },
    /// No averaged orbit joins the state where the vibration starts to a moving target.
    #[error(
        "no averaged orbit joins (theta2, theta2') = ({:.4}, {:.4}) to the target ({:.4}, {:.4})",
        from[0], from[1], to[0], to[1]
    )]
    NoOrbit {
        /// `(theta2, theta2')` where the vibration starts, rad and rad/s.
        from: [f64; 2],
        /// The target `(theta2, theta2')`, rad and rad/s.
        to: [f64; 2],
    },
    /// A passive joint's rest move over its well's centre whose crossing, as the plan makes
    /// it, does not come or is not seen ([`crate::hong::out_of_reach::check`]).
    #[error(
        "under alpha1 capped to {alpha:.4} (so that 0.9 alpha_max can stop the crossing on the \
         target's image), joint 2 from rest at {from:.4} rad does not cross the centre within 60 \
         s, or turns back within (alpha/omega1) of it, where the boundary samples never show the \
         crossing (Hong eq. 38 with the model's friction)"
    )]
    NoCrossing {
        /// Joint 2's rest start, rad.
        from: f64,
        /// The crossing amplitude, rad/s.
        alpha: f64,
    },
    /// A passive joint's rest move over its well's centre whose first pass takes longer than
    /// the run ([`crate::hong::out_of_reach::check`]).
    #[error(
        "the first pass takes {pass:.1} s (the crossing under alpha1 capped to {alpha:.4} from \
         rest at {from:.4} rad, then the turn under 0.9 alpha_max; Hong eq. 38 with the model's \
         friction), more than the {time:.1} s the run leaves the vibration"
    )]
    OutOfTime {
        /// Joint 2's rest start, rad.
        from: f64,
        /// The crossing amplitude, rad/s.
        alpha: f64,
        /// The first pass's duration, s.
        pass: f64,
        /// The run's duration after `t_start`, s.
        time: f64,
    },
    /// A passive joint's rest target over its well's centre that the plan's first pass does not
    /// reach against the friction (Hong eq. 33 with eq. 38's friction;
    /// [`crate::hong::out_of_reach::check`]).
    #[error(
        "joint 2 crosses the centre at {rate:.4} rad/s (alpha1 from rest at {from:.4} rad, capped \
         so that 0.9 alpha_max stops it on the target's image; Hong eq. 33, 38 with the model's \
         friction), and from there no amplitude up to alpha_max carries it past {furthest:.4} \
         rad against its friction, short of {image:.4} rad, the image at omega2 of the target \
         {to:.4} rad (the first pass must reach it: a start-over is not counted on)"
    )]
    OutOfReach {
        /// Joint 2's rest start, rad.
        from: f64,
        /// The rest target, rad.
        to: f64,
        /// The plan's centre crossing, rad/s.
        rate: f64,
        /// The furthest turn beyond the centre from that crossing, rad.
        furthest: f64,
        /// The target's averaged image at `omega2`, rad.
        image: f64,
    },
    /// A passive joint's rest target whose `omega1` image lies within `delta` of the centre, so
    /// that the landing takes over at the crossing, and which the crossing's rate does not carry
    /// to on the friction alone ([`crate::hong::out_of_reach::check`]).
    #[error(
        "the target {to:.4} rad has its omega1 image, where the crossing is capped to stop, at \
         {image:.4} rad, within delta = {delta} of the centre: the landing at omega2 takes over at \
         the crossing, at {rate:.4} rad/s, from which joint 2 slides {slide:.4} rad on its \
         friction alone, short of the {needed:.4} rad out to the target's omega2 image: the \
         landing would have to carry it on the ripple's relief of the friction, where the \
         averaged drive brakes it too (Hong eq. 32, 38)"
    )]
    LandingBand {
        /// The rest target, rad.
        to: f64,
        /// Its averaged image at `omega1`, rad.
        image: f64,
        /// `delta`, rad.
        delta: f64,
        /// The plan's centre crossing, rad/s.
        rate: f64,
        /// How far joint 2 slides from that rate on its friction alone, rad.
        slide: f64,
        /// How far the target's `omega2` image lies from the centre, rad.
        needed: f64,
    },
    /// A free joint's Pattern #1 whose turn back, on the amplitude that lets the landing stop it
    /// on the target, crosses the centre after the run's end
    /// ([`crate::hong::out_of_reach::turn_back`]).
    #[error(
        "from rest at {from:.4} rad, joint 2 turns beyond the centre under alpha_max at \
         {turn:.4} rad; to cross the centre again under {rate:.4} rad/s, the fastest that 0.9 \
         alpha_max stops on the target {to:.4} rad (its image nearer the centre, {image:.4} rad; \
         Hong eq. 33, 34), it turns back on {alpha:.4}, and that first pass takes {pass:.1} s, \
         more than the {time:.1} s the run leaves the vibration: the target is too near the centre"
    )]
    SlowTurnBack {
        /// Joint 2's rest start, rad.
        from: f64,
        /// The rest target, rad.
        to: f64,
        /// The target's averaged image nearer the centre, rad.
        image: f64,
        /// The fastest crossing `0.9 alpha_max` stops on that image, rad/s.
        rate: f64,
        /// Where joint 2 turns under `alpha_max` (averaged), rad.
        turn: f64,
        /// The turn back's amplitude, rad/s.
        alpha: f64,
        /// The first pass's duration, s.
        pass: f64,
        /// The run's duration after `t_start`, s.
        time: f64,
    },
}

impl PlanError {
    /// A stable, machine-readable name of the reason (snake_case), e.g. `near_saddle`.
    pub fn code(&self) -> &'static str {
        match self {
            PlanError::NearSaddle { .. } => "near_saddle",
            PlanError::NearCentre { .. } => "near_centre",
            PlanError::NoOrbit { .. } => "no_orbit",
            PlanError::NoCrossing { .. } => "no_crossing",
            PlanError::OutOfTime { .. } => "out_of_time",
            PlanError::OutOfReach { .. } => "out_of_reach",
            PlanError::LandingBand { .. } => "landing_band",
            PlanError::SlowTurnBack { .. } => "slow_turn_back",
        }
    }
}
