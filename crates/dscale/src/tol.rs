//! Every tolerance and iteration limit of the `dscale` crate, in one place.
//!
//! Each constant documents its formula and the reason for it. Options structs that expose a
//! tolerance take `0.0` to mean "use the default below" (as SLICOT's `TOL ≤ 0`).

/// Machine epsilon of `f64`.
pub const EPS: f64 = f64::EPSILON;

/// Osborne balancing stops when a whole sweep changes no block scaling by more than this
/// relative amount: `max |dᵢ⁽ᵏ⁺¹⁾/dᵢ⁽ᵏ⁾ − 1| ≤ OSBORNE_TOL`.
///
/// Balancing only provides the starting point of the descent, which refines it to full
/// accuracy, so a loose 1 % is enough; tighter values only cost sweeps.
pub const OSBORNE_TOL: f64 = 1e-2;

/// Maximum number of Osborne sweeps (each sweep visits every block once). Osborne's iteration
/// converges linearly; 20 sweeps reach [`OSBORNE_TOL`] on every case seen, and when the
/// optimal scaling is unbounded (reducible M) it would never stop without a limit.
pub const OSBORNE_MAX_SWEEPS: usize = 20;

/// Default relative stopping tolerance of the descent on σ̄(D M D⁻¹) (`FastOptions::tol`):
/// stop when `f⁽ᵏ⁻ʲ⁾ − f⁽ᵏ⁾ ≤ FAST_TOL · f⁽ᵏ⁾` over the last [`FAST_STALL_WINDOW`] iterations.
///
/// The bound is meant for frequency sweeps compared at 1e-3 relative with the LMI optimum:
/// 1e-7 leaves four digits of margin while BFGS on the nonsmooth σ̄ (linear convergence)
/// needs only a few dozen iterations to reach it.
pub const FAST_TOL: f64 = 1e-7;

/// Number of consecutive iterations over which the relative decrease of the descent must stay
/// below its tolerance before it stops (a single short step of the nonsmooth BFGS is no proof
/// of stationarity: Lewis & Overton 2013 observe progress resuming after such steps).
pub const FAST_STALL_WINDOW: usize = 3;

/// Default maximum number of quasi-Newton iterations of the fast bound (all stages).
pub const FAST_MAX_ITER: usize = 300;

/// Exponents p of the smooth Schatten-p surrogates `(Σ σₖ^{2p})^{1/2p}` minimised before the
/// nonsmooth σ̄ itself. p = 1 is the Frobenius norm (Osborne's objective); larger p are closer
/// to σ̄ but less smooth. Two stages bring the iterate to the basin of the nonsmooth optimum
/// with the Hessian of a smooth function, where BFGS is fastest.
pub const FAST_SMOOTH_STAGES: [f64; 2] = [4.0, 32.0];

/// Iterations allowed per smooth stage (the smooth stages only need a rough minimiser).
pub const FAST_SMOOTH_MAX_ITER: usize = 30;

/// Relative tolerance of a smooth stage: stop when the relative decrease of the surrogate is
/// below this.
pub const FAST_SMOOTH_TOL: f64 = 1e-4;

/// Armijo (sufficient decrease) constant c₁ of the weak Wolfe line search; Lewis & Overton's
/// choice for nonsmooth BFGS.
pub const WOLFE_C1: f64 = 1e-4;

/// Curvature constant c₂ of the weak Wolfe line search (Lewis & Overton use 0.5).
pub const WOLFE_C2: f64 = 0.5;

/// Maximum bisection/expansion steps of one weak Wolfe line search. After 30 halvings the
/// step is 1e-9 of the first trial; no progress is possible below that in double precision.
pub const WOLFE_MAX_STEPS: usize = 30;

/// Largest step of one descent iteration in log-scaling coordinates, `‖α·h‖_∞ ≤ MAX_LOG_STEP`
/// (a factor e⁵ ≈ 150 per iteration): keeps the first BFGS steps, taken with an identity
/// Hessian guess, from overflowing when the optimal scaling is unbounded.
pub const MAX_LOG_STEP: f64 = 5.0;

/// Largest |log dᵢ| (relative to the geometric mean) the descent lets a block scaling reach.
/// When the infimum over D is approached only as some dᵢ → 0 or ∞ (block-triangular M) the
/// iterate would otherwise run off to overflow; e³⁰ ≈ 10¹³ is far beyond any useful scaling
/// and still keeps `D M D⁻¹` finite.
pub const MAX_LOG_SCALING: f64 = 30.0;

