//! Arai & Tachi 1991: brake-switching position control of an arm with a passive joint.
//!
//! Joint 2 has a holding brake instead of a motor. With the brake released it is driven through
//! the dynamic coupling by joint 1 (computed torque, Arai eq. 3-4, with PID feedback, eq. 5 or
//! 8, or an observer, eq. 10-13) along a trajectory (eq. 14-16) whose joint-1 tables are
//! precomputed (Sec. III-C); with the brake engaged joint 1 moves alone. A PTP move chains the
//! two (Sec. III-D); [`min_time`] plans the same move for the shortest time under a bound on
//! the whole joint-1 torque.

pub mod braked;
pub mod computed_torque;
pub mod error;
pub mod feedback;
pub mod gains;
pub mod joint1;
pub mod min_time;
pub mod observer;
pub mod plan;
pub mod profile;
pub mod ptp;
pub mod report;
pub mod search;
pub mod settle;
pub mod step;
pub mod table;
pub mod track;
pub mod trajectory;

pub use error::PlanError;
pub use feedback::{Desired, Law, PassiveFeedback};
pub use gains::{GainSchedule, Gains};
pub use plan::{Joint1Path, PtpPlan, PtpRequest, plan};
pub use ptp::PtpController;
pub use step::{StepConfig, StepController};
pub use track::TrackController;
pub use trajectory::PsiTrajectory;

#[cfg(test)]
mod sim_tests;
#[cfg(test)]
mod testsim;
