//! The classical fourth-order Runge-Kutta step (RK4), shared by every integrator of the two
//! crates: the analytic plant, the controllers' internal models and the reference plots.
//!
//! The stages are `k1 = f(t, x)`, `k2 = f(t + h/2, x + h/2 k1)`, `k3 = f(t + h/2, x + h/2 k2)`,
//! `k4 = f(t + h, x + h k3)`. Two ways of summing them are kept, each where it was first used,
//! so that results stay the same to the last bit: [`rk4`] takes `x + h/6 (k1 + 2 k2 + 2 k3 +
//! k4)`, [`rk4_mean`] takes `x + h ((k1 + 2 k2 + 2 k3 + k4) / 6)`.

/// The four stage slopes of a step of `h` from `(t, x)`.
fn stages<const N: usize>(
    t: f64,
    x: &[f64; N],
    h: f64,
    f: &mut impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [[f64; N]; 4] {
    let at = |k: &[f64; N], c: f64| -> [f64; N] { std::array::from_fn(|i| x[i] + c * k[i]) };
    let k1 = f(t, x);
    let k2 = f(t + h / 2.0, &at(&k1, h / 2.0));
    let k3 = f(t + h / 2.0, &at(&k2, h / 2.0));
    let k4 = f(t + h, &at(&k3, h));
    [k1, k2, k3, k4]
}

/// One RK4 step of `h` of `x' = f(t, x)` from `(t, x)`: `x + h/6 (k1 + 2 k2 + 2 k3 + k4)`.
pub fn rk4<const N: usize>(
    t: f64,
    x: [f64; N],
    h: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let [k1, k2, k3, k4] = stages(t, &x, h, &mut f);
    std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// One RK4 step of `h` of `x' = f(t, x)` from `(t, x)`, the slopes averaged first:
/// `x + h ((k1 + 2 k2 + 2 k3 + k4) / 6)`.
pub fn rk4_mean<const N: usize>(
    t: f64,
    x: [f64; N],
    h: f64,
    mut f: impl FnMut(f64, &[f64; N]) -> [f64; N],
) -> [f64; N] {
    let [k1, k2, k3, k4] = stages(t, &x, h, &mut f);
    std::array::from_fn(|i| x[i] + h * ((k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_is_exact_to_fourth_order() {
        // x' = x from 1: e^h, with the local error of RK4, h^5 / 120.
        for h in [0.1, 0.01] {
            let f = |_: f64, x: &[f64; 1]| [x[0]];
            for x in [rk4(0.0, [1.0], h, f)[0], rk4_mean(0.0, [1.0], h, f)[0]] {
                let err = (x - f64::exp(h)).abs();
                assert!(err < h.powi(5) / 100.0, "h = {h}: {err}");
            }
        }
        // x' = t^3 is integrated exactly.
        let x = rk4(1.0, [0.0], 0.5, |t, _| [t * t * t])[0];
        assert!((x - (1.5f64.powi(4) - 1.0) / 4.0).abs() < 1e-15);
    }
}
