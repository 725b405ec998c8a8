//! Hong 2002: open-loop vibrational control of a free or passive joint.

mod averaging;
mod compensation;
mod controller;
pub mod error;
mod estimate;
mod landing;
mod linearization;
mod machine;
pub mod out_of_reach;
mod patterns;
mod reach;
mod side_by_side;
mod unfilter;
mod vibration;

pub use controller::{Gains, HongVibration, Plan};
pub use error::PlanError;
pub use machine::{Compensation, Feedback, Settings};
pub use side_by_side::HongAveraging;
pub use vibration::MAX_PERIOD_STEPS;

#[cfg(test)]
pub(crate) mod sim;
