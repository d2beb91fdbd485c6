//! Reordering of a real Schur form by swapping adjacent diagonal blocks,
//! $$\tilde Q^\top \begin{pmatrix} T_{11} & T_{12} \\ 0 & T_{22} \end{pmatrix} \tilde Q
//!   = \begin{pmatrix} \tilde T_{22} & \tilde T_{12} \\ 0 & \tilde T_{11} \end{pmatrix},
//!   \qquad \Lambda(\tilde T_{ii}) = \Lambda(T_{ii}).$$
//!
//! Method: direct swapping of Z. Bai & J. W. Demmel, "On swapping diagonal blocks in real
//! Schur form", *Linear Algebra Appl.* 186 (1993) 73–95 (LAPACK `dlaexc`). The Sylvester
//! equation `T₁₁X − XT₂₂ = T₁₂` (at most 4 unknowns) is solved by Gaussian elimination with
//! complete pivoting and pivots bounded away from zero; the QR factorisation
//! `[−X; I] = Q̃·[R; 0]` gives the orthogonal `Q̃`. The swap is accepted only if both the weak
//! test (new subdiagonal block small) and the strong test (the swapped block, with that
//! block dropped, reproduces the original one) pass with tolerance
//! [`crate::tol::SCHUR_SWAP_THRESHOLD`]; new 2×2 blocks are re-standardised. Two 1×1 blocks
//! are swapped by one Givens rotation, which is always stable.
//!
//! Reordering a whole Schur form moves each selected block upward by successive swaps, as
//! LAPACK `dtrexc`/`dtrsen` (Bai & Demmel 1993, §5); for large forms the swaps are grouped
//! in diagonal windows with matrix–matrix updates of the rest (Kressner 2006, see
//! [`reorder_real_schur`]).
//!
//! Implementation notes (dkit issue #3): the small-block kernels (Sylvester solve, QR of
//! `[−X; I]`, stability tests) are monomorphised on the block sizes `(n₁, n₂)` so that their
//! loops unroll; the `m×m` transformations (`m = n₁ + n₂ ≤ 4`) are applied to the columns of
//! the column-major `T` and `Z` as zipped contiguous slices (vectorised, no bounds checks)
//! and to the rows as short contiguous column pieces. Inside a window of the blocked
//! reordering the accumulated transformation starts as the identity, and only the rows of
//! its columns that can be nonzero are updated (a per-column row extent is tracked). The
//! floating-point operations on every nonzero entry are those of the plain kernels, in the
//! same order (only the sign of some exact zeros may differ), so the results and the swap
//! acceptance decisions are unchanged.

use super::francis::householder;
use super::standardize::standardize_2x2;
use super::{RealSchur, block_size_at, blocks_of};
use crate::LinalgError;
use crate::tol;
use faer::traits::pulp::Arch;
use faer::{Mat, c64};

/// Swaps the diagonal block of the real Schur form `t` starting at row `j` with the block
/// that follows it, by an orthogonal similarity that is also applied to the Schur vectors
/// (`z ← z·Q̃`, so `Z T Zᵀ` is unchanged).
///
/// # Arguments
/// * `t` — `n×n` quasi-upper-triangular with 1×1 and standard 2×2 blocks (as returned by
///   [`super::real_schur`]); overwritten by the swapped form.
/// * `z` — `m×n` (usually the `n×n` Schur vectors); its columns `j..j+n₁+n₂` are updated.
/// * `j` — first row of the upper of the two blocks.
///
/// # Tolerances
/// [`crate::tol::SCHUR_SWAP_THRESHOLD`] (stability test), [`crate::tol::SCHUR_SYLVESTER_PIVOT`].
///
/// # Errors
/// * [`LinalgError::NotSquare`] if `t` is not square, [`LinalgError::DimensionMismatch`] if
///   `z` has not `n` columns, or `j` is not the first row of a block followed by another.
/// * [`LinalgError::SwapRejected`] if the eigenvalues of the two blocks are so close that the
///   swap would perturb `t` by more than the tolerance; `t` and `z` are then unchanged.
///
/// # Method
/// Bai & Demmel (1993) direct swapping; see the module documentation.
///
/// # Numerical aspects
/// Backward stable when accepted: the computed form is the exact swap of `t + E` with
/// `‖E‖ ≤ 10ε‖D‖` for the swapped block `D`.
#[doc(alias = "trexc")]
pub fn swap_adjacent_blocks(
    t: &mut Mat<f64>,
    z: &mut Mat<f64>,
    j: usize,
) -> Result<(), LinalgError> {
    swap_blocks_tracked(t, z, j, None)
}

/// Row extents of the columns of a transformation accumulated from the identity: column `c`
/// can be nonzero only in rows `lo[c]..hi[c]` (exactly zero elsewhere), so a transformation
/// of columns `j..j+m` need only touch the union of their extents.
struct ZExtent {
    lo: Vec<usize>,
    hi: Vec<usize>,
}

impl ZExtent {
    /// The extents of the `n×n` identity.
    fn identity(n: usize) -> Self {
        Self { lo: (0..n).collect(), hi: (1..=n).collect() }
    }

    /// Merges the extents of columns `j..j+m` (which are about to be combined) and returns
    /// the merged row range.
    fn merge(&mut self, j: usize, m: usize) -> (usize, usize) {
        let lo = self.lo[j..j + m].iter().copied().min().unwrap_or(0);
        let hi = self.hi[j..j + m].iter().copied().max().unwrap_or(0);
        self.lo[j..j + m].fill(lo);
        self.hi[j..j + m].fill(hi);
        (lo, hi)
    }
}

