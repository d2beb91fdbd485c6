//! Matrix exponential by Padé scaling and squaring, and the block exponentials that give the
//! exact zero- and first-order-hold discretizations of `ẋ = Ax + Bu`.
//!
//! $$e^{A} = \bigl(r_m(2^{-s}A)\bigr)^{2^s}, \qquad r_m(X) = q_m(X)^{-1} p_m(X)$$
//!
//! where `r_m` is the `[m/m]` Padé approximant, `m ∈ {3, 5, 7, 9, 13}` and `s ≥ 0` are chosen so
//! that the backward error is below the unit roundoff at minimal cost.
//!
//! # References
//!
//! * N. J. Higham, "The scaling and squaring method for the matrix exponential revisited",
//!   *SIAM J. Matrix Anal. Appl.* 26(4):1179–1193, 2005 — Padé degrees, `θ_m` thresholds,
//!   evaluation schemes for `r_m`.
//! * A. H. Al-Mohy and N. J. Higham, "A new scaling and squaring algorithm for the matrix
//!   exponential", *SIAM J. Matrix Anal. Appl.* 31(3):970–989, 2009 — Algorithm 5.1: degree
//!   and scaling from `d_p = ‖A^p‖₁^{1/p}` instead of `‖A‖₁`, and the correction `ℓ(A, m)`,
//!   which avoid overscaling of non-normal matrices.
//! * C. F. Van Loan, "Computing integrals involving the matrix exponential", *IEEE Trans.
//!   Automat. Control* 23(3):395–404, 1978 — block-triangular exponentials for [`zoh`] and
//!   [`foh`].
//! * G. F. Franklin, J. D. Powell, M. Workman, *Digital Control of Dynamic Systems*, 3rd ed.,
//!   1998, §6.3 — the triangle (first-order) hold equivalent.

use faer::Mat;
use faer::MatRef;
use faer::linalg::solvers::Solve;

use crate::c64;
use crate::cond::{estimate_norm1, norm1};
use crate::error::{LinalgError, check_finite, check_square};
use crate::tol::{EXPM_THETA, EXPM_UNIT_ROUNDOFF};

/// The matrix exponential `e^A` and how it was computed.
#[derive(Debug, Clone)]
pub struct Expm {
    /// `e^A`, `n×n`.
    pub value: Mat<f64>,
    /// Number `s` of squarings: the Padé approximant was evaluated at `2^{-s}A`.
    pub squarings: u32,
    /// Degree `m ∈ {3, 5, 7, 9, 13}` of the diagonal Padé approximant used (`0` for `n = 0`).
    pub pade_degree: u32,
}

/// Matrix exponential `e^A = Σ_k A^k / k!` of a real square matrix.
///
/// # Arguments
///
/// * `a` — `n×n`, finite. `n = 0` is allowed and gives the empty matrix.
///
/// # Tolerances
///
/// None to choose: the degree/scaling thresholds `θ_m` are in [`crate::tol::EXPM_THETA`]
/// and target a backward error of [`crate::tol::EXPM_UNIT_ROUNDOFF`].
///
/// # Errors
///
/// * [`LinalgError::NotSquare`] if `a` is not square.
/// * [`LinalgError::NonFinite`] if `a` has a NaN or infinite entry.
/// * [`LinalgError::Overflow`] if `e^A` (or an intermediate power) is not representable, e.g.
///   when `A` has an eigenvalue with real part above `≈ 709`.
///
/// # Method
///
/// Al-Mohy & Higham (2009), Algorithm 5.1: with `d_p = ‖A^p‖₁^{1/p}` (exact where the power is
/// formed, otherwise estimated by [`crate::cond::estimate_norm1`]), the smallest degree
/// `m ∈ {3, 5, 7, 9}` with `max(d_p, d_{p+1}) ≤ θ_m` and `ℓ(A, m) = 0` is taken; otherwise
/// `m = 13` with `s = ⌈log₂(min(η₃, η₄)/θ₁₃)⌉ + ℓ(2^{-s}A, 13)`. `r_m` is evaluated with the
/// even/odd splitting `p_m = V + U`, `q_m = V − U` of Higham (2005) (six products for
/// `m = 13`), `q_m` is inverted by LU with partial pivoting, and the result is squared `s`
/// times. Matrices whose squares overflow fall back to Higham's (2005) `s` from `‖A‖₁`.
///
/// # Numerical aspects
///
/// Backward stable in the sense `r_m(2^{-s}A)^{2^s} = e^{A + ΔA}` with `‖ΔA‖ ≤ u‖A‖` in exact
/// arithmetic; the forward error also depends on the conditioning of `e^A`, which grows with
/// the non-normality of `A`.
///
/// # Example
///
/// ```
/// let w = 2.0_f64;
/// let a = faer::mat![[0.0, w], [-w, 0.0]];
/// let e = linalg::expm::expm(a.as_ref()).unwrap();
/// assert!((e.value[(0, 0)] - w.cos()).abs() < 1e-14);
/// assert!((e.value[(0, 1)] - w.sin()).abs() < 1e-14);
/// ```
pub fn expm(a: MatRef<'_, f64>) -> Result<Expm, LinalgError> {
    check_square("expm: A", a)?;
    check_finite("expm: A", a)?;
    if a.nrows() == 0 {
        return Ok(Expm { value: Mat::zeros(0, 0), squarings: 0, pade_degree: 0 });
    }
    expm_checked(a)
}

