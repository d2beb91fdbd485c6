//! Continuous ↔ discrete conversion of state-space models (`c2d`, `d2c`).
//!
//! * Zero-order hold: $A_d = e^{AT}$, $B_d = \int_0^T e^{A\sigma}d\sigma\,B$ (Van Loan 1978
//!   block exponential, [`linalg::expm::zoh`]); inverse by the principal matrix logarithm of
//!   $\begin{bmatrix}A_d & B_d\\0 & I\end{bmatrix} = \exp\left(\begin{bmatrix}A & B\\0 & 0\end{bmatrix}T\right)$
//!   ([`linalg::logm::logm`], inverse scaling and squaring, Cheng–Higham–Kenney–Laub 2001).
//! * First-order (triangle) hold: Franklin, Powell & Workman, *Digital Control of Dynamic
//!   Systems*, 3rd ed., §6.3.2: with the hold integrals `Γ₀`, `Γ₁` of [`linalg::expm::foh`],
//!   $B_d = \Gamma_0 + (A_d - I)\Gamma_1$, $C_d = C$, $D_d = D + C\Gamma_1$ (state `ξ_k = x_k − Γ₁u_k`).
//!   Inverse: `A = log(A_d)/T`, then `B` from the linear map `B ↦ B_d`, `D = D_d − CΓ₁`.
//! * Tustin (bilinear) $s = k\,\frac{z-1}{z+1}$, $k = 2/T$ or, with pre-warping at `ω`,
//!   $k = ω/\tan(ωT/2)$ (so that `G_d(e^{jωT}) = G(jω)` exactly at `ω`); the balanced
//!   realization $A_d = (kI+A)(kI-A)^{-1}$, $B_d = \sqrt{2k}(kI-A)^{-1}B$,
//!   $C_d = \sqrt{2k}\,C(kI-A)^{-1}$, $D_d = D + C(kI-A)^{-1}B$ (Franklin et al. §6.3.3); the
//!   inverse is algebraic with $N = (A_d + I)^{-1}$: $A = k(I - 2N)$, $B = \sqrt{2k}NB_d$,
//!   $C = \sqrt{2k}\,C_dN$, $D = D_d - C_dNB_d$.

use crate::analysis::poles::frob;
use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use crate::tol;
use faer::Mat;
use faer::prelude::Solve;
use linalg::LinalgError;

/// Discretization method of [`c2d`] / [`d2c`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Discretization {
    /// Zero-order hold: exact for inputs constant between samples.
    #[default]
    Zoh,
    /// First-order (triangle) hold: exact for inputs linear between samples.
    Foh,
    /// Bilinear (Tustin) transform, optionally pre-warped at `prewarp` rad/s.
    Tustin {
        /// Frequency (rad/s) where the discrete and continuous responses agree exactly;
        /// `None` for the plain `s = (2/T)(z−1)/(z+1)`.
        prewarp: Option<f64>,
    },
}

/// The bilinear constant `k` of `s = k (z−1)/(z+1)`.
fn tustin_k(ts: f64, prewarp: Option<f64>) -> Result<f64> {
    match prewarp {
        None => Ok(2.0 / ts),
        Some(w) => {
            let half = w * ts / 2.0;
            if !(w.is_finite() && w > 0.0 && half < std::f64::consts::FRAC_PI_2) {
                return Err(SsError::InvalidArgument(format!(
                    "tustin pre-warp frequency must be in (0, π/ts) = (0, {}) rad/s, got {w}",
                    std::f64::consts::PI / ts
                )));
            }
            Ok(w / half.tan())
        }
    }
}

/// Singularity test: `σ_min(M) ≤ tol::SINGULAR · n · max(1, ‖M‖_F)`.
fn is_singular(m: &Mat<f64>) -> Result<bool> {
    let n = m.nrows();
    if n == 0 {
        return Ok(false);
    }
    let sv = m
        .singular_values()
        .map_err(|_| LinalgError::NoConvergence { what: "SVD (c2d/d2c)", iterations: 0 })?;
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    Ok(smin <= tol::SINGULAR * n as f64 * frob(m.as_ref()).max(1.0))
}

