//! Test helpers shared by dkit's crates (dev-dependency only).
//!
//! * [`approx`] — one approximate-comparison helper with absolute and relative tolerance,
//!   whose failure message names the worst entry.
//! * [`strategies`] — proptest strategies and seeded generators for matrices and systems
//!   (random, stable, clustered and defective spectra).
//! * [`refdata`] — loader for the reference JSON files in `tests/data/` (row-major nested
//!   lists, complex matrices as `{"re": .., "im": ..}`).
//!
//! Nothing here is used by library code; it exists so every crate tests the same way.

pub mod approx;
pub mod refdata;
pub mod strategies;

pub use approx::{assert_mat_close, frob, max_abs_diff};
