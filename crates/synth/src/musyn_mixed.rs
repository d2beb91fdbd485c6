//! The G-scaling part of the mixed-μ (D, G)-K iteration of [`crate::musyn()`]: per frequency
//! the mixed upper bound (Fan, Tits & Doyle 1991) certifies μ(M) ≤ β by
//!
//! $$M^H D^2 M + j(\hat G M - M^H \hat G) \preceq \beta^2 D^2
//!   \iff \bar\sigma\Bigl(\bigl(D M D^{-1}/\beta - j\Gamma\bigr)(I + \Gamma^2)^{-1/2}\Bigr) \le 1,
//!   \qquad \Gamma = D^{-1}\hat G D^{-1}/\beta$$
//!
//! (dscale's convention: Ĝ without β; Γ is nonzero only on the real scalar blocks, placed
//! like M's blocks). Completing the square: with `N = D M D⁻¹`, `(N − jβΓ)ᴴ(N − jβΓ) =
//! NᴴN + jβ(ΓN − NᴴΓ) + β²Γ²`, so the LMI reads `(N/β − jΓ)ᴴ(N/β − jΓ) ⪯ I + Γ²`, and a
//! congruence by `(I + Γ²)^(−1/2)` gives the σ̄ form ([`mixed_scaled_matrix`]; checked against
//! the LMI certificate in the tests). For non-repeated real scalars D and Γ are scalars on
//! those blocks, so the form needs no commutation argument; repeated real scalars (D, G full
//! k×k blocks) are refused by [`check_mixed_structure`].
//!
//! # Method
//! P. M. Young, "Controller design with real parametric uncertainty", Int. J. Control 65(3),
//! 1996: the (D, G)-K iteration. For the K-step the σ̄ form is realized by stable systems
//! (dscale's [`dscale::fit_g`]): the D fit D(s) as in complex D-K; `H(s) = diag(hᵢ(s))` on the
//! real blocks with `|hᵢ(jω)| ≈ (1 + Γ̂ᵢ(ω)²)^(−1/2)`; `jΓ̂ᵢ(jω) = Fᵢ(jω) − Fᵢ(−jω)` with Fᵢ
//! stable, strictly proper, real poles shared by all real blocks; and the all-pass
//! `b(s) = Π_p (s − a_p)/(s + a_p)`, which makes `Tᵢ = b·(Fᵢ − Fᵢ~)` stable. The scaled plant
//! for [`crate::hinfsyn`] is (channels w, z of the Δ/performance loop; u, y untouched)
//!
//! $$\tilde P_{11} = \tfrac1\beta D P_{11} D^{-1} b H - T H,\quad
//!   \tilde P_{12} = \tfrac1\beta D P_{12},\quad \tilde P_{21} = P_{21} D^{-1} b H,\quad
//!   \tilde P_{22} = P_{22},$$
//!
//! so `F_l(P̃, K)(jω) = b(jω)·(D F_l(P, K) D⁻¹/β − jΓ̂)·H(jω)` (b is a scalar, so it may sit on
//! the inputs; T sits from the real block's input to its output). The added filters are
//! stable and outside the u→y loop: K stabilises P̃ iff it stabilises P. ‖F_l(P̃, K)‖∞ ≤ γ
//! certifies, up to the fits' errors, `μ ≤ β·√(γ² + max(0, γ² − 1)·max Γ̂²)` (≤ βγ for γ ≤ 1):
//! from the σ̄ form with `γ²(I + Γ̂²)` on the right (`certified_mu`).
//!
//! **β in the K-step** (`MusynOptions::mixed_beta_search`, on by default): Young's
//! K-step seeks the smallest β for which P̃(β) admits `‖F_l(P̃(β), K)‖∞ ≤ 1`. Γ = G̃/β
//! enters H and F, so P̃ depends on β beyond the factor 1/β and each trial β refits G and H
//! (D and the data G̃ are β-free); `beta_search` brackets that β from the sweep's peak and
//! the β each trial's γ implies (`certified_mu`), see its documentation. Without it, β is
//! the sweep's peak and `hinfsyn` minimises γ (the certified μ is then ≈ βγ).
//!
//! The data Γ(ω) come from the D-step's mixed μ sweep (LMI upper bound per frequency) at the
//! β of that sweep's peak; they are fitted with weights `(1 + Γ²)^(−1/2)·(μ(ω)/β)^p`
//! ([`tol::MUSYN_MIXED_WEIGHT_POWER`]): the first factor makes the weighted error the
//! first-order change of the σ̄ form, the second relaxes the fit where μ is far below its
//! peak. The reported μ of every iteration is always the mixed bound recomputed on the
//! unscaled closed loop, so fit errors can only make a K-step worse, never the bound wrong.

use dscale::fit_g::{GFit, GFitOptions, fit_h_magnitude, fit_para_skew};
use dscale::{Block, BlockStructure, DFit, FitOptions, GScalings, ScalarFit, Scalings};
use faer::{Mat, MatRef, c64};
use statespace::Ss;
use statespace::freq::freqresp;
use statespace::interconnect::{append, lft_lower, parallel, scale_input, scale_output, series};

use crate::error::{Result, SynthError};
use crate::musyn::MusynProblem;
use crate::tol;

/// The G scalings and their fits used by one K-step of the (D, G)-K iteration, as reported
/// in [`crate::musyn::IterationRecord::g_fit`].
#[derive(Debug, Clone, PartialEq)]
pub struct GFitRecord {
    /// β of the scaled condition (the peak mixed μ of the sweep the data came from).
    pub beta: f64,
    /// Structure blocks that carry a G scaling (the real scalars), in order.
    pub real_blocks: Vec<usize>,
    /// Number of poles of the para-skew fits `Fᵢ` (shared by all real blocks).
    pub order: usize,
    /// Those poles' magnitudes `a_p` (poles at `−a_p`, rad/s).
    pub poles: Vec<f64>,
    /// Largest `|Γ̂ − Γ|/√(1 + Γ²)` over the grid and the real blocks, Γ the (recentred) LMI
    /// data: to first order the change of σ̄ of the scaled matrix caused by replacing the
    /// data by the fit. The projections of `fit_g_step` move the fit away from the data
    /// where the data have slack, so this measures the distance, not the loss; the loss is
    /// `scaled_peak` (and `scaled_norm`).
    pub max_scaled_error: f64,
    /// Largest weighted error of the G fit (weights `(1 + Γ²)^(−1/2)·(μ/β)^p`).
    pub max_weighted_error: f64,
    /// Order of each real block's H fit.
    pub h_orders: Vec<usize>,
    /// Largest log-magnitude error of the H fits (nepers).
    pub h_max_log_error: f64,
    /// Whether every H fit is stable and minimum phase (poles and zeros in the open left
    /// half plane).
    pub h_minimum_phase: bool,
    /// Largest `|Γ̂|` on the grid of the H fits (the μ grid extended by
    /// [`tol::MUSYN_MIXED_H_EXTEND_DECADES`]; enters `certified_mu`).
    pub gamma_max: f64,
    /// `max_ω σ̄(F_l(P̃, K)(jω))` of the controller whose sweep gave the data, on the scaled
    /// plant built from these fits: ≤ 1 when the fitted (D, G) still certify μ ≤ β for that
    /// controller (the data do, by construction); above 1 by the combined fit error.
    pub scaled_peak: f64,
    /// `‖F_l(P̃, K)‖∞` of the same loop (all frequencies): well above `scaled_peak` when the
    /// fits misbehave off the grid.
    pub scaled_norm: f64,
    /// Where that norm peaks (rad/s).
    pub scaled_norm_frequency: f64,
    /// Grid points whose LMI scalings were replaced by recentred ones (`recentre`'s
    /// documentation: the LMI's (D, G) were unbounded-looking, |Γ| above
    /// [`tol::MUSYN_MIXED_GAMMA_CAP`]).
    pub recentred_points: usize,
    /// Seconds spent in the G and H fits and the check.
    pub seconds: f64,
    /// The trials of the K-step's β search (`beta_search`, with
    /// `MusynOptions::mixed_beta_search`), in order; empty without it.
    pub beta_trials: Vec<BetaTrial>,
}

