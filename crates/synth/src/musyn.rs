//! `musyn`: μ-synthesis by D-K iteration,
//!
//! $$\min_{K}\ \sup_\omega\ \mu_\Delta\bigl(F_l(P, K)(j\omega)\bigr)
//!   \;\le\; \min_{K,\,D}\ \bigl\|D\,F_l(P, K)\,D^{-1}\bigr\|_\infty ,$$
//!
//! alternating between K with D fixed (an H∞ problem on the scaled plant) and D with K fixed
//! (the μ upper bound frequency by frequency, then a rational fit).
//!
//! # Method
//! Doyle's D-K iteration (J. C. Doyle, "Structured uncertainty in control system design",
//! 24th IEEE CDC, 1985; the form of Balas, Doyle, Glover, Packard & Smith, μ-Analysis and
//! Synthesis Toolbox, and Skogestad & Postlethwaite, "Multivariable Feedback Control", 2nd
//! ed. 2005, §8.12):
//! 1. **K-step**: [`hinfsyn`] on `diag(D_l, I) P diag(D_r⁻¹, I)` (D = I at the start), where
//!    `D_l(s)`, `D_r(s)⁻¹` are the fitted, stable and minimum-phase scalings on the Δ and
//!    performance channels and the identity on measurements and controls. The controller
//!    is checked: its unscaled closed loop must have every pole in the open left half plane
//!    and a μ peak within the certified γ ([`tol::MUSYN_GAMMA_CHECK`]; μ ≤ σ̄(D F_l D⁻¹) < γ
//!    in exact arithmetic). A controller that fails (near-optimal central controllers of
//!    D-scaled plants are ill conditioned) is replaced by the better of it and a suboptimal
//!    one at `γ·(1 +` [`tol::MUSYN_SUBOPTIMAL_GAMMA`]`)`; a failed synthesis is retried
//!    with the looser bisection [`tol::MUSYN_RETRY_GAMMA_REL_TOL`].
//! 2. **μ-step**: the closed loop `F_l(P, K)` with the *unscaled* plant, μ upper bound on
//!    the frequency grid ([`mu::mussv_system`], the sweep warm-starts each frequency from the
//!    previous one), with the optimal D(ω) per frequency.
//! 3. **D-step**: each block's d(ω) fitted by a stable, minimum-phase transfer function
//!    ([`dscale::fit_scalings`]: log-Chebyshev LP fit and spectral factorisation). Only the
//!    ratios dᵢ/dⱼ matter (D M D⁻¹ is unchanged when every scaling is multiplied by one
//!    function of ω), so the data are normalised by each block in turn and the fit whose
//!    ratios are closest to the data's is kept (on the distillation example the
//!    uncertainty blocks' fits, made separately against the performance block, disagreed
//!    with each other by up to twice the fit error; normalising by one of them fits their
//!    ratio almost exactly). The performance block is preferred as the reference (its
//!    D = 1, the usual normalisation; [`tol::MUSYN_REFERENCE_PREFERENCE`]). The fits are
//!    absorbed into the plant for the next K-step. [`MusynOptions::d_fit`] can instead fit
//!    any scalings inside their sensitivity bands (σ̄(D M D⁻¹) ≤ μ(ω)(1 + δ) for the current
//!    closed loop M, [`DFitMethod::Band`]); measured on the distillation column, that lowers
//!    the current controller's scaled peak but slows the D-K descent, so it is not the
//!    default (dkit issue #8).
//!
//! The controller with the lowest peak μ is kept (D-K is not monotone). Late iterations
//! are sensitive to the D data (a small change in them moves the trajectory), so a step
//! that goes wrong is not followed: when an iteration's peak μ exceeds the best by more
//! than [`tol::MUSYN_RESTART_MARGIN`], or its K-step fails, the next D-step restarts from
//! the best iteration's scalings with a damped update, `D = D_best^(1−α)·D_data^α` on each
//! scaling's magnitude (α = [`tol::MUSYN_DAMPING`], smaller on consecutive restarts, down
//! to [`tol::MUSYN_DAMPING_MIN`]; 1 again after an improvement): a backtracking step on
//! the D update between the best iteration's scalings and the new data. After a failed
//! K-step, D_data are the data the failed scalings were fitted to (or, if those were the
//! best iteration's own, α moves from the data of the best K-step's scalings towards the
//! best iteration's). The fits keep |D| near the grid's end values beyond the grid
//! ([`dscale::fit_scalings`]), so the scaled plant's H∞ norm, which the K-step minimises,
//! does not peak off the grid.
//!
//! The iteration stops at `max_iter`, when the peak μ is below `target_mu`, when the best
//! peak has improved by less than `tol` (relative) over the last
//! [`tol::MUSYN_STALL_WINDOW`] iterations (a failed K-step counts as an iteration without
//! improvement), or when a K-step fails in the last iteration or with α at its floor
//! ([`MusynStop::KStepFailed`], the reason in [`MusynSolution::k_step_failure`]); every
//! failed K-step is recorded in the history with its reason
//! ([`IterationRecord::k_step_failure`]). An optional final Hankel-norm reduction of the
//! controller (Glover 1984, via `reduce`, on a diagonally balanced realization) is kept
//! only if it loses at most `reduce_margin` (relative) of robust performance; a reduction
//! that fails is reported, not an error.
//!
//! Each iteration's record carries its timing per step (K-step, μ sweep, fitting) and the
//! fitted scalings its K-step used (orders, poles, zeros, magnitude error).
//!
//! By default real blocks are treated as complex (complex-μ D-K iteration, conservative
//! for real parameters). With [`MusynOptions::mixed_mu`] the iteration is the mixed-μ
//! (D, G)-K iteration (P. M. Young, "Controller design with real parametric uncertainty",
//! Int. J. Control 65(3), 1996; [`crate::musyn_mixed`]): every μ-step computes the mixed
//! upper bound (the Fan–Tits–Doyle D, G LMI per frequency, [`mu::UpperChoice::Lmi`]), the
//! D-step also fits the G scalings of the real blocks (a para-skew jΓ̂(s) and the magnitude
//! H(s) = (1 + Γ̂²)^(−1/2), [`dscale::fit_g`]), and the K-step's plant carries them, scaled
//! by β = the peak μ of the data's sweep: `‖F_l(P̃, K)‖∞ = γ ≤ 1` then certifies μ ≤ β (up
//! to the fits' errors). Each iteration's record carries its G fit ([`IterationRecord::g_fit`]),
//! and the reported μ is always the mixed bound recomputed on the unscaled closed loop. The
//! damping, restarts, stopping rules and reduction work as for complex D-K (the G data are
//! blended linearly where the D data are blended geometrically). Repeated real scalars
//! (k > 1) are refused ([`SynthError::MixedRepeatedReal`]).

use std::time::Instant;

use dscale::{BlockStructure, DFit, FitOptions, FitOrder, Scalings};
use faer::Mat;
use mu::{Refinement, SweepOptions, mussv_system};
use rayon::prelude::*;
use reduce::HankelOptions;
use reduce::controller::{ControllerMethod, reduce_controller};
use statespace::Ss;
use statespace::freq::{freqresp, frequency_grid};
use statespace::interconnect::{append, lft_lower, series};

use crate::error::{Result, SynthError};
use crate::hinf::{HinfOptions, HinfProblem, hinfsyn};
use crate::musyn_mixed::{
    GData, GFitRecord, GStep, GStepInputs, beta_search, blend_g, certified_mu,
    check_mixed_structure, fit_g_step, mixed_scaled_plant, recentre,
};
use crate::tol;

