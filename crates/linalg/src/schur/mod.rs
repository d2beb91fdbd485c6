//! Real and complex Schur forms and their reordering.
//!
//! * [`real_schur`] — $A = Z T Z^\top$ with `Z` orthogonal and `T` quasi-upper-triangular
//!   (LAPACK `dgees`): faer's Householder Hessenberg reduction followed by our own Francis
//!   double-shift implicit QR ([`francis`](self) module, Francis 1962 / LAPACK `dlahqr`) or,
//!   from order [`MULTISHIFT_CROSSOVER`] on, the small-bulge multishift QR with aggressive
//!   early deflation ([`multishift`](self) and [`aed`](self) modules, Braman, Byers &
//!   Mathias 2002 / LAPACK `dlaqr0`), with 2×2 blocks in LAPACK standard form
//!   ([`standardize`](self) module, `dlanv2`). [`real_schur_with`] picks the kernel.
//! * [`reorder_real_schur`] / [`swap_adjacent_blocks`] — moving selected eigenvalues to the
//!   leading block by direct swaps of adjacent blocks (Bai & Demmel 1993; LAPACK
//!   `dtrexc`/`dtrsen`), for order ≥ 200 in diagonal windows whose accumulated swaps update
//!   the rest of `T` and `Z` by matrix–matrix products (Kressner 2006), and
//!   [`ordered_real_schur`] combining both.
//! * [`complex_schur`] — $A = Z T Z^H$ with `Z` unitary and `T` upper triangular, by the
//!   single-shift complex QR algorithm (LAPACK `zlahqr`), and [`reorder_complex_schur`] by
//!   Givens swaps of adjacent diagonal entries (LAPACK `ztrexc`/`ztrsen`).
//! * Route choice: the QZ algorithm on `(A, I)` through faer's `gevd::qz_real` was measured
//!   against the Francis QR (test-only `via_qz` module, `timing_francis_vs_qz`, release
//!   build): Francis 1.0 / 4.2 / 28 ms for n = 50 / 100 / 200 with backward error ≤ 9e-15,
//!   QZ 1.1 / 6000+ / 44 ms with backward error up to 1.5e-11 (faer's QZ stalls for
//!   n ≈ 75–100), so [`real_schur`] uses Francis QR. (Those Francis times are of the first
//!   kernel; the column-slice kernel measures 2.6–3.0 / 15 / 115 ms for random n = 100 / 200 /
//!   400, `RAYON_NUM_THREADS=1 cargo run --release -p linalg --example schur_timing`; the
//!   multishift kernel against it: `--example schur_kernels`, see [`MULTISHIFT_CROSSOVER`].)
//! * Selectors for the common cases: [`stable_continuous`], [`stable_discrete`],
//!   [`unstable_continuous`], [`unstable_discrete`].
//!
//! All transformations are orthogonal (unitary), so every factorisation here is backward
//! stable: the computed `Z`, `T` are the exact Schur form of `A + E` with `‖E‖ = O(ε‖A‖)`.

mod aed;
mod complex;
mod francis;
mod hamiltonian_eig;
mod hessenberg;
mod multishift;
mod reorder;
mod standardize;
#[cfg(test)]
mod via_qz;

pub use complex::{ComplexSchur, complex_schur, reorder_complex_schur, swap_adjacent_complex};
pub use hamiltonian_eig::{
    HamiltonianEigenvalues, hamiltonian_eigenvalues, hessenberg_eigenvalues,
};
pub use reorder::{reorder_real_schur, swap_adjacent_blocks};

use crate::LinalgError;
use crate::error::{check_finite, check_square};
use faer::{Mat, MatRef, c64};

/// Real Schur decomposition `A = Z T Zᵀ`.
///
/// `T` is quasi-upper-triangular: 1×1 diagonal blocks hold real eigenvalues, 2×2 blocks hold
/// complex-conjugate pairs in LAPACK standard form `[[a, b], [c, a]]` with `b·c < 0` (the
/// eigenvalues are `a ± i·√(−bc)`). `Z` is orthogonal.
#[derive(Debug, Clone, PartialEq)]
pub struct RealSchur {
    /// The quasi-upper-triangular Schur factor `T` (`n×n`).
    pub t: Mat<f64>,
    /// The orthogonal Schur vectors `Z` (`n×n`).
    pub z: Mat<f64>,
}

