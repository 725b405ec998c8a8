//! underarm's control crate: the arm model and the controllers. It knows nothing of the physics
//! engine, of files or of the time of day.

// The workspace denies `unsafe_code` (the library and the CLI allow it on their few libc calls);
// this crate has none and forbids it.
#![forbid(unsafe_code)]

pub mod arai;
pub mod dynamics;
pub mod filter;
pub mod hong;
pub mod ilqr;
pub mod integrate;
mod interface;
pub mod lqr;
pub mod model;
pub mod open_loop;
pub mod pd;
pub mod rest;
pub mod swing_up;

pub use interface::{
    Aim, BrakeCommand, Command, Controller, Measurement, Report, ReportValue, TruthRead,
};
pub use model::{ArmModel, ArmParams, ArmState, Friction, Gravity, Link};
/// The linear algebra the model's API speaks (`Vector2`, `Matrix4`, ...), at its version.
pub use nalgebra;
