//! Real Schur form through the QZ algorithm on the pencil `(A, I)`,
//! $$A = Z S_Z Z^\top:\quad (H, I) = Q_1 (S, T_B) Z_1^\top,\ Z = Q_H Z_1,\ S_Z = Z^\top A Z.$$
//!
//! Method: faer's Householder Hessenberg reduction `A = Q_H H Q_Hᵀ` makes `(H, I)` a
//! Hessenberg–triangular pencil, which faer's real multishift QZ with aggressive early
//! deflation (`faer::linalg::gevd::qz_real`; Moler & Stewart 1973, Kågström & Kressner 2006)
//! reduces to generalized real Schur form. With `B = I` the right Schur vectors `Z` are Schur
//! vectors of `A`; `T = ZᵀAZ` is formed explicitly, its negligible below-block part is
//! dropped and its 2×2 blocks are standardised as in [`super::real_schur`].
//!
//! Test-only: this route is kept to measure it against the Francis QR of
//! [`super::real_schur`] (see the `timing_francis_vs_qz` test). It is not public because
//! faer 0.24.4's QZ is pathologically slow and loses accuracy on `(A, I)` for n ≈ 75–100
//! (seconds instead of milliseconds, backward error ~1e-11; with overflow checks on it
//! panics on an integer underflow in its aggressive early deflation), and because
//! `qz_real::hessenberg_to_qz_scratch` under-reports its workspace for some sizes (n = 90
//! panics inside faer); the workspace here is therefore taken from `gevd_scratch`.

use super::francis::standardize_block;
use super::{RealSchur, hessenberg::hessenberg_with_q};
use crate::LinalgError;
use crate::error::{check_finite, check_square};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::ComputeEigenvectors;
use faer::linalg::gevd::{GeneralizedSchurParams, qz_real};
use faer::{Auto, Col, Mat, MatRef, Par};

/// Real Schur decomposition `A = Z T Zᵀ` computed by faer's QZ on `(A, I)`; same output
/// contract as [`super::real_schur`] (standard 2×2 blocks).
///
/// # Errors
/// [`LinalgError::NotSquare`], [`LinalgError::NonFinite`] for bad input.
///
/// # Method
/// See the module documentation. QZ does about twice the work of QR on the same matrix (it
/// also updates the triangular factor) and needs an extra `ZᵀAZ`; in exchange it uses faer's
/// blocked multishift sweeps with aggressive early deflation. Measured timings against
/// [`super::real_schur`] are in the `timing_francis_vs_qz` test (run with `--ignored`).
///
/// # Numerical aspects
/// Backward stable like [`super::real_schur`]: the dropped subdiagonal part of `ZᵀAZ` is of
/// order `ε‖A‖`.
pub(crate) fn real_schur_qz(a: MatRef<'_, f64>) -> Result<RealSchur, LinalgError> {
    check_square("A", a)?;
    check_finite("A", a)?;
    let n = a.nrows();
    let (mut h, q) = hessenberg_with_q(a);
    if n == 0 {
        return Ok(RealSchur { t: h, z: q });
    }
    let mut b = Mat::<f64>::identity(n, n);
    let mut ql = q.clone();
    let mut zr = q;
    let mut alphar = Col::<f64>::zeros(n);
    let mut alphai = Col::<f64>::zeros(n);
    let mut beta = Col::<f64>::zeros(n);
    let par = Par::Seq;
    let params = <GeneralizedSchurParams as Auto<f64>>::auto();
    let req = faer::linalg::gevd::gevd_scratch::<f64>(
        n,
        ComputeEigenvectors::Yes,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    )
    .or(qz_real::hessenberg_to_qz_scratch::<f64>(n, par, params));
    let mut mem = MemBuffer::new(req);
    qz_real::hessenberg_to_qz(
        h.as_mut(),
        b.as_mut(),
        Some(ql.as_mut()),
        Some(zr.as_mut()),
        alphar.as_mut(),
        alphai.as_mut(),
        beta.as_mut(),
        ComputeEigenvectors::Yes,
        par,
        params,
        MemStack::new(&mut mem),
    );
    let mut t = zr.transpose() * a * &zr;
    // Keep the block structure of S (h now holds S): zero everything below it.
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
        if j + 1 < n && h[(j + 1, j)] == 0.0 {
            t[(j + 1, j)] = 0.0;
        }
    }
    // Standardise each 2×2 block (this also splits blocks whose eigenvalues are real).
    let mut j = 0;
    while j < n {
        if j + 1 < n && t[(j + 1, j)] != 0.0 {
            standardize_block(&mut t, &mut zr, j);
            j += 2;
        } else {
            j += 1;
        }
    }
    Ok(RealSchur { t, z: zr })
}

