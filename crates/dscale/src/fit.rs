//! D-scale fitting: a stable, minimum-phase real-rational D(s) whose magnitude matches
//! samples d(ω_k) > 0 of a scaling computed frequency by frequency,
//!
//! $$\min_{D \in \mathcal{RH}_\infty^{r},\ D^{-1} \in \mathcal{RH}_\infty}\ \max_k
//!   \bigl|\ln |D(j\omega_k)| - \ln d(\omega_k)\bigr| ,$$
//!
//! as the D-step of μ-synthesis needs (Doyle 1985, "Structured uncertainty in control
//! system design", 24th IEEE CDC; MATLAB `fitmagfrd`, SLICOT `SB10YD` do the same job by
//! other fits).
//!
//! # Method
//! 1. `fit/least_squares.rs`: a starting point of each order by a linearised least-squares
//!    fit (Sanathanan–Koerner iteration with Lawson's reweighting towards the minimax
//!    solution), one small SVD per step.
//! 2. `fit/log_chebyshev.rs`: |D(jω)|² = N(ω²)/M(ω²) with N, M of degree r in x = ω², fitted in
//!    the log-Chebyshev sense by a Dinkelbach sequence of LPs solved with clarabel, from the
//!    better of the least-squares start and the previous order's solution, with positivity
//!    of N and M off the grid enforced by range constraints and cutting planes.
//! 3. `fit/spectral.rs`: spectral factorisation of N and M (left-half-plane roots) gives D and,
//!    because D is minimum phase, a stable D⁻¹; both are realized as cascades of
//!    first/second-order sections.
//! 4. Order selection: orders 0, 1, … are fitted in turn and the smallest whose error is at
//!    most [`FitOptions::accept_log_error`] is chosen; or one given order (the lower ones
//!    are then fitted briefly, as warm starts). Below the last order the LPs stop as soon as
//!    the order is shown unable to reach the acceptance level, and an acceptable
//!    least-squares start is taken without any LP.
//!
//! The error reported is measured on the realization itself, `max_k |ln|D(jω_k)| − ln d_k|`.
//! [`fit_magnitude_weighted`] measures it instead in excess of an allowance
//! `κ·ln(μ_max/μ_k)` from a μ curve, κ = [`tol::FIT_MU_ALLOWANCE_FRACTION`] (where μ is far
//! below its peak a loose fit costs nothing for the current controller): a scaling error
//! e^δ on a block changes σ̄(D M D⁻¹) by at most the factor e^|δ|, so with κ = ½ the errors
//! of two blocks together keep every point's bound below the peak. The data of μ-sweep
//! scalings are not smooth (cusps where the optimal D changes branch, D ill-determined where
//! a block is inactive): on the distillation example's first D-step the plain order-5 fit
//! is limited to 7.5 % by such cusps (the LP bracket proves the order-5 optimum is there;
//! it is not a conditioning or stopping problem, a partial-fraction basis reaches the same
//! level), and σ̄(D̂ M D̂⁻¹) of the fitted D exceeds the sweep's peak by 4 %; the weighted fit
//! keeps it at the peak. `musyn` nevertheless fits uniformly: with the weighted fit its
//! next K-step reaches γ = 1.042 instead of 1.026 and D-K ends at 1.018 instead of 1.000
//! (measured, dkit issue #8), since the K-step lowers the peak by raising μ elsewhere, which
//! a D̂ loose away from the peak penalises.
//!
//! [`fit_magnitude_band`] and [`fit_scalings_band`] (`fit/band.rs`) fit within per-point
//! bands instead of to points: [`scaling_bands`] computes, from the closed loop M(jω) and the
//! optimal scalings, a box of scalings on which σ̄(D M D⁻¹) stays below a target, and the fit
//! only has to stay inside it (the exact form of μ-Tools' sensitivity weighting);
//! [`fit_magnitude_band_centred`] is the fit weighted by the bands' widths. On the
//! distillation example the bands are narrow in late D-K iterations (half-widths ≈ 2δ for a
//! target μ(1 + δ): the bound has a kink at the optimal D), and D-K with band fits ends
//! higher than with the plain fit (dkit issue #8; measured in `musyn`'s `DFitMethod`).
//!
//! For a block structure ([`fit_scalings`]): a full block has a scalar D (one fit per block,
//! applied as dᵢ(s)·I on its channels). A repeated scalar block has a Hermitian k×k D; it is
//! fitted by its diagonal only, entry by entry, and the off-diagonal (coupling) terms are
//! dropped — a simplification: the fitted D is then diagonal and may give a larger μ bound
//! than the frequency-wise optimal one. Complex structures of full blocks (the usual
//! robust-performance setting) are fitted exactly as described.

