//! Reordering of a real generalized Schur form by swapping adjacent diagonal blocks:
//!
//! $$\tilde Q^\top \begin{pmatrix} A_{11} & A_{12} \\ 0 & A_{22} \end{pmatrix} \tilde Z =
//! \begin{pmatrix} \tilde A_{22} & \tilde A_{12} \\ 0 & \tilde A_{11} \end{pmatrix},\qquad
//! \tilde Q^\top \begin{pmatrix} B_{11} & B_{12} \\ 0 & B_{22} \end{pmatrix} \tilde Z =
//! \begin{pmatrix} \tilde B_{22} & \tilde B_{12} \\ 0 & \tilde B_{11} \end{pmatrix},$$
//!
//! where `(Ãᵢᵢ, B̃ᵢᵢ)` has the eigenvalues of `(Aᵢᵢ, Bᵢᵢ)`.
//!
//! Method: the direct swapping algorithm of B. Kågström, "A direct method for reordering
//! eigenvalues in the generalized real Schur form of a regular matrix pair (A, B)", in
//! *Linear Algebra for Large Scale and Real-Time Applications*, Kluwer, 1993, pp. 195–218, and
//! B. Kågström & P. Poromaa, "Computing eigenspaces with specified eigenvalues of a regular
//! matrix pair (A, B) and condition estimation: theory, algorithms and software", Numer.
//! Algorithms 12 (1996), 369–407 (LAPACK `dtgex2`, `dtgexc`, `dtgsen` with `ijob = 0`):
//!
//! 1. solve the generalized Sylvester equation `A₁₁R − LA₂₂ = A₁₂`, `B₁₁R − LB₂₂ = B₁₂`
//!    (at most 8 unknowns, Kronecker form, LU with complete pivoting);
//! 2. the columns of `[−R; I]` and `[−L; I]` span the right and left deflating subspaces of
//!    `(A₂₂, B₂₂)`; their QR factorizations give `Z̃` and `Q̃`;
//! 3. the swap is accepted only if the weak test (the `(2,1)` blocks of `Q̃ᵀ(A, B)Z̃` are
//!    negligible) and the strong test (zeroing them changes `(A, B)` negligibly) both hold,
//!    with the threshold `max(20·ε·‖·‖_F, safmin)` ([`crate::tol::QZ_SWAP_THRESHOLD_FACTOR`]);
//! 4. the new 2×2 blocks are standardized as LAPACK `dlagv2` does: the `T` block of a complex
//!    pair is made diagonal with positive entries (2×2 SVD), a block whose pair turned out real
//!    is split into two 1×1 blocks by a pair of rotations built from an eigenvector.

use faer::{Mat, MatMut, MatRef};

use super::{GenEig, GeneralizedSchur};
use crate::error::LinalgError;
use crate::tol::{EPS, QZ_SWAP_THRESHOLD_FACTOR, QZ_SYLVESTER_PIVOT_REL};

/// Size (1 or 2) of the diagonal block of the quasi-triangular `s` starting at row `j`.
pub(crate) fn block_size_at(s: MatRef<'_, f64>, j: usize) -> usize {
    if j + 1 < s.nrows() && s[(j + 1, j)] != 0.0 { 2 } else { 1 }
}

/// Frobenius norm of a small matrix.
fn fro(m: MatRef<'_, f64>) -> f64 {
    m.norm_l2()
}

/// Replaces rows `j..j+m` of `x` (columns `c0..`) by `uᵀ ·` them.
fn left_apply(mut x: MatMut<'_, f64>, j: usize, u: MatRef<'_, f64>, c0: usize) {
    let m = u.nrows();
    let nc = x.ncols() - c0;
    let blk = x.as_ref().submatrix(j, c0, m, nc).to_owned();
    let new = u.transpose() * &blk;
    x.as_mut().submatrix_mut(j, c0, m, nc).copy_from(&new);
}

/// Replaces columns `j..j+m` of `x` (rows `..r1`) by them `· v`.
fn right_apply(mut x: MatMut<'_, f64>, j: usize, v: MatRef<'_, f64>, r1: usize) {
    let m = v.nrows();
    let blk = x.as_ref().submatrix(0, j, r1, m).to_owned();
    let new = &blk * v;
    x.as_mut().submatrix_mut(0, j, r1, m).copy_from(&new);
}