/// The rows of `z` that a transformation of its columns `j..j+m` must update: all of them,
/// or the merged extent when `z` is tracked.
fn z_rows(z: &Mat<f64>, ext: &mut Option<&mut ZExtent>, j: usize, m: usize) -> (usize, usize) {
    match ext {
        Some(e) if e.lo.len() == z.ncols() && z.nrows() == z.ncols() => e.merge(j, m),
        _ => (0, z.nrows()),
    }
}

/// [`swap_adjacent_blocks`], with the rows of `z` restricted by `ext` (see [`ZExtent`]).
fn swap_blocks_tracked(
    t: &mut Mat<f64>,
    z: &mut Mat<f64>,
    j: usize,
    mut ext: Option<&mut ZExtent>,
) -> Result<(), LinalgError> {
    let n = t.nrows();
    if t.ncols() != n {
        return Err(LinalgError::NotSquare { what: "T", rows: n, cols: t.ncols() });
    }
    if z.ncols() != n {
        return Err(LinalgError::DimensionMismatch {
            what: "swap_adjacent_blocks",
            detail: format!("Z is {}×{} but T is {n}×{n}", z.nrows(), z.ncols()),
        });
    }
    if j >= n || (j > 0 && t[(j, j - 1)] != 0.0) {
        return Err(LinalgError::DimensionMismatch {
            what: "swap_adjacent_blocks",
            detail: format!("row {j} is not the first row of a diagonal block of the {n}×{n} T"),
        });
    }
    let n1 = block_size_at(t, j);
    if j + n1 >= n {
        return Err(LinalgError::DimensionMismatch {
            what: "swap_adjacent_blocks",
            detail: format!("the block at row {j} of the {n}×{n} T is the last one"),
        });
    }
    let n2 = block_size_at(t, j + n1);
    let m = n1 + n2;
    if m == 2 {
        let rows = z_rows(z, &mut ext, j, 2);
        swap_1x1(t, z, j, rows);
        return Ok(());
    }
    let q = match (n1, n2) {
        (1, _) => swap_transform::<1, 2>(t, j)?,
        (_, 1) => swap_transform::<2, 1>(t, j)?,
        _ => swap_transform::<2, 2>(t, j)?,
    };
    let zrows = z_rows(z, &mut ext, j, m);
    if m == 3 {
        apply_left_t::<3>(t, &q, j);
        apply_right3(t, &q, j, (0, j + 3));
        apply_right3(z, &q, j, zrows);
    } else {
        apply_left_t::<4>(t, &q, j);
        apply_right4(t, &q, j, (0, j + 4));
        apply_right4(z, &q, j, zrows);
    }
    for r in j + n2..j + m {
        for c in j..j + n2 {
            t[(r, c)] = 0.0;
        }
    }
    if n2 == 2 {
        standardize_block(t, z, j, zrows);
    }
    if n1 == 2 {
        standardize_block(t, z, j + n2, zrows);
    }
    Ok(())
}

/// Swaps two 1×1 blocks `t(j,j)`, `t(j+1,j+1)` with the rotation that maps the eigenvector
/// `(t₁₂, t₂₂ − t₁₁)` of `t₂₂` onto `e₁`; `zrows` are the rows of `z` to update.
fn swap_1x1(t: &mut Mat<f64>, z: &mut Mat<f64>, j: usize, zrows: (usize, usize)) {
    let (t11, t12, t22) = (t[(j, j)], t[(j, j + 1)], t[(j + 1, j + 1)]);
    let (f, g) = (t12, t22 - t11);
    let r = f.hypot(g);
    if r == 0.0 {
        return;
    }
    let (cs, sn) = (f / r, g / r);
    rotate_rows(t, j, j, cs, sn);
    rotate_cols(t, (0, j + 2), j, cs, sn);
    rotate_cols(z, zrows, j, cs, sn);
    t[(j, j)] = t22;
    t[(j + 1, j + 1)] = t11;
    t[(j + 1, j)] = 0.0;
}

/// Puts the 2×2 diagonal block at `l` of the quasi-triangular `t` into standard form and
/// applies the rotation to the rest of `t` and to the rows `zrows` of `z` (the operations of
/// `francis::standardize_block`, on slices).
fn standardize_block(t: &mut Mat<f64>, z: &mut Mat<f64>, l: usize, zrows: (usize, usize)) {
    let s = standardize_2x2(t[(l, l)], t[(l, l + 1)], t[(l + 1, l)], t[(l + 1, l + 1)]);
    t[(l, l)] = s.block[0][0];
    t[(l, l + 1)] = s.block[0][1];
    t[(l + 1, l)] = s.block[1][0];
    t[(l + 1, l + 1)] = s.block[1][1];
    let (cs, sn) = (s.cs, s.sn);
    if sn == 0.0 && cs == 1.0 {
        return;
    }
    rotate_rows(t, l, l + 2, cs, sn);
    rotate_cols(t, (0, l), l, cs, sn);
    rotate_cols(z, zrows, l, cs, sn);
}

/// `x[(k, k+1), c0..n] ← [[cs, sn], [−sn, cs]]·x[(k, k+1), c0..n]`, column piece by column
/// piece.
fn rotate_rows(x: &mut Mat<f64>, k: usize, c0: usize, cs: f64, sn: f64) {
    let (nr, nc) = (x.nrows(), x.ncols());
    if k + 2 > nr || c0 >= nc {
        return;
    }
    for mut col in x.as_mut().submatrix_mut(k, c0, 2, nc - c0).col_iter_mut() {
        if let Some(c) = col.as_mut().try_as_col_major_mut()
            && let [a, b] = c.as_slice_mut()
        {
            let (u, v) = (*a, *b);
            *a = cs * u + sn * v;
            *b = cs * v - sn * u;
        } else {
            let (u, v) = (col[0], col[1]);
            col[0] = cs * u + sn * v;
            col[1] = cs * v - sn * u;
        }
    }
}

