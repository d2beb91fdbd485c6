//! Poles and stability of a state-space model.
//!
//! $$ \text{poles}(G) = \lambda(A), \qquad
//!    \text{continuous: } \operatorname{Re}\lambda_i < -\tau\max(1,|\lambda_i|), \qquad
//!    \text{discrete: } |\lambda_i| - 1 < -\tau\max(1,|\lambda_i|) $$
//!
//! with `τ = tol::STABILITY`: the one stability-boundary test of the crate (defined, with its
//! reasons, in [`linalg::stability`]), applied pole by
//! pole ([`boundary_distance`], [`is_pole_stable`]) and used by [`is_stable`],
//! [`stability_margin`], the PBH stabilizability tests, [`crate::norm::h2norm`],
//! [`crate::norm::hinfnorm`] and the pole test of [`crate::freq`].
//!
//! Method: the eigenvalues of `A` by the real QR algorithm of `linalg::schur` (Hessenberg
//! reduction, Francis double-shift QR, small-bulge multishift QR with aggressive early
//! deflation for large orders; Golub & Van Loan, *Matrix Computations*, 4th ed., §7.5).
//! The poles of a realization include its uncontrollable and unobservable modes.
//!
//! # Numerical aspects
//! The test is relative to each pole, not to `‖A‖`: the QR algorithm computes an eigenvalue
//! with an error of about `ε·κ(λ)·‖A‖`, and for the well-separated poles of graded or
//! block-structured models (a slow weight pole at `−10⁻⁶` next to actuator poles at `−10⁹`)
//! that error is a few `ε·|λ|` (Bruinsma & Steinbuch 1990 and SLICOT `AB13DD` test poles the
//! same way). A test relative to `‖A‖` would call such a slow pole marginal as soon as
//! `‖A‖ ≳ |λ|/(100ε)`. Poles of a dense, highly non-normal `A` can carry larger errors; the
//! test then reports what was computed.

use crate::error::Result;
use crate::model::{Ss, Time};
use crate::tol;
use faer::{MatRef, c64};
use linalg::LinalgError;
use linalg::stability::{self, Region};

