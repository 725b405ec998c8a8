//! The boundary fit's averaged state `(y1, y2)` (Hong eq. 29-31, the trace's `y1`, `y2` at
//! `boundary`) against the truth: the same change of variables applied to the plant's true
//! state at the boundary, on the analytic plant and on Rapier at 4, 8 and 16 solver iterations,
//! with exact sensors and with encoders (docs/hong.md#the-boundary-fit-against-the-truth).

#![allow(clippy::unwrap_used)] // a test crate, helpers included, may unwrap

mod hong_support;
use hong_support::*;
use underarm::scene::{Engine, Scene};

/// The averaged state at a boundary (phase 0) for the full state `x = (theta2, theta2' + (1 + d
/// cos theta2) theta1')` after a period of `alpha sin(omega t)`: Hong eq. 31's near-identity
/// transform at `omega t = 0`, `y = (x1 - alpha (1 + d cos x1) / omega, x2 (1 - alpha d sin x1 /
/// omega))` (control/src/hong/averaging.rs, `Phase::to_averaged`).
fn averaged(d: f64, alpha: f64, omega: f64, x: [f64; 2]) -> [f64; 2] {
    [
        x[0] - alpha * (1.0 + d * x[0].cos()) / omega,
        x[1] * (1.0 - alpha * d * x[0].sin() / omega),
    ]
}

/// The fit's error `(y1, y2)` at each boundary that ends a period at `omega2` (the landing):
/// the trace's `y` less the true state's, the last the stop's.
fn landing_errors(scene: &Scene, path: &str) -> Vec<[f64; 2]> {
    let r = run_scene(scene, path);
    let d = scene.arm.model().d();
    let channel = |name: &str| r.trace.channel(name).expect("a Hong channel");
    let (boundary, alpha, omega) = (channel("boundary"), channel("alpha"), channel("omega"));
    let (y1, y2) = (channel("y1"), channel("y2"));
    let s = &r.trace.samples;
    // the period a boundary ends is the previous row's vibration
    (1..s.len())
        .filter(|&k| boundary[k] == 1.0 && omega[k - 1] > 90.0 && alpha[k - 1] > 0.0)
        .map(|k| {
            let x = s[k].truth;
            let p = x.psi_dot + (1.0 + d * x.psi.cos()) * x.phi_dot;
            let y = averaged(d, alpha[k - 1], omega[k - 1], [x.psi, p]);
            [y1[k] - y[0], y2[k] - y[1]]
        })
        .collect()
}

/// The mean of `y2`'s error over the landing and at the stop.
fn bias(errors: &[[f64; 2]]) -> (f64, f64) {
    let mean = errors.iter().map(|e| e[1]).sum::<f64>() / errors.len() as f64;
    (mean, errors.last().unwrap()[1])
}

/// 0.5 -> 1.3, the move that lands at 8 solver iterations and not at 4: the fit's `y2` at the
/// landing's boundaries drifts from the truth by about 1.9e-5 rad/s a period on Rapier at 4
/// iterations and ends 3.2e-4 rad/s off at the stop (the rate joint 2 keeps, 2.9e-4), against
/// 6e-5 at 8, 7e-6 at 16 and 2e-5 on the analytic plant: a bias that falls as `h^2` or faster
/// with the substep `h`, on the rate, which the encoders leave as it is.
#[test]
fn the_fit_drifts_off_the_rate_on_rapier_at_4_iterations() {
    let path = "scenes/hong/free_0p5_1p3.toml";
    let mut at_stop = Vec::new();
    for (engine, iterations) in [
        ("analytic", 8),
        ("rapier", 4),
        ("rapier", 8),
        ("rapier", 16),
    ] {
        for exact in [true, false] {
            let mut scene = load(path);
            if engine == "analytic" {
                scene.plant.engine = Engine::Analytic;
            }
            scene.plant.solver_iterations = iterations;
            if exact {
                scene.sensors.counts_per_rev = [0, 0];
            }
            let errors = landing_errors(&scene, path);
            let (mean, last) = bias(&errors);
            let y1 = errors.iter().map(|e| e[0].abs()).fold(0.0, f64::max);
            println!(
                "{engine} {iterations:2} {}: {} boundaries at omega2, y2 mean {mean:+.1e} rad/s, \
                 at the stop {last:+.1e}; |y1| up to {y1:.1e} rad",
                if exact { "exact" } else { "encoders" },
                errors.len()
            );
            at_stop.push(last);
        }
    }
    let [
        an_exact,
        an_enc,
        r4_exact,
        r4_enc,
        r8_exact,
        r8_enc,
        r16_exact,
        r16_enc,
    ] = at_stop[..]
    else {
        unreachable!()
    };
    // the analytic plant: the fit's own error, under a tenth of `rest_rate` (9e-5 rad/s)
    assert!(
        an_exact.abs() < 1e-5 && an_enc.abs() < 3e-5,
        "{an_exact} {an_enc}"
    );
    // Rapier at 4: 3.2e-4 rad/s with either sensor
    for e in [r4_exact, r4_enc] {
        assert!((-3.6e-4..-2.8e-4).contains(&e), "{e}");
    }
    // at 8 and 16: a fifth and a fiftieth of it
    for e in [r8_exact, r8_enc] {
        assert!((-8e-5..-4e-5).contains(&e), "{e}");
    }
    for e in [r16_exact, r16_enc] {
        assert!(e.abs() < 1.5e-5, "{e}");
    }
}
