//! Free-joint landings on the default plant (issue 24): 26 moves of a free joint 2 across the
//! well `(0, pi)` and its mirror, both ways, near and across the centre `pi/2`, short and long,
//! from one base scene (`scenes/hong/free_grid.toml`: Rapier at its default 4 solver iterations
//! and 1 substep, the default encoders). Each must land within the scene's `tolerance` (1e-4
//! rad) and `rest_rate`, and stay within 1e-3 rad of the target for the 10 s after the stop. The
//! README's table is the one this test measures (it fails, printing the table, where they differ).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::{Override, Scene};

/// `(initial psi, target psi)`, rad.
const MOVES: [(f64, f64); 26] = [
    (0.2, 1.0),
    (0.3, 1.45),
    (0.4, 0.8),
    (0.5, 1.3),
    (0.6, 0.9),
    (1.0, 0.4),
    (0.8, 0.3),
    (1.2, 1.4),
    (1.4, 1.2),
    (1.3, 1.85),
    (1.85, 1.3),
    (0.9, 1.9),
    (1.0, 2.2),
    (2.4, 1.0),
    (2.3, 0.8),
    (0.3, 2.6),
    (2.8, 0.5),
    (1.1, 2.7),
    (2.0, 2.5),
    (2.6, 2.1),
    (2.2, 2.9),
    (2.5, 2.8),
    (-0.5, -1.3),
    (-1.0, -2.0),
    (-1.8, -1.4),
    (-2.6, -0.4),
];

struct Row {
    from: f64,
    to: f64,
    landed: bool,
    error: f64,
    rate: f64,
    hold: f64,
    hold_time: f64,
    time: f64,
}

const GRID: &str = "scenes/hong/free_grid.toml";

/// The grid's base scene moved from `from` to `to`.
fn moved(from: f64, to: f64) -> Scene {
    let mut scene = load(GRID);
    scene
        .apply(&[
            Override::new("initial.psi", from),
            Override::new("controller.target.psi", to),
        ])
        .expect("both are keys");
    scene
}

fn land(from: f64, to: f64) -> Row {
    row(from, to, &moved(from, to))
}

/// One run of `scene`, the move `from` -> `to`.
fn row(from: f64, to: f64, scene: &Scene) -> Row {
    let r = run_scene(scene, GRID);
    Row {
        from,
        to,
        landed: flag(&r, &["landed"]),
        error: number(&r, &["final_error", "psi"]),
        rate: number(&r, &["landing_velocity"]),
        hold: number(&r, &["hold_error"]),
        hold_time: number(&r, &["hold_time"]),
        time: number(&r, &["time_to_target"]),
    }
}

/// The README's table of these moves.
fn table(rows: &[Row]) -> String {
    let mut t = String::from(
        "| move, rad | final error, rad | rate after, rad/s | max drift in 10 s, rad | landed at, s |\n\
         |---|---|---|---|---|\n",
    );
    for r in rows {
        t += &format!(
            "| {:?} -> {:?} | {:.1e} | {:.1e} | {:.1e} | {:.1} |\n",
            r.from, r.to, r.error, r.rate, r.hold, r.time
        );
    }
    t
}

#[test]
fn free_joint_moves_land_and_hold_on_the_default_plant() {
    let half = MOVES.len() / 2;
    let rows: Vec<Row> = std::thread::scope(|s| {
        let first = s.spawn(|| MOVES[..half].iter().map(|&(a, b)| land(a, b)).collect());
        let second: Vec<Row> = MOVES[half..].iter().map(|&(a, b)| land(a, b)).collect();
        let mut rows: Vec<Row> = first.join().unwrap();
        rows.extend(second);
        rows
    });
    let measured = table(&rows);
    println!("{measured}");
    for r in &rows {
        let m = format!("{:?} -> {:?}", r.from, r.to);
        assert!(
            r.landed,
            "{m}: not landed ({:.1e} rad, {:.1e} rad/s)",
            r.error, r.rate
        );
        assert!(r.error.abs() <= 1e-4 && r.rate.abs() <= 9e-5, "{m}");
        assert!(
            r.hold_time >= 10.0,
            "{m}: the run ends {} s after",
            r.hold_time
        );
        assert!(r.hold <= HOLD, "{m}: drifts {:.1e} rad", r.hold);
    }
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    assert!(
        readme.contains(&measured),
        "the README's free-joint grid is not the measured one:\n{measured}"
    );
}

