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

/// Most points of a frequency grid `[min, max, points]` (`omega:` of `robstab`, `robperf`,
/// `musyn`): every point costs one μ bound (an LMI for real atoms), and 10 000 points over
/// the usual six decades already resolve peaks far below the bounds' own accuracy.
pub const GRID_MAX_POINTS: usize = 10_000;

/// Samples of `lsim(…, t_final: T)` when `dt:` is not given: 1001 points (`dt = T/1000`)
/// resolve signals whose fastest feature (a pulse, a square-wave edge) lasts ≥ 0.5 % of `T`;
/// give `dt:` for shorter ones.
pub const LSIM_SAMPLES: usize = 1001;

/// Most samples of an `lsim` time grid (`t_final/dt + 1`): the report stores every sample of
/// every channel, so 10⁶ samples (8 MB per channel) is the practical limit.
pub const LSIM_MAX_SAMPLES: usize = 1_000_000;
