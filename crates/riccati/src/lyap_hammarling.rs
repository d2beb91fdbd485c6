//! Cholesky factor of the solution of a stable Lyapunov equation by Hammarling's method,
//! without forming the solution.
//!
//! $$AX + XA^\top + BB^\top = 0,\qquad X = UU^\top$$
//! $$AXA^\top - X + BB^\top = 0,\qquad X = UU^\top \text{ (discrete)}$$
//!
//! `A` is reduced to complex Schur form `A = Q T Qᴴ` (the real Schur form with its 2×2 blocks
//! split by unitary rotations), `Qᴴ B` to an upper-triangular `R` with `RRᴴ = QᴴBBᴴQ`, and
//! the upper-triangular factor `V` of `Y = Qᴴ X Q = VVᴴ` is computed one column at a time
//! from the last: with `T = [[T₁, t], [0, λ]]`, `R = [[R₁, r], [0, ρ]]`, `V = [[V₁, v], [0, ν]]`
//!
//! * continuous: `ν = |ρ| / √(−2 Re λ)`, `(T₁ + λ̄ I) v = −(ν t + ρ̄ r / ν)`, and the
//!   remaining equation has the right-hand-side factor `[R₁, r − (ρ/ν) v]`;
//! * discrete: `ν = |ρ| / √(1 − |λ|²)`, `(λ̄ T₁ − I) v = −(λ̄ ν t + ρ̄ r / ν)`, and with
//!   `y = T₁ v + ν t` the remaining factor is `[R₁, √(1−|λ|²) y − λ (ρ̄/|ρ|) r]`;
//!
//! each time re-triangularized by Givens rotations (a rank-one update of a triangular
//! factor). Finally `L = QV` is complex with `LLᴴ = X` real, so `X = [Re L, Im L][Re L, Im L]ᵀ`
//! and a QR factorization of that `n×2n` real matrix gives the real triangular `U`.
//!
//! # References
//!
//! * S. J. Hammarling, "Numerical solution of the stable, non-negative definite Lyapunov
//!   equation", *IMA J. Numer. Anal.* 2(3):303–323, 1982 (§§3–6: the complex recurrence, and
//!   the discrete-time case).
//! * SLICOT `SB03OD` (same problem; it works in real arithmetic with 2×2 blocks).

use faer::{Mat, MatRef, c64};

use crate::check;
use crate::error::RiccatiError;

/// Cholesky factor `U` of the solution of a stable Lyapunov equation, with diagnostics.
#[derive(Debug, Clone)]
pub struct LyapunovFactor {
    /// Upper-triangular `n×n` factor with non-negative diagonal, `X = U Uᵀ`.
    pub u: Mat<f64>,
    /// Relative residual of `X = UUᵀ`. Continuous: `‖AX + XAᵀ + BBᵀ‖_F / (2‖A‖_F‖U‖_F² +
    /// ‖B‖_F²)`; discrete: `‖AXAᵀ − X + BBᵀ‖_F / ((‖A‖_F² + 1)‖U‖_F² + ‖B‖_F²)`, computed
    /// from `AU` and `U` (`X` itself is never needed).
    pub residual: f64,
    /// Distance of the spectrum of `A` from the stability boundary: `min −Re λ`
    /// (continuous) or `min (1 − |λ|)` (discrete). The factor's condition grows like its
    /// inverse.
    pub stability_margin: f64,
}

