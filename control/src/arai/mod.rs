//! Arai & Tachi 1991: brake-switching position control of an arm with a passive joint.
//!
//! Joint 2 has a holding brake instead of a motor. With the brake released it is driven through
//! the dynamic coupling by joint 1 (computed torque, Arai eq. 3-4, with PID feedback, eq. 5 or
//! 8, or an observer, eq. 10-13) along a trajectory (eq. 14-16) whose joint-1 tables are
//! precomputed (Sec. III-C); with the brake engaged joint 1 moves alone. A PTP move chains the
//! two (Sec. III-D); [`min_time`] plans the same move for the shortest time under a bound on
//! the whole joint-1 torque.

mod braked;
mod computed_torque;
pub mod error;
mod feedback;
mod gains;
mod joint1;
mod measured_start;
pub mod min_time;
mod observer;
mod plan;
mod profile;
mod ptp;
mod report;
mod search;
mod settle;
mod step;
mod table;
mod track;
pub mod trajectory;

pub use braked::{Arc, BangBang, Braked, State1};
pub use error::PlanError;
pub use feedback::Law;
pub use gains::{GainSchedule, Gains};
pub use measured_start::{MeasuredStart, Replan};
pub use plan::{Joint1Path, PtpPlan, PtpRequest, plan};
pub use profile::{PhiPoint, Transfer};
pub use ptp::PtpController;
pub use step::{StepConfig, StepController};
pub use table::PassiveTable;
pub use track::TrackController;
pub use trajectory::{PsiPoint, PsiTrajectory};

#[cfg(test)]
mod sim_tests;
#[cfg(test)]
mod testsim;