/// The G scalings fitted for the next K-step.
#[derive(Debug, Clone)]
pub(crate) struct GStep {
    pub(crate) fit: GFit,
    pub(crate) h: Vec<ScalarFit>,
    pub(crate) record: GFitRecord,
}

/// Per frequency, `G̃ᵢ(ω) = gᵢ/dᵢ²` of every real block (β-free: Γ = G̃/β), as fitted.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct GData {
    /// `values[i][k]`: real block i (in structure order among the real blocks), frequency k.
    pub(crate) values: Vec<Vec<f64>>,
    /// Points recentred by [`recentre`].
    pub(crate) recentred: usize,
}

/// Refuses structures the (D, G)-K iteration cannot scale: a repeated real scalar (k > 1)
/// has full k×k D and G blocks that need not commute, so the σ̄ form with scalar filters does
/// not apply.
///
/// # Errors
/// [`SynthError::MixedRepeatedReal`] naming the block and its size.
pub fn check_mixed_structure(s: &BlockStructure) -> Result<()> {
    for (index, b) in s.blocks().iter().enumerate() {
        if let Block::RepeatedReal { size } = *b
            && size > 1
        {
            return Err(SynthError::MixedRepeatedReal { block: index, size });
        }
    }
    Ok(())
}

fn real_blocks(s: &BlockStructure) -> Vec<usize> {
    s.blocks().iter().enumerate().filter(|(_, b)| b.is_real()).map(|(i, _)| i).collect()
}

/// The scaled matrix of the σ̄ form,
/// $$Y = \bigl(D_l M D_r^{-1}/\beta - j\Gamma\bigr)(I + \Gamma^2)^{-1/2},\qquad
///   \Gamma = D_r^{-1}\hat G D_l^{-1}/\beta \ \text{(placed like M's blocks)},$$
/// with `σ̄(Y) ≤ 1` iff `Mᴴ D_l² M + j(ĜM − MᴴĜ) ⪯ β² D_r²` (module documentation).
///
/// # Arguments
/// * `m` — the (Σ cᵢ)×(Σ rᵢ) matrix; `d`, `g` — scalings of the structure (real blocks
///   non-repeated); `beta > 0`.
///
/// # Errors
/// [`SynthError::MixedRepeatedReal`] for a repeated real block; [`SynthError::Dscale`] when
/// M does not fit the structure or `g` is of another structure;
/// [`SynthError::InvalidArgument`] for β ≤ 0 or non-finite.
pub fn mixed_scaled_matrix(
    m: MatRef<'_, c64>,
    d: &Scalings,
    g: &GScalings,
    beta: f64,
) -> Result<Mat<c64>> {
    let s = d.structure();
    check_mixed_structure(s)?;
    if !(beta.is_finite() && beta > 0.0) {
        return Err(SynthError::InvalidArgument {
            what: "beta",
            detail: format!("must be finite and > 0, got {beta}"),
        });
    }
    if g.blocks().len() != s.blocks().len() {
        return Err(SynthError::Dscale(dscale::DscaleError::ScalingCount {
            got: g.blocks().len(),
            need: s.blocks().len(),
        }));
    }
    let n = d.apply(m)?;
    let mut y = Mat::from_fn(n.nrows(), n.ncols(), |i, j| n[(i, j)] / beta);
    let offs = s.offsets();
    let mut hdiag = vec![1.0; n.ncols()];
    for (bi, gb) in g.blocks().iter().enumerate() {
        if let Some(gb) = gb {
            let (ro, co) = offs[bi];
            let dd = d.blocks()[bi][(0, 0)].norm();
            let gamma = gb[(0, 0)].re / (dd * dd) / beta;
            y[(co, ro)] -= c64::new(0.0, gamma);
            hdiag[ro] = 1.0 / (1.0 + gamma * gamma).sqrt();
        }
    }
    Ok(Mat::from_fn(y.nrows(), y.ncols(), |i, j| y[(i, j)] * hdiag[j]))
}

/// The μ bound that a K-step's `‖F_l(P̃, K)‖∞ ≤ γ` certifies through the σ̄ form (exact fits):
/// `β·√(γ² + max(0, γ² − 1)·Γ̂²_max)` (≤ βγ when γ ≤ 1).
pub(crate) fn certified_mu(gamma: f64, rec: &GFitRecord) -> f64 {
    let g = gamma * rec.h_max_log_error.exp();
    rec.beta * (g * g + (g * g - 1.0).max(0.0) * rec.gamma_max * rec.gamma_max).sqrt()
}

/// `G̃ = g/d²` per real block and frequency from a mixed sweep's scalings.
pub(crate) fn g_data(s: &BlockStructure, d: &[Scalings], g: &[Option<GScalings>]) -> Result<GData> {
    if d.len() != g.len() {
        return Err(SynthError::InvalidArgument {
            what: "G scalings",
            detail: format!("{} D scalings but {} G scalings", d.len(), g.len()),
        });
    }
    let reals = real_blocks(s);
    let mut values = vec![Vec::with_capacity(d.len()); reals.len()];
    for (k, (dk, gk)) in d.iter().zip(g).enumerate() {
        for (i, &b) in reals.iter().enumerate() {
            let dd = dk.blocks()[b][(0, 0)].norm();
            let gg = gk.as_ref().and_then(|g| g.blocks()[b].as_ref()).map_or(0.0, |g| g[(0, 0)].re);
            let v = gg / (dd * dd);
            if !v.is_finite() {
                return Err(SynthError::InvalidArgument {
                    what: "G scalings",
                    detail: format!("frequency {k}, block {b}: g/d² = {v} (d = {dd}, g = {gg})"),
                });
            }
            values[i].push(v);
        }
    }
    Ok(GData { values, recentred: 0 })
}

