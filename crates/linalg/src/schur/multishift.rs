//! Small-bulge multishift QR iteration with aggressive early deflation: upper Hessenberg `H`
//! to real Schur form,
//! $$H = Q T Q^\top,$$
//! for the large matrices where the double-shift kernel ([`super::francis`]) is slow.
//!
//! Method: K. Braman, R. Byers and R. Mathias, "The multishift QR algorithm. Part I:
//! maintaining well-focused shifts and level 3 performance" and "Part II: aggressive early
//! deflation", *SIAM J. Matrix Anal. Appl.* 23(4):929–947 and 948–973, 2002 (the structure
//! of LAPACK `dlaqr0`/`dlaqr5`; the deflation step is in [`super::aed`]). Each iteration
//!
//! 1. runs aggressive early deflation on a trailing window of the active block, which
//!    deflates converged eigenvalues long before a subdiagonal entry becomes small and
//!    returns the window's undeflated eigenvalues;
//! 2. unless enough was deflated, uses those eigenvalues as `2·nb` shifts of one sweep that
//!    chases a chain of `nb` tightly packed 3×3 bulges (three rows apart) down the active
//!    block. The chain is chased slab by slab: within a diagonal window of order
//!    `≈ 6·nb`, the reflectors are applied to the window only and accumulated into an
//!    orthogonal `U`; the rest of `H` (the rows above and the columns right of the window)
//!    and the Schur vectors are then updated by three matrix–matrix products with `U`
//!    (faer's `matmul`), which is where the level-3 speed comes from.
//!
//! Interleaving the bulges (the lowest one first within each step) performs exactly the
//! operations of chasing them one after the other, so the sweep is a sequence of
//! Francis double-shift steps; every transformation is an orthogonal similarity, so the
//! result is backward stable whatever the shifts. Active blocks smaller than
//! [`MULTISHIFT_MIN`] are finished by the double-shift kernel (LAPACK's `NMIN = 75`; the
//! crossover was measured with `examples/schur_timing.rs`) on a copy of the block, whose
//! orthogonal transformation then updates the rest of `H` and `Z` by matrix–matrix
//! products (LAPACK `dlaqr0` finishes a small block the same way, through an AED window
//! spanning it). Not done (LAPACK does them):
//! vigilant deflation inside the sweep and the bulge-collapse check; AED and the
//! exceptional shifts cover convergence, and a block that still does not converge is
//! handed to the double-shift kernel.

use super::aed::aggressive_early_deflation;
use super::francis::{apply_left, apply_right_slices, francis_qr_window, householder};
use crate::LinalgError;
use crate::tol;
use faer::linalg::matmul::matmul;
use faer::{Accum, Mat, MatMut, Par};

/// Active blocks of order below this are finished by the double-shift kernel (LAPACK
/// `iparmq`'s `NMIN = 75`; below it the multishift overhead does not pay off).
pub(crate) const MULTISHIFT_MIN: usize = 75;

/// A QR sweep is skipped when aggressive early deflation deflated more than this percentage
/// of its window (LAPACK `iparmq`'s `NIBBLE = 14`): another deflation step is then cheaper.
const NIBBLE_PERCENT: usize = 14;

/// Exceptional shifts are used after this many iterations without deflation (LAPACK
/// `dlaqr0`'s `KEXSH = 6`).
const EXCEPTIONAL_INTERVAL: usize = 6;

/// Exceptional shift pair: eigenvalues of `[[w, WILK2·s], [s, w]]`, `w = WILK1·s + h(i,i)`,
/// with `s = |h(i,i−1)| + |h(i−1,i−2)|` (LAPACK `dlaqr0`'s `WILK1 = 3/4`).
const EXCEPTIONAL_WILK1: f64 = 0.75;

/// See [`EXCEPTIONAL_WILK1`] (LAPACK `dlaqr0`'s `WILK2 = −0.4375`).
const EXCEPTIONAL_WILK2: f64 = -0.4375;

/// Iterations allowed for the whole matrix are `MAX_ITER_FACTOR · max(10, n)` (LAPACK
/// `dlaqr0`'s `ITMAX = 30·max(10, NH)`); past it the remaining block goes to the
/// double-shift kernel, which has its own limit.
const MAX_ITER_FACTOR: usize = 30;

/// Name used in [`LinalgError::NoConvergence`].
const WHAT: &str = "real Schur form (multishift QR)";