/// Applies `(S, T) ← Uᵀ (S, T) V` on rows/columns `j..j+m` (`m = u.nrows()`), with
/// `Q ← Q U`, `Z ← Z V`. Rows `j..j+m` of `S`, `T` are zero left of column `j`, and columns
/// `j..j+m` are zero below row `j+m`, so only those parts are touched.
fn apply_orthogonal(g: &mut GeneralizedSchur, j: usize, u: MatRef<'_, f64>, v: MatRef<'_, f64>) {
    let m = u.nrows();
    left_apply(g.s.as_mut(), j, u, j);
    left_apply(g.t.as_mut(), j, u, j);
    right_apply(g.s.as_mut(), j, v, j + m);
    right_apply(g.t.as_mut(), j, v, j + m);
    let nq = g.q.nrows();
    right_apply(g.q.as_mut(), j, u, nq);
    right_apply(g.z.as_mut(), j, v, nq);
}

/// Negates column `j` of `S`, `T` (rows `..=j+1`) and `Z` when `T[j,j] < 0`.
fn make_t_diag_nonneg(g: &mut GeneralizedSchur, j: usize) {
    if g.t[(j, j)] < 0.0 {
        let n = g.s.nrows();
        let top = (j + 2).min(n);
        for i in 0..top {
            g.s[(i, j)] = -g.s[(i, j)];
            g.t[(i, j)] = -g.t[(i, j)];
        }
        for i in 0..n {
            g.z[(i, j)] = -g.z[(i, j)];
        }
    }
}

/// A 2×2 orthogonal matrix with first column `(c, s)` (a rotation).
fn rot2(c: f64, s: f64) -> Mat<f64> {
    Mat::from_fn(2, 2, |i, k| match (i, k) {
        (0, 0) | (1, 1) => c,
        (1, 0) => s,
        _ => -s,
    })
}

/// Unit vector along `(x, y)`, or `e₁` for the zero vector.
fn unit(x: f64, y: f64) -> (f64, f64) {
    let r = x.hypot(y);
    if r == 0.0 { (1.0, 0.0) } else { (x / r, y / r) }
}

/// Coefficients `(a, b, c)` of `det(S − λT) = aλ² − bλ + c` for a 2×2 block with `T` upper
/// triangular, after scaling `S` by `1/σ_S` and `T` by `1/σ_T`; returns them with
/// `(σ_S, σ_T)`.
fn pair_quadratic(s: [[f64; 2]; 2], t: [[f64; 2]; 2]) -> (f64, f64, f64, f64, f64) {
    let ms = s.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let mt = t.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()));
    let ss = if ms > 0.0 { ms } else { 1.0 };
    let ts = if mt > 0.0 { mt } else { 1.0 };
    let (s00, s01, s10, s11) = (s[0][0] / ss, s[0][1] / ss, s[1][0] / ss, s[1][1] / ss);
    let (t00, t01, t11) = (t[0][0] / ts, t[0][1] / ts, t[1][1] / ts);
    let a = t00 * t11;
    let b = s00 * t11 + s11 * t00 - s10 * t01;
    let c = s00 * s11 - s01 * s10;
    (a, b, c, ss, ts)
}

/// The two generalized eigenvalues of a 2×2 block with `T` upper triangular. For a
/// complex pair (positive imaginary part first) `βᵢ = T[i,i]`, `αᵢ = λᵢ·T[i,i]`; for real
/// eigenvalues a homogeneous pair `(α, β)` per root.
pub(crate) fn pair_eigenvalues(s: [[f64; 2]; 2], t: [[f64; 2]; 2]) -> [GenEig; 2] {
    let (a, b, c, ss, ts) = pair_quadratic(s, t);
    let d = b * b - 4.0 * a * c;
    if d < 0.0 && a != 0.0 {
        let scale = ss / ts;
        let re = b / (2.0 * a) * scale;
        let im = (-d).sqrt() / (2.0 * a.abs()) * scale;
        let l1 = faer::c64::new(re, im);
        let l2 = faer::c64::new(re, -im);
        [
            GenEig { alpha: l1 * t[0][0], beta: t[0][0] },
            GenEig { alpha: l2 * t[1][1], beta: t[1][1] },
        ]
    } else {
        let [(a1, b1), (a2, b2)] = real_roots(a, b, c.max(f64::MIN), d.max(0.0));
        [
            GenEig { alpha: faer::c64::new(a1 * ss, 0.0), beta: b1 * ts },
            GenEig { alpha: faer::c64::new(a2 * ss, 0.0), beta: b2 * ts },
        ]
    }
}

