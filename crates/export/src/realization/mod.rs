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
//!   so rounding one coefficient moves one pole only; each block is then scaled so that its
//!   input and output coefficients have equal norms. Works for any controller, stable or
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
    let mut f = modal_bavely_stewart::modal_form(sys.a())?;
    // Scale each block by a scalar d so that its rows of T⁻¹B and its columns of CT have
    // equal Frobenius norms (a scalar similarity keeps the block, and its [σ ω; −ω σ] form,
    // unchanged): no mode then carries a tiny input coefficient and a huge output one.
    let (bn, cn) = (&f.t_inv * sys.b(), sys.c() * &f.t);
    for &(st, sz) in &f.blocks {
        let nb = bn.as_ref().subrows(st, sz).norm_l2();
        let nc = cn.as_ref().subcols(st, sz).norm_l2();
        if nb > 0.0 && nc > 0.0 && (nb / nc).is_finite() {
            let d = (nb / nc).sqrt();
            for k in st..st + sz {
                for i in 0..f.t.nrows() {
                    f.t[(i, k)] *= d;
                    f.t_inv[(k, i)] /= d;
                }
            }
        }
    }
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
                    .filter(|z| !statespace::analysis::is_pole_stable(sys.time(), **z))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ExportError;
    use faer::{c64, mat};
    use proptest::prelude::*;
    use statespace::freq::freqresp;
    use statespace::time::{Discretization, c2d};
    use testkit::strategies::{random_mat, rng, seed, with_spectrum};

    /// max over the grid of ‖G₁ − G₂‖_max / max(1, ‖G₁‖_max).
    fn freq_distance(g1: &Ss, g2: &Ss) -> f64 {
        let w = statespace::freq::logspace(-2.0, 2.0, 25);
        let (r1, r2) = (freqresp(g1, &w).unwrap(), freqresp(g2, &w).unwrap());
        let mut worst: f64 = 0.0;
        for (a, b) in r1.values.iter().zip(&r2.values) {
            let mut scale: f64 = 1.0;
            let mut diff: f64 = 0.0;
            for j in 0..a.ncols() {
                for i in 0..a.nrows() {
                    scale = scale.max(a[(i, j)].norm());
                    let d: c64 = a[(i, j)] - b[(i, j)];
                    diff = diff.max(d.norm());
                }
            }
            worst = worst.max(diff / scale);
        }
        worst
    }

    fn system(s: u64, n_real: usize, n_pairs: usize, m: usize, p: usize) -> Ss {
        let mut r = rng(s);
        use rand::Rng;
        let real: Vec<f64> = (0..n_real).map(|_| -r.random_range(0.1..5.0)).collect();
        let pairs: Vec<(f64, f64)> =
            (0..n_pairs).map(|_| (-r.random_range(0.1..3.0), r.random_range(0.2..6.0))).collect();
        let a = with_spectrum(&mut r, &real, &pairs);
        let n = a.nrows();
        Ss::new(a, random_mat(&mut r, n, m), random_mat(&mut r, p, n), random_mat(&mut r, p, m))
            .unwrap()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        #[test]
        fn modal_and_balanced_keep_the_frequency_response(s in seed(), nr in 0usize..4, np in 0usize..3, m in 1usize..3, p in 1usize..3) {
            prop_assume!(nr + np > 0);
            let g = system(s, nr, np, m, p);
            for kind in [Realization::Modal, Realization::Balanced, Realization::AsIs] {
                let r = realize(&g, kind).unwrap();
                prop_assert_eq!(r.used, kind);
                prop_assert!(r.condition >= 1.0 - 1e-12 && r.condition.is_finite());
                prop_assert!(r.inverse_residual < 1e-8 * r.condition.max(1.0));
                let dist = freq_distance(&g, &r.system);
                prop_assert!(dist < 1e-10 * r.condition.max(1.0), "{:?}: {}", kind, dist);
            }
            // Balanced: both Gramians equal diag(σ).
            let r = realize(&g, Realization::Balanced).unwrap();
            let wc = riccati::gram_c(r.system.a(), r.system.b()).unwrap().x;
            let wo = riccati::gram_o(r.system.a(), r.system.c()).unwrap().x;
            let sigma = Mat::from_fn(g.nstates(), g.nstates(), |i, j| if i == j { r.hsv[i] } else { 0.0 });
            prop_assert!((&wc - &sigma).norm_l2() <= 1e-8 * r.hsv[0].max(1.0));
            prop_assert!((&wo - &sigma).norm_l2() <= 1e-8 * r.hsv[0].max(1.0));
            // Modal: blocks of size ≤ 2 for a generic spectrum, in [σ ω; −ω σ] form.
            let r = realize(&g, Realization::Modal).unwrap();
            let a = r.system.a();
            for &(st, sz) in &r.blocks {
                if sz == 2 {
                    prop_assert_eq!(a[(st, st)], a[(st + 1, st + 1)]);
                    prop_assert_eq!(a[(st, st + 1)], -a[(st + 1, st)]);
                }
            }
        }

        #[test]
        fn discrete_realizations_keep_the_frequency_response(s in seed(), nr in 1usize..4, np in 0usize..2) {
            let g = c2d(&system(s, nr, np, 1, 1), 0.05, Discretization::Zoh).unwrap();
            for kind in [Realization::Modal, Realization::Balanced] {
                let r = realize(&g, kind).unwrap();
                prop_assert_eq!(r.used, kind);
                prop_assert!(freq_distance(&g, &r.system) < 1e-10 * r.condition.max(1.0));
            }
        }
    }

    #[test]
    fn unstable_controller_falls_back_to_modal() {
        // An integrator plus a lag: no Gramians.
        let k = Ss::new(
            mat![[0.0, 0.0], [1.0, -2.0]],
            mat![[1.0], [0.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        let r = realize(&k, Realization::Balanced).unwrap();
        assert_eq!(r.used, Realization::Modal);
        assert!(
            r.fallback.as_deref().is_some_and(|f| f.contains("not stable")),
            "{:?}",
            r.fallback
        );
        assert!(freq_distance(&k, &r.system) < 1e-12);
    }

    #[test]
    fn non_minimal_controller_cannot_be_balanced() {
        let k = Ss::new(
            mat![[-1.0, 0.0], [0.0, -2.0]],
            mat![[1.0], [0.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert!(matches!(realize(&k, Realization::Balanced), Err(ExportError::NotMinimal { .. })));
        assert!(realize(&k, Realization::Modal).is_ok());
    }

    #[test]
    fn transform_gain_maps_coordinates() {
        let g = system(5, 2, 1, 1, 1);
        let r = realize(&g, Realization::Balanced).unwrap();
        let l = Mat::from_fn(4, 1, |i, _| i as f64);
        let ln = r.transform_gain(l.as_ref()).unwrap();
        testkit::approx::assert_mat_close((&r.t * &ln).as_ref(), l.as_ref(), 1e-10, 1e-10);
        assert!(matches!(
            r.transform_gain(Mat::<f64>::zeros(3, 1).as_ref()),
            Err(ExportError::DimensionMismatch { .. })
        ));
    }
}