/// A shift pair `(re₁, im₁, re₂, im₂)`: a complex-conjugate pair or two real shifts.
pub(crate) type ShiftPair = (f64, f64, f64, f64);

/// Number of shifts per sweep for an active block of order `nh` (LAPACK `iparmq`, ISPEC =
/// 15: 10 up to 150, `nh / log₂ nh` up to 590, then 64, 128, …), even.
pub(crate) fn shift_count(nh: usize) -> usize {
    let ns = if nh < 30 {
        2
    } else if nh < 60 {
        4
    } else if nh < 150 {
        10
    } else if nh < 590 {
        let lg = (nh as f64).log2().round().max(1.0) as usize;
        (nh / lg).max(10)
    } else if nh < 3000 {
        64
    } else if nh < 6000 {
        128
    } else {
        256
    };
    (ns.min(nh.saturating_sub(1)) & !1).max(2)
}

/// Order of the aggressive-early-deflation window for an active block of order `nh`
/// (LAPACK `iparmq`, ISPEC = 13: the shift count up to 500, 3/2 of it beyond).
fn window_size(nh: usize) -> usize {
    let ns = shift_count(nh);
    let nw = if nh <= 500 { ns } else { 3 * ns / 2 };
    nw.min(nh.saturating_sub(1)).max(2)
}

/// Reduces the upper Hessenberg `h` to real Schur form in place and accumulates the
/// transformations into `z` (`z ← z·Q`). Returns the number of iterations (AED steps plus
/// double-shift sweeps of the small blocks).
///
/// Active blocks of order below `nmin` (at least 4) go to the double-shift kernel.
pub(crate) fn multishift_qr(
    h: &mut Mat<f64>,
    z: &mut Mat<f64>,
    nmin: usize,
) -> Result<usize, LinalgError> {
    let n = h.nrows();
    let nmin = nmin.max(4);
    if n < nmin {
        return super::francis::francis_qr(h, z);
    }
    let ulp = tol::SCHUR_DEFLATION;
    let smlnum = tol::schur_underflow_floor(n);
    let itmax = MAX_ITER_FACTOR * n.max(10);
    let mut total = 0usize;
    // Rows/columns ≥ `end` are in Schur form.
    let mut end = n;
    let mut since_deflation = 0usize;
    let mut its = 0usize;
    let shifts_per_sweep = shift_count(n);
    let window = window_size(n);
    while end > 0 {
        let kbot = end - 1;
        let ktop = split_point(h, kbot, ulp, smlnum);
        let nh = kbot + 1 - ktop;
        if nh < nmin && its < itmax {
            // A small active block is finished on a copy (LAPACK `dlaqr0` does the same
            // through an AED window spanning the whole block): its Schur vectors then update
            // the rows above, the columns right and `Z` by three matrix–matrix products,
            // instead of every 3×3 reflector sweeping `n` columns and `Z`'s rows.
            total += finish_block(h, z, ktop, end).map_err(|e| match e {
                LinalgError::NoConvergence { iterations, .. } => {
                    LinalgError::NoConvergence { what: WHAT, iterations: total + iterations }
                }
                other => other,
            })?;
            end = ktop;
            continue;
        }
        if its >= itmax {
            total += francis_qr_window(h, z, ktop, end).map_err(|e| match e {
                LinalgError::NoConvergence { iterations, .. } => {
                    LinalgError::NoConvergence { what: WHAT, iterations: total + iterations }
                }
                other => other,
            })?;
            end = ktop;
            continue;
        }
        its += 1;
        total += 1;
        // Shift count and window are chosen for the whole matrix and only capped by the
        // active block (as LAPACK `dlaqr0` does): re-choosing them for every shrinking block
        // would chase the last few hundred eigenvalues with very few shifts.
        let nw = window.min(nh - 1);
        let aed = aggressive_early_deflation(h, z, ktop, kbot, nw)?;
        let deflated = aed.deflated;
        if deflated > 0 {
            since_deflation = 0;
        } else {
            since_deflation += 1;
        }
        end -= deflated;
        let kbot = end - 1;
        if end <= ktop + 1 {
            continue;
        }
        let nh = kbot + 1 - ktop;
        let sweep_wanted =
            deflated == 0 || (100 * deflated <= NIBBLE_PERCENT * nw && nh > nmin.min(nw));
        if !sweep_wanted || nh < 4 {
            continue;
        }
        let ns = (shifts_per_sweep.min(nh - 2) & !1).max(2);
        let pairs = if since_deflation > 0 && since_deflation.is_multiple_of(EXCEPTIONAL_INTERVAL) {
            exceptional_shifts(h, ktop, kbot, ns)
        } else {
            let mut p = pair_shifts(&aed.shifts, ns);
            if p.len() < ns / 2 {
                // Too few undeflated eigenvalues in the window: take the eigenvalues of the
                // trailing ns×ns block instead.
                p = pair_shifts(&trailing_eigenvalues(h, kbot, ns)?, ns);
            }
            p
        };
        if pairs.is_empty() {
            continue;
        }
        multishift_sweep(h, z, ktop, kbot, &pairs);
    }
    // Every 2×2 block comes out of the double-shift kernel or a block swap in standard
    // form; this pass only guarantees it.
    let mut j = 0;
    while j + 1 < n {
        if h[(j + 1, j)] != 0.0 {
            let (a, b, c, d) = (h[(j, j)], h[(j, j + 1)], h[(j + 1, j)], h[(j + 1, j + 1)]);
            if a != d || b * c >= 0.0 {
                super::francis::standardize_block(h, z, j);
            }
            j += 2;
        } else {
            j += 1;
        }
    }
    Ok(total)
}