/// Matrix exponential `e^A` of a complex square matrix.
///
/// # Errors
///
/// As [`expm`]: [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] (real or imaginary
/// part not finite), [`LinalgError::Overflow`].
///
/// # Method
///
/// `A = X + iY` is mapped to the real `2n×2n` matrix `R = [[X, −Y], [Y, X]]`, an algebra
/// homomorphism of `ℂ^{n×n}` into `ℝ^{2n×2n}`, so `e^R = [[Re e^A, −Im e^A], [Im e^A, Re e^A]]`
/// and [`expm`] of `R` gives `e^A`. This costs about 8× a native complex implementation but
/// shares all of its degree/scaling logic.
///
/// # Example
///
/// ```
/// use linalg::c64;
/// let a = faer::mat![[c64::new(0.0, std::f64::consts::PI)]];
/// let e = linalg::expm::expm_c64(a.as_ref()).unwrap();
/// assert!((e[(0, 0)] - c64::new(-1.0, 0.0)).norm() < 1e-15);
/// ```
pub fn expm_c64(a: MatRef<'_, c64>) -> Result<Mat<c64>, LinalgError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(LinalgError::NotSquare { what: "expm_c64: A", rows: n, cols: a.ncols() });
    }
    for j in 0..n {
        for i in 0..n {
            if !(a[(i, j)].re.is_finite() && a[(i, j)].im.is_finite()) {
                return Err(LinalgError::NonFinite { what: "expm_c64: A", row: i, col: j });
            }
        }
    }
    if n == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let r = Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        let z = a[(i % n, j % n)];
        match (i < n, j < n) {
            (true, true) | (false, false) => z.re,
            (true, false) => -z.im,
            (false, true) => z.im,
        }
    });
    let e = expm_checked(r.as_ref())?.value;
    Ok(Mat::from_fn(n, n, |i, j| c64::new(e[(i, j)], e[(i + n, j)])))
}

/// `e^A` for a square, finite, nonempty `a`.
fn expm_checked(a: MatRef<'_, f64>) -> Result<Expm, LinalgError> {
    let a = a.to_owned();
    let a2 = &a * &a;
    if !all_finite(a2.as_ref()) {
        return expm_huge(a);
    }
    // Step 2: η₁ from estimates of ‖A⁴‖ and ‖A⁶‖ without forming them.
    let d6_est = power_norm_est(&[&a2, &a2, &a2]).powf(1.0 / 6.0);
    let d4_est = power_norm_est(&[&a2, &a2]).powf(1.0 / 4.0);
    let eta1 = d4_est.max(d6_est);
    if eta1 <= theta(3) && ell(a.as_ref(), 3) == 0 {
        return finish(&a, &[&a2], 3, 0);
    }
    let a4 = &a2 * &a2;
    if !all_finite(a4.as_ref()) {
        return expm_huge(a);
    }
    let d4 = norm1(a4.as_ref()).powf(1.0 / 4.0);
    let eta2 = d4.max(d6_est);
    if eta2 <= theta(5) && ell(a.as_ref(), 5) == 0 {
        return finish(&a, &[&a2, &a4], 5, 0);
    }
    let a6 = &a2 * &a4;
    if !all_finite(a6.as_ref()) {
        return expm_huge(a);
    }
    let d6 = norm1(a6.as_ref()).powf(1.0 / 6.0);
    let d8 = power_norm_est(&[&a4, &a4]).powf(1.0 / 8.0);
    let eta3 = d6.max(d8);
    if eta3 <= theta(7) && ell(a.as_ref(), 7) == 0 {
        return finish(&a, &[&a2, &a4, &a6], 7, 0);
    }
    if eta3 <= theta(9) && ell(a.as_ref(), 9) == 0 {
        let a8 = &a4 * &a4;
        return finish(&a, &[&a2, &a4, &a6, &a8], 9, 0);
    }
    let d10 = power_norm_est(&[&a4, &a6]).powf(1.0 / 10.0);
    let eta4 = d8.max(d10);
    let eta5 = eta3.min(eta4);
    if !eta5.is_finite() {
        // ‖A⁸‖ or ‖A¹⁰‖ overflows.
        return expm_huge(a);
    }
    let s0 = squarings_for(eta5);
    let mut s = s0;
    {
        let scaled = scaled_copy(&a, s0, 1);
        s += ell(scaled.as_ref(), 13);
    }
    let a_s = scaled_copy(&a, s, 1);
    let a2_s = scaled_copy(&a2, s, 2);
    let a4_s = scaled_copy(&a4, s, 4);
    let a6_s = scaled_copy(&a6, s, 6);
    finish(&a_s, &[&a2_s, &a4_s, &a6_s], 13, s)
}

/// Path for matrices whose powers overflow: Higham (2005) scaling from `‖A‖₁`, then the
/// powers of the scaled matrix.
fn expm_huge(a: Mat<f64>) -> Result<Expm, LinalgError> {
    let s0 = squarings_for(norm1(a.as_ref()));
    let mut a_s = scaled_copy(&a, s0, 1);
    let extra = ell(a_s.as_ref(), 13);
    let s = s0 + extra;
    if extra > 0 {
        a_s = scaled_copy(&a, s, 1);
    }
    let a2 = &a_s * &a_s;
    let a4 = &a2 * &a2;
    let a6 = &a2 * &a4;
    if !all_finite(a6.as_ref()) {
        return Err(LinalgError::Overflow { what: "expm" });
    }
    finish(&a_s, &[&a2, &a4, &a6], 13, s)
}

/// `s = max(⌈log₂(η/θ₁₃)⌉, 0)`.
fn squarings_for(eta: f64) -> u32 {
    let s = (eta / theta(13)).log2().ceil();
    if s.is_nan() || s <= 0.0 {
        0
    } else {
        // η ≤ f64::MAX ⇒ s ≤ 1024.
        s.min(f64::from(u32::MAX)) as u32
    }
}

