//! Every tolerance and default threshold of the `export` crate, in one place.
//!
//! Each constant documents its formula and the reason for it. Options that expose one of
//! these take `0.0` (or `0`) to mean "use the default below", as SLICOT's `TOL ≤ 0`.

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Minimality test of square-root balancing: the controller counts as non-minimal when its
/// smallest Hankel singular value satisfies `σ_n ≤ MINIMALITY_FACTOR · n · ε · σ₁`.
///
/// The balancing transformation `T = L_c V Σ^{-1/2}` has `cond(T) ≈ √(σ₁/σ_n)` times the
/// conditioning of the Gramian factors; below this ratio `T` loses more than half the digits
/// and the "balanced" realization is numerically meaningless (the state should be removed by
/// `minreal` or balanced truncation instead). With `n = 4` the threshold is ≈ `9·10⁻¹²`.
pub const MINIMALITY_FACTOR: f64 = 1.0e4;

/// Largest accepted coupling `‖Y‖_F` of one elementary decoupling step `[I Y; 0 I]` of the
/// modal (block-diagonal) form (Bavely & Stewart 1979).
///
/// Each step multiplies the condition number of the accumulated transformation by at most
/// `≈ 1 + ‖Y‖`; when a Sylvester solution exceeds this bound (close or repeated eigenvalues,
/// Jordan structure) the two clusters are merged into one larger diagonal block instead, so
/// that the total condition number stays far below `1/√ε ≈ 7·10⁷` (MATLAB `bdschur`'s
/// default limit) for controllers of modest order.
pub const MODAL_COUPLING_BOUND: f64 = 1.0e4;

/// Default margin factor of the sample-time check: `π/ts ≥ NYQUIST_MARGIN · |λ|_max`
/// (`|λ|_max` = magnitude of the controller's fastest pole).
///
/// Franklin, Powell & Workman, *Digital Control of Dynamic Systems*, 3rd ed., §11.4,
/// recommend sampling at 20 or more times the bandwidth: `ω_s = 2π/ts ≥ 20 ω_b`, i.e. a
/// Nyquist frequency at least 10 times the fastest dynamics.
pub const NYQUIST_MARGIN: f64 = 10.0;

/// Default number of frequency points of the discretization report's deviation sweep.
pub const FREQUENCY_POINTS: usize = 200;

/// Upper end of the deviation sweep as a fraction of the Nyquist frequency `π/ts`.
///
/// At `π/ts` itself the Tustin-mapped continuous frequency `k·tan(ωts/2)` is infinite; 0.99
/// keeps it finite (`≈ 64·k`) while covering the band up to Nyquist.
pub const NYQUIST_GRID_FRACTION: f64 = 0.99;

/// Lower end of the deviation sweep: `LOW_FREQUENCY_DECADES` decades below the slowest
/// non-zero controller pole (or below the Nyquist frequency if that is lower).
pub const LOW_FREQUENCY_DECADES: f64 = 2.0;

/// Floor of the denominator of the relative frequency-response error:
/// `‖K_d − K‖₂ / max(‖K(jω)‖₂, RELATIVE_ERROR_FLOOR · max_ω ‖K(jω)‖₂)`.
///
/// At a transmission zero on the imaginary axis (a notch) `‖K(jω)‖` vanishes and a plain
/// relative error is meaningless; measuring there against `10⁻⁸` of the peak gain keeps the
/// number finite and still flags a deviation that matters at the scale of the controller.
pub const RELATIVE_ERROR_FLOOR: f64 = 1.0e-8;

/// Single-precision warning threshold: a discrete pole with `1 − |z| < FLOAT_POLE_PROXIMITY`
/// is flagged, because rounding its coefficient to `f32` moves `1 − |z|` by a relative
/// `≈ ε_f32 / (1 − |z|)`, i.e. more than `10⁻⁴` (the low-frequency gain changes by as much).
pub const FLOAT_POLE_PROXIMITY: f64 = 1.0e3 * f32::EPSILON as f64;
