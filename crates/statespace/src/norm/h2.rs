//! H2 norm from a Gramian:
//!
//! $$ \|G\|_2^2 = \operatorname{tr}(C W_c C^\top) = \operatorname{tr}(B^\top W_o B),\qquad
//!    A W_c + W_c A^\top + B B^\top = 0,\quad A^\top W_o + W_o A + C^\top C = 0 $$
//!
//! in continuous time (`D = 0` required), and in discrete time
//!
//! $$ \|G\|_2^2 = \operatorname{tr}(C W_c C^\top + D D^\top),\qquad
//!    A W_c A^\top - W_c + B B^\top = 0 $$
//!
//! (or the observability form `tr(BᵀW_oB + DᵀD)`).
//!
//! # Method
//! The Gramian is never formed: Hammarling's method ([`riccati::gram_c_cholesky`],
//! [`riccati::dgram_c_cholesky`] and the observability versions) gives its Cholesky factor
//! `W = UUᵀ` directly, and `‖G‖₂ = ‖CU‖_F` (controllability form, used when `m ≤ p`) or
//! `‖UᵀB‖_F` (observability form, when `p < m`: the smaller right-hand side). This is a
//! nonnegative quantity by construction, so rounding can never produce the square root of a
//! negative trace.
//!
//! Stability is decided pole by pole ([`crate::analysis::poles::is_pole_stable`], relative to
//! each `|λ|`). The Gramian solvers of `riccati` check stability relative to `‖A‖₁`, which is
//! stricter for a slow pole next to fast ones (`−10⁻⁶` beside `−10⁹`): when they refuse a model
//! that is stable by the per-pole test, the Gramian is computed by the Bartels–Stewart method
//! instead ([`riccati::lyap`], [`riccati::dlyap`]; no stability check, `O(n³)` as well) and
//! `‖G‖₂² = tr(C W_c Cᵀ)` (or `tr(Bᵀ W_o B)`), clamped at zero.
//!
//! References: K. Zhou, J. C. Doyle and K. Glover, *Robust and Optimal Control*, Prentice
//! Hall, 1996, Lemma 4.4; S. J. Hammarling, "Numerical solution of the stable, non-negative
//! definite Lyapunov equation", *IMA J. Numer. Anal.* 2:303–323, 1982 (SLICOT `AB13BD`).

use crate::analysis::poles::stability_margin;
use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use riccati::RiccatiError;

/// The H2 norm of a model and the quality of the Gramian behind it.
#[derive(Debug, Clone, PartialEq)]
pub struct H2Norm {
    /// `‖G‖₂` (`f64::INFINITY` for an unstable model, or a continuous one with `D ≠ 0`).
    pub norm: f64,
    /// Relative residual of the Lyapunov equation solved for the Gramian factor (see
    /// [`riccati::LyapunovFactor::residual`]), or for the Gramian itself in the Bartels–Stewart
    /// fallback ([`riccati::LyapunovSolution::residual`]); `0.0` when no equation was solved
    /// (no states, no inputs or outputs, or an infinite norm).
    pub residual: f64,
}

