//! Hong's open loop against `feedback = "per_period"` over the 32 corners of
//! `scenes/hong/model_error_grid.toml` (Fig. 11's passive move; link-2 inertia, mass and COM each
//! 20 % off and the slip ring's viscous and Coulomb friction each 50 % off, in the plant only):
//! the final `psi` error of each corner, open and closed, as a Markdown table and a plot.
//!
//! `cargo run --release --example hong_model_error_grid [-- OUT]` writes into `OUT` (default
//! `out/hong-model-error-grid`, which must not exist yet): `model_error_grid.md` and
//! `model_error_grid.png`/`.svg`.

use std::path::{Path, PathBuf};
use underarm::plot::{self, CornerErrors};
use underarm::progress::Silent;
use underarm::scene::{Override, Scene};
use underarm::sweep::{self, Row, Status};

const SCENE: &str = "scenes/hong/model_error_grid.toml";

/// The band for a wrong model: at rest within 1e-3 rad of the target.
const BAND: f64 = 1e-3;

/// Joint 2's rate under which it is at rest at the end of the run, rad/s, as
/// `tests/hong_model_error.rs` reads it (the summary's `at_rest` asks for the controller's
/// `tolerance` about the target, 1e-4 rad, not the band).
const REST_RATE: f64 = 1e-4;

/// What the sweep's row says of a corner: `|final_error.psi|` and whether joint 2 came to rest.
fn outcome(row: &Row) -> (f64, bool) {
    match row.status {
        Status::Ok => (
            row.value("final_error.psi").unwrap_or(f64::NAN).abs(),
            row.value("final_state.psi_dot").unwrap_or(f64::NAN).abs() < REST_RATE,
        ),
        _ => (f64::NAN, false),
    }
}

fn load() -> Result<Scene, String> {
    Scene::load(Path::new(SCENE)).map_err(|e| e.to_string())
}

fn corners(feedback: &str) -> Result<Vec<Row>, String> {
    let mut scene = load()?;
    scene
        .apply(&[Override::text("controller.feedback", feedback)])
        .map_err(|e| e.to_string())?;
    let scenes = sweep::scenes_of(&scene).map_err(|e| e.to_string())?;
    Ok(sweep::run_scenes(scenes, &Silent).rows)
}

/// The swept keys with their values in the scene's arm (Hong's, which the controller keeps).
fn nominal(scene: &Scene) -> [(&'static str, f64); 5] {
    let (link2, joint2) = (scene.arm.link2, scene.arm.joint2);
    [
        ("arm.link2.inertia", link2.inertia),
        ("arm.link2.mass", link2.mass),
        ("arm.link2.com", link2.com),
        ("arm.joint2.viscous", joint2.viscous),
        ("arm.joint2.coulomb", joint2.coulomb),
    ]
}

/// The corner's plant values, in percent off the controller's model.
fn corner(row: &Row, nominal: &[(&str, f64)]) -> String {
    nominal
        .iter()
        .map(|(k, v0)| {
            let v = row
                .point
                .iter()
                .find(|(p, _)| p == k)
                .and_then(|(_, v)| v.as_f64())
                .unwrap_or(f64::NAN);
            format!("{:+.0}", 100.0 * (v / v0 - 1.0))
        })
        .collect::<Vec<_>>()
        .join(" | ")
}

/// `|error| | at rest`, with a tick where the corner is at rest within the band.
fn cell((e, rest): (f64, bool)) -> String {
    let tick = if rest && e <= BAND { " ✓" } else { "" };
    format!("{e:.1e} | {}{tick}", if rest { "yes" } else { "no" })
}

fn run(out: &Path) -> Result<(), String> {
    if out.exists() {
        return Err(format!("{} exists: give a new folder", out.display()));
    }
    let nominal = nominal(&load()?);
    let open = corners("none")?;
    let closed = corners("per_period")?;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut md = String::from(
        "| corner | I2 % | m2 % | c2 % | b_v % | b_C % | open: abs(error) rad | at rest | closed: abs(error) rad | at rest |\n\
         |---|---|---|---|---|---|---|---|---|---|\n",
    );
    let mut within = [0, 0];
    for (o, c) in open.iter().zip(&closed) {
        let (oo, co) = (outcome(o), outcome(c));
        for (n, (e, rest)) in within.iter_mut().zip([oo, co]) {
            *n += usize::from(rest && e <= BAND);
        }
        md += &format!(
            "| {} | {} | {} | {} |\n",
            o.run,
            corner(o, &nominal),
            cell(oo),
            cell(co)
        );
    }
    md += &format!(
        "\nAt rest within {BAND:.0e} rad (✓): open loop {} of {}, per_period {} of {}.\n",
        within[0],
        open.len(),
        within[1],
        closed.len()
    );
    let md_path = out.join("model_error_grid.md");
    std::fs::write(&md_path, &md).map_err(|e| format!("{}: {e}", md_path.display()))?;
    let figure = CornerErrors {
        title: "Fig. 11 against a wrong plant: final |psi error| per corner".into(),
        x_label: "corner of model_error_grid.toml".into(),
        series: vec![
            ("open loop".into(), open.iter().map(outcome).collect()),
            ("per_period".into(), closed.iter().map(outcome).collect()),
        ],
        band: BAND,
        hollow: "not at rest".into(),
    };
    plot::write(&figure, out, "model_error_grid").map_err(|e| e.to_string())?;
    print!("{md}");
    println!(
        "written: {}, model_error_grid.png, model_error_grid.svg",
        md_path.display()
    );
    Ok(())
}

fn main() {
    let out = std::env::args_os()
        .nth(1)
        .map_or_else(|| PathBuf::from("out/hong-model-error-grid"), PathBuf::from);
    if let Err(e) = run(&out) {
        eprintln!("hong_model_error_grid: {e}");
        std::process::exit(1);
    }
}
