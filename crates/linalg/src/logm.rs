//! Principal matrix logarithm by inverse scaling and squaring:
//!
//! $$ \log A = 2^k \log\bigl(A^{1/2^k}\bigr) \approx 2^k\, r_m\bigl(A^{1/2^k} - I\bigr),
//!    \qquad r_m(X) = \sum_{j=1}^m w_j\, X (I + x_j X)^{-1}, $$
//!
//! where `r_m` is the `[m/m]` Padé approximant of `log(1+x)` written in partial fractions, with
//! `x_j, w_j` the Gauss–Legendre nodes and weights on `[0, 1]`.
//!
//! # References
//!
//! * S. H. Cheng, N. J. Higham, C. S. Kenney and A. J. Laub, "Approximating the logarithm of a
//!   matrix to specified accuracy", *SIAM J. Matrix Anal. Appl.* 22(4):1112–1125, 2001 — inverse
//!   scaling and squaring with the product form of the Denman–Beavers square-root iteration and
//!   determinant scaling.
//! * N. J. Higham, "Evaluating Padé approximants of the matrix logarithm", *SIAM J. Matrix Anal.
//!   Appl.* 22(4):1126–1135, 2001 — the partial-fraction form (stable and cheapest for `‖X‖ < 1`).
//! * C. S. Kenney and A. J. Laub, "Padé error estimates for the logarithm of a matrix",
//!   *Int. J. Control* 50(3):707–730, 1989 — `‖r_m(X) − log(I+X)‖ ≤ |r_m(−‖X‖) − log(1−‖X‖)|`,
//!   which gives the degree thresholds [`crate::tol::LOGM_THETA`].
//! * N. J. Higham, *Functions of Matrices*, SIAM 2008, §6.3 and §11.5.
//!
//! Real arithmetic throughout: the principal logarithm of a real matrix without eigenvalues on
//! the closed negative real axis is real. (The Schur-based variant of Al-Mohy & Higham 2012 is
//! more accurate for very non-normal matrices; Denman–Beavers on the full matrix is used here
//! for simplicity, and the returned residual says how well it did.)

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, MatRef};

use crate::cond::norm1;
use crate::error::{LinalgError, check_finite, check_square};
use crate::tol::{
    EPS, GAUSS_LEGENDRE_NEWTON, LOGM_MAX_SQUARE_ROOTS, LOGM_NEGATIVE_AXIS, LOGM_SCALING_OFF,
    LOGM_SQRT_MAX_ITER, LOGM_SQRT_TOL, LOGM_THETA,
};

/// The principal logarithm and how it was computed.
#[derive(Debug, Clone)]
pub struct Logm {
    /// `log A`, `n×n`: the unique real logarithm whose eigenvalues have imaginary parts in `(−π, π)`.
    pub value: Mat<f64>,
    /// Number `k` of square roots taken.
    pub square_roots: u32,
    /// Degree `m` of the Padé approximant (`0` for `n = 0` or `A = I`).
    pub pade_degree: u32,
    /// Total Denman–Beavers iterations over all square roots.
    pub sqrt_iterations: usize,
    /// Relative residual `‖exp(log A) − A‖₁ / ‖A‖₁` (computed with [`crate::expm::expm`]).
    pub residual: f64,
}

