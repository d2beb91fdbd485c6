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

/// Singularity test of the stable-subspace block `U₁₁` before `X = U₂₁ U₁₁⁻¹` is formed:
/// `rcond₁(U₁₁) ≤ SINGULAR_U11_FACTOR · ε` means no stabilizing solution (SB02MD INFO = 5).
pub const SINGULAR_U11_FACTOR: f64 = 1.0;

/// Default maximum number of Newton (Kleinman) refinement steps. Newton converges
/// quadratically from the Schur solution, so two or three steps reach the attainable
/// accuracy; the cap only guards against a stalled iteration.
pub const NEWTON_MAX_ITER: usize = 8;

/// Newton refinement stops when a step reduces the relative residual by less than this
/// factor: the residual has then reached its rounding-error floor.
pub const NEWTON_STALL_RATIO: f64 = 0.5;

/// Newton refinement stops when the relative residual is below `NEWTON_TARGET_FACTOR · ε`:
/// nothing more can be gained in double precision.
pub const NEWTON_TARGET_FACTOR: f64 = 1.0;

/// Stability test of `A` for Gramians: `Re λ ≥ −STABILITY_FACTOR · n · ε · ‖A‖₁` (continuous)
/// or `|λ| ≥ 1 − STABILITY_FACTOR · n · ε · ‖A‖₁` (discrete) counts as unstable, since the
/// Lyapunov equation is then singular to working precision.
pub const STABILITY_FACTOR: f64 = 10.0;

/// Resolves an optional user tolerance: a value `≤ 0` (or NaN) selects the `default`.
pub fn or_default(user: f64, default: f64) -> f64 {
    if user > 0.0 { user } else { default }
}
