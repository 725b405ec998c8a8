//! `underarm bench --quick` as a user runs it without MuJoCo: it measures underarm alone, says
//! how to get MuJoCo, checks that the pendubot swing-up reaches the top, and writes the
//! work-precision table and diagram into the folder it names. (Speed numbers are never
//! asserted: they are measured by the bench, not tested.)

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm_with};

#[test]
fn quick_bench_without_mujoco_writes_the_diagram_and_says_how_to_get_mujoco() {
    let dir = scratch("bench-quick");
    let out = underarm_with(
        &["bench", "--quick", "--out", "bench"],
        &dir,
        &[("UNDERARM_MUJOCO_PYTHON", "underarm-no-such-python")],
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{said}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(said.contains("run scripts/mujoco-venv"), "{said}");
    assert!(!said.contains("NOT at the top"), "{said}");
    assert!(said.contains("the bench's files: bench"), "{said}");
    for file in [
        "work_precision.png",
        "work_precision.svg",
        "work_precision.csv",
        "work_precision_rapier_patch.png",
        "work_precision_rapier_patch.svg",
    ] {
        let len = std::fs::metadata(dir.join("bench").join(file))
            .unwrap()
            .len();
        assert!(len > 1000, "{file}: {len} bytes");
    }
    // One row per underarm setting and case: 16 Rapier and 5 analytic, two cases.
    let csv = std::fs::read_to_string(dir.join("bench/work_precision.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 2 * 21, "{csv}");
    std::fs::remove_dir_all(&dir).unwrap();
}
