//! Issue 11's comparison for Fig. 8's move: the published scheme and the minimum-time plan in
//! one figure (torque, both joints, the brake), drawn as `target/tmp/figures/
//! arai_fig8_min_time.png` (docs/arai.md's), and each run's arrival, measured on the arm within
//! one count, against the minimum-time limits.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::{number, run, scene};
use std::path::Path;
use underarm::plot::{self, Comparison};
use underarm::scene::controller::AraiPtpSpec;

#[test]
fn the_published_scheme_and_the_minimum_time_run_in_one_figure() {
    let mut paper = scene("ptp.toml");
    paper.timing.duration = 1.1;
    let published = run(&paper);
    let mut fast = scene("ptp_min_time.toml");
    fast.timing.duration = 1.1;
    let minimum = run(&fast);
    for (what, r) in [("published", &published), ("min_time", &minimum)] {
        let arrival = r.arrival.unwrap_or_else(|| panic!("{what}: never arrives"));
        println!(
            "{what}: plan {:.3} s, arrival {arrival:.3} s, peak |tau| {:.2} N m",
            number(&r.report, "positioning_time"),
            r.peak_torque
        );
        assert!(r.first_slip.is_none(), "{what}: the brake slipped");
    }
    // Issue 11's limits: 0.625 s at the published run's own peak (21.8 N m), 0.675 s at 19.3.
    let b = minimum.arrival.unwrap();
    assert!(b <= 1.10 * 0.675, "min_time: {b} s");
    let mut at_peak = fast.clone();
    let spec = at_peak
        .controller
        .settings_mut::<AraiPtpSpec>()
        .expect("an arai_ptp scene");
    spec.torque_bound = Some(21.8);
    let c = run(&at_peak).arrival.expect("arrives at 21.8 N m");
    println!("min_time at 21.8 N m: arrival {c:.3} s");
    assert!(c <= 1.10 * 0.625, "min_time at 21.8 N m: {c} s");

    let figure = Comparison::new(
        "Fig. 8's move (0, 0) -> (pi/2, pi/3): the published scheme and the minimum-time plan",
        &[
            ("(a) published scheme, tau_max = 12 N m", &published),
            ("(b) plan = \"min_time\", torque_bound = 19.3 N m", &minimum),
        ],
    );
    let problems = plot::lint(&figure);
    assert!(problems.is_empty(), "{problems:?}");
    let out = Path::new(env!("CARGO_TARGET_TMPDIR")).join("figures");
    std::fs::create_dir_all(&out).expect("the figures folder");
    // Plots are written as new files: last run's go first.
    for ext in ["png", "svg"] {
        let _ = std::fs::remove_file(out.join(format!("arai_fig8_min_time.{ext}")));
    }
    let files = plot::write(&figure, &out, "arai_fig8_min_time").expect("written");
    assert!(files.iter().all(|f| f.exists()), "{files:?}");
}
