//! Every tolerance of the `riccati` crate, in one place.
//!
//! Each constant documents its formula and the reason for it. Options structs that expose a
//! tolerance take `0.0` to mean "use the default below" (as SLICOT's `TOL ≤ 0`).

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Smallest positive normal `f64`; lower bound of perturbed pivots so that they are never 0.
pub const SAFE_MIN: f64 = f64::MIN_POSITIVE;

/// Symmetry test of an input `M` that must be symmetric (`Q`, `R`, `G`):
/// `max |M[i,j] − M[j,i]| ≤ SYMMETRY_FACTOR · n · ε · max(‖M‖_max, 1)`.
///
/// Inputs assembled as `B R⁻¹ Bᵀ` or `C ᵀC` in floating point are symmetric only to a few ulps,
/// so exact symmetry cannot be demanded; a grossly unsymmetric input, on the other hand, means
/// the caller passed the wrong matrix (Lyapunov solvers of the SB03MD family silently return
/// nonsense then).
pub const SYMMETRY_FACTOR: f64 = 100.0;

/// Pivot floor of the small (≤ 4×4) systems solved on the diagonal blocks of the
/// Bartels–Stewart recurrences: `smin = max(PIVOT_FACTOR · ε · ‖block‖_max, SAFE_MIN)`.
///
/// This is LAPACK `trsyl`'s `SMIN`: a pivot below it is replaced by it (a perturbation of
/// relative size `ε`, which backward stability tolerates), and the solve is flagged as
/// near-singular in the result instead of dividing by zero.
pub const PIVOT_FACTOR: f64 = 1.0;

/// Imaginary-axis test of a Hamiltonian's eigenvalues λ (continuous Riccati):
/// `|Re λ| ≤ IMAG_AXIS_FACTOR · 2n · ε · ‖H‖₁`.
///
/// A backward-stable Schur form computes the eigenvalues of `H + E` with `‖E‖ ≈ 2n·ε·‖H‖`;
/// simple eigenvalues move by about that much, so an eigenvalue closer than this to the axis
/// cannot be told apart from one on it. The factor is 1, not a larger safety margin: genuine
/// LQ problems such as CAREX 2.8 (ε = 10⁻⁶) have eigenvalues `~10²·n·ε·‖H‖` from the axis
/// and a well-defined solution that SLICOT computes (SB02MD does no axis test at all, only
/// counts the stable eigenvalues, which we also do). Callers that need a wider band (H∞
/// bisection near the optimal γ, where imaginary eigenvalues are double and move by
/// `O(√ε)`) pass their own value in [`crate::CareOptions::imag_axis_tol`].
pub const IMAG_AXIS_FACTOR: f64 = 1.0;

/// Unit-circle test of a symplectic pencil's eigenvalues λ (discrete Riccati):
/// `| |λ| − 1 | ≤ UNIT_CIRCLE_FACTOR · 2n · ε` (the modulus is dimensionless, and the pencil's
/// weights are balanced before the QZ step). Same reasoning as [`IMAG_AXIS_FACTOR`].
pub const UNIT_CIRCLE_FACTOR: f64 = 100.0;

/// Singularity test of `R` before it is inverted (Schur method):
/// `rcond₁(R) ≤ SINGULAR_R_FACTOR · ε` means `R` is singular to working precision.
pub const SINGULAR_R_FACTOR: f64 = 1.0;

/// Singularity test of the stable-subspace block `U₁₁` from which `X = U₂₁ U₁₁⁻¹` is
/// formed: `rcond₁(U₁₁) ≤ SINGULAR_U11_FACTOR · ε` is SB02MD's INFO = 5 ("no stabilizing
/// solution"). Here it is not final by itself: at that conditioning `X` is huge and
/// inaccurate, but Newton refinement can still make it accurate, so such an `X` is kept when
/// the refined solution is stabilizing with a relative residual below
/// [`NEAR_SINGULAR_RESIDUAL`] (H∞ problems have `rcond(U₁₁) ≈ ε` at every γ when one of the
/// two Riccati solutions is `~10¹⁶`; rejecting them made γ-bisection verdicts flip with the
/// last bit of `rcond`).
pub const SINGULAR_U11_FACTOR: f64 = 1.0;

/// Acceptance of a solution whose stable-subspace basis was singular to working precision
/// (see [`SINGULAR_U11_FACTOR`]): its refined relative residual must be below `10⁻⁸` (about
/// `√ε`), i.e. Newton must have recovered at least half the working precision.
pub const NEAR_SINGULAR_RESIDUAL: f64 = 1e-8;

