//! A minimal egui mesh painter for one gamma-space target (the off-screen frames): the same
//! colour math as egui-wgpu's `fs_main_gamma_framebuffer` (vertex colour times texel, both
//! sRGB-encoded, premultiplied blend), but triangles whose corners all sit on egui's white
//! texel skip the texture lookup, which is most of a frame's shading on a software rasterizer.

use std::collections::HashMap;

const SHADER: &str = r"
struct Out {
    @builtin(position) position: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) color: vec4<f32>,
};

@vertex
fn vs_main(@location(0) pos: vec2<f32>, @location(1) uv: vec2<f32>, @location(2) color: vec4<f32>) -> Out {
    return Out(vec4<f32>(pos, 0.0, 1.0), uv, color);
}

@group(0) @binding(0) var tex: texture_2d<f32>;
@group(0) @binding(1) var tex_sampler: sampler;

@fragment
fn fs_textured(in: Out) -> @location(0) vec4<f32> {
    return in.color * textureSample(tex, tex_sampler, in.uv);
}

@fragment
fn fs_flat(in: Out) -> @location(0) vec4<f32> {
    return in.color;
}
";

/// Bytes per vertex: clip-space position, uv (f32 pairs) and sRGBA8 colour.
const VERTEX_SIZE: u64 = 20;

struct Texture {
    texture: wgpu::Texture,
    bind_group: wgpu::BindGroup,
}

pub(super) struct FlatRenderer {
    flat: wgpu::RenderPipeline,
    textured: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
    textures: HashMap<egui::TextureId, Texture>,
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    vertex_bytes: Vec<u8>,
    index_data: Vec<u32>,
}

/// One draw: a run of triangles of one mesh sharing a pipeline.
struct Draw {
    scissor: [u32; 4],
    texture: egui::TextureId,
    textured: bool,
    indices: std::ops::Range<u32>,
}

