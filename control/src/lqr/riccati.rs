//! The continuous algebraic Riccati equation `A^T P + P A - P B R^-1 B^T P + Q = 0` (CARE), its
//! stabilizability check, and the Riccati differential equation integrated backwards (TVLQR).

use super::LqrError;
use nalgebra::{Complex, DMatrix, Matrix4};

/// Relative size under which a direction counts as reached by none of `B, AB, A^2 B, ...`.
const RANK_TOLERANCE: f64 = 1e-9;

/// Checks that every mode of `A` that `B` cannot reach is stable (Re < 0): the Kalman
/// decomposition's uncontrollable block, by an orthonormal basis of `span[B, AB, A^2 B, ...]`
/// (the staircase form; the PBH test at each eigenvalue, without its rank decision at
/// defective eigenvalues).
pub fn stabilizable(a: &DMatrix<f64>, b: &DMatrix<f64>) -> Result<(), LqrError> {
    let n = a.nrows();
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    let mut frontier: Vec<nalgebra::DVector<f64>> =
        b.column_iter().map(|c| c.into_owned()).collect();
    while !frontier.is_empty() && basis.len() < n {
        let mut next = Vec::new();
        for v in frontier {
            let scale = v.norm();
            let mut w = v;
            for _ in 0..2 {
                for e in &basis {
                    w -= e * e.dot(&w);
                }
            }
            if scale > 0.0 && w.norm() > RANK_TOLERANCE * scale {
                let e = w.normalize();
                next.push(a * &e);
                basis.push(e);
            }
        }
        frontier = next;
    }
    if basis.len() == n {
        return Ok(());
    }
    // The complement's basis, then the uncontrollable block U2^T A U2.
    let mut complement: Vec<nalgebra::DVector<f64>> = Vec::new();
    for i in 0..n {
        let mut w = nalgebra::DVector::from_fn(n, |r, _| if r == i { 1.0 } else { 0.0 });
        for _ in 0..2 {
            for e in basis.iter().chain(&complement) {
                w -= e * e.dot(&w);
            }
        }
        if w.norm() > 1e-6 {
            complement.push(w.normalize());
        }
    }
    let u2 = DMatrix::from_columns(&complement);
    let a22 = u2.transpose() * a * &u2;
    let tol = RANK_TOLERANCE * a.norm().max(1.0);
    let unstable = a22
        .complex_eigenvalues()
        .iter()
        .copied()
        .filter(|l| l.re > -tol)
        .max_by(|x, y| x.re.total_cmp(&y.re));
    match unstable {
        Some(l) => Err(LqrError::NotStabilizable {
            re: l.re,
            im: l.im,
            uncontrollable: n - basis.len(),
        }),
        None => Ok(()),
    }
}

/// The stabilizing solution `P` of the CARE, by the matrix sign function of the Hamiltonian
/// `H = [[A, -B R^-1 B^T], [-Q, -A^T]]` (Newton's iteration with determinant scaling; Byers
/// 1987, Gardiner & Laub 1986): with `W = sign(H)`, `P` solves `[W12; W22 + I] P = -[W11 + I;
/// W21]`. `H` with eigenvalues on the imaginary axis has no sign: an error.
pub fn care(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    q: &DMatrix<f64>,
    r: &DMatrix<f64>,
) -> Result<DMatrix<f64>, LqrError> {
    let n = a.nrows();
    let r_inv = r.clone().try_inverse().ok_or(LqrError::NoSolution)?;
    let g = b * &r_inv * b.transpose();
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(a);
    h.view_mut((0, n), (n, n)).copy_from(&(-&g));
    h.view_mut((n, 0), (n, n)).copy_from(&(-q));
    h.view_mut((n, n), (n, n)).copy_from(&(-a.transpose()));
    let mut z = h;
    let mut converged = false;
    for _ in 0..100 {
        let det = z.determinant().abs();
        let inv = z.clone().try_inverse().ok_or(LqrError::NoSolution)?;
        if !(det.is_finite() && det > 0.0) {
            return Err(LqrError::NoSolution);
        }
        let c = det.powf(-1.0 / (2 * n) as f64);
        let next = (&z * c + inv / c) * 0.5;
        let change = (&next - &z).norm();
        z = next;
        if change <= 1e-13 * z.norm() {
            converged = true;
            break;
        }
    }
    if !converged {
        return Err(LqrError::NoSolution);
    }
    let eye = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n))
        .copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n))
        .copy_from(&(z.view((n, n), (n, n)) + &eye));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n))
        .copy_from(&(-(z.view((0, 0), (n, n)) + &eye)));
    rhs.view_mut((n, 0), (n, n))
        .copy_from(&(-z.view((n, 0), (n, n))));
    let p = lhs
        .svd(true, true)
        .solve(&rhs, 1e-14)
        .map_err(|_| LqrError::NoSolution)?;
    let p = (&p + p.transpose()) * 0.5;
    let residual = a.transpose() * &p + &p * a - &p * &g * &p + q;
    let scale = q.norm() + (a.transpose() * &p).norm() + (&p * &g * &p).norm();
    if !p.iter().all(|v| v.is_finite()) || residual.norm() > 1e-8 * scale.max(1e-300) {
        return Err(LqrError::NoSolution);
    }
    Ok(p)
}

