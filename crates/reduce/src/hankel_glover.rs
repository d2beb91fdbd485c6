//! Glover's optimal Hankel-norm approximation, with the `D₀` that attains the H∞ bound.
//!
//! $$\|G - \hat G\|_H = \sigma_{r+1}(G),\qquad
//!   \|G - \hat G - D_0\|_\infty \le \sum_{i>r}^{\text{distinct}} \sigma_i(G)$$
//!
//! In balanced coordinates with `Σ = diag(Σ₁, σI_l)`, `σ = σ_{r+1}` of multiplicity `l`
//! (every other value in `Σ₁`), the Gramian equations give `B₂B₂ᵀ = C₂ᵀC₂`, so
//! `U = −(C₂ᵀ)⁺B₂` satisfies `C₂ᵀU = −B₂` and is a partial isometry. With
//! `Γ = Σ₁² − σ²I` the all-pass dilation (Glover 1984, Theorem 6.3) is
//! $$\hat A = \Gamma^{-1}(\sigma^2A_{11}^\top + \Sigma_1A_{11}\Sigma_1 - \sigma C_1^\top UB_1^\top),\quad
//!   \hat B = \Gamma^{-1}(\Sigma_1B_1 + \sigma C_1^\top U),$$
//! $$\hat C = C_1\Sigma_1 + \sigma UB_1^\top,\quad \hat D = D - \sigma U,$$
//! and `G − Ĝ` is `σ` times an all-pass (a contraction of one for `p ≠ m`). `Â` has exactly
//! `r` stable eigenvalues; the stable part `Ĝ_s` (taken by [`crate::split`]'s ordered Schur +
//! Sylvester decomposition) is the optimal Hankel-norm approximant, and the antistable part
//! `F` is what separates the Hankel and H∞ errors.
//!
//! **The optimal `D₀`.** `F(−s)` is stable with Hankel singular values `σ_{r+l+1}, …`.
//! Removing its smallest value `τ` by the same construction (order `k − l`, `Σ₁ > τ`, so the
//! approximant is stable) costs exactly `τ` in H∞ norm; the approximant's Gramians are
//! `Σ₁Γ⁻¹` and `Σ₁Γ`, so the diagonal change `Γ^{-1/2}` balances it again with the same
//! `Σ₁`. Repeating down to order 0 leaves a constant `D_F` with
//! `‖F − D_F‖_∞ ≤ Σ` distinct tail values (Glover 1984, Theorem 9.7), and
//! `Ĝ_s + D_F` meets the bound above.
//!
//! **Which approximant is returned.** Neither `U` (for `p ≠ m`) nor `D₀` is unique. Two
//! candidates are built: SLICOT `AB09CX`'s (minimum-norm `U` on the unpadded system, plain
//! `D̂ = D − σU`; usually the smaller error, but without a proof of the H∞ bound for
//! `p ≠ m`), and the guaranteed one (system padded to square, orthogonal `U`, `D̂ + D_F`).
//! Both errors are measured (Bruinsma–Steinbuch H∞ norm) and the smaller is kept, so the
//! result is within the bound and no worse than SLICOT's; the measured value is
//! [`Reduced::measured_error`].
//!
//! # References
//!
//! * K. Glover, "All optimal Hankel-norm approximations of linear multivariable systems and
//!   their L∞-error bounds", *Int. J. Control* 39(6):1115–1193, 1984 (Theorems 6.3, 7.2, 9.7).
//! * K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall, 1996, §8.
//! * SLICOT `AB09CD` / `AB09CX` (the same construction on a balanced realization).

use faer::Mat;
use statespace::interconnect::difference;
use statespace::norm::hinfnorm;
use statespace::{Ss, Time};

use crate::error::ReduceError;
use crate::hsv::{HankelSingularValues, hsvd};
use crate::order::{BoundKind, Order, equal_tol};
use crate::reduced::{Algorithm, Projection, Reduced, StableReduction, reduce_with};
use crate::split::split_abc;
use crate::tol::{EPS, PINV_RANK_FACTOR, SINGULAR_FACTOR};

/// Options of [`hankel_norm_approximation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HankelOptions {
    /// How the order is chosen ([`Order::Tolerance`] refers to the bound `Σ_{i>r}σᵢ`).
    /// Default `Order::Tolerance(0.0)`: the minimal realization.
    pub order: Order,
    /// Hankel singular values `≤ zero_tol` count as zero; `0.0` selects the default.
    pub zero_tol: f64,
}