mod band;
mod least_squares;
mod log_chebyshev;
mod spectral;

pub use band::{
    ScalingBands, fit_magnitude_band, fit_magnitude_band_centred, fit_scalings_band,
    fit_scalings_band_centred, scaling_bands,
};

use crate::error::DscaleError;
use crate::scalings::Scalings;
use crate::structure::{Block, BlockStructure};
use crate::tol;
use faer::c64;
use statespace::Ss;
use statespace::freq::freqresp;
use statespace::interconnect::append;

/// Which order a fit uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitOrder {
    /// The smallest order in `0..=max` whose error is acceptable (else the best one).
    Auto {
        /// Largest order tried (at most [`tol::FIT_MAX_ORDER`]).
        max: usize,
    },
    /// Exactly this order (at most [`tol::FIT_MAX_ORDER`]); a lower order is returned only
    /// if the higher one cannot be fitted better. The lower orders are fitted briefly first,
    /// as warm starts.
    Fixed(usize),
}

impl Default for FitOrder {
    fn default() -> FitOrder {
        FitOrder::Auto { max: tol::FIT_MAX_ORDER }
    }
}

/// Options of [`fit_magnitude`] and [`fit_scalings`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FitOptions {
    /// Order selection (default: automatic, ≤ 5).
    pub order: FitOrder,
    /// Acceptable error `max_k |ln|D(jω_k)| − ln d_k|` for the automatic order
    /// (`0.0` → [`tol::FIT_ACCEPT_LOG_ERROR`], 5 %).
    pub accept_log_error: f64,
}

/// A fitted scalar scaling D(s).
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarFit {
    /// D(s): stable, minimum phase, biproper, `order` states.
    pub system: Ss,
    /// D(s)⁻¹: stable (D is minimum phase), `order` states.
    pub inverse: Ss,
    /// The order r of D.
    pub order: usize,
    /// `max_k |ln|D(jω_k)| − ln d_k|` (nepers; `e^err − 1` is the relative magnitude error).
    pub max_log_error: f64,
    /// The error the order selection uses: `max_log_error` for a plain fit; for a fit
    /// weighted by a μ curve ([`fit_magnitude_weighted`]), the largest error in excess of
    /// each point's allowance `κ·ln(μ_max/μ_k)` (κ = [`tol::FIT_MU_ALLOWANCE_FRACTION`]),
    /// which bounds the relative increase of the
    /// μ upper bound (for this scaling alone) caused by the fit: `e^err − 1`.
    pub max_weighted_error: f64,
    /// Whether `max_weighted_error` is within the acceptance threshold.
    pub accepted: bool,
    /// The best (weighted) error reached at each order tried (`errors_by_order[r]` for
    /// order r).
    pub errors_by_order: Vec<f64>,
    /// Zeros of D (left half plane, rad/s).
    pub zeros: Vec<c64>,
    /// Poles of D (left half plane, rad/s).
    pub poles: Vec<c64>,
    /// High-frequency gain D(∞) > 0.
    pub gain: f64,
    /// LP solves used (all orders).
    pub lp_solves: usize,
}

impl ScalarFit {
    /// The fit of the reciprocal data `1/d_k`: D⁻¹, with the same errors (the log error of
    /// 1/D against 1/d is that of D against d, and the LP problem is symmetric: its bands
    /// invert into the bands of the reciprocal data).
    pub fn inverted(&self) -> ScalarFit {
        ScalarFit {
            system: self.inverse.clone(),
            inverse: self.system.clone(),
            zeros: self.poles.clone(),
            poles: self.zeros.clone(),
            gain: 1.0 / self.gain,
            ..self.clone()
        }
    }

    /// `|D(jω)|` at one frequency.
    pub fn magnitude(&self, omega: f64) -> f64 {
        let s = c64::new(0.0, omega);
        let mut v = c64::new(self.gain, 0.0);
        for (z, p) in self.zeros.iter().zip(&self.poles) {
            v = v * (s - z) / (s - p);
        }
        v.norm()
    }
}

/// The fits of one block of a structure.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockFit {
    /// Position of the block in the structure.
    pub block: usize,
    /// One fit for a full block; one per diagonal entry for a repeated scalar block.
    pub entries: Vec<ScalarFit>,
}

