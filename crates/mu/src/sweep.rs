//! μ bounds of a system over frequency, with refinement of the peak:
//! $$\underline\mu(\omega_k) \le \mu_\Delta(G(j\omega_k)) \le \bar\mu(\omega_k),\qquad
//!   \text{peak} = \max_k \bar\mu(\omega_k),$$
//! at `s = jω` (continuous) or `z = e^{jωT}` (discrete, sample time T).
//!
//! # Method
//! * **Evaluation**: one Hessenberg reduction of A (Laub 1981,
//!   [`statespace::freq::HessenbergRealization`]), then `O(n²m)` per frequency.
//! * **Parallelism and warm starts**: the grid is cut into chunks of `tol::SWEEP_CHUNK`
//!   consecutive points (by position, independent of the thread count); rayon runs the chunks
//!   in parallel, and inside a chunk each point warm-starts the upper bound's descent from the
//!   previous point's D and the power iteration from its vectors (μ and its scalings vary
//!   continuously with ω away from non-smooth points). A point whose warm-started gap exceeds
//!   `tol::SWEEP_RESTART_GAP` is re-run cold with seeded random restarts. Seeds depend only on
//!   the point's index, so the result is bit-for-bit identical for any number of threads.
//! * **Per point** (complex structures, fast bound): the gap-first path of [`crate::mussv()`]
//!   with `gap_target` = `tol::SWEEP_GAP_TARGET` (1e-4) and power-iteration tolerance
//!   `tol::SWEEP_POWER_TOL`: the warm-started power iteration converges in ~20 steps, the D of
//!   its fixed point certifies the upper bound by one Cholesky factorisation, and the descent
//!   runs only where that fails. Profile of the 1000-point, 20-state, four-3×3-block benchmark
//!   (`examples/bench_mu.rs`, one core): frequency response 13 ms, power iterations ~25 ms,
//!   small eigenproblems and certificates ~15 ms: 35 ms in all on an idle core (55–80 ms
//!   on the shared, loaded build machine), against 600 ms when every point ran the
//!   quasi-Newton descent (≈ 480 µs per point: ~10 SVDs of 12×12).
//! * **Peak refinement**: golden-section search (Kiefer 1953, "Sequential minimax search for a
//!   maximum", Proc. AMS 4) for the maximum of μ̄(ω) on the two grid cells around the grid
//!   maximum, in ln ω for continuous systems with a positive bracket (ω itself otherwise),
//!   stopped at `ω_hi/ω_lo − 1 ≤ tol` or after `max_evaluations` points. It assumes μ̄ is
//!   unimodal on the bracket, which holds near a resonance peak once the grid resolves it; the
//!   refined points are added to the result, so the reported peak is never below the grid's.

use crate::error::MuError;
use crate::lower_power_iteration::LowerOptions;
use crate::mussv::{MuBounds, MussvOptions, UpperChoice, mussv};
use crate::tol;
use dscale::{BlockStructure, FastOptions, GScalings, LmiOptions, Scalings};
use faer::{Mat, c64};
use rayon::prelude::*;
use statespace::freq::{HessenbergRealization, frequency_grid};
use statespace::{Ss, Time};

/// How [`mussv_system`] refines the peak of the upper bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refinement {
    /// Report the grid maximum as it is.
    Off,
    /// Golden-section search around the grid maximum.
    GoldenSection {
        /// Relative bracket width at which to stop (`0.0` → `tol::REFINE_TOL`).
        tol: f64,
        /// Maximum added evaluations (`0` → `tol::REFINE_MAX_EVALUATIONS`).
        max_evaluations: usize,
    },
}

impl Default for Refinement {
    fn default() -> Refinement {
        Refinement::GoldenSection {
            tol: tol::REFINE_TOL,
            max_evaluations: tol::REFINE_MAX_EVALUATIONS,
        }
    }
}

