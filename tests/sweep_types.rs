//! `underarm sweep` over keys of every type: an integer (`plant.substeps`), a boolean
//! (`controller.hold`) and words (`controller.feedback`), each given to its key as its own type
//! and written in the rows as what it is; a value of the wrong type is a located error.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm};

const PD: &str = include_str!("../scenes/pd_setpoint.toml");
const HONG_WORDS: &str = include_str!("../scenes/hong/feedback_sweep.toml");

/// `summary.csv`'s rows as maps from column to field.
fn rows(csv: &str) -> Vec<std::collections::BTreeMap<String, String>> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            let fields = l.split(',').map(str::to_string);
            header.iter().map(|h| h.to_string()).zip(fields).collect()
        })
        .collect()
}

fn number(row: &std::collections::BTreeMap<String, String>, column: &str) -> f64 {
    row[column].parse().unwrap()
}

#[test]
fn an_integer_and_a_boolean_sweep_as_their_keys_types() {
    let dir = scratch("sweep-types-pd");
    let grid =
        "\n[sweep]\ngrid = { \"plant.substeps\" = [1, 2], \"controller.hold\" = [true, false] }\n";
    std::fs::write(dir.join("s.toml"), format!("{PD}{grid}")).unwrap();
    let out = underarm(&["sweep", "s.toml", "--out", "whole"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("whole/summary.csv")).unwrap();
    assert!(
        csv.starts_with("run,seed,status,reason,controller.hold,plant.substeps,"),
        "{csv}"
    );
    let rows = rows(&csv);
    let typed: Vec<(&str, &str)> = rows
        .iter()
        .map(|r| (r["controller.hold"].as_str(), r["plant.substeps"].as_str()))
        .collect();
    assert_eq!(
        typed,
        [("true", "1"), ("true", "2"), ("false", "1"), ("false", "2")]
    );
    for r in &rows {
        assert_eq!(r["status"], "ok", "{csv}");
    }
    // Held, the brake keeps joint 2 where it started (pi/6); released, the PD's swing of joint 1
    // throws it far off.
    let psi = |i: usize| number(&rows[i], "final_state.psi");
    for i in [0, 1] {
        assert!((psi(i) - std::f64::consts::FRAC_PI_6).abs() < 1e-8, "{csv}");
    }
    for i in [2, 3] {
        assert!((psi(i) - std::f64::consts::FRAC_PI_6).abs() > 0.5, "{csv}");
    }
    // One substep or two: the same motion, stepped differently.
    for (a, b) in [(0, 1), (2, 3)] {
        let (pa, pb) = (
            number(&rows[a], "final_state.phi"),
            number(&rows[b], "final_state.phi"),
        );
        assert!(pa != pb && (pa - pb).abs() < 1e-3, "{pa} {pb}");
    }
    // The integer key has statistics, the boolean none.
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("whole/summary.json")).unwrap())
            .unwrap();
    assert_eq!(json["aggregates"]["plant.substeps"]["mean"], 1.5);
    assert!(json["aggregates"].get("controller.hold").is_none());
    // Shards of it merge into the same files.
    for k in ["1/2", "2/2"] {
        let out = underarm(
            &[
                "sweep",
                "s.toml",
                "--shard",
                k,
                "--out",
                &k.replace('/', "of"),
            ],
            &dir,
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = underarm(
        &["merge", "s.toml", "1of2", "2of2", "--out", "merged"],
        &dir,
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for file in ["summary.csv", "summary.json"] {
        let whole = std::fs::read(dir.join("whole").join(file)).unwrap();
        assert!(
            whole == std::fs::read(dir.join("merged").join(file)).unwrap(),
            "{file}"
        );
    }
}

#[test]
fn words_sweep_and_their_error_map_has_an_axis_of_categories() {
    // Hong's Fig. 11 open loop and refitted every period: both land within his band, each its
    // own way.
    let dir = scratch("sweep-types-hong");
    std::fs::write(dir.join("s.toml"), HONG_WORDS).unwrap();
    let out = underarm(&["sweep", "s.toml", "--out", "res"], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("res/summary.csv")).unwrap();
    let rows = rows(&csv);
    let words: Vec<(&str, &str)> = rows
        .iter()
        .map(|r| {
            (
                r["controller.compensation"].as_str(),
                r["controller.feedback"].as_str(),
            )
        })
        .collect();
    assert_eq!(
        words,
        [
            ("eq34", "none"),
            ("eq34", "per_period"),
            ("eq40", "none"),
            ("eq40", "per_period")
        ]
    );
    let error = |i: usize| number(&rows[i], "final_error.psi");
    for i in 0..4 {
        assert!(error(i).abs() < 1e-3, "run {i}: {csv}");
    }
    for (a, b) in [(0, 1), (2, 3), (0, 2)] {
        assert!(error(a) != error(b), "runs {a} and {b} alike: {csv}");
    }
    for file in ["error_map_psi.png", "error_map_psi.svg"] {
        assert!(dir.join("res").join(file).is_file(), "{file}");
    }
    // The map's axes are labelled by the words.
    let svg = std::fs::read_to_string(dir.join("res/error_map_psi.svg")).unwrap();
    for word in ["none", "per_period", "eq34", "eq40"] {
        assert!(svg.lines().any(|l| l.trim() == word), "{word}");
    }
}

#[test]
fn a_value_of_the_wrong_type_for_its_key_is_a_located_error() {
    let dir = scratch("sweep-types-bad");
    for (grid, key, expected) in [
        (
            r#""plant.substeps" = [1, "two"]"#,
            "plant.substeps",
            "expected u64",
        ),
        (
            r#""plant.substeps" = [1.5]"#,
            "plant.substeps",
            "expected u64",
        ),
        (
            r#""controller.kp" = [40.0, "off"]"#,
            "controller.kp",
            "expected f64",
        ),
        (
            r#""controller.hold" = [1]"#,
            "controller.hold",
            "expected a boolean",
        ),
        (
            r#""controller.kp" = { from = 1, to = "off", step = 1 }"#,
            "sweep.grid.controller.kp",
            "expected numbers or angles",
        ),
    ] {
        let scene = format!("{PD}\n[sweep]\ngrid = {{ {grid} }}\n");
        let line = scene.lines().count();
        std::fs::write(dir.join("s.toml"), &scene).unwrap();
        for verb in ["sweep", "check"] {
            let out = underarm(&[verb, "s.toml"], &dir);
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(out.status.code().is_some_and(|c| c > 0), "{grid}: {err}");
            assert!(
                err.contains(&format!("s.toml:{line}: `{key}`")),
                "{grid}: {err}"
            );
            assert!(err.contains(expected), "{grid}: {err}");
        }
    }
}
