//! The error type of the `mu` crate.

use dscale::DscaleError;
use statespace::SsError;

/// Everything that can go wrong when computing structured singular value bounds.
///
/// Bad input comes back as an error; an iteration that stops at its limit is reported in the
/// result (`converged`, `status`), not here.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MuError {
    /// A block structure or scaling error from `dscale` (sizes of M against the structure,
    /// non-finite entries, failed decompositions of the upper bound).
    #[error(transparent)]
    Dscale(#[from] DscaleError),
    /// A state-space error (pole on the frequency grid, …).
    #[error(transparent)]
    Ss(#[from] SsError),
    /// The system's frequency response does not fit the structure.
    #[error(
        "the system is {outputs}×{inputs} (outputs×inputs) but the block structure needs a {need_rows}×{need_cols} matrix"
    )]
    SystemMismatch {
        /// Outputs of the system.
        outputs: usize,
        /// Inputs of the system.
        inputs: usize,
        /// Rows the structure needs (Σ column counts of the Δ blocks).
        need_rows: usize,
        /// Columns the structure needs (Σ row counts of the Δ blocks).
        need_cols: usize,
    },
    /// M (or a frequency-response value) contains NaN or ±∞.
    #[error("{what} contains a non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Row of the first offending entry.
        row: usize,
        /// Column of the first offending entry.
        col: usize,
    },
    /// A frequency of the grid is NaN, ±∞ or negative.
    #[error("frequency {index} of the grid is {value}; frequencies must be finite and ≥ 0")]
    BadFrequency {
        /// Position in the grid (from 0).
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The frequency grid is empty.
    #[error("the frequency grid is empty")]
    EmptyGrid,
    /// A warm-start vector of the wrong length.
    #[error("warm-start vector {what} has length {got}, the structure needs {need}")]
    WarmStartMismatch {
        /// Which vector (`b` or `w`).
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length the structure needs.
        need: usize,
    },
    /// A dense eigenvalue or singular value computation failed to converge.
    #[error("{what} did not converge on a {n}×{n} matrix")]
    Decomposition {
        /// Which decomposition.
        what: &'static str,
        /// Order of the matrix.
        n: usize,
    },
}