/// Default relative accuracy of the LMI bound (`LmiOptions::tol`): the bracketing of the
/// optimal β stops when `β_hi − β_lo ≤ LMI_TOL · β_hi`.
///
/// Clarabel solves each SDP to `1e-8` relative gap (its defaults), which fixes β to about
/// that relative accuracy; asking for 1e-7 keeps the bracketing well above that noise floor.
pub const LMI_TOL: f64 = 1e-7;

/// Default maximum number of SDP solves of the LMI bound (`LmiOptions::max_solves`).
/// Safeguarded false position converges superlinearly; bisection alone would need
/// log₂(1/LMI_TOL) ≈ 24.
pub const LMI_MAX_SOLVES: usize = 40;

/// Clarabel's gap and feasibility tolerances for each SDP of the bracketing
/// (`tol_gap_abs`, `tol_gap_rel`, `tol_feas`): clarabel's own defaults. The sign of the
/// optimal margin t* decides each step; with M scaled to σ̄ = 1, t* ≈ 2β²(β − β*)/β, so 1e-8
/// resolves β to about 1e-8 relative. Tighter values were tried: at 1e-9 clarabel ends three
/// times as often with `AlmostSolved` on the nearly degenerate SDPs close to the optimum.
pub const SDP_TOL: f64 = 1e-8;

/// Margin relative to β² below which an SDP's optimal value t* is treated as "not feasible":
/// β is declared infeasible when `t* > −SDP_FEAS_MARGIN · β²` (the SDP tolerance: a margin
/// below it is noise). An optimum within solver noise of
/// zero proves nothing, so it only moves the lower end of the bracket.
pub const SDP_FEAS_MARGIN: f64 = 1e-9;

/// Relative size of the identity added to the LMI's D before the final certificate
/// `D ← D + LMI_D_REGULARIZATION·tr(D)/n·I` when D is singular to working precision
/// (mixed problems, where the optimum drives the scalings of real blocks to 0).
/// The certified bound is recomputed with the regularised D, so this never invalidates it.
pub const LMI_D_REGULARIZATION: f64 = 1e-10;

/// Smallest eigenvalue, relative to the largest, accepted for a Hermitian scaling block
/// before it is floored (`λ ≥ HERMITIAN_FLOOR·λ_max`) when taking its square root: below
/// this, D is numerically singular and D⁻¹ meaningless. `√ε` keeps cond(D) ≤ 1/√ε, i.e.
/// cond(D M D⁻¹) stays within double precision range.
pub const HERMITIAN_FLOOR: f64 = 1.5e-8;

/// Largest order of a fitted D-scale ([`crate::fit`]): MATLAB `musyn`'s default bound of 5.
/// Higher orders inflate the D-scaled plant (each order adds states on every scaled channel)
/// for little gain in the μ bound.
pub const FIT_MAX_ORDER: usize = 5;

/// Default fit error accepted by the automatic order selection of [`crate::fit`]: the
/// smallest order whose log-magnitude error `max_k |ln d(ω_k) − ln |D(jω_k)||` is at most
/// this is chosen. `0.05` neper is a 5 % magnitude error: D enters the μ bound as
/// `σ̄(D M D⁻¹)`, so a scaling within 5 % of the optimal one changes the bound by at most a
/// few per cent on the worst frequencies and usually far less (most of the grid is away
/// from the peak); tighter fits cost states without moving the D-K iteration.
pub const FIT_ACCEPT_LOG_ERROR: f64 = 0.05;

/// The fit's bracket `[t_lo, t]` on the optimal log-Chebyshev level (nepers of |D|², twice
/// those of |D|) is shrunk until `t − t_lo ≤ FIT_T_ABS + FIT_T_REL·t`. 1e-4 neper is far
/// below any accepted fit error, so further steps cannot change the order selected.
pub const FIT_T_ABS: f64 = 1e-4;

/// Relative part of the fit's bracket width (see [`FIT_T_ABS`]): the optimal level is only
/// needed to 1 % of itself to compare orders.
pub const FIT_T_REL: f64 = 1e-2;

/// A fit takes pure Dinkelbach steps (LP at the current level) while each lowers the level
/// by more than this fraction, then bisects: Dinkelbach steps gain a lot far from the
/// optimum but can stall on ill-conditioned data, where bisection still halves the bracket.
pub const FIT_DINKELBACH_GAIN: f64 = 0.1;

