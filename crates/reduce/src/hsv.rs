//! Hankel singular values by the square-root method.
//!
//! $$W_c = SS^\top,\quad W_o = RR^\top,\quad R^\top S = U\Sigma V^\top,\quad
//!   \sigma_i = \Sigma_{ii} = \sqrt{\lambda_i(W_cW_o)}$$
//!
//! The Cholesky factors `S`, `R` of the controllability and observability Gramians come
//! directly from Hammarling's method ([`riccati::gram_c_cholesky`],
//! [`riccati::gram_o_cholesky`], or the discrete versions), and the Hankel singular values are
//! the singular values of `RᵀS`. The product `W_cW_o` is never formed: its eigenvalues are
//! the squares `σᵢ²`, so forming it would lose every `σᵢ` below `√ε·σ₁`.
//!
//! # References
//!
//! * A. J. Laub, M. T. Heath, C. C. Paige, R. C. Ward, "Computation of system balancing
//!   transformations and other applications of simultaneous diagonalization algorithms",
//!   *IEEE Trans. Autom. Control* 32(2):115–122, 1987.
//! * M. S. Tombs, I. Postlethwaite, "Truncated balanced realization of a stable non-minimal
//!   state-space system", *Int. J. Control* 46(4):1319–1330, 1987.
//! * SLICOT `AB13AD` (Hankel norm) and `AB09AX` (the same factors).

use faer::Mat;
use statespace::{Ss, Time};

use crate::error::ReduceError;
use crate::tol::{EPS, HSV_ZERO_FACTOR, or_default};

/// Hankel singular values of a stable system with the square-root factors they came from.
#[derive(Debug, Clone)]
pub struct HankelSingularValues {
    /// The Hankel singular values `σ₁ ≥ σ₂ ≥ … ≥ σₙ ≥ 0` (one per state).
    pub values: Vec<f64>,
    /// Number of values above [`zero_tol`](Self::zero_tol): the order of a minimal
    /// realization to working precision.
    pub minimal_order: usize,
    /// The threshold below which a value counts as zero
    /// ([`HSV_ZERO_FACTOR`]`·n·ε·σ₁` unless the caller gave one).
    pub zero_tol: f64,
    /// Upper-triangular `S` with `W_c = SSᵀ` (`n×n`).
    pub controllability_factor: Mat<f64>,
    /// Upper-triangular `R` with `W_o = RRᵀ` (`n×n`).
    pub observability_factor: Mat<f64>,
    /// Left singular vectors `U` of `RᵀS = UΣVᵀ` (`n×n`, columns in the order of `values`).
    pub u: Mat<f64>,
    /// Right singular vectors `V` of `RᵀS = UΣVᵀ` (`n×n`).
    pub v: Mat<f64>,
    /// Relative residuals of the two Lyapunov equations solved by the factors
    /// (controllability, observability), as reported by `riccati`.
    pub gramian_residuals: [f64; 2],
}

impl HankelSingularValues {
    /// The Hankel norm `‖G‖_H = σ₁` (0 without states).
    pub fn hankel_norm(&self) -> f64 {
        self.values.first().copied().unwrap_or(0.0)
    }
}