/// `x[r0..r1, (k, k+1)] ← x[r0..r1, (k, k+1)]·[[cs, −sn], [sn, cs]]` on zipped column
/// slices.
fn rotate_cols(x: &mut Mat<f64>, (r0, r1): (usize, usize), k: usize, cs: f64, sn: f64) {
    if r1 <= r0 {
        return;
    }
    if let Some([x0, x1]) = col_slices::<2>(x, r0, r1, k) {
        // `dispatch` compiles the loop for the widest SIMD level of the CPU; no fused
        // multiply-adds are formed, so the rounding is that of the scalar loop.
        Arch::new().dispatch(
            #[inline(always)]
            || {
                for (a, b) in x0.iter_mut().zip(x1.iter_mut()) {
                    let (u, v) = (*a, *b);
                    *a = cs * u + sn * v;
                    *b = cs * v - sn * u;
                }
            },
        );
    } else {
        for i in r0..r1 {
            let (a, b) = (x[(i, k)], x[(i, k + 1)]);
            x[(i, k)] = cs * a + sn * b;
            x[(i, k + 1)] = cs * b - sn * a;
        }
    }
}

/// The rows `r0..r1` of the columns `j..j+M` of `x` as mutable slices, or `None` if a column
/// is not contiguous (never for an owned `Mat`) or the range is out of bounds.
fn col_slices<const M: usize>(
    x: &mut Mat<f64>,
    r0: usize,
    r1: usize,
    j: usize,
) -> Option<[&mut [f64]; M]> {
    if r1 < r0 || r1 > x.nrows() || j + M > x.ncols() {
        return None;
    }
    let mut cols = x
        .as_mut()
        .submatrix_mut(r0, j, r1 - r0, M)
        .col_iter_mut()
        .map(|c| c.try_as_col_major_mut().map(|c| c.as_slice_mut()));
    let out: [Option<&mut [f64]>; M] = std::array::from_fn(|_| cols.next().flatten());
    if out.iter().any(Option::is_none) {
        return None;
    }
    Some(out.map(Option::unwrap_or_default))
}

/// Row-major small dense matrix of size at most 4×4.
type Small = [[f64; 4]; 4];

/// Computes the orthogonal `Q̃` (m×m, m = n₁+n₂ with `n₁ = N1`, `n₂ = N2`) of a Bai–Demmel
/// swap and runs the stability tests on the block `D = t[j..j+m, j..j+m]`.
fn swap_transform<const N1: usize, const N2: usize>(
    t: &Mat<f64>,
    j: usize,
) -> Result<Small, LinalgError> {
    let (n1, n2, m) = (N1, N2, N1 + N2);
    let mut d: Small = [[0.0; 4]; 4];
    let mut dnorm = 0.0f64;
    for r in 0..m {
        for c in 0..m {
            d[r][c] = t[(j + r, j + c)];
            dnorm = dnorm.max(d[r][c].abs());
        }
    }
    let smlnum = tol::schur_underflow_floor(t.nrows());
    // Work on D/‖D‖_max: Q̃ does not depend on the scaling, and the Sylvester solution can
    // then not overflow (it is bounded by 1/smlnum).
    if dnorm > 0.0 {
        for row in d.iter_mut().take(m) {
            for v in row.iter_mut().take(m) {
                *v /= dnorm;
            }
        }
    }
    let thresh = if dnorm > 0.0 {
        tol::SCHUR_SWAP_THRESHOLD.max(smlnum / dnorm)
    } else {
        tol::SCHUR_SWAP_THRESHOLD
    };

    let x = solve_small_sylvester::<N1, N2>(&d, smlnum);

    // QR of M = [−X; I] (m×n₂) by Householder reflectors; Q̃ = H₀·H₁.
    let mut mm = [[0.0f64; 2]; 4];
    for r in 0..n1 {
        for c in 0..n2 {
            mm[r][c] = -x[r][c];
        }
    }
    for c in 0..n2 {
        mm[n1 + c][c] = 1.0;
    }
    let mut refl: [(f64, [f64; 4]); 2] = [(0.0, [0.0; 4]); 2];
    for c in 0..n2 {
        let mut v = [0.0f64; 4];
        for r in c..m {
            v[r - c] = mm[r][c];
        }
        let tau = householder(&mut v[..m - c]);
        let mut u = [0.0f64; 4];
        u[c] = 1.0;
        u[c + 1..m].copy_from_slice(&v[1..m - c]);
        // Apply H_c to the remaining columns of M.
        for cc in c + 1..n2 {
            let s: f64 = (c..m).map(|r| u[r] * mm[r][cc]).sum::<f64>() * tau;
            for r in c..m {
                mm[r][cc] -= s * u[r];
            }
        }
        refl[c] = (tau, u);
    }
    let mut q: Small = [[0.0; 4]; 4];
    for (r, row) in q.iter_mut().enumerate().take(m) {
        row[r] = 1.0;
    }
    // Q̃ = H₀ H₁ … : apply the reflectors to I from the left in reverse order.
    for c in (0..n2).rev() {
        let (tau, u) = refl[c];
        for col in 0..m {
            let s: f64 = (0..m).map(|r| u[r] * q[r][col]).sum::<f64>() * tau;
            for r in 0..m {
                q[r][col] -= s * u[r];
            }
        }
    }

    // D' = Q̃ᵀ D Q̃.
    let dq = mul::<false, false>(&d, &q, m);
    let dp = mul::<true, false>(&q, &dq, m);
    // Weak test: the new subdiagonal block D'[n₂.., ..n₂] must be negligible.
    let mut weak = 0.0f64;
    for row in dp.iter().take(m).skip(n2) {
        for v in row.iter().take(n2) {
            weak = nan_max(weak, v.abs());
        }
    }
    if weak.is_nan() || weak > thresh {
        return Err(LinalgError::SwapRejected { index: j });
    }
    // Strong test: Q̃·D''·Q̃ᵀ must reproduce D, with D'' = D' without that block.
    let mut dpp = dp;
    for row in dpp.iter_mut().take(m).skip(n2) {
        for v in row.iter_mut().take(n2) {
            *v = 0.0;
        }
    }
    let back = mul::<false, true>(&mul::<false, false>(&q, &dpp, m), &q, m);
    let mut strong = 0.0f64;
    for r in 0..m {
        for c in 0..m {
            strong = nan_max(strong, (back[r][c] - d[r][c]).abs());
        }
    }
    if strong.is_nan() || strong > thresh {
        return Err(LinalgError::SwapRejected { index: j });
    }
    Ok(q)
}