/// Fitted D scalings of a block structure, as systems to absorb into a plant.
#[derive(Debug, Clone, PartialEq)]
pub struct DFit {
    /// `D_l(s)` ((Σ cᵢ)×(Σ cᵢ), diagonal): scales the rows of M, i.e. the outputs of the
    /// plant that feed Δ (`dᵢ(s)·I_{cᵢ}` per full block).
    pub system: Ss,
    /// `D_l(s)⁻¹`.
    pub inverse: Ss,
    /// `D_r(s)` ((Σ rᵢ)×(Σ rᵢ)): scales the columns of M (the plant inputs fed by Δ).
    pub right: Ss,
    /// `D_r(s)⁻¹`, the factor absorbed on the plant's Δ inputs.
    pub right_inverse: Ss,
    /// Largest order of a scalar fit.
    pub order: usize,
    /// Largest error of all scalar fits (nepers).
    pub max_log_error: f64,
    /// Largest weighted error of all scalar fits (equal to `max_log_error` without μ
    /// weighting); see [`ScalarFit::max_weighted_error`].
    pub max_weighted_error: f64,
    /// Per block: the scalar fits.
    pub per_block: Vec<BlockFit>,
}

impl DFit {
    /// The order of each block's fit (the largest over its entries).
    pub fn orders(&self) -> Vec<usize> {
        self.per_block
            .iter()
            .map(|b| b.entries.iter().map(|e| e.order).max().unwrap_or(0))
            .collect()
    }
}

fn check_samples(omega: &[f64], d: &[f64]) -> Result<(), DscaleError> {
    if omega.len() != d.len() {
        return Err(DscaleError::FitInput {
            detail: format!("{} frequencies but {} magnitudes", omega.len(), d.len()),
        });
    }
    if omega.is_empty() {
        return Err(DscaleError::FitInput { detail: "no samples".into() });
    }
    if let Some((k, w)) = omega.iter().enumerate().find(|(_, w)| !(w.is_finite() && **w > 0.0)) {
        return Err(DscaleError::FitInput {
            detail: format!("frequency {k} is {w}; frequencies must be finite and > 0"),
        });
    }
    if let Some((k, v)) = d.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
        return Err(DscaleError::FitInput {
            detail: format!("magnitude {k} is {v}; magnitudes must be finite and > 0"),
        });
    }
    Ok(())
}

/// Realizes the factor of (N, M) and measures its error on the samples.
fn realize_fit(
    num: &[f64],
    den: &[f64],
    omega_c: f64,
    g: f64,
    omega: &[f64],
    d: &[f64],
    allow: &[f64],
    weights: Option<(&[f64], &[f64])>,
) -> Result<(Ss, Ss, spectral::Factor, f64, f64), DscaleError> {
    let f = spectral::factor(num, den, omega_c, g)?;
    let sys = spectral::realize(&f.zeros, &f.poles, f.gain)?;
    let inv = spectral::realize(&f.poles, &f.zeros, 1.0 / f.gain)?;
    let r = freqresp(&sys, omega)?;
    let (mut err, mut werr) = (0.0_f64, 0.0_f64);
    for (k, ((v, dk), a)) in r.values.iter().zip(d).zip(allow).enumerate() {
        let e = v[(0, 0)].norm().ln() - dk.ln();
        err = err.max(e.abs());
        werr = werr.max(excess(e, *a, k, weights));
    }
    Ok((sys, inv, f, err, werr))
}

/// The weighted error of a signed log error `e` at sample k beyond the allowance `a`:
/// `max((e − a)/w_u, (−e − a)/w_l, 0)` (weights 1 when `None`).
fn excess(e: f64, a: f64, k: usize, weights: Option<(&[f64], &[f64])>) -> f64 {
    let (wl, wu) = weights.map_or((1.0, 1.0), |(l, u)| (l[k], u[k]));
    ((e - a) / wu).max((-e - a) / wl).max(0.0)
}

