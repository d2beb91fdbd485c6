//! The error type of the `export` crate.
//!
//! Wrong input (sizes, names, limits, a continuous model where a discrete one is needed) and
//! numerical obstacles (a non-minimal controller that cannot be balanced) are variants here;
//! the quality of a successful export (condition numbers, frequency-response deviation,
//! sample-time warnings) is reported in the result structs instead.

use linalg::LinalgError;
use riccati::RiccatiError;
use statespace::SsError;

/// Everything that can go wrong when exporting a controller.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExportError {
    /// An error of the `statespace` layer (building a model, `c2d`, frequency response).
    #[error(transparent)]
    Ss(#[from] SsError),
    /// An error of the `riccati` layer (Gramian factors, Sylvester equations).
    #[error(transparent)]
    Riccati(#[from] RiccatiError),
    /// An error of the `linalg` layer (Schur form, reordering).
    #[error(transparent)]
    Linalg(#[from] LinalgError),
    /// An argument does not have the size the controller requires.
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
    /// A name that cannot be used as a C / Rust identifier.
    #[error("`{name}` cannot be used as an identifier: {reason}")]
    InvalidName {
        /// The rejected name.
        name: String,
        /// Why (empty, bad character, reserved word, …).
        reason: &'static str,
    },
    /// Code generation needs a discrete-time controller.
    #[error(
        "code generation needs a discrete-time controller, got a continuous-time one: discretize it first (export::discretize)"
    )]
    NotDiscrete,
    /// A controller without inputs or without outputs has nothing to compute.
    #[error(
        "the controller has {inputs} inputs and {outputs} outputs; code generation needs at least one of each"
    )]
    NoSignals {
        /// Number of controller inputs (measurements `y`).
        inputs: usize,
        /// Number of controller outputs (commands `u`).
        outputs: usize,
    },
    /// Saturation limits that are NaN or in the wrong order.
    #[error(
        "saturation limits of output {index} are invalid: lower = {lower}, upper = {upper} (need lower ≤ upper, no NaN)"
    )]
    BadLimits {
        /// Output index.
        index: usize,
        /// Lower limit given.
        lower: f64,
        /// Upper limit given.
        upper: f64,
    },
    /// An anti-windup gain was given without saturation limits (it would never act).
    #[error("an anti-windup gain needs saturation limits: without them u_sat − u is always 0")]
    AntiWindupWithoutSaturation,
    /// A matrix argument contains NaN or ±∞.
    #[error("{what} contains a non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
    },
    /// The controller is (numerically) not minimal, so the balancing transformation does not
    /// exist: the smallest Hankel singular value is negligible against the largest.
    #[error(
        "the controller is not minimal: Hankel singular value {sigma_min:e} is below {tolerance:e} × σ₁ = {sigma_max:e}; remove the uncontrollable/unobservable states first (minreal)"
    )]
    NotMinimal {
        /// Smallest Hankel singular value.
        sigma_min: f64,
        /// Largest Hankel singular value.
        sigma_max: f64,
        /// The relative threshold it fell below.
        tolerance: f64,
    },
    /// A JSON document that is not a controller in the report schema.
    #[error("controller JSON: {0}")]
    Json(String),
    /// An option outside its allowed range (margin factor, grid size, …).
    #[error("{0}")]
    InvalidOption(String),
}

/// Result alias of the crate.
pub type Result<T> = std::result::Result<T, ExportError>;

/// Returns [`ExportError::NonFinite`] at the first NaN/∞ entry of `m`.
pub(crate) fn check_finite(what: &'static str, m: faer::MatRef<'_, f64>) -> Result<()> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(ExportError::NonFinite { what, row: i, col: j });
            }
        }
    }
    Ok(())
}

/// Returns [`ExportError::DimensionMismatch`] unless `m` is `rows×cols`.
pub(crate) fn check_shape(
    what: &'static str,
    m: faer::MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<()> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(ExportError::DimensionMismatch {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    Ok(())
}