/// `max` that propagates NaN (so that a NaN in the tests rejects the swap).
fn nan_max(acc: f64, x: f64) -> f64 {
    if acc.is_nan() || x.is_nan() { f64::NAN } else { acc.max(x) }
}

/// `op(a)·op(b)` for the leading m×m parts (`op` = transpose when the flag is set).
#[inline(always)]
fn mul<const TA: bool, const TB: bool>(a: &Small, b: &Small, m: usize) -> Small {
    let mut c: Small = [[0.0; 4]; 4];
    for i in 0..m {
        for j in 0..m {
            let mut s = 0.0;
            for k in 0..m {
                let x = if TA { a[k][i] } else { a[i][k] };
                let y = if TB { b[j][k] } else { b[k][j] };
                s += x * y;
            }
            c[i][j] = s;
        }
    }
    c
}

/// Solves `T₁₁X − XT₂₂ = T₁₂` for the n₁×n₂ `X` (`n₁ = N1`, `n₂ = N2`), with
/// `T₁₁ = d[..n₁, ..n₁]`, `T₂₂ = d[n₁.., n₁..]` and `T₁₂ = d[..n₁, n₁..]`, through the
/// Kronecker system `(I ⊗ T₁₁ − T₂₂ᵀ ⊗ I)·vec X = vec T₁₂` by Gaussian elimination with
/// complete pivoting, pivots raised to at least `smin` (LAPACK `dlasy2`'s approach).
fn solve_small_sylvester<const N1: usize, const N2: usize>(
    d: &Small,
    smlnum: f64,
) -> [[f64; 2]; 2] {
    let (n1, n2) = (N1, N2);
    let k = n1 * n2;
    let mut tmax = 0.0f64;
    for r in 0..n1 + n2 {
        for c in 0..n1 + n2 {
            if (r < n1) == (c < n1) {
                tmax = tmax.max(d[r][c].abs());
            }
        }
    }
    let smin = (tol::SCHUR_SYLVESTER_PIVOT * tmax).max(smlnum);
    // Unknown index of X[p][q] is p + n1*q.
    let mut a: Small = [[0.0; 4]; 4];
    let mut b = [0.0f64; 4];
    for q in 0..n2 {
        for p in 0..n1 {
            let row = p + n1 * q;
            b[row] = d[p][n1 + q];
            for r in 0..n1 {
                a[row][r + n1 * q] += d[p][r];
            }
            for r in 0..n2 {
                a[row][p + n1 * r] -= d[n1 + r][n1 + q];
            }
        }
    }
    // Complete pivoting.
    let mut colperm = [0usize, 1, 2, 3];
    for s in 0..k {
        let (mut pr, mut pc, mut best) = (s, s, -1.0f64);
        for r in s..k {
            for c in s..k {
                if a[r][c].abs() > best {
                    best = a[r][c].abs();
                    pr = r;
                    pc = c;
                }
            }
        }
        a.swap(s, pr);
        b.swap(s, pr);
        for row in a.iter_mut() {
            row.swap(s, pc);
        }
        colperm.swap(s, pc);
        if a[s][s].abs() < smin {
            a[s][s] = smin;
        }
        for r in s + 1..k {
            let f = a[r][s] / a[s][s];
            if f != 0.0 {
                for c in s..k {
                    a[r][c] -= f * a[s][c];
                }
                b[r] -= f * b[s];
            }
        }
    }
    let mut y = [0.0f64; 4];
    for s in (0..k).rev() {
        let mut acc = b[s];
        for c in s + 1..k {
            acc -= a[s][c] * y[c];
        }
        y[s] = acc / a[s][s];
    }
    let mut x = [[0.0f64; 2]; 2];
    for s in 0..k {
        let idx = colperm[s];
        x[idx % n1][idx / n1] = y[s];
    }
    x
}

