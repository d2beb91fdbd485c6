//! Controller export: from a designed (or reduced) controller to code that runs on the target.
//!
//! * [`to_json`] / [`from_json`] — state-space JSON in the report's schema
//!   (`{"a","b","c","d","ts","inputs","outputs"}`, exact round trip).
//! * [`to_matlab`] — a MATLAB/Octave script rebuilding the controller with `ss(...)`.
//! * [`realize`] — state coordinates for finite-precision robustness: balanced
//!   (square-root) or real modal / block-diagonal form, with the transformation's condition.
//! * [`discretize`] — `c2d` at a fixed sample time (ZOH, Tustin with optional pre-warping) with
//!   a [`DiscretizationReport`]: discrete poles, the Nyquist sample-time check, and the
//!   deviation of the discrete frequency response from the continuous one up to Nyquist.
//! * [`generate_c`] / [`generate_rust`] — allocation-free C99 (header + source) and
//!   `no_std`-compatible Rust implementing `u = Cx + Dy; x ← Ax + By (+ L(u_sat − u))` in
//!   `double`/`float`, with optional output saturation and back-calculation anti-windup.
//! * [`export_controller`] — all of the above in one call (what the `.mu` `export`
//!   statement runs).
//!
//! Errors are [`ExportError`]; tolerances and default thresholds are in [`tol`].
//!
//! Architecture invariant: `export` produces text and data; it never prints and never
//! touches the file system (the CLI writes the files).

mod bundle;
mod codegen;
mod discretize;
pub mod error;
mod ident;
mod json;
mod matlab;
mod realization;
pub mod tol;

pub use bundle::{ExportBundle, ExportOptions, export_controller};
pub use codegen::{
    AntiWindup, CCode, CodegenOptions, Precision, RustCode, Saturation, generate_c, generate_rust,
};
pub use discretize::{DiscretizationReport, DiscretizeOptions, discretize};
pub use error::ExportError;
pub use ident::check_identifier;
pub use json::{from_json, from_json_str, to_json, to_json_string};
pub use matlab::to_matlab;
pub use realization::{Realization, Realized, realize};
