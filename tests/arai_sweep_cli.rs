//! `underarm sweep` as a user meets it: files, aggregates, and bad input (exit status 2).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm};

const GRID: &str = include_str!("../scenes/arai/grid.toml");

#[test]
fn sweep_writes_one_row_per_run_and_the_aggregates() {
    let dir = scratch("sweep-grid");
    // A 2 x 2 corner of the grid keeps the test short.
    let scene = GRID.replace(
        r#"grid = { "controller.target.phi" = { from = 0, to = "pi/2", step = "pi/12" }, "controller.target.psi" = { from = "pi/12", to = "pi/2", step = "pi/12" } }"#,
        r#"grid = { "controller.target.phi" = [0, "pi/2"], "controller.target.psi" = ["pi/12", "pi/2"] }"#,
    );
    assert_ne!(
        scene, GRID,
        "the grid line of grid.toml changed: update this test"
    );
    std::fs::write(dir.join("grid.toml"), scene).unwrap();
    let out = underarm(&["sweep", "grid.toml", "--out", "res"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("res/summary.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert!(
        header.starts_with("run,seed,status,reason,controller.target.phi,controller.target.psi,"),
        "{header}"
    );
    for col in [
        "final_error.psi",
        "final_error.phi",
        "positioning_time",
        "brake_slipped",
    ] {
        assert!(header.split(',').any(|c| c == col), "{col} in {header}");
    }
    assert_eq!(lines.count(), 4);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("res/summary.json")).unwrap())
            .unwrap();
    assert_eq!(json["runs"], 4);
    for stat in ["max", "mean", "std", "abs_max", "abs_mean"] {
        assert!(
            json["aggregates"]["final_error.psi"][stat].is_number(),
            "{stat}"
        );
    }
}

#[test]
fn a_scene_without_sweep_or_with_a_bad_key_is_refused() {
    let dir = scratch("sweep-bad");
    let plain = GRID.split("[sweep]").next().unwrap().to_string();
    std::fs::write(dir.join("plain.toml"), &plain).unwrap();
    let out = underarm(&["sweep", "plain.toml"], &dir);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no [sweep] table"));

    let bad = format!("{plain}[sweep]\nseeds = 3\n\n[sweep.draw]\nrelease_lag = [0.02, 0.01]\n");
    std::fs::write(dir.join("bad.toml"), &bad).unwrap();
    let out = underarm(&["sweep", "bad.toml"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml:") && err.contains("sweep.draw.release_lag"),
        "{err}"
    );
    assert!(err.contains("0 <= lo <= hi"), "{err}");

    let (before, after) = (
        plain.find("[brake]").unwrap(),
        plain.find("[actuator]").unwrap(),
    );
    let brakeless = format!("{}{}", &plain[..before], &plain[after..]);
    let lags =
        format!("{brakeless}[sweep]\nseeds = 3\n\n[sweep.draw]\nengage_lag = [0.02, 0.05]\n");
    std::fs::write(dir.join("lags.toml"), &lags).unwrap();
    let out = underarm(&["sweep", "lags.toml"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let line = lags
        .lines()
        .position(|l| l.starts_with("engage_lag"))
        .unwrap()
        + 1;
    assert!(
        err.contains(&format!("lags.toml:{line}")) && err.contains("the scene has no [brake]"),
        "{err}"
    );

    let typo = format!("{plain}[sweep]\nseed = 3\n");
    std::fs::write(dir.join("typo.toml"), &typo).unwrap();
    let out = underarm(&["sweep", "typo.toml"], &dir);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    let line = typo.lines().position(|l| l == "seed = 3").unwrap() + 1;
    assert!(err.contains(&format!("typo.toml:{line}")), "{err}");

    let refused = GRID.replace(
        r#"to = "pi/2", step = "pi/12" } }"#,
        r#"to = 2.25, step = 2.0 } }"#,
    );
    std::fs::write(dir.join("refused.toml"), &refused).unwrap();
    // A refused point is a row marked with its reason; the sweep completes without it.
    let out = underarm(&["sweep", "refused.toml", "--out", "r"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("7 of 14 runs refused"), "{err}");
    let csv = std::fs::read_to_string(dir.join("r/summary.csv")).unwrap();
    let refused_rows: Vec<&str> = csv.lines().filter(|l| l.contains(",refused,")).collect();
    assert_eq!(refused_rows.len(), 7, "{csv}");
    assert!(
        refused_rows
            .iter()
            .all(|l| l.contains("plan refused") && l.contains("M21")),
        "{csv}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("r/summary.json")).unwrap())
            .unwrap();
    assert_eq!(
        (
            json["runs"].as_u64(),
            json["ok"].as_u64(),
            json["refused"].as_u64()
        ),
        (Some(14), Some(7), Some(7))
    );
}
