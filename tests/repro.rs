//! The reliability reproducers (tests/repro/, from the attack on underarm in issue 10): each
//! gives a clean error (exit 2 naming file, line and key, nothing written) or a correct result.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::path::{Path, PathBuf};
mod cli_support;
use cli_support::{scratch, underarm};

fn repro(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/repro")
        .join(name)
}

/// Scenes refused at `check` (and by `run` and `sweep`), with the key the error names.
const REFUSED: &[(&str, &str)] = &[
    ("04a_duration_capacity_overflow.toml", "duration"),
    ("04b_duration_alloc_abort.toml", "duration"),
    ("05_ptp_tau_max_tiny.toml", "controller.tau_max"),
    ("07a_sweep_seeds_huge.toml", "sweep.seeds"),
    ("07b_sweep_grid_duration.toml", "duration"),
    ("10_name_path_traversal.toml", "name"),
    ("12_initial_angle_overflow.toml", "initial.phi"),
    ("13_substeps_huge.toml", "plant.substeps"),
    ("14_track_duration.toml", "controller.duration"),
    ("15_table_dev_zero.toml", "controller.torque.file"),
    ("19_output_dir_empty.toml", "output.dir"),
    ("20_nan_to_null.toml", "actuator.torque_limit"),
    ("fuzz/7-00040_signal6.toml", "sweep.seeds"),
    ("fuzz/7-00368_signal6.toml", "duration"),
    ("fuzz/7-00458_signal6.toml", "sweep.seeds"),
    ("fuzz/7-00521_panic.toml", "sweep.seeds"),
    ("fuzz/7-00703_timeout.toml", "arm.joint1.rotor_inertia"),
    ("fuzz/7-00794_timeout.toml", "arm.link1.length"),
    ("fuzz/7-01277_timeout.toml", "plant.substeps"),
    ("fuzz/7-01430_panic.toml", "duration"),
    ("fuzz/7-01838_signal6.toml", "sweep.grid"),
    ("fuzz/7-02147_panic.toml", "duration"),
    ("fuzz/7-02473_timeout.toml", "arm.joint1.rotor_inertia"),
    ("fuzz/7-02558_panic.toml", "duration"),
    ("fuzz/7-02695_signal6.toml", "duration"),
    ("fuzz/7-03335_timeout.toml", "plant.substeps"),
    ("fuzz/7-03573_signal6.toml", "duration"),
    ("fuzz/7-03786_signal6.toml", "duration"),
    ("fuzz/7-03930_panic.toml", "duration"),
    ("fuzz/7-03979_timeout.toml", "arm.joint1.coulomb"),
    ("fuzz/10k-00001_timeout.toml", "control_period"),
];

/// A clean refusal: exit 2, `FILE:LINE: `key``, no panic.
fn assert_refused(o: &std::process::Output, file: &str, key: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{file}: {err}");
    assert!(!err.contains("panicked"), "{file}: {err}");
    let located = err.lines().any(|l| {
        l.split_once(file).is_some_and(|(_, rest)| {
            let rest = rest.trim_start_matches(|c: char| c != ':');
            let line = rest[1..].split(':').next().unwrap_or("");
            !line.is_empty()
                && line.chars().all(|c| c.is_ascii_digit())
                && rest.contains(&format!(": `{key}`:"))
        })
    });
    assert!(located, "{file}: expected `{file}:LINE: `{key}``: {err}");
}

#[test]
fn bad_values_are_refused_at_check_with_file_line_and_key() {
    let dir = scratch("repro-refused");
    for (name, key) in REFUSED {
        let path = repro(name);
        let file = path.file_name().unwrap().to_str().unwrap();
        let p = path.to_str().unwrap();
        assert_refused(&underarm(&["check", p], &dir), file, key);
        let verb = if std::fs::read_to_string(&path).unwrap().contains("[sweep]") {
            "sweep"
        } else {
            "run"
        };
        assert_refused(&underarm(&[verb, p, "--out", "o"], &dir), file, key);
        assert!(!dir.join("o").exists(), "{name}: nothing written");
    }
    assert!(!dir.join("out").exists(), "nothing written");
}

#[test]
#[allow(unsafe_code)] // libc::mkfifo: std has no safe form.
fn a_fifo_as_table_file_is_refused_without_blocking() {
    let dir = scratch("repro-fifo");
    let fifo = dir.join("table.csv");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let scene = std::fs::read_to_string(repro("15_table_dev_zero.toml"))
        .unwrap()
        .replace("/dev/zero", "table.csv");
    std::fs::write(dir.join("s.toml"), scene).unwrap();
    let o = underarm(&["check", "s.toml"], &dir);
    assert_refused(&o, "s.toml", "controller.torque.file");
    assert!(String::from_utf8_lossy(&o.stderr).contains("not a regular file"));
}

