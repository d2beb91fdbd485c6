//! Recursive blocked solvers of quasi-triangular Sylvester and Lyapunov equations.
//!
//! $$SX + XR = C,\qquad SX + XR^\top = C,\qquad TY + YT^\top = C = C^\top$$
//!
//! with `S` (`m×m`), `R` (`n×n`), `T` upper quasi-triangular (1×1 and 2×2 diagonal blocks,
//! as real Schur forms are). These are the kernels of the Bartels–Stewart solvers
//! ([`crate::sylvester`], [`crate::lyap`], the Gramians and the Newton steps of the Riccati
//! solvers).
//!
//! The larger of the two dimensions is split in half at a block boundary (a 2×2 block is
//! never split), e.g. for the rows
//! `[S₁₁ S₁₂; 0 S₂₂][X₁; X₂] + [X₁; X₂]R = [C₁; C₂]`: solve `S₂₂X₂ + X₂R = C₂`, update
//! `C₁ ← C₁ − S₁₂X₂` with one matrix product, solve `S₁₁X₁ + X₁R = C₁`; columns are split
//! the same way (left half first for `R`, right half first for `Rᵀ`). Almost all the flops
//! are then in the matrix products, which run at GEMM speed; blocks of order at most
//! [`BASE`] are solved by the classical block recurrence (Bartels–Stewart/Golub–Nash–Van
//! Loan, LAPACK `dtrsyl`) on contiguous copies, the couplings written as contiguous AXPYs
//! and dot products. Each step of the recurrence is a ≤ 4×4 system solved by complete
//! pivoting with the pivot floor of [`crate::small`], so near-singular equations are flagged
//! exactly as by the unblocked recurrence.
//!
//! For the symmetric Lyapunov equation `TY + YTᵀ = C` the recursion splits
//! `T = [T₁₁ T₁₂; 0 T₂₂]` and solves only one off-diagonal block (SLICOT `SB03MY` also
//! computes one triangle): `T₂₂Y₂₂ + Y₂₂T₂₂ᵀ = C₂₂`; `T₁₁Y₁₂ + Y₁₂T₂₂ᵀ = C₁₂ − T₁₂Y₂₂`
//! (a Sylvester equation of the second kind); `T₁₁Y₁₁ + Y₁₁T₁₁ᵀ = C₁₁ − T₁₂Y₁₂ᵀ − Y₁₂T₁₂ᵀ`
//! (a symmetric rank-2k update); `Y₂₁ = Y₁₂ᵀ`. That is about `n³` flops instead of the
//! `2n³` of the Sylvester solve.
//!
//! The results equal those of the unblocked recurrence up to rounding (the sums are formed in
//! a different order).
//!
//! # References
//!
//! * I. Jonsson and B. Kågström, "Recursive blocked algorithms for solving triangular
//!   systems — Part I: one-sided and coupled Sylvester-type matrix equations", *ACM Trans.
//!   Math. Softw.* 28(4):392–415, 2002 (the recursive splitting, `RECSY`).
//! * R. H. Bartels and G. W. Stewart, "Algorithm 432: Solution of the matrix equation
//!   AX + XB = C", *Comm. ACM* 15(9):820–826, 1972 (the base recurrence).
//! * SLICOT `SB03MY` (one triangle of the symmetric Lyapunov solution).

use faer::linalg::matmul::matmul;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Accum, Mat, MatMut, MatRef};

use crate::small;
use crate::sylvester_bartels_stewart::quasi_blocks;
use crate::tol::{EPS, PIVOT_FACTOR, SAFE_MIN};

/// Largest order of a diagonal block pair solved by the unblocked recurrence; larger
/// problems are split. Measured single-threaded on Schur forms of random matrices of order
/// 50–400 (2026-12-12): every value from 8 to 48 is within the timing noise, because the
/// time goes into the ≤ 4×4 solves, one per pair of diagonal blocks, whatever the blocking;
/// 4 pays the matrix-product call overhead, 64 leaves too many flops in the recurrence.
pub(crate) const BASE: usize = 24;

/// A quasi-triangular coefficient and the boundaries of its diagonal blocks:
/// `bnd[0] = 0 < bnd[1] < … < bnd[k] = n`, block `i` being rows/columns `bnd[i]..bnd[i+1]`.
struct Quasi<'a> {
    t: MatRef<'a, f64>,
    bnd: Vec<usize>,
}

