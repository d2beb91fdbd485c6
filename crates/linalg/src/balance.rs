//! Balancing of a general real matrix before an eigenvalue computation (LAPACK `dgebal`).
//!
//! $$A_{\mathrm{bal}} = T^{-1} A T, \qquad T = P D,$$
//!
//! with `P` a permutation that isolates eigenvalues already exposed by the zero pattern and
//! `D` a diagonal matrix of powers of 2 that makes the row and column norms of the remaining
//! block nearly equal. The permuted matrix has the shape
//!
//! ```text
//!             ⎡ T₁  X   Y  ⎤   T₁ (0..ilo) and T₂ (ihi..n) upper triangular,
//!  PᵀAP  =    ⎢ 0   B   Z  ⎥   B = rows/columns ilo..ihi is the part still to be
//!             ⎣ 0   0   T₂ ⎦   reduced; only B (with its rows and columns) is scaled.
//! ```
//!
//! # References
//!
//! * B. N. Parlett and C. Reinsch, "Balancing a matrix for calculation of eigenvalues and
//!   eigenvectors", *Numer. Math.* 13:293–304, 1969 — the permutation search and the
//!   power-of-radix scaling iteration.
//! * R. James, J. Langou and B. R. Lowery, "On matrix balancing and eigenvector computation",
//!   arXiv:1401.5766, 2014 — include the diagonal and use 2-norms in the row/column norms
//!   (adopted by LAPACK 3.5.0), which prevents balancing from destroying the accuracy of
//!   eigenvectors of matrices that are already nearly balanced or whose off-diagonal part is
//!   tiny.
//! * E. Anderson et al., *LAPACK Users' Guide*, 3rd ed., SIAM 1999 — `xGEBAL`/`xGEBAK`.

use faer::Mat;
use faer::MatRef;

use crate::error::{LinalgError, check_finite, check_square};
use crate::tol::{BALANCE_FACTOR, BALANCE_MAX_SWEEPS, EPS};

/// What [`balance`] does (LAPACK `JOB`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BalanceJob {
    /// Only permute to isolate eigenvalues (`JOB = 'P'`); `scale` is all ones.
    Permute,
    /// Only scale the whole matrix (`JOB = 'S'`); `perm` is the identity, `ilo = 0`,
    /// `ihi = n`.
    Scale,
    /// Permute, then scale the remaining block (`JOB = 'B'`).
    Both,
}

/// A balanced matrix `T⁻¹AT` with `T = P·D`, and the transformation.
///
/// Convention: `a[(i, j)] = A[(perm[i], perm[j])] · scale[j] / scale[i]`, i.e.
/// `T[(perm[j], j)] = scale[j]` and zero elsewhere.
#[derive(Debug, Clone)]
pub struct Balanced {
    /// The balanced matrix `T⁻¹AT`, `n×n`.
    pub a: Mat<f64>,
    /// Permutation: position `i` of the balanced matrix holds row/column `perm[i]` of `A`.
    pub perm: Vec<usize>,
    /// Diagonal of `D` (powers of 2; `1.0` outside `ilo..ihi`).
    pub scale: Vec<f64>,
    /// First row/column of the unreduced block (`a[(i, j)] = 0` for `i > j`, `j < ilo`).
    pub ilo: usize,
    /// One past the last row/column of the unreduced block (`a[(i, j)] = 0` for `i > j`,
    /// `i ≥ ihi`). The half-open range `ilo..ihi` is LAPACK's `ILO..IHI` (1-based, inclusive).
    pub ihi: usize,
}

impl Balanced {
    /// Order `n` of the matrix.
    pub fn n(&self) -> usize {
        self.perm.len()
    }

    /// Maps right eigenvectors or Schur vectors of the balanced matrix back to `A`:
    /// returns `T·V` (LAPACK `dgebak` with `SIDE = 'R'`).
    ///
    /// If `a·V = V·Λ` then `A·(TV) = (TV)·Λ`. `v` should have `n` rows: rows beyond `n` are
    /// ignored and missing rows are treated as zero, so a wrong size never panics; use
    /// [`Balanced::try_back_transform`] to get an error instead.
    pub fn back_transform(&self, v: MatRef<'_, f64>) -> Mat<f64> {
        let n = self.n();
        let mut out = Mat::<f64>::zeros(n, v.ncols());
        for i in 0..n.min(v.nrows()) {
            let (dst, s) = (self.perm[i], self.scale[i]);
            for j in 0..v.ncols() {
                out[(dst, j)] = s * v[(i, j)];
            }
        }
        out
    }