/// The eigenvalues of a real square matrix, sorted by real part, then imaginary part.
pub fn eigenvalues(m: &DMatrix<f64>) -> Vec<Complex<f64>> {
    let mut e: Vec<_> = m.complex_eigenvalues().iter().copied().collect();
    e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
    e
}

/// `-dP/dt = A^T P + P A - P G P + Q` (`G = B R^-1 B^T`) integrated backwards by RK4 from
/// `P(T) = qf` at the last of the times `t`, `A(t), G(t)` linear between the samples' `lin`.
/// The steps are at most `max_step` and at most `1 / |A - G P|` (Frobenius norm; the
/// equation's rates are sums of two of `A - G P`'s eigenvalues, and RK4 is stable to 2.78 on
/// the real axis): a large `qf` makes the first steps short. `P` at every sample.
pub fn riccati_backward(
    t: &[f64],
    lin: &[(Matrix4<f64>, Matrix4<f64>)],
    q: &Matrix4<f64>,
    qf: &Matrix4<f64>,
    max_step: f64,
) -> Vec<Matrix4<f64>> {
    let mut p = vec![*qf; t.len()];
    for k in (0..t.len().saturating_sub(1)).rev() {
        let span = t[k + 1] - t[k];
        let ((a0, g0), (a1, g1)) = (lin[k], lin[k + 1]);
        // The system at `tau` before t[k+1].
        let at = |tau: f64| {
            let s = 1.0 - tau / span;
            (a0 + (a1 - a0) * s, g0 + (g1 - g0) * s)
        };
        let rhs = |tau: f64, p: &Matrix4<f64>| {
            let (a, g) = at(tau);
            a.transpose() * p + p * a - p * g * p + q
        };
        let mut x = p[k + 1];
        let mut tau = 0.0;
        while tau < span {
            let (a, g) = at(tau);
            let h = max_step.min(span - tau).min(1.0 / (a - g * x).norm());
            let k1 = rhs(tau, &x);
            let k2 = rhs(tau + h / 2.0, &(x + k1 * (h / 2.0)));
            let k3 = rhs(tau + h / 2.0, &(x + k2 * (h / 2.0)));
            let k4 = rhs(tau + h, &(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            x = (x + x.transpose()) * 0.5;
            tau = if span - tau - h <= 1e-12 * span {
                span
            } else {
                tau + h
            };
        }
        p[k] = x;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn care_solves_the_double_integrator_in_closed_form() {
        // x'' = u, Q = diag(q1, q2), R = r: P = [[sqrt(q1) sqrt(q2 + 2 sqrt(q1 r)) ,
        // sqrt(q1 r)], [sqrt(q1 r), sqrt(r) sqrt(q2 + 2 sqrt(q1 r))]] (Anderson & Moore).
        for (q1, q2, r) in [(1.0, 1.0, 1.0), (100.0, 0.5, 0.01), (2.0, 0.0, 3.0)] {
            let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
            let b = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
            let q = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![q1, q2]));
            let rr = DMatrix::from_element(1, 1, r);
            let p = care(&a, &b, &q, &rr).unwrap();
            let s = (q2 + 2.0 * (q1 * r).sqrt()).sqrt();
            let want = [
                q1.sqrt() * s,
                (q1 * r).sqrt(),
                (q1 * r).sqrt(),
                r.sqrt() * s,
            ];
            for (got, want) in p.iter().zip(want) {
                assert!(
                    (got - want).abs() < 1e-10 * want.abs().max(1.0),
                    "{p} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn an_unreachable_unstable_mode_is_refused() {
        // Two integrators, the second untouched by u: its double zero is unreachable.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0,
            ],
        );
        let b = DMatrix::from_row_slice(4, 1, &[0.0, 0.0, 1.0, 0.0]);
        match stabilizable(&a, &b) {
            Err(LqrError::NotStabilizable { uncontrollable, .. }) => assert_eq!(uncontrollable, 2),
            other => panic!("{other:?}"),
        }
        // The same with the unreachable pair stable (p2' = -p2, v2' = -2 v2) is fine.
        let stable = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, -0.5, 0.0, 0.0, 0.0, 0.0, -2.0,
            ],
        );
        assert!(stabilizable(&stable, &b).is_ok());
    }

    #[test]
    fn the_riccati_equation_backwards_tends_to_the_care() {
        // Two double integrators, one driven: P(t) from P(T) = 0 approaches the CARE's
        // solution as T - t grows (at the closed loop's slowest rate, here 0.7 /s: 20 s leave
        // e^-14 of the way). The undriven pair is unweighted: its block stays zero.
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        let mut g = Matrix4::zeros();
        g[(2, 2)] = 1.0;
        let q = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 0.0, 1.0, 0.0));
        let t: Vec<f64> = (0..=200).map(|k| k as f64 * 0.1).collect();
        let p = riccati_backward(&t, &vec![(a, g); t.len()], &q, &Matrix4::zeros(), 0.01);
        let a2 = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, 0.0, 0.0]);
        let b2 = DMatrix::from_row_slice(2, 1, &[0.0, 1.0]);
        let one = DMatrix::from_element(1, 1, 1.0);
        let care = care(&a2, &b2, &DMatrix::identity(2, 2), &one).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                let want = if i % 2 == 0 && j % 2 == 0 {
                    care[(i / 2, j / 2)]
                } else {
                    0.0
                };
                assert!((p[0][(i, j)] - want).abs() < 1e-6, "{} vs {care}", p[0]);
            }
        }
        assert_eq!(p[200], Matrix4::zeros());
    }
}
