//! `underarm view`: a winit window with the arm running live and an egui control panel.

use super::animation::{AnimationFormat, AnimationWriter};
use super::gpu::{self, RenderError};
use super::live::Live;
use super::offscreen::{Dest, Target, draw_egui};
use super::pose::{View, color, paint};
use crate::brake::BrakeState;
use crate::scene::Scene;
use crate::style;
use egui::{Color32, Key, Modifiers, Sense, Stroke, Ui};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

pub(crate) const HELP: &str = "Space play/pause · S step · +/- speed · R restart · B brake · ←/→ scrub · \
                        drag: target · Ctrl+drag: pull · Ctrl+S save · F12 screenshot · \
                        V record · F5 reload · Esc quit";

/// Simulated time per drawn frame at speed 1, s (real time at 60 frames/s).
const FRAME_TIME: f64 = 1.0 / 60.0;
/// How much of the past the live plots show, s.
const PLOT_SECONDS: f64 = 5.0;
/// A recording keeps every second drawn frame: 30 frames/s of the window's 60.
const RECORD_EVERY: u64 = 2;
/// The side panel's width and margin, points.
const PANEL_WIDTH: f32 = 390.0;
const PANEL_MARGIN: f32 = 8.0;
/// The sliders' rails, points.
const SLIDER_WIDTH: f32 = 140.0;
/// How often the scene file is checked for changes, in frames (twice a second).
const WATCH_EVERY: u64 = 30;
/// Set to a path, the window writes there (as JSON, every few frames) where its sliders and
/// the arm's joints are on the screen: for tests that drive it with synthetic input.
pub(crate) const LAYOUT_VAR: &str = "UNDERARM_VIEW_LAYOUT";

/// How [`view`] opens its window.
#[derive(Clone, Debug, Default)]
pub struct ViewOptions {
    /// Exit after this many frames (a smoke test).
    pub frames: Option<u64>,
    /// Save the last frame here (PNG) before exiting.
    pub screenshot: Option<PathBuf>,
    /// The window's inner size, pixels.
    pub size: [u32; 2],
    /// Where screenshots (`screenshot-N.png`), recordings (`recording-N.gif`) and the run
    /// saved with the scene (`trace.csv`) go.
    pub out: PathBuf,
    /// Where Ctrl+S writes the edited scene.
    pub save_scene: PathBuf,
}

/// Why [`view`] showed no window or stopped.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// The scene's plan was refused: there is no run to show.
    #[error("{0}")]
    Refused(String),
    /// The window or its renderer failed.
    #[error(transparent)]
    Render(#[from] RenderError),
}

/// Opens a window on `scene` running live (`path`: its file, watched for changes and reloaded
/// with the scene's own registry; none for the embedded default) until it is closed, or
/// `opts.frames` have been drawn.
pub fn view(scene: Scene, path: Option<&Path>, opts: ViewOptions) -> Result<(), ViewError> {
    let live = Live::new(scene, path).map_err(ViewError::Refused)?;
    Ok(run_window(live, opts)?)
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
    /// Asked for by a key this frame.
    screenshot: bool,
    save: bool,
    record: bool,
    reload: bool,
    /// Where the side panel's content begins, points.
    panel_left: f32,
    /// Where the widgets a test may drive were drawn (points), by name: kept only when
    /// [`LAYOUT_VAR`] names a file to write them to.
    layout: Option<BTreeMap<String, [f32; 4]>>,
}

/// A recording in progress.
struct Recording {
    writer: AnimationWriter,
    path: PathBuf,
    frames: u64,
}

struct App {
    live: Live,
    controls: Controls,
    opts: ViewOptions,
    gfx: Option<Gfx>,
    error: Option<RenderError>,
    frames: u64,
    screenshots: u32,
    recordings: u32,
    recording: Option<Recording>,
    layout_file: Option<PathBuf>,
}

