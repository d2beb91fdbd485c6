//! `mussv` for a constant matrix: both bounds of
//! $$\beta_{\text{lower}} \le \mu_\Delta(M) \le \beta_{\text{upper}},$$
//! the worst-case Δ of the lower bound and the scalings (D, G) of the upper bound.
//!
//! # Method
//! **Complex structures, fast bound** (the default): gap first. One start of the power
//! iteration gives a certified lower bound β and vectors from which
//! [`crate::upper_power_scaling`] builds the D that makes β a singular value of D M D⁻¹; when
//! a Cholesky test certifies σ̄(DMD⁻¹) ≤ β(1 + gap_target), both bounds are final (the usual
//! case, ~50 µs for 12×12). Otherwise the descent of [`dscale::upper_bound_fast`] runs, stopped
//! as soon as it reaches β(1 + gap_target), and if a gap remains the random restarts of the
//! lower bound follow with the upper bound as target.
//!
//! **Otherwise**: the upper bound comes from `dscale`: by default the fast bound (Osborne balancing and
//! quasi-Newton descent on σ̄(D M D⁻¹), [`dscale::upper_bound_fast`]), optionally polished by
//! the exact D or D, G LMI ([`dscale::upper_bound_lmi`], Fan, Tits & Doyle 1991). The lower
//! bound is the power iteration of [`crate::lower_power_iteration`], run with the upper bound
//! as target so that restarts stop once the gap is closed. This is the combination of MATLAB's
//! `mussv` (Balas, Doyle, Glover, Packard & Smith, μ-Analysis and Synthesis Toolbox, 1993).

use crate::error::MuError;
use crate::lower_power_iteration::{LowerBound, LowerOptions, lower_bound_power};
use crate::tol;
use crate::upper_power_scaling::power_scaling_bound;
use dscale::{
    BlockStructure, FastOptions, GScalings, LmiOptions, Scalings, UpperBound, upper_bound_fast,
    upper_bound_lmi,
};
use faer::{Mat, MatRef, c64};

/// Which upper bound [`mussv`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpperChoice {
    /// The fast complex D bound (real blocks treated as complex): fastest, exact for ≤ 3 full
    /// blocks (MATLAB `mussv` option `'f'`-like).
    #[default]
    Fast,
    /// The LMI bound (D, or D and G for mixed structures) warm-started from the fast one:
    /// the optimal scaling bound, less conservative for real blocks.
    Lmi,
}

/// Options of [`mussv`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MussvOptions {
    /// Which upper bound.
    pub upper: UpperChoice,
    /// Options of the fast upper bound (also the warm start of the LMI bound).
    pub fast: FastOptions,
    /// Options of the LMI bound (used with [`UpperChoice::Lmi`]).
    pub lmi: LmiOptions,
    /// Options of the power-iteration lower bound (seed, restarts, warm start).
    pub lower: LowerOptions,
    /// Relative gap `(upper − lower)/upper` at which both bounds are good enough and the
    /// computation stops (`0.0` → `tol::MUSSV_GAP_TARGET`); used by [`UpperChoice::Fast`].
    pub gap_target: f64,
}

/// Bounds on μ_Δ(M) for one matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct MuBounds {
    /// Lower bound, certified by `delta_worst`.
    pub lower: f64,
    /// Upper bound, certified by `d` (and `g`).
    pub upper: f64,
    /// The structured Δ of the lower bound: σ̄(Δ) = 1/lower and det(I − MΔ) ≈ 0.
    pub delta_worst: Mat<c64>,
    /// D scalings of the upper bound.
    pub d: Scalings,
    /// G scalings of the upper bound (`None` unless the LMI D, G bound was used).
    pub g: Option<GScalings>,
    /// Relative gap `(upper − lower)/upper` (0 when upper = 0).
    pub gap: f64,
    /// σ_min(I − M·delta_worst), the check of the lower bound.
    pub singularity_residual: f64,
    /// Everything the lower bound reported.
    pub lower_detail: LowerBound,
    /// Everything the upper bound reported.
    pub upper_detail: UpperBound,
}