impl Default for HankelOptions {
    fn default() -> Self {
        HankelOptions { order: Order::Tolerance(0.0), zero_tol: 0.0 }
    }
}

impl HankelOptions {
    /// Options for a fixed order `r`.
    pub fn order(r: usize) -> Self {
        HankelOptions { order: Order::Fixed(r), ..Default::default() }
    }
}

/// One all-pass dilation step on a balanced minimal realization `(a, b, c, d)` with Hankel
/// singular values `sig` (descending), the group `r..r+l` equal to `σ = sig[r]`. Returns
/// `(Ã, B̃, C̃, D̂, Γ, rcond)` of order `k − l` (`Γ` as its diagonal): Glover's `(Â, B̂, Ĉ)`
/// in the coordinates `x̃ = |Γ|^{1/2}x`, where its Gramians `Σ₁Γ⁻¹`, `Σ₁Γ` both become
/// `Σ₁·sign(Γ)`. Without this scaling the rows of `Â` belonging to `σᵢ` close to `σ` would be
/// `1/|σᵢ² − σ²|` times larger than the others.
///
/// `U` solves `C₂ᵀU = −B₂`: from `C₂ᵀ = Q_k S_k P_kᵀ` (rank `k`) and `W = B₂ᵀQ_kS_k⁻¹`
/// (orthonormal since `B₂B₂ᵀ = C₂ᵀC₂`), the minimum-norm solution is `U = −P_kWᵀ` (SLICOT
/// `AB09CX`'s choice). With `complete` (square systems only) it is completed to the
/// orthogonal `U = −(P_kWᵀ + P_⊥W_⊥ᵀ)` for which Glover's theorems (all-pass error,
/// Gramians of the antistable part) hold.
#[allow(clippy::type_complexity)]
fn dilation(
    a: &Mat<f64>,
    b: &Mat<f64>,
    c: &Mat<f64>,
    d: &Mat<f64>,
    sig: &[f64],
    r: usize,
    l: usize,
    complete: bool,
) -> Result<(Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>, Vec<f64>, f64), ReduceError> {
    let k = sig.len();
    let (m, p) = (b.ncols(), c.nrows());
    let sigma = sig[r];
    let keep: Vec<usize> = (0..r).chain(r + l..k).collect();
    let q = keep.len();
    let s1: Vec<f64> = keep.iter().map(|&i| sig[i]).collect();
    let a11 = Mat::from_fn(q, q, |i, j| a[(keep[i], keep[j])]);
    let b1 = Mat::from_fn(q, m, |i, j| b[(keep[i], j)]);
    let c1 = Mat::from_fn(p, q, |i, j| c[(i, keep[j])]);
    let b2 = b.as_ref().subrows(r, l).to_owned();
    let c2t = c.as_ref().subcols(r, l).transpose().to_owned(); // l×p
    let svd =
        c2t.svd().map_err(|_| ReduceError::SvdNoConvergence { what: "C₂ᵀ (Glover's U)" })?;
    let sv: Vec<f64> = svd.S().column_vector().iter().copied().collect();
    let smax = sv.iter().copied().fold(0.0_f64, f64::max);
    let rank_tol = PINV_RANK_FACTOR * l.max(p) as f64 * EPS * smax;
    let rank = sv.iter().filter(|&&x| x > rank_tol).count();
    let pk = svd.V().subcols(0, rank);
    let mut w = b2.transpose() * svd.U().subcols(0, rank); // m×k, then scaled by S⁻¹
    for t in 0..rank {
        for i in 0..m {
            w[(i, t)] /= sv[t];
        }
    }
    let mut u = -(pk * w.transpose());
    if complete && p == m {
        let p_perp = svd.V().subcols(rank, p - rank);
        let w_full = if rank == 0 { Mat::<f64>::identity(m, m) } else { w.qr().compute_Q() };
        let w_perp = w_full.as_ref().subcols(rank, m - rank);
        u -= p_perp * w_perp.transpose();
    }
    // Γ = Σ₁² − σ²I as (σᵢ − σ)(σᵢ + σ), without cancellation. Γ⁻¹ is a diagonal scaling, so
    // what matters is each entry relative to its own size: rcond = min |σᵢ − σ| / (σᵢ + σ).
    let gamma: Vec<f64> = s1.iter().map(|&x| (x - sigma) * (x + sigma)).collect();
    let rcond = s1.iter().map(|&x| (x - sigma).abs() / (x + sigma)).fold(1.0_f64, f64::min);
    if q > 0 && rcond <= SINGULAR_FACTOR * EPS {
        return Err(ReduceError::Singular { what: "Σ₁² − σ²I (Glover)", n: q, rcond });
    }
    let root: Vec<f64> = gamma.iter().map(|g| g.abs().sqrt()).collect();
    let c1tu = c1.transpose() * &u; // q×m
    let mut ah = a11.transpose() * (sigma * sigma) - &c1tu * b1.transpose() * sigma;
    for i in 0..q {
        for j in 0..q {
            ah[(i, j)] += s1[i] * a11[(i, j)] * s1[j];
        }
    }
    let mut bh = &c1tu * sigma;
    for i in 0..q {
        for j in 0..m {
            bh[(i, j)] += s1[i] * b1[(i, j)];
        }
        // Row scaling sign(γᵢ)/√|γᵢ| (Γ⁻¹ followed by the change of coordinates |Γ|^{1/2}).
        let gi = gamma[i].signum() / root[i];
        for j in 0..q {
            ah[(i, j)] *= gi / root[j];
        }
        for j in 0..m {
            bh[(i, j)] *= gi;
        }
    }
    let mut ch = &u * b1.transpose() * sigma;
    for i in 0..p {
        for j in 0..q {
            ch[(i, j)] = (ch[(i, j)] + c1[(i, j)] * s1[j]) / root[j];
        }
    }
    let dh = d - &u * sigma;
    Ok((ah, bh, ch, dh, gamma, rcond))
}