/// Opens the window and runs until it is closed (or `opts.frames` have been drawn).
fn run_window(live: Live, opts: ViewOptions) -> Result<(), RenderError> {
    let event_loop = EventLoop::new().map_err(|e| RenderError::Window(e.to_string()))?;
    let layout_file = std::env::var_os(LAYOUT_VAR).map(PathBuf::from);
    let mut app = App {
        live,
        controls: Controls {
            playing: true,
            speed: 1.0,
            drag: None,
            screenshot: false,
            save: false,
            record: false,
            reload: false,
            panel_left: f32::MAX,
            layout: layout_file.as_ref().map(|_| BTreeMap::new()),
        },
        opts,
        gfx: None,
        error: None,
        frames: 0,
        screenshots: 0,
        recordings: 0,
        recording: None,
        layout_file,
    };
    event_loop
        .run_app(&mut app)
        .map_err(|e| RenderError::Window(e.to_string()))?;
    if let Some(r) = app.recording.take() {
        r.writer.finish()?;
    }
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
        if self.controls.reload || self.frames.is_multiple_of(WATCH_EVERY) {
            self.live.reload_if_changed(self.controls.reload);
            self.controls.reload = false;
        }
        if self.controls.playing {
            advance(&mut self.live, &mut self.controls);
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
        if std::mem::take(&mut self.controls.save) {
            let saved = std::fs::create_dir_all(&self.opts.out)
                .map_err(|e| e.to_string())
                .and_then(|()| {
                    self.live
                        .save(&self.opts.save_scene, &self.opts.out.join("trace.csv"))
                });
            if let Err(why) = saved {
                self.live.message = Some(why);
            }
        }
        if std::mem::take(&mut self.controls.record) {
            match self.recording.take() {
                Some(r) => {
                    r.writer.finish()?;
                    self.live.message = Some(format!(
                        "recorded {} ({} frames)",
                        r.path.display(),
                        r.frames
                    ));
                }
                None => {
                    self.recordings += 1;
                    let path = self
                        .opts
                        .out
                        .join(format!("recording-{:03}.gif", self.recordings));
                    std::fs::create_dir_all(&self.opts.out)
                        .map_err(|e| RenderError::write(&self.opts.out, e))?;
                    let fps = (60 / RECORD_EVERY) as u32;
                    let writer = AnimationWriter::create(
                        &path,
                        AnimationFormat::Gif,
                        fps,
                        0,
                        (size[0], size[1]),
                    )?;
                    self.live.message = Some(format!("recording {}: V stops", path.display()));
                    self.recording = Some(Recording {
                        writer,
                        path,
                        frames: 0,
                    });
                }
            }
        }
        // A screenshot or a recorded frame draws the same meshes once more into a texture
        // that can be read back.
        let shot_path = if std::mem::take(&mut self.controls.screenshot) {
            self.screenshots += 1;
            Some(
                self.opts
                    .out
                    .join(format!("screenshot-{:03}.png", self.screenshots)),
            )
        } else if last {
            self.opts.screenshot.clone()
        } else {
            None
        };
        let record_frame = self.recording.is_some() && self.frames.is_multiple_of(RECORD_EVERY);
        let target = (shot_path.is_some() || record_frame)
            .then(|| Target::new(&gfx.device, gfx.config.format, size));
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
        if let Some(target) = &target {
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
            let frame = target.read(&gfx.device)?;
            if let Some(path) = &shot_path {
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(|e| RenderError::write(dir, e))?;
                }
                super::write_png(&frame, path)?;
                println!("screenshot: {} ({} frames)", path.display(), self.frames);
            }
            if let Some(r) = self.recording.as_mut().filter(|_| record_frame) {
                r.writer.push(&frame)?;
                r.frames += 1;
            }
        }
        gfx.queue.present(surface_texture);
        if let (Some(path), Some(layout)) = (&self.layout_file, &self.controls.layout)
            && self.frames.is_multiple_of(10)
        {
            write_layout(path, layout);
        }
        if last || quit {
            event_loop.exit();
        }
        Ok(())
    }
}

/// One frame's worth of the run at the chosen speed, or of its replay once it has ended.
fn advance(live: &mut Live, controls: &mut Controls) {
    let steps =
        ((controls.speed * FRAME_TIME / live.scene.timing.control_period).round() as usize).max(1);
    if let Some(k) = live.replay {
        let n = live.trace().samples.len();
        let next = k + steps;
        live.replay = (next < n).then_some(next);
        if live.replay.is_none() {
            controls.playing = false;
        }
        return;
    }
    for _ in 0..steps {
        if !live.step() {
            controls.playing = false;
            break;
        }
    }
}

/// The widgets' rectangles as JSON, written whole under a temporary name then renamed.
fn write_layout(path: &std::path::Path, layout: &BTreeMap<String, [f32; 4]>) {
    let json = serde_json::to_string(layout).expect("rectangles serialize");
    let _ = crate::safe_write::write_atomically(path, |w| w.write_all(json.as_bytes()));
}

