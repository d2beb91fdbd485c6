//! The continuous algebraic Riccati equation: problem, options and solution types, and the
//! drivers [`care`] (LQ-type, `R > 0` weights) and [`care_hamiltonian`] (any symmetric
//! quadratic term, as in H∞ synthesis).
//!
//! $$A^\top X + XA - (XB + S)R^{-1}(B^\top X + S^\top) + Q = 0$$
//!
//! The algorithms are in [`crate::care_schur`] (Laub's Hamiltonian Schur method),
//! [`crate::care_qz`] (extended pencil, SLICOT `SB02OD`) and [`crate::newton`] (Kleinman
//! refinement).

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};

use crate::care_qz::Time;
use crate::care_schur::SchurCare;
use crate::check;
use crate::error::RiccatiError;
use crate::newton::{Direction, Linearization, Refined, refine};
use crate::tol::{
    CLOSED_LOOP_REUSE_FACTOR, EPS, G_RANK_FACTOR, NEAR_SINGULAR_RESIDUAL, NEWTON_MAX_ITER,
    NEWTON_T11_RCOND, SINGULAR_R_FACTOR, SINGULAR_U11_FACTOR,
};

/// Data of a continuous algebraic Riccati equation
/// `AᵀX + XA − (XB + S)R⁻¹(BᵀX + Sᵀ) + Q = 0`.
#[derive(Debug, Clone, Copy)]
pub struct CareProblem<'a> {
    /// State matrix `A` (`n×n`).
    pub a: MatRef<'a, f64>,
    /// Input matrix `B` (`n×m`).
    pub b: MatRef<'a, f64>,
    /// State weight `Q` (`n×n`, symmetric).
    pub q: MatRef<'a, f64>,
    /// Input weight `R` (`m×m`, symmetric, nonsingular).
    pub r: MatRef<'a, f64>,
    /// Cross weight `S` (`n×m`); `None` means `S = 0`.
    pub s: Option<MatRef<'a, f64>>,
}

/// Which algorithm solves the Riccati equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CareMethod {
    /// Ordered real Schur form of the `2n×2n` Hamiltonian matrix (Laub 1979, SLICOT
    /// `SB02MD`). Forms `R⁻¹`: the method of choice when `R` is well conditioned.
    #[default]
    Schur,
    /// Ordered QZ form of the `(2n+m)`-order extended pencil compressed to `2n` (Van Dooren
    /// 1981, SLICOT `SB02OD`). Never inverts `R`: use it for ill-conditioned `R`.
    ExtendedPencil,
}

/// Options of [`care`] and [`care_hamiltonian`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CareOptions {
    /// The algorithm.
    pub method: CareMethod,
    /// Maximum number of Newton (Kleinman) refinement steps after the direct solve
    /// (`0` disables refinement), with the exact line search of Benner & Byers. Steps are
    /// only kept while they reduce the residual; refinement stops below `n·ε` or when a full
    /// step gains less than a factor 10 ([`crate::tol::NEWTON_STALL_RATIO`]). Default
    /// [`NEWTON_MAX_ITER`].
    pub refine_steps: usize,
    /// Relative tolerance of the imaginary-axis test: an eigenvalue with `|Re λ| ≤
    /// imag_axis_tol · ‖H‖₁` counts as being on the axis. `0.0` selects the default
    /// [`crate::tol::IMAG_AXIS_FACTOR`]` · 2n · ε`.
    pub imag_axis_tol: f64,
}

impl Default for CareOptions {
    fn default() -> Self {
        Self { method: CareMethod::Schur, refine_steps: NEWTON_MAX_ITER, imag_axis_tol: 0.0 }
    }
}

