//! `underarm run` writes its plots, `underarm render` its frames, animation and stick diagram
//! (or, with no adapter, a clear message, exit status 2 and still the plots), and `underarm
//! view` opens a window under Xvfb, draws and saves a screenshot (and without a display says
//! how to get one).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap
#![cfg(feature = "render")]

use std::path::Path;
mod cli_support;
use cli_support::{scratch, underarm_with as underarm};
use std::process::Command;

fn gpu_required() -> bool {
    std::env::var("UNDERARM_REQUIRE_GPU").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Width and height of a PNG file, and whether it is animated (has an `acTL` chunk).
fn png_info(path: &Path) -> (u32, u32, bool) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let info = reader.info();
    (info.width, info.height, info.animation_control.is_some())
}

const PLOTS: &[&str] = &[
    "timeseries.png",
    "timeseries.svg",
    "stick_diagram.png",
    "stick_diagram.svg",
];

fn assert_plots(dir: &Path) {
    for name in PLOTS {
        let len = std::fs::metadata(dir.join(name))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 1000, "{name}: {len} bytes");
    }
}

#[test]
fn run_writes_the_plots() {
    let dir = scratch("render-run");
    let out = underarm(&["run", "--out", "o"], &dir, &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_plots(&dir.join("o"));
    assert!(String::from_utf8_lossy(&out.stdout).contains("plots: timeseries.png"));
}

#[test]
fn render_writes_frames_an_animation_and_the_stick_diagram() {
    let dir = scratch("render-render");
    let out = underarm(
        &["render", "--out", "o", "--fps", "10", "--format", "apng"],
        &dir,
        &[],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    if out.status.code() == Some(2) && err.contains("no graphics adapter") && !gpu_required() {
        eprintln!("skipped: {err}");
        assert_plots(&dir.join("o"));
        return;
    }
    assert!(out.status.success(), "{err}");
    let o = dir.join("o");
    // The default scene runs 1.5 s: frames at 0, 0.1, ..., 1.4 s and the last sample (1.499 s).
    let frames = std::fs::read_dir(o.join("frames")).unwrap().count();
    assert_eq!(frames, 16);
    assert_eq!(
        png_info(&o.join("frames/frame_00000.png")),
        (640, 480, false)
    );
    assert_eq!(png_info(&o.join("animation.png")), (640, 480, true));
    assert_eq!(png_info(&o.join("stick.png")), (640, 480, false));
    assert_plots(&o);
    // Only underarm's own errors read as errors (no driver's complaints on a good run).
    assert!(!err.contains("error"), "{err}");
    // Without frames it says what it wrote, and writes no frames folder.
    let out = underarm(&["render", "--out", "n", "--no-frames"], &dir, &[]);
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        said.contains("rendered: animation.gif, stick.png"),
        "{said}"
    );
    assert!(
        !said.contains("frames") && !dir.join("n/frames").exists(),
        "{said}"
    );
}

#[test]
fn view_without_a_display_says_how_to_get_one() {
    let dir = scratch("render-no-display");
    let none = [
        ("DISPLAY", ""),
        ("WAYLAND_DISPLAY", ""),
        ("WAYLAND_SOCKET", ""),
    ];
    let out = underarm(&["view"], &dir, &none);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: no display") && err.contains("xvfb-run -a underarm view"),
        "{err}"
    );
    assert!(!err.contains(".cargo"), "{err}");
}

#[test]
fn render_without_an_adapter_says_so_exits_2_and_still_plots() {
    let dir = scratch("render-no-adapter");
    // wgpu's Metal backend does not exist on this platform: no adapter is found.
    let out = underarm(
        &["render", "--out", "o"],
        &dir,
        &[("WGPU_BACKEND", "metal")],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("no graphics adapter") && err.contains("mesa-vulkan-drivers"),
        "{err}"
    );
    assert_plots(&dir.join("o"));
}

#[test]
fn view_opens_a_window_draws_and_saves_a_screenshot() {
    let has_xvfb = Command::new("xvfb-run").arg("--help").output().is_ok();
    if !has_xvfb {
        assert!(!gpu_required(), "xvfb-run is missing (Debian: xvfb xauth)");
        eprintln!("skipped: xvfb-run is missing (Debian: xvfb xauth)");
        return;
    }
    let dir = scratch("render-view");
    let shot = dir.join("shot.png");
    let out = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1280x800x24"])
        .arg(env!("CARGO_BIN_EXE_underarm"))
        .args(["view", "--frames", "60", "--screenshot"])
        .arg(&shot)
        .current_dir(&dir)
        .output()
        .expect("xvfb-run runs");
    let err = String::from_utf8_lossy(&out.stderr);
    if out.status.code() == Some(2) && err.contains("no graphics adapter") && !gpu_required() {
        eprintln!("skipped: {err}");
        return;
    }
    assert!(out.status.success(), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("(60 frames)"));
    let (w, h, _) = png_info(&shot);
    assert_eq!((w, h), (1100, 700));
    // The window is cleared to the scene background colour (the panels are unfilled).
    let img = image::open(&shot).unwrap().to_rgb8();
    let distinct: std::collections::BTreeSet<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    assert!(
        distinct.len() > 50,
        "the screenshot is nearly blank: {} colours",
        distinct.len()
    );
    assert_eq!(img.get_pixel(100, 600).0, underarm::style::BACKGROUND);
    assert_eq!(img.get_pixel(1090, 600).0, underarm::style::BACKGROUND);
}
