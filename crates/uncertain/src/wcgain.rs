//! Worst-case gain and robust performance of an uncertain system.
//!
//! **Worst-case gain** (MATLAB `wcgain`): bounds on
//! $$ \gamma_{wc} = \sup_{\|\Delta\| \le 1} \|F_u(M, \Delta)\|_\infty
//!    = \sup_\omega \gamma_{wc}(\omega). $$
//! At each frequency, by the main loop theorem (Packard & Doyle, "The complex structured
//! singular value", Automatica 29(1), 1993, Thm. 4.3), γ is an upper bound on the worst gain
//! at ω iff
//! $$ \mu_{\Delta \oplus \Delta_p}\Bigl(\begin{bmatrix} I & 0 \\ 0 & \gamma^{-1} I\end{bmatrix}
//!    M(j\omega)\Bigr) < 1 $$
//! with a full complex performance block Δ_p (the *skewed* μ problem of Fan & Tits 1992:
//! only the performance channel is scaled). The upper bound is the bisection on γ of this test
//! with the μ upper bound (a bracket found by doubling from the nominal gain), stopped at
//! `tol::WCGAIN_REL_TOL`. The lower bound is certified directly: every μ lower bound met on
//! the way gives a structured Δ, scaled into the unit ball, whose gain σ̄(F_u(M(jω), Δ)) is
//! evaluated; the nominal gain (Δ = 0) is the first such value. Frequencies are processed
//! by decreasing nominal gain, and a frequency whose μ test already passes at γ just above the
//! best lower bound found so far is not bisected (it cannot raise the peak), so most grid
//! points cost two μ bounds.
//!
//! **Robust performance** (MATLAB `robgain`/`robuststab` with a performance block): the
//! margin 1/sup_ω μ_{Δ⊕Δ_p}(M(jω)). With the performance requirement normalised to
//! ‖F_u(M, Δ)‖∞ < 1 (weights built into M), a margin k > 1 means: for every Δ with ‖Δ‖ ≤ k
//! the system is stable and ‖F_u(M, Δ)‖∞ < 1/k (Zhou, Doyle & Glover 1996, Thm. 11.9).
//!
//! Both use the frequency grid and μ bounds of [`crate::robstab()`]; like any grid-based
//! analysis the upper bounds hold on the evaluated frequencies.

use crate::error::{Result, UncertainError};
use crate::lftdata::lftdata;
use crate::robstab::{RobustOptions, WorstValue, check_nominal, grid, sweep_options};
use crate::tol;
use crate::uss::Uss;
use dscale::{Block, BlockStructure};
use faer::{Mat, MatRef, c64};
use mu::{MuSweep, MussvOptions, mussv, mussv_system};
use statespace::Time;
use statespace::freq::HessenbergRealization;

/// Worst-case gain bounds at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GainPoint {
    /// Frequency in rad/s.
    pub omega: f64,
    /// Certified lower bound (gain of an explicit Δ in the unit ball; `∞` if a Δ in the
    /// unit ball makes the loop singular at this frequency).
    pub lower: f64,
    /// Upper bound at ω (`∞` if robust stability fails at ω). Tight to `tol::WCGAIN_REL_TOL`
    /// where the bisection ran; at frequencies pruned because they cannot exceed the peak it
    /// is the (valid, looser) value just above the best lower bound found before.
    pub upper: f64,
    /// Gain of the nominal system.
    pub nominal: f64,
}

/// Worst-case gain of an uncertain system over the unit ball of its normalised uncertainty.
#[derive(Debug, Clone, PartialEq)]
pub struct WcGain {
    /// Lower bound on the worst-case peak gain.
    pub lower: f64,
    /// Upper bound on the worst-case peak gain (over the evaluated frequencies).
    pub upper: f64,
    /// Frequency of the lower bound's worst perturbation.
    pub critical_frequency: f64,
    /// The worst perturbation found (own units; complex values at `critical_frequency`).
    pub worst: Vec<(String, WorstValue)>,
    /// Peak nominal gain over the grid.
    pub nominal: f64,
    /// Bounds at every frequency of the grid.
    pub points: Vec<GainPoint>,
}

/// Robust performance margin.
#[derive(Debug, Clone, PartialEq)]
pub struct RobPerf {
    /// 1/peak μ̄ over frequency of M with the augmented structure Δ ⊕ Δ_p.
    pub margin_lower: f64,
    /// 1/peak μ lower bound (a perturbation of this size violates the performance bound).
    pub margin_upper: f64,
    /// Frequency of the peak upper bound.
    pub critical_frequency: f64,
    /// The μ sweep with the augmented structure.
    pub sweep: MuSweep,
}

