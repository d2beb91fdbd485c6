//! Complex Schur form by the single-shift QR algorithm, and its reordering,
//! $$A = Z T Z^H,\qquad Z^H Z = I,\quad T \text{ upper triangular}.$$
//!
//! Method: Householder reduction to Hessenberg form (faer), then implicit single-shift QR
//! sweeps with Wilkinson shifts, chased by Givens rotations (Golub & Van Loan,
//! *Matrix Computations*, 4th ed., §7.5.2 and Alg. 7.5.1 in complex arithmetic; LAPACK
//! `zlahqr`), with Ahues–Tisseur deflation and exceptional shifts after 10 and 20 sweeps
//! without deflation. Reordering swaps adjacent diagonal entries with one Givens rotation each
//! (LAPACK `ztrexc`; Bai & Demmel 1993 in the 1×1 case), which is always stable.

use super::hessenberg::hessenberg_with_q;
use crate::LinalgError;
use crate::tol;
use faer::{Mat, MatRef, c64};

/// Sweeps allowed per deflated eigenvalue: `MAX_SWEEPS_FACTOR · max(10, n)` (as `zlahqr`).
const MAX_SWEEPS_FACTOR: usize = 30;

/// An exceptional shift is used after this many sweeps without deflation.
const EXCEPTIONAL_INTERVAL: usize = 10;

/// Exceptional shift `h(k,k) + DAT1·|Re h(k,k−1)|` (LAPACK `zlahqr`'s `DAT1 = 3/4`).
const EXCEPTIONAL_DAT1: f64 = 0.75;

/// Name used in [`LinalgError::NoConvergence`].
const WHAT: &str = "complex Schur form (single-shift QR)";

/// Complex Schur decomposition `A = Z T Zᴴ` with `Z` unitary and `T` upper triangular.
#[derive(Debug, Clone, PartialEq)]
pub struct ComplexSchur {
    /// Upper triangular Schur factor `T` (`n×n`); its diagonal holds the eigenvalues.
    pub t: Mat<c64>,
    /// Unitary Schur vectors `Z` (`n×n`).
    pub z: Mat<c64>,
}

impl ComplexSchur {
    /// Eigenvalues in diagonal order.
    pub fn eigenvalues(&self) -> Vec<c64> {
        (0..self.t.nrows()).map(|i| self.t[(i, i)]).collect()
    }

    /// Relative backward error `‖A − Z T Zᴴ‖_F / ‖A‖_F` (absolute if `A = 0`).
    ///
    /// # Errors
    /// [`LinalgError::DimensionMismatch`] if `a` is not `n×n`.
    pub fn backward_error(&self, a: MatRef<'_, c64>) -> Result<f64, LinalgError> {
        let n = self.t.nrows();
        if a.nrows() != n || a.ncols() != n {
            return Err(LinalgError::DimensionMismatch {
                what: "ComplexSchur::backward_error",
                detail: format!("A is {}×{} but T is {n}×{n}", a.nrows(), a.ncols()),
            });
        }
        let r = &self.z * &self.t * self.z.adjoint() - a;
        let na = a.norm_l2();
        let nr = r.norm_l2();
        Ok(if na > 0.0 { nr / na } else { nr })
    }

    /// Departure from unitarity `‖ZᴴZ − I‖_F`.
    pub fn orthogonality_error(&self) -> f64 {
        let n = self.z.ncols();
        (self.z.adjoint() * &self.z - Mat::<c64>::identity(n, n)).norm_l2()
    }
}

fn check_complex_input(a: MatRef<'_, c64>) -> Result<(), LinalgError> {
    if a.nrows() != a.ncols() {
        return Err(LinalgError::NotSquare { what: "A", rows: a.nrows(), cols: a.ncols() });
    }
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if !(a[(i, j)].re.is_finite() && a[(i, j)].im.is_finite()) {
                return Err(LinalgError::NonFinite { what: "A", row: i, col: j });
            }
        }
    }
    Ok(())
}