/// Free-joint moves near the centre whose turn back, seen at the boundary after the turn, came
/// too fast to stop: the first six ran out of rounds, overshooting each, and `check` refused the
/// last three (`fast_turn_back`, on that late boundary). Now the next boundary, predicted on the
/// averaged motion, would find joint 2 coming back faster than the cap on the target's nearer
/// image allows, so the period before it is braked to put the turn on that boundary
/// (`Machine::before_turn`), or the turn back starts where joint 2 already comes back. Each lands
/// within `tolerance` and `rest_rate` and holds for 10 s; 2.1 -> 1.66 (0.09 rad from the centre,
/// its `omega1` image 0.017 rad) turns back on 0.09 and lands at 37 s, so the runs last 50 s.
/// The last three reach the first landing stage's end too fast for a plan onto it (0.023-0.028
/// rad/s on -1.70, -1.74): landed in one stage on that stage's 3 s window they kept 1.1e-4-5.1e-4
/// rad/s; the second stage's fresh window lands -1.66 in one pass and the other two in the second
/// round (the first overshoots). 0.2 -> 1.5 (0.07 rad from the centre) turned short four rounds
/// running: its crossing, seen an `omega1` period late, 0.017 rad past the centre, left no
/// landing plan under `alpha_max`, and the trim braked 0.02 rad/s on amplitudes near 1 from a
/// window of a few periods; now it crosses at `omega2` and the first stage plans onto its end in
/// fewer periods than uniform deceleration's (`Machine::cross_at_omega2`, `landing::plan`).
#[test]
fn free_joint_turn_backs_too_fast_to_see_late_are_braked_and_land() {
    const NEAR: [(f64, f64); 13] = [
        (0.2, 1.46),
        (0.2, 1.5),
        (-0.5, -1.34),
        (2.6, 1.70),
        (2.6, 1.74),
        (2.1, 1.66),
        (2.1, 1.70),
        (0.5, 1.5),
        (0.5, 1.4),
        (2.9, 1.74),
        (-2.6, -1.66),
        (-2.6, -1.70),
        (-2.6, -1.74),
    ];
    let land_within = |(from, to): (f64, f64)| {
        let mut scene = moved(from, to);
        scene
            .apply(&[Override::new("duration", 50.0)])
            .expect("a key");
        row(from, to, &scene)
    };
    let rows: Vec<Row> = std::thread::scope(|s| {
        let half = NEAR.len() / 2;
        let first = s.spawn(move || NEAR[..half].iter().map(|&m| land_within(m)).collect());
        let second: Vec<Row> = NEAR[half..].iter().map(|&m| land_within(m)).collect();
        let mut rows: Vec<Row> = first.join().unwrap();
        rows.extend(second);
        rows
    });
    println!("{}", table(&rows));
    for r in &rows {
        let m = format!("{:?} -> {:?}", r.from, r.to);
        assert!(r.landed, "{m}: not landed ({:.1e} rad)", r.error);
        assert!(r.error.abs() <= 1e-4 && r.rate.abs() <= 9e-5, "{m}");
        assert!(
            r.hold_time >= 10.0 && r.hold <= HOLD,
            "{m}: drifts {:.1e} rad",
            r.hold
        );
    }
}

/// Free-joint moves near the centre that `check` refuses (`slow_turn_back`,
/// `out_of_reach::turn_back`): the turn back that lets `0.9 alpha_max` stop joint 2 on the
/// target's image nearer the centre (eq. 33, 34) is so small an amplitude (0.03-0.05) that the
/// averaged motion under it, from the turn, crosses the centre after the run's 45 s. Run with the
/// refusal lifted, none of them had crossed back by the end; 2.1 -> 1.66 (predicted 37 s) is
/// accepted and lands (above). The refusal is located at the target's line.
#[test]
fn free_joint_targets_whose_turn_back_crosses_after_the_run_are_refused() {
    for (from, to) in [(-0.5, -1.46), (-0.5, -1.5), (2.6, 1.66), (2.9, 1.66)] {
        let Err(e) = underarm::experiment::Experiment::new(&moved(from, to)) else {
            panic!("{from} -> {to}: not refused");
        };
        println!("{from} -> {to}: {e}");
        assert_eq!(e.code(), "slow_turn_back", "{from} -> {to}: {e}");
        assert!(e.to_string().contains(&format!("{GRID}:31:")), "{e}");
    }
}
