//! `underarm view`: a winit window with the arm running live and an egui control panel.

use super::gpu::{self, RenderError};
use super::live::Live;
use super::offscreen::{Dest, Target, draw_egui};
use super::pose::{View, color, paint};
use crate::style;
use egui::{Color32, Key, Sense, Stroke, Ui};
use std::path::PathBuf;
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

pub const HELP: &str = "Space play/pause · S step · + / - speed · R restart · B brake (controller / on / off) · \
                        drag in the view: new target · Esc quit";

/// Simulated time per drawn frame at speed 1, s (real time at 60 frames/s).
const FRAME_TIME: f64 = 1.0 / 60.0;
/// How much of the past the live plots show, s.
const PLOT_SECONDS: f64 = 5.0;

#[derive(Clone, Debug, Default)]
pub struct ViewOptions {
    /// Exit after this many frames (a smoke test).
    pub frames: Option<u64>,
    /// Save the last frame here (PNG) before exiting.
    pub screenshot: Option<PathBuf>,
    pub size: [u32; 2],
}

struct Gfx {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    device: wgpu::Device,
    queue: wgpu::Queue,
    config: wgpu::SurfaceConfiguration,
    egui: egui_winit::State,
    renderer: egui_wgpu::Renderer,
}

/// What the panel controls, apart from the run itself.
struct Controls {
    playing: bool,
    speed: f64,
    /// The target being dragged (metres), drawn until released.
    drag: Option<(f64, f64)>,
}

struct App {
    live: Live,
    controls: Controls,
    opts: ViewOptions,
    gfx: Option<Gfx>,
    error: Option<RenderError>,
    frames: u64,
}

/// Opens the window and runs until it is closed (or `opts.frames` have been drawn).
pub fn run_window(live: Live, opts: ViewOptions) -> Result<(), RenderError> {
    let event_loop = EventLoop::new().map_err(|e| RenderError::Window(e.to_string()))?;
    let mut app = App {
        live,
        controls: Controls {
            playing: true,
            speed: 1.0,
            drag: None,
        },
        opts,
        gfx: None,
        error: None,
        frames: 0,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| RenderError::Window(e.to_string()))?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

impl Gfx {
    fn new(event_loop: &ActiveEventLoop, size: [u32; 2], title: &str) -> Result<Gfx, RenderError> {
        let attrs = Window::default_attributes()
            .with_title(format!("underarm: {title}"))
            .with_inner_size(winit::dpi::PhysicalSize::new(size[0], size[1]));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| RenderError::Window(e.to_string()))?,
        );
        let mut found = Err(RenderError::NoAdapter("no backend tried".into()));
        for backends in gpu::backend_tries() {
            let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
                backends,
                ..wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
                    event_loop.owned_display_handle(),
                ))
            });
            let surface = instance
                .create_surface(window.clone())
                .map_err(|e| RenderError::Window(e.to_string()))?;
            found = gpu::device(&instance, Some(&surface)).map(|d| (surface, d));
            if !matches!(found, Err(RenderError::NoAdapter(_))) {
                break;
            }
        }
        let (surface, (adapter, device, queue)) = found?;
        let caps = surface.get_capabilities(&adapter);
        // egui writes sRGB-encoded bytes: a non-sRGB surface shows them as they are.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .ok_or_else(|| {
                RenderError::Window(format!(
                    "no non-sRGB surface format among {:?}",
                    caps.formats
                ))
            })?;
        let inner = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: inner.width.max(1),
            height: inner.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&device, &config);
        let ctx = egui::Context::default();
        super::fonts::install(&ctx);
        ctx.set_visuals(egui::Visuals::light());
        let egui = egui_winit::State::new(
            ctx,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(device.limits().max_texture_dimension_2d as usize),
        );
        let renderer =
            egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
        Ok(Gfx {
            window,
            surface,
            device,
            queue,
            config,
            egui,
            renderer,
        })
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match Gfx::new(event_loop, self.opts.size, &self.live.scene.name) {
            Ok(g) => self.gfx = Some(g),
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else { return };
        let _ = gfx.egui.on_window_event(&gfx.window, &event);
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                gfx.config.width = size.width.max(1);
                gfx.config.height = size.height.max(1);
                gfx.surface.configure(&gfx.device, &gfx.config);
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(event_loop) {
                    self.error = Some(e);
                    event_loop.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _: &ActiveEventLoop) {
        if let Some(gfx) = &self.gfx {
            gfx.window.request_redraw();
        }
    }
}

