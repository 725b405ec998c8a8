//! underarm: a sandbox for experiments on underactuated planar arms.
//!
//! A scene file ([`scene`]) describes an experiment; [`experiment`] runs it on a [`plant`]
//! (Rapier multibody or the analytic reference) through [`sensors`], a controller from the
//! `underarm_control` crate, the [`actuator`] and the [`brake`]; [`record`] keeps the trace and
//! [`output`] writes it.
//!
//! A controller of your own is a [`Controller`](underarm_control::Controller); its kind, a
//! settings type registered once in a [`Registry`](scene::Registry), lets scenes name it, and
//! `underarm_cli::start` (the crate `underarm-cli`, the command line's front end, apart so that
//! this library compiles no clap) gives a binary of your own every verb with it
//! (`examples/brake_pd` in the repository is a whole crate doing so):
//!
//! ```
//! use underarm::experiment::Experiment;
//! use underarm::scene::{ControllerSettings, Refusal, Registry, Scene};
//! use underarm_control::{BrakeCommand, Command, Controller, Measurement};
//!
//! /// `kind = "push"`: a constant joint-1 torque, the brake holding joint 2.
//! #[derive(serde::Deserialize, Clone, Debug)]
//! struct Push {
//!     torque: f64,
//! }
//!
//! impl Controller for Push {
//!     fn step(&mut self, _: &Measurement) -> Command {
//!         Command { torque: self.torque, torque2: 0.0, brake: BrakeCommand::Engage }
//!     }
//! }
//!
//! impl ControllerSettings for Push {
//!     fn build(&self, _: &Scene) -> Result<Box<dyn Controller>, Refusal> {
//!         Ok(Box::new(self.clone()))
//!     }
//! }
//!
//! let mut kinds = Registry::builtin();
//! kinds.register::<Push>("push");
//! let text = "name = \"push\"\nduration = 0.5\n[brake]\n[controller]\nkind = \"push\"\ntorque = 2.0\n";
//! let mut scene = Scene::parse_with("push.toml", text, ".".as_ref(), &kinds)?;
//! scene.set("controller.torque", 4.0)?; // a dotted key, through every check of the loader
//! let result = Experiment::new(&scene)?.run();
//! let summary = underarm::output::summary(&result);
//! assert_eq!(summary["controller"], "push");
//! assert!(result.final_state.phi > 0.0 && result.trace.samples.len() == 500);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod actuator;
pub mod angle;
pub mod brake;
mod builtin;
pub mod commanded;
pub mod experiment;
pub mod kinematics;
pub mod limits;
mod lockstep;
pub mod output;
pub mod plant;
pub mod plot;
pub mod progress;
pub mod record;
#[cfg(feature = "render")]
pub mod render;
pub mod robustness;
mod safe_write;
pub mod scene;
pub mod sensors;
pub mod shard;
pub mod staging;
pub mod style;
pub mod sweep;
