//! `underarm render`: a recorded run as PNG frames, an animation and a stick diagram.

use super::animation::{AnimationFormat, AnimationWriter, write_png};
use super::gpu::RenderError;
use super::offscreen::Offscreen;
use super::pose::{ArmPose, paint_stick};
use crate::plot::sample_every;
use crate::progress::Progress;
use crate::record::Trace;
use crate::scene::Scene;
use std::path::{Path, PathBuf};

/// How [`render_run`] draws a run (default: 640x480 at 25 frames per second, a GIF, every
/// frame written, a stick pose every 0.05 s).
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
    /// Frames per second of simulated time.
    pub fps: u32,
    /// The animation's container.
    pub format: AnimationFormat,
    /// Also write every frame as `frames/frame_NNNNN.png`.
    pub frames: bool,
    /// Time between the stick diagram's poses, s.
    pub stick_interval: f64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 640,
            height: 480,
            fps: 25,
            format: AnimationFormat::Gif,
            frames: true,
            stick_interval: 0.05,
        }
    }
}

/// How much of the end point's past the trail shows, s.
const TRAIL_SECONDS: f64 = 1.0;
/// Spacing of the trail's points, s.
const TRAIL_STEP: f64 = 0.01;

/// The end point's positions over the trail before sample `k`, oldest first.
pub(crate) fn trail(trace: &Trace, k: usize, lengths: [f64; 2]) -> Vec<(f64, f64)> {
    let step = ((TRAIL_STEP / trace.control_period).round() as usize).max(1);
    let span = (TRAIL_SECONDS / trace.control_period).round() as usize;
    let start = k.saturating_sub(span);
    let mut idx: Vec<usize> = (start..=k).step_by(step).collect();
    if idx.last() != Some(&k) {
        idx.push(k);
    }
    idx.into_iter()
        .map(|j| {
            let s = &trace.samples[j].truth;
            crate::kinematics::joints(lengths, s.phi, s.psi)[2]
        })
        .collect()
}

/// A short animation of a run for `underarm run` (`[output] animation`): `dir/animation.gif`,
/// 480x360 at 20 frames per second of simulated time.
pub fn render_animation(dir: &Path, scene: &Scene, trace: &Trace) -> Result<PathBuf, RenderError> {
    let opts = RenderOptions {
        width: 480,
        height: 360,
        fps: 20,
        frames: false,
        ..RenderOptions::default()
    };
    let mut gpu = Offscreen::new(opts.width, opts.height)?;
    let lengths = [scene.arm.link1.length, scene.arm.link2.length];
    let every = animation_every(trace.samples.len(), trace.control_period, opts.fps);
    let times = sample_every(trace, every as f64 * trace.control_period);
    let path = dir.join("animation.gif");
    let mut animation = AnimationWriter::create(
        &path,
        opts.format,
        opts.fps,
        times.len() as u32,
        (opts.width, opts.height),
    )?;
    for k in times {
        let pose = ArmPose::from_trace(trace, k, scene);
        animation.push(&gpu.render(&pose, &trail(trace, k, lengths))?)?;
    }
    animation.finish()?;
    Ok(path)
}

/// The most frames `[output] animation` draws: 30 s at its 20 frames a second (at 480 x 360,
/// about 8 kB a frame: some 5 MB). A longer run's frames are spread evenly over it, and its
/// animation plays faster than the run (`underarm render` draws every frame).
pub const MAX_ANIMATION_FRAMES: usize = 600;

/// Control periods between the frames of `[output] animation` of a run of `samples` periods
/// of `control_period` s: one frame every `1 / fps` s, or fewer, so that at most
/// [`MAX_ANIMATION_FRAMES`] (the last sample included) are drawn.
fn animation_every(samples: usize, control_period: f64, fps: u32) -> usize {
    let real_time = ((1.0 / (f64::from(fps) * control_period)).round() as usize).max(1);
    real_time.max(samples.div_ceil(MAX_ANIMATION_FRAMES - 1))
}

/// Renders the run into `dir`: `frames/` (when asked), `animation.gif` or `animation.png`
/// (APNG) and `stick.png`, telling `progress` of each frame. Returns the files written.
pub fn render_run(
    dir: &Path,
    scene: &Scene,
    trace: &Trace,
    opts: &RenderOptions,
    progress: &dyn Progress,
) -> Result<Vec<PathBuf>, RenderError> {
    let lengths = [scene.arm.link1.length, scene.arm.link2.length];
    let mut gpu = Offscreen::new(opts.width, opts.height)?;
    let mut written = Vec::new();
    let frames_dir = dir.join("frames");
    if opts.frames {
        std::fs::create_dir_all(&frames_dir).map_err(|e| RenderError::write(&frames_dir, e))?;
    }
    let anim = dir.join(format!("animation.{}", opts.format.extension()));
    let times = sample_every(trace, 1.0 / opts.fps as f64);
    let mut animation = AnimationWriter::create(
        &anim,
        opts.format,
        opts.fps,
        times.len() as u32,
        (opts.width, opts.height),
    )?;
    // Each frame goes to the encoder as it is drawn: memory does not grow with the run.
    progress.start(times.len() as u64);
    for (i, k) in times.into_iter().enumerate() {
        let pose = ArmPose::from_trace(trace, k, scene);
        let frame = gpu.render(&pose, &trail(trace, k, lengths))?;
        if opts.frames {
            let path = frames_dir.join(format!("frame_{i:05}.png"));
            write_png(&frame, &path)?;
            written.push(path);
        }
        animation.push(&frame)?;
        progress.advance(1);
    }
    progress.finish();
    animation.finish()?;
    written.push(anim);

    let poses: Vec<ArmPose> = sample_every(trace, opts.stick_interval)
        .into_iter()
        .map(|k| ArmPose::from_trace(trace, k, scene))
        .collect();
    let stick =
        gpu.render_with(|painter, rect| paint_stick(painter, rect, &poses, opts.stick_interval))?;
    let path = dir.join("stick.png");
    write_png(&stick, &path)?;
    written.push(path);
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The frames [`sample_every`] draws of `n` samples at `every` periods apart.
    fn frames(n: usize, every: usize) -> usize {
        n.div_ceil(every) + usize::from(!(n - 1).is_multiple_of(every))
    }

    #[test]
    fn a_long_run_s_animation_is_capped_and_a_short_one_is_real_time() {
        // The default scene (1.5 s at 1 ms): a frame every 50 periods, as before the cap.
        assert_eq!(animation_every(1500, 1e-3, 20), 50);
        assert_eq!(animation_every(599 * 50, 1e-3, 20), 50);
        // A minute, an hour, 1e8 periods: at most the cap.
        for n in [60_000, 3_600_000, 100_000_000, 30_001] {
            let f = frames(n, animation_every(n, 1e-3, 20));
            assert!(
                (MAX_ANIMATION_FRAMES / 2..=MAX_ANIMATION_FRAMES).contains(&f),
                "{n}: {f}"
            );
        }
    }
}