/// Length of the group of values equal to `sig[start]` beginning at `start`.
fn group_len(sig: &[f64], start: usize, tol: f64) -> usize {
    sig[start..].iter().take_while(|&&x| (x - sig[start]).abs() <= tol).count()
}

/// `(A, B, C)` of a realization.
type Abc = (Mat<f64>, Mat<f64>, Mat<f64>);

/// Balanced minimal realization (square-root projection) of a stable system.
fn balanced(sys: &Ss, h: &HankelSingularValues, k: usize) -> Result<Abc, ReduceError> {
    let (tl, tr, _) = crate::balanced_truncation::projections(h, k, k, Projection::SquareRoot)?;
    Ok((&tl * sys.a() * &tr, &tl * sys.b(), sys.c() * &tr))
}

/// The constant `D_F` with `‖F − D_F‖_∞ ≤ Σ distinct σᵢ(F)` for a stable strictly proper
/// square `F` (Glover's Theorem 9.7), by repeated removal of the smallest Hankel singular
/// value.
fn zeroth_order_d(f: &Ss) -> Result<(Mat<f64>, f64), ReduceError> {
    let (p, m) = (f.noutputs(), f.ninputs());
    let mut d = Mat::<f64>::zeros(p, m);
    if f.nstates() == 0 {
        return Ok((d, 1.0));
    }
    let h = hsvd(f, 0.0)?;
    let mut k = h.minimal_order;
    if k == 0 {
        return Ok((d, 1.0));
    }
    let tol = equal_tol(&h.values);
    let (mut a, mut b, mut c) = balanced(f, &h, k)?;
    let mut sig = h.values[..k].to_vec();
    let mut rcond = 1.0_f64;
    while k > 0 {
        // The trailing group of values equal to the smallest one.
        let mut r = k - 1;
        while r > 0 && (sig[r - 1] - sig[k - 1]).abs() <= tol {
            r -= 1;
        }
        let l = k - r;
        let (ah, bh, ch, dh, _, rc) = dilation(&a, &b, &c, &d, &sig, r, l, true)?;
        rcond = rcond.min(rc);
        // All γᵢ > 0 here, so the scaled dilation is balanced with the same Σ₁.
        a = ah;
        b = bh;
        c = ch;
        d = dh;
        sig.truncate(r);
        k = r;
    }
    Ok((d, rcond))
}

