//! Newton refinement of a Riccati solution: Kleinman's iteration (continuous) with the exact
//! line search of Benner & Byers, and Hewer's iteration (discrete), in residual-correction
//! form.
//!
//! $$\text{continuous: } A_k^\top \Delta + \Delta A_k + \mathcal R(X_k) = 0,\qquad
//!   \text{discrete: } A_k^\top \Delta A_k - \Delta + \mathcal R(X_k) = 0,\qquad
//!   X_{k+1} = X_k + t_k\Delta$$
//!
//! where `𝓡` is the Riccati residual and `A_k` the closed loop of the current iterate (`A −
//! BK(X_k)` for LQ weights, `A + GX_k` for the H∞ form `AᵀX + XA + XGX + Q`); each step is
//! one Lyapunov (Stein) solve. The method is the same for a definite and an indefinite
//! quadratic term: the Fréchet derivative of `𝓡` at `X` is the Lyapunov operator of the
//! closed loop in both cases, so started at (or near) the stabilizing solution the iteration
//! converges quadratically to it (Lancaster & Rodman 1995, §9.2; it is the corrector SLICOT
//! and the literature apply to Schur-method solutions).
//!
//! For continuous equations the residual along the Newton direction is exactly
//! `𝓡(X + tΔ) = (1 − t)𝓡(X) + t²V(Δ)`, `V` the quadratic term (`ΔGΔ`, or `−ΔBR⁻¹BᵀΔ`), so
//! `t_k` minimizes the quartic `‖(1 − t)𝓡 + t²V‖_F` over `[0, 2]` (Benner & Byers 1998). The
//! exact line search makes the iteration converge from a poor starting point (an
//! ill-conditioned Schur solution, whose full Newton step may overshoot), and is `t = 1`
//! near the solution, where it changes nothing. The discrete iteration takes full steps.
//!
//! After the Schur method the first step can be an inexact one that needs no Schur form of
//! the closed loop: `A − GX₀ = W T₁₁ W⁻¹` with the Hamiltonian's ordered Schur form, so the
//! Lyapunov equation is solved on `T₁₁` ([`crate::care_schur::ClosedLoopSchur`]). It is kept
//! only if it reduces the residual as a Newton step does (by the factor
//! `1/`[`NEWTON_STALL_RATIO`] or to the target); otherwise the exact step is taken.
//!
//! A step is accepted only if it reduces the relative residual. The iteration stops when the
//! relative residual is at most `max(`[`NEWTON_TARGET_FACTOR`]`·n, `[`NEWTON_TARGET_FACTOR_N15`]`·n^{3/2})·ε`
//! (the rounding level at which the residual itself is computed), when a full step gains less than a factor
//! `1/`[`NEWTON_STALL_RATIO`] = 10 (continuous; the residual has reached its rounding floor:
//! a quadratically convergent step gains far more) or `1/`[`NEWTON_STALL_RATIO_DISCRETE`] = 2
//! (discrete, where full Hewer steps from the QZ solution gain less per step before the
//! floor), or after the allowed number of steps.
//!
//! # References
//!
//! * D. L. Kleinman, "On an iterative technique for Riccati equation computations", *IEEE
//!   Trans. Autom. Control* 13(1):114–115, 1968.
//! * G. A. Hewer, "An iterative technique for the computation of the steady state gains for
//!   the discrete optimal regulator", *IEEE Trans. Autom. Control* 16(4):382–384, 1971.
//! * P. Benner and R. Byers, "An exact line search method for solving generalized
//!   continuous-time algebraic Riccati equations", *IEEE Trans. Autom. Control*
//!   43(1):101–107, 1998 (Newton as a refinement of Schur-method solutions).
//! * P. Lancaster and L. Rodman, *Algebraic Riccati Equations*, Oxford, 1995 (Newton's
//!   method for the indefinite equation).

use faer::{Mat, MatRef};

