//! Sensitivity bands of frequency-wise D scalings and the log-Chebyshev fit within them:
//!
//! $$\mathcal B(\omega) = \prod_i [\ell_i(\omega), h_i(\omega)] \subseteq
//!   \bigl\{x : \bar\sigma(e^{X} M(j\omega) e^{-X}) \le \tau(\omega)\bigr\},\qquad
//!   X = \operatorname{diag}(x_i I),$$
//!
//! $$\text{find } D \in \mathcal{RH}_\infty,\ D^{-1} \in \mathcal{RH}_\infty:\quad
//!   \ell_i(\omega_k) \le \ln|D_i(j\omega_k)| \le h_i(\omega_k)\ \ \forall k, i .$$
//!
//! What the K-step of D-K iteration needs from the D-step is not a D̂ close to the
//! frequency-wise optimal D, but one whose scaled loop `σ̄(D̂ M D̂⁻¹)` is at most a target
//! τ(ω) (e.g. the μ bound times 1 + δ) at every frequency. Where the bound is flat in some
//! direction of D, or where the optimal D switches between near-equivalent branches (a cusp
//! of the data), the set of good-enough D's is wide and a low-order D̂ can stay inside it
//! while no low-order D̂ follows the optimal D closely. This is the exact form of μ-Tools'
//! `musynfit`, which weighs the magnitude fit by the sensitivity of the upper bound to the
//! D scalings (`sens` of `mu`; Balas, Doyle, Glover, Packard & Smith, "μ-Analysis and
//! Synthesis Toolbox User's Guide", MUSYN Inc. & The MathWorks, 1993).
//!
//! # Method
//! 1. [`scaling_bands`]: for scalar scalings (full blocks, scalar blocks of size 1) with
//!    `x_i = ln(dᵢ/d_ref)` (the reference block's x fixed at 0), `f(x) = σ̄(e^X M e^{−X})` is
//!    convex in x (Sezginer & Overton 1990, "The largest singular value of e^X A e^{−X} is
//!    convex on convex sets of commuting matrices", IEEE TAC 35(2)), so its sublevel set
//!    `{f ≤ τ}` is convex and f attains its maximum over a box at a corner. From the data's
//!    point x* (f(x*) ≤ τ), each coordinate's interval `[x*_i − a⁻_i, x*_i + a⁺_i]` is found
//!    by bisection of the convex 1-D function along that axis (capped at
//!    [`tol::FIT_BAND_MAX_LOG`]); the box of these intervals is then shrunk about x* by the
//!    largest factor s ∈ [0, 1] (bisection: the shrunk boxes are nested) at which all its
//!    2^q corners satisfy f ≤ τ. By convexity the whole box is then feasible.
//! 2. [`fit_magnitude_band`]: the log-Chebyshev LP fit of [`crate::fit`] with per-point
//!    bounds: its Dinkelbach/bisection LPs on the level t of |N/M| between `lo·e^{−t}` and
//!    `hi·e^{t}` (on |D|², Boyd & Vandenberghe 2004, §6.5.4) take the band's ends for the
//!    data's; t = 0 means inside every band. Orders are selected as the smallest ≤ 5 that
//!    lies inside the bands (excess ≤ [`tol::FIT_BAND_ACCEPT`]), else the best excess at
//!    the largest order. The realization is the stable, minimum-phase spectral factor
//!    exactly as for [`crate::fit::fit_magnitude`].
//! 3. [`fit_scalings_band`]: one band fit per non-reference block, the reference block's
//!    scaling the constant 1, assembled into `D_l`, `D_r` as [`crate::fit_scalings`] does.
//!
//! A box is a conservative inner approximation of the convex feasible set (the fit of one
//! block may not use room that depends on the other blocks' values), but it decouples the
//! blocks, so each is fitted alone as before.

use super::{BlockFit, DFit, FitOptions, ScalarFit, assemble, check_samples, fit_impl};
use crate::error::DscaleError;
use crate::hermitian::sigma_max;
use crate::scalings::Scalings;
use crate::structure::{Block, BlockStructure};
use crate::tol;
use faer::{Mat, c64};
use statespace::Ss;

