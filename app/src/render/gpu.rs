//! Finding a wgpu adapter and device, with an error that says what to install.

/// The variable that turns a missing adapter from "skip with a message" into a failure (CI sets
/// it, so a green run always rendered).
pub(crate) const REQUIRE_GPU_VAR: &str = "UNDERARM_REQUIRE_GPU";

/// Why a frame could not be rendered or written.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no graphics adapter: {0}. Install a Vulkan driver (Debian: mesa-vulkan-drivers, which \
         provides the lavapipe CPU renderer) or an EGL/GL one (libegl1 libegl-mesa0 \
         libgl1-mesa-dri); WGPU_BACKEND=vulkan|gl picks the backend"
    )]
    /// No graphics adapter was found.
    NoAdapter(String),
    /// A frame size beyond the adapter's limits (bad input).
    #[error("{0}")]
    Size(String),
    /// The graphics device failed.
    #[error("the graphics device failed: {0}")]
    Device(String),
    /// A window could not be opened.
    #[error("cannot open a window: {0}")]
    Window(String),
    /// The frame could not be written.
    #[error("cannot write {path}: {message}")]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// The error.
        message: String,
    },
}

impl RenderError {
    pub(crate) fn write(path: &std::path::Path, e: impl std::fmt::Display) -> RenderError {
        RenderError::Write {
            path: path.to_path_buf(),
            message: e.to_string(),
        }
    }
}

/// Whether the environment demands an adapter (`UNDERARM_REQUIRE_GPU` set and not `0`).
pub fn gpu_required() -> bool {
    std::env::var(REQUIRE_GPU_VAR).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// The backends to try, in turn: `WGPU_BACKEND`'s choice when it is set, else the primary ones
/// (Vulkan, Metal, DX12) and only then GL. Mesa's EGL prints an `error:` line about
/// `XDG_RUNTIME_DIR` whenever GL is initialised without a desktop session, so it is not
/// touched where a Vulkan driver (lavapipe included) is found.
pub(crate) fn backend_tries() -> Vec<wgpu::Backends> {
    if std::env::var_os("WGPU_BACKEND").is_some() {
        vec![wgpu::Backends::all().with_env()]
    } else {
        vec![wgpu::Backends::PRIMARY, wgpu::Backends::GL]
    }
}

/// An adapter for off-screen work (or one compatible with `surface`), and its device.
pub(crate) fn device(
    instance: &wgpu::Instance,
    surface: Option<&wgpu::Surface<'_>>,
) -> Result<(wgpu::Adapter, wgpu::Device, wgpu::Queue), RenderError> {
    let options = wgpu::RequestAdapterOptions {
        power_preference: wgpu::PowerPreference::default(),
        force_fallback_adapter: false,
        compatible_surface: surface,
        ..Default::default()
    };
    let adapter = pollster::block_on(instance.request_adapter(&options))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
    let desc = wgpu::DeviceDescriptor {
        label: Some("underarm"),
        required_limits: wgpu::Limits::downlevel_webgl2_defaults()
            .using_resolution(adapter.limits()),
        ..Default::default()
    };
    let (device, queue) = pollster::block_on(adapter.request_device(&desc))
        .map_err(|e| RenderError::Device(e.to_string()))?;
    Ok((adapter, device, queue))
}