/// Principal matrix logarithm of a real square matrix.
///
/// # Arguments
///
/// * `a` — `n×n`, finite, with no eigenvalue on the closed negative real axis. `n = 0` gives
///   the empty matrix.
///
/// # Tolerances
///
/// Padé degree thresholds [`crate::tol::LOGM_THETA`]; square-root convergence
/// [`crate::tol::LOGM_SQRT_TOL`]; the negative-axis test [`crate::tol::LOGM_NEGATIVE_AXIS`].
///
/// # Errors
///
/// * [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] for bad input.
/// * [`LinalgError::NegativeRealEigenvalue`] when an eigenvalue is zero or real negative
///   (no real principal logarithm).
/// * [`LinalgError::NoConvergence`] if the eigenvalues or a square root do not converge.
/// * [`LinalgError::Overflow`] from the residual's exponential.
///
/// # Method
///
/// Cheng, Higham, Kenney & Laub (2001): take square roots by the scaled product-form
/// Denman–Beavers iteration until `‖A^{1/2^k} − I‖₁ ≤ θ₁₆`, pick the smallest Padé degree `m`
/// with `θ_m ≥ ‖A^{1/2^k} − I‖₁`, evaluate `r_m` in partial fractions (Higham 2001) and scale
/// back by `2^k`.
///
/// # Numerical aspects
///
/// Each square root is computed to `O(ε·κ(A^{1/2}))`; the error of the result grows with the
/// conditioning of the logarithm. `residual` is the backward-error check.
///
/// # Example
///
/// ```
/// // log of a rotation by 0.5 rad is the generator [[0, −0.5], [0.5, 0]].
/// let (c, s) = (0.5f64.cos(), 0.5f64.sin());
/// let a = faer::mat![[c, -s], [s, c]];
/// let l = linalg::logm::logm(a.as_ref()).unwrap();
/// assert!((l.value[(1, 0)] - 0.5).abs() < 1e-14 && l.value[(0, 0)].abs() < 1e-14);
/// ```
pub fn logm(a: MatRef<'_, f64>) -> Result<Logm, LinalgError> {
    check_square("logm: A", a)?;
    check_finite("logm: A", a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(Logm {
            value: Mat::zeros(0, 0),
            square_roots: 0,
            pade_degree: 0,
            sqrt_iterations: 0,
            residual: 0.0,
        });
    }
    let eig = a
        .eigenvalues()
        .map_err(|_| LinalgError::NoConvergence { what: "logm: eigenvalues", iterations: 0 })?;
    let scale = a.norm_l2() * EPS;
    if let Some(l) =
        eig.iter().find(|l| l.re <= 0.0 && l.im.abs() <= LOGM_NEGATIVE_AXIS * l.norm().max(scale))
    {
        return Err(LinalgError::NegativeRealEigenvalue { what: "logm", re: l.re, im: l.im });
    }
    let theta_max = LOGM_THETA[LOGM_THETA.len() - 1].1;
    let mut y = a.to_owned();
    let mut k = 0u32;
    let mut iters = 0usize;
    while dist_to_identity(y.as_ref()) > theta_max {
        if k >= LOGM_MAX_SQUARE_ROOTS {
            return Err(LinalgError::NoConvergence {
                what: "logm: repeated square roots",
                iterations: k as usize,
            });
        }
        let (r, it) = sqrtm_denman_beavers(y.as_ref())?;
        y = r;
        iters += it;
        k += 1;
    }
    let dist = dist_to_identity(y.as_ref());
    let mut x = y;
    for i in 0..n {
        x[(i, i)] -= 1.0;
    }
    let (mut value, m) = if dist == 0.0 {
        (Mat::zeros(n, n), 0)
    } else {
        let m = LOGM_THETA
            .iter()
            .find(|(_, t)| *t >= dist)
            .map_or(LOGM_THETA[LOGM_THETA.len() - 1].0, |(m, _)| *m);
        (pade_log1p(x.as_ref(), m as usize), m)
    };
    let two_k = 2f64.powi(k as i32);
    for j in 0..n {
        for i in 0..n {
            value[(i, j)] *= two_k;
        }
    }
    let e = crate::expm::expm(value.as_ref())?.value;
    let residual = norm1((&e - a).as_ref()) / norm1(a).max(f64::MIN_POSITIVE);
    Ok(Logm { value, square_roots: k, pade_degree: m, sqrt_iterations: iters, residual })
}

