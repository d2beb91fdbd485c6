//! Every tolerance and iteration limit of the `uncertain` crate, in one place.
//!
//! Each constant documents its formula and the reason for it. Options that expose a tolerance
//! take `0.0` (or `0` for counts) to mean "use the default below", as SLICOT's `TOL ≤ 0`.

/// Two atoms with the same name are the same atom when their defining numbers (nominal,
/// range ends, radius, bound) agree to `ATOM_MATCH · max(1, |x|)`: a few ulps of slack for
/// values that went through a percentage or a `PlusMinus` conversion, far below any
/// meaningful difference between two uncertainty descriptions.
pub const ATOM_MATCH: f64 = 1e-12;

/// A complex value z = |z|e^{jφ} is interpolated by the constant ±|z| instead of a
/// first-order all-pass `±|z|(α − s)/(α + s)` when its phase is within `2·ALLPASS_RATIO`
/// rad of 0 or π. Such phases need a corner α outside `[ALLPASS_RATIO·ω₀, ω₀/ALLPASS_RATIO]`:
/// a pole so slow that the stability test cannot tell it from the imaginary axis, or so fast
/// that it is numerically a constant. The phase error of the constant (≤ 2e-6 rad) only moves
/// the destabilising scale found by the line search, which is certified by poles anyway.
pub const ALLPASS_RATIO: f64 = 1e-6;

/// Number of equally spaced scales `t ∈ (0, t_max]` at which the destabilisation line search
/// of `robstab` first checks closed-loop stability before bisecting the first unstable cell.
/// Instability along a ray `t·Q` sets in at the first crossing; 64 cells resolve it to 1.6 %
/// before bisection, enough to avoid jumping over a short stable window in practice.
pub const LINE_SEARCH_POINTS: usize = 64;

/// The line search covers `t ∈ (0, LINE_SEARCH_REACH · t_est]`, where `t_est` is the μ-based
/// estimate of the margin along that direction (`1/μ̄`, the guaranteed-stable radius on the
/// grid). A factor 4 covers the usual gap between the upper and lower μ bounds of mixed
/// real/complex problems (Young & Doyle 1997 report gaps below a factor 2 on their examples).
pub const LINE_SEARCH_REACH: f64 = 4.0;

/// Relative width `(t_hi − t_lo)/t_hi` at which the bisection of the destabilising scale stops:
/// `1e-10`, so the closed-loop pole at the reported scale lies within about `1e-10·‖A‖` of
/// the imaginary axis (the crossing is simple, so the pole moves linearly in t).
pub const LINE_SEARCH_REL_TOL: f64 = 1e-10;

/// Maximum bisection steps of the line search (`log₂(1/LINE_SEARCH_REL_TOL) ≈ 34`, plus slack).
pub const LINE_SEARCH_MAX_STEPS: usize = 60;

/// Relative tolerance of the worst-case gain bisection at one frequency:
/// stop when `(γ_hi − γ_lo) ≤ WCGAIN_REL_TOL · γ_hi`. 1e-3 is the accuracy at which gains are
/// read (0.01 dB); each step costs one μ upper bound.
pub const WCGAIN_REL_TOL: f64 = 1e-3;

/// Maximum bisection steps per frequency of the worst-case gain (`log₂(1/1e-3) ≈ 10`, plus
/// the doubling phase that brackets γ).
pub const WCGAIN_MAX_STEPS: usize = 40;

/// Points per decade of the automatic frequency grid of the robust analyses (`0` in the
/// options → this value). 10 points per decade resolve peaks with damping ratio ≳ 0.1 before
/// the golden-section refinement of `mu::mussv_system`; peaks of real μ need no grid point
/// (`robstab` evaluates μ at the crossing frequency of its line search).
pub const POINTS_PER_DECADE: usize = 10;

/// Default first-order all-pass corner frequencies of random LTI samples of an `ultidyn`
/// atom are drawn log-uniformly in `[1/USAMPLE_CORNER_SPREAD, USAMPLE_CORNER_SPREAD]` rad/s.
/// Not a tolerance but a documented modelling default: two decades around 1 rad/s.
pub const USAMPLE_CORNER_SPREAD: f64 = 10.0;
