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

/// `underarm merge s.toml SHARDS...` (with `extra` flags) in `dir`: exit 2 and its stderr.
fn merge_refused(dir: &std::path::Path, shards: &[&str], extra: &[&str]) -> String {
    let mut args = vec!["merge", "s.toml"];
    args.extend_from_slice(shards);
    args.extend_from_slice(&["--out", "m"]);
    args.extend_from_slice(extra);
    let out = underarm(&args, dir);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{shards:?} {extra:?}: {err}");
    assert!(!dir.join("m").exists(), "{shards:?}: merged anyway");
    err
}

#[test]
fn merge_refuses_shards_of_another_sweep_cut_or_not_files() {
    // Issue 25, reproducers 03 and 06: each of these merged at exit 0 (or blocked, or read
    // /dev/zero until memory ran out).
    let dir = scratch("sweep-foreign");
    std::fs::write(dir.join("s.toml"), SCENE).unwrap();
    // The same sweep in another file, a comment apart: the same resolved scene.
    std::fs::write(dir.join("t.toml"), format!("# a copy\n{SCENE}")).unwrap();
    let sweep = |scene: &str, shard: &str, out: &str, extra: &[&str]| {
        let mut args = vec!["sweep", scene, "--shard", shard, "--out", out];
        args.extend_from_slice(extra);
        let _ = underarm(&args, &dir);
        assert!(dir.join(out).join("shard.json").exists(), "{out}");
    };
    sweep("s.toml", "1/2", "p1", &[]);
    sweep("t.toml", "2/2", "p2", &[]);
    sweep(
        "s.toml",
        "1/2",
        "other",
        &["--set", "controller.torque.amplitude=0.2"],
    );
    sweep("s.toml", "2/3", "third", &[]);
    let _ = underarm(&["sweep", "s.toml", "--out", "whole"], &dir);

    let err = merge_refused(&dir, &["other", "p2"], &[]);
    assert!(
        err.contains("other: made from another scene or other settings"),
        "{err}"
    );
    // Merged with the edit the shard ran with, it is the other shard that is foreign.
    let err = merge_refused(
        &dir,
        &["other", "p2"],
        &["--set", "controller.torque.amplitude=0.2"],
    );
    assert!(err.contains("p2: made from another scene"), "{err}");
    let err = merge_refused(&dir, &["p1", "third"], &[]);
    assert!(
        err.contains("shard 2/3 does not go with shard 1/2"),
        "{err}"
    );
    let err = merge_refused(&dir, &["p1", "p1"], &[]);
    assert!(
        err.contains("shard 1/2 does not go with shard 1/2"),
        "{err}"
    );
    let err = merge_refused(&dir, &["whole"], &[]);
    assert!(
        err.contains("whole: no shard.json: not the folder of a shard"),
        "{err}"
    );

    // A copy cut short, or with a field added to a row.
    let copy = |name: &str| {
        std::fs::create_dir(dir.join(name)).unwrap();
        for f in ["shard.json", "summary.csv"] {
            std::fs::copy(dir.join("p1").join(f), dir.join(name).join(f)).unwrap();
        }
        dir.join(name).join("summary.csv")
    };
    let csv = std::fs::read_to_string(dir.join("p1/summary.csv")).unwrap();
    std::fs::write(copy("cut"), &csv[..csv.len() - 40]).unwrap();
    let err = merge_refused(&dir, &["cut", "p2"], &[]);
    assert!(
        err.contains("cut/summary.csv: not the file the shard wrote"),
        "{err}"
    );
    let widened = csv.replacen('\n', ",1\n", 2);
    std::fs::write(copy("wide"), widened).unwrap();
    let err = merge_refused(&dir, &["wide", "p2"], &[]);
    assert!(
        err.contains("wide/summary.csv: not the file the shard wrote"),
        "{err}"
    );

    // A FIFO or a device in place of the summary is refused, not read.
    let fifo = copy("fifo");
    std::fs::remove_file(&fifo).unwrap();
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if made.is_ok_and(|s| s.success()) {
        let err = merge_refused(&dir, &["fifo", "p2"], &[]);
        assert!(err.contains("is not a regular file"), "{err}");
    }
    let zero = copy("zero");
    std::fs::remove_file(&zero).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let err = merge_refused(&dir, &["zero", "p2"], &[]);
    assert!(err.contains("is not a regular file"), "{err}");

    // Another version's shard.
    let id = std::fs::read_to_string(dir.join("p1/shard.json")).unwrap();
    let old = copy("old");
    std::fs::write(
        old.with_file_name("shard.json"),
        id.replace(env!("CARGO_PKG_VERSION"), "0.0.0"),
    )
    .unwrap();
    let err = merge_refused(&dir, &["old", "p2"], &[]);
    assert!(err.contains("made by underarm 0.0.0"), "{err}");

    // The pair that belongs together merges into the whole sweep.
    let out = underarm(&["merge", "s.toml", "p2", "p1", "--out", "m"], &dir);
    assert_eq!(out.status.code(), Some(1), "the sweep's diverged runs");
    for file in ["summary.csv", "summary.json"] {
        let whole = std::fs::read(dir.join("whole").join(file)).unwrap();
        assert!(
            whole == std::fs::read(dir.join("m").join(file)).unwrap(),
            "{file}"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn merge_refuses_shards_whose_table_file_changed() {
    // The scene names a torque table: a shard run before the table was edited is of another
    // sweep, though the scene's text is the same.
    let dir = scratch("sweep-table");
    let table = "t,tau\n0.0,0.0\n0.02,0.5\n0.04,0.0\n";
    std::fs::write(dir.join("pulse.csv"), table).unwrap();
    let scene = SCENE.replace(
        "torque = { kind = \"step\", amplitude = 0.1 }",
        "torque = { kind = \"table\", file = \"pulse.csv\" }",
    );
    let scene = scene.replace(
        "grid = { \"controller.torque.amplitude\" = [0.1, 1e9, 0.3] }\n",
        "",
    );
    std::fs::write(dir.join("s.toml"), &scene).unwrap();
    let run = |shard: &str, out: &str| {
        let o = underarm(&["sweep", "s.toml", "--shard", shard, "--out", out], &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    run("1/2", "p1");
    std::fs::write(dir.join("pulse.csv"), table.replace("0.5", "0.6")).unwrap();
    run("2/2", "p2");
    let err = merge_refused(&dir, &["p1", "p2"], &[]);
    assert!(err.contains("p1: made with another `pulse.csv`"), "{err}");
    // With the table back as p1 ran, p2 is the foreign one; with both of one table, they merge.
    std::fs::write(dir.join("pulse.csv"), table).unwrap();
    let err = merge_refused(&dir, &["p1", "p2"], &[]);
    assert!(err.contains("p2: made with another `pulse.csv`"), "{err}");
    run("2/2", "p2again");
    let out = underarm(&["merge", "s.toml", "p1", "p2again", "--out", "m"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