/// Largest number of LP solves for one order of one fit (the Dinkelbach iteration needs
/// 3–10; the limit guards against slow progress on degenerate data).
pub const FIT_MAX_SOLVES: usize = 30;

/// The Dinkelbach LP of a fit minimises the largest relative excess s of all ratios over
/// the current level; `s ≥ −FIT_MARGIN_FLOOR` means no improvement within clarabel's
/// feasibility tolerance ([`SDP_TOL`]) times a safety factor 10: the level is optimal.
pub const FIT_MARGIN_FLOOR: f64 = 1e-7;

/// Decades by which the positivity/range grid of a fit extends beyond the data on each
/// side: the fitted |D|² is kept within the range of the data (widened by the fit level)
/// there too, so that the rational function neither vanishes nor blows up off the grid.
pub const FIT_RANGE_DECADES: f64 = 2.0;

/// Points per decade of the positivity/range grid of a fit (in ω).
pub const FIT_RANGE_POINTS_PER_DECADE: usize = 5;

/// Rounds of the cutting-plane exchange of a fit: each round adds the positive real roots
/// of N or M (points where |D|² would vanish or blow up between grid points) to the range
/// grid and solves again.
pub const FIT_CUT_ROUNDS: usize = 6;

/// A root x of N(x) or M(x) (x = ω²) counts as real positive, i.e. on the imaginary axis in
/// s, when `|Im x| ≤ FIT_AXIS_ROOT·|x|` and `Re x > 0`; the matching spectral factor would
/// have a zero or pole within `FIT_AXIS_ROOT/2` relative of the jω axis. `1e-6` is far
/// above the root error of a degree-5 polynomial (≈ ε·cond) and far below any useful
/// damping.
pub const FIT_AXIS_ROOT: f64 = 1e-6;

/// Factor by which the band of a fit's range points (off the data, see
/// [`FIT_RANGE_DECADES`]) is wider than the range of the data, on |D|²:
/// `[min y / FIT_RANGE_SLACK, max y · FIT_RANGE_SLACK]`. The data often has not flattened at
/// the ends of the grid (the true D keeps rising or falling); a factor 10 on |D| leaves room
/// for that while still keeping N and M positive and D from blowing up off the grid.
pub const FIT_RANGE_SLACK: f64 = 100.0;

/// Band of a fit's range points *beyond* the grid (below the first sample and above the
/// last one, including ω = 0 and ω = ∞), on |D|²: `[y_end / FIT_OFFGRID_SLACK,
/// y_end · FIT_OFFGRID_SLACK]` around the nearer end sample, intersected with the
/// [`FIT_RANGE_SLACK`] band. 4 on |D|² is a factor 2 on |D|: room for data that has not
/// flattened at the ends, while a ratio dᵢ/dⱼ of two fits drifts by at most about 4
/// beyond the grid (the band holds on the range grid's points and at 0 and ∞; between the
/// points |D| may leave it by a few per cent). With the [`FIT_RANGE_SLACK`] band alone, fits on the robot joint
/// (dkit issue #8) drifted by up to 10 beyond the data, and the scaled plant's H∞ norm
/// peaked at 10⁷ rad/s at twice the grid's value, which made the next K-step's γ jump.
pub const FIT_OFFGRID_SLACK: f64 = 4.0;

/// Sanathanan–Koerner/Lawson iterations of a fit's least-squares start
/// (`fit/least_squares.rs`): each is one SVD of a (samples × 2r+2) matrix, microseconds
/// against the milliseconds of an LP; the linearised fit settles in 3–5 iterations and
/// Lawson's reweighting gains little after about ten.
pub const FIT_LS_ITERATIONS: usize = 12;

/// Floor of Lawson's weight update, relative to the largest error: `λ_k ← λ_k (e_k +
/// FIT_LS_LAWSON_FLOOR·max e)`. Points already inside their band keep a weight, so the
/// least-squares problem never loses rank; 5 % keeps the update close to Lawson's pure one.
pub const FIT_LS_LAWSON_FLOOR: f64 = 5e-2;

/// Coefficients of a fit's LP are scaled by the magnitude of the warm start's coefficients
/// (`c_i = σ_i ĉ_i`), floored at `FIT_COEFF_FLOOR` times the largest one: the monomial
/// coefficients of a polynomial whose roots spread over decades span many orders of
/// magnitude, and without the scaling clarabel returned "solved" LPs whose optimum was far
/// above a known feasible point (dkit issue #8, seed 860369309732275159). 10⁻⁸ lets a
/// coefficient that is zero in the start grow to a relevant size.
pub const FIT_COEFF_FLOOR: f64 = 1e-8;

