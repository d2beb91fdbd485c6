//! Continuous and discrete algebraic Riccati equations by the ordered QZ (generalized
//! Schur) form of the extended `(2n+m)`-order pencil, which never inverts `R`.
//!
//! Continuous, `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0`:
//! $$L - \lambda M = \begin{pmatrix} A & 0 & B \\ -Q & -A^\top & -S \\ S^\top & B^\top & R
//!   \end{pmatrix} - \lambda \begin{pmatrix} I & 0 & 0 \\ 0 & I & 0 \\ 0 & 0 & 0 \end{pmatrix}$$
//! Discrete, `AᵀXA − X − (AᵀXB + S)(R + BᵀXB)⁻¹(BᵀXA + Sᵀ) + Q = 0`:
//! $$L - \lambda M = \begin{pmatrix} A & 0 & B \\ Q & -I & S \\ S^\top & 0 & R
//!   \end{pmatrix} - \lambda \begin{pmatrix} I & 0 & 0 \\ 0 & -A^\top & 0 \\ 0 & -B^\top & 0
//!   \end{pmatrix}$$
//!
//! The last `m` columns are compressed away: with the QR factorization `[B; ∓S; R] = W [R̂; 0]`
//! the trailing `2n` rows of `Wᵀ L` and `Wᵀ M`, restricted to the first `2n` columns, form a
//! `2n×2n` pencil with the same finite eigenvalues and deflating subspaces. Its QZ form is
//! reordered so that the `n` stable eigenvalues (`Re λ < 0`, resp. `|λ| < 1`) lead, and with
//! the right Schur vectors `[Z₁₁; Z₂₁]` the solution is `X = Z₂₁ Z₁₁⁻¹`. Before all this the
//! weights are balanced by the scalar `σ = √(‖Q‖_F ‖R‖_F) / ‖B‖_F` (solve for `X/σ` with
//! `Q/σ`, `S/σ`, `R/σ`).
//!
//! # References
//!
//! * P. Van Dooren, "A generalized eigenvalue approach for solving Riccati equations",
//!   *SIAM J. Sci. Stat. Comput.* 2(2):121–135, 1981.
//! * W. F. Arnold and A. J. Laub, "Generalized eigenproblem algorithms and software for
//!   algebraic Riccati equations", *Proc. IEEE* 72(12):1746–1754, 1984.
//! * SLICOT `SB02OD` (the same pencils and compression).

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};

use crate::care_schur::check_imaginary_axis;
use crate::check;
use crate::error::RiccatiError;
use crate::tol::{EPS, IMAG_AXIS_FACTOR, SINGULAR_U11_FACTOR, UNIT_CIRCLE_FACTOR, or_default};

/// Continuous or discrete time.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(crate) enum Time {
    Continuous,
    Discrete,
}