/// The damped G data `(1 − α)·G̃_anchor + α·G̃_target` (`None` as anchor is G = 0).
pub(crate) fn blend_g(anchor: Option<&GData>, target: &GData, alpha: f64) -> Result<GData> {
    let Some(a) = anchor else {
        return Ok(GData {
            values: target.values.iter().map(|v| v.iter().map(|x| alpha * x).collect()).collect(),
            recentred: target.recentred,
        });
    };
    if a.values.len() != target.values.len()
        || a.values.iter().zip(&target.values).any(|(x, y)| x.len() != y.len())
    {
        return Err(SynthError::InvalidArgument {
            what: "G scalings",
            detail: format!(
                "anchor G data for {} blocks, target for {}, on grids that differ",
                a.values.len(),
                target.values.len()
            ),
        });
    }
    Ok(GData {
        recentred: target.recentred,
        values: a
            .values
            .iter()
            .zip(&target.values)
            .map(|(x, y)| x.iter().zip(y).map(|(x, y)| (1.0 - alpha) * x + alpha * y).collect())
            .collect(),
    })
}

/// σ̄ of the σ̄ form for `N = D M D⁻¹` already scaled and Γ on the real blocks.
fn sigma_form(n: &Mat<c64>, beta: f64, at: &[(usize, usize)], gamma: &[f64]) -> f64 {
    let mut y = Mat::from_fn(n.nrows(), n.ncols(), |i, j| n[(i, j)] / beta);
    let mut h = vec![1.0; n.ncols()];
    for (&(ro, co), &g) in at.iter().zip(gamma) {
        y[(co, ro)] -= c64::new(0.0, g);
        h[ro] = 1.0 / (1.0 + g * g).sqrt();
    }
    let y = Mat::from_fn(y.nrows(), y.ncols(), |i, j| y[(i, j)] * h[j]);
    y.singular_values().ok().and_then(|s| s.first().copied()).unwrap_or(f64::INFINITY)
}

/// `d` with block b multiplied by `e^{x_b}` for every block but the last.
fn multiplied(s: &BlockStructure, d: &Scalings, x: &[f64]) -> Result<Scalings> {
    let nb = d.blocks().len();
    let blocks: Vec<Mat<c64>> = d
        .blocks()
        .iter()
        .enumerate()
        .map(|(b, db)| {
            let f = if b + 1 < nb { x[b].exp() } else { 1.0 };
            Mat::from_fn(db.nrows(), db.ncols(), |i, j| db[(i, j)] * f)
        })
        .collect();
    Ok(Scalings::from_blocks(s, blocks)?)
}

