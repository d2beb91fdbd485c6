//! The mixed real/complex μ upper bound of Fan, Tits & Doyle: the D, G scaling LMI
//! $$M^H X_l M + j(\hat G M - M^H \hat G^H) \preceq \beta^2 X_r,\qquad X \succ 0,$$
//! X = D² block diagonal commuting with Δ, Ĝ Hermitian on the repeated real scalar blocks and
//! zero elsewhere (placed like Δ, see [`crate::scalings`]).
//!
//! With G = 0 this is the complex D bound (σ̄(D_l M D_r⁻¹) ≤ β); a nonzero G exploits that a
//! real δ cannot rotate the phase of the loop, which can make the mixed bound much smaller
//! than the complex one.
//!
//! This module defines the linear parametrisation of (X, G) used by
//! [`crate::upper_bound_lmi`]: one real variable per full block (`X = x·I`) and k² real
//! variables per Hermitian k×k block (diagonal entries, then real and imaginary parts of the
//! strict upper triangle), and the coefficient matrices of each variable in the LMI.
//!
//! References: Fan, Tits & Doyle 1991, "Robustness in the presence of mixed parametric
//! uncertainty and unmodeled dynamics", IEEE TAC 36(1), 25–38; Young 1994, "Bounds on the
//! structured singular value", PhD thesis / Young, Newlin & Doyle 1995 (the scaled form and
//! its equivalence with the LMI).

use crate::scalings;
use crate::structure::{Block, BlockStructure};
use faer::{Mat, MatRef, c64};

/// What a variable of the LMI scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum VarKind {
    /// Entry of the X (= D²) block of structure block `block`.
    D,
    /// Entry of the G block of real structure block `block`.
    G,
}

/// One real variable of the LMI: its block, kind, and the Hermitian basis matrix it
/// multiplies in that block (order k of the block, 1×1 for full blocks).
pub(crate) struct Var {
    pub(crate) block: usize,
    pub(crate) kind: VarKind,
    pub(crate) basis: Mat<c64>,
    /// Coefficient in `M^H X_l M + j(ĜM − MᴴĜᴴ)`.
    pub(crate) a: Mat<c64>,
    /// Coefficient in `X_r` (zero for G variables).
    pub(crate) b: Mat<c64>,
}

/// The real basis of k×k Hermitian matrices in the crate's order: `E_aa`, then for a < b
/// `E_ab + E_ba` and `j(E_ab − E_ba)`.
pub(crate) fn hermitian_basis(k: usize) -> Vec<Mat<c64>> {
    let mut out = Vec::with_capacity(k * k);
    for a in 0..k {
        out.push(Mat::from_fn(k, k, |i, j| if i == a && j == a { c64::ONE } else { c64::ZERO }));
    }
    for a in 0..k {
        for b in a + 1..k {
            out.push(Mat::from_fn(k, k, |i, j| {
                if (i, j) == (a, b) || (i, j) == (b, a) { c64::ONE } else { c64::ZERO }
            }));
            out.push(Mat::from_fn(k, k, |i, j| {
                if (i, j) == (a, b) {
                    c64::new(0.0, 1.0)
                } else if (i, j) == (b, a) {
                    c64::new(0.0, -1.0)
                } else {
                    c64::ZERO
                }
            }));
        }
    }
    out
}