/// Structured singular value bounds of a constant complex matrix (MATLAB `mussv`).
///
/// $$\text{lower} \le \mu_\Delta(M) \le \text{upper}$$
///
/// # Arguments
/// * `m` — the (Σ cᵢ)×(Σ rᵢ) complex matrix.
/// * `s` — the block structure (MATLAB `blk`, see [`BlockStructure::from_matlab`]).
/// * `opts` — upper-bound method and the options of both bounds.
///
/// # Errors
/// [`MuError::Dscale`] when M does not fit `s` (`StructureMismatch`), for NaN/∞ in M, or when
/// the upper bound fails; [`MuError::NonFinite`], [`MuError::WarmStartMismatch`],
/// [`MuError::Decomposition`] from the lower bound.
///
/// # Method
/// `dscale` upper bound, then the power-iteration lower bound with the upper bound as target;
/// see the module documentation.
///
/// # Numerical aspects
/// `lower` is recomputed from its Δ and `upper` from its scalings, so both are certified up to
/// rounding whatever the iteration statuses say; `gap` measures how far from μ either may be.
///
/// # Example
/// ```
/// use dscale::BlockStructure;
/// use faer::{Mat, c64};
/// use mu::{MussvOptions, mussv};
/// let s = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
/// let m = Mat::from_fn(2, 2, |i, j| c64::new([[1.0, 4.0], [0.25, 1.0]][i][j], 0.0));
/// let b = mussv(m.as_ref(), &s, &MussvOptions::default()).unwrap();
/// assert!((b.upper - 2.0).abs() < 1e-6 && (b.lower - 2.0).abs() < 1e-6);
/// ```
pub fn mussv(
    m: MatRef<'_, c64>,
    s: &BlockStructure,
    opts: &MussvOptions,
) -> Result<MuBounds, MuError> {
    s.check_matrix(m.nrows(), m.ncols())?;
    crate::lower_power_iteration::check_finite("M", m)?;
    if opts.upper == UpperChoice::Fast && !s.has_real() {
        return mussv_gap_first(m, s, opts);
    }
    let upper = match opts.upper {
        UpperChoice::Fast => upper_bound_fast(m, s, &opts.fast)?,
        UpperChoice::Lmi => {
            let lmi = LmiOptions {
                warm_start: opts.lmi.warm_start.clone().or_else(|| opts.fast.warm_start.clone()),
                ..opts.lmi.clone()
            };
            upper_bound_lmi(m, s, &lmi)?
        }
    };
    let lower_opts = LowerOptions {
        target: Some(opts.lower.target.map_or(upper.bound, |t| t.min(upper.bound))),
        ..opts.lower.clone()
    };
    let lower = lower_bound_power(m, s, &lower_opts)?;
    Ok(combine(lower, upper))
}

/// The complex fast path: the first power-iteration start, the D of its fixed point
/// ([`crate::upper_power_scaling`]); the descent and the restarts only when that leaves a gap
/// above the target.
fn mussv_gap_first(
    m: MatRef<'_, c64>,
    s: &BlockStructure,
    opts: &MussvOptions,
) -> Result<MuBounds, MuError> {
    let gap = if opts.gap_target > 0.0 { opts.gap_target } else { tol::MUSSV_GAP_TARGET };
    let first_opts = LowerOptions { restarts: 0, target: None, ..opts.lower.clone() };
    let first = lower_bound_power(m, s, &first_opts)?;
    if let Some(upper) = power_scaling_bound(m, s, &first, gap)? {
        return Ok(combine(first, upper));
    }
    let fast = FastOptions { target: Some(first.bound * (1.0 + gap)), ..opts.fast.clone() };
    let mut upper = upper_bound_fast(m, s, &fast)?;
    if upper.bound <= first.bound * (1.0 + gap) {
        return Ok(combine(first, upper));
    }
    // A gap remains: the restarts (the first start resumes from its own fixed point).
    let restart_opts = LowerOptions {
        warm_start: Some(first.vectors.clone()),
        target: Some(upper.bound),
        ..opts.lower.clone()
    };
    let again = lower_bound_power(m, s, &restart_opts)?;
    let lower = if again.bound > first.bound { again } else { first };
    if let Some(better) = power_scaling_bound(m, s, &lower, gap)?
        && better.bound < upper.bound
    {
        upper = better;
    }
    Ok(combine(lower, upper))
}

/// Assembles [`MuBounds`] from the two bounds.
pub(crate) fn combine(lower: LowerBound, upper: UpperBound) -> MuBounds {
    let gap = if upper.bound > 0.0 { (upper.bound - lower.bound) / upper.bound } else { 0.0 };
    MuBounds {
        lower: lower.bound,
        upper: upper.bound,
        delta_worst: lower.delta.clone(),
        d: upper.d.clone(),
        g: upper.g.clone(),
        gap,
        singularity_residual: lower.singularity_residual,
        lower_detail: lower,
        upper_detail: upper,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dscale::Block;

    #[test]
    fn gap_is_closed_for_two_full_blocks() {
        let s = BlockStructure::new(vec![
            Block::Full { rows: 2, cols: 2 },
            Block::Full { rows: 1, cols: 3 },
        ])
        .unwrap();
        let m = Mat::from_fn(5, 3, |i, j| {
            c64::new((i as f64 + 1.0).sin() * (j as f64 + 2.0), (i * j) as f64 * 0.3 - 0.5)
        });
        let b = mussv(m.as_ref(), &s, &MussvOptions::default()).unwrap();
        assert!(b.lower <= b.upper * (1.0 + 1e-9));
        assert!(b.gap < 1e-5, "gap {}", b.gap);
        assert!(b.singularity_residual < 1e-9);
    }

    #[test]
    fn wrong_size_is_an_error() {
        let s = BlockStructure::from_matlab(&[[2, 0]]).unwrap();
        let m = Mat::<c64>::zeros(3, 3);
        assert!(matches!(
            mussv(m.as_ref(), &s, &MussvOptions::default()),
            Err(MuError::Dscale(dscale::DscaleError::StructureMismatch { rows: 3, .. }))
        ));
    }
}
