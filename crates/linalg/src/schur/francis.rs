//! Francis double-shift implicit QR iteration: upper Hessenberg `H` to real Schur form,
//! $$H = Q T Q^\top,$$
//! with `T` quasi-upper-triangular (1×1 and standardised 2×2 diagonal blocks).
//!
//! Method: J. G. F. Francis, "The QR transformation, part II", *Comput. J.* 4 (1962); as
//! in Golub & Van Loan, *Matrix Computations*, 4th ed., Algorithms 7.5.1–7.5.2: each sweep
//! introduces a 3×3 bulge built from the first column of `(H − σ₁I)(H − σ₂I)` (σ₁, σ₂ the
//! eigenvalues of the trailing 2×2 of the active block) and chases it down with 3×3
//! Householder reflectors. Implementation details follow LAPACK `dlahqr`:
//! * deflation by the conservative criterion of Ahues & Tisseur (LAPACK Working Note 122,
//!   1997), with an absolute underflow floor;
//! * the sweep starts below two consecutive small subdiagonal entries when possible;
//! * exceptional (ad hoc) shifts after 10 and 20 sweeps without deflation;
//! * converged 2×2 blocks are put in standard form ([`super::standardize`]).
//!
//! Aggressive early deflation (Braman, Byers & Mathias 2002) is not implemented: this is the
//! small-bulge, unblocked kernel, O(10 n³) flops with the Schur vectors.

use super::standardize::standardize_2x2;
use crate::LinalgError;
use crate::tol;
use faer::Mat;

/// Sweeps allowed per deflated block are `MAX_SWEEPS_FACTOR · max(10, n)` (LAPACK `dlahqr`'s
/// `ITMAX = 30·max(10, NH)`); typically two to four sweeps per eigenvalue are needed.
const MAX_SWEEPS_FACTOR: usize = 30;

/// After this many sweeps without deflation an exceptional shift is used (LAPACK `KEXSH`).
const EXCEPTIONAL_INTERVAL: usize = 10;

/// Exceptional shift: the shift block is `[[w + DAT1·s, DAT2·s], [s, w + DAT1·s]]` with `s` the
/// size of the last two subdiagonal entries (LAPACK `dlahqr`'s `DAT1 = 3/4`).
const EXCEPTIONAL_DAT1: f64 = 0.75;

/// See [`EXCEPTIONAL_DAT1`] (LAPACK `dlahqr`'s `DAT2 = −0.4375`).
const EXCEPTIONAL_DAT2: f64 = -0.4375;

/// Name used in [`LinalgError::NoConvergence`].
const WHAT: &str = "real Schur form (Francis double-shift QR)";

/// Reduces the upper Hessenberg `h` to real Schur form in place and accumulates the
/// transformations into `z` (`z ← z·Q`). Returns the total number of QR sweeps.
pub(crate) fn francis_qr(h: &mut Mat<f64>, z: &mut Mat<f64>) -> Result<usize, LinalgError> {
    let n = h.nrows();
    let ulp = tol::SCHUR_DEFLATION;
    let smlnum = tol::schur_underflow_floor(n);
    let itmax = MAX_SWEEPS_FACTOR * n.max(10);
    let mut total = 0usize;
    // The active part is rows/columns 0..end; everything from `end` on is in Schur form.
    let mut end = n;
    while end > 0 {
        let ihi = end - 1;
        let mut its = 0usize;
        let l = loop {
            let l = deflate(h, ihi, ulp, smlnum);
            if ihi - l <= 1 {
                break l;
            }
            if its >= itmax {
                return Err(LinalgError::NoConvergence { what: WHAT, iterations: total });
            }
            its += 1;
            total += 1;
            let shifts = shifts(h, l, ihi, its);
            let (m, v) = sweep_start(h, l, ihi, shifts, ulp);
            sweep(h, z, l, m, ihi, v);
        };
        if l + 1 == ihi {
            standardize_block(h, z, l);
        }
        end = l;
    }
    Ok(total)
}