/// `θ_m` from the table in `tol.rs`.
fn theta(m: u32) -> f64 {
    EXPM_THETA.iter().find(|(d, _)| *d == m).map_or(0.0, |(_, t)| *t)
}

/// Copy of `x` multiplied by `(2^{-s})^k`, one exact power-of-two factor at a time so that
/// intermediate values never underflow before the final one would.
fn scaled_copy(x: &Mat<f64>, s: u32, k: u32) -> Mat<f64> {
    let mut y = x.clone();
    if s == 0 {
        return y;
    }
    // 2^{-s} is representable (possibly subnormal) for s ≤ 1074; split larger s.
    let mut remaining = u64::from(s) * u64::from(k);
    while remaining > 0 {
        let step = remaining.min(1000);
        let c = (-(step as f64)).exp2();
        for j in 0..y.ncols() {
            for i in 0..y.nrows() {
                y[(i, j)] *= c;
            }
        }
        remaining -= step;
    }
    y
}

/// Estimate of `‖F₁F₂⋯F_k‖₁` from products with the factors (never forming the product).
fn power_norm_est(factors: &[&Mat<f64>]) -> f64 {
    let n = factors.first().map_or(0, |f| f.nrows());
    estimate_norm1(n, |x, transpose| {
        if transpose {
            for f in factors.iter() {
                *x = f.transpose() * &*x;
            }
        } else {
            for f in factors.iter().rev() {
                *x = *f * &*x;
            }
        }
    })
}

/// `ℓ(A, m) = max(⌈log₂(α/u) / (2m)⌉, 0)` with `α = |c_{2m+1}| ‖|A|^{2m+1}‖₁ / ‖A‖₁`
/// (Al-Mohy & Higham 2009, eq. (5.1)): extra squarings needed because the leading term of
/// the Padé backward error series is not small enough.
fn ell(a: MatRef<'_, f64>, m: u32) -> u32 {
    let anorm = norm1(a);
    if anorm == 0.0 {
        return 0;
    }
    let p = 2 * m + 1;
    // ‖|A|^p‖₁ = max(( |A|ᵀ )^p 𝟙) for the nonnegative |A|, computed exactly in log₂ form
    // (normalising at every step so that nothing overflows).
    let n = a.nrows();
    let mut v = vec![1.0_f64; n];
    let mut log2_norm = 0.0_f64;
    for _ in 0..p {
        let mut w = vec![0.0_f64; n];
        for j in 0..n {
            let mut s = 0.0;
            for i in 0..n {
                s += a[(i, j)].abs() * v[i];
            }
            w[j] = s;
        }
        let mx = w.iter().fold(0.0_f64, |acc, &x| acc.max(x));
        if mx == 0.0 {
            return 0;
        }
        log2_norm += mx.log2();
        for x in w.iter_mut() {
            *x /= mx;
        }
        v = w;
    }
    let log2_alpha = pade_error_coeff(m).log2() + log2_norm - anorm.log2();
    let l = ((log2_alpha - EXPM_UNIT_ROUNDOFF.log2()) / f64::from(2 * m)).ceil();
    if l.is_nan() || l <= 0.0 { 0 } else { l.min(f64::from(u32::MAX / 2)) as u32 }
}

/// `|c_{2m+1}| = (m!)² / ((2m)! (2m+1)!)`: leading coefficient of `e^{-x} r_m(x) − 1`.
fn pade_error_coeff(m: u32) -> f64 {
    let mut c = 1.0_f64;
    for k in 1..=m {
        c *= f64::from(k) * f64::from(k);
    }
    for k in 1..=2 * m {
        c /= f64::from(k);
    }
    for k in 1..=2 * m + 1 {
        c /= f64::from(k);
    }
    c
}

/// Coefficients `b_0, …, b_m` of the `[m/m]` Padé numerator `p_m(x) = Σ b_k x^k`
/// (`q_m(x) = p_m(−x)`), scaled as in Higham (2005), eq. (2.2) and Table 2.2 code.
fn pade_coefficients(m: u32) -> &'static [f64] {
    match m {
        3 => &[120.0, 60.0, 12.0, 1.0],
        5 => &[30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0],
        7 => &[17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0],
        9 => &[
            17643225600.0,
            8821612800.0,
            2075673600.0,
            302702400.0,
            30270240.0,
            2162160.0,
            110880.0,
            3960.0,
            90.0,
            1.0,
        ],
        _ => &[
            64764752532480000.0,
            32382376266240000.0,
            7771770303897600.0,
            1187353796428800.0,
            129060195264000.0,
            10559470521600.0,
            670442572800.0,
            33522128640.0,
            1323241920.0,
            40840800.0,
            960960.0,
            16380.0,
            182.0,
            1.0,
        ],
    }
}