/// Options of [`mussv_system`].
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOptions {
    /// Upper bound at each point (fast by default).
    pub upper: UpperChoice,
    /// Fast upper bound options (their `warm_start` is ignored: the sweep manages it).
    pub fast: FastOptions,
    /// LMI options for [`UpperChoice::Lmi`] (`warm_start` and `warm_start_g` ignored: the
    /// sweep warm-starts D from the previous point and G cold: a warm G gave other optimal G
    /// where the optimum is not unique, and worse mixed D-K designs, docs/paper-reproduction.md).
    pub lmi: LmiOptions,
    /// Lower bound options: `restarts` and `seed` are used for cold points; `warm_start` and
    /// `target` are managed by the sweep.
    pub lower: LowerOptions,
    /// Peak refinement.
    pub refinement: Refinement,
    /// Points per decade of the automatic grid (`0` → `tol::SWEEP_POINTS_PER_DECADE`).
    pub points_per_decade: usize,
    /// Relative gap at which a point's bounds are accepted (`0.0` → `tol::SWEEP_GAP_TARGET`),
    /// see [`MussvOptions::gap_target`].
    pub gap_target: f64,
}

impl Default for SweepOptions {
    fn default() -> SweepOptions {
        SweepOptions {
            upper: UpperChoice::Fast,
            fast: FastOptions::default(),
            lmi: LmiOptions::default(),
            lower: LowerOptions {
                tol: tol::SWEEP_POWER_TOL,
                polish_starts: tol::SWEEP_POLISH_STARTS,
                ..LowerOptions::default()
            },
            refinement: Refinement::default(),
            points_per_decade: tol::SWEEP_POINTS_PER_DECADE,
            gap_target: tol::SWEEP_GAP_TARGET,
        }
    }
}

/// μ bounds over frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct MuSweep {
    /// Frequencies in rad/s, ascending: the grid plus the refinement points.
    pub omega: Vec<f64>,
    /// Lower bound at each frequency.
    pub lower: Vec<f64>,
    /// Upper bound at each frequency.
    pub upper: Vec<f64>,
    /// D scalings of the upper bound at each frequency (for D-K iteration's fit).
    pub d: Vec<Scalings>,
    /// G scalings at each frequency (`None` unless the LMI D, G bound was used).
    pub g: Vec<Option<GScalings>>,
    /// Largest upper bound over the evaluated frequencies (a bound on sup μ only on those
    /// frequencies; the refinement makes it the local maximum of μ̄ to `tol`).
    pub peak_upper: f64,
    /// Frequency of `peak_upper`.
    pub peak_frequency: f64,
    /// Largest lower bound over the evaluated frequencies: a guaranteed lower bound on
    /// sup_ω μ(G(jω)), certified by `peak_delta`.
    pub peak_lower: f64,
    /// Frequency of `peak_lower`.
    pub peak_lower_frequency: f64,
    /// The destabilising Δ at `peak_lower_frequency` (σ̄ = 1/peak_lower).
    pub peak_delta: Mat<c64>,
    /// Largest relative gap `(upper − lower)/upper` over the evaluated frequencies.
    pub max_gap: f64,
    /// Largest σ_min(I − MΔ) over the evaluated frequencies with a positive lower bound.
    pub max_singularity_residual: f64,
    /// Points added by the refinement.
    pub refinement_points: usize,
}

