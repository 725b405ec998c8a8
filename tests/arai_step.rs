//! Arai & Tachi Fig. 6: the step of joint 2 from 0 to 0.5 rad at a triple pole of -34.2, with
//! the paper's encoders, the harmonic drive's compliance and the torque limit lifted. Oscillation
//! is measured as the peak-to-peak of the true psi over 1 s windows at the end of the run, in
//! counts of the 24 000 P/R encoder: sustained means over one count in each of the last two
//! windows (1.5 counts: the quantizer alone moves the loop by one); settled means under half a
//! count (the joint rests between two encoder edges).

mod arai_support;

use arai_support::{PSI_COUNT, number, on, run, scene};
use underarm::scene::{ControllerSpec, Engine, Scene};

fn counts(scene: &Scene) -> (f64, f64) {
    let r = run(scene);
    (
        number(&r.report, "psi_peak_to_peak_prior") / PSI_COUNT,
        number(&r.report, "psi_peak_to_peak_tail") / PSI_COUNT,
    )
}

#[test]
fn law_5_oscillates_and_law_8_settles_with_a_compliant_gear() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let (prior, tail) = counts(&on(scene("step_law5.toml"), engine));
        println!("{engine:?} A(5): {prior:.2} then {tail:.2} counts");
        assert!(
            prior >= 1.5 && tail >= 1.5,
            "{engine:?}: A(5) {prior} then {tail} counts"
        );
        let (prior, tail) = counts(&on(scene("step_law8.toml"), engine));
        println!("{engine:?} A(8): {prior:.2} then {tail:.2} counts");
        assert!(tail <= 0.5, "{engine:?}: A(8) {prior} then {tail} counts");
    }
}

#[test]
fn without_the_gear_law_5_does_not_oscillate() {
    // SPEC §6: the rigid arm with the same encoders shows torque chatter, no oscillation. The
    // rotor's inertia stays, reflected onto joint 1.
    let mut s = scene("step_law5.toml");
    s.gear = None;
    let (_, tail) = counts(&s);
    assert!(tail <= 0.5, "{tail} counts");
}

#[test]
fn law_8_stays_bounded_at_ten_times_the_position_gain() {
    // The paper: stable at over ten times the gain where A(5) began to oscillate. Here A(8) at
    // Kp x 10 (Kv, Ki kept: a slow real pole near -p/30, about -1.1 rad/s) neither diverges
    // nor grows, but it rings at about two counts, as A(5) does at Kp x 1: the paper's margin
    // is not reproduced (docs/arai.md). What holds is the bound.
    let mut s = scene("step_law8.toml");
    let ControllerSpec::AraiStep(spec) = &mut s.controller else {
        panic!("step_law8.toml is an arai_step scene");
    };
    spec.kp_factor = 10.0;
    let r = run(&s);
    let (prior, tail) = (
        number(&r.report, "psi_peak_to_peak_prior") / PSI_COUNT,
        number(&r.report, "psi_peak_to_peak_tail") / PSI_COUNT,
    );
    println!("A(8) at 10 Kp: {prior:.2} then {tail:.2} counts");
    assert!(
        r.peak_torque.is_finite() && prior <= 5.0 && tail <= 5.0,
        "{prior} then {tail} counts"
    );
}

#[test]
fn the_observer_settles_too() {
    // Arai eq. 13: psi' from the coarse encoder through a low-pass at h2 = 100 rad/s, the rest
    // from phi': the quantization that drives A(5)'s ringing is filtered out.
    for engine in [Engine::Rapier, Engine::Analytic] {
        let mut s = on(scene("step_law5.toml"), engine);
        let ControllerSpec::AraiStep(spec) = &mut s.controller else {
            panic!("step_law5.toml is an arai_step scene");
        };
        spec.law = underarm::scene::controller::LawSpec::Observer;
        spec.h2 = 100.0;
        let (prior, tail) = counts(&s);
        assert!(
            prior <= 1.0 && tail <= 1.0,
            "{engine:?}: observer {prior} then {tail} counts"
        );
    }
}