impl<'a> Quasi<'a> {
    fn new(t: MatRef<'a, f64>) -> Self {
        let mut bnd: Vec<usize> = quasi_blocks(t).iter().map(|&(s, _)| s).collect();
        bnd.push(t.nrows());
        Self { t, bnd }
    }
}

/// Scratch buffers of the base case, reused across calls.
#[derive(Default)]
struct Work {
    s: Vec<f64>,
    r: Vec<f64>,
    c: Vec<f64>,
    sb: Vec<(usize, usize)>,
    rb: Vec<(usize, usize)>,
}

/// Solves `S X + X R = C` (`transpose_r = false`) or `S X + X Rᵀ = C` (`true`) in place
/// (`c` becomes `X`) for upper quasi-triangular `S` (`m×m`) and `R` (`n×n`). Returns `true`
/// if a pivot of a small system was perturbed (`S` and `−R` share an eigenvalue to working
/// precision).
pub(crate) fn solve_sylvester(
    s: MatRef<'_, f64>,
    r: MatRef<'_, f64>,
    transpose_r: bool,
    c: MatMut<'_, f64>,
) -> bool {
    let (sq, rq) = (Quasi::new(s), Quasi::new(r));
    let (ks, kr) = (sq.bnd.len() - 1, rq.bnd.len() - 1);
    sylvester(&sq, (0, ks), &rq, (0, kr), transpose_r, c, &mut Work::default())
}

/// Solves the Lyapunov equation `T Y + Y Tᵀ = C` in place (`c` becomes `Y`) for upper
/// quasi-triangular `T` and symmetric `C` (the blocks of `C` below the diagonal blocks of
/// its recursive splitting are not read; the solution is written in full). Returns `true` if a pivot was perturbed
/// (`λᵢ + λⱼ = 0` to working precision).
pub(crate) fn solve_lyapunov(t: MatRef<'_, f64>, c: MatMut<'_, f64>) -> bool {
    let tq = Quasi::new(t);
    let k = tq.bnd.len() - 1;
    lyapunov(&tq, (0, k), c, &mut Work::default())
}

/// The boundary index in `lo < k < hi` whose position is nearest to the middle of
/// `bnd[lo]..bnd[hi]` (requires `hi − lo ≥ 2`).
fn split(bnd: &[usize], lo: usize, hi: usize) -> usize {
    let mid = (bnd[lo] + bnd[hi]) / 2;
    let k = lo + bnd[lo..=hi].partition_point(|&x| x < mid);
    let k = if k > lo + 1 && mid - bnd[k - 1] < bnd[k] - mid { k - 1 } else { k };
    k.clamp(lo + 1, hi - 1)
}

/// `S X + X R = C` (or `X Rᵀ`) on the block ranges `si` of `S` and `rj` of `R`; `c` is the
/// corresponding block of the right-hand side.
fn sylvester(
    s: &Quasi<'_>,
    si: (usize, usize),
    r: &Quasi<'_>,
    rj: (usize, usize),
    transpose_r: bool,
    c: MatMut<'_, f64>,
    w: &mut Work,
) -> bool {
    let (m, n) = (c.nrows(), c.ncols());
    if m == 0 || n == 0 {
        return false;
    }
    if m <= BASE && n <= BASE {
        return base(s, si, r, rj, transpose_r, c, w);
    }
    let par = faer::get_global_parallelism();
    if m >= n {
        // Rows: S₂₂X₂ + X₂R = C₂, C₁ −= S₁₂X₂, S₁₁X₁ + X₁R = C₁.
        let k = split(&s.bnd, si.0, si.1);
        let i0 = s.bnd[si.0];
        let h = s.bnd[k] - i0;
        let (mut top, mut bot) = c.split_at_row_mut(h);
        let mut p = sylvester(s, (k, si.1), r, rj, transpose_r, bot.rb_mut(), w);
        let s12 = s.t.submatrix(i0, i0 + h, h, m - h);
        matmul(top.rb_mut(), Accum::Add, s12, bot.rb(), -1.0, par);
        p |= sylvester(s, (si.0, k), r, rj, transpose_r, top, w);
        p
    } else {
        let k = split(&r.bnd, rj.0, rj.1);
        let j0 = r.bnd[rj.0];
        let h = r.bnd[k] - j0;
        let r12 = r.t.submatrix(j0, j0 + h, h, n - h);
        let (mut left, mut right) = c.split_at_col_mut(h);
        if transpose_r {
            // X Rᵀ = [X₁R₁₁ᵀ + X₂R₁₂ᵀ, X₂R₂₂ᵀ]: the right half first.
            let mut p = sylvester(s, si, r, (k, rj.1), true, right.rb_mut(), w);
            matmul(left.rb_mut(), Accum::Add, right.rb(), r12.transpose(), -1.0, par);
            p |= sylvester(s, si, r, (rj.0, k), true, left, w);
            p
        } else {
            // X R = [X₁R₁₁, X₁R₁₂ + X₂R₂₂]: the left half first.
            let mut p = sylvester(s, si, r, (rj.0, k), false, left.rb_mut(), w);
            matmul(right.rb_mut(), Accum::Add, left.rb(), r12, -1.0, par);
            p |= sylvester(s, si, r, (k, rj.1), false, right, w);
            p
        }
    }
}