/// Default maximum number of Newton (Kleinman) refinement steps. Newton converges
/// quadratically from an accurate Schur solution, so one to three steps reach the attainable
/// accuracy; from an ill-conditioned one (`rcond(U₁₁) ~ 10⁻¹²`) the line-searched iteration
/// needs a few damped steps first. The cap only guards against a stalled iteration.
pub const NEWTON_MAX_ITER: usize = 10;

/// Newton refinement stops when a full step reduces the relative residual by less than a
/// factor `1/NEWTON_STALL_RATIO = 10`: a step in the quadratic regime gains far more, so
/// the residual has reached its rounding floor, and another step would gain nothing (session
/// 1 measured 4.44e-13 → 4.43e-13 for such a step at n = 200).
pub const NEWTON_STALL_RATIO: f64 = 0.1;

/// Stall test of the discrete (Hewer) refinement: it stops when a step reduces the relative
/// residual by less than a factor 2. Without a line search its full steps from the QZ
/// solution can gain less than 10× while still far above the floor (measured: 3·10⁻¹² →
/// 3.3·10⁻¹³ → 3·10⁻¹⁴ on random 8-state DAREs), so the continuous rule
/// [`NEWTON_STALL_RATIO`] would stop it too early.
pub const NEWTON_STALL_RATIO_DISCRETE: f64 = 0.5;

/// Newton refinement stops when the relative residual is below `NEWTON_TARGET_FACTOR · n · ε`.
///
/// The residual `AᵀX + XA + … + Q` is itself formed from `n`-term inner products, so its
/// computed relative size has a rounding floor that grows with `n`: measured on random
/// problems (`bench/peers.py`'s shapes, n = 20…200) the refined residuals level off at
/// `2–14·n·ε` (1.0e-14 at n = 20, 1.6e-13 at 50, 2.0e-13 at 100, 4.4e-13 at 200). A target
/// of `20·n·ε` is reached by the first step that lands on that floor, so the next step —
/// which can gain nothing — is not taken (the old target `ε` was unreachable and always cost
/// that wasted step, ≈ 17 % of `care` at n = 200). Steps whose gain is still large go on
/// until [`NEWTON_STALL_RATIO`] stops them.
pub const NEWTON_TARGET_FACTOR: f64 = 20.0;

/// Second, size-dependent part of the Newton target: refinement also stops when the relative
/// residual is below `NEWTON_TARGET_FACTOR_N15 · n^{3/2} · ε`, so the target is
/// `max(NEWTON_TARGET_FACTOR·n, NEWTON_TARGET_FACTOR_N15·n^{3/2})·ε`. The rounding floor of
/// the refined residual grows faster than `n`: measured on `bench/peers.py`'s shapes
/// (`crates/riccati/examples/care_profile.rs`, 2026-12-12) it is 7.2e-14, 3.7e-13, 8.7e-13
/// and 2.4e-12 at n = 50, 100, 200, 400, i.e. `0.9–1.7·n^{3/2}·ε` but `6.5–27·n·ε`; at
/// n = 400 the `20·n·ε` target (1.8e-12) lay below the floor and cost a second full Newton
/// step that changed the residual from 2.39e-12 to 2.38e-12 (≈ 15 % of `care`). For
/// n ≤ 100 this term is at most `20·n·ε` and changes nothing.
pub const NEWTON_TARGET_FACTOR_N15: f64 = 2.0;

/// A Newton step counts as a full step (quadratic regime, where the stall test
/// [`NEWTON_STALL_RATIO`] applies) when the exact line search returns `|t − 1| ≤
/// NEWTON_FULL_STEP`; damped steps far from the solution gain less per step by design and do
/// not stop the iteration.
pub const NEWTON_FULL_STEP: f64 = 0.1;

/// Grid points on `[0, 2]` on which the exact line search brackets the roots of the cubic
/// derivative of the residual quartic before bisecting them: the cubic has at most three
/// roots, and 64 cells resolve roots `1/32` apart, far closer than a useful step length
/// distinction.
pub const NEWTON_LINE_SEARCH_GRID: usize = 64;

/// Stability test of `A` for Gramians: `Re λ ≥ −STABILITY_FACTOR · n · ε · ‖A_b‖₁` (continuous)
/// or `|λ| ≥ 1 − STABILITY_FACTOR · n · ε · ‖A_b‖₁` (discrete) counts as unstable, since the
/// Lyapunov equation is then singular to working precision; `A_b` is `A` balanced (diagonal
/// and permutation similarity), so the test does not depend on the scaling of the states.
/// This is the whole-matrix policy of `linalg::stability`, where the boundary distance and
/// the per-pole alternative are defined.
pub const STABILITY_FACTOR: f64 = 10.0;