/// Looks for a negligible subdiagonal entry `h(k, k−1)`, `k ≤ ihi`, from the bottom up; sets
/// it to zero and returns `k` (or 0 if the block `0..=ihi` is unreduced).
fn deflate(h: &mut Mat<f64>, ihi: usize, ulp: f64, smlnum: f64) -> usize {
    let mut k = ihi;
    while k > 0 {
        let sub = h[(k, k - 1)].abs();
        if sub <= smlnum {
            break;
        }
        let mut tst = h[(k - 1, k - 1)].abs() + h[(k, k)].abs();
        if tst == 0.0 {
            if k >= 2 {
                tst += h[(k - 1, k - 2)].abs();
            }
            if k < ihi {
                tst += h[(k + 1, k)].abs();
            }
        }
        if sub <= ulp * tst {
            // Ahues–Tisseur: compare the subdiagonal with the local eigenvalue separation.
            let sup = h[(k - 1, k)].abs();
            let ab = sub.max(sup);
            let ba = sub.min(sup);
            let dkk = h[(k, k)].abs();
            let diff = (h[(k - 1, k - 1)] - h[(k, k)]).abs();
            let aa = dkk.max(diff);
            let bb = dkk.min(diff);
            let s = aa + ab;
            if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                break;
            }
        }
        k -= 1;
    }
    if k > 0 {
        h[(k, k - 1)] = 0.0;
    }
    k
}

/// The two shifts as `(re₁, im₁, re₂, im₂)`: the eigenvalues of the trailing 2×2 of the
/// active block (two equal real shifts if they are real), or exceptional shifts.
fn shifts(h: &Mat<f64>, l: usize, ihi: usize, its: usize) -> (f64, f64, f64, f64) {
    let (h11, h12, h21, h22) = if its % (2 * EXCEPTIONAL_INTERVAL) == EXCEPTIONAL_INTERVAL {
        // Exceptional shift built from the top of the active block.
        let s = h[(l + 1, l)].abs() + h[(l + 2, l + 1)].abs();
        let w = EXCEPTIONAL_DAT1 * s + h[(l, l)];
        (w, EXCEPTIONAL_DAT2 * s, s, w)
    } else if its.is_multiple_of(2 * EXCEPTIONAL_INTERVAL) {
        // Exceptional shift built from the bottom of the active block.
        let s = h[(ihi, ihi - 1)].abs() + h[(ihi - 1, ihi - 2)].abs();
        let w = EXCEPTIONAL_DAT1 * s + h[(ihi, ihi)];
        (w, EXCEPTIONAL_DAT2 * s, s, w)
    } else {
        (h[(ihi - 1, ihi - 1)], h[(ihi - 1, ihi)], h[(ihi, ihi - 1)], h[(ihi, ihi)])
    };
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = 0.5 * (h11 + h22);
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        // Complex conjugate (or double real) shifts tr ± i·rtdisc.
        (tr * s, rtdisc * s, tr * s, -rtdisc * s)
    } else {
        // Real shifts: use the one closer to h22 twice (Wilkinson-like).
        let r1 = tr + rtdisc;
        let r2 = tr - rtdisc;
        let r = if (r1 - h22).abs() <= (r2 - h22).abs() { r1 } else { r2 };
        (r * s, 0.0, r * s, 0.0)
    }
}

/// Finds the row `m ≥ l` where the sweep starts (two consecutive small subdiagonals) and the
/// first column `v` of `(H − σ₁I)(H − σ₂I)` restricted to rows `m..m+3`, scaled.
fn sweep_start(
    h: &Mat<f64>,
    l: usize,
    ihi: usize,
    (rt1r, rt1i, rt2r, rt2i): (f64, f64, f64, f64),
    ulp: f64,
) -> (usize, [f64; 3]) {
    let mut m = ihi - 2;
    loop {
        let h21 = h[(m + 1, m)];
        let s = (h[(m, m)] - rt2r).abs() + rt2i.abs() + h21.abs();
        let h21s = h21 / s;
        let mut v = [
            h21s * h[(m, m + 1)] + (h[(m, m)] - rt1r) * ((h[(m, m)] - rt2r) / s)
                - rt1i * (rt2i / s),
            h21s * (h[(m, m)] + h[(m + 1, m + 1)] - rt1r - rt2r),
            h21s * h[(m + 2, m + 1)],
        ];
        let s = v[0].abs() + v[1].abs() + v[2].abs();
        for x in &mut v {
            *x /= s;
        }
        if m == l {
            return (m, v);
        }
        let h00 = h[(m, m - 1)].abs() * (v[1].abs() + v[2].abs());
        let h01 =
            v[0].abs() * (h[(m - 1, m - 1)].abs() + h[(m, m)].abs() + h[(m + 1, m + 1)].abs());
        if h00 <= ulp * h01 {
            return (m, v);
        }
        m -= 1;
    }
}

/// Householder reflector `P = I − τ·u·uᵀ`, `u = (1, x₁, …)`, with `P·x = β·e₁`. Overwrites
/// `x` with `(β, u₁, …)` and returns `τ`.
pub(crate) fn householder(x: &mut [f64]) -> f64 {
    let alpha = x[0];
    let xnorm = x[1..].iter().fold(0.0f64, |acc, &v| acc.hypot(v));
    if xnorm == 0.0 {
        return 0.0;
    }
    let beta = -alpha.hypot(xnorm).copysign(alpha);
    let tau = (beta - alpha) / beta;
    let scal = 1.0 / (alpha - beta);
    for v in &mut x[1..] {
        *v *= scal;
    }
    x[0] = beta;
    tau
}