    /// Checked [`Balanced::back_transform`].
    ///
    /// # Errors
    ///
    /// [`LinalgError::DimensionMismatch`] if `v` does not have `n` rows.
    pub fn try_back_transform(&self, v: MatRef<'_, f64>) -> Result<Mat<f64>, LinalgError> {
        self.check_rows("back_transform: V", v)?;
        Ok(self.back_transform(v))
    }

    /// Maps left eigenvectors of the balanced matrix back to `A`: returns `T⁻ᵀ·W`
    /// (LAPACK `dgebak` with `SIDE = 'L'`).
    ///
    /// If `Wᴴ·a = Λ·Wᴴ` then `(T⁻ᵀW)ᴴ·A = Λ·(T⁻ᵀW)ᴴ`.
    ///
    /// # Errors
    ///
    /// [`LinalgError::DimensionMismatch`] if `w` does not have `n` rows.
    pub fn back_transform_left(&self, w: MatRef<'_, f64>) -> Result<Mat<f64>, LinalgError> {
        self.check_rows("back_transform_left: W", w)?;
        let n = self.n();
        let mut out = Mat::<f64>::zeros(n, w.ncols());
        for i in 0..n {
            let (dst, s) = (self.perm[i], self.scale[i]);
            for j in 0..w.ncols() {
                out[(dst, j)] = w[(i, j)] / s;
            }
        }
        Ok(out)
    }

    /// The full similarity `T = P·D` with `self.a = T⁻¹·A·T`.
    pub fn similarity(&self) -> Mat<f64> {
        let n = self.n();
        let mut t = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            t[(self.perm[j], j)] = self.scale[j];
        }
        t
    }

    /// The inverse `T⁻¹ = D⁻¹·Pᵀ` of [`Balanced::similarity`] (exact: `D` holds powers of 2).
    pub fn similarity_inverse(&self) -> Mat<f64> {
        let n = self.n();
        let mut t = Mat::<f64>::zeros(n, n);
        for j in 0..n {
            t[(j, self.perm[j])] = 1.0 / self.scale[j];
        }
        t
    }

    fn check_rows(&self, what: &'static str, v: MatRef<'_, f64>) -> Result<(), LinalgError> {
        if v.nrows() != self.n() {
            return Err(LinalgError::DimensionMismatch {
                what,
                detail: format!(
                    "matrix is {}×{} but the balanced matrix is {}×{}",
                    v.nrows(),
                    v.ncols(),
                    self.n(),
                    self.n()
                ),
            });
        }
        Ok(())
    }
}