/// Discretizes a continuous model with sample time `ts`.
///
/// # Errors
/// * [`SsError::InvalidArgument`] if `sys` is already discrete or the pre-warp frequency is
///   outside `(0, π/ts)`.
/// * [`SsError::BadSampleTime`] unless `ts` is finite and positive.
/// * [`SsError::NotInvertible`] for Tustin when `kI − A` is singular (`A` has the eigenvalue `k`).
/// * [`SsError::Linalg`] from the matrix exponential (overflow).
///
/// # Method
/// See the module documentation.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, time::{c2d, Discretization}};
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let gd = c2d(&g, 0.1, Discretization::Zoh).unwrap();
/// assert!((gd.a()[(0, 0)] - (-0.1f64).exp()).abs() < 1e-15);
/// ```
pub fn c2d(sys: &Ss, ts: f64, method: Discretization) -> Result<Ss> {
    if sys.time().is_discrete() {
        return Err(SsError::InvalidArgument(format!(
            "c2d needs a continuous-time model, got a {} one",
            sys.time()
        )));
    }
    if !(ts.is_finite() && ts > 0.0) {
        return Err(SsError::BadSampleTime(ts));
    }
    let n = sys.nstates();
    let (a, b, c, d) = match method {
        Discretization::Zoh => {
            let z = linalg::expm::zoh(sys.a(), sys.b(), ts)?;
            (z.ad, z.bd, sys.c().to_owned(), sys.d().to_owned())
        }
        Discretization::Foh => {
            let f = linalg::expm::foh(sys.a(), sys.b(), ts)?;
            let mut adm = f.ad.clone();
            for i in 0..n {
                adm[(i, i)] -= 1.0;
            }
            let bd = &f.gamma0 + &adm * &f.gamma1;
            let dd = sys.d() + sys.c() * &f.gamma1;
            (f.ad, bd, sys.c().to_owned(), dd)
        }
        Discretization::Tustin { prewarp } => {
            let k = tustin_k(ts, prewarp)?;
            let mut kia = -sys.a().to_owned();
            for i in 0..n {
                kia[(i, i)] += k;
            }
            if is_singular(&kia)? {
                return Err(SsError::NotInvertible(format!(
                    "tustin: kI − A is singular (A has an eigenvalue at s = k = {k})"
                )));
            }
            let lu = kia.partial_piv_lu();
            let mb = lu.solve(sys.b()); // (kI − A)⁻¹ B
            let mct = lu.solve_transpose(sys.c().transpose()); // (kI − A)⁻ᵀ Cᵀ
            let mut kpa = sys.a().to_owned();
            for i in 0..n {
                kpa[(i, i)] += k;
            }
            let ad = lu.solve(&kpa); // (kI − A)⁻¹(kI + A) = (kI + A)(kI − A)⁻¹ (they commute)
            let r = (2.0 * k).sqrt();
            let dd = sys.d() + sys.c() * &mb;
            (ad, mb * faer::Scale(r), mct.transpose() * faer::Scale(r), dd)
        }
    };
    sys.rebuild(a, b, c, d)?.with_time_domain(Time::Discrete { ts })
}