/// Homogeneous roots `(α, β)` of `aλ² − bλ + c` (so `λ = α/β`) with discriminant `d ≥ 0`,
/// by the cancellation-free formula `q = (b + sign(b)√d)/2`, roots `q/a` and `c/q`.
fn real_roots(a: f64, b: f64, c: f64, d: f64) -> [(f64, f64); 2] {
    let q = 0.5 * (b + d.sqrt().copysign(b));
    if q == 0.0 {
        // b = 0 and ac = 0: a double root at 0 (c = 0) or at ∞ (a = 0).
        if a == 0.0 { [(1.0, 0.0), (1.0, 0.0)] } else { [(0.0, 1.0), (0.0, 1.0)] }
    } else {
        [(q, a), (c, q)]
    }
}

/// Standardizes the diagonal block of size `bs` at row `j` (LAPACK `dlagv2` conventions):
/// * 1×1: `T[j,j] ≥ 0`;
/// * 2×2: first `T`'s block is made upper triangular; then a complex pair gets a diagonal
///   `T` block with positive entries, and a real pair is split into two 1×1 blocks.
pub(crate) fn standardize_block(g: &mut GeneralizedSchur, j: usize, bs: usize) {
    if bs == 1 {
        make_t_diag_nonneg(g, j);
        return;
    }
    // Step 1: left rotation making the T block upper triangular.
    if g.t[(j + 1, j)] != 0.0 {
        let (c, s) = unit(g.t[(j, j)], g.t[(j + 1, j)]);
        let u = rot2(c, s);
        let id = Mat::<f64>::identity(2, 2);
        apply_orthogonal(g, j, u.as_ref(), id.as_ref());
        g.t[(j + 1, j)] = 0.0;
    }
    let sb = [[g.s[(j, j)], g.s[(j, j + 1)]], [g.s[(j + 1, j)], g.s[(j + 1, j + 1)]]];
    let tb = [[g.t[(j, j)], g.t[(j, j + 1)]], [0.0, g.t[(j + 1, j + 1)]]];
    let (a, b, c, ss, ts) = pair_quadratic(sb, tb);
    let d = b * b - 4.0 * a * c;
    if d < 0.0 && a != 0.0 {
        // Complex pair: T block to diagonal by its SVD, T = U Σ Vᵀ.
        let tm = Mat::from_fn(2, 2, |i, k| tb[i][k]);
        let Ok(svd) = tm.svd() else {
            return;
        };
        let u = svd.U().to_owned();
        let v = svd.V().to_owned();
        apply_orthogonal(g, j, u.as_ref(), v.as_ref());
        g.t[(j, j + 1)] = 0.0;
        g.t[(j + 1, j)] = 0.0;
        g.t[(j, j)] = g.t[(j, j)].abs();
        g.t[(j + 1, j + 1)] = g.t[(j + 1, j + 1)].abs();
        return;
    }
    // Real pair: split. Take one root (α, β), a null vector z of βS − αT (scaled), and the
    // direction w of S z (or T z); rotations with first columns z and w zero both (2,1) entries.
    let [(al, be), _] = real_roots(a, b, c, d.max(0.0));
    let m = [
        [be * sb[0][0] / ss - al * tb[0][0] / ts, be * sb[0][1] / ss - al * tb[0][1] / ts],
        [be * sb[1][0] / ss, be * sb[1][1] / ss - al * tb[1][1] / ts],
    ];
    let r0 = m[0][0].hypot(m[0][1]);
    let r1 = m[1][0].hypot(m[1][1]);
    let row = if r0 >= r1 { m[0] } else { m[1] };
    let (zc, zs) = unit(-row[1], row[0]);
    let sz = ((sb[0][0] * zc + sb[0][1] * zs) / ss, (sb[1][0] * zc + sb[1][1] * zs) / ss);
    let tz = ((tb[0][0] * zc + tb[0][1] * zs) / ts, (tb[1][1] * zs) / ts);
    let w = if sz.0.hypot(sz.1) >= tz.0.hypot(tz.1) { sz } else { tz };
    let (qc, qs) = unit(w.0, w.1);
    let u = rot2(qc, qs);
    let v = rot2(zc, zs);
    apply_orthogonal(g, j, u.as_ref(), v.as_ref());
    g.s[(j + 1, j)] = 0.0;
    g.t[(j + 1, j)] = 0.0;
    make_t_diag_nonneg(g, j);
    make_t_diag_nonneg(g, j + 1);
}

