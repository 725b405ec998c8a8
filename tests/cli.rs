//! The command line as a user meets it: the default run, determinism, and bad input.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::{Path, PathBuf};
mod cli_support;
use cli_support::{scratch, underarm};

const GOOD: &str = include_str!("../scenes/open_loop_sine.toml");

#[test]
fn default_run_writes_trace_and_summary_and_says_where() {
    let dir = scratch("cli-default");
    let out = underarm(&[], &dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("out/fig8-ptp/trace.csv"), "{said}");
    // The headline gives the arrival measured on the arm (summary `arrival`), not the plan's.
    assert!(said.contains("arrived at 0.958 s (measured)"), "{said}");
    let trace = std::fs::read_to_string(dir.join("out/fig8-ptp/trace.csv")).unwrap();
    assert!(trace.starts_with("t,phi,psi,phi_dot,psi_dot,"));
    assert_eq!(
        trace.lines().count(),
        1501,
        "header + one row per control period"
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("out/fig8-ptp/summary.json")).unwrap(),
    )
    .unwrap();
    for key in [
        "scene",
        "engine",
        "steps",
        "final_state",
        "peak_torque",
        "brake_slipped",
        "wall_time_s",
    ] {
        assert!(summary.get(key).is_some(), "summary lacks {key}");
    }
    assert_eq!(summary["steps"], 1500);
    // Its plots include the paper's figure; the animation is drawn or a note says why not.
    for plot in ["timeseries.png", "arai_fig8.png", "arai_fig8.svg"] {
        assert!(dir.join("out/fig8-ptp").join(plot).exists(), "{plot}");
    }
    assert!(
        dir.join("out/fig8-ptp/animation.gif").exists() || said.contains("note: no animation"),
        "{said}"
    );
}

