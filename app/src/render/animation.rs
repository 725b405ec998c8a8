//! Writing frames: single PNGs, an animated GIF (image) or APNG (png).

use super::gpu::RenderError;
use super::offscreen::Frame;
use image::codecs::gif::{GifEncoder, Repeat};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// The animation's container.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimationFormat {
    /// `animation.gif`.
    Gif,
    /// `animation.png`, an animated PNG.
    Apng,
}

impl AnimationFormat {
    pub(crate) fn extension(self) -> &'static str {
        match self {
            AnimationFormat::Gif => "gif",
            AnimationFormat::Apng => "png",
        }
    }
}

/// Writes `frame` to `path` as a PNG.
pub fn write_png(frame: &Frame, path: &Path) -> Result<(), RenderError> {
    let bytes = crate::plot::encode_png(&frame.rgb(), frame.width, frame.height);
    crate::safe_write::write_new(path, |w| w.write_all(&bytes))
        .map_err(|e| RenderError::write(path, e))
}

/// An endlessly repeating animation, written frame by frame as the frames are drawn (each shown
/// for `1/fps` s): only the encoder's state is held, never the frames.
pub(crate) struct AnimationWriter {
    path: PathBuf,
    encoder: Encoder,
    /// The file again, to sync it once the encoder has written its end.
    file: File,
}

enum Encoder {
    Gif(GifEncoder<BufWriter<File>>, image::Delay),
    Apng(png::Writer<BufWriter<File>>),
}

impl AnimationWriter {
    /// Creates `path` for `frames` frames of `width` x `height` (APNG states the count first).
    pub(crate) fn create(
        path: &Path,
        format: AnimationFormat,
        fps: u32,
        frames: u32,
        (width, height): (u32, u32),
    ) -> Result<AnimationWriter, RenderError> {
        let err = |e: &dyn std::fmt::Display| RenderError::write(path, e);
        let file = File::create_new(path).map_err(|e| err(&e))?;
        let out = BufWriter::new(file.try_clone().map_err(|e| err(&e))?);
        let encoder = match format {
            AnimationFormat::Gif => {
                // Speed 30 of 1..30: the fastest palette search, plenty for flat-coloured frames.
                let mut enc = GifEncoder::new_with_speed(out, 30);
                enc.set_repeat(Repeat::Infinite).map_err(|e| err(&e))?;
                Encoder::Gif(enc, image::Delay::from_numer_denom_ms(1000, fps.max(1)))
            }
            AnimationFormat::Apng => {
                let mut enc = png::Encoder::new(out, width, height);
                enc.set_color(png::ColorType::Rgb);
                enc.set_depth(png::BitDepth::Eight);
                enc.set_animated(frames.max(1), 0).map_err(|e| err(&e))?;
                enc.set_frame_delay(1, fps.clamp(1, u16::MAX as u32) as u16)
                    .map_err(|e| err(&e))?;
                Encoder::Apng(enc.write_header().map_err(|e| err(&e))?)
            }
        };
        Ok(AnimationWriter {
            path: path.to_path_buf(),
            encoder,
            file,
        })
    }

    pub(crate) fn push(&mut self, f: &Frame) -> Result<(), RenderError> {
        let path = &self.path;
        let err = |e: &dyn std::fmt::Display| RenderError::write(path, e);
        match &mut self.encoder {
            Encoder::Gif(enc, delay) => {
                // The buffer has exactly width x height x 4 bytes.
                let img = image::RgbaImage::from_raw(f.width, f.height, f.rgba.clone())
                    .expect("frame size");
                enc.encode_frame(image::Frame::from_parts(img, 0, 0, *delay))
                    .map_err(|e| err(&e))
            }
            Encoder::Apng(w) => w.write_image_data(&f.rgb()).map_err(|e| err(&e)),
        }
    }

    /// Ends the file (and syncs it to the disk).
    pub(crate) fn finish(self) -> Result<(), RenderError> {
        let path = &self.path;
        let err = |e: &dyn std::fmt::Display| RenderError::write(path, e);
        match self.encoder {
            // The GIF encoder writes its trailer when dropped.
            Encoder::Gif(enc, _) => drop(enc),
            Encoder::Apng(w) => w.finish().map_err(|e| err(&e))?,
        }
        self.file.sync_all().map_err(|e| err(&e))
    }
}
