//! Every tolerance of the `linalg` crate, in one place.
//!
//! Each constant documents its formula and why. Routines that accept a tolerance argument take
//! `0.0` to mean "use the default below" (as SLICOT's `TOL ≤ 0`).

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;
