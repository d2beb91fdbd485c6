//! The error type of the `linalg` crate.

/// Everything that can go wrong in a `linalg` routine. Sizes are carried so that messages say
/// exactly what did not fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LinalgError {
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
    /// Two arguments have incompatible sizes.
    #[error("{what}: {detail}")]
    DimensionMismatch {
        /// Which operation or argument.
        what: &'static str,
        /// The sizes involved, in words (e.g. "B is 3×3 but A is 2×2").
        detail: String,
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
    /// An iterative algorithm did not converge.
    #[error("{what} did not converge within {iterations} iterations")]
    NoConvergence {
        /// Which algorithm.
        what: &'static str,
        /// Iterations spent.
        iterations: usize,
    },
    /// A swap of adjacent diagonal blocks in a (generalized) Schur form was rejected because
    /// it would have perturbed the form by more than the tolerance (the blocks' eigenvalues
    /// are too close: LAPACK's `trexc`/`tgexc` INFO = 1).
    #[error(
        "swapping the diagonal blocks at {index} was rejected: their eigenvalues are too close (ill-conditioned reordering)"
    )]
    SwapRejected {
        /// Index of the first row of the upper block.
        index: usize,
    },
    /// A block index passed to a (generalized) Schur block swap does not name the first row
    /// of a diagonal block that has another block below it.
    #[error(
        "index {index} is not the first row of a diagonal block followed by another block (order {n})"
    )]
    InvalidBlockIndex {
        /// The index passed.
        index: usize,
        /// Order of the Schur form.
        n: usize,
    },
    /// A matrix is singular to working precision.
    #[error("{what} is singular to working precision")]
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// A scalar argument is outside its admissible range (e.g. a sampling time `ts ≤ 0`).
    #[error("{what}: {detail}")]
    InvalidArgument {
        /// Which argument.
        what: &'static str,
        /// What is wrong with it, with its value.
        detail: String,
    },
    /// The result overflows the range of `f64` (e.g. `exp(A)` of a matrix with a large
    /// positive eigenvalue).
    #[error("the result of {what} overflows f64")]
    Overflow {
        /// Which computation.
        what: &'static str,
    },
    /// A real logarithm (or square root) does not exist or is not unique: the matrix has an
    /// eigenvalue on the closed negative real axis (zero included).
    #[error(
        "{what}: the matrix has the eigenvalue {re} + {im}i on the closed negative real axis, so it has no real principal logarithm"
    )]
    NegativeRealEigenvalue {
        /// Which computation.
        what: &'static str,
        /// Real part of the offending eigenvalue.
        re: f64,
        /// Imaginary part of the offending eigenvalue.
        im: f64,
    },
}

/// Checks that `m` has finite entries; returns the first offending position otherwise.
pub fn check_finite(what: &'static str, m: faer::MatRef<'_, f64>) -> Result<(), LinalgError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(LinalgError::NonFinite { what, row: i, col: j });
            }
        }
    }
    Ok(())
}

/// Checks that `m` is square.
pub fn check_square(what: &'static str, m: faer::MatRef<'_, f64>) -> Result<(), LinalgError> {
    if m.nrows() != m.ncols() {
        return Err(LinalgError::NotSquare { what, rows: m.nrows(), cols: m.ncols() });
    }
    Ok(())
}