/// Structured singular value bounds of a system over frequency (MATLAB `mussv` on `frd`).
///
/// $$\underline\mu(\omega) \le \mu_\Delta(G(j\omega)) \le \bar\mu(\omega)$$
///
/// # Arguments
/// * `sys` — the system, continuous or discrete; its p×m response must fit `s`
///   (p = Σ cᵢ, m = Σ rᵢ).
/// * `s` — the block structure.
/// * `omega` — frequencies in rad/s (finite, ≥ 0), or `None` for the automatic grid of
///   [`statespace::freq::frequency_grid`] with `opts.points_per_decade`.
/// * `opts` — bounds, refinement and grid options.
///
/// # Tolerances
/// `tol::SWEEP_RESTART_GAP` (when to restart a point cold), `tol::REFINE_TOL` (peak bracket).
///
/// # Errors
/// [`MuError::SystemMismatch`] when the response does not fit `s`; [`MuError::EmptyGrid`];
/// [`MuError::BadFrequency`] for NaN, ±∞ or negative frequencies; [`MuError::Ss`] when a
/// frequency is a pole (`PoleAt`) or the automatic grid fails; the errors of
/// [`crate::mussv()`] at a point.
///
/// # Method
/// Hessenberg evaluation, chunked rayon parallelism with warm starts, golden-section peak
/// refinement; see the module documentation.
///
/// # Numerical aspects
/// Each point's bounds are certified as in [`crate::mussv()`]. Results are deterministic and do
/// not depend on the number of rayon threads.
///
/// # Example
/// ```
/// use dscale::BlockStructure;
/// use faer::mat;
/// use mu::{SweepOptions, mussv_system};
/// use statespace::Ss;
/// // G(s) = 1/(s + 1) with one 1×1 block: μ = |G(jω)|, peak 1 at ω = 0.
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let s = BlockStructure::from_matlab(&[[1, 1]]).unwrap();
/// let r = mussv_system(&g, &s, Some(&[0.0, 1.0, 10.0]), &SweepOptions::default()).unwrap();
/// assert!((r.peak_upper - 1.0).abs() < 1e-9 && r.peak_frequency < 1e-3);
/// let k = r.omega.iter().position(|w| *w == 1.0).unwrap();
/// assert!((r.upper[k] - 0.5f64.sqrt()).abs() < 1e-9);
/// ```
#[doc(alias = "mussv")]
pub fn mussv_system(
    sys: &Ss,
    s: &BlockStructure,
    omega: Option<&[f64]>,
    opts: &SweepOptions,
) -> Result<MuSweep, MuError> {
    let (need_rows, need_cols) = (s.delta_cols(), s.delta_rows());
    if sys.noutputs() != need_rows || sys.ninputs() != need_cols {
        return Err(MuError::SystemMismatch {
            outputs: sys.noutputs(),
            inputs: sys.ninputs(),
            need_rows,
            need_cols,
        });
    }
    let grid = match omega {
        Some(w) => w.to_vec(),
        None => {
            let ppd = if opts.points_per_decade == 0 {
                tol::SWEEP_POINTS_PER_DECADE
            } else {
                opts.points_per_decade
            };
            frequency_grid(sys, ppd)?
        }
    };
    if grid.is_empty() {
        return Err(MuError::EmptyGrid);
    }
    if let Some((index, &value)) =
        grid.iter().enumerate().find(|(_, w)| !(w.is_finite() && **w >= 0.0))
    {
        return Err(MuError::BadFrequency { index, value });
    }
    let ctx = Context { hr: HessenbergRealization::new(sys)?, time: sys.time(), s, opts };

    // Sort once so that warm starts follow the frequency; remember nothing else.
    let mut grid = grid;
    grid.sort_by(f64::total_cmp);
    let chunks: Vec<(usize, &[f64])> =
        grid.chunks(tol::SWEEP_CHUNK).enumerate().map(|(k, c)| (k * tol::SWEEP_CHUNK, c)).collect();
    let results: Vec<Vec<MuBounds>> = chunks
        .par_iter()
        .map(|&(first, ws)| {
            let mut out: Vec<MuBounds> = Vec::with_capacity(ws.len());
            for (k, &w) in ws.iter().enumerate() {
                let b = ctx.point(w, out.last(), first + k)?;
                out.push(b);
            }
            Ok(out)
        })
        .collect::<Result<_, MuError>>()?;
    let mut points: Vec<(f64, MuBounds)> =
        grid.iter().copied().zip(results.into_iter().flatten()).collect();

    let refinement_points = match opts.refinement {
        Refinement::Off => 0,
        Refinement::GoldenSection { tol: rtol, max_evaluations } => {
            let rtol = if rtol > 0.0 { rtol } else { tol::REFINE_TOL };
            let max_eval =
                if max_evaluations == 0 { tol::REFINE_MAX_EVALUATIONS } else { max_evaluations };
            ctx.refine(&mut points, rtol, max_eval)?
        }
    };
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(assemble(points, refinement_points))
}

struct Context<'a> {
    hr: HessenbergRealization,
    time: Time,
    s: &'a BlockStructure,
    opts: &'a SweepOptions,
}