/// Converts a discrete model to continuous time, inverting [`c2d`] with the same method.
///
/// # Errors
/// * [`SsError::InvalidArgument`] if `sys` is continuous, or a bad pre-warp frequency.
/// * [`SsError::NoContinuousEquivalent`] when `A_d` has an eigenvalue on the closed negative
///   real axis (zoh/foh: no real logarithm), at `z = −1` (tustin), or the foh input map is
///   singular.
/// * [`SsError::Linalg`] if the logarithm's square roots do not converge.
pub fn d2c(sys: &Ss, method: Discretization) -> Result<Ss> {
    let ts = match sys.time() {
        Time::Discrete { ts } => ts,
        Time::Continuous => {
            return Err(SsError::InvalidArgument(
                "d2c needs a discrete-time model, got a continuous-time one".into(),
            ));
        }
    };
    let (n, m) = (sys.nstates(), sys.ninputs());
    let no_log = |e: LinalgError| match e {
        LinalgError::NegativeRealEigenvalue { re, im, .. } => SsError::NoContinuousEquivalent {
            reason: format!(
                "A_d has the eigenvalue {re} + {im}i on the closed negative real axis (no real logarithm)"
            ),
        },
        other => SsError::Linalg(other),
    };
    let (a, b, c, d) = match method {
        Discretization::Zoh => {
            let big = Mat::<f64>::from_fn(n + m, n + m, |i, j| match (i < n, j < n) {
                (true, true) => sys.a()[(i, j)],
                (true, false) => sys.b()[(i, j - n)],
                (false, false) => f64::from(i == j),
                (false, true) => 0.0,
            });
            let l = linalg::logm::logm(big.as_ref()).map_err(no_log)?.value;
            let a = l.submatrix(0, 0, n, n) * faer::Scale(1.0 / ts);
            let b = l.submatrix(0, n, n, m) * faer::Scale(1.0 / ts);
            (a, b, sys.c().to_owned(), sys.d().to_owned())
        }
        Discretization::Foh => {
            let a = linalg::logm::logm(sys.a()).map_err(no_log)?.value * faer::Scale(1.0 / ts);
            // B_d = [Φ₀ + (A_d − I)Φ₁] B with Φ₀, Φ₁ the hold integrals for B = I.
            let f = linalg::expm::foh(a.as_ref(), Mat::<f64>::identity(n, n).as_ref(), ts)?;
            let mut adm = f.ad.clone();
            for i in 0..n {
                adm[(i, i)] -= 1.0;
            }
            let map = &f.gamma0 + &adm * &f.gamma1;
            if is_singular(&map)? {
                return Err(SsError::NoContinuousEquivalent {
                    reason: "the first-order-hold input map is singular".into(),
                });
            }
            let b = map.partial_piv_lu().solve(sys.b());
            let d = sys.d() - sys.c() * (&f.gamma1 * &b);
            (a, b, sys.c().to_owned(), d)
        }
        Discretization::Tustin { prewarp } => {
            let k = tustin_k(ts, prewarp)?;
            let mut api = sys.a().to_owned();
            for i in 0..n {
                api[(i, i)] += 1.0;
            }
            if is_singular(&api)? {
                return Err(SsError::NoContinuousEquivalent {
                    reason: "A_d has an eigenvalue at z = −1 (tustin)".into(),
                });
            }
            let lu = api.partial_piv_lu();
            let nb = lu.solve(sys.b()); // N B_d
            let nct = lu.solve_transpose(sys.c().transpose()); // Nᵀ C_dᵀ
            let nmat = lu.solve(Mat::<f64>::identity(n, n));
            let mut a = nmat * faer::Scale(-2.0 * k);
            for i in 0..n {
                a[(i, i)] += k;
            }
            let r = (2.0 * k).sqrt();
            let d = sys.d() - sys.c() * &nb;
            (a, nb * faer::Scale(r), nct.transpose() * faer::Scale(r), d)
        }
    };
    sys.rebuild(a, b, c, d)?.with_time_domain(Time::Continuous)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::freqresp;
    use faer::{c64, mat};
    use proptest::prelude::*;
    use testkit::assert_mat_close;
    use testkit::strategies::{random_mat, random_stable, rng};

    fn random_sys(seed: u64, n: usize, m: usize, p: usize) -> Ss {
        let mut r = rng(seed);
        Ss::new(
            random_stable(&mut r, n),
            random_mat(&mut r, n, m),
            random_mat(&mut r, p, n),
            random_mat(&mut r, p, m),
        )
        .unwrap()
    }

    fn close(a: &Ss, b: &Ss, tol: f64) {
        for (x, y) in [(a.a(), b.a()), (a.b(), b.b()), (a.c(), b.c()), (a.d(), b.d())] {
            assert_mat_close(x, y, tol, tol);
        }
    }

    #[test]
    fn first_order_by_hand() {
        // ẋ = −x + u: zoh gives a = e^{−T}, b = 1 − e^{−T}.
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let t = 0.5;
        let gd = c2d(&g, t, Discretization::Zoh).unwrap();
        assert!((gd.b()[(0, 0)] - (1.0 - (-t).exp())).abs() < 1e-15);
        assert_eq!(gd.time(), Time::Discrete { ts: t });
        // foh of an integrator: G_d(z) = T(z+1)/(2(z−1)), i.e. D_d = T/2.
        let i = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let id = c2d(&i, t, Discretization::Foh).unwrap();
        assert!((id.d()[(0, 0)] - t / 2.0).abs() < 1e-15 && (id.b()[(0, 0)] - t).abs() < 1e-15);
        // Errors.
        assert!(matches!(c2d(&gd, t, Discretization::Zoh), Err(SsError::InvalidArgument(_))));
        assert!(matches!(c2d(&g, -1.0, Discretization::Zoh), Err(SsError::BadSampleTime(_))));
        assert!(matches!(d2c(&g, Discretization::Zoh), Err(SsError::InvalidArgument(_))));
        let neg = Ss::new_discrete(mat![[-0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], t).unwrap();
        assert!(matches!(
            d2c(&neg, Discretization::Zoh),
            Err(SsError::NoContinuousEquivalent { .. })
        ));
        let m1 = Ss::new_discrete(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]], t).unwrap();
        assert!(matches!(
            d2c(&m1, Discretization::Tustin { prewarp: None }),
            Err(SsError::NoContinuousEquivalent { .. })
        ));
        let k = Ss::new(mat![[4.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        assert!(matches!(
            c2d(&k, 0.5, Discretization::Tustin { prewarp: None }),
            Err(SsError::NotInvertible(_))
        ));
        assert!(matches!(
            c2d(&g, 0.5, Discretization::Tustin { prewarp: Some(10.0) }),
            Err(SsError::InvalidArgument(_))
        ));
    }

    #[test]
    fn tustin_maps_frequencies() {
        // G_d(e^{jωT}) = G(j k tan(ωT/2)); with pre-warping at ω₀ that is G(jω₀) at ω₀.
        let g = random_sys(3, 4, 2, 2);
        let t = 0.1;
        for prewarp in [None, Some(7.0)] {
            let gd = c2d(&g, t, Discretization::Tustin { prewarp }).unwrap();
            let k = tustin_k(t, prewarp).unwrap();
            for w in [0.3, 7.0, 20.0] {
                let vd = freqresp(&gd, &[w]).unwrap().values.remove(0);
                let vc = crate::freq::evalfr(&g, c64::new(0.0, k * (w * t / 2.0).tan())).unwrap();
                for i in 0..2 {
                    for j in 0..2 {
                        assert!((vd[(i, j)] - vc[(i, j)]).norm() < 1e-12, "ω = {w}");
                    }
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// c2d then d2c returns the model (zoh, foh, tustin with and without pre-warping).
        #[test]
        fn round_trip(seed in any::<u64>(), n in 1usize..6, m in 1usize..3, p in 1usize..3) {
            let g = random_sys(seed, n, m, p);
            for method in [Discretization::Zoh, Discretization::Foh, Discretization::Tustin { prewarp: None }, Discretization::Tustin { prewarp: Some(3.0) }] {
                let gd = c2d(&g, 0.05, method).unwrap();
                let back = d2c(&gd, method).unwrap();
                prop_assert_eq!(back.time(), Time::Continuous);
                close(&back, &g, 1e-9);
            }
        }
    }
}
