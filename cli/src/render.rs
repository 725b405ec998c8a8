//! The `render` and `view` verbs.

use super::{Bar, SceneEdits, commit, file_names, load, output_dir, run_staged, run_status};
use crate::error::Error;
use std::path::PathBuf;
use underarm::render::{
    AnimationFormat, Offscreen, RenderError, RenderOptions, ViewOptions, render_run,
};
use underarm::scene::Registry;

#[derive(clap::Args, Debug)]
pub(crate) struct RenderArgs {
    /// The scene (the embedded default if none).
    pub(crate) scene: Option<PathBuf>,
    /// Output folder (default as for `run`).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Frames per second of simulated time, 1 to 1000 (a frame a millisecond).
    #[arg(long, default_value_t = 25, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub(crate) fps: u32,
    /// The animation's format.
    #[arg(long, value_enum, default_value_t = Format::Gif)]
    pub(crate) format: Format,
    #[arg(long, default_value_t = 640)]
    pub(crate) width: u32,
    #[arg(long, default_value_t = 480)]
    pub(crate) height: u32,
    /// Write only the animation and stick.png, not every frame.
    #[arg(long)]
    pub(crate) no_frames: bool,
    /// Seconds between the stick diagram's poses, over 0 (every sample at most).
    #[arg(long, default_value_t = 0.05, value_parser = crate::flags::interval)]
    pub(crate) stick_interval: f64,
    /// Exit 3 when the controller's goal failed or it warned (after writing the results).
    #[arg(long)]
    pub(crate) strict: bool,
    #[command(flatten)]
    pub(crate) edits: SceneEdits,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub(crate) enum Format {
    Gif,
    Apng,
}

#[derive(clap::Args, Debug)]
pub(crate) struct ViewArgs {
    /// The scene (the embedded default if none).
    pub(crate) scene: Option<PathBuf>,
    /// Close after this many frames, 1 to 1000000 (a smoke test).
    #[arg(long, value_parser = crate::flags::frames)]
    pub(crate) frames: Option<u64>,
    /// Save the last frame as PNG (with --frames).
    #[arg(long, requires = "frames")]
    pub(crate) screenshot: Option<PathBuf>,
    #[arg(long, default_value_t = 1100)]
    pub(crate) width: u32,
    #[arg(long, default_value_t = 700)]
    pub(crate) height: u32,
    /// Folder for screenshots, recordings and the saved run (default: the scene's output
    /// folder, as for `run`, with `-view` added).
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Where Ctrl+S writes the edited scene (default: beside the scene file,
    /// `<name>.edited.toml`; for the embedded default scene, in the output folder).
    #[arg(long)]
    pub(crate) save: Option<PathBuf>,
}

pub(crate) fn render(registry: &Registry, args: RenderArgs) -> Result<(), Error> {
    let scene = load(registry, args.scene.as_deref(), &args.edits)?;
    if args.width == 0 || args.height == 0 {
        return Err(Error::RenderOptions);
    }
    match Offscreen::check_size(args.width, args.height) {
        // Without an adapter the run goes on; its files are written and the lack reported.
        Ok(()) | Err(RenderError::NoAdapter(_)) => {}
        Err(e) => return Err(Error::RenderSetup(e)),
    }
    let dir = output_dir(&scene, args.out);
    let staged = run_staged(
        &scene,
        &dir,
        underarm::plot::Window::default(),
        underarm::record::Kept::Whole,
    )?;
    let opts = RenderOptions {
        width: args.width,
        height: args.height,
        fps: args.fps,
        format: match args.format {
            Format::Gif => AnimationFormat::Gif,
            Format::Apng => AnimationFormat::Apng,
        },
        frames: !args.no_frames,
        stick_interval: args.stick_interval,
    };
    let trace = &staged.result.trace;
    let rendered = render_run(
        staged.staging.path(),
        &scene,
        trace,
        &opts,
        &Bar::new("frames"),
    );
    match rendered {
        Ok(files) => {
            let result = commit(staged)?;
            let frames = files
                .iter()
                .filter(|f| f.parent().is_some_and(|p| p.ends_with("frames")))
                .count();
            let others: Vec<PathBuf> = files
                .into_iter()
                .filter(|f| !f.parent().is_some_and(|p| p.ends_with("frames")))
                .collect();
            if frames > 0 {
                println!(
                    "rendered: {frames} frames in {}, {}",
                    dir.join("frames").display(),
                    file_names(&others)
                );
            } else {
                println!("rendered: {}", file_names(&others));
            }
            run_status(&result, args.strict)
        }
        Err(source @ RenderError::NoAdapter(_)) => {
            commit(staged)?;
            Err(Error::RenderedNoAdapter { source, dir })
        }
        Err(e) => Err(Error::Render(e)),
    }
}

/// Why no window can open here, when no display is set (Linux and the BSDs need one).
fn no_display() -> Option<String> {
    if !cfg!(all(unix, not(target_os = "macos"))) {
        return None;
    }
    let set = |v: &str| std::env::var_os(v).is_some_and(|x| !x.is_empty());
    if set("DISPLAY") || set("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET") {
        return None;
    }
    Some(
        "no display to open a window on (neither DISPLAY nor WAYLAND_DISPLAY is set). Run it \
         in a desktop session, or on a headless machine under a virtual X server: \
         `xvfb-run -a underarm view SCENE` (Debian: apt-get install xvfb xauth)"
            .into(),
    )
}

pub(crate) fn view(registry: &Registry, args: ViewArgs) -> Result<(), Error> {
    let scene = load(registry, args.scene.as_deref(), &SceneEdits::default())?;
    if let Some(why) = no_display() {
        return Err(Error::NoDisplay(why));
    }
    let out = args.out.unwrap_or_else(|| {
        let mut dir = output_dir(&scene, None).into_os_string();
        dir.push("-view");
        PathBuf::from(dir)
    });
    let save_scene = args.save.unwrap_or_else(|| match &args.scene {
        Some(path) => {
            let stem = path.file_stem().unwrap_or_default().to_string_lossy();
            path.with_file_name(format!("{stem}.edited.toml"))
        }
        None => out.join(format!("{}.toml", scene.name)),
    });
    let opts = ViewOptions {
        frames: args.frames,
        screenshot: args.screenshot,
        size: [args.width, args.height],
        out,
        save_scene,
    };
    Ok(underarm::render::view(scene, args.scene.as_deref(), opts)?)
}
