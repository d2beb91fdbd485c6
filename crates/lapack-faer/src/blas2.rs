//! Level-2 BLAS: `DGEMV` and `DSYMV`.
//!
//! $$y \leftarrow \alpha\,\mathrm{op}(A)\,x + \beta y,\qquad y \leftarrow \alpha A x + \beta y\ (A = A^\top).$$
//!
//! Reference: Dongarra, Du Croz, Hammarling, Hanson, "An extended set of FORTRAN
//! basic linear algebra subprograms", ACM TOMS 14(1), 1988. `DGEMV` gathers `x`
//! (any non-zero increment, negative increments store the vector backwards) and
//! multiplies with faer's `matmul`; `DSYMV` reads only the `uplo` triangle of `A`
//! with a column sweep that uses each off-diagonal entry twice.
//!
//! As in the reference implementation, `β = 0` overwrites `y` without reading it and
//! `α = 0` does not read `A` or `x`. An illegal argument is recorded (see
//! [`crate::take_last_error`]) and the routine returns with `y` untouched.

use std::ffi::{c_char, c_int};

use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatRef, get_global_parallelism};

use crate::ffi::{
    gather, mat_extent, max1, parse_trans, parse_uplo, slice, slice_mut, vec_extent, vec_offset,
    xerbla,
};

/// `y ← β y` (β = 0 writes zeros without reading), then `y += α t`.
fn update_y(y: &mut [f64], leny: usize, incy: isize, beta: f64, alpha: f64, t: Option<&[f64]>) {
    for i in 0..leny {
        let o = vec_offset(i, leny, incy);
        let base = if beta == 0.0 {
            0.0
        } else if beta == 1.0 {
            y[o]
        } else {
            beta * y[o]
        };
        y[o] = match t {
            Some(t) => base + alpha * t[i],
            None => base,
        };
    }
}

/// `DGEMV`: $y \leftarrow \alpha\,\mathrm{op}(A)\,x + \beta y$ with A `m × n`.
///
/// `trans = 'N'`: x has n and y has m elements; `'T'`/`'C'`: x has m, y has n.
///
/// # Errors
/// Argument positions recorded (nothing written): 1 `trans`, 2 `m < 0`, 3 `n < 0`,
/// 6 `lda < max(1, m)`, 8 `incx = 0`, 11 `incy = 0`.
///
/// # Safety
/// BLAS contract: scalars readable, `a` readable over `lda × n`, `x` readable and `y`
/// writable over `1 + (len−1)·|inc|` elements, `y` not aliasing `a` or `x`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dgemv_(
    trans: *const c_char,
    m: *const c_int,
    n: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    x: *const f64,
    incx: *const c_int,
    beta: *const f64,
    y: *mut f64,
    incy: *const c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the BLAS calling convention.
    let (trans, m, n, alpha, lda, incx, beta, incy) =
        unsafe { (*trans, *m, *n, *alpha, *lda, *incx, *beta, *incy) };
    let tr = parse_trans(trans);
    let pos = if tr.is_none() {
        1
    } else if m < 0 {
        2
    } else if n < 0 {
        3
    } else if lda < max1(m) {
        6
    } else if incx == 0 {
        8
    } else if incy == 0 {
        11
    } else {
        0
    };
    if pos != 0 {
        xerbla("DGEMV", pos);
        return;
    }
    let tr = tr == Some(true);
    let (m, n, lda) = (m as usize, n as usize, lda as usize);
    let (incx, incy) = (incx as isize, incy as isize);
    if m == 0 || n == 0 || (alpha == 0.0 && beta == 1.0) {
        return;
    }
    let (lenx, leny) = if tr { (m, n) } else { (n, m) };
    // SAFETY: y spans 1 + (leny − 1)·|incy| elements (BLAS contract).
    let ys = unsafe { slice_mut(y, vec_extent(leny, incy)) };
    if alpha == 0.0 {
        update_y(ys, leny, incy, beta, alpha, None);
        return;
    }
    // SAFETY: A is lda × n with lda ≥ m; x spans 1 + (lenx − 1)·|incx| elements.
    let (asl, xsl) = unsafe { (slice(a, mat_extent(m, n, lda)), slice(x, vec_extent(lenx, incx))) };
    let am = MatRef::from_column_major_slice_with_stride(asl, m, n, lda);
    let opa = if tr { am.transpose() } else { am };
    let xv = gather(xsl, lenx, incx);
    let xm = MatRef::from_column_major_slice(&xv, lenx, 1);
    let mut t = Mat::<f64>::zeros(leny, 1);
    matmul(t.as_mut(), Accum::Replace, opa, xm, 1.0, get_global_parallelism());
    let tv: Vec<f64> = (0..leny).map(|i| t[(i, 0)]).collect();
    update_y(ys, leny, incy, beta, alpha, Some(&tv));
}

