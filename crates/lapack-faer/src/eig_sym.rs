//! Symmetric eigenproblem: `DSYEVR` (selected eigenvalues and eigenvectors).
//!
//! $$A Z = Z \Lambda,\qquad A = A^\top,\ Z^\top Z = I,\ \Lambda = \operatorname{diag}(w_1 \le \dots \le w_m).$$
//!
//! Method: faer's self-adjoint eigendecomposition (Householder tridiagonalisation
//! followed by divide and conquer / implicit QR on the tridiagonal matrix) of the
//! full matrix rebuilt from the `uplo` triangle, then selection of the requested
//! eigenpairs. This is **not** the MRRR algorithm of LAPACK's `DSYEVR` (Dhillon &
//! Parlett, "Multiple representations to compute orthogonal eigenvectors of
//! symmetric tridiagonal matrices", Linear Algebra Appl. 387, 2004): all eigenpairs
//! are computed, so selecting a few costs as much as computing all of them, and the
//! results are accurate to working precision regardless of `abstol`, which is
//! therefore ignored. Reference for the method used: Golub & Van Loan, *Matrix
//! Computations*, 4th ed., §8.3 (tridiagonal QR) and §8.4 (divide and conquer).
//!
//! Interface kept from LAPACK: the `RANGE` selections (`'A'` all, `'V'` the half-open
//! interval `(vl, vu]`, `'I'` indices `il..=iu` in ascending order), the argument
//! checks and `info` codes, the documented minimum workspaces (`lwork ≥ max(1, 26n)`,
//! `liwork ≥ max(1, 10n)`) and the workspace query (`lwork = -1` or `liwork = -1`
//! returns those sizes in `work[0]` and `iwork[0]`). The caller's workspace is not
//! used (faer allocates its own) and `a` is left unchanged (LAPACK destroys its
//! `uplo` triangle). `isuppz` receives, for every returned eigenvector, the 1-based
//! first and last rows of its non-zero entries (LAPACK fills it only for the
//! all-eigenvalues case; writing it in every case fits its documented size).

use std::ffi::{c_char, c_int};

use faer::{Mat, MatMut, MatRef, Side};

use faer::reborrow::Reborrow;

use crate::ffi::{lsame, mat_extent, max1, parse_uplo, slice, slice_mut, xerbla};

/// Which eigenvalues `DSYEVR` returns.
#[derive(Clone, Copy)]
enum Range {
    All,
    Values(f64, f64),
    Indices(usize, usize),
}

/// Indices (0-based, ascending) of the eigenvalues `w` (ascending) selected by `range`.
fn select(w: &[f64], range: Range) -> std::ops::Range<usize> {
    match range {
        Range::All => 0..w.len(),
        Range::Values(vl, vu) => {
            let lo = w.iter().position(|&x| x > vl).unwrap_or(w.len());
            let hi = w.iter().rposition(|&x| x <= vu).map_or(0, |i| i + 1);
            lo..hi.max(lo)
        }
        Range::Indices(il, iu) => (il - 1)..iu,
    }
}

