//! Every tolerance of the `statespace` crate, in one place.
//!
//! Functions that take a tolerance treat `0.0` (or `None`) as "use the default below".

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Two sample times are "the same" when they agree to this relative tolerance
/// (sample times typed as decimals, e.g. 0.1 vs 1/10, must match).
pub const SAMPLE_TIME_MATCH: f64 = 1e-9;

// ---- analysis, frequency and time responses (analysis/, freq.rs, time/) ----

/// The stability-boundary test of the whole crate, applied to each pole `λ` relative to its own
/// size: `λ` is on the boundary when `|d(λ)| ≤ STABILITY`, stable when `d(λ) < −STABILITY`, with
/// `d(λ) = Re λ / max(1, |λ|)` (continuous) or `(|λ| − 1) / max(1, |λ|)` (discrete)
/// (`analysis::poles::boundary_distance`). Used by `is_stable`, `stability_margin`, the PBH
/// stabilizability/detectability tests, `h2norm`, `hinfnorm` (infinite norm) and the pole test
/// of the frequency response.
///
/// Reason: the QR algorithm computes an eigenvalue with an error of about `ε·κ(λ)·‖A‖`, where
/// for the well-separated poles of balanced or graded models `κ(λ)·‖A‖` is of the order of `|λ|`
/// (Bruinsma & Steinbuch and SLICOT `AB13DD` likewise test the poles relative to their own
/// size); 1000·ε allows condition numbers up to 10³ beyond that. A test relative to `‖A‖`
/// instead declares a slow stable pole such as the `−10⁻⁶` of the weight
/// `0.5(10s + 1)/(10s + 10⁻⁵)` marginal as soon as `‖A‖ ≳ 10⁷`, turning a finite norm into ∞.
/// The floor `1` treats poles within `STABILITY` of `s = 0` (`z = 1`) as exact integrators.
/// The value is [`linalg::tol::STABILITY`], where [`linalg::stability`] defines the test once.
pub const STABILITY: f64 = linalg::tol::STABILITY;

/// Rank decisions of the transmission-zero reduction (Emami-Naeini & Van Dooren): a singular
/// value counts as zero when `σ ≤ ZEROS_RANK · max(n+p, n+m) · ‖[A B; C D]‖_F`. This is the
/// `(n+p)(n+m)·ε·‖S‖` style tolerance of SLICOT `AB08ND` (TOL ≤ 0), one factor of the size
/// lighter because the SVD's backward error is already `O(ε‖S‖)`.
pub const ZEROS_RANK: f64 = 10.0 * EPS;

/// A generalized eigenvalue `α/β` of the reduced zero pencil is infinite (dropped) when
/// `|β| ≤ INFINITE_EIGENVALUE · n · max(1, ‖B_z‖_F)`; `B_z` is a block of an orthogonal matrix, so
/// `|β|` of a finite zero of a well-scaled system is `O(1)`.
pub const INFINITE_EIGENVALUE: f64 = 100.0 * EPS;

/// PBH rank test: `[A_s − λI, B_s]` (or `[A_s − λI; C_s]`) is rank deficient at the computed
/// eigenvalue `λ` when its smallest singular value is `≤ PBH_RANK · n · max(1, ‖[A_s B_s]‖_F)`,
/// where `(A_s, B_s)` is the pair after `TB01ID`-style diagonal equilibration
/// (`analysis::structure`). The factor `1000·ε` covers the eigenvalue error `ε·‖A_s‖·κ(λ)` of
/// moderately ill-conditioned simple eigenvalues (`σ_min` moves by at most `|δλ|`);
/// defective uncontrollable eigenvalues (error `ε^{1/k}`) need a looser user tolerance.
///
/// Reason for the equilibration: the test is similarity invariant but this tolerance is not. With
/// `‖[A B]‖_F` of the *unscaled* pair, states scaled by 10⁶–10⁹ (D-scaled plants in D-K
/// iteration) push the tolerance to `~10⁻⁴`, above the `σ_min` of a weakly but truly
/// controllable slow mode (dkit issues #4/#8).
pub const PBH_RANK: f64 = 1000.0 * EPS;