impl FlatRenderer {
    pub(crate) fn new(device: &wgpu::Device, format: wgpu::TextureFormat) -> FlatRenderer {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("flat egui"),
            source: wgpu::ShaderSource::Wgsl(SHADER.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("flat egui texture"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("flat egui"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x2, 1 => Float32x2, 2 => Unorm8x4
        ];
        let pipeline = |entry: &str| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: VERTEX_SIZE,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: None,
                multisample: wgpu::MultisampleState::default(),
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some(entry),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        // egui-wgpu's blend: premultiplied colour.
                        blend: Some(wgpu::BlendState {
                            color: wgpu::BlendComponent {
                                src_factor: wgpu::BlendFactor::One,
                                dst_factor: wgpu::BlendFactor::OneMinusSrcAlpha,
                                operation: wgpu::BlendOperation::Add,
                            },
                            alpha: wgpu::BlendComponent {
                                src_factor: wgpu::BlendFactor::OneMinusDstAlpha,
                                dst_factor: wgpu::BlendFactor::One,
                                operation: wgpu::BlendOperation::Add,
                            },
                        }),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        FlatRenderer {
            flat: pipeline("fs_flat"),
            textured: pipeline("fs_textured"),
            layout,
            textures: HashMap::new(),
            vertices: buffer(device, wgpu::BufferUsages::VERTEX, 1 << 16),
            indices: buffer(device, wgpu::BufferUsages::INDEX, 1 << 16),
            vertex_bytes: Vec::new(),
            index_data: Vec::new(),
        }
    }

    /// Applies egui's texture uploads (whole images and partial updates at `pos`).
    pub(crate) fn set_textures(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        set: impl IntoIterator<Item = (egui::TextureId, egui::epaint::ImageDelta)>,
    ) {
        for (id, delta) in set {
            let egui::ImageData::Color(image) = &delta.image;
            let [width, height] = [image.width() as u32, image.height() as u32];
            let size = wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            };
            let origin = match delta.pos {
                Some([x, y]) => wgpu::Origin3d {
                    x: x as u32,
                    y: y as u32,
                    z: 0,
                },
                None => {
                    let texture = device.create_texture(&wgpu::TextureDescriptor {
                        label: Some("flat egui texture"),
                        size,
                        mip_level_count: 1,
                        sample_count: 1,
                        dimension: wgpu::TextureDimension::D2,
                        format: wgpu::TextureFormat::Rgba8Unorm,
                        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
                        view_formats: &[],
                    });
                    let bind_group = self.bind_group(device, &texture, delta.options);
                    self.textures.insert(
                        id,
                        Texture {
                            texture,
                            bind_group,
                        },
                    );
                    wgpu::Origin3d::ZERO
                }
            };
            let Some(texture) = self.textures.get(&id) else {
                continue; // a partial update of a texture never set: nothing to patch
            };
            let bytes: Vec<u8> = image.pixels().iter().flat_map(|c| c.to_array()).collect();
            queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture.texture,
                    mip_level: 0,
                    origin,
                    aspect: wgpu::TextureAspect::All,
                },
                &bytes,
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * width),
                    rows_per_image: Some(height),
                },
                size,
            );
        }
    }

    fn bind_group(
        &self,
        device: &wgpu::Device,
        texture: &wgpu::Texture,
        options: egui::TextureOptions,
    ) -> wgpu::BindGroup {
        let filter = |f| match f {
            egui::TextureFilter::Nearest => wgpu::FilterMode::Nearest,
            egui::TextureFilter::Linear => wgpu::FilterMode::Linear,
        };
        let address = match options.wrap_mode {
            egui::TextureWrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
            egui::TextureWrapMode::Repeat => wgpu::AddressMode::Repeat,
            egui::TextureWrapMode::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
        };
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("flat egui sampler"),
            mag_filter: filter(options.magnification),
            min_filter: filter(options.minification),
            address_mode_u: address,
            address_mode_v: address,
            ..Default::default()
        });
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("flat egui texture"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        })
    }

    /// Drops the textures egui freed.
    pub(crate) fn free_textures(&mut self, free: impl IntoIterator<Item = egui::TextureId>) {
        for id in free {
            self.textures.remove(&id);
        }
    }

    /// Uploads `jobs`' meshes and draws them in order into `pass`.
    pub(crate) fn draw(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        pass: &mut wgpu::RenderPass<'_>,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        size: [u32; 2],
    ) {
        let draws = self.pack(jobs, pixels_per_point, size);
        if self.index_data.is_empty() {
            return;
        }
        let vertex_len = self.vertex_bytes.len() as u64;
        if vertex_len > self.vertices.size() {
            let grown = vertex_len.next_power_of_two();
            self.vertices = buffer(device, wgpu::BufferUsages::VERTEX, grown);
        }
        let index_len = 4 * self.index_data.len() as u64;
        if index_len > self.indices.size() {
            let grown = index_len.next_power_of_two();
            self.indices = buffer(device, wgpu::BufferUsages::INDEX, grown);
        }
        queue.write_buffer(&self.vertices, 0, &self.vertex_bytes);
        let index_bytes: Vec<u8> = self
            .index_data
            .iter()
            .flat_map(|i| i.to_ne_bytes())
            .collect();
        queue.write_buffer(&self.indices, 0, &index_bytes);
        pass.set_vertex_buffer(0, self.vertices.slice(..vertex_len));
        pass.set_index_buffer(self.indices.slice(..index_len), wgpu::IndexFormat::Uint32);
        let mut bound: Option<(egui::TextureId, bool)> = None;
        for draw in draws {
            let Some(texture) = self.textures.get(&draw.texture) else {
                continue; // a user texture this painter never received
            };
            if bound != Some((draw.texture, draw.textured)) {
                pass.set_pipeline(if draw.textured {
                    &self.textured
                } else {
                    &self.flat
                });
                pass.set_bind_group(0, &texture.bind_group, &[]);
                bound = Some((draw.texture, draw.textured));
            }
            let [x, y, w, h] = draw.scissor;
            pass.set_scissor_rect(x, y, w, h);
            pass.draw_indexed(draw.indices, 0, 0..1);
        }
    }

    /// Fills the vertex and index staging data (indices offset into one shared vertex list) and
    /// splits each mesh into runs of triangles that do or do not need the texture.
    fn pack(
        &mut self,
        jobs: &[egui::ClippedPrimitive],
        pixels_per_point: f32,
        size: [u32; 2],
    ) -> Vec<Draw> {
        self.vertex_bytes.clear();
        self.index_data.clear();
        let mut draws = Vec::new();
        let [sx, sy] = [
            2.0 * pixels_per_point / size[0] as f32,
            2.0 * pixels_per_point / size[1] as f32,
        ];
        for job in jobs {
            let egui::epaint::Primitive::Mesh(mesh) = &job.primitive else {
                continue; // paint callbacks are not used off-screen
            };
            let scissor = scissor(job.clip_rect, pixels_per_point, size);
            if scissor[2] == 0 || scissor[3] == 0 || mesh.indices.is_empty() {
                continue;
            }
            let base = (self.vertex_bytes.len() as u64 / VERTEX_SIZE) as u32;
            for v in &mesh.vertices {
                for f in [sx * v.pos.x - 1.0, 1.0 - sy * v.pos.y, v.uv.x, v.uv.y] {
                    self.vertex_bytes.extend_from_slice(&f.to_ne_bytes());
                }
                self.vertex_bytes.extend_from_slice(&v.color.to_array());
            }
            let white = |i: u32| mesh.vertices[i as usize].uv == egui::epaint::WHITE_UV;
            for tri in mesh.indices.chunks_exact(3) {
                let textured = !tri.iter().all(|&i| white(i));
                let start = self.index_data.len() as u32;
                self.index_data.extend(tri.iter().map(|&i| base + i));
                match draws.last_mut() {
                    Some(Draw {
                        scissor: s,
                        texture,
                        textured: t,
                        indices,
                    }) if *s == scissor
                        && *texture == mesh.texture_id
                        && *t == textured
                        && indices.end == start =>
                    {
                        indices.end = start + 3
                    }
                    _ => draws.push(Draw {
                        scissor,
                        texture: mesh.texture_id,
                        textured,
                        indices: start..start + 3,
                    }),
                }
            }
        }
        draws
    }
}

fn buffer(device: &wgpu::Device, usage: wgpu::BufferUsages, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("flat egui mesh"),
        usage: usage | wgpu::BufferUsages::COPY_DST,
        size,
        mapped_at_creation: false,
    })
}

/// A clip rectangle in target pixels as `[x, y, width, height]`, rounded and clamped like
/// egui-wgpu's.
fn scissor(clip: egui::Rect, pixels_per_point: f32, size: [u32; 2]) -> [u32; 4] {
    let px = |v: f32, max: u32| ((pixels_per_point * v).round().max(0.0) as u32).min(max);
    let [x0, y0] = [px(clip.min.x, size[0]), px(clip.min.y, size[1])];
    let [x1, y1] = [
        px(clip.max.x, size[0]).max(x0),
        px(clip.max.y, size[1]).max(y0),
    ];
    [x0, y0, x1 - x0, y1 - y0]
}