/// The stabilizing solution of a CARE and its diagnostics.
#[derive(Debug, Clone)]
pub struct CareSolution {
    /// The stabilizing solution `X` (`n×n`, symmetric).
    pub x: Mat<f64>,
    /// The optimal gain `K = R⁻¹(BᵀX + Sᵀ)` (`m×n`); `u = −Kx`.
    pub k: Mat<f64>,
    /// Eigenvalues of the closed loop `A − BK` (all with `Re λ < 0`). For
    /// [`CareMethod::Schur`] these are the stable eigenvalues of the Hamiltonian (its ordered
    /// Schur form's `T₁₁`, SLICOT `SB02MD`'s `WR`/`WI`), exactly the closed-loop eigenvalues
    /// of the Schur solution and equal to those of the refined `A − BK` to first order in the
    /// refinement's change; when refinement moved the closed loop by more than
    /// [`crate::tol::CLOSED_LOOP_REUSE_FACTOR`] times their distance to the imaginary axis
    /// they are recomputed from the refined `A − BK` (always for
    /// [`CareMethod::ExtendedPencil`]).
    pub closed_loop_poles: Vec<c64>,
    /// Relative residual
    /// `‖AᵀX + XA − (XB+S)K + Q‖_F / (2‖AᵀX‖_F + ‖(XB+S)K‖_F + ‖Q‖_F)`
    /// (for `S = 0` this is the `relres` of the CAREX benchmark collection).
    pub residual: f64,
    /// Reciprocal 1-norm condition number of the basis block `U₁₁` whose inverse gives
    /// `X = U₂₁U₁₁⁻¹` (SLICOT `SB02MD`'s `RCOND`); small values mean `X` is large or
    /// ill-determined.
    pub rcond: f64,
    /// The method that produced the direct solution.
    pub method: CareMethod,
    /// Number of Newton refinement steps accepted.
    pub refinement_steps: usize,
}