/// Reduces the decoupled diagonal block `ktop..end` of `h` to Schur form on a copy by the
/// double-shift kernel, then applies its orthogonal `V` to the rest of `h` and to `z` by
/// matrix–matrix products ([`apply_window_transform`]). Returns the number of QR sweeps.
fn finish_block(
    h: &mut Mat<f64>,
    z: &mut Mat<f64>,
    ktop: usize,
    end: usize,
) -> Result<usize, LinalgError> {
    let len = end - ktop;
    let mut t =
        Mat::from_fn(len, len, |i, j| if i > j + 1 { 0.0 } else { h[(ktop + i, ktop + j)] });
    let mut v = Mat::<f64>::identity(len, len);
    let sweeps = super::francis::francis_qr(&mut t, &mut v)?;
    for j in 0..len {
        for i in 0..len {
            h[(ktop + i, ktop + j)] = t[(i, j)];
        }
    }
    apply_window_transform(h, z, ktop, end, v.as_ref());
    Ok(sweeps)
}

/// Top row of the unreduced block ending at `kbot`: sets negligible subdiagonal entries
/// (the conventional test `|h(k,k−1)| ≤ ε(|h(k−1,k−1)| + |h(k,k)|)` or below the underflow
/// floor) to zero and returns the row below the lowest zero one.
fn split_point(h: &mut Mat<f64>, kbot: usize, ulp: f64, smlnum: f64) -> usize {
    let mut k = kbot;
    while k > 0 {
        let sub = h[(k, k - 1)].abs();
        if sub == 0.0 {
            break;
        }
        let tst = h[(k - 1, k - 1)].abs() + h[(k, k)].abs();
        if sub <= smlnum || sub <= ulp * tst {
            h[(k, k - 1)] = 0.0;
            break;
        }
        k -= 1;
    }
    k
}

/// Groups eigenvalues (complex ones as adjacent conjugates, positive imaginary part first,
/// as [`super::RealSchur::eigenvalues`] lists them) into at most `ns/2` shift pairs, taken
/// from the end of the list (the eigenvalues nearest the bottom of the window). Real
/// eigenvalues are paired with each other; an odd one left over is dropped.
fn pair_shifts(eigs: &[(f64, f64)], ns: usize) -> Vec<ShiftPair> {
    let want = ns / 2;
    let mut pairs = Vec::with_capacity(want);
    let mut pending_real: Option<f64> = None;
    let mut i = eigs.len();
    while i > 0 && pairs.len() < want {
        let (re, im) = eigs[i - 1];
        if im != 0.0 && i >= 2 && eigs[i - 2].1 == -im {
            pairs.push((eigs[i - 2].0, eigs[i - 2].1, re, im));
            i -= 2;
        } else {
            if im == 0.0 {
                match pending_real.take() {
                    Some(r) => pairs.push((r, 0.0, re, 0.0)),
                    None => pending_real = Some(re),
                }
            }
            i -= 1;
        }
    }
    pairs
}