/// Frequency-wise sensitivity bands of scalar D scalings ([`scaling_bands`]).
///
/// Every entry is a magnitude relative to the reference block's scaling (whose bands are
/// `[1, 1]`): `lower[i][k] ≤ centre[i][k] ≤ upper[i][k]`, and every D with
/// `|dᵢ(ω_k)/d_ref(ω_k)| ∈ [lower[i][k], upper[i][k]]` for all i has
/// `σ̄(D M(jω_k) D⁻¹) ≤ target[k]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingBands {
    /// The block structure of the scalings.
    pub structure: BlockStructure,
    /// The block whose scaling is the constant 1.
    pub reference: usize,
    /// `centre[i][k] = dᵢ(ω_k)/d_ref(ω_k)` of the given scalings.
    pub centre: Vec<Vec<f64>>,
    /// Lower ends of the bands, `lower[i][k]`.
    pub lower: Vec<Vec<f64>>,
    /// Upper ends of the bands, `upper[i][k]`.
    pub upper: Vec<Vec<f64>>,
    /// `σ̄(D M D⁻¹)` at the given scalings, per frequency.
    pub bound: Vec<f64>,
    /// The target τ_k the box guarantees.
    pub target: Vec<f64>,
    /// Per frequency, the factor s ∈ [0, 1] by which the per-coordinate intervals were
    /// shrunk so that every corner of the box is feasible (0: the band is the point
    /// `centre`, because `bound ≥ target` there).
    pub shrink: Vec<f64>,
    /// Evaluations of σ̄ (SVDs of M) in total.
    pub evaluations: usize,
}

/// Whether the structure's scalings are all scalars (full blocks, scalar blocks of size 1).
fn scalar_scalings(s: &BlockStructure) -> Result<(), DscaleError> {
    for (i, b) in s.blocks().iter().enumerate() {
        let scalar = match b {
            Block::Full { .. } => true,
            Block::RepeatedReal { size } | Block::RepeatedComplex { size } => *size == 1,
        };
        if !scalar {
            return Err(DscaleError::FitInput {
                detail: format!(
                    "sensitivity bands need scalar D blocks; block {i} ({b}) has a matrix D"
                ),
            });
        }
    }
    Ok(())
}

/// `σ̄(e^X M e^{−X})` with `x` per block, `rb`/`cb` the block of each row/column of M.
struct ScaledNorm<'a> {
    m: &'a Mat<c64>,
    rb: &'a [usize],
    cb: &'a [usize],
    work: Mat<c64>,
    count: usize,
}

impl ScaledNorm<'_> {
    fn eval(&mut self, x: &[f64]) -> Result<f64, DscaleError> {
        let (rb, cb) = (self.rb, self.cb);
        for j in 0..self.m.ncols() {
            for i in 0..self.m.nrows() {
                self.work[(i, j)] = self.m[(i, j)] * (x[rb[i]] - x[cb[j]]).exp();
            }
        }
        self.count += 1;
        sigma_max(self.work.as_ref())
    }

    /// Largest a ∈ [0, cap] (to the bisection's resolution) with f(x + a·dir·e_j) ≤ τ,
    /// given f(x) ≤ τ: the sublevel set of the convex f on the line is an interval
    /// containing 0.
    fn reach(
        &mut self,
        x: &[f64],
        j: usize,
        dir: f64,
        target: f64,
        cap: f64,
    ) -> Result<f64, DscaleError> {
        let mut y = x.to_vec();
        y[j] = x[j] + dir * cap;
        if self.eval(&y)? <= target {
            return Ok(cap);
        }
        let (mut lo, mut hi) = (0.0_f64, cap);
        for _ in 0..tol::FIT_BAND_BISECTION_STEPS {
            let mid = 0.5 * (lo + hi);
            y[j] = x[j] + dir * mid;
            if self.eval(&y)? <= target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(lo)
    }

    /// Whether every corner of the box `x + s·[−a⁻, a⁺]` (over the coordinates `free`)
    /// has f ≤ τ.
    fn corners_feasible(
        &mut self,
        x: &[f64],
        free: &[usize],
        down: &[f64],
        up: &[f64],
        s: f64,
        target: f64,
    ) -> Result<bool, DscaleError> {
        let mut y = x.to_vec();
        for mask in 0..(1usize << free.len()) {
            for (bit, &j) in free.iter().enumerate() {
                y[j] =
                    if mask & (1 << bit) != 0 { x[j] + s * up[bit] } else { x[j] - s * down[bit] };
            }
            if self.eval(&y)? > target {
                return Ok(false);
            }
        }
        Ok(true)
    }
}

