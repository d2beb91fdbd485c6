//! Pure-Rust BLAS/LAPACK symbols implemented on faer.
//!
//! clarabel's PSD cone (its `sdp` feature) calls eleven double-precision BLAS/LAPACK
//! routines through the `blas`/`lapack` FFI crates, which only *declare* them. This
//! crate *defines* them with the Fortran ABI (`#[unsafe(no_mangle)] extern "C"`,
//! trailing underscore, every argument by pointer, column-major arrays with leading
//! dimensions, no hidden string lengths), so an SDP program links and runs on a
//! machine without any system BLAS/LAPACK:
//!
//! | family | symbols | module |
//! |---|---|---|
//! | level-3 BLAS | [`dgemm_`], [`dsyrk_`], [`dsyr2k_`] | `blas3` |
//! | level-2 BLAS | [`dgemv_`], [`dsymv_`] | `blas2` |
//! | Cholesky | [`dpotrf_`], [`dpotrs_`] | `cholesky` |
//! | symmetric eigenproblem | [`dsyevr_`] | `eig_sym` |
//! | SVD | [`dgesdd_`], [`dgesvd_`] | `svd` |
//! | LU solve | [`dgesv_`] | `lu` |
//!
//! Each routine documents its options, `info` codes and workspace rules; they follow
//! the LAPACK documentation (negative `info` = position of the illegal argument,
//! positive = the routine's failure, workspace queries with `lwork = -1`). Where the
//! numerical method differs from LAPACK's (e.g. `dsyevr_` is not MRRR) the module
//! says so.
//!
//! # Illegal arguments
//! Reference BLAS/LAPACK call `XERBLA`, which prints and stops the process. Here a
//! routine never aborts: it returns without writing any output (LAPACK routines set
//! `info`), and records an [`ArgumentError`] readable with [`take_last_error`]. No
//! `xerbla_` symbol is defined.
//!
//! # Linking
//! The linker only pulls in a crate that is referenced. A crate or program that uses
//! clarabel's `sdp` feature must therefore mention this crate once, e.g.
//!
//! ```
//! use lapack_faer as _;
//! // or, inside a function that runs before the solver: lapack_faer::link();
//! ```
//!
//! # Precision
//! Only the double-precision routines are defined. clarabel also declares the
//! single-precision ones (`sgemm_`, `ssyevr_`, …) for `DefaultSolver<f32>`, but they
//! are discarded at link time unless an `f32` SDP is actually solved.
//!
//! # Feature `openblas`
//! With the `openblas` feature the crate defines nothing and instead links the system
//! OpenBLAS (which provides BLAS and LAPACK) through `openblas-src` with its `system`
//! feature, for speed on machines that have it (`libopenblas-dev` on Debian). The
//! rest of the API ([`link`], [`take_last_error`]) stays available; OpenBLAS reports
//! illegal arguments through its own `xerbla`.

#[cfg(not(feature = "openblas"))]
mod blas2;
#[cfg(not(feature = "openblas"))]
mod blas3;
#[cfg(not(feature = "openblas"))]
mod cholesky;
#[cfg(not(feature = "openblas"))]
mod eig_sym;
// With `openblas` only the error record is used; the FFI helpers serve our own routines.
#[cfg_attr(feature = "openblas", allow(dead_code))]
mod ffi;
#[cfg(not(feature = "openblas"))]
mod lu;
#[cfg(not(feature = "openblas"))]
mod svd;
#[cfg(all(test, not(feature = "openblas")))]
mod testutil;

#[cfg(feature = "openblas")]
extern crate openblas_src;

#[cfg(not(feature = "openblas"))]
pub use blas2::{dgemv_, dsymv_};
#[cfg(not(feature = "openblas"))]
pub use blas3::{dgemm_, dsyr2k_, dsyrk_};
#[cfg(not(feature = "openblas"))]
pub use cholesky::{dpotrf_, dpotrs_};
#[cfg(not(feature = "openblas"))]
pub use eig_sym::dsyevr_;
pub use ffi::{ArgumentError, take_last_error};
#[cfg(not(feature = "openblas"))]
pub use lu::dgesv_;
#[cfg(not(feature = "openblas"))]
pub use svd::{dgesdd_, dgesvd_};

/// Does nothing; calling it (or writing `use lapack_faer as _;`) makes sure the
/// linker keeps this crate, and with it the BLAS/LAPACK symbols, in the final binary.
#[inline(never)]
pub fn link() {}
