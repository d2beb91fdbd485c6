//! Every tolerance of the `statespace` crate, in one place.
//!
//! Functions that take a tolerance treat `0.0` (or `None`) as "use the default below".

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Two sample times are "the same" when they agree to this relative tolerance
/// (sample times typed as decimals, e.g. 0.1 vs 1/10, must match).
pub const SAMPLE_TIME_MATCH: f64 = 1e-9;