/// Fraction κ of the μ allowance of a weighted fit ([`crate::fit_magnitude_weighted`]): at
/// frequency ω_k the error of |D| counts only beyond `κ·ln(μ_max/μ_k)`. A scaling error e^δ
/// on one block raises σ̄(D M D⁻¹) by at most e^|δ|, and the ratio of two fitted blocks
/// carries both errors, so κ = ½ keeps the scaled bound of a robust-performance structure
/// (two fitted blocks against the reference) below the sweep's peak at every point, up to
/// the acceptance level. κ = 1 (the bound of one block alone) let the scaled μ rise to the
/// peak everywhere, and D-K iteration slowed down (distillation, dkit issue #8).
pub const FIT_MU_ALLOWANCE_FRACTION: f64 = 0.5;

/// Acceptance of a band fit ([`crate::fit::fit_magnitude_band`]): the automatic order is the
/// smallest whose largest excess over the bands, `max_k max(ln(|D(jω_k)|/hi_k),
/// ln(lo_k/|D(jω_k)|), 0)`, is at most this (nepers of |D|), i.e. "inside every band" up to
/// the LP's resolution: the log-Chebyshev bracket stops at [`FIT_T_ABS`] on |D|², half of
/// that on |D|, so a converged feasible fit always passes.
pub const FIT_BAND_ACCEPT: f64 = FIT_T_ABS;

/// Bisection steps of the order-0 optimum of a weighted fit
/// ([`crate::fit::fit_magnitude_band_centred`]; the unweighted one is in closed form):
/// 60 halvings take the level from its start to the last bits of a double.
pub const FIT_ORDER0_BISECTION_STEPS: usize = 60;

/// Smallest half-width of a sensitivity band used as a weight by
/// [`crate::fit::fit_magnitude_band_centred`] (nepers of |D|): a band that collapsed to
/// its centre (the target was not above the bound there) is given this half-width, so the
/// fit must pass within it. 10⁻⁴ is the resolution of the fit's LP bracket
/// ([`FIT_T_ABS`]).
pub const FIT_BAND_MIN_HALF_WIDTH: f64 = 1e-4;

/// Largest half-width of a sensitivity band ([`crate::fit::scaling_bands`]), in nepers of
/// |dᵢ| from the frequency-wise optimal scaling. Where a block is inactive (σ̄(D M D⁻¹)
/// does not depend on its scaling) the feasible interval is unbounded; the cap keeps the
/// fitted D within a factor e of the optimal one there, so the scaled plant of the next
/// K-step stays as well conditioned as with a fit of the optimal scalings themselves.
pub const FIT_BAND_MAX_LOG: f64 = 1.0;

/// Bisection steps of a sensitivity band: each of the per-coordinate end points
/// (on [0, [`FIT_BAND_MAX_LOG`]]) and the box's shrink factor (on [0, 1]) is bisected this
/// many times, keeping the feasible end. 2⁻²⁰ ≈ 10⁻⁶ neper is far below any fit error; each
/// step is one SVD of M.
pub const FIT_BAND_BISECTION_STEPS: usize = 20;

/// Largest number of non-reference blocks for which [`crate::fit::scaling_bands`] checks the
/// 2^q corners of the box: beyond it the corner check costs more than the fits
/// (2¹⁰ SVDs per bisection step).
pub const FIT_BAND_MAX_BLOCKS: usize = 10;

/// [`crate::fit_scalings`] reuses the fit of an earlier block for data that agree with that
/// block's data to `max_k |ln d_k − ln d'_k| ≤ FIT_REUSE_LOG`, and
/// [`crate::fit::fit_scalings_cached`] the inverted fit for data that agree so with their
/// reciprocals (symmetric plants give equal scalings, computed equal only to the accuracy
/// of the μ bound; `musyn`'s D-step normalises by each block in turn): 10⁻⁴ neper changes
/// the fit error by at most that, far below any acceptance level. A looser rule (reuse
/// whenever the fit's error on the other data is at most `FIT_REUSE_LOG` above its own) let
/// the distillation column's two input scalings, which differ by up to 0.5 % where μ is at
/// half its peak, share a fit, and its D-K iteration ended 0.2 % higher (dkit issue #8).
pub const FIT_REUSE_LOG: f64 = 1e-4;

