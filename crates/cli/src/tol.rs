//! Tolerances of the `cli` crate (it computes almost nothing; these are for reading reports).

/// Relative agreement, `|a − b| ≤ REFERENCE_MATCH_REL · max(1, |b|)`, between a reported
/// `error_max` of an `lsim` job and `max |y₁ − u_k|` recomputed from the reported samples, to
/// tell which input `k` is the reference when the report does not name it. Both come from
/// the same f64 samples, so they agree to rounding (a subtraction per sample); 1e-9 leaves
/// room for a differently ordered reduction while two different inputs practically never
/// match that closely.
pub const REFERENCE_MATCH_REL: f64 = 1e-9;
