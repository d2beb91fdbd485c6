//! Linear time-invariant models and what a control engineer does with them.
//!
//! * [`model`] — [`Ss`]: `(A, B, C, D)` in continuous or discrete time with named signals.
//! * [`tf`], [`poly`], [`convert`], [`mod@minreal`] — transfer functions, polynomials, ss ↔ tf,
//!   minimal realization.
//! * [`interconnect`] — series, parallel, feedback, append, concatenation, inverse, dual,
//!   LFTs, the Redheffer star product and `connect` by signal names.
//! * [`analysis`] — poles, transmission zeros, DC gain, stability, controllability and
//!   observability.
//! * [`freq`] — frequency response on a grid through one Hessenberg reduction.
//! * [`time`] — step, impulse and `lsim` by exact zero-/first-order-hold discretization;
//!   `c2d`/`d2c`, step metrics, test signals.
//! * [`norm`] — H∞ norm (Bruinsma–Steinbuch) and H2 norm.
//!
//! Architecture invariant: `statespace` never prints and never touches the file system.
//! Tolerances live in [`tol`]; errors are [`SsError`].

pub mod analysis;
pub mod convert;
pub mod error;
pub mod freq;
pub mod interconnect;
pub mod minreal;
pub mod model;
pub mod norm;
pub mod poly;
pub mod tf;
pub mod time;
pub mod tol;

#[cfg(feature = "nalgebra")]
pub mod interop;

pub use convert::{ss_to_tf, tf_to_ss};
pub use error::SsError;
pub use interconnect::{
    FeedbackSign, connect, feedback, lft_lower, lft_upper, parallel, series, star,
};
pub use minreal::{Minreal, minreal};
pub use model::{Ss, Time};
pub use poly::Poly;
pub use tf::Tf;
