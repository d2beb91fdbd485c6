//! D and G scalings of the structured-singular-value upper bounds, and the certificate that
//! turns a pair (D, G) into a guaranteed bound.
//!
//! $$\mu_\Delta(M) \le \beta \quad\text{if}\quad
//!   M^H D_l^2 M + j(\hat G M - M^H \hat G^H) \preceq \beta^2 D_r^2$$
//!
//! * D is block diagonal and commutes with Δ: a Hermitian positive definite k×k block
//!   `Dᵢ` for a repeated scalar δI_k (real or complex), a positive scalar `dᵢ` for a full
//!   block (applied as `dᵢ·I_{cᵢ}` on M's rows and `dᵢ·I_{rᵢ}` on its columns). `D_l`
//!   acts on the rows of M (Σ cᵢ), `D_r` on its columns (Σ rᵢ); with G = 0 the condition
//!   reads σ̄(D_l M D_r⁻¹) ≤ β.
//! * G is Hermitian k×k on each repeated *real* scalar block and zero elsewhere; `Ĝ` is
//!   placed like Δ, i.e. it is (Σ rᵢ)×(Σ cᵢ) (real blocks are square, so this only matters
//!   for the positions).
//!
//! References: Doyle 1982 (D scalings), Fan, Tits & Doyle 1991 "Robustness in the presence
//! of mixed parametric uncertainty and unmodeled dynamics", IEEE TAC 36(1) (the D, G
//! condition; the form above is their LMI with D² for D).

use crate::error::DscaleError;
use crate::hermitian;
use crate::structure::{Block, BlockStructure};
use crate::tol;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef, c64};

/// Block-diagonal D scalings that commute with a block structure.
///
/// Invariant: one Hermitian positive definite block per structure block, 1×1 (real) for a
/// full block, k×k for a repeated scalar of size k.
#[derive(Debug, Clone, PartialEq)]
pub struct Scalings {
    structure: BlockStructure,
    blocks: Vec<Mat<c64>>,
}

impl Scalings {
    /// D = I.
    pub fn identity(structure: &BlockStructure) -> Scalings {
        let blocks = structure.blocks().iter().map(|b| Mat::identity(order(b), order(b))).collect();
        Scalings { structure: structure.clone(), blocks }
    }

    /// Scalings from one Hermitian positive definite block per structure block (1×1 for full
    /// blocks). Only the Hermitian part of each block is kept.
    ///
    /// # Errors
    /// [`DscaleError::ScalingCount`] for a wrong number of blocks,
    /// [`DscaleError::ScalingMismatch`] for a block of the wrong size,
    /// [`DscaleError::NonFinite`] for NaN/∞ entries.
    pub fn from_blocks(
        structure: &BlockStructure,
        blocks: Vec<Mat<c64>>,
    ) -> Result<Scalings, DscaleError> {
        check_blocks(structure, &blocks)?;
        let blocks = blocks.iter().map(|b| hermitian::hermitian_part(b.as_ref())).collect();
        Ok(Scalings { structure: structure.clone(), blocks })
    }

    /// Scalings from the blocks of X = D² (the LMI variable): `Dᵢ = Xᵢ^{1/2}`, eigenvalues
    /// floored at `HERMITIAN_FLOOR·λ_max` so D stays invertible.
    pub(crate) fn from_squares(
        structure: &BlockStructure,
        squares: &[Mat<c64>],
    ) -> Result<Scalings, DscaleError> {
        check_blocks(structure, squares)?;
        let blocks =
            squares.iter().map(|x| hermitian::psd_sqrt(x.as_ref())).collect::<Result<_, _>>()?;
        Ok(Scalings { structure: structure.clone(), blocks })
    }

    /// Unchecked constructor for blocks built by this crate (already Hermitian and sized).
    pub(crate) fn from_parts(structure: &BlockStructure, blocks: Vec<Mat<c64>>) -> Scalings {
        Scalings { structure: structure.clone(), blocks }
    }

    /// The structure these scalings commute with.
    pub fn structure(&self) -> &BlockStructure {
        &self.structure
    }