/// Sensitivity bands of scalar D scalings: per frequency, a box of `ln(dᵢ/d_ref)` around
/// the given scalings on which `σ̄(D M D⁻¹) ≤ target`.
///
/// $$\bar\sigma\bigl(D M(j\omega_k) D^{-1}\bigr) \le \tau_k\quad
///   \forall D:\ \ln\frac{d_i}{d_{\rm ref}} \in [\ln \ell_{ik}, \ln h_{ik}]$$
///
/// # Arguments
/// * `m` — M(jω_k) per frequency ((Σ cᵢ)×(Σ rᵢ), fitting the scalings' structure).
/// * `d` — the scalings per frequency (e.g. the μ sweep's optimal ones), same length.
/// * `target` — τ_k > 0 per frequency. Where `σ̄(D_k M_k D_k⁻¹) ≥ τ_k` the band is the point
///   `d_k` itself (`shrink = 0`).
/// * `reference` — the block whose scaling is normalised to 1.
///
/// # Tolerances
/// Bisection [`tol::FIT_BAND_BISECTION_STEPS`], cap [`tol::FIT_BAND_MAX_LOG`], at most
/// [`tol::FIT_BAND_MAX_BLOCKS`] non-reference blocks.
///
/// # Errors
/// [`DscaleError::FitInput`] for lengths that differ, no frequencies, a reference out of
/// range, a block whose D is a matrix (repeated scalar of size > 1), too many blocks, a
/// non-positive or non-finite scaling or target; [`DscaleError::StructureMismatch`] for an M
/// of the wrong size; [`DscaleError::NonFinite`] for a non-finite M;
/// [`DscaleError::Decomposition`] if an SVD fails.
///
/// # Method
/// Per-coordinate bisection of the convex function σ̄(e^X M e^{−X}) (Sezginer & Overton
/// 1990), then the box's shrink factor by bisection on its corners (module documentation).
///
/// # Numerical aspects
/// Bisection keeps the feasible end, so the box's corners are verified feasible in floating
/// point; the interior by convexity.
pub fn scaling_bands(
    m: &[Mat<c64>],
    d: &[Scalings],
    target: &[f64],
    reference: usize,
) -> Result<ScalingBands, DscaleError> {
    let Some(first) = d.first() else {
        return Err(DscaleError::FitInput { detail: "no scalings".into() });
    };
    if m.len() != d.len() || target.len() != d.len() {
        return Err(DscaleError::FitInput {
            detail: format!(
                "{} matrices, {} scalings and {} targets (must be equal)",
                m.len(),
                d.len(),
                target.len()
            ),
        });
    }
    let s = first.structure().clone();
    let nb = s.blocks().len();
    if reference >= nb {
        return Err(DscaleError::FitInput {
            detail: format!("reference block {reference} of a structure of {nb} blocks"),
        });
    }
    scalar_scalings(&s)?;
    if nb - 1 > tol::FIT_BAND_MAX_BLOCKS {
        return Err(DscaleError::FitInput {
            detail: format!(
                "{} non-reference blocks; sensitivity bands check 2^q box corners, q ≤ {}",
                nb - 1,
                tol::FIT_BAND_MAX_BLOCKS
            ),
        });
    }
    // Block of each row (Δ's columns) and column (Δ's rows) of M.
    let mut rb = Vec::with_capacity(s.delta_cols());
    let mut cb = Vec::with_capacity(s.delta_rows());
    for (i, b) in s.blocks().iter().enumerate() {
        rb.extend(std::iter::repeat_n(i, b.cols()));
        cb.extend(std::iter::repeat_n(i, b.rows()));
    }
    let free: Vec<usize> = (0..nb).filter(|&i| i != reference).collect();
    let n = d.len();
    let mut out = ScalingBands {
        structure: s.clone(),
        reference,
        centre: vec![Vec::with_capacity(n); nb],
        lower: vec![Vec::with_capacity(n); nb],
        upper: vec![Vec::with_capacity(n); nb],
        bound: Vec::with_capacity(n),
        target: target.to_vec(),
        shrink: Vec::with_capacity(n),
        evaluations: 0,
    };
    for (k, ((mk, dk), &tk)) in m.iter().zip(d).zip(target).enumerate() {
        if dk.structure() != &s {
            return Err(DscaleError::FitInput {
                detail: format!("scalings {k} are for another block structure than scalings 0"),
            });
        }
        s.check_matrix(mk.nrows(), mk.ncols())?;
        for j in 0..mk.ncols() {
            for i in 0..mk.nrows() {
                let v = mk[(i, j)];
                if !(v.re.is_finite() && v.im.is_finite()) {
                    return Err(DscaleError::NonFinite { what: "M", row: i, col: j });
                }
            }
        }
        if !(tk.is_finite() && tk > 0.0) {
            return Err(DscaleError::FitInput {
                detail: format!("target {k} is {tk}; targets must be finite and > 0"),
            });
        }
        let c = dk.blocks()[reference][(0, 0)].norm();
        let mut x = Vec::with_capacity(nb);
        for (i, b) in dk.blocks().iter().enumerate() {
            let v = b[(0, 0)].norm() / c;
            if !(v.is_finite() && v > 0.0) {
                return Err(DscaleError::FitInput {
                    detail: format!(
                        "scaling of block {i} at frequency {k} relative to block {reference} is \
                         {v}; scalings must be finite and > 0"
                    ),
                });
            }
            x.push(v.ln());
        }
        let mut f = ScaledNorm {
            m: mk,
            rb: &rb,
            cb: &cb,
            work: Mat::zeros(mk.nrows(), mk.ncols()),
            count: 0,
        };
        let f0 = f.eval(&x)?;
        let (mut down, mut up) = (vec![0.0; free.len()], vec![0.0; free.len()]);
        let mut shrink = 0.0;
        if f0 < tk {
            for (bit, &j) in free.iter().enumerate() {
                down[bit] = f.reach(&x, j, -1.0, tk, tol::FIT_BAND_MAX_LOG)?;
                up[bit] = f.reach(&x, j, 1.0, tk, tol::FIT_BAND_MAX_LOG)?;
            }
            shrink = 1.0;
            if !f.corners_feasible(&x, &free, &down, &up, 1.0, tk)? {
                let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
                for _ in 0..tol::FIT_BAND_BISECTION_STEPS {
                    let mid = 0.5 * (lo + hi);
                    if f.corners_feasible(&x, &free, &down, &up, mid, tk)? {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                shrink = lo;
            }
        }
        out.evaluations += f.count;
        for i in 0..nb {
            let (dn, u) = match free.iter().position(|&j| j == i) {
                Some(bit) => (shrink * down[bit], shrink * up[bit]),
                None => (0.0, 0.0),
            };
            out.centre[i].push(x[i].exp());
            out.lower[i].push((x[i] - dn).exp());
            out.upper[i].push((x[i] + u).exp());
        }
        out.bound.push(f0);
        out.shrink.push(shrink);
    }
    Ok(out)
}

/// Fits a stable, minimum-phase D(s) of order ≤ 5 whose magnitude lies within per-point
/// bands, `lo[k] ≤ |D(jω_k)| ≤ hi[k]`, or, if no order ≤ the maximum manages, exceeds them
/// least in the log-Chebyshev sense:
///
/// $$\min_D \max_k \max\Bigl(\ln\frac{|D(j\omega_k)|}{h_k},\ \ln\frac{\ell_k}{|D(j\omega_k)|},\ 0\Bigr)$$
///
/// # Arguments
/// * `omega` — frequencies (rad/s), finite and > 0.
/// * `lo`, `hi` — the band per frequency, `0 < lo[k] ≤ hi[k]`, finite.
/// * `opts` — order selection; `accept_log_error` is not used (the acceptance is being
///   inside the bands, [`tol::FIT_BAND_ACCEPT`]).
///
/// The returned [`ScalarFit`] has `max_weighted_error` = the largest excess over the bands
/// (nepers of |D|; 0 inside every band), `accepted` = that excess is at most
/// [`tol::FIT_BAND_ACCEPT`], `errors_by_order` the excess per order, and `max_log_error`
/// the error against the bands' geometric centres `√(lo_k·hi_k)`.
///
/// # Tolerances
/// As [`crate::fit::fit_magnitude`]; acceptance [`tol::FIT_BAND_ACCEPT`].
///
/// # Errors
/// [`DscaleError::FitInput`] for lengths that differ, no samples, non-positive or non-finite
/// values, `lo[k] > hi[k]`, an order above [`tol::FIT_MAX_ORDER`]; the errors of
/// [`crate::fit::fit_magnitude`].
///
/// # Method
/// The log-Chebyshev LP fit of [`crate::fit`] with the band `[lo_k, hi_k]` in place of each
/// sample (module documentation). The automatic order is the smallest one inside the
/// bands, else the best one at the largest order. With `lo = hi` this is exactly
/// [`crate::fit::fit_magnitude`] (for a fixed order; the automatic selection differs only
/// in its acceptance level).
///
/// # Example
/// ```
/// use dscale::fit::{FitOptions, fit_magnitude_band};
/// let w: Vec<f64> = (0..31).map(|k| 10f64.powf(-2.0 + 0.15 * k as f64)).collect();
/// let d: Vec<f64> = w.iter().map(|w| 10.0 * ((w * w + 1.0) / (w * w + 100.0)).sqrt()).collect();
/// // ±10 % around a first-order shape: a first order fits inside.
/// let lo: Vec<f64> = d.iter().map(|v| v / 1.1).collect();
/// let hi: Vec<f64> = d.iter().map(|v| v * 1.1).collect();
/// let f = fit_magnitude_band(&w, &lo, &hi, &FitOptions::default()).unwrap();
/// assert!(f.accepted && f.order <= 1);
/// assert!(w.iter().zip(lo.iter().zip(&hi)).all(|(w, (l, h))| {
///     let m = f.magnitude(*w);
///     m >= l * (1.0 - 1e-3) && m <= h * (1.0 + 1e-3)
/// }));
/// ```
pub fn fit_magnitude_band(
    omega: &[f64],
    lo: &[f64],
    hi: &[f64],
    opts: &FitOptions,
) -> Result<ScalarFit, DscaleError> {
    check_samples(omega, lo)?;
    check_samples(omega, hi)?;
    if let Some(k) = lo.iter().zip(hi).position(|(l, h)| l > h) {
        return Err(DscaleError::FitInput {
            detail: format!("band {k} is empty: lower end {} above upper end {}", lo[k], hi[k]),
        });
    }
    let centre: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| (l * h).sqrt()).collect();
    let allow: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| 0.5 * (h / l).ln()).collect();
    let o = FitOptions { order: opts.order, accept_log_error: tol::FIT_BAND_ACCEPT };
    fit_impl(omega, &centre, &allow, None, &o)
}