/// Solves the generalized Sylvester system `A₁₁R − LA₂₂ = A₁₂`, `B₁₁R − LB₂₂ = B₁₂` for the
/// `n1×n2` unknowns `(R, L)` of the `m×m` subpencil `(a, b)`, by Gaussian elimination with
/// complete pivoting on its Kronecker form (LAPACK `dgetc2`/`dgesc2`: tiny pivots are
/// raised to `ε·max|K|`). Returns `None` if the solution is not finite.
fn solve_swap_sylvester(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    n1: usize,
    n2: usize,
) -> Option<(Mat<f64>, Mat<f64>)> {
    let k = n1 * n2;
    let nk = 2 * k;
    let mut kx = Mat::<f64>::zeros(nk, nk);
    let mut rhs = vec![0.0; nk];
    for (blk, m) in [a, b].into_iter().enumerate() {
        for q in 0..n2 {
            for p in 0..n1 {
                let e = blk * k + p + q * n1;
                for i in 0..n1 {
                    kx[(e, i + q * n1)] += m[(p, i)];
                }
                for l in 0..n2 {
                    kx[(e, k + p + l * n1)] -= m[(n1 + l, n1 + q)];
                }
                rhs[e] = m[(p, n1 + q)];
            }
        }
    }
    let kmax = (0..nk)
        .flat_map(|j| (0..nk).map(move |i| (i, j)))
        .fold(0.0f64, |mx, (i, j)| mx.max(kx[(i, j)].abs()));
    let smin = (QZ_SYLVESTER_PIVOT_REL * kmax).max(f64::MIN_POSITIVE);
    let mut colperm: Vec<usize> = (0..nk).collect();
    for c in 0..nk {
        // Complete pivoting.
        let (mut pi, mut pj, mut pv) = (c, c, -1.0);
        for jj in c..nk {
            for ii in c..nk {
                if kx[(ii, jj)].abs() > pv {
                    (pi, pj, pv) = (ii, jj, kx[(ii, jj)].abs());
                }
            }
        }
        if pi != c {
            for jj in 0..nk {
                let tmp = kx[(c, jj)];
                kx[(c, jj)] = kx[(pi, jj)];
                kx[(pi, jj)] = tmp;
            }
            rhs.swap(c, pi);
        }
        if pj != c {
            for ii in 0..nk {
                let tmp = kx[(ii, c)];
                kx[(ii, c)] = kx[(ii, pj)];
                kx[(ii, pj)] = tmp;
            }
            colperm.swap(c, pj);
        }
        if kx[(c, c)].abs() < smin {
            kx[(c, c)] = smin;
        }
        for ii in c + 1..nk {
            let f = kx[(ii, c)] / kx[(c, c)];
            if f != 0.0 {
                for jj in c..nk {
                    kx[(ii, jj)] -= f * kx[(c, jj)];
                }
                rhs[ii] -= f * rhs[c];
            }
        }
    }
    let mut y = vec![0.0; nk];
    for c in (0..nk).rev() {
        let mut acc = rhs[c];
        for jj in c + 1..nk {
            acc -= kx[(c, jj)] * y[jj];
        }
        y[c] = acc / kx[(c, c)];
    }
    let mut x = vec![0.0; nk];
    for (c, &orig) in colperm.iter().enumerate() {
        x[orig] = y[c];
    }
    if !x.iter().all(|v| v.is_finite()) {
        return None;
    }
    let r = Mat::from_fn(n1, n2, |p, q| x[p + q * n1]);
    let l = Mat::from_fn(n1, n2, |p, q| x[k + p + q * n1]);
    Some((r, l))
}

/// Orthogonal `m×m` matrix whose first `n2` columns span the columns of `[−X; I_{n2}]`.
fn subspace_basis(x: MatRef<'_, f64>) -> Mat<f64> {
    let (n1, n2) = (x.nrows(), x.ncols());
    let w = Mat::from_fn(n1 + n2, n2, |i, k| {
        if i < n1 {
            -x[(i, k)]
        } else if i - n1 == k {
            1.0
        } else {
            0.0
        }
    });
    w.qr().compute_Q()
}

