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

pub use animation::{AnimationFormat, write_png};
pub use gpu::{RenderError, gpu_required};
pub use offscreen::{Frame, Offscreen};
pub use pose::{ArmPose, View};
pub(crate) use run::trail;
pub use run::{RenderOptions, render_animation, render_run};
pub use window::{ViewError, ViewOptions, view};
