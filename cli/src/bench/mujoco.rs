//! MuJoCo's side of the bench: the scripts under `scripts/` run by a Python that has `mujoco`.

use std::path::Path;

/// The script that runs MuJoCo on an arm of a scene's values (`scripts/mujoco_arm.py`).
pub(super) const ARM: &str = include_str!("../../../scripts/mujoco_arm.py");

/// The Python with MuJoCo: `UNDERARM_MUJOCO_PYTHON`, else `target/mujoco-venv` (made by
/// `scripts/mujoco-venv`), else `python3`.
fn python() -> String {
    if let Ok(p) = std::env::var("UNDERARM_MUJOCO_PYTHON") {
        return p;
    }
    let venv = Path::new("target/mujoco-venv/bin/python");
    if venv.exists() {
        return venv.display().to_string();
    }
    "python3".into()
}

/// Runs the script `source` (named `name` in messages) with `args`, and `input` (unless null)
/// in a JSON file named by its first argument, and reads the one JSON object it prints; the
/// error says how to get MuJoCo where the Python has none.
pub(super) fn run(
    name: &str,
    source: &str,
    args: &[String],
    input: &serde_json::Value,
) -> Result<serde_json::Value, String> {
    let python = python();
    let base = std::env::temp_dir().join(format!("underarm-{name}-{}", std::process::id()));
    let (script, data) = (base.with_extension("py"), base.with_extension("json"));
    std::fs::write(&script, source).map_err(|e| e.to_string())?;
    let mut command = std::process::Command::new(&python);
    command.arg(&script);
    if !input.is_null() {
        std::fs::write(&data, input.to_string()).map_err(|e| e.to_string())?;
        command.arg(&data);
    }
    let output = command.args(args).output();
    let _ = std::fs::remove_file(&script);
    let _ = std::fs::remove_file(&data);
    let absent = format!(
        "`{python}` has no `mujoco` (run scripts/mujoco-venv, or set UNDERARM_MUJOCO_PYTHON)"
    );
    let output = output.map_err(|e| format!("{absent}: {e}"))?;
    if !output.status.success() {
        let stderr = String::from_utf8_lossy(&output.stderr);
        return Err(if stderr.contains("No module named") {
            absent
        } else {
            format!("{python} failed on {name}: {}", stderr.trim())
        });
    }
    serde_json::from_slice(&output.stdout).map_err(|e| format!("unreadable output of {name}: {e}"))
}

/// `rest` (an object) with the arm's keys of `scripts/mujoco_arm.py` added: `arm`'s values
/// and the motor's `torque_limit`.
pub(super) fn arm(
    arm: &underarm_control::ArmParams,
    torque_limit: f64,
    rest: serde_json::Value,
) -> serde_json::Value {
    let link = |l: &underarm_control::Link| serde_json::json!({"length": l.length, "mass": l.mass, "com": l.com, "inertia": l.inertia});
    let (j1, j2) = (&arm.joint1, &arm.joint2);
    let mut v = serde_json::json!({
        "link1": link(&arm.link1),
        "link2": link(&arm.link2),
        "rotor_inertia": arm.rotor_inertia,
        "friction": [[j1.viscous, j1.coulomb], [j2.viscous, j2.coulomb]],
        "gravity": arm.gravity.g,
        "down": arm.gravity.down,
        "torque_limit": torque_limit,
    });
    if let (Some(v), serde_json::Value::Object(rest)) = (v.as_object_mut(), rest) {
        v.extend(rest);
    }
    v
}

/// The number array `v[key]`.
pub(super) fn numbers(v: &serde_json::Value, key: &str) -> Result<Vec<f64>, String> {
    v[key]
        .as_array()
        .and_then(|a| a.iter().map(|x| x.as_f64()).collect())
        .ok_or_else(|| format!("no `{key}` in MuJoCo's output"))
}

/// The number `v[key]`.
pub(super) fn number(v: &serde_json::Value, key: &str) -> Result<f64, String> {
    v[key]
        .as_f64()
        .ok_or_else(|| format!("no `{key}` in MuJoCo's output"))
}