/// Swaps the adjacent diagonal blocks of a real generalized Schur form starting at row `j`.
///
/// The block at `j` (size `n1 ∈ {1, 2}`) and the block right below it (size `n2`) exchange
/// places by an orthogonal equivalence: `S ← Q̃ᵀ S Z̃`, `T ← Q̃ᵀ T Z̃`, `Q ← Q Q̃`, `Z ← Z Z̃`,
/// so `A = Q S Zᵀ`, `B = Q T Zᵀ` still hold (LAPACK `dtgex2`).
///
/// # Arguments
/// * `g` — a generalized Schur form (as returned by [`super::generalized_schur`]), updated in
///   place.
/// * `j` — first row of the upper block.
///
/// # Tolerances
/// Weak and strong stability tests with threshold `max(20·ε·‖(A,B)ⱼⱼ‖_F, safmin)`
/// ([`crate::tol::QZ_SWAP_THRESHOLD_FACTOR`]) on the `m×m` subpencil, `m = n1 + n2`.
///
/// # Errors
/// * [`LinalgError::InvalidBlockIndex`] if `j` is not the first row of a block that has a
///   block below it.
/// * [`LinalgError::SwapRejected`] if the stability tests fail (the eigenvalues of the two
///   blocks are too close); `g` is then left unchanged.
///
/// # Method
/// Direct swapping (Kågström 1993; Kågström & Poromaa 1996): see the [module
/// documentation](self). After the swap, a 2×2 block whose pair became real (possible only
/// for nearly real pairs) is split into two 1×1 blocks.
#[doc(alias = "dtgex2")]
pub fn swap_adjacent_blocks(g: &mut GeneralizedSchur, j: usize) -> Result<(), LinalgError> {
    let n = g.s.nrows();
    let bad = LinalgError::InvalidBlockIndex { index: j, n };
    if j >= n || (j > 0 && g.s[(j, j - 1)] != 0.0) {
        return Err(bad);
    }
    let n1 = block_size_at(g.s.as_ref(), j);
    if j + n1 >= n {
        return Err(bad);
    }
    let n2 = block_size_at(g.s.as_ref(), j + n1);
    let m = n1 + n2;
    let a = g.s.as_ref().submatrix(j, j, m, m).to_owned();
    let b = g.t.as_ref().submatrix(j, j, m, m).to_owned();
    let thresh_a = (QZ_SWAP_THRESHOLD_FACTOR * EPS * fro(a.as_ref())).max(f64::MIN_POSITIVE);
    let thresh_b = (QZ_SWAP_THRESHOLD_FACTOR * EPS * fro(b.as_ref())).max(f64::MIN_POSITIVE);
    let rejected = LinalgError::SwapRejected { index: j };

    let (r, l) = solve_swap_sylvester(a.as_ref(), b.as_ref(), n1, n2).ok_or(rejected.clone())?;
    let zl = subspace_basis(r.as_ref());
    let ql = subspace_basis(l.as_ref());
    let mut at = ql.transpose() * &a * &zl;
    let mut bt = ql.transpose() * &b * &zl;

    // Weak stability test: the (2,1) blocks must be negligible.
    let wa = fro(at.as_ref().submatrix(n2, 0, n1, n2));
    let wb = fro(bt.as_ref().submatrix(n2, 0, n1, n2));
    if !(wa <= thresh_a && wb <= thresh_b) {
        return Err(rejected);
    }
    at.as_mut().submatrix_mut(n2, 0, n1, n2).fill(0.0);
    bt.as_mut().submatrix_mut(n2, 0, n1, n2).fill(0.0);
    // Strong stability test: the zeroed pencil must reproduce the original one.
    let ea = fro((&a - &ql * &at * zl.transpose()).as_ref());
    let eb = fro((&b - &ql * &bt * zl.transpose()).as_ref());
    if !(ea <= thresh_a && eb <= thresh_b) {
        return Err(rejected);
    }

    // Accept: transform the off-diagonal parts and the bases, write the new block.
    let nc = n - j - m;
    let s_right = ql.transpose() * g.s.as_ref().submatrix(j, j + m, m, nc);
    let t_right = ql.transpose() * g.t.as_ref().submatrix(j, j + m, m, nc);
    g.s.as_mut().submatrix_mut(j, j + m, m, nc).copy_from(&s_right);
    g.t.as_mut().submatrix_mut(j, j + m, m, nc).copy_from(&t_right);
    right_apply(g.s.as_mut(), j, zl.as_ref(), j);
    right_apply(g.t.as_mut(), j, zl.as_ref(), j);
    g.s.as_mut().submatrix_mut(j, j, m, m).copy_from(&at);
    g.t.as_mut().submatrix_mut(j, j, m, m).copy_from(&bt);
    right_apply(g.q.as_mut(), j, ql.as_ref(), n);
    right_apply(g.z.as_mut(), j, zl.as_ref(), n);
    // The new T blocks of size 2 may be full inside; standardization makes them triangular.
    standardize_block(g, j, n2);
    standardize_block(g, j + n2, n1);
    Ok(())
}