/// The whole window's interface; returns whether the user asked to quit.
fn panel_ui(ui: &mut Ui, live: &mut Live, controls: &mut Controls) -> bool {
    let typing = ui.ctx().egui_wants_keyboard_input();
    let pressed = |k: Key| !typing && ui.input(|i| i.key_pressed(k));
    let ctrl = |k: Key| ui.input_mut(|i| i.consume_key(Modifiers::COMMAND, k));
    if ctrl(Key::S) {
        controls.save = true;
    }
    if ctrl(Key::P) || pressed(Key::F12) {
        controls.screenshot = true;
    }
    if pressed(Key::Space) {
        controls.playing = !controls.playing;
        if controls.playing && live.is_done() && live.replay.is_none() {
            live.replay = Some(0);
        }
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
    if pressed(Key::V) {
        controls.record = true;
    }
    if pressed(Key::F5) {
        controls.reload = true;
    }
    let n = live.trace().samples.len();
    for (key, by) in [(Key::ArrowLeft, -1i64), (Key::ArrowRight, 1)] {
        if pressed(key) && n > 0 {
            controls.playing = false;
            let at = live.replay.unwrap_or(n - 1) as i64;
            let step = (0.05 / live.scene.timing.control_period).round().max(1.0) as i64;
            live.replay = Some((at + by * step).clamp(0, n as i64 - 1) as usize);
        }
    }
    let quit = pressed(Key::Escape);

    // Light theme, panels unfilled: the whole window is the pass's clear colour.
    let panel = egui::Frame::NONE.inner_margin(PANEL_MARGIN);
    egui::Panel::bottom("help").frame(panel).show(ui, |ui| {
        ui.label(HELP);
    });
    // The panel's rectangle (and its separator line) comes out narrower than the space its
    // content takes (egui 0.38): the arm view ends, and the line is drawn, where the content
    // begins.
    let side = egui::Panel::right("controls")
        .frame(panel)
        .exact_size(PANEL_WIDTH)
        .resizable(false)
        .show_separator_line(false)
        .show(ui, |ui| side_panel(ui, live, controls));
    ui.painter().vline(
        controls.panel_left,
        side.response.rect.y_range(),
        Stroke::new(1.0, Color32::from_gray(200)),
    );
    // (A CPU renderer pays dearly for window-sized fills.)
    egui::CentralPanel::default()
        .frame(egui::Frame::NONE)
        .show(ui, |ui| arm_view(ui, live, controls));
    quit
}

/// The arm: drag (or click) sets a new target, Ctrl+drag pulls on the link under the pointer.
fn arm_view(ui: &mut Ui, live: &mut Live, controls: &mut Controls) {
    let size = egui::vec2(
        (controls.panel_left - ui.max_rect().left()).max(1.0),
        ui.available_height(),
    );
    let (response, painter) = ui.allocate_painter(size, Sense::click_and_drag());
    let pose = live.pose();
    let lengths = pose.lengths;
    let n = live.trace().samples.len();
    let trail = match live.replay.unwrap_or(n.max(1) - 1) {
        k if n > 0 => super::trail(live.trace(), k, lengths),
        _ => Vec::new(),
    };
    paint(&painter, response.rect, &pose, &trail);
    let view = View::fit(response.rect, lengths).turned(pose.down);
    if let Some(layout) = controls.layout.as_mut() {
        for (name, p) in ["base", "elbow", "end"].iter().zip(pose.joints()) {
            let at = view.to_screen(p);
            layout.insert(format!("arm.{name}"), [at.x, at.y, at.x, at.y]);
        }
    }
    let ctrl = ui.input(|i| i.modifiers.command);
    let pointer = response.interact_pointer_pos().map(|p| view.to_world(p));
    match pointer {
        Some(at) if ctrl || live.pulling().is_some() => {
            if response.drag_stopped() {
                live.pull(None);
            } else {
                live.pull(Some((at, at)));
                controls.playing = true;
            }
        }
        Some(at) => controls.drag = Some(at),
        None if live.pulling().is_some() => live.pull(None),
        None => {}
    }
    if let Some((grab, to)) = live.pulling() {
        let stroke = Stroke::new(2.0, color(style::PERTURB));
        let (a, b) = (view.to_screen(grab), view.to_screen(to));
        painter.line_segment([a, b], stroke);
        painter.circle_filled(a, 4.0, color(style::PERTURB));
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
}

/// What the run is doing, in one line that is always there (so the panel never moves).
fn status(live: &Live, controls: &Controls) -> String {
    let t = live.experiment().t();
    match live.replay {
        Some(k) => format!(
            "replay t = {:.3} s: ←/→ scrub, Play resumes",
            live.trace().time(k)
        ),
        None if live.is_done() => {
            format!("run finished at t = {t:.3} s: R restarts, Space replays")
        }
        None if controls.playing => format!("running, t = {t:.3} s"),
        None => format!("paused, t = {t:.3} s"),
    }
}

fn side_panel(ui: &mut Ui, live: &mut Live, controls: &mut Controls) {
    controls.panel_left = ui.max_rect().left() - PANEL_MARGIN;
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
        if ui.button("Save").clicked() {
            controls.save = true;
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
    // Two lines that are always drawn, each cut to one line: the layout below never moves.
    ui.add(egui::Label::new(status(live, controls)).truncate());
    let message = live.message.clone().unwrap_or_default();
    ui.add(
        egui::Label::new(egui::RichText::new(message).color(Color32::from_rgb(180, 30, 30)))
            .truncate(),
    );
    let n = live.trace().samples.len();
    if n > 1 {
        let mut k = live.replay.unwrap_or(n - 1);
        let slider = egui::Slider::new(&mut k, 0..=n - 1)
            .show_value(false)
            .text("replay");
        if ui.add(slider).changed() {
            controls.playing = false;
            live.replay = Some(k);
        }
    } else {
        ui.label("replay: nothing run yet");
    }
    ui.separator();
    live_plots(ui, live);
    ui.separator();
    egui::ScrollArea::vertical().show(ui, |ui| settings(ui, live, controls));
}

/// A setting's key as labelled: without `controller.` or `arm.`.
fn short(key: &str) -> &str {
    ["controller.", "arm."]
        .iter()
        .find_map(|p| key.strip_prefix(p))
        .unwrap_or(key)
}

/// A combo box for each word setting and a slider, typed by its key, for each number.
fn settings(ui: &mut Ui, live: &mut Live, controls: &mut Controls) {
    let mut chosen = None;
    for (i, c) in live.choices.iter().enumerate() {
        let label = short(&c.key);
        egui::ComboBox::from_label(label)
            .selected_text(&c.value)
            .show_ui(ui, |ui| {
                for o in c.options {
                    if ui.selectable_label(c.value == *o, *o).clicked() && c.value != *o {
                        chosen = Some((i, *o));
                    }
                }
            });
    }
    if let Some((i, word)) = chosen {
        live.set_choice(i, word);
        controls.playing = true;
    }
    let mut edit = None;
    ui.spacing_mut().slider_width = SLIDER_WIDTH;
    for (i, p) in live.params.iter().enumerate() {
        let mut v = p.value;
        let name = short(&p.key);
        let unit = p.quantity.unit();
        let label = if unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} [{unit}]")
        };
        let slider = egui::Slider::new(&mut v, p.min..=p.max)
            .logarithmic(p.quantity.logarithmic())
            .text(label);
        let r = ui.add(slider);
        // The rail: the slider's first SLIDER_WIDTH points.
        let rect = r.rect;
        if let Some(layout) = controls.layout.as_mut() {
            layout.insert(
                format!("slider.{}", p.key),
                [
                    rect.min.x,
                    rect.min.y,
                    rect.min.x + SLIDER_WIDTH,
                    rect.max.y,
                ],
            );
        }
        if r.changed() {
            edit = Some((i, v));
        }
    }
    if let Some((i, v)) = edit {
        live.set_param(i, v);
        controls.playing = true;
    }
}

/// `phi`, `psi` (with their desired curves when the controller records them) and the torque
/// over the last seconds, shaded where the brake holds.
fn live_plots(ui: &mut Ui, live: &Live) {
    let trace = live.trace();
    let n = live.replay.map_or(trace.samples.len(), |k| k + 1);
    let span = (PLOT_SECONDS / trace.control_period.max(1e-9)) as usize;
    let start = n.saturating_sub(span);
    let col = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (start..n).map(|k| (trace.time(k), f(k))).collect()
    };
    let channel = |name: &str| {
        trace
            .channels
            .iter()
            .position(|c| c == name)
            .map(|i| col(&|k| trace.values_at(k)[i]))
    };
    let held: Vec<(f64, bool)> = (start..n)
        .map(|k| {
            let b = trace.samples[k].brake;
            (
                trace.time(k),
                matches!(b, BrakeState::Holding | BrakeState::Slipping),
            )
        })
        .collect();
    let mut angles = vec![
        (
            "phi",
            col(&|k| trace.samples[k].truth.phi),
            color(style::PHI),
        ),
        (
            "psi",
            col(&|k| trace.samples[k].truth.psi),
            color(style::PSI),
        ),
    ];
    for name in ["phi_d", "psi_d"] {
        if let Some(d) = channel(name) {
            angles.push((name, d, color(style::REFERENCE)));
        }
    }
    mini_plot(ui, "angle [rad]", &angles, &held);
    let motors = live.motors();
    let mut torques = Vec::new();
    if motors[0] {
        let label = if motors[1] { "tau1" } else { "tau" };
        torques.push((label, col(&|k| trace.samples[k].tau), color(style::TORQUE)));
    }
    if motors[1] {
        torques.push((
            "tau2",
            col(&|k| trace.samples[k].tau2),
            color(style::TORQUE2),
        ));
    }
    mini_plot(ui, "torque [N m]", &torques, &held);
    ui.label(egui::RichText::new("t [s]; shaded: brake holding").size(11.0));
}

