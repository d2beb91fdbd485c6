//! Sylvester equation `AX + XB = C` by the Bartels–Stewart algorithm.
//!
//! $$AX + XB = C$$
//!
//! Both coefficients are reduced to real Schur form, `A = U S Uᵀ`, `B = V R Vᵀ`, the
//! transformed equation `S Y + Y R = Uᵀ C V` is solved by block back-substitution over the
//! 1×1 and 2×2 diagonal blocks of the quasi-triangular `S` and `R`, and `X = U Y Vᵀ`.
//!
//! # References
//!
//! * R. H. Bartels and G. W. Stewart, "Algorithm 432: Solution of the matrix equation
//!   AX + XB = C", *Comm. ACM* 15(9):820–826, 1972.
//! * G. H. Golub, S. Nash and C. Van Loan, "A Hessenberg–Schur method for the problem
//!   AX + XB = C", *IEEE Trans. Autom. Control* 24(6):909–913, 1979 (the block recurrence).
//! * LAPACK `dtrsyl` / SLICOT `SB04MD` (the same recurrence; the pivot floor of the small
//!   systems follows `dlasy2`).

use faer::{Mat, MatRef};

use crate::check;
use crate::error::RiccatiError;
use crate::tol::EPS;

/// The 1×1 and 2×2 diagonal blocks `(start, size)` of an upper quasi-triangular matrix,
/// read from its non-zero subdiagonal entries.
pub(crate) fn quasi_blocks(t: MatRef<'_, f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut blocks = Vec::with_capacity(n);
    let mut i = 0;
    while i < n {
        if i + 1 < n && t[(i + 1, i)] != 0.0 {
            blocks.push((i, 2));
            i += 2;
        } else {
            blocks.push((i, 1));
            i += 1;
        }
    }
    blocks
}

/// Solves `S X + X R = C` in place (`c` is overwritten by `X`), with `S` (`m×m`) and `R`
/// (`n×n`) upper quasi-triangular (2×2 blocks need not be in standard form).
///
/// Uses the recursive blocked kernel of [`crate::sylvester_recursive`] (Jonsson & Kågström
/// 2002), whose base case is the block recurrence of Bartels–Stewart.
/// Returns `true` if a small system was near-singular and its pivot perturbed (`S` and `−R`
/// share an eigenvalue to working precision).
pub(crate) fn solve_quasi_sylvester(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    c: &mut Mat<f64>,
) -> bool {
    crate::sylvester_recursive::solve_sylvester(s, r, false, c.as_mut())
}

/// The unblocked reference recurrence (the implementation before the recursive kernel, kept
/// to test it): solves `S X + X R = C` in place (`c` is overwritten by `X`), with `S` (`m×m`) and `R`
/// (`n×n`) upper quasi-triangular (2×2 blocks need not be in standard form).
///
/// Column blocks of `X` are computed left to right, and inside each the row blocks bottom to
/// top: block `(I, J)` solves the ≤ 4×4 system `S_II X_IJ + X_IJ R_JJ = C_IJ − Σ_{K>I}
/// S_IK X_KJ − Σ_{L<J} X_IL R_LJ`. Returns `true` if a small system was near-singular and its
/// pivot perturbed (`S` and `−R` share an eigenvalue to working precision).
#[cfg(test)]
pub(crate) fn solve_quasi_sylvester_reference(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    c: &mut Mat<f64>,
) -> bool {
    use crate::small;
    use faer::linalg::matmul::matmul;
    use faer::{Accum, Par};
    let m = s.nrows();
    let sb = quasi_blocks(s);
    let rb = quasi_blocks(r);
    let mut perturbed = false;
    for &(j0, nj) in &rb {
        if j0 > 0 {
            // C[:, J] -= X[:, :j0] R[:j0, J]  (one GEMM per block column).
            let (left, right) = c.as_mut().split_at_col_mut(j0);
            matmul(
                right.subcols_mut(0, nj),
                Accum::Add,
                left.as_ref(),
                r.submatrix(0, j0, j0, nj),
                -1.0,
                Par::Seq,
            );
        }
        for &(i0, mi) in sb.iter().rev() {
            let mut rhs = [0.0; small::MAX];
            for q in 0..nj {
                for p in 0..mi {
                    let mut v = c[(i0 + p, j0 + q)];
                    for k in i0 + mi..m {
                        v -= s[(i0 + p, k)] * c[(k, j0 + q)];
                    }
                    rhs[p + mi * q] = v;
                }
            }
            // Kronecker form of S_II Y + Y R_JJ, unknowns vec(Y) column-major.
            let dim = mi * nj;
            let mut k = [0.0; small::MAX * small::MAX];
            for q in 0..nj {
                for p in 0..mi {
                    let row = p + mi * q;
                    for pp in 0..mi {
                        k[row * small::MAX + pp + mi * q] += s[(i0 + p, i0 + pp)];
                    }
                    for qq in 0..nj {
                        k[row * small::MAX + p + mi * qq] += r[(j0 + qq, j0 + q)];
                    }
                }
            }
            perturbed |= small::solve(dim, &mut k, &mut rhs);
            for q in 0..nj {
                for p in 0..mi {
                    c[(i0 + p, j0 + q)] = rhs[p + mi * q];
                }
            }
        }
    }
    perturbed
}