/// Eigenvalues of the trailing `ns×ns` diagonal block of `h` ending at `kbot`, as
/// `(re, im)` in diagonal order (computed on a copy by the double-shift kernel).
fn trailing_eigenvalues(
    h: &Mat<f64>,
    kbot: usize,
    ns: usize,
) -> Result<Vec<(f64, f64)>, LinalgError> {
    let k0 = kbot + 1 - ns;
    let mut t = Mat::from_fn(ns, ns, |i, j| if i > j + 1 { 0.0 } else { h[(k0 + i, k0 + j)] });
    let mut v = Mat::<f64>::identity(ns, ns);
    super::francis::francis_qr(&mut t, &mut v)?;
    Ok(quasi_triangular_eigenvalues(&t, ns))
}

/// The eigenvalues `(re, im)` of the leading `m×m` part of the standardised
/// quasi-triangular `t`, in diagonal order (positive imaginary part first in a pair).
pub(crate) fn quasi_triangular_eigenvalues(t: &Mat<f64>, m: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(m);
    let mut j = 0;
    while j < m {
        if j + 1 < m && t[(j + 1, j)] != 0.0 {
            for l in super::block_eigenvalues(t, j, 2) {
                out.push((l.re, l.im));
            }
            j += 2;
        } else {
            out.push((t[(j, j)], 0.0));
            j += 1;
        }
    }
    out
}

/// `ns/2` exceptional shift pairs built from the trailing subdiagonal entries (LAPACK
/// `dlaqr0`), which break the cycles that ordinary shifts can fall into.
fn exceptional_shifts(h: &Mat<f64>, ktop: usize, kbot: usize, ns: usize) -> Vec<ShiftPair> {
    let mut pairs = Vec::with_capacity(ns / 2);
    let mut i = kbot;
    while pairs.len() < ns / 2 && i >= ktop + 2 {
        let s = h[(i, i - 1)].abs() + h[(i - 1, i - 2)].abs();
        let w = EXCEPTIONAL_WILK1 * s + h[(i, i)];
        // Eigenvalues of [[w, WILK2·s], [s, w]]: w ± √(WILK2·s²) (complex, WILK2 < 0).
        let im = (-EXCEPTIONAL_WILK2).sqrt() * s;
        pairs.push((w, im, w, -im));
        i -= 2;
    }
    pairs
}

/// First column of `(H − σ₁I)(H − σ₂I)` at row `k` (three entries), scaled to unit 1-norm
/// (as LAPACK `dlaqr1`, which avoids overflow).
fn first_column(h: &Mat<f64>, k: usize, (r1, i1, r2, i2): ShiftPair) -> [f64; 3] {
    let h21 = h[(k + 1, k)];
    let s = (h[(k, k)] - r2).abs() + i2.abs() + h21.abs();
    if s == 0.0 {
        return [0.0; 3];
    }
    let h21s = h21 / s;
    let mut v = [
        h21s * h[(k, k + 1)] + (h[(k, k)] - r1) * ((h[(k, k)] - r2) / s) - i1 * (i2 / s),
        h21s * (h[(k, k)] + h[(k + 1, k + 1)] - r1 - r2),
        h21s * h[(k + 2, k + 1)],
    ];
    let s = v[0].abs() + v[1].abs() + v[2].abs();
    if s > 0.0 {
        for x in &mut v {
            *x /= s;
        }
    }
    v
}

/// `x ← x·P` for the `rows×nr` block `x` (`nr ∈ {2, 3}`) and the reflector `(τ, 1, v₁, v₂)`.
fn reflect_right(mut x: MatMut<'_, f64>, tau: f64, v1: f64, v2: f64) {
    if x.nrows() == 0 {
        return;
    }
    if apply_right_slices(x.as_mut(), tau, v1, v2) {
        return;
    }
    // Columns of an owned `Mat` are contiguous, so this indexed path is not taken.
    let nr = x.ncols();
    for i in 0..x.nrows() {
        let mut s = x[(i, 0)] + v1 * x[(i, 1)];
        if nr == 3 {
            s += v2 * x[(i, 2)];
        }
        s *= tau;
        x[(i, 0)] -= s;
        x[(i, 1)] -= s * v1;
        if nr == 3 {
            x[(i, 2)] -= s * v2;
        }
    }
}