/// The structure Δ ⊕ Δ_p with a full m×p performance block (Δ_p maps outputs to inputs).
fn augmented(s: &BlockStructure, m: usize, p: usize) -> Result<BlockStructure> {
    let mut blocks = s.blocks().to_vec();
    blocks.push(Block::Full { rows: m, cols: p });
    Ok(BlockStructure::new(blocks)?)
}

/// Largest block norm of a structured Δ (|δ| for scalars, σ̄ for full blocks).
fn block_norm(q: MatRef<'_, c64>, s: &BlockStructure) -> f64 {
    let mut worst = 0.0_f64;
    for (b, (ro, co)) in s.blocks().iter().zip(s.offsets()) {
        let v = match *b {
            Block::RepeatedReal { .. } | Block::RepeatedComplex { .. } => q[(ro, co)].norm(),
            Block::Full { rows, cols } => q
                .submatrix(ro, co, rows, cols)
                .singular_values()
                .ok()
                .and_then(|s| s.first().copied())
                .unwrap_or(f64::INFINITY),
        };
        worst = worst.max(v);
    }
    worst
}

/// σ̄ of F_u(Mω, Δ) for Δ (nr×nc); `None` when I − M₁₁Δ is singular.
fn lft_gain(mw: MatRef<'_, c64>, delta: MatRef<'_, c64>, nr: usize, nc: usize) -> Option<f64> {
    let (p, m) = (mw.nrows() - nc, mw.ncols() - nr);
    let m11 = mw.submatrix(0, 0, nc, nr);
    let m12 = mw.submatrix(0, nr, nc, m);
    let m21 = mw.submatrix(nc, 0, p, nr);
    let m22 = mw.submatrix(nc, nr, p, m);
    let mut imd = Mat::<c64>::identity(nc, nc);
    imd -= m11 * delta;
    let lu = imd.partial_piv_lu();
    let x = faer::linalg::solvers::Solve::solve(&lu, m12);
    let f = m22 + m21 * delta * &x;
    if !x.norm_l2().is_finite() {
        return None;
    }
    f.singular_values().ok().and_then(|s| s.first().copied())
}

fn sigma_max(a: MatRef<'_, c64>) -> f64 {
    if a.nrows() == 0 || a.ncols() == 0 {
        return 0.0;
    }
    a.singular_values().ok().and_then(|s| s.first().copied()).unwrap_or(f64::INFINITY)
}

