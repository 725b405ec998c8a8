//! The arm on screen (feature `render`): an [`ArmPose`] painted with egui shapes and drawn by
//! wgpu, off-screen (frames, animations, stick diagram) or in a window.

mod animation;
mod flat;
mod fonts;
mod gpu;
mod live;
mod offscreen;
mod params;
mod pose;
mod run;
mod window;

pub(crate) use animation::AnimationFormat;
pub use animation::write_png;
pub use gpu::{RenderError, gpu_required};
pub(crate) use live::Live;
pub use offscreen::{Frame, Offscreen};
pub use pose::{ArmPose, View};
pub(crate) use run::{RenderOptions, render_animation, render_run, trail};
pub(crate) use window::{ViewOptions, run_window};
