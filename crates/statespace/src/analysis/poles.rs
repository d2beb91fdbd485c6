//! Poles and stability of a state-space model.
//!
//! $$ \text{poles}(G) = \lambda(A), \qquad
//!    \text{continuous: } \max_i \operatorname{Re}\lambda_i < 0, \qquad
//!    \text{discrete: } \max_i |\lambda_i| < 1 $$
//!
//! Method: the eigenvalues of `A` by faer's real QR algorithm (Hessenberg reduction and
//! Francis double-shift multishift QR; Golub & Van Loan, *Matrix Computations*, 4th ed., §7.5).
//! The poles of a realization include its uncontrollable and unobservable modes.

use crate::error::Result;
use crate::model::{Ss, Time};
use crate::tol;
use faer::{MatRef, c64};
use linalg::LinalgError;

/// Eigenvalues of a real square matrix as `c64` (complex pairs adjacent, positive imaginary
/// part first as faer returns them).
pub(crate) fn eigenvalues(a: MatRef<'_, f64>, what: &'static str) -> Result<Vec<c64>> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    a.eigenvalues().map_err(|_| LinalgError::NoConvergence { what, iterations: 0 }.into())
}

/// Frobenius norm.
pub(crate) fn frob(a: MatRef<'_, f64>) -> f64 {
    a.norm_l2()
}

/// Poles of the model: the eigenvalues of `A` (n of them, with multiplicity).
///
/// # Errors
/// [`crate::SsError::Linalg`] (`NoConvergence`) if the QR algorithm fails.
///
/// # Method
/// faer's real Schur QR algorithm (Golub & Van Loan §7.5).
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, analysis::poles};
/// let g = Ss::new(mat![[-1.0, 0.0], [0.0, -2.0]], mat![[1.0], [1.0]], mat![[1.0, 1.0]], mat![[0.0]]).unwrap();
/// let mut p: Vec<f64> = poles(&g).unwrap().iter().map(|z| z.re).collect();
/// p.sort_by(f64::total_cmp);
/// assert!((p[0] + 2.0).abs() < 1e-12 && (p[1] + 1.0).abs() < 1e-12);
/// ```
pub fn poles(sys: &Ss) -> Result<Vec<c64>> {
    eigenvalues(sys.a(), "eigenvalues of A (poles)")
}

/// How far the poles are from the stability boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityMargin {
    /// The poles.
    pub poles: Vec<c64>,
    /// Continuous time: the spectral abscissa `max Re λ` (−∞ without states).
    /// Discrete time: the spectral radius `max |λ|` (0 without states).
    pub abscissa: f64,
    /// The pole attaining `abscissa` (`None` without states).
    pub critical_pole: Option<c64>,
    /// The tolerance used by [`is_stable`]: `tol::STABILITY · max(1, ‖A‖_F)`.
    pub tol: f64,
    /// `true` when every pole is strictly inside the stability region by more than `tol`.
    pub stable: bool,
}

/// Spectral abscissa (continuous) or spectral radius (discrete) of `A`, with the pole that
/// attains it and the stability verdict.
///
/// # Tolerances
/// Stable means `max Re λ < −tol` (continuous) or `max |λ| < 1 − tol` (discrete) with
/// `tol = tol::STABILITY · max(1, ‖A‖_F)`: poles within rounding distance of the boundary
/// are reported as not stable.
///
/// # Errors
/// As [`poles`].
pub fn stability_margin(sys: &Ss) -> Result<StabilityMargin> {
    let p = poles(sys)?;
    let tol = tol::STABILITY * frob(sys.a()).max(1.0);
    let discrete = sys.time().is_discrete();
    let measure = |z: &c64| if discrete { z.norm() } else { z.re };
    let mut abscissa = if discrete { 0.0 } else { f64::NEG_INFINITY };
    let mut critical = None;
    for z in &p {
        let v = measure(z);
        if critical.is_none() || v > abscissa {
            abscissa = v;
            critical = Some(*z);
        }
    }
    let stable = match sys.time() {
        Time::Continuous => abscissa < -tol,
        Time::Discrete { .. } => abscissa < 1.0 - tol,
    };
    Ok(StabilityMargin { poles: p, abscissa, critical_pole: critical, tol, stable })
}

/// `true` when the model is (asymptotically) stable: all poles in the open left half plane
/// (continuous) or the open unit disc (discrete), by the margin of [`stability_margin`].
/// A model without states is stable.
///
/// # Errors
/// As [`poles`].
pub fn is_stable(sys: &Ss) -> Result<bool> {
    Ok(stability_margin(sys)?.stable)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, mat};
    use testkit::strategies::{random_mat, random_stable, rng, with_spectrum};

    fn sys(a: Mat<f64>) -> Ss {
        let n = a.nrows();
        Ss::new(a, Mat::zeros(n, 1), Mat::zeros(1, n), Mat::zeros(1, 1)).unwrap()
    }

    #[test]
    fn poles_of_known_spectrum() {
        let mut r = rng(1);
        let a = with_spectrum(&mut r, &[-1.0, -3.0], &[(-0.5, 2.0)]);
        let mut p = poles(&sys(a)).unwrap();
        p.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let want =
            [c64::new(-3.0, 0.0), c64::new(-1.0, 0.0), c64::new(-0.5, -2.0), c64::new(-0.5, 2.0)];
        for (a, b) in p.iter().zip(want.iter()) {
            assert!((a - b).norm() < 1e-10, "{a} vs {b}");
        }
    }

    #[test]
    fn stability_verdicts() {
        let mut r = rng(2);
        assert!(is_stable(&sys(random_stable(&mut r, 5))).unwrap());
        let unstable = with_spectrum(&mut r, &[0.1, -1.0], &[]);
        let m = stability_margin(&sys(unstable)).unwrap();
        assert!(!m.stable);
        assert!((m.abscissa - 0.1).abs() < 1e-12);
        // Integrator: marginal, not stable.
        assert!(!is_stable(&sys(mat![[0.0]])).unwrap());
        // Discrete: |λ| = 0.9 stable, 1.0 not.
        let d = |x: f64| {
            Ss::new_discrete(mat![[x]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap()
        };
        assert!(is_stable(&d(0.9)).unwrap());
        assert!(!is_stable(&d(-1.0)).unwrap());
        let m = stability_margin(&d(-0.5)).unwrap();
        assert!((m.abscissa - 0.5).abs() < 1e-15);
        // No states: stable.
        assert!(is_stable(&Ss::gain(random_mat(&mut r, 2, 2))).unwrap());
    }
}
