//! System norms.
//!
//! * [`hinfnorm`] — `‖G‖∞ = sup_ω σ̄(G(jω))` with the peak frequency, by the quadratically
//!   convergent Hamiltonian iteration of Bruinsma & Steinbuch (1990) ([`hinf_bruinsma_steinbuch`]).
//! * [`h2norm`] — `‖G‖₂` from the Cholesky factor of a Gramian (Hammarling) ([`h2`]).
//!
//! Both work for continuous and discrete models. An unstable model has infinite norms, which
//! are returned as `f64::INFINITY` in an `Ok` result (an outcome, not bad input).

pub mod h2;
pub mod hinf_bruinsma_steinbuch;

pub use h2::{H2Norm, h2norm};
pub use hinf_bruinsma_steinbuch::{HinfNorm, hinfnorm};
