//! Every tolerance of the `linalg` crate, in one place.
//!
//! Each constant documents its formula and why. Routines that accept a tolerance argument take
//! `0.0` to mean "use the default below" (as SLICOT's `TOL ≤ 0`).

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

// ---- expm (Higham 2005; Al-Mohy & Higham 2009) ----

/// Unit roundoff `u = 2⁻⁵³` of IEEE double precision: the backward-error target of the Padé
/// approximants in [`crate::expm`] (Higham 2005, §2; Al-Mohy & Higham 2009, eq. (1.3)).
pub const EXPM_UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// `θ_m` for the Padé degrees `m = 3, 5, 7, 9, 13` of [`crate::expm`]: the largest 1-norm (or
/// `max(d_p, d_{p+1})` power-norm bound) of the scaled matrix for which the `[m/m]` Padé
/// approximant to `exp` has relative backward error at most [`EXPM_UNIT_ROUNDOFF`]
/// (Higham 2005, Table 2.3; the same values are used by Al-Mohy & Higham 2009, Table 3.1).
pub const EXPM_THETA: [(u32, f64); 5] = [
    (3, 1.495_585_217_958_292e-2),
    (5, 2.539_398_330_063_23e-1),
    (7, 9.504_178_996_162_932e-1),
    (9, 2.097_847_961_257_068e0),
    (13, 5.371_920_351_148_152e0),
];

// ---- balance (LAPACK dgebal, James–Langou–Lowery 2014) ----

/// A diagonal scaling step of [`crate::balance`] is accepted only if it reduces
/// `‖column‖₂ + ‖row‖₂` to below this fraction of its previous value (LAPACK `dgebal`'s
/// `FACTOR = 0.95`: scalings that gain less than 5 % are not worth the change of basis).
pub const BALANCE_FACTOR: f64 = 0.95;

/// Safety cap on the number of scaling sweeps of [`crate::balance`]. Parlett–Reinsch
/// converges in a few sweeps (every accepted step strictly decreases a bounded-below
/// quantity by at least 5 %), so reaching this means the input is pathological.
pub const BALANCE_MAX_SWEEPS: usize = 1000;

// ---- cond (Hager 1984; Higham 1988, LAPACK dlacn2) ----

/// Maximum number of `e_j`-probe iterations of the 1-norm estimator in [`crate::cond`]
/// (LAPACK `dlacn2`'s `ITMAX = 5`; Higham 1988 reports convergence in 2–3 iterations almost
/// always).
pub const NORM1_EST_MAX_ITER: usize = 5;

// ---- qz (generalized Schur form and its reordering; Kågström 1993, Kågström–Poromaa 1996) ----

/// Factor `c` of the weak and strong stability tests of a generalized Schur block swap in
/// [`crate::qz`]: the swap is accepted only if the part that should vanish, and the
/// reconstruction error of the swapped `m×m` subpencil, are both at most
/// `max(c·ε·‖A₁₁‖_F, safmin)` (and the same for `B`), where `A₁₁` is the subpencil before
/// the swap. `c = 20` is LAPACK `dtgex2`/`ztgex2`'s `TWENTY` (Kågström–Poromaa 1996, §3:
/// a swap whose error exceeds a small multiple of `ε‖·‖` would destroy backward stability).
pub const QZ_SWAP_THRESHOLD_FACTOR: f64 = 20.0;

/// Relative pivot floor of the complete-pivoting LU used for the small (at most 8×8)
/// generalized Sylvester system of a block swap: pivots smaller than `ε·max|Zₖ|` are replaced
/// by that floor (LAPACK `dgetc2`'s `SMIN = max(ε·max|A|, smlnum)`), so that nearly equal
/// eigenvalues give a huge but finite solution, which the stability tests then reject.
pub const QZ_SYLVESTER_PIVOT_REL: f64 = EPS;

/// A generalized eigenvalue `λ = α/β` is treated as infinite by the selectors of
/// [`crate::qz`] when `|β| ≤ c·|α|` with this `c = 1000·ε` (≈ 2.2e-13), i.e. `|λ| ≳ 4.5e12`.
/// The infinite eigenvalues of an extended (SLICOT `sb02od`-style) pencil come out of QZ with
/// `|β| ≈ ε·‖B‖` against `|α| ≈ ‖A‖`; a small multiple of `ε` separates them from genuine
/// large finite eigenvalues of a well-scaled problem. `α = β = 0` (a singular pencil) is
/// never finite.
pub const QZ_INFINITE_BETA_REL: f64 = 1000.0 * EPS;

