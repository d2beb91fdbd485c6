//! Eigenvalues of a real Hamiltonian matrix by Van Loan's square-reduced method:
//!
//! $$ H = \begin{bmatrix} A & G \\ Q & -A^\top \end{bmatrix},\quad G = G^\top,\ Q = Q^\top,
//!    \qquad W = H^2 = \begin{bmatrix} N & G_W \\ Q_W & N^\top \end{bmatrix}, $$
//!
//! `W` is skew-Hamiltonian (`G_W`, `Q_W` skew-symmetric). A symplectic orthogonal similarity
//! `UᵀWU` (the Paige–Van Loan reduction: symplectic Householder reflectors `diag(P, P)` and
//! symplectic Givens rotations in the planes `(k, n+k)`) brings it to
//!
//! $$ U^\top W U = \begin{bmatrix} W_{11} & W_{12} \\ 0 & W_{11}^\top \end{bmatrix},
//!    \qquad W_{11} \text{ upper Hessenberg}, $$
//!
//! so every eigenvalue `μ` of `W₁₁` (found by the `n×n` Hessenberg QR algorithm) gives the
//! pair `λ = ±√μ` of eigenvalues of `H`.
//!
//! Reference: C. F. Van Loan, "A symplectic method for approximating all the eigenvalues of a
//! Hamiltonian matrix", *Linear Algebra Appl.* 61:233–251, 1984 (the method and its error
//! analysis); C. C. Paige and C. F. Van Loan, "A Schur decomposition for Hamiltonian
//! matrices", *Linear Algebra Appl.* 41:11–32, 1981 (the reduction); P. Benner, R. Byers and
//! E. Barth, "Algorithm 800: Fortran 77 subroutines for computing the eigenvalues of
//! Hamiltonian matrices I: the square-reduced method", *ACM TOMS* 26(1):49–77, 2000 (SLICOT
//! `MB04ZD`/`MB03SD`; the implementation strategy, not their code).
//!
//! # Cost
//! Forming `W` takes four `n×n` products (`A²`, `GQ`, `AG`, `QA`: `8n³` flops; the skew blocks
//! are `AG − (AG)ᵀ` and `QA − (QA)ᵀ`), the reduction `≈ 17n³` (the skew-symmetric blocks are
//! updated by skew rank-2 updates), and the QR iteration runs on an `n×n` instead of a `2n×2n`
//! Hessenberg matrix: a third to a quarter of the unstructured QR's flops on `H`.
//!
//! # Accuracy
//! The computed `μ` are the exact eigenvalues of `W + E` with `‖E‖ = O(ε‖H‖²)` (forming `H²`
//! and the orthogonal reduction are backward stable for `W`, not for `H`). Hence an
//! eigenvalue `λ` of `H` with condition number `κ` is computed with absolute error
//!
//! $$ |\hat\lambda - \lambda| \lesssim \kappa\,\varepsilon\,\|H\|^2 / |\lambda|
//!    \quad(\text{at most } \sim\sqrt{\kappa\varepsilon}\,\|H\| \text{ as } \lambda \to 0), $$
//!
//! against `κ·ε·‖H‖` for the unstructured QR: eigenvalues with `|λ| ≈ ‖H‖` are as accurate,
//! those with `|λ| ≪ ‖H‖` lose up to half their digits (Van Loan 1984, §4; Benner, Byers &
//! Barth 2000, §2). [`HamiltonianEigenvalues::error_estimate`] evaluates this bound (with
//! `κ = 1`). The structure is preserved exactly: the eigenvalues come in exact pairs
//! `(λ, −λ)` and, for complex `μ`, in quadruples `(λ, −λ, λ̄, −λ̄)`; a real negative `μ`
//! gives an exactly imaginary pair `±j√(−μ)`.

use super::{EIGENVALUES_MULTISHIFT_CROSSOVER, block_eigenvalues, blocks_of, francis, multishift};
use crate::LinalgError;
use crate::error::{check_finite, check_square};
use crate::tol;
use faer::traits::pulp::Arch;
use faer::{Mat, MatRef, c64};

/// Eigenvalues of a Hamiltonian matrix from [`hamiltonian_eigenvalues`], with the data of
/// their accuracy.
#[derive(Debug, Clone, PartialEq)]
pub struct HamiltonianEigenvalues {
    /// The `2n` eigenvalues of `H`: for each eigenvalue `μ` of `W₁₁` (in the order of its
    /// Schur form) the pair `√μ, −√μ`, with `√` the principal square root (`Re √μ ≥ 0`; for a
    /// real `μ < 0`, `√μ = j√(−μ)` with a zero real part).
    pub eigenvalues: Vec<c64>,
    /// The `n` eigenvalues `μ = λ²` of the Hessenberg block `W₁₁` of the square-reduced form.
    pub squared: Vec<c64>,
    /// `‖H_ham‖_F`, the Frobenius norm of the Hamiltonian matrix whose eigenvalues were
    /// computed (see `departure`).
    pub norm: f64,
    /// The real Schur form `T` of `W₁₁` (quasi-upper-triangular, standardised 2×2 blocks;
    /// no Schur vectors): `squared[k]` is the eigenvalue at diagonal position `k`. Used by
    /// [`HamiltonianEigenvalues::condition`].
    pub schur_w11: Mat<f64>,
    /// Relative departure of the input from Hamiltonian structure,
    /// `‖H − H_ham‖_F / ‖H‖_F`, where `H_ham` is the nearest Hamiltonian matrix in the
    /// Frobenius norm (`A = (H₁₁ − H₂₂ᵀ)/2`, `G`, `Q` the symmetric parts of `H₁₂`, `H₂₁`):
    /// the eigenvalues are those of `H_ham`. At most
    /// [`crate::tol::HAMILTONIAN_DEPARTURE`]` · 2n`, else the call is an error.
    pub departure: f64,
}

