//! Every count and time a user types is bounded (issue 25, reproducers 07 and 09d): beyond its
//! bound a flag is refused with what was expected, exit 2, before anything runs or is written.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm};

const SCENE: &str = include_str!("../scenes/pd_setpoint.toml");

/// Runs `underarm ARGS` on the PD scene in a fresh folder; asserts exit 2, that the error says
/// `said`, and that no output folder was made.
fn refused(name: &str, args: &[&str], said: &str) {
    let dir = scratch(name);
    std::fs::write(dir.join("pd.toml"), SCENE).unwrap();
    let out = underarm(args, &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(said), "{args:?}: {err}");
    assert!(!dir.join("out").exists(), "{args:?} wrote out/");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn worker_threads_are_bounded() {
    refused(
        "bounds-threads",
        &["sweep", "pd.toml", "--threads", "100000"],
        "expected 0 (one per core) to 256 threads, got 100000",
    );
    refused(
        "bounds-threads-robustness",
        &["robustness", "pd.toml", "--threads", "257"],
        "to 256 threads",
    );
}

#[test]
fn robustness_runs_are_bounded_on_the_command_line_and_in_the_scene() {
    for runs in ["1000000", "18446744073709551615", "0"] {
        refused(
            "bounds-runs",
            &["robustness", "pd.toml", "--runs", runs],
            "expected 1 to 2000 runs per level",
        );
    }
    let dir = scratch("bounds-runs-key");
    std::fs::write(
        dir.join("pd.toml"),
        format!("{SCENE}\n[robustness]\nruns = 1000000\n"),
    )
    .unwrap();
    let out = underarm(&["check", "pd.toml"], &dir);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("`robustness.runs`: expected 1 to 2000, got 1000000"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_plot_window_must_hold_part_of_the_run() {
    for (from, said) in [
        ("nan", "expected a finite time of 0 s or more, got NaN"),
        ("-1", "expected a finite time of 0 s or more, got -1"),
        ("inf", "expected a finite time of 0 s or more, got inf"),
    ] {
        let flag = format!("--from={from}");
        refused("bounds-from", &["run", "pd.toml", &flag], said);
    }
    refused(
        "bounds-inverted",
        &["run", "pd.toml", "--from", "1.5", "--to", "0.5"],
        "--from 1.5 --to 0.5: expected --from before --to",
    );
    refused(
        "bounds-past-end",
        &["run", "pd.toml", "--from", "2"],
        "--from 2: expected a time before the run's end (2 s)",
    );
    // A window inside the run is drawn.
    let dir = scratch("bounds-window-ok");
    std::fs::write(dir.join("pd.toml"), SCENE).unwrap();
    let out = underarm(&["run", "pd.toml", "--from", "0.5", "--to", "1.5"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_shard_count_is_bounded() {
    for shard in ["1/1000000", "1/18446744073709551616", "0/3"] {
        refused(
            "bounds-shard",
            &["sweep", "pd.toml", "--shard", shard],
            "expected K/N with 1 <= K <= N <= 100000 (a shard a run at most)",
        );
    }
}

#[test]
fn the_viewers_frames_and_the_stick_interval_are_bounded() {
    for frames in ["0", "1000001", "18446744073709551615"] {
        refused(
            "bounds-view-frames",
            &["view", "pd.toml", "--frames", frames],
            "expected 1 to 1000000 frames",
        );
    }
    for interval in ["inf", "nan", "0", "-1"] {
        let flag = format!("--stick-interval={interval}");
        refused(
            "bounds-stick-interval",
            &["render", "pd.toml", &flag],
            "expected a finite time over 0 s",
        );
    }
}