/// Fits a stable, minimum-phase D(s) of order ≤ 5 to magnitude samples `d[k] = d(ω_k)`.
///
/// $$\min_D \max_k |\ln|D(j\omega_k)| - \ln d_k|$$
///
/// # Arguments
/// * `omega` — frequencies (rad/s), finite and > 0, any order.
/// * `d` — magnitudes at `omega`, finite and > 0.
/// * `opts` — order selection and acceptance threshold.
///
/// # Tolerances
/// Dinkelbach stopping [`tol::FIT_T_ABS`] + [`tol::FIT_T_REL`]·t, optimality floor
/// [`tol::FIT_MARGIN_FLOOR`], axis-root test [`tol::FIT_AXIS_ROOT`], acceptance
/// [`tol::FIT_ACCEPT_LOG_ERROR`].
///
/// # Errors
/// [`DscaleError::FitInput`] for lengths that differ, no samples, non-positive or non-finite
/// values, or an order above [`tol::FIT_MAX_ORDER`]; [`DscaleError::SdpSetup`] if clarabel
/// rejects an LP (a bug); [`DscaleError::Statespace`] if a root finder fails.
///
/// # Method
/// Log-Chebyshev fit by Dinkelbach LPs on |D|² = N(ω²)/M(ω²), spectral factorisation, cascade
/// realization (module documentation). Orders whose LP finds nothing better than the
/// previous order keep the previous fit.
///
/// # Numerical aspects
/// The error is measured on the returned realization. Order 0 is solved in closed form (the
/// geometric midpoint of the data range), so it is exactly optimal.
///
/// # Example
/// ```
/// use dscale::fit::{FitOptions, fit_magnitude};
/// let w: Vec<f64> = (0..31).map(|k| 10f64.powf(-2.0 + 0.15 * k as f64)).collect();
/// // |(s + 1)/(s + 10)|·10
/// let d: Vec<f64> = w.iter().map(|w| 10.0 * ((w * w + 1.0) / (w * w + 100.0)).sqrt()).collect();
/// let f = fit_magnitude(&w, &d, &FitOptions::default()).unwrap();
/// assert_eq!(f.order, 1);
/// assert!(f.max_log_error < 0.01);
/// ```
#[doc(alias = "fitmagfrd")]
pub fn fit_magnitude(
    omega: &[f64],
    d: &[f64],
    opts: &FitOptions,
) -> Result<ScalarFit, DscaleError> {
    check_samples(omega, d)?;
    fit_impl(omega, d, &vec![0.0; d.len()], None, opts)
}

/// As [`fit_magnitude`], with the error at each frequency measured in excess of the
/// allowance `κ·ln(μ_max/μ_k)` (κ = [`tol::FIT_MU_ALLOWANCE_FRACTION`]) given by a μ
/// upper-bound curve `mu` (> 0, one per frequency):
/// where μ is well below its peak the scaling may be fitted loosely without raising the
/// peak. A scaling error e^δ on one block changes σ̄(D M D⁻¹) by at most e^|δ|, so a fit
/// with `max_weighted_error = ε` keeps each point's bound below `μ_k·(μ_max/μ_k)^κ·e^ε`
/// (per block; with κ = ½ two such blocks keep it below `μ_max·e^{2ε}`).
/// Orders are selected on this weighted error.
///
/// # Errors
/// As [`fit_magnitude`]; [`DscaleError::FitInput`] when `mu` has another length or a
/// non-positive or non-finite entry.
pub fn fit_magnitude_weighted(
    omega: &[f64],
    d: &[f64],
    mu: &[f64],
    opts: &FitOptions,
) -> Result<ScalarFit, DscaleError> {
    check_samples(omega, d)?;
    check_mu(mu, d.len())?;
    fit_impl(omega, d, &allowances(mu), None, opts)
}

fn check_mu(mu: &[f64], n: usize) -> Result<(), DscaleError> {
    if mu.len() != n {
        return Err(DscaleError::FitInput {
            detail: format!("{} μ values for {n} samples", mu.len()),
        });
    }
    if let Some((k, v)) = mu.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0)) {
        return Err(DscaleError::FitInput {
            detail: format!("μ value {k} is {v}; μ values must be finite and > 0"),
        });
    }
    Ok(())
}

/// `κ·ln(μ_max/μ_k)` per point, κ = [`tol::FIT_MU_ALLOWANCE_FRACTION`].
fn allowances(mu: &[f64]) -> Vec<f64> {
    let peak = mu.iter().copied().fold(0.0_f64, f64::max);
    mu.iter().map(|m| tol::FIT_MU_ALLOWANCE_FRACTION * (peak / m).ln()).collect()
}

