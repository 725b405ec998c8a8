//! Arai & Tachi, accuracy text: PTP from (0, 0) to 42 targets, `phi_end` 0..pi/2 and `psi_end`
//! pi/12..pi/2 in steps of pi/12. The paper's hardware: psi error under 1.3e-3 rad.

mod arai_support;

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
fn min_time_arrives_everywhere_with_plans_near_each_limit() {
    let r = arai_support::sweep("grid_min_time.toml", 2);
    assert_eq!(r.rows.len(), 42);
    let scene = arai_support::scene("grid_min_time.toml");
    let model = scene.arm.model();
    let mut worst: f64 = 0.0;
    for row in &r.rows {
        let get = |k: &str| {
            row.point
                .iter()
                .chain(&row.values)
                .find(|(c, _)| c == k)
                .map(|(_, v)| *v)
        };
        let (phi, psi) = (
            get("controller.target.phi").expect("phi"),
            get("controller.target.psi").expect("psi"),
        );
        let request = PtpRequest {
            phi0: 0.0,
            psi0: 0.0,
            phi_end: phi,
            psi_end: psi,
            tau_max: 12.0,
            dt: scene.control_period,
            torque_limit: Some(scene.torque_limit),
            holding_torque: Some(12.0),
        };
        // The planner's own limit: continuous time, no headroom.
        let limit = min_time::limit(&model, &request, 19.3).expect("a limit");
        let arrival = get("arrival").unwrap_or_else(|| panic!("({phi}, {psi}) never arrives"));
        // The plan keeps 3 % of the bound for feedback and rounds each phase to whole periods.
        let plan = get("positioning_time").expect("a plan");
        assert!(
            plan <= 1.15 * limit,
            "({phi:.4}, {psi:.4}): plan {plan} s, limit {limit:.4} s"
        );
        worst = worst.max(arrival / limit);
        assert_eq!(get("brake_slipped"), Some(0.0));
    }
    // Arrival, measured on the arm, against each limit: short moves of joint 2 spend longer
    // settling than planning (see the README).
    println!("grid, min_time: worst arrival / limit {worst:.3}");
}