/// A μ-synthesis problem.
#[derive(Debug, Clone, Copy)]
pub struct MusynProblem<'a> {
    /// The open-loop interconnection P, continuous time: inputs `[u_Δ; w; u]`, outputs
    /// `[y_Δ; z; y]`. The first Σ rᵢ inputs and Σ cᵢ outputs are the channels of the
    /// structure's blocks (uncertainty, then performance), as MATLAB's `musyn`.
    pub plant: &'a Ss,
    /// The blocks closing P's first channels: uncertainty blocks *and* the full performance
    /// block (e.g. `[1 1; 1 1; 2 2]`).
    pub structure: &'a BlockStructure,
    /// Number of measurements (last outputs of P).
    pub nmeas: usize,
    /// Number of controls (last inputs of P).
    pub ncon: usize,
}

/// The frequency grid of the μ-steps.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum OmegaGrid {
    /// From the plant's poles and zeros ([`statespace::freq::frequency_grid`],
    /// [`tol::MUSYN_POINTS_PER_DECADE`] points per decade).
    #[default]
    Auto,
    /// These frequencies (rad/s, > 0).
    Given(Vec<f64>),
}

/// One D-K iteration, as reported to the progress callback and kept in the history.
#[derive(Debug, Clone, PartialEq)]
pub struct IterationRecord {
    /// Iteration number, from 1.
    pub iteration: usize,
    /// γ of the K-step: `‖D_l F_l(P, K) D_r⁻¹‖∞ < γ` for the scaled plant (mixed μ: the
    /// norm of the β-normalised (D, G)-scaled plant, `≤ 1` certifies μ ≤ β; see
    /// [`crate::musyn_mixed`]).
    pub gamma: f64,
    /// Peak of the μ upper bound of `F_l(P, K)` over the grid.
    pub mu_peak: f64,
    /// Frequency of the peak (rad/s).
    pub mu_peak_frequency: f64,
    /// Orders of the D-scale fits used in this K-step, one per block (all 0 in iteration 1).
    pub fit_orders: Vec<usize>,
    /// Largest log-magnitude error of those fits (nepers; 0 in iteration 1).
    pub fit_max_log_error: f64,
    /// States of the controller.
    pub controller_order: usize,
    /// Wall-clock seconds of the iteration (all steps).
    pub seconds: f64,
    /// This iteration's time per step (`reduction` is 0, `total` = `seconds`); `fitting` is
    /// the fit of this iteration's scalings, used by the next K-step.
    pub timing: MusynTiming,
    /// The μ upper bound on the grid (`MusynSolution::omega`).
    pub mu_curve: Vec<f64>,
    /// The fitted scalings absorbed into this K-step's plant (`None` in iteration 1): each
    /// scalar fit with its order, poles, zeros and magnitude error on the grid.
    pub d_fit: Option<DFit>,
    /// Mixed μ only: the G scalings absorbed into this K-step's plant (`None` in iteration 1
    /// and for complex D-K): β, the G fit's order, poles and errors, the H fits, and the
    /// scaled peak of the previous controller on this plant.
    pub g_fit: Option<GFitRecord>,
    /// Damping α of the D-step that produced this K-step's scalings: 1 for the plain D-K
    /// update (and in iteration 1), below 1 for a D-step restarted from the best
    /// iteration's scalings (`D_best^(1−α)·D_data^α`, [`tol::MUSYN_DAMPING`]).
    pub damping: f64,
    /// Why this iteration's K-step failed (`None` when it succeeded). A failed iteration
    /// has `gamma = mu_peak = ∞`, `mu_peak_frequency` NaN, no controller (`controller_order`
    /// 0) and an empty `mu_curve`; the next D-step restarts from the best iteration's
    /// scalings.
    pub k_step_failure: Option<String>,
}

impl std::fmt::Display for IterationRecord {
    /// One line as MATLAB's `musyn` prints: iteration, K-step γ, peak μ, D-fit orders,
    /// controller order, time (and the damping of a restarted D-step, or why the K-step
    /// failed).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if let Some(e) = &self.k_step_failure {
            return write!(
                f,
                "iter {:2}  K-step failed: {e}  D-fit orders {:?} (damping {})  {:.2} s",
                self.iteration, self.fit_orders, self.damping, self.seconds
            );
        }
        if self.damping < 1.0 {
            write!(f, "[D damped, α = {}]  ", self.damping)?;
        }
        write!(
            f,
            "iter {:2}  gamma {:.4}  peak mu {:.4} (at {:.3e} rad/s)  D-fit orders {:?}",
            self.iteration, self.gamma, self.mu_peak, self.mu_peak_frequency, self.fit_orders,
        )?;
        if let Some(g) = &self.g_fit {
            write!(
                f,
                "  G-fit order {} H orders {:?}  beta {:.4} (scaled peak {:.3})",
                g.order, g.h_orders, g.beta, g.scaled_peak
            )?;
        }
        write!(f, "  K order {}  {:.2} s", self.controller_order, self.seconds)
    }
}

/// What the D-step of [`musyn`] fits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DFitMethod {
    /// The frequency-wise optimal scalings of the μ sweep, in the log-Chebyshev sense
    /// ([`dscale::fit_scalings`]), each block tried as the reference (see [`musyn`]).
    Optimal,
    /// Any scalings within their sensitivity bands: at each frequency a box of scalings
    /// around the optimal ones on which `σ̄(D M D⁻¹) ≤ μ(ω)·(1 + slack)`, M the closed loop
    /// of the sweep ([`dscale::scaling_bands`], [`dscale::fit_scalings_band`]), the
    /// performance block (the last) as the reference. Used for structures of scalar
    /// scalings (full blocks, scalar blocks of size 1) in complex D-K on undamped D-steps;
    /// [`DFitMethod::Optimal`] otherwise.
    ///
    /// Measured (dkit issue #8): the band fit lowers the scaled peak of the *current*
    /// controller (distillation, first D-step: 1.2 % above the sweep's peak at δ = 0.2 %
    /// against 4.1 % for the optimal-D fit), but the next K-steps gain less: after ten
    /// iterations the distillation column (the book's realization, `synth`'s `dk_fit_data`
    /// example) ends at 1.0048 (δ = 0.1 %) and 1.0117 (0.2 %) against 0.9999 with
    /// [`DFitMethod::Optimal`] (`dsl-examples/distillation.mu`: 1.0034, 1.0110, 1.0191 at
    /// δ = 0.5 %, against 1.0006 then; 0.9990 since the recursive Riccati kernels moved the
    /// K-steps at rounding level, a measure of how thin the last iterations' gains are); the
    /// robot joint improves slightly (0.9496 against 0.9509). In late iterations the bands are narrow
    /// (half-widths ≈ 2δ: σ̄(D M D⁻¹) has a kink at the optimal D in every direction), so
    /// there is little freedom to gain, and a fit that uses it sits at the bands' edges.
    Band {
        /// δ of the target (`0.0` → [`tol::MUSYN_BAND_SLACK`]).
        slack: f64,
    },
    /// As [`DFitMethod::Band`], but each scaling fitted as close to the optimal one as the
    /// bands' widths allow (the log-Chebyshev fit weighted by the band half-widths,
    /// [`dscale::fit_scalings_band_centred`]; the sensitivity weighting of μ-Tools'
    /// `musynfit`) instead of anywhere inside them. Measured: worse still on the
    /// distillation column (1.0338 after ten iterations at δ = 0.2 %, the book's
    /// realization; iteration 2 reaches 1.0594 against 1.0262: the first D-step's bands are
    /// wide and an order-4 fit already lies inside them).
    BandCentred {
        /// δ of the target (`0.0` → [`tol::MUSYN_BAND_SLACK`]).
        slack: f64,
    },
}

impl Default for DFitMethod {
    /// [`DFitMethod::Optimal`]: on the distillation column (dkit issue #8) both band fits
    /// made the D-K trajectory worse at every δ tried (see [`DFitMethod::Band`]).
    fn default() -> DFitMethod {
        DFitMethod::Optimal
    }
}

/// The closed loop's data a band D-step needs: M(jω) on the grid, the μ bound there and δ.
struct BandData<'a> {
    m: &'a [Mat<faer::c64>],
    mu: &'a [f64],
    slack: f64,
    centred: bool,
}