/// A matrix is singular for DC gain / frequency response when its smallest singular value (DC gain)
/// or a pivot of its Hessenberg LU (frequency response) is `≤ SINGULAR · n · max(1, ‖A‖_F)`:
/// the point is then a pole to working precision.
pub const SINGULAR: f64 = 10.0 * EPS;

/// `lsim` reuses the discretization of a previous step `h₀` for a step `h` when
/// `|h − h₀| ≤ STEP_MATCH · h₀`. Grids built by `linspace` have steps that differ by a few ulps of
/// `t`, i.e. `~(t/h)·ε` relatively; reusing changes the answer by `|h−h₀|·‖A‖`, far below 1e-12.
pub const STEP_MATCH: f64 = 1e-12;

/// Automatic final time of `step`/`impulse`: the response is simulated until the slowest
/// stable mode has decayed to `exp(−SETTLE_DECAY_TIME_CONSTANTS)` (≈ 0.05 % for 7.6 time constants).
pub const SETTLE_DECAY_TIME_CONSTANTS: f64 = 7.6;

/// Leading coefficients of a polynomial sum or difference whose magnitude is at most
/// `POLY_CANCEL · max(‖p‖∞, ‖q‖∞)` are dropped: one floating-point addition is exact up to
/// `ε·max(|a|, |b|)`, so a result this small is indistinguishable from exact cancellation
/// (e.g. the `s²` terms of `(s² + 1) − (s² + s)`). Factor 4 covers the rounding of the
/// products that usually feed the sum.
pub const POLY_CANCEL: f64 = 4.0 * EPS;

/// Default relative tolerance of `Poly::trim`: coefficients below `POLY_TRIM · ‖p‖∞` at the
/// top are treated as zero (100·ε: noise left by a few dozen rounded operations).
pub const POLY_TRIM: f64 = 100.0 * EPS;

/// Two roots `r`, `q` are a complex-conjugate pair in `Poly::from_roots` when
/// `|q − conj(r)| ≤ CONJUGATE_PAIR · |r|`, and `r` counts as real when
/// `|Im r| ≤ CONJUGATE_PAIR · |r|`. Roots computed by eigenvalue or QZ routines can carry
/// errors of order √ε (double roots), hence √ε = 2⁻²⁶.
pub const CONJUGATE_PAIR: f64 = 1.490_116_119_384_765_6e-8;

/// Default relative tolerance of `Tf::minreal`: a zero `z` and a pole `p` of the same entry
/// cancel when `|z − p| ≤ TF_CANCEL · max(1, |p|)`. √ε = 2⁻²⁶, as MATLAB's `minreal`; roots of
/// multiplicity k are only accurate to ε^{1/k}, so pass a larger tolerance for those.
pub const TF_CANCEL: f64 = 1.490_116_119_384_765_6e-8;

/// Default relative rank tolerance of the staircase algorithms (`controllable_staircase`,
/// `minreal`): a singular value is zero when it is at most
/// `STAIRCASE_RANK · max(‖A‖_F, ‖B‖_F, ‖C‖_F)`, with `STAIRCASE_RANK = √ε = 2⁻²⁶` as MATLAB's
/// `minreal`. SLICOT TB01UD's `n²·ε` is too tight in practice: a block that is zero in theory
/// is computed with an error of `ε·‖A‖` amplified by `‖A‖/σ`, where `σ` is the smallest
/// genuine singular value met earlier in the staircase (single-output chains make `σ` small);
/// 370·ε·‖A‖ was observed at n = 5 in the randomized tests. √ε leaves room for that while
/// keeping any mode whose coupling is above 10⁻⁸ relative. `minreal` measures the norms on the
/// realization after its `TB01ID`-style equilibration: controller canonical forms of degree
/// ≈ 10 have entries from 1 to 10⁸, and `√ε·‖A‖_F` of the unscaled form (≈ 1.5 for the
/// degree-12 loop of `tests/robustness_regressions.rs`) removed every state.
pub const STAIRCASE_RANK: f64 = 1.490_116_119_384_765_6e-8;