/// `t[j..j+M, j..n] ← Q̃ᵀ·t[j..j+M, j..n]`, on the contiguous column pieces.
fn apply_left_t<const M: usize>(t: &mut Mat<f64>, q: &Small, j: usize) {
    let (nr, nc) = (t.nrows(), t.ncols());
    if j + M > nr || j >= nc {
        return;
    }
    for mut col in t.as_mut().submatrix_mut(j, j, M, nc - j).col_iter_mut() {
        let mut piece = [0.0f64; M];
        for (r, p) in piece.iter_mut().enumerate() {
            *p = col[r];
        }
        let new: [f64; M] = std::array::from_fn(|r| {
            let mut s = q[0][r] * piece[0];
            for k in 1..M {
                s += q[k][r] * piece[k];
            }
            s
        });
        match col.as_mut().try_as_col_major_mut() {
            Some(c) => c.as_slice_mut().copy_from_slice(&new),
            None => {
                for (r, v) in new.iter().enumerate() {
                    col[r] = *v;
                }
            }
        }
    }
}

/// `x[r0..r1, j..j+3] ← x[r0..r1, j..j+3]·Q̃` on zipped column slices (vectorised across
/// rows; each entry is the scalar product `Σₖ xₖ·q[k][c]` summed in order `k = 0, 1, 2`).
fn apply_right3(x: &mut Mat<f64>, q: &Small, j: usize, (r0, r1): (usize, usize)) {
    if r1 <= r0 {
        return;
    }
    let Some([x0, x1, x2]) = col_slices::<3>(x, r0, r1, j) else {
        apply_right_indexed::<3>(x, q, j, (r0, r1));
        return;
    };
    let q = *q;
    Arch::new().dispatch(
        #[inline(always)]
        || {
            for ((a, b), c) in x0.iter_mut().zip(x1.iter_mut()).zip(x2.iter_mut()) {
                let (u, v, w) = (*a, *b, *c);
                *a = u * q[0][0] + v * q[1][0] + w * q[2][0];
                *b = u * q[0][1] + v * q[1][1] + w * q[2][1];
                *c = u * q[0][2] + v * q[1][2] + w * q[2][2];
            }
        },
    );
}

/// `x[r0..r1, j..j+4] ← x[r0..r1, j..j+4]·Q̃`, as [`apply_right3`].
fn apply_right4(x: &mut Mat<f64>, q: &Small, j: usize, (r0, r1): (usize, usize)) {
    if r1 <= r0 {
        return;
    }
    let Some([x0, x1, x2, x3]) = col_slices::<4>(x, r0, r1, j) else {
        apply_right_indexed::<4>(x, q, j, (r0, r1));
        return;
    };
    let q = *q;
    Arch::new().dispatch(
        #[inline(always)]
        || {
            for (((a, b), c), d) in
                x0.iter_mut().zip(x1.iter_mut()).zip(x2.iter_mut()).zip(x3.iter_mut())
            {
                let (u, v, w, y) = (*a, *b, *c, *d);
                *a = u * q[0][0] + v * q[1][0] + w * q[2][0] + y * q[3][0];
                *b = u * q[0][1] + v * q[1][1] + w * q[2][1] + y * q[3][1];
                *c = u * q[0][2] + v * q[1][2] + w * q[2][2] + y * q[3][2];
                *d = u * q[0][3] + v * q[1][3] + w * q[2][3] + y * q[3][3];
            }
        },
    );
}

/// `x[r0..r1, j..j+M] ← x[r0..r1, j..j+M]·Q̃` with indexed access: the fallback of
/// [`apply_right3`]/[`apply_right4`] for non-contiguous columns (never taken for an owned
/// `Mat`) and their cross-check in the tests.
fn apply_right_indexed<const M: usize>(
    x: &mut Mat<f64>,
    q: &Small,
    j: usize,
    (r0, r1): (usize, usize),
) {
    for i in r0..r1.min(x.nrows()) {
        let row: [f64; M] = std::array::from_fn(|c| x[(i, j + c)]);
        for c in 0..M {
            let mut s = row[0] * q[0][c];
            for k in 1..M {
                s += row[k] * q[k][c];
            }
            x[(i, j + c)] = s;
        }
    }
}
/// Reorders the real Schur form `s` so that the eigenvalues chosen by `select` lead:
/// afterwards `T[..m, ..m]` holds exactly the selected eigenvalues and the first `m` columns
/// of `Z` span the corresponding invariant subspace of `A = Z T Zᵀ`.
///
/// A complex pair is selected if `select` accepts either member. `select` is evaluated once
/// per block, on the eigenvalues before reordering, so eigenvalues on a selection boundary
/// do not flip while they are moved.
///
/// # Arguments
/// * `s` — a real Schur form (standard 2×2 blocks), updated in place.
/// * `select` — predicate on eigenvalues.
///
/// # Errors
/// * [`LinalgError::NotSquare`] / [`LinalgError::DimensionMismatch`] if `t` is not square or
///   `z` has not as many columns as `t`.
/// * [`LinalgError::SwapRejected`] if a swap is rejected (eigenvalues too close to separate
///   stably, LAPACK `dtrsen` INFO = 1). `s` is then a valid Schur form (`A = Z T Zᵀ` still
///   holds) that is only partially reordered.
///
/// # Method
/// LAPACK `dtrsen`/`dtrexc` ordering by successive [`swap_adjacent_blocks`] (Bai & Demmel
/// 1993). From order 200 on, the same swaps run in diagonal windows of order ≤ 64 and the
/// accumulated window transformations update the rest of `T` and `Z` by matrix–matrix
/// products (D. Kressner, "Block algorithms for reordering standard and generalized Schur
/// forms", *ACM TOMS* 32(4), 2006). Should a selected 2×2 block split into two real eigenvalues during the swaps
/// (possible only for an almost-real pair), both halves stay selected and are moved.
///
/// # Returns
/// `m`, the dimension of the selected invariant subspace (LAPACK `dtrsen`'s `M`).
#[doc(alias = "trsen")]
pub fn reorder_real_schur(
    s: &mut RealSchur,
    select: impl Fn(c64) -> bool,
) -> Result<usize, LinalgError> {
    let n = s.t.nrows();
    if s.t.ncols() != n {
        return Err(LinalgError::NotSquare { what: "T", rows: n, cols: s.t.ncols() });
    }
    if s.z.ncols() != n {
        return Err(LinalgError::DimensionMismatch {
            what: "reorder_real_schur",
            detail: format!("Z is {}×{} but T is {n}×{n}", s.z.nrows(), s.z.ncols()),
        });
    }
    if n >= REORDER_BLOCKED_MIN {
        reorder_windowed(s, &select)
    } else {
        reorder_unblocked(s, &select)
    }
}

