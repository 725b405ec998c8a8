//! `underarm view` driven as a user would, through the X server: under Xvfb, `xdotool` clicks a
//! slider, pulls on the arm with Ctrl+drag, presses Ctrl+S, F12 and Esc, and the scene file is
//! changed on disk. Each step is checked on what the window wrote: the saved scene (run again,
//! the same trace as the window's run), the recorded pull, the reloaded file, the screenshots.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap
#![cfg(feature = "render")]

mod cli_support;
use cli_support::{scratch, underarm};
use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn gpu_required() -> bool {
    std::env::var("UNDERARM_REQUIRE_GPU").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// An X server of its own, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
}

impl Xvfb {
    fn start() -> Option<Xvfb> {
        let mut child = Command::new("Xvfb")
            .args([
                "-displayfd",
                "1",
                "-screen",
                "0",
                "1280x800x24",
                "-nolisten",
                "tcp",
            ])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .ok()?;
        let mut line = String::new();
        BufReader::new(child.stdout.take()?)
            .read_line(&mut line)
            .ok()?;
        Some(Xvfb {
            child,
            display: format!(":{}", line.trim()),
        })
    }

    fn xdotool(&self, args: &[&str]) {
        let out = Command::new("xdotool")
            .args(args)
            .env("DISPLAY", &self.display)
            .output()
            .expect("xdotool runs");
        assert!(out.status.success(), "xdotool {args:?}: {out:?}");
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(
            start.elapsed() < Duration::from_secs(90),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The window's widgets (points = pixels here), as it wrote them for tests.
fn layout(path: &Path) -> BTreeMap<String, [f32; 4]> {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default()
}

fn modified(path: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

const SCENE: &str = "name = \"view-input\"\nduration = 3.0\n[initial]\npsi = 0.5\n\
                     [controller]\nkind = \"pd\"\nsetpoint = 0.4\nkp = 20.0\nkd = 2.0\n";

#[test]
fn the_window_takes_a_slider_edit_a_pull_a_save_and_a_reload() {
    let has_tools = ["Xvfb", "xdotool"].iter().all(|t| {
        Command::new("which")
            .arg(t)
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if !has_tools {
        assert!(
            !gpu_required(),
            "Xvfb or xdotool is missing (Debian: xvfb xdotool)"
        );
        eprintln!("skipped: Xvfb or xdotool is missing (Debian: xvfb xdotool)");
        return;
    }
    let dir = scratch("view-input");
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, SCENE).unwrap();
    let (out, layout_file) = (dir.join("o"), dir.join("layout.json"));
    let x = Xvfb::start().expect("Xvfb starts");
    let mut view = Command::new(env!("CARGO_BIN_EXE_underarm"))
        .args(["view", "scene.toml", "--out", "o"])
        .current_dir(&dir)
        .env("DISPLAY", &x.display)
        .env("UNDERARM_VIEW_LAYOUT", &layout_file)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("view starts");
    wait_for("the window's layout", || {
        layout(&layout_file).contains_key("slider.controller.kp")
            || view.try_wait().unwrap().is_some()
    });
    if let Some(status) = view.try_wait().unwrap() {
        let err = std::io::read_to_string(view.stderr.take().unwrap()).unwrap();
        if err.contains("no graphics adapter") && !gpu_required() {
            eprintln!("skipped: {err}");
            return;
        }
        panic!("view exited early ({status}): {err}");
    }
    x.xdotool(&[
        "search",
        "--sync",
        "--name",
        "underarm",
        "windowfocus",
        "--sync",
    ]);
    let at = |key: &str| -> (f32, f32) {
        let r = layout(&layout_file)[key];
        ((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0)
    };
    // Press and release a few frames apart: egui reads a slider while the button is down.
    let click = |p: (f32, f32)| {
        x.xdotool(&["mousemove", &p.0.to_string(), &p.1.to_string()]);
        x.xdotool(&["mousedown", "1", "sleep", "0.3", "mouseup", "1"]);
    };
    let screenshot = |n: u32| {
        let shot = out.join(format!("screenshot-{n:03}.png"));
        x.xdotool(&["key", "F12"]);
        wait_for("a screenshot", || shot.exists());
        shot
    };
    let saved = dir.join("scene.edited.toml");
    let save = || {
        let before = modified(&out.join("trace.csv"));
        x.xdotool(&["key", "ctrl+s"]);
        wait_for("the save", || {
            modified(&out.join("trace.csv")) != before && saved.exists()
        });
        std::fs::read_to_string(&saved).unwrap()
    };

    // 1. A slider edit: a click at three quarters of kp's logarithmic rail (2 to 200) sets kp
    // near 2 * 100^0.75 = 63 (the handle's radius shifts it a little) and restarts the run; at
    // speed x8 it ends within a second.
    let r = layout(&layout_file)["slider.controller.kp"];
    click((r[0] + 0.75 * (r[2] - r[0]), (r[1] + r[3]) / 2.0));
    for _ in 0..3 {
        x.xdotool(&["key", "plus"]);
    }
    // Saved until the trace holds the whole run (3 s at 1 ms and its header): under load the
    // run takes longer than its 3 s / 8.
    let mut text = save();
    wait_for("the edited run's end", || {
        let rows = std::fs::read_to_string(out.join("trace.csv")).map_or(0, |t| t.lines().count());
        if rows == 3001 {
            return true;
        }
        std::thread::sleep(Duration::from_millis(500));
        text = save();
        false
    });
    let shot1 = screenshot(1);
    let kp: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("kp = "))
        .expect("kp is saved")
        .parse()
        .unwrap();
    assert!((40.0..90.0).contains(&kp), "kp = {kp}");
    // The saved scene runs the same as the edited run in the window.
    let again = underarm(&["run", "scene.edited.toml", "--out", "again"], &dir);
    assert!(again.status.success(), "{again:?}");
    assert_eq!(
        std::fs::read(out.join("trace.csv")).unwrap(),
        std::fs::read(dir.join("again/trace.csv")).unwrap(),
        "the window's run and the saved scene's differ"
    );

    // 2. A pull: back to speed x1, restart, and Ctrl+drag link 2's end 80 px up for a while.
    for _ in 0..3 {
        x.xdotool(&["key", "minus"]);
    }
    x.xdotool(&["key", "r"]);
    std::thread::sleep(Duration::from_millis(300));
    let end = at("arm.end");
    x.xdotool(&["mousemove", &end.0.to_string(), &end.1.to_string()]);
    x.xdotool(&["keydown", "ctrl", "mousedown", "1"]);
    for dy in (10..=80).step_by(10) {
        x.xdotool(&[
            "mousemove",
            &end.0.to_string(),
            &(end.1 - dy as f32).to_string(),
        ]);
        std::thread::sleep(Duration::from_millis(50));
    }
    std::thread::sleep(Duration::from_millis(400));
    let shot2 = screenshot(2);
    x.xdotool(&["mouseup", "1", "keyup", "ctrl"]);
    save();
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let header: Vec<&str> = trace.lines().next().unwrap().split(',').collect();
    assert_eq!(header[header.len() - 2..], ["disturbance1", "disturbance2"]);
    // (The arm moves while the mouse goes down: the grab may land on either link.)
    let pulled = trace.lines().skip(1).any(|l| {
        l.rsplit(',')
            .take(2)
            .any(|d| d.parse::<f64>().unwrap().abs() > 1e-3)
    });
    assert!(pulled, "no pull recorded in the trace");

    // 3. A reload: the file changes on disk and the window takes it (its edits give way).
    // Saved until the window has taken it: under load the file watch may take seconds.
    std::fs::write(&scene, SCENE.replace("kd = 2.0", "kd = 3.5")).unwrap();
    let mut text = String::new();
    wait_for("the reload", || {
        std::thread::sleep(Duration::from_millis(400));
        text = save();
        text.contains("kd = 3.5")
    });
    let shot3 = screenshot(3);
    assert!(
        text.contains("kd = 3.5") && text.contains("kp = 20.0"),
        "{text}"
    );

    x.xdotool(&["key", "Escape"]);
    let status = view.wait().unwrap();
    assert!(status.success(), "view exited with {status}");
    for shot in [&shot1, &shot2, &shot3] {
        let img = image::open(shot).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (1100, 700), "{}", shot.display());
    }
    // What a person looks at: copies kept where the tests leave files to be seen.
    let keep = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("view-input");
    std::fs::create_dir_all(&keep).unwrap();
    for (i, shot) in [shot1, shot2, shot3].iter().enumerate() {
        std::fs::copy(
            shot,
            keep.join(format!("{}.png", ["edit", "pull", "reload"][i])),
        )
        .unwrap();
    }
}
