//! `hinfsyn`: optimal H∞ output-feedback synthesis by `γ`-iteration.
//!
//! $$ \min_{K \text{ stabilizing}} \| F_l(P, K) \|_\infty, \qquad
//!    F_l(P, K) = P_{11} + P_{12} K (I - P_{22} K)^{-1} P_{21}. $$
//!
//! The flow is SLICOT's `SB10AD`/`SB10FD`: check the assumptions, scale `D12`, `D21` to
//! `[0; I]`, `[0 I]` ([`crate::plant`]), drop `D22` (loop shifting), test `γ` by the two
//! Riccati equations of Glover & Doyle (1988) ([`crate::hinf_glover_doyle`]), bisect `γ`
//! between the `D11` (Parrott) lower bound and an upper bound grown until feasible, form the
//! central controller at the smallest feasible `γ` found, unscale it and shift `D22` back.
//!
//! References: K. Glover, J. C. Doyle, *Systems & Control Letters* 11 (1988); J. C. Doyle et
//! al., *IEEE TAC* 34(8) (1989); M. G. Safonov, D. J. N. Limebeer, R. Y. Chiang, "Simplifying
//! the H∞ theory via loop-shifting, matrix-pencil and descriptor concepts", *Int. J. Control*
//! 50(6) (1989) 2467–2488; SLICOT `SB10AD`, `SB10FD`, `SB10PD`, `SB10QD`, `SB10RD`.

use faer::Mat;
use riccati::CareOptions;
use statespace::Ss;
use statespace::interconnect::lft_lower;

use crate::error::{Result, SynthError};
use crate::hinf_glover_doyle::{self as gd, Certificate, Infeasibility, Test};
use crate::plant::{self, Normalized, SynthProblem};
use crate::tol;

/// An H∞ synthesis problem (see [`SynthProblem`]).
pub type HinfProblem<'a> = SynthProblem<'a>;

/// Which algorithm tests a value of `γ`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HinfMethod {
    /// Two Riccati equations (Glover–Doyle 1988), with the regularity assumptions on
    /// `D12`, `D21` and the imaginary-axis zeros of `P12`, `P21`.
    #[default]
    Riccati,
    /// Bounded-real-lemma LMIs (Gahinet & Apkarian 1994) solved by clarabel; needs only
    /// stabilizability and detectability.
    Lmi,
}

/// Options of [`hinfsyn`].
#[derive(Debug, Clone, PartialEq)]
pub struct HinfOptions {
    /// `Some((lo, hi))` bisects in `[lo, hi]` (`hi` must be feasible, `lo = hi` designs a
    /// suboptimal controller at that `γ`, as `SB10FD`); `None` starts from the `D11` bound and
    /// grows the upper bound until feasible.
    pub gamma_range: Option<(f64, f64)>,
    /// Relative bisection tolerance: stop when `γ_hi − γ_lo ≤ rel_tol · γ_hi`. `0.0` →
    /// [`tol::GAMMA_REL_TOL`].
    pub rel_tol: f64,
    /// Maximal number of `γ` tests; `0` → [`tol::GAMMA_MAX_ITER`].
    pub max_iter: usize,
    /// Algorithm testing each `γ`.
    pub method: HinfMethod,
    /// Options of the Riccati solves (method must be `Schur`).
    pub riccati: CareOptions,
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            gamma_range: None,
            rel_tol: 0.0,
            max_iter: 0,
            method: HinfMethod::Riccati,
            riccati: CareOptions::default(),
        }
    }
}

/// One `γ` test of the bisection.
#[derive(Debug, Clone, PartialEq)]
pub struct GammaStep {
    /// The `γ` tested.
    pub gamma: f64,
    /// `None` if feasible, otherwise the failed condition.
    pub infeasibility: Option<Infeasibility>,
}

impl GammaStep {
    /// `true` if a controller with `‖F_l‖∞ < γ` was certified at this step.
    pub fn feasible(&self) -> bool {
        self.infeasibility.is_none()
    }
}

