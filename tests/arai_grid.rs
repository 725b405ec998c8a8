//! Arai & Tachi, accuracy text: PTP from (0, 0) to 42 targets, `phi_end` 0..pi/2 and `psi_end`
//! pi/12..pi/2 in steps of pi/12. The paper's hardware: psi error under 1.3e-3 rad.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use rayon::prelude::*;
use underarm::scene::Override;
use underarm_control::arai::{PtpRequest, min_time};

#[test]
fn all_42_targets_within_1_3e_3() {
    let r = arai_support::sweep("grid.toml", 2);
    assert_eq!(r.rows.len(), 42);
    let psi = r.aggregate("final_error.psi").expect("psi errors");
    println!(
        "grid: max |psi error| {:.3e} rad, mean |psi error| {:.3e} rad",
        psi.abs_max, psi.abs_mean
    );
    assert!(psi.abs_max < 1.3e-3, "{psi:?}");
    for key in ["brake_slipped", "diverged"] {
        assert_eq!(r.aggregate(key).map(|a| a.max), Some(0.0), "{key}");
    }
    // Every target is reached, both joints within one count with the brake holding.
    assert_eq!(r.aggregate("arrived").map(|a| a.min), Some(1.0));
}

#[test]
fn min_time_arrives_everywhere_within_1_10_x_of_each_limit() {
    // Issues 11 and 24: every target arrives within one count, within 1.10 x of its own limit, at the
    // four corners of the paper's brake lags (release 10-20 ms, engage 20-50 ms), no slip.
    let base = arai_support::scene("grid_min_time.toml");
    let model = base.arm.model();
    let targets: Vec<(f64, f64)> = underarm::sweep::scenes_of(&base)
        .expect("the grid")
        .iter()
        .map(|(s, _)| {
            let spec = s
                .controller
                .settings::<underarm::scene::controller::AraiPtpSpec>()
                .expect("an arai_ptp scene");
            (spec.target.phi.0, spec.target.psi.0)
        })
        .collect();
    assert_eq!(targets.len(), 42);
    // Each limit from the planner's own search, in continuous time, without headroom or
    // rounding to periods (min_time.rs checks it against the reference at Fig. 8's move and
    // that a 4 x finer step moves it by under 0.1 ms).
    let limits: Vec<f64> = targets
        .par_iter()
        .map(|&(phi_end, psi_end)| {
            let request = PtpRequest {
                phi0: 0.0,
                psi0: 0.0,
                phi_end,
                psi_end,
                tau_max: 12.0,
                dt: base.timing.control_period,
                torque_limit: Some(base.actuator.torque_limit),
                holding_torque: Some(12.0),
            };
            min_time::limit(&model, &request, 19.3).expect("a limit")
        })
        .collect();
    for release in [0.010, 0.020] {
        for engage in [0.020, 0.050] {
            let mut scene = base.clone();
            scene
                .apply(&[
                    Override::new("brake.release_lag", release),
                    Override::new("brake.engage_lag", engage),
                ])
                .expect("the lags");
            let r = underarm::sweep::run_scenes(
                underarm::sweep::scenes_of(&scene).expect("the grid"),
                &underarm::progress::Silent,
            );
            let mut ratios = Vec::new();
            for ((row, (phi, psi)), limit) in r.rows.iter().zip(&targets).zip(&limits) {
                let get = |k: &str| row.values.iter().find(|(c, _)| c == k).map(|(_, v)| *v);
                let at = format!("({phi:.4}, {psi:.4}), lags {release} / {engage} s");
                let arrival = get("arrival").unwrap_or_else(|| panic!("{at}: never arrives"));
                let ratio = arrival / limit;
                assert!(
                    ratio <= 1.10,
                    "{at}: arrival {arrival} s, limit {limit:.4} s ({ratio:.3} x)"
                );
                assert_eq!(get("brake_slipped"), Some(0.0), "{at}");
                ratios.push(ratio);
            }
            ratios.sort_by(f64::total_cmp);
            // Measured: worst 1.086-1.095 x, median 1.043-1.045 x (1.092-1.120 x and
            // 1.050-1.062 x before period (i)'s and (iii)'s arcs were held per period by their mean).
            println!(
                "grid, min_time, lags {release} / {engage} s: arrival / limit worst {:.3}, \
                 median {:.3}",
                ratios[41],
                0.5 * (ratios[20] + ratios[21])
            );
        }
    }
}