/// The fit with per-point error allowances `allow_k ≥ 0` (nepers of |D|) and optional
/// weights `(w_l, w_u)` (> 0) of the error below and above the allowance.
fn fit_impl(
    omega: &[f64],
    d: &[f64],
    allow: &[f64],
    weights: Option<(&[f64], &[f64])>,
    opts: &FitOptions,
) -> Result<ScalarFit, DscaleError> {
    let (orders, fixed) = match opts.order {
        FitOrder::Auto { max } => (max, false),
        FitOrder::Fixed(k) => (k, true),
    };
    if orders > tol::FIT_MAX_ORDER {
        return Err(DscaleError::FitInput {
            detail: format!("order {orders} above the maximum {}", tol::FIT_MAX_ORDER),
        });
    }
    let accept =
        if opts.accept_log_error > 0.0 { opts.accept_log_error } else { tol::FIT_ACCEPT_LOG_ERROR };

    let wmin = omega.iter().copied().fold(f64::INFINITY, f64::min);
    let wmax = omega.iter().copied().fold(0.0_f64, f64::max);
    let omega_c = (wmin * wmax).sqrt();
    let logs: Vec<f64> = d.iter().map(|v| v.ln()).collect();
    let mean = logs.iter().sum::<f64>() / logs.len() as f64;
    let g = mean.exp();
    let x: Vec<f64> = omega.iter().map(|w| (w / omega_c).powi(2)).collect();
    let y: Vec<f64> = logs.iter().map(|l| (2.0 * (l - mean)).exp()).collect();

    // Order 0 in closed form: the midpoint of the intersection of the bands
    // [ln d_k − allow_k, ln d_k + allow_k] (the geometric midpoint of the range when
    // there are no allowances).
    let lo_max = logs.iter().zip(allow).map(|(l, a)| l - a).fold(f64::NEG_INFINITY, f64::max);
    let hi_min = logs.iter().zip(allow).map(|(l, a)| l + a).fold(f64::INFINITY, f64::min);
    let mut ln_c0 = 0.5 * (lo_max + hi_min);
    let weighted_error = |c: f64| {
        logs.iter()
            .zip(allow)
            .enumerate()
            .map(|(k, (l, a))| excess(c - l, *a, k, weights))
            .fold(0.0_f64, f64::max)
    };
    if let Some((wl, wu)) = weights {
        // Weighted: bisection on the level t, feasible iff the shifted bands
        // [ln d_k − a_k − w_l t, ln d_k + a_k + w_u t] intersect.
        let interval = |t: f64| {
            let lo = (0..logs.len())
                .map(|k| logs[k] - allow[k] - wl[k] * t)
                .fold(f64::NEG_INFINITY, f64::max);
            let hi = (0..logs.len())
                .map(|k| logs[k] + allow[k] + wu[k] * t)
                .fold(f64::INFINITY, f64::min);
            (lo, hi)
        };
        let (mut t_lo, mut t_hi) = (0.0_f64, weighted_error(ln_c0));
        for _ in 0..tol::FIT_ORDER0_BISECTION_STEPS {
            let mid = 0.5 * (t_lo + t_hi);
            let (lo, hi) = interval(mid);
            if lo <= hi {
                t_hi = mid;
            } else {
                t_lo = mid;
            }
        }
        let (lo, hi) = interval(t_hi);
        if lo <= hi {
            ln_c0 = 0.5 * (lo + hi);
        }
    }
    let c0 = ln_c0.exp();
    let err0 = logs.iter().map(|l| (l - ln_c0).abs()).fold(0.0_f64, f64::max);
    let werr0 = weighted_error(ln_c0);
    let one = |v: f64| faer::Mat::from_fn(1, 1, |_, _| v);
    let mut best = ScalarFit {
        system: Ss::gain(one(c0)),
        inverse: Ss::gain(one(1.0 / c0)),
        order: 0,
        max_log_error: err0,
        max_weighted_error: werr0,
        accepted: false,
        errors_by_order: vec![werr0],
        zeros: Vec::new(),
        poles: Vec::new(),
        gain: c0,
        lp_solves: 0,
    };
    let done = |b: &ScalarFit| !fixed && b.max_weighted_error <= accept;
    if done(&best) || orders == 0 {
        best.accepted = best.max_weighted_error <= accept;
        return Ok(best);
    }
    let slack: Vec<f64> = allow.iter().map(|a| (2.0 * a).exp()).collect();
    let mut problem = log_chebyshev::Problem::new_weighted(&x, &y, &slack, weights);
    // Start: the order-0 optimum, N/M = (c0/g)² in the normalised data.
    let mut start: (Vec<f64>, Vec<f64>) = (vec![(c0 / g).powi(2)], vec![1.0]);
    for r in 1..=orders {
        // Start from the better (on all points, with N, M > 0 on [0, ∞)) of the previous
        // order's solution and the least-squares fit of this order.
        let lifted = (log_chebyshev::lift(&start.0, r), log_chebyshev::lift(&start.1, r));
        let mut from = lifted.clone();
        let mut from_level = problem.certified_level(&lifted.0, &lifted.1);
        if let Some(ls) = least_squares::sk_lawson_start(&x, &y, &slack, r, &lifted.1)
            && let Some(l) = problem.certified_level(&ls.0, &ls.1)
            && from_level.is_none_or(|f| l < f)
        {
            from = ls;
            from_level = Some(l);
        }
        // Below the last order of an automatic selection, the order only has to be shown
        // unable to reach the acceptance level (levels are in nepers of |D|²).
        // For a fixed order, the lower orders are only warm starts: their Dinkelbach steps
        // stop at the first level shown infeasible.
        let give_up = if r == orders {
            f64::INFINITY
        } else if fixed {
            0.0
        } else {
            2.0 * accept
        };
        let fit = match from_level {
            // Already acceptable: no LP needed to select this order.
            Some(l) if !fixed && l <= 2.0 * accept => Some(log_chebyshev::RatioFit {
                num: from.0.clone(),
                den: from.1.clone(),
                level: l,
                lower: 0.0,
            }),
            _ => problem.fit(r, (&from.0, &from.1), give_up)?,
        }
        .or_else(|| {
            // The LPs gained nothing: the start itself, if it beats the previous order.
            from_level.filter(|_| from != lifted).map(|l| log_chebyshev::RatioFit {
                num: from.0.clone(),
                den: from.1.clone(),
                level: l,
                lower: 0.0,
            })
        });
        let mut err_r = best.max_weighted_error;
        if let Some(f) = fit {
            match realize_fit(&f.num, &f.den, omega_c, g, omega, d, allow, weights) {
                Ok((sys, inv, fac, err, werr)) if werr < best.max_weighted_error => {
                    err_r = werr;
                    best = ScalarFit {
                        system: sys,
                        inverse: inv,
                        order: r,
                        max_log_error: err,
                        max_weighted_error: werr,
                        accepted: false,
                        errors_by_order: std::mem::take(&mut best.errors_by_order),
                        zeros: fac.zeros,
                        poles: fac.poles,
                        gain: fac.gain,
                        lp_solves: 0,
                    };
                    start = (f.num, f.den);
                }
                // A worse realized fit or a spectral factor on the axis: keep the lower order.
                Ok(_) | Err(DscaleError::FitAxisRoot { .. }) => {}
                Err(e) => return Err(e),
            }
        }
        best.errors_by_order.push(err_r);
        if done(&best) {
            break;
        }
    }
    best.lp_solves = problem.lp_solves();
    best.accepted = best.max_weighted_error <= accept;
    Ok(best)
}

