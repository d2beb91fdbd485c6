//! State coordinates chosen for finite-precision robustness.
//!
//! A controller designed in floating point is implemented with rounded coefficients and
//! rounded arithmetic; how much that perturbs its poles and its frequency response depends
//! on the state basis, not on the transfer function. Two standard choices:
//!
//! * [`Realization::Balanced`] — square-root balancing (Laub et al. 1987; see
//!   [`balanced_square_root`](self) module): both Gramians equal `diag(σ)`, which minimizes
//!   the coefficient sensitivity in the sense of Mullis & Roberts (1976). Needs a stable,
//!   minimal controller; an unstable or marginally stable one (integral action, a pole on the
//!   boundary) has no Gramians, and [`realize`] then falls back to the modal form and says so
//!   in [`Realized::fallback`].
//! * [`Realization::Modal`] — real block-diagonal (modal) form by ordered real Schur and
//!   Sylvester decoupling (Bavely & Stewart 1979; see [`modal_bavely_stewart`](self) module),
//!   with complex pairs as `[σ ω; −ω σ]` blocks: each pole lives in its own 1×1 or 2×2 block,
//!   so rounding one coefficient moves one pole only. Works for any controller, stable or
//!   not. The code generators exploit the block structure (each state row only touches its
//!   own block).
//! * [`Realization::AsIs`] — keep the given coordinates.
//!
//! The transformation's 2-norm condition number is reported in [`Realized::condition`]: it
//! bounds how much the change of basis itself can amplify rounding (a large value means the
//! new realization is computed from the old one with a loss of about `log₁₀(cond)` digits).

mod balanced_square_root;
mod modal_bavely_stewart;

use faer::{Mat, MatRef};
use statespace::Ss;
use statespace::analysis::stability_margin;

use crate::error::{Result, check_finite, check_shape};

/// Which realization [`realize`] computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Realization {
    /// Keep the given state coordinates (`T = I`).
    AsIs,
    /// Square-root balanced realization (stable, minimal controllers; otherwise modal).
    Balanced,
    /// Real modal / block-diagonal form with `[σ ω; −ω σ]` blocks.
    #[default]
    Modal,
}

impl std::fmt::Display for Realization {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Realization::AsIs => "as given",
            Realization::Balanced => "balanced",
            Realization::Modal => "modal (block-diagonal)",
        })
    }
}

/// A controller in new state coordinates `x_old = T x_new`, with diagnostics.
#[derive(Debug, Clone)]
pub struct Realized {
    /// The controller `(T⁻¹AT, T⁻¹B, CT, D)`, same time domain and signal names.
    pub system: Ss,
    /// The realization asked for.
    pub requested: Realization,
    /// The realization computed (differs from `requested` after a fallback).
    pub used: Realization,
    /// Why the requested realization was not used (e.g. "3 poles are not stable …").
    pub fallback: Option<String>,
    /// The transformation `T` (old state = `T` · new state).
    pub t: Mat<f64>,
    /// Its inverse `T⁻¹`.
    pub t_inv: Mat<f64>,
    /// 2-norm condition number `σ_max(T)/σ_min(T)` (1 for `AsIs` and orthogonal `T`).
    pub condition: f64,
    /// `‖T⁻¹T − I‖_F`: accuracy of the separately accumulated inverse.
    pub inverse_residual: f64,
    /// Diagonal blocks of the new `A` as `(first row, size)`: the modal clusters, or one
    /// block of size `n` for balanced / as-is realizations.
    pub blocks: Vec<(usize, usize)>,
    /// Hankel singular values (balanced realization only; empty otherwise).
    pub hsv: Vec<f64>,
    /// Relative residuals of the Gramian equations (balanced) or the largest relative
    /// Sylvester residual of the decoupling (modal, in slot 0); zeros for `AsIs`.
    pub residuals: [f64; 2],
}

impl Realized {
    /// Maps a gain that acts on the old state (`n×k`, e.g. an anti-windup gain `L` designed
    /// for the original coordinates) to the new ones: `T⁻¹L`.
    ///
    /// # Errors
    /// [`ExportError::DimensionMismatch`](crate::ExportError::DimensionMismatch) unless `l`
    /// has `n` rows; [`ExportError::NonFinite`](crate::ExportError::NonFinite) for NaN/∞.
    pub fn transform_gain(&self, l: MatRef<'_, f64>) -> Result<Mat<f64>> {
        let n = self.t.nrows();
        check_shape("L", l, n, l.ncols())?;
        check_finite("L", l)?;
        Ok(&self.t_inv * l)
    }
}

fn cond2(t: &Mat<f64>) -> f64 {
    if t.nrows() == 0 {
        return 1.0;
    }
    match t.singular_values() {
        Ok(sv) => {
            let max = sv.iter().copied().fold(0.0, f64::max);
            let min = sv.iter().copied().fold(f64::INFINITY, f64::min);
            if min > 0.0 { max / min } else { f64::INFINITY }
        }
        Err(_) => f64::INFINITY,
    }
}

