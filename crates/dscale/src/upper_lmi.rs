//! Exact LMI upper bounds on μ: the generalized eigenvalue problem
//! $$\beta_\star^2 = \inf\{\beta^2 : M^H X_l M + j(\hat G M - M^H \hat G^H) \preceq \beta^2 X_r,\
//!   X \succ 0\}$$
//! over X = D² commuting with Δ (and Ĝ on real blocks for mixed structures, see
//! [`crate::upper_mixed`]), solved with clarabel.
//!
//! # Method
//! The constraint is bilinear in (β², X), so the problem is quasi-convex, not an SDP. For a
//! fixed β it becomes the SDP of the *margin*
//! $$t^\star(\beta) = \min\{t : M^H X_l M + j(\hat G M - M^H \hat G^H) - \beta^2 X_r
//!   \preceq t I,\ X \succeq 0,\ \operatorname{tr} X_r = n,\ t \ge -\beta^2\},$$
//! which is nonincreasing in β and negative exactly when β is strictly feasible (the trace
//! normalisation removes the homogeneity of (X, G), the floor on t keeps the problem bounded
//! when G alone makes the left side negative definite). The optimal β is the root of t*:
//! we bracket it between a β shown infeasible (`t* ≥ 0`) and a certified bound, starting from
//! the fast bound ([`crate::upper_bound_fast`]) above — or the bound certified by a warm-start
//! (D, G) pair ([`LmiOptions::warm_start_g`], the previous frequency's in a sweep) when that is
//! lower — and ρ(M) (complex square M) or 0 below,
//! and shrink the bracket by false position with the Illinois modification (Dowell & Jarratt
//! 1971), falling back on bisection when an interpolated point leaves the bracket. After each
//! feasible solve the upper end is replaced by the bound *certified* by the returned (D, G)
//! (the generalized eigenvalue, [`crate::certify`]), which is at most the trial β and often
//! much lower — a Dinkelbach-type step (Crouzeix, Ferland & Schaible 1985) that makes few
//! SDP solves enough.
//!
//! This is the bisection approach of Boyd, El Ghaoui, Feron & Balakrishnan 1994, "Linear
//! Matrix Inequalities in System and Control Theory", SIAM, §2.3.2/§3.4 (μ upper bound as a
//! GEVP), with Hermitian LMIs embedded in real symmetric form for clarabel.

use crate::bound::{SolverStatus, UpperBound, UpperMethod};
use crate::error::DscaleError;
use crate::hermitian;
use crate::lmi::builder::{SdpBuilder, SdpOutcome};
use crate::scalings::{self, GScalings, Scalings};
use crate::structure::{Block, BlockStructure};
use crate::tol;
use crate::upper_mixed::{self, Var, VarKind};
use crate::upper_osborne::{FastOptions, check_same_structure, upper_bound_fast};
use faer::{Mat, MatRef, c64};

/// Options of [`upper_bound_lmi`].
#[derive(Debug, Clone, PartialEq)]
pub struct LmiOptions {
    /// Relative width of the final bracket, `β_hi − β_lo ≤ tol·β_hi` (`0.0` → `tol::LMI_TOL`).
    pub tol: f64,
    /// Maximum number of SDP solves (`0` → `tol::LMI_MAX_SOLVES`).
    pub max_solves: usize,
    /// Scalings for the fast bound that starts the bracketing (e.g. the previous frequency).
    pub warm_start: Option<Scalings>,
    /// G scalings paired with `warm_start` (mixed structures; e.g. the previous frequency's
    /// LMI solution): the pair's certified bound on this M ([`crate::certify`]) is a second
    /// candidate for the upper end of the bracket, next to the fast bound. Ignored without
    /// `warm_start` or real blocks.
    pub warm_start_g: Option<GScalings>,
}

impl Default for LmiOptions {
    fn default() -> LmiOptions {
        LmiOptions {
            tol: tol::LMI_TOL,
            max_solves: tol::LMI_MAX_SOLVES,
            warm_start: None,
            warm_start_g: None,
        }
    }
}