/// A fit reused for other data (within [`tol::FIT_REUSE_LOG`] of the data it was fitted
/// to, or of their reciprocals for an inverted fit), its errors measured on the new data;
/// no LP was solved for it.
fn remeasured(f: &ScalarFit, omega: &[f64], d: &[f64], mu: Option<&[f64]>) -> ScalarFit {
    let allow = mu.map(allowances).unwrap_or_else(|| vec![0.0; d.len()]);
    let (mut err, mut werr) = (0.0_f64, 0.0_f64);
    for ((w, dk), a) in omega.iter().zip(d).zip(&allow) {
        let e = (f.magnitude(*w).ln() - dk.ln()).abs();
        err = err.max(e);
        werr = werr.max(e - a);
    }
    ScalarFit { max_log_error: err, max_weighted_error: werr, lp_solves: 0, ..f.clone() }
}

/// Scalar fits made so far, reused by [`fit_scalings_cached`] for data that agree with the
/// data of a fit (or with their reciprocals) to [`tol::FIT_REUSE_LOG`]: the D-step of `musyn`
/// normalises the same scalings by each block in turn, and the fit of d_j/d_i is the
/// reciprocal of the fit of d_i/d_j ([`ScalarFit::inverted`]).
#[derive(Debug, Clone, Default)]
pub struct FitCache {
    /// `ln d_k` of the data of each fit, and the fit.
    fits: Vec<(Vec<f64>, ScalarFit)>,
}

impl FitCache {
    /// An empty cache.
    pub fn new() -> FitCache {
        FitCache::default()
    }

    /// A fit of the cache whose data (or their reciprocals, then with the fit inverted)
    /// agree with `mags` to `max_k |ln d_k − ln d'_k| ≤ FIT_REUSE_LOG`, its errors measured on
    /// `mags`.
    fn find(&self, omega: &[f64], mags: &[f64], mu: Option<&[f64]>) -> Option<ScalarFit> {
        let logs: Vec<f64> = mags.iter().map(|v| v.ln()).collect();
        let close = |a: &[f64], sign: f64| {
            a.iter().zip(&logs).all(|(x, y)| (sign * x - y).abs() <= tol::FIT_REUSE_LOG)
        };
        self.fits.iter().find_map(|(l, f)| {
            if close(l, 1.0) {
                Some(remeasured(f, omega, mags, mu))
            } else if close(l, -1.0) {
                Some(remeasured(&f.inverted(), omega, mags, mu))
            } else {
                None
            }
        })
    }