/// `DSYMV`: $y \leftarrow \alpha A x + \beta y$ with A `n × n` symmetric, of which only
/// the triangle selected by `uplo` (`'U'` or `'L'`) is read.
///
/// # Errors
/// Argument positions recorded (nothing written): 1 `uplo`, 2 `n < 0`,
/// 5 `lda < max(1, n)`, 7 `incx = 0`, 10 `incy = 0`.
///
/// # Safety
/// BLAS contract: scalars readable, `a` readable over `lda × n`, `x` readable and `y`
/// writable over `1 + (n−1)·|inc|` elements, `y` not aliasing `a` or `x`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dsymv_(
    uplo: *const c_char,
    n: *const c_int,
    alpha: *const f64,
    a: *const f64,
    lda: *const c_int,
    x: *const f64,
    incx: *const c_int,
    beta: *const f64,
    y: *mut f64,
    incy: *const c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the BLAS calling convention.
    let (uplo, n, alpha, lda, incx, beta, incy) =
        unsafe { (*uplo, *n, *alpha, *lda, *incx, *beta, *incy) };
    let up = parse_uplo(uplo);
    let pos = if up.is_none() {
        1
    } else if n < 0 {
        2
    } else if lda < max1(n) {
        5
    } else if incx == 0 {
        7
    } else if incy == 0 {
        10
    } else {
        0
    };
    if pos != 0 {
        xerbla("DSYMV", pos);
        return;
    }
    let upper = up == Some(true);
    let (n, lda) = (n as usize, lda as usize);
    let (incx, incy) = (incx as isize, incy as isize);
    if n == 0 || (alpha == 0.0 && beta == 1.0) {
        return;
    }
    // SAFETY: y spans 1 + (n − 1)·|incy| elements (BLAS contract).
    let ys = unsafe { slice_mut(y, vec_extent(n, incy)) };
    if alpha == 0.0 {
        update_y(ys, n, incy, beta, alpha, None);
        return;
    }
    // SAFETY: A is lda × n with lda ≥ n; x spans 1 + (n − 1)·|incx| elements.
    let (asl, xsl) = unsafe { (slice(a, mat_extent(n, n, lda)), slice(x, vec_extent(n, incx))) };
    let am = MatRef::from_column_major_slice_with_stride(asl, n, n, lda);
    let xv = gather(xsl, n, incx);
    let mut t = vec![0.0; n];
    for j in 0..n {
        t[j] += am[(j, j)] * xv[j];
        let (lo, hi) = if upper { (0, j) } else { (j + 1, n) };
        let mut acc = 0.0;
        for i in lo..hi {
            let aij = am[(i, j)];
            t[i] += aij * xv[j];
            acc += aij * xv[i];
        }
        t[j] += acc;
    }
    update_y(ys, n, incy, beta, alpha, Some(&t));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, TOL, ch, int, rand_mat, rand_sym};
    use faer::Mat;

    /// Stores `v` as a BLAS vector with increment `inc`, the gaps filled with 99.
    fn strided(v: &[f64], inc: isize) -> Vec<f64> {
        let mut out = vec![99.0; vec_extent(v.len(), inc)];
        for (i, &x) in v.iter().enumerate() {
            out[vec_offset(i, v.len(), inc)] = x;
        }
        out
    }

    fn check_strided(got: &[f64], want: &[f64], inc: isize) {
        for (i, &w) in want.iter().enumerate() {
            let g = got[vec_offset(i, want.len(), inc)];
            assert!((g - w).abs() <= TOL * (1.0 + w.abs()), "element {i}: {g} vs {w}");
        }
        let touched: Vec<usize> = (0..want.len()).map(|i| vec_offset(i, want.len(), inc)).collect();
        for (o, &g) in got.iter().enumerate() {
            if !touched.contains(&o) {
                assert_eq!(g, 99.0, "gap {o} written");
            }
        }
    }

    fn col(v: &Mat<f64>) -> Vec<f64> {
        (0..v.nrows()).map(|i| v[(i, 0)]).collect()
    }

    #[test]
    fn dgemv_all_options_and_increments() {
        let (m, n) = (5, 3);
        let a0 = rand_mat(1, m, n);
        let a = Buf::from_mat(a0.as_ref(), 2);
        for &trans in b"NTc" {
            for &(incx, incy) in &[(1isize, 1isize), (2, -1), (-3, 2), (-1, -2)] {
                for &beta in &[0.0, 1.0, 0.5] {
                    let (lx, ly) = if trans == b'N' { (n, m) } else { (m, n) };
                    let x0 = rand_mat(2, lx, 1);
                    let y0 = rand_mat(3, ly, 1);
                    let x = strided(&col(&x0), incx);
                    let mut y = strided(&col(&y0), incy);
                    if beta == 0.0 {
                        for i in 0..ly {
                            y[vec_offset(i, ly, incy)] = f64::NAN;
                        }
                    }
                    let opa = if trans == b'N' { a0.clone() } else { a0.transpose().to_owned() };
                    let want = &opa * &x0 * faer::Scale(-1.5)
                        + if beta == 0.0 { Mat::zeros(ly, 1) } else { &y0 * faer::Scale(beta) };
                    let (t, mm, nn, lda, al, ix, iy) =
                        (ch(trans), int(m), int(n), a.ld(), -1.5, incx as c_int, incy as c_int);
                    // SAFETY: vectors and matrix are sized for the increments and dimensions.
                    unsafe {
                        dgemv_(
                            &t,
                            &mm,
                            &nn,
                            &al,
                            a.ptr(),
                            &lda,
                            x.as_ptr(),
                            &ix,
                            &beta,
                            y.as_mut_ptr(),
                            &iy,
                        )
                    };
                    check_strided(&y, &col(&want), incy);
                }
            }
        }
        assert_eq!(take_last_error(), None);
    }

    #[test]
    fn dsymv_reads_only_its_triangle() {
        let n = 6;
        let s0 = rand_sym(4, n);
        for &uplo in b"Ul" {
            // Poison the triangle that must not be read.
            let mut stored = s0.clone();
            for j in 0..n {
                for i in 0..n {
                    if (uplo == b'U' && i > j) || (uplo == b'l' && i < j) {
                        stored[(i, j)] = f64::NAN;
                    }
                }
            }
            let a = Buf::from_mat(stored.as_ref(), 1);
            for &(incx, incy) in &[(1isize, 1isize), (-2, 3)] {
                let x0 = rand_mat(5, n, 1);
                let y0 = rand_mat(6, n, 1);
                let x = strided(&col(&x0), incx);
                let mut y = strided(&col(&y0), incy);
                let want = &s0 * &x0 * faer::Scale(0.3) + &y0 * faer::Scale(2.0);
                let (u, nn, lda, al, be, ix, iy) =
                    (ch(uplo), int(n), a.ld(), 0.3, 2.0, incx as c_int, incy as c_int);
                // SAFETY: sized for n and the increments.
                unsafe {
                    dsymv_(&u, &nn, &al, a.ptr(), &lda, x.as_ptr(), &ix, &be, y.as_mut_ptr(), &iy)
                };
                check_strided(&y, &col(&want), incy);
            }
        }
    }

    #[test]
    fn level2_rejects_each_bad_argument() {
        let a = Buf::filled(4, 4, 0, 1.0);
        let x = [1.0; 8];
        let gemv: [(u8, i32, i32, i32, i32, i32, i32); 6] = [
            (b'Q', 2, 2, 4, 1, 1, 1),
            (b'N', -1, 2, 4, 1, 1, 2),
            (b'N', 2, -1, 4, 1, 1, 3),
            (b'N', 3, 2, 2, 1, 1, 6),
            (b'N', 2, 2, 4, 0, 1, 8),
            (b'N', 2, 2, 4, 1, 0, 11),
        ];
        for (t, m, n, lda, incx, incy, pos) in gemv {
            let mut y = [3.0; 8];
            let (t, al, be) = (ch(t), 1.0, 0.0);
            // SAFETY: rejected before any array is touched.
            unsafe {
                dgemv_(
                    &t,
                    &m,
                    &n,
                    &al,
                    a.ptr(),
                    &lda,
                    x.as_ptr(),
                    &incx,
                    &be,
                    y.as_mut_ptr(),
                    &incy,
                )
            };
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DGEMV", pos)));
            assert!(y.iter().all(|&v| v == 3.0));
        }
        let symv: [(u8, i32, i32, i32, i32, i32); 5] = [
            (b'Q', 2, 4, 1, 1, 1),
            (b'U', -1, 4, 1, 1, 2),
            (b'U', 3, 2, 1, 1, 5),
            (b'U', 2, 4, 0, 1, 7),
            (b'U', 2, 4, 1, 0, 10),
        ];
        for (u, n, lda, incx, incy, pos) in symv {
            let mut y = [3.0; 8];
            let (u, al, be) = (ch(u), 1.0, 0.0);
            // SAFETY: rejected before any array is touched.
            unsafe {
                dsymv_(&u, &n, &al, a.ptr(), &lda, x.as_ptr(), &incx, &be, y.as_mut_ptr(), &incy)
            };
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DSYMV", pos)));
            assert!(y.iter().all(|&v| v == 3.0));
        }
    }
}
