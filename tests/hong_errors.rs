//! Bad Hong scenes: located errors for bad keys and values, refused plans, exit status 2.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::Path;
use std::process::Command;
use underarm::experiment::Experiment;
use underarm::scene::Scene;

const PATTERN1: &str = include_str!("../scenes/hong/pattern1.toml");

fn parse(text: &str) -> Result<Scene, String> {
    Scene::parse("bad.toml", text, Path::new(".")).map_err(|e| e.to_string())
}

#[test]
fn a_bad_value_names_file_line_and_key() {
    let text = PATTERN1.replace("delta = 0.2", "delta = 0.2\nalpha2_ratio = 1.2");
    let line = text
        .lines()
        .position(|l| l.starts_with("alpha2_ratio"))
        .unwrap()
        + 1;
    let e = parse(&text).unwrap_err();
    assert!(
        e.contains("controller.alpha2_ratio") && e.contains("under 1"),
        "{e}"
    );
    assert!(e.starts_with(&format!("bad.toml:{line}:")), "{e}");
}

#[test]
fn an_unknown_key_is_refused() {
    let e = parse(&PATTERN1.replace("delta = 0.2", "delta = 0.2\nalpha_min = 0.1")).unwrap_err();
    assert!(e.contains("alpha_min"), "{e}");
    let e = parse(&PATTERN1.replace("delta = 0.2", "delta = 0.2\ncompensation = \"eq41\""))
        .unwrap_err();
    assert!(e.contains("eq41") && e.contains("controller"), "{e}");
}

#[test]
fn a_target_on_a_centre_is_refused() {
    let scene =
        parse(&PATTERN1.replace("target = { psi = \"pi/4\" }", "target = { psi = \"pi/2\" }"))
            .unwrap();
    let e = Experiment::new(&scene).err().expect("refused").to_string();
    assert!(e.contains("centre") && e.contains("target.psi"), "{e}");
}

#[test]
fn the_cli_exits_2_on_a_refused_plan() {
    let dir = std::env::temp_dir().join(format!("underarm-hong-errors-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("saddle.toml");
    std::fs::write(&path, PATTERN1.replace("psi = 0.5", "psi = 0.01")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_underarm"))
        .args(["run", path.to_str().unwrap()])
        .current_dir(&dir)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("saddle"), "{err}");
}

#[test]
fn a_vibration_frequency_near_zero_is_refused_at_its_line() {
    // Issue 25, reproducer 01: `omega2 = 3e-9` passed `check`, and its run planned a period of
    // 2e12 steps forever. A period holds at most 10 000 control periods (0.6283 rad/s at 1 ms).
    for (key, text) in [
        (
            "omega2",
            PATTERN1.replace("omega2 = \"30pi\"", "omega2 = 3e-9"),
        ),
        (
            "omega1",
            PATTERN1.replace("omega1 = \"6pi\"", "omega1 = 0.6"),
        ),
        (
            "omega",
            include_str!("../scenes/hong/averaging_2rad.toml")
                .replace("omega = 2.0", "omega = 1e-4"),
        ),
    ] {
        let line = text
            .lines()
            .position(|l| l.starts_with(&format!("{key} =")))
            .unwrap()
            + 1;
        let e = parse(&text).unwrap_err();
        assert!(
            e.starts_with(&format!(
                "bad.toml:{line}: `controller.{key}`: expected at least 0.6283 rad/s"
            )),
            "{e}"
        );
    }
}