/// The result of [`hinfsyn`]: the controller and the certificates of its `γ`.
#[derive(Debug, Clone)]
pub struct HinfSolution {
    /// The central controller `K` (`ncon × nmeas`), `u = K y`.
    pub controller: Ss,
    /// The achieved `γ` (the smallest feasible value found): `‖F_l(P, K)‖∞ < γ`.
    pub gamma: f64,
    /// Largest `γ` shown infeasible (or the lower bound), so `γ_opt ∈ (gamma_lower, gamma]`.
    pub gamma_lower: f64,
    /// The closed loop `F_l(P, K)` from `w` to `z`.
    pub closed_loop: Ss,
    /// `X∞` of the scaled plant at `gamma` (Riccati method; for the LMI method the `R`
    /// matrix of the LMIs, scaled as `X∞ = γR⁻¹`).
    pub x_inf: Mat<f64>,
    /// `Y∞` of the scaled plant at `gamma` (LMI method: `γS⁻¹`).
    pub y_inf: Mat<f64>,
    /// `ρ(X∞Y∞)` (`< γ²`).
    pub rho_xy: f64,
    /// Every `γ` tested, in order.
    pub history: Vec<GammaStep>,
    /// As SLICOT `SB10FD`'s `RCOND`: `[σ_min/σ_max of D12, σ_min/σ_max of D21,
    /// rcond of the X∞ Riccati basis, rcond of the Y∞ Riccati basis]`.
    pub rcond: [f64; 4],
    /// Reciprocal condition number of `I − γ⁻²Y∞X∞`, inverted by the controller formulas
    /// (small near the optimal `γ`).
    pub rcond_coupling: f64,
    /// The method that produced the solution.
    pub method: HinfMethod,
}

/// Optimal H∞ synthesis for a generalized plant.
///
/// $$ \text{find stabilizing } K \text{ with } \|F_l(P, K)\|_\infty < \gamma,\ \gamma \to \min $$
///
/// # Arguments
///
/// * `p.plant` — continuous-time `P` with inputs `[w; u]` and outputs `[z; y]`; `p.nmeas` —
///   number of measurements `y` (last outputs); `p.ncon` — number of controls `u` (last inputs).
/// * `opts` — bisection range and tolerance, method ([`HinfOptions::default`]: automatic
///   range, relative tolerance 10⁻³, Riccati method).
///
/// # Tolerances
///
/// See [`crate::tol`]: rank of `D12`/`D21` (`√ε` relative), imaginary-axis zeros, `X∞, Y∞ ⪰ 0`
/// (`10⁻⁹‖X‖` relative), coupling `ρ(X∞Y∞) < (1 − 10⁻⁶)γ²`, bisection `rel_tol`.
///
/// # Errors
///
/// * [`SynthError::Partition`], [`SynthError::DiscreteTime`], [`SynthError::InvalidArgument`]
///   for bad input.
/// * [`SynthError::NotStabilizable`], [`SynthError::NotDetectable`] — no stabilizing
///   controller exists.
/// * Riccati method only: [`SynthError::D12RankDeficient`], [`SynthError::D21RankDeficient`],
///   [`SynthError::P12ImaginaryAxisZero`], [`SynthError::P21ImaginaryAxisZero`].
/// * [`SynthError::InfeasibleAtUpperBound`] when the largest `γ` tried is infeasible.
/// * [`SynthError::IllPosedLoop`] when the loop shift back for `D22` is singular.
/// * [`SynthError::ClosedLoopUnstable`] when the central controller does not stabilize the
///   plant numerically even after backing `γ` off (never an `Ok` with an unstable loop).
///
/// # Method
///
/// SLICOT `SB10AD`'s flow (module documentation): normalisation (Safonov–Limebeer–Chiang
/// 1989), Glover–Doyle (1988) two-Riccati test with general `D11`, bisection (geometric while
/// the bracket spans more than a factor 4, arithmetic after), central controller.
///
/// # Numerical aspects
///
/// The controller at `γ` close to `γ_opt` is ill conditioned (`I − γ⁻²Y∞X∞` nearly
/// singular, reported in [`HinfSolution::rcond_coupling`]); if the computed closed loop is
/// not stable, `γ` is raised a little (at most [`tol::BACKOFF_STEPS`] times). The Riccati
/// solutions are refined by Newton's method in factored form (`riccati::care_hamiltonian`),
/// which keeps plants with `‖X∞‖` up to about 10¹¹ solvable; beyond that the closed loop of
/// any double-precision controller is too sensitive to be certified stable
/// ([`SynthError::ClosedLoopUnstable`]).
///
/// # Example
///
/// ```
/// use faer::mat;
/// use statespace::Ss;
/// use synth::{HinfOptions, HinfProblem, hinfsyn};
/// // ẋ = −x + w + u, z = [x; u], y = x + w.
/// let p = Ss::new(
///     mat![[-1.0]],
///     mat![[1.0, 1.0]],
///     mat![[1.0], [0.0], [1.0]],
///     mat![[0.0, 0.0], [0.0, 1.0], [1.0, 0.0]],
/// )?;
/// let sol = hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &HinfOptions::default())?;
/// assert!(sol.gamma > 0.0 && sol.gamma < 1.0);
/// assert!(statespace::analysis::is_stable(&sol.closed_loop)?);
/// # Ok::<(), synth::SynthError>(())
/// ```
pub fn hinfsyn(p: &HinfProblem<'_>, opts: &HinfOptions) -> Result<HinfSolution> {
    let rel_tol = if opts.rel_tol == 0.0 { tol::GAMMA_REL_TOL } else { opts.rel_tol };
    if !(rel_tol.is_finite() && rel_tol > 0.0 && rel_tol < 1.0) {
        return Err(SynthError::InvalidArgument {
            what: "rel_tol",
            detail: format!("must be in (0, 1), got {rel_tol}"),
        });
    }
    if let Some((lo, hi)) = opts.gamma_range
        && !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && hi > 0.0 && lo <= hi)
    {
        return Err(SynthError::InvalidArgument {
            what: "gamma_range",
            detail: format!("need 0 ≤ lo ≤ hi, hi > 0, finite; got ({lo}, {hi})"),
        });
    }
    let max_iter = if opts.max_iter == 0 { tol::GAMMA_MAX_ITER } else { opts.max_iter };
    let parts = plant::partition(p)?;
    plant::check_stabilizable_detectable(&parts)?;
    match opts.method {
        HinfMethod::Riccati => riccati_method(p, &parts, opts, rel_tol, max_iter),
        HinfMethod::Lmi => {
            crate::hinf_lmi::lmi_method(p, &parts, opts.gamma_range, rel_tol, max_iter)
        }
    }
}

