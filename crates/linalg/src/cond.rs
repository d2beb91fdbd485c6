//! 1-norm condition estimation: `rcond₁(A) = 1 / (‖A‖₁ · ‖A⁻¹‖₁)` without forming `A⁻¹`.
//!
//! $$\operatorname{rcond}_1(A) = \frac{1}{\|A\|_1\,\|A^{-1}\|_1}$$
//!
//! The norm of an operator `B` that is only available through products `x ↦ Bx` and
//! `x ↦ Bᵀx` (for `B = A⁻¹`: two triangular solves with an LU factorization) is estimated by
//! Hager's convex-optimization method with Higham's refinements.
//!
//! # References
//!
//! * W. W. Hager, "Condition estimates", *SIAM J. Sci. Stat. Comput.* 5(2):311–316, 1984.
//! * N. J. Higham, "FORTRAN codes for estimating the one-norm of a real or complex matrix,
//!   with applications to condition estimation" (Algorithm 674), *ACM TOMS* 14(4):381–396,
//!   1988 — the method of LAPACK `dlacn2`.
//! * N. J. Higham, *Accuracy and Stability of Numerical Algorithms*, 2nd ed., SIAM 2002,
//!   Algorithm 15.4.

use faer::Mat;
use faer::MatRef;
use faer::linalg::solvers::Solve;

use crate::error::{LinalgError, check_finite, check_square};
use crate::tol::NORM1_EST_MAX_ITER;

/// The 1-norm `‖A‖₁ = max_j Σ_i |a_ij|` (largest absolute column sum) of a real matrix.
///
/// Returns `0.0` for a matrix with no rows or no columns. NaN entries propagate.
///
/// # Example
///
/// ```
/// let a = faer::mat![[1.0, -2.0], [3.0, 4.0]];
/// assert_eq!(linalg::cond::norm1(a.as_ref()), 6.0);
/// ```
pub fn norm1(a: MatRef<'_, f64>) -> f64 {
    let mut best: f64 = 0.0;
    for j in 0..a.ncols() {
        let mut s = 0.0;
        for i in 0..a.nrows() {
            s += a[(i, j)].abs();
        }
        if s > best || s.is_nan() {
            best = s;
        }
    }
    best
}

/// Estimates `‖B‖₁` of an `n×n` linear operator `B` given only through products.
///
/// `apply(x, transpose)` must overwrite the `n×1` column `x` with `B·x` when `transpose` is
/// `false` and with `Bᵀ·x` when it is `true`.
///
/// # Method
///
/// Hager (1984) / Higham (1988) iteration, as LAPACK `dlacn2`: start from `x = (1/n)·𝟙`,
/// alternate `y = Bx`, `ξ = sign(y)`, `z = Bᵀξ` and restart at `x = e_j` with
/// `j = argmax |z_j|`, stopping when the sign vector repeats, the estimate stops growing, or
/// after [`NORM1_EST_MAX_ITER`] probes; finally the estimate is compared with
/// `2‖Bb‖₁/(3n)` for the alternating vector `b_i = (−1)^i (1 + i/(n−1))`, which guards
/// against the counter-examples of the basic method.
///
/// # Numerical aspects
///
/// The result is a lower bound `est ≤ ‖B‖₁` (up to rounding) which is almost always within
/// a factor 3 of the true norm, at the cost of about 4–5 products of each kind. Returns `0.0`
/// for `n = 0`; a non-finite value is returned as is (the caller decides what overflow
/// means).
pub fn estimate_norm1(n: usize, mut apply: impl FnMut(&mut Mat<f64>, bool)) -> f64 {
    if n == 0 {
        return 0.0;
    }
    let nf = n as f64;
    let mut x = Mat::<f64>::from_fn(n, 1, |_, _| 1.0 / nf);
    apply(&mut x, false);
    if n == 1 {
        return x[(0, 0)].abs();
    }
    let mut est = col_norm1(&x);
    if !est.is_finite() {
        return est;
    }
    let mut signs: Vec<f64> = (0..n).map(|i| sign(x[(i, 0)])).collect();
    for i in 0..n {
        x[(i, 0)] = signs[i];
    }
    apply(&mut x, true);
    let mut j = argmax_abs(&x);
    let mut iter = 2;
    loop {
        // x = e_j, y = B x.
        let mut y = Mat::<f64>::zeros(n, 1);
        y[(j, 0)] = 1.0;
        apply(&mut y, false);
        let est_old = est;
        est = col_norm1(&y);
        if !est.is_finite() {
            return est;
        }
        let repeated = (0..n).all(|i| sign(y[(i, 0)]) == signs[i]);
        if repeated || est <= est_old {
            est = est.max(est_old);
            break;
        }
        for i in 0..n {
            signs[i] = sign(y[(i, 0)]);
            y[(i, 0)] = signs[i];
        }
        apply(&mut y, true);
        let j_last = j;
        j = argmax_abs(&y);
        if y[(j_last, 0)].abs() == y[(j, 0)].abs() || iter >= NORM1_EST_MAX_ITER {
            break;
        }
        iter += 1;
    }
    // Alternating-sign probe (Higham 1988, §3).
    let mut b = Mat::<f64>::from_fn(n, 1, |i, _| {
        let mag = 1.0 + i as f64 / (nf - 1.0);
        if i % 2 == 0 { mag } else { -mag }
    });
    apply(&mut b, false);
    let alt = 2.0 * col_norm1(&b) / (3.0 * nf);
    if alt > est || alt.is_nan() { alt } else { est }
}