/// Solves the continuous algebraic Riccati equation for its stabilizing solution.
///
/// $$A^\top X + XA - (XB + S)R^{-1}(B^\top X + S^\top) + Q = 0$$
///
/// # Arguments
///
/// * `p.a` — `n×n`; `p.b` — `n×m`; `p.q` — `n×n` symmetric; `p.r` — `m×m` symmetric
///   nonsingular; `p.s` — `n×m` or `None`.
/// * `opts` — method, refinement and tolerance ([`CareOptions::default`] is Schur plus
///   Newton refinement).
///
/// # Tolerances
///
/// Imaginary-axis test `|Re λ| ≤ 100·2n·ε·‖H‖₁` by default ([`CareOptions::imag_axis_tol`]);
/// `R` singular when `rcond₁(R) ≤ ε`; `U₁₁` singular when `rcond₁(U₁₁) ≤ ε`.
///
/// # Errors
///
/// * [`RiccatiError::NotSquare`], [`RiccatiError::DimensionMismatch`],
///   [`RiccatiError::NonFinite`], [`RiccatiError::NotSymmetric`] (`Q`, `R`) for bad input.
/// * [`RiccatiError::SingularR`] if `R` is singular to working precision (Schur method), or
///   exactly singular (either method: the equation is then undefined).
/// * [`RiccatiError::ImaginaryAxisEigenvalues`] if the Hamiltonian has eigenvalues on (or
///   within tolerance of) the imaginary axis, e.g. `(A, B)` not stabilizable or `(Q, A)` with
///   unobservable modes on the axis.
/// * [`RiccatiError::NoStabilizingSolution`] if the stable subspace is not a graph.
/// * [`RiccatiError::NotStabilizing`] if the refined solution's closed loop is not stable
///   (the equation is too ill conditioned for working precision; never returned as `Ok`).
/// * [`RiccatiError::Linalg`] if a Schur/QZ iteration fails or reordering is rejected.
///
/// # Method
///
/// [`CareMethod::Schur`]: Laub (1979), on the Hamiltonian scaled by SB02MD's scalar and
/// Benner's symplectic balancing; [`CareMethod::ExtendedPencil`]: Van Dooren (1981); then
/// Newton–Kleinman refinement (Kleinman 1968) in residual-correction form with the exact
/// line search of Benner & Byers (1998). `R` may be indefinite (nonsingular): that is the
/// H∞ equation in factored form, which `synth` uses.
///
/// # Numerical aspects
///
/// The direct methods are backward stable for the Hamiltonian (pencil), not for the
/// equation; [`CareSolution::residual`] measures the latter. `rcond` is the conditioning of
/// the basis change, as SLICOT reports it, not the condition number of the equation.
///
/// # Example
///
/// ```
/// use riccati::{CareOptions, CareProblem, care};
/// let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// let q = faer::mat![[1.0, 0.0], [0.0, 0.0]];
/// let r = faer::mat![[1.0]];
/// let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
/// let sol = care(&p, &CareOptions::default()).unwrap();
/// // Double integrator: X = [[√2, 1], [1, √2]].
/// assert!((sol.x[(0, 0)] - 2f64.sqrt()).abs() < 1e-12);
/// assert!(sol.closed_loop_poles.iter().all(|l| l.re < 0.0));
/// ```
#[doc(alias = "are")]
pub fn care(p: &CareProblem<'_>, opts: &CareOptions) -> Result<CareSolution, RiccatiError> {
    let (n, m) = check_problem(p)?;
    let s = p.s.map_or_else(|| Mat::<f64>::zeros(n, m), |s| s.to_owned());
    let rcond_r = if m == 0 { 1.0 } else { linalg::cond::rcond1(p.r)? };
    if rcond_r == 0.0 || (opts.method == CareMethod::Schur && rcond_r <= SINGULAR_R_FACTOR * EPS) {
        return Err(RiccatiError::SingularR { m, rcond: rcond_r });
    }
    let lu = p.r.partial_piv_lu();
    let (x, rcond, schur) = match opts.method {
        CareMethod::Schur => {
            // Ã = A − B R⁻¹ Sᵀ, G = B R⁻¹ Bᵀ, Q̃ = Q − S R⁻¹ Sᵀ.
            let rinv_bt = lu.solve(p.b.transpose());
            let rinv_st = lu.solve(s.transpose());
            let at = p.a - p.b * &rinv_st;
            let mut g = p.b * &rinv_bt;
            check::symmetrize(&mut g);
            let mut qt = p.q - &s * &rinv_st;
            check::symmetrize(&mut qt);
            let sc =
                crate::care_schur::solve(at.as_ref(), g.as_ref(), qt.as_ref(), opts.imag_axis_tol)?;
            (sc.x.clone(), sc.rcond, Some(sc))
        }
        CareMethod::ExtendedPencil => {
            let (x, rcond) = crate::care_qz::solve(
                Time::Continuous,
                p.a,
                p.b,
                p.q,
                p.r,
                s.as_ref(),
                opts.imag_axis_tol,
            )?;
            (x, rcond, None)
        }
    };
    let eval = |x: &Mat<f64>| -> Result<Linearization, RiccatiError> {
        let xbs = x * p.b + &s;
        let k = lu.solve(xbs.transpose());
        let atx = p.a.transpose() * x;
        let quad = &xbs * &k;
        let res = &atx + atx.transpose() - &quad + p.q;
        let denom = 2.0 * check::frob(atx.as_ref()) + check::frob(quad.as_ref()) + check::frob(p.q);
        let relres = if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 };
        Ok(Linearization { residual: res, relres, closed_loop: p.a - p.b * &k })
    };
    // 𝓡(X + tΔ) = (1 − t)𝓡(X) − t² ΔBR⁻¹BᵀΔ along a Newton direction Δ.
    let curvature = |d: &Mat<f64>| -> Mat<f64> {
        let db = d * p.b;
        let mut v = -(&db * lu.solve(db.transpose()));
        check::symmetrize(&mut v);
        v
    };
    // The first Newton step on the Hamiltonian's T₁₁ (Schur method, see NEWTON_T11_RCOND).
    let t11_step;
    let first: Option<Direction<'_>> = match schur.as_ref() {
        Some(sc) if sc.rcond > NEWTON_T11_RCOND => {
            t11_step = |r: MatRef<'_, f64>| sc.closed_loop.newton_direction(r);
            Some(&t11_step)
        }
        _ => None,
    };
    let Refined { x, lin, steps: refinement_steps } =
        refine(Time::Continuous, x, eval, Some(&curvature), opts.refine_steps, first)?;
    let k = lu.solve((&x * p.b + &s).transpose());
    // The refinement moved the closed loop A − BK by −B R⁻¹Bᵀ(X − X₀).
    let moved = |x0: &Mat<f64>| {
        let dk = lu.solve((p.b.transpose() * (&x - x0)).as_ref());
        check::frob((p.b * dk).as_ref())
    };
    let closed_loop_poles = refined_poles(schur.as_ref(), moved, lin.closed_loop.as_ref())?;
    check_stabilizing(&closed_loop_poles, lin.relres, rcond)?;
    Ok(CareSolution {
        x,
        k,
        closed_loop_poles,
        residual: lin.relres,
        rcond,
        method: opts.method,
        refinement_steps,
    })
}