/// Worst-case gain bounds of an uncertain system (MATLAB `wcgain`).
///
/// # Arguments
/// * `u` — the uncertain system, nominally stable, with at least one atom.
/// * `opts` — frequency grid and μ upper bound (the fast complex bound is the default here
///   whatever the atoms, since each frequency needs a bisection; it is conservative for real
///   atoms — pass `upper: Some(UpperChoice::Lmi)` for the D,G bound).
///
/// # Errors
/// [`UncertainError::InvalidArgument`] without atoms; [`UncertainError::NominallyUnstable`];
/// [`UncertainError::Mu`] / [`UncertainError::Ss`] from the μ bounds and frequency response.
///
/// # Method
/// Skewed-μ bisection per frequency with certified lower bounds; see the module documentation.
///
/// # Example
/// ```
/// use uncertain::{Range, RobustOptions, Uss, ureal, utf, wcgain};
/// // k/(s + 1) with k = 1 ± 0.5: worst gain 1.5 at ω = 0.
/// let k = ureal("k", 1.0, Range::PlusMinus(0.5))?;
/// let g = utf(&[k], &[1.0.into(), 1.0.into()])?;
/// let w = wcgain(&g, &RobustOptions::default())?;
/// assert!(w.lower <= w.upper && (w.lower - 1.5).abs() < 1e-6 && (w.upper - 1.5).abs() < 1e-2);
/// # Ok::<(), uncertain::UncertainError>(())
/// ```
pub fn wcgain(u: &Uss, opts: &RobustOptions) -> Result<WcGain> {
    if u.is_certain() {
        return Err(UncertainError::InvalidArgument(
            "wcgain: the system has no uncertain atoms".into(),
        ));
    }
    let data = lftdata(u)?;
    let m = &data.m;
    check_nominal(m)?;
    let s = &data.structure;
    let (nr, nc) = (s.delta_rows(), s.delta_cols());
    let (p, mi) = (u.noutputs(), u.ninputs());
    let aug = augmented(s, mi, p)?;
    let mopts = MussvOptions {
        upper: opts.upper.unwrap_or(mu::UpperChoice::Fast),
        ..MussvOptions::default()
    };
    let w = grid(m, opts)?;
    let hr = HessenbergRealization::new(m)?;
    let time = m.time();
    // Responses first; then frequencies in order of decreasing nominal gain, so that the
    // peak is bracketed early and other frequencies need one μ test each (pruning below).
    let mut resp = Vec::with_capacity(w.len());
    for (index, &om) in w.iter().enumerate() {
        if !(om.is_finite() && om >= 0.0) {
            return Err(UncertainError::Mu(mu::MuError::BadFrequency { index, value: om }));
        }
        let sp = match time {
            Time::Continuous => c64::new(0.0, om),
            Time::Discrete { ts } => c64::new((om * ts).cos(), (om * ts).sin()),
        };
        let mw = hr.evaluate(sp)?;
        let nominal = sigma_max(mw.submatrix(nc, nr, p, mi));
        resp.push((om, mw, nominal));
    }
    let mut order: Vec<usize> = (0..resp.len()).collect();
    order.sort_by(|&i, &j| resp[j].2.total_cmp(&resp[i].2));
    let mut points = Vec::with_capacity(w.len());
    let (mut best_lower, mut best_delta, mut best_w) =
        (f64::NEG_INFINITY, Mat::<c64>::zeros(nr, nc), 0.0);
    for &idx in &order {
        let (om, mw, nominal) = (resp[idx].0, &resp[idx].1, resp[idx].2);
        let mut lower = nominal;
        let mut lower_delta = Mat::<c64>::zeros(nr, nc);
        let consider = |cand: MatRef<'_, c64>, lower: &mut f64, ld: &mut Mat<c64>| {
            let q = cand.submatrix(0, 0, nr, nc).to_owned();
            let nq = block_norm(q.as_ref(), s);
            if !(nq.is_finite() && nq > 0.0) {
                return;
            }
            let q = if nq > 1.0 { &q * faer::Scale(c64::new(1.0 / nq, 0.0)) } else { q };
            match lft_gain(mw.as_ref(), q.as_ref(), nr, nc) {
                Some(g) if g > *lower => {
                    *lower = g;
                    *ld = q;
                }
                None => {
                    *lower = f64::INFINITY;
                    *ld = q;
                }
                _ => {}
            }
        };
        // Robust stability at ω first.
        let rs = mussv(mw.submatrix(0, 0, nc, nr), s, &mopts)?;
        if rs.lower >= 1.0 {
            consider(rs.delta_worst.as_ref(), &mut lower, &mut lower_delta);
        }
        let scaled =
            |g: f64| {
                Mat::from_fn(nc + p, nr + mi, |i, j| {
                    if i < nc { mw[(i, j)] } else { mw[(i, j)] * (1.0 / g) }
                })
            };
        // Pruning: if γ just above the best lower bound so far already passes the μ test,
        // this frequency cannot raise the peak and γ is its (valid, loose) upper bound.
        let prune = if rs.upper < 1.0 && best_lower.is_finite() && best_lower > lower {
            let g = best_lower * (1.0 + tol::WCGAIN_REL_TOL);
            let b = mussv(scaled(g).as_ref(), &aug, &mopts)?;
            consider(b.delta_worst.as_ref(), &mut lower, &mut lower_delta);
            (b.upper < 1.0).then_some(g)
        } else {
            None
        };
        let upper = if rs.upper >= 1.0 {
            f64::INFINITY
        } else if let Some(g) = prune {
            g.max(lower)
        } else {
            let mut hi = nominal.max(f64::MIN_POSITIVE.sqrt()) * 2.0;
            let mut lo_b = nominal;
            let mut steps = 0;
            loop {
                let b = mussv(scaled(hi).as_ref(), &aug, &mopts)?;
                consider(b.delta_worst.as_ref(), &mut lower, &mut lower_delta);
                steps += 1;
                if b.upper < 1.0 || steps >= tol::WCGAIN_MAX_STEPS {
                    break;
                }
                lo_b = hi;
                hi *= 2.0;
            }
            lo_b = lo_b.max(lower.min(hi));
            while hi - lo_b > tol::WCGAIN_REL_TOL * hi && steps < tol::WCGAIN_MAX_STEPS {
                let mid = 0.5 * (lo_b + hi);
                let b = mussv(scaled(mid).as_ref(), &aug, &mopts)?;
                consider(b.delta_worst.as_ref(), &mut lower, &mut lower_delta);
                if b.upper < 1.0 {
                    hi = mid;
                } else {
                    lo_b = mid;
                }
                steps += 1;
            }
            hi.max(lower)
        };
        if lower > best_lower {
            best_lower = lower;
            best_delta = lower_delta;
            best_w = om;
        }
        points.push(GainPoint { omega: om, lower, upper, nominal });
    }
    points.sort_by(|a, b| a.omega.total_cmp(&b.omega));
    let upper = points.iter().map(|g| g.upper).fold(0.0, f64::max);
    let nominal = points.iter().map(|g| g.nominal).fold(0.0, f64::max);
    let worst = crate::robstab::worst_values_of(&data, best_delta.as_ref(), best_w, time)?;
    Ok(WcGain { lower: best_lower, upper, critical_frequency: best_w, worst, nominal, points })
}