/// Estimates `‖A⁻¹‖₁` given a solver: `solve(x, transpose)` must overwrite the `n×1` column
/// `x` with `A⁻¹x` (`transpose = false`) or `A⁻ᵀx` (`transpose = true`).
///
/// This is [`estimate_norm1`] applied to `B = A⁻¹`, for reuse by other crates with their own
/// solvers (Lyapunov/Sylvester operators for `sep` estimates, Riccati condition numbers).
///
/// # Example
///
/// ```
/// use faer::linalg::solvers::Solve;
/// let a = faer::mat![[4.0, 1.0], [2.0, 3.0]];
/// let lu = a.partial_piv_lu();
/// let est = linalg::cond::estimate_inverse_norm1(2, |x, t| {
///     if t { lu.solve_transpose_in_place(x.as_mut()) } else { lu.solve_in_place(x.as_mut()) }
/// });
/// // A⁻¹ = [[0.3, -0.1], [-0.2, 0.4]], ‖A⁻¹‖₁ = 0.5.
/// assert!((est - 0.5).abs() < 1e-12);
/// ```
pub fn estimate_inverse_norm1(n: usize, solve: impl FnMut(&mut Mat<f64>, bool)) -> f64 {
    estimate_norm1(n, solve)
}

/// Reciprocal 1-norm condition number estimate `1 / (‖A‖₁ · est‖A⁻¹‖₁)` of a square matrix.
///
/// # Arguments
///
/// * `a` — `n×n`, finite.
///
/// # Errors
///
/// * [`LinalgError::NotSquare`] if `a` is not square.
/// * [`LinalgError::NonFinite`] if `a` has a NaN or infinite entry.
///
/// # Method
///
/// faer's LU with partial pivoting `PA = LU`, then [`estimate_inverse_norm1`] with LU solves
/// (LAPACK `dgecon`). Returns exactly `0.0` when `A = 0`, when `U` has an exactly zero pivot,
/// or when the inverse-norm estimate overflows; returns `1.0` for `n = 0` (as `dgecon`).
///
/// # Numerical aspects
///
/// Since the estimate of `‖A⁻¹‖₁` is a lower bound, the result is an upper bound of the true
/// `rcond₁` and is usually within a factor 3 of it. `rcond ≲ ε` means `A` is singular to
/// working precision.
///
/// # Example
///
/// ```
/// let a = faer::mat![[1.0, 0.0], [0.0, 1e-10]];
/// let r = linalg::cond::rcond1(a.as_ref()).unwrap();
/// assert!((r - 1e-10).abs() < 1e-20);
/// ```
#[doc(alias = "rcond")]
pub fn rcond1(a: MatRef<'_, f64>) -> Result<f64, LinalgError> {
    check_square("rcond1: A", a)?;
    check_finite("rcond1: A", a)?;
    let n = a.nrows();
    if n == 0 {
        return Ok(1.0);
    }
    let anorm = norm1(a);
    if anorm == 0.0 {
        return Ok(0.0);
    }
    let lu = a.partial_piv_lu();
    let u = lu.U();
    if (0..n).any(|i| u[(i, i)] == 0.0) {
        return Ok(0.0);
    }
    let inv_norm = estimate_inverse_norm1(n, |x, transpose| {
        if transpose {
            lu.solve_transpose_in_place(x.as_mut());
        } else {
            lu.solve_in_place(x.as_mut());
        }
    });
    if !inv_norm.is_finite() || inv_norm == 0.0 {
        return Ok(0.0);
    }
    Ok(1.0 / anorm / inv_norm)
}