/// Nelder–Mead simplex minimisation of `f` from `x0` (Nelder & Mead 1965, the standard
/// coefficients 1, 2, ½, ½), stopped when `f ≤ stop` or after `max_evals` evaluations.
fn nelder_mead(
    f: &dyn Fn(&[f64]) -> f64,
    x0: &[f64],
    step: f64,
    stop: f64,
    max_evals: usize,
) -> (Vec<f64>, f64) {
    let n = x0.len();
    let f0 = f(x0);
    if f0 <= stop {
        return (x0.to_vec(), f0);
    }
    let mut pts: Vec<(Vec<f64>, f64)> = Vec::with_capacity(n + 1);
    pts.push((x0.to_vec(), f0));
    for i in 0..n {
        let mut x = x0.to_vec();
        x[i] += step;
        let v = f(&x);
        pts.push((x, v));
    }
    let mut evals = n + 1;
    while evals < max_evals {
        pts.sort_by(|a, b| a.1.total_cmp(&b.1));
        if pts[0].1 <= stop || n == 0 {
            break;
        }
        let centroid: Vec<f64> =
            (0..n).map(|j| pts[..n].iter().map(|p| p.0[j]).sum::<f64>() / n as f64).collect();
        let worst = pts[n].clone();
        let along = |t: f64| -> Vec<f64> {
            centroid.iter().zip(&worst.0).map(|(c, w)| c + t * (c - w)).collect()
        };
        let xr = along(1.0);
        let fr = f(&xr);
        evals += 1;
        if fr < pts[0].1 {
            let xe = along(2.0);
            let fe = f(&xe);
            evals += 1;
            pts[n] = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < pts[n - 1].1 {
            pts[n] = (xr, fr);
        } else {
            let xc = if fr < worst.1 { along(0.5) } else { along(-0.5) };
            let fc = f(&xc);
            evals += 1;
            if fc < worst.1.min(fr) {
                pts[n] = (xc, fc);
            } else {
                // Shrink towards the best point.
                let best = pts[0].0.clone();
                for p in pts.iter_mut().skip(1) {
                    p.0 = best.iter().zip(&p.0).map(|(b, x)| b + 0.5 * (x - b)).collect();
                    p.1 = f(&p.0);
                }
                evals += n;
            }
        }
    }
    pts.sort_by(|a, b| a.1.total_cmp(&b.1));
    pts.swap_remove(0)
}

/// The scalings of a mixed sweep, with the points whose LMI solution is unbounded-looking
/// replaced: D data and `G̃ = βΓ` per frequency.
///
/// Where real μ is far below complex μ the LMI's optimum is approached only as (D, G) → ∞
/// (|Γ| of 10⁵ measured on a spring–mass–damper), values no low-order rational fit can
/// follow and which are not needed: at β any (D, Γ) with σ̄ of the σ̄ form ≤ 1 will do. At
/// such a point (max |Γ| > [`tol::MUSYN_MIXED_GAMMA_CAP`]) a bounded pair is searched from
/// the complex D bound's scalings and Γ = 0 by Nelder–Mead on `σ̄(Y(D, Γ)) + ρ‖Γ‖²`
/// ([`tol::MUSYN_MIXED_RECENTRE_PENALTY`]), stopped once σ̄ ≤ (μ̄ + κ(β − μ̄))/β (κ =
/// [`tol::MUSYN_MIXED_RECENTRE_SLACK`]); it replaces the LMI's pair if its σ̄ is at most
/// `max(`[`tol::MUSYN_MIXED_RECENTRE_FEASIBLE`]`, (μ̄/β)·(1 +`
/// [`tol::MUSYN_MIXED_RECENTRE_LOSS`]`))`, i.e. it still certifies μ < β there (or almost
/// the same bound at the peak). The reported μ is not affected (it is the sweep's).
pub(crate) fn recentre(
    p: &MusynProblem<'_>,
    controller: &Ss,
    sweep: &mu::MuSweep,
) -> Result<(Vec<Scalings>, GData)> {
    let s = p.structure;
    let mut gd = g_data(s, &sweep.d, &sweep.g)?;
    let beta = sweep.peak_upper;
    let mut d_out = sweep.d.clone();
    if !(beta.is_finite() && beta > 0.0) {
        return Ok((d_out, gd));
    }
    let reals = real_blocks(s);
    let offs = s.offsets();
    let at: Vec<(usize, usize)> = reals.iter().map(|&b| offs[b]).collect();
    let cl = lft_lower(p.plant, controller, p.nmeas, p.ncon)?;
    let m = freqresp(&cl, &sweep.omega)?;
    let nb = s.blocks().len();
    for (k, mk) in m.values.iter().enumerate() {
        let gmax = gd.values.iter().map(|v| v[k].abs() / beta).fold(0.0_f64, f64::max);
        if gmax <= tol::MUSYN_MIXED_GAMMA_CAP {
            continue;
        }
        let mu_k = sweep.upper[k];
        let fast = dscale::upper_bound_fast(mk.as_ref(), s, &dscale::FastOptions::default())?;
        let d0 = fast.d;
        // Variables: log multipliers of blocks 0..nb−1 (the last fixed), then Γ.
        let scaled = |x: &[f64]| -> Option<Mat<c64>> {
            multiplied(s, &d0, x).ok().and_then(|d| d.apply(mk.as_ref()).ok())
        };
        let sig = |x: &[f64]| -> f64 {
            scaled(x).map_or(f64::INFINITY, |n| sigma_form(&n, beta, &at, &x[nb - 1..]))
        };
        let obj = |x: &[f64]| -> f64 {
            let pen: f64 = x[nb - 1..].iter().map(|g| g * g).sum();
            sig(x) + tol::MUSYN_MIXED_RECENTRE_PENALTY * pen
        };
        let target = (mu_k + tol::MUSYN_MIXED_RECENTRE_SLACK * (beta - mu_k).max(0.0)) / beta;
        let x0 = vec![0.0; nb - 1 + reals.len()];
        let (x, _) = nelder_mead(
            &obj,
            &x0,
            tol::MUSYN_MIXED_RECENTRE_STEP,
            target,
            tol::MUSYN_MIXED_RECENTRE_EVALS,
        );
        let accept = tol::MUSYN_MIXED_RECENTRE_FEASIBLE
            .max(mu_k / beta * (1.0 + tol::MUSYN_MIXED_RECENTRE_LOSS));
        if sig(&x) <= accept {
            d_out[k] = multiplied(s, &d0, &x)?;
            for (i, v) in gd.values.iter_mut().enumerate() {
                v[k] = x[nb - 1 + i] * beta;
            }
            gd.recentred += 1;
        }
    }
    Ok((d_out, gd))
}

/// The G-step: fits F (para-skew) and H for β from the (recentred) data, and checks the
/// fits on the scaled plant with `controller` (the one whose sweep gave the data).
///
/// The G fit alternates with projections (a few rounds, [`tol::MUSYN_MIXED_PROJECTION_ROUNDS`]):
/// at each frequency the set of Γ with `σ̄((N/β − jΓ)(I + Γ²)^(−1/2)) ≤ τ` (N from the data D)
/// is convex (it is the LMI's feasible set in G for that D), and it contains the data; the
/// fitted Γ̂(ω) is replaced by the last point of the segment data → Γ̂(ω) inside it (bisection,
/// τ = σ̄₀ + κ(1 − σ̄₀), κ = [`tol::MUSYN_MIXED_PROJECTION_SLACK`]), and the fit is repeated
/// on those points. The data of the optimal LMI pair are one feasible Γ among many; the
/// projections find one a low-order rational Γ̂ can follow.
pub(crate) fn fit_g_step(
    p: &MusynProblem<'_>,
    omega: &[f64],
    d_data: &[Scalings],
    data: &GData,
    mu: &[f64],
    beta: f64,
    d: Option<&DFit>,
    controller: &Ss,
    fit_opts: &FitOptions,
) -> Result<GStep> {
    let t0 = std::time::Instant::now();
    if !(beta.is_finite() && beta > 0.0) {
        return Err(SynthError::InvalidArgument {
            what: "beta",
            detail: format!("the mixed μ peak is {beta}; it must be finite and > 0"),
        });
    }
    if mu.len() != omega.len()
        || d_data.len() != omega.len()
        || data.values.iter().any(|v| v.len() != omega.len())
    {
        return Err(SynthError::InvalidArgument {
            what: "G scalings",
            detail: format!("{} μ values and G data for {} frequencies", mu.len(), omega.len()),
        });
    }
    let reals = real_blocks(p.structure);
    let gamma: Vec<Vec<f64>> =
        data.values.iter().map(|v| v.iter().map(|x| x / beta).collect()).collect();
    let weights: Vec<Vec<f64>> = gamma
        .iter()
        .map(|g| {
            g.iter()
                .zip(mu)
                .map(|(g, m)| {
                    (m / beta).clamp(0.0, 1.0).powf(tol::MUSYN_MIXED_WEIGHT_POWER)
                        / (1.0 + g * g).sqrt()
                })
                .collect()
        })
        .collect();
    let gopts = GFitOptions {
        max_order: tol::MUSYN_MIXED_G_MAX_ORDER,
        fixed: false,
        accept: tol::MUSYN_MIXED_G_ACCEPT,
    };
    // Alternating projections: the fit's Γ̂(ω) is pulled back, on the segment from the
    // data (feasible at β with the data D) towards it, to the last point that keeps σ̄ of
    // the σ̄ form within the point's target, and the fit repeated on those points.
    let cl0 = lft_lower(p.plant, controller, p.nmeas, p.ncon)?;
    let m0 = freqresp(&cl0, omega)?;
    let offs = p.structure.offsets();
    let at: Vec<(usize, usize)> = reals.iter().map(|&b| offs[b]).collect();
    let ns: Vec<Mat<c64>> = m0
        .values
        .iter()
        .zip(d_data)
        .map(|(m, d)| d.apply(m.as_ref()))
        .collect::<std::result::Result<_, _>>()?;
    let at_k = |g: &[Vec<f64>], k: usize| -> Vec<f64> { g.iter().map(|v| v[k]).collect() };
    let targets: Vec<f64> = (0..omega.len())
        .map(|k| {
            let s0 = sigma_form(&ns[k], beta, &at, &at_k(&gamma, k));
            if s0 < 1.0 { s0 + tol::MUSYN_MIXED_PROJECTION_SLACK * (1.0 - s0) } else { s0 }
        })
        .collect();
    let mut target_data = gamma.clone();
    let mut fit = fit_para_skew(omega, &target_data, &weights, &gopts)?;
    for _ in 0..tol::MUSYN_MIXED_PROJECTION_ROUNDS {
        let mut moved = false;
        for k in 0..omega.len() {
            let g0 = at_k(&gamma, k);
            let g1: Vec<f64> = (0..reals.len())
                .map(|i| fit.gamma(i, omega[k]))
                .collect::<std::result::Result<_, _>>()?;
            let point =
                |t: f64| -> Vec<f64> { g0.iter().zip(&g1).map(|(a, b)| a + t * (b - a)).collect() };
            let ok = |t: f64| sigma_form(&ns[k], beta, &at, &point(t)) <= targets[k];
            let t = if ok(1.0) {
                1.0
            } else {
                let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                for _ in 0..tol::MUSYN_MIXED_PROJECTION_STEPS {
                    let mid = 0.5 * (lo + hi);
                    if ok(mid) { lo = mid } else { hi = mid }
                }
                moved = true;
                lo
            };
            for (i, v) in point(t).into_iter().enumerate() {
                target_data[i][k] = v;
            }
        }
        if !moved {
            break;
        }
        fit = fit_para_skew(omega, &target_data, &weights, &gopts)?;
    }
    // H of the fitted Γ̂ (known everywhere), on the grid with the μ-curve allowance of the
    // D fits' weighted variant, and beyond it, where the fit's poles may still make Γ̂
    // large, without allowance: an H that flattens beyond the grid while Γ̂ grows would
    // make |Γ̂·H| ≫ 1 there and the K-step's norm peak off the grid.
    // A dense grid: Γ̂ is known between the μ grid's points too, and with poles inside a
    // grid cell it may vary faster than the grid resolves. μ is interpolated in ln ω.
    let mut sorted: Vec<(f64, f64)> = omega.iter().copied().zip(mu.iter().copied()).collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (sorted[0].0, sorted[sorted.len() - 1].0);
    let (l0, l1) = (
        lo.log10() - tol::MUSYN_MIXED_H_EXTEND_DECADES,
        hi.log10() + tol::MUSYN_MIXED_H_EXTEND_DECADES,
    );
    let npts = ((l1 - l0) * tol::MUSYN_MIXED_H_POINTS_PER_DECADE as f64).ceil() as usize + 1;
    let h_omega: Vec<f64> =
        (0..npts).map(|k| 10f64.powf(l0 + (l1 - l0) * k as f64 / (npts - 1) as f64)).collect();
    let floor = beta * tol::MUSYN_MIXED_MU_FLOOR;
    let h_mu: Vec<f64> = h_omega
        .iter()
        .map(|&w| {
            if w < lo || w > hi {
                return beta;
            }
            let j = sorted.partition_point(|x| x.0 <= w).clamp(1, sorted.len() - 1);
            let ((w0, m0), (w1, m1)) = (sorted[j - 1], sorted[j]);
            let t = if w1 > w0 { (w.ln() - w0.ln()) / (w1.ln() - w0.ln()) } else { 0.0 };
            ((1.0 - t) * m0 + t * m1).max(floor)
        })
        .collect();
    let mut h = Vec::with_capacity(reals.len());
    let mut gamma_max = 0.0_f64;
    for i in 0..reals.len() {
        let gh: Vec<f64> =
            h_omega.iter().map(|&w| fit.gamma(i, w)).collect::<std::result::Result<_, _>>()?;
        gamma_max = gh.iter().fold(gamma_max, |m, v| m.max(v.abs()));
        h.push(fit_h_magnitude(&h_omega, &gh, Some(&h_mu), fit_opts)?);
    }
    let h_minimum_phase =
        h.iter().all(|f| f.poles.iter().chain(&f.zeros).all(|z| z.re < 0.0) && f.gain > 0.0);
    let mut record = GFitRecord {
        beta,
        real_blocks: reals,
        order: fit.order,
        poles: fit.poles.clone(),
        max_scaled_error: fit.max_scaled_error.iter().copied().fold(0.0, f64::max),
        max_weighted_error: fit.max_weighted_error.iter().copied().fold(0.0, f64::max),
        h_orders: h.iter().map(|f| f.order).collect(),
        h_max_log_error: h.iter().map(|f| f.max_log_error).fold(0.0, f64::max),
        h_minimum_phase,
        gamma_max,
        scaled_peak: f64::NAN,
        scaled_norm: f64::NAN,
        scaled_norm_frequency: f64::NAN,
        recentred_points: data.recentred,
        seconds: 0.0,
        beta_trials: Vec::new(),
    };
    let mut step = GStep { fit, h, record: record.clone() };
    // The check: the scaled plant's closed loop with the controller of the data.
    let scaled = mixed_scaled_plant(p, d, &step)?;
    let cl = lft_lower(&scaled, controller, p.nmeas, p.ncon)?;
    let r = freqresp(&cl, omega)?;
    let mut peak = 0.0_f64;
    for v in &r.values {
        let sv = v.singular_values().map_err(|_| SynthError::InvalidArgument {
            what: "scaled closed loop",
            detail: "SVD did not converge".into(),
        })?;
        peak = peak.max(sv.first().copied().unwrap_or(0.0));
    }
    record.scaled_peak = peak;
    let norm = statespace::norm::hinfnorm(&cl, tol::MUSYN_MIXED_NORM_REL_TOL)?;
    record.scaled_norm = norm.norm;
    record.scaled_norm_frequency = norm.peak_frequency;
    record.seconds = t0.elapsed().as_secs_f64();
    step.record = record;
    Ok(step)
}

/// The scaled plant of a (D, G)-K step (module documentation): inputs and outputs as P's.
pub(crate) fn mixed_scaled_plant(p: &MusynProblem<'_>, d: Option<&DFit>, g: &GStep) -> Result<Ss> {
    let s = p.structure;
    let (nr, nc) = (s.delta_rows(), s.delta_cols());
    let (nu, ny) = (p.plant.ninputs(), p.plant.noutputs());
    let offs = s.offsets();
    let beta = g.record.beta;
    let eye = |n: usize| Ss::gain(Mat::identity(n, n));
    // H on the real blocks' inputs, 1 elsewhere.
    let mut h_sys: Vec<Ss> = Vec::with_capacity(nr);
    let mut next_real = 0;
    for (bi, blk) in s.blocks().iter().enumerate() {
        if blk.is_real() {
            h_sys.push(g.h[next_real].system.clone());
            next_real += 1;
        } else {
            h_sys.push(eye(blk.rows()));
        }
        debug_assert_eq!(offs[bi].0, h_sys.iter().map(Ss::ninputs).sum::<usize>() - blk.rows());
    }
    let mut hs: Vec<&Ss> = h_sys.iter().collect();
    let id_u = eye(p.ncon);
    hs.push(&id_u);
    let h_ext = append(&hs)?;
    // D_r⁻¹·b on the Δ inputs; D_l/β on the Δ outputs.
    let b = g.fit.allpass(nr)?;
    let (d_in, d_out) = match d {
        Some(d) => (
            series(&b, &d.right_inverse)?,
            scale_output(&d.system, (Mat::<f64>::identity(nc, nc) / beta).as_ref())?,
        ),
        None => (b, Ss::gain(Mat::<f64>::identity(nc, nc) / beta)),
    };
    let w_in = append(&[&d_in, &id_u])?;
    let id_y = eye(p.nmeas);
    let w_out = append(&[&d_out, &id_y])?;
    let scaled = series(&series(&w_in, p.plant)?, &w_out)?;
    // −T_i from real block i's input to its output.
    let nreal = g.h.len();
    let with_t = if g.fit.order > 0 && nreal > 0 {
        let ts: Vec<Ss> =
            (0..nreal).map(|i| g.fit.skew_system(i)).collect::<std::result::Result<_, _>>()?;
        let tr: Vec<&Ss> = ts.iter().collect();
        let t = append(&tr)?;
        let mut sel_in = Mat::<f64>::zeros(nreal, nu);
        let mut sel_out = Mat::<f64>::zeros(ny, nreal);
        for (i, &bi) in g.record.real_blocks.iter().enumerate() {
            let (ro, co) = offs[bi];
            sel_in[(i, ro)] = 1.0;
            sel_out[(co, i)] = -1.0;
        }
        let e = scale_output(&scale_input(&t, sel_in.as_ref())?, sel_out.as_ref())?;
        parallel(&scaled, &e)?
    } else {
        scaled
    };
    let out = series(&h_ext, &with_t)?;
    Ok(out)
}

/// One trial of the β search of the mixed K-step (`beta_search`).
#[derive(Debug, Clone, PartialEq)]
pub struct BetaTrial {
    /// The trial β (the G and H fits, and the 1/β on the D-scaled channels, are at this β).
    pub beta: f64,
    /// γ of the γ-minimising `hinfsyn` on P̃(β) (`∞` when the fit or the synthesis failed).
    pub gamma: f64,
    /// `γ ≤ 1`: the scaled plant at this β admits `‖F_l(P̃(β), K)‖∞ ≤ 1`.
    pub feasible: bool,
    /// `β·γ`: the β at which γ would be 1 if P̃(β) depended on β only through the factor
    /// 1/β on the D-scaled channels (the next trial's guess; ≤ the μ bound γ certifies,
    /// `certified_mu`, when γ ≤ 1 and the H fits are exact).
    pub implied_beta: f64,
}

/// The fit inputs of a G-step, kept to refit at another β.
pub(crate) struct GStepInputs<'a> {
    pub(crate) omega: &'a [f64],
    pub(crate) d_data: &'a [Scalings],
    pub(crate) data: &'a GData,
    pub(crate) mu: &'a [f64],
    pub(crate) d: Option<&'a DFit>,
    pub(crate) controller: &'a Ss,
    pub(crate) fit_opts: &'a FitOptions,
}