impl Context<'_> {
    fn gap_target(&self) -> f64 {
        if self.opts.gap_target > 0.0 { self.opts.gap_target } else { tol::SWEEP_GAP_TARGET }
    }

    /// Bounds at one frequency, warm-started from `prev` when given. `index` seeds the
    /// restarts.
    fn point(&self, w: f64, prev: Option<&MuBounds>, index: usize) -> Result<MuBounds, MuError> {
        let z = match self.time {
            Time::Continuous => c64::new(0.0, w),
            Time::Discrete { ts } => c64::new((w * ts).cos(), (w * ts).sin()),
        };
        let m = self.hr.evaluate(z)?;
        let seed = self.opts.lower.seed ^ (index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let cold_lower =
            LowerOptions { seed, warm_start: None, target: None, ..self.opts.lower.clone() };
        let mut mo = MussvOptions {
            upper: self.opts.upper,
            fast: FastOptions { warm_start: None, ..self.opts.fast.clone() },
            lmi: LmiOptions { warm_start: None, warm_start_g: None, ..self.opts.lmi.clone() },
            lower: cold_lower.clone(),
            gap_target: self.gap_target(),
        };
        let Some(prev) = prev else { return mussv(m.as_ref(), self.s, &mo) };
        mo.fast.warm_start = Some(prev.d.clone());
        mo.lmi.warm_start = Some(prev.d.clone());
        mo.lower = LowerOptions {
            restarts: 0,
            warm_start: Some(prev.lower_detail.vectors.clone()),
            ..cold_lower.clone()
        };
        let mut b = mussv(m.as_ref(), self.s, &mo)?;
        if b.gap > tol::SWEEP_RESTART_GAP.max(self.gap_target()) {
            // The warm start may sit on a local maximum: restart the lower bound cold (the
            // upper bound's descent is global for full blocks, so it is kept), and also the
            // upper bound cold in case its warm start slowed it.
            let cold = MussvOptions {
                fast: FastOptions { warm_start: None, ..self.opts.fast.clone() },
                lmi: LmiOptions { warm_start: None, warm_start_g: None, ..self.opts.lmi.clone() },
                lower: cold_lower,
                upper: self.opts.upper,
                gap_target: self.gap_target(),
            };
            let c = mussv(m.as_ref(), self.s, &cold)?;
            let lower =
                if c.lower > b.lower { c.lower_detail.clone() } else { b.lower_detail.clone() };
            let upper =
                if c.upper < b.upper { c.upper_detail.clone() } else { b.upper_detail.clone() };
            b = crate::mussv::combine(lower, upper);
        }
        Ok(b)
    }

    /// Golden-section search of the upper bound's maximum around the grid maximum; appends
    /// the evaluated points and returns their number.
    fn refine(
        &self,
        points: &mut Vec<(f64, MuBounds)>,
        rtol: f64,
        max_eval: usize,
    ) -> Result<usize, MuError> {
        if points.len() < 2 {
            return Ok(0);
        }
        let Some(k) = argmax(points.iter().map(|p| p.1.upper)) else { return Ok(0) };
        let lo = points[k.saturating_sub(1)].0;
        let hi = points[(k + 1).min(points.len() - 1)].0;
        if hi.is_nan() || lo.is_nan() || hi <= lo {
            return Ok(0);
        }
        let logscale = matches!(self.time, Time::Continuous) && lo > 0.0;
        let (to_x, to_w): (Map, Map) = if logscale { (f64::ln, f64::exp) } else { (|w| w, |x| x) };
        let (mut a, mut b) = (to_x(lo), to_x(hi));
        let inv_phi = (5f64.sqrt() - 1.0) / 2.0;
        let base = points.len();
        let warm = points[k].1.clone();
        let mut added: Vec<(f64, MuBounds)> = Vec::new();
        let eval = |x: f64, added: &mut Vec<(f64, MuBounds)>| -> Result<f64, MuError> {
            let w = to_w(x);
            let bnd = self.point(w, Some(&warm), base + added.len())?;
            let u = bnd.upper;
            added.push((w, bnd));
            Ok(u)
        };
        let mut x1 = b - inv_phi * (b - a);
        let mut x2 = a + inv_phi * (b - a);
        let mut f1 = eval(x1, &mut added)?;
        let mut f2 = eval(x2, &mut added)?;
        let width = |a: f64, b: f64| {
            if logscale { (b - a).exp() - 1.0 } else { (b - a) / to_w(b).max(tol::EPS) }
        };
        while added.len() < max_eval && width(a, b) > rtol {
            if f1 >= f2 {
                b = x2;
                (x2, f2) = (x1, f1);
                x1 = b - inv_phi * (b - a);
                f1 = eval(x1, &mut added)?;
            } else {
                a = x1;
                (x1, f1) = (x2, f2);
                x2 = a + inv_phi * (b - a);
                f2 = eval(x2, &mut added)?;
            }
        }
        let n = added.len();
        points.extend(added);
        Ok(n)
    }
}