/// H2 norm `‖G‖₂ = (1/2π ∫ ‖G(jω)‖_F² dω)^{1/2}` (continuous) or
/// `(Σ_k ‖g_k‖_F²)^{1/2}` over the impulse response (discrete).
///
/// # Arguments
/// * `sys` — the model (`n` states, `m` inputs, `p` outputs), continuous or discrete.
///
/// # Errors
/// * [`SsError::Riccati`] if the Lyapunov solver fails for a reason other than instability.
///
/// A model that is not stable by the per-pole test of [`crate::analysis::stability_margin`]
/// (a pole with `Re λ ≥ −tol·max(1, |λ|)`, or `|λ| ≥ 1 − tol·max(1, |λ|)`,
/// `tol = tol::STABILITY`), and a continuous model with
/// any nonzero entry in `D` (the integral of `‖D‖_F²` diverges), are *not* errors: they return
/// `norm = f64::INFINITY`.
///
/// # Method
/// Hammarling's Cholesky factor of the controllability or observability Gramian; see the
/// module documentation.
///
/// # Numerical aspects
/// `residual` is the relative residual of the factored Lyapunov equation; the relative error
/// of the norm is about `residual · κ`, with `κ` growing like the inverse of the stability
/// margin of `A`.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, norm::h2norm};
/// // G(s) = 1/(s + 1): ‖G‖₂² = 1/2.
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let h = h2norm(&g).unwrap();
/// assert!((h.norm - 0.5f64.sqrt()).abs() < 1e-15);
/// ```
#[doc(alias = "norm2")]
#[doc(alias = "ab13bd")]
pub fn h2norm(sys: &Ss) -> Result<H2Norm> {
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    let discrete = sys.time().is_discrete();
    if m == 0 || p == 0 {
        return Ok(H2Norm { norm: 0.0, residual: 0.0 });
    }
    let d_frob = sys.d().norm_l2();
    if !discrete && d_frob != 0.0 {
        return Ok(H2Norm { norm: f64::INFINITY, residual: 0.0 });
    }
    let d2 = if discrete { d_frob * d_frob } else { 0.0 };
    if n == 0 {
        return Ok(H2Norm { norm: d2.sqrt(), residual: 0.0 });
    }
    if !stability_margin(sys)?.stable {
        return Ok(H2Norm { norm: f64::INFINITY, residual: 0.0 });
    }
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let factor = match (sys.time(), m <= p) {
        (Time::Continuous, true) => riccati::gram_c_cholesky(a, b),
        (Time::Continuous, false) => riccati::gram_o_cholesky(a, c),
        (Time::Discrete { .. }, true) => riccati::dgram_c_cholesky(a, b),
        (Time::Discrete { .. }, false) => riccati::dgram_o_cholesky(a, c),
    };
    let factor = match factor {
        Ok(f) => f,
        // The Gramian solver tests stability relative to ‖A‖₁, ours relative to each pole:
        // a slow stable pole next to fast ones passes ours only. Its Gramian exists; solve for
        // it without the factor (Bartels–Stewart has no stability check).
        Err(RiccatiError::Unstable { .. }) => return unfactored(sys, m <= p, d2),
        Err(e) => return Err(SsError::from(e)),
    };
    let weighted = if m <= p { c * &factor.u } else { factor.u.transpose() * b };
    let w = weighted.norm_l2();
    Ok(H2Norm { norm: (w * w + d2).sqrt(), residual: factor.residual })
}