/// Computes the complex Schur decomposition `A = Z T Zᴴ`.
///
/// # Arguments
/// * `a` — complex `n×n` matrix (a real matrix can be passed as `c64` entries to get a
///   triangular `T` instead of the quasi-triangular real form).
///
/// # Tolerances
/// [`crate::tol::SCHUR_DEFLATION`], [`crate::tol::schur_underflow_floor`].
///
/// # Errors
/// * [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] for bad input.
/// * [`LinalgError::NoConvergence`] if an eigenvalue needs more than `30·max(10, n)` sweeps.
///
/// # Method
/// Single-shift implicit QR with Wilkinson shifts on faer's Hessenberg form (LAPACK
/// `zlahqr`); see the module documentation.
///
/// # Numerical aspects
/// Backward stable: [`ComplexSchur::backward_error`] is `O(n·ε)`.
///
/// # Example
/// ```
/// use faer::{Mat, c64};
/// // Rotation generator: eigenvalues ±i.
/// let a = Mat::<c64>::from_fn(2, 2, |i, j| match (i, j) {
///     (0, 1) => c64::new(1.0, 0.0),
///     (1, 0) => c64::new(-1.0, 0.0),
///     _ => c64::new(0.0, 0.0),
/// });
/// let s = linalg::schur::complex_schur(a.as_ref()).unwrap();
/// assert!(s.t[(1, 0)].norm() == 0.0);
/// assert!(s.eigenvalues().iter().all(|l| (l.norm() - 1.0).abs() < 1e-14 && l.re.abs() < 1e-14));
/// ```
#[doc(alias = "zgees")]
pub fn complex_schur(a: MatRef<'_, c64>) -> Result<ComplexSchur, LinalgError> {
    check_complex_input(a)?;
    let (mut t, mut z) = hessenberg_with_q(a);
    single_shift_qr(&mut t, &mut z)?;
    Ok(ComplexSchur { t, z })
}

fn cabs1(x: c64) -> f64 {
    x.re.abs() + x.im.abs()
}

/// Complex Givens rotation `G = [[c, s], [−s̄, c]]` (c real) with `G·(f, g)ᵀ = (r, 0)ᵀ`.
fn givens(f: c64, g: c64) -> (f64, c64, c64) {
    let zero = c64::new(0.0, 0.0);
    if g == zero {
        return (1.0, zero, f);
    }
    let gn = g.norm();
    if f == zero {
        return (0.0, g.conj() / gn, c64::new(gn, 0.0));
    }
    let fnorm = f.norm();
    let norm = fnorm.hypot(gn);
    let phase = f / fnorm;
    (fnorm / norm, phase * g.conj() / norm, phase * norm)
}

/// Rows `k, k+1` of `x`, columns `cols`: `← G·rows`.
fn rot_rows(x: &mut Mat<c64>, k: usize, cols: std::ops::Range<usize>, c: f64, s: c64) {
    for j in cols {
        let (a, b) = (x[(k, j)], x[(k + 1, j)]);
        x[(k, j)] = a * c + s * b;
        x[(k + 1, j)] = b * c - s.conj() * a;
    }
}

/// Columns `k, k+1` of `x`, rows `0..rows`: `← cols·Gᴴ`.
fn rot_cols(x: &mut Mat<c64>, k: usize, rows: usize, c: f64, s: c64) {
    for i in 0..rows {
        let (a, b) = (x[(i, k)], x[(i, k + 1)]);
        x[(i, k)] = a * c + b * s.conj();
        x[(i, k + 1)] = b * c - a * s;
    }
}

/// Reduces the upper Hessenberg `h` to upper triangular form in place, `z ← z·Q`.
fn single_shift_qr(h: &mut Mat<c64>, z: &mut Mat<c64>) -> Result<usize, LinalgError> {
    let n = h.nrows();
    let ulp = tol::SCHUR_DEFLATION;
    let smlnum = tol::schur_underflow_floor(n);
    let itmax = MAX_SWEEPS_FACTOR * n.max(10);
    let mut total = 0usize;
    let mut end = n;
    while end > 0 {
        let ihi = end - 1;
        let mut its = 0usize;
        loop {
            let l = deflate(h, ihi, ulp, smlnum);
            if l == ihi {
                break;
            }
            if its >= itmax {
                return Err(LinalgError::NoConvergence { what: WHAT, iterations: total });
            }
            its += 1;
            total += 1;
            let mu = if its % (2 * EXCEPTIONAL_INTERVAL) == EXCEPTIONAL_INTERVAL {
                h[(l, l)] + EXCEPTIONAL_DAT1 * h[(l + 1, l)].re.abs()
            } else if its.is_multiple_of(2 * EXCEPTIONAL_INTERVAL) {
                h[(ihi, ihi)] + EXCEPTIONAL_DAT1 * h[(ihi, ihi - 1)].re.abs()
            } else {
                wilkinson_shift(h, ihi)
            };
            sweep(h, z, l, ihi, mu);
        }
        end = ihi;
    }
    Ok(total)
}

