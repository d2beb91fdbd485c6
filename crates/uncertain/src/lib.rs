//! Uncertain parameters and dynamics as linear fractional transformations.
//!
//! Placeholder crate docs, replaced below.

pub mod algebra;
pub mod atom;
pub mod error;
pub mod lftdata;
pub mod robstab;
pub mod tol;
pub mod uss;
pub mod utf;

pub use algebra::{
    feedback, lft_lower, parallel, series, star, uappend, uconnect, uhconcat, uvconcat,
};
pub use atom::{Atom, AtomKind, Range};
pub use error::{Result, UncertainError};
pub use lftdata::{AtomInfo, AtomValue, LftData, lftdata, sample_values, usample, usubs};
pub use robstab::{RobStab, RobustOptions, WorstValue, robstab};
pub use uss::{Occurrence, Umat, Uss, ucomplex, ultidyn, ultidyn_weighted, ureal};
pub use utf::utf;
