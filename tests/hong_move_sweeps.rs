//! Issue 24, item 3, over grids of moves rather than lists: every move of six sweeps either lands
//! or is refused up front by the plan with its reason. The passive joint:
//! Pattern #2 on Fig. 11's arm and friction (`passive_20_30.toml`, eq. 40, 40 s runs), up over
//! the centre (`passive_over_centre_up.toml`: starts 0.10-1.45 rad to targets 1.65-2.90) and down
//! over it (`passive_over_centre_down.toml`: starts 1.70-3.00 to targets 0.25-1.50), 100 moves
//! each. The free joint: the moves near the centre of docs/hong.md's "Free moves near the centre"
//! (`free_near_centre_*.toml`, `free_grid.toml`'s arm, Rapier at its default solver settings, 50 s
//! runs), targets at 0.04 rad steps, 48 moves. A move lands where the report's `landed` holds
//! (within the scene's `tolerance`; a passive joint at rest by the README's Definitions, a free
//! one under `rest_rate`) and a free joint stays within 1e-3 rad of the target over the 10 s after
//! the stop (as `tests/hong_free_grid.rs` holds it); it is refused where the plan's refusal has a
//! code and is located at the scene's target. Prints every move's row.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::HOLD;
use std::path::Path;
use underarm::progress::Silent;
use underarm::scene::Scene;
use underarm::scene::controller::HongVibrationSpec;
use underarm::sweep::{self, Row, Status};

/// The sweeps, and whether their joint 2 is free (held to the 10 s hold after the stop).
const SWEEPS: [(&str, bool); 6] = [
    ("scenes/hong/passive_over_centre_up.toml", false),
    ("scenes/hong/passive_over_centre_down.toml", false),
    ("scenes/hong/free_near_centre_low.toml", true),
    ("scenes/hong/free_near_centre_high.toml", true),
    ("scenes/hong/free_near_centre_low_mirror.toml", true),
    ("scenes/hong/free_near_centre_high_mirror.toml", true),
];

/// How long a free joint's landing is watched after the stop, s.
const HOLD_TIME: f64 = 10.0;

/// How one move ended.
#[derive(Debug, PartialEq)]
enum Outcome {
    Lands,
    Refused(String),
    Neither,
}

/// One move's outcome and the row's cells after the move's.
fn outcome(row: &Row, free: bool, tolerance: f64, path: &str) -> (Outcome, String) {
    let value = |key: &str| row.value(key).unwrap_or(f64::NAN);
    match &row.status {
        Status::Refused(why) => {
            let located = why.reason.starts_with(&format!("{path}:"))
                && why
                    .reason
                    .contains("`controller.target.psi`: plan refused: ");
            let reason = why.reason.split("plan refused: ").last().unwrap_or("");
            let got = if located && !why.code.is_empty() {
                Outcome::Refused(why.code.clone())
            } else {
                Outcome::Neither
            };
            (got, format!("| | | | {reason} |"))
        }
        Status::Diverged(why) => (Outcome::Neither, format!("| | | | {} |", why.reason)),
        Status::Ok => {
            let (e, rate) = (value("final_error.psi"), value("landing_velocity"));
            let (drift, watched) = (value("hold_error"), value("hold_time"));
            let lands = value("landed") == 1.0
                && e.abs() <= tolerance
                && (!free || (watched >= HOLD_TIME - 1e-9 && drift <= HOLD));
            let got = if lands {
                Outcome::Lands
            } else {
                Outcome::Neither
            };
            (
                got,
                format!(
                    "| {e:.2e} | {rate:.1e} | {drift:.1e} | {} rounds, {:.1} s |",
                    value("rounds"),
                    value("time_to_target")
                ),
            )
        }
    }
}

#[test]
fn every_swept_move_lands_or_is_refused() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut neither = Vec::new();
    println!(
        "| scene | move, rad | outcome | final error, rad | rate after, rad/s | drift in 10 s, rad | rounds, landed at, or reason |"
    );
    println!("|---|---|---|---|---|---|---|");
    let mut counts = Vec::new();
    for (path, free) in SWEEPS {
        let scene = Scene::load(Path::new(path)).unwrap();
        let tolerance = scene
            .controller
            .settings::<HongVibrationSpec>()
            .unwrap()
            .tolerance;
        let rows = pool.install(|| sweep::run_scenes(sweep::scenes_of(&scene).unwrap(), &Silent));
        let (mut lands, mut refused) = (0, 0);
        for row in &rows.rows {
            let (from, to) = (
                row.value("initial.psi").unwrap(),
                row.value("controller.target.psi").unwrap(),
            );
            let (got, cells) = outcome(row, free, tolerance, path);
            let shown = match &got {
                Outcome::Lands => "lands".to_string(),
                Outcome::Refused(code) => format!("refused, `{code}`"),
                Outcome::Neither => "NEITHER".to_string(),
            };
            let name = path.rsplit('/').next().unwrap();
            println!("| {name} | {from:.2} -> {to:.2} | {shown} {cells}");
            match got {
                Outcome::Lands => lands += 1,
                Outcome::Refused(_) => refused += 1,
                Outcome::Neither => neither.push(format!("{name}: {from:.2} -> {to:.2}")),
            }
        }
        counts.push(format!(
            "{path}: {} moves, {lands} land, {refused} refused",
            rows.rows.len()
        ));
    }
    for c in &counts {
        println!("{c}");
    }
    assert!(
        neither.is_empty(),
        "moves that neither land nor are refused: {neither:?}"
    );
}
