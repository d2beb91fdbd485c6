//! The discrete algebraic Riccati equation by the ordered QZ form of the extended
//! symplectic pencil (see [`crate::care_qz`]), with Hewer's Newton refinement.
//!
//! $$A^\top XA - X - (A^\top XB + S)(R + B^\top XB)^{-1}(B^\top XA + S^\top) + Q = 0$$
//!
//! The pencil formulation needs neither `A⁻¹` (a singular `A`, e.g. a pure delay, is fine)
//! nor `R⁻¹`.
//!
//! # References
//!
//! * T. Pappas, A. J. Laub and N. R. Sandell, "On the numerical solution of the
//!   discrete-time algebraic Riccati equation", *IEEE Trans. Autom. Control* 25(4):631–641,
//!   1980.
//! * P. Van Dooren, "A generalized eigenvalue approach for solving Riccati equations",
//!   *SIAM J. Sci. Stat. Comput.* 2(2):121–135, 1981.
//! * SLICOT `SB02OD` (DICO = 'D').

use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

use crate::care::{CareProblem, check_problem, poles};
use crate::care_qz::Time;
use crate::check;
use crate::error::RiccatiError;
use crate::newton::{Linearization, Refined, refine};
use crate::tol::{EPS, NEWTON_MAX_ITER, SINGULAR_R_FACTOR};

/// Data of a discrete algebraic Riccati equation (the same matrices as a CARE).
pub type DareProblem<'a> = CareProblem<'a>;

/// Options of [`dare`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DareOptions {
    /// Maximum number of Newton (Hewer) refinement steps (`0` disables refinement).
    /// Default [`NEWTON_MAX_ITER`].
    pub refine_steps: usize,
    /// Tolerance of the unit-circle test: an eigenvalue with `||λ| − 1| ≤ unit_circle_tol`
    /// counts as being on the circle. `0.0` selects the default
    /// [`crate::tol::UNIT_CIRCLE_FACTOR`]` · 2n · ε`.
    pub unit_circle_tol: f64,
}

impl Default for DareOptions {
    fn default() -> Self {
        Self { refine_steps: NEWTON_MAX_ITER, unit_circle_tol: 0.0 }
    }
}

/// The stabilizing solution of a DARE and its diagnostics.
#[derive(Debug, Clone)]
pub struct DareSolution {
    /// The stabilizing solution `X` (`n×n`, symmetric).
    pub x: Mat<f64>,
    /// The optimal gain `K = (R + BᵀXB)⁻¹(BᵀXA + Sᵀ)` (`m×n`); `u = −Kx`.
    pub k: Mat<f64>,
    /// Eigenvalues of the closed loop `A − BK` (all with `|λ| < 1`).
    pub closed_loop_poles: Vec<c64>,
    /// Relative residual `‖AᵀXA − X − (AᵀXB + S)K + Q‖_F /
    /// (‖AᵀXA‖_F + ‖X‖_F + ‖(AᵀXB + S)K‖_F + ‖Q‖_F)`.
    pub residual: f64,
    /// Reciprocal 1-norm condition number of the basis block `Z₁₁` (`X = Z₂₁Z₁₁⁻¹`).
    pub rcond: f64,
    /// Number of Newton refinement steps accepted.
    pub refinement_steps: usize,
}

/// Solves the discrete algebraic Riccati equation for its stabilizing solution.
///
/// $$A^\top XA - X - (A^\top XB + S)(R + B^\top XB)^{-1}(B^\top XA + S^\top) + Q = 0$$
///
/// # Arguments
///
/// * `p.a` — `n×n` (may be singular); `p.b` — `n×m`; `p.q` — `n×n` symmetric; `p.r` —
///   `m×m` symmetric; `p.s` — `n×m` or `None`.
///
/// # Tolerances
///
/// Unit-circle test `||λ| − 1| ≤ 100·2n·ε` by default ([`DareOptions::unit_circle_tol`]);
/// `R + BᵀXB` singular when `rcond₁ ≤ ε`.
///
/// # Errors
///
/// * Size, finiteness and symmetry errors as [`crate::care`].
/// * [`RiccatiError::UnitCircleEigenvalues`] naming the eigenvalue of the symplectic pencil
///   closest to the unit circle when it is within tolerance (no stabilizing solution).
/// * [`RiccatiError::NoStabilizingSolution`] if the stable deflating subspace is not a graph.
/// * [`RiccatiError::SingularR`] if `R + BᵀXB` is singular to working precision (the gain
///   is then undefined).
/// * [`RiccatiError::Linalg`] if the QZ iteration fails or its reordering is rejected.
///
/// # Method
///
/// Extended symplectic pencil and ordered QZ (Van Dooren 1981, SLICOT `SB02OD`), then
/// Newton–Hewer refinement (Hewer 1971), one Stein solve per step.
///
/// # Example
///
/// ```
/// use riccati::{DareOptions, DareProblem, dare};
/// let a = faer::mat![[1.0, 1.0], [0.0, 1.0]];
/// let b = faer::mat![[0.0], [1.0]];
/// let q = faer::mat![[1.0, 0.0], [0.0, 0.0]];
/// let r = faer::mat![[1.0]];
/// let p = DareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
/// let sol = dare(&p, &DareOptions::default()).unwrap();
/// assert!(sol.residual < 1e-14);
/// assert!(sol.closed_loop_poles.iter().all(|l| l.norm() < 1.0));
/// ```
pub fn dare(p: &DareProblem<'_>, opts: &DareOptions) -> Result<DareSolution, RiccatiError> {
    let (n, m) = check_problem(p)?;
    let s = p.s.map_or_else(|| Mat::<f64>::zeros(n, m), |s| s.to_owned());
    let (x, rcond) = crate::care_qz::solve(
        Time::Discrete,
        p.a,
        p.b,
        p.q,
        p.r,
        s.as_ref(),
        opts.unit_circle_tol,
    )?;
    let gain = |x: &Mat<f64>| -> Result<(Mat<f64>, Mat<f64>), RiccatiError> {
        // K = (R + BᵀXB)⁻¹ (BᵀXA + Sᵀ); also returns AᵀXB + S.
        let xb = x * p.b;
        let w = p.r + p.b.transpose() * &xb;
        let rc = if m == 0 { 1.0 } else { linalg::cond::rcond1(w.as_ref())? };
        if rc <= SINGULAR_R_FACTOR * EPS {
            return Err(RiccatiError::SingularR { m, rcond: rc });
        }
        let atxb_s = p.a.transpose() * &xb + &s;
        let k = w.partial_piv_lu().solve(atxb_s.transpose());
        Ok((k, atxb_s))
    };
    let eval = |x: &Mat<f64>| -> Result<Linearization, RiccatiError> {
        let (k, atxb_s) = gain(x)?;
        let atxa = p.a.transpose() * x * p.a;
        let quad = &atxb_s * &k;
        let res = &atxa - x - &quad + p.q;
        let denom = check::frob(atxa.as_ref())
            + check::frob(x.as_ref())
            + check::frob(quad.as_ref())
            + check::frob(p.q);
        let relres = if denom > 0.0 { check::frob(res.as_ref()) / denom } else { 0.0 };
        Ok(Linearization { residual: res, relres, closed_loop: p.a - p.b * &k })
    };
    let Refined { x, lin, steps: refinement_steps } =
        refine(Time::Discrete, x, eval, None, opts.refine_steps, None)?;
    let (k, _) = gain(&x)?;
    let closed_loop_poles = poles(lin.closed_loop.as_ref())?;
    Ok(DareSolution { x, k, closed_loop_poles, residual: lin.relres, rcond, refinement_steps })
}