/// The β iteration of Young's (D, G)-K K-step: the smallest β for which the scaled plant
/// P̃(β) admits `‖F_l(P̃(β), K)‖∞ ≤ 1`, searched from the G-step `first` (at β₀, the
/// sweep's peak) and returned as the G-step at that β, its trials in
/// [`GFitRecord::beta_trials`].
///
/// P̃ depends on β not only through the factor 1/β on the D-scaled channels: Γ = G̃/β enters
/// the filters H = (I + Γ²)^(−1/2) and F (jΓ̂ = F − F~), so every trial refits G and H at its
/// β ([`fit_g_step`]; D and the G data G̃ = g/d² are β-free) and runs one γ-minimising
/// `hinfsyn`; γ ≤ 1 decides feasibility.
///
/// # Method
/// A safeguarded secant-type search on the bracket `[β_lo, β_hi]` (largest infeasible,
/// smallest feasible trial): the next trial is the β the last trial's γ implies, β·γ (exact
/// if P̃ depended on β only through the factor 1/β, so that γ ∝ 1/β), kept
/// [`tol::MUSYN_MIXED_BETA_SAFEGUARD`] of the bracket inside it, else the geometric midpoint.
/// Stops when `β_hi − β_lo ≤` [`tol::MUSYN_MIXED_BETA_REL_TOL`]`·β_hi`, when the implied β
/// is within that tolerance of `β_hi` (no lower β is predicted), or after
/// [`tol::MUSYN_MIXED_BETA_MAX_TRIALS`] trials. The search only goes down from the peak: if
/// β₀ itself is infeasible (γ > 1) the G-step at β₀ is returned unchanged (the K-step then
/// minimises γ > 1 there, as without the search; measured: searching upwards gave worse
/// controllers).
///
/// # Errors
/// Those of `hinfsyn` and [`fit_g_step`] are not errors here: a trial whose fit or
/// synthesis fails counts as infeasible (γ = ∞). None is returned; the signature keeps
/// [`Result`] for the plant interconnections.
pub(crate) fn beta_search(
    p: &MusynProblem<'_>,
    inputs: &GStepInputs<'_>,
    first: GStep,
    hinf_opts: &crate::hinf::HinfOptions,
) -> Result<GStep> {
    let rtol = tol::MUSYN_MIXED_BETA_REL_TOL;
    let trial = |g: &GStep| -> Result<BetaTrial> {
        let beta = g.record.beta;
        let plant = mixed_scaled_plant(p, inputs.d, g)?;
        let problem = crate::hinf::HinfProblem { plant: &plant, nmeas: p.nmeas, ncon: p.ncon };
        let gamma = crate::hinf::hinfsyn(&problem, hinf_opts).map_or(f64::INFINITY, |h| h.gamma);
        let implied = if gamma.is_finite() { beta * gamma } else { f64::NAN };
        Ok(BetaTrial { beta, gamma, feasible: gamma <= 1.0, implied_beta: implied })
    };
    let refit = |beta: f64| -> Option<GStep> {
        fit_g_step(
            p,
            inputs.omega,
            inputs.d_data,
            inputs.data,
            inputs.mu,
            beta,
            inputs.d,
            inputs.controller,
            inputs.fit_opts,
        )
        .ok()
    };
    let mut trials: Vec<BetaTrial> = Vec::new();
    // The smallest feasible trial's G-step, the largest infeasible β, and the infeasible
    // trial of lowest implied β (the fallback).
    let mut hi: Option<GStep> = None;
    let mut lo: Option<f64> = None;
    let mut fallback: Option<(f64, GStep)> = None;
    let mut beta = first.record.beta;
    let mut current = Some(first);
    loop {
        let t = match &current {
            Some(g) => trial(g)?,
            None => {
                BetaTrial { beta, gamma: f64::INFINITY, feasible: false, implied_beta: f64::NAN }
            }
        };
        trials.push(t.clone());
        match current.take() {
            Some(g) if t.feasible => {
                if hi.as_ref().is_none_or(|h| g.record.beta < h.record.beta) {
                    hi = Some(g);
                }
            }
            other => {
                lo = Some(lo.map_or(t.beta, |l| l.max(t.beta)));
                if let Some(g) = other
                    && fallback.as_ref().is_none_or(|(b, _)| t.implied_beta < *b)
                {
                    fallback = Some((t.implied_beta, g));
                }
            }
        }
        if trials.len() > tol::MUSYN_MIXED_BETA_MAX_TRIALS {
            break;
        }
        let guess = t.implied_beta;
        let next = match (lo, hi.as_ref().map(|h| h.record.beta)) {
            (Some(l), Some(h)) => {
                // Converged, or an inverted bracket (the fits make feasibility
                // non-monotone in β): stop either way.
                if h - l <= rtol * h {
                    break;
                }
                let w = h - l;
                let inner = l + tol::MUSYN_MIXED_BETA_SAFEGUARD * w
                    ..=h - tol::MUSYN_MIXED_BETA_SAFEGUARD * w;
                if inner.contains(&guess) { guess } else { (l * h).sqrt() }
            }
            // Only feasible trials: the implied β is below them (γ ≤ 1); stop when it
            // predicts no gain beyond the tolerance.
            (None, Some(h)) if guess.is_finite() && guess < h * (1.0 - rtol) => guess,
            (None, Some(_)) => break,
            // The sweep's peak itself is infeasible (γ > 1 there: the fits lose more than
            // the K-step gains): no search upwards. A larger β shrinks Γ = G̃/β and loosens
            // the problem the K-step solves; on the spring–mass–damper that gave a worse
            // controller (mixed μ 0.63 against 0.54 at the peak with γ = 1.38), so the
            // G-step at the peak is kept and the K-step minimises γ > 1 there.
            (Some(_), None) | (None, None) => break,
        };
        if !(next.is_finite() && next > 0.0) {
            break;
        }
        beta = next;
        current = refit(next);
    }
    let chosen = match (hi, fallback) {
        (Some(h), _) => h,
        (None, Some((_, f))) => f,
        // Unreachable in practice: the first trial is either feasible or the fallback.
        (None, None) => {
            return Err(SynthError::InvalidArgument {
                what: "beta search",
                detail: "no G-step survived the search".into(),
            });
        }
    };
    let mut out = chosen;
    out.record.beta_trials = trials;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dscale::{LmiOptions, upper_bound_lmi};
    use proptest::prelude::*;
    use testkit::strategies::{random_cmat as cmat, random_mat, rng};

    fn sigma_max(m: &Mat<c64>) -> f64 {
        m.singular_values().unwrap()[0]
    }

    fn structure() -> BlockStructure {
        BlockStructure::new(vec![
            Block::RepeatedReal { size: 1 },
            Block::Full { rows: 1, cols: 1 },
            Block::RepeatedReal { size: 1 },
            Block::Full { rows: 2, cols: 1 },
        ])
        .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]

        /// σ̄(Y) ≤ 1 at β exactly when the LMI certificate of (D, G) is ≤ β: checked at the
        /// LMI optimum's (D, G) and at random (D, G), on both sides of the certified β.
        #[test]
        fn sigma_form_equals_the_lmi_feasibility(seed in 0u64..1_000_000, scale in 0.1f64..10.0) {
            let s = structure();
            let m = cmat(seed, s.delta_cols(), s.delta_rows());
            let lmi = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
            let g = lmi.g.clone().unwrap();
            // A random (D, G) pair too.
            let mut r = rng(seed ^ 0x5eed);
            let v = random_mat(&mut r, 6, 1);
            let c = |x: f64| Mat::from_fn(1, 1, |_, _| c64::new(x, 0.0));
            let d2 = Scalings::from_blocks(&s, (0..4).map(|i| c((v[(i, 0)]).exp())).collect()).unwrap();
            let g2 = GScalings::from_blocks(&s, vec![Some(c(scale * v[(4, 0)])), None, Some(c(v[(5, 0)] / scale)), None]).unwrap();
            for (d, g) in [(&lmi.d, &g), (&d2, &g2)] {
                let beta = dscale::certify(m.as_ref(), d, Some(g)).unwrap();
                prop_assume!(beta > 1e-6);
                let above = sigma_max(&mixed_scaled_matrix(m.as_ref(), d, g, beta * (1.0 + 1e-6)).unwrap());
                let below = sigma_max(&mixed_scaled_matrix(m.as_ref(), d, g, beta * (1.0 - 1e-3)).unwrap());
                prop_assert!(above <= 1.0 + 1e-9, "σ̄ = {above} above β = {beta}");
                prop_assert!(below > 1.0, "σ̄ = {below} below β = {beta}");
            }
            // At the LMI optimum the σ̄ form is ≈ 1 and the mixed bound ≤ the complex one.
            let at = sigma_max(&mixed_scaled_matrix(m.as_ref(), &lmi.d, &g, lmi.bound).unwrap());
            prop_assert!((at - 1.0).abs() < 1e-6, "σ̄ at the optimum = {at}");
        }
    }

    #[test]
    fn repeated_real_blocks_are_refused_with_the_block_and_size() {
        let s = BlockStructure::new(vec![
            Block::RepeatedReal { size: 2 },
            Block::Full { rows: 1, cols: 1 },
        ])
        .unwrap();
        let e = check_mixed_structure(&s).unwrap_err();
        assert_eq!(e, SynthError::MixedRepeatedReal { block: 0, size: 2 });
        assert!(e.to_string().contains("repeated 2 times"), "{e}");
        let m = cmat(1, 3, 3);
        let d = Scalings::identity(&s);
        let g = GScalings::zero(&s);
        assert!(mixed_scaled_matrix(m.as_ref(), &d, &g, 1.0).is_err());
        assert!(check_mixed_structure(&structure()).is_ok());
        let s1 = structure();
        let m1 = cmat(2, s1.delta_cols(), s1.delta_rows());
        let e =
            mixed_scaled_matrix(m1.as_ref(), &Scalings::identity(&s1), &GScalings::zero(&s1), 0.0)
                .unwrap_err();
        assert!(matches!(e, SynthError::InvalidArgument { what: "beta", .. }));
    }

    #[test]
    fn g_blend_is_linear_and_checks_sizes() {
        let a = GData { values: vec![vec![1.0, 2.0]], recentred: 0 };
        let t = GData { values: vec![vec![3.0, -2.0]], recentred: 0 };
        let m = blend_g(Some(&a), &t, 0.25).unwrap();
        assert_eq!(m.values, vec![vec![1.5, 1.0]]);
        assert_eq!(blend_g(None, &t, 0.5).unwrap().values, vec![vec![1.5, -1.0]]);
        let bad = GData { values: vec![vec![1.0]], recentred: 0 };
        assert!(blend_g(Some(&bad), &t, 0.5).is_err());
    }
}

