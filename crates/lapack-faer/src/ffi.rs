//! Shared helpers for the Fortran calling convention: option characters, array extents,
//! raw-pointer to slice conversion and the `xerbla`-like error record.
//!
//! Every routine of this crate follows the reference BLAS/LAPACK conventions:
//! all arguments are passed by pointer, matrices are column-major with a leading
//! dimension, character options are case-insensitive single bytes, and there is no
//! hidden string-length argument (the `blas-sys`/`lapack-sys` declarations that
//! clarabel uses have none).

use std::cell::Cell;
use std::ffi::c_char;

/// An illegal argument detected by one of the routines of this crate.
///
/// Reference BLAS reports an illegal argument by calling `XERBLA`, which prints a
/// message and stops the program. This crate never aborts the process: the
/// routine returns without touching any output and records the error here
/// (thread-local), where [`take_last_error`] can read it. LAPACK routines also
/// return the same value, negated, in their `info` argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ArgumentError {
    /// Upper-case routine name without the trailing underscore, e.g. `"DGEMM"`.
    pub routine: &'static str,
    /// One-based position of the first illegal argument (XERBLA's `INFO`).
    pub position: i32,
}

impl std::fmt::Display for ArgumentError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "parameter number {} had an illegal value on entry to {}",
            self.position, self.routine
        )
    }
}

impl std::error::Error for ArgumentError {}

thread_local! {
    static LAST_ERROR: Cell<Option<ArgumentError>> = const { Cell::new(None) };
}

/// Returns and clears the last illegal-argument error recorded on this thread.
///
/// BLAS routines have no `info` argument; this is the only way to observe their
/// argument checks. `None` means no routine rejected its arguments since the last call.
pub fn take_last_error() -> Option<ArgumentError> {
    LAST_ERROR.with(Cell::take)
}

/// Records an illegal argument (our replacement for `XERBLA`).
pub(crate) fn xerbla(routine: &'static str, position: i32) {
    LAST_ERROR.with(|e| e.set(Some(ArgumentError { routine, position })));
}

/// Fortran `LSAME`: case-insensitive comparison of an option character.
pub(crate) fn lsame(c: c_char, want: u8) -> bool {
    (c as u8).eq_ignore_ascii_case(&want)
}

/// `TRANS`-style option of BLAS: `N` (no transpose) or `T`/`C` (transpose; the
/// conjugate transpose equals the transpose for real data).
pub(crate) fn parse_trans(c: c_char) -> Option<bool> {
    if lsame(c, b'N') {
        Some(false)
    } else if lsame(c, b'T') || lsame(c, b'C') {
        Some(true)
    } else {
        None
    }
}

/// `UPLO` option: `Some(true)` for `U`, `Some(false)` for `L`.
pub(crate) fn parse_uplo(c: c_char) -> Option<bool> {
    if lsame(c, b'U') {
        Some(true)
    } else if lsame(c, b'L') {
        Some(false)
    } else {
        None
    }
}

/// Number of elements a column-major `m × n` array with leading dimension `ld`
/// actually spans: `ld·(n−1) + m`, or 0 when the array is empty.
///
/// This is the smallest extent the documentation guarantees; using `ld·n` would read
/// past the end of a sub-matrix passed as the trailing block of a larger array.
pub(crate) fn mat_extent(m: usize, n: usize, ld: usize) -> usize {
    if m == 0 || n == 0 { 0 } else { ld * (n - 1) + m }
}

/// Number of elements a BLAS vector of length `n` and increment `inc` spans:
/// `1 + (n−1)·|inc|`, or 0 when `n = 0`.
pub(crate) fn vec_extent(n: usize, inc: isize) -> usize {
    if n == 0 { 0 } else { 1 + (n - 1) * inc.unsigned_abs() }
}

/// Offset of element `i` (0-based) of a BLAS vector of length `n` and increment `inc`.
///
/// For a negative increment the vector is stored backwards, starting at offset
/// `(n−1)·|inc|` (reference BLAS: `KX = 1 − (N−1)·INCX`).
pub(crate) fn vec_offset(i: usize, n: usize, inc: isize) -> usize {
    if inc > 0 { i * inc.unsigned_abs() } else { (n - 1 - i) * inc.unsigned_abs() }
}

/// `max(1, n)` for the leading-dimension checks.
pub(crate) fn max1(n: i32) -> i32 {
    n.max(1)
}

/// Builds a shared slice of `len` elements from a Fortran array argument.
///
/// # Safety
/// When `len > 0`, `p` must be valid for reads of `len` elements and not mutated
/// for `'a`. When `len == 0` the pointer is not used (it may be null).
pub(crate) unsafe fn slice<'a, T>(p: *const T, len: usize) -> &'a [T] {
    if len == 0 {
        &[]
    } else {
        // SAFETY: guaranteed by the caller (len > 0 elements readable at p).
        unsafe { std::slice::from_raw_parts(p, len) }
    }
}

/// Builds a mutable slice of `len` elements from a Fortran array argument.
///
/// # Safety
/// When `len > 0`, `p` must be valid for reads and writes of `len` elements and not
/// aliased by any other live reference for `'a`. When `len == 0` the pointer is not
/// used (it may be null).
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, len: usize) -> &'a mut [T] {
    if len == 0 {
        &mut []
    } else {
        // SAFETY: guaranteed by the caller (len > 0 elements writable at p, unaliased).
        unsafe { std::slice::from_raw_parts_mut(p, len) }
    }
}

/// Gathers a strided BLAS vector into a contiguous one.
pub(crate) fn gather(x: &[f64], n: usize, inc: isize) -> Vec<f64> {
    (0..n).map(|i| x[vec_offset(i, n, inc)]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn extents_and_offsets() {
        assert_eq!(mat_extent(3, 4, 5), 18);
        assert_eq!(mat_extent(0, 4, 5), 0);
        assert_eq!(mat_extent(3, 0, 5), 0);
        assert_eq!(vec_extent(4, -2), 7);
        assert_eq!(vec_extent(0, 3), 0);
        assert_eq!(vec_offset(0, 4, -2), 6);
        assert_eq!(vec_offset(3, 4, -2), 0);
        assert_eq!(vec_offset(3, 4, 2), 6);
        assert_eq!(gather(&[1.0, 9.0, 2.0, 9.0, 3.0], 3, -2), vec![3.0, 2.0, 1.0]);
    }

    #[test]
    fn options_are_case_insensitive() {
        assert_eq!(parse_trans(b'n' as c_char), Some(false));
        assert_eq!(parse_trans(b'c' as c_char), Some(true));
        assert_eq!(parse_trans(b'x' as c_char), None);
        assert_eq!(parse_uplo(b'u' as c_char), Some(true));
        assert_eq!(parse_uplo(b'L' as c_char), Some(false));
        assert_eq!(parse_uplo(b'A' as c_char), None);
    }

    #[test]
    fn error_record_is_taken_once() {
        xerbla("DTEST", 3);
        assert_eq!(take_last_error(), Some(ArgumentError { routine: "DTEST", position: 3 }));
        assert_eq!(take_last_error(), None);
    }
}
