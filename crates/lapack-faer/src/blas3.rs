//! Level-3 BLAS: `DGEMM`, `DSYRK`, `DSYR2K` on faer's matrix multiplication kernels.
//!
//! $$C \leftarrow \alpha\,\mathrm{op}(A)\,\mathrm{op}(B) + \beta C,\qquad
//!   C \leftarrow \alpha\,A A^\top + \beta C,\qquad
//!   C \leftarrow \alpha\,(A B^\top + B A^\top) + \beta C.$$
//!
//! Reference: Dongarra, Du Croz, Hammarling, Duff, "A set of level 3 basic linear
//! algebra subprograms", ACM TOMS 16(1), 1990. The products are computed by
//! `faer::linalg::matmul` (the symmetric updates by its triangular variant, which
//! writes only the requested triangle of `C`).
//!
//! Semantics kept from the reference implementation: `β = 0` overwrites `C` without
//! reading it (NaNs in `C` are discarded), `α = 0` does not read `A` or `B`, the quick
//! return when there is nothing to do, and the argument checks with their
//! positions. An illegal argument is recorded (see [`crate::take_last_error`]) and
//! the routine returns with `C` untouched.

use std::ffi::{c_char, c_int};

use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::{Accum, MatMut, MatRef, get_global_parallelism};

use faer::reborrow::ReborrowMut;

use crate::ffi::{mat_extent, max1, parse_trans, parse_uplo, slice, slice_mut, xerbla};

/// Scales the `n × n` triangle (`upper` or lower, with the diagonal) of `c` by `beta`;
/// `beta = 0` sets it to zero without reading it.
fn scale_triangle(mut c: MatMut<'_, f64>, upper: bool, beta: f64) {
    let n = c.ncols();
    for j in 0..n {
        let (lo, hi) = if upper { (0, j + 1) } else { (j, n) };
        for i in lo..hi {
            c[(i, j)] = if beta == 0.0 { 0.0 } else { beta * c[(i, j)] };
        }
    }
}

/// Scales all of `c` by `beta`; `beta = 0` sets it to zero without reading it.
fn scale_all(mut c: MatMut<'_, f64>, beta: f64) {
    if beta == 0.0 {
        c.fill(0.0);
    } else if beta != 1.0 {
        for j in 0..c.ncols() {
            for i in 0..c.nrows() {
                c[(i, j)] *= beta;
            }
        }
    }
}

/// `DGEMM`: general matrix-matrix product
/// $C \leftarrow \alpha\,\mathrm{op}(A)\,\mathrm{op}(B) + \beta C$ with
/// $\mathrm{op}(X) \in \{X, X^\top\}$.
///
/// # Arguments
/// - `transa`, `transb`: `'N'` for op(X) = X, `'T'` or `'C'` for op(X) = Xᵀ.
/// - `m`, `n`, `k`: op(A) is `m × k`, op(B) is `k × n`, C is `m × n`.
/// - `a` (`lda × ka`, `ka = k` if `transa = 'N'` else `m`), `b` (`ldb × kb`), `c` (`ldc × n`).
///
/// # Errors
/// Argument positions recorded (nothing written): 1 `transa`, 2 `transb`, 3 `m < 0`,
/// 4 `n < 0`, 5 `k < 0`, 8 `lda < max(1, rows of A)`, 10 `ldb < max(1, rows of B)`,
/// 13 `ldc < max(1, m)`.
///
/// # Safety
/// All pointers follow the BLAS contract: scalars readable, `a`/`b` readable and `c`
/// writable over the extents implied by the (valid) dimensions, `c` not aliasing `a`/`b`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dgemm_(
    transa: *const c_char,
    transb: *const c_char,
    m: *const c_int,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    b: *const f64,
    ldb: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the BLAS calling convention.
    let (transa, transb, m, n, k, alpha, lda, ldb, beta, ldc) =
        unsafe { (*transa, *transb, *m, *n, *k, *alpha, *lda, *ldb, *beta, *ldc) };
    let ta = parse_trans(transa);
    let tb = parse_trans(transb);
    let nrowa = if ta == Some(false) { m } else { k };
    let nrowb = if tb == Some(false) { k } else { n };
    let pos = if ta.is_none() {
        1
    } else if tb.is_none() {
        2
    } else if m < 0 {
        3
    } else if n < 0 {
        4
    } else if k < 0 {
        5
    } else if lda < max1(nrowa) {
        8
    } else if ldb < max1(nrowb) {
        10
    } else if ldc < max1(m) {
        13
    } else {
        0
    };
    if pos != 0 {
        xerbla("DGEMM", pos);
        return;
    }
    let (ta, tb) = (ta == Some(true), tb == Some(true));
    let (m, n, k) = (m as usize, n as usize, k as usize);
    let (lda, ldb, ldc) = (lda as usize, ldb as usize, ldc as usize);
    if m == 0 || n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    // SAFETY: C is ldc × n with m ≤ ldc rows used; extent per the BLAS contract.
    let cs = unsafe { slice_mut(c, mat_extent(m, n, ldc)) };
    let mut cm = MatMut::from_column_major_slice_with_stride_mut(cs, m, n, ldc);
    if alpha == 0.0 || k == 0 {
        scale_all(cm, beta);
        return;
    }
    let (ar, ac) = if ta { (k, m) } else { (m, k) };
    let (br, bc) = if tb { (n, k) } else { (k, n) };
    // SAFETY: A is lda × ac and B is ldb × bc (dimensions checked above).
    let (asl, bsl) =
        unsafe { (slice(a, mat_extent(ar, ac, lda)), slice(b, mat_extent(br, bc, ldb))) };
    let am = MatRef::from_column_major_slice_with_stride(asl, ar, ac, lda);
    let bm = MatRef::from_column_major_slice_with_stride(bsl, br, bc, ldb);
    let opa = if ta { am.transpose() } else { am };
    let opb = if tb { bm.transpose() } else { bm };
    let accum = if beta == 0.0 {
        Accum::Replace
    } else {
        scale_all(cm.rb_mut(), beta);
        Accum::Add
    };
    matmul(cm, accum, opa, opb, alpha, get_global_parallelism());
}

