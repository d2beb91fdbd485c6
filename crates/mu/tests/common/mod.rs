//! Shared helpers of the `mu` integration tests.

use dscale::{Block, BlockStructure};
use faer::{Mat, c64};

/// Exact mixed μ of a rank-one M = a bᴴ whose structure has real scalars of size 1 and
/// complex blocks (Young 1994, "The rank one mixed μ problem and 'Kharitonov-type'
/// analysis", Automatica 30(12)): det(I − MΔ) = 1 − bᴴΔa, the complex blocks contribute any
/// point of the disc of radius R = Σ ‖bⱼ‖‖aⱼ‖ (|bⱼᴴaⱼ| for a repeated scalar) and the reals
/// the segment Σ δᵢ zᵢ, zᵢ = b̄ᵢaᵢ, so
/// μ = max over δ ∈ [−1, 1]ᵏ with |Im c| ≤ R of |Re c| + (R² − (Im c)²)^{1/2}, c = Σ δᵢzᵢ.
/// The objective depends on δ through (Re c, Im c) only and grows with |Re c|, so the
/// maximum lies on the boundary of the zonotope {c(δ)}, where all δᵢ but one are ±1: we
/// enumerate those edges and maximise the concave one-dimensional function on each by
/// golden-section search.
pub(crate) fn rank_one_mixed_mu(m: &Mat<c64>, s: &BlockStructure) -> Option<f64> {
    let svd = m.thin_svd().ok()?;
    let sv = svd.S();
    if sv.dim() > 1 && sv[1].re > 1e-10 * sv[0].re {
        return None;
    }
    let a: Vec<c64> = (0..m.nrows()).map(|i| svd.U()[(i, 0)] * sv[0].re).collect();
    let b: Vec<c64> = (0..m.ncols()).map(|i| svd.V()[(i, 0)]).collect();
    let (mut z, mut r) = (Vec::new(), 0.0);
    for (blk, (ro, co)) in s.blocks().iter().zip(s.offsets()) {
        let bi = &b[ro..ro + blk.rows()];
        let ai = &a[co..co + blk.cols()];
        let nrm = |x: &[c64]| x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
        match blk {
            Block::RepeatedReal { size: 1 } => z.push(bi[0].conj() * ai[0]),
            Block::RepeatedReal { .. } => return None,
            Block::RepeatedComplex { .. } => {
                r += bi.iter().zip(ai).fold(c64::ZERO, |acc, (x, y)| acc + x.conj() * *y).norm()
            }
            Block::Full { .. } => r += nrm(bi) * nrm(ai),
        }
    }
    let k = z.len();
    let mut best: f64 = r;
    for free in 0..k {
        for signs in 0..1u32 << (k - 1) {
            let mut base = c64::ZERO;
            let mut bit = 0;
            for (i, zi) in z.iter().enumerate() {
                if i != free {
                    base += *zi * if signs >> bit & 1 == 1 { 1.0 } else { -1.0 };
                    bit += 1;
                }
            }
            for sign in [1.0, -1.0] {
                let f = |t: f64| {
                    let c = base + z[free] * t;
                    if c.im.abs() > r {
                        f64::NEG_INFINITY
                    } else {
                        sign * c.re + (r * r - c.im * c.im).sqrt()
                    }
                };
                // Feasible interval of t (|Im c| ≤ R), intersected with [−1, 1].
                let (zi, bi) = (z[free].im, base.im);
                let (lo, hi) = if zi.abs() < 1e-300 {
                    if bi.abs() > r { continue } else { (-1.0, 1.0) }
                } else {
                    let (t1, t2) = ((-r - bi) / zi, (r - bi) / zi);
                    (t1.min(t2).max(-1.0), t1.max(t2).min(1.0))
                };
                if lo > hi {
                    continue;
                }
                let (mut x0, mut x1) = (lo, hi);
                let g = (5f64.sqrt() - 1.0) / 2.0;
                for _ in 0..200 {
                    let (p, q) = (x1 - g * (x1 - x0), x0 + g * (x1 - x0));
                    if f(p) < f(q) { x0 = p } else { x1 = q }
                }
                best = best.max(f(0.5 * (x0 + x1))).max(f(lo)).max(f(hi));
            }
        }
    }
    Some(best)
}
