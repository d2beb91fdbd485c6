//! LU factorization with partial pivoting and solve: `DGESV`.
//!
//! $$A = P L U,\qquad A X = B.$$
//!
//! Method: Toledo's recursive LU with partial (row) pivoting, the algorithm of
//! LAPACK's `DGETRF2`: split the columns in halves, factor the left panel
//! recursively, apply its row interchanges to the right half, compute
//! `A12 ← L11⁻¹ A12` and the Schur complement `A22 ← A22 − A21 A12` with faer's
//! triangular solve and matrix product, factor `A22` recursively and apply its
//! interchanges back to the left half. The pivot of a single column is its first
//! entry of largest magnitude (`IDAMAX`). A zero pivot does not stop the
//! factorization: the column is left unscaled and the first such position is
//! reported, exactly as LAPACK does, so `ipiv`, `L` and `U` have LAPACK's meaning
//! (faer's own LU would divide by the zero pivot).
//!
//! Reference: S. Toledo, "Locality of reference in LU decomposition with partial
//! pivoting", SIAM J. Matrix Anal. Appl. 18(4), 1997; LAPACK `DGETRF2`/`DGESV`.

use std::ffi::c_int;

use faer::linalg::matmul::matmul;
use faer::linalg::triangular_solve::{
    solve_unit_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Accum, MatMut, Par, get_global_parallelism};

use faer::reborrow::{Reborrow, ReborrowMut};

use crate::ffi::{mat_extent, max1, slice_mut, xerbla};

/// Safe minimum (LAPACK `DLAMCH('S')`): below it the reciprocal of a pivot overflows,
/// so the column is divided entry by entry instead of scaled by the reciprocal.
const SAFE_MIN: f64 = f64::MIN_POSITIVE;

/// Swaps rows `i` and `j` of `a`.
fn swap_rows(mut a: MatMut<'_, f64>, i: usize, j: usize) {
    if i != j {
        for c in 0..a.ncols() {
            let t = a[(i, c)];
            a[(i, c)] = a[(j, c)];
            a[(j, c)] = t;
        }
    }
}

/// Applies the interchanges `ipiv[k]` (0-based absolute row indices) for rows
/// `start + k` to `a`, in increasing `k`.
fn apply_swaps(mut a: MatMut<'_, f64>, ipiv: &[usize], start: usize) {
    for (k, &p) in ipiv.iter().enumerate() {
        swap_rows(a.rb_mut(), start + k, p);
    }
}