    /// The blocks `Dᵢ` (1×1 for full blocks).
    pub fn blocks(&self) -> &[Mat<c64>] {
        &self.blocks
    }

    /// `D_l`, (Σ cᵢ)×(Σ cᵢ): the scaling of M's rows.
    pub fn left(&self) -> Mat<c64> {
        self.assemble(false, |b| b.to_owned())
    }

    /// `D_r`, (Σ rᵢ)×(Σ rᵢ): the scaling of M's columns.
    pub fn right(&self) -> Mat<c64> {
        self.assemble(true, |b| b.to_owned())
    }

    /// `D_l⁻¹`.
    pub fn left_inverse(&self) -> Mat<c64> {
        self.assemble(false, inverse)
    }

    /// `D_r⁻¹`.
    pub fn right_inverse(&self) -> Mat<c64> {
        self.assemble(true, inverse)
    }

    /// The scaled matrix `D_l M D_r⁻¹`.
    ///
    /// # Errors
    /// [`DscaleError::StructureMismatch`] when M does not fit the structure.
    pub fn apply(&self, m: MatRef<'_, c64>) -> Result<Mat<c64>, DscaleError> {
        self.structure.check_matrix(m.nrows(), m.ncols())?;
        Ok(self.left() * m * self.right_inverse())
    }

    /// Multiplies every block by `c > 0` (leaves `D_l M D_r⁻¹` unchanged).
    pub(crate) fn scale(&mut self, c: f64) {
        for b in &mut self.blocks {
            *b *= c;
        }
    }

    /// Normalises so that the last block has unit mean eigenvalue (MATLAB's convention of a
    /// unit last scaling); returns the factor applied.
    pub(crate) fn normalize(&mut self) -> f64 {
        let Some(last) = self.blocks.last() else { return 1.0 };
        let k = last.nrows();
        let tr: f64 = (0..k).map(|i| last[(i, i)].re).sum::<f64>() / k as f64;
        let c = if tr > 0.0 && tr.is_finite() { 1.0 / tr } else { 1.0 };
        self.scale(c);
        c
    }

    fn assemble(&self, right: bool, f: impl Fn(MatRef<'_, c64>) -> Mat<c64>) -> Mat<c64> {
        let mapped: Vec<Mat<c64>> = self.blocks.iter().map(|d| f(d.as_ref())).collect();
        assemble_blocks(&self.structure, &mapped, right)
    }
}

/// The block-diagonal matrix of per-block scalings (1×1 for full blocks, repeated as
/// `dᵢ·I`): on M's columns (Σ rᵢ) when `right`, on its rows (Σ cᵢ) otherwise.
pub(crate) fn assemble_blocks(
    structure: &BlockStructure,
    blocks: &[Mat<c64>],
    right: bool,
) -> Mat<c64> {
    let n = if right { structure.delta_rows() } else { structure.delta_cols() };
    let mut out = Mat::<c64>::zeros(n, n);
    for ((blk, (ro, co)), d) in structure.blocks().iter().zip(structure.offsets()).zip(blocks) {
        let (off, size) = if right { (ro, blk.rows()) } else { (co, blk.cols()) };
        match blk {
            Block::Full { .. } => {
                for i in 0..size {
                    out[(off + i, off + i)] = d[(0, 0)];
                }
            }
            _ => {
                for j in 0..d.ncols() {
                    for i in 0..d.nrows() {
                        out[(off + i, off + j)] = d[(i, j)];
                    }
                }
            }
        }
    }
    out
}

/// G scalings of the mixed bound: a Hermitian k×k block on each repeated real scalar block.
#[derive(Debug, Clone, PartialEq)]
pub struct GScalings {
    structure: BlockStructure,
    blocks: Vec<Option<Mat<c64>>>,
}

impl GScalings {
    /// G = 0.
    pub fn zero(structure: &BlockStructure) -> GScalings {
        let blocks = structure
            .blocks()
            .iter()
            .map(|b| b.is_real().then(|| Mat::zeros(b.rows(), b.rows())))
            .collect();
        GScalings { structure: structure.clone(), blocks }
    }

