//! Off-screen frames: the scene painted by egui into a wgpu texture and read back as RGBA.

use super::flat::FlatRenderer;
use super::gpu::{self, RenderError};
use super::pose::{ArmPose, paint};
use egui_wgpu::{Renderer, ScreenDescriptor};

/// Colour bytes as written: egui's colours are sRGB-encoded and a non-sRGB target keeps them.
const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// An RGBA8 image, rows top to bottom.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) rgba: Vec<u8>,
}

impl Frame {
    /// The RGBA value of the pixel at `(x, y)`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = 4 * (y * self.width + x) as usize;
        [
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ]
    }

    /// RGB bytes (the frames are opaque).
    pub fn rgb(&self) -> Vec<u8> {
        self.rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    }
}

/// Where a pass draws: a texture view of `size` pixels, cleared to `clear` (sRGB bytes).
pub(super) struct Dest<'a> {
    pub(crate) view: &'a wgpu::TextureView,
    pub(crate) size: [u32; 2],
    pub(crate) clear: crate::style::Rgb,
}

/// Uploads egui's texture changes, records its meshes into a pass that clears the destination,
/// runs `after` on the encoder, submits, then frees the textures egui dropped.
pub(super) fn draw_egui(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    renderer: &mut Renderer,
    dest: Dest<'_>,
    output: &mut egui::FullOutput,
    jobs: &[egui::ClippedPrimitive],
    after: impl FnOnce(&mut wgpu::CommandEncoder),
) {
    let screen = ScreenDescriptor {
        size_in_pixels: dest.size,
        pixels_per_point: output.pixels_per_point,
    };
    for (id, deltas) in std::mem::take(&mut output.textures_delta.set) {
        for delta in deltas {
            renderer.update_texture(device, queue, id, &delta);
        }
    }
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
        label: Some("egui"),
    });
    let extra = renderer.update_buffers(device, queue, &mut encoder, jobs, &screen);
    {
        let mut pass = encoder
            .begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: dest.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(unorm(dest.clear)),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            })
            .forget_lifetime();
        renderer.render(&mut pass, jobs, &screen);
    }
    after(&mut encoder);
    queue.submit(extra.into_iter().chain(std::iter::once(encoder.finish())));
    for id in std::mem::take(&mut output.textures_delta.free) {
        renderer.free_texture(&id);
    }
}

/// A colour for a clear of a non-sRGB target: the bytes as they are.
fn unorm(c: crate::style::Rgb) -> wgpu::Color {
    let f = |v: u8| v as f64 / 255.0;
    wgpu::Color {
        r: f(c[0]),
        g: f(c[1]),
        b: f(c[2]),
        a: 1.0,
    }
}

/// A texture to draw into and a buffer to copy it back through.
pub(super) struct Target {
    pub(crate) texture: wgpu::Texture,
    pub(crate) view: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded_row: u32,
    pub(crate) size: [u32; 2],
    bgra: bool,
}

impl Target {
    pub(crate) fn new(
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        size: [u32; 2],
    ) -> Target {
        let [width, height] = size;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("frame"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_row = (4 * width).div_ceil(align) * align;
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: (padded_row * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let bgra = matches!(
            format,
            wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Bgra8UnormSrgb
        );
        Target {
            texture,
            view,
            readback,
            padded_row,
            size,
            bgra,
        }
    }

    /// Records the copy of the texture into the read-back buffer.
    pub(crate) fn copy(&self, encoder: &mut wgpu::CommandEncoder) {
        let [width, height] = self.size;
        encoder.copy_texture_to_buffer(
            self.texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded_row),
                    rows_per_image: Some(height),
                },
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }

    /// Waits for the copy and returns the image as RGBA.
    pub(crate) fn read(&self, device: &wgpu::Device) -> Result<Frame, RenderError> {
        let [width, height] = self.size;
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| RenderError::Device(e.to_string()))?;
        let mut rgba = Vec::with_capacity((4 * width * height) as usize);
        {
            let data = slice
                .get_mapped_range()
                .map_err(|e| RenderError::Device(e.to_string()))?;
            for row in data.chunks_exact(self.padded_row as usize) {
                rgba.extend_from_slice(&row[..(4 * width) as usize]);
            }
        }
        self.readback.unmap();
        if self.bgra {
            rgba.chunks_exact_mut(4).for_each(|p| p.swap(0, 2));
        }
        Ok(Frame {
            width,
            height,
            rgba,
        })
    }
}