// ---- schur (Francis double-shift QR, Bai–Demmel swaps; LAPACK dlahqr/dlanv2/dlaexc) ----

/// Relative deflation tolerance of the Schur QR iterations in [`crate::schur`]: a subdiagonal
/// entry `h(k,k−1)` is set to zero when it is below `ε` times the size of its neighbours
/// (Ahues & Tisseur's conservative criterion, as in LAPACK `dlahqr`/`zlahqr`). Perturbing `H`
/// by such an entry is a backward error of order `ε‖H‖`, the best a backward-stable method
/// can do.
pub const SCHUR_DEFLATION: f64 = EPS;

/// Absolute deflation floor of the Schur QR iterations: `safmin·(n/ε)` with
/// `safmin = f64::MIN_POSITIVE` (LAPACK `dlahqr`'s `SMLNUM`). Entries below it are treated as
/// zero even if their neighbours are zero too, so that underflowing bulges cannot stall the
/// iteration; it also guards the divisions of the small 2×2 and Sylvester kernels.
pub fn schur_underflow_floor(n: usize) -> f64 {
    f64::MIN_POSITIVE * (n.max(1) as f64 / EPS)
}

/// Short Euclidean norms in the Schur kernels' Householder reflectors are computed as
/// `√(Σxᵢ²)` only when the largest entry `m` satisfies `NORM2_SAFE_MIN < m < NORM2_SAFE_MAX`;
/// otherwise by repeated `hypot`. For `ℓ` entries the sum of squares is then at most
/// `ℓ·m² < ℓ·10³⁰⁰` (no overflow for any vector that fits in memory), and an entry whose
/// square underflows is below `10⁻¹⁵⁴ < ε·m/10⁷`, so dropping it changes the norm by far
/// less than a rounding error: both ways agree to working precision. `hypot` is ~10×
/// slower, and the reflectors of the QR sweeps call it twice each.
pub const NORM2_SAFE_MIN: f64 = 1e-150;

/// See [`NORM2_SAFE_MIN`].
pub const NORM2_SAFE_MAX: f64 = 1e150;

/// A 2×2 diagonal block is split into two real 1×1 blocks by the standardisation of
/// [`crate::schur`] when its discriminant `p² + bc` (scaled) is at least `4ε` (LAPACK
/// `dlanv2`'s `MULTPL·EPS` with `MULTPL = 4`): below that the eigenvalues are a complex pair
/// or real and equal to working precision, and the block is kept in standard form with equal
/// diagonal entries.
pub const SCHUR_STANDARD_SPLIT: f64 = 4.0 * EPS;

/// A swap of adjacent Schur blocks is rejected when the swapped block deviates from the exact
/// reordered form (weak test: the new subdiagonal block; strong test: the reconstruction of
/// the original block) by more than `20ε·‖D‖_max` with `D` the `(n₁+n₂)`-square block
/// being swapped (Bai & Demmel 1993, §4; LAPACK `dlaexc` uses `THRESH = max(10·EPS·DNORM,
/// SMLNUM)`). The factor is 20, not LAPACK's 10: the strong test's residual `Q D'' Qᵀ − D`
/// is itself computed with two `m×m` products (`m ≤ 4`), whose rounding alone reaches
/// `≈ 2m·ε·‖D‖_max`; a well-conditioned swap of the multishift QR's Schur form of a
/// Hamiltonian was measured at `10.5ε` (regression test in `schur/reorder.rs`). A truly
/// unstable swap misses by orders of magnitude, so the larger factor costs no safety (the
/// generalized swap uses 20 too, [`QZ_SWAP_THRESHOLD_FACTOR`]).
pub const SCHUR_SWAP_THRESHOLD: f64 = 20.0 * EPS;

/// Pivots of the tiny (≤ 4×4) Kronecker system of the Sylvester equation
/// `T₁₁X − XT₂₂ = T₁₂` in a block swap are raised to at least `ε·max(‖T₁₁‖_max, ‖T₂₂‖_max)`
/// (LAPACK `dlasy2`'s `SMIN`): close eigenvalues then give a large but finite `X`, and the
/// swap's stability test decides whether the result is acceptable.
pub const SCHUR_SYLVESTER_PIVOT: f64 = EPS;