/// `T Y + Y Tᵀ = C` (symmetric `C`) on the block range `ti` of `T`.
fn lyapunov(t: &Quasi<'_>, ti: (usize, usize), c: MatMut<'_, f64>, w: &mut Work) -> bool {
    let n = c.nrows();
    if n == 0 {
        return false;
    }
    if n <= BASE {
        return base(t, ti, t, ti, true, c, w);
    }
    let par = faer::get_global_parallelism();
    let k = split(&t.bnd, ti.0, ti.1);
    let i0 = t.bnd[ti.0];
    let h = t.bnd[k] - i0;
    let (top, bot) = c.split_at_row_mut(h);
    let (mut c11, mut c12) = top.split_at_col_mut(h);
    let (mut c21, mut c22) = bot.split_at_col_mut(h);
    let mut p = lyapunov(t, (k, ti.1), c22.rb_mut(), w);
    let t12 = t.t.submatrix(i0, i0 + h, h, n - h);
    matmul(c12.rb_mut(), Accum::Add, t12, c22.rb(), -1.0, par);
    p |= sylvester(t, (ti.0, k), t, (k, ti.1), true, c12.rb_mut(), w);
    // C₁₁ −= T₁₂Y₁₂ᵀ + Y₁₂T₁₂ᵀ = M + Mᵀ.
    let mut mm = Mat::<f64>::zeros(h, h);
    matmul(mm.as_mut(), Accum::Replace, t12, c12.rb().transpose(), 1.0, par);
    for j in 0..h {
        for i in 0..h {
            c11[(i, j)] -= mm[(i, j)] + mm[(j, i)];
        }
    }
    for j in 0..h {
        for i in 0..n - h {
            c21[(i, j)] = c12[(j, i)];
        }
    }
    p |= lyapunov(t, (ti.0, k), c11, w);
    p
}

/// Base case: copies the diagonal blocks `S_ii` (row-major), `R_jj` and the right-hand side
/// to contiguous buffers (for `Rᵀ`, reflected so that the right coefficient is the upper
/// quasi-triangular `J R_jjᵀ J` and the unknown `X J`), runs [`recurrence`], copies back.
fn base(
    s: &Quasi<'_>,
    si: (usize, usize),
    r: &Quasi<'_>,
    rj: (usize, usize),
    transpose_r: bool,
    mut c: MatMut<'_, f64>,
    w: &mut Work,
) -> bool {
    let (m, n) = (c.nrows(), c.ncols());
    let (i0, j0) = (s.bnd[si.0], r.bnd[rj.0]);
    // S_ii row-major (its rows contiguous, for the dot products of the recurrence).
    w.s.clear();
    for i in 0..m {
        let row = s.t.row(i0 + i).subcols(i0, m);
        w.s.extend(row.iter().copied());
    }
    w.sb.clear();
    w.sb.extend((si.0..si.1).map(|b| (s.bnd[b] - i0, s.bnd[b + 1] - s.bnd[b])));
    w.r.clear();
    w.rb.clear();
    w.c.clear();
    if transpose_r {
        // R'[i, j] = R[n−1−j, n−1−i] (column j of R' is row n−1−j of R reversed),
        // C'[:, j] = C[:, n−1−j].
        for j in 0..n {
            let row = r.t.row(j0 + n - 1 - j).subcols(j0, n);
            w.r.extend(row.iter().rev().copied());
        }
        w.rb.extend((rj.0..rj.1).rev().map(|b| (n - (r.bnd[b + 1] - j0), r.bnd[b + 1] - r.bnd[b])));
        for j in 0..n {
            w.c.extend(c.rb().col(n - 1 - j).iter().copied());
        }
    } else {
        for j in 0..n {
            let col = r.t.col(j0 + j).subrows(j0, n);
            w.r.extend(col.iter().copied());
        }
        w.rb.extend((rj.0..rj.1).map(|b| (r.bnd[b] - j0, r.bnd[b + 1] - r.bnd[b])));
        for j in 0..n {
            w.c.extend(c.rb().col(j).iter().copied());
        }
    }
    let p = recurrence(m, &w.s, &w.sb, n, &w.r, &w.rb, &mut w.c);
    for j in 0..n {
        let jc = if transpose_r { n - 1 - j } else { j };
        for (dst, &v) in c.rb_mut().col_mut(jc).iter_mut().zip(&w.c[m * j..m * (j + 1)]) {
            *dst = v;
        }
    }
    p
}