/// Balances a real square matrix: permutation to isolate eigenvalues, then diagonal scaling by
/// powers of 2 (LAPACK `dgebal`).
///
/// # Arguments
///
/// * `a` — `n×n`, finite; `job` — see [`BalanceJob`].
///
/// # Tolerances
///
/// A scaling step is kept only if it reduces `‖col‖₂ + ‖row‖₂` below
/// [`crate::tol::BALANCE_FACTOR`] times its previous value. Scale factors stay within
/// `[sfmin, 1/sfmin]`, `sfmin = f64::MIN_POSITIVE / ε`, so that no entry over/underflows.
///
/// # Errors
///
/// * [`LinalgError::NotSquare`] if `a` is not square.
/// * [`LinalgError::NonFinite`] if `a` has a NaN or infinite entry.
/// * [`LinalgError::NoConvergence`] if the scaling iteration needs more than
///   [`crate::tol::BALANCE_MAX_SWEEPS`] sweeps (not observed in practice).
///
/// # Method
///
/// Parlett & Reinsch (1969) as in LAPACK ≥ 3.5 `dgebal`: rows whose off-diagonal entries in
/// the active block are zero are swapped to the bottom, then columns whose off-diagonal
/// entries are zero to the top, until none is left. Then sweeps over `ilo..ihi` multiply
/// column `i` by `f = 2^k` and row `i` by `1/f`, choosing `k` to bring the 2-norms of row and
/// column `i` (diagonal included, the James–Langou–Lowery 2014 safeguard) within a factor 2
/// of each other, until a sweep changes nothing.
///
/// # Numerical aspects
///
/// Permutations and power-of-2 scalings are exact, so `a` is exactly similar to `A`: the
/// eigenvalues are unchanged and eigenvector back-transformation loses nothing.
///
/// # Example
///
/// ```
/// use linalg::balance::{balance, BalanceJob};
/// let a = faer::mat![[1.0, 1e6], [1e-6, 1.0]];
/// let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
/// assert!(b.a[(0, 1)].abs() < 2.0 && b.a[(1, 0)].abs() < 2.0);
/// ```
#[doc(alias = "gebal")]
pub fn balance(a: MatRef<'_, f64>, job: BalanceJob) -> Result<Balanced, LinalgError> {
    check_square("balance: A", a)?;
    check_finite("balance: A", a)?;
    let n = a.nrows();
    let mut m = a.to_owned();
    let mut perm: Vec<usize> = (0..n).collect();
    let mut scale = vec![1.0; n];
    let (mut ilo, mut ihi) = (0, n);
    if matches!(job, BalanceJob::Permute | BalanceJob::Both) {
        (ilo, ihi) = isolate(&mut m, &mut perm);
    }
    if matches!(job, BalanceJob::Scale | BalanceJob::Both) {
        scale_block(&mut m, &mut scale, ilo, ihi)?;
    }
    Ok(Balanced { a: m, perm, scale, ilo, ihi })
}

/// Symmetric swap of rows and columns `i` and `j` (a permutation similarity).
fn swap_sym(m: &mut Mat<f64>, perm: &mut [usize], i: usize, j: usize) {
    if i == j {
        return;
    }
    let n = m.nrows();
    for k in 0..n {
        let t = m[(k, i)];
        m[(k, i)] = m[(k, j)];
        m[(k, j)] = t;
    }
    for k in 0..n {
        let t = m[(i, k)];
        m[(i, k)] = m[(j, k)];
        m[(j, k)] = t;
    }
    perm.swap(i, j);
}

/// Permutation phase: returns the half-open active block `ilo..ihi`.
fn isolate(m: &mut Mat<f64>, perm: &mut [usize]) -> (usize, usize) {
    let mut ilo = 0;
    let mut ihi = m.nrows();
    // Rows with a zero off-diagonal part in columns 0..ihi: push to the bottom.
    while let Some(r) = (0..ihi).rev().find(|&r| (0..ihi).all(|c| c == r || m[(r, c)] == 0.0)) {
        swap_sym(m, perm, r, ihi - 1);
        ihi -= 1;
    }
    // Columns with a zero off-diagonal part in rows ilo..ihi: push to the left.
    while let Some(c) = (ilo..ihi).find(|&c| (ilo..ihi).all(|r| r == c || m[(r, c)] == 0.0)) {
        swap_sym(m, perm, c, ilo);
        ilo += 1;
    }
    (ilo, ihi)
}