/// Orders of at least this use the windowed reordering [`reorder_windowed`] (below it the
/// matrix–matrix products do not pay off).
const REORDER_BLOCKED_MIN: usize = 200;

/// Window order of [`reorder_windowed`]; a group of at most half of it in selected rows is
/// moved per window. The products cost the same for any window (fewer, larger windows), the
/// in-window swaps grow with it, so it is small while the products stay efficient.
const REORDER_WINDOW: usize = 64;

/// Windowed reordering (Kressner, "Block algorithms for reordering standard and generalized
/// Schur forms", *ACM TOMS* 32(4):521–532, 2006): the selected blocks are moved up in groups
/// of at most `REORDER_WINDOW/2` rows; each move takes place in a diagonal window of order
/// ≤ `REORDER_WINDOW` whose swaps act on the window only and are accumulated into an
/// orthogonal `U`, and the rest of `T` and `Z` is updated by three matrix–matrix products
/// with `U`. The swaps are exactly those of [`reorder_unblocked`] (same order, same tests),
/// applied to shorter rows.
fn reorder_windowed(s: &mut RealSchur, select: &dyn Fn(c64) -> bool) -> Result<usize, LinalgError> {
    let n = s.t.nrows();
    let selected = |t: &Mat<f64>, start: usize, size: usize| {
        let lam = super::block_eigenvalues(t, start, size)[0];
        select(lam) || select(lam.conj())
    };
    let half = REORDER_WINDOW / 2;
    let mut ks = 0usize;
    loop {
        // The next group: from the first selected block at or after ks, blocks while the
        // window stays within REORDER_WINDOW rows and the selected rows within half of it.
        let mut first = None;
        let mut last_end = 0;
        let mut sel_rows = 0;
        let mut j = ks;
        while j < n {
            let size = block_size_at(&s.t, j);
            let sel = selected(&s.t, j, size);
            match first {
                None if sel => {
                    first = Some(j);
                    sel_rows = size;
                    last_end = j + size;
                }
                None => {}
                Some(f) => {
                    if j + size - f > REORDER_WINDOW || (sel && sel_rows + size > half) {
                        break;
                    }
                    if sel {
                        sel_rows += size;
                    }
                    last_end = j + size;
                }
            }
            j += size;
        }
        let Some(first) = first else { break };
        let mut m = reorder_in_window(s, first, last_end, select)?;
        let mut g0 = first;
        while g0 > ks && m > 0 {
            let mut w0 = g0.saturating_sub(REORDER_WINDOW - m).max(ks);
            if w0 > ks && s.t[(w0, w0 - 1)] != 0.0 {
                // Start the window at a block boundary.
                w0 -= 1;
            }
            m = reorder_in_window(s, w0, g0 + m, select)?;
            g0 = w0;
        }
        if m == 0 {
            // A selected eigenvalue changed sides by rounding during its move: stop here.
            break;
        }
        ks = g0 + m;
    }
    Ok(ks)
}

/// [`reorder_unblocked`] on the diagonal window `w0..w1` of `s.t` (block boundaries), with
/// the window's transformation applied to the rest of `T` and to `Z` by matrix–matrix
/// products (also when a swap is rejected, so that `A = Z T Zᵀ` keeps holding). Returns the
/// number of selected rows now leading the window.
fn reorder_in_window(
    s: &mut RealSchur,
    w0: usize,
    w1: usize,
    select: &dyn Fn(c64) -> bool,
) -> Result<usize, LinalgError> {
    let len = w1 - w0;
    let mut local = RealSchur {
        t: s.t.as_ref().submatrix(w0, w0, len, len).to_owned(),
        z: Mat::<f64>::identity(len, len),
    };
    // The window's transformation starts as the identity: update only its nonzero rows.
    let mut ext = ZExtent::identity(len);
    let r = reorder_swaps(&mut local, select, Some(&mut ext));
    s.t.as_mut().submatrix_mut(w0, w0, len, len).copy_from(&local.t);
    super::multishift::apply_window_transform(&mut s.t, &mut s.z, w0, w1, local.z.as_ref());
    r
}

/// [`reorder_real_schur`] by successive swaps applied to the whole of `T` and `Z`.
fn reorder_unblocked(
    s: &mut RealSchur,
    select: &dyn Fn(c64) -> bool,
) -> Result<usize, LinalgError> {
    reorder_swaps(s, select, None)
}