/// The bisection driver shared by both methods: `test(γ)` returns `Ok(Err(reason))` when
/// infeasible. Returns the final bracket, the feasible certificate and the history.
pub(crate) fn bisect<C>(
    range: Option<(f64, f64)>,
    lower_bound: f64,
    rel_tol: f64,
    max_iter: usize,
    mut test: impl FnMut(f64) -> Result<std::result::Result<C, Infeasibility>>,
) -> Result<(f64, f64, C, Vec<GammaStep>)> {
    let mut history = Vec::new();
    let mut run = |g: f64, history: &mut Vec<GammaStep>| -> Result<Option<C>> {
        let r = test(g)?;
        let (step, cert) = match r {
            Ok(c) => (GammaStep { gamma: g, infeasibility: None }, Some(c)),
            Err(why) => (GammaStep { gamma: g, infeasibility: Some(why) }, None),
        };
        history.push(step);
        Ok(cert)
    };
    let (mut lo, mut hi, mut best) = match range {
        Some((lo, hi)) => match run(hi, &mut history)? {
            Some(c) => (lo.max(lower_bound.min(hi)), hi, c),
            None => {
                let reason = history.last().and_then(|s| s.infeasibility.clone());
                return Err(SynthError::InfeasibleAtUpperBound {
                    gamma: hi,
                    reason: reason.map_or_else(String::new, |r| r.to_string()),
                });
            }
        },
        None => {
            let mut g = if lower_bound > 0.0 { 2.0 * lower_bound } else { 1.0 };
            let mut lo = lower_bound;
            let mut found = None;
            for _ in 0..=tol::GAMMA_MAX_GROWTH {
                if let Some(c) = run(g, &mut history)? {
                    found = Some(c);
                    break;
                }
                lo = g;
                g *= tol::GAMMA_GROWTH;
            }
            match found {
                Some(c) => (lo, g, c),
                None => {
                    let reason = history.last().and_then(|s| s.infeasibility.clone());
                    return Err(SynthError::InfeasibleAtUpperBound {
                        gamma: g / tol::GAMMA_GROWTH,
                        reason: reason.map_or_else(String::new, |r| r.to_string()),
                    });
                }
            }
        }
    };
    let floor = tol::GAMMA_ZERO_REL * hi;
    while hi - lo > rel_tol * hi && hi > floor && history.len() < max_iter {
        let mid = if lo <= 0.0 {
            hi / 8.0
        } else if hi / lo > tol::GEOMETRIC_BISECTION_RATIO {
            (lo * hi).sqrt()
        } else {
            0.5 * (lo + hi)
        };
        match run(mid, &mut history)? {
            Some(c) => {
                hi = mid;
                best = c;
            }
            None => lo = mid,
        }
    }
    Ok((lo, hi, best, history))
}