/// Eigenvalues of a real square matrix as `c64` (complex pairs adjacent, positive imaginary
/// part first), by dkit's own QR iteration without Schur vectors
/// ([`linalg::schur::real_schur_eigenvalues`]), which has an iteration limit and reports
/// non-convergence. (faer 0.24's `eigenvalues()` was used until 2026-12-25: on the 7-joint
/// closed loop of `dsl-examples/robot/joints.mu`, order 140, its multishift QR looped
/// forever in the swaps of its aggressive early deflation.)
pub(crate) fn eigenvalues(a: MatRef<'_, f64>, what: &'static str) -> Result<Vec<c64>> {
    if a.nrows() == 0 {
        return Ok(Vec::new());
    }
    linalg::schur::real_schur_eigenvalues(a).map_err(|e| match e {
        LinalgError::NoConvergence { iterations, .. } => {
            LinalgError::NoConvergence { what, iterations }.into()
        }
        other => other.into(),
    })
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

/// The stability region of `time` in [`linalg::stability`]'s terms.
pub(crate) fn region(time: Time) -> Region {
    match time {
        Time::Continuous => Region::Continuous,
        Time::Discrete { .. } => Region::Discrete,
    }
}

/// Signed distance of the pole `λ` from the stability boundary, relative to `max(1, |λ|)`:
///
/// $$ d(\lambda) = \frac{\operatorname{Re}\lambda}{\max(1,|\lambda|)} \ \text{(continuous)},
///    \qquad d(\lambda) = \frac{|\lambda| - 1}{\max(1,|\lambda|)} \ \text{(discrete)}. $$
///
/// Negative inside the stability region, positive outside, `NaN` for a non-finite pole.
/// The floor `1` makes the test absolute near `s = 0` (`z = 1` is at distance 0 anyway):
/// poles within `tol::STABILITY` of the origin count as exact integrators. This is
/// [`linalg::stability::boundary_distance`], where the definition and its reasons are
/// documented once.
pub fn boundary_distance(time: Time, lambda: c64) -> f64 {
    stability::boundary_distance(region(time), lambda)
}

/// `true` when the pole `λ` is strictly inside the stability region by the crate's one
/// boundary test: `d(λ) < −tol::STABILITY` with `d` of [`boundary_distance`]. A `NaN` pole is
/// not stable ([`linalg::stability::is_stable_eigenvalue`]).
///
/// # Tolerances
/// [`tol::STABILITY`](crate::tol::STABILITY) `= 1000·ε`, relative to `max(1, |λ|)`.
pub fn is_pole_stable(time: Time, lambda: c64) -> bool {
    stability::is_stable_eigenvalue(region(time), lambda)
}

/// `true` when the pole `λ` is on the stability boundary to working precision:
/// `|d(λ)| ≤ tol::STABILITY` (see [`boundary_distance`];
/// [`linalg::stability::is_on_boundary`]).
pub fn is_pole_on_boundary(time: Time, lambda: c64) -> bool {
    stability::is_on_boundary(region(time), lambda)
}

/// `None` when every pole is strictly inside the stability region (by [`is_pole_stable`]);
/// otherwise the frequency (rad/s) where the H∞ norm is infinite: `NaN` when some pole is
/// strictly outside (or not finite), else the frequency of the boundary pole closest to the
/// boundary (`|Im λ|`, or `|arg λ|/T` in discrete time).
pub(crate) fn boundary_pole(time: Time, poles: &[c64]) -> Option<f64> {
    let mut closest: Option<(f64, f64)> = None; // (relative |distance|, frequency)
    for &l in poles {
        let rel = boundary_distance(time, l);
        if rel.is_nan() || rel > tol::STABILITY {
            return Some(f64::NAN);
        }
        let freq = match time {
            Time::Continuous => l.im.abs(),
            Time::Discrete { ts } => l.im.atan2(l.re).abs() / ts,
        };
        if rel.abs() <= tol::STABILITY && closest.is_none_or(|(r, _)| rel.abs() < r) {
            closest = Some((rel.abs(), freq));
        }
    }
    closest.map(|(_, freq)| freq)
}

/// How far the poles are from the stability boundary.
///
/// Two measures are reported: the classical `abscissa` (absolute, in the units of the poles)
/// and `relative_margin`, the quantity the stability verdict is taken on.
#[derive(Debug, Clone, PartialEq)]
pub struct StabilityMargin {
    /// The poles.
    pub poles: Vec<c64>,
    /// Continuous time: the spectral abscissa `max Re λ` (−∞ without states).
    /// Discrete time: the spectral radius `max |λ|` (0 without states).
    pub abscissa: f64,
    /// The pole attaining `abscissa` (`None` without states).
    pub critical_pole: Option<c64>,
    /// The relative boundary tolerance [`tol::STABILITY`](crate::tol::STABILITY) (`1000·ε`):
    /// a pole `λ` is stable when `d(λ) < −tol`, i.e. `Re λ < −tol·max(1, |λ|)` (continuous)
    /// or `|λ| < 1 − tol·max(1, |λ|)` (discrete). It is relative to each pole, not to `‖A‖`.
    pub tol: f64,
    /// Relative stability margin `min_i −d(λ_i)` with `d` of [`boundary_distance`]: the
    /// smallest distance of a pole inside the boundary, as a fraction of `max(1, |λ|)`
    /// (continuous: `min −Re λ/max(1, |λ|)`, e.g. `ζ` for a lightly damped pair with
    /// `|λ| ≥ 1`; discrete: `min (1 − |λ|)/max(1, |λ|)`). Negative when a pole is outside,
    /// `NaN` when a pole is not finite, `+∞` without states.
    pub relative_margin: f64,
    /// `true` when every pole is strictly inside the stability region:
    /// `relative_margin > tol`.
    pub stable: bool,
}

/// Spectral abscissa (continuous) or spectral radius (discrete) of `A`, the relative
/// stability margin, and the stability verdict.
///
/// # Tolerances
/// Stable means that every pole passes [`is_pole_stable`]: `Re λ < −tol·max(1, |λ|)`
/// (continuous) or `|λ| < 1 − tol·max(1, |λ|)` (discrete), `tol = tol::STABILITY = 1000·ε`.
/// Poles within rounding distance of the boundary, relative to their own size, are reported
/// as not stable (marginal); a slow pole far from the boundary relative to its size
/// (`−10⁻⁶` next to `−10⁹`) is stable.
///
/// # Errors
/// As [`poles`].
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, analysis::stability_margin};
/// let g = Ss::new(mat![[-1e-6, 0.0], [0.0, -1e9]], mat![[1.0], [1.0]], mat![[1.0, 1.0]], mat![[0.0]]).unwrap();
/// let m = stability_margin(&g).unwrap();
/// assert!(m.stable && (m.relative_margin - 1e-6).abs() < 1e-18);
/// ```
pub fn stability_margin(sys: &Ss) -> Result<StabilityMargin> {
    let p = poles(sys)?;
    let time = sys.time();
    let discrete = time.is_discrete();
    let measure = |z: &c64| if discrete { z.norm() } else { z.re };
    let mut abscissa = if discrete { 0.0 } else { f64::NEG_INFINITY };
    let mut critical = None;
    let mut relative_margin = f64::INFINITY;
    for z in &p {
        let v = measure(z);
        if critical.is_none() || v > abscissa {
            abscissa = v;
            critical = Some(*z);
        }
        let r = -boundary_distance(time, *z);
        if r.is_nan() || relative_margin.is_nan() {
            relative_margin = f64::NAN;
        } else {
            relative_margin = relative_margin.min(r);
        }
    }
    let stable = relative_margin > tol::STABILITY;
    Ok(StabilityMargin {
        poles: p,
        abscissa,
        critical_pole: critical,
        tol: tol::STABILITY,
        relative_margin,
        stable,
    })
}

