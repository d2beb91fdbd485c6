//! Continuous algebraic Riccati equation by the ordered real Schur form of the Hamiltonian
//! matrix (Laub's Schur method).
//!
//! $$A^\top X + XA - XGX + Q = 0,\qquad
//!   H = \begin{pmatrix} A & -G \\ -Q & -A^\top \end{pmatrix}$$
//!
//! The real Schur form `H = U T Uᵀ` is reordered so that the `n` eigenvalues with `Re λ < 0`
//! lead; the first `n` Schur vectors `[U₁₁; U₂₁]` span the stable invariant subspace, which
//! is the graph of the stabilizing solution: `X = U₂₁ U₁₁⁻¹`. Before the Schur form `G` and
//! `Q` are balanced by the scalar `σ = √(‖Q‖_F/‖G‖_F)` (`X = σX̂`, SLICOT `SB02MD` with
//! SCAL = 'G'), which leaves the spectrum unchanged and makes the off-diagonal blocks of
//! `H` equally large.
//!
//! # References
//!
//! * A. J. Laub, "A Schur method for solving algebraic Riccati equations", *IEEE Trans.
//!   Autom. Control* 24(6):913–921, 1979.
//! * SLICOT `SB02MD` (the same method, with the same scaling and `RCOND` of `U₁₁`).

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};

use crate::check;
use crate::error::RiccatiError;
use crate::tol::{EPS, IMAG_AXIS_FACTOR, SINGULAR_U11_FACTOR, or_default};

/// Stabilizing solution of `AᵀX + XA − XGX + Q = 0` for symmetric `G`, `Q` (checked by the
/// caller) and the reciprocal condition number of `U₁₁`.
///
/// `imag_axis_tol ≤ 0` selects the default `IMAG_AXIS_FACTOR · 2n · ε · ‖H‖₁`; it is
/// interpreted relative to `‖H‖₁` when positive (`|Re λ| ≤ imag_axis_tol · ‖H‖₁`).
pub(crate) fn solve(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    imag_axis_tol: f64,
) -> Result<(Mat<f64>, f64), RiccatiError> {
    let n = a.nrows();
    if n == 0 {
        return Ok((Mat::zeros(0, 0), 1.0));
    }
    let gn = check::frob(g);
    let qn = check::frob(q);
    let sigma = if gn > 0.0 && qn > 0.0 { (qn / gn).sqrt() } else { 1.0 };
    let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            h[(i, j)] = a[(i, j)];
            h[(i, j + n)] = -sigma * g[(i, j)];
            h[(i + n, j)] = -q[(i, j)] / sigma;
            h[(i + n, j + n)] = -a[(j, i)];
        }
    }
    let hnorm = linalg::cond::norm1(h.as_ref());
    let margin = or_default(imag_axis_tol, IMAG_AXIS_FACTOR * (2 * n) as f64 * EPS) * hnorm;
    let mut schur = linalg::schur::real_schur(h.as_ref())?;
    check_imaginary_axis(&schur.eigenvalues(), margin)?;
    let m = linalg::schur::reorder_real_schur(&mut schur, linalg::schur::stable_continuous)?;
    let z = &schur.z;
    let u11 = z.submatrix(0, 0, n, n);
    let u21 = z.submatrix(n, 0, n, n);
    let rcond = linalg::cond::rcond1(u11)?;
    if m != n || rcond <= SINGULAR_U11_FACTOR * EPS {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable: m, n });
    }
    // X U₁₁ = U₂₁  ⇔  U₁₁ᵀ Xᵀ = U₂₁ᵀ.
    let lu = u11.transpose().partial_piv_lu();
    let xt = lu.solve(u21.transpose());
    let mut x = Mat::from_fn(n, n, |i, j| sigma * xt[(j, i)]);
    check::symmetrize(&mut x);
    Ok((x, rcond))
}

/// Errors with [`RiccatiError::ImaginaryAxisEigenvalues`] if some `|Re λ| ≤ margin`,
/// naming the eigenvalue closest to the axis.
pub(crate) fn check_imaginary_axis(eigs: &[c64], margin: f64) -> Result<(), RiccatiError> {
    let mut count = 0;
    let mut closest: Option<c64> = None;
    for &l in eigs {
        if l.re.abs() <= margin || l.re.is_nan() {
            count += 1;
            if closest.is_none_or(|c| l.re.abs() < c.re.abs()) {
                closest = Some(l);
            }
        }
    }
    match closest {
        Some(eigenvalue) => {
            Err(RiccatiError::ImaginaryAxisEigenvalues { eigenvalue, margin, count })
        }
        None => Ok(()),
    }
}