/// `‖G‖₂` from the Gramian itself (Bartels–Stewart, [`riccati::lyap`] / [`riccati::dlyap`]):
/// `tr(C W_c Cᵀ)` when `controllability`, else `tr(Bᵀ W_o B)`, plus `d2 = ‖D‖_F²` (discrete).
/// For a model that is stable by the per-pole test but refused by the factored solver.
fn unfactored(sys: &Ss, controllability: bool, d2: f64) -> Result<H2Norm> {
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let (aa, f) = if controllability {
        (a.to_owned(), b.to_owned())
    } else {
        (a.transpose().to_owned(), c.transpose().to_owned())
    };
    let q = &f * f.transpose();
    let sol = match sys.time() {
        Time::Continuous => riccati::lyap(aa.as_ref(), q.as_ref())?,
        Time::Discrete { .. } => riccati::dlyap(aa.as_ref(), q.as_ref())?,
    };
    // tr(G W Gᵀ) = Σᵢₖ (GW)ᵢₖ Gᵢₖ with G = C (controllability form) or Bᵀ (observability).
    let g = if controllability { c.to_owned() } else { b.transpose().to_owned() };
    let gw = &g * &sol.x;
    let mut trace = 0.0;
    for i in 0..g.nrows() {
        for k in 0..g.ncols() {
            trace += gw[(i, k)] * g[(i, k)];
        }
    }
    Ok(H2Norm { norm: (trace.max(0.0) + d2).sqrt(), residual: sol.residual })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, mat};
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, random_stable, rng};

    #[test]
    fn second_order_closed_form() {
        // G = wn²/(s² + 2ζ wn s + wn²): ‖G‖₂² = wn/(4ζ).
        let (zeta, wn) = (0.05, 3.0);
        let g = Ss::new(
            mat![[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]],
            mat![[0.0], [1.0]],
            mat![[wn * wn, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        let h = h2norm(&g).unwrap();
        let want = (wn / (4.0 * zeta)).sqrt();
        assert!((h.norm - want).abs() <= 1e-12 * want && h.residual < 1e-13, "{h:?}");
    }

    #[test]
    fn infinite_and_trivial_cases() {
        let with_d = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.5]]).unwrap();
        assert_eq!(h2norm(&with_d).unwrap().norm, f64::INFINITY);
        let unstable = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        assert_eq!(h2norm(&unstable).unwrap().norm, f64::INFINITY);
        let dunstable =
            Ss::new_discrete(mat![[1.2]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 1.0).unwrap();
        assert_eq!(h2norm(&dunstable).unwrap().norm, f64::INFINITY);
        assert_eq!(h2norm(&Ss::gain(Mat::zeros(2, 3))).unwrap().norm, 0.0);
        assert_eq!(h2norm(&Ss::gain(mat![[1.0]])).unwrap().norm, f64::INFINITY);
        let dg = Ss::gain(mat![[3.0, 4.0]]).with_time_domain(Time::Discrete { ts: 0.1 }).unwrap();
        assert!((h2norm(&dg).unwrap().norm - 5.0).abs() < 1e-15);
    }

    #[test]
    fn discrete_first_order_closed_form() {
        // G(z) = d + b c/(z − a): impulse response d, bc, bca, … ⇒ ‖G‖₂² = d² + (bc)²/(1 − a²).
        let (a, b, c, d) = (0.8, 2.0, 0.5, 0.3);
        let g = Ss::new_discrete(mat![[a]], mat![[b]], mat![[c]], mat![[d]], 0.01).unwrap();
        let want = (d * d + (b * c) * (b * c) / (1.0 - a * a)).sqrt();
        assert!((h2norm(&g).unwrap().norm - want).abs() <= 1e-14 * want);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        /// The controllability and observability forms agree (G and its transpose have the
        /// same H2 norm, and the transpose takes the other branch).
        #[test]
        fn gramian_forms_agree(seed in any::<u64>(), n in 1usize..9, m in 1usize..4, extra in 1usize..3, disc in any::<bool>()) {
            let mut r = rng(seed);
            let p = m + extra;
            let a = if disc {
                // ρ(A) ≤ ‖A‖₂ ≤ ‖A‖_F, so this is Schur stable with radius ≤ 0.9.
                let a0 = random_mat(&mut r, n, n);
                let s = 0.9 / a0.norm_l2().max(1e-3);
                a0 * s
            } else {
                random_stable(&mut r, n)
            };
            let (b, c) = (random_mat(&mut r, n, m), random_mat(&mut r, p, n));
            let d = if disc { random_mat(&mut r, p, m) } else { Mat::zeros(p, m) };
            let mk = |a: Mat<f64>, b: Mat<f64>, c: Mat<f64>, d: Mat<f64>| if disc { Ss::new_discrete(a, b, c, d, 0.1).unwrap() } else { Ss::new(a, b, c, d).unwrap() };
            let g = mk(a.clone(), b.clone(), c.clone(), d.clone());
            let gt = mk(a.transpose().to_owned(), c.transpose().to_owned(), b.transpose().to_owned(), d.transpose().to_owned());
            let (x, y) = (h2norm(&g).unwrap(), h2norm(&gt).unwrap());
            prop_assert!(x.norm.is_finite() && (x.norm - y.norm).abs() <= 1e-9 * x.norm, "{} vs {}", x.norm, y.norm);
            prop_assert!(x.residual < 1e-10 && y.residual < 1e-10);
        }
    }
}