/// Cholesky factor of the controllability-type Gramian: `AX + XAᵀ + BBᵀ = 0`, `X = UUᵀ`.
///
/// # Arguments
///
/// * `a` — `n×n`, Hurwitz stable (all `Re λ < 0`).
/// * `b` — `n×m` (any `m ≥ 0`).
///
/// For the observability form `AᵀX + XA + CᵀC = 0` pass `a.transpose()` and `c.transpose()`.
///
/// # Errors
///
/// * [`RiccatiError::NotSquare`], [`RiccatiError::DimensionMismatch`] for wrong sizes.
/// * [`RiccatiError::NonFinite`] for NaN/∞ entries.
/// * [`RiccatiError::Unstable`] naming the eigenvalue if `A` has `Re λ ≥ 0` (then `X`
///   need not exist or be semidefinite).
/// * [`RiccatiError::Linalg`] if the Schur form does not converge.
///
/// # Method
///
/// Hammarling (1982) on the complex Schur form; see the module documentation.
///
/// # Numerical aspects
///
/// Working with `U` instead of `X` halves the dynamic range: `U` is accurate where `X =
/// UUᵀ` would lose small singular values to rounding (balanced truncation needs them).
///
/// # Example
///
/// ```
/// let a = faer::mat![[-1.0, 2.0], [0.0, -3.0]];
/// let b = faer::mat![[1.0], [1.0]];
/// let f = riccati::lyap_cholesky(a.as_ref(), b.as_ref()).unwrap();
/// let x = &f.u * f.u.transpose();
/// let res = &a * &x + &x * a.transpose() + &b * b.transpose();
/// assert!(res.norm_max() < 1e-14);
/// ```
#[doc(alias = "lyapchol")]
pub fn lyap_cholesky(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<LyapunovFactor, RiccatiError> {
    factor(a, b, Kind::Continuous)
}

/// Cholesky factor of the discrete (Stein) equation `AXAᵀ − X + BBᵀ = 0`, `X = UUᵀ`.
///
/// # Arguments
///
/// * `a` — `n×n`, Schur stable (all `|λ| < 1`).
/// * `b` — `n×m`.
///
/// # Errors
///
/// As [`lyap_cholesky`], with [`RiccatiError::Unstable`] for `|λ| ≥ 1`.
///
/// # Method
///
/// Hammarling (1982, §6), discrete-time recurrence on the complex Schur form.
///
/// # Example
///
/// ```
/// let a = faer::mat![[0.5, 1.0], [0.0, -0.2]];
/// let b = faer::mat![[1.0], [0.5]];
/// let f = riccati::dlyap_cholesky(a.as_ref(), b.as_ref()).unwrap();
/// assert!(f.residual < 1e-14);
/// ```
#[doc(alias = "dlyapchol")]
pub fn dlyap_cholesky(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
) -> Result<LyapunovFactor, RiccatiError> {
    factor(a, b, Kind::Discrete)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Continuous,
    Discrete,
}

fn factor(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    kind: Kind,
) -> Result<LyapunovFactor, RiccatiError> {
    let n = check::square("A", a)?;
    check::rows("B", b, n)?;
    check::finite("A", a)?;
    check::finite("B", b)?;
    if n == 0 {
        return Ok(LyapunovFactor {
            u: Mat::zeros(0, 0),
            residual: 0.0,
            stability_margin: f64::INFINITY,
        });
    }
    let schur = linalg::schur::real_schur(a)?;
    let (t, q) = complex_schur(schur.t.as_ref(), schur.z.as_ref());
    // Stability (same test as the Gramians) and margin.
    let eigs: Vec<c64> = (0..n).map(|k| t[(k, k)]).collect();
    let region = match kind {
        Kind::Continuous => crate::gram::Region::Continuous,
        Kind::Discrete => crate::gram::Region::Discrete,
    };
    crate::gram::check_stable(&eigs, crate::gram::balanced_norm1(a), region)?;
    let margin = eigs
        .iter()
        .map(|l| match kind {
            Kind::Continuous => -l.re,
            Kind::Discrete => 1.0 - l.norm(),
        })
        .fold(f64::INFINITY, f64::min);
    // R upper triangular with RRᴴ = B̃B̃ᴴ, B̃ = Qᴴ B.
    let bc = Mat::<c64>::from_fn(n, b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
    let bt = q.adjoint() * &bc;
    let r = triangular_factor_c(bt.as_ref());
    let v = match kind {
        Kind::Continuous => hammarling_continuous(t.as_ref(), r),
        Kind::Discrete => hammarling_discrete(t.as_ref(), r),
    };
    let l = &q * &v;
    let m =
        Mat::<f64>::from_fn(n, 2 * n, |i, j| if j < n { l[(i, j)].re } else { l[(i, j - n)].im });
    let u = triangular_factor_r(m.as_ref());
    let residual = factor_residual(a, b, u.as_ref(), kind);
    Ok(LyapunovFactor { u, residual, stability_margin: margin })
}

/// Relative residual of `X = UUᵀ` for the Lyapunov (`kind`) equation with `BBᵀ`.
fn factor_residual(a: MatRef<'_, f64>, b: MatRef<'_, f64>, u: MatRef<'_, f64>, kind: Kind) -> f64 {
    let au = a * u;
    let bb = b * b.transpose();
    let fu = check::frob(u);
    let fb = check::frob(b);
    let fa = check::frob(a);
    let (res, denom) = match kind {
        Kind::Continuous => {
            (&au * u.transpose() + u * au.transpose() + &bb, 2.0 * fa * fu * fu + fb * fb)
        }
        Kind::Discrete => {
            (&au * au.transpose() - u * u.transpose() + &bb, (fa * fa + 1.0) * fu * fu + fb * fb)
        }
    };
    if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 }
}

/// Complex Schur form `A = Q T Qᴴ` from the real one `A = Z S Zᵀ`: every 2×2 block of `S`
/// (complex pair) is triangularized by the unitary matrix `[v, w]` built from its
/// eigenvector `v` for the eigenvalue with positive imaginary part.
pub(crate) fn complex_schur(s: MatRef<'_, f64>, z: MatRef<'_, f64>) -> (Mat<c64>, Mat<c64>) {
    let n = s.nrows();
    let mut t = Mat::<c64>::from_fn(n, n, |i, j| c64::new(s[(i, j)], 0.0));
    let mut q = Mat::<c64>::from_fn(n, n, |i, j| c64::new(z[(i, j)], 0.0));
    for (k, size) in crate::sylvester_bartels_stewart::quasi_blocks(s) {
        if size != 2 {
            continue;
        }
        let (p, qq, r, d) = (s[(k, k)], s[(k, k + 1)], s[(k + 1, k)], s[(k + 1, k + 1)]);
        // Eigenvalue λ = (p+d)/2 + i·√(−disc); eigenvector v = [q, λ − p].
        let half = 0.5 * (p - d);
        let disc = half * half + qq * r;
        let lambda = c64::new(0.5 * (p + d), (-disc).max(0.0).sqrt());
        let (v1, v2) = if qq.abs() >= r.abs() {
            (c64::new(qq, 0.0), lambda - c64::new(p, 0.0))
        } else {
            (lambda - c64::new(d, 0.0), c64::new(r, 0.0))
        };
        let nv = (v1.norm_sqr() + v2.norm_sqr()).sqrt();
        let (g11, g21) = (v1 / nv, v2 / nv);
        // G = [[g11, −conj(g21)], [g21, conj(g11)]] is unitary with first column v.
        let (g12, g22) = (-g21.conj(), g11.conj());
        // T ← Gᴴ T on rows k, k+1.
        for j in 0..n {
            let (x, y) = (t[(k, j)], t[(k + 1, j)]);
            t[(k, j)] = g11.conj() * x + g21.conj() * y;
            t[(k + 1, j)] = g12.conj() * x + g22.conj() * y;
        }
        // T ← T G and Q ← Q G on columns k, k+1.
        for i in 0..n {
            let (x, y) = (t[(i, k)], t[(i, k + 1)]);
            t[(i, k)] = x * g11 + y * g21;
            t[(i, k + 1)] = x * g12 + y * g22;
            let (x, y) = (q[(i, k)], q[(i, k + 1)]);
            q[(i, k)] = x * g11 + y * g21;
            q[(i, k + 1)] = x * g12 + y * g22;
        }
        t[(k + 1, k)] = c64::new(0.0, 0.0);
    }
    (t, q)
}

/// Upper-triangular `n×n` `R` with `RRᴴ = BBᴴ` for a complex `n×m` `B`: QR of `BᴴJ`, then
/// `R = J R'ᴴ J` (`J` the reversal).
fn triangular_factor_c(b: MatRef<'_, c64>) -> Mat<c64> {
    let (n, m) = (b.nrows(), b.ncols());
    let mut r = Mat::<c64>::zeros(n, n);
    if m == 0 {
        return r;
    }
    let mj = Mat::<c64>::from_fn(m, n, |i, j| b[(n - 1 - j, i)].conj());
    let qr = mj.qr();
    let rp = qr.thin_R();
    for i in 0..rp.nrows() {
        for j in i..n {
            // R[n−1−j, n−1−i] = conj(R'[i, j]).
            r[(n - 1 - j, n - 1 - i)] = rp[(i, j)].conj();
        }
    }
    r
}

/// Upper-triangular `n×n` `U` with non-negative diagonal and `UUᵀ = MMᵀ` for a real `n×p` `M`.
fn triangular_factor_r(m: MatRef<'_, f64>) -> Mat<f64> {
    let (n, p) = (m.nrows(), m.ncols());
    let mut u = Mat::<f64>::zeros(n, n);
    if p == 0 {
        return u;
    }
    let mj = Mat::<f64>::from_fn(p, n, |i, j| m[(n - 1 - j, i)]);
    let qr = mj.qr();
    let rp = qr.thin_R();
    for i in 0..rp.nrows() {
        for j in i..n {
            u[(n - 1 - j, n - 1 - i)] = rp[(i, j)];
        }
    }
    for j in 0..n {
        if u[(j, j)] < 0.0 {
            for i in 0..=j {
                u[(i, j)] = -u[(i, j)];
            }
        }
    }
    u
}

/// Applies the Givens rotations that fold the column `rhat` (rows `0..k`) into the leading
/// `k×k` upper-triangular block of `r`: afterwards `R₁R₁ᴴ` equals the old `R₁R₁ᴴ + r̂r̂ᴴ`.
fn fold_column(r: &mut Mat<c64>, rhat: &mut [c64], k: usize) {
    for i in (0..k).rev() {
        let a = r[(i, i)];
        let b = rhat[i];
        if b == c64::new(0.0, 0.0) {
            continue;
        }
        if a == c64::new(0.0, 0.0) {
            for p in 0..=i {
                let ci = r[(p, i)];
                r[(p, i)] = rhat[p];
                rhat[p] = -ci;
            }
            continue;
        }
        let h = a.norm().hypot(b.norm());
        let c = a.norm() / h;
        let s = (b / a).conj() * c;
        for p in 0..=i {
            let (ci, rp) = (r[(p, i)], rhat[p]);
            r[(p, i)] = ci * c + s * rp;
            rhat[p] = rp * c - s.conj() * ci;
        }
        rhat[i] = c64::new(0.0, 0.0);
    }
}

/// Continuous recurrence: `V` upper triangular with `T VVᴴ + VVᴴ Tᴴ + RRᴴ = 0`, for `T`
/// upper triangular with `Re t_kk < 0` (checked by the caller) and `R` upper triangular.
fn hammarling_continuous(t: MatRef<'_, c64>, mut r: Mat<c64>) -> Mat<c64> {
    let n = t.nrows();
    let zero = c64::new(0.0, 0.0);
    let mut v = Mat::<c64>::zeros(n, n);
    let mut rhat = vec![zero; n];
    for k in (0..n).rev() {
        let lambda = t[(k, k)];
        let rho = r[(k, k)];
        let nu = rho.norm() / (-2.0 * lambda.re).sqrt();
        v[(k, k)] = c64::new(nu, 0.0);
        if k == 0 {
            break;
        }
        if nu == 0.0 {
            for i in 0..k {
                rhat[i] = r[(i, k)];
            }
        } else {
            let lbar = lambda.conj();
            for i in (0..k).rev() {
                let mut s = -(t[(i, k)] * nu + rho.conj() * r[(i, k)] / nu);
                for j in i + 1..k {
                    s -= t[(i, j)] * v[(j, k)];
                }
                v[(i, k)] = s / (t[(i, i)] + lbar);
            }
            let ratio = rho / nu;
            for i in 0..k {
                rhat[i] = r[(i, k)] - ratio * v[(i, k)];
            }
        }
        fold_column(&mut r, &mut rhat, k);
    }
    v
}

/// Discrete recurrence: `V` upper triangular with `T VVᴴ Tᴴ − VVᴴ + RRᴴ = 0`, for `T` upper
/// triangular with `|t_kk| < 1` (checked by the caller) and `R` upper triangular.
fn hammarling_discrete(t: MatRef<'_, c64>, mut r: Mat<c64>) -> Mat<c64> {
    let n = t.nrows();
    let zero = c64::new(0.0, 0.0);
    let mut v = Mat::<c64>::zeros(n, n);
    let mut rhat = vec![zero; n];
    for k in (0..n).rev() {
        let lambda = t[(k, k)];
        let rho = r[(k, k)];
        let abs_l = lambda.norm();
        let alpha = ((1.0 - abs_l) * (1.0 + abs_l)).sqrt();
        let nu = rho.norm() / alpha;
        v[(k, k)] = c64::new(nu, 0.0);
        if k == 0 {
            break;
        }
        if nu == 0.0 {
            for i in 0..k {
                rhat[i] = r[(i, k)];
            }
        } else {
            let lbar = lambda.conj();
            for i in (0..k).rev() {
                let mut s = -(lbar * t[(i, k)] * nu + rho.conj() * r[(i, k)] / nu);
                for j in i + 1..k {
                    s -= lbar * t[(i, j)] * v[(j, k)];
                }
                v[(i, k)] = s / (lbar * t[(i, i)] - 1.0);
            }
            let phase = rho.conj() / rho.norm();
            for i in 0..k {
                let mut y = t[(i, k)] * nu;
                for j in i..k {
                    y += t[(i, j)] * v[(j, k)];
                }
                rhat[i] = y * alpha - lambda * phase * r[(i, k)];
            }
        }
        fold_column(&mut r, &mut rhat, k);
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    fn cmat(re: &Mat<f64>, im: &Mat<f64>) -> Mat<c64> {
        Mat::from_fn(re.nrows(), re.ncols(), |i, j| c64::new(re[(i, j)], im[(i, j)]))
    }

    fn upper(mut m: Mat<c64>) -> Mat<c64> {
        for j in 0..m.ncols() {
            for i in j + 1..m.nrows() {
                m[(i, j)] = c64::new(0.0, 0.0);
            }
        }
        m
    }

    #[test]
    fn complex_recurrences_solve_their_equations() {
        let mut g = rng(5);
        for n in [1, 2, 5, 9] {
            let mut t = upper(cmat(&random_mat(&mut g, n, n), &random_mat(&mut g, n, n)));
            let r = upper(cmat(&random_mat(&mut g, n, n), &random_mat(&mut g, n, n)));
            let rr = &r * r.adjoint();
            // Continuous: shift the diagonal left.
            for k in 0..n {
                t[(k, k)] = c64::new(-0.2 - t[(k, k)].re.abs(), t[(k, k)].im);
            }
            let v = hammarling_continuous(t.as_ref(), r.clone());
            let x = &v * v.adjoint();
            let res = &t * &x + &x * t.adjoint() + &rr;
            assert!(res.norm_max() < 1e-12 * (1.0 + x.norm_max()), "n={n}: {}", res.norm_max());
            // Discrete: scale the diagonal into the unit disc.
            for k in 0..n {
                let d = t[(k, k)];
                t[(k, k)] = d * (0.9 / (d.norm() + 0.5));
            }
            let v = hammarling_discrete(t.as_ref(), r.clone());
            let x = &v * v.adjoint();
            let res = &t * &x * t.adjoint() - &x + &rr;
            assert!(res.norm_max() < 1e-12 * (1.0 + x.norm_max()), "n={n}: {}", res.norm_max());
        }
    }

    #[test]
    fn triangular_factors_reproduce_gram_matrices() {
        let mut g = rng(9);
        for (n, m) in [(4, 1), (4, 6), (3, 3)] {
            let b = cmat(&random_mat(&mut g, n, m), &random_mat(&mut g, n, m));
            let r = triangular_factor_c(b.as_ref());
            let d = &r * r.adjoint() - &b * b.adjoint();
            assert!(d.norm_max() < 1e-13);
            for j in 0..n {
                for i in j + 1..n {
                    assert_eq!(r[(i, j)], c64::new(0.0, 0.0));
                }
            }
            let br = random_mat(&mut g, n, m);
            let u = triangular_factor_r(br.as_ref());
            let d = &u * u.transpose() - &br * br.transpose();
            assert!(d.norm_max() < 1e-13);
            assert!((0..n).all(|j| u[(j, j)] >= 0.0));
        }
    }
}