impl App {
    fn frame(&mut self, event_loop: &ActiveEventLoop) -> Result<(), RenderError> {
        let Some(gfx) = self.gfx.as_mut() else {
            return Ok(());
        };
        if self.controls.playing {
            let steps =
                ((self.controls.speed * FRAME_TIME / self.live.scene.control_period).round()
                    as usize)
                    .max(1);
            for _ in 0..steps {
                if !self.live.step() {
                    self.controls.playing = false;
                    break;
                }
            }
        }
        let raw = gfx.egui.take_egui_input(&gfx.window);
        let (live, controls) = (&mut self.live, &mut self.controls);
        let mut quit = false;
        let mut output = gfx
            .egui
            .egui_ctx()
            .run_ui(raw, |ui| quit = panel_ui(ui, live, controls));
        gfx.egui
            .handle_platform_output(&gfx.window, std::mem::take(&mut output.platform_output));
        let jobs = gfx
            .egui
            .egui_ctx()
            .tessellate(std::mem::take(&mut output.shapes), output.pixels_per_point);

        let surface_texture = match gfx.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                gfx.surface.configure(&gfx.device, &gfx.config);
                output.textures_delta.clear();
                return Ok(());
            }
            _ => {
                output.textures_delta.clear();
                return Ok(());
            }
        };
        let view = surface_texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let size = [gfx.config.width, gfx.config.height];
        self.frames += 1;
        let last = self.opts.frames.is_some_and(|n| self.frames >= n);
        // The screenshot draws the same meshes once more into a texture that can be read back.
        let shot = match (&self.opts.screenshot, last) {
            (Some(path), true) => Some((
                path.clone(),
                Target::new(&gfx.device, gfx.config.format, size),
            )),
            _ => None,
        };
        let mut shot_output = egui::FullOutput {
            pixels_per_point: output.pixels_per_point,
            ..Default::default()
        };
        draw_egui(
            &gfx.device,
            &gfx.queue,
            &mut gfx.renderer,
            Dest {
                view: &view,
                size,
                clear: style::BACKGROUND,
            },
            &mut output,
            &jobs,
            |_| {},
        );
        if let Some((path, target)) = &shot {
            draw_egui(
                &gfx.device,
                &gfx.queue,
                &mut gfx.renderer,
                Dest {
                    view: &target.view,
                    size,
                    clear: style::BACKGROUND,
                },
                &mut shot_output,
                &jobs,
                |enc| target.copy(enc),
            );
            super::write_png(&target.read(&gfx.device)?, path)?;
            println!("screenshot: {} ({} frames)", path.display(), self.frames);
        }
        gfx.queue.present(surface_texture);
        if last || quit {
            event_loop.exit();
        }
        Ok(())
    }
}

/// The whole window's interface; returns whether the user asked to quit.
fn panel_ui(ui: &mut Ui, live: &mut Live, controls: &mut Controls) -> bool {
    let typing = ui.ctx().egui_wants_keyboard_input();
    let pressed = |k: Key| !typing && ui.input(|i| i.key_pressed(k));
    if pressed(Key::Space) {
        controls.playing = !controls.playing;
    }
    if pressed(Key::S) {
        controls.playing = false;
        live.step();
    }
    if pressed(Key::Plus) || pressed(Key::Equals) {
        controls.speed = (controls.speed * 2.0).min(64.0);
    }
    if pressed(Key::Minus) {
        controls.speed = (controls.speed / 2.0).max(1.0 / 64.0);
    }
    if pressed(Key::R) {
        live.restart();
        controls.playing = true;
    }
    if pressed(Key::B) {
        live.cycle_brake();
    }
    let quit = pressed(Key::Escape);

    // Light theme, panels unfilled: the whole window is the pass's clear colour.
    let panel = egui::Frame::NONE.inner_margin(8.0);
    egui::Panel::bottom("help").frame(panel).show(ui, |ui| {
        ui.label(HELP);
    });
    egui::Panel::right("controls")
        .frame(panel)
        .exact_size(330.0)
        .show(ui, |ui| side_panel(ui, live, controls));
    // (A CPU renderer pays dearly for window-sized fills.)
    egui::CentralPanel::default()
        .frame(egui::Frame::NONE)
        .show(ui, |ui| {
            let (response, painter) =
                ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
            let pose = live.pose();
            let lengths = pose.lengths;
            let n = live.trace().samples.len();
            let trail = if n > 0 {
                super::trail(live.trace(), n - 1, lengths)
            } else {
                Vec::new()
            };
            paint(&painter, response.rect, &pose, &trail);
            let view = View::fit(response.rect, lengths);
            if let Some(p) = response.interact_pointer_pos() {
                controls.drag = Some(view.to_world(p));
            }
            if let Some(target) = controls.drag {
                let at = view.to_screen(target);
                let stroke = Stroke::new(2.0, color(style::TORQUE));
                painter.line_segment(
                    [at - egui::vec2(8.0, 8.0), at + egui::vec2(8.0, 8.0)],
                    stroke,
                );
                painter.line_segment(
                    [at - egui::vec2(8.0, -8.0), at + egui::vec2(8.0, -8.0)],
                    stroke,
                );
                if response.drag_stopped() || response.clicked() {
                    live.set_target(target);
                    controls.drag = None;
                    controls.playing = true;
                }
            }
        });
    quit
}