/// Solves the adjoint equation `Sᵀ X + X Rᵀ = C` with the same quasi-triangular `S`, `R`, by
/// reflecting everything in the anti-diagonal (`J Sᵀ J` is upper quasi-triangular again).
pub(crate) fn solve_quasi_sylvester_transpose(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    c: &mut Mat<f64>,
) -> bool {
    let sf = check::flip_transpose(s);
    let rf = check::flip_transpose(r);
    let mut y = check::flip(c.as_ref());
    let p = solve_quasi_sylvester(sf.as_ref(), rf.as_ref(), &mut y);
    *c = check::flip(y.as_ref());
    p
}

/// Estimates `sep(S, −R) = σ_min(I⊗S + Rᵀ⊗I)` of quasi-triangular `S` (`m×m`), `R` (`n×n`)
/// as `1 / est‖T⁻¹‖₁` with Hager–Higham's estimator, `T(Y) = S Y + Y R` (LAPACK `dtrsen`'s
/// `SEP` estimate). Returns `0.0` when a solve overflows (singular operator).
pub(crate) fn sep_estimate(s: MatRef<'_, f64>, r: MatRef<'_, f64>) -> f64 {
    let (m, n) = (s.nrows(), r.nrows());
    if m == 0 || n == 0 {
        return f64::INFINITY;
    }
    let est = linalg::cond::estimate_inverse_norm1(m * n, |x, transpose| {
        let mut y = Mat::from_fn(m, n, |i, j| x[(i + m * j, 0)]);
        if transpose {
            solve_quasi_sylvester_transpose(s, r, &mut y);
        } else {
            solve_quasi_sylvester(s, r, &mut y);
        }
        for j in 0..n {
            for i in 0..m {
                x[(i + m * j, 0)] = y[(i, j)];
            }
        }
    });
    if est.is_finite() && est > 0.0 { 1.0 / est } else { 0.0 }
}

/// Solution of the Sylvester equation `AX + XB = C` with its diagnostics.
#[derive(Debug, Clone)]
pub struct SylvesterSolution {
    /// The solution `X` (`m×n`).
    pub x: Mat<f64>,
    /// Relative residual `‖AX + XB − C‖_F / ((‖A‖_F + ‖B‖_F)‖X‖_F + ‖C‖_F)` (0 when the
    /// denominator is 0).
    pub residual: f64,
    /// Estimate of `sep(A, −B) = min_{‖Y‖=1} ‖AY + YB‖` (1-norm estimate on the Schur forms,
    /// within a factor `√(mn)` of the Frobenius-norm `sep`). Small values relative to
    /// `‖A‖ + ‖B‖` mean an ill-conditioned equation; `‖ΔX‖/‖X‖ ≲ ε(‖A‖+‖B‖)/sep`.
    pub sep: f64,
    /// `true` if `A` and `−B` have eigenvalues that coincide to working precision, so that a
    /// pivot of the back-substitution had to be perturbed: `X` then solves a nearby equation.
    pub near_singular: bool,
}