/// Options of [`musyn`] (MATLAB `musynOptions` defaults).
#[derive(Clone)]
pub struct MusynOptions<'a> {
    /// Maximum D-K iterations (`0` → [`tol::MUSYN_MAX_ITER`] = 10).
    pub max_iter: usize,
    /// Order of each D-scale fit: automatic ≤ 5 (default) or fixed.
    pub fit_order: FitOrder,
    /// Acceptable fit error for the automatic order (default [`tol::MUSYN_FIT_ACCEPT`],
    /// 0.5 %; `0.0` → dscale's general default, 5 %). Not used by [`DFitMethod::Band`] fits
    /// (their acceptance is lying inside the bands).
    pub fit_accept_log_error: f64,
    /// What the D-step fits: the frequency-wise optimal scalings, or any scalings within
    /// their sensitivity bands.
    pub d_fit: DFitMethod,
    /// Frequency grid of the μ-steps.
    pub omega: OmegaGrid,
    /// Stop when the best peak μ improves by less than this fraction over
    /// [`tol::MUSYN_STALL_WINDOW`] iterations (`0.0` → [`tol::MUSYN_TOL`]).
    pub tol: f64,
    /// Stop as soon as the peak μ is below this value.
    pub target_mu: Option<f64>,
    /// Mixed-μ (D, G)-K iteration with G scalings on the real blocks (Young 1996; the μ
    /// sweeps then use the LMI mixed bound, several times slower). `false`: real blocks are
    /// treated as complex. Without real blocks both are the same iteration.
    pub mixed_mu: bool,
    /// Mixed μ only: the K-step searches the smallest β for which the scaled plant P̃(β)
    /// (G and H refitted at each trial β) admits `‖F_l(P̃(β), K)‖∞ ≤ 1`, Young's β
    /// iteration ([`crate::musyn_mixed`]'s `beta_search`; trials in
    /// [`GFitRecord::beta_trials`]). `true` (default); `false`: P̃ at β = the sweep's peak,
    /// γ minimised. The reported μ is the recomputed mixed bound either way.
    ///
    /// Measured (dkit issue #8, same build): `dsl-examples/robot/joint_mixed.mu` best mixed μ
    /// 0.9243 with the search against 0.9247 without, its 4th-order reduction 0.926 against
    /// 0.960, and a monotone history from iteration 4 on (without: 0.99, 1.33, 1.05, 0.93);
    /// `dsl-examples/mixed_msd.mu` 0.4678 against 0.4967 (the complex design's mixed
    /// robust-performance μ is 0.4848: only with the search does the mixed design beat it).
    /// The search costs one G refit and one `hinfsyn` per trial (joint: 14 → 25 s).
    pub mixed_beta_search: bool,
    /// Seed of the random restarts of the μ lower bound.
    pub seed: u64,
    /// Reduce the final controller to this order (Hankel-norm approximation).
    pub reduce_to: Option<usize>,
    /// Largest relative loss of peak μ accepted from the reduction (`0.0` →
    /// [`tol::MUSYN_REDUCE_MARGIN`]).
    pub reduce_margin: f64,
    /// Options of each K-step (default: [`HinfOptions::default`] with `rel_tol =`
    /// [`tol::MUSYN_GAMMA_REL_TOL`]).
    pub hinf: HinfOptions,
    /// Called once per iteration with its record (the library never prints).
    pub progress: Option<&'a dyn Fn(&IterationRecord)>,
}

impl std::fmt::Debug for MusynOptions<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MusynOptions")
            .field("max_iter", &self.max_iter)
            .field("fit_order", &self.fit_order)
            .field("fit_accept_log_error", &self.fit_accept_log_error)
            .field("d_fit", &self.d_fit)
            .field("omega", &self.omega)
            .field("tol", &self.tol)
            .field("target_mu", &self.target_mu)
            .field("mixed_mu", &self.mixed_mu)
            .field("mixed_beta_search", &self.mixed_beta_search)
            .field("seed", &self.seed)
            .field("reduce_to", &self.reduce_to)
            .field("reduce_margin", &self.reduce_margin)
            .field("hinf", &self.hinf)
            .field("progress", &self.progress.map(|_| "callback"))
            .finish()
    }
}

impl Default for MusynOptions<'_> {
    fn default() -> Self {
        MusynOptions {
            max_iter: tol::MUSYN_MAX_ITER,
            fit_order: FitOrder::default(),
            fit_accept_log_error: tol::MUSYN_FIT_ACCEPT,
            d_fit: DFitMethod::default(),
            omega: OmegaGrid::Auto,
            tol: tol::MUSYN_TOL,
            target_mu: None,
            mixed_mu: false,
            mixed_beta_search: true,
            seed: 0,
            reduce_to: None,
            reduce_margin: tol::MUSYN_REDUCE_MARGIN,
            hinf: HinfOptions { rel_tol: tol::MUSYN_GAMMA_REL_TOL, ..HinfOptions::default() },
            progress: None,
        }
    }
}

/// Why the iteration stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MusynStop {
    /// The peak μ fell below `target_mu`.
    TargetReached,
    /// The best peak μ improved by less than `tol` over the stall window.
    NoImprovement,
    /// `max_iter` iterations were run.
    MaxIterations,
    /// A K-step failed after the first iteration (the scaled plant broke an assumption of
    /// `hinfsyn`, or the controller does not stabilise the unscaled loop, or the loop has a
    /// pole on a grid frequency) in the last iteration or with the restart damping already
    /// at [`tol::MUSYN_DAMPING_MIN`] (earlier failures restart the D-step); the best
    /// controller so far is returned and [`MusynSolution::k_step_failure`] says why.
    KStepFailed,
}

/// Wall-clock time spent in each step (seconds): summed over the iterations in
/// [`MusynSolution::timing`], one iteration's in [`IterationRecord::timing`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MusynTiming {
    /// Building the scaled plants and the H∞ syntheses.
    pub k_step: f64,
    /// Closed loops and μ sweeps.
    pub mu_sweep: f64,
    /// D-scale fits.
    pub fitting: f64,
    /// Final controller reduction and its μ check.
    pub reduction: f64,
    /// Everything.
    pub total: f64,
}

/// The final controller reduction.
#[derive(Debug, Clone, PartialEq)]
pub struct ReductionReport {
    /// Order requested.
    pub order: usize,
    /// Peak μ with the reduced controller (`∞` if the loop is unstable).
    pub mu_peak: f64,
    /// Whether the reduced loop is stable.
    pub stable: bool,
    /// Whether the reduced controller was kept (stable and within `reduce_margin`).
    pub accepted: bool,
    /// Why the reduction failed, if it did (the full-order controller is then kept).
    pub failure: Option<String>,
}

/// The result of [`musyn`].
#[derive(Debug, Clone)]
pub struct MusynSolution {
    /// The controller with the lowest peak μ (reduced if the reduction was accepted).
    pub controller: Ss,
    /// Its peak μ upper bound over the grid.
    pub mu_peak: f64,
    /// Frequency of that peak.
    pub mu_peak_frequency: f64,
    /// Iteration that produced the best controller (from 1).
    pub best_iteration: usize,
    /// Every iteration.
    pub history: Vec<IterationRecord>,
    /// The frequency grid of the μ-steps.
    pub omega: Vec<f64>,
    /// The D scalings fitted from the best controller's μ sweep (those the next K-step
    /// would use).
    pub d_scalings: Option<DFit>,
    /// Mixed μ: the G scalings fitted from the best controller's μ sweep (`None` for complex
    /// D-K).
    pub g_scalings: Option<GFitRecord>,
    /// `F_l(P, K)` with the returned controller (inputs `[u_Δ; w]`, outputs `[y_Δ; z]`).
    pub closed_loop: Ss,
    /// `true` when the iteration stopped on the target or on no improvement (not on
    /// `max_iter` or a failed K-step).
    pub converged: bool,
    /// Why it stopped.
    pub stop: MusynStop,
    /// `1/mu_peak`: robust performance holds for all Δ with ‖Δ‖∞ < this (with the
    /// performance block normalised to 1; > 1 means robust performance is achieved).
    pub robust_performance_margin: f64,
    /// The final reduction, if requested.
    pub reduction: Option<ReductionReport>,
    /// Time per step.
    pub timing: MusynTiming,
    /// The error of the K-step that ended the iteration ([`MusynStop::KStepFailed`]).
    pub k_step_failure: Option<String>,
}