/// Safety factor of the rounding allowance that [`crate::certify`] adds to λ_max of the D, G
/// certificate matrix H: `CERTIFY_ROUNDING·n·ε·(‖N‖²_F + 2‖G̃‖_F‖N‖_F)` bounds the absolute
/// error of forming H (one product per entry, n terms) and of its Hermitian eigenvalues
/// (backward stable, error ≤ p(n)·ε·‖H‖). 10 covers the constants of both; the allowance is
/// ~1e-14 relative for well-scaled (D, G) and only matters when they are huge.
pub const CERTIFY_ROUNDING: f64 = 10.0;

/// Largest number of poles of a G-scaling fit ([`crate::fit_g`]). Γ(ω) of the optimal mixed
/// scalings is smooth and odd; MATLAB's `musyn` fits G with order 2 by default, and four real
/// poles over the grid fit every case seen to a few per cent. More poles add states to every
/// K-step (2n per real block plus n per Δ input for the all-pass).
pub const G_FIT_MAX_ORDER: usize = 4;

/// Acceptable weighted error `max_k w_k |Γ̂ − Γ|` of a G fit for the automatic order: with the
/// weights `(1 + Γ²)^(−1/2)` this is, to first order, the change of σ̄ of the scaled mixed
/// matrix (whose target is 1), so 0.02 costs at most ~2 % of the bound at the peak.
pub const G_FIT_ACCEPT: f64 = 0.02;

/// Candidate poles of a G fit per decade (log-spaced): 8 per decade (a factor 1.33 between
/// neighbours) keeps selected poles distinct enough for well-conditioned partial fractions
/// while resolving the break frequency of Γ to ±15 %.
pub const G_FIT_CANDIDATES_PER_DECADE: usize = 8;

/// Decades by which the candidate poles of a G fit extend beyond the data's frequencies:
/// a Γ that is still rising at the grid's ends needs a pole beyond them.
pub const G_FIT_CANDIDATE_MARGIN: f64 = 0.5;

/// Exchange passes of the G fit's pole selection (each tries every candidate in every slot:
/// n·candidates small least-squares solves); two passes settle in every case seen.
pub const G_FIT_EXCHANGE_PASSES: usize = 2;

/// Relative decrease of the residual for which an exchange is taken (guards against cycling
/// between equally good pole sets).
pub const G_FIT_EXCHANGE_GAIN: f64 = 1e-9;

/// Ridge term of the G fit's least squares, relative to the squared largest weight: 10⁻⁴,
/// i.e. a coefficient of size c costs as much as an error of 0.01·c at a point of full
/// weight. It keeps the problem full rank when the weights vanish on a basis function's
/// support and stops neighbouring poles from taking large cancelling coefficients, whose
/// Γ̂ would swing between the grid points.
pub const G_FIT_REGULARIZATION: f64 = 1e-4;

/// Stall test of the LMI bound's bracketing (`upper_bound_lmi`): once a β has been shown
/// infeasible, the bracketing stops (status `ReducedAccuracy`) when `LMI_STALL_SOLVES`
/// consecutive SDP solves have neither halved the bracket `β_hi − β_lo` nor lowered the
/// certified `β_hi` by the bracket tolerance (`LmiOptions::tol`). False position with
/// the Illinois step and the bisection fallback shrinks a bracket by far more than that
/// whenever the SDPs' feasibility decisions and certificates are reliable; where they are
/// not (mixed problems whose optimal (D, G) are unbounded, |G|/d² ~ 10⁵, measured on the
/// spring–mass–damper of `dsl-examples/mixed_msd.mu`), the bracket froze at 10⁻⁵–10⁻⁴
/// relative and the remaining solves up to `LMI_MAX_SOLVES` changed neither end: 6 solves
/// without progress cost little and leave the certified bound as it was.
pub const LMI_STALL_SOLVES: usize = 6;

/// Largest relative bracket `(β_hi − β_lo)/β_hi` at which the stall test
/// ([`LMI_STALL_SOLVES`]) may stop the LMI bound: a stalled bound is then within this of the
/// LMI optimum. The frozen brackets measured on `mixed_msd.mu` were 10⁻⁵–1.5·10⁻⁴, as wide
/// as those the bracketing ended with after all `LMI_MAX_SOLVES` solves; a stall of a wider
/// bracket (seen once, at 3·10⁻³, on a cold start that later converged) is not trusted.
pub const LMI_STALL_BRACKET: f64 = 2e-4;
