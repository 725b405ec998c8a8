//! underarm: a sandbox for experiments on underactuated planar arms.

pub mod brake;
pub mod kinematics;
pub mod plot;
pub mod record;
pub mod style;
