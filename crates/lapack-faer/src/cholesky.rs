//! Cholesky factorization and solve: `DPOTRF`, `DPOTRS`.
//!
//! $$A = U^\top U \ (\texttt{uplo} = \text{'U'}),\qquad A = L L^\top \ (\texttt{uplo} = \text{'L'}),
//!   \qquad A X = B \text{ from the factor.}$$
//!
//! Method: faer's blocked left-looking Cholesky (`Mat::llt`, no regularisation) on a
//! copy of the referenced triangle; the solve is two triangular solves with faer's
//! `triangular_solve` directly on the caller's factor. Reference: Golub & Van Loan,
//! *Matrix Computations*, 4th ed., §4.2 (Algorithm 4.2.2); LAPACK Users' Guide, 3rd
//! ed., §2.4 (DPOTRF/DPOTRS).
//!
//! `info` as LAPACK documents it: `-i` for the `i`-th argument illegal, and for
//! `DPOTRF` `k > 0` when the leading minor of order `k` is not positive definite (a
//! pivot `≤ 0` or NaN). On `info ≠ 0` the matrix is left as it was on entry (LAPACK
//! leaves a partial factor there; its content is unspecified by the documentation).
//! Only the triangle selected by `uplo` is read or written.

use std::ffi::{c_char, c_int};

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, MatMut, MatRef, Side, get_global_parallelism};

use faer::reborrow::ReborrowMut;

use crate::ffi::{mat_extent, max1, parse_uplo, slice, slice_mut, xerbla};

/// `DPOTRF`: Cholesky factorization of a symmetric positive definite `n × n` matrix.
///
/// On exit (info = 0) the `uplo` triangle of `a` holds `U` (A = UᵀU) or `L` (A = LLᵀ);
/// the other triangle is not referenced.
///
/// # Errors (`info`)
/// `-1` uplo not `'U'`/`'L'`; `-2` `n < 0`; `-4` `lda < max(1, n)`;
/// `k > 0`: the leading minor of order `k` is not positive definite.
///
/// # Safety
/// LAPACK contract: scalars readable, `info` writable, `a` readable and writable over
/// `lda × n` elements.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dpotrf_(
    uplo: *const c_char,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    info: *mut c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (uplo, n, lda) = unsafe { (*uplo, *n, *lda) };
    let up = parse_uplo(uplo);
    let code = if up.is_none() {
        -1
    } else if n < 0 {
        -2
    } else if lda < max1(n) {
        -4
    } else {
        0
    };
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DPOTRF", -code);
        return;
    }
    let upper = up == Some(true);
    let (n, lda) = (n as usize, lda as usize);
    if n == 0 {
        return;
    }
    // SAFETY: A is lda × n with lda ≥ n.
    let asl = unsafe { slice_mut(a, mat_extent(n, n, lda)) };
    let mut am = MatMut::from_column_major_slice_with_stride_mut(asl, n, n, lda);
    // Work on the lower triangle: for uplo = 'U' that is Aᵀ, whose factor L = Uᵀ.
    let mut tri = if upper { am.rb_mut().transpose_mut() } else { am.rb_mut() };
    let mut full = Mat::<f64>::zeros(n, n);
    for j in 0..n {
        for i in j..n {
            full[(i, j)] = tri[(i, j)];
        }
    }
    match full.llt(Side::Lower) {
        Ok(llt) => {
            let l = llt.L();
            for j in 0..n {
                for i in j..n {
                    tri[(i, j)] = l[(i, j)];
                }
            }
        }
        Err(faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index }) => {
            // SAFETY: info is a writable scalar.
            unsafe { *info = index as c_int + 1 };
        }
    }
}

