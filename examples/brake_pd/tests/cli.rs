//! The example's own `underarm` binary: `check`, `run`, `sweep` and `render` know `brake_pd`,
//! write the files a built-in kind writes, and place a bad key as for a built-in kind.

#![allow(clippy::unwrap_used)] // a test crate (with its helpers in support/) may unwrap

mod support;
use std::path::Path;
use std::process::{Command, Output};
use support::*;

/// Runs the example's binary with `args` in `cwd`.
fn underarm(args: &[&str], cwd: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_underarm-brake-pd"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs")
}

fn ok(out: &Output) -> String {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn scene() -> String {
    here("scenes/swing_and_hold.toml").display().to_string()
}

#[test]
fn check_and_run_write_what_a_builtin_kind_writes() {
    let dir = scratch("cli-run");
    let pd = repo("scenes/pd_setpoint.toml").display().to_string();
    let stdout = ok(&underarm(&["check", &scene(), &pd], &dir));
    assert_eq!(stdout.lines().count(), 2, "{stdout}");
    ok(&underarm(&["run", &scene(), "--out", "mine"], &dir));
    ok(&underarm(&["run", &pd, "--out", "pd"], &dir));
    assert_eq!(file_names(&dir.join("mine")), file_names(&dir.join("pd")));
    assert!(file_names(&dir.join("mine")).contains(&"timeseries.png".to_string()));
    let summary = std::fs::read_to_string(dir.join("mine/summary.json")).unwrap();
    assert!(
        summary.contains("\"controller\": \"brake_pd\""),
        "{summary}"
    );
}

#[test]
fn the_pd_law_gives_the_pd_trace_through_the_binary() {
    let dir = scratch("cli-pd");
    std::fs::write(dir.join("mine.toml"), pd_as_brake_pd()).unwrap();
    let pd = repo("scenes/pd_setpoint.toml").display().to_string();
    ok(&underarm(&["run", "mine.toml", "--out", "mine"], &dir));
    ok(&underarm(&["run", &pd, "--out", "pd"], &dir));
    let (a, b) = (
        fixed_columns(&dir.join("pd/trace.csv")),
        fixed_columns(&dir.join("mine/trace.csv")),
    );
    assert_eq!(a.len(), 2001);
    assert!(a == b, "the fixed columns differ");
}

#[test]
fn sweep_runs_the_kinds_grid() {
    let dir = scratch("cli-sweep");
    let stdout = ok(&underarm(&["sweep", &scene(), "--out", "mine"], &dir));
    assert!(stdout.contains("brake-pd-swing: 3 runs"), "{stdout}");
    let csv = std::fs::read_to_string(dir.join("mine/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    // A built-in kind's sweep writes the same files.
    let pd = std::fs::read_to_string(repo("scenes/pd_setpoint.toml")).unwrap();
    let grid = "\n[sweep]\ngrid = { \"controller.kp\" = [40.0, 60.0, 80.0] }\n";
    std::fs::write(dir.join("pd.toml"), pd + grid).unwrap();
    ok(&underarm(&["sweep", "pd.toml", "--out", "pd"], &dir));
    assert_eq!(file_names(&dir.join("mine")), file_names(&dir.join("pd")));
}

#[test]
fn render_knows_the_kind() {
    let dir = scratch("cli-render");
    let args = [
        "render",
        &scene(),
        "--out",
        "o",
        "--no-frames",
        "--fps",
        "5",
    ];
    let out = underarm(&args, &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    let gpu_required =
        std::env::var("UNDERARM_REQUIRE_GPU").is_ok_and(|v| !v.is_empty() && v != "0");
    if out.status.code() == Some(2) && err.contains("no graphics adapter") && !gpu_required {
        eprintln!("skipped: {err}");
        assert!(
            dir.join("o/trace.csv").exists(),
            "the run's files are written"
        );
        return;
    }
    ok(&out);
    for name in ["animation.gif", "stick.png", "trace.csv", "timeseries.png"] {
        assert!(dir.join("o").join(name).exists(), "{name}");
    }
}

#[test]
fn a_bad_key_is_placed_and_exits_2() {
    let dir = scratch("cli-bad");
    let text = std::fs::read_to_string(here("scenes/swing_and_hold.toml")).unwrap();
    let line = text.lines().position(|l| l.starts_with("kd")).unwrap() + 1;
    std::fs::write(dir.join("bad.toml"), text.replace("kd = 8.0", "kdd = 8.0")).unwrap();
    for verb in ["check", "run", "sweep"] {
        let out = underarm(&[verb, "bad.toml"], &dir);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{verb}: {err}");
        assert!(
            err.contains(&format!(
                "bad.toml:{line}: `controller.kdd`: unknown field `kdd`"
            )),
            "{verb}: {err}"
        );
    }
}
