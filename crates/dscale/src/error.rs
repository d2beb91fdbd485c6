//! The error type of the `dscale` crate.

/// Everything that can go wrong when building a block structure or computing scalings.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DscaleError {
    /// A block with a zero dimension.
    #[error("block {index} of the structure has a zero dimension ({block})")]
    EmptyBlock {
        /// Position of the block in the structure (from 0).
        index: usize,
        /// The block, in words.
        block: String,
    },
    /// The matrix does not fit the structure: M must be (Σ columns of Δ-blocks)×(Σ rows).
    #[error("M is {rows}×{cols} but the block structure needs a {need_rows}×{need_cols} matrix")]
    StructureMismatch {
        /// Rows of M.
        rows: usize,
        /// Columns of M.
        cols: usize,
        /// Rows the structure needs (Σ column counts of the Δ blocks).
        need_rows: usize,
        /// Columns the structure needs (Σ row counts of the Δ blocks).
        need_cols: usize,
    },
    /// A linear-algebra kernel failed.
    #[error(transparent)]
    Linalg(#[from] linalg::LinalgError),
}
