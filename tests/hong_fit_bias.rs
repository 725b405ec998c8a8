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

/// 0.5 -> 1.3, the move that landed at 8 solver iterations and not at 4 in one stage: the fit's
/// `y2`, shooting the model through 3 s of readings, walked off the truth by about 1.9e-5 rad/s a
/// period on Rapier at 4 iterations and ended 3.2e-4 rad/s off at the stop (the rate joint 2
/// kept). The landing's second stage (a fresh window, amplitudes under 0.2, where Rapier's extra
/// drive is negligible) stops on a fit within 1.2e-5 rad/s of the truth on every plant and
/// sensor here (measured); the bound is a third of `rest_rate` (9e-5 rad/s), what the stop's
/// test of half of it leaves. The first stage still carries the walk (its mean, printed).
#[test]
fn the_fit_at_the_stop_is_true_to_a_third_of_rest_rate_on_every_plant() {
    let path = "scenes/hong/free_0p5_1p3.toml";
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
            let sensors = if exact { "exact" } else { "encoders" };
            println!(
                "{engine} {iterations:2} {sensors}: {} boundaries at omega2, y2 mean {mean:+.1e} \
                 rad/s, at the stop {last:+.1e}; |y1| up to {y1:.1e} rad",
                errors.len()
            );
            assert!(last.abs() < 3e-5, "{engine} {iterations} {sensors}: {last}");
        }
    }
}

/// `int f dt` over samples `dt` apart: Simpson's rule, its 3/8 rule on the last three intervals
/// where their number is odd.
fn integral(f: &[f64], dt: f64) -> f64 {
    let n = f.len() - 1;
    let simpson = |g: &[f64]| {
        let inner: f64 = g[1..g.len() - 1]
            .iter()
            .enumerate()
            .map(|(i, v)| if i % 2 == 0 { 4.0 * v } else { 2.0 * v })
            .sum();
        dt / 3.0 * (g[0] + g[g.len() - 1] + inner)
    };
    if n.is_multiple_of(2) {
        return simpson(f);
    }
    let m = n - 3;
    let w = &f[m..];
    let rest = if m > 0 { simpson(&f[..=m]) } else { 0.0 };
    rest + 3.0 * dt / 8.0 * (w[0] + 3.0 * w[1] + 3.0 * w[2] + w[3])
}

/// What joint 2's momentum `p = theta2' + (1 + d cos theta2) theta1'` gains over each vibration
/// period of the run beyond what Hong eq. 35b says along the plant's own motion, `p' = -d sin
/// theta2 theta1' (theta1' + theta2')` (a free joint), read off the true state at every control
/// period, rad/s^2, with the period's frequency. The rule errs by about 3e-4 rad/s^2 on
/// `omega2`'s 1 ms samples (joint 1's acceleration is a staircase at `omega2`), alike on every
/// plant that moves alike: only differences between plants mean anything.
fn drive_beyond_the_model(scene: &Scene, path: &str) -> Vec<(f64, f64)> {
    let r = run_scene(scene, path);
    let d = scene.arm.model().d();
    let dt = r.trace.control_period;
    let (boundary, alpha, omega) = (
        r.trace.channel("boundary").unwrap(),
        r.trace.channel("alpha").unwrap(),
        r.trace.channel("omega").unwrap(),
    );
    let s = &r.trace.samples;
    let p: Vec<f64> = s
        .iter()
        .map(|x| x.truth.psi_dot + (1.0 + d * x.truth.psi.cos()) * x.truth.phi_dot)
        .collect();
    let f: Vec<f64> = s
        .iter()
        .map(|x| {
            let x = x.truth;
            -d * x.psi.sin() * x.phi_dot * (x.phi_dot + x.psi_dot)
        })
        .collect();
    let starts: Vec<usize> = (0..s.len()).filter(|&k| boundary[k] == 1.0).collect();
    starts
        .windows(2)
        .filter(|w| alpha[w[0]] > 0.0)
        .map(|w| {
            let gained = p[w[1]] - p[w[0]] - integral(&f[w[0]..=w[1]], dt);
            (omega[w[0]], gained / ((w[1] - w[0]) as f64 * dt))
        })
        .collect()
}

/// Where the fit's walk comes from: on Rapier joint 2 itself does not move as eq. 35b says
/// under joint 1's motion, whatever the controller reads. 0.5 -> 1.3 on the analytic plant and
/// on Rapier at 4 and 16 iterations (their motions agree over the first 4 `omega2` periods of
/// the landing, `alpha` 1.466-1.49, and the first 7 `omega1` periods, `alpha` 1.3): Rapier's
/// momentum gains, beyond the analytic plant's,
/// - at `omega2` +3.4e-4-3.5e-4 rad/s^2 at 4 iterations (the 2.8e-4 the fit's `y2` walks by in
///   the landing), under 1.3e-5 at 16: the substep's square or faster;
/// - at `omega1` -6.7e-5 to -2.5e-4 rad/s^2 at 4 (mean -1.8e-4), a quarter of that at 16 (mean
///   -4.8e-5): first order in the substep (the fit's `omega1` bias).
#[test]
fn rapier_adds_a_drive_that_eq_35b_lacks() {
    let path = "scenes/hong/free_0p5_1p3.toml";
    let runs: Vec<Vec<(f64, f64)>> = [
        (Engine::Analytic, 8),
        (Engine::Rapier, 4),
        (Engine::Rapier, 16),
    ]
    .into_iter()
    .map(|(engine, iterations)| {
        let mut scene = load(path);
        scene.plant.engine = engine;
        scene.plant.solver_iterations = iterations;
        scene.timing.duration = 10.0;
        drive_beyond_the_model(&scene, path)
    })
    .collect();
    let at = |run: &[(f64, f64)], fast: bool, count: usize| -> Vec<f64> {
        run.iter()
            .filter(|(w, _)| (*w > 90.0) == fast)
            .take(count)
            .map(|x| x.1)
            .collect()
    };
    for (fast, count) in [(true, 4), (false, 7)] {
        let (an, r4, r16) = (
            at(&runs[0], fast, count),
            at(&runs[1], fast, count),
            at(&runs[2], fast, count),
        );
        for k in 0..count {
            let (e4, e16) = (r4[k] - an[k], r16[k] - an[k]);
            println!(
                "{} period {k}: Rapier beyond the analytic plant {e4:+.2e} rad/s^2 at 4 iterations, {e16:+.2e} at 16",
                if fast { "omega2" } else { "omega1" }
            );
        }
        let (e4, e16): (Vec<f64>, Vec<f64>) =
            (0..count).map(|k| (r4[k] - an[k], r16[k] - an[k])).unzip();
        if fast {
            for (a, b) in e4.iter().zip(&e16) {
                assert!((3.0e-4..4.0e-4).contains(a) && b.abs() < 2e-5, "{a} {b}");
            }
        } else {
            let mean = |e: &[f64]| e.iter().sum::<f64>() / e.len() as f64;
            let (m4, m16) = (mean(&e4), mean(&e16));
            println!("omega1: mean {m4:+.2e} at 4 iterations, {m16:+.2e} at 16");
            assert!((-3e-4..-5e-5).contains(&m4), "{m4}");
            assert!((0.2..0.32).contains(&(m16 / m4)), "{m16} against {m4}");
        }
    }
}