/// [`reorder_unblocked`], with the rows of `Z` that the swaps update restricted by `ext`
/// (see [`ZExtent`]) when `Z` is a transformation accumulated from the identity.
fn reorder_swaps(
    s: &mut RealSchur,
    select: &dyn Fn(c64) -> bool,
    mut ext: Option<&mut ZExtent>,
) -> Result<usize, LinalgError> {
    // (size, selected) per block, in diagonal order.
    let mut list: Vec<(usize, bool)> = blocks_of(&s.t)
        .into_iter()
        .map(|(start, size)| {
            let lam = super::block_eigenvalues(&s.t, start, size)[0];
            (size, select(lam) || select(lam.conj()))
        })
        .collect();
    let mut done = 0usize; // list entries already in the leading selected part
    let mut lead = 0usize; // their total size
    while let Some(i) = (done..list.len()).find(|&i| list[i].1) {
        let mut p = i;
        let mut here: usize = lead + list[done..i].iter().map(|e| e.0).sum::<usize>();
        while p > done {
            let prev = here - list[p - 1].0;
            let (moving, other) = (list[p].0, list[p - 1].0);
            swap_blocks_tracked(&mut s.t, &mut s.z, prev, ext.as_deref_mut())?;
            // Re-read the sizes: a 2×2 block may have split into two 1×1 blocks.
            let mut new_entries = [(0usize, false); 4];
            let mut count = 0;
            let mut r = prev;
            while r < prev + moving + other && count < 4 {
                let size = block_size_at(&s.t, r);
                new_entries[count] = (size, r < prev + moving);
                count += 1;
                r += size;
            }
            if count == 2 {
                // No split (the common case): the two entries trade places.
                list[p - 1] = new_entries[0];
                list[p] = new_entries[1];
            } else {
                list.splice(p - 1..=p, new_entries[..count].iter().copied());
            }
            // The leading piece of the moving block is now at p − 1; a split-off second piece
            // (selected) is left behind and picked up by the outer loop.
            p -= 1;
            here = prev;
        }
        lead += list[done].0;
        done += 1;
    }
    Ok(lead)
}

#[cfg(test)]
mod tests {
    use super::super::{real_schur, tests_support::check_real_schur};
    use super::*;
    use testkit::strategies::{rng, with_spectrum};

    #[test]
    fn swap_all_block_size_combinations() {
        let mut r = rng(11);
        // Spectrum with 1×1 and 2×2 blocks in every adjacent combination.
        let a = with_spectrum(&mut r, &[1.0, -2.0, 3.0], &[(0.5, 2.0), (-1.0, 1.0)]);
        let mut s = real_schur(a.as_ref()).unwrap();
        let before = {
            let mut e = s.eigenvalues();
            e.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
            e
        };
        for _round in 0..3 {
            let blocks = s.blocks();
            // Swap from the bottom up: the blocks above the current one are unchanged.
            for &(j, n1) in blocks.iter().rev().skip(1) {
                let n2 = block_size_at(&s.t, j + n1);
                let lam_up = s.eigenvalues()[j];
                swap_adjacent_blocks(&mut s.t, &mut s.z, j).unwrap();
                check_real_schur(a.as_ref(), &s, 1e-12);
                // The eigenvalue that was on top is now below.
                let lam_new = s.eigenvalues()[j + n2];
                assert!((lam_new - lam_up).norm() < 1e-10, "{lam_new} vs {lam_up}, n1={n1}");
            }
        }
        let mut after = s.eigenvalues();
        after.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        for (x, y) in before.iter().zip(&after) {
            assert!((x - y).norm() < 1e-10);
        }
    }