fn side_panel(ui: &mut Ui, live: &mut Live, controls: &mut Controls) {
    ui.heading(&live.scene.name);
    ui.label(format!("controller: {}", live.scene.controller.kind()));
    ui.horizontal(|ui| {
        if ui
            .button(if controls.playing { "Pause" } else { "Play" })
            .clicked()
        {
            controls.playing = !controls.playing;
        }
        if ui.button("Step").clicked() {
            controls.playing = false;
            live.step();
        }
        if ui.button("Restart").clicked() {
            live.restart();
            controls.playing = true;
        }
    });
    ui.horizontal(|ui| {
        if ui.button("−").clicked() {
            controls.speed = (controls.speed / 2.0).max(1.0 / 64.0);
        }
        ui.label(format!("speed ×{}", controls.speed));
        if ui.button("+").clicked() {
            controls.speed = (controls.speed * 2.0).min(64.0);
        }
        if ui
            .button(format!("Brake: {}", live.brake.label()))
            .clicked()
        {
            live.cycle_brake();
        }
    });
    if live.is_done() {
        ui.label("run finished: R restarts");
    }
    if let Some(m) = &live.message {
        ui.colored_label(Color32::from_rgb(180, 30, 30), m);
    }
    ui.separator();
    live_plots(ui, live);
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| {
        let mut edit = None;
        for (i, p) in live.params.iter().enumerate() {
            let mut v = p.value;
            let label = p.key.strip_prefix("controller.").unwrap_or(&p.key);
            if ui
                .add(egui::Slider::new(&mut v, p.min..=p.max).text(label))
                .changed()
            {
                edit = Some((i, v));
            }
        }
        if let Some((i, v)) = edit {
            live.set_param(i, v);
            controls.playing = true;
        }
    });
}

/// `psi` and `psi_d` over the last seconds, and the torque.
fn live_plots(ui: &mut Ui, live: &Live) {
    let trace = live.trace();
    let n = trace.samples.len();
    let span = (PLOT_SECONDS / trace.control_period.max(1e-9)) as usize;
    let start = n.saturating_sub(span);
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (start..n).map(|k| (trace.time(k), f(k))).collect()
    };
    let psi = col(&|k| trace.samples[k].truth.psi);
    let psi_d = trace
        .channels
        .iter()
        .position(|c| c == "psi_d")
        .map(|i| col(&|k| trace.values_at(k)[i]));
    let tau = col(&|k| trace.samples[k].tau);
    let mut angles = vec![("psi", psi, color(style::PSI))];
    if let Some(d) = psi_d {
        angles.push(("psi_d", d, color(style::REFERENCE)));
    }
    mini_plot(ui, "rad", &angles);
    mini_plot(ui, "N m", &[("tau", tau, color(style::TORQUE))]);
}

/// A small line chart: auto-scaled, labelled with its range and curve names.
/// A named curve and its colour.
type Curve = (&'static str, Vec<(f64, f64)>, Color32);

fn mini_plot(ui: &mut Ui, unit: &str, curves: &[Curve]) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width(), 110.0), Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::from_gray(200)),
        egui::StrokeKind::Inside,
    );
    let pts = curves.iter().flat_map(|c| c.1.iter());
    let (mut t0, mut t1, mut lo, mut hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(t, v) in pts {
        (t0, t1, lo, hi) = (t0.min(t), t1.max(t), lo.min(v), hi.max(v));
    }
    if t0 >= t1 {
        return;
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let at = |(t, v): (f64, f64)| {
        egui::pos2(
            rect.left() + rect.width() * ((t - t0) / (t1 - t0)) as f32,
            rect.bottom() - 4.0 - (rect.height() - 8.0) * ((v - lo) / (hi - lo)) as f32,
        )
    };
    let mut legend = String::new();
    for (name, points, c) in curves {
        let step = (points.len() / 400).max(1);
        let line: Vec<egui::Pos2> = points.iter().step_by(step).map(|p| at(*p)).collect();
        painter.add(egui::Shape::line(line, Stroke::new(1.5, *c)));
        legend.push_str(name);
        legend.push(' ');
    }
    let font = egui::FontId::proportional(11.0);
    let ink = Color32::from_gray(60);
    painter.text(
        rect.left_top() + egui::vec2(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("{hi:.3} {unit}"),
        font.clone(),
        ink,
    );
    painter.text(
        rect.left_bottom() + egui::vec2(4.0, -2.0),
        egui::Align2::LEFT_BOTTOM,
        format!("{lo:.3}"),
        font.clone(),
        ink,
    );
    painter.text(
        rect.right_top() + egui::vec2(-4.0, 2.0),
        egui::Align2::RIGHT_TOP,
        legend,
        font,
        ink,
    );
}
