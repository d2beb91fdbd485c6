//! The result of a reduction and the driver shared by every method: split off the
//! antistable part, compute the Hankel singular values of the stable part, choose the
//! order, reduce, and put the antistable part back.

use faer::Mat;
use statespace::Ss;

use crate::error::ReduceError;
use crate::hsv::{HankelSingularValues, hsvd};
use crate::order::{BoundKind, Order, OrderChoice, select_order};
use crate::split::split_abc;

/// Projection variant of balanced truncation and singular perturbation approximation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Projection {
    /// Square-root method: the projection onto balanced coordinates,
    /// `T_l = Σ₁^{-1/2}U₁ᵀRᵀ`, `T_r = SV₁Σ₁^{-1/2}` (Tombs & Postlethwaite 1987; Laub et
    /// al. 1987). The reduced model is balanced.
    #[default]
    SquareRoot,
    /// Balancing-free square-root method: orthonormal bases `X = orth(SV₁)`,
    /// `Y = orth(RU₁)` and `T_l = (YᵀX)⁻¹Yᵀ`, `T_r = X` (Varga 1991). Same transfer function
    /// without dividing by `√σᵢ`, so better conditioned when `σ₁/σ_r` is large; the reduced
    /// model is not balanced.
    BalancingFree,
}

/// Which reduction produced a [`Reduced`] model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// Balanced truncation with the given projection.
    BalancedTruncation(Projection),
    /// Singular perturbation approximation (matching the DC gain) with the given projection.
    SingularPerturbation(Projection),
    /// Glover's optimal Hankel-norm approximation (with the optimal `D₀`).
    HankelNorm,
}

/// Diagnostics of the stable/antistable splitting of an unstable model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SplitInfo {
    /// Relative residual of the decoupling Sylvester equation.
    pub sylvester_residual: f64,
    /// Separation estimate of the stable and antistable spectra.
    pub sep: f64,
    /// `‖X‖_F` of the decoupling transformation.
    pub coupling_norm: f64,
}

/// A reduced-order model with the facts about it.
#[derive(Debug, Clone)]
pub struct Reduced {
    /// The reduced model: the reduced stable part plus, unchanged, the antistable part
    /// (states ordered stable first). Signal names and time domain are the original's.
    pub system: Ss,
    /// Hankel singular values of the stable part of the original model, descending.
    pub hsv: Vec<f64>,
    /// A priori bound on `‖G − G_r‖_∞` (distinct values counted once): `2Σ_{i>r}σᵢ` for
    /// balanced truncation and singular perturbation, `Σ_{i>r}σᵢ` for the Hankel-norm
    /// approximation. The antistable part is kept exactly and adds nothing.
    pub error_bound: f64,
    /// The Hankel-norm error `‖G − G_r‖_H = σ_{r+1}` of the Hankel-norm approximation
    /// (`None` for the balancing methods, whose Hankel error is only bounded).
    pub hankel_error: Option<f64>,
    /// The H∞ error `‖G_s − G_{r,s}‖_∞` of the stable part, when the method measured it (the
    /// Hankel-norm approximation does, to choose its `D` term); `None` otherwise.
    pub measured_error: Option<f64>,
    /// Total order of [`system`](Self::system).
    pub order: usize,
    /// Order of the reduced stable part.
    pub stable_order: usize,
    /// Order of the antistable part, kept unreduced (0 for a stable model).
    pub antistable_order: usize,
    /// Number of nonzero Hankel singular values of the stable part.
    pub minimal_order: usize,
    /// How the stable order was chosen (requested value, moves, bound).
    pub order_choice: OrderChoice,
    /// The method used.
    pub method: Algorithm,
    /// Splitting diagnostics when the model had an antistable part (`None` otherwise).
    pub split: Option<SplitInfo>,
    /// Relative residuals of the two Gramian equations (controllability, observability).
    pub gramian_residuals: [f64; 2],
    /// Reciprocal condition number of the worst matrix inverted by the method
    /// (balancing-free `YᵀX`, SPA's `A₂₂`, Glover's `Σ₁² − σ²I`); 1 when none was.
    pub rcond: f64,
}

/// What a method returns for the stable part.
pub(crate) struct StableReduction {
    pub(crate) system: Ss,
    pub(crate) hankel_error: Option<f64>,
    pub(crate) measured_error: Option<f64>,
    pub(crate) rcond: f64,
}

/// Runs `reduce_stable` on the stable part of `sys` at the order chosen by `order`.
pub(crate) fn reduce_with(
    sys: &Ss,
    order: Order,
    zero_tol: f64,
    kind: BoundKind,
    method: Algorithm,
    reduce_stable: impl FnOnce(
        &Ss,
        &HankelSingularValues,
        usize,
    ) -> Result<StableReduction, ReduceError>,
) -> Result<Reduced, ReduceError> {
    let n = sys.nstates();
    let parts = split_abc(sys.a(), sys.b(), sys.c(), sys.time())?;
    let nu = parts.au.nrows();
    let (stable, antistable, split) = if nu == 0 {
        (sys.clone(), None, None)
    } else {
        let stable = sys.rebuild(parts.as_, parts.bs, parts.cs, sys.d().to_owned())?;
        let anti =
            sys.rebuild(parts.au, parts.bu, parts.cu, Mat::zeros(sys.noutputs(), sys.ninputs()))?;
        let info = SplitInfo {
            sylvester_residual: parts.residual,
            sep: parts.sep,
            coupling_norm: parts.coupling_norm,
        };
        (stable, Some(anti), Some(info))
    };
    let below = |o: usize| ReduceError::OrderBelowAntistable { order: o, antistable: nu, n };
    let stable_request = match order {
        Order::Fixed(r) => Order::Fixed(r.checked_sub(nu).ok_or_else(|| below(r))?),
        Order::Tolerance(t) => Order::Tolerance(t),
        Order::LargestGap { max_order } => match max_order.checked_sub(nu) {
            None => return Err(below(max_order)),
            Some(0) if max_order > 0 => Order::Fixed(0),
            Some(m) => Order::LargestGap { max_order: m },
        },
    };
    let h = hsvd(&stable, zero_tol)?;
    let mut choice = select_order(&h.values, h.minimal_order, stable_request, kind)?;
    choice.requested = order;
    let r = choice.order;
    let red = reduce_stable(&stable, &h, r)?;
    let stable_order = red.system.nstates();
    let system = match &antistable {
        None => red.system,
        Some(anti) => {
            let sum = statespace::interconnect::parallel(&red.system, anti)?;
            let (a, b, c, d) = sum.into_matrices();
            sys.rebuild(a, b, c, d)?
        }
    };
    Ok(Reduced {
        order: system.nstates(),
        system,
        hsv: h.values.clone(),
        error_bound: choice.bound,
        hankel_error: red.hankel_error,
        measured_error: red.measured_error,
        stable_order,
        antistable_order: nu,
        minimal_order: h.minimal_order,
        order_choice: choice,
        method,
        split,
        gramian_residuals: h.gramian_residuals,
        rcond: red.rcond,
    })
}