    #[test]
    fn swap_bad_arguments() {
        let mut t = Mat::<f64>::identity(3, 3);
        let mut z = Mat::<f64>::identity(3, 3);
        assert!(matches!(
            swap_adjacent_blocks(&mut t, &mut z, 2),
            Err(LinalgError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            swap_adjacent_blocks(&mut t, &mut z, 7),
            Err(LinalgError::DimensionMismatch { .. })
        ));
        let mut z2 = Mat::<f64>::identity(3, 2);
        assert!(matches!(
            swap_adjacent_blocks(&mut t, &mut z2, 0),
            Err(LinalgError::DimensionMismatch { .. })
        ));
        let mut t2 = Mat::<f64>::zeros(3, 2);
        assert!(matches!(
            swap_adjacent_blocks(&mut t2, &mut z, 0),
            Err(LinalgError::NotSquare { .. })
        ));
        // Row 1 is inside a 2×2 block.
        let mut t3 = Mat::<f64>::from_fn(3, 3, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -1.0,
            _ => 0.0,
        });
        assert!(matches!(
            swap_adjacent_blocks(&mut t3, &mut z, 1),
            Err(LinalgError::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn swap_rejected_for_equal_pairs_is_clean_or_accurate() {
        // Two 2×2 blocks with identical eigenvalues and a large coupling: the Sylvester
        // equation is singular. Either the swap is rejected and T is untouched, or it is
        // accepted and still a backward-stable Schur form.
        let mut t = Mat::<f64>::zeros(4, 4);
        for k in [0, 2] {
            t[(k, k)] = 1.0;
            t[(k + 1, k + 1)] = 1.0;
            t[(k, k + 1)] = 2.0;
            t[(k + 1, k)] = -0.5;
        }
        for i in 0..2 {
            for j in 2..4 {
                t[(i, j)] = 1e3 * (1.0 + (i + j) as f64);
            }
        }
        let a = t.clone();
        let mut s = RealSchur { t, z: Mat::identity(4, 4) };
        match swap_adjacent_blocks(&mut s.t, &mut s.z, 0) {
            Err(LinalgError::SwapRejected { index: 0 }) => {
                assert_eq!(s.t, a);
                assert_eq!(s.z, Mat::<f64>::identity(4, 4));
            }
            Ok(()) => check_real_schur(a.as_ref(), &s, 1e-12),
            Err(e) => panic!("unexpected error {e}"),
        }
    }

    /// Random adjacent blocks with close eigenvalues (separation 1e-16..1e-2), strongly
    /// non-normal 2×2 blocks and large coupling: every accepted swap must be backward stable,
    /// every rejected one must leave `T` and `Z` untouched, and the stability test must
    /// actually reject some of these ill-conditioned swaps (Bai & Demmel 1993, §5).
    #[test]
    fn ill_conditioned_swaps_are_accurate_or_rejected() {
        use rand::Rng;
        let mut r = rng(5);
        let mut rejected = 0;
        for trial in 0..3000 {
            let n1 = if trial % 3 == 0 { 1 } else { 2 };
            let n2 = if trial % 3 == 1 { 1 } else { 2 };
            let n = n1 + n2;
            let sep: f64 = 10f64.powf(r.random_range(-16.0..-2.0));
            let coupling: f64 = 10f64.powf(r.random_range(-3.0..12.0));
            let mut t = Mat::<f64>::zeros(n, n);
            for (k, size, re) in [(0, n1, 1.0), (n1, n2, 1.0 + sep)] {
                t[(k, k)] = re;
                if size == 2 {
                    let b: f64 = 10f64.powf(r.random_range(-8.0..8.0));
                    let w: f64 = r.random_range(0.1..2.0);
                    t[(k + 1, k + 1)] = re;
                    t[(k, k + 1)] = b * w;
                    t[(k + 1, k)] = -w / b;
                }
            }
            for i in 0..n1 {
                for j in n1..n {
                    t[(i, j)] = coupling * r.random_range(-1.0..1.0);
                }
            }
            let a = t.clone();
            let mut s = RealSchur { t, z: Mat::identity(n, n) };
            match swap_adjacent_blocks(&mut s.t, &mut s.z, 0) {
                Err(LinalgError::SwapRejected { index: 0 }) => {
                    rejected += 1;
                    assert_eq!(s.t, a);
                    assert_eq!(s.z, Mat::<f64>::identity(n, n));
                }
                Ok(()) => {
                    check_real_schur(a.as_ref(), &s, 1e-12);
                }
                Err(e) => panic!("unexpected error {e}"),
            }
        }
        assert!(rejected > 0, "no swap was rejected");
    }
}

/// Regression: a well-conditioned 1×1 ↔ 2×2 swap from the Schur form of a 800×800
/// Hamiltonian (eigenvalue 44.46 against −0.0445 ± 0.277i) whose strong-test residual is
/// 10.5ε·‖D‖_max, pure rounding of the check itself, was rejected at the former threshold
/// 10ε (see [`crate::tol::SCHUR_SWAP_THRESHOLD`]).
#[cfg(test)]
mod regression_swap_threshold {
    use super::*;

    #[test]
    fn rounding_level_strong_residual_is_accepted() {
        let t0 = faer::mat![
            [44.46331777124573, 0.07410567269006961, 0.4561593167498281],
            [0.0, -0.04446356608167171, 0.26444107907330167],
            [0.0, -0.29005018430001117, -0.04446356608167171],
        ];
        let mut t = t0.clone();
        let mut z = Mat::<f64>::identity(3, 3);
        swap_adjacent_blocks(&mut t, &mut z, 0).unwrap();
        assert!((t[(2, 2)] - t0[(0, 0)]).abs() < 1e-13);
        assert!(t[(1, 0)] != 0.0 && t[(2, 0)] == 0.0 && t[(2, 1)] == 0.0);
        let back = &z * &t * z.transpose();
        testkit::assert_mat_close(back.as_ref(), t0.as_ref(), 1e-13, 0.0);
    }
}

/// The windowed reordering against the unblocked one on matrices above
/// `REORDER_BLOCKED_MIN`: same selected subspace dimension, all selected eigenvalues
/// leading, backward error and orthogonality at rounding level.
#[cfg(test)]
mod windowed_tests {
    use super::super::tests_support::check_real_schur;
    use super::super::{real_schur, stable_continuous};
    use super::*;
    use testkit::strategies::{random_mat, rng};

    #[test]
    fn windowed_matches_unblocked() {
        let mut r = rng(41);
        for n in [200usize, 263] {
            let mut a = random_mat(&mut r, n, n);
            // Shift so that about half of the eigenvalues are stable and they interleave.
            for i in 0..n {
                a[(i, i)] += 0.3;
            }
            let s0 = real_schur(a.as_ref()).unwrap();
            let mut s1 = s0.clone();
            let mut s2 = s0.clone();
            let m1 = reorder_windowed(&mut s1, &stable_continuous).unwrap();
            let m2 = reorder_unblocked(&mut s2, &stable_continuous).unwrap();
            assert_eq!(m1, m2, "n = {n}");
            assert!(m1 > n / 5 && m1 < n - n / 5, "m = {m1}");
            check_real_schur(a.as_ref(), &s1, 1e-14);
            let e1 = s1.eigenvalues();
            assert!(e1[..m1].iter().all(|l| l.re < 0.0));
            assert!(e1[m1..].iter().all(|l| l.re >= 0.0));
            // Same invariant subspace: ‖Z₂[:, m..]ᵀ Z₁[:, ..m]‖ ≈ 0.
            let cross = s2.z.subcols(m1, n - m1).transpose() * s1.z.subcols(0, m1);
            assert!(cross.norm_l2() < 1e-10, "subspace mismatch {:e}", cross.norm_l2());
        }
    }
}