/// The LMI (exact D, or D–G for mixed structures) upper bound on μ_Δ(M), solved with clarabel.
///
/// For complex structures (no real block) this is inf over D of σ̄(D_l M D_r⁻¹) with the
/// full Hermitian D blocks of repeated scalars ([`UpperMethod::LmiD`]); with real scalar
/// blocks, the Fan–Tits–Doyle D, G bound ([`UpperMethod::LmiDG`]), ≤ the complex one.
///
/// # Arguments
/// * `m` — the (Σ cᵢ)×(Σ rᵢ) complex matrix.
/// * `s` — the block structure.
/// * `opts` — bracket tolerance, SDP budget, warm start of the initial fast bound.
///
/// # Tolerances
/// The bracket `[lower_bracket, bound]` of the LMI optimum is shrunk to relative width
/// `opts.tol`; each SDP is solved to `tol::SDP_TOL` and a margin within
/// `tol::SDP_FEAS_MARGIN·β²` of zero counts as infeasible. The bracketing also stops, with
/// [`SolverStatus::ReducedAccuracy`], when `tol::LMI_STALL_SOLVES` solves in a row have
/// neither halved the bracket nor lowered the certified bound by `opts.tol`, once the
/// bracket is within `tol::LMI_STALL_BRACKET` (the SDPs no longer resolve the optimum:
/// unbounded optimal (D, G)); the bound is then within that of the LMI optimum.
///
/// # Errors
/// [`DscaleError::StructureMismatch`] when M does not fit `s`; [`DscaleError::NonFinite`] for
/// NaN/∞; [`DscaleError::ScalingCount`]/[`DscaleError::ScalingMismatch`] for a warm start of
/// another structure; [`DscaleError::Decomposition`] when an eigen/singular value solver
/// fails; [`DscaleError::SdpSetup`] if clarabel rejects the problem data. A clarabel failure
/// *during* the solve is not an error: it ends the bracketing with
/// [`SolverStatus::SdpFailed`] and the best certified bound so far.
///
/// # Method
/// Bracketing of the root of the SDP margin t*(β) by Illinois false position, with the upper
/// end certified after every feasible solve; see the module documentation.
///
/// # Numerical aspects
/// `bound` is recomputed from the returned (D, G) by [`crate::certify`]: it is an upper bound
/// on μ whatever the solver accuracy. `lower_bracket` bounds the *LMI optimum* from below (up
/// to the SDP tolerance), so `bound − lower_bracket` measures how far from optimal the
/// scalings are. M is scaled by 1/σ̄(M) internally.
///
/// # Example
/// ```
/// use dscale::{Block, BlockStructure, LmiOptions, upper_bound_lmi};
/// use faer::{Mat, c64};
/// let s = BlockStructure::new(vec![Block::Full { rows: 1, cols: 1 }; 2]).unwrap();
/// let m = Mat::from_fn(2, 2, |i, j| c64::new([[1.0, 4.0], [0.25, 1.0]][i][j], 0.0));
/// let ub = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
/// assert!((ub.bound - 2.0).abs() < 1e-6);
/// ```
#[doc(alias = "mussv")]
pub fn upper_bound_lmi(
    m: MatRef<'_, c64>,
    s: &BlockStructure,
    opts: &LmiOptions,
) -> Result<UpperBound, DscaleError> {
    s.check_matrix(m.nrows(), m.ncols())?;
    hermitian::check_finite("M", m)?;
    if let Some(w) = &opts.warm_start {
        check_same_structure(w, s)?;
    }
    if let Some(g) = &opts.warm_start_g {
        check_same_g_structure(g, s)?;
    }
    let rtol = if opts.tol > 0.0 { opts.tol } else { tol::LMI_TOL };
    let max_solves = if opts.max_solves == 0 { tol::LMI_MAX_SOLVES } else { opts.max_solves };
    let mixed = s.has_real();
    let method = if mixed { UpperMethod::LmiDG } else { UpperMethod::LmiD };

    let fast_opts = FastOptions { warm_start: opts.warm_start.clone(), ..FastOptions::default() };
    let fast = upper_bound_fast(m, s, &fast_opts)?;
    let smax = hermitian::sigma_max(m)?;
    let single_full = s.blocks().len() == 1 && matches!(s.blocks()[0], Block::Full { .. });
    if smax == 0.0 || single_full {
        return Ok(UpperBound {
            method,
            g: mixed.then(|| GScalings::zero(s)),
            lower_bracket: fast.bound,
            ..fast
        });
    }
    let mn = Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] / smax);
    let vars = upper_mixed::variables(mn.as_ref(), s, mixed);
    let gevp = Gevp { m: mn.as_ref(), s, vars: &vars, mixed };

    let mut best = Candidate {
        bound: fast.bound / smax,
        d: fast.d.clone(),
        g: mixed.then(|| GScalings::zero(s)),
        allowance: 0.0,
    };
    // The warm (D, G) pair, certified on this M: usually far below the complex bound where
    // G matters, and close to the optimum when M varies little from the previous point.
    if let (true, Some(d), Some(g)) = (mixed, &opts.warm_start, &opts.warm_start_g) {
        let mut gn = g.clone();
        gn.scale(1.0 / smax);
        let (bound, allowance) = scalings::certify_with_allowance(mn.as_ref(), d, Some(&gn))?;
        if bound.is_finite() && bound < best.bound {
            best = Candidate { bound, d: d.clone(), g: Some(gn), allowance };
        }
    }
    let mut lo = fast.lower_bracket / smax;
    let mut trial_hi: Option<(f64, f64)> = None;
    let mut trial_lo: Option<(f64, f64)> = None;
    let mut last_side = 0i8;
    let mut probe = 0.5 * rtol;
    let mut status = SolverStatus::MaxIterations;
    let mut reduced = false;
    let mut solves = 0;
    // Stall test: the bracket width and the certified bound when the current window of
    // solves began, and its first solve.
    let mut window = (f64::INFINITY, f64::INFINITY, 0usize);
    while solves < max_solves {
        let hi = best.bound;
        // Converged: the bracket is within the tolerance, or within the rounding allowance
        // of the best certificate (badly scaled (D, G) cannot be certified any closer).
        if hi - lo <= rtol * hi + best.allowance {
            status = SolverStatus::Converged;
            break;
        }
        // Stalled: since an infeasible β was found, `LMI_STALL_SOLVES` solves neither halved
        // the bracket nor lowered the certified bound by the tolerance (the SDPs no longer
        // resolve the optimum; see the tolerance's note).
        if trial_lo.is_some() {
            if hi - lo <= 0.5 * window.0 || hi < window.1 * (1.0 - rtol) {
                window = (hi - lo, hi, solves);
            } else if solves - window.2 >= tol::LMI_STALL_SOLVES
                && hi - lo <= tol::LMI_STALL_BRACKET * hi
            {
                status = SolverStatus::ReducedAccuracy;
                break;
            }
        }
        let beta = match (trial_lo, trial_hi) {
            (None, _) if probe < 0.5 => (hi * (1.0 - probe)).max(lo),
            (Some((bl, tl)), Some((bh, th))) => {
                let x = if tl > th { bl + tl * (bh - bl) / (tl - th) } else { f64::NAN };
                let inner = lo + 0.01 * (hi - lo)..=hi - 0.01 * (hi - lo);
                if inner.contains(&x) { x } else { 0.5 * (lo + hi) }
            }
            _ => 0.5 * (lo + hi),
        };
        let sol = gevp.margin(beta)?;
        solves += 1;
        match sol.outcome {
            SdpOutcome::Failed(f) => {
                status = SolverStatus::SdpFailed(f);
                break;
            }
            SdpOutcome::AlmostSolved => reduced = true,
            SdpOutcome::Solved => {}
        }
        let t = sol.t;
        if t < -tol::SDP_FEAS_MARGIN * beta * beta {
            if let Some(c) = gevp.certify(&sol.z, t)?
                && c.bound < best.bound
            {
                best = c;
            }
            if last_side == 1
                && let Some((_, tl)) = trial_lo.as_mut()
            {
                *tl *= 0.5;
            }
            trial_hi = Some((beta, t));
            last_side = 1;
            if trial_lo.is_none() {
                probe *= 10.0;
            }
        } else {
            lo = lo.max(beta);
            if last_side == -1
                && let Some((_, th)) = trial_hi.as_mut()
            {
                *th *= 0.5;
            }
            trial_lo = Some((beta, t));
            last_side = -1;
        }
    }
    if reduced && status == SolverStatus::Converged {
        status = SolverStatus::ReducedAccuracy;
    }

    // Back to the original M: X unchanged, G ← σ̄(M)·G; then normalise D (X ← c²X, G ← c²G).
    let Candidate { mut d, mut g, .. } = best;
    let c = d.normalize();
    if let Some(g) = g.as_mut() {
        g.scale(smax * c * c);
    }
    let bound = scalings::certify(m, &d, g.as_ref())?;
    Ok(UpperBound {
        bound,
        d,
        g,
        method,
        status,
        iterations: solves,
        lower_bracket: (lo * smax).min(bound),
    })
}