impl HamiltonianEigenvalues {
    /// Eigenvalue condition number `κ(μ_k) = ‖x‖‖y‖/|yᴴx|` of `μ_k = squared[k]` as an
    /// eigenvalue of `W₁₁` (`x`, `y` its right and left eigenvectors), computed from the Schur
    /// form [`schur_w11`](Self::schur_w11) by back- and forward substitution (`O(n²)`; the
    /// orthogonal Schur vectors do not change it; LAPACK `dtrsna`'s quantity `1/s`). Near a
    /// coincident eigenvalue the substitution pivots are floored at `ε‖T‖_F`, so the value is
    /// huge rather than infinite; `f64::INFINITY` for an index out of range.
    pub fn condition(&self, k: usize) -> f64 {
        let t = &self.schur_w11;
        let n = t.nrows();
        if k >= n {
            return f64::INFINITY;
        }
        let (start, size) = if k > 0 && t[(k, k - 1)] != 0.0 {
            (k - 1, 2)
        } else if k + 1 < n && t[(k + 1, k)] != 0.0 {
            (k, 2)
        } else {
            (k, 1)
        };
        let mu = self.squared[k];
        let smin = (tol::EPS * t.norm_l2()).max(f64::MIN_POSITIVE);
        let zero = c64::new(0.0, 0.0);
        // Right eigenvector x (zero below the block), left eigenvector as z = ȳ, Tᵀz = μz
        // (zero above the block).
        let mut x = vec![zero; n];
        let mut z = vec![zero; n];
        if size == 1 {
            x[start] = c64::new(1.0, 0.0);
            z[start] = c64::new(1.0, 0.0);
        } else {
            // Standard block [[a, b], [c, a]], μ = a ± iω: x = (b, ±iω), z = (c, ±iω).
            let (b, c) = (t[(start, start + 1)], t[(start + 1, start)]);
            let w = c64::new(0.0, mu.im);
            x[start] = c64::new(b, 0.0);
            x[start + 1] = w;
            z[start] = c64::new(c, 0.0);
            z[start + 1] = w;
        }
        let blocks = blocks_of(t);
        let pos = blocks.iter().position(|&(s0, _)| s0 == start).unwrap_or(0);
        // Back substitution over the blocks above, column oriented: r = −T[..start, block]·x,
        // then (T_ii − μI) x_i = r_i and r[..i0] −= T[..i0, i]·x_i.
        let mut r = vec![zero; start];
        for j in start..start + size {
            let col = &t.col_as_slice(j)[..start];
            for (ri, &tij) in r.iter_mut().zip(col) {
                *ri -= x[j] * tij;
            }
        }
        for &(i0, sz) in blocks[..pos].iter().rev() {
            let rhs = [r[i0], if sz == 2 { r[i0 + 1] } else { zero }];
            let sol = solve_shifted(t, i0, sz, mu, rhs, false, smin);
            for d in 0..sz {
                x[i0 + d] = sol[d];
                let col = &t.col_as_slice(i0 + d)[..i0];
                for (ri, &tij) in r[..i0].iter_mut().zip(col) {
                    *ri -= sol[d] * tij;
                }
            }
        }
        // Forward substitution over the blocks below: (T_iiᵀ − μI) z_i = −Σ_{j<i} T_ji z_j.
        for &(i0, sz) in &blocks[pos + 1..] {
            let mut r = [zero; 2];
            for (d, ri) in r.iter_mut().enumerate().take(sz) {
                let col = &t.col_as_slice(i0 + d)[start..i0];
                let acc: c64 = z[start..i0].iter().zip(col).map(|(&zj, &tj)| zj * tj).sum();
                *ri = -acc;
            }
            let sol = solve_shifted(t, i0, sz, mu, r, true, smin);
            z[i0..i0 + sz].copy_from_slice(&sol[..sz]);
        }
        let dot: c64 = (start..start + size).map(|j| z[j] * x[j]).sum();
        let nx = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        let nz = z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        let d = dot.norm();
        if d > 0.0 { nx * nz / d } else { f64::INFINITY }
    }

    /// First-order error bound of the computed pair `±λ_k = ±√μ_k`
    /// (`eigenvalues[2k]`, `eigenvalues[2k+1]`): with `δμ = ε·‖H‖_F²·κ(μ_k)` (the backward
    /// error of working on `H²`, times the [`condition`](Self::condition) of `μ_k`),
    /// `δλ = δμ / max(|λ_k|, √δμ)`, i.e. `δμ/|λ|` and at most `√δμ` near `λ = 0`
    /// (`√(μ + δμ) − √μ`). Not a rigorous bound: growth factors `O(n)` of the forming and the
    /// reduction are omitted, and it is first order in `δμ`.
    pub fn error_bound(&self, k: usize) -> f64 {
        self.error_bound_for(k, self.condition(k))
    }

    /// [`error_bound`](Self::error_bound) with a given condition number `kappa` in place of
    /// `κ(μ_k)` (`O(1)`, no eigenvectors): with an upper bound on `κ`, a cheap screen for
    /// which eigenvalues need the `O(n²)` [`condition`](Self::condition).
    pub fn error_bound_for(&self, k: usize, kappa: f64) -> f64 {
        let Some(&l) = self.eigenvalues.get(2 * k) else {
            return f64::INFINITY;
        };
        let dmu = tol::EPS * self.norm * self.norm * kappa;
        if dmu == 0.0 {
            return 0.0;
        }
        dmu / l.norm().max(dmu.sqrt())
    }

