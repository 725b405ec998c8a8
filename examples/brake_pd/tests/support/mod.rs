//! Paths, scratch folders and trace columns shared by the example's tests.
// Each test binary uses part of this module.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// A path under the example crate.
pub fn here(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A path under the underarm repository.
pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(path)
}

/// A fresh, empty folder for one test (per process, so parallel test binaries do not collide).
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("brake-pd-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The built-in `pd` scene with its controller table in `brake_pd`'s words: the same law, the
/// brake held throughout.
pub fn pd_as_brake_pd() -> String {
    let text = std::fs::read_to_string(repo("scenes/pd_setpoint.toml")).unwrap();
    let pd = "kind = \"pd\"\nsetpoint = \"1 rad\"\nkp = 60.0\nkd = 8.0\nhold = true\n";
    assert!(text.contains(pd), "scenes/pd_setpoint.toml changed");
    text.replace(
        pd,
        "kind = \"brake_pd\"\nsetpoint = \"1 rad\"\nkp = 60.0\nkd = 8.0\n",
    )
}

/// The fixed columns of a `trace.csv` (`t` through `brake_state`), row by row, as written.
pub fn fixed_columns(trace_csv: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(trace_csv).unwrap();
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let n = header.iter().position(|c| *c == "brake_state").unwrap() + 1;
    assert_eq!(header[0], "t");
    text.lines()
        .map(|l| l.split(',').take(n).collect::<Vec<_>>().join(","))
        .collect()
}

/// The names of the files in `dir` (not in its subfolders), sorted.
pub fn file_names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
