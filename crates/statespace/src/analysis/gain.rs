//! Steady-state (DC) gain of a state-space model:
//!
//! $$ G(0) = D - C A^{-1} B \quad\text{(continuous)}, \qquad
//!    G(1) = D + C (I - A)^{-1} B \quad\text{(discrete)}. $$
//!
//! Method: one LU solve with partial pivoting (Golub & Van Loan §3.4) after an SVD check that
//! `A` (resp. `I − A`) is nonsingular; its reciprocal 2-norm condition number is returned.

use crate::analysis::poles::{frob, poles};
use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use crate::tol;
use faer::prelude::Solve;
use faer::{Mat, c64};
use linalg::LinalgError;

/// DC gain with the conditioning of the solve.
#[derive(Debug, Clone, PartialEq)]
pub struct DcGain {
    /// `G(0)` (continuous) or `G(1)` (discrete), p×m.
    pub gain: Mat<f64>,
    /// Reciprocal 2-norm condition number `σ_min/σ_max` of `A` (continuous) or `I − A`
    /// (discrete); 1 without states. Small values mean a pole close to `s = 0` / `z = 1`.
    pub rcond: f64,
}

/// DC gain of the model with diagnostics.
///
/// # Tolerances
/// `A` (or `I − A`) is nearly singular when `σ_min ≤ tol::SINGULAR · n · max(1, ‖·‖_F)`. That
/// alone does not make `s = 0` (`z = 1`) a pole: a slow stable pole next to fast ones (`−10⁻⁶`
/// beside `−10⁹`) does it too. The point is a pole only when some pole `λ` passes the crate's
/// per-pole boundary test there, `|λ − s| ≤ tol::STABILITY · max(1, |λ|)`, or when `σ_min = 0`
/// or the solve is not finite.
///
/// # Errors
/// [`SsError::PoleAt`] when the model has a pole at `s = 0` (continuous) or `z = 1` (discrete):
/// the DC gain is then infinite (an integrator) and no finite matrix is returned.
/// [`SsError::Linalg`] if the SVD fails.
pub fn dc_gain(sys: &Ss) -> Result<DcGain> {
    let n = sys.nstates();
    if n == 0 {
        return Ok(DcGain { gain: sys.d().to_owned(), rcond: 1.0 });
    }
    let (m, point) = match sys.time() {
        Time::Continuous => (sys.a().to_owned(), "s = 0"),
        Time::Discrete { .. } => (Mat::<f64>::identity(n, n) - sys.a(), "z = 1"),
    };
    let sv = m
        .singular_values()
        .map_err(|_| LinalgError::NoConvergence { what: "SVD (dc gain)", iterations: 0 })?;
    let (smax, smin) = (sv[0], sv[n - 1]);
    let pole_err = || SsError::PoleAt { point: point.to_string() };
    if smin <= tol::SINGULAR * n as f64 * frob(m.as_ref()).max(1.0) {
        let at = match sys.time() {
            Time::Continuous => c64::new(0.0, 0.0),
            Time::Discrete { .. } => c64::new(1.0, 0.0),
        };
        let near = poles(sys)?.iter().any(|&l| {
            let dist = (at - l).norm();
            dist.is_nan() || dist <= tol::STABILITY * l.norm().max(1.0)
        });
        if near || smin == 0.0 {
            return Err(pole_err());
        }
    }
    let x = m.partial_piv_lu().solve(sys.b());
    if !(0..x.ncols()).all(|j| (0..x.nrows()).all(|i| x[(i, j)].is_finite())) {
        return Err(pole_err());
    }
    let cx = sys.c() * &x;
    let gain = match sys.time() {
        Time::Continuous => sys.d() - &cx,
        Time::Discrete { .. } => sys.d() + &cx,
    };
    Ok(DcGain { gain, rcond: smin / smax })
}

/// DC gain `G(0)` (continuous) or `G(1)` (discrete) as a p×m matrix.
///
/// # Errors
/// As [`dc_gain`]: [`SsError::PoleAt`] for a pole at `s = 0` / `z = 1`.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, analysis::dcgain};
/// // G(s) = 2/(s + 4): DC gain 0.5.
/// let g = Ss::new(mat![[-4.0]], mat![[1.0]], mat![[2.0]], mat![[0.0]]).unwrap();
/// assert!((dcgain(&g).unwrap()[(0, 0)] - 0.5).abs() < 1e-15);
/// ```
pub fn dcgain(sys: &Ss) -> Result<Mat<f64>> {
    Ok(dc_gain(sys)?.gain)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    #[test]
    fn robot_joint_1() {
        // The paper's joint 1: G(s) = 1.2/(s² + 10 s + 1/16), DC gain 1.2·16 = 19.2.
        let g = Ss::new(
            mat![[0.0, 1.0], [-1.0 / 16.0, -10.0]],
            mat![[0.0], [1.0]],
            mat![[1.2, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        let k = dc_gain(&g).unwrap();
        assert!((k.gain[(0, 0)] - 19.2).abs() < 1e-12 * 19.2);
        assert!(k.rcond > 0.0 && k.rcond < 1.0);
    }

    #[test]
    fn discrete_and_feedthrough() {
        // y_{k+1} = 0.5 y_k + u_k, plus D = 1: G(1) = 1 + 1/(1 − 0.5) = 3.
        let g = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[1.0]], 0.1).unwrap();
        assert!((dcgain(&g).unwrap()[(0, 0)] - 3.0).abs() < 1e-14);
        let k = dcgain(&Ss::gain(mat![[2.0, 3.0]])).unwrap();
        assert_eq!(k, mat![[2.0, 3.0]]);
    }

    #[test]
    fn integrator_is_an_error() {
        let g = Ss::new(
            mat![[0.0, 1.0], [0.0, -1.0]],
            mat![[0.0], [1.0]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert!(matches!(dcgain(&g), Err(SsError::PoleAt { point }) if point == "s = 0"));
        let g = Ss::new_discrete(mat![[1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 1.0).unwrap();
        assert!(matches!(dcgain(&g), Err(SsError::PoleAt { point }) if point == "z = 1"));
    }
}