/// Fits a stable, minimum-phase D(s) of order ≤ 5 as close to the centre of per-point
/// bands as their widths allow: the log-Chebyshev fit weighted by the band's half-widths
/// (the sensitivity weighting of μ-Tools' `musynfit`, in exact form),
///
/// $$\min_D \max_k \max\Bigl(\frac{\ln(|D(j\omega_k)|/c_k)}{\ln(h_k/c_k)},\
///   \frac{\ln(c_k/|D(j\omega_k)|)}{\ln(c_k/\ell_k)}\Bigr) ,$$
///
/// whose value t ≤ 1 means inside every band, t = 0 on the centres.
///
/// # Arguments
/// * `omega` — frequencies (rad/s), finite and > 0.
/// * `centre`, `lo`, `hi` — per frequency, `0 < lo[k] ≤ centre[k] ≤ hi[k]`, finite
///   (e.g. a [`ScalingBands`] block's `centre`, `lower`, `upper`). Half-widths below
///   [`tol::FIT_BAND_MIN_HALF_WIDTH`] are raised to it.
/// * `opts` — order selection; `accept_log_error` is not used (the acceptance is t ≤ 1).
///
/// The returned [`ScalarFit`] has `max_weighted_error` = t, `accepted` = t ≤ 1 and
/// `max_log_error` the error against `centre`.
///
/// # Errors
/// [`DscaleError::FitInput`] for lengths that differ, no samples, non-positive or non-finite
/// values, a centre outside its band, an order above [`tol::FIT_MAX_ORDER`]; the errors of
/// [`crate::fit::fit_magnitude`].
///
/// # Method
/// The log-Chebyshev LP fit of [`crate::fit`] with a weight per sample and side: at level t
/// the LP rows bound |D|² by `c²·e^{∓2w t}` (the rows stay linear for a fixed t, so the
/// bisection is unchanged). The automatic order is the smallest with t ≤ 1, else the best
/// at the largest order.
pub fn fit_magnitude_band_centred(
    omega: &[f64],
    centre: &[f64],
    lo: &[f64],
    hi: &[f64],
    opts: &FitOptions,
) -> Result<ScalarFit, DscaleError> {
    check_samples(omega, centre)?;
    check_samples(omega, lo)?;
    check_samples(omega, hi)?;
    if let Some(k) = (0..centre.len()).find(|&k| !(lo[k] <= centre[k] && centre[k] <= hi[k])) {
        return Err(DscaleError::FitInput {
            detail: format!("centre {k} ({}) outside its band [{}, {}]", centre[k], lo[k], hi[k]),
        });
    }
    let wl: Vec<f64> = centre
        .iter()
        .zip(lo)
        .map(|(c, l)| (c / l).ln().max(tol::FIT_BAND_MIN_HALF_WIDTH))
        .collect();
    let wu: Vec<f64> = centre
        .iter()
        .zip(hi)
        .map(|(c, h)| (h / c).ln().max(tol::FIT_BAND_MIN_HALF_WIDTH))
        .collect();
    let o = FitOptions { order: opts.order, accept_log_error: 1.0 };
    fit_impl(omega, centre, &vec![0.0; centre.len()], Some((&wl, &wu)), &o)
}