/// Hankel singular values of a stable system (MATLAB `hsvd`), by the square-root method.
///
/// $$\sigma_i(G) = \sqrt{\lambda_i(W_cW_o)} = \sigma_i(R^\top S)$$
///
/// # Arguments
///
/// * `sys` — a stable model (Hurwitz `A` in continuous time, Schur-stable `A` in discrete
///   time). For an unstable model, split it first with [`crate::split::stable_antistable`].
/// * `zero_tol` — values `≤ zero_tol` count as zero; `0.0` selects the default
///   [`HSV_ZERO_FACTOR`]`·n·ε·σ₁` (SLICOT `AB09AD`'s `TOL2`).
///
/// # Errors
///
/// * [`ReduceError::Riccati`] wrapping [`riccati::RiccatiError::Unstable`] (naming the
///   eigenvalue) if `A` is not stable, or a Schur-form failure.
/// * [`ReduceError::SvdNoConvergence`] if the SVD of `RᵀS` fails.
/// * [`ReduceError::InvalidOption`] for a negative or NaN `zero_tol`.
///
/// # Method
///
/// Hammarling's method for the Cholesky factors, then an SVD of `RᵀS` (Laub, Heath, Paige &
/// Ward 1987). `O(n³)`.
///
/// # Numerical aspects
///
/// The values have absolute errors of a modest multiple of `ε·σ₁·(residual growth)`; values
/// far below `σ₁` are as accurate as the factors are, which is what makes the square-root
/// balancing of [`crate::balanced_truncation()`] reliable.
///
/// # Example
///
/// ```
/// use faer::mat;
/// use statespace::Ss;
/// // G(s) = 1/(s + 1): Wc = Wo = 1/2, so σ₁ = 1/2.
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let h = reduce::hsvd(&g, 0.0).unwrap();
/// assert!((h.values[0] - 0.5).abs() < 1e-15);
/// ```
#[doc(alias = "hankel_singular_values")]
pub fn hsvd(sys: &Ss, zero_tol: f64) -> Result<HankelSingularValues, ReduceError> {
    if zero_tol.is_nan() || zero_tol < 0.0 {
        return Err(ReduceError::InvalidOption {
            what: "zero_tol",
            detail: format!("must be ≥ 0 (0 selects the default), got {zero_tol}"),
        });
    }
    let n = sys.nstates();
    let (fc, fo) = match sys.time() {
        Time::Continuous => (
            riccati::gram_c_cholesky(sys.a(), sys.b())?,
            riccati::gram_o_cholesky(sys.a(), sys.c())?,
        ),
        Time::Discrete { .. } => (
            riccati::dgram_c_cholesky(sys.a(), sys.b())?,
            riccati::dgram_o_cholesky(sys.a(), sys.c())?,
        ),
    };
    let s = fc.u;
    let r = fo.u;
    if n == 0 {
        return Ok(HankelSingularValues {
            values: Vec::new(),
            minimal_order: 0,
            zero_tol: 0.0,
            controllability_factor: s,
            observability_factor: r,
            u: Mat::zeros(0, 0),
            v: Mat::zeros(0, 0),
            gramian_residuals: [fc.residual, fo.residual],
        });
    }
    let m = r.transpose() * &s;
    let svd = m.svd().map_err(|_| ReduceError::SvdNoConvergence { what: "RᵀS" })?;
    let sv: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    // Sort descending (with the vectors) whatever order the SVD returned.
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&i, &j| sv[j].total_cmp(&sv[i]));
    let values: Vec<f64> = idx.iter().map(|&i| sv[i].max(0.0)).collect();
    let u = Mat::from_fn(n, n, |i, j| svd.U()[(i, idx[j])]);
    let v = Mat::from_fn(n, n, |i, j| svd.V()[(i, idx[j])]);
    let sigma1 = values[0];
    let zero_tol = or_default(zero_tol, HSV_ZERO_FACTOR * n as f64 * EPS * sigma1);
    let minimal_order = values.iter().filter(|&&x| x > zero_tol).count();
    Ok(HankelSingularValues {
        values,
        minimal_order,
        zero_tol,
        controllability_factor: s,
        observability_factor: r,
        u,
        v,
        gramian_residuals: [fc.residual, fo.residual],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use testkit::strategies::{random_mat, random_stable, rng};

    #[test]
    fn first_order_and_diagonal() {
        // G = diag(1/(s+1), 2/(s+3)): σ = 1/2 and 2·2/(2·3)·... each first-order k/(s+a) has
        // σ = |k|/(2a) with b = 1, c = k.
        let a = mat![[-1.0, 0.0], [0.0, -3.0]];
        let b = mat![[1.0], [1.0]];
        let c = mat![[1.0, 6.0]];
        let g = Ss::new(a, b, c, mat![[0.0]]).unwrap();
        let h = hsvd(&g, 0.0).unwrap();
        // Wc = [[1/2, 1/4], [1/4, 1/6]], Wo = [[1/2, 3/2], [3/2, 6]]: check σ² = eig(WcWo).
        let wc = mat![[0.5, 0.25], [0.25, 1.0 / 6.0]];
        let wo = mat![[0.5, 1.5], [1.5, 6.0]];
        let p = &wc * &wo;
        let tr: f64 = p[(0, 0)] + p[(1, 1)];
        let det: f64 = p[(0, 0)] * p[(1, 1)] - p[(0, 1)] * p[(1, 0)];
        let disc: f64 = (tr * tr / 4.0 - det).sqrt();
        let l1 = (tr / 2.0 + disc).sqrt();
        let l2 = (tr / 2.0 - disc).sqrt();
        assert!((h.values[0] - l1).abs() < 1e-14 * l1);
        assert!((h.values[1] - l2).abs() < 1e-12 * l1);
        assert_eq!(h.minimal_order, 2);
    }

    #[test]
    fn factors_reproduce_gramians() {
        let mut r = rng(7);
        let a = random_stable(&mut r, 6);
        let b = random_mat(&mut r, 6, 2);
        let c = random_mat(&mut r, 3, 6);
        let g = Ss::new(a.clone(), b.clone(), c.clone(), Mat::zeros(3, 2)).unwrap();
        let h = hsvd(&g, 0.0).unwrap();
        let s = &h.controllability_factor;
        let wc = s * s.transpose();
        let res = &a * &wc + &wc * a.transpose() + &b * b.transpose();
        assert!(res.norm_l2() < 1e-12 * (1.0 + wc.norm_l2()));
        // U Σ Vᵀ = RᵀS.
        let sig = Mat::from_fn(6, 6, |i, j| if i == j { h.values[i] } else { 0.0 });
        let back = &h.u * &sig * h.v.transpose();
        let m = h.observability_factor.transpose() * s;
        testkit::approx::assert_mat_close(back.as_ref(), m.as_ref(), 1e-12, 1e-12);
        assert!(h.values.windows(2).all(|w| w[0] >= w[1]));
    }

    #[test]
    fn unstable_and_bad_tol_are_errors() {
        let g = Ss::new(mat![[1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        assert!(matches!(hsvd(&g, 0.0), Err(ReduceError::Riccati(_))));
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        assert!(matches!(hsvd(&g, -1.0), Err(ReduceError::InvalidOption { .. })));
        assert!(matches!(hsvd(&g, f64::NAN), Err(ReduceError::InvalidOption { .. })));
    }

    #[test]
    fn discrete_first_order() {
        // x+ = a x + u, y = x: Wc = Wo = 1/(1−a²), σ = 1/(1−a²).
        let g = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        let h = hsvd(&g, 0.0).unwrap();
        assert!((h.values[0] - 1.0 / 0.75).abs() < 1e-14);
    }

    #[test]
    fn uncontrollable_mode_has_zero_hsv() {
        let a = mat![[-1.0, 0.0], [0.0, -2.0]];
        let g = Ss::new(a, mat![[1.0], [0.0]], mat![[1.0, 1.0]], mat![[0.0]]).unwrap();
        let h = hsvd(&g, 0.0).unwrap();
        assert_eq!(h.minimal_order, 1);
        assert!(h.values[1] <= h.zero_tol);
    }
}