/// A change of variable ω ↔ x of the refinement.
type Map = fn(f64) -> f64;

fn argmax(v: impl Iterator<Item = f64>) -> Option<usize> {
    v.enumerate().max_by(|a, b| a.1.total_cmp(&b.1)).map(|(k, _)| k)
}

fn assemble(points: Vec<(f64, MuBounds)>, refinement_points: usize) -> MuSweep {
    let ku = argmax(points.iter().map(|p| p.1.upper)).unwrap_or(0);
    let kl = argmax(points.iter().map(|p| p.1.lower)).unwrap_or(0);
    let max_gap = points.iter().map(|p| p.1.gap).fold(0.0, f64::max);
    let max_res = points
        .iter()
        .filter(|p| p.1.lower > 0.0)
        .map(|p| p.1.singularity_residual)
        .fold(0.0, f64::max);
    let (peak_upper, peak_frequency) = (points[ku].1.upper, points[ku].0);
    let (peak_lower, peak_lower_frequency) = (points[kl].1.lower, points[kl].0);
    let peak_delta = points[kl].1.delta_worst.clone();
    let mut sweep = MuSweep {
        omega: Vec::with_capacity(points.len()),
        lower: Vec::with_capacity(points.len()),
        upper: Vec::with_capacity(points.len()),
        d: Vec::with_capacity(points.len()),
        g: Vec::with_capacity(points.len()),
        peak_upper,
        peak_frequency,
        peak_lower,
        peak_lower_frequency,
        peak_delta,
        max_gap,
        max_singularity_residual: max_res,
        refinement_points,
    };
    for (w, b) in points {
        sweep.omega.push(w);
        sweep.lower.push(b.lower);
        sweep.upper.push(b.upper);
        sweep.d.push(b.d);
        sweep.g.push(b.g);
    }
    sweep
}

#[cfg(test)]
mod tests {
    use super::*;
    use dscale::Block;
    use faer::mat;

    fn two_by_two() -> Ss {
        // A lightly damped mode coupling two channels.
        let a = mat![[-0.1, 5.0], [-5.0, -0.1]];
        let b = mat![[1.0, 0.5], [0.0, 1.0]];
        let c = mat![[1.0, 0.0], [0.3, 1.0]];
        Ss::new(a, b, c, Mat::zeros(2, 2)).unwrap()
    }