/// Eigenvalue of the trailing 2×2 of the active block closer to `h(ihi, ihi)`.
fn wilkinson_shift(h: &Mat<c64>, ihi: usize) -> c64 {
    let (a, b, c, d) = (h[(ihi - 1, ihi - 1)], h[(ihi - 1, ihi)], h[(ihi, ihi - 1)], h[(ihi, ihi)]);
    let s = cabs1(a) + cabs1(b) + cabs1(c) + cabs1(d);
    if s == 0.0 {
        return d;
    }
    let (a, b, c, d) = (a / s, b / s, c / s, d / s);
    let half = (a - d) * 0.5;
    let disc = (half * half + b * c).sqrt();
    // Eigenvalues d + half ± disc; pick the one closer to d (smaller |half ± disc|).
    let r1 = half + disc;
    let r2 = half - disc;
    let r = if r1.norm() <= r2.norm() { r1 } else { r2 };
    (d + r) * s
}

/// As the real version: finds a negligible `h(k, k−1)`, zeroes it and returns `k` (or 0).
fn deflate(h: &mut Mat<c64>, ihi: usize, ulp: f64, smlnum: f64) -> usize {
    let mut k = ihi;
    while k > 0 {
        let sub = cabs1(h[(k, k - 1)]);
        if sub <= smlnum {
            break;
        }
        let mut tst = cabs1(h[(k - 1, k - 1)]) + cabs1(h[(k, k)]);
        if tst == 0.0 {
            if k >= 2 {
                tst += cabs1(h[(k - 1, k - 2)]);
            }
            if k < ihi {
                tst += cabs1(h[(k + 1, k)]);
            }
        }
        if sub <= ulp * tst {
            let sup = cabs1(h[(k - 1, k)]);
            let ab = sub.max(sup);
            let ba = sub.min(sup);
            let dkk = cabs1(h[(k, k)]);
            let diff = cabs1(h[(k - 1, k - 1)] - h[(k, k)]);
            let aa = dkk.max(diff);
            let bb = dkk.min(diff);
            let s = aa + ab;
            if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                break;
            }
        }
        k -= 1;
    }
    if k > 0 {
        h[(k, k - 1)] = c64::new(0.0, 0.0);
    }
    k
}

/// One implicit single-shift sweep on the active block `l..=ihi`, applied to all of `h`/`z`.
fn sweep(h: &mut Mat<c64>, z: &mut Mat<c64>, l: usize, ihi: usize, mu: c64) {
    let n = h.nrows();
    let zr = z.nrows();
    for k in l..ihi {
        let (f, g) = if k == l {
            (h[(l, l)] - mu, h[(l + 1, l)])
        } else {
            (h[(k, k - 1)], h[(k + 1, k - 1)])
        };
        let (c, s, r) = givens(f, g);
        if k > l {
            h[(k, k - 1)] = r;
            h[(k + 1, k - 1)] = c64::new(0.0, 0.0);
        }
        rot_rows(h, k, k..n, c, s);
        rot_cols(h, k, (k + 2).min(ihi) + 1, c, s);
        rot_cols(z, k, zr, c, s);
    }
}

/// Swaps the diagonal entries `k` and `k+1` of the upper triangular `t` by a unitary
/// rotation, also applied to the Schur vectors (`z ← z·Gᴴ`).
///
/// # Errors
/// [`LinalgError::NotSquare`] / [`LinalgError::DimensionMismatch`] if `t` is not square, `z`
/// has not `n` columns or `k + 1 ≥ n`.
///
/// # Method
/// The rotation maps the eigenvector `(t₁₂, t₂₂ − t₁₁)` of `t₂₂` onto `e₁` (LAPACK `ztrexc`);
/// this is always backward stable, so no swap is ever rejected.
#[doc(alias = "ztrexc")]
pub fn swap_adjacent_complex(
    t: &mut Mat<c64>,
    z: &mut Mat<c64>,
    k: usize,
) -> Result<(), LinalgError> {
    let n = t.nrows();
    if t.ncols() != n {
        return Err(LinalgError::NotSquare { what: "T", rows: n, cols: t.ncols() });
    }
    if z.ncols() != n || k + 1 >= n {
        return Err(LinalgError::DimensionMismatch {
            what: "swap_adjacent_complex",
            detail: format!(
                "Z is {}×{}, T is {n}×{n}, and entries {k}, {} are to be swapped",
                z.nrows(),
                z.ncols(),
                k + 1
            ),
        });
    }
    let (t11, t22) = (t[(k, k)], t[(k + 1, k + 1)]);
    let (c, s, _) = givens(t[(k, k + 1)], t22 - t11);
    rot_rows(t, k, k..n, c, s);
    rot_cols(t, k, k + 2, c, s);
    let zr = z.nrows();
    rot_cols(z, k, zr, c, s);
    t[(k, k)] = t22;
    t[(k + 1, k + 1)] = t11;
    t[(k + 1, k)] = c64::new(0.0, 0.0);
    Ok(())
}