/// As [`fit_scalings_band`], each non-reference block fitted by
/// [`fit_magnitude_band_centred`] (as close to the given scalings as the bands' widths
/// allow; `max_weighted_error` is then the level t, ≤ 1 inside the bands).
///
/// # Errors
/// As [`fit_scalings_band`].
pub fn fit_scalings_band_centred(
    omega: &[f64],
    bands: &ScalingBands,
    opts: &FitOptions,
) -> Result<DFit, DscaleError> {
    fit_each_block(bands, |i| {
        fit_magnitude_band_centred(omega, &bands.centre[i], &bands.lower[i], &bands.upper[i], opts)
    })
}

/// Fits every non-reference block of `bands` with `fit_block` (its index in, its fit out),
/// the reference block with the constant 1, and assembles the [`DFit`].
fn fit_each_block(
    bands: &ScalingBands,
    mut fit_block: impl FnMut(usize) -> Result<ScalarFit, DscaleError>,
) -> Result<DFit, DscaleError> {
    let nb = bands.structure.blocks().len();
    let mut per_block = Vec::with_capacity(nb);
    for i in 0..nb {
        let fit = if i == bands.reference { unit_fit() } else { fit_block(i)? };
        per_block.push(BlockFit { block: i, entries: vec![fit] });
    }
    assemble(&bands.structure, per_block)
}

