//! Newton refinement of a Riccati solution: Kleinman's iteration (continuous) and Hewer's
//! (discrete), in residual-correction form.
//!
//! $$\text{continuous: } A_k^\top \Delta + \Delta A_k + \mathcal R(X_k) = 0,\qquad
//!   \text{discrete: } A_k^\top \Delta A_k - \Delta + \mathcal R(X_k) = 0,\qquad
//!   X_{k+1} = X_k + \Delta$$
//!
//! where `𝓡` is the Riccati residual and `A_k = A − B K(X_k)` the closed loop of the current
//! iterate; each step is one Lyapunov (Stein) solve. Started from a backward-stable Schur or
//! QZ solution, it converges quadratically to the rounding-error floor in one to three
//! steps. A step is accepted only if it reduces the relative residual, and the iteration
//! stops at [`NEWTON_TARGET_FACTOR`]`·ε`, when a step gains less than
//! [`NEWTON_STALL_RATIO`], or after the allowed number of steps.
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

use faer::Mat;

use crate::care_qz::Time;
use crate::check;
use crate::error::RiccatiError;
use crate::tol::{EPS, NEWTON_STALL_RATIO, NEWTON_TARGET_FACTOR};

/// What the refinement needs to know about an iterate `X`.
pub(crate) struct Linearization {
    /// The Riccati residual matrix `𝓡(X)`.
    pub(crate) residual: Mat<f64>,
    /// Its relative size (the documented `residual` of the solution struct).
    pub(crate) relres: f64,
    /// The closed-loop matrix `A − B K(X)`.
    pub(crate) closed_loop: Mat<f64>,
}

/// Refines `x` by at most `max_steps` Newton steps; returns the final iterate, its
/// linearization and the number of accepted steps.
pub(crate) fn refine(
    time: Time,
    mut x: Mat<f64>,
    eval: impl Fn(&Mat<f64>) -> Result<Linearization, RiccatiError>,
    max_steps: usize,
) -> Result<(Mat<f64>, Linearization, usize), RiccatiError> {
    let mut lin = eval(&x)?;
    let mut steps = 0;
    while steps < max_steps && lin.relres > NEWTON_TARGET_FACTOR * EPS {
        let act = lin.closed_loop.transpose();
        let step = match time {
            Time::Continuous => crate::lyap(act, lin.residual.as_ref())?,
            Time::Discrete => crate::dlyap(act, lin.residual.as_ref())?,
        };
        let mut xn = &x + &step.x;
        check::symmetrize(&mut xn);
        let ln = eval(&xn)?;
        if ln.relres >= lin.relres || ln.relres.is_nan() {
            break;
        }
        let gain = ln.relres / lin.relres;
        x = xn;
        lin = ln;
        steps += 1;
        if gain > NEWTON_STALL_RATIO {
            break;
        }
    }
    Ok((x, lin, steps))
}