    /// G from one entry per structure block: `Some(Gᵢ)` (Hermitian k×k) on real blocks and
    /// `None` elsewhere. Only the Hermitian part of each block is kept.
    ///
    /// # Errors
    /// [`DscaleError::ScalingCount`] for a wrong number of entries,
    /// [`DscaleError::ScalingMismatch`] for a block of the wrong size or a `Some` on a
    /// complex block (reported with need = 0), [`DscaleError::NonFinite`] for NaN/∞.
    pub fn from_blocks(
        structure: &BlockStructure,
        blocks: Vec<Option<Mat<c64>>>,
    ) -> Result<GScalings, DscaleError> {
        if blocks.len() != structure.blocks().len() {
            return Err(DscaleError::ScalingCount {
                got: blocks.len(),
                need: structure.blocks().len(),
            });
        }
        let mut out = Vec::with_capacity(blocks.len());
        for (index, (b, g)) in structure.blocks().iter().zip(blocks).enumerate() {
            match (b.is_real(), g) {
                (true, Some(g)) => {
                    let k = b.rows();
                    if g.nrows() != k || g.ncols() != k {
                        return Err(DscaleError::ScalingMismatch {
                            index,
                            rows: g.nrows(),
                            cols: g.ncols(),
                            need: k,
                            block: b.to_string(),
                        });
                    }
                    hermitian::check_finite("G block", g.as_ref())?;
                    out.push(Some(hermitian::hermitian_part(g.as_ref())));
                }
                (true, None) => out.push(Some(Mat::zeros(b.rows(), b.rows()))),
                (false, None) => out.push(None),
                (false, Some(g)) => {
                    return Err(DscaleError::ScalingMismatch {
                        index,
                        rows: g.nrows(),
                        cols: g.ncols(),
                        need: 0,
                        block: b.to_string(),
                    });
                }
            }
        }
        Ok(GScalings { structure: structure.clone(), blocks: out })
    }

    pub(crate) fn from_parts(
        structure: &BlockStructure,
        blocks: Vec<Option<Mat<c64>>>,
    ) -> GScalings {
        GScalings { structure: structure.clone(), blocks }
    }

    /// The blocks: `Some(Gᵢ)` on real scalar blocks, `None` elsewhere.
    pub fn blocks(&self) -> &[Option<Mat<c64>>] {
        &self.blocks
    }

    /// Ĝ placed like Δ: (Σ rᵢ)×(Σ cᵢ), Gᵢ at block i's Δ position, zero elsewhere.
    pub fn matrix(&self) -> Mat<c64> {
        let mut out = Mat::<c64>::zeros(self.structure.delta_rows(), self.structure.delta_cols());
        for (g, (ro, co)) in self.blocks.iter().zip(self.structure.offsets()) {
            if let Some(g) = g {
                for j in 0..g.ncols() {
                    for i in 0..g.nrows() {
                        out[(ro + i, co + j)] = g[(i, j)];
                    }
                }
            }
        }
        out
    }