/// One multishift sweep on the active block `ktop..=kbot` of `h` (unreduced, order ≥ 4):
/// the chain of `pairs.len()` bulges is introduced at `ktop` and chased off the bottom, slab
/// by slab (see the module documentation). Transformations are applied to all of `h` and
/// accumulated into `z`.
pub(crate) fn multishift_sweep(
    h: &mut Mat<f64>,
    z: &mut Mat<f64>,
    ktop: usize,
    kbot: usize,
    pairs: &[ShiftPair],
) {
    let n = h.nrows();
    let nb = pairs.len();
    if nb == 0 || kbot < ktop + 3 {
        return;
    }
    // Bulge j makes its step k = ktop + s at super-step t = s + 3j, s = 0..=kbot−1−ktop.
    let last_step = kbot - 1 - ktop;
    let total_steps = last_step + 3 * (nb - 1) + 1;
    let slab = (3 * nb).max(12);
    let mut t0 = 0;
    while t0 < total_steps {
        let t1 = (t0 + slab).min(total_steps);
        // Rows touched by this slab: k from kmin to kmax.
        let kmin = ktop + t0.saturating_sub(3 * (nb - 1));
        let kmax = ktop + (t1 - 1).min(last_step);
        let w0 = if kmin == ktop { ktop } else { kmin - 1 };
        let w1 = (kmax + 4).min(kbot + 1);
        let len = w1 - w0;
        let mut u = Mat::<f64>::identity(len, len);
        for t in t0..t1 {
            for (j, &pair) in pairs.iter().enumerate() {
                let Some(s) = t.checked_sub(3 * j) else { break };
                if s > last_step {
                    continue;
                }
                let k = ktop + s;
                let nr = 3.min(kbot - k + 1);
                let mut v = if s == 0 {
                    first_column(h, ktop, pair)
                } else {
                    let mut v = [0.0; 3];
                    for r in 0..nr {
                        v[r] = h[(k + r, k - 1)];
                    }
                    v
                };
                let tau = householder(&mut v[..nr]);
                if s > 0 {
                    h[(k, k - 1)] = v[0];
                    for r in 1..nr {
                        h[(k + r, k - 1)] = 0.0;
                    }
                }
                if tau == 0.0 {
                    continue;
                }
                let (v1, v2) = (v[1], if nr == 3 { v[2] } else { 0.0 });
                apply_left(h.as_mut().submatrix_mut(k, k, nr, w1 - k), tau, v1, v2);
                let rows_end = (k + 3).min(kbot) + 1;
                reflect_right(h.as_mut().submatrix_mut(w0, k, rows_end - w0, nr), tau, v1, v2);
                reflect_right(u.as_mut().submatrix_mut(0, k - w0, len, nr), tau, v1, v2);
            }
        }
        apply_window_transform(h, z, w0, w1, u.as_ref());
        t0 = t1;
    }
    debug_assert_eq!(h.nrows(), n);
}

/// The off-window part of a window similarity `U` on rows/columns `w0..w1`:
/// `H[w0..w1, w1..] ← Uᵀ·H[w0..w1, w1..]`, `H[..w0, w0..w1] ← H[..w0, w0..w1]·U` and
/// `Z[:, w0..w1] ← Z[:, w0..w1]·U`, as matrix–matrix products.
pub(crate) fn apply_window_transform(
    h: &mut Mat<f64>,
    z: &mut Mat<f64>,
    w0: usize,
    w1: usize,
    u: faer::MatRef<'_, f64>,
) {
    let n = h.nrows();
    let len = w1 - w0;
    if w1 < n {
        let right = h.as_ref().submatrix(w0, w1, len, n - w1).to_owned();
        matmul(
            h.as_mut().submatrix_mut(w0, w1, len, n - w1),
            Accum::Replace,
            u.transpose(),
            right.as_ref(),
            1.0,
            Par::Seq,
        );
    }
    if w0 > 0 {
        let above = h.as_ref().submatrix(0, w0, w0, len).to_owned();
        matmul(
            h.as_mut().submatrix_mut(0, w0, w0, len),
            Accum::Replace,
            above.as_ref(),
            u,
            1.0,
            Par::Seq,
        );
    }
    let zr = z.nrows();
    let zcols = z.as_ref().submatrix(0, w0, zr, len).to_owned();
    matmul(
        z.as_mut().submatrix_mut(0, w0, zr, len),
        Accum::Replace,
        zcols.as_ref(),
        u,
        1.0,
        Par::Seq,
    );
}

