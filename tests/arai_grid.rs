//! Arai & Tachi, accuracy text: PTP from (0, 0) to 42 targets, `phi_end` 0..pi/2 and `psi_end`
//! pi/12..pi/2 in steps of pi/12. The paper's hardware: psi error under 1.3e-3 rad.

mod arai_support;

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
    // Every target is reached by joint 1 too (its stiction band, see arai_ptp.rs).
    assert!(r.aggregate("final_error.phi").expect("phi errors").abs_max < 2e-3);
}
