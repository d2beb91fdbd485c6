//! Robust stability margin of an uncertain system,
//! $$ k_{\max} = \frac{1}{\sup_\omega \mu_\Delta\bigl(M_{11}(j\omega)\bigr)}, $$
//! the largest factor by which every atom's normalised range may be scaled with the system
//! staying stable (1 = the stated ranges; > 1 means robustly stable with room to spare).
//!
//! # Method
//! 1. The nominal system (Δ = 0, i.e. M) must be stable; then by the small-gain / main-loop
//!    theorem the system is stable for all Δ with ‖Δ‖ < k iff μ_Δ(M₁₁(jω)) < 1/k for all ω
//!    (Doyle 1982; Zhou, Doyle & Glover 1996, Thm. 11.8 and §11.3 for mixed real/complex Δ).
//! 2. μ bounds over a frequency grid by [`mu::mussv_system`] (the grid of
//!    [`statespace::freq::frequency_grid`] plus ω = 0, golden-section refinement of the peak);
//!    with real atoms the D,G-scaling LMI upper bound is used (Fan, Tits & Doyle 1991), else
//!    the fast complex one. `margin_lower = 1/peak μ̄`.
//! 3. **Destabilising perturbation.** Candidate directions Q (each block of norm ≤ 1): the
//!    μ lower bound's Δ at its frequency ω₀, and ±1 on each real atom alone. Complex blocks
//!    are realised as stable real-rational all-pass interpolants with the same norm and the
//!    prescribed value at jω₀ (the construction in the necessity proof of the small-gain
//!    theorem, Zhou, Doyle & Glover 1996, Thm. 9.1: a first-order all-pass per entry of a
//!    rank-one block). Along each ray t·Q the closed loop F_u(M, tQ(s)) is checked for
//!    stability by its poles at `LINE_SEARCH_POINTS` scales up to `LINE_SEARCH_REACH/μ̄`,
//!    and the first unstable cell is bisected. The smallest destabilising scale is
//!    `margin_upper` (certified by the poles, not by the grid), its crossing pole gives the
//!    critical frequency, and μ is evaluated there as well, so a peak of real μ that falls
//!    between grid points (real μ is discontinuous in ω) still enters `margin_lower`.
//!
//! A ucomplex atom is a constant complex number, which a real model cannot hold: its line
//! search uses the all-pass stand-in (same value at jω_c), and `worst` reports the complex
//! constant, which makes det(I − M₁₁(jω_c)Δ) = 0. An ultidyn used k times is analysed as k
//! independent full blocks; `worst` gives the first copy's value.
//!
//! # Numerical aspects
//! `margin_upper` is a true upper bound (a destabilising perturbation of that size exists).
//! `margin_lower` is a lower bound over the evaluated frequencies (as MATLAB's `robstab`);
//! `grid_missed_peak` flags the case where it exceeded `margin_upper` and was clamped.
//!
//! References: J. C. Doyle, "Analysis of feedback systems with structured uncertainties",
//! IEE Proc. D 129(6), 1982; P. M. Young, M. P. Newlin, J. C. Doyle, "μ analysis with real
//! parametric uncertainty", Proc. 30th IEEE CDC, 1991.

use crate::atom::AtomKind;
use crate::error::{Result, UncertainError};
use crate::lftdata::{AtomValue, LftData, lftdata};
use crate::tol;
use crate::uss::Uss;
use dscale::{Block, BlockStructure};
use faer::{Mat, MatRef, c64};
use mu::{MuSweep, MussvOptions, SweepOptions, UpperChoice, mussv, mussv_system};
use statespace::analysis::stability_margin;
use statespace::freq::{evalfr, frequency_grid};
use statespace::interconnect::{append, hconcat, scale, select, vconcat};
use statespace::{Ss, Time};

/// Options of [`robstab()`] (and of the sweeps of [`crate::wcgain()`] and [`crate::robperf`]).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RobustOptions {
    /// Frequencies in rad/s; `None` → the automatic grid plus ω = 0.
    pub omega: Option<Vec<f64>>,
    /// Points per decade of the automatic grid (`0` → `tol::POINTS_PER_DECADE`).
    pub points_per_decade: usize,
    /// μ upper bound; `None` → LMI (D, G) when there are real atoms, fast complex otherwise.
    pub upper: Option<UpperChoice>,
}