fn check(p: &MusynProblem<'_>) -> Result<()> {
    let (ny, nu) = (p.plant.noutputs(), p.plant.ninputs());
    let (dr, dc) = (p.structure.delta_rows(), p.structure.delta_cols());
    if p.nmeas == 0 || p.ncon == 0 || dr + p.ncon != nu || dc + p.nmeas != ny {
        return Err(SynthError::StructureMismatch {
            delta_rows: dr,
            delta_cols: dc,
            inputs: nu,
            outputs: ny,
            ncon: p.ncon,
            nmeas: p.nmeas,
        });
    }
    Ok(())
}

fn identity(n: usize) -> Ss {
    Ss::gain(Mat::identity(n, n))
}

/// The controller in a diagonally balanced realization `(T⁻¹AT, T⁻¹B, CT)`, T the power-of-2
/// scaling of LAPACK `dgebal` (Parlett & Reinsch 1969) on A, exact in floating point. Used
/// before the final reduction: central H∞ controllers of D-scaled plants have entries of
/// very different sizes (‖A‖₁ ≈ 4·10¹¹ with poles below 2·10⁴ measured on the robot
/// joint), and the reduction's stable/antistable split, whose axis test is relative to
/// ‖A‖₁, then takes a pole at −0.01 for one on the axis.
fn balanced_realization(k: &Ss) -> Result<Ss> {
    if k.nstates() == 0 {
        return Ok(k.clone());
    }
    let bal = linalg::balance::balance(k.a(), linalg::balance::BalanceJob::Scale)?;
    let t = &bal.scale;
    let b = Mat::from_fn(k.nstates(), k.ninputs(), |i, j| k.b()[(i, j)] / t[i]);
    let c = Mat::from_fn(k.noutputs(), k.nstates(), |i, j| k.c()[(i, j)] * t[j]);
    Ok(k.rebuild(bal.a, b, c, k.d().to_owned())?)
}

/// `diag(D_l, I) P diag(D_r⁻¹, I)`.
fn scaled_plant(p: &MusynProblem<'_>, d: &DFit) -> Result<Ss> {
    let input = append(&[&d.right_inverse, &identity(p.ncon)])?;
    let output = append(&[&d.system, &identity(p.nmeas)])?;
    Ok(series(&series(&input, p.plant)?, &output)?)
}

/// The D-step's fit: the scalings of each frequency normalised by one block's (D M D⁻¹ is
/// unchanged when every block's scaling is multiplied by the same function of ω), each
/// block tried as the reference, keeping the fit whose scalings are closest to the data in
/// every ratio `dᵢ/dⱼ` (the only thing σ̄(D M D⁻¹) depends on):
/// `max_ω (max_i e_i(ω) − min_i e_i(ω))`, `e_i = ln|D̂ᵢ(jω)| − ln dᵢ(ω)`, the reference's
/// `e = 0`; a reference other than the performance block (the last) must beat it by the
/// factor [`tol::MUSYN_REFERENCE_PREFERENCE`]. The references share fits through a
/// [`dscale::fit::FitCache`] to screen out the references that cannot win (a two-block
/// robust-performance structure then needs one or two order-5 fits per D-step instead of
/// four or five); the winner is always chosen on fresh fits.
fn fit_d_step(
    omega: &[f64],
    d: &[Scalings],
    s: &BlockStructure,
    fit_opts: &FitOptions,
    band: Option<&BandData<'_>>,
) -> Result<DFit> {
    let nblocks = s.blocks().len();
    if let (Some(b), Some(last)) = (band, nblocks.checked_sub(1)) {
        let target: Vec<f64> = b.mu.iter().map(|m| m * (1.0 + b.slack)).collect();
        let bands = dscale::scaling_bands(b.m, d, &target, last)?;
        return Ok(if b.centred {
            dscale::fit_scalings_band_centred(omega, &bands, fit_opts)?
        } else {
            dscale::fit_scalings_band(omega, &bands, fit_opts)?
        });
    }
    let normalise = |reference: usize| -> Result<Vec<Scalings>> {
        let mut out = Vec::with_capacity(d.len());
        for x in d {
            let c = x.blocks()[reference][(0, 0)].norm();
            if !(c.is_finite() && c > 0.0) {
                return Err(SynthError::InvalidArgument {
                    what: "D scalings",
                    detail: format!("block {reference} has a scaling {c} (must be finite and > 0)"),
                });
            }
            let blocks = x
                .blocks()
                .iter()
                .map(|b| Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] / c))
                .collect();
            out.push(Scalings::from_blocks(s, blocks)?);
        }
        Ok(out)
    };
    // `max_ω (max_i e_i − min_i e_i)` of a fit of normalised data.
    let ratio_error = |fit: &DFit, data: &[Scalings]| -> f64 {
        let mut worst = 0.0_f64;
        for (k, &w) in omega.iter().enumerate() {
            let (mut lo, mut hi) = (0.0_f64, 0.0_f64);
            for (b, f) in fit.per_block.iter().enumerate() {
                for (j, e) in f.entries.iter().enumerate() {
                    let err = e.magnitude(w).ln() - data[k].blocks()[b][(j, j)].norm().ln();
                    lo = lo.min(err);
                    hi = hi.max(err);
                }
            }
            worst = worst.max(hi - lo);
        }
        worst
    };
    let fit_reference = |reference: usize, cache: &mut dscale::fit::FitCache| {
        let data = normalise(reference)?;
        let fit = dscale::fit::fit_scalings_cached(omega, &data, None, fit_opts, cache)?;
        Ok::<_, SynthError>((ratio_error(&fit, &data), fit))
    };
    // The performance block (the last) first. The other references are assessed with its
    // fits reused (inverted: the fit of d_last/d_j is the reciprocal of that of d_j/d_last),
    // in parallel, and refitted from scratch only when that estimate comes within
    // MUSYN_FIT_REFERENCE_SCREEN of winning: the choice is that of fresh fits, which
    // decides the D-K trajectory (the reused fits are as good, but another choice among
    // near-equal references changed the distillation trajectory).
    let Some(last) = nblocks.checked_sub(1) else {
        return Err(SynthError::InvalidArgument { what: "structure", detail: "no blocks".into() });
    };
    let mut cache = dscale::fit::FitCache::new();
    let first = fit_reference(last, &mut cache)?;
    let screen = first.0 * tol::MUSYN_FIT_REFERENCE_SCREEN;
    let mut fits: Vec<(f64, DFit)> = (0..last)
        .into_par_iter()
        .map(|reference| {
            let estimate = fit_reference(reference, &mut cache.clone())?;
            if estimate.0 / tol::MUSYN_REFERENCE_PREFERENCE < screen {
                fit_reference(reference, &mut dscale::fit::FitCache::new())
            } else {
                Ok(estimate)
            }
        })
        .collect::<Result<_>>()?;
    fits.push(first);
    // The performance block (the last) is the preferred reference: other references put
    // dynamic scalings on the exogenous channels w, z, whose extra states (uncontrollable
    // from u, unobservable from y) cluster near the weights' slow poles and break the
    // K-step's assumption checks (distillation, dkit issue #8: stabilizability of (A, B2)
    // and P21's zeros near the performance weight's pole at −10⁻⁶).
    let preferred = nblocks - 1;
    let mut best: Option<(f64, DFit)> = None;
    for (reference, (err, fit)) in fits.into_iter().enumerate().rev() {
        let score =
            if reference == preferred { err } else { err / tol::MUSYN_REFERENCE_PREFERENCE };
        if best.as_ref().is_none_or(|(e, _)| score < *e) {
            best = Some((score, fit));
        }
    }
    best.map(|b| b.1)
        .ok_or(SynthError::InvalidArgument { what: "structure", detail: "no blocks".into() })
}