/// Solves the Sylvester equation `AX + XB = C`.
///
/// $$AX + XB = C$$
///
/// # Arguments
///
/// * `a` — `m×m`.
/// * `b` — `n×n`.
/// * `c` — `m×n`.
///
/// # Errors
///
/// * [`RiccatiError::NotSquare`] if `a` or `b` is not square.
/// * [`RiccatiError::DimensionMismatch`] if `c` is not `m×n`.
/// * [`RiccatiError::NonFinite`] for NaN/∞ entries.
/// * [`RiccatiError::Linalg`] if a real Schur form does not converge.
///
/// A singular equation (common eigenvalue of `A` and `−B`) is *not* an error: it is reported
/// by [`SylvesterSolution::near_singular`] and a small [`SylvesterSolution::sep`].
///
/// # Method
///
/// Bartels–Stewart (1972): real Schur forms of `A` and `B`, block back-substitution on the
/// quasi-triangular equation, back-transformation, then one step of fixed-precision
/// iterative refinement on the same Schur forms (kept only if it lowers the residual;
/// Higham, *Accuracy and Stability of Numerical Algorithms*, 2002, §12.1).
/// `O(m³ + n³ + mn(m + n))` flops.
///
/// # Numerical aspects
///
/// Backward stable in the sense of a small relative [`residual`](SylvesterSolution::residual)
/// (`O(ε)`); the forward error is bounded by `ε (‖A‖ + ‖B‖) / sep` times a modest factor.
///
/// # Example
///
/// ```
/// let a = faer::mat![[1.0, 2.0], [0.0, 3.0]];
/// let b = faer::mat![[4.0]];
/// let c = faer::mat![[1.0], [2.0]];
/// let sol = riccati::sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
/// assert!(sol.residual < 1e-14);
/// ```
#[doc(alias = "lyap3")]
pub fn sylvester(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> Result<SylvesterSolution, RiccatiError> {
    let m = check::square("A", a)?;
    let n = check::square("B", b)?;
    check::shape("C", c, m, n)?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    check::finite("C", c)?;
    if m == 0 || n == 0 {
        return Ok(SylvesterSolution {
            x: Mat::zeros(m, n),
            residual: 0.0,
            sep: f64::INFINITY,
            near_singular: false,
        });
    }
    let sa = linalg::schur::real_schur(a)?;
    let sb = linalg::schur::real_schur(b)?;
    let mut y = sa.z.transpose() * c * &sb.z;
    let near_singular = solve_quasi_sylvester(sa.t.as_ref(), sb.t.as_ref(), &mut y);
    let mut x = &sa.z * &y * sb.z.transpose();
    let sep = sep_estimate(sa.t.as_ref(), sb.t.as_ref());
    let relres = |x: &Mat<f64>| {
        let res = c - a * x - x * b;
        let denom = (check::frob(a) + check::frob(b)) * check::frob(x.as_ref()) + check::frob(c);
        let r = if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 };
        (res, r)
    };
    let (res, mut residual) = relres(&x);
    // One step of fixed-precision iterative refinement with the same Schur forms: it removes
    // the part of the error due to the Schur factorization's backward error, which the
    // `1/sep` amplification makes visible on ill-conditioned equations.
    if residual > 0.0 {
        let mut d = sa.z.transpose() * &res * &sb.z;
        solve_quasi_sylvester(sa.t.as_ref(), sb.t.as_ref(), &mut d);
        let xn = &x + &sa.z * &d * sb.z.transpose();
        let (_, rn) = relres(&xn);
        if rn <= residual {
            x = xn;
            residual = rn;
        }
    }
    Ok(SylvesterSolution {
        x,
        residual,
        sep,
        near_singular: near_singular || sep <= EPS * (check::frob(a) + check::frob(b)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    /// A random upper quasi-triangular matrix with the given 2×2 block starts.
    fn quasi(rng: &mut impl rand::Rng, n: usize, pairs: &[usize], shift: f64) -> Mat<f64> {
        let mut t = random_mat(rng, n, n);
        for j in 0..n {
            for i in j + 1..n {
                t[(i, j)] = 0.0;
            }
            t[(j, j)] += shift;
        }
        for &p in pairs {
            // Complex pair: [[a, b], [c, a]] with b·c < 0.
            t[(p + 1, p)] = -0.5 - t[(p, p + 1)].abs();
            t[(p, p + 1)] = t[(p, p + 1)].abs() + 0.5;
            t[(p + 1, p + 1)] = t[(p, p)];
        }
        t
    }

    #[test]
    fn blocks_are_read_from_subdiagonal() {
        let mut g = rng(1);
        let t = quasi(&mut g, 6, &[1, 4], 0.0);
        assert_eq!(quasi_blocks(t.as_ref()), vec![(0, 1), (1, 2), (3, 1), (4, 2)]);
    }

    #[test]
    fn quasi_triangular_kernel_solves_all_block_combinations() {
        let mut g = rng(7);
        for (m, sp, n, rp) in [
            (1, vec![], 1, vec![]),
            (2, vec![0], 2, vec![0]),
            (5, vec![1], 4, vec![0, 2]),
            (7, vec![0, 3, 5], 3, vec![1]),
        ] {
            let s = quasi(&mut g, m, &sp, 3.0);
            let r = quasi(&mut g, n, &rp, 3.0);
            let x0 = random_mat(&mut g, m, n);
            let c0 = &s * &x0 + &x0 * &r;
            let mut c = c0.clone();
            assert!(!solve_quasi_sylvester(s.as_ref(), r.as_ref(), &mut c));
            testkit::assert_mat_close(c.as_ref(), x0.as_ref(), 1e-12, 1e-12);
            let ct = s.transpose() * &x0 + &x0 * r.transpose();
            let mut c = ct.clone();
            solve_quasi_sylvester_transpose(s.as_ref(), r.as_ref(), &mut c);
            testkit::assert_mat_close(c.as_ref(), x0.as_ref(), 1e-12, 1e-12);
        }
    }

    #[test]
    fn sep_estimate_of_diagonal_is_exact() {
        let s = faer::mat![[1.0, 0.0], [0.0, 5.0]];
        let r = faer::mat![[2.0, 0.0], [0.0, 0.25]];
        // Smallest |s_i + r_j| = 1.25.
        let sep = sep_estimate(s.as_ref(), r.as_ref());
        assert!((sep - 1.25).abs() < 1e-12, "{sep}");
    }

    #[test]
    fn singular_kernel_is_flagged() {
        let s = faer::mat![[1.0]];
        let r = faer::mat![[-1.0]];
        let mut c = faer::mat![[1.0]];
        assert!(solve_quasi_sylvester(s.as_ref(), r.as_ref(), &mut c));
    }
}