fn reduce_stable(
    sys: &Ss,
    h: &HankelSingularValues,
    r: usize,
) -> Result<StableReduction, ReduceError> {
    let nmin = h.minimal_order;
    let d = sys.d().to_owned();
    let (p, m) = (sys.noutputs(), sys.ninputs());
    if r >= nmin {
        let (a, b, c) = balanced(sys, h, nmin)?;
        let next = h.values.get(nmin).copied().unwrap_or(0.0);
        return Ok(StableReduction {
            system: sys.rebuild(a, b, c, d)?,
            hankel_error: Some(next),
            measured_error: None,
            rcond: 1.0,
        });
    }
    let (a, b, c) = balanced(sys, h, nmin)?;
    let sig = &h.values[..nmin];
    let l = group_len(sig, r, equal_tol(&h.values));
    let sigma = sig[r];
    // Candidate 1: the minimum-norm U on the unpadded system with D − σU (SLICOT AB09CD).
    // Its inertia is not guaranteed for p ≠ m, so a wrong count only drops the candidate.
    let (ah, bh, ch, dh, _, rc1) = dilation(&a, &b, &c, &d, sig, r, l, false)?;
    let plain = split_abc(ah.as_ref(), bh.as_ref(), ch.as_ref(), Time::Continuous)?;
    let plain = if plain.as_.nrows() == r {
        Some(sys.rebuild(plain.as_, plain.bs, plain.cs, dh)?)
    } else {
        None
    };
    // Candidate 2: the padded square system [G 0] or [G; 0] with orthogonal U, and D_F.
    let nq = p.max(m);
    let bp = Mat::from_fn(nmin, nq, |i, j| if j < m { b[(i, j)] } else { 0.0 });
    let cp = Mat::from_fn(nq, nmin, |i, j| if i < p { c[(i, j)] } else { 0.0 });
    let dp = Mat::from_fn(nq, nq, |i, j| if i < p && j < m { d[(i, j)] } else { 0.0 });
    let (ah, bh, ch, dh, _, rc2) = dilation(&a, &bp, &cp, &dp, sig, r, l, true)?;
    let parts = split_abc(ah.as_ref(), bh.as_ref(), ch.as_ref(), Time::Continuous)?;
    if parts.as_.nrows() != r {
        return Err(ReduceError::HankelInertia { expected: r, found: parts.as_.nrows() });
    }
    // F(−s) = (−A_u, −B_u, C_u) is stable; its D_F makes the H∞ bound hold.
    let f = Ss::new(-&parts.au, -&parts.bu, parts.cu.clone(), Mat::zeros(nq, nq))?;
    let (df, rc3) = zeroth_order_d(&f)?;
    let dr = (&dh + &df).as_ref().submatrix(0, 0, p, m).to_owned();
    let br = parts.bs.as_ref().subcols(0, m).to_owned();
    let cr = parts.cs.as_ref().subrows(0, p).to_owned();
    let optimal = sys.rebuild(parts.as_, br, cr, dr)?;
    // Keep whichever has the smaller measured error; the bound holds for the kept one too.
    let mut best = (hinfnorm(&difference(sys, &optimal)?, 0.0)?.norm, optimal);
    if let Some(plain) = plain {
        let e = hinfnorm(&difference(sys, &plain)?, 0.0)?.norm;
        if e <= best.0 {
            best = (e, plain);
        }
    }
    let (measured, system) = best;
    let rcond = rc1.min(rc2).min(rc3);
    Ok(StableReduction { system, hankel_error: Some(sigma), measured_error: Some(measured), rcond })
}