/// A warm-start G of structure `s`: one entry per block, a k×k block on (and only on) each
/// real block of size k.
fn check_same_g_structure(g: &GScalings, s: &BlockStructure) -> Result<(), DscaleError> {
    if g.blocks().len() != s.blocks().len() {
        return Err(DscaleError::ScalingCount { got: g.blocks().len(), need: s.blocks().len() });
    }
    for (index, (b, gb)) in s.blocks().iter().zip(g.blocks()).enumerate() {
        let need = if b.is_real() { b.rows() } else { 0 };
        let (rows, cols) = gb.as_ref().map_or((0, 0), |m| (m.nrows(), m.ncols()));
        if rows != need || cols != need {
            return Err(DscaleError::ScalingMismatch {
                index,
                rows,
                cols,
                need,
                block: b.to_string(),
            });
        }
    }
    Ok(())
}

/// A certified pair of scalings for the normalised M.
struct Candidate {
    bound: f64,
    d: Scalings,
    g: Option<GScalings>,
    /// The part of `bound` due to the certificate's rounding allowance.
    allowance: f64,
}

/// The solution of one margin SDP.
struct Margin {
    z: Vec<f64>,
    t: f64,
    outcome: SdpOutcome,
}

struct Gevp<'a> {
    m: MatRef<'a, c64>,
    s: &'a BlockStructure,
    vars: &'a [Var],
    mixed: bool,
}

