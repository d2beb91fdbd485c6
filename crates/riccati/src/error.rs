//! The error type of the `riccati` crate.
//!
//! Variants are named after the condition that failed and carry the sizes or values involved,
//! so that a message says exactly what went wrong. Wrong *input* (sizes, symmetry, non-finite
//! entries) and *mathematical* obstacles (no stabilizing solution, eigenvalues on the
//! imaginary axis or the unit circle, singular equations) are both reported here; the
//! quality of a successful solve (residual, condition estimates) is reported in the result
//! structs instead.

use faer::c64;
use linalg::LinalgError;

/// Everything that can go wrong in a `riccati` routine.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RiccatiError {
    /// A matrix that must be square is not.
    #[error("{what} must be square but is {rows}×{cols}")]
    NotSquare {
        /// Which argument.
        what: &'static str,
        /// Its row count.
        rows: usize,
        /// Its column count.
        cols: usize,
    },
    /// An argument does not have the size the equation requires.
    #[error("{what} is {rows}×{cols} but must be {expected_rows}×{expected_cols}")]
    DimensionMismatch {
        /// Which argument.
        what: &'static str,
        /// Its row count.
        rows: usize,
        /// Its column count.
        cols: usize,
        /// The row count it must have.
        expected_rows: usize,
        /// The column count it must have.
        expected_cols: usize,
    },
    /// A matrix that must be symmetric is not (within [`crate::tol::SYMMETRY_FACTOR`]).
    #[error(
        "{what} must be symmetric but |{what}[{row},{col}] − {what}[{col},{row}]| = {asymmetry:e} exceeds the tolerance {tolerance:e}"
    )]
    NotSymmetric {
        /// Which argument.
        what: &'static str,
        /// Row of the worst entry.
        row: usize,
        /// Column of the worst entry.
        col: usize,
        /// The largest `|M[i,j] − M[j,i]|`.
        asymmetry: f64,
        /// The tolerance it exceeded.
        tolerance: f64,
    },
    /// An input contains NaN or ±∞.
    #[error("{what} contains a non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Row of the first offending entry.
        row: usize,
        /// Column of the first offending entry.
        col: usize,
    },
    /// The Hamiltonian matrix (or pencil) has an eigenvalue on, or within the tolerance of,
    /// the imaginary axis, so the continuous Riccati equation has no stabilizing solution.
    #[error(
        "the Hamiltonian has an eigenvalue {eigenvalue} within {margin:e} of the imaginary axis ({count} such eigenvalues): no stabilizing solution"
    )]
    ImaginaryAxisEigenvalues {
        /// The eigenvalue closest to the imaginary axis.
        eigenvalue: c64,
        /// The tolerance on `|Re λ|` that it violated.
        margin: f64,
        /// How many eigenvalues were within the tolerance.
        count: usize,
    },
    /// The symplectic pencil has an eigenvalue on, or within the tolerance of, the unit
    /// circle, so the discrete Riccati equation has no stabilizing solution.
    #[error(
        "the symplectic pencil has an eigenvalue {eigenvalue} within {margin:e} of the unit circle ({count} such eigenvalues): no stabilizing solution"
    )]
    UnitCircleEigenvalues {
        /// The eigenvalue closest to the unit circle (`∞` is reported as a non-finite value).
        eigenvalue: c64,
        /// The tolerance on `||λ| − 1|` that it violated.
        margin: f64,
        /// How many eigenvalues were within the tolerance.
        count: usize,
    },
    /// The stable invariant (deflating) subspace was found but is not the graph of a matrix:
    /// its leading `n×n` block `U₁₁` is singular, so `X = U₂₁U₁₁⁻¹` does not exist.
    #[error(
        "no stabilizing solution: the stable subspace's basis U11 is singular (rcond = {rcond:e}, stable eigenvalues found: {stable} of {n})"
    )]
    NoStabilizingSolution {
        /// Reciprocal 1-norm condition number of `U₁₁`.
        rcond: f64,
        /// Number of stable eigenvalues found.
        stable: usize,
        /// Required number (the state dimension).
        n: usize,
    },
    /// The Schur (or QZ) solution, refined by Newton's method, is not stabilizing: a
    /// closed-loop eigenvalue is not in the open left half plane. The stable subspace was
    /// computed, but so ill conditioned (`rcond` of its basis near `ε`) that the solution
    /// formed from it is wrong; a result with unstable "closed-loop poles" is never returned.
    #[error(
        "the computed solution is not stabilizing: closed-loop eigenvalue {eigenvalue} (relative residual {residual:e}, rcond of the stable-subspace basis {rcond:e}); the equation is too ill conditioned for working precision"
    )]
    NotStabilizing {
        /// The closed-loop eigenvalue with the largest real part.
        eigenvalue: c64,
        /// Relative residual of the returned iterate.
        residual: f64,
        /// Reciprocal condition number of the basis block `U₁₁`.
        rcond: f64,
    },
    /// `R` is singular to working precision, so `R⁻¹` cannot be formed. The extended-pencil
    /// method ([`crate::CareMethod::ExtendedPencil`]) does not invert `R` and may still work.
    #[error(
        "R ({m}×{m}) is singular to working precision (rcond = {rcond:e}); try the extended-pencil method"
    )]
    SingularR {
        /// Size of `R`.
        m: usize,
        /// Reciprocal 1-norm condition estimate of `R`.
        rcond: f64,
    },
    /// The Sylvester/Lyapunov/Stein operator is singular: `A` and `−B` (continuous) or `A`
    /// and `1/B` (discrete) have a common eigenvalue, to working precision.
    #[error(
        "the {equation} equation is singular: eigenvalues {lambda} and {mu} make its operator singular to working precision"
    )]
    SingularEquation {
        /// Which equation.
        equation: &'static str,
        /// Eigenvalue of the left coefficient.
        lambda: c64,
        /// Eigenvalue of the right coefficient.
        mu: c64,
    },
    /// A matrix required to be stable (Hurwitz for continuous time, Schur for discrete time)
    /// has an eigenvalue outside the stability region.
    #[error("{what} must be stable ({region}) but has the eigenvalue {eigenvalue}")]
    Unstable {
        /// Which argument.
        what: &'static str,
        /// "Re λ < 0" or "|λ| < 1".
        region: &'static str,
        /// The offending eigenvalue (the one farthest outside the region).
        eigenvalue: c64,
    },
    /// An option has a value the routine cannot use.
    #[error("invalid option {what}: {detail}")]
    InvalidOption {
        /// Which option.
        what: &'static str,
        /// Why.
        detail: String,
    },
    /// A linear-algebra kernel failed (Schur/QZ not converging, reordering rejected, …).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
}
