//! `feedback = "per_period"` on a free joint over the 32 corners of
//! `scenes/hong/model_error_grid_free.toml` (0.5 rad -> pi/4; link-2 inertia, mass and COM each
//! 20 % off and joint 1's viscous and Coulomb friction each 50 % off, in the plant only): the
//! worst `psi` error of each corner over the stop and the 10 s after it, as a plot.
//!
//! `cargo run --release --example hong_model_error_grid_free [-- OUT]` writes into `OUT`
//! (default `out/hong-model-error-grid-free`, which must not exist yet):
//! `model_error_grid_free.png`/`.svg`. `tests/hong_model_error_free.rs` prints the table.

use std::path::{Path, PathBuf};
use underarm::plot::{self, CornerErrors};
use underarm::progress::Silent;
use underarm::scene::Scene;
use underarm::sweep::{self, Row, Status};

const SCENE: &str = "scenes/hong/model_error_grid_free.toml";

/// The band for a wrong model: within 1e-3 rad at the stop and for the 10 s after it.
const BAND: f64 = 1e-3;

/// How long a landing is held to the band after the stop, s.
const HOLD: f64 = 10.0;

/// The worst `|psi error|` over the stop and the 10 s after it (`hold_error`; the final error
/// where the vibration never stopped), and whether the corner holds the band for the 10 s.
fn outcome(row: &Row) -> (f64, bool) {
    if !matches!(row.status, Status::Ok) {
        return (f64::NAN, false);
    }
    let value = |key: &str| row.value(key).unwrap_or(f64::NAN);
    let e = value("final_error.psi").abs();
    let hold = value("hold_error");
    let worst = if hold.is_nan() { e } else { hold.max(e) };
    let held = value("hold_time") >= HOLD - 1e-9;
    (worst, held && worst <= BAND)
}

fn run(out: &Path) -> Result<(), String> {
    if out.exists() {
        return Err(format!("{} exists: give a new folder", out.display()));
    }
    let scene = Scene::load(Path::new(SCENE)).map_err(|e| e.to_string())?;
    let scenes = sweep::scenes_of(&scene).map_err(|e| e.to_string())?;
    let rows = sweep::run_scenes(scenes, &Silent).rows;
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let points: Vec<(f64, bool)> = rows.iter().map(outcome).collect();
    let holding = points.iter().filter(|p| p.1).count();
    let figure = CornerErrors {
        title: "Free joint against a wrong plant: worst |psi error| over the stop and 10 s".into(),
        x_label: "corner of model_error_grid_free.toml".into(),
        series: vec![("per_period".into(), points)],
        band: BAND,
        hollow: format!("not held within the band for {HOLD:.0} s"),
    };
    plot::write(&figure, out, "model_error_grid_free").map_err(|e| e.to_string())?;
    println!(
        "{holding} of {} hold; written: model_error_grid_free.png, model_error_grid_free.svg in {}",
        rows.len(),
        out.display()
    );
    Ok(())
}

fn main() {
    let out = std::env::args_os().nth(1).map_or_else(
        || PathBuf::from("out/hong-model-error-grid-free"),
        PathBuf::from,
    );
    if let Err(e) = run(&out) {
        eprintln!("hong_model_error_grid_free: {e}");
        std::process::exit(1);
    }
}