fn apply(
    sys: &Ss,
    requested: Realization,
    used: Realization,
    fallback: Option<String>,
    (t, t_inv): (Mat<f64>, Mat<f64>),
    a_new: Option<Mat<f64>>,
    blocks: Vec<(usize, usize)>,
    hsv: Vec<f64>,
    residuals: [f64; 2],
) -> Result<Realized> {
    let n = sys.nstates();
    let a = a_new.unwrap_or_else(|| &t_inv * sys.a() * &t);
    let b = &t_inv * sys.b();
    let c = sys.c() * &t;
    let system = sys.rebuild(a, b, c, sys.d().to_owned())?;
    let inverse_residual = (&t_inv * &t - Mat::<f64>::identity(n, n)).norm_l2();
    Ok(Realized {
        system,
        requested,
        used,
        fallback,
        condition: cond2(&t),
        inverse_residual,
        t,
        t_inv,
        blocks,
        hsv,
        residuals,
    })
}

fn modal(sys: &Ss, requested: Realization, fallback: Option<String>) -> Result<Realized> {
    let f = modal_bavely_stewart::modal_form(sys.a())?;
    apply(
        sys,
        requested,
        Realization::Modal,
        fallback,
        (f.t, f.t_inv),
        Some(f.a),
        f.blocks,
        Vec::new(),
        [f.sylvester_residual, 0.0],
    )
}

/// Transforms the controller to the requested state coordinates.
///
/// # Arguments
/// * `sys` — the controller (continuous or discrete; balancing uses the Gramians of its
///   own time domain).
/// * `kind` — [`Realization::Balanced`], [`Realization::Modal`] or [`Realization::AsIs`].
///
/// # Errors
/// * [`ExportError::NotMinimal`](crate::ExportError::NotMinimal) — balanced realization of a
///   stable controller with a negligible Hankel singular value (remove those states first).
/// * [`ExportError::Linalg`](crate::ExportError::Linalg) /
///   [`ExportError::Riccati`](crate::ExportError::Riccati) if a Schur form, Sylvester or
///   Lyapunov solve fails.
///
/// # Method
/// See the module documentation. An unstable (or marginally stable, by the margin of
/// `statespace::analysis::stability_margin`) controller asked for `Balanced` gets the modal
/// form, with the reason in [`Realized::fallback`].
///
/// # Numerical aspects
/// [`Realized::condition`] is `cond₂(T)`; the transfer function is preserved up to about
/// `cond₂(T)·ε` relative.
///
/// # Example
/// ```
/// use faer::mat;
/// use export::{realize, Realization};
/// let k = statespace::Ss::new(mat![[0.0, 1.0], [-4.0, -0.4]], mat![[0.0], [1.0]], mat![[1.0, 0.0]], mat![[0.0]]).unwrap();
/// let r = realize(&k, Realization::Modal).unwrap();
/// let a = r.system.a();
/// assert!((a[(0, 0)] - a[(1, 1)]).abs() < 1e-12 && (a[(0, 1)] + a[(1, 0)]).abs() < 1e-12);
/// ```
#[doc(alias = "balreal")]
#[doc(alias = "modreal")]
#[doc(alias = "bdschur")]
pub fn realize(sys: &Ss, kind: Realization) -> Result<Realized> {
    let n = sys.nstates();
    match kind {
        Realization::AsIs => apply(
            sys,
            kind,
            kind,
            None,
            (Mat::identity(n, n), Mat::identity(n, n)),
            Some(sys.a().to_owned()),
            if n > 0 { vec![(0, n)] } else { Vec::new() },
            Vec::new(),
            [0.0; 2],
        ),
        Realization::Modal => modal(sys, kind, None),
        Realization::Balanced => {
            let margin = stability_margin(sys)?;
            if !margin.stable {
                let bad = margin
                    .poles
                    .iter()
                    .filter(|z| {
                        if sys.time().is_discrete() {
                            z.norm() >= 1.0 - margin.tol
                        } else {
                            z.re >= -margin.tol
                        }
                    })
                    .count();
                let why = format!(
                    "{bad} pole(s) of the {} controller are not stable (critical pole {}), so its Gramians do not exist: modal form used instead of balanced",
                    sys.time(),
                    margin.critical_pole.map_or_else(String::new, |z| format!("{z}"))
                );
                return modal(sys, kind, Some(why));
            }
            let f = balanced_square_root::balance(sys)?;
            apply(
                sys,
                kind,
                kind,
                None,
                (f.t, f.t_inv),
                None,
                if n > 0 { vec![(0, n)] } else { Vec::new() },
                f.hsv,
                f.gramian_residuals,
            )
        }
    }
}