impl RealSchur {
    /// Eigenvalues in diagonal order; a 2×2 block contributes `a + iω` then `a − iω` (ω > 0).
    pub fn eigenvalues(&self) -> Vec<c64> {
        let mut out = Vec::with_capacity(self.t.nrows());
        for (start, size) in self.blocks() {
            out.extend(block_eigenvalues(&self.t, start, size));
        }
        out
    }

    /// The diagonal blocks of `T` as `(first row, size)` with size 1 or 2, in diagonal order.
    pub fn blocks(&self) -> Vec<(usize, usize)> {
        blocks_of(&self.t)
    }

    /// Relative backward error `‖A − Z T Zᵀ‖_F / ‖A‖_F` (the absolute error if `A = 0`).
    /// Costs two matrix products; `a` must be the matrix that was factorised.
    ///
    /// # Errors
    /// [`LinalgError::DimensionMismatch`] if `a` is not `n×n`.
    pub fn backward_error(&self, a: MatRef<'_, f64>) -> Result<f64, LinalgError> {
        let n = self.t.nrows();
        if a.nrows() != n || a.ncols() != n {
            return Err(LinalgError::DimensionMismatch {
                what: "RealSchur::backward_error",
                detail: format!("A is {}×{} but T is {n}×{n}", a.nrows(), a.ncols()),
            });
        }
        let r = &self.z * &self.t * self.z.transpose() - a;
        let na = a.norm_l2();
        let nr = r.norm_l2();
        Ok(if na > 0.0 { nr / na } else { nr })
    }

    /// Departure from orthogonality `‖ZᵀZ − I‖_F`.
    pub fn orthogonality_error(&self) -> f64 {
        let n = self.z.ncols();
        (self.z.transpose() * &self.z - Mat::<f64>::identity(n, n)).norm_l2()
    }
}

/// Computes the real Schur decomposition `A = Z T Zᵀ`.
///
/// # Arguments
/// * `a` — real `n×n` matrix (`n = 0` gives empty factors).
///
/// # Tolerances
/// Deflation uses [`crate::tol::SCHUR_DEFLATION`] and [`crate::tol::schur_underflow_floor`];
/// 2×2 standardisation uses [`crate::tol::SCHUR_STANDARD_SPLIT`].
///
/// # Errors
/// * [`LinalgError::NotSquare`] if `a` is not square.
/// * [`LinalgError::NonFinite`] if `a` has a NaN or infinite entry.
/// * [`LinalgError::NoConvergence`] if a block needs more than `30·max(10, n)` QR sweeps
///   (not observed in practice; LAPACK `dhseqr` INFO > 0).
///
/// # Method
/// Householder reduction to Hessenberg form (faer), then the Francis double-shift implicit
/// QR algorithm with Ahues–Tisseur deflation and exceptional shifts (Francis 1962;
/// Golub & Van Loan, 4th ed., §7.5; LAPACK `dlahqr`), then standardisation of the 2×2 blocks
/// (LAPACK `dlanv2`).
///
/// # Numerical aspects
/// Backward stable: [`RealSchur::backward_error`] is a small multiple of `n·ε` and
/// [`RealSchur::orthogonality_error`] of `√n·ε`. Eigenvalues themselves can be much less
/// accurate when ill-conditioned (e.g. Jordan blocks, error `~ε^{1/k}`).
///
/// # Example
/// ```
/// use faer::mat;
/// let a = mat![[0.0, 1.0], [-2.0, -3.0]];
/// let s = linalg::schur::real_schur(a.as_ref()).unwrap();
/// let mut ev: Vec<f64> = s.eigenvalues().iter().map(|l| l.re).collect();
/// ev.sort_by(f64::total_cmp);
/// assert!((ev[0] + 2.0).abs() < 1e-12 && (ev[1] + 1.0).abs() < 1e-12);
/// assert!(s.backward_error(a.as_ref()).unwrap() < 1e-14);
/// ```
#[doc(alias = "gees")]
#[doc(alias = "schur")]
pub fn real_schur(a: MatRef<'_, f64>) -> Result<RealSchur, LinalgError> {
    real_schur_with(a, QrKernel::Auto)
}

