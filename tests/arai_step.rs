//! Arai & Tachi Fig. 6: the step of joint 2 from 0 to 0.5 rad at a triple pole of -34.2, with
//! the paper's encoders (joint 1's read on the motor's side of the gear), the harmonic drive's
//! compliance and the torque limit lifted. Oscillation is measured in counts of the 24 000 P/R
//! encoder over the last two 1 s windows of the run, as the peak-to-peak of the true psi about
//! its least-squares line in each window (the ringing: a slow monotone convergence is no
//! oscillation). Oscillates: over 1.5 counts in both windows (the quantizer alone moves the loop
//! by one). Stable: under 1.5 counts in the last window. Settled: under half a count of plain
//! peak-to-peak (the joint rests between two encoder edges). Lost stability: over 100 counts,
//! an oscillation grown out of the quantizer's scale into the (lifted) torque limit.

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod arai_support;

use arai_support::{PSI_COUNT, number, on, run, scene};
use underarm::scene::controller::AraiStepSpec;
use underarm::scene::{Engine, Scene};

/// Ringing in the window before the last and in the last, in counts.
fn ringing(scene: &Scene) -> (f64, f64) {
    let r = run(scene);
    (
        number(&r.report, "psi_ringing_prior") / PSI_COUNT,
        number(&r.report, "psi_ringing_tail") / PSI_COUNT,
    )
}

fn with(mut s: Scene, pole: f64, kp_factor: f64) -> Scene {
    let Some(spec) = s.controller.settings_mut::<AraiStepSpec>() else {
        panic!("{} is an arai_step scene", s.name);
    };
    spec.pole = pole;
    spec.kp_factor = kp_factor;
    s
}

#[test]
fn law_5_loses_stability_and_law_8_settles_at_the_same_gains() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let (prior, tail) = ringing(&on(scene("step_law5.toml"), engine));
        println!("{engine:?} A(5): {prior:.1} then {tail:.1} counts");
        assert!(
            prior > 100.0 && tail > 100.0,
            "{engine:?}: A(5) {prior} then {tail} counts"
        );
        let r = run(&on(scene("step_law8.toml"), engine));
        let tail = number(&r.report, "psi_peak_to_peak_tail") / PSI_COUNT;
        println!("{engine:?} A(8): {tail:.2} counts");
        assert!(tail <= 0.5, "{engine:?}: A(8) {tail} counts");
    }
}

#[test]
fn without_the_gear_law_5_does_not_oscillate() {
    // SPEC §6: the rigid arm with the same encoders shows torque chatter, no oscillation. The
    // rotor's inertia stays, reflected onto joint 1.
    let mut s = scene("step_law5.toml");
    s.gear = None;
    let r = run(&s);
    let tail = number(&r.report, "psi_peak_to_peak_tail") / PSI_COUNT;
    assert!(tail <= 0.5, "{tail} counts");
}

/// The poles that bracket the onset of A(5)'s oscillation: the linear loop (rotor, gear, arm,
/// zero-order hold, backward differences at 1 ms) loses its margin at a pole of 18.1.
const A5_STABLE: f64 = 18.0;
const A5_OSCILLATES: f64 = 20.0;

#[test]
fn law_5_begins_to_oscillate_between_poles_18_and_20() {
    for engine in [Engine::Rapier, Engine::Analytic] {
        let (prior, tail) = ringing(&with(on(scene("step_law5.toml"), engine), A5_STABLE, 1.0));
        println!("{engine:?} A(5) at {A5_STABLE}: {prior:.2} then {tail:.2} counts");
        assert!(tail < 1.5, "{engine:?}: {prior} then {tail} counts");
        let (prior, tail) = ringing(&with(
            on(scene("step_law5.toml"), engine),
            A5_OSCILLATES,
            1.0,
        ));
        println!("{engine:?} A(5) at {A5_OSCILLATES}: {prior:.2} then {tail:.2} counts");
        assert!(
            prior > 1.5 && tail > 1.5,
            "{engine:?}: {prior} then {tail} counts"
        );
    }
}

#[test]
fn law_8_stays_stable_at_ten_times_the_position_gain_where_law_5_began_to_oscillate() {
    // The paper: "a stable response was obtained even when the position gain increased more
    // than ten times over the gain at which oscillation began with control law (5)". Kp = 3 p^2
    // A: ten times A(5)'s Kp at the upper end of its onset bracket, with Fig. 6's Kv and Ki
    // (pole -34.2). Raising Kp alone leaves a slow real pole (psi creeps in), not an oscillation.
    let kp_factor = 10.0 * (A5_OSCILLATES / 34.2).powi(2);
    for engine in [Engine::Rapier, Engine::Analytic] {
        let s = with(on(scene("step_law8.toml"), engine), 34.2, kp_factor);
        let r = run(&s);
        let (prior, tail) = (
            number(&r.report, "psi_ringing_prior") / PSI_COUNT,
            number(&r.report, "psi_ringing_tail") / PSI_COUNT,
        );
        println!("{engine:?} A(8) at Kp x {kp_factor:.2}: {prior:.2} then {tail:.2} counts");
        assert!(tail < 1.5, "{engine:?}: {prior} then {tail} counts");
        // Against A(5) at its own onset, and far from the torque limit A(5) reaches at Fig. 6's
        // gains.
        let late = &r.trace.samples[r.trace.samples.len() / 2..];
        let peak = late.iter().map(|x| x.tau.abs()).fold(0.0, f64::max);
        assert!(peak < 50.0, "{engine:?}: {peak} N m");
    }
}

#[test]
fn the_observer_settles_too() {
    // Arai eq. 13: psi' from the coarse encoder through a low-pass at h2 = 100 rad/s, the rest
    // from the motor's phi' through the complementary high-pass: at the gear's mode (350 rad/s)
    // the observer feeds back the motor's rate, as A(8) does, and the encoder's steps are
    // filtered.
    for engine in [Engine::Rapier, Engine::Analytic] {
        let mut s = on(scene("step_law5.toml"), engine);
        let Some(spec) = s.controller.settings_mut::<AraiStepSpec>() else {
            panic!("step_law5.toml is an arai_step scene");
        };
        spec.law = underarm::scene::controller::LawSpec::Observer;
        spec.h2 = 100.0;
        let (prior, tail) = ringing(&s);
        assert!(
            prior <= 1.0 && tail <= 1.0,
            "{engine:?}: observer {prior} then {tail} counts"
        );
    }
}