/// One double-shift sweep chasing the bulge from row `m` to `ihi`, applied to the full `h`
/// (rows `0..n`, columns `0..n`) and to `z`.
fn sweep(h: &mut Mat<f64>, z: &mut Mat<f64>, l: usize, m: usize, ihi: usize, v0: [f64; 3]) {
    let n = h.nrows();
    for k in m..ihi {
        let nr = 3.min(ihi - k + 1);
        let mut v = [0.0; 3];
        if k > m {
            for r in 0..nr {
                v[r] = h[(k + r, k - 1)];
            }
        } else {
            v = v0;
        }
        let tau = householder(&mut v[..nr]);
        if k > m {
            h[(k, k - 1)] = v[0];
            h[(k + 1, k - 1)] = 0.0;
            if nr == 3 {
                h[(k + 2, k - 1)] = 0.0;
            }
        } else if m > l {
            // The reflector maps h(m, m−1)·e₁ to h(m, m−1)·(1 − τ, −τu₁, −τu₂); the last two
            // are negligible by the choice of m.
            h[(k, k - 1)] *= 1.0 - tau;
        }
        if tau == 0.0 {
            continue;
        }
        let (v1, v2) = (v[1], if nr == 3 { v[2] } else { 0.0 });
        // Left: rows k..k+nr, columns k..n.
        for j in k..n {
            let mut sum = h[(k, j)] + v1 * h[(k + 1, j)];
            if nr == 3 {
                sum += v2 * h[(k + 2, j)];
            }
            let s = sum * tau;
            h[(k, j)] -= s;
            h[(k + 1, j)] -= s * v1;
            if nr == 3 {
                h[(k + 2, j)] -= s * v2;
            }
        }
        // Right: columns k..k+nr, rows 0..=min(k+3, ihi).
        let rows = (k + 3).min(ihi) + 1;
        apply_right(h, rows, k, nr, tau, v1, v2);
        apply_right(z, n, k, nr, tau, v1, v2);
    }
}

/// `x[0..rows, k..k+nr] ← x[0..rows, k..k+nr]·P` for the reflector `(τ, 1, v₁, v₂)`.
fn apply_right(x: &mut Mat<f64>, rows: usize, k: usize, nr: usize, tau: f64, v1: f64, v2: f64) {
    for i in 0..rows {
        let mut sum = x[(i, k)] + v1 * x[(i, k + 1)];
        if nr == 3 {
            sum += v2 * x[(i, k + 2)];
        }
        let s = sum * tau;
        x[(i, k)] -= s;
        x[(i, k + 1)] -= s * v1;
        if nr == 3 {
            x[(i, k + 2)] -= s * v2;
        }
    }
}

/// Puts the 2×2 diagonal block at `l` of the quasi-triangular `t` into standard form and
/// applies the rotation to the rest of `t` and to `z`.
pub(crate) fn standardize_block(t: &mut Mat<f64>, z: &mut Mat<f64>, l: usize) {
    let n = t.nrows();
    let s = standardize_2x2(t[(l, l)], t[(l, l + 1)], t[(l + 1, l)], t[(l + 1, l + 1)]);
    t[(l, l)] = s.block[0][0];
    t[(l, l + 1)] = s.block[0][1];
    t[(l + 1, l)] = s.block[1][0];
    t[(l + 1, l + 1)] = s.block[1][1];
    let (cs, sn) = (s.cs, s.sn);
    if sn == 0.0 && cs == 1.0 {
        return;
    }
    for j in l + 2..n {
        let (x, y) = (t[(l, j)], t[(l + 1, j)]);
        t[(l, j)] = cs * x + sn * y;
        t[(l + 1, j)] = cs * y - sn * x;
    }
    rotate_cols(t, l, l, cs, sn);
    rotate_cols(z, n, l, cs, sn);
}

/// `x[0..rows, (k, k+1)] ← x[0..rows, (k, k+1)]·[[cs, −sn], [sn, cs]]`.
pub(crate) fn rotate_cols(x: &mut Mat<f64>, rows: usize, k: usize, cs: f64, sn: f64) {
    for i in 0..rows {
        let (a, b) = (x[(i, k)], x[(i, k + 1)]);
        x[(i, k)] = cs * a + sn * b;
        x[(i, k + 1)] = cs * b - sn * a;
    }
}
