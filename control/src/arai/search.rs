//! One-dimensional searches for the minimum-time planner: a bracketed root (Illinois
//! false position, superlinear and never leaving the bracket) and a golden-section minimum.

/// A root of an increasing `f` in `[a, b]`, `f(a) < 0 <= f(b)`, to within `tol` in `x`; `f`
/// returning `None` counts as past the root.
pub(super) fn root(f: impl Fn(f64) -> Option<f64>, mut a: f64, mut b: f64, tol: f64) -> f64 {
    const PAST: f64 = 1e150;
    let eval = |x: f64| f(x).unwrap_or(PAST);
    let (mut fa, mut fb) = (eval(a), eval(b));
    // The side that moved last, so that a stuck end's value is halved (Illinois).
    let mut side = 0;
    for _ in 0..200 {
        if (b - a).abs() <= tol || fb == 0.0 {
            break;
        }
        // False position, or bisection against an end where `f` is undefined.
        let x = (a * fb - b * fa) / (fb - fa);
        let x = if fb < PAST && x.is_finite() && x > a.min(b) && x < a.max(b) {
            x
        } else {
            0.5 * (a + b)
        };
        let fx = eval(x);
        if fx >= 0.0 {
            (b, fb) = (x, fx);
            if side == 1 {
                fa *= 0.5;
            }
            side = 1;
        } else {
            (a, fa) = (x, fx);
            if side == -1 {
                fb *= 0.5;
            }
            side = -1;
        }
    }
    b
}

/// The minimum of a unimodal `f` on `[a, b]` by golden section, to within `tol`: the best
/// point evaluated, so that a jump in `f` next to its minimum (where a faster plan stops
/// existing) leaves the result on the minimum's side.
pub(super) fn golden(mut a: f64, mut b: f64, tol: f64, f: impl Fn(f64) -> f64) -> (f64, f64) {
    const R: f64 = 0.618_033_988_749_894_8;
    let (mut c, mut d) = (b - R * (b - a), a + R * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    let mut best = if fc <= fd { (c, fc) } else { (d, fd) };
    while (b - a).abs() > tol {
        let x = if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - R * (b - a);
            fc = f(c);
            (c, fc)
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + R * (b - a);
            fd = f(d);
            (d, fd)
        };
        if x.1 < best.1 {
            best = x;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_and_minima() {
        let x = root(|x| Some(x * x * x - 2.0), 0.0, 3.0, 1e-12);
        assert!((x - 2f64.cbrt()).abs() < 1e-11, "{x}");
        // A function undefined past its root.
        let x = root(|x| (x < 1.5).then_some(x - 1.0), 0.0, 2.0, 1e-12);
        assert!((x - 1.0).abs() < 1e-11, "{x}");
        let (m, _) = golden(-1.0, 4.0, 1e-9, |x| (x - 0.7) * (x - 0.7));
        assert!((m - 0.7).abs() < 1e-8);
        // A minimum at the edge of a jump: the result stays on its side.
        let (m, fm) = golden(0.0, 1.0, 1e-6, |x| if x <= 0.8 { 1.0 - x } else { 2.0 });
        assert!((m - 0.8).abs() < 1e-5 && fm < 0.21, "{m} {fm}");
    }
}
