//! Continuous Lyapunov equation `AX + XAᵀ + Q = 0` by the Bartels–Stewart algorithm.
//!
//! $$AX + XA^\top + Q = 0$$
//!
//! With the real Schur form `A = U T Uᵀ` the equation becomes `T Y + Y Tᵀ = −Uᵀ Q U`,
//! `X = U Y Uᵀ`. Writing `Y = W J` with the reversal permutation `J`, `Tᵀ` turns into the
//! upper quasi-triangular `R = J Tᵀ J` and the equation into the quasi-triangular Sylvester
//! equation `T W + W R = −Uᵀ Q U J` (the form in which the `sep` estimate is computed). The
//! solution itself is computed by the recursive blocked kernels of
//! [`crate::sylvester_recursive`] directly on `T Y + Y Tᵀ = −Uᵀ Q U`, the symmetric one
//! (one off-diagonal block per split, half the flops) when `Q` is symmetric.
//!
//! # References
//!
//! * R. H. Bartels and G. W. Stewart, "Algorithm 432: Solution of the matrix equation
//!   AX + XB = C", *Comm. ACM* 15(9):820–826, 1972.
//! * SLICOT `SB03MD` (DICO = 'C'), which uses the same Schur-form recurrence.

use faer::{Mat, MatRef};

use crate::check;
use crate::error::RiccatiError;
use crate::sylvester_bartels_stewart::sep_estimate;
use crate::sylvester_recursive::{solve_lyapunov, solve_sylvester};
use crate::tol::EPS;

/// Solution of a Lyapunov (or Stein) equation with its diagnostics.
#[derive(Debug, Clone)]
pub struct LyapunovSolution {
    /// The solution `X` (`n×n`); symmetric (exactly, after symmetrization) when `Q` is.
    pub x: Mat<f64>,
    /// Relative residual. Continuous: `‖AX + XAᵀ + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`; discrete:
    /// `‖AXAᵀ − X + Q‖_F / ((‖A‖_F² + 1)‖X‖_F + ‖Q‖_F)` (0 when the denominator is 0).
    pub residual: f64,
    /// Estimate of the separation `sep = 1/‖𝓛⁻¹‖` of the Lyapunov operator
    /// `𝓛(X) = AX + XAᵀ` (continuous) or `AXAᵀ − X` (discrete), as a 1-norm estimate on the
    /// Schur form. `‖ΔX‖/‖X‖ ≲ ε‖𝓛‖/sep`; `sep` near 0 means eigenvalues of `A` close to the
    /// imaginary axis (continuous) or to reciprocal pairs `λμ = 1` (discrete).
    pub sep: f64,
    /// `true` if the operator is singular to working precision and a pivot was perturbed.
    pub near_singular: bool,
}

/// Solves the continuous Lyapunov equation `AX + XAᵀ + Q = 0`.
///
/// $$AX + XA^\top + Q = 0$$
///
/// # Arguments
///
/// * `a` — `n×n`.
/// * `q` — `n×n`; usually symmetric (then `X` is symmetric), but any `Q` is accepted (the
///   equation is then a Sylvester equation with `B = Aᵀ`).
///
/// For the "observability" form `AᵀX + XA + Q = 0` pass `a.transpose()`.
///
/// # Errors
///
/// * [`RiccatiError::NotSquare`], [`RiccatiError::DimensionMismatch`] for wrong sizes.
/// * [`RiccatiError::NonFinite`] for NaN/∞ entries.
/// * [`RiccatiError::Linalg`] if the real Schur form does not converge.
///
/// A singular equation (`λᵢ + λⱼ = 0` for eigenvalues of `A`) is reported in
/// [`LyapunovSolution::near_singular`], not as an error.
///
/// # Method
///
/// Bartels–Stewart (1972) on the real Schur form of `A` (SLICOT `SB03MD`).
///
/// # Numerical aspects
///
/// Small relative residual (`O(ε)`); the forward error is about `ε‖A‖/sep` relative.
///
/// # Example
///
/// ```
/// let a = faer::mat![[-1.0, 1.0], [0.0, -2.0]];
/// let q = faer::mat![[1.0, 0.0], [0.0, 1.0]];
/// let sol = riccati::lyap(a.as_ref(), q.as_ref()).unwrap();
/// assert!(sol.residual < 1e-15);
/// ```
pub fn lyap(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution, RiccatiError> {
    let n = check::square("A", a)?;
    check::shape("Q", q, n, n)?;
    check::finite("A", a)?;
    check::finite("Q", q)?;
    if n == 0 {
        return Ok(LyapunovSolution {
            x: Mat::zeros(0, 0),
            residual: 0.0,
            sep: f64::INFINITY,
            near_singular: false,
        });
    }
    let schur = linalg::schur::real_schur(a)?;
    let (x, sep, near_singular) =
        solve_with_schur(schur.t.as_ref(), schur.z.as_ref(), q, check::symmetric("Q", q).is_ok());
    let residual = residual(a, q, x.as_ref());
    Ok(LyapunovSolution {
        x,
        residual,
        sep,
        near_singular: near_singular || sep <= EPS * 2.0 * check::frob(a),
    })
}

/// `X` of `AX + XAᵀ + Q = 0` from the real Schur form `A = Z T Zᵀ`, with the `sep`
/// estimate and the near-singularity flag. Symmetrizes `X` when `symmetric_q`.
pub(crate) fn solve_with_schur(
    t: MatRef<'_, f64>,
    z: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    symmetric_q: bool,
) -> (Mat<f64>, f64, bool) {
    let (x, near_singular) = solve_schur_form(t, z, q, symmetric_q);
    let r = check::flip_transpose(t);
    let sep = sep_estimate(t, r.as_ref());
    (x, sep, near_singular)
}

/// `X` of `AX + XAᵀ + Q = 0` from the real Schur form `A = Z T Zᵀ` and the near-singularity
/// flag, without the `sep` estimate (Newton steps need only the solution).
pub(crate) fn solve_schur_form(
    t: MatRef<'_, f64>,
    z: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    symmetric_q: bool,
) -> (Mat<f64>, bool) {
    // T Y + Y Tᵀ = −Zᵀ Q Z: the symmetric recursive kernel when Q is symmetric (half the
    // flops), the Sylvester kernel with a transposed right coefficient otherwise.
    let mut y = z.transpose() * q * z;
    for j in 0..y.ncols() {
        for i in 0..y.nrows() {
            y[(i, j)] = -y[(i, j)];
        }
    }
    let near_singular = if symmetric_q {
        solve_lyapunov(t, y.as_mut())
    } else {
        solve_sylvester(t, t, true, y.as_mut())
    };
    let mut x = z * &y * z.transpose();
    if symmetric_q {
        check::symmetrize(&mut x);
    }
    (x, near_singular)
}

/// Relative residual `‖AX + XAᵀ + Q‖_F / (2‖A‖_F‖X‖_F + ‖Q‖_F)`.
pub(crate) fn residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: MatRef<'_, f64>) -> f64 {
    let res = a * x + x * a.transpose() + q;
    let denom = 2.0 * check::frob(a) * check::frob(x) + check::frob(q);
    if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 }
}