#[cfg(test)]
mod plant_tests {
    use super::*;
    use crate::hinf::{HinfOptions, HinfProblem, hinfsyn};
    use statespace::freq::logspace;

    /// 2 states; inputs [u_r, w, u], outputs [y_r, z, y].
    fn plant() -> Ss {
        let m = |r: usize, c: usize, v: &[f64]| Mat::from_fn(r, c, |i, j| v[i * c + j]);
        Ss::new(
            m(2, 2, &[-1.0, 2.0, -3.0, -0.5]),
            m(2, 3, &[1.0, 0.0, 1.0, 0.5, 1.0, 0.0]),
            m(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            m(3, 3, &[0.1, 0.0, 0.5, 0.0, 0.0, 0.5, 0.0, 1.0, 0.0]),
        )
        .unwrap()
    }

    /// The β search on a small mixed plant: the returned G-step's β was found feasible
    /// (`hinfsyn` γ ≤ 1 on P̃(β), re-checked here), it is the smallest feasible trial, and
    /// either a trial within the relative tolerance below it was infeasible, or the search
    /// stopped by its documented rule (the implied β predicts no gain, or the trial budget).
    #[test]
    fn beta_search_returns_the_smallest_feasible_beta_within_the_tolerance() {
        let p = plant();
        let s = BlockStructure::from_matlab(&[[-1, 0], [1, 1]]).unwrap();
        let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
        let hopts = HinfOptions { rel_tol: tol::MUSYN_GAMMA_REL_TOL, ..HinfOptions::default() };
        let k = hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &hopts).unwrap().controller;
        let omega = logspace(-2.0, 2.0, 21);
        let cl = lft_lower(&p, &k, 1, 1).unwrap();
        let sopts = mu::SweepOptions {
            upper: mu::UpperChoice::Lmi,
            refinement: mu::Refinement::Off,
            ..mu::SweepOptions::default()
        };
        let sweep = mu::mussv_system(&cl, &s, Some(&omega), &sopts).unwrap();
        let (d_data, gd) = recentre(&prob, &k, &sweep).unwrap();
        // D normalised on the performance block, as the D-step does.
        let d_norm: Vec<Scalings> = d_data
            .iter()
            .map(|d| {
                let c = d.blocks()[1][(0, 0)].norm();
                let b: Vec<Mat<c64>> = d.blocks().iter().map(|x| x * (1.0 / c)).collect();
                Scalings::from_blocks(&s, b).unwrap()
            })
            .collect();
        let fit_opts = FitOptions::default();
        let dfit = dscale::fit_scalings(&omega, &d_norm, Some(&sweep.upper), &fit_opts).unwrap();
        let beta0 = sweep.peak_upper;
        let first = fit_g_step(
            &prob,
            &omega,
            &d_norm,
            &gd,
            &sweep.upper,
            beta0,
            Some(&dfit),
            &k,
            &fit_opts,
        )
        .unwrap();
        let inputs = GStepInputs {
            omega: &omega,
            d_data: &d_norm,
            data: &gd,
            mu: &sweep.upper,
            d: Some(&dfit),
            controller: &k,
            fit_opts: &fit_opts,
        };
        let out = beta_search(&prob, &inputs, first, &hopts).unwrap();
        let trials = &out.record.beta_trials;
        assert!(!trials.is_empty() && trials.len() <= tol::MUSYN_MIXED_BETA_MAX_TRIALS + 1);
        assert_eq!(trials[0].beta, beta0);
        let beta = out.record.beta;
        let chosen = trials.iter().find(|t| t.beta == beta).expect("the chosen β is a trial");
        if trials.iter().any(|t| t.feasible) {
            // Feasible, re-checked on the returned step's scaled plant.
            assert!(chosen.feasible, "{trials:?}");
            let plant = mixed_scaled_plant(&prob, Some(&dfit), &out).unwrap();
            let g = hinfsyn(&HinfProblem { plant: &plant, nmeas: 1, ncon: 1 }, &hopts).unwrap();
            assert!(g.gamma <= 1.0, "γ = {} at β = {beta}", g.gamma);
            // The smallest feasible trial.
            assert!(trials.iter().filter(|t| t.feasible).all(|t| t.beta >= beta));
            // Stopping rule: bracketed to the tolerance, or no lower β predicted, or the
            // budget spent.
            let rtol = tol::MUSYN_MIXED_BETA_REL_TOL;
            let bracketed = trials
                .iter()
                .any(|t| !t.feasible && t.beta < beta && t.beta >= beta * (1.0 - rtol));
            let last = trials.last().unwrap();
            let predicted_no_gain = last.feasible
                && (last.implied_beta.is_nan() || last.implied_beta >= beta * (1.0 - rtol));
            let budget = trials.len() == tol::MUSYN_MIXED_BETA_MAX_TRIALS + 1;
            assert!(bracketed || predicted_no_gain || budget, "{trials:?}");
            // Every infeasible trial below β is infeasible at a β < β (bracket consistent).
            assert!(trials.iter().all(|t| t.feasible || t.beta != beta));
        } else {
            assert!(trials.iter().all(|t| !t.feasible));
        }
        // The implied β of the first trial is what γ certifies.
        let t0 = &trials[0];
        if t0.gamma.is_finite() {
            assert!(t0.implied_beta > 0.0);
        }
    }