/// Checks shared by `DSYRK` and `DSYR2K`; returns the failing position or 0.
fn check_sy_update(
    uplo: c_char,
    trans: c_char,
    n: i32,
    k: i32,
    lds: &[(i32, i32)],
    ldc: (i32, i32),
) -> i32 {
    let tr = parse_trans(trans);
    let nrowa = if tr == Some(false) { n } else { k };
    if parse_uplo(uplo).is_none() {
        return 1;
    }
    if tr.is_none() {
        return 2;
    }
    if n < 0 {
        return 3;
    }
    if k < 0 {
        return 4;
    }
    for &(ld, pos) in lds {
        if ld < max1(nrowa) {
            return pos;
        }
    }
    if ldc.0 < max1(n) {
        return ldc.1;
    }
    0
}

/// `DSYRK`: symmetric rank-k update of one triangle of `C`:
/// $C \leftarrow \alpha A A^\top + \beta C$ (`trans = 'N'`, A is `n × k`) or
/// $C \leftarrow \alpha A^\top A + \beta C$ (`trans = 'T'`/`'C'`, A is `k × n`).
///
/// Only the triangle of `C` selected by `uplo` (`'U'` or `'L'`) is read and written.
///
/// # Errors
/// Argument positions recorded (nothing written): 1 `uplo`, 2 `trans`, 3 `n < 0`,
/// 4 `k < 0`, 7 `lda < max(1, rows of A)`, 10 `ldc < max(1, n)`.
///
/// # Safety
/// BLAS contract: scalars readable, `a` readable over `lda × (k or n)`, `c` writable
/// over `ldc × n`, `c` not aliasing `a`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dsyrk_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the BLAS calling convention.
    let (uplo, trans, n, k, alpha, lda, beta, ldc) =
        unsafe { (*uplo, *trans, *n, *k, *alpha, *lda, *beta, *ldc) };
    let pos = check_sy_update(uplo, trans, n, k, &[(lda, 7)], (ldc, 10));
    if pos != 0 {
        xerbla("DSYRK", pos);
        return;
    }
    let upper = parse_uplo(uplo) == Some(true);
    let tr = parse_trans(trans) == Some(true);
    let (n, k, lda, ldc) = (n as usize, k as usize, lda as usize, ldc as usize);
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    // SAFETY: C is ldc × n (checked ldc ≥ n).
    let cs = unsafe { slice_mut(c, mat_extent(n, n, ldc)) };
    let mut cm = MatMut::from_column_major_slice_with_stride_mut(cs, n, n, ldc);
    if beta != 1.0 {
        scale_triangle(cm.rb_mut(), upper, beta);
    }
    if alpha == 0.0 || k == 0 {
        return;
    }
    let (ar, ac) = if tr { (k, n) } else { (n, k) };
    // SAFETY: A is lda × ac (checked lda ≥ ar).
    let asl = unsafe { slice(a, mat_extent(ar, ac, lda)) };
    let am = MatRef::from_column_major_slice_with_stride(asl, ar, ac, lda);
    let opa = if tr { am.transpose() } else { am };
    let structure =
        if upper { BlockStructure::TriangularUpper } else { BlockStructure::TriangularLower };
    triangular::matmul(
        cm,
        structure,
        Accum::Add,
        opa,
        BlockStructure::Rectangular,
        opa.transpose(),
        BlockStructure::Rectangular,
        alpha,
        get_global_parallelism(),
    );
}