/// The best iteration so far.
struct Best {
    controller: Ss,
    mu_peak: f64,
    frequency: f64,
    iteration: usize,
    /// The scalings fitted from its sweep (`None` when it was the last iteration and no
    /// fit was needed).
    fit: Option<DFit>,
    /// Its μ sweep's optimal scalings per frequency.
    data: Vec<Scalings>,
    /// The data its K-step's scalings were fitted to (`None`: D = I).
    data_used: Option<Vec<Scalings>>,
    /// Mixed μ: its sweep's G̃ data, the G data its K-step used (`None`: G = 0), the G fit of
    /// its sweep, and its μ curve.
    g_data: Option<GData>,
    g_data_used: Option<GData>,
    g_fit: Option<GStep>,
    curve: Vec<f64>,
}

/// Peak μ of every recorded iteration (`∞` for a failed K-step).
fn peaks_of(history: &[IterationRecord]) -> Vec<f64> {
    history.iter().map(|r| r.mu_peak).collect()
}

/// Whether the best of `peaks` improved by less than `tol_rel` (relative) over the last
/// [`tol::MUSYN_STALL_WINDOW`] of them.
fn stalled_peaks(peaks: &[f64], tol_rel: f64) -> bool {
    let n = peaks.len();
    n > tol::MUSYN_STALL_WINDOW && {
        let before =
            peaks[..n - tol::MUSYN_STALL_WINDOW].iter().copied().fold(f64::INFINITY, f64::min);
        let now = peaks.iter().copied().fold(f64::INFINITY, f64::min);
        before - now < tol_rel * before
    }
}

/// The damped D-step's data `D_anchor^(1−α) · D_target^α` per frequency, on each diagonal
/// entry's magnitude (linear in ln|dᵢ|; `None` as anchor is D = I). Only the diagonals'
/// magnitudes are kept (the fit uses nothing else), and since only the ratios dᵢ/dⱼ matter,
/// the two data sets may be normalised differently at each frequency: the ratios blend the
/// same way.
fn blend(
    anchor: Option<&[Scalings]>,
    target: &[Scalings],
    alpha: f64,
    s: &BlockStructure,
) -> Result<Vec<Scalings>> {
    if let Some(a) = anchor
        && a.len() != target.len()
    {
        return Err(SynthError::InvalidArgument {
            what: "D scalings",
            detail: format!("{} anchor scalings for {} frequencies", a.len(), target.len()),
        });
    }
    let mut out = Vec::with_capacity(target.len());
    for (k, t) in target.iter().enumerate() {
        let blocks = t
            .blocks()
            .iter()
            .enumerate()
            .map(|(b, tb)| {
                Mat::from_fn(tb.nrows(), tb.ncols(), |i, j| {
                    if i != j {
                        return faer::c64::new(0.0, 0.0);
                    }
                    let la = anchor.map_or(0.0, |a| a[k].blocks()[b][(i, i)].norm().ln());
                    let lt = tb[(i, i)].norm().ln();
                    faer::c64::new(((1.0 - alpha) * la + alpha * lt).exp(), 0.0)
                })
            })
            .collect();
        out.push(Scalings::from_blocks(s, blocks)?);
    }
    Ok(out)
}

/// One K-step and the μ analysis of its controller.
struct KStep {
    gamma: f64,
    /// The μ bound the K-step certifies in exact arithmetic (γ for complex D-K; see
    /// [`crate::musyn_mixed`] for mixed μ).
    certified: f64,
    controller: Ss,
    /// The μ sweep of the unscaled closed loop, or why it could not be analysed.
    sweep: Result<mu::MuSweep>,
    /// Seconds of the synthesis (the sweep's are measured by the caller).
    k_seconds: f64,
}

impl KStep {
    /// The sweep succeeded and its peak is within the certified γ.
    fn consistent(&self) -> bool {
        self.sweep
            .as_ref()
            .is_ok_and(|sw| sw.peak_upper <= self.certified * (1.0 + tol::MUSYN_GAMMA_CHECK))
    }

    fn better_than(&self, other: &KStep) -> bool {
        match (&self.sweep, &other.sweep) {
            (Ok(a), Ok(b)) => a.peak_upper < b.peak_upper,
            (Ok(_), Err(_)) => true,
            _ => false,
        }
    }
}

/// `hinfsyn` on the scaled plant (an error only if it fails), the controller balanced,
/// the unscaled closed loop checked for stability and swept.
fn k_step(
    p: &MusynProblem<'_>,
    problem: &HinfProblem<'_>,
    hinf_opts: &HinfOptions,
    omega: &[f64],
    sweep_opts: &SweepOptions,
    g: Option<&GFitRecord>,
) -> Result<KStep> {
    let t0 = Instant::now();
    let hinf = hinfsyn(problem, hinf_opts)?;
    let certified = g.map_or(hinf.gamma, |g| certified_mu(hinf.gamma, g));
    let controller = hinf.controller;
    let t1 = Instant::now();
    let sweep = (|| {
        let cl = lft_lower(p.plant, &controller, p.nmeas, p.ncon)?;
        // Strictly in the left half plane (no margin: the distillation's performance
        // weight keeps a closed-loop pole at −10⁻⁶, stable but "marginal" to `is_stable`).
        if statespace::analysis::poles(&cl)?.iter().any(|l| l.re.is_nan() || l.re >= 0.0) {
            return Err(SynthError::InvalidArgument {
                what: "K-step controller",
                detail: format!("does not stabilize the unscaled closed loop (γ = {})", hinf.gamma),
            });
        }
        Ok(mussv_system(&cl, p.structure, Some(omega), sweep_opts)?)
    })();
    Ok(KStep {
        gamma: hinf.gamma,
        certified,
        controller,
        sweep,
        k_seconds: (t1 - t0).as_secs_f64(),
    })
}

