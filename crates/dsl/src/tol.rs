//! Numerical settings of job execution, each with its reason.
//!
//! The solvers own their tolerances (each crate's `tol.rs`); these constants only choose how
//! the DSL calls them and how dense the plotted curves are.

/// Relative accuracy requested from `hinfnorm`: `0.0` selects the solver's default
/// (`statespace::tol::HINF_REL_TOL`, `1e-10`), so the report carries the certified bracket.
pub const HINF_REL_TOL: f64 = 0.0;

/// Hankel singular values below `zero_tol · σ₁` count as zero: `0.0` selects `reduce`'s
/// default (`n·ε`-scaled), the one `balred`/`hankelmr` use too.
pub const HSV_ZERO_TOL: f64 = 0.0;

/// Frequency points per decade of the plotted singular-value and μ curves: 40 resolves a
/// resonance of damping ζ ≥ 0.03 to a few percent (the peak itself is computed exactly by
/// `hinfnorm`, the curves are for the eye).
pub const POINTS_PER_DECADE: usize = 40;

/// Samples of a `step(…, t_final: T)` response when `samples:` is not given: 501 points give
/// metrics (rise, settling time by linear interpolation) to 0.2 % of `T`.
pub const STEP_SAMPLES: usize = 501;

/// `step(…, perturb: …)` simulates all `2^k` corners of the perturbation box for up to this
/// many real atoms (256 responses), and only the all-+ and all-− corners beyond: the step
/// metrics are not monotone in the parameters, so corners are the candidates, but their
/// number grows exponentially.
pub const PERTURB_MAX_ATOMS: usize = 8;