/// `DSYR2K`: symmetric rank-2k update of one triangle of `C`:
/// $C \leftarrow \alpha (A B^\top + B A^\top) + \beta C$ (`trans = 'N'`, A and B are `n × k`)
/// or $C \leftarrow \alpha (A^\top B + B^\top A) + \beta C$ (`trans = 'T'`/`'C'`, `k × n`).
///
/// Only the triangle of `C` selected by `uplo` is read and written.
///
/// # Errors
/// Argument positions recorded (nothing written): 1 `uplo`, 2 `trans`, 3 `n < 0`,
/// 4 `k < 0`, 7 `lda < max(1, rows)`, 9 `ldb < max(1, rows)`, 12 `ldc < max(1, n)`.
///
/// # Safety
/// BLAS contract: scalars readable, `a`, `b` readable over their extents, `c`
/// writable over `ldc × n` and not aliasing `a` or `b`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dsyr2k_(
    uplo: *const c_char,
    trans: *const c_char,
    n: *const c_int,
    k: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    b: *const f64,
    ldb: *const c_int,
    beta: *const f64,
    c: *mut f64,
    ldc: *const c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the BLAS calling convention.
    let (uplo, trans, n, k, alpha, lda, ldb, beta, ldc) =
        unsafe { (*uplo, *trans, *n, *k, *alpha, *lda, *ldb, *beta, *ldc) };
    let pos = check_sy_update(uplo, trans, n, k, &[(lda, 7), (ldb, 9)], (ldc, 12));
    if pos != 0 {
        xerbla("DSYR2K", pos);
        return;
    }
    let upper = parse_uplo(uplo) == Some(true);
    let tr = parse_trans(trans) == Some(true);
    let (n, k) = (n as usize, k as usize);
    let (lda, ldb, ldc) = (lda as usize, ldb as usize, ldc as usize);
    if n == 0 || ((alpha == 0.0 || k == 0) && beta == 1.0) {
        return;
    }
    // SAFETY: C is ldc × n (checked ldc ≥ n).
    let cs = unsafe { slice_mut(c, mat_extent(n, n, ldc)) };
    let mut cm = MatMut::from_column_major_slice_with_stride_mut(cs, n, n, ldc);
    if beta != 1.0 {
        scale_triangle(cm.rb_mut(), upper, beta);
    }
    if alpha == 0.0 || k == 0 {
        return;
    }
    let (r, cc) = if tr { (k, n) } else { (n, k) };
    // SAFETY: A is lda × cc and B is ldb × cc (checked lda, ldb ≥ r).
    let (asl, bsl) =
        unsafe { (slice(a, mat_extent(r, cc, lda)), slice(b, mat_extent(r, cc, ldb))) };
    let am = MatRef::from_column_major_slice_with_stride(asl, r, cc, lda);
    let bm = MatRef::from_column_major_slice_with_stride(bsl, r, cc, ldb);
    let (opa, opb) = if tr { (am.transpose(), bm.transpose()) } else { (am, bm) };
    let structure =
        if upper { BlockStructure::TriangularUpper } else { BlockStructure::TriangularLower };
    let par = get_global_parallelism();
    for (x, y) in [(opa, opb), (opb, opa)] {
        triangular::matmul(
            cm.rb_mut(),
            structure,
            Accum::Add,
            x,
            BlockStructure::Rectangular,
            y.transpose(),
            BlockStructure::Rectangular,
            alpha,
            par,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, TOL, ch, int, rand_mat};
    use faer::Mat;
    use testkit::assert_mat_close;

    fn gemm(
        ta: u8,
        tb: u8,
        m: usize,
        n: usize,
        k: usize,
        alpha: f64,
        a: &Buf,
        b: &Buf,
        beta: f64,
        c: &mut Buf,
    ) {
        let (ta, tb, m, n, k) = (ch(ta), ch(tb), int(m), int(n), int(k));
        let (lda, ldb, ldc) = (a.ld(), b.ld(), c.ld());
        // SAFETY: all buffers are sized for the dimensions passed.
        unsafe {
            dgemm_(
                &ta,
                &tb,
                &m,
                &n,
                &k,
                &alpha,
                a.ptr(),
                &lda,
                b.ptr(),
                &ldb,
                &beta,
                c.ptr_mut(),
                &ldc,
            )
        };
    }

    #[test]
    fn dgemm_all_transpose_options() {
        let (m, n, k) = (5, 4, 3);
        for (s, &ta) in b"NTC".iter().enumerate() {
            for (t, &tb) in b"ntc".iter().enumerate() {
                for &beta in &[0.0, 1.0, -0.7] {
                    let seed = (10 * s + t) as u64;
                    let a0 = if ta == b'N' { rand_mat(seed, m, k) } else { rand_mat(seed, k, m) };
                    let b0 = if tb == b'n' {
                        rand_mat(seed + 100, k, n)
                    } else {
                        rand_mat(seed + 100, n, k)
                    };
                    let c0 = rand_mat(seed + 200, m, n);
                    let (a, b) = (Buf::from_mat(a0.as_ref(), 2), Buf::from_mat(b0.as_ref(), 3));
                    let mut c = Buf::from_mat(c0.as_ref(), 1);
                    gemm(ta, tb, m, n, k, 1.3, &a, &b, beta, &mut c);
                    let opa = if ta == b'N' { a0.clone() } else { a0.transpose().to_owned() };
                    let opb = if tb == b'n' { b0.clone() } else { b0.transpose().to_owned() };
                    let want = (&opa * &opb) * faer::Scale(1.3) + &c0 * faer::Scale(beta);
                    assert_mat_close(c.to_mat().as_ref(), want.as_ref(), TOL, TOL);
                    c.assert_padding();
                }
            }
        }
        assert_eq!(take_last_error(), None);
    }

    #[test]
    fn dgemm_beta_zero_ignores_nan_and_alpha_zero_ignores_a() {
        let a0 = rand_mat(1, 3, 2);
        let b0 = rand_mat(2, 2, 4);
        let (a, b) = (Buf::from_mat(a0.as_ref(), 0), Buf::from_mat(b0.as_ref(), 0));
        let mut c = Buf::filled(3, 4, 0, f64::NAN);
        gemm(b'N', b'N', 3, 4, 2, 1.0, &a, &b, 0.0, &mut c);
        assert_mat_close(c.to_mat().as_ref(), (&a0 * &b0).as_ref(), TOL, TOL);

        let nan_a = Buf::filled(3, 2, 0, f64::NAN);
        let c0 = rand_mat(3, 3, 4);
        let mut c = Buf::from_mat(c0.as_ref(), 0);
        gemm(b'N', b'N', 3, 4, 2, 0.0, &nan_a, &b, 2.0, &mut c);
        assert_mat_close(c.to_mat().as_ref(), (&c0 * faer::Scale(2.0)).as_ref(), 0.0, 0.0);
    }

    #[test]
    fn dgemm_on_trailing_submatrix() {
        // C is the bottom-right 2×2 block of a 4×4 array: its last column ends at the
        // end of the allocation, so any read or write past ld·(n−1)+m would be caught.
        let a0 = rand_mat(5, 2, 3);
        let b0 = rand_mat(6, 3, 2);
        let (a, b) = (Buf::from_mat(a0.as_ref(), 0), Buf::from_mat(b0.as_ref(), 0));
        let mut big = vec![0.5; 16];
        let (m, n, k, ld) = (int(2), int(2), int(3), int(4));
        let (lda, ldb) = (a.ld(), b.ld());
        let (t, alpha, beta) = (ch(b'N'), 1.0, 1.0);
        let mut tail = big.split_off(10);
        // SAFETY: the 2×2 block with ld 4 spans 4·1 + 2 = 6 elements = tail.len().
        unsafe {
            dgemm_(
                &t,
                &t,
                &m,
                &n,
                &k,
                &alpha,
                a.ptr(),
                &lda,
                b.ptr(),
                &ldb,
                &beta,
                tail.as_mut_ptr(),
                &ld,
            )
        };
        let got = Mat::from_fn(2, 2, |i, j| tail[i + 4 * j]);
        let want = &a0 * &b0 + Mat::<f64>::full(2, 2, 0.5);
        assert_mat_close(got.as_ref(), want.as_ref(), TOL, TOL);
        assert_eq!(&tail[2..4], &[0.5, 0.5]);
    }

    #[test]
    fn dgemm_rejects_each_bad_argument() {
        let a = Buf::filled(3, 3, 0, 1.0);
        let cases = [
            (b'X', b'N', 2, 2, 2, 3, 3, 3, 1),
            (b'N', b'X', 2, 2, 2, 3, 3, 3, 2),
            (b'N', b'N', -1, 2, 2, 3, 3, 3, 3),
            (b'N', b'N', 2, -1, 2, 3, 3, 3, 4),
            (b'N', b'N', 2, 2, -1, 3, 3, 3, 5),
            (b'N', b'N', 3, 2, 2, 2, 3, 3, 8),
            (b'N', b'T', 2, 3, 2, 3, 2, 3, 10),
            (b'N', b'N', 3, 2, 2, 3, 3, 2, 13),
        ];
        for (ta, tb, m, n, k, lda, ldb, ldc, pos) in cases {
            let mut c = Buf::filled(3, 3, 0, 4.0);
            let (ta, tb, alpha, beta) = (ch(ta), ch(tb), 1.0, 0.0);
            // SAFETY: every call is rejected before any array is read.
            unsafe {
                dgemm_(
                    &ta,
                    &tb,
                    &m,
                    &n,
                    &k,
                    &alpha,
                    a.ptr(),
                    &lda,
                    a.ptr(),
                    &ldb,
                    &beta,
                    c.ptr_mut(),
                    &ldc,
                )
            };
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DGEMM", pos)));
            assert!(c.data.iter().all(|&x| x == 4.0), "C written despite bad argument {pos}");
        }
    }

    /// Reference for the symmetric updates: the full product, compared on one triangle.
    fn check_triangle(got: &Buf, want: &Mat<f64>, c0: &Mat<f64>, upper: bool) {
        let g = got.to_mat();
        for j in 0..g.ncols() {
            for i in 0..g.nrows() {
                let in_tri = if upper { i <= j } else { i >= j };
                let w = if in_tri { want[(i, j)] } else { c0[(i, j)] };
                assert!(
                    (g[(i, j)] - w).abs() <= TOL * (1.0 + w.abs()),
                    "({i},{j}): {} vs {w}",
                    g[(i, j)]
                );
            }
        }
        got.assert_padding();
    }

    #[test]
    fn dsyrk_and_dsyr2k_all_options() {
        let (n, k) = (5, 3);
        for &uplo in b"UL" {
            for &trans in b"NTC" {
                for &beta in &[0.0, 1.0, 0.4] {
                    let seed = u64::from(uplo) * 7 + u64::from(trans);
                    let (r, c) = if trans == b'N' { (n, k) } else { (k, n) };
                    let a0 = rand_mat(seed, r, c);
                    let b0 = rand_mat(seed + 1, r, c);
                    let c0 = rand_mat(seed + 2, n, n);
                    let opa = if trans == b'N' { a0.clone() } else { a0.transpose().to_owned() };
                    let opb = if trans == b'N' { b0.clone() } else { b0.transpose().to_owned() };
                    let (a, b) = (Buf::from_mat(a0.as_ref(), 2), Buf::from_mat(b0.as_ref(), 1));
                    let (u, t, nn, kk, alpha) = (ch(uplo), ch(trans), int(n), int(k), -0.8);
                    let (lda, ldb) = (a.ld(), b.ld());

                    let mut c = Buf::from_mat(c0.as_ref(), 3);
                    let ldc = c.ld();
                    // SAFETY: buffers sized for n, k.
                    unsafe {
                        dsyrk_(&u, &t, &nn, &kk, &alpha, a.ptr(), &lda, &beta, c.ptr_mut(), &ldc)
                    };
                    let want =
                        (&opa * opa.transpose()) * faer::Scale(alpha) + &c0 * faer::Scale(beta);
                    check_triangle(&c, &want, &c0, uplo == b'U');

                    let mut c = Buf::from_mat(c0.as_ref(), 3);
                    // SAFETY: buffers sized for n, k.
                    unsafe {
                        dsyr2k_(
                            &u,
                            &t,
                            &nn,
                            &kk,
                            &alpha,
                            a.ptr(),
                            &lda,
                            b.ptr(),
                            &ldb,
                            &beta,
                            c.ptr_mut(),
                            &ldc,
                        )
                    };
                    let want = (&opa * opb.transpose() + &opb * opa.transpose())
                        * faer::Scale(alpha)
                        + &c0 * faer::Scale(beta);
                    check_triangle(&c, &want, &c0, uplo == b'U');
                }
            }
        }
        assert_eq!(take_last_error(), None);
    }

    #[test]
    fn dsyrk_and_dsyr2k_reject_each_bad_argument() {
        let a = Buf::filled(4, 4, 0, 1.0);
        let syrk: [(u8, u8, i32, i32, i32, i32, i32); 6] = [
            (b'X', b'N', 2, 2, 4, 4, 1),
            (b'U', b'X', 2, 2, 4, 4, 2),
            (b'U', b'N', -1, 2, 4, 4, 3),
            (b'U', b'N', 2, -1, 4, 4, 4),
            (b'U', b'T', 2, 3, 2, 4, 7),
            (b'L', b'N', 3, 2, 4, 2, 10),
        ];
        for (uplo, trans, n, k, lda, ldc, pos) in syrk {
            let mut c = Buf::filled(4, 4, 0, 4.0);
            let (u, t, al, be) = (ch(uplo), ch(trans), 1.0, 0.0);
            // SAFETY: rejected before any array is touched.
            unsafe { dsyrk_(&u, &t, &n, &k, &al, a.ptr(), &lda, &be, c.ptr_mut(), &ldc) };
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DSYRK", pos)));
            assert!(c.data.iter().all(|&x| x == 4.0));
        }
        let syr2k: [(u8, i32, i32, i32, i32, i32); 3] =
            [(b'N', 3, 2, 2, 4, 7), (b'N', 3, 2, 4, 2, 9), (b'T', 3, 2, 4, 4, 0)];
        for (trans, n, k, lda, ldb, pos) in syr2k {
            let mut c = Buf::filled(4, 4, 0, 4.0);
            let (u, t, al, be, ldc) = (ch(b'U'), ch(trans), 1.0, 1.0, if pos == 0 { 2 } else { 4 });
            // SAFETY: rejected before any array is touched.
            unsafe {
                dsyr2k_(&u, &t, &n, &k, &al, a.ptr(), &lda, a.ptr(), &ldb, &be, c.ptr_mut(), &ldc)
            };
            let pos = if pos == 0 { 12 } else { pos };
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DSYR2K", pos)));
            assert!(c.data.iter().all(|&x| x == 4.0));
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
        #[test]
        fn dgemm_matches_faer(
            seed in testkit::strategies::seed(),
            m in 0usize..7, n in 0usize..7, k in 0usize..7,
            ta in 0usize..3, tb in 0usize..3, extra in 0usize..3, beta_kind in 0usize..3,
        ) {
            let (ta, tb) = (b"NTC"[ta], b"NTC"[tb]);
            let beta = [0.0, 1.0, -0.3][beta_kind];
            let a0 = if ta == b'N' { rand_mat(seed, m, k) } else { rand_mat(seed, k, m) };
            let b0 = if tb == b'N' { rand_mat(seed ^ 1, k, n) } else { rand_mat(seed ^ 1, n, k) };
            let c0 = rand_mat(seed ^ 2, m, n);
            let (a, b) = (Buf::from_mat(a0.as_ref(), extra), Buf::from_mat(b0.as_ref(), extra + 1));
            let mut c = Buf::from_mat(c0.as_ref(), extra);
            gemm(ta, tb, m, n, k, 0.9, &a, &b, beta, &mut c);
            let opa = if ta == b'N' { a0.clone() } else { a0.transpose().to_owned() };
            let opb = if tb == b'N' { b0.clone() } else { b0.transpose().to_owned() };
            let want = (&opa * &opb) * faer::Scale(0.9) + &c0 * faer::Scale(beta);
            assert_mat_close(c.to_mat().as_ref(), want.as_ref(), TOL, TOL);
            c.assert_padding();
            proptest::prop_assert_eq!(take_last_error(), None);
        }
    }
}
