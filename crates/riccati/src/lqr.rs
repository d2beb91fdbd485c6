//! Linear-quadratic regulators: the MATLAB-style conveniences [`lqr`] and [`dlqr`] on top of
//! [`crate::care`] and [`crate::dare`].
//!
//! $$\min_u \int_0^\infty x^\top Q x + u^\top R u\,dt \text{ s.t. } \dot x = Ax + Bu
//!   \quad\Rightarrow\quad u = -Kx,\ K = R^{-1}B^\top X$$
//!
//! # References
//!
//! * R. E. Kalman, "Contributions to the theory of optimal control", *Bol. Soc. Mat.
//!   Mexicana* 5:102–119, 1960.

use faer::MatRef;

use crate::care::{CareOptions, CareProblem, CareSolution, care};
use crate::dare::{DareOptions, DareProblem, DareSolution, dare};
use crate::error::RiccatiError;

/// Continuous-time LQ regulator: the gain `K = R⁻¹BᵀX` minimizing `∫ xᵀQx + uᵀRu dt` for
/// `ẋ = Ax + Bu`, with `X` the stabilizing CARE solution.
///
/// # Arguments
///
/// `a` `n×n`, `b` `n×m`, `q` `n×n` symmetric (`≥ 0`), `r` `m×m` symmetric (`> 0`).
///
/// # Errors
///
/// Those of [`care`] (with default options: Schur method plus Newton refinement); for
/// cross weights or an ill-conditioned `R` call [`care`] directly.
///
/// # Example
///
/// ```
/// let a = faer::mat![[1.0]];
/// let b = faer::mat![[1.0]];
/// let q = faer::mat![[1.0]];
/// let r = faer::mat![[1.0]];
/// let sol = riccati::lqr(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).unwrap();
/// // x = 1 + √2, k = x.
/// assert!((sol.k[(0, 0)] - (1.0 + 2f64.sqrt())).abs() < 1e-13);
/// ```
pub fn lqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<CareSolution, RiccatiError> {
    care(&CareProblem { a, b, q, r, s: None }, &CareOptions::default())
}

/// Discrete-time LQ regulator: `K = (R + BᵀXB)⁻¹BᵀXA` minimizing `Σ xₖᵀQxₖ + uₖᵀRuₖ` for
/// `xₖ₊₁ = Axₖ + Buₖ`, with `X` the stabilizing DARE solution.
///
/// # Errors
///
/// Those of [`dare`] with default options.
///
/// # Example
///
/// ```
/// let a = faer::mat![[2.0]];
/// let b = faer::mat![[1.0]];
/// let q = faer::mat![[1.0]];
/// let r = faer::mat![[1.0]];
/// let sol = riccati::dlqr(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).unwrap();
/// assert!(sol.closed_loop_poles[0].norm() < 1.0);
/// ```
pub fn dlqr(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
) -> Result<DareSolution, RiccatiError> {
    dare(&DareProblem { a, b, q, r, s: None }, &DareOptions::default())
}
