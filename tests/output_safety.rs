//! Output folders: a run's files appear as one set, two runs into one folder never splice, and
//! nothing is written through a planted link.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

use std::process::{Command, Stdio};
mod cli_support;
use cli_support::{scratch, underarm};

fn scene(name: &str, amplitude: f64) -> String {
    format!(
        "name = \"{name}\"\nduration = 20.0\n[initial]\npsi = 0.3\n[plant]\nengine = \"analytic\"\n\
         [output]\nplots = false\n[controller]\nkind = \"open_loop\"\n\
         torque = {{ kind = \"sine\", amplitude = {amplitude}, frequency_hz = 1.5 }}\n"
    )
}

#[test]
fn two_concurrent_runs_into_one_folder_never_splice() {
    let dir = scratch("concurrent");
    std::fs::write(dir.join("a.toml"), scene("a", 0.5)).unwrap();
    std::fs::write(dir.join("b.toml"), scene("b", 0.7)).unwrap();
    // Each scene's trace on its own (runs are deterministic).
    let mut reference = Vec::new();
    for s in ["a", "b"] {
        let o = underarm(
            &["run", &format!("{s}.toml"), "--out", &format!("ref-{s}")],
            &dir,
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        reference.push(std::fs::read(dir.join(format!("ref-{s}/trace.csv"))).unwrap());
    }
    for trial in 0..6 {
        let spawn = |s: &str| {
            Command::new(env!("CARGO_BIN_EXE_underarm"))
                .args(["run", &format!("{s}.toml"), "--out", "same"])
                .current_dir(&dir)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        };
        let (a, b) = (spawn("a"), spawn("b"));
        let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
        let ok: Vec<bool> = [&a, &b].iter().map(|o| o.status.success()).collect();
        assert!(ok.contains(&true), "trial {trial}: one run wins");
        for o in [&a, &b].iter().filter(|o| !o.status.success()) {
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(1), "trial {trial}: {err}");
            assert!(err.contains("another underarm run is writing"), "{err}");
        }
        let trace = std::fs::read(dir.join("same/trace.csv")).unwrap();
        let summary = std::fs::read_to_string(dir.join("same/summary.json")).unwrap();
        let which = reference.iter().position(|r| *r == trace);
        let which = which.unwrap_or_else(|| panic!("trial {trial}: a spliced trace"));
        let name = ["\"a\"", "\"b\""][which];
        assert!(
            summary.contains(&format!("\"scene\": {name}")),
            "trial {trial}: the pair matches"
        );
    }
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.contains("staging"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_planted_link_is_never_written_through() {
    let dir = scratch("links");
    std::fs::write(dir.join("s.toml"), scene("s", 0.5).replace("20.0", "0.1")).unwrap();
    std::fs::write(dir.join("victim.txt"), "precious").unwrap();
    // A link as the output folder, and a folder of someone else's files.
    std::os::unix::fs::symlink(dir.join("victim.txt"), dir.join("link")).unwrap();
    std::fs::create_dir(dir.join("theirs")).unwrap();
    std::os::unix::fs::symlink(dir.join("victim.txt"), dir.join("theirs/trace.csv")).unwrap();
    for (out, says) in [
        ("link", "symbolic link"),
        ("theirs", "no underarm run wrote"),
    ] {
        let o = underarm(&["run", "s.toml", "--out", out], &dir);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{out}: {err}");
        assert!(err.contains(says), "{out}: {err}");
    }
    assert_eq!(
        std::fs::read_to_string(dir.join("victim.txt")).unwrap(),
        "precious"
    );
}

#[test]
#[allow(unsafe_code)] // pre_exec (after fork): std has no safe form.
fn a_write_that_fails_leaves_the_old_set_whole() {
    // 18: a full disk used to leave a truncated PNG in place. Here a file-size limit (as
    // `ulimit -f`) lets the trace and the summary through and stops a larger plot.
    let dir = scratch("full");
    let text = scene("s", 0.5)
        .replace("20.0", "0.05")
        .replace("plots = false", "plots = true");
    std::fs::write(dir.join("s.toml"), text).unwrap();
    let o = underarm(&["run", "s.toml", "--out", "d"], &dir);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let files = [
        "trace.csv",
        "summary.json",
        "timeseries.png",
        "timeseries.svg",
    ];
    let old: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(dir.join("d").join(f)).unwrap())
        .collect();
    // Another set: room for its trace and summary (a few bytes longer or shorter), not its plot.
    let limit = old[0].len().max(old[1].len()) as u64 * 2;
    assert!(
        old[2].len() as u64 > limit,
        "the plot is the file that fails"
    );
    let text = std::fs::read_to_string(dir.join("s.toml")).unwrap();
    std::fs::write(dir.join("s.toml"), text.replace("0.5", "0.6")).unwrap();
    let mut run = Command::new(env!("CARGO_BIN_EXE_underarm"));
    run.args(["run", "s.toml", "--out", "d"])
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        use std::os::unix::process::CommandExt;
        run.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let l = libc::rlimit {
                rlim_cur: limit,
                rlim_max: limit,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &l) == 0 {
                Ok(())
            } else {
                Err(std::io::Error::last_os_error())
            }
        });
    }
    let o = run.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains(".png"), "{err}");
    for (f, before) in files.iter().zip(&old) {
        let now = std::fs::read(dir.join("d").join(f)).unwrap();
        assert!(now == *before, "{f} changed");
    }
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.contains("staging"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
}

