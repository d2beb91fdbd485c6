//! Singular value decomposition: `DGESDD` and `DGESVD`.
//!
//! $$A = U \Sigma V^\top,\qquad \Sigma = \operatorname{diag}(\sigma_1 \ge \dots \ge \sigma_{\min(m,n)} \ge 0).$$
//!
//! Method: faer's SVD (Householder bidiagonalisation, then divide and conquer on the
//! bidiagonal matrix for large sizes and implicit-shift QR for small ones), full
//! (`Mat::svd`) when a complete `U` or `Vᵀ` is requested, thin (`Mat::thin_svd`)
//! when only the leading `min(m, n)` vectors are, singular values only otherwise.
//! Both LAPACK drivers map onto it: `DGESDD` (divide and conquer, Gu & Eisenstat,
//! "A divide-and-conquer algorithm for the bidiagonal SVD", SIAM J. Matrix Anal.
//! Appl. 16(1), 1995) and `DGESVD` (QR iteration, Demmel & Kahan, "Accurate
//! singular values of bidiagonal matrices", SIAM J. Sci. Stat. Comput. 11(5), 1990)
//! return the same factorisation up to the signs of singular vector pairs.
//!
//! Every documented `JOBZ` (`A`, `S`, `O`, `N`) and `JOBU`/`JOBVT` combination
//! (`A`, `S`, `O`, `N`, except both `O`, which LAPACK itself rejects with `info = -2`)
//! is supported, with the documented argument checks, minimum workspaces and the
//! workspace query (`lwork = -1` returns the minimum, which is also what this
//! implementation considers optimal since the caller's workspace is not used).
//! When neither output overwrites `a` (`O`), `a` is left unchanged (LAPACK destroys it).
//! `info > 0` (faer did not converge) is reported as `info = 1` for `DGESDD` and as
//! `info = max(1, min(m, n) − 1)` ("that many superdiagonals did not converge") for
//! `DGESVD`, faer not telling how many did.

use std::ffi::{c_char, c_int};

use faer::{Mat, MatMut, MatRef};

use faer::reborrow::{Reborrow, ReborrowMut};

use crate::ffi::{lsame, mat_extent, max1, slice_mut, xerbla};

/// What one side (U or Vᵀ) of an SVD request needs.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Job {
    /// All `m` columns of U (all `n` rows of Vᵀ).
    All,
    /// The leading `min(m, n)` vectors into the output array.
    Some,
    /// The leading `min(m, n)` vectors written over `a`.
    Overwrite,
    /// No vectors.
    None,
}

fn parse_job(c: c_char) -> Option<Job> {
    if lsame(c, b'A') {
        Some(Job::All)
    } else if lsame(c, b'S') {
        Some(Job::Some)
    } else if lsame(c, b'O') {
        Some(Job::Overwrite)
    } else if lsame(c, b'N') {
        Some(Job::None)
    } else {
        None
    }
}

/// The factorisation faer computed, with the vectors it was asked for.
struct Factors {
    s: Vec<f64>,
    u: Option<Mat<f64>>,
    v: Option<Mat<f64>>,
}

/// Computes the SVD of `a` with full vectors if `full`, thin ones if `thin`, or values only.
fn factor(a: MatRef<'_, f64>, full: bool, thin: bool) -> Option<Factors> {
    if full || thin {
        let svd = if full { a.svd() } else { a.thin_svd() }.ok()?;
        let d = svd.S().column_vector();
        let s = (0..d.nrows()).map(|i| d[i]).collect();
        Some(Factors { s, u: Some(svd.U().to_owned()), v: Some(svd.V().to_owned()) })
    } else {
        Some(Factors { s: a.singular_values().ok()?, u: None, v: None })
    }
}