/// Recursive LU with partial pivoting of the `m × n` matrix `a` in place.
///
/// `ipiv` (length `min(m, n)`) receives 0-based pivot rows; returns the 1-based
/// index of the first exactly-zero pivot, or 0.
pub(crate) fn getrf_recursive(mut a: MatMut<'_, f64>, ipiv: &mut [usize], par: Par) -> usize {
    let (m, n) = (a.nrows(), a.ncols());
    let mn = m.min(n);
    if mn == 0 {
        return 0;
    }
    if m == 1 {
        ipiv[0] = 0;
        return usize::from(a[(0, 0)] == 0.0);
    }
    if n == 1 {
        let mut p = 0;
        let mut best = a[(0, 0)].abs();
        for i in 1..m {
            let v = a[(i, 0)].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        ipiv[0] = p;
        if a[(p, 0)] == 0.0 {
            return 1;
        }
        swap_rows(a.rb_mut(), 0, p);
        let piv = a[(0, 0)];
        if piv.abs() >= SAFE_MIN {
            let r = 1.0 / piv;
            for i in 1..m {
                a[(i, 0)] *= r;
            }
        } else {
            for i in 1..m {
                a[(i, 0)] /= piv;
            }
        }
        return 0;
    }
    let n1 = mn / 2;
    let n2 = n - n1;
    let mut info = getrf_recursive(a.rb_mut().subcols_mut(0, n1), &mut ipiv[..n1], par);
    apply_swaps(a.rb_mut().subcols_mut(n1, n2), &ipiv[..n1], 0);
    {
        let (left, right) = a.rb_mut().split_at_col_mut(n1);
        let (a11, a21) = left.split_at_row_mut(n1);
        let (mut a12, a22) = right.split_at_row_mut(n1);
        solve_unit_lower_triangular_in_place(a11.rb(), a12.rb_mut(), par);
        matmul(a22, Accum::Add, a21.rb(), a12.rb(), -1.0, par);
    }
    let info2 =
        getrf_recursive(a.rb_mut().submatrix_mut(n1, n1, m - n1, n2), &mut ipiv[n1..mn], par);
    if info == 0 && info2 > 0 {
        info = info2 + n1;
    }
    for p in &mut ipiv[n1..mn] {
        *p += n1;
    }
    apply_swaps(a.rb_mut().subcols_mut(0, n1), &ipiv[n1..mn], n1);
    info
}

/// `DGESV`: solves $A X = B$ for a general `n × n` matrix by LU with partial pivoting.
///
/// On exit `a` holds `L` (unit diagonal not stored) and `U` of `A = P L U`, `ipiv`
/// the 1-based pivot rows (row `i` was interchanged with row `ipiv[i]`), and `b`
/// (`ldb × nrhs`) the solution `X` when `info = 0`.
///
/// # Errors (`info`)
/// `-1` `n < 0`; `-2` `nrhs < 0`; `-4` `lda < max(1, n)`; `-7` `ldb < max(1, n)`;
/// `i > 0`: `U(i, i)` is exactly zero; the factorization has been completed but the
/// solution was not computed (`b` untouched).
///
/// # Safety
/// LAPACK contract: scalars readable, `info` writable, `a` readable and writable over
/// `lda × n`, `ipiv` writable over `n` integers, `b` readable and writable over
/// `ldb × nrhs`; no aliasing between the arrays.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dgesv_(
    n: *const c_int,
    nrhs: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    ipiv: *mut c_int,
    b: *mut f64,
    ldb: *const c_int,
    info: *mut c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (n, nrhs, lda, ldb) = unsafe { (*n, *nrhs, *lda, *ldb) };
    let code = if n < 0 {
        -1
    } else if nrhs < 0 {
        -2
    } else if lda < max1(n) {
        -4
    } else if ldb < max1(n) {
        -7
    } else {
        0
    };
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DGESV", -code);
        return;
    }
    let (n, nrhs, lda, ldb) = (n as usize, nrhs as usize, lda as usize, ldb as usize);
    if n == 0 {
        return;
    }
    // SAFETY: A is lda × n (lda ≥ n), ipiv has n entries.
    let (asl, psl) = unsafe { (slice_mut(a, mat_extent(n, n, lda)), slice_mut(ipiv, n)) };
    let mut am = MatMut::from_column_major_slice_with_stride_mut(asl, n, n, lda);
    let par = get_global_parallelism();
    let mut piv = vec![0usize; n];
    let first_zero = getrf_recursive(am.rb_mut(), &mut piv, par);
    for (dst, &p) in psl.iter_mut().zip(&piv) {
        *dst = p as c_int + 1;
    }
    if first_zero > 0 {
        // SAFETY: info is a writable scalar.
        unsafe { *info = first_zero as c_int };
        return;
    }
    if nrhs == 0 {
        return;
    }
    // SAFETY: B is ldb × nrhs (ldb ≥ n).
    let bsl = unsafe { slice_mut(b, mat_extent(n, nrhs, ldb)) };
    let mut bm = MatMut::from_column_major_slice_with_stride_mut(bsl, n, nrhs, ldb);
    apply_swaps(bm.rb_mut(), &piv, 0);
    solve_unit_lower_triangular_in_place(am.rb(), bm.rb_mut(), par);
    solve_upper_triangular_in_place(am.rb(), bm.rb_mut(), par);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, TOL, int, rand_mat};
    use faer::Mat;
    use testkit::assert_mat_close;

    fn gesv(a: &mut Buf, b: &mut Buf) -> (c_int, Vec<c_int>) {
        let (n, nrhs, lda, ldb) = (int(a.n), int(b.n), a.ld(), b.ld());
        let mut ipiv = vec![0; a.n.max(1)];
        let mut info = 99;
        // SAFETY: a is n × n, b is n × nrhs, ipiv has n entries.
        unsafe {
            dgesv_(&n, &nrhs, a.ptr_mut(), &lda, ipiv.as_mut_ptr(), b.ptr_mut(), &ldb, &mut info)
        };
        (info, ipiv)
    }

    /// Checks `P A = L U` with P the product of the interchanges in `ipiv` (1-based).
    fn check_plu(a0: &Mat<f64>, f: &Mat<f64>, ipiv: &[c_int]) {
        let n = a0.nrows();
        let mut pa = a0.clone();
        for (i, &p) in ipiv.iter().enumerate().take(n) {
            let p = p as usize - 1;
            assert!(p >= i && p < n, "ipiv[{i}] = {} out of range", p + 1);
            swap_rows(pa.as_mut(), i, p);
        }
        let l = Mat::from_fn(n, n, |i, j| {
            if i == j {
                1.0
            } else if i > j {
                f[(i, j)]
            } else {
                0.0
            }
        });
        let u = Mat::from_fn(n, n, |i, j| if i <= j { f[(i, j)] } else { 0.0 });
        for j in 0..n {
            for i in j + 1..n {
                assert!(l[(i, j)].abs() <= 1.0, "partial pivoting bounds |L| by 1");
            }
        }
        assert_mat_close((&l * &u).as_ref(), pa.as_ref(), TOL, TOL);
    }

    #[test]
    fn dgesv_solves_random_systems() {
        for &n in &[1usize, 2, 5, 17, 40] {
            let a0 = rand_mat(n as u64, n, n);
            let x0 = rand_mat(n as u64 + 50, n, 3);
            let mut a = Buf::from_mat(a0.as_ref(), 3);
            let mut b = Buf::from_mat((&a0 * &x0).as_ref(), 2);
            let (info, ipiv) = gesv(&mut a, &mut b);
            assert_eq!(info, 0);
            a.assert_padding();
            b.assert_padding();
            check_plu(&a0, &a.to_mat(), &ipiv);
            let resid = &a0 * b.to_mat() - &a0 * &x0;
            assert!(
                testkit::frob(resid.as_ref()) <= TOL * (1.0 + testkit::frob((&a0 * &x0).as_ref()))
            );
        }
    }

    #[test]
    fn dgesv_pivots_like_idamax() {
        // The first column's largest entry is in row 3: ipiv(1) = 3.
        let a0 = faer::mat![[1.0, 2.0], [3.0, 1.0], [-5.0, 0.0]];
        let a0 = Mat::from_fn(3, 3, |i, j| if j < 2 { a0[(i, j)] } else { (i + 1) as f64 });
        let mut a = Buf::from_mat(a0.as_ref(), 0);
        let mut b = Buf::filled(3, 1, 0, 1.0);
        let (info, ipiv) = gesv(&mut a, &mut b);
        assert_eq!(info, 0);
        assert_eq!(ipiv[0], 3);
        check_plu(&a0, &a.to_mat(), &ipiv);
    }

    #[test]
    fn dgesv_reports_the_first_zero_pivot_and_still_factors() {
        // Zero second column: U(2,2) = 0 exactly, the factorization completes.
        let a0 = faer::mat![[1.0, 0.0, 2.0], [3.0, 0.0, 4.0], [5.0, 0.0, 6.0]];
        let mut a = Buf::from_mat(a0.as_ref(), 1);
        let mut b = Buf::filled(3, 2, 1, 7.0);
        let (info, ipiv) = gesv(&mut a, &mut b);
        assert_eq!(info, 2);
        assert!(a.to_mat().as_ref().is_all_finite(), "no division by the zero pivot");
        check_plu(&a0, &a.to_mat(), &ipiv);
        assert!(b.to_mat().col_iter().all(|c| c.iter().all(|&x| x == 7.0)), "B untouched");

        // Rank one with exactly representable multipliers: U(2,2) = 0 after elimination.
        let r1 = faer::mat![[1.0, 1.0, 1.0], [2.0, 2.0, 2.0], [4.0, 4.0, 4.0]];
        let mut a = Buf::from_mat(r1.as_ref(), 0);
        let mut b = Buf::filled(3, 1, 0, 1.0);
        assert_eq!(gesv(&mut a, &mut b).0, 2);
    }

    #[test]
    fn dgesv_on_trailing_submatrix() {
        // A is the bottom-right 3×3 block of a 5×5 array (ld 5): the slice ends exactly
        // at the end of the allocation.
        let a0 = rand_mat(9, 3, 3);
        let mut big = vec![0.0; 25];
        for j in 0..3 {
            for i in 0..3 {
                big[(2 + i) + (2 + j) * 5] = a0[(i, j)];
            }
        }
        let mut tail = big.split_off(12);
        let mut b = Buf::filled(3, 1, 0, 1.0);
        let (n, nrhs, lda, ldb) = (3, 1, 5, b.ld());
        let (mut ipiv, mut info) = ([0; 3], 99);
        // SAFETY: the block spans 5·2 + 3 = 13 elements = tail.len().
        unsafe {
            dgesv_(
                &n,
                &nrhs,
                tail.as_mut_ptr(),
                &lda,
                ipiv.as_mut_ptr(),
                b.ptr_mut(),
                &ldb,
                &mut info,
            )
        };
        assert_eq!(info, 0);
        let x = b.to_mat();
        assert_mat_close((&a0 * &x).as_ref(), Mat::<f64>::full(3, 1, 1.0).as_ref(), TOL, TOL);
        assert_eq!(&tail[3..5], &[0.0, 0.0]);
    }

    #[test]
    fn dgesv_rejects_each_bad_argument() {
        let mut a = Buf::filled(3, 3, 0, 1.0);
        let mut b = Buf::filled(3, 1, 0, 2.0);
        for (n, nrhs, lda, ldb, want) in
            [(-1, 1, 3, 3, -1), (2, -1, 3, 3, -2), (3, 1, 2, 3, -4), (3, 1, 3, 2, -7)]
        {
            let (mut ipiv, mut info) = ([0; 3], 0);
            // SAFETY: rejected before the arrays are touched.
            unsafe {
                dgesv_(
                    &n,
                    &nrhs,
                    a.ptr_mut(),
                    &lda,
                    ipiv.as_mut_ptr(),
                    b.ptr_mut(),
                    &ldb,
                    &mut info,
                )
            };
            assert_eq!(info, want);
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DGESV", -want)));
        }
        assert!(a.data.iter().all(|&x| x == 1.0) && b.data.iter().all(|&x| x == 2.0));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
        #[test]
        fn dgesv_is_backward_stable(seed in testkit::strategies::seed(), n in 1usize..30, nrhs in 0usize..4) {
            let a0 = rand_mat(seed, n, n);
            let b0 = rand_mat(seed ^ 7, n, nrhs);
            let mut a = Buf::from_mat(a0.as_ref(), 1);
            let mut b = Buf::from_mat(b0.as_ref(), 1);
            let (info, ipiv) = gesv(&mut a, &mut b);
            proptest::prop_assert_eq!(info, 0);
            check_plu(&a0, &a.to_mat(), &ipiv);
            // Backward error ‖A X − B‖ / (‖A‖ ‖X‖ + ‖B‖), independent of conditioning.
            let x = b.to_mat();
            let r = &a0 * &x - &b0;
            let scale = testkit::frob(a0.as_ref()) * testkit::frob(x.as_ref()) + testkit::frob(b0.as_ref());
            proptest::prop_assert!(testkit::frob(r.as_ref()) <= TOL * (1.0 + scale));
        }
    }
}