    /// First-order error estimate `ε·‖H‖_F² / max(|λ|, √ε·‖H‖_F)` of a computed eigenvalue
    /// `λ` with condition number 1 (multiply by `κ(λ)` for others): the absolute error the
    /// square-reduced method can make on `λ` (module docs). For `|λ| ≈ ‖H‖` it is `ε‖H‖`,
    /// as for a backward-stable method on `H`; it grows as `|λ|` decreases, up to `√ε·‖H‖`.
    pub fn error_estimate(&self, lambda: c64) -> f64 {
        let nh = self.norm;
        let floor = tol::EPS.sqrt() * nh;
        if nh == 0.0 {
            return 0.0;
        }
        tol::EPS * nh * nh / lambda.norm().max(floor)
    }
}

/// Name used in errors.
const WHAT: &str = "hamiltonian_eigenvalues";

/// Eigenvalues of a real Hamiltonian matrix `H = [[A, G], [Q, −Aᵀ]]` (`G`, `Q` symmetric) by
/// Van Loan's square-reduced method.
///
/// # Arguments
/// * `h` — real `2n×2n` Hamiltonian matrix (`n = 0` gives no eigenvalues). Rounding-level
///   asymmetry of `G`, `Q` (or `H₂₂ ≠ −H₁₁ᵀ`) is projected away; see
///   [`HamiltonianEigenvalues::departure`].
///
/// # Tolerances
/// The input must be Hamiltonian to [`crate::tol::HAMILTONIAN_DEPARTURE`]` · 2n` relative
/// (Frobenius norm). The QR iteration on `W₁₁` uses the deflation criteria of
/// [`real_schur`](super::real_schur).
///
/// # Errors
/// * [`LinalgError::NotSquare`] if `h` is not square.
/// * [`LinalgError::InvalidArgument`] if its order is odd, or if it is not Hamiltonian
///   (departure above the tolerance, with its value in the message).
/// * [`LinalgError::NonFinite`] if `h` has a NaN or infinite entry.
/// * [`LinalgError::NoConvergence`] if the QR iteration on `W₁₁` fails (not observed).
///
/// # Method
/// Van Loan (1984): form `W = H²`, reduce it by the symplectic orthogonal Paige–Van Loan
/// reduction to `[[W₁₁, W₁₂], [0, W₁₁ᵀ]]` with `W₁₁` upper Hessenberg, compute the
/// eigenvalues `μ` of `W₁₁` by the Francis double-shift QR algorithm (multishift from order
/// [`EIGENVALUES_MULTISHIFT_CROSSOVER`]), and return `±√μ`. See the module documentation.
///
/// # Numerical aspects
/// Eigenvalues with `|λ| ≈ ‖H‖` are as accurate as with the unstructured QR; small ones have
/// an absolute error up to `ε‖H‖²/|λ|` (at most `√ε‖H‖`) instead of `ε‖H‖`
/// ([`HamiltonianEigenvalues::error_estimate`]). The `±` pairing is exact. Use the
/// unstructured [`real_schur_eigenvalues`](super::real_schur_eigenvalues) (or a
/// structure-preserving backward-stable method) when small eigenvalues must be accurate.
///
/// # Example
/// ```
/// use faer::mat;
/// // H = [[0, 1], [−4, 0]] (A = 0, G = 1, Q = −4): eigenvalues ±2j.
/// let h = mat![[0.0, 1.0], [-4.0, 0.0]];
/// let r = linalg::schur::hamiltonian_eigenvalues(h.as_ref()).unwrap();
/// assert_eq!(r.eigenvalues.len(), 2);
/// assert!(r.eigenvalues.iter().all(|l| l.re == 0.0 && (l.im.abs() - 2.0).abs() < 1e-14));
/// ```
#[doc(alias = "hamileig")]
#[doc(alias = "mb04zd")]
#[doc(alias = "mb03sd")]
pub fn hamiltonian_eigenvalues(h: MatRef<'_, f64>) -> Result<HamiltonianEigenvalues, LinalgError> {
    check_square("H", h)?;
    let n2 = h.nrows();
    if n2 % 2 != 0 {
        return Err(LinalgError::InvalidArgument {
            what: WHAT,
            detail: format!("a Hamiltonian matrix has even order, H is {n2}×{n2}"),
        });
    }
    check_finite("H", h)?;
    let n = n2 / 2;
    // The nearest Hamiltonian matrix: A = (H11 − H22ᵀ)/2, G = sym(H12), Q = sym(H21).
    let a = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (h[(i, j)] - h[(n + j, n + i)]));
    let g = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (h[(i, n + j)] + h[(j, n + i)]));
    let q = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (h[(n + i, j)] + h[(n + j, i)]));
    let mut dep2 = 0.0;
    let mut ham2 = 0.0;
    for j in 0..n {
        for i in 0..n {
            let (d11, d22) = (h[(i, j)] - a[(i, j)], h[(n + i, n + j)] + a[(j, i)]);
            let (d12, d21) = (h[(i, n + j)] - g[(i, j)], h[(n + i, j)] - q[(i, j)]);
            dep2 += d11 * d11 + d22 * d22 + d12 * d12 + d21 * d21;
            ham2 += 2.0 * a[(i, j)] * a[(i, j)] + g[(i, j)] * g[(i, j)] + q[(i, j)] * q[(i, j)];
        }
    }
    let norm = ham2.sqrt();
    let hnorm = h.norm_l2();
    let departure = if hnorm > 0.0 { dep2.sqrt() / hnorm } else { 0.0 };
    let allowed = tol::HAMILTONIAN_DEPARTURE * n2.max(1) as f64;
    if departure > allowed {
        return Err(LinalgError::InvalidArgument {
            what: WHAT,
            detail: format!(
                "H ({n2}×{n2}) is not Hamiltonian: relative departure {departure:e} > {allowed:e}"
            ),
        });
    }
    let w11 = square_reduce(a.as_ref(), g.as_ref(), q.as_ref());
    let (squared, schur_w11) = hessenberg_schur_values(w11)?;
    let mut eigenvalues = Vec::with_capacity(n2);
    for &mu in &squared {
        let l = principal_sqrt(mu);
        eigenvalues.push(l);
        eigenvalues.push(-l);
    }
    Ok(HamiltonianEigenvalues { eigenvalues, squared, norm, schur_w11, departure })
}