/// The stabilizing solution of an indefinite (H∞-type) CARE and its diagnostics.
#[derive(Debug, Clone)]
pub struct HamiltonianSolution {
    /// The stabilizing solution `X` (`n×n`, symmetric).
    pub x: Mat<f64>,
    /// Eigenvalues of the closed loop `A + GX` (all with `Re λ < 0`): the Hamiltonian's
    /// stable eigenvalues, or those of the refined closed loop when refinement moved it by
    /// more than [`crate::tol::CLOSED_LOOP_REUSE_FACTOR`] times their distance to the
    /// imaginary axis (see [`CareSolution::closed_loop_poles`]).
    pub closed_loop_poles: Vec<c64>,
    /// Relative residual `‖AᵀX + XA + XGX + Q‖_F / (2‖AᵀX‖_F + ‖XGX‖_F + ‖Q‖_F)`.
    pub residual: f64,
    /// Reciprocal 1-norm condition number of `U₁₁` (see [`CareSolution::rcond`]).
    pub rcond: f64,
    /// Number of Newton refinement steps accepted.
    pub refinement_steps: usize,
}

/// Solves the Riccati equation `AᵀX + XA + XGX + Q = 0` with an arbitrary symmetric `G`,
/// through its Hamiltonian matrix `H = [[A, G], [−Q, −Aᵀ]]`.
///
/// $$A^\top X + XA + XGX + Q = 0$$
///
/// This is the equation of H∞ synthesis, `G = B₁B₁ᵀ/γ² − B₂B₂ᵀ` (indefinite); the LQ case is
/// `G = −BR⁻¹Bᵀ`. The solution returned is the stabilizing one (`A + GX` Hurwitz).
///
/// # Arguments
///
/// * `a` — `n×n`; `g` — `n×n` symmetric (any inertia); `q` — `n×n` symmetric.
/// * `opts` — refinement and the imaginary-axis tolerance; `method` must be
///   [`CareMethod::Schur`] (there is no `R` for the extended pencil to avoid inverting).
///
/// # Errors
///
/// * Size, finiteness and symmetry errors as [`care`];
///   [`RiccatiError::InvalidOption`] for `method = ExtendedPencil`.
/// * [`RiccatiError::ImaginaryAxisEigenvalues`] naming the eigenvalue of `H` closest to the
///   imaginary axis when some `|Re λ| ≤ tol·‖H‖₁`: no stabilizing solution exists (for H∞:
///   `γ` is too small).
/// * [`RiccatiError::NoStabilizingSolution`] if the stable subspace is not a graph (H∞: the
///   Riccati solution would be infinite), or its basis `U₁₁` is singular to working precision.
/// * [`RiccatiError::NotStabilizing`] if the refined solution's closed loop `A + GX` is not
///   stable: the stable subspace was found but `X` formed from it is wrong (rcond of `U₁₁`
///   near ε). A "solution" that is not stabilizing is never returned.
/// * [`RiccatiError::Linalg`] if the Schur iteration fails or a swap of the reordering is
///   rejected (Bai–Demmel tests).
///
/// # Method
///
/// Laub's Schur method on the Hamiltonian, scaled by the scalar of SLICOT `SB02MD` and by
/// Benner's (2001) symplectic balancing, with the reordered form checked; then
/// Newton–Kleinman refinement with the exact line search of Benner & Byers (1998), which for
/// the indefinite equation is the same iteration (the derivative of the residual is the
/// Lyapunov operator of `A + GX`). The quadratic term is evaluated in factored form,
/// `XGX = (XW)S(XW)ᵀ` with `G = WSWᵀ` (`S = ±1`, from the eigendecomposition of `G`).
///
/// # Numerical aspects
///
/// For large `X` (random unstable plants with few inputs reach `‖X‖ ~ 10¹⁰` at n = 50) the
/// unfactored `(XG)X` has a rounding error `ε‖X‖²‖G‖` far above the residual, which stalled
/// the refinement at relative residuals ~10⁻⁵ with non-stabilizing results (session 1). The
/// factored form fixes that for the equation *as given*; when `G` itself is formed from
/// factors (`B₁B₁ᵀ/γ² − B₂B₂ᵀ`), its rounding is a perturbation of the data of that same
/// size, and [`care`] with the factors (indefinite `R`) solves the plant's equation exactly.
///
/// # Example
///
/// ```
/// use riccati::{CareOptions, care_hamiltonian};
/// // Scalar: 2ax + g x² + q = 0 with a = -1, g = 0.5, q = 1 → x = 2 − √2 (stabilizing).
/// let a = faer::mat![[-1.0]];
/// let g = faer::mat![[0.5]];
/// let q = faer::mat![[1.0]];
/// let sol = care_hamiltonian(a.as_ref(), g.as_ref(), q.as_ref(), &CareOptions::default()).unwrap();
/// assert!((sol.x[(0, 0)] - (2.0 - 2f64.sqrt())).abs() < 1e-14);
/// ```
pub fn care_hamiltonian(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    opts: &CareOptions,
) -> Result<HamiltonianSolution, RiccatiError> {
    let n = check::square("A", a)?;
    check::shape("G", g, n, n)?;
    check::shape("Q", q, n, n)?;
    check::finite("A", a)?;
    check::finite("G", g)?;
    check::finite("Q", q)?;
    check::symmetric("G", g)?;
    check::symmetric("Q", q)?;
    if opts.method != CareMethod::Schur {
        return Err(RiccatiError::InvalidOption {
            what: "method",
            detail: "care_hamiltonian has no R to keep uninverted; use CareMethod::Schur".into(),
        });
    }
    let neg_g = Mat::from_fn(n, n, |i, j| -0.5 * (g[(i, j)] + g[(j, i)]));
    let sc = crate::care_schur::solve(a, neg_g.as_ref(), q, opts.imag_axis_tol)?;
    let (x, rcond) = (sc.x.clone(), sc.rcond);
    let schur = sc;
    // The quadratic term is evaluated in the factored form XGX = (XW)S(XW)ᵀ, G = WSWᵀ: for a
    // large X whose dominant directions are nearly orthogonal to the range of G (typical of
    // H∞ problems near their limits) the unfactored (XG)X has a rounding error of
    // ε‖X‖²‖G‖, far above the quadratic term itself, which stalls the Newton refinement.
    let (w, sgn) = signed_factor(g)?;
    let eval = |x: &Mat<f64>| -> Result<Linearization, RiccatiError> {
        let atx = a.transpose() * x;
        let xw = x * &w;
        let xws = scale_cols(&xw, &sgn);
        let mut quad = &xws * xw.transpose();
        check::symmetrize(&mut quad);
        let res = &atx + atx.transpose() + &quad + q;
        let denom = 2.0 * check::frob(atx.as_ref()) + check::frob(quad.as_ref()) + check::frob(q);
        let relres = if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 };
        // A + GX = A + W S (XW)ᵀ.
        Ok(Linearization { residual: res, relres, closed_loop: a + &w * xws.transpose() })
    };
    // 𝓡(X + tΔ) = (1 − t)𝓡(X) + t² ΔGΔ along a Newton direction Δ.
    let curvature = |d: &Mat<f64>| -> Mat<f64> {
        let dw = d * &w;
        let mut v = scale_cols(&dw, &sgn) * dw.transpose();
        check::symmetrize(&mut v);
        v
    };
    let t11_step = |r: MatRef<'_, f64>| schur.closed_loop.newton_direction(r);
    let first: Option<Direction<'_>> =
        if rcond > NEWTON_T11_RCOND { Some(&t11_step) } else { None };
    let Refined { x, lin, steps: refinement_steps } =
        refine(Time::Continuous, x, eval, Some(&curvature), opts.refine_steps, first)?;
    // The refinement moved the closed loop A + GX by G(X − X₀).
    let moved = |x0: &Mat<f64>| check::frob((g * (&x - x0)).as_ref());
    let closed_loop_poles = refined_poles(Some(&schur), moved, lin.closed_loop.as_ref())?;
    check_stabilizing(&closed_loop_poles, lin.relres, rcond)?;
    Ok(HamiltonianSolution { x, closed_loop_poles, residual: lin.relres, rcond, refinement_steps })
}

