//! Small dense kernels on complex matrices shared by the bounds: Hermitian functions by
//! eigendecomposition (square root, exponential), σ̄ and ρ.

use crate::error::DscaleError;
use crate::tol;
use faer::{Mat, MatRef, Side, c64};

/// Checks that every entry of `m` is finite.
pub(crate) fn check_finite(what: &'static str, m: MatRef<'_, c64>) -> Result<(), DscaleError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            let z = m[(i, j)];
            if !z.re.is_finite() || !z.im.is_finite() {
                return Err(DscaleError::NonFinite { what, row: i, col: j });
            }
        }
    }
    Ok(())
}

/// (X + Xᴴ)/2.
pub(crate) fn hermitian_part(x: MatRef<'_, c64>) -> Mat<c64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| (x[(i, j)] + x[(j, i)].conj()) * 0.5)
}

/// f(X) = U f(Λ) Uᴴ for a Hermitian X (its Hermitian part is used).
pub(crate) fn hermitian_fn(
    x: MatRef<'_, c64>,
    f: impl Fn(f64) -> f64,
) -> Result<Mat<c64>, DscaleError> {
    let n = x.nrows();
    if n == 1 {
        return Ok(Mat::from_fn(1, 1, |_, _| c64::new(f(x[(0, 0)].re), 0.0)));
    }
    let h = hermitian_part(x);
    let evd = h
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| DscaleError::Decomposition { what: "Hermitian eigendecomposition" })?;
    let u = evd.U();
    let s = evd.S();
    let mut us = u.to_owned();
    for k in 0..n {
        let fk = f(s[k].re);
        for i in 0..n {
            us[(i, k)] *= fk;
        }
    }
    Ok(us * u.adjoint())
}

/// Eigenvalues (ascending) of the Hermitian part of `x`.
pub(crate) fn hermitian_eigenvalues(x: MatRef<'_, c64>) -> Result<Vec<f64>, DscaleError> {
    if x.nrows() == 1 {
        return Ok(vec![x[(0, 0)].re]);
    }
    hermitian_part(x)
        .self_adjoint_eigenvalues(Side::Lower)
        .map_err(|_| DscaleError::Decomposition { what: "Hermitian eigenvalues" })
}

/// Principal square root of a Hermitian positive semidefinite X, with eigenvalues floored at
/// `HERMITIAN_FLOOR·λ_max` so that the result is invertible.
pub(crate) fn psd_sqrt(x: MatRef<'_, c64>) -> Result<Mat<c64>, DscaleError> {
    let ev = hermitian_eigenvalues(x)?;
    let lmax = ev.last().copied().unwrap_or(0.0).max(0.0);
    let floor = if lmax > 0.0 { tol::HERMITIAN_FLOOR * lmax } else { 1.0 };
    hermitian_fn(x, |l| l.max(floor).sqrt())
}

/// Largest singular value (0 for an empty matrix).
pub(crate) fn sigma_max(m: MatRef<'_, c64>) -> Result<f64, DscaleError> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(0.0);
    }
    let s = m.singular_values().map_err(|_| DscaleError::Decomposition { what: "SVD" })?;
    Ok(s.first().copied().unwrap_or(0.0))
}

/// Spectral radius of a square matrix.
pub(crate) fn spectral_radius(m: MatRef<'_, c64>) -> Result<f64, DscaleError> {
    if m.nrows() == 0 {
        return Ok(0.0);
    }
    let ev = m.eigenvalues().map_err(|_| DscaleError::Decomposition { what: "eigenvalues" })?;
    Ok(ev.iter().map(|z| z.norm()).fold(0.0, f64::max))
}
