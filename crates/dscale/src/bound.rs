//! The result type shared by every upper bound of the crate.

use crate::scalings::{GScalings, Scalings};

/// Which algorithm produced an [`UpperBound`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UpperMethod {
    /// Osborne balancing followed by quasi-Newton descent on σ̄(D M D⁻¹)
    /// ([`crate::upper_bound_fast`]). Real blocks are treated as complex (G = 0).
    FastDescent,
    /// The exact D-scaling LMI of a complex structure, solved as SDPs
    /// ([`crate::upper_bound_lmi`] without real blocks).
    LmiD,
    /// The mixed real/complex D, G LMI of Fan, Tits & Doyle ([`crate::upper_bound_lmi`] with
    /// real blocks).
    LmiDG,
    /// D built from the fixed point of the power iteration of a lower bound (Packard & Doyle
    /// 1993: at the fixed point β is a singular value of D M D⁻¹), certified by a Cholesky
    /// test of `bound²·I − (DMD⁻¹)ᴴ(DMD⁻¹) ⪰ 0` rather than an SVD (crate `mu`'s sweeps).
    PowerScaling,
}

/// Why an SDP of the LMI bound stopped without a usable answer (clarabel's status, mirrored so
/// that users of `dscale` need not depend on clarabel).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SdpFailure {
    /// Clarabel reported the (always feasible) margin problem primal infeasible.
    PrimalInfeasible,
    /// Clarabel reported the margin problem unbounded.
    DualInfeasible,
    /// Clarabel hit its iteration or time limit.
    IterationLimit,
    /// Clarabel stopped on a numerical error or lack of progress.
    NumericalError,
}

/// How the iteration behind an [`UpperBound`] ended. The bound itself is always certified by
/// the returned scalings, whatever the status.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverStatus {
    /// The stopping test was met: the bound is optimal (for its method) to the tolerance.
    Converged,
    /// The iteration limit was reached first; the bound is valid but may not be optimal.
    MaxIterations,
    /// An SDP was solved to reduced accuracy only (clarabel `AlmostSolved`) and the bracketing
    /// stopped there; the bound is valid, its optimality less certain.
    ReducedAccuracy,
    /// An SDP failed; the bound is the best certified one found before.
    SdpFailed(SdpFailure),
}

/// An upper bound on μ_Δ(M) together with the scalings that prove it.
///
/// `bound` is recomputed from `d` (and `g`) by [`crate::certify`], so it is a guaranteed upper
/// bound up to the rounding of one eigenvalue computation, whatever `status` says
/// ([`UpperMethod::PowerScaling`]: `bound` is a level at which a Cholesky factorisation
/// proves σ̄(D M D⁻¹) ≤ bound, within a relative `1e-10`–`1e-4` of σ̄ itself).
#[derive(Debug, Clone, PartialEq)]
pub struct UpperBound {
    /// The bound β ≥ μ_Δ(M).
    pub bound: f64,
    /// The D scalings (Hermitian positive definite blocks, last block normalised to unit mean
    /// eigenvalue).
    pub d: Scalings,
    /// The G scalings of the mixed bound (`None` for methods without G).
    pub g: Option<GScalings>,
    /// The method used.
    pub method: UpperMethod,
    /// How the iteration ended.
    pub status: SolverStatus,
    /// Outer iterations: quasi-Newton steps for [`UpperMethod::FastDescent`], SDP solves for
    /// the LMI methods.
    pub iterations: usize,
    /// A lower end for the optimum of the method's own problem: for the LMI methods the largest
    /// β shown infeasible (the LMI optimum lies in `[lower_bracket, bound]`); for the fast
    /// method ρ(M) on complex structures (every D bound is ≥ ρ(M)) and 0 otherwise.
    /// This is *not* a lower bound on μ for mixed structures.
    pub lower_bracket: f64,
}
