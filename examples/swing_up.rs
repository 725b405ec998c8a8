//! Computes the design C.1 swing-up (iLQR, `underarm_control::swing_up`) and writes it as a
//! trajectory CSV.
//!
//! `cargo run --release --example swing_up -- pendubot|acrobot OUT.csv` (the committed files:
//! `scenes/pendubot/swingup_trajectory.csv`, `scenes/acrobot/swingup_trajectory.csv`).

use std::fmt::Write as _;
use underarm_control::swing_up::{self, Driven, SwingUp, Trajectory};

/// A number with 12 decimals, trailing zeros dropped (`0.25`, `-3.141592654`, `0`).
fn number(v: f64) -> String {
    let s = format!("{v:.12}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The trajectory as CSV: `time,pos1,pos2,vel1,vel2,tau1,tau2`, a row per
/// control period, each number to 12 decimals.
fn csv(t: &Trajectory) -> String {
    let mut out = String::from("time,pos1,pos2,vel1,vel2,tau1,tau2\n");
    for i in 0..t.time.len() {
        let s = &t.states[i];
        let mut row = vec![t.time[i], s.phi, s.psi, s.phi_dot, s.psi_dot];
        row.extend(t.torques[i]);
        let cells: Vec<String> = row.iter().map(|&v| number(v)).collect();
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (driven, path) = match args.as_slice() {
        [which, path] if which == "pendubot" => (Driven::Joint1, path),
        [which, path] if which == "acrobot" => (Driven::Joint2, path),
        _ => {
            eprintln!("usage: swing_up pendubot|acrobot OUT.csv");
            std::process::exit(2);
        }
    };
    let t = match swing_up::swing_up(&SwingUp::design_c1(driven)) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("swing_up: {e}");
            std::process::exit(1);
        }
    };
    if let Err(e) = std::fs::write(path, csv(&t)) {
        eprintln!("swing_up: {path}: {e}");
        std::process::exit(1);
    }
    let last = t.states.last().copied().unwrap_or_default();
    let peak = t
        .torques
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    println!(
        "{path}: {} iterations; final phi - pi {:e}, psi {:e}, rates {:e}, {:e}; peak |tau| {peak:.4} N m",
        t.iterations,
        last.phi - std::f64::consts::PI,
        last.psi,
        last.phi_dot,
        last.psi_dot
    );
}
