//! Continuous algebraic Riccati equation by the ordered real Schur form of the Hamiltonian
//! matrix (Laub's Schur method).
//!
//! $$A^\top X + XA - XGX + Q = 0,\qquad
//!   H = \begin{pmatrix} A & -G \\ -Q & -A^\top \end{pmatrix}$$
//!
//! The real Schur form `H = U T Uᵀ` is reordered so that the `n` eigenvalues with `Re λ < 0`
//! lead; the first `n` Schur vectors `[U₁₁; U₂₁]` span the stable invariant subspace, which
//! is the graph of the stabilizing solution: `X = U₂₁ U₁₁⁻¹`.
//!
//! Before the Schur form the Hamiltonian is scaled twice, both times by symplectic
//! similarities that keep its structure and spectrum: `G` and `Q` by the scalar
//! `σ = √(‖Q‖_F/‖G‖_F)` (SLICOT `SB02MD` with SCAL = 'G', `X = σX̂`), then by the diagonal
//! symplectic balancing `diag(D, D⁻¹)` of Benner (2001) ([`crate::hamiltonian_balance`],
//! `X̂ = D⁻¹X̃D⁻¹`). After the reordering (whose block swaps pass the Bai–Demmel stability
//! tests, [`linalg::schur::reorder_real_schur`]) the leading block is checked to hold exactly
//! the `n` stable eigenvalues. `X̃` is computed from the transposed system `U₁₁ᵀX̃ = U₂₁ᵀ`
//! (one LU of `U₁₁ᵀ` with partial pivoting, the solution being symmetric) and symmetrized.
//!
//! # References
//!
//! * A. J. Laub, "A Schur method for solving algebraic Riccati equations", *IEEE Trans.
//!   Autom. Control* 24(6):913–921, 1979.
//! * SLICOT `SB02MD` (the same method, with the same scalar scaling and `RCOND` of `U₁₁`).
//! * P. Benner, "Symplectic balancing of Hamiltonian matrices", *SIAM J. Sci. Comput.*
//!   22(5):1885–1904, 2001.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};

use crate::check;
use crate::error::RiccatiError;
use crate::hamiltonian_balance::{scale, symplectic_balance};
use crate::tol::{EPS, IMAG_AXIS_FACTOR, or_default};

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
    let gs = Mat::from_fn(n, n, |i, j| sigma * g[(i, j)]);
    let qs = Mat::from_fn(n, n, |i, j| q[(i, j)] / sigma);
    let d = symplectic_balance(a, gs.as_ref(), qs.as_ref());
    let ab = scale(a, &d, true, false);
    let gb = scale(gs.as_ref(), &d, true, true);
    let qb = scale(qs.as_ref(), &d, false, false);
    let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            h[(i, j)] = ab[(i, j)];
            h[(i, j + n)] = -gb[(i, j)];
            h[(i + n, j)] = -qb[(i, j)];
            h[(i + n, j + n)] = -ab[(j, i)];
        }
    }
    let hnorm = linalg::cond::norm1(h.as_ref());
    let margin = or_default(imag_axis_tol, IMAG_AXIS_FACTOR * (2 * n) as f64 * EPS) * hnorm;
    let mut schur = linalg::schur::real_schur(h.as_ref())?;
    check_imaginary_axis(&schur.eigenvalues(), margin)?;
    let m = linalg::schur::reorder_real_schur(&mut schur, linalg::schur::stable_continuous)?;
    // The reordering is trusted only if it did what was asked: the leading n×n block holds
    // the stable eigenvalues, the trailing one the antistable ones.
    let eigs = schur.eigenvalues();
    let stable_lead = eigs[..m.min(2 * n)].iter().all(|l| l.re < 0.0);
    let antistable_tail = eigs[m.min(2 * n)..].iter().all(|l| l.re > 0.0);
    let z = &schur.z;
    let u11 = z.submatrix(0, 0, n, n);
    let u21 = z.submatrix(n, 0, n, n);
    let rcond = linalg::cond::rcond1(u11)?;
    let stable = eigs.iter().filter(|l| l.re < 0.0).count();
    // rcond(U₁₁) ≤ ε (SB02MD's INFO = 5) is not final here: X is formed anyway and the
    // callers keep it only if Newton refinement makes it stabilizing with a small residual
    // (see `SINGULAR_U11_FACTOR`); an exactly singular or non-finite basis is final.
    if m != n || !stable_lead || !antistable_tail || rcond.is_nan() || rcond <= 0.0 {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable, n });
    }
    // X̃ U₁₁ = U₂₁  ⇔  U₁₁ᵀ X̃ᵀ = U₂₁ᵀ.
    let lu = u11.transpose().partial_piv_lu();
    let xt = lu.solve(u21.transpose());
    // X = σ D⁻¹ X̃ D⁻¹ (X̃ᵀ = X̃ in exact arithmetic).
    let mut x = Mat::from_fn(n, n, |i, j| sigma * xt[(j, i)] / (d[i] * d[j]));
    check::symmetrize(&mut x);
    if check::finite("X", x.as_ref()).is_err() {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable, n });
    }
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