/// `true` when the model is (asymptotically) stable: all poles in the open left half plane
/// (continuous) or the open unit disc (discrete), each by the relative margin of
/// [`is_pole_stable`]. A model without states is stable.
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
        assert_eq!(
            stability_margin(&Ss::gain(mat![[1.0]])).unwrap().relative_margin,
            f64::INFINITY
        );
    }

    /// The test is relative to each pole: `−10⁻⁶` next to `−10⁹` is stable (it was "marginal"
    /// under a test relative to `‖A‖_F`), `−10⁻¹⁰ ± 10³j` is on the axis.
    #[test]
    fn per_pole_relative_verdicts() {
        let m = stability_margin(&sys(mat![[-1e-6, 0.0], [0.0, -1e9]])).unwrap();
        assert!(m.stable && m.critical_pole == Some(c64::new(-1e-6, 0.0)), "{m:?}");
        assert!((m.relative_margin - 1e-6).abs() < 1e-18 && m.tol == tol::STABILITY);
        let m = stability_margin(&sys(mat![[-1e-10, 1e3], [-1e3, -1e-10]])).unwrap();
        assert!(!m.stable && m.relative_margin > 0.0 && m.relative_margin <= m.tol, "{m:?}");
        let m = stability_margin(&sys(mat![[2.0, 0.0], [0.0, -1.0]])).unwrap();
        assert!(!m.stable && (m.relative_margin + 1.0).abs() < 1e-15, "{m:?}");
        let on = [c64::new(0.0, 5.0), c64::new(-1e-14, 0.0)];
        assert!(boundary_pole(Time::Continuous, &on) == Some(5.0));
        assert!(boundary_pole(Time::Continuous, &[c64::new(-1.0, 3.0)]).is_none());
        assert!(
            boundary_pole(Time::Continuous, &[c64::new(0.0, 1.0), c64::new(1.0, 0.0)])
                .unwrap()
                .is_nan()
        );
        let ts = 0.5;
        let z = c64::new(0.0, 1.0);
        let f = boundary_pole(Time::Discrete { ts }, &[z]).unwrap();
        assert!((f - std::f64::consts::FRAC_PI_2 / ts).abs() < 1e-15);
    }
}
