//! Block structures of Δ for the structured singular value
//!
//! $$\boldsymbol\Delta = \{\operatorname{diag}(\delta^r_1 I_{k_1}, …, \delta^c_1 I_{k_j}, …,
//!   \Delta_1, …) : \delta^r_i \in \mathbb R,\ \delta^c_i \in \mathbb C,\
//!   \Delta_i \in \mathbb C^{r_i \times c_i}\}$$
//!
//! Blocks appear in any order. Conventions follow MATLAB's `mussv` (`blk` rows `[-k 0]`,
//! `[k 0]`, `[r c]`): Δ is (Σ rᵢ)×(Σ cᵢ) and the matrix M it closes a loop with, in
//! det(I − MΔ), is (Σ cᵢ)×(Σ rᵢ). For a repeated scalar block of size k, rᵢ = cᵢ = k.

use crate::error::DscaleError;

/// One block of the structure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Block {
    /// δ·I_size with δ real (MATLAB `[-size 0]`).
    RepeatedReal {
        /// Number of repetitions k.
        size: usize,
    },
    /// δ·I_size with δ complex (MATLAB `[size 0]`; `size = 1` is a 1×1 full block).
    RepeatedComplex {
        /// Number of repetitions k.
        size: usize,
    },
    /// A full complex block Δᵢ ∈ ℂ^{rows×cols} (MATLAB `[rows cols]`).
    Full {
        /// Rows of Δᵢ (= columns of the matching M block).
        rows: usize,
        /// Columns of Δᵢ (= rows of the matching M block).
        cols: usize,
    },
}

impl Block {
    /// Rows of this block of Δ.
    pub fn rows(&self) -> usize {
        match *self {
            Block::RepeatedReal { size } | Block::RepeatedComplex { size } => size,
            Block::Full { rows, .. } => rows,
        }
    }

    /// Columns of this block of Δ.
    pub fn cols(&self) -> usize {
        match *self {
            Block::RepeatedReal { size } | Block::RepeatedComplex { size } => size,
            Block::Full { cols, .. } => cols,
        }
    }

    /// `true` for a repeated real scalar.
    pub fn is_real(&self) -> bool {
        matches!(self, Block::RepeatedReal { .. })
    }
}

impl std::fmt::Display for Block {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Block::RepeatedReal { size } => write!(f, "real scalar ×{size}"),
            Block::RepeatedComplex { size } => write!(f, "complex scalar ×{size}"),
            Block::Full { rows, cols } => write!(f, "full {rows}×{cols}"),
        }
    }
}

/// A block structure: the blocks of Δ in order.
///
/// Invariant: every block has non-zero dimensions (checked by [`BlockStructure::new`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BlockStructure {
    blocks: Vec<Block>,
}

impl BlockStructure {
    /// A structure from its blocks.
    ///
    /// # Errors
    /// [`DscaleError::EmptyBlock`] when a block has a zero dimension.
    pub fn new(blocks: Vec<Block>) -> Result<BlockStructure, DscaleError> {
        for (index, b) in blocks.iter().enumerate() {
            if b.rows() == 0 || b.cols() == 0 {
                return Err(DscaleError::EmptyBlock { index, block: b.to_string() });
            }
        }
        Ok(BlockStructure { blocks })
    }

    /// The structure from MATLAB's `blk` rows: `[-k, 0]` real repeated scalar, `[k, 0]`
    /// complex repeated scalar, `[r, c]` full r×c block (`[1, 1]` is a 1×1 full block).
    ///
    /// # Errors
    /// [`DscaleError::EmptyBlock`] for `[0, c]`, `[-k, c≠0]` or negative column counts.
    pub fn from_matlab(blk: &[[i64; 2]]) -> Result<BlockStructure, DscaleError> {
        let mut blocks = Vec::with_capacity(blk.len());
        for (index, &[r, c]) in blk.iter().enumerate() {
            let block = match (r, c) {
                (r, 0) if r < 0 => Block::RepeatedReal { size: r.unsigned_abs() as usize },
                (r, 0) if r > 0 => Block::RepeatedComplex { size: r as usize },
                (r, c) if r > 0 && c > 0 => Block::Full { rows: r as usize, cols: c as usize },
                _ => {
                    return Err(DscaleError::EmptyBlock { index, block: format!("[{r} {c}]") });
                }
            };
            blocks.push(block);
        }
        BlockStructure::new(blocks)
    }

    /// The blocks in order.
    pub fn blocks(&self) -> &[Block] {
        &self.blocks
    }

    /// Rows of Δ (Σ rᵢ) = columns of M.
    pub fn delta_rows(&self) -> usize {
        self.blocks.iter().map(Block::rows).sum()
    }

    /// Columns of Δ (Σ cᵢ) = rows of M.
    pub fn delta_cols(&self) -> usize {
        self.blocks.iter().map(Block::cols).sum()
    }

    /// `true` when some block is a real scalar (mixed μ).
    pub fn has_real(&self) -> bool {
        self.blocks.iter().any(Block::is_real)
    }

    /// Offsets of each block: `(row offset in Δ, column offset in Δ)`. Block i of M
    /// occupies M's rows `col_off..col_off+cᵢ` and columns `row_off..row_off+rᵢ`.
    pub fn offsets(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::with_capacity(self.blocks.len());
        let (mut r, mut c) = (0, 0);
        for b in &self.blocks {
            out.push((r, c));
            r += b.rows();
            c += b.cols();
        }
        out
    }

    /// Checks that an `rows×cols` matrix M fits the structure.
    ///
    /// # Errors
    /// [`DscaleError::StructureMismatch`] with both sizes.
    pub fn check_matrix(&self, rows: usize, cols: usize) -> Result<(), DscaleError> {
        let (need_rows, need_cols) = (self.delta_cols(), self.delta_rows());
        if rows != need_rows || cols != need_cols {
            return Err(DscaleError::StructureMismatch { rows, cols, need_rows, need_cols });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matlab_rows_map_to_blocks_and_sizes_add_up() {
        let s = BlockStructure::from_matlab(&[[-2, 0], [3, 0], [2, 3]]).unwrap();
        assert_eq!(
            s.blocks(),
            &[
                Block::RepeatedReal { size: 2 },
                Block::RepeatedComplex { size: 3 },
                Block::Full { rows: 2, cols: 3 }
            ]
        );
        assert_eq!(s.delta_rows(), 7);
        assert_eq!(s.delta_cols(), 8);
        assert_eq!(s.offsets(), vec![(0, 0), (2, 2), (5, 5)]);
        assert!(s.has_real());
        assert!(s.check_matrix(8, 7).is_ok());
        assert_eq!(
            s.check_matrix(7, 7),
            Err(DscaleError::StructureMismatch { rows: 7, cols: 7, need_rows: 8, need_cols: 7 })
        );
    }

    #[test]
    fn empty_blocks_are_rejected_with_their_index() {
        assert!(matches!(
            BlockStructure::from_matlab(&[[1, 1], [0, 2]]),
            Err(DscaleError::EmptyBlock { index: 1, .. })
        ));
        assert!(matches!(
            BlockStructure::new(vec![Block::Full { rows: 2, cols: 0 }]),
            Err(DscaleError::EmptyBlock { index: 0, .. })
        ));
        assert!(BlockStructure::from_matlab(&[[-1, 2]]).is_err());
    }
}
