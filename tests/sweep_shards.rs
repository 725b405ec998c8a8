//! `underarm sweep --shard K/N` and `underarm merge`: shards merged are the whole sweep's files,
//! byte for byte, a diverged run's row included.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm};

const SCENE: &str = r#"name = "shards"
duration = 0.05
seed = 7
[brake]
[actuator]
torque_limit = 1e9
[plant]
engine = "analytic"
[controller]
kind = "open_loop"
torque = { kind = "step", amplitude = 0.1 }
[sweep]
grid = { "controller.torque.amplitude" = [0.1, 1e9, 0.3] }
seeds = 3
[sweep.draw]
release_lag = [0.01, 0.02]
count_phase = true
"#;

#[test]
fn merged_shards_are_the_whole_sweep_byte_for_byte() {
    let dir = scratch("sweep-shards");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    let _ = underarm(&["sweep", "s.toml", "--out", "whole"], &dir);
    for k in 1..=4 {
        let shard = format!("{k}/4");
        let _ = underarm(
            &[
                "sweep",
                "s.toml",
                "--shard",
                &shard,
                "--out",
                &format!("part{k}"),
            ],
            &dir,
        );
    }
    let out = underarm(
        &[
            "merge", "s.toml", "part3", "part1", "part4", "part2", "--out", "merged",
        ],
        &dir,
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("some runs diverged"), "{err}");
    for file in ["summary.csv", "summary.json"] {
        let whole = std::fs::read(dir.join("whole").join(file)).unwrap();
        let merged = std::fs::read(dir.join("merged").join(file)).unwrap();
        assert!(whole == merged, "{file} differs");
    }
    let csv = std::fs::read_to_string(dir.join("whole/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 9);
    let status = |l: &&str| l.split(',').nth(2) == Some("diverged");
    assert_eq!(csv.lines().filter(status).count(), 3);

    // A missing shard is an error, not a smaller sweep.
    let out = underarm(&["merge", "s.toml", "part1", "part2", "--out", "m2"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the shards lack runs"));
    let out = underarm(&["sweep", "s.toml", "--shard", "5/4"], &dir);
    assert_eq!(out.status.code(), Some(2));
}