impl Gevp<'_> {
    /// Solves the margin SDP t*(β).
    fn margin(&self, beta: f64) -> Result<Margin, DscaleError> {
        let nv = self.vars.len();
        let it = nv;
        let n = self.m.ncols();
        let b2 = beta * beta;
        let mut sdp = SdpBuilder::new(nv + 1);
        // tr X_r = n.
        let norm: Vec<(usize, f64)> = self
            .vars
            .iter()
            .enumerate()
            .filter(|(_, v)| v.kind == VarKind::D)
            .map(|(k, v)| (k, (0..n).map(|i| v.b[(i, i)].re).sum::<f64>()))
            .filter(|&(_, c)| c != 0.0)
            .collect();
        sdp.add_equality(&norm, n as f64);
        sdp.add_nonnegative(&[(it, 1.0)], b2);
        // X ⪰ 0, block by block.
        for (bi, blk) in self.s.blocks().iter().enumerate() {
            let coeffs: Vec<(usize, MatRef<'_, c64>)> = self
                .vars
                .iter()
                .enumerate()
                .filter(|(_, v)| v.kind == VarKind::D && v.block == bi)
                .map(|(k, v)| (k, v.basis.as_ref()))
                .collect();
            match blk {
                Block::Full { .. } => sdp.add_nonnegative(&[(coeffs[0].0, 1.0)], 0.0),
                _ => sdp.add_lmi(None, &coeffs),
            }
        }
        // β² X_r − (Mᴴ X_l M + j(ĜM − MᴴĜᴴ)) + t I ⪰ 0.
        let coef: Vec<Mat<c64>> = self.vars.iter().map(|v| &v.b * b2 - &v.a).collect();
        let eye = Mat::<c64>::identity(n, n);
        let mut lmi: Vec<(usize, MatRef<'_, c64>)> =
            coef.iter().enumerate().map(|(k, c)| (k, c.as_ref())).collect();
        lmi.push((it, eye.as_ref()));
        sdp.add_lmi(None, &lmi);
        let mut q = vec![0.0; nv + 1];
        q[it] = 1.0;
        let sol = sdp.solve(&q)?;
        let t = sol.z.get(it).copied().unwrap_or(f64::NAN);
        Ok(Margin { z: sol.z, t, outcome: sol.outcome })
    }

    /// The best bound certified by a feasible margin solution: with X as returned and with
    /// X + (|t|/2)·I (which satisfies the LMI strictly even when X is singular).
    fn certify(&self, z: &[f64], t: f64) -> Result<Option<Candidate>, DscaleError> {
        let (x, g) = upper_mixed::unpack(self.s, self.vars, z);
        let gs = self.mixed.then(|| GScalings::from_parts(self.s, g));
        let shift = 0.5 * t.abs();
        let shifted: Vec<Mat<c64>> = x
            .iter()
            .map(|b| {
                let k = b.nrows();
                let tr = (0..k).map(|i| b[(i, i)].re).sum::<f64>() / k as f64;
                let reg = shift.max(tol::LMI_D_REGULARIZATION * tr.abs());
                b + Mat::<c64>::identity(k, k) * reg
            })
            .collect();
        let mut best: Option<Candidate> = None;
        for xs in [&x, &shifted] {
            if xs.iter().any(|b| (0..b.nrows()).any(|i| !b[(i, i)].re.is_finite())) {
                continue;
            }
            let d = Scalings::from_squares(self.s, xs)?;
            let (bound, allowance) = scalings::certify_with_allowance(self.m, &d, gs.as_ref())?;
            if bound.is_finite() && best.as_ref().is_none_or(|b| bound < b.bound) {
                best = Some(Candidate { bound, d, g: gs.clone(), allowance });
            }
        }
        Ok(best)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::certificate::random_cmat as cmat;

    #[test]
    fn lmi_matches_fast_bound_on_full_blocks() {
        let s = BlockStructure::new(vec![
            Block::Full { rows: 2, cols: 2 },
            Block::Full { rows: 1, cols: 1 },
            Block::Full { rows: 1, cols: 2 },
        ])
        .unwrap();
        let m = cmat(11, 5, 4);
        let lmi = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        assert_eq!(lmi.status, SolverStatus::Converged);
        assert!(lmi.bound <= fast.bound * (1.0 + 1e-7));
        assert!(fast.bound <= lmi.bound * (1.0 + 1e-3));
        assert!(lmi.lower_bracket >= lmi.bound * (1.0 - 1e-6), "{:?}", lmi);
    }

    #[test]
    fn repeated_scalar_lmi_reaches_the_spectral_radius() {
        let s = BlockStructure::new(vec![Block::RepeatedComplex { size: 3 }]).unwrap();
        let m = cmat(12, 3, 3);
        let rho = hermitian::spectral_radius(m.as_ref()).unwrap();
        let lmi = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
        assert!((lmi.bound - rho).abs() <= 1e-5 * rho, "{} vs {rho}", lmi.bound);
    }

    #[test]
    fn g_scaling_gives_zero_for_an_imaginary_real_block() {
        // det(1 − δ·j) ≠ 0 for every real δ: real μ of [[j]] is 0, complex μ is 1.
        let s = BlockStructure::new(vec![Block::RepeatedReal { size: 1 }]).unwrap();
        let m = Mat::from_fn(1, 1, |_, _| c64::new(0.0, 1.0));
        let ub = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
        assert_eq!(ub.method, UpperMethod::LmiDG);
        assert!(ub.bound < 1e-3, "{ub:?}");
        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        assert!((fast.bound - 1.0).abs() < 1e-12);
    }
}
