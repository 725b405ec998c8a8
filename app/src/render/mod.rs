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

pub use animation::{AnimationFormat, AnimationWriter, write_png};
pub use gpu::{REQUIRE_GPU_VAR, RenderError, gpu_required};
pub use live::{BrakeMode, Live};
pub use offscreen::{Frame, Offscreen};
pub use params::{Choice, Param, Quantity};
pub use pose::{ArmPose, View, paint, paint_stick};
pub use run::{RenderOptions, render_animation, render_run, trail};
pub use window::{HELP, ViewOptions, run_window};