/// The constant scaling `1` (order 0, exact).
fn unit_fit() -> ScalarFit {
    let one = || Mat::from_fn(1, 1, |_, _| 1.0);
    ScalarFit {
        system: Ss::gain(one()),
        inverse: Ss::gain(one()),
        order: 0,
        max_log_error: 0.0,
        max_weighted_error: 0.0,
        accepted: true,
        errors_by_order: vec![0.0],
        zeros: Vec::new(),
        poles: Vec::new(),
        gain: 1.0,
        lp_solves: 0,
    }
}

/// Fits every non-reference block's scaling within its sensitivity band
/// ([`fit_magnitude_band`]) and assembles `D_l(s)`, `D_r(s)` and their inverses; the
/// reference block's scaling is the constant 1.
///
/// In the result each [`ScalarFit`]'s `max_log_error` is its error against the bands'
/// centre (the given scalings), `max_weighted_error` its excess over the bands; the
/// [`DFit`]'s fields are the largest of these.
///
/// # Errors
/// [`DscaleError::FitInput`] when `omega` has another length than the bands or is not
/// positive; the errors of [`fit_magnitude_band`].
pub fn fit_scalings_band(
    omega: &[f64],
    bands: &ScalingBands,
    opts: &FitOptions,
) -> Result<DFit, DscaleError> {
    fit_each_block(bands, |i| {
        let f = fit_magnitude_band(omega, &bands.lower[i], &bands.upper[i], opts)?;
        let err = omega
            .iter()
            .zip(&bands.centre[i])
            .map(|(w, c)| (f.magnitude(*w) / c).ln().abs())
            .fold(0.0_f64, f64::max);
        Ok(ScalarFit { max_log_error: err, ..f })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3-block (1×1, 1×1, 2×2) M with a known structure.
    fn structure() -> BlockStructure {
        BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap()
    }

    #[test]
    fn bad_input_is_an_error_with_the_sizes() {
        let s = structure();
        let m = vec![Mat::<c64>::zeros(4, 4)];
        let d = vec![Scalings::identity(&s)];
        let e = scaling_bands(&m, &d, &[1.0, 2.0], 2).unwrap_err();
        assert!(e.to_string().contains("1 matrices, 1 scalings and 2 targets"), "{e}");
        assert!(scaling_bands(&m, &d, &[1.0], 3).is_err());
        let bad = vec![Mat::<c64>::zeros(3, 4)];
        assert!(matches!(
            scaling_bands(&bad, &d, &[1.0], 2),
            Err(DscaleError::StructureMismatch { .. })
        ));
        let rep = BlockStructure::new(vec![Block::RepeatedComplex { size: 2 }]).unwrap();
        let e =
            scaling_bands(&[Mat::zeros(2, 2)], &[Scalings::identity(&rep)], &[1.0], 0).unwrap_err();
        assert!(e.to_string().contains("block 0"), "{e}");
        let w = [1.0, 2.0];
        assert!(fit_magnitude_band(&w, &[1.0, 2.0], &[1.0, 1.0], &FitOptions::default()).is_err());
    }

    #[test]
    fn zero_matrix_has_the_capped_band() {
        let s = structure();
        let m = vec![Mat::<c64>::zeros(4, 4)];
        let b = scaling_bands(&m, &[Scalings::identity(&s)], &[1.0], 2).unwrap();
        assert_eq!(b.shrink, vec![1.0]);
        let cap = tol::FIT_BAND_MAX_LOG.exp();
        assert!((b.upper[0][0] - cap).abs() < 1e-12 && (b.lower[1][0] - 1.0 / cap).abs() < 1e-12);
        assert_eq!((b.lower[2][0], b.upper[2][0]), (1.0, 1.0));
    }
}
