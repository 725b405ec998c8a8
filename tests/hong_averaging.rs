//! Hong Figs. 2-4: the averaged system beside the full one (analytic plant: this is about the
//! model, not the engine).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;

#[test]
fn averaging_holds_at_4pi_fig2() {
    let r = run("scenes/hong/averaging_4pi.toml");
    let dev = number(&r, &["averaging_deviation"]);
    println!("alpha 0.5, omega 4 pi: once-per-period deviation {dev:.5} rad over 20 s");
    // The first-order change of variables leaves O((alpha (1 + d) / omega)^2) = 6.3e-3 rad
    // (alpha = 0.5, d = 1, omega = 4 pi); measured 3.4e-3.
    let (alpha, d, omega) = (0.5, 1.0, 4.0 * std::f64::consts::PI);
    assert!(dev < (alpha * (1.0 + d) / omega).powi(2), "{dev}");
    assert!(flag(&r, &["averaged_model_holds"]));
    // the phase portraits' data is in the trace
    for c in ["y1", "y2", "avg_psi", "boundary"] {
        assert!(r.trace.channel(c).is_some(), "{c}");
    }
    let periods = number(&r, &["periods"]);
    assert!(
        (periods - 40.0).abs() <= 1.0,
        "{periods} periods of 0.5 s in 20 s"
    );
}

#[test]
fn averaging_fails_at_2_rad_s_fig4() {
    let r = run("scenes/hong/averaging_2rad.toml");
    let dev = number(&r, &["averaging_deviation"]);
    println!(
        "alpha 1, omega 2 rad/s: deviation {dev:.3} rad; {}",
        text(&r, &["verdict"])
    );
    assert!(dev > 0.3, "{dev}");
    assert!(!flag(&r, &["averaged_model_holds"]));
    let verdict = text(&r, &["verdict"]);
    assert!(
        verdict.contains("fails") && verdict.contains("K0 d alpha"),
        "{verdict}"
    );
}

/// Fig. 9: with slip-ring friction the centre becomes a focus. Coulomb friction averaged over
/// the ripple (not Hong's constant `f_c`) keeps the averaged motion on the arm's.
#[test]
fn passive_averaging_spirals_into_the_focus_fig9() {
    let r = run("scenes/hong/averaging_passive.toml");
    let dev = number(&r, &["averaging_deviation"]);
    println!("passive, alpha 1, omega 10 pi: deviation {dev:.4} rad over 20 s");
    // The transform's O((alpha (1 + d) / omega)^2) = 4.1e-3 rad (alpha = 1, d = 1, omega = 10 pi)
    // plus the friction averaged to first order: its O(1/omega) error on the slow rate,
    // `f_c / omega` with `f_c = 0.05 rad/s^2` (`f_v |y2|` is no larger), summed over the 20 s:
    // 0.032 rad. Measured 0.0123.
    let (alpha, d, omega, f_c, span) = (1.0, 1.0, 10.0 * std::f64::consts::PI, 0.05, 20.0);
    let bound = (alpha * (1.0 + d) / omega).powi(2) + f_c * span / omega;
    assert!(dev < bound, "{dev} against {bound}");
    let (y1, y2) = (
        r.trace.channel("y1").unwrap(),
        r.trace.channel("y2").unwrap(),
    );
    let from_focus = |k: usize| (y1[k] - std::f64::consts::FRAC_PI_2).hypot(y2[k]);
    let n = y1.len();
    assert!(
        from_focus(n - 1) < 0.6 * from_focus(0),
        "{} -> {}",
        from_focus(0),
        from_focus(n - 1)
    );
}