/// Eigenvalues of an upper Hessenberg matrix by the QR algorithm, without the Hessenberg
/// reduction that [`real_schur_eigenvalues`](super::real_schur_eigenvalues) starts with.
///
/// # Errors
/// * [`LinalgError::NotSquare`] / [`LinalgError::NonFinite`] for a non-square or non-finite
///   `h`.
/// * [`LinalgError::InvalidArgument`] if an entry below the subdiagonal is nonzero.
/// * [`LinalgError::NoConvergence`] as for [`real_schur`](super::real_schur).
///
/// # Example
/// ```
/// let h = faer::mat![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [0.0, 7.0, 8.0]];
/// let ev = linalg::schur::hessenberg_eigenvalues(h.as_ref()).unwrap();
/// let trace: f64 = ev.iter().map(|l| l.re).sum();
/// assert!((trace - 14.0).abs() < 1e-12);
/// ```
#[doc(alias = "hseqr")]
pub fn hessenberg_eigenvalues(h: MatRef<'_, f64>) -> Result<Vec<c64>, LinalgError> {
    check_square("H", h)?;
    check_finite("H", h)?;
    let n = h.nrows();
    for j in 0..n {
        for i in j + 2..n {
            if h[(i, j)] != 0.0 {
                return Err(LinalgError::InvalidArgument {
                    what: "hessenberg_eigenvalues",
                    detail: format!(
                        "H ({n}×{n}) is not upper Hessenberg: H({i}, {j}) = {:e}",
                        h[(i, j)]
                    ),
                });
            }
        }
    }
    Ok(hessenberg_schur_values(h.to_owned())?.0)
}

/// The QR iteration without Schur vectors on an upper Hessenberg `t` (checked by the
/// caller): the eigenvalues in diagonal order and the Schur factor.
fn hessenberg_schur_values(mut t: Mat<f64>) -> Result<(Vec<c64>, Mat<f64>), LinalgError> {
    let n = t.nrows();
    // A Z with no rows: every update of the Schur vectors is empty.
    let mut z = Mat::<f64>::zeros(0, n);
    if n < EIGENVALUES_MULTISHIFT_CROSSOVER {
        francis::francis_qr(&mut t, &mut z)?;
    } else {
        multishift::multishift_qr(&mut t, &mut z, multishift::MULTISHIFT_MIN)?;
    }
    let mut out = Vec::with_capacity(n);
    for (start, size) in blocks_of(&t) {
        out.extend(block_eigenvalues(&t, start, size));
    }
    Ok((out, t))
}

/// Solves `(B − μI) v = r` (or `(Bᵀ − μI) v = r` when `transpose`) for the diagonal block
/// `B = t[i0..i0+sz, i0..i0+sz]` (`sz` 1 or 2), with pivots floored at `smin`.
fn solve_shifted(
    t: &Mat<f64>,
    i0: usize,
    sz: usize,
    mu: c64,
    r: [c64; 2],
    transpose: bool,
    smin: f64,
) -> [c64; 2] {
    let zero = c64::new(0.0, 0.0);
    if sz == 1 {
        let mut d = c64::new(t[(i0, i0)], 0.0) - mu;
        if d.norm() < smin {
            d = c64::new(smin, 0.0);
        }
        return [r[0] / d, zero];
    }
    let (mut b01, mut b10) = (t[(i0, i0 + 1)], t[(i0 + 1, i0)]);
    if transpose {
        std::mem::swap(&mut b01, &mut b10);
    }
    let m00 = c64::new(t[(i0, i0)], 0.0) - mu;
    let m11 = c64::new(t[(i0 + 1, i0 + 1)], 0.0) - mu;
    // The 2×2 determinant has the units of T²: floor it at smin·(size of the block).
    let scale = (m00.norm() + b01.abs()).max(b10.abs() + m11.norm()).max(smin);
    let mut det = m00 * m11 - c64::new(b01 * b10, 0.0);
    if det.norm() < smin * scale {
        det = c64::new(smin * scale, 0.0);
    }
    [(r[0] * m11 - r[1] * b01) / det, (r[1] * m00 - r[0] * b10) / det]
}

/// Principal square root (`Re ≥ 0`) by the cancellation-free formula; a real negative
/// argument (zero imaginary part of either sign) gives an exactly imaginary root with
/// positive imaginary part.
fn principal_sqrt(mu: c64) -> c64 {
    let (a, b) = (mu.re, mu.im);
    if b == 0.0 {
        return if a >= 0.0 { c64::new(a.sqrt(), 0.0) } else { c64::new(0.0, (-a).sqrt()) };
    }
    let r = a.hypot(b);
    let s = (0.5 * (r + a.abs())).sqrt();
    if a >= 0.0 { c64::new(s, 0.5 * b / s) } else { c64::new(0.5 * b.abs() / s, s.copysign(b)) }
}