/// A discrete model's `lsim` grid must have spacing `ts` to this relative tolerance
/// (grids typed as decimals or built by repeated addition drift by ~`k·ε`).
pub const DISCRETE_GRID_MATCH: f64 = 1e-6;

/// Singularity threshold of the small square matrices that interconnections invert: the loop
/// matrix `I − D₁D₂` of `feedback`, an LFT, the star product or `connect`, and the `D` of
/// `inverse`. A matrix `M` of order `k` is treated as singular when its reciprocal 1-norm
/// condition number `rcond = 1/(‖M‖₁·‖M⁻¹‖₁)` is at most `SINGULAR_RCOND_FACTOR · k · ε`.
/// Reason: LU with pivoting solves with a relative error of about `k·ε/rcond`, so at the
/// threshold the closed-loop matrices would keep at most one correct digit.
pub const SINGULAR_RCOND_FACTOR: f64 = 10.0;

/// `ss_to_tf` drops leading numerator coefficients below
/// `SS2TF_COEFF · r · max_k |[∏(s + |λᵢ|)]_k| / t`: the numerator is a difference of two
/// characteristic polynomials of order `r` built from eigenvalues `λᵢ`, whose coefficients
/// carry absolute errors of about `r·ε` times those of `∏(s + |λᵢ|)`, divided by the scaling
/// `t` of the rank-one update (see `convert`). 100·ε covers the eigenvalue errors of
/// well-conditioned spectra.
pub const SS2TF_COEFF: f64 = 100.0 * EPS;

// ---- system norms (norm/) ----

/// Default relative tolerance of `hinfnorm` (used when the caller passes `0.0`): the iteration
/// stops when the Hamiltonian at `γ = (1 + 2·HINF_REL_TOL)·γ_lb` has no imaginary eigenvalue, so
/// the returned lower bound is within `2·HINF_REL_TOL` (relative) of the true norm. `1e-10` is
/// the default of slycot's `ab13dd` wrapper; with quadratic convergence it costs at most one
/// iteration more than MATLAB's `1e-2`, and stays well above the `O(√ε)` level at which the
/// double imaginary eigenvalues at the peak are resolvable.
pub const HINF_REL_TOL: f64 = 1e-10;

/// Imaginary-axis test of the H∞ Hamiltonian `H(γ)`: an eigenvalue counts as purely imaginary
/// when `|Re λ| ≤ HINF_IMAG_AXIS · ‖H(γ)‖_F`, with `HINF_IMAG_AXIS = √ε = 2⁻²⁶`.
/// Reason: when `γ` is just below a peak, the two imaginary eigenvalues `j(ω_p ± δ)` are
/// nearly double and the QR algorithm moves them off the axis by up to `O(√(ε‖H‖·δ))`–`O(√ε‖H‖)`,
/// far more than the `2n·ε·‖H‖` of a simple eigenvalue (a `2n·ε` band was observed to miss
/// the peak of `ζ = 10⁻⁴` by 1.3·10⁻⁹ relative). A wide band is safe in the Bruinsma–Steinbuch
/// iteration: a false positive only adds test frequencies (every `σ̄` evaluated is a true lower
/// bound), and the iteration stops when no test frequency raises the lower bound. Eigenvalues
/// of lightly damped modes (`|Re λ| ≈ ζω`) are outside the band unless `ζω < √ε‖H‖`.
pub const HINF_IMAG_AXIS: f64 = 1.490_116_119_384_765_6e-8;

/// Stability-boundary test of `hinfnorm`: the same constant as [`STABILITY`] (kept under this
/// name for existing callers; new code should use [`STABILITY`]).
pub const HINF_POLE_AXIS: f64 = STABILITY;

/// Iteration limit of the Bruinsma–Steinbuch H∞ iteration (SLICOT `AB13DD` uses 30). The
/// iteration converges quadratically, typically in 2–5 steps; the limit only guards against
/// pathological rounding.
pub const HINF_MAX_ITERATIONS: usize = 30;