/// A named curve and its colour.
type Curve = (&'static str, Vec<(f64, f64)>, Color32);

/// A small line chart: auto-scaled, its axis named with the unit, labelled with its value and
/// time ranges and its curves' names, and shaded over the times `held` marks.
fn mini_plot(ui: &mut Ui, axis: &str, curves: &[Curve], held: &[(f64, bool)]) {
    let (rect, _) = ui.allocate_exact_size(egui::vec2(ui.available_width(), 110.0), Sense::hover());
    let painter = ui.painter_at(rect);
    painter.rect_stroke(
        rect,
        2.0,
        Stroke::new(1.0, Color32::from_gray(200)),
        egui::StrokeKind::Inside,
    );
    let font = egui::FontId::proportional(11.0);
    let ink = Color32::from_gray(60);
    let pts = curves.iter().flat_map(|c| c.1.iter());
    let (mut t0, mut t1, mut lo, mut hi) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(t, v) in pts {
        (t0, t1, lo, hi) = (t0.min(t), t1.max(t), lo.min(v), hi.max(v));
    }
    if t0 >= t1 {
        painter.text(rect.center(), egui::Align2::CENTER_CENTER, axis, font, ink);
        return;
    }
    if hi - lo < 1e-9 {
        (lo, hi) = (lo - 0.5, hi + 0.5);
    }
    let x = |t: f64| rect.left() + rect.width() * ((t - t0) / (t1 - t0)) as f32;
    let at = |(t, v): (f64, f64)| {
        egui::pos2(
            x(t),
            rect.bottom() - 14.0 - (rect.height() - 30.0) * ((v - lo) / (hi - lo)) as f32,
        )
    };
    let [r, g, b] = style::brake(BrakeState::Holding);
    let shade = Color32::from_rgba_unmultiplied(r, g, b, 28);
    let mut from = None;
    for (i, &(t, on)) in held.iter().enumerate() {
        let end = i + 1 == held.len();
        match (on, from) {
            (true, None) => from = Some(t),
            (false, Some(f)) => {
                let band = egui::Rect::from_x_y_ranges(x(f)..=x(t), rect.y_range());
                painter.rect_filled(band, 0.0, shade);
                from = None;
            }
            _ => {}
        }
        if end && let Some(f) = from {
            let band = egui::Rect::from_x_y_ranges(x(f)..=x(t), rect.y_range());
            painter.rect_filled(band, 0.0, shade);
        }
    }
    let mut legend = String::new();
    for (name, points, c) in curves {
        let step = (points.len() / 400).max(1);
        let line: Vec<egui::Pos2> = points.iter().step_by(step).map(|p| at(*p)).collect();
        painter.add(egui::Shape::line(line, Stroke::new(1.5, *c)));
        legend.push_str(name);
        legend.push(' ');
    }
    let corner = |pos: egui::Pos2, align: egui::Align2, text: String| {
        painter.text(pos, align, text, font.clone(), ink);
    };
    corner(
        rect.left_top() + egui::vec2(4.0, 2.0),
        egui::Align2::LEFT_TOP,
        format!("{axis}: {lo:.3} .. {hi:.3}"),
    );
    corner(
        rect.right_top() + egui::vec2(-4.0, 2.0),
        egui::Align2::RIGHT_TOP,
        legend,
    );
    corner(
        rect.left_bottom() + egui::vec2(4.0, -2.0),
        egui::Align2::LEFT_BOTTOM,
        format!("{t0:.2} s"),
    );
    corner(
        rect.right_bottom() + egui::vec2(-4.0, -2.0),
        egui::Align2::RIGHT_BOTTOM,
        format!("{t1:.2} s"),
    );
}