/// Writes the requested outputs of an SVD of the `m × n` matrix held in `a`.
///
/// # Safety
/// `a`, `s`, `u`, `vt` must be valid over the extents the validated arguments imply
/// for `job_u`/`job_vt` (see [`dgesvd_`]); `u` is only touched for `All`/`Some` U jobs
/// and `vt` only for `All`/`Some` Vᵀ jobs.
unsafe fn compute_and_store(
    job_u: Job,
    job_vt: Job,
    m: usize,
    n: usize,
    a: *mut f64,
    lda: usize,
    s: *mut f64,
    u: *mut f64,
    ldu: usize,
    vt: *mut f64,
    ldvt: usize,
) -> bool {
    let mn = m.min(n);
    // SAFETY: A is lda × n with lda ≥ m (checked by the caller).
    let asl = unsafe { slice_mut(a, mat_extent(m, n, lda)) };
    let mut am = MatMut::from_column_major_slice_with_stride_mut(asl, m, n, lda);
    let full = job_u == Job::All || job_vt == Job::All;
    let thin = job_u != Job::None || job_vt != Job::None;
    let Some(f) = factor(am.rb(), full, thin) else {
        return false;
    };
    // SAFETY: S has min(m, n) elements.
    let ssl = unsafe { slice_mut(s, mn) };
    ssl.copy_from_slice(&f.s[..mn]);
    if let Some(uf) = &f.u {
        match job_u {
            Job::All => {
                // SAFETY: U is ldu × m (ldu ≥ m) for JOBU = 'A'.
                let usl = unsafe { slice_mut(u, mat_extent(m, m, ldu)) };
                MatMut::from_column_major_slice_with_stride_mut(usl, m, m, ldu)
                    .copy_from(uf.as_ref());
            }
            Job::Some => {
                // SAFETY: U is ldu × min(m, n) (ldu ≥ m) for JOBU = 'S'.
                let usl = unsafe { slice_mut(u, mat_extent(m, mn, ldu)) };
                MatMut::from_column_major_slice_with_stride_mut(usl, m, mn, ldu)
                    .copy_from(uf.as_ref().subcols(0, mn));
            }
            Job::Overwrite => am.rb_mut().subcols_mut(0, mn).copy_from(uf.as_ref().subcols(0, mn)),
            Job::None => {}
        }
    }
    if let Some(vf) = &f.v {
        match job_vt {
            Job::All => {
                // SAFETY: VT is ldvt × n (ldvt ≥ n) for JOBVT = 'A'.
                let vsl = unsafe { slice_mut(vt, mat_extent(n, n, ldvt)) };
                MatMut::from_column_major_slice_with_stride_mut(vsl, n, n, ldvt)
                    .copy_from(vf.as_ref().transpose());
            }
            Job::Some => {
                // SAFETY: VT is ldvt × n (ldvt ≥ min(m, n)) for JOBVT = 'S'.
                let vsl = unsafe { slice_mut(vt, mat_extent(mn, n, ldvt)) };
                MatMut::from_column_major_slice_with_stride_mut(vsl, mn, n, ldvt)
                    .copy_from(vf.as_ref().subcols(0, mn).transpose());
            }
            Job::Overwrite => {
                am.rb_mut().subrows_mut(0, mn).copy_from(vf.as_ref().subcols(0, mn).transpose())
            }
            Job::None => {}
        }
    }
    true
}

/// Documented minimum `lwork` of `DGESDD` (LAPACK 3.7+), 1 for an empty matrix.
fn gesdd_min_work(job: Job, m: i64, n: i64) -> i64 {
    let (mn, mx) = (m.min(n), m.max(n));
    if mn == 0 {
        return 1;
    }
    let w = match job {
        Job::None => 3 * mn + mx.max(7 * mn),
        Job::Overwrite => 3 * mn + mx.max(5 * mn * mn + 4 * mn),
        Job::Some => 4 * mn * mn + 7 * mn,
        Job::All => 4 * mn * mn + 6 * mn + mx,
    };
    w.max(1)
}

/// Documented minimum `lwork` of `DGESVD`: `max(1, 3·min(m,n) + max(m,n), 5·min(m,n))`,
/// 1 for an empty matrix.
fn gesvd_min_work(m: i64, n: i64) -> i64 {
    let (mn, mx) = (m.min(n), m.max(n));
    if mn == 0 { 1 } else { (3 * mn + mx).max(5 * mn).max(1) }
}

/// Clamps a workspace size to the `c_int` range used by the interface.
fn to_cint(x: i64) -> c_int {
    c_int::try_from(x).unwrap_or(c_int::MAX)
}