/// Scaling phase (Parlett–Reinsch iteration with the LAPACK 3.5 norms) on `ilo..ihi`.
fn scale_block(
    m: &mut Mat<f64>,
    scale: &mut [f64],
    ilo: usize,
    ihi: usize,
) -> Result<(), LinalgError> {
    const RADIX: f64 = 2.0;
    let n = m.nrows();
    // Safe range of the scale factors (LAPACK: SFMIN1 = dlamch('S') / dlamch('P')).
    let sfmin1 = f64::MIN_POSITIVE / EPS;
    let sfmax1 = 1.0 / sfmin1;
    let sfmin2 = sfmin1 * RADIX;
    let sfmax2 = 1.0 / sfmin2;
    if ihi <= ilo + 1 {
        return Ok(());
    }
    for _sweep in 0..BALANCE_MAX_SWEEPS {
        let mut changed = false;
        for i in ilo..ihi {
            let mut c = (ilo..ihi).map(|k| m[(k, i)] * m[(k, i)]).sum::<f64>().sqrt();
            let mut r = (ilo..ihi).map(|k| m[(i, k)] * m[(i, k)]).sum::<f64>().sqrt();
            let mut ca = (0..ihi).fold(0.0_f64, |acc, k| acc.max(m[(k, i)].abs()));
            let mut ra = (ilo..n).fold(0.0_f64, |acc, k| acc.max(m[(i, k)].abs()));
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f: f64 = 1.0;
            let mut g = r / RADIX;
            while c < g && f.max(c).max(ca) < sfmax2 && r.min(g).min(ra) > sfmin2 {
                f *= RADIX;
                c *= RADIX;
                ca *= RADIX;
                r /= RADIX;
                g /= RADIX;
                ra /= RADIX;
            }
            g = c / RADIX;
            while g >= r && r.max(ra) < sfmax2 && f.min(c).min(g).min(ca) > sfmin2 {
                f /= RADIX;
                c /= RADIX;
                g /= RADIX;
                ca /= RADIX;
                r *= RADIX;
                ra *= RADIX;
            }
            if c + r >= BALANCE_FACTOR * s {
                continue;
            }
            if f < 1.0 && scale[i] < 1.0 && f * scale[i] <= sfmin1 {
                continue;
            }
            if f > 1.0 && scale[i] > 1.0 && scale[i] >= sfmax1 / f {
                continue;
            }
            scale[i] *= f;
            changed = true;
            let g = 1.0 / f;
            for k in ilo..n {
                m[(i, k)] *= g;
            }
            for k in 0..ihi {
                m[(k, i)] *= f;
            }
        }
        if !changed {
            return Ok(());
        }
    }
    Err(LinalgError::NoConvergence {
        what: "balance (diagonal scaling)",
        iterations: BALANCE_MAX_SWEEPS,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cond::norm1;
    use faer::c64;
    use proptest::prelude::*;
    use testkit::approx::assert_mat_close;
    use testkit::strategies::{random_mat, rng};

    /// Badly scaled matrix `S⁻¹ M S` with `S = diag(10^{e_i})`.
    fn badly_scaled(seed: u64, n: usize, spread: i32) -> Mat<f64> {
        let mut g = rng(seed);
        let mm = random_mat(&mut g, n, n);
        let e: Vec<f64> = (0..n)
            .map(|i| 10f64.powi((i as i32 * spread) / n.max(1) as i32 - spread / 2))
            .collect();
        Mat::from_fn(n, n, |i, j| mm[(i, j)] * e[j] / e[i])
    }

    fn sorted_eigs(a: MatRef<'_, f64>) -> Vec<c64> {
        let mut v = a.eigenvalues().unwrap();
        v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        v
    }

    fn check_similarity(a: MatRef<'_, f64>, b: &Balanced) {
        let t = b.similarity();
        let tinv = b.similarity_inverse();
        assert_mat_close(
            (&tinv * &t).as_ref(),
            Mat::<f64>::identity(b.n(), b.n()).as_ref(),
            0.0,
            0.0,
        );
        // Exact similarity: powers of two and permutations introduce no rounding.
        let recon = &t * &b.a * &tinv;
        assert_mat_close(recon.as_ref(), a, 0.0, 0.0);
    }

    #[test]
    fn badly_scaled_matrix_gets_much_smaller_norm() {
        let a = badly_scaled(1, 6, 12);
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        check_similarity(a.as_ref(), &b);
        let before = norm1(a.as_ref());
        let after = norm1(b.a.as_ref());
        assert!(after < 1e-4 * before, "norm {before:e} → {after:e}");
        assert!(b.scale.iter().all(|s| s.log2().fract() == 0.0), "scales must be powers of 2");
    }

    #[test]
    fn eigenvalues_are_preserved() {
        let a = badly_scaled(2, 7, 8);
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        let ea = sorted_eigs(a.as_ref());
        let eb = sorted_eigs(b.a.as_ref());
        let scale = ea.iter().fold(1.0_f64, |m, z| m.max(z.norm()));
        for (x, y) in ea.iter().zip(&eb) {
            // Eigenvalues of the unbalanced matrix are computed less accurately: compare
            // loosely; the exact-similarity check above is the strict one.
            assert!((x - y).norm() <= 1e-6 * scale, "{x} vs {y}");
        }
    }

    #[test]
    fn back_transform_of_eigenvectors() {
        let a = badly_scaled(3, 5, 6);
        // A symmetric tridiagonal-like structure with real eigenvalues is not guaranteed, so
        // check with the exact relation A·(T V) = (T V)·(V⁻¹ a V) for an arbitrary V.
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        let mut g = rng(4);
        let v = random_mat(&mut g, 5, 5);
        let tv = b.back_transform(v.as_ref());
        assert_mat_close((&a * &tv).as_ref(), (b.similarity() * (&b.a * &v)).as_ref(), 0.0, 1e-13);
        assert_mat_close(tv.as_ref(), (b.similarity() * &v).as_ref(), 0.0, 0.0);
        let w = b.back_transform_left(v.as_ref()).unwrap();
        assert_mat_close(w.as_ref(), (b.similarity_inverse().transpose() * &v).as_ref(), 0.0, 0.0);
    }

    #[test]
    fn back_transform_of_real_eigenvectors() {
        // Triangular-plus-scaling: real distinct eigenvalues 1..n, eigenvectors from the
        // balanced matrix map to eigenvectors of A.
        let n = 4;
        let mut g = rng(5);
        let mut t = random_mat(&mut g, n, n);
        for i in 0..n {
            t[(i, i)] = (i + 1) as f64;
            for j in 0..i {
                t[(i, j)] = 0.0;
            }
        }
        t[(3, 0)] = 1e-3; // couple it so nothing is isolated
        let s = [1e-4, 1.0, 1e3, 1e5];
        let a = Mat::<f64>::from_fn(n, n, |i, j| t[(i, j)] * s[j] / s[i]);
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        let evd = b.a.as_ref().eigen().unwrap();
        let vb = evd.U();
        let lam = evd.S();
        // Real parts (eigenvalues are real and simple here).
        let vr = Mat::<f64>::from_fn(n, n, |i, j| vb[(i, j)].re);
        let va = b.back_transform(vr.as_ref());
        for j in 0..n {
            let av = &a * va.as_ref().col(j);
            let lv = va.as_ref().col(j) * lam[j].re;
            let err = (&av - &lv).norm_l2() / va.as_ref().col(j).norm_l2();
            assert!(err < 1e-10 * norm1(a.as_ref()), "eigenpair {j}: residual {err:e}");
        }
    }

    #[test]
    fn permutation_isolates_triangular_parts() {
        // Upper triangular except a coupled 2×2 block in the middle (after a scramble).
        let base = faer::mat![
            [1.0, 2.0, 3.0, 4.0, 5.0],
            [0.0, 2.0, 1.0, 6.0, 7.0],
            [0.0, 3.0, 4.0, 8.0, 9.0],
            [0.0, 0.0, 0.0, 5.0, 1.0],
            [0.0, 0.0, 0.0, 0.0, 6.0],
        ];
        let p = [3, 0, 4, 2, 1];
        let a = Mat::<f64>::from_fn(5, 5, |i, j| base[(p[i], p[j])]);
        let b = balance(a.as_ref(), BalanceJob::Permute).unwrap();
        check_similarity(a.as_ref(), &b);
        assert!(b.scale.iter().all(|&s| s == 1.0));
        assert_eq!(b.ihi - b.ilo, 2, "ilo={} ihi={}", b.ilo, b.ihi);
        for j in 0..5 {
            for i in j + 1..5 {
                if j < b.ilo || i >= b.ihi {
                    assert_eq!(b.a[(i, j)], 0.0, "entry ({i},{j}) should be zero: {:?}", b.a);
                }
            }
        }
        // Isolated eigenvalues sit on the diagonal.
        let mut iso: Vec<f64> = (0..b.ilo).chain(b.ihi..5).map(|i| b.a[(i, i)]).collect();
        iso.sort_by(f64::total_cmp);
        assert_eq!(iso, vec![1.0, 5.0, 6.0]);
    }

    #[test]
    fn triangular_matrix_is_fully_isolated() {
        let mut g = rng(6);
        let mut a = random_mat(&mut g, 6, 6);
        for j in 0..6 {
            for i in j + 1..6 {
                a[(i, j)] = 0.0;
            }
        }
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        assert!(b.ihi <= b.ilo + 1, "ilo={} ihi={}", b.ilo, b.ihi);
        check_similarity(a.as_ref(), &b);
    }

    #[test]
    fn scale_only_keeps_identity_permutation() {
        let a = badly_scaled(7, 5, 10);
        let b = balance(a.as_ref(), BalanceJob::Scale).unwrap();
        assert_eq!(b.perm, vec![0, 1, 2, 3, 4]);
        assert_eq!((b.ilo, b.ihi), (0, 5));
        check_similarity(a.as_ref(), &b);
        assert!(norm1(b.a.as_ref()) < 1e-3 * norm1(a.as_ref()));
    }

    #[test]
    fn balanced_matrix_is_left_alone() {
        // A symmetric matrix is already balanced in the 2-norm sense: no scaling.
        let mut g = rng(8);
        let m = random_mat(&mut g, 6, 6);
        let a = &m + m.transpose();
        let b = balance(a.as_ref(), BalanceJob::Scale).unwrap();
        assert!(b.scale.iter().all(|&s| s == 1.0), "{:?}", b.scale);
    }

    #[test]
    fn tiny_off_diagonal_is_not_overbalanced() {
        // James–Langou–Lowery (2014): a nearly diagonal matrix whose off-diagonal row and
        // column norms differ wildly. Off-diagonal-only norms (LAPACK < 3.5) would scale
        // column 0 by ~2^26; with the diagonal included nothing needs balancing.
        let a = faer::mat![[1.0, 1e-4, 0.0], [0.0, 2.0, 1e-4], [1e-20, 0.0, 3.0]];
        let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
        assert_eq!((b.ilo, b.ihi), (0, 3), "cyclic pattern: nothing to isolate");
        check_similarity(a.as_ref(), &b);
        assert!(b.scale.iter().all(|&s| s == 1.0), "{:?}", b.scale);
    }

    #[test]
    fn empty_and_scalar() {
        let b = balance(Mat::<f64>::zeros(0, 0).as_ref(), BalanceJob::Both).unwrap();
        assert_eq!((b.ilo, b.ihi, b.n()), (0, 0, 0));
        let b = balance(faer::mat![[3.0]].as_ref(), BalanceJob::Both).unwrap();
        assert_eq!(b.a[(0, 0)], 3.0);
        assert_eq!(b.perm, vec![0]);
    }

    #[test]
    fn errors() {
        assert_eq!(
            balance(Mat::<f64>::zeros(3, 2).as_ref(), BalanceJob::Both).unwrap_err(),
            LinalgError::NotSquare { what: "balance: A", rows: 3, cols: 2 }
        );
        let mut a = Mat::<f64>::identity(2, 2);
        a[(0, 1)] = f64::NAN;
        assert_eq!(
            balance(a.as_ref(), BalanceJob::Scale).unwrap_err(),
            LinalgError::NonFinite { what: "balance: A", row: 0, col: 1 }
        );
        let b = balance(Mat::<f64>::identity(3, 3).as_ref(), BalanceJob::Both).unwrap();
        assert!(matches!(
            b.try_back_transform(Mat::<f64>::zeros(2, 1).as_ref()),
            Err(LinalgError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            b.back_transform_left(Mat::<f64>::zeros(4, 1).as_ref()),
            Err(LinalgError::DimensionMismatch { .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn exact_similarity_and_structure(seed in any::<u64>(), n in 1usize..=10, zeros in 0usize..30) {
            let mut g = rng(seed);
            let mut a = badly_scaled(seed, n, 8);
            // Sprinkle exact zeros so that the permutation phase has something to find.
            for _ in 0..zeros {
                let r = random_mat(&mut g, 1, 2);
                let i = ((r[(0, 0)] + 1.0) * 0.5 * n as f64) as usize % n;
                let j = ((r[(0, 1)] + 1.0) * 0.5 * n as f64) as usize % n;
                a[(i, j)] = 0.0;
            }
            let b = balance(a.as_ref(), BalanceJob::Both).unwrap();
            let recon = b.similarity() * &b.a * b.similarity_inverse();
            prop_assert!(testkit::approx::max_abs_diff(recon.as_ref(), a.as_ref()).0 == 0.0);
            for j in 0..n {
                for i in j + 1..n {
                    if j < b.ilo || i >= b.ihi {
                        prop_assert!(b.a[(i, j)] == 0.0);
                    }
                }
            }
        }
    }
}