/// Reorders a real generalized Schur form so that the selected eigenvalues lead.
///
/// On return the leading `k` diagonal positions of `(S, T)` hold exactly the eigenvalues for
/// which `select` was true on entry, and `A = Q S Zᵀ`, `B = Q T Zᵀ` still hold, so the first
/// `k` columns of `Z` (of `Q`) span the right (left) deflating subspace of those eigenvalues
/// (LAPACK `dtgsen` with `ijob = 0`). A complex-conjugate pair is selected if `select` is
/// true for either of its members, and the pair stays together. The relative order of the
/// selected blocks, and of the others, is kept.
///
/// # Arguments
/// * `g` — a generalized Schur form, updated in place.
/// * `select` — predicate on each generalized eigenvalue, e.g. [`super::finite_stable_continuous`].
///
/// # Returns
/// `k`, the number of selected eigenvalues (complex pairs count 2).
///
/// # Errors
/// [`LinalgError::SwapRejected`] if a swap fails the stability tests (eigenvalues inside and
/// outside the selection are too close). `g` is then a valid, partially reordered generalized
/// Schur form (as LAPACK's INFO = 1).
///
/// # Method
/// Each selected block is bubbled up by [`swap_adjacent_blocks`] (Kågström & Poromaa 1996).
///
/// # Example
/// ```
/// use faer::mat;
/// use linalg::qz::{generalized_schur, reorder_generalized_schur, finite_stable_continuous};
/// let a = mat![[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, -3.0]];
/// let b = faer::Mat::<f64>::identity(3, 3);
/// let mut g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
/// let k = reorder_generalized_schur(&mut g, finite_stable_continuous).unwrap();
/// assert_eq!(k, 1);
/// assert!((g.s[(0, 0)] / g.t[(0, 0)] + 3.0).abs() < 1e-12);
/// ```
#[doc(alias = "dtgsen")]
pub fn reorder_generalized_schur(
    g: &mut GeneralizedSchur,
    select: impl Fn(GenEig) -> bool,
) -> Result<usize, LinalgError> {
    let n = g.s.nrows();
    // Selection flags per row, evaluated once on entry (pairs flagged together).
    let mut flag = vec![false; n];
    let eigs = g.eigenvalues();
    let mut j = 0;
    while j < n {
        let bs = block_size_at(g.s.as_ref(), j);
        let sel = (j..j + bs).any(|i| select(eigs[i]));
        for f in &mut flag[j..j + bs] {
            *f = sel;
        }
        j += bs;
    }
    let count = flag.iter().filter(|&&f| f).count();

    let mut k = 0;
    while k < n {
        if flag[k] {
            k += block_size_at(g.s.as_ref(), k);
            continue;
        }
        // Next selected block below k.
        let mut pos = k;
        while pos < n && !flag[pos] {
            pos += block_size_at(g.s.as_ref(), pos);
        }
        if pos >= n {
            break;
        }
        // Bubble it up to k.
        while pos > k {
            let mut p = k;
            loop {
                let bs = block_size_at(g.s.as_ref(), p);
                if p + bs == pos {
                    break;
                }
                p += bs;
            }
            let n1 = pos - p;
            let n2 = block_size_at(g.s.as_ref(), pos);
            swap_adjacent_blocks(g, p)?;
            // Rotate the flags of rows p..p+n1+n2 along with the blocks.
            flag[p..p + n1 + n2].rotate_left(n1);
            pos = p;
        }
    }
    Ok(count)
}