/// The QR iteration used by [`real_schur_with`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QrKernel {
    /// [`QrKernel::Multishift`] for matrices of order at least
    /// [`MULTISHIFT_CROSSOVER`], [`QrKernel::DoubleShift`] below (what [`real_schur`] does).
    #[default]
    Auto,
    /// Francis double-shift QR (LAPACK `dlahqr`), for every block.
    DoubleShift,
    /// Small-bulge multishift QR with aggressive early deflation (Braman, Byers & Mathias
    /// 2002; LAPACK `dlaqr0`) on every active block of order ≥ 4; the double-shift kernel
    /// only finishes blocks smaller than that and computes the deflation windows' Schur
    /// forms. Meant for cross-checks and timing: on small matrices it is slower.
    Multishift,
}

/// Order from which [`QrKernel::Auto`] uses the multishift QR.
///
/// Session 5 (with the small active blocks of the multishift driver finished on a copy by
/// matrix–matrix updates): on CARE Hamiltonians of the peer benchmark's shape
/// (`riccati/examples/care_stages.rs`, release, one thread) the multishift kernel executes
/// 1.18× the instructions of the double-shift kernel at order 100, 1.01 at 120, 0.85 at 150,
/// 0.89 at 180 and 0.84 at 200 (`valgrind --tool=callgrind`, deterministic; the machine was
/// too loaded for stable wall-clock medians), and the best-of-60 wall-clock times agree
/// (1.06 at 120, 0.91 at 150, 0.94 at 180, 0.91 at 200); without Schur vectors
/// ([`real_schur_eigenvalues`]) the ratio at 200 is 0.77. Earlier measurement
/// (`examples/schur_kernels.rs`, loaded machine): 1.6–1.9 at n = 100, 0.84–1.15 at 200,
/// 0.43–0.96 at 300, 0.5–0.7 at 400, 0.33–0.66 at 800. LAPACK switches at `NMIN = 75`.
/// Inside the multishift driver, active blocks below [`multishift`](self)'s `NMIN = 75`
/// are finished by the double-shift kernel.
pub const MULTISHIFT_CROSSOVER: usize = 150;

/// Order from which the eigenvalue-only QR iterations ([`real_schur_eigenvalues`] and the
/// Hamiltonian eigenvalue routines) use the multishift QR; below it, the double-shift kernel.
///
/// Higher than [`MULTISHIFT_CROSSOVER`] because of one measurement that contradicts the
/// instruction counts quoted there: `statespace::hinfnorm` on the peer benchmark's
/// n = 100 system (`bench/compare.py`, quiet machine, 2026-12-25) took 14.3 ms with the
/// order-200 eigenvalue problems on the multishift kernel and 7.0 ms with them on the
/// double-shift kernel (n = 200: 34.7 against 40.0 ms, orders 200–400; n = 50 unchanged).
/// Which of its eigenvalue problems is slower on the multishift kernel was not found; 250
/// is the crossover all eigenvalue-only callers had before session 5.
pub const EIGENVALUES_MULTISHIFT_CROSSOVER: usize = 250;

/// [`real_schur`] with a choice of QR iteration. All kernels are backward stable and return
/// the same kind of form (standardised 2×2 blocks); the eigenvalue order on the diagonal
/// may differ between kernels.
///
/// # Errors
/// Those of [`real_schur`].
///
/// # Example
/// ```
/// use linalg::schur::{QrKernel, real_schur_with};
/// let a = faer::Mat::<f64>::from_fn(6, 6, |i, j| 1.0 / (1.0 + i as f64 + 2.0 * j as f64));
/// let s = real_schur_with(a.as_ref(), QrKernel::Multishift).unwrap();
/// assert!(s.backward_error(a.as_ref()).unwrap() < 1e-14);
/// ```
pub fn real_schur_with(a: MatRef<'_, f64>, kernel: QrKernel) -> Result<RealSchur, LinalgError> {
    check_square("A", a)?;
    check_finite("A", a)?;
    let (mut t, mut z) = hessenberg::hessenberg_with_q(a);
    match kernel {
        QrKernel::Auto if a.nrows() < MULTISHIFT_CROSSOVER => francis::francis_qr(&mut t, &mut z)?,
        QrKernel::Auto => multishift::multishift_qr(&mut t, &mut z, multishift::MULTISHIFT_MIN)?,
        QrKernel::DoubleShift => francis::francis_qr(&mut t, &mut z)?,
        QrKernel::Multishift => multishift::multishift_qr(&mut t, &mut z, 4)?,
    };
    Ok(RealSchur { t, z })
}