    #[test]
    fn refinement_finds_the_resonance_between_grid_points() {
        let g = two_by_two();
        let s = BlockStructure::new(vec![Block::Full { rows: 1, cols: 1 }; 2]).unwrap();
        let grid = statespace::freq::logspace(0.0, 1.0, 12);
        let off = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };
        let coarse = mussv_system(&g, &s, Some(&grid), &off).unwrap();
        let fine = mussv_system(&g, &s, Some(&grid), &SweepOptions::default()).unwrap();
        assert!(fine.refinement_points > 0);
        assert!(fine.peak_upper >= coarse.peak_upper);
        // A dense grid around the peak never beats the refined value.
        let dense: Vec<f64> = (0..401).map(|k| 4.5 + k as f64 * 0.0025).collect();
        let d = mussv_system(&g, &s, Some(&dense), &off).unwrap();
        assert!(
            d.peak_upper <= fine.peak_upper * (1.0 + 1e-6),
            "{} > {}",
            d.peak_upper,
            fine.peak_upper
        );
        assert!(fine.max_gap < 1e-4);
        assert_eq!(fine.omega.len(), grid.len() + fine.refinement_points);
        assert!(fine.omega.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn thread_count_does_not_change_the_result() {
        let g = two_by_two();
        let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let grid = statespace::freq::logspace(-1.0, 2.0, 100);
        let run =
            |threads: usize| {
                rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(
                    || mussv_system(&g, &s, Some(&grid), &SweepOptions::default()).unwrap(),
                )
            };
        assert_eq!(run(1), run(4));
    }

    #[test]
    fn discrete_system_is_evaluated_on_the_unit_circle() {
        // x⁺ = 0.5x + u, y = x: |G(e^{jωT})| = 1/|e^{jωT} − 0.5|, largest (2) at ω = 0.
        let g = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        let s = BlockStructure::from_matlab(&[[1, 1]]).unwrap();
        let r = mussv_system(&g, &s, Some(&[0.0, 10.0, 31.4]), &SweepOptions::default()).unwrap();
        assert!((r.peak_upper - 2.0).abs() < 1e-9);
        let z = c64::new(1.0f64.cos(), 1.0f64.sin());
        let want = 1.0 / (z - c64::new(0.5, 0.0)).norm();
        let k = r.omega.iter().position(|w| *w == 10.0).unwrap();
        assert!((r.upper[k] - want).abs() < 1e-9);
    }

    #[test]
    fn bad_grids_and_sizes_are_errors() {
        let g = two_by_two();
        let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let o = SweepOptions::default();
        assert_eq!(mussv_system(&g, &s, Some(&[]), &o), Err(MuError::EmptyGrid));
        assert!(matches!(
            mussv_system(&g, &s, Some(&[1.0, f64::NAN]), &o),
            Err(MuError::BadFrequency { index: 1, value }) if value.is_nan()
        ));
        assert!(matches!(
            mussv_system(&g, &s, Some(&[1.0, -2.0]), &o),
            Err(MuError::BadFrequency { index: 1, .. })
        ));
        let s3 = BlockStructure::from_matlab(&[[2, 1]]).unwrap();
        assert!(matches!(
            mussv_system(&g, &s3, Some(&[1.0]), &o),
            Err(MuError::SystemMismatch { outputs: 2, inputs: 2, need_rows: 1, need_cols: 2 })
        ));
        let integ = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let s1 = BlockStructure::from_matlab(&[[1, 1]]).unwrap();
        assert!(matches!(mussv_system(&integ, &s1, Some(&[0.0]), &o), Err(MuError::Ss(_))));
    }

    #[test]
    fn sweep_upper_bounds_match_the_lmi_optimum() {
        // Four full blocks (where the D bound need not equal μ) on a 6-state system: the
        // gap-first sweep stays within 1e-3 of the exact D LMI at sampled points.
        let mut g = testkit::strategies::rng(5);
        let a = testkit::strategies::random_stable(&mut g, 6);
        let b = testkit::strategies::random_mat(&mut g, 6, 4);
        let c = testkit::strategies::random_mat(&mut g, 4, 6);
        let d = testkit::strategies::random_mat(&mut g, 4, 4);
        let sys = Ss::new(a, b, c, d).unwrap();
        let s = BlockStructure::new(vec![Block::Full { rows: 1, cols: 1 }; 4]).unwrap();
        let omega = statespace::freq::logspace(-1.0, 1.0, 40);
        let opts = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };
        let r = mussv_system(&sys, &s, Some(&omega), &opts).unwrap();
        let hr = HessenbergRealization::new(&sys).unwrap();
        for k in (0..omega.len()).step_by(8) {
            let m = hr.evaluate(c64::new(0.0, omega[k])).unwrap();
            let lmi = dscale::upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
            let rel = (r.upper[k] - lmi.bound) / lmi.bound;
            assert!(
                rel.abs() < 1e-3,
                "ω = {}: sweep {} vs LMI {}",
                omega[k],
                r.upper[k],
                lmi.bound
            );
            assert!(r.lower[k] <= r.upper[k]);
        }
    }

    #[test]
    fn automatic_grid_covers_the_resonance() {
        let g = two_by_two();
        let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let r = mussv_system(&g, &s, None, &SweepOptions::default()).unwrap();
        assert!(r.omega.len() > 30);
        assert!((r.peak_frequency - 5.0).abs() < 0.2, "{}", r.peak_frequency);
    }
}