    /// Multiplies every block by `c`.
    pub(crate) fn scale(&mut self, c: f64) {
        for g in self.blocks.iter_mut().flatten() {
            *g *= c;
        }
    }
}

/// The upper bound certified by a pair (D, G):
/// $$\beta = \sqrt{\max\bigl(0,\ \lambda_{\max}\bigl(D_r^{-1}(M^H D_l^2 M + j(\hat G M - M^H \hat G^H))D_r^{-1}\bigr)\bigr)}$$
/// (with G = `None`, simply σ̄(D_l M D_r⁻¹)). This is the certificate of `tests/data/mu.json`.
/// With G, λ_max is increased by the rounding allowance
/// `tol::CERTIFY_ROUNDING·n·ε·(‖N‖²_F + 2‖G̃‖_F‖N‖_F)` (N = D_l M D_r⁻¹, G̃ = D_r⁻¹ĜD_l⁻¹), so
/// that the bound stays valid when (D, G) are badly scaled.
///
/// # Errors
/// [`DscaleError::StructureMismatch`] when M does not fit the structure of `d`,
/// [`DscaleError::NonFinite`] for NaN/∞ in M, [`DscaleError::Decomposition`] when the
/// eigen/singular value solver fails.
pub fn certify(
    m: MatRef<'_, c64>,
    d: &Scalings,
    g: Option<&GScalings>,
) -> Result<f64, DscaleError> {
    certify_with_allowance(m, d, g).map(|(bound, _)| bound)
}

/// [`certify`] and the part of the bound due to the rounding allowance (`0` without G):
/// `(β, β − √λ_max)`.
pub(crate) fn certify_with_allowance(
    m: MatRef<'_, c64>,
    d: &Scalings,
    g: Option<&GScalings>,
) -> Result<(f64, f64), DscaleError> {
    d.structure.check_matrix(m.nrows(), m.ncols())?;
    hermitian::check_finite("M", m)?;
    let scaled = d.left() * m * d.right_inverse();
    let Some(g) = g else { return hermitian::sigma_max(scaled.as_ref()).map(|b| (b, 0.0)) };
    if g.structure != d.structure {
        return Err(DscaleError::ScalingCount { got: g.blocks.len(), need: d.blocks.len() });
    }
    // D_r⁻¹ (Mᴴ D_l² M + j(ĜM − MᴴĜᴴ)) D_r⁻¹ = Nᴴ N + j(G̃ N − Nᴴ G̃ᴴ) with N = D_l M D_r⁻¹
    // and G̃ = D_r⁻¹ Ĝ D_l⁻¹ (D commutes with the structure).
    let gt = d.right_inverse() * g.matrix() * d.left_inverse();
    let gn = &gt * &scaled;
    let j = c64::new(0.0, 1.0);
    let h = Mat::from_fn(scaled.ncols(), scaled.ncols(), |r, c| {
        let mut nn = c64::ZERO;
        for k in 0..scaled.nrows() {
            nn += scaled[(k, r)].conj() * scaled[(k, c)];
        }
        nn + j * (gn[(r, c)] - gn[(c, r)].conj())
    });
    let ev = hermitian::hermitian_eigenvalues(h.as_ref())?;
    // Rounding allowance: forming H and its eigenvalues are accurate to O(n ε (‖N‖² +
    // 2‖G̃‖‖N‖)) absolutely, which is not small relative to β² when the optimal (D, G) are
    // huge (mixed problems whose infimum is approached only as D, G → ∞): without it the
    // "certified" bound fell 2e-6 below a certified lower bound on a rank-one case.
    let nf = scaled.norm_l2();
    let allowance =
        tol::CERTIFY_ROUNDING * h.nrows() as f64 * tol::EPS * (nf * nf + 2.0 * gt.norm_l2() * nf);
    let lmax = ev.last().copied().unwrap_or(0.0);
    let bound = (lmax + allowance).max(0.0).sqrt();
    Ok((bound, bound - lmax.max(0.0).sqrt()))
}

/// Order of the D block of a structure block.
pub(crate) fn order(b: &Block) -> usize {
    match *b {
        Block::Full { .. } => 1,
        Block::RepeatedReal { size } | Block::RepeatedComplex { size } => size,
    }
}

fn inverse(b: MatRef<'_, c64>) -> Mat<c64> {
    if b.nrows() == 1 {
        return Mat::from_fn(1, 1, |_, _| c64::ONE / b[(0, 0)]);
    }
    b.partial_piv_lu().inverse()
}

fn check_blocks(structure: &BlockStructure, blocks: &[Mat<c64>]) -> Result<(), DscaleError> {
    if blocks.len() != structure.blocks().len() {
        return Err(DscaleError::ScalingCount {
            got: blocks.len(),
            need: structure.blocks().len(),
        });
    }
    for (index, (b, d)) in structure.blocks().iter().zip(blocks).enumerate() {
        let need = order(b);
        if d.nrows() != need || d.ncols() != need {
            return Err(DscaleError::ScalingMismatch {
                index,
                rows: d.nrows(),
                cols: d.ncols(),
                need,
                block: b.to_string(),
            });
        }
        hermitian::check_finite("scaling block", d.as_ref())?;
    }
    Ok(())
}