#[test]
fn a_merge_takes_its_folder_s_lock_before_it_reads_a_shard_and_leaves_no_lock_file() {
    // Issue 25 (reproducer 09f): the lock was taken only at write time, after the whole work.
    let dir = scratch("lock-first");
    std::fs::write(
        dir.join("s.toml"),
        format!(
            "{}[sweep]\ngrid = {{ \"controller.torque.amplitude\" = [0.5, 0.7] }}\n",
            scene("s", 0.5)
        ),
    )
    .unwrap();
    let held = std::fs::File::create(dir.join(".m.lock")).unwrap();
    held.try_lock().unwrap();
    // The shard is no shard: the merge would refuse it (exit 2) if it got that far.
    std::fs::create_dir(dir.join("nothing")).unwrap();
    let o = underarm(&["merge", "s.toml", "nothing", "--out", "m"], &dir);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("another underarm run is writing"), "{err}");
    drop(held);
    std::fs::remove_file(dir.join(".m.lock")).unwrap();
    // A finished run, sweep or merge leaves its set and no lock file beside it.
    for args in [
        &["run", "s.toml", "--out", "r"][..],
        &["sweep", "s.toml", "--out", "w"],
    ] {
        let o = underarm(args, &dir);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let mut left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    left.sort();
    assert_eq!(left, ["nothing", "r", "s.toml", "w"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_stopped_by_a_signal_removes_its_staging_and_lock() {
    // Issue 25: a killed run's staging folder (906 MB) stayed until the next run into it.
    let dir = scratch("signal");
    std::fs::write(
        dir.join("long.toml"),
        scene("long", 0.5).replace("duration = 20.0", "duration = 100000.0"),
    )
    .unwrap();
    for signal in ["TERM", "INT"] {
        let child = Command::new(env!("CARGO_BIN_EXE_underarm"))
            .args(["run", "long.toml", "--out", "o"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Wait (a poll, not a timing) until its trace has rows in its staging folder.
        let staging = || {
            std::fs::read_dir(&dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .find(|p| p.to_string_lossy().contains(".o.staging-"))
        };
        let started = std::time::Instant::now();
        while !staging().is_some_and(|s| {
            std::fs::metadata(s.join("trace.csv")).is_ok_and(|m| m.len() > 1 << 20)
        }) {
            assert!(started.elapsed().as_secs() < 120, "the run never started");
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
        let killed = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(killed.success());
        let out = child.wait_with_output().unwrap();
        assert!(!out.status.success(), "{signal}");
        let mut left: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        left.sort();
        assert_eq!(left, ["long.toml"], "SIG{signal}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