/// `‖Y − I‖₁`.
fn dist_to_identity(y: MatRef<'_, f64>) -> f64 {
    let n = y.nrows();
    (0..n)
        .map(|j| (0..n).map(|i| (y[(i, j)] - if i == j { 1.0 } else { 0.0 }).abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Principal square root by the scaled product-form Denman–Beavers iteration
/// (Cheng, Higham, Kenney & Laub 2001, eq. (3.3) with determinant scaling):
///
/// `M₀ = Y₀ = A`; `μ = |det M_k|^{−1/(2n)}`, `Y ← μY`, `M ← μ²M`;
/// `Y_{k+1} = ½ Y_k (I + M_k⁻¹)`, `M_{k+1} = ½ I + ¼ (M_k + M_k⁻¹)`, so `Y_k → A^{1/2}`,
/// `M_k → I`. Returns the root and the iteration count.
fn sqrtm_denman_beavers(a: MatRef<'_, f64>) -> Result<(Mat<f64>, usize), LinalgError> {
    let n = a.nrows();
    let mut y = a.to_owned();
    let mut m = a.to_owned();
    let stop = LOGM_SQRT_TOL * n as f64;
    let mut prev = f64::INFINITY;
    for it in 1..=LOGM_SQRT_MAX_ITER {
        let dist = dist_to_identity(m.as_ref());
        let lu = m.partial_piv_lu();
        let mut minv = lu.inverse();
        if dist > LOGM_SCALING_OFF {
            let u = lu.U();
            let logdet: f64 = (0..n).map(|i| u[(i, i)].abs().ln()).sum();
            let mu = (-logdet / (2.0 * n as f64)).exp();
            if mu.is_finite() && mu > 0.0 {
                y *= faer::Scale(mu);
                m *= faer::Scale(mu * mu);
                minv *= faer::Scale(1.0 / (mu * mu));
            }
        }
        if !minv.is_all_finite() {
            return Err(LinalgError::Singular { what: "logm: Denman–Beavers iterate" });
        }
        let mut ipm = minv.clone();
        for i in 0..n {
            ipm[(i, i)] += 1.0;
        }
        y = (&y * &ipm) * faer::Scale(0.5);
        m = (&m + &minv) * faer::Scale(0.25);
        for i in 0..n {
            m[(i, i)] += 0.5;
        }
        let d = dist_to_identity(m.as_ref());
        // Converged, or stagnating at rounding level after the quadratic phase.
        if d <= stop || (d <= LOGM_SCALING_OFF && d >= prev) {
            return Ok((y, it));
        }
        prev = d;
    }
    Err(LinalgError::NoConvergence {
        what: "logm: Denman–Beavers square root",
        iterations: LOGM_SQRT_MAX_ITER,
    })
}

/// `r_m(X) = Σ_j w_j (I + x_j X)⁻¹ X`, the `[m/m]` Padé approximant of `log(I + X)` in partial
/// fractions (Higham 2001).
fn pade_log1p(x: MatRef<'_, f64>, m: usize) -> Mat<f64> {
    let n = x.nrows();
    let mut r = Mat::<f64>::zeros(n, n);
    for (node, weight) in gauss_legendre_01(m) {
        let mut lhs = x * faer::Scale(node);
        for i in 0..n {
            lhs[(i, i)] += 1.0;
        }
        let s = lhs.partial_piv_lu().solve(x);
        r += s * faer::Scale(weight);
    }
    r
}

/// Gauss–Legendre nodes and weights on `[0, 1]` (Newton's method on the Legendre recurrence;
/// Golub & Welsch 1969 would give the same by an eigenproblem).
pub(crate) fn gauss_legendre_01(m: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(m);
    for i in 1..=m {
        let mut x = (std::f64::consts::PI * (i as f64 - 0.25) / (m as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre(m, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() <= GAUSS_LEGENDRE_NEWTON {
                dp = legendre(m, x).1;
                break;
            }
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out.push(((1.0 + x) / 2.0, w / 2.0));
    }
    out
}

/// `(P_m(x), P_m'(x))` by the three-term recurrence.
fn legendre(m: usize, x: f64) -> (f64, f64) {
    let (mut p0, mut p1) = (1.0, x);
    if m == 0 {
        return (1.0, 0.0);
    }
    for k in 1..m {
        let p2 = ((2 * k + 1) as f64 * x * p1 - k as f64 * p0) / (k + 1) as f64;
        p0 = p1;
        p1 = p2;
    }
    (p1, m as f64 * (x * p1 - p0) / (x * x - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use proptest::prelude::*;
    use testkit::assert_mat_close;
    use testkit::strategies::{random_mat, random_stable, rng, with_spectrum};

    #[test]
    fn theta_table_meets_the_kenney_laub_bound() {
        for &(m, t) in &LOGM_THETA {
            let r: f64 =
                gauss_legendre_01(m as usize).iter().map(|&(x, w)| w * (-t) / (1.0 - x * t)).sum();
            let err = (r - (-t).ln_1p()).abs();
            // θ_m is where the bound reaches the unit roundoff u = ε/2; allow rounding of
            // the f64 evaluation itself (a few ulps of |log(1 − θ)| ≤ 1.3).
            assert!(err <= 4.0 * EPS, "m = {m}: error {err:e} at θ = {t}");
            // And the table is not loose: at 1.5·θ_m the bound is clearly above u.
            let t2 = 1.5 * t;
            if t2 < 0.9 {
                let r2: f64 = gauss_legendre_01(m as usize)
                    .iter()
                    .map(|&(x, w)| w * (-t2) / (1.0 - x * t2))
                    .sum();
                assert!((r2 - (-t2).ln_1p()).abs() > EPS, "m = {m}: θ_m too small");
            }
        }
        // Weights sum to 1 and integrate x² exactly.
        let g = gauss_legendre_01(7);
        assert!((g.iter().map(|p| p.1).sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((g.iter().map(|p| p.1 * p.0 * p.0).sum::<f64>() - 1.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn known_logarithms() {
        // Diagonal.
        let l = logm(mat![[2.0, 0.0], [0.0, 0.5]].as_ref()).unwrap();
        assert_mat_close(
            l.value.as_ref(),
            mat![[2f64.ln(), 0.0], [0.0, 0.5f64.ln()]].as_ref(),
            1e-14,
            0.0,
        );
        // Jordan block: log [[λ, 1], [0, λ]] = [[ln λ, 1/λ], [0, ln λ]].
        let l = logm(mat![[3.0, 1.0], [0.0, 3.0]].as_ref()).unwrap();
        assert_mat_close(
            l.value.as_ref(),
            mat![[3f64.ln(), 1.0 / 3.0], [0.0, 3f64.ln()]].as_ref(),
            1e-14,
            0.0,
        );
        assert!(l.residual < 1e-14);
        // Identity and empty.
        assert_eq!(
            logm(Mat::<f64>::identity(3, 3).as_ref()).unwrap().value,
            Mat::<f64>::zeros(3, 3)
        );
        assert_eq!(logm(Mat::<f64>::zeros(0, 0).as_ref()).unwrap().value.nrows(), 0);
    }

    #[test]
    fn bad_input() {
        assert!(matches!(logm(mat![[1.0, 2.0]].as_ref()), Err(LinalgError::NotSquare { .. })));
        assert!(matches!(logm(mat![[f64::NAN]].as_ref()), Err(LinalgError::NonFinite { .. })));
        assert!(matches!(
            logm(mat![[-1.0, 0.0], [0.0, 1.0]].as_ref()),
            Err(LinalgError::NegativeRealEigenvalue { .. })
        ));
        assert!(matches!(
            logm(mat![[0.0, 1.0], [0.0, 0.0]].as_ref()),
            Err(LinalgError::NegativeRealEigenvalue { .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// log(exp(X)) = X for X with spectrum in the strip |Im λ| < π.
        #[test]
        fn log_of_exp(seed in any::<u64>(), n in 1usize..9) {
            let mut r = rng(seed);
            let x = random_mat(&mut r, n, n) * faer::Scale(0.8);
            let e = crate::expm::expm(x.as_ref()).unwrap().value;
            let l = logm(e.as_ref()).unwrap();
            assert_mat_close(l.value.as_ref(), x.as_ref(), 1e-11, 1e-11);
            prop_assert!(l.residual < 1e-12);
        }

        /// exp(log A) = A for stable-shifted and complex-spectrum matrices.
        #[test]
        fn exp_of_log(seed in any::<u64>(), n in 1usize..7) {
            let mut r = rng(seed);
            let mut a = random_stable(&mut r, n) * faer::Scale(-1.0);
            for i in 0..n { a[(i, i)] += 0.1; }
            let l = logm(a.as_ref()).unwrap();
            prop_assert!(l.residual < 1e-11, "residual {}", l.residual);
            let b = with_spectrum(&mut r, &[0.3], &[(-2.0, 1.0), (0.5, 3.0)]);
            let l = logm(b.as_ref()).unwrap();
            prop_assert!(l.residual < 1e-11, "residual {}", l.residual);
        }
    }
}
