//! Controller reduction: reduce `K`, close the loop with the plant, and report what changed.
//!
//! $$F_l(P, K) = P_{11} + P_{12}K(I - P_{22}K)^{-1}P_{21},\qquad
//!   \text{compare } \|F_l(P, K_r)\|_\infty \text{ with } \|F_l(P, K)\|_\infty$$
//!
//! Open-loop reduction of the controller (balanced truncation, singular perturbation or
//! Hankel-norm approximation of `K` itself) carries no closed-loop guarantee: the reduced loop
//! may even be unstable. This helper therefore always re-forms the closed loop with the
//! reduced controller, checks its stability (poles of `F_l(P, K_r)`) and measures both
//! closed-loop H∞ norms (Bruinsma–Steinbuch, [`statespace::norm::hinfnorm`]), as done after
//! the Hankel-norm reduction of the μ controller in the robot study (its eq. 27).
//!
//! # References
//!
//! * B. D. O. Anderson, Y. Liu, "Controller reduction: concepts and approaches", *IEEE
//!   Trans. Autom. Control* 34(8):802–812, 1989.
//! * K. Glover, *Int. J. Control* 39(6), 1984 (the approximation used by default).

use statespace::Ss;
use statespace::analysis::stability_margin;
use statespace::interconnect::lft_lower;
use statespace::norm::hinfnorm;

use crate::balanced_truncation::{BalredOptions, balanced_truncation};
use crate::error::ReduceError;
use crate::hankel_glover::{HankelOptions, hankel_norm_approximation};
use crate::reduced::Reduced;

/// How the controller is reduced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControllerMethod {
    /// Balanced truncation / singular perturbation with these options.
    Balanced(BalredOptions),
    /// Glover's Hankel-norm approximation with these options.
    HankelNorm(HankelOptions),
}

/// A reduced controller with the closed loop it makes.
#[derive(Debug, Clone)]
pub struct ControllerReduction {
    /// The reduction of `K` (reduced controller in [`Reduced::system`], bound, HSVs).
    pub reduced: Reduced,
    /// `true` if `F_l(P, K_r)` is stable (by `statespace`'s stability margin).
    pub closed_loop_stable: bool,
    /// Spectral abscissa (continuous) or radius (discrete) of `F_l(P, K_r)`.
    pub closed_loop_abscissa: f64,
    /// `‖F_l(P, K)‖_∞` with the full controller (`∞` if that loop is unstable).
    pub full_norm: f64,
    /// `‖F_l(P, K_r)‖_∞` with the reduced controller (`∞` if unstable).
    pub reduced_norm: f64,
    /// `(reduced_norm − full_norm) / full_norm`: the relative loss of performance
    /// (`∞` when the reduced loop is unstable, `NaN` when both norms are 0 or ∞).
    pub relative_change: f64,
}

/// Reduces the controller `k` of the generalized plant `p` and checks the closed loop.
///
/// # Arguments
///
/// * `p` — generalized plant, its last `nmeas` outputs are measurements and last `ncon`
///   inputs controls.
/// * `k` — the controller, `ncon` outputs × `nmeas` inputs (may be unstable: its
///   antistable part is kept).
/// * `method` — how to reduce `k` (order in the options).
///
/// # Errors
///
/// * Those of the reduction ([`balanced_truncation`], [`hankel_norm_approximation`]).
/// * [`ReduceError::Ss`] if `k` does not fit `p` or a loop is ill posed, or if the H∞ norm
///   computation fails.
///
/// An unstable reduced closed loop is *not* an error: it is reported by
/// [`ControllerReduction::closed_loop_stable`].
///
/// # Example
///
/// ```
/// use faer::mat;
/// use reduce::controller::{ControllerMethod, reduce_controller};
/// use reduce::HankelOptions;
/// use statespace::Ss;
/// // Plant z = [x; u], y = x with ẋ = −x + w + u, and a two-state controller.
/// let p = Ss::new(mat![[-1.0]], mat![[1.0, 1.0]], mat![[1.0], [0.0], [1.0]],
///                 mat![[0.0, 0.0], [0.0, 1.0], [0.0, 0.0]]).unwrap();
/// let k = Ss::new(mat![[-5.0, 0.0], [0.0, -50.0]], mat![[1.0], [1.0]], mat![[-2.0, -0.1]], mat![[0.0]]).unwrap();
/// let r = reduce_controller(&p, &k, 1, 1, &ControllerMethod::HankelNorm(HankelOptions::order(1))).unwrap();
/// assert!(r.closed_loop_stable);
/// assert!(r.reduced_norm.is_finite());
/// ```
pub fn reduce_controller(
    p: &Ss,
    k: &Ss,
    nmeas: usize,
    ncon: usize,
    method: &ControllerMethod,
) -> Result<ControllerReduction, ReduceError> {
    // Check the fit before spending time on the reduction.
    let full = lft_lower(p, k, nmeas, ncon)?;
    let reduced = match method {
        ControllerMethod::Balanced(o) => balanced_truncation(k, o)?,
        ControllerMethod::HankelNorm(o) => hankel_norm_approximation(k, o)?,
    };
    let cl = lft_lower(p, &reduced.system, nmeas, ncon)?;
    let margin = stability_margin(&cl)?;
    let full_norm = hinfnorm(&full, 0.0)?.norm;
    let reduced_norm = if margin.stable { hinfnorm(&cl, 0.0)?.norm } else { f64::INFINITY };
    let relative_change = (reduced_norm - full_norm) / full_norm;
    Ok(ControllerReduction {
        reduced,
        closed_loop_stable: margin.stable,
        closed_loop_abscissa: margin.abscissa,
        full_norm,
        reduced_norm,
        relative_change,
    })
}