    fn push(&mut self, mags: &[f64], fit: &ScalarFit) {
        self.fits.push((mags.iter().map(|v| v.ln()).collect(), fit.clone()));
    }
}

/// Fits every block of D scalings computed on a frequency grid (e.g. `mussv_system`'s
/// `d` per frequency) and assembles `D_l(s)`, `D_r(s)` and their inverses.
///
/// # Arguments
/// * `omega` — the frequencies (rad/s, > 0).
/// * `d` — one [`Scalings`] per frequency, all for the same structure.
/// * `mu` — the μ upper bound per frequency to weigh the fits with
///   ([`fit_magnitude_weighted`]), or `None` for plain fits.
/// * `opts` — as [`fit_magnitude`], applied to each scalar fit.
///
/// # Errors
/// [`DscaleError::FitInput`] when `omega` and `d` (or `mu`) differ in length, are empty, or
/// the scalings are for different structures; the errors of [`fit_magnitude`].
///
/// # Method
/// Full block i: the fit of `dᵢ(ω_k)` (its 1×1 block), repeated `cᵢ` times in `D_l` and
/// `rᵢ` times in `D_r`. An entry whose data agree with an earlier entry's to
/// [`tol::FIT_REUSE_LOG`] reuses its fit (symmetric plants; errors remeasured on the entry's
/// own data). Repeated
/// scalar block: one fit per diagonal entry of its Hermitian block (off-diagonal terms
/// dropped; see the module documentation).
pub fn fit_scalings(
    omega: &[f64],
    d: &[Scalings],
    mu: Option<&[f64]>,
    opts: &FitOptions,
) -> Result<DFit, DscaleError> {
    fit_scalings_cached(omega, d, mu, opts, &mut FitCache::new())
}

/// As [`fit_scalings`], reusing the fits of `cache` (and adding the new ones to it): an
/// entry whose data agree with a cached fit's data, or with their reciprocals, to
/// [`tol::FIT_REUSE_LOG`] takes that fit (inverted for reciprocal data) without any LP.
/// The result is that of [`fit_scalings`] up to that tolerance and the LPs' accuracy.
///
/// # Errors
/// As [`fit_scalings`].
pub fn fit_scalings_cached(
    omega: &[f64],
    d: &[Scalings],
    mu: Option<&[f64]>,
    opts: &FitOptions,
    cache: &mut FitCache,
) -> Result<DFit, DscaleError> {
    if omega.len() != d.len() || omega.is_empty() {
        return Err(DscaleError::FitInput {
            detail: format!("{} frequencies but {} scalings", omega.len(), d.len()),
        });
    }
    let s: &BlockStructure = d[0].structure();
    if let Some(k) = d.iter().position(|x| x.structure() != s) {
        return Err(DscaleError::FitInput {
            detail: format!("scalings {k} are for another block structure than scalings 0"),
        });
    }
    let mut per_block = Vec::with_capacity(s.blocks().len());
    for (i, b) in s.blocks().iter().enumerate() {
        let k = b.rows().min(b.cols());
        let n_entries = match b {
            Block::Full { .. } => 1,
            Block::RepeatedReal { .. } | Block::RepeatedComplex { .. } => k,
        };
        let mut entries = Vec::with_capacity(n_entries);
        for j in 0..n_entries {
            let mags: Vec<f64> = d.iter().map(|x| x.blocks()[i][(j, j)].norm()).collect();
            // Blocks with the same data (symmetric plants) or reciprocal data (the same
            // ratio under another reference) share one fit.
            let fit = match (cache.find(omega, &mags, mu), mu) {
                (Some(f), _) => f,
                (None, Some(mu)) => {
                    let f = fit_magnitude_weighted(omega, &mags, mu, opts)?;
                    cache.push(&mags, &f);
                    f
                }
                (None, None) => {
                    let f = fit_magnitude(omega, &mags, opts)?;
                    cache.push(&mags, &f);
                    f
                }
            };
            entries.push(fit);
        }
        per_block.push(BlockFit { block: i, entries });
    }
    assemble(s, per_block)
}

