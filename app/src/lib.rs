//! underarm: a sandbox for experiments on underactuated planar arms.
//!
//! A scene file ([`scene`]) describes an experiment; [`experiment`] runs it on a [`plant`]
//! (Rapier multibody or the analytic reference) through [`sensors`], a controller from the
//! `underarm_control` crate, the [`actuator`] and the [`brake`]; [`record`] keeps the trace and
//! [`output`] writes it.

pub mod actuator;
pub mod bench;
pub mod brake;
pub mod cli;
pub mod experiment;
pub mod kinematics;
pub mod output;
pub mod plant;
pub mod plot;
pub mod record;
#[cfg(feature = "render")]
pub mod render;
pub mod robustness;
pub mod scene;
pub mod sensors;
pub mod style;
pub mod sweep;
pub mod trace_stream;
