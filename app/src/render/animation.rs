//! Writing frames: single PNGs, an animated GIF (image) or APNG (png).

use super::gpu::RenderError;
use super::offscreen::Frame;
use std::path::Path;

/// The animation's container.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimationFormat {
    Gif,
    Apng,
}

impl AnimationFormat {
    pub fn extension(self) -> &'static str {
        match self {
            AnimationFormat::Gif => "gif",
            AnimationFormat::Apng => "png",
        }
    }
}

pub fn write_png(frame: &Frame, path: &Path) -> Result<(), RenderError> {
    let bytes = crate::plot::encode_png(&frame.rgb(), frame.width, frame.height);
    crate::output::write_new(path, |w| w.write_all(&bytes)).map_err(|e| RenderError::write(path, e))
}

/// An endlessly repeating animation of `frames`, each shown for `1/fps` s.
pub fn write_animation(
    frames: &[Frame],
    fps: u32,
    format: AnimationFormat,
    path: &Path,
) -> Result<(), RenderError> {
    let err = |e: &dyn std::fmt::Display| RenderError::write(path, e);
    let file = std::fs::File::create_new(path).map_err(|e| err(&e))?;
    let out = std::io::BufWriter::new(file);
    match format {
        AnimationFormat::Gif => {
            use image::codecs::gif::{GifEncoder, Repeat};
            // Speed 30 of 1..30: the fastest palette search, plenty for flat-coloured frames.
            let mut enc = GifEncoder::new_with_speed(out, 30);
            enc.set_repeat(Repeat::Infinite).map_err(|e| err(&e))?;
            let delay = image::Delay::from_numer_denom_ms(1000, fps.max(1));
            let gif_frames = frames.iter().map(|f| {
                // The buffer has exactly width x height x 4 bytes.
                let img = image::RgbaImage::from_raw(f.width, f.height, f.rgba.clone())
                    .expect("frame size");
                image::Frame::from_parts(img, 0, 0, delay)
            });
            enc.encode_frames(gif_frames).map_err(|e| err(&e))
        }
        AnimationFormat::Apng => {
            let (w, h) = frames.first().map_or((1, 1), |f| (f.width, f.height));
            let mut enc = png::Encoder::new(out, w, h);
            enc.set_color(png::ColorType::Rgb);
            enc.set_depth(png::BitDepth::Eight);
            enc.set_animated(frames.len() as u32, 0)
                .map_err(|e| err(&e))?;
            enc.set_frame_delay(1, fps.clamp(1, u16::MAX as u32) as u16)
                .map_err(|e| err(&e))?;
            let mut writer = enc.write_header().map_err(|e| err(&e))?;
            for f in frames {
                writer.write_image_data(&f.rgb()).map_err(|e| err(&e))?;
            }
            writer.finish().map_err(|e| err(&e))
        }
    }
}