/// μ-synthesis by D-K iteration (MATLAB `musyn`, `dksyn`).
///
/// $$\min_K \sup_\omega \bar\mu_\Delta(F_l(P, K)(j\omega))$$
///
/// # Arguments
/// * `p` — plant P (inputs `[u_Δ; w; u]`, outputs `[y_Δ; z; y]`), the block structure of
///   `[u_Δ; w] = Δ [y_Δ; z]` including the performance block, `nmeas`, `ncon`.
/// * `opts` — iteration limits, fit order, grid, stopping rules, reduction, progress.
///
/// # Tolerances
/// [`tol::MUSYN_TOL`] (relative improvement), [`tol::MUSYN_REDUCE_MARGIN`], the K-step's
/// [`HinfOptions`], dscale's fit acceptance (`FIT_ACCEPT_LOG_ERROR`).
///
/// # Errors
/// * [`SynthError::StructureMismatch`] when P's channels do not fit the structure plus
///   `nmeas`/`ncon`; [`SynthError::InvalidArgument`] for a bad grid or tolerance;
///   [`SynthError::MixedRepeatedReal`] for `mixed_mu: true` with a repeated real scalar.
/// * Every error of [`hinfsyn`] in the first K-step (later failures end the iteration with
///   [`MusynStop::KStepFailed`]); [`SynthError::Mu`], [`SynthError::Dscale`],
///   [`SynthError::Reduce`] from the μ sweep, the fits and the reduction.
///
/// # Method
/// Doyle's D-K iteration; see the module documentation.
///
/// # Numerical aspects
/// `mu_peak` is the μ upper bound on the grid points only (no refinement between them, as
/// the published D-K trajectories are on a grid). Each K-step's γ bounds the scaled H∞ norm,
/// so `mu_peak ≤ gamma · (1 + fit error effect)`; a large `fit_max_log_error` shows up as
/// `gamma` well above `mu_peak`.
pub fn musyn(p: &MusynProblem<'_>, opts: &MusynOptions<'_>) -> Result<MusynSolution> {
    let start = Instant::now();
    check(p)?;
    // Mixed μ changes nothing without real blocks.
    let mixed = opts.mixed_mu && p.structure.has_real();
    if mixed {
        check_mixed_structure(p.structure)?;
    }
    let tol_rel = if opts.tol == 0.0 { tol::MUSYN_TOL } else { opts.tol };
    if !(tol_rel.is_finite() && tol_rel > 0.0) {
        return Err(SynthError::InvalidArgument {
            what: "tol",
            detail: format!("must be finite and > 0, got {tol_rel}"),
        });
    }
    let margin =
        if opts.reduce_margin == 0.0 { tol::MUSYN_REDUCE_MARGIN } else { opts.reduce_margin };
    let max_iter = if opts.max_iter == 0 { tol::MUSYN_MAX_ITER } else { opts.max_iter };
    let omega = match &opts.omega {
        OmegaGrid::Auto => frequency_grid(p.plant, tol::MUSYN_POINTS_PER_DECADE)?
            .into_iter()
            .filter(|w| *w > 0.0)
            .collect(),
        OmegaGrid::Given(w) => {
            if let Some((k, v)) = w.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v > 0.0))
            {
                return Err(SynthError::InvalidArgument {
                    what: "omega",
                    detail: format!("frequency {k} is {v}; frequencies must be finite and > 0"),
                });
            }
            let mut w = w.clone();
            w.sort_by(f64::total_cmp);
            w.dedup();
            w
        }
    };
    if omega.is_empty() {
        return Err(SynthError::InvalidArgument {
            what: "omega",
            detail: "empty frequency grid".into(),
        });
    }
    let mut sweep_opts = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };
    sweep_opts.lower.seed = opts.seed;
    if mixed {
        sweep_opts.upper = mu::UpperChoice::Lmi;
    }
    let fit_opts =
        FitOptions { order: opts.fit_order, accept_log_error: opts.fit_accept_log_error };
    // Band D-steps need scalar scalings (full blocks, scalar blocks of size 1).
    let scalar_d = p.structure.blocks().iter().all(|b| match b {
        dscale::Block::Full { .. } => true,
        dscale::Block::RepeatedReal { size } | dscale::Block::RepeatedComplex { size } => {
            *size == 1
        }
    });

    let mut timing = MusynTiming::default();
    let mut history: Vec<IterationRecord> = Vec::new();
    // The fitted scalings of the next K-step, the data they were fitted to (`None`: D = I)
    // and the damping α of the D-step that produced them.
    let mut d: Option<DFit> = None;
    let mut d_data: Option<Vec<Scalings>> = None;
    // The iteration whose sweep `d_data` is, undamped (`None`: a blend, or D = I).
    let mut d_data_from: Option<usize> = None;
    let mut d_alpha = 1.0_f64;
    // Mixed μ: the G scalings of the next K-step and the G data they were fitted to
    // (`None`: G = 0).
    let mut g: Option<GStep> = None;
    let mut g_dat: Option<GData> = None;
    // α of the next restart's blend (1 until an iteration goes wrong).
    let mut alpha = 1.0_f64;
    let mut best: Option<Best> = None;
    let mut stop = MusynStop::MaxIterations;
    let mut k_step_failure = None;
    for iteration in 1..=max_iter {
        let t0 = Instant::now();
        let plant_d = match (&d, &g) {
            (_, Some(g)) => mixed_scaled_plant(p, d.as_ref(), g)?,
            (Some(d), None) => scaled_plant(p, d)?,
            (None, None) => p.plant.clone(),
        };
        let g_rec = g.as_ref().map(|g| &g.record);
        let problem = HinfProblem { plant: &plant_d, nmeas: p.nmeas, ncon: p.ncon };
        // Near the optimal γ of a D-scaled plant the central controller can be too ill
        // conditioned to stabilise numerically; a looser bisection backs off further.
        let first = k_step(p, &problem, &opts.hinf, &omega, &sweep_opts, g_rec).or_else(|e| {
            let loose = opts.hinf.rel_tol.max(tol::MUSYN_RETRY_GAMMA_REL_TOL);
            if d.is_some() && opts.hinf.gamma_range.is_none() {
                let o = HinfOptions { rel_tol: loose, ..opts.hinf.clone() };
                k_step(p, &problem, &o, &omega, &sweep_opts, g_rec)
            } else {
                Err(e)
            }
        });
        // A controller whose closed loop cannot be analysed, or whose μ exceeds the γ its
        // K-step certified (μ ≤ σ̄(D F_l D⁻¹) < γ in exact arithmetic), was computed
        // inaccurately: a suboptimal controller at a slightly larger γ is better conditioned.
        let attempt = match first {
            Ok(a) if !a.consistent() && opts.hinf.gamma_range.is_none() => {
                let g = a.gamma * (1.0 + tol::MUSYN_SUBOPTIMAL_GAMMA);
                let o = HinfOptions { gamma_range: Some((g, g)), ..opts.hinf.clone() };
                let k0 = a.k_seconds;
                match k_step(p, &problem, &o, &omega, &sweep_opts, g_rec) {
                    Ok(mut b) if b.better_than(&a) => {
                        b.k_seconds += k0;
                        Ok(b)
                    }
                    Ok(b) => Ok(KStep { k_seconds: k0 + b.k_seconds, ..a }),
                    Err(_) => Ok(a),
                }
            }
            other => other,
        };
        let step_result = attempt.and_then(|a| match a.sweep {
            Ok(sw) => Ok((a.gamma, a.controller, sw, a.k_seconds)),
            Err(e) => Err(e),
        });
        let (fit_orders, fit_err) = match &d {
            Some(d) => (d.orders(), d.max_log_error),
            None => (vec![0; p.structure.blocks().len()], 0.0),
        };
        let (gamma, controller, sweep, k_seconds) = match (step_result, &best) {
            (Ok(x), _) => x,
            (Err(e), None) => return Err(e),
            (Err(e), Some(b)) => {
                // A failed K-step after the first: recorded, then the D-step restarts from
                // the best iteration's scalings, damped (unless α is at its floor).
                let message = e.to_string();
                let t1 = Instant::now();
                let k_time = (t1 - t0).as_secs_f64();
                timing.k_step += k_time;
                let give_up = iteration == max_iter || alpha <= tol::MUSYN_DAMPING_MIN;
                let restart = if give_up {
                    None
                } else {
                    alpha = (alpha * tol::MUSYN_DAMPING).max(tol::MUSYN_DAMPING_MIN);
                    // Back from the failed scalings' data towards the best iteration's; when
                    // the failed K-step used the best iteration's own data, a shorter step
                    // from the scalings the best K-step used towards that data.
                    let from_used = d_data_from != Some(b.iteration);
                    let data = match &d_data {
                        Some(used) if from_used => blend(Some(&b.data), used, alpha, p.structure)?,
                        _ => blend(b.data_used.as_deref(), &b.data, alpha, p.structure)?,
                    };
                    let fit = fit_d_step(&omega, &data, p.structure, &fit_opts, None)?;
                    // The G data blended the same way; β of the best iteration.
                    let gd = match (&g_dat, &b.g_data) {
                        (Some(used), Some(_)) if from_used && d_data.is_some() => {
                            Some(blend_g(b.g_data.as_ref(), used, alpha)?)
                        }
                        (_, Some(bg)) => Some(blend_g(b.g_data_used.as_ref(), bg, alpha)?),
                        _ => None,
                    };
                    let gs = match &gd {
                        Some(gd) => Some(fit_g_step(
                            p,
                            &omega,
                            &data,
                            gd,
                            &b.curve,
                            b.mu_peak,
                            Some(&fit),
                            &b.controller,
                            &fit_opts,
                        )?),
                        None => None,
                    };
                    Some((fit, data, gs, gd))
                };
                let t2 = Instant::now();
                timing.fitting += (t2 - t1).as_secs_f64();
                let record = IterationRecord {
                    iteration,
                    gamma: f64::INFINITY,
                    mu_peak: f64::INFINITY,
                    mu_peak_frequency: f64::NAN,
                    fit_orders,
                    fit_max_log_error: fit_err,
                    controller_order: 0,
                    seconds: (t2 - t0).as_secs_f64(),
                    timing: MusynTiming {
                        k_step: k_time,
                        mu_sweep: 0.0,
                        fitting: (t2 - t1).as_secs_f64(),
                        reduction: 0.0,
                        total: (t2 - t0).as_secs_f64(),
                    },
                    mu_curve: Vec::new(),
                    d_fit: d.clone(),
                    g_fit: g.as_ref().map(|g| g.record.clone()),
                    damping: d_alpha,
                    k_step_failure: Some(message.clone()),
                };
                if let Some(cb) = opts.progress {
                    cb(&record);
                }
                history.push(record);
                match restart {
                    Some((fit, data, gs, gd)) if !stalled_peaks(&peaks_of(&history), tol_rel) => {
                        d = Some(fit);
                        d_data = Some(data);
                        g = gs;
                        g_dat = gd;
                        d_data_from = None;
                        d_alpha = alpha;
                        continue;
                    }
                    Some(_) => {
                        stop = MusynStop::NoImprovement;
                    }
                    None => {
                        k_step_failure = Some(message);
                        stop = MusynStop::KStepFailed;
                    }
                }
                break;
            }
        };
        timing.k_step += k_seconds;
        // The μ sweeps of every attempt count as μ-step time (t1 → t2).
        let t1 = t0 + std::time::Duration::from_secs_f64(k_seconds);
        let t2 = Instant::now();
        timing.mu_sweep += (t2 - t1).as_secs_f64();
        let mu_peak = sweep.peak_upper;

        // Stopping tests that need no new fit.
        let improved = best.as_ref().is_none_or(|b| mu_peak < b.mu_peak);
        let worse =
            best.as_ref().is_some_and(|b| mu_peak > b.mu_peak * (1.0 + tol::MUSYN_RESTART_MARGIN));
        let target = opts.target_mu.is_some_and(|t| mu_peak < t);
        let stall = {
            let mut peaks = peaks_of(&history);
            peaks.push(mu_peak);
            stalled_peaks(&peaks, tol_rel)
        };
        let last = iteration == max_iter || target || stall;
        // D-step: fit the scalings of this sweep (also for the best controller's report);
        // after a step that went wrong, restart from the best iteration's scalings, damped.
        let next_alpha = if improved {
            1.0
        } else if worse {
            (alpha * tol::MUSYN_DAMPING).max(tol::MUSYN_DAMPING_MIN)
        } else {
            alpha
        };
        // Mixed μ: the sweep's (D, G) with unbounded-looking points recentred.
        let (sweep_d, g_now) = if mixed {
            let (d, g) = recentre(p, &controller, &sweep)?;
            (d, Some(g))
        } else {
            (sweep.d.clone(), None)
        };
        let data = match &best {
            Some(b) if worse && !last => blend(Some(&b.data), &sweep_d, next_alpha, p.structure)?,
            _ => sweep_d.clone(),
        };
        let new_d = if !last || improved {
            // Band fits need the closed loop the data are optimal for: not after a blend.
            let band_slack = match opts.d_fit {
                // `last || !worse`: the data were not blended (see `data`).
                DFitMethod::Band { slack } | DFitMethod::BandCentred { slack }
                    if !mixed && (last || !worse) && scalar_d =>
                {
                    Some(if slack > 0.0 { slack } else { tol::MUSYN_BAND_SLACK })
                }
                _ => None,
            };
            let centred = matches!(opts.d_fit, DFitMethod::BandCentred { .. });
            let m = match band_slack {
                Some(_) => {
                    let cl = lft_lower(p.plant, &controller, p.nmeas, p.ncon)?;
                    Some(freqresp(&cl, &sweep.omega)?.values)
                }
                None => None,
            };
            let band = match (&m, band_slack) {
                (Some(m), Some(slack)) => Some(BandData { m, mu: &sweep.upper, slack, centred }),
                _ => None,
            };
            Some(fit_d_step(&sweep.omega, &data, p.structure, &fit_opts, band.as_ref())?)
        } else {
            None
        };
        // Mixed μ: the G data of this sweep (blended like D after a worse step) and their
        // fit at β, the peak of the sweep they come from (the best one's after a blend).
        let gd = match (&best, &g_now) {
            (Some(b), Some(now)) if worse && !last => {
                Some(blend_g(b.g_data.as_ref(), now, next_alpha)?)
            }
            _ => g_now.clone(),
        };
        let new_g = match (&gd, &new_d) {
            (Some(gd), Some(nd)) => {
                let (curve, beta, k) = match &best {
                    Some(b) if worse && !last => (&b.curve, b.mu_peak, &b.controller),
                    _ => (&sweep.upper, mu_peak, &controller),
                };
                let step =
                    fit_g_step(p, &sweep.omega, &data, gd, curve, beta, Some(nd), k, &fit_opts)?;
                Some(if opts.mixed_beta_search {
                    let inputs = GStepInputs {
                        omega: &sweep.omega,
                        d_data: &data,
                        data: gd,
                        mu: curve,
                        d: Some(nd),
                        controller: k,
                        fit_opts: &fit_opts,
                    };
                    beta_search(p, &inputs, step, &opts.hinf)?
                } else {
                    step
                })
            }
            _ => None,
        };
        let t3 = Instant::now();
        timing.fitting += (t3 - t2).as_secs_f64();
        let step = MusynTiming {
            k_step: (t1 - t0).as_secs_f64(),
            mu_sweep: (t2 - t1).as_secs_f64(),
            fitting: (t3 - t2).as_secs_f64(),
            reduction: 0.0,
            total: (t3 - t0).as_secs_f64(),
        };
        let record = IterationRecord {
            iteration,
            gamma,
            mu_peak,
            mu_peak_frequency: sweep.peak_frequency,
            fit_orders,
            fit_max_log_error: fit_err,
            controller_order: controller.nstates(),
            seconds: (t3 - t0).as_secs_f64(),
            timing: step,
            mu_curve: sweep.upper.clone(),
            d_fit: d.clone(),
            g_fit: g.as_ref().map(|g| g.record.clone()),
            damping: d_alpha,
            k_step_failure: None,
        };
        if let Some(cb) = opts.progress {
            cb(&record);
        }
        history.push(record);
        if improved {
            best = Some(Best {
                controller: controller.clone(),
                mu_peak,
                frequency: sweep.peak_frequency,
                iteration,
                fit: new_d.clone(),
                data: sweep_d,
                data_used: d_data.clone(),
                g_data: g_now.clone(),
                g_data_used: g_dat.clone(),
                g_fit: new_g.clone(),
                curve: sweep.upper.clone(),
            });
        }
        if target {
            stop = MusynStop::TargetReached;
            break;
        }
        if stall {
            stop = MusynStop::NoImprovement;
            break;
        }
        if last {
            break;
        }
        alpha = next_alpha;
        d = new_d;
        d_data = Some(data);
        g = new_g;
        g_dat = gd;
        d_data_from = if worse { None } else { Some(iteration) };
        d_alpha = if worse { next_alpha } else { 1.0 };
    }
    let Some(Best {
        mut controller,
        mut mu_peak,
        frequency: mut mu_freq,
        iteration: best_iteration,
        fit: d_scalings,
        g_fit: g_best,
        ..
    }) = best
    else {
        return Err(SynthError::InvalidArgument {
            what: "max_iter",
            detail: "no iteration ran".into(),
        });
    };

    let mut reduction = None;
    if let Some(order) = opts.reduce_to.filter(|&r| r < controller.nstates()) {
        let t = Instant::now();
        let reduced = balanced_realization(&controller).and_then(|k| {
            Ok(reduce_controller(
                p.plant,
                &k,
                p.nmeas,
                p.ncon,
                &ControllerMethod::HankelNorm(HankelOptions::order(order)),
            )?)
        });
        match reduced {
            Ok(red) => {
                let (mu_r, freq_r) = if red.closed_loop_stable {
                    let cl = lft_lower(p.plant, &red.reduced.system, p.nmeas, p.ncon)?;
                    let sw = mussv_system(&cl, p.structure, Some(&omega), &sweep_opts)?;
                    (sw.peak_upper, sw.peak_frequency)
                } else {
                    (f64::INFINITY, f64::NAN)
                };
                let accepted = red.closed_loop_stable && mu_r <= mu_peak * (1.0 + margin);
                reduction = Some(ReductionReport {
                    order: red.reduced.system.nstates(),
                    mu_peak: mu_r,
                    stable: red.closed_loop_stable,
                    accepted,
                    failure: None,
                });
                if accepted {
                    controller = red.reduced.system;
                    mu_peak = mu_r;
                    mu_freq = freq_r;
                }
            }
            // The full-order controller is kept; the report says why.
            Err(e) => {
                reduction = Some(ReductionReport {
                    order,
                    mu_peak: f64::INFINITY,
                    stable: false,
                    accepted: false,
                    failure: Some(e.to_string()),
                });
            }
        }
        timing.reduction = t.elapsed().as_secs_f64();
    }
    let closed_loop = lft_lower(p.plant, &controller, p.nmeas, p.ncon)?;
    timing.total = start.elapsed().as_secs_f64();
    Ok(MusynSolution {
        controller,
        mu_peak,
        mu_peak_frequency: mu_freq,
        best_iteration,
        history,
        omega,
        d_scalings,
        g_scalings: g_best.map(|g| g.record),
        closed_loop,
        converged: matches!(stop, MusynStop::TargetReached | MusynStop::NoImprovement),
        stop,
        robust_performance_margin: 1.0 / mu_peak,
        reduction,
        timing,
        k_step_failure,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ẋ = −x + u_Δ + u, y_Δ = x + 0.5u, z = x + 0.5u, y = x + w: a 1-state plant with one Δ channel, one
    /// performance channel, one measurement and one control.
    fn small_plant() -> Ss {
        let m = |r: usize, c: usize, v: &[f64]| Mat::from_fn(r, c, |i, j| v[i * c + j]);
        Ss::new(
            m(1, 1, &[-1.0]),
            m(1, 3, &[1.0, 0.0, 1.0]),
            m(3, 1, &[1.0, 1.0, 1.0]),
            m(3, 3, &[0.0, 0.0, 0.5, 0.0, 0.0, 0.5, 0.0, 1.0, 0.0]),
        )
        .unwrap()
    }

    #[test]
    fn structure_that_does_not_fit_the_plant_is_an_error_with_sizes() {
        let p = small_plant();
        let s = BlockStructure::from_matlab(&[[1, 1], [2, 2]]).unwrap();
        let e = musyn(
            &MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 },
            &MusynOptions::default(),
        )
        .unwrap_err();
        assert!(matches!(
            e,
            SynthError::StructureMismatch {
                delta_rows: 3,
                delta_cols: 3,
                inputs: 3,
                outputs: 3,
                ..
            }
        ));
        let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let mixed = MusynOptions { mixed_mu: true, ..MusynOptions::default() };
        let rep = BlockStructure::from_matlab(&[[-2, 0]]).unwrap();
        let prob = MusynProblem { plant: &p, structure: &rep, nmeas: 1, ncon: 1 };
        assert_eq!(
            musyn(&prob, &mixed).unwrap_err(),
            SynthError::MixedRepeatedReal { block: 0, size: 2 }
        );
        let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
        let bad =
            MusynOptions { omega: OmegaGrid::Given(vec![1.0, -2.0]), ..MusynOptions::default() };
        assert!(matches!(
            musyn(&prob, &bad),
            Err(SynthError::InvalidArgument { what: "omega", .. })
        ));
    }

    #[test]
    fn damped_data_are_geometric_blends_of_the_diagonal_magnitudes() {
        // A full block (1×1 scaling) and a repeated scalar ×2 (2×2 Hermitian scaling).
        let s = BlockStructure::from_matlab(&[[1, 1], [2, 0]]).unwrap();
        let c = |v: f64| faer::c64::new(v, 0.0);
        let at = |a: f64, b: f64| {
            let p = Mat::from_fn(2, 2, |i, j| if i == j { c(b) } else { c(0.0) });
            Scalings::from_blocks(&s, vec![Mat::from_fn(1, 1, |_, _| c(a)), p]).unwrap()
        };
        let anchor = vec![at(4.0, 1.0), at(1.0, 2.0)];
        let target = vec![at(1.0, 1.0), at(9.0, 8.0)];
        let mag = |x: &Scalings, b: usize, i: usize| x.blocks()[b][(i, i)].norm();
        for (alpha, want) in [(0.0, [4.0, 1.0, 1.0, 2.0]), (1.0, [1.0, 1.0, 9.0, 8.0])] {
            let m = blend(Some(&anchor), &target, alpha, &s).unwrap();
            let got = [mag(&m[0], 0, 0), mag(&m[0], 1, 1), mag(&m[1], 0, 0), mag(&m[1], 1, 1)];
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 1e-12 * w, "α = {alpha}: {got:?} vs {want:?}");
            }
        }
        // Half-way on the log scale: the geometric mean; the identity as anchor.
        let m = blend(Some(&anchor), &target, 0.5, &s).unwrap();
        assert!((mag(&m[0], 0, 0) - 2.0).abs() < 1e-12 && (mag(&m[1], 1, 1) - 4.0).abs() < 1e-12);
        assert_eq!(m[1].blocks()[1][(0, 1)].norm(), 0.0);
        let m = blend(None, &target, 0.5, &s).unwrap();
        assert!((mag(&m[1], 0, 0) - 3.0).abs() < 1e-12);
        // Anchor and target for different grids: an error with the sizes.
        let e = blend(Some(&anchor[..1]), &target, 0.5, &s).unwrap_err();
        assert!(e.to_string().contains("1 anchor scalings for 2 frequencies"), "{e}");
    }

    #[test]
    fn failed_iterations_count_as_no_improvement_in_the_stall_window() {
        let inf = f64::INFINITY;
        assert!(!stalled_peaks(&[2.0, 1.5, 1.2], 1e-3));
        assert!(!stalled_peaks(&[2.0, 1.5, inf, 1.2], 1e-3));
        assert!(stalled_peaks(&[2.0, 1.5, inf, inf, 1.6], 1e-3));
        assert!(stalled_peaks(&[2.0, inf, inf, inf], 1e-3));
        assert!(!stalled_peaks(&[2.0, inf, inf, 1.0], 1e-3));
    }

    #[test]
    fn small_problem_keeps_the_best_controller_and_reports_every_iteration() {
        let p = small_plant();
        let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let count = std::cell::Cell::new(0);
        let cb = |_: &IterationRecord| count.set(count.get() + 1);
        let opts = MusynOptions {
            max_iter: 3,
            omega: OmegaGrid::Given(statespace::freq::logspace(-2.0, 2.0, 21)),
            progress: Some(&cb),
            reduce_to: Some(1),
            ..MusynOptions::default()
        };
        let sol =
            musyn(&MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 }, &opts).unwrap();
        assert_eq!(count.get(), sol.history.len());
        assert!(!sol.history.is_empty() && sol.history.len() <= 3);
        let first = sol.history[0].mu_peak;
        let best = sol.history.iter().map(|r| r.mu_peak).fold(f64::INFINITY, f64::min);
        assert!(sol.mu_peak <= first * (1.0 + tol::MUSYN_REDUCE_MARGIN));
        if sol.reduction.as_ref().is_none_or(|r| !r.accepted) {
            assert_eq!(sol.mu_peak, best);
        }
        assert!(statespace::analysis::is_stable(&sol.closed_loop).unwrap());
        assert_eq!(sol.history[0].mu_curve.len(), 21);
    }
}
