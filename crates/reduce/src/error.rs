//! The error type of the `reduce` crate.
//!
//! Wrong input (sizes, options, a system the method cannot handle) and mathematical obstacles
//! (poles on the stability boundary, a failed splitting) are errors; the quality of a
//! successful reduction (error bound, residuals, condition numbers) is reported in
//! [`crate::Reduced`] instead.

use faer::c64;
use linalg::LinalgError;
use riccati::RiccatiError;
use statespace::SsError;

/// Everything that can go wrong in a `reduce` routine.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReduceError {
    /// An option has a value the routine cannot use (negative tolerance, NaN, …).
    #[error("invalid option {what}: {detail}")]
    InvalidOption {
        /// Which option.
        what: &'static str,
        /// Why, with the value.
        detail: String,
    },
    /// The requested order is below the number of antistable poles, which are always kept.
    #[error(
        "requested order {order} is below the {antistable} antistable poles of the {n}-state system, which are kept unreduced"
    )]
    OrderBelowAntistable {
        /// The requested order.
        order: usize,
        /// Number of antistable poles.
        antistable: usize,
        /// State dimension of the system.
        n: usize,
    },
    /// The system has a pole on (or within the tolerance of) the stability boundary (imaginary
    /// axis, unit circle), so it splits into neither a stable nor an antistable part.
    #[error(
        "the system has the pole {pole} within {margin:e} of the stability boundary ({boundary}): it cannot be split into stable and antistable parts"
    )]
    BoundaryPole {
        /// The pole closest to the boundary.
        pole: c64,
        /// The tolerance it violated.
        margin: f64,
        /// "imaginary axis" or "unit circle".
        boundary: &'static str,
    },
    /// The routine handles only continuous-time systems.
    #[error("{what} is implemented for continuous-time systems only, got a {time} system")]
    DiscreteTime {
        /// Which routine.
        what: &'static str,
        /// The time domain in words.
        time: String,
    },
    /// A matrix that must be inverted is singular to working precision.
    #[error("{what} ({n}×{n}) is singular to working precision (rcond = {rcond:e})")]
    Singular {
        /// Which matrix.
        what: &'static str,
        /// Its size.
        n: usize,
        /// Reciprocal 1-norm condition estimate.
        rcond: f64,
    },
    /// The all-pass dilation of the Hankel-norm approximation did not have the inertia
    /// Glover's theorem predicts (numerical breakdown, e.g. nearly equal Hankel singular
    /// values that the tolerance did not merge).
    #[error(
        "Hankel-norm approximation: the dilation has {found} stable poles where Glover's theorem predicts {expected}"
    )]
    HankelInertia {
        /// Predicted number of stable poles (`r`).
        expected: usize,
        /// Number found.
        found: usize,
    },
    /// An SVD did not converge.
    #[error("the SVD of {what} did not converge")]
    SvdNoConvergence {
        /// Which matrix.
        what: &'static str,
    },
    /// A Lyapunov or Sylvester solve failed (wraps the `riccati` error).
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// A Schur form or reordering failed (wraps the `linalg` error).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// Building or interconnecting a model failed (wraps the `statespace` error).
    #[error(transparent)]
    Ss(#[from] SsError),
}