/// `W₁₁` of the square-reduced form of `H = [[A, G], [Q, −Aᵀ]]` (upper Hessenberg, entries
/// below the subdiagonal exactly zero). `g`, `q` are symmetric.
fn square_reduce(a: MatRef<'_, f64>, g: MatRef<'_, f64>, q: MatRef<'_, f64>) -> Mat<f64> {
    let n = a.nrows();
    // W = H² = [[A² + GQ, AG − (AG)ᵀ], [QA − (QA)ᵀ, (A² + GQ)ᵀ]].
    let mut wn = a * a + g * q;
    let ag = a * g;
    let qa = q * a;
    let mut wg = Mat::<f64>::from_fn(n, n, |i, j| ag[(i, j)] - ag[(j, i)]);
    let mut wq = Mat::<f64>::from_fn(n, n, |i, j| qa[(i, j)] - qa[(j, i)]);
    let mut u = vec![0.0; n];
    let mut work = vec![0.0; n];
    for k in 0..n.saturating_sub(1) {
        let r0 = k + 1;
        let m = n - r0;
        // 1. diag(P, P) with P·Q_W(k+1.., k) = β·e₁.
        u[..m].copy_from_slice(&wq.col_as_slice(k)[r0..]);
        let tau = francis::householder(&mut u[..m]);
        if tau != 0.0 {
            let beta = u[0];
            u[0] = 1.0;
            let uu = &u[..m];
            reflect_rows(&mut wn, r0, uu, tau, k, n);
            reflect_cols(&mut wn, r0, uu, tau, 0, n, &mut work);
            reflect_skew(&mut wg, r0, uu, tau, 0, &mut work);
            reflect_skew(&mut wq, r0, uu, tau, r0, &mut work);
            for i in r0..n {
                wq[(i, k)] = 0.0;
                wq[(k, i)] = 0.0;
            }
            wq[(r0, k)] = beta;
            wq[(k, r0)] = -beta;
        }
        // 2. Symplectic Givens rotation in the plane (k+1, n+k+1) annihilating Q_W(k+1, k).
        let (qv, nv) = (wq[(r0, k)], wn[(r0, k)]);
        if qv != 0.0 {
            let r = nv.hypot(qv);
            // With x_j' = c·x_j + s·x_{n+j}: Q_W'(k, j) = c·Q_W(k, j) + s·N(j, k) = 0.
            let (c, s) = (nv / r, qv / r);
            givens(&mut wn, &mut wg, &mut wq, r0, c, s);
            wq[(r0, k)] = 0.0;
            wq[(k, r0)] = 0.0;
            wn[(r0, k)] = r;
        }
        // 3. diag(P, P) with P·N(k+1.., k) = β·e₁.
        if m >= 2 {
            u[..m].copy_from_slice(&wn.col_as_slice(k)[r0..]);
            let tau = francis::householder(&mut u[..m]);
            if tau != 0.0 {
                let beta = u[0];
                u[0] = 1.0;
                let uu = &u[..m];
                reflect_rows(&mut wn, r0, uu, tau, r0, n);
                reflect_cols(&mut wn, r0, uu, tau, 0, n, &mut work);
                reflect_skew(&mut wg, r0, uu, tau, 0, &mut work);
                reflect_skew(&mut wq, r0, uu, tau, r0, &mut work);
                wn[(r0, k)] = beta;
                for i in r0 + 1..n {
                    wn[(i, k)] = 0.0;
                }
            }
        }
    }
    wn
}

/// `X[r0.., c0..c1] ← P·X[r0.., c0..c1]` with `P = I − τuuᵀ` acting on rows `r0..r0+len(u)`.
fn reflect_rows(x: &mut Mat<f64>, r0: usize, u: &[f64], tau: f64, c0: usize, c1: usize) {
    let m = u.len();
    for j in c0..c1 {
        let col = &mut x.col_as_slice_mut(j)[r0..r0 + m];
        let s = tau * dot(col, u);
        axpy(col, -s, u);
    }
}

/// `X[rlo..rhi, r0..] ← X[rlo..rhi, r0..]·P` with `P = I − τuuᵀ` acting on columns
/// `r0..r0+len(u)`; `work` has at least `rhi` entries.
fn reflect_cols(
    x: &mut Mat<f64>,
    r0: usize,
    u: &[f64],
    tau: f64,
    rlo: usize,
    rhi: usize,
    work: &mut [f64],
) {
    let w = &mut work[rlo..rhi];
    w.fill(0.0);
    for (i, &ui) in u.iter().enumerate() {
        axpy(w, ui, &x.col_as_slice(r0 + i)[rlo..rhi]);
    }
    for (i, &ui) in u.iter().enumerate() {
        axpy(&mut x.col_as_slice_mut(r0 + i)[rlo..rhi], -tau * ui, w);
    }
}

/// `S ← P S P` for a skew-symmetric `S` restricted to rows and columns `lo..n`, with
/// `P = I − τuuᵀ` acting on `r0..n` (`lo ≤ r0`, `len(u) = n − r0`): since `uᵀSu = 0`,
/// `PSP = S + u pᵀ − p uᵀ` with `p = τSu`. Each entry gets `(uᵢpⱼ − pᵢuⱼ)`, so exact
/// skew-symmetry (and the zero diagonal) is preserved in floating point.
fn reflect_skew(s: &mut Mat<f64>, r0: usize, u: &[f64], tau: f64, lo: usize, work: &mut [f64]) {
    let n = s.nrows();
    let p = &mut work[lo..n];
    p.fill(0.0);
    for (i, &ui) in u.iter().enumerate() {
        axpy(p, ui, &s.col_as_slice(r0 + i)[lo..n]);
    }
    for v in p.iter_mut() {
        *v *= tau;
    }
    let off = r0 - lo;
    for j in lo..n {
        let pj = p[j - lo];
        let col = &mut s.col_as_slice_mut(j)[lo..n];
        if j < r0 {
            // u_j = 0: only the rows in the support change, by u_i·p_j.
            axpy(&mut col[off..], pj, u);
        } else {
            let uj = u[j - r0];
            let (pa, pb) = p.split_at(off);
            axpy(&mut col[..off], -uj, pa);
            skew_update(&mut col[off..], u, pj, pb, uj);
        }
    }
}