#[test]
fn extreme_torques_plot_in_bounded_time() {
    // 03: a torque command of +-f64::MAX used to hang plotting forever.
    let dir = scratch("repro-plot");
    let o = underarm(
        &[
            "run",
            repro("03_plot_hang.toml").to_str().unwrap(),
            "--out",
            "p",
        ],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        std::fs::metadata(dir.join("p/timeseries.png"))
            .unwrap()
            .len()
            > 1000
    );
}

#[test]
fn a_nan_torque_is_a_divergence() {
    // 11: a chirp over 1e-320 s commands NaN, which used to pass the torque limit at exit 0.
    let dir = scratch("repro-nan");
    let o = underarm(
        &[
            "run",
            repro("11_nan_torque_analytic.toml").to_str().unwrap(),
            "--out",
            "n",
        ],
        &dir,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("commanded a torque of NaN"), "{err}");
    let summary = std::fs::read_to_string(dir.join("n/summary.json")).unwrap();
    assert!(
        summary.contains("\"diverged\": \"the run diverged at t = 0.0000 s"),
        "{summary}"
    );
}

#[test]
fn check_checks_every_point_of_a_large_sweep() {
    // 16: a 100 x 100 grid; each of the 10 000 points is loaded and its plan built.
    let dir = scratch("repro-sweep");
    let o = underarm(
        &["check", repro("16_sweep_memory.toml").to_str().unwrap()],
        &dir,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn a_new_set_replaces_the_old_whole() {
    // 08: a summary that cannot be written used to leave the new trace beside the old summary.
    let dir = scratch("repro-pair");
    let scene = |amplitude: &str| {
        format!(
            "name = \"pair\"\nduration = 1.0\n[output]\nplots = false\n[controller]\n\
             kind = \"open_loop\"\ntorque = {{ kind = \"sine\", amplitude = {amplitude}, \
             frequency_hz = 1.5 }}\n"
        )
    };
    std::fs::write(dir.join("old.toml"), scene("0.5")).unwrap();
    std::fs::write(dir.join("new.toml"), scene("0.9")).unwrap();
    for s in ["old.toml", "new.toml"] {
        let o = underarm(&["run", s, "--out", "pair"], &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::create_dir_all(dir.join("pair/summary.json.tmp")).unwrap();
    }
    let trace = std::fs::read_to_string(dir.join("pair/trace.csv")).unwrap();
    let summary = std::fs::read_to_string(dir.join("pair/summary.json")).unwrap();
    let tau_cmd: f64 = trace
        .lines()
        .nth(2)
        .unwrap()
        .split(',')
        .nth(9)
        .unwrap()
        .parse()
        .unwrap();
    assert!((tau_cmd - 0.9 * (std::f64::consts::TAU * 1.5e-3).sin()).abs() < 1e-12);
    assert!(summary.contains("\"file\": \"new.toml\""), "{summary}");
}

#[test]
fn a_killed_run_leaves_the_old_set_whole() {
    // 17: SIGKILL mid-run used to leave a stale temporary beside a half-replaced set.
    let dir = scratch("repro-kill");
    let scene = |duration: &str| {
        format!(
            "name = \"k\"\nduration = {duration}\n[plant]\nengine = \"analytic\"\n[output]\n\
             plots = false\n[controller]\nkind = \"open_loop\"\n\
             torque = {{ kind = \"sine\", amplitude = 0.5, frequency_hz = 1.5 }}\n"
        )
    };
    std::fs::write(dir.join("short.toml"), scene("1.0")).unwrap();
    std::fs::write(dir.join("long.toml"), scene("2000.0")).unwrap();
    let o = underarm(&["run", "short.toml", "--out", "k"], &dir);
    assert!(o.status.success());
    let before = std::fs::read(dir.join("k/trace.csv")).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_underarm"))
        .args(["run", "long.toml", "--out", "k"])
        .current_dir(&dir)
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let staging = || {
        std::fs::read_dir(&dir).unwrap().any(|e| {
            e.unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with(".k.staging-")
        })
    };
    while !staging() {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(std::fs::read(dir.join("k/trace.csv")).unwrap(), before);
    let o = underarm(&["run", "short.toml", "--out", "k"], &dir);
    assert!(o.status.success());
    assert!(!staging(), "the next run removes what the killed one left");
}

#[cfg(feature = "render")]
#[test]
fn render_sizes_beyond_the_adapter_are_refused() {
    // 06: wgpu used to panic on a 100 000 px frame.
    let dir = scratch("repro-render");
    let scene = repro("19_output_dir_empty.toml");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("dir = \"\"\n", "");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    for size in [["100000", "10"], ["16384", "16384"]] {
        let o = underarm(
            &[
                "render",
                "s.toml",
                "--out",
                "r",
                "--no-frames",
                "--width",
                size[0],
                "--height",
                size[1],
            ],
            &dir,
        );
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{size:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        if !err.contains("no graphics adapter") {
            assert!(err.contains("the adapter's limits"), "{err}");
            assert!(!dir.join("r").exists(), "nothing written");
        }
    }
}
