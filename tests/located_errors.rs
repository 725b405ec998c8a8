//! Errors say where and stay short (issue 25): a table's entries and a sweep point's values are
//! placed at their lines, a value is echoed clipped, and a scene's name is one plain folder name.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod cli_support;
use cli_support::{scratch, underarm};

/// `underarm check` of `text` (as `s.toml`, with `files` beside it): exit 2 and its stderr.
fn check_error(name: &str, text: &str, files: &[(&str, &str)]) -> String {
    let dir = scratch(name);
    std::fs::write(dir.join("s.toml"), text).unwrap();
    for (f, content) in files {
        std::fs::write(dir.join(f), content).unwrap();
    }
    let out = underarm(&["check", "s.toml"], &dir);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(out.status.code(), Some(2));
    String::from_utf8(out.stderr).unwrap()
}

const OPEN_LOOP: &str = "name = \"t\"\nduration = 1.0\n[controller]\nkind = \"open_loop\"\n";

#[test]
fn a_table_s_entries_are_placed_at_their_lines() {
    let err = check_error(
        "located-table",
        &format!(
            "{OPEN_LOOP}torque = {{ kind = \"table\",\n  t = [0.0,\n  0.5,\n  0.2],\n  tau = [0.0, 1.0, 0.0] }}\n"
        ),
        &[],
    );
    assert!(
        err.contains("s.toml:8: `controller.torque.t[2]`: expected increasing times"),
        "{err}"
    );
    let err = check_error(
        "located-schedule",
        &format!(
            "{OPEN_LOOP}torque = {{ kind = \"sine\", amplitude = 0.0, frequency_hz = 1.0 }}\nbrake_schedule = [\n  \
             {{ t = 0.1, command = \"release\" }},\n  {{ t = -1.0, command = \"engage\" }},\n]\n\
             [brake]\n"
        ),
        &[],
    );
    assert!(
        err.contains("s.toml:8: `controller.brake_schedule[1].t`"),
        "{err}"
    );
}

#[test]
fn a_sweep_point_s_error_is_placed_at_its_grid_entry() {
    // Reproducer 09b: the error cited line 7 (`kd = 8.0`), not where -1 came from.
    let text = "name = \"x\"\nduration = 1.0\n[controller]\nkind = \"pd\"\nsetpoint = 1.0\n\
                kp = 60.0\nkd = 8.0\n[sweep]\ngrid = { \"controller.kd\" = [8.0, -1.0] }\n";
    let err = check_error("located-point", text, &[]);
    assert!(err.contains("s.toml:9: `controller.kd`"), "{err}");
    assert!(err.contains("controller.kd = -1"), "{err}");
}

#[test]
fn an_error_echoes_a_huge_value_clipped() {
    // Reproducer 09a: a 64 MiB line came back whole; here 1 MiB.
    let mut csv = "t,tau\n0,0\n1,1\n#".to_string();
    csv.push_str(&"x".repeat(1 << 20));
    csv.push('\n');
    let err = check_error(
        "located-huge",
        &format!("{OPEN_LOOP}torque = {{ kind = \"table\", file = \"big.csv\" }}\n"),
        &[("big.csv", &csv)],
    );
    assert!(err.len() < 1000, "{} bytes", err.len());
    assert!(
        err.contains("big.csv:4: expected two numbers `t,tau`, got `#xxx"),
        "{err}"
    );
    assert!(
        err.contains(&format!("({} bytes in all)", (1 << 20) + 1)),
        "{err}"
    );
}

#[test]
fn a_scene_name_is_one_plain_folder_name() {
    // Reproducer 02: a scene named `.underarm` made out/.underarm, which then marked all of
    // out/ as replaceable. Hidden names, control characters and names too long for a folder
    // are refused too (and none is echoed whole).
    let long = "n".repeat(256);
    for name in [".underarm", ".x.lock", "a\\u0007b", &long, "a/b", "..", ""] {
        let text = format!(
            "name = \"{name}\"\nduration = 1.0\n[controller]\nkind = \"pd\"\nsetpoint = 1.0\nkp = 1.0\nkd = 1.0\n"
        );
        let err = check_error("located-name", &text, &[]);
        assert!(
            err.contains("s.toml:1: `name`: expected a plain name"),
            "{name}: {err}"
        );
        assert!(err.len() < 700, "{name}: {err}");
    }
}