#[cfg(test)]
mod tests {
    use super::super::RealSchur;
    use super::super::hessenberg::hessenberg_with_q;
    use super::super::tests_support::check_real_schur;
    use super::*;
    use faer::c64;
    use proptest::prelude::*;
    use testkit::strategies::{
        jordan, random_mat, random_orthogonal, random_stable, rng, with_spectrum,
    };

    /// Schur form by the multishift driver, from the Hessenberg reduction.
    fn ms_schur(a: &Mat<f64>) -> RealSchur {
        let (mut t, mut z) = hessenberg_with_q(a.as_ref());
        multishift_qr(&mut t, &mut z, MULTISHIFT_MIN).unwrap();
        RealSchur { t, z }
    }

    fn francis_schur(a: &Mat<f64>) -> RealSchur {
        let (mut t, mut z) = hessenberg_with_q(a.as_ref());
        super::super::francis::francis_qr(&mut t, &mut z).unwrap();
        RealSchur { t, z }
    }

    /// Spectra as multisets within `tol` (greedy matching).
    #[track_caller]
    fn assert_same_spectrum(a: &[c64], b: &[c64], tol: f64) {
        assert_eq!(a.len(), b.len());
        let mut used = vec![false; b.len()];
        for x in a {
            let best = b
                .iter()
                .enumerate()
                .filter(|(k, _)| !used[*k])
                .map(|(k, y)| (k, (x - y).norm()))
                .min_by(|p, q| p.1.total_cmp(&q.1));
            let (k, d) = best.unwrap();
            assert!(d <= tol, "eigenvalue {x} unmatched (closest distance {d:e})");
            used[k] = true;
        }
    }

    fn hamiltonian(seed: u64, half: usize) -> Mat<f64> {
        let mut r = rng(seed);
        let a = random_mat(&mut r, half, half) * (1.0 / half as f64).sqrt();
        let b = random_mat(&mut r, half, half / 10 + 1);
        let c = random_mat(&mut r, half / 10 + 1, half);
        let g = &b * b.transpose();
        let q = c.transpose() * &c + Mat::<f64>::identity(half, half) * 1e-2;
        Mat::from_fn(2 * half, 2 * half, |i, j| match (i < half, j < half) {
            (true, true) => a[(i, j)],
            (true, false) => -g[(i, j - half)],
            (false, true) => -q[(i - half, j)],
            (false, false) => -a[(j - half, i - half)],
        })
    }

    /// Checks the multishift Schur form of `a` (backward error, orthogonality, structure)
    /// and that its eigenvalues match the double-shift kernel's within `eig_tol·‖A‖`.
    #[track_caller]
    fn check_against_francis(a: &Mat<f64>, eig_tol: f64) {
        let s = ms_schur(a);
        check_real_schur(a.as_ref(), &s, 1e-14);
        let f = francis_schur(a);
        let scale = a.norm_l2().max(1.0);
        assert_same_spectrum(&s.eigenvalues(), &f.eigenvalues(), eig_tol * scale);
    }

    #[test]
    fn random_matrices_across_the_crossover() {
        let mut r = rng(11);
        for n in [74usize, 75, 76, 90, 151, 240] {
            check_against_francis(&random_mat(&mut r, n, n), 1e-8);
        }
    }

    #[test]
    fn hamiltonian_matrices() {
        for half in [40usize, 60, 100, 150] {
            let a = hamiltonian(half as u64, half);
            check_against_francis(&a, 1e-8);
        }
    }

    #[test]
    fn graded_matrix() {
        let mut r = rng(12);
        let n = 120;
        let g: Vec<f64> = (0..n).map(|i| 2f64.powf(-(i as f64) / 6.0)).collect();
        let a0 = random_mat(&mut r, n, n);
        let a = Mat::from_fn(n, n, |i, j| a0[(i, j)] * g[i] * g[j]);
        let s = ms_schur(&a);
        check_real_schur(a.as_ref(), &s, 1e-14);
    }