/// `logm`: `[m/m]` Padé degrees and the thresholds `θ_m` such that
/// `‖r_m(X) − log(I+X)‖ ≤ u = ε/2` whenever `‖X‖ ≤ θ_m` (the Kenney–Laub bound
/// `|r_m(−θ) − log(1−θ)|`; Higham, *Functions of Matrices*, 2008, Table 11.1). Checked by a
/// unit test in `logm.rs`.
pub const LOGM_THETA: [(u32, f64); 16] = [
    (1, 1.10e-5),
    (2, 1.82e-3),
    (3, 1.62e-2),
    (4, 5.39e-2),
    (5, 1.14e-1),
    (6, 1.87e-1),
    (7, 2.64e-1),
    (8, 3.40e-1),
    (9, 4.11e-1),
    (10, 4.75e-1),
    (11, 5.31e-1),
    (12, 5.81e-1),
    (13, 6.24e-1),
    (14, 6.62e-1),
    (15, 6.95e-1),
    (16, 7.24e-1),
];

/// `logm`: an eigenvalue `λ` lies on the closed negative real axis when `Re λ ≤ 0` and
/// `|Im λ| ≤ LOGM_NEGATIVE_AXIS · max(|λ|, ‖A‖_F·ε)`: a few rounding errors of the QR algorithm.
pub const LOGM_NEGATIVE_AXIS: f64 = 100.0 * EPS;

/// `logm` Denman–Beavers square roots: stop when `‖M_k − I‖₁ ≤ LOGM_SQRT_TOL · n`
/// (the iteration converges quadratically, so this is reached within one step of stagnation).
pub const LOGM_SQRT_TOL: f64 = 4.0 * EPS;

/// `logm` Denman–Beavers: determinant scaling is switched off once `‖M_k − I‖₁` is below this
/// (scaling only helps far from convergence and would disturb the quadratic phase;
/// Cheng, Higham, Kenney & Laub 2001, §4).
pub const LOGM_SCALING_OFF: f64 = 1e-2;

/// `logm`: at most this many Denman–Beavers iterations per square root.
pub const LOGM_SQRT_MAX_ITER: usize = 100;

/// `logm`: at most this many square roots (each halves `log A`; 64 reach `2⁻⁶⁴`).
pub const LOGM_MAX_SQUARE_ROOTS: u32 = 64;

/// Gauss–Legendre nodes by Newton's method: stop when the correction is below this.
pub const GAUSS_LEGENDRE_NEWTON: f64 = 4.0 * EPS;

// ---- stability (stability.rs) ----

/// The per-eigenvalue stability-boundary test of [`crate::stability`]: λ is on the boundary
/// when `|d(λ)| ≤ STABILITY` and stable when `d(λ) < −STABILITY`, with
/// `d(λ) = Re λ / max(1, |λ|)` (continuous) or `(|λ| − 1) / max(1, |λ|)` (discrete).
///
/// Reason: the QR algorithm computes an eigenvalue with an error of about `ε·κ(λ)·‖A‖`, where
/// for the well-separated poles of balanced or graded models `κ(λ)·‖A‖` is of the order of
/// `|λ|` (Bruinsma & Steinbuch and SLICOT `AB13DD` likewise test the poles relative to their
/// own size); 1000·ε allows condition numbers up to 10³ beyond that. The floor `1` treats
/// eigenvalues within `STABILITY` of `s = 0` (`z = 1`) as exact integrators.
pub const STABILITY: f64 = 1000.0 * EPS;

// ---- schur/hamiltonian_eig (Van Loan's square-reduced method) ----

/// Largest relative departure `‖H − H_ham‖_F / ‖H‖_F` from Hamiltonian structure, per unit
/// of the order `2n`, that [`crate::schur::hamiltonian_eigenvalues`] accepts (it then works
/// on the nearest Hamiltonian matrix `H_ham`). A matrix assembled as `[[A, G], [Q, −Aᵀ]]`
/// with `G = BBᵀ`, `Q = CᵀC` from floating-point products is symmetric only to about
/// `n·ε·‖B‖²`; `100·ε` per unit of order leaves a wide margin for that, while anything
/// larger is not a Hamiltonian matrix perturbed by rounding, and projecting it would change
/// its eigenvalues by more than the method's own error.
pub const HAMILTONIAN_DEPARTURE: f64 = 100.0 * EPS;