/// Robust performance margin with a full performance block (MATLAB `robgain`-style margin,
/// μ-Tools `robperf`).
///
/// # Arguments
/// * `u` — the uncertain system with performance weights built in (requirement
///   ‖F_u(M, Δ)‖∞ < 1), nominally stable.
/// * `opts` — frequency grid and μ upper bound.
///
/// # Errors
/// As [`wcgain`].
///
/// # Method
/// μ sweep of the whole M with the structure Δ ⊕ Δ_p (Δ_p full, inputs × outputs);
/// margin = 1/peak μ. See the module documentation.
pub fn robperf(u: &Uss, opts: &RobustOptions) -> Result<RobPerf> {
    if u.is_certain() {
        return Err(UncertainError::InvalidArgument(
            "robperf: the system has no uncertain atoms".into(),
        ));
    }
    let data = lftdata(u)?;
    check_nominal(&data.m)?;
    let aug = augmented(&data.structure, u.ninputs(), u.noutputs())?;
    let w = grid(&data.m, opts)?;
    let sweep = mussv_system(&data.m, &aug, Some(&w), &sweep_options(&aug, opts))?;
    let inv = |x: f64| if x > 0.0 { 1.0 / x } else { f64::INFINITY };
    Ok(RobPerf {
        margin_lower: inv(sweep.peak_upper),
        margin_upper: inv(sweep.peak_lower),
        critical_frequency: sweep.peak_frequency,
        sweep,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Range, ultidyn, ureal, utf};
    use faer::mat;
    use statespace::Ss;

    #[test]
    fn additive_dynamics_add_their_bound_at_the_peak() {
        // G = 1/(s² + 0.2 s + 1) + 0.1·Δ: worst gain |G(jω)| + 0.1, peak at ω_p = √(1 − 2ζ²).
        let z: f64 = 0.1;
        let g = utf(&[1.0.into()], &[1.0.into(), (2.0 * z).into(), 1.0.into()]).unwrap();
        let d = ultidyn("D", 1, 1, 0.1).unwrap();
        let u = g.plus(&d).unwrap();
        let wp = (1.0 - 2.0 * z * z).sqrt();
        let peak = 1.0 / (2.0 * z * (1.0 - z * z).sqrt());
        let opts = RobustOptions { omega: Some(vec![0.5, wp, 2.0]), ..RobustOptions::default() };
        let w = wcgain(&u, &opts).unwrap();
        assert!(w.lower <= w.upper);
        assert!((w.lower - (peak + 0.1)).abs() < 1e-8, "{w:?}");
        assert!((w.upper - (peak + 0.1)).abs() < 2e-3 * peak, "{}", w.upper);
        assert!((w.nominal - peak).abs() < 1e-9);
        assert!((w.critical_frequency - wp).abs() < 1e-12);
        assert_eq!(w.points.len(), 3);
    }

    #[test]
    fn robust_performance_margin_of_a_scalar_loop() {
        // y = (G + 0.1Δ)u, G = 0.5/(s + 1): RP margin k solves 0.1k² + 0.5k = 1 (at ω = 0).
        let g = Uss::certain(Ss::new(mat![[-1.0]], mat![[1.0]], mat![[0.5]], mat![[0.0]]).unwrap());
        let d = ultidyn("D", 1, 1, 0.1).unwrap();
        let r = robperf(&g.plus(&d).unwrap(), &RobustOptions::default()).unwrap();
        let k = (-0.5 + (0.25f64 + 0.4).sqrt()) / 0.2;
        assert!((r.margin_lower - k).abs() < 1e-4, "{} vs {k}", r.margin_lower);
        assert!(r.margin_lower <= r.margin_upper + 1e-9);
        assert!(r.critical_frequency < 1e-3);
    }

    #[test]
    fn robust_stability_failure_gives_infinite_bounds() {
        // k/(s + 1) with k ∈ [−2, 4] in unit feedback: unstable at k = −1 (inside the box).
        let k = ureal("k", 1.0, Range::PlusMinus(3.0)).unwrap();
        let g = utf(&[k], &[1.0.into(), 1.0.into()]).unwrap();
        let cl = crate::feedback(&g, &Uss::from(1.0), statespace::FeedbackSign::Negative).unwrap();
        let w = wcgain(&cl, &RobustOptions::default()).unwrap();
        assert!(w.upper.is_infinite() && w.lower.is_infinite());
        assert!(wcgain(&Uss::from(1.0), &RobustOptions::default()).is_err());
        assert!(robperf(&Uss::from(1.0), &RobustOptions::default()).is_err());
    }
}
