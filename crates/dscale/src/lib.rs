//! Structured-singular-value scalings.
//!
//! * [`structure`] — the block structure of Δ (repeated real scalars, repeated complex
//!   scalars, full complex blocks), used by every crate that talks about μ.
//! * [`scalings`] — D and G scalings and the certificate [`certify`] that turns them into a
//!   guaranteed upper bound.
//! * [`certificate`] — the Cholesky certificate of `σ̄(D M D⁻¹) ≤ L` at trial levels,
//!   [`certificate::lowest_certified_level`] (crate `mu`'s power-scaling bound), beside the
//!   eigenvalue certificate [`certify`].
//! * [`upper_osborne`] — the fast complex upper bound [`upper_bound_fast`]: Osborne
//!   balancing, then quasi-Newton descent on σ̄(D M D⁻¹).
//! * [`upper_lmi`] — the exact LMI bounds [`upper_bound_lmi`] (D for complex structures,
//!   D–G of [`upper_mixed`] with real blocks), SDPs solved with clarabel on the BLAS/LAPACK
//!   symbols of `lapack-faer`.
//! * [`fit`] — D-scale fitting: log-Chebyshev LP fit of |D(jω)| and spectral factorisation
//!   to a stable, minimum-phase D(s) ([`fit_magnitude`], [`fit_scalings`]); sensitivity
//!   bands of the scalings and the fit within them ([`scaling_bands`], [`fit_scalings_band`]).
//! * [`lmi`] — the SDP assembler [`SdpBuilder`](lmi::SdpBuilder) (Hermitian and real
//!   symmetric LMIs, linear rows) on clarabel, with point verification; also used by
//!   `synth`'s LMI H∞ synthesis.
//! * [`tol`] — every tolerance of the crate.
//!
//! Architecture invariant: `dscale` is the only crate that depends on clarabel.

pub mod bound;
pub mod certificate;
pub mod error;
pub mod fit;
pub mod fit_g;
mod hermitian;
pub mod lmi;
pub mod scalings;
pub mod structure;
pub mod tol;
pub mod upper_lmi;
pub mod upper_mixed;
pub mod upper_osborne;

// The BLAS/LAPACK symbols clarabel's SDP path links against.
use lapack_faer as _;

pub use bound::{SdpFailure, SolverStatus, UpperBound, UpperMethod};
pub use error::DscaleError;
pub use fit::{
    BlockFit, DFit, FitCache, FitOptions, FitOrder, ScalarFit, ScalingBands, fit_magnitude,
    fit_magnitude_band, fit_magnitude_band_centred, fit_magnitude_weighted, fit_scalings,
    fit_scalings_band, fit_scalings_band_centred, fit_scalings_cached, scaling_bands,
};
pub use fit_g::{GFit, GFitOptions, fit_h_magnitude, fit_para_skew};
pub use scalings::{GScalings, Scalings, certify};
pub use structure::{Block, BlockStructure};
pub use upper_lmi::{LmiOptions, upper_bound_lmi};
pub use upper_osborne::{FastOptions, upper_bound_fast};