/// `DSYEVR`: selected eigenvalues and, optionally, eigenvectors of a real symmetric
/// `n × n` matrix.
///
/// # Arguments
/// - `jobz`: `'N'` eigenvalues only, `'V'` also eigenvectors.
/// - `range`: `'A'` all; `'V'` those in `(vl, vu]`; `'I'` the `il`-th to `iu`-th smallest.
/// - `uplo`: triangle of `a` (`lda × n`) that holds the matrix.
/// - `abstol`: ignored (see the module documentation).
/// - Outputs: `m` the number found, `w[..m]` ascending, `z` (`ldz × m`, only if
///   `jobz = 'V'`) orthonormal eigenvectors, `isuppz` (`2·m`) their supports.
/// - `work`/`lwork`, `iwork`/`liwork`: workspace sizes as LAPACK documents them.
///
/// # Errors (`info`)
/// `-1` jobz; `-2` range; `-3` uplo; `-4` `n < 0`; `-6` `lda < max(1, n)`;
/// `-8` `range = 'V'`, `n > 0` and `vu ≤ vl`; `-9` `il < 1` or `il > max(1, n)`;
/// `-10` `iu < min(n, il)` or `iu > n`; `-15` `ldz < 1` or (`jobz = 'V'` and `ldz < n`);
/// `-18` `lwork < max(1, 26n)`; `-20` `liwork < max(1, 10n)`; `1` faer's eigensolver
/// did not converge (LAPACK: "internal error").
///
/// # Safety
/// LAPACK contract: scalars readable, `m`/`info` writable, `a` readable over `lda × n`,
/// `w` writable over `n`, `z` writable over `ldz × m` when `jobz = 'V'` (never touched
/// otherwise), `isuppz` writable over `2·max(1, m)` when `jobz = 'V'`, `work` and `iwork`
/// writable over `max(1, lwork)` and `max(1, liwork)`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dsyevr_(
    jobz: *const c_char,
    range: *const c_char,
    uplo: *const c_char,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    vl: *const f64,
    vu: *const f64,
    il: *const c_int,
    iu: *const c_int,
    abstol: *const f64,
    m: *mut c_int,
    w: *mut f64,
    z: *mut f64,
    ldz: *const c_int,
    isuppz: *mut c_int,
    work: *mut f64,
    lwork: *const c_int,
    iwork: *mut c_int,
    liwork: *const c_int,
    info: *mut c_int,
) {
    let _ = abstol;
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (jobz, range, uplo, n, lda, vl, vu, il, iu, ldz, lwork, liwork) =
        unsafe { (*jobz, *range, *uplo, *n, *lda, *vl, *vu, *il, *iu, *ldz, *lwork, *liwork) };
    let wantz = lsame(jobz, b'V');
    let (alleig, valeig, indeig) = (lsame(range, b'A'), lsame(range, b'V'), lsame(range, b'I'));
    let up = parse_uplo(uplo);
    let lquery = lwork == -1 || liwork == -1;
    let lwmin = max1(n.saturating_mul(26));
    let liwmin = max1(n.saturating_mul(10));
    let mut code = if !(wantz || lsame(jobz, b'N')) {
        -1
    } else if !(alleig || valeig || indeig) {
        -2
    } else if up.is_none() {
        -3
    } else if n < 0 {
        -4
    } else if lda < max1(n) {
        -6
    } else if valeig && n > 0 && vu <= vl {
        -8
    } else if indeig && (il < 1 || il > max1(n)) {
        -9
    } else if indeig && (iu < n.min(il) || iu > n) {
        -10
    } else {
        0
    };
    if code == 0 {
        code = if ldz < 1 || (wantz && ldz < n) {
            -15
        } else if lwork < lwmin && !lquery {
            -18
        } else if liwork < liwmin && !lquery {
            -20
        } else {
            0
        };
    }
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DSYEVR", -code);
        return;
    }
    // SAFETY: work and iwork have at least max(1, lwork) ≥ 1 and max(1, liwork) ≥ 1
    // elements; only the first is written here.
    unsafe {
        *work = f64::from(lwmin);
        *iwork = liwmin;
    }
    if lquery {
        return;
    }
    let upper = up == Some(true);
    let (nu, lda, ldz) = (n as usize, lda as usize, ldz as usize);
    // SAFETY: m is a writable scalar.
    unsafe { *m = 0 };
    if nu == 0 {
        return;
    }
    // SAFETY: A is lda × n (lda ≥ n); W has n elements.
    let (asl, wsl) = unsafe { (slice(a.cast_const(), mat_extent(nu, nu, lda)), slice_mut(w, nu)) };
    let am = MatRef::from_column_major_slice_with_stride(asl, nu, nu, lda);
    let tri = if upper { am.transpose() } else { am };
    let mut full = Mat::<f64>::zeros(nu, nu);
    for j in 0..nu {
        for i in j..nu {
            full[(i, j)] = tri[(i, j)];
        }
    }
    let sel = if alleig {
        Range::All
    } else if valeig {
        Range::Values(vl, vu)
    } else {
        Range::Indices(il as usize, iu as usize)
    };
    if !wantz {
        let Ok(vals) = full.self_adjoint_eigenvalues(Side::Lower) else {
            // SAFETY: info is a writable scalar.
            unsafe { *info = 1 };
            return;
        };
        let idx = select(&vals, sel);
        let count = idx.len();
        wsl[..count].copy_from_slice(&vals[idx]);
        // SAFETY: m is a writable scalar.
        unsafe { *m = count as c_int };
        return;
    }
    let Ok(evd) = full.self_adjoint_eigen(Side::Lower) else {
        // SAFETY: info is a writable scalar.
        unsafe { *info = 1 };
        return;
    };
    let s = evd.S().column_vector();
    let vals: Vec<f64> = (0..nu).map(|i| s[i]).collect();
    let idx = select(&vals, sel);
    let count = idx.len();
    wsl[..count].copy_from_slice(&vals[idx.clone()]);
    if count > 0 {
        // SAFETY: Z is ldz × m (ldz ≥ n) and ISUPPZ has 2·m entries when jobz = 'V'.
        let (zsl, ssl) =
            unsafe { (slice_mut(z, mat_extent(nu, count, ldz)), slice_mut(isuppz, 2 * count)) };
        let mut zm = MatMut::from_column_major_slice_with_stride_mut(zsl, nu, count, ldz);
        zm.copy_from(evd.U().subcols(idx.start, count));
        for j in 0..count {
            let col = zm.rb().col(j);
            let first = (0..nu).find(|&i| col[i] != 0.0).unwrap_or(0);
            let last = (0..nu).rfind(|&i| col[i] != 0.0).unwrap_or(0);
            ssl[2 * j] = first as c_int + 1;
            ssl[2 * j + 1] = last as c_int + 1;
        }
    }
    // SAFETY: m is a writable scalar.
    unsafe { *m = count as c_int };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, PAD, TOL, ch, int, rand_sym};
    use testkit::assert_mat_close;

    struct Out {
        info: c_int,
        m: usize,
        w: Vec<f64>,
        z: Buf,
        isuppz: Vec<c_int>,
    }

    fn syevr(jobz: u8, range: u8, uplo: u8, a: &Buf, vl: f64, vu: f64, il: i32, iu: i32) -> Out {
        let n = a.n;
        let (j, r, u, nn, lda) = (ch(jobz), ch(range), ch(uplo), int(n), a.ld());
        let mut z = Buf::filled(n, n, 2, PAD);
        let ldz = z.ld();
        let (mut m, mut info) = (-1, 99);
        let mut w = vec![PAD; n.max(1)];
        let mut isuppz = vec![0; 2 * n.max(1)];
        let (lwork, liwork) = (26 * int(n).max(1), 10 * int(n).max(1));
        let mut work = vec![0.0; lwork as usize];
        let mut iwork = vec![0; liwork as usize];
        let abstol = -1.0;
        // SAFETY: every array has the size LAPACK documents for these arguments.
        unsafe {
            dsyevr_(
                &j,
                &r,
                &u,
                &nn,
                a.ptr().cast_mut(),
                &lda,
                &vl,
                &vu,
                &il,
                &iu,
                &abstol,
                &mut m,
                w.as_mut_ptr(),
                z.ptr_mut(),
                &ldz,
                isuppz.as_mut_ptr(),
                work.as_mut_ptr(),
                &lwork,
                iwork.as_mut_ptr(),
                &liwork,
                &mut info,
            )
        };
        Out { info, m: m.max(0) as usize, w, z, isuppz }
    }

    #[test]
    fn dsyevr_all_ranges_both_triangles() {
        let n = 7;
        let a0 = rand_sym(3, n);
        let all = a0.self_adjoint_eigenvalues(Side::Lower).unwrap_or_default();
        assert_eq!(all.len(), n);
        let (vl, vu) = ((all[1] + all[2]) / 2.0, all[5]);
        let cases: [(u8, f64, f64, i32, i32, std::ops::Range<usize>); 4] = [
            (b'A', 0.0, 0.0, 0, 0, 0..n),
            (b'V', vl, vu, 0, 0, 2..6),
            (b'I', 0.0, 0.0, 2, 4, 1..4),
            (b'i', 0.0, 0.0, 1, int(n), 0..n),
        ];
        for &uplo in b"UL" {
            let mut stored = a0.clone();
            for j in 0..n {
                for i in 0..n {
                    if (uplo == b'U' && i > j) || (uplo == b'L' && i < j) {
                        stored[(i, j)] = f64::NAN;
                    }
                }
            }
            let a = Buf::from_mat(stored.as_ref(), 3);
            for (range, vl, vu, il, iu, want) in cases.clone() {
                for &jobz in b"Nv" {
                    let o = syevr(jobz, range, uplo, &a, vl, vu, il, iu);
                    assert_eq!(o.info, 0);
                    assert_eq!(o.m, want.len(), "range {}", range as char);
                    for (k, i) in want.clone().enumerate() {
                        assert!(
                            (o.w[k] - all[i]).abs() <= TOL,
                            "w[{k}] = {} vs {}",
                            o.w[k],
                            all[i]
                        );
                    }
                    if jobz == b'v' {
                        let z = o.z.to_mat();
                        let zm = z.subcols(0, o.m);
                        let wd = Mat::from_fn(o.m, o.m, |i, j| if i == j { o.w[i] } else { 0.0 });
                        assert_mat_close((&a0 * zm).as_ref(), (zm * &wd).as_ref(), TOL, TOL);
                        assert_mat_close(
                            (zm.transpose() * zm).as_ref(),
                            Mat::<f64>::identity(o.m, o.m).as_ref(),
                            TOL,
                            TOL,
                        );
                        assert!(
                            z.subcols(o.m, n - o.m).col_iter().all(|c| c.iter().all(|&x| x == PAD))
                        );
                        o.z.assert_padding();
                        for k in 0..o.m {
                            let (f, l) = (o.isuppz[2 * k] as usize, o.isuppz[2 * k + 1] as usize);
                            assert!(1 <= f && f <= l && l <= n);
                        }
                    } else {
                        assert!(o.z.data.iter().all(|&x| x == PAD), "Z touched with jobz = N");
                    }
                }
            }
        }
        assert_eq!(take_last_error(), None);
    }

    #[test]
    fn dsyevr_workspace_query_and_clarabel_call_pattern() {
        let n = 5;
        let a0 = rand_sym(8, n);
        let mut a = Buf::from_mat(a0.as_ref(), 0);
        // clarabel: jobz = 'N', a 1-element placeholder Z with ldz = n, then a query
        // (lwork = liwork = -1) into 1-element workspaces, then the real call.
        let (j, r, u, nn, lda, ldz) = (ch(b'N'), ch(b'A'), ch(b'U'), int(n), a.ld(), int(n));
        let (vl, vu, il, iu, abstol) = (0.0, 0.0, 0, 0, -1.0);
        let mut z = [0.0];
        let mut w = vec![0.0; n];
        let mut isuppz = vec![0; 2 * n];
        let mut work = vec![1.0];
        let mut iwork = vec![1];
        let (mut lwork, mut liwork, mut m, mut info) = (-1, -1, 0, 0);
        for pass in 0..2 {
            // SAFETY: sizes follow LAPACK's rules for this (query, then real) call.
            unsafe {
                dsyevr_(
                    &j,
                    &r,
                    &u,
                    &nn,
                    a.ptr_mut(),
                    &lda,
                    &vl,
                    &vu,
                    &il,
                    &iu,
                    &abstol,
                    &mut m,
                    w.as_mut_ptr(),
                    z.as_mut_ptr(),
                    &ldz,
                    isuppz.as_mut_ptr(),
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &liwork,
                    &mut info,
                )
            };
            assert_eq!(info, 0);
            if pass == 0 {
                assert_eq!((work[0], iwork[0]), (26.0 * n as f64, 10 * int(n)));
                lwork = work[0] as c_int;
                liwork = iwork[0];
                work.resize(lwork as usize, 0.0);
                iwork.resize(liwork as usize, 0);
            }
        }
        assert_eq!(m, int(n));
        let want = a0.self_adjoint_eigenvalues(Side::Lower).unwrap_or_default();
        for (x, y) in w.iter().zip(&want) {
            assert!((x - y).abs() <= TOL);
        }
        assert_eq!(z, [0.0]);
    }

    #[test]
    fn dsyevr_rejects_each_bad_argument() {
        let a = Buf::filled(3, 3, 0, 1.0);
        // (jobz, range, uplo, n, lda, vl, vu, il, iu, ldz, lwork, liwork, info)
        let cases = [
            (b'X', b'A', b'U', 3, 3, 0.0, 0.0, 0, 0, 3, 78, 30, -1),
            (b'V', b'X', b'U', 3, 3, 0.0, 0.0, 0, 0, 3, 78, 30, -2),
            (b'V', b'A', b'X', 3, 3, 0.0, 0.0, 0, 0, 3, 78, 30, -3),
            (b'V', b'A', b'U', -1, 3, 0.0, 0.0, 0, 0, 3, 78, 30, -4),
            (b'V', b'A', b'U', 3, 2, 0.0, 0.0, 0, 0, 3, 78, 30, -6),
            (b'V', b'V', b'U', 3, 3, 1.0, 1.0, 0, 0, 3, 78, 30, -8),
            (b'V', b'I', b'U', 3, 3, 0.0, 0.0, 0, 2, 3, 78, 30, -9),
            (b'V', b'I', b'U', 3, 3, 0.0, 0.0, 2, 1, 3, 78, 30, -10),
            (b'V', b'I', b'U', 3, 3, 0.0, 0.0, 1, 4, 3, 78, 30, -10),
            (b'V', b'A', b'U', 3, 3, 0.0, 0.0, 0, 0, 2, 78, 30, -15),
            (b'N', b'A', b'U', 3, 3, 0.0, 0.0, 0, 0, 3, 77, 30, -18),
            (b'N', b'A', b'U', 3, 3, 0.0, 0.0, 0, 0, 3, 78, 29, -20),
        ];
        for (jobz, range, uplo, n, lda, vl, vu, il, iu, ldz, lwork, liwork, want) in cases {
            let (j, r, u, abstol) = (ch(jobz), ch(range), ch(uplo), 0.0);
            let (mut m, mut info) = (-5, 0);
            let mut w = [PAD; 3];
            let mut z = [PAD; 9];
            let mut isuppz = [0; 6];
            let mut work = vec![PAD; 78];
            let mut iwork = vec![0; 30];
            // SAFETY: rejected before any array is touched.
            unsafe {
                dsyevr_(
                    &j,
                    &r,
                    &u,
                    &n,
                    a.ptr().cast_mut(),
                    &lda,
                    &vl,
                    &vu,
                    &il,
                    &iu,
                    &abstol,
                    &mut m,
                    w.as_mut_ptr(),
                    z.as_mut_ptr(),
                    &ldz,
                    isuppz.as_mut_ptr(),
                    work.as_mut_ptr(),
                    &lwork,
                    iwork.as_mut_ptr(),
                    &liwork,
                    &mut info,
                )
            };
            assert_eq!(info, want);
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DSYEVR", -want)));
            assert!(w.iter().chain(&z).chain(&work).all(|&x| x == PAD) && m == -5);
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
        #[test]
        fn dsyevr_index_range_is_an_orthonormal_eigenbasis(
            seed in testkit::strategies::seed(), n in 1usize..14, a in 0usize..14, b in 0usize..14, up in proptest::bool::ANY,
        ) {
            let (il, iu) = (a % n + 1, b % n + 1);
            let (il, iu) = (il.min(iu), il.max(iu));
            let a0 = rand_sym(seed, n);
            let o = syevr(b'V', b'I', if up { b'U' } else { b'L' }, &Buf::from_mat(a0.as_ref(), 1), 0.0, 0.0, int(il), int(iu));
            proptest::prop_assert_eq!((o.info, o.m), (0, iu - il + 1));
            let z = o.z.to_mat();
            let zm = z.subcols(0, o.m);
            let wd = Mat::from_fn(o.m, o.m, |i, j| if i == j { o.w[i] } else { 0.0 });
            assert_mat_close((&a0 * zm).as_ref(), (zm * &wd).as_ref(), TOL, TOL);
            assert_mat_close((zm.transpose() * zm).as_ref(), Mat::<f64>::identity(o.m, o.m).as_ref(), TOL, TOL);
            proptest::prop_assert!(o.w[..o.m].windows(2).all(|p| p[0] <= p[1]));
        }
    }
}