/// `sign(v)` with `sign(0) = +1`, as Fortran's `SIGN(1, v)`.
fn sign(v: f64) -> f64 {
    if v >= 0.0 { 1.0 } else { -1.0 }
}

/// 1-norm of a column.
fn col_norm1(x: &Mat<f64>) -> f64 {
    (0..x.nrows()).map(|i| x[(i, 0)].abs()).sum()
}

/// Index of the entry of largest magnitude (first one on ties).
fn argmax_abs(x: &Mat<f64>) -> usize {
    let mut best = 0;
    for i in 1..x.nrows() {
        if x[(i, 0)].abs() > x[(best, 0)].abs() {
            best = i;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::DenseSolveCore;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, rng};

    fn exact_rcond(a: MatRef<'_, f64>) -> f64 {
        let inv = a.partial_piv_lu().inverse();
        1.0 / (norm1(a) * norm1(inv.as_ref()))
    }

    #[test]
    fn norm1_of_small_matrices() {
        let a = faer::mat![[1.0, -7.0, 0.5], [-2.0, 1.0, 0.5]];
        assert_eq!(norm1(a.as_ref()), 8.0);
        assert_eq!(norm1(Mat::<f64>::zeros(0, 3).as_ref()), 0.0);
        assert_eq!(norm1(Mat::<f64>::zeros(3, 0).as_ref()), 0.0);
    }

    #[test]
    fn estimator_is_exact_on_explicit_matrices() {
        // For diagonal and for nonnegative matrices Hager's first step is already exact.
        let mut g = rng(7);
        for n in [1, 2, 3, 8] {
            let b = Mat::<f64>::from_fn(n, n, |i, j| {
                (random_mat(&mut g, 1, 1)[(0, 0)] + 1.0) * (1 + i + j) as f64
            });
            let est = estimate_norm1(n, |x, t| {
                let y = if t { b.transpose() * &*x } else { &b * &*x };
                *x = y;
            });
            let exact = norm1(b.as_ref());
            assert!((est - exact).abs() <= 1e-12 * exact, "n={n}: {est} vs {exact}");
        }
    }

    #[test]
    fn estimator_of_empty_operator_is_zero() {
        assert_eq!(estimate_norm1(0, |_, _| {}), 0.0);
    }

    #[test]
    fn rcond_of_identity_and_diagonal() {
        let i = Mat::<f64>::identity(5, 5);
        assert!((rcond1(i.as_ref()).unwrap() - 1.0).abs() < 1e-15);
        let d =
            Mat::<f64>::from_fn(4, 4, |i, j| if i == j { 10f64.powi(-(i as i32)) } else { 0.0 });
        let r = rcond1(d.as_ref()).unwrap();
        assert!((r - 1e-3).abs() < 1e-15, "{r}");
    }

    #[test]
    fn rcond_of_singular_and_nearly_singular() {
        let z = Mat::<f64>::zeros(3, 3);
        assert_eq!(rcond1(z.as_ref()).unwrap(), 0.0);
        // Exactly singular with an exact zero pivot.
        let s = faer::mat![[1.0, 2.0], [2.0, 4.0]];
        assert_eq!(rcond1(s.as_ref()).unwrap(), 0.0);
        // Nearly singular: rank-one plus a tiny perturbation.
        let mut g = rng(11);
        let u = random_mat(&mut g, 6, 1);
        let v = random_mat(&mut g, 1, 6);
        let a = &u * &v + random_mat(&mut g, 6, 6) * 1e-12;
        let r = rcond1(a.as_ref()).unwrap();
        assert!(r < 1e-9, "rcond {r} not small");
    }

    #[test]
    fn rcond_of_empty_is_one() {
        assert_eq!(rcond1(Mat::<f64>::zeros(0, 0).as_ref()).unwrap(), 1.0);
    }

    #[test]
    fn rcond_rejects_bad_input() {
        let a = Mat::<f64>::zeros(2, 3);
        assert_eq!(
            rcond1(a.as_ref()),
            Err(LinalgError::NotSquare { what: "rcond1: A", rows: 2, cols: 3 })
        );
        let mut b = Mat::<f64>::identity(3, 3);
        b[(1, 2)] = f64::NAN;
        assert_eq!(
            rcond1(b.as_ref()),
            Err(LinalgError::NonFinite { what: "rcond1: A", row: 1, col: 2 })
        );
    }

    #[test]
    fn hilbert_matrix_is_ill_conditioned() {
        // κ₁(H₈) ≈ 3.4e10.
        let h = Mat::<f64>::from_fn(8, 8, |i, j| 1.0 / (i + j + 1) as f64);
        let r = rcond1(h.as_ref()).unwrap();
        let exact = exact_rcond(h.as_ref());
        assert!(r >= exact * (1.0 - 1e-6) && r <= 3.0 * exact, "{r} vs {exact}");
        assert!(r < 1e-9);
    }

    #[test]
    fn rcond_within_factor_three_on_random_matrices() {
        // Higham (1988) reports the estimate is "almost always" within a factor 3; it has no
        // worst-case bound (there are counter-examples for any such method). Over a fixed
        // sample of 1000 random matrices, require 99 % within a factor 3.
        let mut within = 0;
        let total = 1000;
        for seed in 0..total {
            let mut g = rng(seed);
            let n = 1 + (seed as usize % 12);
            let a = random_mat(&mut g, n, n);
            let exact = exact_rcond(a.as_ref());
            let r = rcond1(a.as_ref()).unwrap();
            assert!(r >= exact * (1.0 - 1e-8), "seed {seed}: r={r} below exact {exact}");
            if r <= 3.0 * exact {
                within += 1;
            }
        }
        assert!(within * 100 >= total * 99, "only {within}/{total} within a factor 3");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn rcond_is_an_upper_bound_of_the_true_value(seed in any::<u64>(), n in 1usize..=12) {
            let mut g = rng(seed);
            let a = random_mat(&mut g, n, n);
            let exact = exact_rcond(a.as_ref());
            let r = rcond1(a.as_ref()).unwrap();
            // The estimate of ‖A⁻¹‖ is a lower bound (it is ‖A⁻¹x‖₁ for a unit x), so rcond
            // is an upper bound …
            prop_assert!(r >= exact * (1.0 - 1e-8), "r={r} below exact {exact}");
            // … and not far off (factor 3 "almost always"; 10 never seen in 20 000 trials).
            prop_assert!(r <= 10.0 * exact, "r={r} vs exact {exact}");
        }
    }
}
