//! underarm: a sandbox for experiments on underactuated planar arms.

pub mod brake;
pub mod record;