/// `y ← y + α·x`, compiled for the CPU's widest SIMD level (`pulp` runtime dispatch, as the
/// Francis kernel does); no fused multiply-adds, so the rounding is that of the scalar loop.
#[inline]
fn axpy(y: &mut [f64], alpha: f64, x: &[f64]) {
    Arch::new().dispatch(
        #[inline(always)]
        || {
            for (a, &b) in y.iter_mut().zip(x) {
                *a += alpha * b;
            }
        },
    );
}

/// `yᵢ ← yᵢ + (uᵢ·pⱼ − pᵢ·uⱼ)` (the skew rank-2 update of one column), SIMD-dispatched.
#[inline]
fn skew_update(y: &mut [f64], u: &[f64], pj: f64, p: &[f64], uj: f64) {
    Arch::new().dispatch(
        #[inline(always)]
        || {
            for ((a, &ui), &pi) in y.iter_mut().zip(u).zip(p) {
                *a += ui * pj - pi * uj;
            }
        },
    );
}

/// `xᵀy` with four partial sums (vectorisable), SIMD-dispatched.
#[inline]
fn dot(x: &[f64], y: &[f64]) -> f64 {
    Arch::new().dispatch(
        #[inline(always)]
        || {
            let mut acc = [0.0f64; 4];
            let (xc, xr) = x.split_at(x.len() - x.len() % 4);
            let (yc, yr) = y.split_at(xc.len());
            for (a, b) in xc.chunks_exact(4).zip(yc.chunks_exact(4)) {
                for l in 0..4 {
                    acc[l] += a[l] * b[l];
                }
            }
            let tail: f64 = xr.iter().zip(yr).map(|(a, b)| a * b).sum();
            (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
        },
    )
}

/// The symplectic Givens rotation `x_j ← c·x_j + s·x_{n+j}`, `x_{n+j} ← −s·x_j + c·x_{n+j}`
/// applied as a similarity to the skew-Hamiltonian `W = [[N, G], [Q, Nᵀ]]`, on the stored
/// blocks `N`, `G`, `Q` (only row and column `j` of each change; `W`'s 2×2 block on
/// `{j, n+j}` is `N(j,j)·I` and is invariant).
fn givens(wn: &mut Mat<f64>, wg: &mut Mat<f64>, wq: &mut Mat<f64>, j: usize, c: f64, s: f64) {
    let n = wn.nrows();
    for i in 0..n {
        if i == j {
            continue;
        }
        let (nij, gij, qij, nji) = (wn[(i, j)], wg[(i, j)], wq[(i, j)], wn[(j, i)]);
        wn[(i, j)] = c * nij + s * gij;
        let g = c * gij - s * nij;
        wg[(i, j)] = g;
        wg[(j, i)] = -g;
        let q = c * qij + s * nji;
        wq[(i, j)] = q;
        wq[(j, i)] = -q;
        wn[(j, i)] = c * nji - s * qij;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schur::real_schur_eigenvalues;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, rng, with_spectrum};

    /// A random Hamiltonian `[[A, G], [Q, −Aᵀ]]` with `G`, `Q` symmetric.
    fn random_hamiltonian(r: &mut impl rand::Rng, n: usize) -> Mat<f64> {
        let a = random_mat(r, n, n);
        let g0 = random_mat(r, n, n);
        let q0 = random_mat(r, n, n);
        Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => g0[(i, j - n)] + g0[(j - n, i)],
            (false, true) => q0[(i - n, j)] + q0[(j, i - n)],
            (false, false) => -a[(j - n, i - n)],
        })
    }

    /// Greedy multiset matching; each eigenvalue of `a` must be within `tol(λ)` of an unused
    /// one of `b`.
    #[track_caller]
    fn assert_matches(a: &[c64], b: &[c64], tol: impl Fn(c64) -> f64) {
        assert_eq!(a.len(), b.len());
        let mut used = vec![false; b.len()];
        for x in a {
            let (k, d) = b
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, y)| (k, (x - y).norm()))
                .min_by(|p, q| p.1.total_cmp(&q.1))
                .unwrap();
            assert!(
                d <= tol(*x),
                "eigenvalue {x} unmatched (closest {d:e}, allowed {:e})",
                tol(*x)
            );
            used[k] = true;
        }
    }

    #[test]
    fn matches_unstructured_qr_on_random_hamiltonians() {
        let mut r = rng(11);
        for n in [1usize, 2, 3, 5, 10, 40, 80] {
            let h = random_hamiltonian(&mut r, n);
            let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
            let u = real_schur_eigenvalues(h.as_ref()).unwrap();
            assert_eq!(s.eigenvalues.len(), 2 * n);
            assert_eq!(s.departure, 0.0);
            // Van Loan's bound with a generous constant for κ and the QR's own error.
            let nh = s.norm;
            assert_matches(&s.eigenvalues, &u, |l| 1e3 * s.error_estimate(l) + 1e-12 * nh);
        }
    }

    #[test]
    fn pairing_is_exact() {
        let mut r = rng(12);
        let h = random_hamiltonian(&mut r, 30);
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        for pair in s.eigenvalues.chunks(2) {
            assert_eq!(pair[0], -pair[1]);
            assert!(pair[0].re >= 0.0);
        }
        // Complex μ come in conjugate pairs, giving quadruples λ, −λ, λ̄, −λ̄.
        for mu in s.squared.iter().filter(|m| m.im != 0.0) {
            assert!(s.squared.iter().any(|m| *m == mu.conj()));
        }
        let sum: c64 = s.eigenvalues.iter().sum();
        assert_eq!(sum, c64::new(0.0, 0.0));
    }

    #[test]
    fn large_eigenvalues_are_accurate_small_ones_within_the_bound() {
        // A = diag(100, 10, 1, 0.1, 0.01, 1e-3)-like spectrum, G, Q small: eigenvalues ≈ ±λ(A).
        let mut r = rng(13);
        let a = with_spectrum(&mut r, &[-100.0, -10.0, -1.0, -0.1, -0.01, -1e-3], &[]);
        let n = 6;
        let g = random_mat(&mut r, n, n) * 1e-3;
        let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => g[(i, j - n)] + g[(j - n, i)],
            (false, true) => 0.0,
            (false, false) => -a[(j - n, i - n)],
        });
        // With Q = 0 the eigenvalues are exactly ±λ(A).
        let exact: Vec<c64> = [100.0, 10.0, 1.0, 0.1, 0.01, 1e-3]
            .iter()
            .flat_map(|&x| [c64::new(x, 0.0), c64::new(-x, 0.0)])
            .collect();
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        let nh = s.norm;
        let eps = f64::EPSILON;
        // Relative to ‖H‖ for the large ones, Van Loan's ε‖H‖²/|λ| for the small ones.
        assert_matches(&s.eigenvalues, &exact, |l| 100.0 * (eps * nh + s.error_estimate(l)));
        let big = s.eigenvalues.iter().filter(|l| l.norm() > 50.0).count();
        assert_eq!(big, 2);
        for l in s.eigenvalues.iter().filter(|l| l.norm() > 50.0) {
            assert!((l.norm() - 100.0).abs() <= 100.0 * eps * nh, "{l}");
        }
    }

    #[test]
    fn accuracy_loss_of_small_eigenvalues_is_real_and_bounded() {
        // Eigenvalues ±1e-4 next to ±1e4 after a random orthogonal symplectic change of
        // basis: the square-reduced error on ±1e-4 is far above ε‖H‖ but below the bound.
        let mut r = rng(14);
        let n = 4;
        let a = with_spectrum(&mut r, &[-1e4, -1e-4, -3.0, -0.5], &[]);
        let g = random_mat(&mut r, n, n);
        let g = &g + g.transpose();
        let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => g[(i, j - n)],
            (false, true) => 0.0,
            (false, false) => -a[(j - n, i - n)],
        });
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        let small = s.eigenvalues.iter().copied().filter(|l| l.norm() < 1e-2).collect::<Vec<_>>();
        assert_eq!(small.len(), 2, "{:?}", s.eigenvalues);
        for l in small {
            let err = (l.norm() - 1e-4).abs();
            // The loss is real: far above what a backward-stable method on H achieves
            // (ε‖H‖ ≈ 3e-12; the unstructured QR gets ≈ 1e-12 here) ...
            assert!(err >= 1e3 * f64::EPSILON * s.norm, "{l}: error only {err:e}");
            // ... and within the documented bound (κ ≈ 1 here, up to the ‖H‖ estimate).
            assert!(err <= 10.0 * s.error_estimate(l), "{l}: {err:e} vs {:e}", s.error_estimate(l));
        }
    }

    #[test]
    fn imaginary_eigenvalues_are_exactly_imaginary() {
        // H(γ) of G(s) = 1/(s² + 2ζs + 1) at γ below its peak 1/(2ζ√(1−ζ²)): two imaginary
        // pairs ±jω₁, ±jω₂ around the resonance.
        let zeta: f64 = 0.05;
        let peak = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
        let gamma = 0.9 * peak;
        let (a, b, c) = ([[0.0, 1.0], [-1.0, -2.0 * zeta]], [0.0, 1.0], [1.0, 0.0]);
        let h = Mat::from_fn(4, 4, |i, j| match (i < 2, j < 2) {
            (true, true) => a[i][j],
            (true, false) => b[i] * b[j - 2] / gamma,
            (false, true) => -c[i - 2] * c[j] / gamma,
            (false, false) => -a[j - 2][i - 2],
        });
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        let imag: Vec<f64> =
            s.eigenvalues.iter().filter(|l| l.re == 0.0 && l.im > 0.0).map(|l| l.im).collect();
        assert_eq!(imag.len(), 2, "{:?}", s.eigenvalues);
        // |G(jω)| = γ at those frequencies.
        for w in imag {
            let g = 1.0 / c64::new(1.0 - w * w, 2.0 * zeta * w).norm();
            assert!((g - gamma).abs() <= 1e-10 * gamma, "|G(j{w})| = {g} vs γ = {gamma}");
        }
        // Above the peak: no imaginary eigenvalue.
        let h2 =
            Mat::from_fn(4, 4, |i, j| h[(i, j)] * if (i < 2) != (j < 2) { 0.9 / 1.1 } else { 1.0 });
        let s2 = hamiltonian_eigenvalues(h2.as_ref()).unwrap();
        assert!(s2.eigenvalues.iter().all(|l| l.re.abs() > 1e-3), "{:?}", s2.eigenvalues);
    }

    #[test]
    fn bad_input_is_an_error() {
        let odd = Mat::<f64>::zeros(3, 3);
        assert!(matches!(
            hamiltonian_eigenvalues(odd.as_ref()),
            Err(LinalgError::InvalidArgument { detail, .. }) if detail.contains("3×3")
        ));
        let rect = Mat::<f64>::zeros(2, 4);
        assert!(matches!(
            hamiltonian_eigenvalues(rect.as_ref()),
            Err(LinalgError::NotSquare { rows: 2, cols: 4, .. })
        ));
        let mut nan = Mat::<f64>::zeros(4, 4);
        nan[(1, 2)] = f64::NAN;
        assert!(matches!(
            hamiltonian_eigenvalues(nan.as_ref()),
            Err(LinalgError::NonFinite { row: 1, col: 2, .. })
        ));
        let mut not_ham = Mat::<f64>::identity(4, 4);
        not_ham[(0, 1)] = 1.0;
        assert!(matches!(
            hamiltonian_eigenvalues(not_ham.as_ref()),
            Err(LinalgError::InvalidArgument { detail, .. }) if detail.contains("not Hamiltonian")
        ));
        assert!(
            hamiltonian_eigenvalues(Mat::<f64>::zeros(0, 0).as_ref())
                .unwrap()
                .eigenvalues
                .is_empty()
        );
        let not_hess = faer::mat![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]];
        assert!(matches!(
            hessenberg_eigenvalues(not_hess.as_ref()),
            Err(LinalgError::InvalidArgument { detail, .. }) if detail.contains("H(2, 0)")
        ));
    }

    #[test]
    fn rounding_level_asymmetry_is_projected() {
        let mut r = rng(15);
        let mut h = random_hamiltonian(&mut r, 5);
        h[(0, 6)] += 1e-15;
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        assert!(s.departure > 0.0 && s.departure < 1e-15);
    }

    #[test]
    fn hessenberg_entry_point_matches_real_schur() {
        let mut r = rng(16);
        for n in [0usize, 1, 2, 7, 30] {
            let a = random_mat(&mut r, n, n);
            let hess = crate::schur::hessenberg::hessenberg_only(a.as_ref());
            let e1 = hessenberg_eigenvalues(hess.as_ref()).unwrap();
            let e2 = real_schur_eigenvalues(a.as_ref()).unwrap();
            assert_eq!(e1, e2, "n = {n}");
        }
    }

    #[test]
    fn condition_is_one_for_a_normal_square() {
        // A symmetric, G = Q = 0: W₁₁ is similar to A², symmetric, so every κ(μ) = 1.
        let mut r = rng(17);
        let n = 12;
        let a0 = random_mat(&mut r, n, n);
        let a = &a0 + a0.transpose();
        let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (false, false) => -a[(j - n, i - n)],
            _ => 0.0,
        });
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        for k in 0..n {
            let c = s.condition(k);
            assert!((c - 1.0).abs() < 1e-8, "κ(μ_{k}) = {c}");
        }
        assert_eq!(s.condition(n), f64::INFINITY);
    }

    #[test]
    fn condition_matches_eigenvector_formula() {
        // κ_k = ‖v_k‖·‖u_k‖ with V the right eigenvectors of T and the rows u_k of V⁻¹.
        let mut r = rng(18);
        let h = random_hamiltonian(&mut r, 8);
        let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
        let evd = s.schur_w11.eigen().unwrap();
        let v = evd.U().to_owned();
        use faer::linalg::solvers::DenseSolveCore;
        let vinv = v.partial_piv_lu().inverse();
        let ev: Vec<c64> = (0..8).map(|k| evd.S()[k]).collect();
        for k in 0..8 {
            let mu = s.squared[k];
            let j = (0..8)
                .min_by(|&a, &b| (ev[a] - mu).norm().total_cmp(&(ev[b] - mu).norm()))
                .unwrap();
            let nv = (0..8).map(|i| v[(i, j)].norm_sqr()).sum::<f64>().sqrt();
            let nu = (0..8).map(|i| vinv[(j, i)].norm_sqr()).sum::<f64>().sqrt();
            let want = nv * nu;
            let got = s.condition(k);
            assert!((got - want).abs() <= 1e-6 * want, "κ(μ_{k}): {got} vs {want}");
            assert!(s.error_bound(k) > 0.0);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        /// Agreement with the unstructured QR within Van Loan's bound, and exact pairing.
        #[test]
        fn agrees_with_unstructured(seed in any::<u64>(), n in 1usize..16) {
            let mut r = rng(seed);
            let h = random_hamiltonian(&mut r, n);
            let s = hamiltonian_eigenvalues(h.as_ref()).unwrap();
            let u = real_schur_eigenvalues(h.as_ref()).unwrap();
            let nh = s.norm;
            // Eigenvalue condition numbers of random matrices are moderate; allow 1e4.
            assert_matches(&s.eigenvalues, &u, |l| 1e4 * s.error_estimate(l) + 1e-10 * nh);
            for pair in s.eigenvalues.chunks(2) {
                prop_assert_eq!(pair[0], -pair[1]);
            }
            // The per-eigenvalue first-order bound (with κ(μ)) covers the actual error, up to
            // its documented omitted growth factor and the unstructured QR's own error.
            for k in 0..n {
                let l = s.eigenvalues[2 * k];
                let d = u.iter().map(|y| (y - l).norm()).fold(f64::INFINITY, f64::min);
                let allowed = 10.0 * s.error_bound(k) + 1e-13 * nh * (1.0 + s.condition(k));
                prop_assert!(d <= allowed, "λ = {}: error {:e} > {:e}", l, d, allowed);
            }
        }
    }
}