/// The value of one atom in a worst-case perturbation, in the atom's own units.
#[derive(Debug, Clone, PartialEq)]
pub enum WorstValue {
    /// A real parameter value.
    Real(f64),
    /// A complex parameter value.
    Complex(c64),
    /// Dynamics: the value at the critical frequency and a stable realization with that value
    /// there and ‖·‖∞ = its largest singular value.
    Dynamics {
        /// Δ(jω_c) in own units (rows×cols).
        at_frequency: Mat<c64>,
        /// A real-rational stable Δ(s) interpolating it.
        realization: Box<Ss>,
    },
}

/// The robust stability margin with its destabilising perturbation.
#[derive(Debug, Clone, PartialEq)]
pub struct RobStab {
    /// Lower bound on the margin (1/peak μ̄ over the evaluated frequencies; `∞` if μ̄ ≡ 0).
    pub margin_lower: f64,
    /// Upper bound: a destabilising perturbation of this normalised size exists (`∞` if none
    /// was found).
    pub margin_upper: f64,
    /// Frequency (rad/s) at which the worst perturbation puts a pole on the stability
    /// boundary.
    pub critical_frequency: f64,
    /// Per-atom destabilising values in the atoms' own units, in Δ order.
    pub worst: Vec<(String, WorstValue)>,
    /// The closed-loop pole on (within the line-search tolerance of) the stability boundary at
    /// the worst perturbation, when the line search found one.
    pub destabilizing_pole: Option<c64>,
    /// μ bounds of M₁₁ over frequency.
    pub sweep: MuSweep,
    /// μ bounds at the critical frequency, when it was not a grid point: `(lower, upper)`.
    pub at_critical: Option<(f64, f64)>,
    /// `true` when 1/peak μ̄ exceeded `margin_upper` (a peak between the grid points) and
    /// `margin_lower` was clamped to `margin_upper`.
    pub grid_missed_peak: bool,
    /// Spectral abscissa of the nominal system (negative: nominally stable).
    pub nominal_abscissa: f64,
}

impl RobStab {
    /// The worst values as [`crate::usubs`] arguments (complex values cannot be substituted
    /// into a real model and are left out).
    pub fn worst_values(&self) -> Vec<(&str, AtomValue)> {
        self.worst
            .iter()
            .filter_map(|(n, v)| match v {
                WorstValue::Real(x) => Some((n.as_str(), AtomValue::Real(*x))),
                WorstValue::Dynamics { realization, .. } => {
                    Some((n.as_str(), AtomValue::Dynamics(realization.clone())))
                }
                WorstValue::Complex(_) => None,
            })
            .collect()
    }
}

/// Checks nominal stability and returns the spectral abscissa (or radius).
pub(crate) fn check_nominal(m: &Ss) -> Result<f64> {
    let sm = stability_margin(m)?;
    if !sm.stable {
        let p = sm.critical_pole.unwrap_or(c64::new(sm.abscissa, 0.0));
        return Err(UncertainError::NominallyUnstable { pole_re: p.re, pole_im: p.im });
    }
    Ok(sm.abscissa)
}

/// The frequency grid of a robust analysis.
pub(crate) fn grid(sys: &Ss, opts: &RobustOptions) -> Result<Vec<f64>> {
    if let Some(w) = &opts.omega {
        return Ok(w.clone());
    }
    if sys.nstates() == 0 {
        return Ok(vec![0.0]);
    }
    let ppd =
        if opts.points_per_decade == 0 { tol::POINTS_PER_DECADE } else { opts.points_per_decade };
    let mut w = frequency_grid(sys, ppd)?;
    if !w.contains(&0.0) {
        w.insert(0, 0.0);
    }
    Ok(w)
}

pub(crate) fn sweep_options(s: &BlockStructure, opts: &RobustOptions) -> SweepOptions {
    let upper =
        opts.upper.unwrap_or(if s.has_real() { UpperChoice::Lmi } else { UpperChoice::Fast });
    SweepOptions { upper, ..SweepOptions::default() }
}

