//! Hong 2002: open-loop vibrational control of a free or passive joint.

pub mod averaging;
pub mod compensation;
pub mod controller;
pub mod error;
pub mod estimate;
pub mod landing;
pub mod linearization;
pub mod machine;
pub mod patterns;
pub mod side_by_side;
pub mod unfilter;
pub mod vibration;

pub use controller::{Gains, HongVibration, Plan};
pub use error::PlanError;
pub use machine::{Compensation, Feedback, Settings};
pub use side_by_side::HongAveraging;

#[cfg(test)]
mod sim;