/// A signed factorization `G = W diag(s) Wᵀ` (`s = ±1`) of the symmetric `g` from its
/// eigendecomposition, `W = V|Λ|^{1/2}`, dropping eigenvalues with
/// `|λ| ≤ G_RANK_FACTOR · n · ε · max|λ|` (a backward error of that relative size in `G`).
fn signed_factor(g: MatRef<'_, f64>) -> Result<(Mat<f64>, Vec<f64>), RiccatiError> {
    let n = g.nrows();
    if n == 0 {
        return Ok((Mat::zeros(0, 0), Vec::new()));
    }
    let evd = g.self_adjoint_eigen(faer::Side::Lower).map_err(|_| {
        linalg::LinalgError::NoConvergence { what: "eigendecomposition of G", iterations: 0 }
    })?;
    let (u, lam) = (evd.U(), evd.S().column_vector());
    let lmax = (0..n).fold(0.0f64, |m, i| m.max(lam[i].abs()));
    let keep: Vec<usize> =
        (0..n).filter(|&i| lam[i].abs() > G_RANK_FACTOR * n as f64 * EPS * lmax).collect();
    let w = Mat::from_fn(n, keep.len(), |i, j| u[(i, keep[j])] * lam[keep[j]].abs().sqrt());
    let sgn = keep.iter().map(|&i| lam[i].signum()).collect();
    Ok((w, sgn))
}

