//! Discrete Lyapunov (Stein) equation `AXAᵀ − X + Q = 0` by the Bartels–Stewart approach.
//!
//! $$AXA^\top - X + Q = 0$$
//!
//! With the real Schur form `A = U T Uᵀ` the equation becomes `T Y Tᵀ − Y = −Uᵀ Q U`; with
//! `Y = W J` (`J` the reversal permutation) and `R = J Tᵀ J` upper quasi-triangular it is the
//! quasi-triangular Stein–Sylvester equation `T W R − W = −Uᵀ Q U J`, solved by a block
//! recurrence: column blocks of `W` left to right, and inside each the row blocks bottom to
//! top, every step a ≤ 4×4 system `T_II W_IJ R_JJ − W_IJ = (…)`.
//!
//! # References
//!
//! * A. Y. Barraud, "A numerical algorithm to solve AᵀXA − X = Q", *IEEE Trans. Autom.
//!   Control* 22(5):883–885, 1977.
//! * G. Kitagawa, "An algorithm for solving the matrix equation X = FXFᵀ + S", *Int. J.
//!   Control* 25(5):745–753, 1977.
//! * SLICOT `SB03MD` (DICO = 'D') / `SB04PY` (the same recurrence).

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, Par};

use crate::check;
use crate::error::RiccatiError;
use crate::lyap_bartels_stewart::LyapunovSolution;
use crate::small;
use crate::sylvester_bartels_stewart::quasi_blocks;
use crate::tol::EPS;