#[test]
fn trace_every_writes_every_nth_row_and_the_same_summary() {
    let dir = scratch("cli-trace-every");
    let thinned = GOOD.replace(
        "engine = \"rapier\"",
        "engine = \"rapier\"\n\n[output]\ntrace_every = 7\nplots = false",
    );
    std::fs::write(dir.join("all.toml"), GOOD).unwrap();
    std::fs::write(dir.join("thin.toml"), thinned).unwrap();
    for name in ["all", "thin"] {
        let o = underarm(&["run", &format!("{name}.toml"), "--out", name], &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
    let all = read("all/trace.csv");
    let rows: Vec<&str> = all.lines().collect();
    let expected: Vec<&str> = std::iter::once(rows[0])
        .chain(rows[1..].iter().step_by(7).copied())
        .collect();
    assert_eq!(expected.len(), 1 + 3000usize.div_ceil(7));
    assert!(read("thin/trace.csv").lines().eq(expected));
    let summary = |f: &str| {
        let mut v: serde_json::Value = serde_json::from_str(&read(f)).unwrap();
        let m = v.as_object_mut().unwrap();
        m.remove("wall_time_s");
        m.remove("file");
        v
    };
    assert_eq!(summary("all/summary.json"), summary("thin/summary.json"));
}

#[test]
fn same_scene_same_binary_gives_identical_traces() {
    let dir = scratch("cli-determinism");
    let scene = dir.join("scene.toml");
    std::fs::write(
        &scene,
        GOOD.replace(
            "psi_counts_per_rev = 0",
            "psi_counts_per_rev = 24000\npsi_noise = 1e-4",
        ),
    )
    .unwrap();
    let s = scene.to_str().unwrap();
    for out in ["a", "b"] {
        let o = underarm(&["run", s, "--out", out], &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let a = std::fs::read(dir.join("a/trace.csv")).unwrap();
    let b = std::fs::read(dir.join("b/trace.csv")).unwrap();
    assert!(a == b, "traces differ");
}

/// Each bad scene: the edit that breaks it, the line and key the message must name, and a
/// phrase of what was expected.
#[test]
fn bad_input_is_named_by_file_line_and_key() {
    let cases: &[(&str, &str, &str, usize, &str, &str)] = &[
        (
            "malformed",
            "[arm.link1]",
            "[arm.link1",
            6,
            "",
            "unclosed table, expected `]`",
        ),
        (
            "unknown key",
            "com = 0.15\ninertia = 0.4675",
            "com = 0.15\ninertia = 0.4675\ncolor = 3",
            11,
            "arm.link1.color",
            "unknown field `color`",
        ),
        (
            "wrong type",
            "mass = 1.0\ncom = 0.15\ninertia = 0.4675",
            "mass = \"heavy\"\ncom = 0.15\ninertia = 0.4675",
            8,
            "arm.link1.mass",
            "expected f64",
        ),
        (
            "negative mass",
            "mass = 1.0\ncom = 0.15\ninertia = 0.0075",
            "mass = -1.0\ncom = 0.15\ninertia = 0.0075",
            14,
            "arm.link2.mass",
            "expected a positive number",
        ),
        (
            "negative length",
            "length = 0.3\nmass = 1.0\ncom = 0.15\ninertia = 0.4675",
            "length = -0.3\nmass = 1.0\ncom = 0.15\ninertia = 0.4675",
            7,
            "arm.link1.length",
            "expected a positive number",
        ),
        (
            "zero period",
            "control_period = 0.001",
            "control_period = 0.0",
            4,
            "control_period",
            "expected a positive number",
        ),
        (
            "negative period",
            "control_period = 0.001",
            "control_period = -0.001",
            4,
            "control_period",
            "expected a positive number",
        ),
        (
            "lag longer than the run",
            "engage_lag = 0.035",
            "engage_lag = 5.0",
            30,
            "brake.engage_lag",
            "shorter than the run",
        ),
        (
            "NaN",
            "holding_torque = 12.0",
            "holding_torque = nan",
            28,
            "brake.holding_torque",
            "finite",
        ),
        (
            "bad angle",
            "psi = 0.3",
            "psi = \"pi/zero\"",
            42,
            "initial.psi",
            "cannot read `pi/zero` as an angle",
        ),
        (
            "no rows",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[output]\ntrace_every = 0",
            48,
            "output.trace_every",
            "expected an integer >= 1",
        ),
        (
            "fractional rows",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[output]\ntrace_every = 2.5",
            48,
            "output.trace_every",
            "expected u64",
        ),
        (
            "negative rows",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[output]\ntrace_every = -3",
            48,
            "output.trace_every",
            "",
        ),
        (
            "unknown table",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[bogus]\nx = 1",
            47,
            "bogus",
            "`output`, `controller`, `sweep`, `robustness`",
        ),
        (
            "NaN in a sweep's range",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[sweep]\ngrid = { \"controller.torque.amplitude\" = { from = 0, to = nan, step = 0.1 } }",
            48,
            "sweep.grid.controller.torque.amplitude",
            "expected finite `from`, `to` and `step`",
        ),
        (
            "print width without a unit",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[output]\nfigure_width = \"3.4\"",
            48,
            "output.figure_width",
            "(in, cm, mm or pt)",
        ),
        (
            "font scale below 1",
            "engine = \"rapier\"",
            "engine = \"rapier\"\n\n[output]\nfont_scale = 0.5",
            48,
            "output.font_scale",
            "from 1 to 3",
        ),
        (
            "unknown controller",
            "kind = \"open_loop\"",
            "kind = \"magic\"",
            48,
            "controller.kind",
            "unknown controller `magic`",
        ),
        (
            "bad signal",
            "amplitude = 0.5,",
            "amplitude = 0.5, wobble = 1,",
            49,
            "controller.torque",
            "unknown field `wobble`",
        ),
    ];
    let dir = scratch("cli-bad");
    for (name, from, to, line, key, expected) in cases {
        assert!(GOOD.contains(from), "{name}: the good scene has `{from}`");
        let text = GOOD.replacen(from, to, 1);
        let path = dir.join("bad.toml");
        std::fs::write(&path, text).unwrap();
        let out_dir = dir.join(format!("out-{}", name.replace(' ', "-")));
        let o = underarm(
            &["run", "bad.toml", "--out", out_dir.to_str().unwrap()],
            &dir,
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(
            o.status.code(),
            Some(2),
            "{name}: exit status; stderr: {err}"
        );
        assert!(
            err.contains(&format!("bad.toml:{line}:")),
            "{name}: line {line} in `{err}`"
        );
        if !key.is_empty() {
            assert!(
                err.contains(&format!("`{key}`")),
                "{name}: key {key} in `{err}`"
            );
        }
        assert!(err.contains(expected), "{name}: `{expected}` in `{err}`");
        assert!(!err.contains("panicked"), "{name}: {err}");
        assert!(!out_dir.exists(), "{name}: nothing written");
        let c = underarm(&["check", "bad.toml"], &dir);
        assert_eq!(c.status.code(), Some(2), "{name}: check's exit status");
    }
}

/// Shipped sweeps of every move over a range of starts and targets (`tests/hong_move_sweeps.rs`):
/// `check` refuses the moves the plan cannot make, each at its sweep point with the reason, and
/// nothing else.
const MOVE_SWEEPS: [&str; 6] = [
    "scenes/hong/passive_over_centre_up.toml",
    "scenes/hong/passive_over_centre_down.toml",
    "scenes/hong/free_near_centre_low.toml",
    "scenes/hong/free_near_centre_high.toml",
    "scenes/hong/free_near_centre_low_mirror.toml",
    "scenes/hong/free_near_centre_high_mirror.toml",
];

#[test]
fn check_accepts_every_shipped_scene() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut scenes = Vec::new();
    let mut dirs = vec![root.join("scenes")];
    while let Some(d) = dirs.pop() {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "toml") {
                scenes.push(p);
            }
        }
    }
    scenes.sort();
    let move_sweeps: Vec<PathBuf> = MOVE_SWEEPS.iter().map(|s| root.join(s)).collect();
    scenes.retain(|p| !move_sweeps.contains(p));
    for sweep in &move_sweeps {
        let o = underarm(&["check", sweep.to_str().unwrap()], root);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            matches!(o.status.code(), Some(0 | 2)),
            "{}: {err}",
            sweep.display()
        );
        for line in err.lines() {
            let refusal = line.starts_with("error: at sweep point [")
                && line.contains(&format!("{}:", sweep.display()))
                && line.contains("`controller.target.psi`: plan refused: ");
            let more = line.starts_with("error: ... and ") && line.ends_with(" more");
            assert!(refusal || more, "{}: {line}", sweep.display());
        }
    }
    let args: Vec<&str> = std::iter::once("check")
        .chain(scenes.iter().map(|p| p.to_str().unwrap()))
        .collect();
    let o = underarm(&args, root);
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// `--set`, `--duration` and `--seed` edit the scene after it is read, through the loader's
/// checks: the run is the one of the file edited so, byte for byte.
#[test]
fn set_duration_and_seed_edit_the_scene() {
    let dir = scratch("cli-set");
    let noisy = GOOD.replace(
        "psi_counts_per_rev = 0",
        "psi_counts_per_rev = 0\npsi_noise = 1e-3",
    );
    std::fs::write(dir.join("s.toml"), &noisy).unwrap();
    let edits = [
        "--set",
        "plant.engine=analytic",
        "--set",
        "controller.torque.amplitude=1",
        "--set",
        "plant.substeps=2",
        "--duration",
        "0.25",
        "--seed",
        "7",
    ];
    let mut args = vec!["run", "s.toml", "--out", "a"];
    args.extend(edits);
    let o = underarm(&args, &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let edited = format!("seed = 7\n{noisy}")
        .replace("duration = 3.0", "duration = 0.25")
        .replace("amplitude = 0.5", "amplitude = 1.0")
        .replace("engine = \"rapier\"", "engine = \"analytic\"\nsubsteps = 2");
    std::fs::write(dir.join("edited.toml"), edited).unwrap();
    let o = underarm(&["run", "edited.toml", "--out", "b"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a = std::fs::read_to_string(dir.join("a/trace.csv")).unwrap();
    let b = std::fs::read_to_string(dir.join("b/trace.csv")).unwrap();
    assert_eq!(a.lines().count(), 251, "header + 0.25 s at 1 ms");
    assert!(a == b, "the edits differ from the edited file");
    // Another seed draws other noise.
    let mut args = vec!["run", "s.toml", "--out", "c"];
    args.extend(&edits[..8]);
    args.extend(["--seed", "8"]);
    assert!(underarm(&args, &dir).status.success());
    assert!(std::fs::read_to_string(dir.join("c/trace.csv")).unwrap() != a);
    // A sweep's table can come from the command line too.
    let o = underarm(
        &[
            "sweep",
            "s.toml",
            "--out",
            "sw",
            "--set",
            "plant.engine=analytic",
            "--set",
            "sweep.seeds=3",
            "--duration",
            "0.05",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.join("sw/summary.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
}

/// A bad edit is named by its flag, exits 2 and writes nothing.
#[test]
fn a_bad_edit_names_its_flag() {
    let dir = scratch("cli-set-bad");
    std::fs::write(dir.join("s.toml"), GOOD).unwrap();
    let cases: &[(&[&str], &str)] = &[
        (
            &["run", "s.toml", "--set", "plant.substeps=x"],
            "--set plant.substeps=x: ",
        ),
        (
            &["check", "s.toml", "--set", "plant.substep=3"],
            "--set plant.substep=3: unknown field `substep`",
        ),
        (
            &["sweep", "s.toml", "--duration=-1"],
            "--duration -1: expected a positive number",
        ),
        (
            &["render", "s.toml", "--set", "arm.link1.mass=heavy"],
            "--set arm.link1.mass=heavy: ",
        ),
        (
            &[
                "robustness",
                "s.toml",
                "--set",
                "controller.torque.wobble=1",
            ],
            "--set controller.torque.wobble=1: unknown field `wobble`",
        ),
        (&["run", "s.toml", "--set", "nokey"], "expected `key=value`"),
        (&["run", "s.toml", "--seed=-3"], "--seed <N>"),
    ];
    for (args, said) in cases {
        let mut args = args.to_vec();
        args.extend(["--out", "o"]);
        if args[0] == "check" {
            args.truncate(args.len() - 2);
        }
        let o = underarm(&args, &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(said), "{args:?}: `{said}` in `{err}`");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(!dir.join("o").exists(), "{args:?}: nothing written");
    }
}

/// The progress bar is drawn on a terminal only: a run of a few seconds under a pseudo-terminal
/// (`script`, util-linux) shows it; the same run with stderr to a pipe does not.
#[test]
fn a_progress_bar_on_a_terminal_only() {
    let dir = scratch("cli-progress");
    // 500 000 physics steps: seconds on either plant, longer than the bar's 1 s delay.
    let edits = "--duration 5 --set plant.substeps=100 --set output.plots=false";
    let bin = env!("CARGO_BIN_EXE_underarm");
    std::fs::write(dir.join("s.toml"), GOOD).unwrap();
    let o = std::process::Command::new("script")
        .args([
            "-qec",
            &format!("{bin} run s.toml --out t {edits}"),
            "/dev/null",
        ])
        .current_dir(&dir)
        .output()
        .expect("`script` (util-linux) runs");
    let said = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{said}");
    assert!(
        said.contains("control periods"),
        "no bar on a terminal: {said}"
    );
    let args: Vec<&str> = ["run", "s.toml", "--out", "p"]
        .into_iter()
        .chain(edits.split(' '))
        .collect();
    let o = underarm(&args, &dir);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("control periods"), "a bar into a pipe: {err}");
}

/// `--strict` fails a run (exit 3) whose state never stays within its arrival band, and passes
/// the same run with the default one-count band.
#[test]
fn strict_fails_a_run_that_never_arrives() {
    let dir = scratch("cli-strict-arrival");
    let ptp =
        include_str!("../scenes/arai/ptp.toml").replace("[output]\n", "[output]\nplots = false\n");
    let tight = ptp.replace(
        "law = \"8\"",
        "law = \"8\"\narrival_band = { phi = 1e-9, psi = 1e-9 }",
    );
    std::fs::write(dir.join("ptp.toml"), &ptp).unwrap();
    std::fs::write(dir.join("tight.toml"), &tight).unwrap();
    let ok = underarm(&["run", "ptp.toml", "--strict"], &dir);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    let out = underarm(&["run", "tight.toml", "--strict"], &dir);
    let (said, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(3), "{said}{err}");
    assert!(
        said.contains("did not arrive within the arrival band"),
        "{said}"
    );
    assert!(
        err.contains("the goal failed (did not arrive within the arrival band)"),
        "{err}"
    );
    // Without --strict the same run exits 0 and says so.
    assert_eq!(
        underarm(&["run", "tight.toml"], &dir).status.code(),
        Some(0)
    );
}
