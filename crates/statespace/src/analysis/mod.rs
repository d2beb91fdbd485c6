//! System analysis: poles, transmission zeros, DC gain, stability, controllability and
//! observability.
//!
//! * [`poles`](mod@poles) — eigenvalues of `A`, [`is_stable`], [`stability_margin`] and the
//!   crate's one per-pole stability-boundary test ([`boundary_distance`], [`is_pole_stable`]).
//! * [`zeros`](mod@zeros) — transmission zeros (Emami-Naeini & Van Dooren 1982).
//! * [`gain`] — [`dcgain`] / [`dc_gain`].
//! * [`structure`] — [`ctrb`], [`obsv`] and the PBH tests ([`controllability`],
//!   [`is_controllable`], [`is_stabilizable`], …).

pub mod gain;
pub mod poles;
pub mod structure;
pub mod zeros;

pub use gain::{DcGain, dc_gain, dcgain};
pub use poles::{
    StabilityMargin, boundary_distance, is_pole_on_boundary, is_pole_stable, is_stable, poles,
    stability_margin,
};
pub use structure::{
    PbhMode, PbhTest, controllability, ctrb, detectability, is_controllable, is_detectable,
    is_observable, is_stabilizable, observability, obsv, stabilizability,
};
pub use zeros::{Zeros, transmission_zeros, zeros};