/// Resolves an optional user tolerance: a value `≤ 0` (or NaN) selects the `default`.
pub fn or_default(user: f64, default: f64) -> f64 {
    if user > 0.0 { user } else { default }
}

/// Parlett–Reinsch acceptance of a balancing step (LAPACK `gebal`'s 0.95): the symplectic
/// balancing of the Hamiltonian scales an index pair only if that reduces the sum of its row
/// and column norms to below this fraction, so that sweeps terminate and scalings that gain
/// nothing are not taken.
pub const BALANCE_GAIN: f64 = 0.95;

/// Cap on the sweeps of the symplectic balancing. Each accepted step reduces a norm sum by
/// the factor [`BALANCE_GAIN`], so sweeps end after `O(log(range of scales))` passes; the cap
/// guards only against oscillation in floating point.
pub const BALANCE_MAX_SWEEPS: usize = 100;

/// Rank cut of the signed factorization `G = W·diag(±1)·Wᵀ` that `care_hamiltonian` uses to
/// evaluate `XGX` in factored form: eigenvalues `|λ| ≤ G_RANK_FACTOR · n · ε · max|λ|` are
/// dropped. They are at the rounding level of the eigendecomposition itself (whose backward
/// error is `O(n·ε·‖G‖)`), so dropping them perturbs `G` by no more than computing it did.
pub const G_RANK_FACTOR: f64 = 1.0;

/// The first Newton step after the Schur method is computed on the Hamiltonian's `T₁₁`
/// (closed loop `A − GX₀ = W T₁₁ W⁻¹`, `W = D U₁₁`, no new Schur form) only when
/// `rcond₁(U₁₁) > NEWTON_T11_RCOND`. The similarity `W` is not orthogonal, so that step
/// solves the Newton equation with a relative error of about `η = ε/rcond(U₁₁)`, and an
/// inexact Newton step from a relative residual `r` reaches about `r² + η·r`: for
/// `rcond > 10⁻¹²` (`η < 2·10⁻⁴`) that gains far more than the factor
/// `1/`[`NEWTON_STALL_RATIO`] the refinement asks of the step (and the step is discarded
/// for the exact one if it does not). Below it the exact step is taken directly instead of
/// trying and discarding the inexact one. Measured on `bench/peers.py`'s shapes
/// (2026-12-12, `rcond(U₁₁) = 3·10⁻⁷ … 7·10⁻⁹` at n = 50…400): the inexact step is always
/// kept, with final residuals equal to those of the exact step (7.2e-14, 3.6e-13, 8.9e-13
/// and 2.3e-12 against 7.2e-14, 3.6e-13, 9.1e-13, 2.4e-12) and `‖ΔX‖/‖X‖ ≤ 10⁻¹⁴` between
/// the two.
pub const NEWTON_T11_RCOND: f64 = 1e-12;

/// The closed-loop poles reported for the Schur method are the Hamiltonian's stable
/// eigenvalues (the diagonal blocks of `T₁₁`, as SLICOT `SB02MD` returns them) — the
/// eigenvalues of `A − GX₀` for the Schur solution `X₀` — as long as refinement moved the
/// closed loop by little: `‖G(X − X₀)‖_F ≤ CLOSED_LOOP_REUSE_FACTOR · min |Re λᵢ|`.
/// The refined closed loop is `A − GX₀ − G(X − X₀)`, so each eigenvalue moves by at most
/// `κᵢ·‖G(X − X₀)‖` to first order (`κᵢ` its condition number): none can cross the
/// imaginary axis unless `κᵢ ≥ 1/CLOSED_LOOP_REUSE_FACTOR = 20`, and the reported poles
/// agree with those of the refined closed loop to first order in the refinement's change.
/// Otherwise (large corrections, e.g. from an ill-conditioned `U₁₁`, or eigenvalues close to
/// the axis) the eigenvalues of the refined closed loop are computed and checked instead.
/// Measured on `bench/peers.py`'s shapes (2026-12-12): the ratio
/// `‖G(X − X₀)‖_F / min|Re λᵢ|` is 1·10⁻⁴, 1·10⁻³, 0.016 and 0.33 at n = 50, 100, 200, 400,
/// so the eigenvalue computation is saved up to n = 200.
pub const CLOSED_LOOP_REUSE_FACTOR: f64 = 0.05;