/// Evaluates `r_m(A)` from `A` and its even powers `[A², A⁴, …]` and squares `s` times.
fn finish(a: &Mat<f64>, even: &[&Mat<f64>], m: u32, s: u32) -> Result<Expm, LinalgError> {
    let n = a.nrows();
    let b = pade_coefficients(m);
    let ident = Mat::<f64>::identity(n, n);
    let (u, v) = if m == 13 {
        // Higham (2005), eq. (2.12)–(2.13): U = A[A₆(b₁₃A₆ + b₁₁A₄ + b₉A₂) + b₇A₆ + b₅A₄ +
        // b₃A₂ + b₁I], V = A₆(b₁₂A₆ + b₁₀A₄ + b₈A₂) + b₆A₆ + b₄A₄ + b₂A₂ + b₀I.
        let (a2, a4, a6) = (even[0], even[1], even[2]);
        let u_in = a6 * (a6 * b[13] + a4 * b[11] + a2 * b[9]);
        let u_in = u_in + a6 * b[7] + a4 * b[5] + a2 * b[3] + &ident * b[1];
        let u = a * u_in;
        let v_in = a6 * (a6 * b[12] + a4 * b[10] + a2 * b[8]);
        let v = v_in + a6 * b[6] + a4 * b[4] + a2 * b[2] + &ident * b[0];
        (u, v)
    } else {
        // U = A Σ_k b_{2k+1} A^{2k}, V = Σ_k b_{2k} A^{2k}.
        let mut u_in = &ident * b[1];
        let mut v = &ident * b[0];
        for (k, p) in even.iter().enumerate() {
            let deg = 2 * (k + 1);
            if deg + 1 < b.len() {
                u_in += *p * b[deg + 1];
            }
            if deg < b.len() {
                v += *p * b[deg];
            }
        }
        (a * u_in, v)
    };
    let q = &v - &u;
    let mut r = &v + &u;
    if !all_finite(q.as_ref()) || !all_finite(r.as_ref()) {
        return Err(LinalgError::Overflow { what: "expm" });
    }
    let lu = q.partial_piv_lu();
    lu.solve_in_place(r.as_mut());
    if !all_finite(r.as_ref()) {
        // q_m(2^{-s}A) is well conditioned for ‖2^{-s}A‖ ≤ θ_m (Higham 2005, §2), so this
        // only happens when rounding of huge entries has already lost the result.
        return Err(LinalgError::Overflow { what: "expm" });
    }
    for _ in 0..s {
        r = &r * &r;
        if !all_finite(r.as_ref()) {
            return Err(LinalgError::Overflow { what: "expm" });
        }
    }
    Ok(Expm { value: r, squarings: s, pade_degree: m })
}

/// Whether every entry is finite.
fn all_finite(x: MatRef<'_, f64>) -> bool {
    (0..x.ncols()).all(|j| (0..x.nrows()).all(|i| x[(i, j)].is_finite()))
}

/// Zero-order-hold discretization `(Ad, Bd)` of `ẋ = Ax + Bu`.
///
/// $$A_d = e^{A t_s}, \qquad B_d = \int_0^{t_s} e^{A\sigma}\,d\sigma\; B,$$
///
/// so that `x_{k+1} = Ad x_k + Bd u_k` holds exactly for inputs held constant on each
/// sampling interval.
#[derive(Debug, Clone)]
pub struct Zoh {
    /// `Ad = e^{A·ts}`, `n×n`.
    pub ad: Mat<f64>,
    /// `Bd = ∫₀^{ts} e^{Aσ} dσ · B`, `n×m`.
    pub bd: Mat<f64>,
}

/// Zero-order-hold discretization by one block exponential (Van Loan 1978).
///
/// $$\exp\left(\begin{bmatrix} A & B \\ 0 & 0 \end{bmatrix} t_s\right)
///   = \begin{bmatrix} A_d & B_d \\ 0 & I \end{bmatrix}$$
///
/// # Arguments
///
/// * `a` — `n×n`; `b` — `n×m` (`m = 0` allowed); `ts > 0` the sampling time.
///
/// # Errors
///
/// * [`LinalgError::NotSquare`] if `a` is not square.
/// * [`LinalgError::DimensionMismatch`] if `b` does not have `n` rows.
/// * [`LinalgError::NonFinite`] if `a` or `b` has a NaN or infinite entry.
/// * [`LinalgError::InvalidArgument`] if `ts` is not finite and positive.
/// * [`LinalgError::Overflow`] from [`expm`].
///
/// # Method
///
/// [`expm`] of the `(n+m)×(n+m)` block matrix; no inverse of `A` is needed, so singular `A`
/// (integrators) is handled exactly.
///
/// # Example
///
/// ```
/// // Double integrator: Ad = [[1, ts], [0, 1]], Bd = [ts²/2, ts].
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// let d = linalg::expm::zoh(a.as_ref(), b.as_ref(), 0.5).unwrap();
/// assert!((d.ad[(0, 1)] - 0.5).abs() < 1e-15);
/// assert!((d.bd[(0, 0)] - 0.125).abs() < 1e-15);
/// ```
#[doc(alias = "c2d")]
pub fn zoh(a: MatRef<'_, f64>, b: MatRef<'_, f64>, ts: f64) -> Result<Zoh, LinalgError> {
    check_hold_args("zoh", a, b, ts)?;
    let (n, m) = (a.nrows(), b.ncols());
    let big = Mat::<f64>::from_fn(n + m, n + m, |i, j| {
        if i >= n {
            0.0
        } else if j < n {
            a[(i, j)] * ts
        } else {
            b[(i, j - n)] * ts
        }
    });
    let e = expm(big.as_ref())?.value;
    Ok(Zoh {
        ad: e.as_ref().submatrix(0, 0, n, n).to_owned(),
        bd: e.as_ref().submatrix(0, n, n, m).to_owned(),
    })
}