/// Solves `S X R + σ X = C` in place (`c` becomes `X`), with `S` (`m×m`) and `R` (`n×n`)
/// upper quasi-triangular. Returns `true` if a small system was near-singular (some
/// `λ(S) λ(R) = −σ` to working precision) and its pivot perturbed.
pub(crate) fn solve_quasi_stein(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    sigma: f64,
    c: &mut Mat<f64>,
) -> bool {
    let m = s.nrows();
    let sb = quasi_blocks(s);
    let rb = quasi_blocks(r);
    let mut perturbed = false;
    for &(j0, nj) in &rb {
        if j0 > 0 {
            // C[:, J] -= S (X[:, :j0] R[:j0, J]).
            let mut v = Mat::<f64>::zeros(m, nj);
            matmul(
                v.as_mut(),
                Accum::Replace,
                c.as_ref().subcols(0, j0),
                r.submatrix(0, j0, j0, nj),
                1.0,
                Par::Seq,
            );
            matmul(c.as_mut().subcols_mut(j0, nj), Accum::Add, s, v.as_ref(), -1.0, Par::Seq);
        }
        for &(i0, mi) in sb.iter().rev() {
            // w = Σ_{K>I} S_IK X_KJ, then rhs = C_IJ − w R_JJ.
            let mut w = [[0.0; 2]; 2];
            for q in 0..nj {
                for p in 0..mi {
                    let mut v = 0.0;
                    for k in i0 + mi..m {
                        v += s[(i0 + p, k)] * c[(k, j0 + q)];
                    }
                    w[p][q] = v;
                }
            }
            let mut rhs = [0.0; small::MAX];
            for q in 0..nj {
                for p in 0..mi {
                    let mut v = c[(i0 + p, j0 + q)];
                    for qq in 0..nj {
                        v -= w[p][qq] * r[(j0 + qq, j0 + q)];
                    }
                    rhs[p + mi * q] = v;
                }
            }
            // Kronecker form of S_II Y R_JJ + σ Y: entry (p+mi·q, pp+mi·qq) = S[p,pp] R[qq,q].
            let dim = mi * nj;
            let mut k = [0.0; small::MAX * small::MAX];
            for q in 0..nj {
                for p in 0..mi {
                    let row = p + mi * q;
                    for qq in 0..nj {
                        for pp in 0..mi {
                            k[row * small::MAX + pp + mi * qq] =
                                s[(i0 + p, i0 + pp)] * r[(j0 + qq, j0 + q)];
                        }
                    }
                    k[row * small::MAX + row] += sigma;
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

/// Solves the adjoint `Sᵀ X Rᵀ + σ X = C` by reflection in the anti-diagonal.
pub(crate) fn solve_quasi_stein_transpose(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    sigma: f64,
    c: &mut Mat<f64>,
) -> bool {
    let sf = check::flip_transpose(s);
    let rf = check::flip_transpose(r);
    let mut y = check::flip(c.as_ref());
    let p = solve_quasi_stein(sf.as_ref(), rf.as_ref(), sigma, &mut y);
    *c = check::flip(y.as_ref());
    p
}

/// `1 / est‖𝓢⁻¹‖₁` for `𝓢(Y) = S Y R + σ Y` (1-norm estimate of the separation).
pub(crate) fn sep_estimate_stein(s: MatRef<'_, f64>, r: MatRef<'_, f64>, sigma: f64) -> f64 {
    let (m, n) = (s.nrows(), r.nrows());
    if m == 0 || n == 0 {
        return f64::INFINITY;
    }
    let est = linalg::cond::estimate_inverse_norm1(m * n, |x, transpose| {
        let mut y = Mat::from_fn(m, n, |i, j| x[(i + m * j, 0)]);
        if transpose {
            solve_quasi_stein_transpose(s, r, sigma, &mut y);
        } else {
            solve_quasi_stein(s, r, sigma, &mut y);
        }
        for j in 0..n {
            for i in 0..m {
                x[(i + m * j, 0)] = y[(i, j)];
            }
        }
    });
    if est.is_finite() && est > 0.0 { 1.0 / est } else { 0.0 }
}

/// Solves the discrete Lyapunov (Stein) equation `AXAᵀ − X + Q = 0`.
///
/// $$AXA^\top - X + Q = 0$$
///
/// # Arguments
///
/// * `a` — `n×n`.
/// * `q` — `n×n`; usually symmetric (then `X` is symmetric), any `Q` is accepted.
///
/// For the form `AᵀXA − X + Q = 0` pass `a.transpose()`.
///
/// # Errors
///
/// * [`RiccatiError::NotSquare`], [`RiccatiError::DimensionMismatch`] for wrong sizes.
/// * [`RiccatiError::NonFinite`] for NaN/∞ entries.
/// * [`RiccatiError::Linalg`] if the real Schur form does not converge.
///
/// A singular equation (`λᵢλⱼ = 1` for eigenvalues of `A`) is reported in
/// [`LyapunovSolution::near_singular`], not as an error.
///
/// # Method
///
/// Real Schur form of `A` and the block recurrence of Barraud (1977) / Kitagawa (1977), as
/// SLICOT `SB03MD` with DICO = 'D'. `O(n³)` flops.
///
/// # Numerical aspects
///
/// [`LyapunovSolution::residual`] is `‖AXAᵀ − X + Q‖_F / ((‖A‖_F² + 1)‖X‖_F + ‖Q‖_F)`, of
/// order `ε` for a backward-stable solve; `sep` estimates `1/‖𝓢⁻¹‖₁` on the Schur form.
///
/// # Example
///
/// ```
/// let a = faer::mat![[0.5, 1.0], [0.0, -0.3]];
/// let q = faer::mat![[1.0, 0.0], [0.0, 2.0]];
/// let sol = riccati::dlyap(a.as_ref(), q.as_ref()).unwrap();
/// assert!(sol.residual < 1e-15);
/// ```
#[doc(alias = "stein")]
pub fn dlyap(a: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Result<LyapunovSolution, RiccatiError> {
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
        near_singular: near_singular || sep <= EPS * (check::frob(a).powi(2) + 1.0),
    })
}

/// `X` of `AXAᵀ − X + Q = 0` from the real Schur form `A = Z T Zᵀ`, with the `sep` estimate
/// and the near-singularity flag. Symmetrizes `X` when `symmetric_q`.
pub(crate) fn solve_with_schur(
    t: MatRef<'_, f64>,
    z: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    symmetric_q: bool,
) -> (Mat<f64>, f64, bool) {
    let n = t.nrows();
    let r = check::flip_transpose(t);
    let qt = z.transpose() * q * z;
    let mut w = Mat::from_fn(n, n, |i, j| -qt[(i, n - 1 - j)]);
    let near_singular = solve_quasi_stein(t, r.as_ref(), -1.0, &mut w);
    let y = Mat::from_fn(n, n, |i, j| w[(i, n - 1 - j)]);
    let mut x = z * &y * z.transpose();
    if symmetric_q {
        check::symmetrize(&mut x);
    }
    let sep = sep_estimate_stein(t, r.as_ref(), -1.0);
    (x, sep, near_singular)
}

/// Relative residual `‖AXAᵀ − X + Q‖_F / ((‖A‖_F² + 1)‖X‖_F + ‖Q‖_F)`.
pub(crate) fn residual(a: MatRef<'_, f64>, q: MatRef<'_, f64>, x: MatRef<'_, f64>) -> f64 {
    let res = a * x * a.transpose() - x + q;
    let fa = check::frob(a);
    let denom = (fa * fa + 1.0) * check::frob(x) + check::frob(q);
    if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    #[test]
    fn quasi_stein_kernel_with_blocks() {
        let mut g = rng(3);
        for (m, sp, n, rp) in [
            (1, vec![], 1, vec![]),
            (2, vec![0], 2, vec![0]),
            (5, vec![0, 3], 4, vec![1]),
            (6, vec![2], 3, vec![0]),
        ] {
            let mk = |g: &mut rand::rngs::StdRng, n: usize, pairs: &[usize]| {
                let mut t = random_mat(g, n, n);
                for j in 0..n {
                    for i in j + 1..n {
                        t[(i, j)] = 0.0;
                    }
                    t[(j, j)] *= 0.5;
                }
                for &p in pairs {
                    t[(p + 1, p)] = -0.3;
                    t[(p, p + 1)] = 0.4;
                    t[(p + 1, p + 1)] = t[(p, p)];
                }
                t
            };
            let s = mk(&mut g, m, &sp);
            let r = mk(&mut g, n, &rp);
            let x0 = random_mat(&mut g, m, n);
            let c0 = &s * &x0 * &r - &x0;
            let mut c = c0.clone();
            assert!(!solve_quasi_stein(s.as_ref(), r.as_ref(), -1.0, &mut c));
            testkit::assert_mat_close(c.as_ref(), x0.as_ref(), 1e-12, 1e-12);
            let ct = s.transpose() * &x0 * r.transpose() - &x0;
            let mut c = ct.clone();
            solve_quasi_stein_transpose(s.as_ref(), r.as_ref(), -1.0, &mut c);
            testkit::assert_mat_close(c.as_ref(), x0.as_ref(), 1e-12, 1e-12);
        }
    }
}