/// `M diag(s)`.
fn scale_cols(m: &Mat<f64>, s: &[f64]) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * s[j])
}

/// Checks sizes, finiteness and symmetry of a CARE/DARE problem; returns `(n, m)`.
pub(crate) fn check_problem(p: &CareProblem<'_>) -> Result<(usize, usize), RiccatiError> {
    let n = check::square("A", p.a)?;
    let m = check::rows("B", p.b, n)?;
    check::shape("Q", p.q, n, n)?;
    check::shape("R", p.r, m, m)?;
    if let Some(s) = p.s {
        check::shape("S", s, n, m)?;
        check::finite("S", s)?;
    }
    check::finite("A", p.a)?;
    check::finite("B", p.b)?;
    check::finite("Q", p.q)?;
    check::finite("R", p.r)?;
    check::symmetric("Q", p.q)?;
    check::symmetric("R", p.r)?;
    Ok((n, m))
}

/// Errors with [`RiccatiError::NotStabilizing`] unless every closed-loop pole has
/// `Re λ < 0`, and with [`RiccatiError::NoStabilizingSolution`] if the stable-subspace basis
/// was singular to working precision and refinement did not bring the residual below
/// [`NEAR_SINGULAR_RESIDUAL`].
pub(crate) fn check_stabilizing(
    poles: &[c64],
    residual: f64,
    rcond: f64,
) -> Result<(), RiccatiError> {
    if rcond <= SINGULAR_U11_FACTOR * EPS
        && (residual > NEAR_SINGULAR_RESIDUAL || residual.is_nan())
    {
        let n = poles.len();
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable: n, n });
    }
    match poles.iter().copied().max_by(|a, b| a.re.total_cmp(&b.re)) {
        Some(eigenvalue) if eigenvalue.re >= 0.0 || eigenvalue.re.is_nan() => {
            Err(RiccatiError::NotStabilizing { eigenvalue, residual, rcond })
        }
        _ => Ok(()),
    }
}

/// The closed-loop poles of the refined solution. For the Schur method (`schur` holds its
/// result, `moved(X₀)` is `‖G(X − X₀)‖_F`, the change of the closed loop by refinement)
/// these are the Hamiltonian's stable eigenvalues when
/// `‖G(X − X₀)‖_F ≤ CLOSED_LOOP_REUSE_FACTOR · min|Re λ|` (see
/// [`CLOSED_LOOP_REUSE_FACTOR`]); otherwise, and for the extended pencil, the eigenvalues of
/// `closed_loop` are computed.
fn refined_poles(
    schur: Option<&SchurCare>,
    moved: impl FnOnce(&Mat<f64>) -> f64,
    closed_loop: MatRef<'_, f64>,
) -> Result<Vec<c64>, RiccatiError> {
    if let Some(sc) = schur {
        let margin = sc.stable_eigenvalues.iter().fold(f64::INFINITY, |m, l| m.min(l.re.abs()));
        let moved = moved(&sc.x);
        if moved <= CLOSED_LOOP_REUSE_FACTOR * margin {
            return Ok(sc.stable_eigenvalues.clone());
        }
    }
    poles(closed_loop)
}

/// Eigenvalues of a (closed-loop) matrix.
pub(crate) fn poles(a: MatRef<'_, f64>) -> Result<Vec<c64>, RiccatiError> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    // Eigenvalues only: the Schur vectors are not needed (10–15 % of `care` at n = 200–400).
    Ok(linalg::schur::real_schur_eigenvalues(a)?)
}