/// A SISO stable real-rational g(s) with |g(jω)| = |z| for all ω and g(jω₀) = z: a constant
/// for real z (or ω₀ = 0, or discrete time), else ±|z|(α − s)/(α + s).
fn allpass(z: c64, w0: f64, time: Time) -> Result<Ss> {
    let r = z.norm();
    let phi = z.im.atan2(z.re);
    let to_real = phi.abs().min(std::f64::consts::PI - phi.abs());
    if r == 0.0 || w0 == 0.0 || time.is_discrete() || to_real <= 2.0 * tol::ALLPASS_RATIO {
        let g = if z.re < 0.0 { -r } else { r };
        return Ok(Ss::gain(faer::mat![[g]]));
    }
    let (g, alpha) = if phi < 0.0 {
        (r, w0 / (-phi / 2.0).tan())
    } else {
        (-r, w0 / ((std::f64::consts::PI - phi) / 2.0).tan())
    };
    // g(α − s)/(α + s) = −g + 2αg/(s + α).
    Ok(Ss::new(
        faer::mat![[-alpha]],
        faer::mat![[1.0]],
        faer::mat![[2.0 * alpha * g]],
        faer::mat![[-g]],
    )?)
}

/// A stable realization of a structured Δ given at jω₀ (blocks of `s`), each block with the
/// same norm as at ω₀: real blocks constant (real part), complex scalars all-pass, full
/// blocks a rank-one all-pass interpolant of their dominant singular pair.
pub(crate) fn realize_delta(
    q: MatRef<'_, c64>,
    s: &BlockStructure,
    w0: f64,
    time: Time,
) -> Result<Ss> {
    let mut parts = Vec::with_capacity(s.blocks().len());
    for (b, (ro, co)) in s.blocks().iter().zip(s.offsets()) {
        match *b {
            Block::RepeatedReal { size } => {
                let d = q[(ro, co)].re;
                parts.push(Ss::gain(Mat::from_fn(size, size, |i, j| if i == j { d } else { 0.0 })));
            }
            Block::RepeatedComplex { size } => {
                let g = allpass(q[(ro, co)], w0, time)?;
                let copies: Vec<&Ss> = std::iter::repeat_n(&g, size).collect();
                parts.push(append(&copies)?);
            }
            Block::Full { rows, cols } => {
                let blk = q.submatrix(ro, co, rows, cols).to_owned();
                let svd = blk.svd().map_err(|_| {
                    UncertainError::Mu(mu::MuError::Decomposition {
                        what: "SVD of a Δ block",
                        n: rows.max(cols),
                    })
                })?;
                let sigma = svd.S().column_vector()[0].re;
                let (u, v) = (svd.U().col(0), svd.V().col(0));
                let ucol: Vec<Ss> =
                    (0..rows).map(|i| allpass(u[i] * sigma, w0, time)).collect::<Result<_>>()?;
                let vrow: Vec<Ss> =
                    (0..cols).map(|j| allpass(v[j].conj(), w0, time)).collect::<Result<_>>()?;
                let ur: Vec<&Ss> = ucol.iter().collect();
                let vr: Vec<&Ss> = vrow.iter().collect();
                let col = vconcat(&ur)?;
                let row = hconcat(&vr)?;
                parts.push(statespace::series(&row, &col)?);
            }
        }
    }
    let refs: Vec<&Ss> = parts.iter().collect();
    Ok(append(&refs)?)
}

/// Closed-loop stability of F_u(M, Δ) with its least stable pole; an ill-posed loop counts as
/// unstable.
fn closed_loop(delta: &Ss, m: &Ss) -> Result<(bool, Option<c64>)> {
    match statespace::lft_upper(delta, m) {
        Ok(cl) => {
            let sm = stability_margin(&cl)?;
            Ok((sm.stable, sm.critical_pole))
        }
        Err(statespace::SsError::IllPosed { .. }) => Ok((false, None)),
        Err(e) => Err(e.into()),
    }
}