/// `DGESDD`: SVD of a general `m × n` matrix, LAPACK's divide-and-conquer driver.
///
/// # Arguments
/// - `jobz`: `'A'` all of U (`m × m`) and Vᵀ (`n × n`); `'S'` the leading `min(m,n)`
///   columns of U and rows of Vᵀ; `'O'` like `'S'`, but if `m ≥ n` U is written over
///   `a` and Vᵀ (`n × n`) into `vt`, else U (`m × m`) into `u` and Vᵀ over `a`;
///   `'N'` singular values only.
/// - `s` (`min(m,n)`): singular values, descending.
/// - `iwork` (`8·min(m,n)`): not used.
///
/// # Errors (`info`)
/// `-1` jobz; `-2` `m < 0`; `-3` `n < 0`; `-4` `a` contains NaN; `-5` `lda < max(1, m)`;
/// `-8` `ldu < 1` or (`jobz ∈ {A,S}` or `jobz = O` with `m < n`) and `ldu < m`;
/// `-10` `ldvt < 1` or (`A`: `ldvt < n`, `S`: `ldvt < min(m,n)`, `O` with `m ≥ n`: `ldvt < n`);
/// `-12` `lwork` below the documented minimum; `1` no convergence.
///
/// # Safety
/// LAPACK contract: scalars readable, `info` writable, `a` readable and writable over
/// `lda × n`, `s` writable over `min(m,n)`, `u`/`vt` writable over the extents the
/// job implies (never touched when the job does not use them), `work` writable over
/// `max(1, lwork)`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dgesdd_(
    jobz: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    s: *mut f64,
    u: *mut f64,
    ldu: *const c_int,
    vt: *mut f64,
    ldvt: *const c_int,
    work: *mut f64,
    lwork: *const c_int,
    iwork: *mut c_int,
    info: *mut c_int,
) {
    let _ = iwork;
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (jobz, m, n, lda, ldu, ldvt, lwork) = unsafe { (*jobz, *m, *n, *lda, *ldu, *ldvt, *lwork) };
    let job = parse_job(jobz);
    let mn = m.min(n);
    let lquery = lwork == -1;
    let code = match job {
        None => -1,
        Some(_) if m < 0 => -2,
        Some(_) if n < 0 => -3,
        Some(_) if lda < max1(m) => -5,
        Some(j)
            if ldu < 1
                || (matches!(j, Job::All | Job::Some) && ldu < m)
                || (j == Job::Overwrite && m < n && ldu < m) =>
        {
            -8
        }
        Some(j)
            if ldvt < 1
                || (j == Job::All && ldvt < n)
                || (j == Job::Some && ldvt < mn)
                || (j == Job::Overwrite && m >= n && ldvt < n) =>
        {
            -10
        }
        Some(j) if lwork < to_cint(gesdd_min_work(j, i64::from(m), i64::from(n))) && !lquery => -12,
        Some(_) => 0,
    };
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DGESDD", -code);
        return;
    }
    let Some(job) = job else { return };
    let minwork = to_cint(gesdd_min_work(job, i64::from(m), i64::from(n)));
    // SAFETY: work has max(1, lwork) ≥ 1 elements.
    unsafe { *work = f64::from(minwork) };
    if lquery {
        return;
    }
    let (mu, nu) = (m as usize, n as usize);
    if mu == 0 || nu == 0 {
        return;
    }
    let (lda, ldu, ldvt) = (lda as usize, ldu as usize, ldvt as usize);
    {
        // SAFETY: A is lda × n with lda ≥ m; read-only scan for NaN before factoring.
        let asl = unsafe { crate::ffi::slice(a.cast_const(), mat_extent(mu, nu, lda)) };
        let am = MatRef::from_column_major_slice_with_stride(asl, mu, nu, lda);
        if (0..nu).any(|j| (0..mu).any(|i| am[(i, j)].is_nan())) {
            // SAFETY: info is a writable scalar.
            unsafe { *info = -4 };
            xerbla("DGESDD", 4);
            return;
        }
    }
    let (job_u, job_vt) = match job {
        Job::Overwrite if mu >= nu => (Job::Overwrite, Job::All),
        Job::Overwrite => (Job::All, Job::Overwrite),
        j => (j, j),
    };
    // SAFETY: extents follow from the checks above for (job_u, job_vt).
    if !unsafe { compute_and_store(job_u, job_vt, mu, nu, a, lda, s, u, ldu, vt, ldvt) } {
        // SAFETY: info is a writable scalar.
        unsafe { *info = 1 };
    }
}