    #[test]
    fn scaled_plant_closed_loop_is_the_sigma_form_with_the_fitted_scalings() {
        let p = plant();
        let s = BlockStructure::from_matlab(&[[-1, 0], [1, 1]]).unwrap();
        let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
        let k = hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &HinfOptions::default())
            .unwrap()
            .controller;
        let omega = logspace(-2.0, 2.0, 31);
        let fit = GFit {
            poles: vec![0.3, 3.0],
            residues: vec![vec![0.4, -1.5]],
            order: 2,
            max_weighted_error: vec![0.0],
            max_scaled_error: vec![0.0],
            errors_by_order: vec![],
            accepted: true,
        };
        let gh: Vec<f64> = omega.iter().map(|&w| fit.gamma(0, w).unwrap()).collect();
        let h = fit_h_magnitude(&omega, &gh, None, &FitOptions::default()).unwrap();
        let beta = 0.7;
        let record = GFitRecord {
            beta,
            real_blocks: vec![0],
            order: 2,
            poles: fit.poles.clone(),
            max_scaled_error: 0.0,
            max_weighted_error: 0.0,
            h_orders: vec![h.order],
            h_max_log_error: h.max_log_error,
            h_minimum_phase: true,
            gamma_max: 0.0,
            scaled_peak: 0.0,
            scaled_norm: 0.0,
            scaled_norm_frequency: 0.0,
            recentred_points: 0,
            seconds: 0.0,
            beta_trials: Vec::new(),
        };
        let step = GStep { fit, h: vec![h.clone()], record };
        let scaled = mixed_scaled_plant(&prob, None, &step).unwrap();
        let cl = lft_lower(&scaled, &k, 1, 1).unwrap();
        assert!(statespace::analysis::is_stable(&cl).unwrap());
        let got = freqresp(&cl, &omega).unwrap();
        let m = freqresp(&lft_lower(&p, &k, 1, 1).unwrap(), &omega).unwrap();
        for (kk, &w) in omega.iter().enumerate() {
            // (M/β − jΓ̂)·diag(|ĥ|, 1): σ̄ of the K-step's closed loop at ω.
            let mut y = Mat::from_fn(2, 2, |i, j| m.values[kk][(i, j)] / beta);
            y[(0, 0)] -= c64::new(0.0, gh[kk]);
            let hm = h.magnitude(w);
            let y = Mat::from_fn(2, 2, |i, j| y[(i, j)] * if j == 0 { hm } else { 1.0 });
            let want = y.singular_values().unwrap();
            let have = got.values[kk].singular_values().unwrap();
            for (a, b) in want.iter().zip(&have) {
                assert!((a - b).abs() <= 1e-8 * (1.0 + a), "ω = {w}: {want:?} vs {have:?}");
            }
        }
    }
}
