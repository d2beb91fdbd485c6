//! Structured-singular-value scalings.
//!
//! * [`structure`] — the block structure of Δ (repeated real scalars, repeated complex
//!   scalars, full complex blocks), used by every crate that talks about μ.
//!
//! Architecture invariant: `dscale` is the only crate that depends on clarabel.

pub mod error;
pub mod structure;

pub use error::DscaleError;
pub use structure::{Block, BlockStructure};