/// `DPOTRS`: solves $A X = B$ with the Cholesky factor computed by [`dpotrf_`].
///
/// `a` holds `U` or `L` in the `uplo` triangle; `b` (`ldb × nrhs`) is overwritten by X.
///
/// # Errors (`info`)
/// `-1` uplo; `-2` `n < 0`; `-3` `nrhs < 0`; `-5` `lda < max(1, n)`; `-7` `ldb < max(1, n)`.
///
/// # Safety
/// LAPACK contract: scalars readable, `info` writable, `a` readable over `lda × n`,
/// `b` readable and writable over `ldb × nrhs`, not aliasing `a`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dpotrs_(
    uplo: *const c_char,
    n: *const c_int,
    nrhs: *const c_int,
    a: *const f64,
    lda: *const c_int,
    b: *mut f64,
    ldb: *const c_int,
    info: *mut c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (uplo, n, nrhs, lda, ldb) = unsafe { (*uplo, *n, *nrhs, *lda, *ldb) };
    let up = parse_uplo(uplo);
    let code = if up.is_none() {
        -1
    } else if n < 0 {
        -2
    } else if nrhs < 0 {
        -3
    } else if lda < max1(n) {
        -5
    } else if ldb < max1(n) {
        -7
    } else {
        0
    };
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DPOTRS", -code);
        return;
    }
    let upper = up == Some(true);
    let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
    if n == 0 || nrhs == 0 {
        return;
    }
    // SAFETY: A is lda × n (lda ≥ n) and B is ldb × nrhs (ldb ≥ n).
    let (asl, bsl) =
        unsafe { (slice(a, mat_extent(n, n, lda)), slice_mut(b, mat_extent(n, nrhs, ldb))) };
    let am = MatRef::from_column_major_slice_with_stride(asl, n, n, lda);
    let mut bm = MatMut::from_column_major_slice_with_stride_mut(bsl, n, nrhs, ldb);
    // Lower factor L with A = L Lᵀ (L = Uᵀ for uplo = 'U').
    let l = if upper { am.transpose() } else { am };
    let par = get_global_parallelism();
    solve_lower_triangular_in_place(l, bm.rb_mut(), par);
    solve_upper_triangular_in_place(l.transpose(), bm.rb_mut(), par);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, PAD, TOL, ch, int, rand_mat, rand_spd};
    use testkit::assert_mat_close;

    fn potrf(uplo: u8, a: &mut Buf) -> c_int {
        let (u, n, lda, mut info) = (ch(uplo), int(a.n), a.ld(), 99);
        // SAFETY: a is n × n with leading dimension lda.
        unsafe { dpotrf_(&u, &n, a.ptr_mut(), &lda, &mut info) };
        info
    }

    #[test]
    fn dpotrf_and_dpotrs_both_triangles() {
        for &n in &[1usize, 4, 9, 33] {
            let a0 = rand_spd(n as u64, n);
            for &uplo in b"Ul" {
                let upper = uplo == b'U';
                // Sentinel in the unreferenced triangle.
                let mut stored = a0.clone();
                for j in 0..n {
                    for i in 0..n {
                        if (upper && i > j) || (!upper && i < j) {
                            stored[(i, j)] = PAD;
                        }
                    }
                }
                let mut a = Buf::from_mat(stored.as_ref(), 2);
                assert_eq!(potrf(uplo, &mut a), 0);
                a.assert_padding();
                let f = a.to_mat();
                let mut tri = Mat::<f64>::zeros(n, n);
                for j in 0..n {
                    for i in 0..n {
                        if (upper && i <= j) || (!upper && i >= j) {
                            tri[(i, j)] = f[(i, j)];
                        } else {
                            assert_eq!(f[(i, j)], PAD, "other triangle written at ({i},{j})");
                        }
                    }
                }
                let recon = if upper { tri.transpose() * &tri } else { &tri * tri.transpose() };
                assert_mat_close(recon.as_ref(), a0.as_ref(), TOL, TOL);

                let nrhs = 3;
                let x0 = rand_mat(7, n, nrhs);
                let mut b = Buf::from_mat((&a0 * &x0).as_ref(), 1);
                let (u, nn, nr, lda, ldb, mut info) =
                    (ch(uplo), int(n), int(nrhs), a.ld(), b.ld(), 99);
                // SAFETY: a holds the n × n factor, b is n × nrhs.
                unsafe { dpotrs_(&u, &nn, &nr, a.ptr(), &lda, b.ptr_mut(), &ldb, &mut info) };
                assert_eq!(info, 0);
                assert_mat_close(b.to_mat().as_ref(), x0.as_ref(), TOL, TOL);
                b.assert_padding();
            }
        }
    }

    #[test]
    fn dpotrf_reports_the_first_non_positive_leading_minor() {
        // Leading 2×2 block positive definite, the 3×3 leading minor is not.
        let a0 = faer::mat![
            [4.0, 2.0, 0.0, 0.0],
            [2.0, 3.0, 4.0, 0.0],
            [0.0, 4.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 5.0]
        ];
        for &uplo in b"UL" {
            let mut a = Buf::from_mat(a0.as_ref(), 1);
            assert_eq!(potrf(uplo, &mut a), 3);
        }
        let mut neg = Buf::from_mat(faer::mat![[-1.0, 0.0], [0.0, 1.0]].as_ref(), 0);
        assert_eq!(potrf(b'L', &mut neg), 1);
        let mut nan = Buf::from_mat(faer::mat![[1.0, 0.0], [0.0, f64::NAN]].as_ref(), 0);
        assert!(potrf(b'U', &mut nan) > 0);
    }

    #[test]
    fn cholesky_rejects_each_bad_argument() {
        let mut a = Buf::filled(3, 3, 0, 1.0);
        for (uplo, n, lda, want) in [(b'X', 2, 3, -1), (b'U', -1, 3, -2), (b'L', 3, 2, -4)] {
            let (u, mut info) = (ch(uplo), 0);
            // SAFETY: rejected before the array is touched.
            unsafe { dpotrf_(&u, &n, a.ptr_mut(), &lda, &mut info) };
            assert_eq!(info, want);
            assert_eq!(take_last_error().map(|e| e.position), Some(-want));
        }
        let mut b = Buf::filled(3, 2, 0, 2.0);
        for (uplo, n, nrhs, lda, ldb, want) in [
            (b'X', 2, 1, 3, 3, -1),
            (b'U', -1, 1, 3, 3, -2),
            (b'U', 2, -1, 3, 3, -3),
            (b'U', 3, 1, 2, 3, -5),
            (b'U', 3, 1, 3, 2, -7),
        ] {
            let (u, mut info) = (ch(uplo), 0);
            // SAFETY: rejected before the arrays are touched.
            unsafe { dpotrs_(&u, &n, &nrhs, a.ptr(), &lda, b.ptr_mut(), &ldb, &mut info) };
            assert_eq!(info, want);
            assert!(b.data.iter().all(|&x| x == 2.0));
        }
        assert!(a.data.iter().all(|&x| x == 1.0));
    }
}