#[cfg(test)]
mod tests {
    use super::super::real_schur;
    use super::super::tests_support::check_real_schur;
    use super::*;
    use testkit::strategies::{jordan, random_mat, rng, with_spectrum};

    #[test]
    fn qz_route_is_a_valid_schur_form() {
        let mut r = rng(21);
        for n in [0usize, 1, 2, 3, 10, 50] {
            let a = random_mat(&mut r, n, n);
            let s = real_schur_qz(a.as_ref()).unwrap();
            check_real_schur(a.as_ref(), &s, 1e-12);
        }
        let a = with_spectrum(&mut r, &[1.0, 2.0], &[(0.0, 1.0), (-1.0, 0.5)]);
        check_real_schur(a.as_ref(), &real_schur_qz(a.as_ref()).unwrap(), 1e-12);
        let a = jordan(&mut r, 5, 0.3);
        check_real_schur(a.as_ref(), &real_schur_qz(a.as_ref()).unwrap(), 1e-12);
        assert!(matches!(
            real_schur_qz(Mat::<f64>::zeros(1, 2).as_ref()),
            Err(LinalgError::NotSquare { .. })
        ));
    }

    /// Timing and accuracy of Francis QR ([`real_schur`]) against QZ on `(A, I)`. Run with
    /// `cargo test -p linalg --release timing_francis_vs_qz -- --ignored --nocapture`.
    /// Only in release: with overflow checks on (the test profile), faer 0.24.4's QZ
    /// aggressive early deflation panics with "attempt to subtract with overflow"
    /// (`gevd/qz_real/mod.rs:2287`, `ihi - kwbot`) for n = 100; in release the wrapped value
    /// is what makes QZ stall for n ≈ 75–100.
    #[test]
    #[ignore = "timing measurement"]
    // A measurement to be read by a person: printing is its purpose.
    #[allow(clippy::print_stderr)]
    fn timing_francis_vs_qz() {
        use std::fmt::Write;
        use std::time::Instant;
        let mut report = String::new();
        let mut r = rng(22);
        for n in [50usize, 100, 200] {
            let a = random_mat(&mut r, n, n);
            let reps = if n <= 100 { 5 } else { 2 };
            let t0 = Instant::now();
            let mut s1 = None;
            for _ in 0..reps {
                s1 = Some(real_schur(a.as_ref()).unwrap());
            }
            let d1 = t0.elapsed().as_secs_f64() / reps as f64;
            let t0 = Instant::now();
            let mut s2 = None;
            for _ in 0..reps {
                s2 = Some(real_schur_qz(a.as_ref()).unwrap());
            }
            let d2 = t0.elapsed().as_secs_f64() / reps as f64;
            let (s1, s2) = (s1.unwrap(), s2.unwrap());
            let e1 = s1.backward_error(a.as_ref()).unwrap();
            let e2 = s2.backward_error(a.as_ref()).unwrap();
            let o1 = s1.orthogonality_error();
            let o2 = s2.orthogonality_error();
            writeln!(
                report,
                "n={n}: francis {:.2} ms (bwd {e1:.1e}, orth {o1:.1e}); qz {:.2} ms (bwd {e2:.1e}, orth {o2:.1e})",
                d1 * 1e3,
                d2 * 1e3
            )
            .unwrap();
        }
        eprintln!("{report}");
    }
}