/// Stabilizing solution of the continuous or discrete Riccati equation with weights
/// `Q` (`n×n`), `R` (`m×m`), `S` (`n×m`), and the reciprocal condition number of `Z₁₁`.
/// `tol ≤ 0` selects the default boundary tolerance (see [`crate::tol`]). Continuous: a
/// positive value is relative, `|Re λ| ≤ tol · ‖L̃‖₁/‖M̃‖₁` of the compressed pencil;
/// discrete: absolute on the modulus, `||λ| − 1| ≤ tol`.
pub(crate) fn solve(
    time: Time,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    s: MatRef<'_, f64>,
    tol: f64,
) -> Result<(Mat<f64>, f64), RiccatiError> {
    let n = a.nrows();
    let m = b.ncols();
    if n == 0 {
        return Ok((Mat::zeros(0, 0), 1.0));
    }
    let bn = check::frob(b);
    let qn = check::frob(q);
    let rn = check::frob(r);
    let sigma = if bn > 0.0 && qn > 0.0 && rn > 0.0 { (qn * rn).sqrt() / bn } else { 1.0 };
    let big = 2 * n + m;
    let mut l = Mat::<f64>::zeros(big, big);
    let mut mm = Mat::<f64>::zeros(big, big);
    // Sign of the S/Q blocks: −Q, −S (continuous), +Q, +S (discrete).
    let sq = if time == Time::Continuous { -1.0 } else { 1.0 };
    for j in 0..n {
        for i in 0..n {
            l[(i, j)] = a[(i, j)];
            l[(n + i, j)] = sq * q[(i, j)] / sigma;
        }
    }
    for j in 0..m {
        for i in 0..n {
            l[(i, 2 * n + j)] = b[(i, j)];
            l[(n + i, 2 * n + j)] = sq * s[(i, j)] / sigma;
            l[(2 * n + j, i)] = s[(i, j)] / sigma;
        }
        for i in 0..m {
            l[(2 * n + i, 2 * n + j)] = r[(i, j)] / sigma;
        }
    }
    match time {
        Time::Continuous => {
            for j in 0..n {
                for i in 0..n {
                    l[(n + i, n + j)] = -a[(j, i)];
                }
                for i in 0..m {
                    l[(2 * n + i, n + j)] = b[(j, i)];
                }
            }
            for i in 0..2 * n {
                mm[(i, i)] = 1.0;
            }
        }
        Time::Discrete => {
            for i in 0..n {
                l[(n + i, n + i)] = -1.0;
                mm[(i, i)] = 1.0;
            }
            for j in 0..n {
                for i in 0..n {
                    mm[(n + i, n + j)] = -a[(j, i)];
                }
                for i in 0..m {
                    mm[(2 * n + i, n + j)] = -b[(j, i)];
                }
            }
        }
    }
    // Compress the last m columns: Wᵀ [B; ∓S; R] = [R̂; 0].
    let w = l.submatrix(0, 2 * n, big, m).to_owned();
    let wq = w.qr().compute_Q();
    let lt = wq.transpose() * &l;
    let mt = wq.transpose() * &mm;
    let lc = lt.submatrix(m, 0, 2 * n, 2 * n).to_owned();
    let mc = mt.submatrix(m, 0, 2 * n, 2 * n).to_owned();
    let mut g = linalg::qz::generalized_schur(lc.as_ref(), mc.as_ref())?;
    let eigs = g.eigenvalues();
    let lnorm = linalg::cond::norm1(lc.as_ref());
    let mnorm = linalg::cond::norm1(mc.as_ref());
    let count = match time {
        Time::Continuous => {
            let margin =
                or_default(tol, IMAG_AXIS_FACTOR * (2 * n) as f64 * EPS) * lnorm / mnorm.max(EPS);
            let finite: Vec<c64> =
                eigs.iter().filter(|e| e.is_finite()).map(|e| e.lambda()).collect();
            check_imaginary_axis(&finite, margin)?;
            linalg::qz::reorder_generalized_schur(&mut g, linalg::qz::finite_stable_continuous)?
        }
        Time::Discrete => {
            let margin = or_default(tol, UNIT_CIRCLE_FACTOR * (2 * n) as f64 * EPS);
            check_unit_circle(&eigs, margin)?;
            linalg::qz::reorder_generalized_schur(&mut g, linalg::qz::finite_stable_discrete)?
        }
    };
    let z11 = g.z.submatrix(0, 0, n, n);
    let z21 = g.z.submatrix(n, 0, n, n);
    let rcond = linalg::cond::rcond1(z11)?;
    if count != n || rcond <= SINGULAR_U11_FACTOR * EPS {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable: count, n });
    }
    let lu = z11.transpose().partial_piv_lu();
    let xt = lu.solve(z21.transpose());
    let mut x = Mat::from_fn(n, n, |i, j| sigma * xt[(j, i)]);
    check::symmetrize(&mut x);
    Ok((x, rcond))
}

/// Errors with [`RiccatiError::UnitCircleEigenvalues`] if a generalized eigenvalue has
/// `||λ| − 1| ≤ margin` (infinite eigenvalues are far from the circle).
fn check_unit_circle(eigs: &[linalg::qz::GenEig], margin: f64) -> Result<(), RiccatiError> {
    let mut count = 0;
    let mut closest: Option<(f64, c64)> = None;
    for e in eigs {
        if !e.is_finite() {
            continue;
        }
        let l = e.lambda();
        let d = (l.norm() - 1.0).abs();
        if d <= margin || d.is_nan() {
            count += 1;
            if closest.is_none_or(|(dc, _)| d < dc) {
                closest = Some((d, l));
            }
        }
    }
    match closest {
        Some((_, eigenvalue)) => {
            Err(RiccatiError::UnitCircleEigenvalues { eigenvalue, margin, count })
        }
        None => Ok(()),
    }
}