/// Result of a line search along one direction.
struct RayHit {
    scale: f64,
    pole: Option<c64>,
    direction: Mat<c64>,
    w0: f64,
}

/// Smallest t ∈ (0, t_max] with F_u(M, t·Q(s)) unstable, by a scan and bisection.
fn line_search(m: &Ss, q: &Ss, t_max: f64) -> Result<Option<(f64, Option<c64>)>> {
    let n = tol::LINE_SEARCH_POINTS;
    let mut lo = 0.0;
    let mut hi = None;
    for k in 1..=n {
        let t = t_max * k as f64 / n as f64;
        let (stable, pole) = closed_loop(&scale(q, t)?, m)?;
        if !stable {
            hi = Some((t, pole));
            break;
        }
        lo = t;
    }
    let Some((mut t_hi, mut pole)) = hi else { return Ok(None) };
    for _ in 0..tol::LINE_SEARCH_MAX_STEPS {
        if t_hi - lo <= tol::LINE_SEARCH_REL_TOL * t_hi {
            break;
        }
        let t = 0.5 * (lo + t_hi);
        let (stable, p) = closed_loop(&scale(q, t)?, m)?;
        if stable {
            lo = t;
        } else {
            t_hi = t;
            pole = p;
        }
    }
    Ok(Some((t_hi, pole)))
}

/// Worst values per atom from Δ = scale·Q at ω₀.
fn worst_from(
    data: &LftData,
    q: MatRef<'_, c64>,
    scale_t: f64,
    w0: f64,
    time: Time,
) -> Result<Vec<(String, WorstValue)>> {
    let mut out = Vec::with_capacity(data.atoms.len());
    for info in &data.atoms {
        let (ro, co) = (info.row_offset, info.col_offset);
        let v = match info.atom.kind() {
            AtomKind::Real { .. } => {
                let d = scale_t * q[(ro, co)].re;
                WorstValue::Real(info.atom.value_at(d).unwrap_or(f64::NAN))
            }
            AtomKind::Complex { nominal, radius } => {
                WorstValue::Complex(c64::new(*nominal, 0.0) + q[(ro, co)] * (scale_t * radius))
            }
            AtomKind::Dynamics { rows, cols, bound, .. } => {
                let blk =
                    Mat::from_fn(*rows, *cols, |i, j| q[(ro + i, co + j)] * (scale_t * bound));
                let s1 = BlockStructure::new(vec![Block::Full { rows: *rows, cols: *cols }])?;
                let realization = realize_delta(blk.as_ref(), &s1, w0, time)?;
                WorstValue::Dynamics { at_frequency: blk, realization: Box::new(realization) }
            }
        };
        out.push((info.atom.name().to_string(), v));
    }
    Ok(out)
}

/// Worst values per atom of the structured Δ `q` (already at its size) at ω₀.
pub(crate) fn worst_values_of(
    data: &LftData,
    q: MatRef<'_, c64>,
    w0: f64,
    time: Time,
) -> Result<Vec<(String, WorstValue)>> {
    worst_from(data, q, 1.0, w0, time)
}