/// Optimal Hankel-norm approximation (Glover 1984; MATLAB `hankelmr`).
///
/// $$\|G - G_r\|_H = \sigma_{r+1},\qquad
///   \|G - G_r\|_\infty \le \sum_{i>r}^{\text{distinct}}\sigma_i$$
///
/// # Arguments
///
/// * `sys` — a continuous-time model without poles on the imaginary axis. An unstable model
///   is split; the stable part is approximated and the antistable part kept exactly.
/// * `opts` — order and zero tolerance ([`HankelOptions`]).
///
/// # Tolerances
///
/// As [`crate::balanced_truncation()`], plus [`crate::tol::PINV_RANK_FACTOR`] for `U`.
///
/// # Errors
///
/// * [`ReduceError::DiscreteTime`] for a discrete-time model.
/// * [`ReduceError::BoundaryPole`], [`ReduceError::OrderBelowAntistable`],
///   [`ReduceError::InvalidOption`] as for balanced truncation.
/// * [`ReduceError::HankelInertia`] if the dilation does not have `r` stable poles
///   (numerical breakdown).
/// * Wrapped `riccati` / `linalg` / `statespace` failures.
///
/// # Method
///
/// Square-root balanced minimal realization, Glover's all-pass dilation, stable part by
/// ordered Schur + Sylvester, and the optimal `D₀` by repeated one-step reductions of the
/// antistable part (module documentation; SLICOT `AB09CD`). [`Reduced::hankel_error`] is
/// `σ_{r+1}` and [`Reduced::error_bound`] the tail sum.
///
/// # Numerical aspects
///
/// [`Reduced::rcond`] is the smallest relative gap `|σᵢ − σ| / (σᵢ + σ)` met (the condition
/// of `Σ₁² − σ²I` as a diagonal scaling): close to `ε` when a value nearly equals `σ`
/// without being merged with it.
///
/// # Example
///
/// ```
/// use faer::mat;
/// use reduce::{HankelOptions, hankel_norm_approximation};
/// use statespace::Ss;
/// let a = mat![[-1.0, 0.0], [0.0, -10.0]];
/// let g = Ss::new(a, mat![[1.0], [1.0]], mat![[1.0, 0.1]], mat![[0.0]]).unwrap();
/// let red = hankel_norm_approximation(&g, &HankelOptions::order(1)).unwrap();
/// assert_eq!(red.order, 1);
/// assert!((red.hankel_error.unwrap() - red.hsv[1]).abs() < 1e-15);
/// ```
#[doc(alias = "hankelmr")]
#[doc(alias = "hnamodred")]
pub fn hankel_norm_approximation(sys: &Ss, opts: &HankelOptions) -> Result<Reduced, ReduceError> {
    if sys.time().is_discrete() {
        return Err(ReduceError::DiscreteTime {
            what: "hankel_norm_approximation",
            time: sys.time().to_string(),
        });
    }
    reduce_with(
        sys,
        opts.order,
        opts.zero_tol,
        BoundKind::TailSum,
        Algorithm::HankelNorm,
        reduce_stable,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use statespace::interconnect::difference;
    use statespace::norm::hinfnorm;
    use testkit::strategies::{random_mat, random_stable, rng};

    fn random_sys(seed: u64, n: usize, m: usize, p: usize) -> Ss {
        let mut r = rng(seed);
        let a = random_stable(&mut r, n);
        Ss::new(a, random_mat(&mut r, n, m), random_mat(&mut r, p, n), random_mat(&mut r, p, m))
            .unwrap()
    }

    #[test]
    fn hankel_error_is_sigma_r_plus_1_and_bound_holds() {
        for (seed, n, m, p, r) in
            [(1, 6, 1, 1, 2), (2, 7, 2, 2, 3), (3, 8, 1, 3, 4), (4, 6, 3, 1, 1)]
        {
            let g = random_sys(seed, n, m, p);
            let red = hankel_norm_approximation(&g, &HankelOptions::order(r)).unwrap();
            assert_eq!(red.order, r);
            assert!(statespace::analysis::is_stable(&red.system).unwrap());
            let sigma = red.hankel_error.unwrap();
            assert_eq!(sigma, red.hsv[r]);
            let e = difference(&g, &red.system).unwrap();
            // Hankel norm of the error is exactly σ_{r+1} (the approximation is optimal).
            let he = crate::hsvd(&e, 0.0).unwrap().values[0];
            assert!((he - sigma).abs() < 1e-8 * red.hsv[0], "seed {seed}: {he} vs {sigma}");
            let hinf = hinfnorm(&e, 0.0).unwrap().norm;
            assert!(
                hinf <= red.error_bound * (1.0 + 1e-9),
                "seed {seed}: {hinf} > {}",
                red.error_bound
            );
            assert!(hinf >= sigma * (1.0 - 1e-9));
        }
    }

    #[test]
    fn dilation_error_is_all_pass() {
        // Square case: G − Ĝ (stable and antistable parts, D − σU) has σ̄ = σ at every ω.
        let g = random_sys(5, 6, 2, 2);
        let h = crate::hsvd(&g, 0.0).unwrap();
        let (a, b, c) = balanced(&g, &h, 6).unwrap();
        let d = g.d().to_owned();
        let (ah, bh, ch, dh, _, _) = dilation(&a, &b, &c, &d, &h.values, 2, 1, true).unwrap();
        let ghat = Ss::new(ah, bh, ch, dh).unwrap();
        let e = difference(&g, &ghat).unwrap();
        let w = statespace::freq::logspace(-2.0, 2.0, 25);
        for s in statespace::freq::sigma(&e, &w).unwrap() {
            assert!((s[0] - h.values[2]).abs() < 1e-8 * h.values[0]);
            assert!((s[1] - h.values[2]).abs() < 1e-8 * h.values[0]);
        }
    }

    #[test]
    fn one_step_approximant_is_balanced() {
        // Removing the smallest σ: Gramians Σ₁Γ⁻¹ and Σ₁Γ, which the scaling |Γ|^{1/2} makes Σ₁.
        let g = random_sys(6, 5, 2, 2);
        let h = crate::hsvd(&g, 0.0).unwrap();
        let (a, b, c) = balanced(&g, &h, 5).unwrap();
        let (ah, bh, ch, _, gamma, _) =
            dilation(&a, &b, &c, &g.d().to_owned(), &h.values, 4, 1, true).unwrap();
        let wc = riccati::gram_c(ah.as_ref(), bh.as_ref()).unwrap().x;
        let wo = riccati::gram_o(ah.as_ref(), ch.as_ref()).unwrap().x;
        assert!(gamma.iter().all(|&g| g > 0.0));
        let sig = Mat::from_fn(4, 4, |i, j| if i == j { h.values[i] } else { 0.0 });
        testkit::approx::assert_mat_close(wc.as_ref(), sig.as_ref(), 1e-9 * h.values[0], 1e-9);
        testkit::approx::assert_mat_close(wo.as_ref(), sig.as_ref(), 1e-9 * h.values[0], 1e-9);
    }

    #[test]
    fn zeroth_order_d_meets_the_bound() {
        for seed in 10..14 {
            let f = random_sys(seed, 5, 2, 2);
            let f = Ss::new(f.a().to_owned(), f.b().to_owned(), f.c().to_owned(), Mat::zeros(2, 2))
                .unwrap();
            let (df, _) = zeroth_order_d(&f).unwrap();
            let h = crate::hsvd(&f, 0.0).unwrap();
            let bound = crate::order::error_bound(&h.values, 0, BoundKind::TailSum);
            let e = difference(&f, &Ss::gain(df)).unwrap();
            let n = hinfnorm(&e, 0.0).unwrap().norm;
            assert!(n <= bound * (1.0 + 1e-9), "seed {seed}: {n} > {bound}");
        }
    }

    #[test]
    fn unstable_model_and_discrete_error() {
        let a = mat![[-1.0, 1.0, 0.0], [0.0, -4.0, 0.0], [0.0, 0.0, 2.0]];
        let g = Ss::new(a, mat![[1.0], [1.0], [1.0]], mat![[1.0, 1.0, 1.0]], mat![[0.0]]).unwrap();
        let red = hankel_norm_approximation(&g, &HankelOptions::order(2)).unwrap();
        assert_eq!((red.stable_order, red.antistable_order, red.order), (1, 1, 2));
        let d = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 1.0).unwrap();
        assert!(matches!(
            hankel_norm_approximation(&d, &HankelOptions::order(0)),
            Err(ReduceError::DiscreteTime { .. })
        ));
    }

    #[test]
    fn order_zero_and_full_order() {
        let g = random_sys(20, 4, 1, 1);
        let red = hankel_norm_approximation(&g, &HankelOptions::order(0)).unwrap();
        assert_eq!(red.order, 0);
        let e = hinfnorm(&difference(&g, &red.system).unwrap(), 0.0).unwrap().norm;
        assert!(e <= red.error_bound * (1.0 + 1e-9));
        let full = hankel_norm_approximation(&g, &HankelOptions::order(4)).unwrap();
        let e = hinfnorm(&difference(&g, &full.system).unwrap(), 0.0).unwrap().norm;
        assert!(e < 1e-10 * (1.0 + full.hsv[0]));
    }
}