/// `tf_to_ss` treats two monic denominators of one column as the same polynomial when their
/// coefficients differ by at most `DEN_MATCH · max(1, ‖d‖∞)`. Denominators that agree only up
/// to rounding (e.g. those `ss_to_tf` computes for the entries of one column from different
/// minimal realizations) then share states instead of creating near-cancelling pole pairs
/// that the minimal realization could only remove approximately. 10⁴·ε ≈ 2·10⁻¹² is far above
/// the rounding of eigenvalue-based coefficients and far below any deliberate difference.
pub const DEN_MATCH: f64 = 1.0e4 * EPS;

/// Number of lightly damped poles whose damped frequency `|Im λ|` seeds the H∞ lower bound
/// (besides `ω = 0`, `∞` and Bruinsma & Steinbuch's single test frequency). Each costs one
/// `O(n²)` evaluation; more poles rarely help, the Hamiltonian iteration finds the rest.
pub const HINF_TEST_POLES: usize = 8;

/// The golden-section refinement of an H∞ peak stops when its bracket is narrower than
/// `HINF_REFINE_WIDTH · ω`. `σ̄` is flat (quadratic) at a peak, so `ω` to `√ε = 2⁻²⁶` relative
/// gives the peak value to `O(ε)`.
pub const HINF_REFINE_WIDTH: f64 = 1.490_116_119_384_765_6e-8;

/// Maximum number of golden-section steps of one H∞ peak refinement: `0.618⁶⁰ ≈ 3·10⁻¹³`, enough
/// to shrink any bracket below [`HINF_REFINE_WIDTH`] relative.
pub const HINF_REFINE_STEPS: usize = 60;

/// Points of the coarse logarithmic grid (from a decade below the smallest to a decade above
/// the largest pole magnitude) that seeds the H∞ lower bound. 32 points cost `32·O(n²)`, a
/// small fraction of one `O(n³)` Hamiltonian eigenvalue problem, and usually put the start
/// within the peak's basin so that the first Hamiltonian already certifies the bound.
pub const HINF_GRID_POINTS: usize = 32;

/// Safety factor `c` of the doubtful zone of the square-reduced imaginary-axis test of
/// `hinfnorm`: with `band = HINF_IMAG_AXIS·‖H‖_F`, the square-reduced eigenvalues of `H(γ)`
/// are recomputed by the unstructured QR when some `λ` has `band < |Re λ| ≤ band + c·δλ`,
/// `δλ = δμ/max(|λ|, √δμ)`, `δμ = ε‖H‖_F²·κ(μ)` (`linalg`'s
/// `HamiltonianEigenvalues::error_bound`, `κ(μ)` the eigenvalue condition number of `μ = λ²`
/// in `W₁₁`). Reason: Van Loan's method computes `μ` with a backward error `O(ε‖H‖²)` (it
/// works on `H²`), so `|δλ| ≈ |δμ|/(2|λ|)`; the first-order bound omits the `O(n)` growth
/// factors of forming `H²` and of the reduction, and `c = 10` covers them (measured on
/// random Hamiltonians of order ≤ 30: actual error ≤ 1.0·δλ, see `linalg`'s proptest). A missed
/// imaginary eigenvalue would certify a wrong upper bound; an unnecessary fallback only costs
/// one unstructured solve.
pub const HINF_SQUARE_REDUCED_BAND: f64 = 10.0;

/// Condition-number screen of the square-reduced imaginary-axis test of `hinfnorm` (see
/// [`HINF_SQUARE_REDUCED_BAND`]): the `O(n²)` condition number `κ(μ)` is computed only for
/// eigenvalues that could be doubtful with `κ(μ) = 1/√ε ≈ 6.7·10⁷`; the others are decided
/// as they are. Reason: an eigenvalue with `κ > 1/√ε` has an error above `√ε‖H‖`, the
/// imaginary-axis band [`HINF_IMAG_AXIS`] itself, even with the backward-stable unstructured
/// QR (`ε‖H‖κ`), so the unstructured test cannot decide it either; below the screen the
/// structured test is as reliable as the unstructured one. Computing `κ(μ)` for all `n`
/// eigenvalues would cost as much as the square-reduced method itself at `n = 200`.
pub const HINF_SQUARE_REDUCED_MAX_CONDITION: f64 = 6.710_886_4e7;