/// First-order-hold (triangle hold) discretization of `ẋ = Ax + Bu`.
///
/// For an input that is linear between samples, `u(t_k + τ) = u_k + (τ/ts)(u_{k+1} − u_k)`
/// for `τ ∈ [0, ts]`, the state satisfies exactly
///
/// $$x_{k+1} = A_d x_k + \Gamma_0 u_k + \Gamma_1 (u_{k+1} - u_k)$$
///
/// with `Γ₀ = ∫₀^{ts} e^{Aσ} dσ B` (the ZOH `Bd`) and
/// `Γ₁ = (1/ts) ∫₀^{ts} e^{A(ts−τ)} τ dτ B`. Equivalently
/// `x_{k+1} = Ad x_k + (Γ₀ − Γ₁) u_k + Γ₁ u_{k+1}`.
#[derive(Debug, Clone)]
pub struct Foh {
    /// `Ad = e^{A·ts}`, `n×n`.
    pub ad: Mat<f64>,
    /// `Γ₀ = ∫₀^{ts} e^{Aσ} dσ · B`, `n×m`.
    pub gamma0: Mat<f64>,
    /// `Γ₁ = (1/ts) ∫₀^{ts} e^{A(ts−τ)} τ dτ · B`, `n×m`: the gain of the input increment
    /// `u_{k+1} − u_k`.
    pub gamma1: Mat<f64>,
}

/// First-order-hold discretization by one block exponential (Van Loan 1978).
///
/// $$\exp\left(\begin{bmatrix} A & B & 0 \\ 0 & 0 & I \\ 0 & 0 & 0 \end{bmatrix} t_s\right)
///   = \begin{bmatrix} A_d & \Gamma_0 & t_s\Gamma_1 \\ 0 & I & t_s I \\ 0 & 0 & I \end{bmatrix}$$
///
/// (the block system is `ẋ = Ax + Bu`, `u̇ = v`, `v̇ = 0`, whose solution with
/// `u(0) = u_k`, `v = (u_{k+1} − u_k)/ts` is the triangle-hold response; see [`Foh`]).
///
/// # Arguments
///
/// * `a` — `n×n`; `b` — `n×m` (`m = 0` allowed); `ts > 0` the sampling time.
///
/// # Errors
///
/// As [`zoh`].
///
/// # Method
///
/// [`expm`] of the `(n+2m)×(n+2m)` block matrix, then `Γ₁` is the `(1,3)` block divided by
/// `ts`.
///
/// # Example
///
/// ```
/// // Integrator ẋ = u: with a ramp input, x_{k+1} = x_k + ts·u_k + (ts/2)(u_{k+1} − u_k).
/// let a = faer::mat![[0.0]];
/// let b = faer::mat![[1.0]];
/// let d = linalg::expm::foh(a.as_ref(), b.as_ref(), 0.2).unwrap();
/// assert!((d.gamma0[(0, 0)] - 0.2).abs() < 1e-15);
/// assert!((d.gamma1[(0, 0)] - 0.1).abs() < 1e-15);
/// ```
pub fn foh(a: MatRef<'_, f64>, b: MatRef<'_, f64>, ts: f64) -> Result<Foh, LinalgError> {
    check_hold_args("foh", a, b, ts)?;
    let (n, m) = (a.nrows(), b.ncols());
    let size = n + 2 * m;
    let big = Mat::<f64>::from_fn(size, size, |i, j| {
        if i < n {
            if j < n {
                a[(i, j)] * ts
            } else if j < n + m {
                b[(i, j - n)] * ts
            } else {
                0.0
            }
        } else if i < n + m && j >= n + m && j - (n + m) == i - n {
            ts
        } else {
            0.0
        }
    });
    let e = expm(big.as_ref())?.value;
    let gamma1 = Mat::<f64>::from_fn(n, m, |i, j| e[(i, n + m + j)] / ts);
    Ok(Foh {
        ad: e.as_ref().submatrix(0, 0, n, n).to_owned(),
        gamma0: e.as_ref().submatrix(0, n, n, m).to_owned(),
        gamma1,
    })
}

