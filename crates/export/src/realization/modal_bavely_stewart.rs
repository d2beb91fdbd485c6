//! Real modal (block-diagonal) form by ordered real Schur decomposition and Sylvester
//! decoupling:
//!
//! $$ T^{-1} A T = \operatorname{diag}(\Lambda_1, \dots, \Lambda_k),\qquad
//!    \Lambda_i = \lambda_i \ \text{or}\ \begin{bmatrix}\sigma_i & \omega_i\\ -\omega_i & \sigma_i\end{bmatrix}. $$
//!
//! Method (Bavely & Stewart, "An algorithm for computing reducing subspaces by block
//! diagonalization", *SIAM J. Numer. Anal.* 16(2), 1979; MATLAB `bdschur`):
//! 1. Real Schur form `A = Z S Zᵀ` (Francis QR, 2×2 blocks in standard form
//!    `[[a, b], [c, a]]`, `bc < 0`).
//! 2. Sweep the diagonal from the top. With the current leading cluster `S₁₁` and the
//!    trailing part `S₂₂`, solve the Sylvester equation `S₁₁Y − YS₂₂ = −S₁₂`; then
//!    `[I −Y; 0 I]·S·[I Y; 0 I] = diag(S₁₁, S₂₂)`. If the equation is (nearly) singular or
//!    `‖Y‖_F` exceeds [`tol::MODAL_COUPLING_BOUND`](crate::tol::MODAL_COUPLING_BOUND) —
//!    close, repeated or defective eigenvalues, where decoupling would be ill-conditioned —
//!    the next diagonal block joins the cluster and the solve is retried (Bavely–Stewart's
//!    cluster growth). Clusters larger than 2×2 stay quasi-triangular.
//! 3. Every 2×2 cluster `[[a, b], [c, a]]` is scaled by `diag(1, s)`, `s = sgn(b)·√|c/b|`,
//!    into `[[σ, ω], [−ω, σ]]` with `σ = a`, `ω = √|bc|`.
//!
//! The transformation `T = Z·X·D` (orthogonal · unit block upper triangular · diagonal) and
//! its inverse `D⁻¹·X⁻¹·Zᵀ` are accumulated separately (the inverse of each elementary
//! `[I Y; 0 I]` is exact), so no general matrix inversion takes place.
//!
//! Finite-precision motivation: in block-diagonal form each state update touches only its
//! own 1×1 or 2×2 block, so coefficient rounding moves each pole by the rounding of its own
//! block only (pole sensitivity of the realization ≈ 1), instead of the possibly huge
//! sensitivity of a companion-like form (Gevers & Li, *Parametrizations in Control,
//! Estimation and Filtering Problems*, Springer 1993, ch. 4).

use faer::Mat;
use linalg::schur::real_schur;

use crate::error::Result;
use crate::tol;

/// The modal transformation of a square matrix.
pub(crate) struct ModalForm {
    /// Block-diagonal `T⁻¹AT` (exact zeros outside the blocks).
    pub(crate) a: Mat<f64>,
    /// `T` (old state = `T` · new state).
    pub(crate) t: Mat<f64>,
    /// `T⁻¹`.
    pub(crate) t_inv: Mat<f64>,
    /// Diagonal blocks `(first row, size)`.
    pub(crate) blocks: Vec<(usize, usize)>,
    /// Largest relative Sylvester residual of the accepted decoupling steps.
    pub(crate) sylvester_residual: f64,
}

