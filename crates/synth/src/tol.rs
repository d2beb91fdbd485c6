//! Every tolerance and iteration limit of the `synth` crate, in one place.
//!
//! Options that take a tolerance treat `0.0` as "use the default below" (as SLICOT's
//! `TOL ≤ 0`).

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Rank test of `D12` and `D21` (SLICOT `SB10FD`'s default `TOL = √ε`): the matrix is rank
/// deficient when `σ_min ≤ D_RANK · σ_max`. A control weight 10⁻⁸ times smaller than the
/// largest one already makes the loop-shifted problem ill conditioned to half the working
/// precision, so such a `D12` is reported rather than inverted.
pub const D_RANK: f64 = 1.490_116_119_384_765_6e-8;

/// Imaginary-axis zeros of `P12`/`P21`: an invariant zero `z` is on the axis when
/// `|Re z| ≤ JW_ZERO_REL · |z| + JW_ZERO_ABS · ‖[A B; C D]‖_F`. The relative part (10⁻⁸,
/// about √ε) covers the `O(√ε)` error of double zeros such as a weight's `s²`; the absolute
/// part catches zeros at the origin, computed as `O(ε‖S‖)` noise.
pub const JW_ZERO_REL: f64 = 1e-8;

/// Absolute part of the imaginary-axis zero test, relative to `‖[A B; C D]‖_F`
/// (see [`JW_ZERO_REL`]): `10⁴·ε ≈ 2·10⁻¹²`, a few hundred times the backward error of the
/// zero computation.
pub const JW_ZERO_ABS: f64 = 1e4 * EPS;

/// `X∞ ⪰ 0` (and `Y∞ ⪰ 0`) holds when `λ_min(X) ≥ −PSD_REL · max(‖X‖₂, x₀)`, where
/// `x₀ = ‖C1‖_F² / max(‖A‖_F, ‖B‖_F‖C1‖_F)` is the size a nonzero solution of this data has
/// (for `Y∞`: `‖B1‖_F² / max(‖A‖_F, ‖C‖_F‖B1‖_F)`), so that a solution that is zero in exact
/// arithmetic (e.g. `D12` square) passes. Riccati solutions near the optimal `γ` are accurate
/// to about `κ·ε` with `κ` up to 10⁶–10⁷, so 10⁻⁹ separates rounding noise from a genuinely
/// indefinite solution.
pub const PSD_REL: f64 = 1e-9;

/// Spectral-radius coupling test: feasible only if `ρ(X∞Y∞) < (1 − RHO_MARGIN)·γ²`. The
/// controller divides by `I − γ⁻²Y∞X∞`; the margin keeps `‖(I − γ⁻²Y∞X∞)⁻¹‖ ≲ 10⁶`, so the
/// central controller keeps at least ten significant digits.
pub const RHO_MARGIN: f64 = 1e-6;

/// The `D11` condition `γ > max(σ̄[D1111 D1112], σ̄[D1111; D1121])` is enforced as
/// `γ > (1 + D11_MARGIN)·bound`: at equality `R` (and `γ²I − D1111ᵀD1111`) are singular.
pub const D11_MARGIN: f64 = 1e-8;

/// Default relative tolerance of the `γ` bisection: stop when `γ_hi − γ_lo ≤ rel_tol·γ_hi`.
/// MATLAB's `hinfsyn` uses 10⁻²; 10⁻³ costs about three extra steps and keeps the achieved
/// `γ` well within 1 % of the optimum.
pub const GAMMA_REL_TOL: f64 = 1e-3;

/// Bisection also stops when `γ_hi ≤ GAMMA_ZERO_REL · γ₀`, with `γ₀` the first feasible
/// upper bound: the optimum is then zero to working accuracy (e.g. a plant that can be
/// controlled perfectly), an infimum bisection would otherwise chase forever.
pub const GAMMA_ZERO_REL: f64 = 1e-8;

/// Factor by which the automatic upper bound grows while it is infeasible.
pub const GAMMA_GROWTH: f64 = 10.0;

/// Maximal number of growth steps of the automatic upper bound (a factor
/// `GAMMA_GROWTH^GAMMA_MAX_GROWTH = 10¹⁶` above the initial guess).
pub const GAMMA_MAX_GROWTH: usize = 16;

/// Default maximal number of `γ` tests in the bisection (growth steps included). Geometric
/// bisection from a bracket ratio of 10¹⁶ down to 10⁻³ needs about 70.
pub const GAMMA_MAX_ITER: usize = 100;

/// When the bracket `γ_hi/γ_lo` exceeds this ratio the next test point is the geometric mean
/// (one test per halving of the number of decades), otherwise the arithmetic mean.
pub const GEOMETRIC_BISECTION_RATIO: f64 = 4.0;

/// If the central controller at the final `γ` does not stabilise the plant numerically
/// (near-optimal controllers are ill conditioned), `γ` is raised by this factor of the
/// bracket's relative tolerance and the controller recomputed, up to [`BACKOFF_STEPS`] times.
pub const BACKOFF_FACTOR: f64 = 2.0;

/// Maximal number of back-off steps (see [`BACKOFF_FACTOR`]).
pub const BACKOFF_STEPS: usize = 6;

/// `D11 = 0` (for `h2syn`) when `‖D11‖_F ≤ D11_ZERO · max(1, ‖D‖_F)`: rounding of a
/// weighting interconnection leaves `O(ε)` residues.
pub const D11_ZERO: f64 = 100.0 * EPS;

/// A square matrix to be inverted (loop shift `I + D_K D22`, `I − γ⁻²Y∞X∞`) is singular when
/// its reciprocal 1-norm condition number is `≤ SINGULAR_RCOND · n · ε`.
pub const SINGULAR_RCOND: f64 = 10.0;

/// Feasibility and gap tolerances of clarabel in the LMI method (its defaults are 10⁻⁸):
/// the LMIs are then satisfied to about this size relative to the data.
pub const LMI_SOLVER_TOL: f64 = 1e-9;

/// Null-space bases `ker [B2ᵀ D12ᵀ]`, `ker [C2 D21]` of the LMI method keep the singular
/// directions with `σ ≤ LMI_NULLSPACE · σ_max` (√ε, as the rank test of [`D_RANK`]).
pub const LMI_NULLSPACE: f64 = 1.490_116_119_384_765_6e-8;

/// The LMI variables are bounded, `R, S ⪯ LMI_BOUND · s · I` with `s` the sum of the
/// Frobenius norms of the plant's blocks plus one: near the optimal `γ` the LMI solutions
/// grow without bound and interior-point iterations stall; 10⁶ leaves the optimum unchanged
/// to the bisection tolerance on well-scaled plants.
pub const LMI_BOUND: f64 = 1e6;

/// Weight of `‖Θ‖₂` (relative to `1/(LMI_BOUND·s)`) in the controller SDP, which maximizes the
/// strictness of the closed-loop bounded-real inequality: a small penalty keeps the
/// controller matrices from growing along directions that do not improve strictness.
pub const LMI_CONTROLLER_REG: f64 = 1e-3;

/// Default relative-improvement tolerance of `musyn` (`MusynOptions::tol`): D-K iteration
/// stops when the best peak μ has improved by less than this fraction over the last
/// [`MUSYN_STALL_WINDOW`] iterations. D-K is not monotone and its late iterations gain a few
/// tenths of a per cent each; 0.5 % over three iterations stops once they no longer pay for
/// the growing controller order.
pub const MUSYN_TOL: f64 = 5e-3;

/// Iterations over which `musyn` measures the improvement of the best peak μ (see
/// [`MUSYN_TOL`]).
pub const MUSYN_STALL_WINDOW: usize = 3;

/// Default maximum number of D-K iterations (MATLAB `musyn`'s `MaxIter`).
pub const MUSYN_MAX_ITER: usize = 10;

/// Points per decade of `musyn`'s automatic frequency grid (MATLAB uses about 10–20; μ
/// peaks of lightly damped modes are caught by the grid's extra points at each pole).
pub const MUSYN_POINTS_PER_DECADE: usize = 10;

/// Default margin of `musyn`'s final controller reduction: the reduced controller is kept
/// only if its peak μ is at most `(1 + MUSYN_REDUCE_MARGIN)` times the full controller's
/// (2 %: the reduction may give back at most a small fraction of what D-K iteration won).
pub const MUSYN_REDUCE_MARGIN: f64 = 2e-2;

/// The LMI method takes `(R, S)` of smallest trace among those feasible with the fraction
/// `LMI_MARGIN_FRACTION` of the largest achievable strictness `t*` (LMIs `⪯ −½t*·I`): the most
/// strictly feasible pair is typically huge and gives an ill-conditioned closed-loop
/// Lyapunov matrix, the smallest-trace pair at zero margin a singular one.
pub const LMI_MARGIN_FRACTION: f64 = 0.5;

/// Imaginary-axis test of the H∞ Riccati solutions: `γ` is infeasible when a closed-loop pole
/// `λ` of `A + GX∞` (or of the `Y∞` equation) has `−Re λ ≤ HAMILTONIAN_AXIS · |λ|`. Where the
/// Hamiltonian's eigenvalues leave the imaginary axis as `γ` grows they form defective pairs,
/// computed off the axis by `O(√ε)·|λ|` (≈ 10⁻⁸), which the riccati test relative to `‖H‖₁`
/// accepts, returning a "stabilizing" `X∞` that is not. The test is relative to `|λ|`, not to
/// `‖H‖`, so slow but well-damped poles (a weight's pole at −10⁻³ next to `‖H‖ ~ 10⁶`) pass;
/// it only rejects `γ` within about `HAMILTONIAN_AXIS²` (relative) of an axis crossing.
pub const HAMILTONIAN_AXIS: f64 = 1e-7;

/// δ of `musyn`'s band D-step ([`crate::musyn::DFitMethod::Band`]): the fitted scalings may
/// let the scaled loop of the current controller reach `μ(ω)·(1 + δ)` at each frequency.
/// The K-step then starts from a scaled peak at most δ above the sweep's, so δ must be
/// below the per-iteration gain of late D-K iterations (0.1–0.3 %).
pub const MUSYN_BAND_SLACK: f64 = 2e-3;

/// Default acceptance of `musyn`'s automatic D-fit order (log-magnitude error, nepers):
/// late D-K iterations gain only a few tenths of a per cent of peak μ each, and a D-scale
/// error e^δ can raise the bound by up to that factor, so fits must be at least this
/// accurate for the iteration to keep descending (with dscale's general 5 % default the
/// distillation example stalls near μ = 1.01).
pub const MUSYN_FIT_ACCEPT: f64 = 5e-3;

/// `musyn`'s D-step first assesses a reference other than the performance block with the
/// performance reference's fits reused (inverted), and fits it from scratch only if that
/// estimate of its score is below `MUSYN_FIT_REFERENCE_SCREEN` times the performance
/// block's error. The estimate fits the same ratios (reciprocals), so it differs from a
/// fresh fit's score only by the LPs' 1 % bracket and the order-0 fit of the ratio of the
/// two Δ blocks; 1.5 leaves room for both, and a reference estimated 1.5 times worse than
/// the preferred one cannot win.
pub const MUSYN_FIT_REFERENCE_SCREEN: f64 = 1.5;

/// Relative γ tolerance of `musyn`'s K-steps (`HinfOptions::rel_tol` in the default
/// options): ten times tighter than `hinfsyn`'s default [`GAMMA_REL_TOL`], since a
/// suboptimal K-step costs directly in peak μ at the 0.1 % level D-K works at late on.
pub const MUSYN_GAMMA_REL_TOL: f64 = 1e-4;

/// Relative γ tolerance of `musyn`'s second attempt at a K-step whose first attempt failed
/// (MATLAB `hinfsyn`'s default 10⁻²): near the optimal γ of a D-scaled plant the central
/// controller can be too ill conditioned to stabilise the loop numerically, and `hinfsyn`'s
/// back-off steps are multiples of the bisection tolerance, so a looser bisection backs off
/// further. Measured on the distillation example (iteration 7 of dkit issue #8): the tight
/// K-step fails with a closed-loop pole at −10⁻⁶·(1 − 5·10⁻⁶) (the performance weight's
/// near-integrator), the loose one succeeds.
pub const MUSYN_RETRY_GAMMA_REL_TOL: f64 = 1e-2;

/// A γ-minimisation SDP of the LMI method that clarabel ends with a stalled status
/// (`InsufficientProgress`, `NumericalError`) is still used as a starting γ when its point
/// satisfies the LMIs to within `LMI_SOLVER_SLACK·(1 + γ)` (smallest cone eigenvalue of the
/// slack): stalls happen next to the optimum, where the LMIs are nearly singular, and every
/// γ actually returned is certified afterwards by a strictness SDP with verified slack.
pub const LMI_SOLVER_SLACK: f64 = 1e-6;

/// Smallest `γ` at which the LMI method builds a controller, relative to the data's size `s`
/// (the sum of the Frobenius norms of the plant's blocks plus one, see [`LMI_BOUND`]): for
/// an optimum of zero (a plant that can be controlled perfectly) the γ-minimisation returns
/// `~10⁻⁸`, where the controller SDPs are singular to the solver's tolerance
/// ([`LMI_SOLVER_TOL`]); `10⁻⁶·s` is two orders above that and still "zero" at the γ
/// bisection's relative accuracy.
pub const LMI_GAMMA_FLOOR: f64 = 1e-6;

/// `musyn` checks each K-step's controller: the μ upper bound of its unscaled closed loop
/// must not exceed the γ certified for the scaled plant by more than this fraction (in exact
/// arithmetic μ ≤ σ̄(D F_l D⁻¹) < γ; the excess allowed covers the fit's off-grid effect
/// being absent on the grid and the μ bound's own accuracy, 10⁻⁷). Measured on the robot
/// joint: central controllers near the optimal γ of a D-scaled plant gave μ = 1.72 for a
/// certified γ = 1.18.
pub const MUSYN_GAMMA_CHECK: f64 = 1e-3;

/// When a K-step's controller fails the check of [`MUSYN_GAMMA_CHECK`] (or its loop cannot
/// be analysed), `musyn` designs a suboptimal controller at `γ·(1 + MUSYN_SUBOPTIMAL_GAMMA)`
/// instead (`hinfsyn` with `gamma_range = (γ', γ')`), and keeps the better of the two: a
/// central controller a little above the optimum is far better conditioned, and 1 % of γ
/// is what MATLAB's default `hinfsyn` tolerance leaves anyway.
pub const MUSYN_SUBOPTIMAL_GAMMA: f64 = 1e-2;

/// `musyn` restarts its D-step from the best iteration's scalings when an iteration's peak
/// μ exceeds the best so far by more than this fraction (see [`MUSYN_DAMPING`]). Late D-K
/// iterations move the peak by a few tenths of a per cent either way (the distillation
/// example: 0.9994, 0.9984, 0.9952, 0.9999); 1 % above the best is a step that went wrong,
/// not that noise (the robot joint of dkit issue #8: 0.953 then 1.006 and 1.387).
pub const MUSYN_RESTART_MARGIN: f64 = 1e-2;

/// Damping α of a restarted D-step: the data fitted are
/// `D = D_best^(1−α) · D_data^α` frequency by frequency (geometric, i.e. linear in
/// ln|dᵢ|), with D_best the optimal scalings of the best iteration's μ sweep and D_data the
/// current ones. The first restart uses α = `MUSYN_DAMPING` (half-way on the log scale),
/// each further consecutive one multiplies α by it again; an improvement resets α to 1.
pub const MUSYN_DAMPING: f64 = 0.5;

/// Smallest damping α of a restarted D-step (see [`MUSYN_DAMPING`]): a K-step that fails
/// with α already at this floor (D within 1/8 of the way from the best iteration's
/// scalings, on the log scale) ends the iteration with `MusynStop::KStepFailed`.
pub const MUSYN_DAMPING_MIN: f64 = 0.125;

/// `musyn`'s D-step normalises the scalings by the performance block's (the last block's
/// D = 1, the usual normalisation of D-K iteration) unless normalising by another block fits the
/// ratios dᵢ/dⱼ better by more than this factor: that reference's ratio error must be below
/// `MUSYN_REFERENCE_PREFERENCE` times the performance block's. Dynamic scalings on the
/// performance channels add states that only the exogenous signals reach; next to a
/// weight's slow pole they make the scaled plant's assumption checks fail (the
/// distillation example, dkit issue #8). A factor 2 keeps the better-fitting reference
/// where it clearly is better (the robot joint's iterations used the Δ_m block).
pub const MUSYN_REFERENCE_PREFERENCE: f64 = 0.5;

/// Maximum number of sweeps of the state balancing of the LMI method (`hinf_lmi`): each
/// sweep changes a scale by a power of 2 only when it brings a row and column norm ratio
/// nearer 1, so the iteration converges in a few sweeps; the limit only guards the loop.
pub const LMI_BALANCE_SWEEPS: usize = 30;

/// Largest state scale factor `2^40 ≈ 10¹²` (and smallest, its inverse) of the LMI method's
/// state balancing: keeps `D` (and `R = D R_s D`) representable with room to spare when a
/// state row or column is nearly zero.
pub const LMI_BALANCE_MAX_SCALE: f64 = 1_099_511_627_776.0;

/// Relative accuracy of the closed-loop `‖F_l(P, K)‖∞` that certifies an LMI controller
/// built from a stalled SDP (`hinf_lmi`): the controller is accepted iff the computed norm
/// (to this relative accuracy, Bruinsma–Steinbuch) is `≤ γ`.
pub const LMI_NORM_CHECK: f64 = 1e-8;

/// Factor by which the LMI method raises γ while it is at its floor
/// ([`LMI_GAMMA_FLOOR`], an optimum at zero): there the SDPs are singular, and any larger γ
/// is as good, so γ grows by decades instead of by the tolerance.
pub const LMI_ZERO_GAMMA_GROWTH: f64 = 10.0;

/// Maximum number of recentring rounds of the LMI method (`hinf_lmi`): while the
/// γ-minimisation stalls or its `R`/`S` reach [`LMI_BOUND_ACTIVE`] of the bound, the plant is
/// moved to the coordinates in which that point's `R = S` is diagonal and the SDP is solved
/// again. Each round is one SDP; two or three suffice when the LMI solutions span many
/// orders of magnitude.
pub const LMI_RECENTER_ROUNDS: usize = 3;

/// The bound `R, S ⪯ bound·I` of the LMI method counts as active (it limits γ) when the
/// largest eigenvalue of `R` or `S` reaches this fraction of it.
pub const LMI_BOUND_ACTIVE: f64 = 0.5;

/// `D21` (or `D12`) counts as square invertible for the LMI method's exact-estimator case
/// (`hinf_lmi`) when `σ_min/σ_max` exceeds this (`√ε`): below it `B1·D21⁻¹` is not
/// accurate enough to be used as the exact estimator injection.
pub const LMI_EXACT_RCOND: f64 = 1.490_116_119_384_765_6e-8;

/// `A − B1·D21⁻¹·C2` (or `A − B2·D12⁻¹·C1`) counts as stable for the exact-estimator case
/// when every eigenvalue has real part `< −LMI_EXACT_STABILITY·(1 + ‖·‖_F)`: a margin of
/// `10⁻¹⁰` relative keeps weight poles at `−10⁻³` (Skogestad's W1) stable while eigenvalues on
/// the imaginary axis up to rounding (`~ε·‖A‖`, an uncontrollable integrator) are not.
pub const LMI_EXACT_STABILITY: f64 = 1e-10;

/// Exponent p of the μ weight `(μ(ω)/β)^p` of the mixed (D, G)-K iteration's G fit
/// (`musyn_mixed`): where μ(ω) is well below the peak β the scaled condition has slack, so
/// the G data there need not be fitted closely. p = 2 halves the weight at 70 % of the peak
/// and keeps the high-frequency tail, where the optimal G is large and poorly determined,
/// from dominating the least squares.
pub const MUSYN_MIXED_WEIGHT_POWER: f64 = 2.0;

/// Largest number of poles of the mixed iteration's para-skew G fit (MATLAB's `musyn` fits G
/// with order 2 by default; each pole adds 2 states per real block and one per Δ input).
pub const MUSYN_MIXED_G_MAX_ORDER: usize = 3;

/// Acceptable weighted G-fit error for the automatic order: 0.03 changes σ̄ of the scaled
/// mixed matrix (target 1) by at most ~3 % at the peak.
pub const MUSYN_MIXED_G_ACCEPT: f64 = 0.03;

/// Floor of the μ curve used as the H fits' allowance, relative to β: the allowance
/// `ln(β/μ)` is then at most `ln(1/MUSYN_MIXED_MU_FLOOR)` (≈ 4.6 nepers), and a μ of 0 at a
/// grid point (a real-only loop there) is still a positive value for the fitter.
pub const MUSYN_MIXED_MU_FLOOR: f64 = 1e-2;

/// |Γ| above which the mixed iteration treats a point's LMI scalings as unbounded-looking
/// and recentres them (`musyn_mixed::recentre`): Γ = G̃/β enters the σ̄ form through
/// `(1 + Γ²)^(−1/2)`, so beyond 10 (a factor 0.1 on the real channel) the shape of Γ hardly
/// matters to the bound, while the LMI's values there (up to 10⁶ measured) are beyond any
/// low-order fit.
pub const MUSYN_MIXED_GAMMA_CAP: f64 = 2.0;

/// Fraction κ of the slack `β − μ̄(ω)` that a recentred point may use: its σ̄ target is
/// `(μ̄ + κ(β − μ̄))/β`; half the slack is left for the fits' errors.
pub const MUSYN_MIXED_RECENTRE_SLACK: f64 = 0.5;

/// Relative loss of a recentred point's σ̄ accepted over μ̄/β: 2 % lets a bounded pair
/// replace an unbounded one at the peak itself, where no slack is left.
pub const MUSYN_MIXED_RECENTRE_LOSS: f64 = 2e-2;

/// A recentred pair is accepted (away from the peak) when its σ̄ form is at most this at β:
/// it then certifies μ < β there with 2 % to spare for the fits, which is all the K-step
/// needs; the search itself aims lower (the slack target).
pub const MUSYN_MIXED_RECENTRE_FEASIBLE: f64 = 0.98;

/// Weight ρ of `ρ‖Γ‖²` in the recentring objective: small against σ̄ (≈ 1), it only breaks
/// ties towards small Γ.
pub const MUSYN_MIXED_RECENTRE_PENALTY: f64 = 1e-3;

/// Initial simplex step of the recentring (in ln d and in Γ): 0.5 neper, a factor 1.6.
pub const MUSYN_MIXED_RECENTRE_STEP: f64 = 0.5;

/// Evaluations (one SVD of M's size each) of a point's recentring: 600 suffice for the
/// 5–8 variables of the problems seen (a few ms per point).
pub const MUSYN_MIXED_RECENTRE_EVALS: usize = 600;

/// Decades beyond each end of the μ grid on which the mixed iteration's H fits also match
/// `(1 + Γ̂²)^(−1/2)` (the G fit's candidate poles reach one decade beyond the grid, and Γ̂
/// decays within a decade of its outermost pole).
pub const MUSYN_MIXED_H_EXTEND_DECADES: f64 = 2.0;

/// Points per decade of the mixed iteration's H fits (Γ̂ is known analytically, so H is
/// fitted on its own dense grid rather than the μ grid): 10 per decade resolves the
/// narrowest feature of Γ̂, two poles a candidate step (a factor 1.33) apart.
pub const MUSYN_MIXED_H_POINTS_PER_DECADE: usize = 10;

/// Relative accuracy of the H∞ norm of the mixed G-step's check loop (a diagnostic).
pub const MUSYN_MIXED_NORM_REL_TOL: f64 = 1e-3;

/// Rounds of the mixed G fit's alternating projections (`musyn_mixed::fit_g_step`): fit,
/// pull each point of the fit back towards the data until σ̄ of the σ̄ form is within its
/// target, refit. Each round is one least-squares pole selection (milliseconds); the points
/// stop moving within a few rounds.
pub const MUSYN_MIXED_PROJECTION_ROUNDS: usize = 6;

/// Fraction of a point's slack `1 − σ̄₀` (σ̄₀ of the σ̄ form with the data's D and Γ at β)
/// that the projected G data may use; the rest is left for the D and H fits.
pub const MUSYN_MIXED_PROJECTION_SLACK: f64 = 0.5;

/// Bisection steps of a projection on the segment data → fit (2⁻²⁰ in the segment's
/// parameter).
pub const MUSYN_MIXED_PROJECTION_STEPS: usize = 20;

/// Relative width at which the mixed K-step's β search (`MusynOptions::mixed_beta_search`,
/// `musyn_mixed::beta_search`) stops: `β_hi − β_lo ≤ MUSYN_MIXED_BETA_REL_TOL·β_hi`, β_hi
/// the smallest β found feasible (K-step γ ≤ 1 on P̃(β)), β_lo the largest found infeasible.
/// 1 %: the D and G fits' own errors are of that order, so a finer β changes the controller
/// but not the reported (recomputed) μ systematically.
pub const MUSYN_MIXED_BETA_REL_TOL: f64 = 1e-2;

/// Most trial βs of the mixed K-step's β search besides the sweep's peak (each one G and H
/// refit plus one γ-minimising `hinfsyn`): the implied-β steps usually bracket the root in
/// two, the rest are safeguarded interpolation steps.
pub const MUSYN_MIXED_BETA_MAX_TRIALS: usize = 4;

/// Safeguard of the β search's implied-β step: a trial is kept at least this fraction of the
/// bracket away from its ends (else the bracket is bisected geometrically), so the bracket
/// shrinks by at least this factor per trial.
pub const MUSYN_MIXED_BETA_SAFEGUARD: f64 = 0.1;