/// `DGESVD`: SVD of a general `m × n` matrix, LAPACK's QR-iteration driver.
///
/// # Arguments
/// - `jobu`: `'A'` all `m` columns of U into `u`; `'S'` the first `min(m,n)`; `'O'`
///   the first `min(m,n)` written over `a`; `'N'` none.
/// - `jobvt`: `'A'` all `n` rows of Vᵀ into `vt`; `'S'` the first `min(m,n)`; `'O'`
///   the first `min(m,n)` rows over `a`; `'N'` none. Not both `'O'`.
///
/// # Errors (`info`)
/// `-1` jobu; `-2` jobvt, or both `'O'`; `-3` `m < 0`; `-4` `n < 0`; `-6` `lda < max(1, m)`;
/// `-9` `ldu < 1` or (`jobu ∈ {A,S}` and `ldu < m`); `-11` `ldvt < 1` or (`A`: `ldvt < n`,
/// `S`: `ldvt < min(m,n)`); `-13` `lwork < max(1, 3·min(m,n) + max(m,n), 5·min(m,n))`;
/// `> 0` no convergence (see the module documentation).
///
/// # Safety
/// LAPACK contract: scalars readable, `info` writable, `a` readable and writable over
/// `lda × n`, `s` writable over `min(m,n)`, `u`/`vt` writable over the extents the
/// jobs imply (never touched when the job does not use them), `work` writable over
/// `max(1, lwork)`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn dgesvd_(
    jobu: *const c_char,
    jobvt: *const c_char,
    m: *const c_int,
    n: *const c_int,
    a: *mut f64,
    lda: *const c_int,
    s: *mut f64,
    u: *mut f64,
    ldu: *const c_int,
    vt: *mut f64,
    ldvt: *const c_int,
    work: *mut f64,
    lwork: *const c_int,
    info: *mut c_int,
) {
    // SAFETY: scalar arguments are valid pointers by the LAPACK calling convention.
    let (jobu, jobvt, m, n, lda, ldu, ldvt, lwork) =
        unsafe { (*jobu, *jobvt, *m, *n, *lda, *ldu, *ldvt, *lwork) };
    let ju = parse_job(jobu);
    let jv = parse_job(jobvt);
    let mn = m.min(n);
    let lquery = lwork == -1;
    let minwork = to_cint(gesvd_min_work(i64::from(m), i64::from(n)));
    let code = match (ju, jv) {
        (None, _) => -1,
        (_, None) | (Some(Job::Overwrite), Some(Job::Overwrite)) => -2,
        _ if m < 0 => -3,
        _ if n < 0 => -4,
        _ if lda < max1(m) => -6,
        (Some(u), _) if ldu < 1 || (matches!(u, Job::All | Job::Some) && ldu < m) => -9,
        (_, Some(v))
            if ldvt < 1 || (v == Job::All && ldvt < n) || (v == Job::Some && ldvt < mn) =>
        {
            -11
        }
        _ if lwork < minwork && !lquery => -13,
        _ => 0,
    };
    // SAFETY: info is a writable scalar.
    unsafe { *info = code };
    if code != 0 {
        xerbla("DGESVD", -code);
        return;
    }
    let (Some(job_u), Some(job_vt)) = (ju, jv) else { return };
    // SAFETY: work has max(1, lwork) ≥ 1 elements.
    unsafe { *work = f64::from(minwork) };
    if lquery {
        return;
    }
    let (mu, nu) = (m as usize, n as usize);
    if mu == 0 || nu == 0 {
        return;
    }
    let (lda, ldu, ldvt) = (lda as usize, ldu as usize, ldvt as usize);
    // SAFETY: extents follow from the checks above for (job_u, job_vt).
    if !unsafe { compute_and_store(job_u, job_vt, mu, nu, a, lda, s, u, ldu, vt, ldvt) } {
        // SAFETY: info is a writable scalar.
        unsafe { *info = (mu.min(nu) as c_int - 1).max(1) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::take_last_error;
    use crate::testutil::{Buf, PAD, TOL, ch, int, rand_mat};
    use testkit::assert_mat_close;

    /// Outputs of one SVD call: info, s, the final `a`, `u`, `vt` buffers.
    struct Out {
        info: c_int,
        s: Vec<f64>,
        a: Buf,
        u: Buf,
        vt: Buf,
    }

    fn run(gesdd: bool, jobu: u8, jobvt: u8, a0: &Mat<f64>) -> Out {
        let (m, n) = a0.shape();
        let mn = m.min(n);
        let mut a = Buf::from_mat(a0.as_ref(), 2);
        let mut u = Buf::filled(m, m, 1, PAD);
        let mut vt = Buf::filled(n, n, 3, PAD);
        let mut s = vec![PAD; mn];
        let (mm, nn, lda, ldu, ldvt) = (int(m), int(n), a.ld(), u.ld(), vt.ld());
        let mut work = vec![0.0];
        let mut lwork = -1;
        let mut info = 99;
        let mut iwork = vec![0; 8 * mn];
        for _ in 0..2 {
            // SAFETY: all arrays have the sizes LAPACK documents (work resized after the query).
            unsafe {
                if gesdd {
                    dgesdd_(
                        &ch(jobu),
                        &mm,
                        &nn,
                        a.ptr_mut(),
                        &lda,
                        s.as_mut_ptr(),
                        u.ptr_mut(),
                        &ldu,
                        vt.ptr_mut(),
                        &ldvt,
                        work.as_mut_ptr(),
                        &lwork,
                        iwork.as_mut_ptr(),
                        &mut info,
                    )
                } else {
                    dgesvd_(
                        &ch(jobu),
                        &ch(jobvt),
                        &mm,
                        &nn,
                        a.ptr_mut(),
                        &lda,
                        s.as_mut_ptr(),
                        u.ptr_mut(),
                        &ldu,
                        vt.ptr_mut(),
                        &ldvt,
                        work.as_mut_ptr(),
                        &lwork,
                        &mut info,
                    )
                }
            };
            assert_eq!(info, 0);
            lwork = work[0] as c_int;
            work.resize(lwork as usize, 0.0);
        }
        Out { info, s, a, u, vt }
    }

    /// Checks every output against faer's SVD for the given U and Vᵀ jobs.
    fn check(o: &Out, a0: &Mat<f64>, ju: Job, jv: Job) {
        let (m, n) = a0.shape();
        let mn = m.min(n);
        assert_eq!(o.info, 0);
        let want = a0.singular_values().unwrap_or_default();
        for (x, y) in o.s.iter().zip(&want) {
            assert!((x - y).abs() <= TOL, "singular value {x} vs {y}");
        }
        let u = match ju {
            Job::All | Job::Some => Some(o.u.to_mat()),
            Job::Overwrite => Some(o.a.to_mat()),
            Job::None => None,
        };
        let vt = match jv {
            Job::All | Job::Some => Some(o.vt.to_mat()),
            Job::Overwrite => Some(o.a.to_mat()),
            Job::None => None,
        };
        let ucols = if ju == Job::All { m } else { mn };
        let vrows = if jv == Job::All { n } else { mn };
        if let Some(u) = &u {
            let u = u.subcols(0, ucols);
            assert_mat_close(
                (u.transpose() * u).as_ref(),
                Mat::<f64>::identity(ucols, ucols).as_ref(),
                TOL,
                TOL,
            );
        }
        if let Some(vt) = &vt {
            let vt = vt.subrows(0, vrows);
            assert_mat_close(
                (vt * vt.transpose()).as_ref(),
                Mat::<f64>::identity(vrows, vrows).as_ref(),
                TOL,
                TOL,
            );
        }
        if let (Some(u), Some(vt)) = (&u, &vt) {
            let sd = Mat::from_fn(mn, mn, |i, j| if i == j { o.s[i] } else { 0.0 });
            let recon = u.subcols(0, mn) * &sd * vt.subrows(0, mn);
            assert_mat_close(recon.as_ref(), a0.as_ref(), TOL, TOL);
        } else if let Some(u) = &u {
            // Aᵀ U = V Σ: each ‖Aᵀ u_i‖ = σ_i.
            for i in 0..mn {
                let r = a0.transpose() * u.col(i);
                assert!((r.norm_l2() - o.s[i]).abs() <= TOL);
            }
        } else if let Some(vt) = &vt {
            for i in 0..mn {
                let r = a0 * vt.row(i).transpose();
                assert!((r.norm_l2() - o.s[i]).abs() <= TOL);
            }
        }
        if !matches!(ju, Job::All | Job::Some) {
            assert!(o.u.data.iter().all(|&x| x == PAD), "U touched");
        }
        if !matches!(jv, Job::All | Job::Some) {
            assert!(o.vt.data.iter().all(|&x| x == PAD), "VT touched");
        }
        if ju != Job::Overwrite && jv != Job::Overwrite {
            assert_mat_close(o.a.to_mat().as_ref(), a0.as_ref(), 0.0, 0.0);
        }
        o.a.assert_padding();
        o.u.assert_padding();
        o.vt.assert_padding();
    }

    const SHAPES: [(usize, usize); 4] = [(6, 4), (3, 7), (5, 5), (1, 3)];

    #[test]
    fn dgesdd_all_jobz() {
        for (k, &(m, n)) in SHAPES.iter().enumerate() {
            let a0 = rand_mat(k as u64, m, n);
            for &jobz in b"ASOn" {
                let o = run(true, jobz, jobz, &a0);
                let (ju, jv) = match parse_job(ch(jobz)) {
                    Some(Job::Overwrite) if m >= n => (Job::Overwrite, Job::All),
                    Some(Job::Overwrite) => (Job::All, Job::Overwrite),
                    Some(j) => (j, j),
                    None => unreachable!(),
                };
                check(&o, &a0, ju, jv);
            }
        }
        assert_eq!(take_last_error(), None);
    }

    #[test]
    fn dgesvd_all_job_combinations() {
        for (k, &(m, n)) in SHAPES.iter().enumerate() {
            let a0 = rand_mat(k as u64 + 10, m, n);
            for &jobu in b"ASON" {
                for &jobvt in b"asoN" {
                    if jobu == b'O' && jobvt == b'o' {
                        continue;
                    }
                    let o = run(false, jobu, jobvt, &a0);
                    let (Some(ju), Some(jv)) = (parse_job(ch(jobu)), parse_job(ch(jobvt))) else {
                        unreachable!()
                    };
                    check(&o, &a0, ju, jv);
                }
            }
        }
    }

    #[test]
    fn workspace_queries_return_the_documented_minimum() {
        let (m, n) = (6, 4);
        let mut a = Buf::filled(m, n, 0, 1.0);
        let (mm, nn, lda, ldu, ldvt, query) = (int(m), int(n), a.ld(), int(m), int(n), -1);
        for (jobz, want) in [(b'N', 12 + 28), (b'O', 12 + 96), (b'S', 64 + 28), (b'A', 64 + 24 + 6)]
        {
            let mut work = [0.0];
            let mut iwork = [0; 32];
            let (mut s, mut u, mut vt, mut info) = ([0.0; 4], [0.0; 36], [0.0; 16], 99);
            // SAFETY: query only writes work[0].
            unsafe {
                dgesdd_(
                    &ch(jobz),
                    &mm,
                    &nn,
                    a.ptr_mut(),
                    &lda,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &query,
                    iwork.as_mut_ptr(),
                    &mut info,
                )
            };
            assert_eq!((info, work[0]), (0, f64::from(want)));
            // One less than the minimum is rejected with info = -12.
            let short = want - 1;
            let mut work = vec![0.0; short as usize];
            // SAFETY: rejected before any array but info is touched.
            unsafe {
                dgesdd_(
                    &ch(jobz),
                    &mm,
                    &nn,
                    a.ptr_mut(),
                    &lda,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &short,
                    iwork.as_mut_ptr(),
                    &mut info,
                )
            };
            assert_eq!(info, -12);
        }
        let mut work = [0.0];
        let (mut s, mut u, mut vt, mut info) = ([0.0; 4], [0.0; 36], [0.0; 16], 99);
        // SAFETY: query only writes work[0].
        unsafe {
            dgesvd_(
                &ch(b'A'),
                &ch(b'A'),
                &mm,
                &nn,
                a.ptr_mut(),
                &lda,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &ldu,
                vt.as_mut_ptr(),
                &ldvt,
                work.as_mut_ptr(),
                &query,
                &mut info,
            )
        };
        assert_eq!((info, work[0]), (0, 20.0));
        let short = 19;
        let mut work = vec![0.0; 19];
        // SAFETY: rejected before any array but info is touched.
        unsafe {
            dgesvd_(
                &ch(b'A'),
                &ch(b'A'),
                &mm,
                &nn,
                a.ptr_mut(),
                &lda,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &ldu,
                vt.as_mut_ptr(),
                &ldvt,
                work.as_mut_ptr(),
                &short,
                &mut info,
            )
        };
        assert_eq!(info, -13);
        assert!(a.data.iter().all(|&x| x == 1.0));
    }

    #[test]
    fn svd_rejects_each_bad_argument() {
        let mut a = Buf::filled(4, 4, 0, 1.0);
        // dgesdd: (jobz, m, n, lda, ldu, ldvt, info)
        for (jobz, m, n, lda, ldu, ldvt, want) in [
            (b'X', 2, 2, 4, 4, 4, -1),
            (b'A', -1, 2, 4, 4, 4, -2),
            (b'A', 2, -1, 4, 4, 4, -3),
            (b'A', 3, 2, 2, 4, 4, -5),
            (b'S', 3, 2, 4, 2, 4, -8),
            (b'O', 2, 3, 4, 1, 4, -8),
            (b'A', 2, 3, 4, 4, 2, -10),
            (b'S', 3, 2, 4, 4, 1, -10),
            (b'O', 3, 2, 4, 1, 1, -10),
        ] {
            let mut work = vec![0.0; 200];
            let (mut s, mut u, mut vt, mut iw, mut info) =
                ([PAD; 4], [PAD; 16], [PAD; 16], [0; 32], 0);
            let lwork = 200;
            // SAFETY: rejected before any array is touched.
            unsafe {
                dgesdd_(
                    &ch(jobz),
                    &m,
                    &n,
                    a.ptr_mut(),
                    &lda,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &lwork,
                    iw.as_mut_ptr(),
                    &mut info,
                )
            };
            assert_eq!(info, want, "dgesdd case {}", jobz as char);
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DGESDD", -want)));
            assert!(s.iter().chain(&u).chain(&vt).all(|&x| x == PAD));
        }
        // dgesvd: (jobu, jobvt, m, n, lda, ldu, ldvt, info)
        for (jobu, jobvt, m, n, lda, ldu, ldvt, want) in [
            (b'X', b'N', 2, 2, 4, 4, 4, -1),
            (b'N', b'X', 2, 2, 4, 4, 4, -2),
            (b'O', b'O', 2, 2, 4, 4, 4, -2),
            (b'N', b'N', -1, 2, 4, 4, 4, -3),
            (b'N', b'N', 2, -1, 4, 4, 4, -4),
            (b'N', b'N', 3, 2, 2, 4, 4, -6),
            (b'S', b'N', 3, 2, 4, 2, 4, -9),
            (b'N', b'N', 3, 2, 4, 0, 4, -9),
            (b'N', b'A', 2, 3, 4, 4, 2, -11),
            (b'N', b'S', 3, 2, 4, 4, 1, -11),
        ] {
            let mut work = vec![0.0; 200];
            let (mut s, mut u, mut vt, mut info) = ([PAD; 4], [PAD; 16], [PAD; 16], 0);
            let lwork = 200;
            // SAFETY: rejected before any array is touched.
            unsafe {
                dgesvd_(
                    &ch(jobu),
                    &ch(jobvt),
                    &m,
                    &n,
                    a.ptr_mut(),
                    &lda,
                    s.as_mut_ptr(),
                    u.as_mut_ptr(),
                    &ldu,
                    vt.as_mut_ptr(),
                    &ldvt,
                    work.as_mut_ptr(),
                    &lwork,
                    &mut info,
                )
            };
            assert_eq!(info, want);
            assert_eq!(take_last_error().map(|e| (e.routine, e.position)), Some(("DGESVD", -want)));
        }
        // dgesdd rejects NaN input with info = -4 (LAPACK ≥ 3.7).
        let mut nan = Buf::filled(2, 2, 0, f64::NAN);
        let (mut s, mut u, mut vt, mut iw, mut info) = ([0.0; 2], [0.0; 4], [0.0; 4], [0; 16], 0);
        let mut work = vec![0.0; 100];
        let (two, lwork) = (2, 100);
        // SAFETY: 2 × 2 arrays, lwork ≥ the minimum.
        unsafe {
            dgesdd_(
                &ch(b'A'),
                &two,
                &two,
                nan.ptr_mut(),
                &two,
                s.as_mut_ptr(),
                u.as_mut_ptr(),
                &two,
                vt.as_mut_ptr(),
                &two,
                work.as_mut_ptr(),
                &lwork,
                iw.as_mut_ptr(),
                &mut info,
            )
        };
        assert_eq!(info, -4);
        assert!(a.data.iter().all(|&x| x == 1.0));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(32))]
        #[test]
        fn thin_svd_reconstructs(seed in testkit::strategies::seed(), m in 1usize..10, n in 1usize..10, dd in proptest::bool::ANY) {
            let a0 = rand_mat(seed, m, n);
            let o = run(dd, b'S', b'S', &a0);
            check(&o, &a0, Job::Some, Job::Some);
            proptest::prop_assert!(o.s.windows(2).all(|p| p[0] >= p[1]));
        }
    }
}
