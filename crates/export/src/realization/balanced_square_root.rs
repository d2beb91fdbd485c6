//! Balanced realization by the square-root method:
//!
//! $$ W_c = L_c L_c^\top,\quad W_o = L_o L_o^\top,\quad L_o^\top L_c = U \Sigma V^\top,\quad
//!    T = L_c V \Sigma^{-1/2},\quad T^{-1} = \Sigma^{-1/2} U^\top L_o^\top, $$
//!
//! so that the new Gramians are `T⁻¹W_cT⁻ᵀ = TᵀW_oT = Σ = diag(σ₁ ≥ … ≥ σ_n)`, the Hankel
//! singular values.
//!
//! Method: Laub, Heath, Paige & Ward, "Computation of system balancing transformations and
//! other applications of simultaneous diagonalization algorithms", *IEEE TAC* 32(2), 1987;
//! Tombs & Postlethwaite, *Int. J. Control* 46(4), 1987. The Cholesky factors come from
//! Hammarling's method (`riccati::gram_c_cholesky`/`gram_o_cholesky`, or the discrete
//! `dgram_*` for a sampled controller), so the Gramians themselves (whose condition number
//! is the square of their factors') are never formed.
//!
//! Finite-precision motivation: a balanced realization minimizes a weighted sum of the
//! sensitivities of the transfer function to coefficient perturbations among all
//! realizations of comparable "L₂-scaling" (Mullis & Roberts, "Synthesis of minimum
//! roundoff noise fixed point digital filters", *IEEE Trans. Circuits Syst.* 23(9), 1976;
//! Gevers & Li 1993, ch. 6); every state is as controllable as it is observable, so no state
//! carries a tiny signal amplified by a huge output coefficient.

use faer::Mat;
use statespace::{Ss, Time};

use crate::error::{ExportError, Result};
use crate::tol;

/// The balancing transformation of a stable, minimal model.
pub(crate) struct BalancedForm {
    /// `T` (old state = `T` · new state).
    pub(crate) t: Mat<f64>,
    /// `T⁻¹`.
    pub(crate) t_inv: Mat<f64>,
    /// Hankel singular values, decreasing.
    pub(crate) hsv: Vec<f64>,
    /// Relative residuals of the two Lyapunov equations (controllability, observability).
    pub(crate) gramian_residuals: [f64; 2],
}

/// Computes the balancing transformation of the stable model `sys` (see the module doc).
///
/// # Errors
/// * [`ExportError::Riccati`] with `Unstable` when `A` is not stable (the caller checks
///   stability first and falls back to modal form).
/// * [`ExportError::NotMinimal`] when `σ_n ≤ MINIMALITY_FACTOR·n·ε·σ₁`.
pub(crate) fn balance(sys: &Ss) -> Result<BalancedForm> {
    let n = sys.nstates();
    let (lc, lo) = match sys.time() {
        Time::Continuous => (
            riccati::gram_c_cholesky(sys.a(), sys.b())?,
            riccati::gram_o_cholesky(sys.a(), sys.c())?,
        ),
        Time::Discrete { .. } => (
            riccati::dgram_c_cholesky(sys.a(), sys.b())?,
            riccati::dgram_o_cholesky(sys.a(), sys.c())?,
        ),
    };
    if n == 0 {
        return Ok(BalancedForm {
            t: Mat::zeros(0, 0),
            t_inv: Mat::zeros(0, 0),
            hsv: Vec::new(),
            gramian_residuals: [lc.residual, lo.residual],
        });
    }
    let h = lo.u.transpose() * &lc.u;
    let svd = h.svd().map_err(|_| {
        ExportError::Linalg(linalg::LinalgError::NoConvergence {
            what: "SVD (balancing)",
            iterations: 0,
        })
    })?;
    let (u, s, v) = (svd.U(), svd.S(), svd.V());
    let hsv: Vec<f64> = (0..n).map(|i| s[i]).collect();
    let (smax, smin) = (hsv[0], hsv[n - 1]);
    let threshold = tol::MINIMALITY_FACTOR * n as f64 * tol::EPS;
    if smin.is_nan() || smin <= threshold * smax {
        return Err(ExportError::NotMinimal {
            sigma_min: smin,
            sigma_max: smax,
            tolerance: threshold,
        });
    }
    let isq: Vec<f64> = hsv.iter().map(|x| 1.0 / x.sqrt()).collect();
    let mut t = &lc.u * v;
    let mut t_inv = u.transpose() * lo.u.transpose();
    for k in 0..n {
        for i in 0..n {
            t[(i, k)] *= isq[k];
            t_inv[(k, i)] *= isq[k];
        }
    }
    Ok(BalancedForm { t, t_inv, hsv, gramian_residuals: [lc.residual, lo.residual] })
}
