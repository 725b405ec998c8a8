//! Hong Table I: one start/target pair in each of the 16 cells (analytic plant: this is about
//! the pattern logic), each landed at rest: the arm stays within 1e-3 rad of the target for the
//! 10 s after the vibration stops.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;

#[test]
fn every_cell_lands_with_the_tables_pattern() {
    let names = [
        ["#1", "#2", "#3", "#4"],
        ["#2'", "#1'", "#4'", "#3'"],
        ["#3", "#4", "#1", "#2"],
        ["#4'", "#3'", "#2'", "#1'"],
    ];
    let mut worst: f64 = 0.0;
    for (row, names) in names.iter().enumerate() {
        for (col, name) in names.iter().enumerate() {
            let path = format!("scenes/hong/table1/q{}_from_q{}.toml", row + 1, col + 1);
            let r = run(&path);
            assert_eq!(&text(&r, &["pattern"]), name, "{path}");
            assert!(flag(&r, &["landed"]), "{path} did not land");
            let e = number(&r, &["final_error", "psi"]);
            let hold = number(&r, &["hold_error"]);
            println!(
                "{path} {name}: psi error {e:.2e} rad, rate {:.2e} rad/s, hold {hold:.2e} rad \
                 (stop state: {:.2e}), rounds {}",
                number(&r, &["landing_velocity"]),
                free_hold_bound(&r),
                number(&r, &["rounds"])
            );
            assert!(e.abs() <= 1e-4, "{path}: {e}");
            assert!(number(&r, &["hold_time"]) >= 10.0, "{path}");
            assert!(hold <= 1e-3, "{path}: {hold}");
            let bound = free_hold_bound(&r);
            assert!(
                hold <= bound,
                "{path}: {hold} rad off, the stop says {bound}"
            );
            let (on_trace, after) = held_on_trace(&r, number(&r, &["landing_angle"]), 10.0);
            assert!(
                after >= 10.0 && on_trace <= 1e-3,
                "{path}: {on_trace} on the trace"
            );
            worst = worst.max(hold);
        }
    }
    println!("worst hold {worst:.2e} rad");
}