fn riccati_method(
    p: &HinfProblem<'_>,
    parts: &plant::Parts,
    opts: &HinfOptions,
    rel_tol: f64,
    max_iter: usize,
) -> Result<HinfSolution> {
    let nz: Normalized = plant::normalize(parts)?;
    plant::check_axis_zeros(parts)?;
    let sp = &nz.parts;
    let bound = gd::d11_bound(sp)?;
    let test = |g: f64| -> Result<std::result::Result<Box<Certificate>, Infeasibility>> {
        Ok(match gd::test_gamma(sp, g, bound, &opts.riccati)? {
            Test::Feasible(c) => Ok(c),
            Test::Infeasible(why) => Err(why),
        })
    };
    let (lo, hi, mut cert, mut history) = bisect(opts.gamma_range, bound, rel_tol, max_iter, test)?;
    let mut gamma = hi;
    let mut backoff = 0;
    loop {
        let (k, rcond_z) = gd::central_controller(sp, &cert)?;
        let k = k.unscale(nz.tu.as_ref(), nz.ty.as_ref()).shift_d22(parts.d22.as_ref())?;
        let controller = k.into_ss()?;
        let closed_loop = lft_lower(p.plant, &controller, p.nmeas, p.ncon)?;
        let stable = statespace::analysis::is_stable(&closed_loop)?;
        let fixed_gamma = opts.gamma_range.is_some_and(|(a, b)| a == b);
        if !stable && (backoff >= tol::BACKOFF_STEPS || fixed_gamma) {
            let poles = statespace::analysis::poles(&closed_loop)?;
            let max_real_pole = poles.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
            return Err(SynthError::ClosedLoopUnstable { gamma, gamma_lower: lo, max_real_pole });
        }
        if stable {
            let controller = controller
                .with_input_names(p.plant.output_names()[parts.p1()..].to_vec())?
                .with_output_names(p.plant.input_names()[parts.m1()..].to_vec())?;
            return Ok(HinfSolution {
                controller,
                gamma,
                gamma_lower: lo,
                closed_loop,
                rho_xy: cert.rho,
                rcond: [nz.rcond_tu, nz.rcond_ty, cert.rcond_x, cert.rcond_y],
                rcond_coupling: rcond_z,
                x_inf: cert.x,
                y_inf: cert.y,
                history,
                method: HinfMethod::Riccati,
            });
        }
        // Back off: a slightly larger γ gives a better conditioned controller.
        backoff += 1;
        let mut g = gamma * (1.0 + tol::BACKOFF_FACTOR * rel_tol);
        loop {
            match gd::test_gamma(sp, g, bound, &opts.riccati)? {
                Test::Feasible(c) => {
                    history.push(GammaStep { gamma: g, infeasibility: None });
                    cert = c;
                    break;
                }
                Test::Infeasible(why) => {
                    history.push(GammaStep { gamma: g, infeasibility: Some(why) });
                    g *= 1.0 + tol::BACKOFF_FACTOR * rel_tol;
                    if history.len() > max_iter + tol::BACKOFF_STEPS {
                        return Err(SynthError::InfeasibleAtUpperBound {
                            gamma: g,
                            reason: "no stabilizing controller while backing off".into(),
                        });
                    }
                }
            }
        }
        gamma = g;
    }
}