/// Computes the modal form of `a` (see the module documentation).
pub(crate) fn modal_form(a: faer::MatRef<'_, f64>) -> Result<ModalForm> {
    let n = a.nrows();
    let schur = real_schur(a)?;
    let mut s = schur.t.clone();
    let sblocks = schur.blocks();
    // X (unit block upper triangular) and X⁻¹, accumulated.
    let mut x = Mat::<f64>::identity(n, n);
    let mut x_inv = Mat::<f64>::identity(n, n);
    let mut clusters: Vec<(usize, usize)> = Vec::new();
    let mut worst_residual: f64 = 0.0;
    let mut bi = 0; // index into sblocks of the cluster's first block
    while bi < sblocks.len() {
        let start = sblocks[bi].0;
        let mut bj = bi + 1; // first block not in the cluster
        loop {
            let end = if bj < sblocks.len() { sblocks[bj].0 } else { n };
            if end == n {
                clusters.push((start, end - start));
                break;
            }
            let s11 = s.as_ref().submatrix(start, start, end - start, end - start).to_owned();
            let s22 = s.as_ref().submatrix(end, end, n - end, n - end).to_owned();
            let s12 = s.as_ref().submatrix(start, end, end - start, n - end).to_owned();
            let sol = riccati::sylvester(s11.as_ref(), (-&s22).as_ref(), (-&s12).as_ref())?;
            let y = sol.x;
            let ok = !sol.near_singular
                && y.norm_l2().is_finite()
                && y.norm_l2() <= tol::MODAL_COUPLING_BOUND;
            if ok {
                worst_residual = worst_residual.max(sol.residual);
                // S ← [I −Y; 0 I] S [I Y; 0 I]: only S₁₂ changes, to 0.
                for j in end..n {
                    for i in start..end {
                        s[(i, j)] = 0.0;
                    }
                }
                // X ← X [I Y; 0 I]: columns end.. += columns start..end · Y.
                let upd = x.as_ref().submatrix(0, start, n, end - start) * &y;
                for j in 0..n - end {
                    for i in 0..n {
                        x[(i, end + j)] += upd[(i, j)];
                    }
                }
                // X⁻¹ ← [I −Y; 0 I] X⁻¹: rows start..end −= Y · rows end.. .
                let upd = &y * x_inv.as_ref().submatrix(end, 0, n - end, n);
                for j in 0..n {
                    for i in 0..end - start {
                        x_inv[(start + i, j)] -= upd[(i, j)];
                    }
                }
                clusters.push((start, end - start));
                break;
            }
            bj += 1; // grow the cluster by the next block and retry
        }
        bi = bj;
    }
    // Block-diagonal A with 2×2 clusters scaled to [σ ω; −ω σ].
    let mut ad = Mat::<f64>::zeros(n, n);
    let mut dscale = vec![1.0; n];
    for &(st, sz) in &clusters {
        if sz == 2 && s[(st + 1, st)] != 0.0 {
            let (aa, b, c) = (s[(st, st)], s[(st, st + 1)], s[(st + 1, st)]);
            let omega = (b * c).abs().sqrt();
            dscale[st + 1] = b.signum() * (c / b).abs().sqrt();
            ad[(st, st)] = aa;
            ad[(st + 1, st + 1)] = aa;
            ad[(st, st + 1)] = omega;
            ad[(st + 1, st)] = -omega;
        } else {
            for j in st..st + sz {
                for i in st..st + sz {
                    ad[(i, j)] = s[(i, j)];
                }
            }
        }
    }
    // T = Z X D, T⁻¹ = D⁻¹ X⁻¹ Zᵀ.
    let mut t = &schur.z * &x;
    let mut t_inv = &x_inv * schur.z.transpose();
    for (k, &dk) in dscale.iter().enumerate() {
        if dk != 1.0 {
            for i in 0..n {
                t[(i, k)] *= dk;
                t_inv[(k, i)] /= dk;
            }
        }
    }
    Ok(ModalForm { a: ad, t, t_inv, blocks: clusters, sylvester_residual: worst_residual })
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{jordan, rng, with_spectrum};

    fn check(a: &Mat<f64>, f: &ModalForm) -> f64 {
        let n = a.nrows();
        let back = &f.t * &f.a * &f.t_inv;
        let id = &f.t_inv * &f.t - Mat::<f64>::identity(n, n);
        assert!(id.norm_l2() < 1e-9, "‖T⁻¹T − I‖ = {}", id.norm_l2());
        (back - a).norm_l2() / a.norm_l2()
    }

    #[test]
    fn diagonalizes_distinct_spectrum_into_real_blocks() {
        let mut r = rng(7);
        let a = with_spectrum(&mut r, &[-1.0, -3.0, 0.5], &[(-0.2, 2.0), (-4.0, 0.5)]);
        let f = modal_form(a.as_ref()).unwrap();
        assert!(check(&a, &f) < 1e-12);
        let sizes: Vec<usize> = f.blocks.iter().map(|b| b.1).collect();
        assert_eq!(sizes.iter().filter(|&&s| s == 2).count(), 2);
        assert_eq!(sizes.iter().filter(|&&s| s == 1).count(), 3);
        for &(st, sz) in &f.blocks {
            if sz == 2 {
                assert_eq!(f.a[(st, st)], f.a[(st + 1, st + 1)]);
                assert_eq!(f.a[(st, st + 1)], -f.a[(st + 1, st)]);
                assert!(f.a[(st, st + 1)] > 0.0);
            }
        }
        // Exact zeros outside the blocks.
        for i in 0..7 {
            for j in 0..7 {
                let same = f
                    .blocks
                    .iter()
                    .any(|&(st, sz)| (st..st + sz).contains(&i) && (st..st + sz).contains(&j));
                if !same {
                    assert_eq!(f.a[(i, j)], 0.0);
                }
            }
        }
    }

    #[test]
    fn jordan_block_stays_one_cluster() {
        let mut r = rng(3);
        let a = jordan(&mut r, 3, -2.0);
        let f = modal_form(a.as_ref()).unwrap();
        assert!(check(&a, &f) < 1e-9);
        assert!(f.blocks.iter().any(|b| b.1 >= 2), "blocks {:?}", f.blocks);
    }

    #[test]
    fn empty_and_scalar() {
        let f = modal_form(Mat::<f64>::zeros(0, 0).as_ref()).unwrap();
        assert!(f.blocks.is_empty());
        let a = faer::mat![[-5.0]];
        let f = modal_form(a.as_ref()).unwrap();
        assert_eq!(f.a[(0, 0)], -5.0);
        assert_eq!(f.blocks, vec![(0, 1)]);
    }
}