/// Robust stability margin of an uncertain system (MATLAB `robstab`).
///
/// # Arguments
/// * `u` — the uncertain system; its nominal part must be stable.
/// * `opts` — frequency grid and μ upper bound.
///
/// # Errors
/// * [`UncertainError::InvalidArgument`] when `u` has no uncertainty.
/// * [`UncertainError::NominallyUnstable`] when M (Δ = 0) is not stable.
/// * [`UncertainError::Mu`] from the μ sweep (bad frequencies, a pole on the grid, …).
///
/// # Method
/// μ sweep of M₁₁, pole-certified line search for the destabilising perturbation, and μ at
/// its crossing frequency; see the module documentation.
///
/// # Example
/// ```
/// use uncertain::{Range, RobustOptions, Uss, feedback, robstab, ureal, utf};
/// use statespace::FeedbackSign;
/// // k/(s+1)³ in unit feedback, k = 4 ± 2: unstable at k = 8 (ω = √3), margin 2.
/// let k = ureal("k", 4.0, Range::PlusMinus(2.0))?;
/// let g = utf(&[k], &[1.0.into(), 3.0.into(), 3.0.into(), 1.0.into()])?;
/// let cl = feedback(&g, &Uss::from(1.0), FeedbackSign::Negative)?;
/// let r = robstab(&cl, &RobustOptions::default())?;
/// assert!((r.margin_upper - 2.0).abs() < 1e-6);
/// assert!((r.critical_frequency - 3f64.sqrt()).abs() < 1e-4);
/// # Ok::<(), uncertain::UncertainError>(())
/// ```
#[doc(alias = "robuststab")]
pub fn robstab(u: &Uss, opts: &RobustOptions) -> Result<RobStab> {
    if u.is_certain() {
        return Err(UncertainError::InvalidArgument(
            "robstab: the system has no uncertain atoms".into(),
        ));
    }
    let data = lftdata(u)?;
    let m = &data.m;
    let nominal_abscissa = check_nominal(m)?;
    let (nr, nc) = (data.structure.delta_rows(), data.structure.delta_cols());
    let m11 = select(m, &(0..nc).collect::<Vec<_>>(), &(0..nr).collect::<Vec<_>>())?;
    let w = grid(&m11, opts)?;
    let sopts = sweep_options(&data.structure, opts);
    let sweep = mussv_system(&m11, &data.structure, Some(&w), &sopts)?;
    let time = m.time();

    // Candidate directions.
    let mut dirs: Vec<(Mat<c64>, f64)> = Vec::new();
    if sweep.peak_lower > 0.0 {
        dirs.push((
            &sweep.peak_delta * faer::Scale(c64::new(sweep.peak_lower, 0.0)),
            sweep.peak_lower_frequency,
        ));
    }
    for info in &data.atoms {
        if matches!(info.atom.kind(), AtomKind::Real { .. }) {
            for sign in [1.0, -1.0] {
                let q = Mat::from_fn(nr, nc, |i, j| {
                    let inside = i >= info.row_offset
                        && i < info.row_offset + info.reps
                        && j == info.col_offset + (i - info.row_offset);
                    c64::new(if inside { sign } else { 0.0 }, 0.0)
                });
                dirs.push((q, 0.0));
            }
        }
    }
    let mut reach =
        if sweep.peak_upper > 0.0 { tol::LINE_SEARCH_REACH / sweep.peak_upper } else { 0.0 };
    if sweep.peak_lower > 0.0 {
        reach = reach.max(tol::LINE_SEARCH_REACH / sweep.peak_lower);
    }
    let mut best: Option<RayHit> = None;
    if reach > 0.0 {
        for (q, w0) in dirs {
            let realization = realize_delta(q.as_ref(), &data.structure, w0, time)?;
            if let Some((t, pole)) = line_search(m, &realization, reach)?
                && best.as_ref().is_none_or(|b| t < b.scale)
            {
                best = Some(RayHit { scale: t, pole, direction: q, w0 });
            }
        }
    }

    let mut peak_upper = sweep.peak_upper;
    let mut margin_upper =
        if sweep.peak_lower > 0.0 { 1.0 / sweep.peak_lower } else { f64::INFINITY };
    let mut at_critical = None;
    let (critical_frequency, worst, destabilizing_pole) = match &best {
        Some(hit) => {
            let wc = match hit.pole {
                Some(p) if time.is_discrete() => {
                    let ts = match time {
                        Time::Discrete { ts } => ts,
                        Time::Continuous => 1.0,
                    };
                    p.im.atan2(p.re).abs() / ts
                }
                Some(p) => p.im.abs(),
                None => hit.w0,
            };
            if !sweep.omega.contains(&wc) {
                let s = match time {
                    Time::Continuous => c64::new(0.0, wc),
                    Time::Discrete { ts } => c64::new((wc * ts).cos(), (wc * ts).sin()),
                };
                if let Ok(mw) = evalfr(&m11, s) {
                    let b = mussv(
                        mw.as_ref(),
                        &data.structure,
                        &MussvOptions { upper: sopts.upper, ..MussvOptions::default() },
                    )?;
                    peak_upper = peak_upper.max(b.upper);
                    if b.lower > 0.0 {
                        margin_upper = margin_upper.min(1.0 / b.lower);
                    }
                    at_critical = Some((b.lower, b.upper));
                }
            }
            margin_upper = margin_upper.min(hit.scale);
            (wc, worst_from(&data, hit.direction.as_ref(), hit.scale, hit.w0, time)?, hit.pole)
        }
        None if sweep.peak_lower > 0.0 => {
            let q = &sweep.peak_delta * faer::Scale(c64::new(sweep.peak_lower, 0.0));
            let wl = worst_from(
                &data,
                q.as_ref(),
                1.0 / sweep.peak_lower,
                sweep.peak_lower_frequency,
                time,
            )?;
            (sweep.peak_lower_frequency, wl, None)
        }
        None => (sweep.peak_frequency, Vec::new(), None),
    };
    let mut margin_lower = if peak_upper > 0.0 { 1.0 / peak_upper } else { f64::INFINITY };
    let grid_missed_peak = margin_lower > margin_upper;
    if grid_missed_peak {
        margin_lower = margin_upper;
    }
    Ok(RobStab {
        margin_lower,
        margin_upper,
        critical_frequency,
        worst,
        destabilizing_pole,
        sweep,
        at_critical,
        grid_missed_peak,
        nominal_abscissa,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Range, feedback, ultidyn, ureal, usubs, utf};
    use statespace::FeedbackSign;
    use statespace::analysis::poles;

    fn min_abs_re(sys: &Ss) -> f64 {
        poles(sys).unwrap().iter().map(|p| p.re.abs()).fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn first_order_loop_gain_margin() {
        // Plant 1/(s − 1) with gain k = 3 ± 50 % in negative feedback: pole at 1 − k,
        // unstable for k ≤ 1, so the margin is (3 − 1)/1.5 = 4/3 at ω = 0.
        let k = ureal("k", 3.0, Range::Percent(50.0)).unwrap();
        let p = Uss::certain(
            Ss::new(faer::mat![[1.0]], faer::mat![[1.0]], faer::mat![[1.0]], faer::mat![[0.0]])
                .unwrap(),
        );
        let cl = feedback(&p.times(&k).unwrap(), &Uss::from(1.0), FeedbackSign::Negative).unwrap();
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_upper - 4.0 / 3.0).abs() < 1e-8, "{r:?}");
        assert!((r.margin_lower - 4.0 / 3.0).abs() < 1e-4, "{}", r.margin_lower);
        assert!(r.critical_frequency.abs() < 1e-6);
        let WorstValue::Real(kw) = r.worst[0].1 else { panic!("real atom") };
        assert!((kw - 1.0).abs() < 1e-8);
        let s = usubs(&cl, &r.worst_values()).unwrap().to_ss().unwrap();
        assert!(min_abs_re(&s) < 1e-7);
    }

    #[test]
    fn third_order_loop_margin_is_the_gain_margin() {
        // k/(s + 1)³ in unit feedback: crossing at k = 8, ω = √3; k = 4 ± 2 → margin 2.
        let k = ureal("k", 4.0, Range::PlusMinus(2.0)).unwrap();
        let g = utf(&[k], &[1.0.into(), 3.0.into(), 3.0.into(), 1.0.into()]).unwrap();
        let cl = feedback(&g, &Uss::from(1.0), FeedbackSign::Negative).unwrap();
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_upper - 2.0).abs() < 1e-8, "{r:?}");
        assert!((r.margin_lower - 2.0).abs() < 1e-3, "{} {:?}", r.margin_lower, r.at_critical);
        assert!((r.critical_frequency - 3f64.sqrt()).abs() < 1e-6);
        let s = usubs(&cl, &r.worst_values()).unwrap().to_ss().unwrap();
        assert!(min_abs_re(&s) < 1e-7);
    }

    #[test]
    fn unstructured_dynamics_small_gain() {
        // G = 2/(s + 1) with input multiplicative Δ in unit feedback: robustly stable for
        // ‖Δ‖∞ < 1/‖T‖∞, T = G/(1 + G) = 2/(s + 3), ‖T‖∞ = 2/3 at ω = 0: margin 1.5.
        let d = ultidyn("D", 1, 1, 1.0).unwrap();
        let g = Uss::certain(
            Ss::new(faer::mat![[-1.0]], faer::mat![[1.0]], faer::mat![[2.0]], faer::mat![[0.0]])
                .unwrap(),
        );
        let gd = g.times(&Uss::from(1.0).plus(&d).unwrap()).unwrap();
        let cl = feedback(&gd, &Uss::from(1.0), FeedbackSign::Negative).unwrap();
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_lower - 1.5).abs() < 1e-4, "{r:?}");
        assert!((r.margin_upper - 1.5).abs() < 1e-4, "{r:?}");
        let s = usubs(&cl, &r.worst_values()).unwrap().to_ss().unwrap();
        assert!(min_abs_re(&s) < 1e-6);
    }

    #[test]
    fn multiplicative_dynamics_at_a_resonance() {
        // L = 4/(s + 1)³ with output multiplicative Δ (‖Δ‖∞ ≤ 1): margin 1/‖T‖∞,
        // T = L/(1 + L), reached at a nonzero frequency.
        let d = ultidyn("D", 1, 1, 1.0).unwrap();
        let l = utf(&[4.0.into()], &[1.0.into(), 3.0.into(), 3.0.into(), 1.0.into()]).unwrap();
        let ld = Uss::from(1.0).plus(&d).unwrap().times(&l).unwrap();
        let cl = feedback(&ld, &Uss::from(1.0), FeedbackSign::Negative).unwrap();
        let t = feedback(&l, &Uss::from(1.0), FeedbackSign::Negative).unwrap().to_ss().unwrap();
        let tinf = (0..20000)
            .map(|k| evalfr(&t, c64::new(0.0, k as f64 * 1e-4)).unwrap()[(0, 0)].norm())
            .fold(0.0, f64::max);
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_lower - 1.0 / tinf).abs() < 1e-3, "{} vs {}", r.margin_lower, 1.0 / tinf);
        assert!((r.margin_upper - 1.0 / tinf).abs() < 1e-3, "{} vs {}", r.margin_upper, 1.0 / tinf);
        assert!(r.critical_frequency > 0.1);
        let WorstValue::Dynamics { realization, at_frequency } = &r.worst[0].1 else {
            panic!("dynamics")
        };
        let v = evalfr(realization, c64::new(0.0, r.critical_frequency)).unwrap();
        assert!((v[(0, 0)] - at_frequency[(0, 0)]).norm() < 1e-6);
        let s = usubs(&cl, &r.worst_values()).unwrap().to_ss().unwrap();
        assert!(min_abs_re(&s) < 1e-6);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]
        /// k/(s + 1)³ in unit feedback is stable for −1 < k < 8: with k = k₀ ± h the margin is
        /// min((8 − k₀)/h, (k₀ + 1)/h), and the worst k sits on the boundary.
        #[test]
        fn cubic_loop_margin_matches_the_gain_margins(k0 in -0.5f64..7.5, h in 0.2f64..3.0) {
            let k = ureal("k", k0, Range::PlusMinus(h)).unwrap();
            let g = utf(&[k], &[1.0.into(), 3.0.into(), 3.0.into(), 1.0.into()]).unwrap();
            let cl = feedback(&g, &Uss::from(1.0), FeedbackSign::Negative).unwrap();
            let r = robstab(&cl, &RobustOptions::default()).unwrap();
            let exact = ((8.0 - k0) / h).min((k0 + 1.0) / h);
            proptest::prop_assert!((r.margin_upper - exact).abs() < 1e-7 * exact.max(1.0), "{} vs {exact}", r.margin_upper);
            proptest::prop_assert!(r.margin_lower <= r.margin_upper);
            proptest::prop_assert!(r.margin_lower > 0.99 * exact, "{} vs {exact}", r.margin_lower);
            let WorstValue::Real(kw) = r.worst[0].1 else { panic!("real") };
            proptest::prop_assert!((kw - 8.0).abs() < 1e-6 || (kw + 1.0).abs() < 1e-6, "{kw}");
        }
    }

    #[test]
    fn complex_parameter_disc() {
        // c/(s + 1) in unit feedback, c in the disc |c − 2| ≤ 1: the pole −1 − c reaches the
        // axis first at c = −1 (ω = 0), 3 radii away.
        let c = crate::ucomplex("c", 2.0, 1.0).unwrap();
        let g = utf(&[c], &[1.0.into(), 1.0.into()]).unwrap();
        let cl = feedback(&g, &Uss::from(1.0), FeedbackSign::Negative).unwrap();
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_lower - 3.0).abs() < 1e-4, "{r:?}");
        assert!((r.margin_upper - 3.0).abs() < 1e-4, "{r:?}");
        let WorstValue::Complex(cw) = r.worst[0].1 else { panic!("complex") };
        assert!((cw - c64::new(-1.0, 0.0)).norm() < 1e-4, "{cw:?}");
    }

    #[test]
    fn discrete_loop_gain_margin() {
        // k/(z − 0.5) in unit feedback: pole 0.5 − k leaves the unit disc at k = 1.5 (z = −1)
        // and k = −0.5 (z = 1); k = 0.5 ± 0.5 gives margin 2 either way.
        let ts = 0.1;
        let p = Ss::new_discrete(
            faer::mat![[0.5]],
            faer::mat![[1.0]],
            faer::mat![[1.0]],
            faer::mat![[0.0]],
            ts,
        )
        .unwrap();
        let k = ureal("k", 0.5, Range::PlusMinus(0.5)).unwrap();
        let cl =
            feedback(&Uss::certain(p).times(&k).unwrap(), &Uss::from(1.0), FeedbackSign::Negative)
                .unwrap();
        assert!(cl.lft_matrix().time().is_discrete());
        let r = robstab(&cl, &RobustOptions::default()).unwrap();
        assert!((r.margin_upper - 2.0).abs() < 1e-8, "{r:?}");
        assert!((r.margin_lower - 2.0).abs() < 1e-3, "{r:?}");
        let s = usubs(&cl, &r.worst_values()).unwrap().to_ss().unwrap();
        let rho = poles(&s).unwrap().iter().map(|z| z.norm()).fold(0.0, f64::max);
        assert!((rho - 1.0).abs() < 1e-7, "{rho}");
    }

    #[test]
    fn complex_block_destabiliser_interpolates() {
        // 1/(s+1)² loop gain with a 1×1 dynamic Δ: the all-pass realization reproduces Δ(jω₀).
        let s1 = BlockStructure::new(vec![Block::Full { rows: 2, cols: 1 }]).unwrap();
        let q = Mat::from_fn(2, 1, |i, _| [c64::new(0.3, -0.4), c64::new(-0.2, 0.1)][i]);
        let r = realize_delta(q.as_ref(), &s1, 2.0, Time::Continuous).unwrap();
        let v = evalfr(&r, c64::new(0.0, 2.0)).unwrap();
        for i in 0..2 {
            assert!((v[(i, 0)] - q[(i, 0)]).norm() < 1e-12);
        }
        let v7 = evalfr(&r, c64::new(0.0, 7.0)).unwrap();
        let n7 = (v7[(0, 0)].norm_sqr() + v7[(1, 0)].norm_sqr()).sqrt();
        assert!((n7 - (0.25f64 + 0.05).sqrt()).abs() < 1e-12);
        assert!(crate::lftdata::lftdata(&ultidyn("x", 1, 1, 1.0).unwrap()).is_ok());
    }

    #[test]
    fn errors() {
        assert!(matches!(
            robstab(&Uss::from(1.0), &RobustOptions::default()),
            Err(UncertainError::InvalidArgument(_))
        ));
        let k = ureal("k", 1.0, Range::PlusMinus(0.5)).unwrap();
        let p = Uss::certain(
            Ss::new(faer::mat![[1.0]], faer::mat![[1.0]], faer::mat![[1.0]], faer::mat![[0.0]])
                .unwrap(),
        );
        assert!(matches!(
            robstab(&p.times(&k).unwrap(), &RobustOptions::default()),
            Err(UncertainError::NominallyUnstable { .. })
        ));
    }
}
