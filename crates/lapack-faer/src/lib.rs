//! Pure-Rust BLAS/LAPACK symbols implemented on faer (work in progress).

/// Forces the linker to keep this crate.
pub fn link() {}