/// Reorders the complex Schur form `s` so that the eigenvalues chosen by `select` lead;
/// returns their number `m` (the first `m` columns of `Z` span the corresponding invariant
/// subspace). `select` is evaluated once per eigenvalue, before reordering.
///
/// # Errors
/// [`LinalgError::NotSquare`] / [`LinalgError::DimensionMismatch`] if `t` is not square or
/// `z` has not as many columns as `t`.
///
/// # Method
/// LAPACK `ztrsen`: every selected eigenvalue is moved up by [`swap_adjacent_complex`].
#[doc(alias = "ztrsen")]
pub fn reorder_complex_schur(
    s: &mut ComplexSchur,
    select: impl Fn(c64) -> bool,
) -> Result<usize, LinalgError> {
    let n = s.t.nrows();
    if s.t.ncols() != n {
        return Err(LinalgError::NotSquare { what: "T", rows: n, cols: s.t.ncols() });
    }
    if s.z.ncols() != n {
        return Err(LinalgError::DimensionMismatch {
            what: "reorder_complex_schur",
            detail: format!("Z is {}×{} but T is {n}×{n}", s.z.nrows(), s.z.ncols()),
        });
    }
    let selected: Vec<bool> = (0..n).map(|i| select(s.t[(i, i)])).collect();
    let mut m = 0usize;
    for (i, &sel) in selected.iter().enumerate() {
        if sel {
            for k in (m..i).rev() {
                swap_adjacent_complex(&mut s.t, &mut s.z, k)?;
            }
            m += 1;
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use testkit::strategies::{jordan, random_mat, rng, with_spectrum};

    const TOL: f64 = 1e-12;

    fn to_c(a: &Mat<f64>) -> Mat<c64> {
        Mat::from_fn(a.nrows(), a.ncols(), |i, j| c64::new(a[(i, j)], 0.0))
    }

    fn random_cmat(seed: u64, n: usize) -> Mat<c64> {
        let mut r = rng(seed);
        let re = random_mat(&mut r, n, n);
        let im = random_mat(&mut r, n, n);
        Mat::from_fn(n, n, |i, j| c64::new(re[(i, j)], im[(i, j)]))
    }

    #[track_caller]
    fn check(a: &Mat<c64>, s: &ComplexSchur) {
        let n = a.nrows();
        let scale = n.max(1) as f64;
        assert!(
            s.orthogonality_error() <= TOL * scale,
            "‖ZᴴZ − I‖ = {:e}",
            s.orthogonality_error()
        );
        let be = s.backward_error(a.as_ref()).unwrap();
        assert!(be <= TOL * scale, "backward error {be:e}, n = {n}");
        for j in 0..n {
            for i in j + 1..n {
                assert_eq!(s.t[(i, j)], c64::new(0.0, 0.0), "T({i},{j}) not zero");
            }
        }
    }

    #[track_caller]
    fn same_spectrum(a: &[c64], b: &[c64], tol: f64) {
        assert_eq!(a.len(), b.len());
        let mut used = vec![false; b.len()];
        for x in a {
            let (k, d) = b
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, y)| (k, (x - y).norm()))
                .min_by(|p, q| p.1.total_cmp(&q.1))
                .unwrap();
            assert!(d <= tol, "eigenvalue {x} unmatched ({d:e})");
            used[k] = true;
        }
    }

    #[test]
    fn random_sizes() {
        for n in [0usize, 1, 2, 3, 10, 50, 128] {
            let a = random_cmat(n as u64 + 100, n);
            let s = complex_schur(a.as_ref()).unwrap();
            check(&a, &s);
            same_spectrum(&s.eigenvalues(), &a.eigenvalues().unwrap(), 1e-9);
        }
    }

    #[test]
    fn real_input_special_matrices() {
        let mut r = rng(12);
        let a = with_spectrum(&mut r, &[1.0, -2.0], &[(0.0, 1.0), (0.5, 2.0)]);
        let s = complex_schur(to_c(&a).as_ref()).unwrap();
        check(&to_c(&a), &s);
        let expect = [
            c64::new(1.0, 0.0),
            c64::new(-2.0, 0.0),
            c64::new(0.0, 1.0),
            c64::new(0.0, -1.0),
            c64::new(0.5, 2.0),
            c64::new(0.5, -2.0),
        ];
        same_spectrum(&s.eigenvalues(), &expect, 1e-10);
        for m in [Mat::<c64>::zeros(4, 4), Mat::<c64>::identity(3, 3)] {
            let s = complex_schur(m.as_ref()).unwrap();
            check(&m, &s);
        }
        let j = to_c(&jordan(&mut r, 6, -0.3));
        let s = complex_schur(j.as_ref()).unwrap();
        check(&j, &s);
        let mean: c64 = s.eigenvalues().iter().sum::<c64>() / 6.0;
        assert!((mean - c64::new(-0.3, 0.0)).norm() < 1e-12);
        // Upper triangular input stays (numerically) itself.
        let mut u = random_cmat(13, 5);
        for j in 0..5 {
            for i in j + 1..5 {
                u[(i, j)] = c64::new(0.0, 0.0);
            }
        }
        let s = complex_schur(u.as_ref()).unwrap();
        check(&u, &s);
        same_spectrum(&s.eigenvalues(), &(0..5).map(|i| u[(i, i)]).collect::<Vec<_>>(), 1e-13);
    }

    #[test]
    fn bad_input() {
        let a = Mat::<c64>::zeros(3, 2);
        assert_eq!(
            complex_schur(a.as_ref()),
            Err(LinalgError::NotSquare { what: "A", rows: 3, cols: 2 })
        );
        let mut b = Mat::<c64>::identity(2, 2);
        b[(0, 1)] = c64::new(0.0, f64::NAN);
        assert_eq!(
            complex_schur(b.as_ref()),
            Err(LinalgError::NonFinite { what: "A", row: 0, col: 1 })
        );
        let mut t = Mat::<c64>::identity(2, 2);
        let mut z = Mat::<c64>::identity(2, 2);
        assert!(matches!(
            swap_adjacent_complex(&mut t, &mut z, 1),
            Err(LinalgError::DimensionMismatch { .. })
        ));
        let mut s = ComplexSchur { t: Mat::zeros(2, 2), z: Mat::zeros(3, 3) };
        assert!(matches!(
            reorder_complex_schur(&mut s, |_| true),
            Err(LinalgError::DimensionMismatch { .. })
        ));
    }

    #[track_caller]
    fn check_reorder(a: &Mat<c64>, select: impl Fn(c64) -> bool + Copy) {
        let mut s = complex_schur(a.as_ref()).unwrap();
        let before = s.eigenvalues();
        let expect_m = before.iter().filter(|l| select(**l)).count();
        let m = reorder_complex_schur(&mut s, select).unwrap();
        assert_eq!(m, expect_m);
        check(a, &s);
        for (k, l) in s.eigenvalues().iter().enumerate() {
            assert_eq!(select(*l), k < m, "eigenvalue {l} at {k}, m = {m}");
        }
        same_spectrum(&s.eigenvalues(), &before, 1e-10);
        let n = a.nrows();
        let z1 = s.z.as_ref().subcols(0, m);
        let t11 = s.t.as_ref().submatrix(0, 0, m, m);
        let res = (a * z1 - z1 * t11).norm_l2();
        assert!(res <= TOL * n.max(1) as f64 * a.norm_l2().max(1.0), "invariance {res:e}");
    }

    #[test]
    fn reorder_selections() {
        for n in [1usize, 2, 7, 40] {
            let a = random_cmat(200 + n as u64, n);
            check_reorder(&a, |l| l.re < 0.0);
            check_reorder(&a, |l| l.im > 0.0);
            check_reorder(&a, |l| l.norm() < 0.5);
            check_reorder(&a, |_| true);
            check_reorder(&a, |_| false);
        }
        // Equal eigenvalues: the swap is a no-op rotation but must stay valid.
        let mut r = rng(14);
        let j = to_c(&jordan(&mut r, 4, 1.0));
        check_reorder(&j, |l| l.im >= 0.0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        #[test]
        fn prop_random(seed in any::<u64>(), n in 1usize..=14) {
            let a = random_cmat(seed, n);
            let s = complex_schur(a.as_ref()).unwrap();
            check(&a, &s);
            same_spectrum(&s.eigenvalues(), &a.eigenvalues().unwrap(), 1e-8);
            check_reorder(&a, |l| l.re < 0.0);
        }

        #[test]
        fn prop_clustered(seed in any::<u64>(), n in 2usize..=8) {
            let mut r = rng(seed);
            let real: Vec<f64> = (0..n).map(|k| 0.5 + 1e-7 * k as f64).collect();
            let a = to_c(&with_spectrum(&mut r, &real, &[(0.5, 1e-7)]));
            let s = complex_schur(a.as_ref()).unwrap();
            check(&a, &s);
            check_reorder(&a, |l| l.re < 0.5);
        }
    }
}