/// Eigenvalues of `A` from its real Schur form, without the Schur vectors.
///
/// The same computation as [`real_schur`] (same Hessenberg form, same QR kernel, same
/// shifts and deflations, so the same `T` and the same eigenvalues in the same order, bit
/// for bit) but neither the Hessenberg transform nor the QR transformations are
/// accumulated, which roughly halves the work.
///
/// # Errors
/// Those of [`real_schur`].
///
/// # Example
/// ```
/// let a = faer::mat![[0.0, 1.0], [-2.0, -3.0]];
/// let mut ev: Vec<f64> =
///     linalg::schur::real_schur_eigenvalues(a.as_ref()).unwrap().iter().map(|l| l.re).collect();
/// ev.sort_by(f64::total_cmp);
/// assert!((ev[0] + 2.0).abs() < 1e-12 && (ev[1] + 1.0).abs() < 1e-12);
/// ```
#[doc(alias = "hseqr")]
pub fn real_schur_eigenvalues(a: MatRef<'_, f64>) -> Result<Vec<c64>, LinalgError> {
    check_square("A", a)?;
    check_finite("A", a)?;
    let n = a.nrows();
    let mut t = hessenberg::hessenberg_only(a);
    // A Z with no rows: every update of the Schur vectors is empty.
    let mut z = Mat::<f64>::zeros(0, n);
    if n < EIGENVALUES_MULTISHIFT_CROSSOVER {
        francis::francis_qr(&mut t, &mut z)?;
    } else {
        multishift::multishift_qr(&mut t, &mut z, multishift::MULTISHIFT_MIN)?;
    }
    let mut out = Vec::with_capacity(n);
    for (start, size) in blocks_of(&t) {
        out.extend(block_eigenvalues(&t, start, size));
    }
    Ok(out)
}

/// Real Schur decomposition with the eigenvalues chosen by `select` leading: returns the form
/// and `m`, the dimension of the selected invariant subspace (spanned by `Z[:, ..m]`).
///
/// # Errors
/// Those of [`real_schur`] and of [`reorder_real_schur`] (`SwapRejected`).
///
/// # Example
/// ```
/// use faer::mat;
/// use linalg::schur::{ordered_real_schur, stable_continuous};
/// let a = mat![[1.0, 2.0, 0.0], [0.0, -1.0, 1.0], [0.0, 0.0, 3.0]];
/// let (s, m) = ordered_real_schur(a.as_ref(), stable_continuous).unwrap();
/// assert_eq!(m, 1);
/// assert!((s.t[(0, 0)] + 1.0).abs() < 1e-12);
/// ```
#[doc(alias = "gees")]
pub fn ordered_real_schur(
    a: MatRef<'_, f64>,
    select: impl Fn(c64) -> bool,
) -> Result<(RealSchur, usize), LinalgError> {
    let mut s = real_schur(a)?;
    let m = reorder_real_schur(&mut s, select)?;
    Ok((s, m))
}

/// Selector: open left half-plane, `Re λ < 0` (continuous-time stable poles).
pub fn stable_continuous(l: c64) -> bool {
    l.re < 0.0
}

/// Selector: open unit disc, `|λ| < 1` (discrete-time stable poles).
pub fn stable_discrete(l: c64) -> bool {
    l.norm() < 1.0
}

/// Selector: closed right half-plane, `Re λ ≥ 0` (complement of [`stable_continuous`]).
pub fn unstable_continuous(l: c64) -> bool {
    !stable_continuous(l)
}

/// Selector: outside the open unit disc, `|λ| ≥ 1` (complement of [`stable_discrete`]).
pub fn unstable_discrete(l: c64) -> bool {
    !stable_discrete(l)
}

/// Size (1 or 2) of the diagonal block of the quasi-triangular `t` starting at row `j`.
pub(crate) fn block_size_at(t: &Mat<f64>, j: usize) -> usize {
    if j + 1 < t.nrows() && t[(j + 1, j)] != 0.0 { 2 } else { 1 }
}

/// The diagonal blocks `(start, size)` of the quasi-triangular `t`.
pub(crate) fn blocks_of(t: &Mat<f64>) -> Vec<(usize, usize)> {
    let n = t.nrows();
    let mut out = Vec::with_capacity(n);
    let mut j = 0;
    while j < n {
        let size = block_size_at(t, j);
        out.push((j, size));
        j += size;
    }
    out
}