/// The variables of the LMI for M and structure `s`; G variables only when `with_g`.
pub(crate) fn variables(m: MatRef<'_, c64>, s: &BlockStructure, with_g: bool) -> Vec<Var> {
    let n = m.ncols();
    let offs = s.offsets();
    let mut vars = Vec::new();
    for (bi, blk) in s.blocks().iter().enumerate() {
        let (ro, co) = offs[bi];
        let (r, c) = (blk.rows(), blk.cols());
        // Rows of M belonging to this block.
        let mi = m.subrows(co, c);
        let k = scalings::order(blk);
        for e in hermitian_basis(k) {
            // X_l restricted to the block: e for repeated scalars, e₀₀·I for full blocks.
            let (a, b) = match blk {
                Block::Full { .. } => {
                    let a = mi.adjoint() * mi;
                    let mut b = Mat::<c64>::zeros(n, n);
                    for i in 0..r {
                        b[(ro + i, ro + i)] = c64::ONE;
                    }
                    (a, b)
                }
                _ => {
                    let a = mi.adjoint() * &e * mi;
                    let mut b = Mat::<c64>::zeros(n, n);
                    for j in 0..k {
                        for i in 0..k {
                            b[(ro + i, ro + j)] = e[(i, j)];
                        }
                    }
                    (a, b)
                }
            };
            vars.push(Var { block: bi, kind: VarKind::D, basis: e, a, b });
        }
    }
    if with_g {
        for (bi, blk) in s.blocks().iter().enumerate() {
            if !blk.is_real() {
                continue;
            }
            let (ro, co) = offs[bi];
            let k = blk.rows();
            let mi = m.subrows(co, k);
            for e in hermitian_basis(k) {
                // Ĝ M has rows ro..ro+k equal to e·M[co..co+k, :].
                let gm_rows = &e * mi;
                let mut gm = Mat::<c64>::zeros(n, n);
                for j in 0..n {
                    for i in 0..k {
                        gm[(ro + i, j)] = gm_rows[(i, j)];
                    }
                }
                let jj = c64::new(0.0, 1.0);
                let a = Mat::from_fn(n, n, |i, j| jj * (gm[(i, j)] - gm[(j, i)].conj()));
                vars.push(Var { block: bi, kind: VarKind::G, basis: e, a, b: Mat::zeros(n, n) });
            }
        }
    }
    vars
}

/// The X and G blocks of a solution vector `z` (G blocks `None` on complex blocks).
pub(crate) fn unpack(
    s: &BlockStructure,
    vars: &[Var],
    z: &[f64],
) -> (Vec<Mat<c64>>, Vec<Option<Mat<c64>>>) {
    let mut x: Vec<Mat<c64>> =
        s.blocks().iter().map(|b| Mat::zeros(scalings::order(b), scalings::order(b))).collect();
    let mut g: Vec<Option<Mat<c64>>> =
        s.blocks().iter().map(|b| b.is_real().then(|| Mat::zeros(b.rows(), b.rows()))).collect();
    for (v, &zk) in vars.iter().zip(z) {
        match v.kind {
            VarKind::D => x[v.block] += &v.basis * zk,
            VarKind::G => {
                if let Some(gb) = g[v.block].as_mut() {
                    *gb += &v.basis * zk;
                }
            }
        }
    }
    (x, g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_spans_hermitian_matrices_with_k_squared_elements() {
        let b = hermitian_basis(3);
        assert_eq!(b.len(), 9);
        for e in &b {
            for i in 0..3 {
                for j in 0..3 {
                    assert_eq!(e[(i, j)], e[(j, i)].conj());
                }
            }
        }
    }

    #[test]
    fn g_coefficient_is_hermitian_and_vanishes_for_real_m() {
        // For a real scalar δ and M = [[a]] with a real, j(g a − a g) = 0: G cannot help.
        let s = BlockStructure::new(vec![Block::RepeatedReal { size: 1 }]).unwrap();
        let m = Mat::from_fn(1, 1, |_, _| c64::new(2.0, 0.0));
        let v = variables(m.as_ref(), &s, true);
        assert_eq!(v.len(), 2);
        assert_eq!(v[1].kind, VarKind::G);
        assert_eq!(v[1].a[(0, 0)], c64::ZERO);
        // With a = 2j: j(2j g − (−2j) g) = −4 g.
        let m = Mat::from_fn(1, 1, |_, _| c64::new(0.0, 2.0));
        let v = variables(m.as_ref(), &s, true);
        assert!((v[1].a[(0, 0)] - c64::new(-4.0, 0.0)).norm() < 1e-15);
    }
}