/// `D_l`, `D_r` and their inverses from the scalar fits of each block (a full block's
/// one fit repeated on its channels, a repeated scalar block's fits on its diagonal), with
/// the largest order and errors.
fn assemble(s: &BlockStructure, per_block: Vec<BlockFit>) -> Result<DFit, DscaleError> {
    let mut left: Vec<Ss> = Vec::new();
    let mut left_inv: Vec<Ss> = Vec::new();
    let mut right: Vec<Ss> = Vec::new();
    let mut right_inv: Vec<Ss> = Vec::new();
    for (b, fits) in s.blocks().iter().zip(&per_block) {
        let entries = &fits.entries;
        match b {
            Block::Full { rows, cols } => {
                let Some(e) = entries.first() else {
                    return Err(DscaleError::FitInput {
                        detail: format!("no fit for full block {}", fits.block),
                    });
                };
                for _ in 0..*cols {
                    left.push(e.system.clone());
                    left_inv.push(e.inverse.clone());
                }
                for _ in 0..*rows {
                    right.push(e.system.clone());
                    right_inv.push(e.inverse.clone());
                }
            }
            _ => {
                for e in entries {
                    left.push(e.system.clone());
                    left_inv.push(e.inverse.clone());
                    right.push(e.system.clone());
                    right_inv.push(e.inverse.clone());
                }
            }
        }
    }
    let cat = |v: &[Ss]| -> Result<Ss, DscaleError> {
        let refs: Vec<&Ss> = v.iter().collect();
        Ok(append(&refs)?)
    };
    let order = per_block.iter().flat_map(|b| b.entries.iter().map(|e| e.order)).max().unwrap_or(0);
    let max_log_error = per_block
        .iter()
        .flat_map(|b| b.entries.iter().map(|e| e.max_log_error))
        .fold(0.0_f64, f64::max);
    let max_weighted_error = per_block
        .iter()
        .flat_map(|b| b.entries.iter().map(|e| e.max_weighted_error))
        .fold(0.0_f64, f64::max);
    Ok(DFit {
        max_weighted_error,
        system: cat(&left)?,
        inverse: cat(&left_inv)?,
        right: cat(&right)?,
        right_inverse: cat(&right_inv)?,
        order,
        max_log_error,
        per_block,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use statespace::analysis::{is_stable, zeros};

    fn grid() -> Vec<f64> {
        statespace::freq::logspace(-2.0, 2.0, 41)
    }

    #[test]
    fn constant_data_is_order_zero_and_exact() {
        let w = grid();
        let f = fit_magnitude(&w, &vec![3.0; w.len()], &FitOptions::default()).unwrap();
        assert_eq!(f.order, 0);
        assert!(f.max_log_error < 1e-15);
        assert!(f.accepted);
    }

    #[test]
    fn bad_input_is_an_error_with_the_sizes() {
        let w = grid();
        let e = fit_magnitude(&w, &[1.0], &FitOptions::default()).unwrap_err();
        assert!(e.to_string().contains("41 frequencies but 1 magnitudes"), "{e}");
        let mut d = vec![1.0; w.len()];
        d[3] = -1.0;
        assert!(matches!(
            fit_magnitude(&w, &d, &FitOptions::default()),
            Err(DscaleError::FitInput { .. })
        ));
        let o = FitOptions { order: FitOrder::Fixed(9), ..FitOptions::default() };
        assert!(matches!(
            fit_magnitude(&w, &vec![1.0; w.len()], &o),
            Err(DscaleError::FitInput { .. })
        ));
        assert!(matches!(
            fit_magnitude(&[], &[], &FitOptions::default()),
            Err(DscaleError::FitInput { .. })
        ));
    }

    #[test]
    fn second_order_fit_is_stable_and_minimum_phase() {
        // D = 2 (s² + 0.8 s + 1)/((s + 0.1)(s + 5)).
        let w = grid();
        let d: Vec<f64> = w
            .iter()
            .map(|&w| {
                let s = c64::new(0.0, w);
                (2.0 * (s * s + 0.8 * s + 1.0) / ((s + 0.1) * (s + 5.0))).norm()
            })
            .collect();
        let f = fit_magnitude(
            &w,
            &d,
            &FitOptions { order: FitOrder::Fixed(2), ..FitOptions::default() },
        )
        .unwrap();
        assert_eq!(f.order, 2);
        assert!(f.max_log_error < 5e-3, "{}", f.max_log_error);
        assert!(is_stable(&f.system).unwrap() && is_stable(&f.inverse).unwrap());
        assert!(zeros(&f.system).unwrap().iter().all(|z| z.re < 0.0));
    }
}