/// Argument checks shared by [`zoh`] and [`foh`].
fn check_hold_args(
    what: &'static str,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    ts: f64,
) -> Result<(), LinalgError> {
    check_square("hold discretization: A", a)?;
    if b.nrows() != a.nrows() {
        return Err(LinalgError::DimensionMismatch {
            what,
            detail: format!(
                "B is {}×{} but A is {}×{}",
                b.nrows(),
                b.ncols(),
                a.nrows(),
                a.ncols()
            ),
        });
    }
    check_finite("hold discretization: A", a)?;
    check_finite("hold discretization: B", b)?;
    if !(ts.is_finite() && ts > 0.0) {
        return Err(LinalgError::InvalidArgument {
            what,
            detail: format!("sampling time ts = {ts} must be finite and positive"),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::linalg::solvers::DenseSolveCore;
    use proptest::prelude::*;
    use testkit::approx::assert_mat_close;
    use testkit::strategies::{random_mat, random_orthogonal, random_stable, rng};

    fn e(a: &Mat<f64>) -> Expm {
        expm(a.as_ref()).unwrap()
    }

    fn diag(d: &[f64]) -> Mat<f64> {
        Mat::from_fn(d.len(), d.len(), |i, j| if i == j { d[i] } else { 0.0 })
    }

    #[test]
    fn diagonal() {
        let d = [-3.0, 0.0, 0.5, 2.0, -40.0, 12.0];
        let x = e(&diag(&d));
        let want = diag(&d.map(f64::exp));
        assert_mat_close(x.value.as_ref(), want.as_ref(), 0.0, 1e-14);
        for i in 0..d.len() {
            let rel = (x.value[(i, i)] - d[i].exp()).abs() / d[i].exp();
            assert!(rel < 1e-13, "entry {i}: rel {rel}");
        }
    }

    #[test]
    fn nilpotent_is_a_finite_series() {
        let n = faer::mat![
            [0.0, 1.0, 2.0, 3.0],
            [0.0, 0.0, 4.0, 5.0],
            [0.0, 0.0, 0.0, 6.0],
            [0.0, 0.0, 0.0, 0.0]
        ];
        let n2 = &n * &n;
        let n3 = &n2 * &n;
        let want = Mat::<f64>::identity(4, 4) + &n + &n2 * 0.5 + &n3 * (1.0 / 6.0);
        assert_mat_close(e(&n).value.as_ref(), want.as_ref(), 0.0, 1e-14);
    }

    #[test]
    fn rotation_generator() {
        for w in [1e-3, 0.3, 1.0, 10.0, 100.0, 1000.0] {
            let a = faer::mat![[0.0, w], [-w, 0.0]];
            let x = e(&a);
            let want = faer::mat![[w.cos(), w.sin()], [-w.sin(), w.cos()]];
            // Forward error grows like cond(exp, A)·u ≈ ‖A‖·u for this normal matrix.
            assert_mat_close(x.value.as_ref(), want.as_ref(), 4.0 * w * f64::EPSILON + 1e-15, 0.0);
            if w >= 10.0 {
                assert!(x.squarings > 0, "w = {w}: expected the scaling path");
                assert_eq!(x.pade_degree, 13);
            }
        }
    }

    #[test]
    fn jordan_block() {
        let lam = -0.7_f64;
        let n = 5;
        let j = Mat::<f64>::from_fn(n, n, |i, k| {
            if i == k {
                lam
            } else if k == i + 1 {
                1.0
            } else {
                0.0
            }
        });
        let mut fact = [1.0; 5];
        for k in 1..5 {
            fact[k] = fact[k - 1] * k as f64;
        }
        let want =
            Mat::<f64>::from_fn(n, n, |i, k| if k >= i { lam.exp() / fact[k - i] } else { 0.0 });
        assert_mat_close(e(&j).value.as_ref(), want.as_ref(), 0.0, 1e-14);
    }

    #[test]
    fn upper_triangular_2x2_closed_form() {
        let (a, b, c) = (1.5_f64, -4.0_f64, -0.5_f64);
        let m = faer::mat![[a, b], [0.0, c]];
        let want = faer::mat![[a.exp(), b * (a.exp() - c.exp()) / (a - c)], [0.0, c.exp()]];
        assert_mat_close(e(&m).value.as_ref(), want.as_ref(), 0.0, 1e-14);
    }

    #[test]
    fn strongly_non_normal_triangular() {
        // Al-Mohy & Higham (2009) Example: [[1, b], [0, -1]] with large b overscales under the
        // 2005 algorithm; the result is known in closed form.
        for bb in [1e2, 1e4, 1e8] {
            let m = faer::mat![[1.0, bb], [0.0, -1.0]];
            let one = 1.0_f64;
            let want =
                faer::mat![[one.exp(), bb * (one.exp() - (-one).exp()) / 2.0], [0.0, (-one).exp()]];
            let x = e(&m);
            assert_mat_close(x.value.as_ref(), want.as_ref(), 0.0, 1e-13);
        }
    }

    #[test]
    fn exp_a_times_exp_minus_a_is_identity() {
        let mut g = rng(3);
        for n in [1, 2, 5, 12] {
            let a = random_mat(&mut g, n, n) * 2.0;
            let p = e(&a).value * e(&(-&a)).value;
            assert_mat_close(p.as_ref(), Mat::<f64>::identity(n, n).as_ref(), 1e-12, 0.0);
        }
    }

    #[test]
    fn commuting_sum() {
        let mut g = rng(5);
        let a = random_mat(&mut g, 6, 6);
        // B = 0.5 A² − A + 0.3 I commutes with A.
        let b = &a * &a * 0.5 - &a + Mat::<f64>::identity(6, 6) * 0.3;
        let lhs = e(&(&a + &b)).value;
        let rhs = e(&a).value * e(&b).value;
        assert_mat_close(lhs.as_ref(), rhs.as_ref(), 0.0, 1e-12);
    }

    #[test]
    fn large_norm_stable_matrix() {
        // exp(tA) for a stable A with large t: compare with the eigen-decomposition route
        // for a symmetric matrix, A = Z diag Zᵀ.
        let mut g = rng(9);
        let z = random_orthogonal(&mut g, 5);
        let d = [-200.0, -50.0, -3.0, 1.0, 4.0];
        let a = &z * diag(&d) * z.transpose();
        let x = e(&a);
        assert!(x.squarings >= 5, "squarings = {}", x.squarings);
        let want = &z * diag(&d.map(f64::exp)) * z.transpose();
        assert_mat_close(x.value.as_ref(), want.as_ref(), 0.0, 1e-12);
    }

    #[test]
    fn zero_and_empty() {
        let z = e(&Mat::<f64>::zeros(4, 4));
        assert_mat_close(z.value.as_ref(), Mat::<f64>::identity(4, 4).as_ref(), 0.0, 0.0);
        assert_eq!(z.squarings, 0);
        assert_eq!(z.pade_degree, 3);
        let empty = e(&Mat::<f64>::zeros(0, 0));
        assert_eq!((empty.value.nrows(), empty.value.ncols()), (0, 0));
        assert_eq!(empty.pade_degree, 0);
    }

    #[test]
    fn small_norm_uses_low_degree() {
        let a = faer::mat![[1e-4, 2e-4], [-1e-4, 0.0]];
        let x = e(&a);
        assert_eq!(x.pade_degree, 3);
        assert_eq!(x.squarings, 0);
        let want = Mat::<f64>::identity(2, 2) + &a + &a * &a * 0.5 + &a * &a * &a * (1.0 / 6.0);
        assert_mat_close(x.value.as_ref(), want.as_ref(), 4e-16, 0.0);
    }

    #[test]
    fn huge_entries_take_the_overflow_safe_path() {
        // Powers of A overflow; e^A underflows to zero.
        let a = faer::mat![[-1e200, 1.0], [0.0, -3e180]];
        let x = e(&a);
        assert!(x.squarings > 500, "s = {}", x.squarings);
        assert_mat_close(x.value.as_ref(), Mat::<f64>::zeros(2, 2).as_ref(), 0.0, 0.0);
        // Nilpotent with huge entries: A² = 0 exactly, e^A = I + A without scaling.
        let a = faer::mat![[0.0, 1e300], [0.0, 0.0]];
        let x = e(&a);
        assert_eq!(x.squarings, 0);
        let want = faer::mat![[1.0, 1e300], [0.0, 1.0]];
        assert_mat_close(x.value.as_ref(), want.as_ref(), 0.0, 1e-15);
        // A rotation by a huge angle: the squaring phase amplifies the rounding error of
        // the Padé approximant by 2^s and the result leaves the range of f64.
        let a = faer::mat![[0.0, 1e100], [-1e100, 0.0]];
        assert_eq!(expm(a.as_ref()).unwrap_err(), LinalgError::Overflow { what: "expm" });
    }

    #[test]
    fn errors() {
        assert_eq!(
            expm(Mat::<f64>::zeros(2, 3).as_ref()).unwrap_err(),
            LinalgError::NotSquare { what: "expm: A", rows: 2, cols: 3 }
        );
        let mut a = Mat::<f64>::zeros(3, 3);
        a[(2, 0)] = f64::INFINITY;
        assert_eq!(
            expm(a.as_ref()).unwrap_err(),
            LinalgError::NonFinite { what: "expm: A", row: 2, col: 0 }
        );
        assert_eq!(
            expm(diag(&[800.0, 1.0]).as_ref()).unwrap_err(),
            LinalgError::Overflow { what: "expm" }
        );
    }

    #[test]
    fn zoh_against_integral_formula() {
        let mut g = rng(21);
        for (n, m) in [(1, 1), (3, 2), (6, 3)] {
            let a = random_stable(&mut g, n);
            let b = random_mat(&mut g, n, m);
            let ts = 0.3;
            let d = zoh(a.as_ref(), b.as_ref(), ts).unwrap();
            let ad = e(&(&a * ts)).value;
            assert_mat_close(d.ad.as_ref(), ad.as_ref(), 0.0, 1e-14);
            let ainv = a.partial_piv_lu().inverse();
            let bd = ainv * (&ad - Mat::<f64>::identity(n, n)) * &b;
            assert_mat_close(d.bd.as_ref(), bd.as_ref(), 1e-14, 1e-12);
        }
    }

    #[test]
    fn zoh_of_zero_a() {
        let mut g = rng(22);
        let b = random_mat(&mut g, 3, 2);
        let d = zoh(Mat::<f64>::zeros(3, 3).as_ref(), b.as_ref(), 0.7).unwrap();
        assert_mat_close(d.ad.as_ref(), Mat::<f64>::identity(3, 3).as_ref(), 0.0, 0.0);
        assert_mat_close(d.bd.as_ref(), (&b * 0.7).as_ref(), 1e-15, 0.0);
    }

    #[test]
    fn zoh_with_no_inputs() {
        let a = faer::mat![[-1.0, 2.0], [0.0, -3.0]];
        let d = zoh(a.as_ref(), Mat::<f64>::zeros(2, 0).as_ref(), 0.1).unwrap();
        assert_eq!((d.bd.nrows(), d.bd.ncols()), (2, 0));
        assert_mat_close(d.ad.as_ref(), e(&(&a * 0.1)).value.as_ref(), 0.0, 1e-15);
    }

    /// Composite Simpson approximation of `∫₀^{ts} e^{A(ts−τ)} w(τ) dτ · B`.
    fn simpson(a: &Mat<f64>, b: &Mat<f64>, ts: f64, w: impl Fn(f64) -> f64) -> Mat<f64> {
        let k = 400; // even
        let h = ts / k as f64;
        let mut acc = Mat::<f64>::zeros(a.nrows(), b.ncols());
        for i in 0..=k {
            let tau = i as f64 * h;
            let c = if i == 0 || i == k {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            acc += e(&(a * (ts - tau))).value * b * (c * w(tau) * h / 3.0);
        }
        acc
    }

    #[test]
    fn foh_against_quadrature() {
        let mut g = rng(31);
        let a = random_mat(&mut g, 4, 4);
        let b = random_mat(&mut g, 4, 2);
        let ts = 0.5;
        let d = foh(a.as_ref(), b.as_ref(), ts).unwrap();
        let g0 = simpson(&a, &b, ts, |_| 1.0);
        let g1 = simpson(&a, &b, ts, |tau| tau / ts);
        assert_mat_close(d.ad.as_ref(), e(&(&a * ts)).value.as_ref(), 0.0, 1e-14);
        assert_mat_close(d.gamma0.as_ref(), g0.as_ref(), 1e-10, 0.0);
        assert_mat_close(d.gamma1.as_ref(), g1.as_ref(), 1e-10, 0.0);
        // Γ₀ agrees with the ZOH input matrix.
        let z = zoh(a.as_ref(), b.as_ref(), ts).unwrap();
        assert_mat_close(d.gamma0.as_ref(), z.bd.as_ref(), 0.0, 1e-13);
    }

    #[test]
    fn foh_is_exact_for_ramp_inputs() {
        // Simulate ẋ = Ax + Bu with a piecewise-linear u by a fine ZOH (which is exact for
        // constant u only) and compare with the FOH recursion after one step.
        let a = faer::mat![[-0.5, 1.0], [-1.0, -0.2]];
        let b = faer::mat![[0.0], [1.0]];
        let ts = 0.4;
        let (u0, u1) = (1.0, -2.0);
        let d = foh(a.as_ref(), b.as_ref(), ts).unwrap();
        let x0 = faer::mat![[0.3], [-0.1]];
        let x_foh = &d.ad * &x0 + &d.gamma0 * u0 + &d.gamma1 * (u1 - u0);
        let steps = 4000;
        let h = ts / steps as f64;
        let fine = zoh(a.as_ref(), b.as_ref(), h).unwrap();
        let mut x = x0.clone();
        for k in 0..steps {
            // Midpoint value of the ramp on each sub-interval.
            let t = (k as f64 + 0.5) * h;
            let u = u0 + (u1 - u0) * t / ts;
            x = &fine.ad * &x + &fine.bd * u;
        }
        assert_mat_close(x_foh.as_ref(), x.as_ref(), 1e-8, 0.0);
    }

    #[test]
    fn hold_argument_errors() {
        let a = Mat::<f64>::zeros(2, 2);
        let b = Mat::<f64>::zeros(3, 1);
        assert!(matches!(
            zoh(a.as_ref(), b.as_ref(), 1.0),
            Err(LinalgError::DimensionMismatch { what: "zoh", .. })
        ));
        assert!(matches!(
            foh(a.as_ref(), b.as_ref(), 1.0),
            Err(LinalgError::DimensionMismatch { what: "foh", .. })
        ));
        let b = Mat::<f64>::zeros(2, 1);
        for ts in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(matches!(
                zoh(a.as_ref(), b.as_ref(), ts),
                Err(LinalgError::InvalidArgument { .. })
            ));
            assert!(matches!(
                foh(a.as_ref(), b.as_ref(), ts),
                Err(LinalgError::InvalidArgument { .. })
            ));
        }
        assert!(matches!(
            zoh(Mat::<f64>::zeros(2, 3).as_ref(), b.as_ref(), 1.0),
            Err(LinalgError::NotSquare { .. })
        ));
        let mut bn = b.clone();
        bn[(1, 0)] = f64::NAN;
        assert!(matches!(
            foh(a.as_ref(), bn.as_ref(), 1.0),
            Err(LinalgError::NonFinite { what: "hold discretization: B", row: 1, col: 0 })
        ));
    }

    #[test]
    fn complex_exponential() {
        // Diagonal: e^{diag(z)} = diag(e^z).
        let z = [c64::new(0.3, 2.0), c64::new(-1.0, -0.5), c64::new(0.0, 40.0)];
        let a = Mat::<c64>::from_fn(3, 3, |i, j| if i == j { z[i] } else { c64::new(0.0, 0.0) });
        let x = expm_c64(a.as_ref()).unwrap();
        for i in 0..3 {
            let want = z[i].exp();
            assert!(
                (x[(i, i)] - want).norm() <= 1e-13 * want.norm(),
                "{i}: {} vs {want}",
                x[(i, i)]
            );
            for j in 0..3 {
                if j != i {
                    assert!(x[(i, j)].norm() < 1e-14);
                }
            }
        }
        // Real input agrees with the real routine; e^A e^{−A} = I for a random complex A.
        let mut g = rng(41);
        let re = random_mat(&mut g, 4, 4);
        let im = random_mat(&mut g, 4, 4);
        let ar = Mat::<c64>::from_fn(4, 4, |i, j| c64::new(re[(i, j)], 0.0));
        let xr = expm_c64(ar.as_ref()).unwrap();
        let er = e(&re).value;
        for i in 0..4 {
            for j in 0..4 {
                assert!((xr[(i, j)] - c64::new(er[(i, j)], 0.0)).norm() < 1e-14);
            }
        }
        let ac = Mat::<c64>::from_fn(4, 4, |i, j| c64::new(re[(i, j)], im[(i, j)]));
        let p = expm_c64(ac.as_ref()).unwrap() * expm_c64((-&ac).as_ref()).unwrap();
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (p[(i, j)] - c64::new(want, 0.0)).norm() < 1e-13,
                    "({i},{j}) {}",
                    p[(i, j)]
                );
            }
        }
    }

    #[test]
    fn complex_errors_and_empty() {
        assert_eq!(
            expm_c64(Mat::<c64>::zeros(1, 2).as_ref()).unwrap_err(),
            LinalgError::NotSquare { what: "expm_c64: A", rows: 1, cols: 2 }
        );
        let mut a = Mat::<c64>::zeros(2, 2);
        a[(1, 1)] = c64::new(0.0, f64::NAN);
        assert_eq!(
            expm_c64(a.as_ref()).unwrap_err(),
            LinalgError::NonFinite { what: "expm_c64: A", row: 1, col: 1 }
        );
        assert_eq!(expm_c64(Mat::<c64>::zeros(0, 0).as_ref()).unwrap().nrows(), 0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn symmetric_via_eigendecomposition(seed in any::<u64>(), n in 1usize..=10, scale in 0.01f64..20.0) {
            let mut g = rng(seed);
            let z = random_orthogonal(&mut g, n);
            let d: Vec<f64> = (0..n).map(|i| random_mat(&mut g, 1, 1)[(0, 0)] * scale + (i as f64) * 0.1).collect();
            let a = &z * diag(&d) * z.transpose();
            let want = &z * diag(&d.iter().map(|x| x.exp()).collect::<Vec<_>>()) * z.transpose();
            let x = e(&a);
            let (diff, i, j) = testkit::approx::max_abs_diff(x.value.as_ref(), want.as_ref());
            let tol = 1e-13 * (1.0 + scale) * testkit::approx::frob(want.as_ref());
            prop_assert!(diff <= tol, "n={n} scale={scale}: entry ({i},{j}) off by {diff:e} > {tol:e}");
        }
    }
}
