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
    /// A passive joint's rest target over its well's centre that no centre crossing from the
    /// start comes within `delta` of against the friction (Hong eq. 33 with eq. 38's friction;
    /// [`crate::hong::out_of_reach::check`]).
    #[error(
        "joint 2 may cross the centre at {rate:.4} rad/s at most (the fastest from rest at \
         {from:.4} rad under amplitudes up to alpha_max, or from which 0.9 alpha_max stops it on \
         the target's image; Hong eq. 33, 38 with the model's friction), and from there no \
         amplitude up to alpha_max carries it past {furthest:.4} rad against its friction, more \
         than delta short of the target {to:.4} rad"
    )]
    OutOfReach {
        /// Joint 2's rest start, rad.
        from: f64,
        /// The rest target, rad.
        to: f64,
        /// The fastest centre crossing the start and the plan allow, rad/s.
        rate: f64,
        /// The furthest turn beyond the centre from that crossing, rad.
        furthest: f64,
    },
}

impl PlanError {
    /// A stable, machine-readable name of the reason (snake_case), e.g. `near_saddle`.
    pub fn code(&self) -> &'static str {
        match self {
            PlanError::NearSaddle { .. } => "near_saddle",
            PlanError::NearCentre { .. } => "near_centre",
            PlanError::NoOrbit { .. } => "no_orbit",
            PlanError::OutOfReach { .. } => "out_of_reach",
        }
    }
}