/// `y += a·x`.
#[inline]
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (yi, xi) in y.iter_mut().zip(x) {
        *yi += a * xi;
    }
}

/// The unblocked block recurrence for `S X + X R = C` on column-major buffers (`s`: `m×m`,
/// `r`: `n×n`, `c`: `m×n`, overwritten by `X`) with diagonal blocks `sb`, `rb`.
///
/// `s` is stored row-major (`s[m·i + j] = S[i, j]`), `r` and `c` column-major. Column
/// blocks `J` left to right: first `C[:, J] −= X[:, :j₀] R[:j₀, J]` (contiguous column
/// AXPYs), then row blocks `I` bottom to top, each solving
/// `S_II X_IJ + X_IJ R_JJ = C_IJ − Σ_{K>I} S_IK X_KJ` (contiguous dot products, summed in
/// the order of the unblocked reference recurrence).
fn recurrence(
    m: usize,
    s: &[f64],
    sb: &[(usize, usize)],
    n: usize,
    r: &[f64],
    rb: &[(usize, usize)],
    c: &mut [f64],
) -> bool {
    let mut perturbed = false;
    for &(j0, nj) in rb {
        let (done, rest) = c.split_at_mut(j0 * m);
        for q in 0..nj {
            let cj = &mut rest[q * m..(q + 1) * m];
            for k in 0..j0 {
                let rkj = r[k + n * (j0 + q)];
                if rkj != 0.0 {
                    axpy(cj, -rkj, &done[k * m..(k + 1) * m]);
                }
            }
        }
        for &(i0, mi) in sb.iter().rev() {
            // rhs = C_IJ − Σ_{K>I} S_IK X_KJ (dot products over contiguous rows of S).
            let mut rhs = [0.0; small::MAX];
            for q in 0..nj {
                let col = &c[m * (j0 + q)..m * (j0 + q + 1)];
                for p in 0..mi {
                    let srow = &s[m * (i0 + p)..m * (i0 + p + 1)];
                    let mut v = col[i0 + p];
                    for k in i0 + mi..m {
                        v -= srow[k] * col[k];
                    }
                    rhs[p + mi * q] = v;
                }
            }
            if mi == 1 && nj == 1 {
                let mut k = s[m * i0 + i0] + r[j0 + n * j0];
                let smin = (PIVOT_FACTOR * EPS * k.abs()).max(SAFE_MIN);
                if k.abs() < smin {
                    k = if k < 0.0 { -smin } else { smin };
                    perturbed = true;
                }
                rhs[0] /= k;
            } else if mi == 2 && nj == 2 {
                // Kronecker form of S_II Y + Y R_JJ, unknowns vec(Y) column-major:
                // row p + 2q, S part at columns pp + 2q, R part at columns p + 2qq.
                let (s00, s10) = (s[m * i0 + i0], s[m * (i0 + 1) + i0]);
                let (s01, s11) = (s[m * i0 + i0 + 1], s[m * (i0 + 1) + i0 + 1]);
                let (r00, r10) = (r[j0 + n * j0], r[j0 + 1 + n * j0]);
                let (r01, r11) = (r[j0 + n * (j0 + 1)], r[j0 + 1 + n * (j0 + 1)]);
                let mut k = [
                    [s00 + r00, s01, r10, 0.0],
                    [s10, s11 + r00, 0.0, r10],
                    [r01, 0.0, s00 + r11, s01],
                    [0.0, r01, s10, s11 + r11],
                ];
                let mut b = [rhs[0], rhs[1], rhs[2], rhs[3]];
                perturbed |= small::solve_fixed(&mut k, &mut b);
                rhs[..4].copy_from_slice(&b);
            } else {
                // One 2×2 block against a 1×1: (S_II + r·I) y = c or y (R_JJ + s·I) = c, i.e.
                // (R_JJᵀ + s·I) yᵀ = cᵀ.
                let mut k = if mi == 2 {
                    let rr = r[j0 + n * j0];
                    [
                        [s[m * i0 + i0] + rr, s[m * i0 + i0 + 1]],
                        [s[m * (i0 + 1) + i0], s[m * (i0 + 1) + i0 + 1] + rr],
                    ]
                } else {
                    let ss = s[m * i0 + i0];
                    [
                        [ss + r[j0 + n * j0], r[j0 + 1 + n * j0]],
                        [r[j0 + n * (j0 + 1)], ss + r[j0 + 1 + n * (j0 + 1)]],
                    ]
                };
                let mut b = [rhs[0], rhs[1]];
                perturbed |= small::solve_fixed(&mut k, &mut b);
                rhs[..2].copy_from_slice(&b);
            }
            for q in 0..nj {
                for p in 0..mi {
                    c[i0 + p + m * (j0 + q)] = rhs[p + mi * q];
                }
            }
        }
    }
    perturbed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sylvester_bartels_stewart::solve_quasi_sylvester_reference;
    use proptest::prelude::*;
    use rand::Rng;
    use testkit::strategies::{random_mat, rng};

    /// A random upper quasi-triangular matrix of order `n` with diagonal near `shift`,
    /// off-diagonal entries of size `1/√n` (moderately non-normal) and a 2×2 block (complex
    /// pair) starting at each index with probability `pair_prob`.
    fn quasi(g: &mut impl Rng, n: usize, pair_prob: f64, shift: f64) -> Mat<f64> {
        let mut t = random_mat(g, n, n) * (1.0 / (n as f64).sqrt());
        for j in 0..n {
            for i in j + 1..n {
                t[(i, j)] = 0.0;
            }
            t[(j, j)] += shift;
        }
        let mut i = 0;
        while i + 1 < n {
            if g.random::<f64>() < pair_prob {
                // [[a, b], [c, a]] with b·c < 0: a complex pair a ± i√(−bc).
                t[(i + 1, i)] = -0.5 - t[(i, i + 1)].abs();
                t[(i, i + 1)] = t[(i, i + 1)].abs() + 0.5;
                t[(i + 1, i + 1)] = t[(i, i)];
                i += 2;
            } else {
                i += 1;
            }
        }
        t
    }

    fn frob(m: MatRef<'_, f64>) -> f64 {
        m.norm_l2()
    }

    /// Solves with the recursive kernel and the reference recurrence; checks that they agree
    /// to rounding and that the residual is small.
    fn check_sylvester(seed: u64, m: usize, n: usize, transpose_r: bool, pair_prob: f64) {
        let mut g = rng(seed);
        let s = quasi(&mut g, m, pair_prob, 3.0);
        let r = quasi(&mut g, n, pair_prob, 2.0);
        let c = random_mat(&mut g, m, n);
        let mut x = c.clone();
        let p = solve_sylvester(s.as_ref(), r.as_ref(), transpose_r, x.as_mut());
        assert!(!p, "well-separated spectra flagged near-singular");
        // Reference: S X + X Rᵀ = C is S (XJ) + (XJ)(J Rᵀ J) = C J.
        let mut xr;
        if transpose_r {
            let rf = crate::check::flip_transpose(r.as_ref());
            xr = Mat::from_fn(m, n, |i, j| c[(i, n - 1 - j)]);
            solve_quasi_sylvester_reference(s.as_ref(), rf.as_ref(), &mut xr);
            xr = Mat::from_fn(m, n, |i, j| xr[(i, n - 1 - j)]);
        } else {
            xr = c.clone();
            solve_quasi_sylvester_reference(s.as_ref(), r.as_ref(), &mut xr);
        }
        let xn = frob(xr.as_ref());
        let diff = frob((&x - &xr).as_ref());
        assert!(diff <= 1e-12 * xn, "m={m} n={n} rt={transpose_r}: ‖ΔX‖ {diff:e}, ‖X‖ {xn:e}");
        let res =
            if transpose_r { &s * &x + &x * r.transpose() - &c } else { &s * &x + &x * &r - &c };
        let scale = (frob(s.as_ref()) + frob(r.as_ref())) * frob(x.as_ref()) + frob(c.as_ref());
        assert!(frob(res.as_ref()) <= 1e-14 * scale, "residual {:e}", frob(res.as_ref()) / scale);
    }

    fn check_lyapunov(seed: u64, n: usize, pair_prob: f64) {
        let mut g = rng(seed);
        let t = quasi(&mut g, n, pair_prob, -1.5);
        let b = random_mat(&mut g, n, n);
        let c = &b + b.transpose();
        let mut y = c.clone();
        assert!(!solve_lyapunov(t.as_ref(), y.as_mut()));
        let tf = crate::check::flip_transpose(t.as_ref());
        let mut w = Mat::from_fn(n, n, |i, j| c[(i, n - 1 - j)]);
        solve_quasi_sylvester_reference(t.as_ref(), tf.as_ref(), &mut w);
        let yr = Mat::from_fn(n, n, |i, j| w[(i, n - 1 - j)]);
        let yn = frob(yr.as_ref());
        let diff = frob((&y - &yr).as_ref());
        assert!(diff <= 1e-12 * yn, "n={n}: ‖ΔY‖ {diff:e}, ‖Y‖ {yn:e}");
        let asym = frob((&y - y.transpose()).as_ref());
        assert!(asym <= 1e-13 * yn, "asymmetry {asym:e}");
        let res = &t * &y + &y * t.transpose() - &c;
        let scale = 2.0 * frob(t.as_ref()) * yn + frob(c.as_ref());
        assert!(frob(res.as_ref()) <= 1e-14 * scale, "residual {:e}", frob(res.as_ref()) / scale);
    }

    #[test]
    fn split_respects_block_boundaries() {
        // Blocks 0..2, 2..3, 3..5, 5..6: the middle 3 is a boundary; for 0..5 the middle 2.5
        // rounds to 2; a split never lands inside a block because only boundaries are chosen.
        let bnd = [0, 2, 3, 5, 6];
        assert_eq!(split(&bnd, 0, 4), 2);
        assert_eq!(bnd[split(&bnd, 0, 3)], 2);
        assert_eq!(split(&bnd, 2, 4), 3);
        let bnd = [0, 2, 4];
        assert_eq!(split(&bnd, 0, 2), 1);
    }

    #[test]
    fn kernels_match_reference_across_the_base_size() {
        for (k, &(m, n)) in
            [(1, 1), (2, 2), (BASE, BASE), (BASE + 1, 3), (3, BASE + 2), (57, 40), (40, 90)]
                .iter()
                .enumerate()
        {
            for rt in [false, true] {
                check_sylvester(k as u64, m, n, rt, 0.4);
            }
        }
        for (k, n) in [1, 2, 3, BASE, BASE + 1, 2 * BASE + 1, 97].into_iter().enumerate() {
            check_lyapunov(100 + k as u64, n, 0.4);
        }
    }

    #[test]
    fn near_singular_block_is_flagged_through_the_recursion() {
        // S and −R share the eigenvalue 0 in a 1×1 block deep inside the recursion.
        let n = 3 * BASE;
        let mut g = rng(9);
        let s = quasi(&mut g, n, 0.3, 2.0);
        let mut r = quasi(&mut g, n, 0.0, 2.0);
        let i = n / 2;
        let mut s2 = s.clone();
        if s2[(i + 1, i)] != 0.0 || (i > 0 && s2[(i, i - 1)] != 0.0) {
            s2[(i + 1, i)] = 0.0;
            if i > 0 {
                s2[(i, i - 1)] = 0.0;
            }
            s2[(i + 1, i + 1)] = 2.0;
        }
        s2[(i, i)] = 1.0;
        r[(n - 1, n - 1)] = -1.0;
        let mut c = random_mat(&mut g, n, n);
        assert!(solve_sylvester(s2.as_ref(), r.as_ref(), false, c.as_mut()));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        #[test]
        fn sylvester_kernel_matches_reference(
            seed in any::<u64>(), m in 1usize..=150, n in 1usize..=150,
            rt in any::<bool>(), pair_prob in 0.0f64..0.5,
        ) {
            check_sylvester(seed, m, n, rt, pair_prob);
        }

        #[test]
        fn lyapunov_kernel_matches_reference(
            seed in any::<u64>(), n in 1usize..=150, pair_prob in 0.0f64..0.5,
        ) {
            check_lyapunov(seed, n, pair_prob);
        }
    }
}