/// Eigenvalues of the diagonal block at `start` (positive imaginary part first).
pub(crate) fn block_eigenvalues(t: &Mat<f64>, start: usize, size: usize) -> Vec<c64> {
    if size == 1 {
        return vec![c64::new(t[(start, start)], 0.0)];
    }
    let (a, b, c, d) = (
        t[(start, start)],
        t[(start, start + 1)],
        t[(start + 1, start)],
        t[(start + 1, start + 1)],
    );
    if a == d && b * c < 0.0 {
        let w = b.abs().sqrt() * c.abs().sqrt();
        vec![c64::new(a, w), c64::new(a, -w)]
    } else {
        // Not in standard form (user-supplied T): eigenvalues of the general 2×2.
        let tr = 0.5 * (a + d);
        let disc = 0.25 * (a - d) * (a - d) + b * c;
        if disc >= 0.0 {
            let r = disc.sqrt();
            vec![c64::new(tr + r, 0.0), c64::new(tr - r, 0.0)]
        } else {
            let w = (-disc).sqrt();
            vec![c64::new(tr, w), c64::new(tr, -w)]
        }
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    use super::RealSchur;
    use faer::{Mat, MatRef};

    /// Asserts orthogonality, backward error `≤ tol·n·‖A‖_F`, quasi-triangularity and the
    /// standard form of 2×2 blocks.
    #[track_caller]
    pub(crate) fn check_real_schur(a: MatRef<'_, f64>, s: &RealSchur, tol: f64) {
        let n = a.nrows();
        assert_eq!((s.t.nrows(), s.t.ncols(), s.z.nrows(), s.z.ncols()), (n, n, n, n));
        let scale = n.max(1) as f64;
        let orth = (s.z.transpose() * &s.z - Mat::<f64>::identity(n, n)).norm_l2();
        assert!(orth <= tol * scale, "‖ZᵀZ − I‖ = {orth:e}");
        let na = a.norm_l2().max(f64::MIN_POSITIVE);
        let res = (&s.z * &s.t * s.z.transpose() - a).norm_l2();
        assert!(res <= tol * scale * na, "‖A − ZTZᵀ‖ = {res:e}, ‖A‖ = {na:e}, n = {n}");
        for j in 0..n {
            for i in j + 2..n {
                assert_eq!(s.t[(i, j)], 0.0, "T({i},{j}) below the subdiagonal");
            }
        }
        for j in 0..n.saturating_sub(1) {
            if s.t[(j + 1, j)] != 0.0 {
                assert!(j + 2 >= n || s.t[(j + 2, j + 1)] == 0.0, "adjacent 2×2 blocks at {j}");
                assert_eq!(s.t[(j, j)], s.t[(j + 1, j + 1)], "2×2 block at {j} not standard");
                assert!(s.t[(j, j + 1)] * s.t[(j + 1, j)] < 0.0, "2×2 block at {j} real");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::tests_support::check_real_schur;
    use super::*;
    use proptest::prelude::*;
    use testkit::strategies::{jordan, random_mat, random_orthogonal, rng, with_spectrum};

    const TOL: f64 = 1e-12;

    fn sorted(mut v: Vec<c64>) -> Vec<c64> {
        v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        v
    }

    /// Compares two spectra as multisets with tolerance `tol` (greedy matching).
    #[track_caller]
    pub(super) fn assert_same_spectrum(a: &[c64], b: &[c64], tol: f64) {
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
            assert!(d <= tol, "eigenvalue {x} unmatched (closest distance {d:e})");
            used[k] = true;
        }
    }

    fn faer_eigs(a: &Mat<f64>) -> Vec<c64> {
        a.eigenvalues().unwrap()
    }

    /// `real_schur_eigenvalues` runs the same `T` computation without `Z` as the Schur form
    /// by the same kernel: bitwise equal eigenvalues, on both sides of both crossovers.
    #[test]
    fn eigenvalues_only_match_the_schur_form_bitwise() {
        let mut r = rng(9);
        for n in [0usize, 1, 2, 3, 7, 60, 149, 150, 249, 250, 300] {
            let a = random_mat(&mut r, n, n);
            // From both crossovers on, `real_schur` runs the multishift kernel too.
            let kernel = if n < EIGENVALUES_MULTISHIFT_CROSSOVER {
                QrKernel::DoubleShift
            } else {
                QrKernel::Auto
            };
            let s = real_schur_with(a.as_ref(), kernel).unwrap();
            assert_eq!(real_schur_eigenvalues(a.as_ref()).unwrap(), s.eigenvalues(), "n = {n}");
        }
        assert!(real_schur_eigenvalues(Mat::<f64>::zeros(2, 3).as_ref()).is_err());
    }

    #[test]
    fn random_matrices_of_many_sizes() {
        let mut r = rng(1);
        for n in [0usize, 1, 2, 3, 4, 5, 10, 50, 128] {
            let a = random_mat(&mut r, n, n);
            let s = real_schur(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, TOL);
            assert_same_spectrum(&s.eigenvalues(), &faer_eigs(&a), 1e-9);
            assert!(s.backward_error(a.as_ref()).unwrap() < TOL * n.max(1) as f64);
            assert!(s.orthogonality_error() < TOL * n.max(1) as f64);
        }
    }

    #[test]
    fn exact_complex_pairs_and_known_spectrum() {
        let mut r = rng(2);
        let a = with_spectrum(&mut r, &[2.0, -1.0], &[(0.0, 1.0), (-0.5, 3.0), (1.0, 1e-3)]);
        let s = real_schur(a.as_ref()).unwrap();
        check_real_schur(a.as_ref(), &s, TOL);
        assert_eq!(s.blocks().iter().filter(|b| b.1 == 2).count(), 3);
        let expect = [
            c64::new(2.0, 0.0),
            c64::new(-1.0, 0.0),
            c64::new(0.0, 1.0),
            c64::new(0.0, -1.0),
            c64::new(-0.5, 3.0),
            c64::new(-0.5, -3.0),
            c64::new(1.0, 1e-3),
            c64::new(1.0, -1e-3),
        ];
        assert_same_spectrum(&s.eigenvalues(), &expect, 1e-10);
        // Positive imaginary part first within a block.
        for (start, size) in s.blocks() {
            if size == 2 {
                assert!(s.eigenvalues()[start].im > 0.0);
            }
        }
    }

    #[test]
    fn defective_and_clustered_spectra() {
        let mut r = rng(3);
        for n in [2usize, 5, 12] {
            let a = jordan(&mut r, n, 0.7);
            let s = real_schur(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, TOL);
            // A Jordan block of size n: eigenvalue error ~ ε^{1/n}; check the mean, which
            // is well conditioned.
            let ev = s.eigenvalues();
            let mean: c64 = ev.iter().sum::<c64>() / n as f64;
            assert!((mean - c64::new(0.7, 0.0)).norm() < 1e-12);
        }
        // Clustered: eigenvalues 1 + k·1e-9.
        let real: Vec<f64> = (0..8).map(|k| 1.0 + k as f64 * 1e-9).collect();
        let a = with_spectrum(&mut r, &real, &[(1.0, 1e-9)]);
        let s = real_schur(a.as_ref()).unwrap();
        check_real_schur(a.as_ref(), &s, TOL);
        // The individual eigenvalues of a tight non-normal cluster are ill-conditioned
        // (like a Jordan block); their mean is not.
        let ev = s.eigenvalues();
        let mean: c64 = ev.iter().sum::<c64>() / ev.len() as f64;
        assert!((mean - c64::new(1.0 + 28e-9 / 10.0, 0.0)).norm() < 1e-12, "mean {mean}");
    }

    #[test]
    fn triangular_zero_identity_and_scaled_inputs() {
        let mut r = rng(4);
        let n = 7;
        let mut u = random_mat(&mut r, n, n);
        for j in 0..n {
            for i in j + 1..n {
                u[(i, j)] = 0.0;
            }
        }
        let s = real_schur(u.as_ref()).unwrap();
        check_real_schur(u.as_ref(), &s, TOL);
        assert_same_spectrum(
            &s.eigenvalues(),
            &(0..n).map(|i| c64::new(u[(i, i)], 0.0)).collect::<Vec<_>>(),
            1e-12,
        );
        for m in [Mat::<f64>::zeros(5, 5), Mat::<f64>::identity(6, 6)] {
            let s = real_schur(m.as_ref()).unwrap();
            check_real_schur(m.as_ref(), &s, TOL);
        }
        // Badly scaled entries.
        let q = random_orthogonal(&mut r, 6);
        let a = random_mat(&mut r, 6, 6) * 1e150;
        let a = &q * a * q.transpose();
        let s = real_schur(a.as_ref()).unwrap();
        check_real_schur(a.as_ref(), &s, TOL);
        let a = random_mat(&mut r, 6, 6) * 1e-150;
        let s = real_schur(a.as_ref()).unwrap();
        check_real_schur(a.as_ref(), &s, TOL);
    }

    #[test]
    fn companion_and_permutation_matrices() {
        // Cyclic permutation: eigenvalues are the n-th roots of unity (all on |λ| = 1).
        let n = 9;
        let p = Mat::<f64>::from_fn(n, n, |i, j| if (i + 1) % n == j { 1.0 } else { 0.0 });
        let s = real_schur(p.as_ref()).unwrap();
        check_real_schur(p.as_ref(), &s, TOL);
        for l in s.eigenvalues() {
            assert!((l.norm() - 1.0).abs() < 1e-12);
        }
        // Companion matrix of (x-1)(x-2)(x-3)(x-4).
        let c = faer::mat![
            [10.0, -35.0, 50.0, -24.0],
            [1.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let s = real_schur(c.as_ref()).unwrap();
        check_real_schur(c.as_ref(), &s, TOL);
        let ev = sorted(s.eigenvalues());
        for (k, l) in ev.iter().enumerate() {
            assert!((l - c64::new(k as f64 + 1.0, 0.0)).norm() < 1e-10);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let a = Mat::<f64>::zeros(2, 3);
        assert_eq!(
            real_schur(a.as_ref()),
            Err(LinalgError::NotSquare { what: "A", rows: 2, cols: 3 })
        );
        let mut b = Mat::<f64>::identity(3, 3);
        b[(1, 2)] = f64::NAN;
        assert_eq!(
            real_schur(b.as_ref()),
            Err(LinalgError::NonFinite { what: "A", row: 1, col: 2 })
        );
        b[(1, 2)] = f64::INFINITY;
        assert!(matches!(real_schur(b.as_ref()), Err(LinalgError::NonFinite { .. })));
        assert!(matches!(
            ordered_real_schur(a.as_ref(), stable_continuous),
            Err(LinalgError::NotSquare { .. })
        ));
        let s = real_schur(Mat::<f64>::identity(2, 2).as_ref()).unwrap();
        assert!(matches!(
            s.backward_error(Mat::<f64>::identity(3, 3).as_ref()),
            Err(LinalgError::DimensionMismatch { .. })
        ));
    }

    /// Checks that `s` is a reordered Schur form of `a` whose leading `m` eigenvalues are
    /// exactly the selected ones.
    #[track_caller]
    fn check_reordered(a: &Mat<f64>, s: &RealSchur, m: usize, select: impl Fn(c64) -> bool) {
        check_real_schur(a.as_ref(), s, TOL);
        let ev = s.eigenvalues();
        for (k, l) in ev.iter().enumerate() {
            assert_eq!(select(*l) || select(l.conj()), k < m, "eigenvalue {l} at {k}, m = {m}");
        }
        // m never splits a 2×2 block.
        assert!(m == 0 || m == a.nrows() || s.t[(m, m - 1)] == 0.0);
    }

    #[test]
    fn reorder_stable_first() {
        let mut r = rng(5);
        for n in [1usize, 2, 3, 10, 50] {
            let a = random_mat(&mut r, n, n);
            let before = real_schur(a.as_ref()).unwrap();
            let expect_m = before.eigenvalues().iter().filter(|l| l.re < 0.0).count();
            let (s, m) = ordered_real_schur(a.as_ref(), stable_continuous).unwrap();
            assert_eq!(m, expect_m);
            check_reordered(&a, &s, m, stable_continuous);
            assert_same_spectrum(&s.eigenvalues(), &before.eigenvalues(), 1e-9);
            // Z[:, ..m] spans an invariant subspace: A Z₁ = Z₁ T₁₁.
            let z1 = s.z.as_ref().subcols(0, m);
            let t11 = s.t.as_ref().submatrix(0, 0, m, m);
            let res = (&a * z1 - z1 * t11).norm_l2();
            assert!(res <= TOL * n as f64 * a.norm_l2().max(1.0), "invariance {res:e}");
        }
    }

    #[test]
    fn reorder_discrete_and_extremes() {
        let mut r = rng(6);
        let a =
            with_spectrum(&mut r, &[0.5, 2.0, -0.3, 1.5], &[(0.2, 0.3), (1.0, 1.0), (-0.1, 0.9)]);
        let (s, m) = ordered_real_schur(a.as_ref(), stable_discrete).unwrap();
        assert_eq!(m, 2 + 2 + 2); // 0.5, -0.3 and two stable pairs
        check_reordered(&a, &s, m, stable_discrete);
        let (s, m) = ordered_real_schur(a.as_ref(), unstable_discrete).unwrap();
        assert_eq!(m, 4);
        check_reordered(&a, &s, m, unstable_discrete);
        let (s, m) = ordered_real_schur(a.as_ref(), |_| true).unwrap();
        assert_eq!(m, 10);
        check_real_schur(a.as_ref(), &s, TOL);
        let (s, m) = ordered_real_schur(a.as_ref(), |_| false).unwrap();
        assert_eq!(m, 0);
        check_real_schur(a.as_ref(), &s, TOL);
        // A pair is selected when only one member is.
        let (s, m) = ordered_real_schur(a.as_ref(), |l| l.im > 0.5).unwrap();
        assert_eq!(m, 4);
        check_reordered(&a, &s, m, |l| l.im > 0.5);
        let mut empty = real_schur(Mat::<f64>::zeros(0, 0).as_ref()).unwrap();
        assert_eq!(reorder_real_schur(&mut empty, |_| true), Ok(0));
        let mut bad = RealSchur { t: Mat::zeros(2, 2), z: Mat::zeros(2, 3) };
        assert!(matches!(
            reorder_real_schur(&mut bad, |_| true),
            Err(LinalgError::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn reorder_defective() {
        // Jordan block of -1 coupled to a Jordan block of +1: the swaps separate them.
        let mut r = rng(9);
        let n = 6;
        let mut j = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            j[(i, i)] = if i < 3 { 1.0 } else { -1.0 };
            if i + 1 < n {
                j[(i, i + 1)] = 1.0;
            }
        }
        let q = random_orthogonal(&mut r, n);
        let a = &q * &j * q.transpose();
        let (s, m) = ordered_real_schur(a.as_ref(), stable_continuous).unwrap();
        assert_eq!(m, 3);
        check_reordered(&a, &s, m, stable_continuous);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn prop_random(seed in any::<u64>(), n in 1usize..=16) {
            let mut r = rng(seed);
            let a = random_mat(&mut r, n, n);
            let s = real_schur(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, TOL);
            assert_same_spectrum(&s.eigenvalues(), &faer_eigs(&a), 1e-8);
            let (s2, m) = ordered_real_schur(a.as_ref(), stable_continuous).unwrap();
            check_reordered(&a, &s2, m, stable_continuous);
        }

        #[test]
        fn prop_clustered_and_pairs(seed in any::<u64>(), nr in 0usize..6, np in 0usize..4) {
            let mut r = rng(seed);
            // Eigenvalues in two tight clusters ±1 (spread 1e-6) plus pairs near ±1 ± 0.5i.
            let real: Vec<f64> = (0..nr)
                .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 } + 1e-6 * k as f64)
                .collect();
            let pairs: Vec<(f64, f64)> = (0..np)
                .map(|k| (if k % 2 == 0 { 1.0 } else { -1.0 } + 1e-6 * k as f64, 0.5))
                .collect();
            let a = with_spectrum(&mut r, &real, &pairs);
            let n = a.nrows();
            let s = real_schur(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, TOL);
            let (s2, m) = ordered_real_schur(a.as_ref(), stable_continuous).unwrap();
            check_reordered(&a, &s2, m, stable_continuous);
            prop_assert_eq!(m, (nr / 2) + 2 * (np / 2));
            prop_assert!(n == nr + 2 * np);
        }

        #[test]
        fn prop_defective(seed in any::<u64>(), n in 1usize..=8, lambda in -2.0f64..2.0) {
            let mut r = rng(seed);
            let a = jordan(&mut r, n, lambda);
            let s = real_schur(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, TOL);
        }
    }
}