use crate::care_qz::Time;
use crate::check;
use crate::error::RiccatiError;
use crate::tol::{
    EPS, NEWTON_FULL_STEP, NEWTON_LINE_SEARCH_GRID, NEWTON_STALL_RATIO,
    NEWTON_STALL_RATIO_DISCRETE, NEWTON_TARGET_FACTOR, NEWTON_TARGET_FACTOR_N15,
};

/// What the refinement needs to know about an iterate `X`.
pub(crate) struct Linearization {
    /// The Riccati residual matrix `𝓡(X)`.
    pub(crate) residual: Mat<f64>,
    /// Its relative size (the documented `residual` of the solution struct).
    pub(crate) relres: f64,
    /// The closed-loop matrix `A_k` whose Lyapunov operator is the derivative of `𝓡` at `X`.
    pub(crate) closed_loop: Mat<f64>,
}

/// The quadratic term `V(Δ)` of a continuous residual along a Newton direction:
/// `𝓡(X + tΔ) = (1 − t)𝓡(X) + t²V(Δ)`.
pub(crate) type Curvature<'a> = &'a dyn Fn(&Mat<f64>) -> Mat<f64>;

/// A cheaper, inexact solver of the first Newton equation `A₀ᵀΔ + ΔA₀ + R = 0` (the residual
/// `R` given): for the Schur method, the Lyapunov solve on the Hamiltonian's `T₁₁`
/// ([`crate::care_schur::ClosedLoopSchur::newton_direction`]).
pub(crate) type Direction<'a> = &'a dyn Fn(MatRef<'_, f64>) -> Mat<f64>;

/// The result of [`refine`].
pub(crate) struct Refined {
    /// The final iterate.
    pub(crate) x: Mat<f64>,
    /// Its linearization.
    pub(crate) lin: Linearization,
    /// Number of accepted steps.
    pub(crate) steps: usize,
}

/// Refines `x` by at most `max_steps` Newton steps (with the exact line search when
/// `curvature` is given, continuous time only).
///
/// When `first_direction` is given, the first step tries that inexact direction instead of a
/// Lyapunov solve on a new Schur form of the closed loop. The inexact step is kept only if it
/// does what an exact step from a good starting point does: reach the target or reduce the
/// relative residual by at least the factor `1/`[`NEWTON_STALL_RATIO`]; otherwise it is
/// discarded and the step is taken again with the exact direction.
pub(crate) fn refine(
    time: Time,
    mut x: Mat<f64>,
    eval: impl Fn(&Mat<f64>) -> Result<Linearization, RiccatiError>,
    curvature: Option<Curvature<'_>>,
    max_steps: usize,
    first_direction: Option<Direction<'_>>,
) -> Result<Refined, RiccatiError> {
    let n = x.nrows();
    let nf = n as f64;
    let target = (NEWTON_TARGET_FACTOR * nf).max(NEWTON_TARGET_FACTOR_N15 * nf * nf.sqrt()) * EPS;
    let mut lin = eval(&x)?;
    let mut steps = 0;
    let mut inexact = first_direction;
    while steps < max_steps && lin.relres > target {
        let act = lin.closed_loop.transpose();
        let trial = inexact.take();
        let delta = match (time, trial) {
            (_, Some(direction)) => direction(lin.residual.as_ref()),
            (Time::Continuous, None) => {
                let schur = linalg::schur::real_schur(act)?;
                crate::lyap_bartels_stewart::solve_schur_form(
                    schur.t.as_ref(),
                    schur.z.as_ref(),
                    lin.residual.as_ref(),
                    true,
                )
                .0
            }
            (Time::Discrete, None) => crate::dlyap(act, lin.residual.as_ref())?.x,
        };
        let t = match (time, curvature) {
            (Time::Continuous, Some(v)) => {
                exact_line_search(lin.residual.as_ref(), v(&delta).as_ref())
            }
            _ => 1.0,
        };
        let mut xn = &x + &delta * t;
        check::symmetrize(&mut xn);
        let ln = eval(&xn)?;
        if trial.is_some() && !(ln.relres <= target || ln.relres <= NEWTON_STALL_RATIO * lin.relres)
        {
            // The inexact step fell short of a Newton step: take the exact one instead.
            continue;
        }
        if ln.relres >= lin.relres || !ln.relres.is_finite() {
            break;
        }
        let gain = ln.relres / lin.relres;
        x = xn;
        lin = ln;
        steps += 1;
        let stall = match time {
            Time::Continuous => NEWTON_STALL_RATIO,
            Time::Discrete => NEWTON_STALL_RATIO_DISCRETE,
        };
        if (t - 1.0).abs() <= NEWTON_FULL_STEP && gain > stall {
            break;
        }
    }
    Ok(Refined { x, lin, steps })
}

/// The step length `t ∈ (0, 2]` minimizing `f(t) = ‖(1 − t)R + t²V‖_F²` (Benner & Byers
/// 1998): `f(t) = α(1 − t)² + 2βt²(1 − t) + δt⁴` with `α = ‖R‖²`, `β = ⟨R, V⟩`,
/// `δ = ‖V‖²`. The minimizer is a root of the cubic `f'` or the end point 2; `f'(0) = −2α <
/// 0`, so it is positive. Roots are bracketed on a grid and refined by bisection.
pub(crate) fn exact_line_search(r: MatRef<'_, f64>, v: MatRef<'_, f64>) -> f64 {
    let (mut alpha, mut beta, mut delta) = (0.0, 0.0, 0.0);
    for j in 0..r.ncols() {
        for i in 0..r.nrows() {
            let (a, b) = (r[(i, j)], v[(i, j)]);
            alpha += a * a;
            beta += a * b;
            delta += b * b;
        }
    }
    if alpha <= 0.0 || alpha.is_nan() || !delta.is_finite() || !beta.is_finite() {
        return 1.0;
    }
    let f = |t: f64| alpha * (1.0 - t).powi(2) + 2.0 * beta * t * t * (1.0 - t) + delta * t.powi(4);
    let df = |t: f64| {
        -2.0 * alpha * (1.0 - t) + 2.0 * beta * (2.0 * t - 3.0 * t * t) + 4.0 * delta * t.powi(3)
    };
    let mut best = (2.0, f(2.0));
    let h = 2.0 / NEWTON_LINE_SEARCH_GRID as f64;
    let mut lo = 0.0;
    let mut dlo = df(0.0);
    for k in 1..=NEWTON_LINE_SEARCH_GRID {
        let hi = k as f64 * h;
        let dhi = df(hi);
        if dlo < 0.0 && dhi >= 0.0 {
            // A local minimum in [lo, hi]: bisect f'.
            let (mut a, mut b) = (lo, hi);
            for _ in 0..60 {
                let m = 0.5 * (a + b);
                if df(m) < 0.0 {
                    a = m;
                } else {
                    b = m;
                }
            }
            let t = 0.5 * (a + b);
            let ft = f(t);
            if ft < best.1 {
                best = (t, ft);
            }
        }
        lo = hi;
        dlo = dhi;
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_search_is_one_without_curvature_and_minimizes_the_quartic() {
        let r = faer::mat![[1.0, 0.5], [0.5, -2.0]];
        let zero = Mat::<f64>::zeros(2, 2);
        // V = 0: f = α(1 − t)², minimum at t = 1.
        assert!((exact_line_search(r.as_ref(), zero.as_ref()) - 1.0).abs() < 1e-12);
        // V = R: f = α((1 − t) + t²)², minimum of 1 − t + t² at t = ½.
        assert!((exact_line_search(r.as_ref(), r.as_ref()) - 0.5).abs() < 1e-12);
        // V = −R: f = α(1 − t − t²)², zero at t = (√5 − 1)/2.
        let neg = -&r;
        let t = exact_line_search(r.as_ref(), neg.as_ref());
        assert!((t - 0.5 * (5f64.sqrt() - 1.0)).abs() < 1e-12, "{t}");
    }
}