/// A renderer drawing frames on the graphics adapter without a window.
pub struct Offscreen {
    adapter_name: String,
    device: wgpu::Device,
    queue: wgpu::Queue,
    target: Target,
    ctx: egui::Context,
    renderer: FlatRenderer,
}

impl Offscreen {
    /// A `width` x `height` target on the first adapter found (no display needed).
    pub fn new(width: u32, height: u32) -> Result<Offscreen, RenderError> {
        let (adapter, device, queue) = headless_device()?;
        fits(&device, width, height)?;
        let target = Target::new(&device, FORMAT, [width, height]);
        let renderer = FlatRenderer::new(&device, FORMAT);
        let ctx = egui::Context::default();
        super::fonts::install(&ctx);
        Ok(Offscreen {
            adapter_name: adapter.get_info().name,
            device,
            queue,
            target,
            ctx,
            renderer,
        })
    }

    /// Whether frames of `width` x `height` fit the adapter's limits, without building the
    /// renderer (a check before a run).
    pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
        let (_, device, _) = headless_device()?;
        fits(&device, width, height)
    }

    /// The adapter's name (for example "llvmpipe (LLVM 15.0.6, 256 bits)" for lavapipe).
    pub fn adapter_name(&self) -> &str {
        &self.adapter_name
    }

    /// One frame of `pose` with its end-point `trail` (metres, oldest first).
    pub fn render(&mut self, pose: &ArmPose, trail: &[(f64, f64)]) -> Result<Frame, RenderError> {
        self.render_with(|painter, rect| paint(painter, rect, pose, trail))
    }

    /// One frame of whatever `draw` paints over the whole target.
    pub(crate) fn render_with(
        &mut self,
        draw: impl Fn(&egui::Painter, egui::Rect),
    ) -> Result<Frame, RenderError> {
        let [w, h] = self.target.size;
        let rect = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(w as f32, h as f32));
        let input = egui::RawInput {
            screen_rect: Some(rect),
            ..Default::default()
        };
        let mut output = self.ctx.run_pass(input, |ctx| {
            draw(&ctx.layer_painter(egui::LayerId::background()), rect);
        });
        let jobs = self
            .ctx
            .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);
        let set = std::mem::take(&mut output.textures_delta.set);
        let set = set
            .into_iter()
            .flat_map(|(id, deltas)| deltas.into_iter().map(move |d| (id, d)));
        self.renderer.set_textures(&self.device, &self.queue, set);
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("frame"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &self.target.view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(unorm(crate::style::BACKGROUND)),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                ..Default::default()
            });
            self.renderer.draw(
                &self.device,
                &self.queue,
                &mut pass,
                &jobs,
                output.pixels_per_point,
                self.target.size,
            );
        }
        self.target.copy(&mut encoder);
        self.queue.submit(std::iter::once(encoder.finish()));
        self.renderer
            .free_textures(output.textures_delta.free.iter().copied());
        self.target.read(&self.device)
    }
}

/// A frame's texture and its read-back buffer within the device's limits.
/// The first adapter found without a display, trying the backends in turn.
fn headless_device() -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue), RenderError> {
    let mut found = Err(RenderError::NoAdapter("no backend tried".into()));
    for backends in gpu::backend_tries() {
        let desc = wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        };
        found = gpu::device(&wgpu::Instance::new(desc), None);
        if !matches!(found, Err(RenderError::NoAdapter(_))) {
            break;
        }
    }
    found
}

fn fits(device: &wgpu::Device, width: u32, height: u32) -> Result<(), RenderError> {
    let limits = device.limits();
    let max = limits.max_texture_dimension_2d;
    let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let bytes = (4 * u64::from(width)).div_ceil(align) * align * u64::from(height);
    if width > max || height > max || bytes > limits.max_buffer_size {
        return Err(RenderError::Size(format!(
            "--width {width} --height {height}: expected at most {max} x {max} pixels and \
             {} bytes a frame (the adapter's limits), got {bytes} bytes",
            limits.max_buffer_size
        )));
    }
    Ok(())
}