    #[test]
    fn nearly_defective_and_clustered() {
        let mut r = rng(13);
        // A Jordan block of order 100 perturbed: eigenvalues ill conditioned, the Schur form
        // is still backward stable; the mean eigenvalue is well conditioned.
        let a = jordan(&mut r, 100, 0.3);
        let s = ms_schur(&a);
        check_real_schur(a.as_ref(), &s, 1e-14);
        let ev = s.eigenvalues();
        let mean: c64 = ev.iter().sum::<c64>() / ev.len() as f64;
        assert!((mean - c64::new(0.3, 0.0)).norm() < 1e-12, "mean {mean}");
        // Clustered spectrum: 60 eigenvalues within 1e-8 of 1 plus well separated ones.
        let mut real: Vec<f64> = (0..60).map(|k| 1.0 + k as f64 * 1e-10).collect();
        real.extend((0..30).map(|k| -2.0 - k as f64));
        let a = with_spectrum(&mut r, &real, &[(0.5, 2.0), (0.5, 2.0 + 1e-9), (-1.0, 5.0)]);
        let s = ms_schur(&a);
        check_real_schur(a.as_ref(), &s, 1e-14);
        let ev = s.eigenvalues();
        let tr: f64 = (0..a.nrows()).map(|i| a[(i, i)]).sum();
        let sum: f64 = ev.iter().map(|l| l.re).sum();
        assert!((sum - tr).abs() < 1e-10 * a.norm_l2(), "trace {tr} vs Σλ {sum}");
    }

    #[test]
    fn normal_and_stable_matrices() {
        let mut r = rng(14);
        let q = random_orthogonal(&mut r, 110);
        let d = Mat::from_fn(110, 110, |i, j| if i == j { (i as f64) - 55.0 } else { 0.0 });
        let a = &q * &d * q.transpose();
        let s = ms_schur(&a);
        check_real_schur(a.as_ref(), &s, 1e-14);
        let expect: Vec<c64> = (0..110).map(|i| c64::new(i as f64 - 55.0, 0.0)).collect();
        assert_same_spectrum(&s.eigenvalues(), &expect, 1e-10);
        check_against_francis(&random_stable(&mut r, 130), 1e-8);
    }

    #[test]
    fn shift_pairing_keeps_conjugates_together() {
        let eigs = [(1.0, 0.0), (2.0, 3.0), (2.0, -3.0), (4.0, 0.0), (5.0, 0.0)];
        let p = pair_shifts(&eigs, 4);
        assert_eq!(p, vec![(5.0, 0.0, 4.0, 0.0), (2.0, 3.0, 2.0, -3.0)]);
        assert_eq!(shift_count(400), 44);
        assert_eq!(shift_count(800), 64);
        assert!(shift_count(3) >= 2);
    }

    /// Small decoupled blocks in the middle of the matrix are finished on a copy
    /// (`finish_block`): its transformation must reach the rows above, the columns right
    /// and `Z`, or `A = ZTZᵀ` fails.
    #[test]
    fn small_blocks_finished_on_a_copy_update_the_whole_form() {
        let mut r = rng(16);
        let n = 150;
        let a0 = random_mat(&mut r, n, n);
        let (mut h, mut z) = hessenberg_with_q(a0.as_ref());
        // Decouple into blocks 0..60, 60..110, 110..150 (all below MULTISHIFT_MIN); the
        // matrix the form must reproduce is the decoupled one.
        h[(60, 59)] = 0.0;
        h[(110, 109)] = 0.0;
        let a = &z * &h * z.transpose();
        multishift_qr(&mut h, &mut z, MULTISHIFT_MIN).unwrap();
        let s = RealSchur { t: h, z };
        check_real_schur(a.as_ref(), &s, 1e-14);
        assert_same_spectrum(
            &s.eigenvalues(),
            &francis_schur(&a).eigenvalues(),
            1e-8 * a.norm_l2(),
        );
    }

    /// The multishift driver on every block of order ≥ 4 (the public `Multishift` kernel),
    /// so that its sweeps and deflation windows run at small sizes too.
    #[test]
    fn forced_multishift_at_small_sizes() {
        let mut r = rng(15);
        for n in [0usize, 1, 2, 3, 4, 5, 6, 7, 9, 12, 20, 33, 50] {
            for a in [random_mat(&mut r, n, n), random_stable(&mut r, n)] {
                let s =
                    super::super::real_schur_with(a.as_ref(), super::super::QrKernel::Multishift)
                        .unwrap();
                check_real_schur(a.as_ref(), &s, 1e-14);
                if n > 0 {
                    let f = francis_schur(&a);
                    assert_same_spectrum(&s.eigenvalues(), &f.eigenvalues(), 1e-8 * a.norm_l2());
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn multishift_is_backward_stable(seed in 0u64..1_000_000, n in 75usize..130) {
            let a = random_mat(&mut rng(seed), n, n);
            let s = ms_schur(&a);
            check_real_schur(a.as_ref(), &s, 1e-14);
        }
    }
}
