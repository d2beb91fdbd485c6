//! Time responses by exact discretization: `lsim`, `step`, `impulse`.
//!
//! Between two samples `t_k` and `t_{k+1} = t_k + h` the input is held constant (zero-order
//! hold) or interpolated linearly (first-order hold); the state then evolves exactly as
//!
//! $$ x_{k+1} = e^{Ah}x_k + \Gamma_0(h)\,u_k + \Gamma_1(h)\,(u_{k+1} - u_k),\qquad
//!    y_k = Cx_k + Du_k, $$
//!
//! with the hold integrals `Γ₀`, `Γ₁` (`Γ₁ = 0` for ZOH) from one block matrix exponential
//! (Van Loan, "Computing integrals involving the matrix exponential", *IEEE TAC* 23(3), 1978;
//! [`linalg::expm::foh`]). Grids may be non-uniform: the discretization is recomputed when the
//! step changes and cached by step (`tol::STEP_MATCH`), so a uniform grid costs one exponential.
//! The result is exact up to rounding for inputs of the assumed shape — no ODE solver error.
//!
//! Discrete models are simulated by their recursion on a grid of spacing `ts`.

use crate::analysis::poles;
use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use crate::tol;
use faer::{Mat, MatRef};

/// How the input behaves between samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Hold {
    /// Constant between samples (`u(t) = u_k` on `[t_k, t_{k+1})`).
    Zoh,
    /// Linear between samples (MATLAB `lsim`'s default "foh", scipy `lsim(interp=True)`).
    #[default]
    Foh,
}

/// Options of [`lsim_with`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct LsimOptions<'a> {
    /// Initial state (length n); `None` for zero.
    pub x0: Option<&'a [f64]>,
    /// Input interpolation between samples (continuous models only).
    pub hold: Hold,
}

/// A simulated response.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeResponse {
    /// Sample times.
    pub t: Vec<f64>,
    /// Outputs, samples × outputs (`y[(k, i)]` = output `i` at `t[k]`).
    pub y: Mat<f64>,
    /// States, samples × states.
    pub x: Mat<f64>,
    /// Number of distinct steps for which a discretization was computed (1 on a uniform grid,
    /// 0 for discrete models).
    pub discretizations: usize,
}

/// One cached discretization for step `h`: `Φ = e^{Ah}`, `Γ₀ − Γ₁`, `Γ₁`.
struct Step {
    h: f64,
    phi: Mat<f64>,
    g0m1: Mat<f64>,
    g1: Mat<f64>,
}

fn check_grid(t: &[f64]) -> Result<()> {
    if t.is_empty() {
        return Err(SsError::InvalidArgument("the time grid is empty".into()));
    }
    if let Some(k) = t.iter().position(|x| !x.is_finite()) {
        return Err(SsError::InvalidArgument(format!("time sample {k} is not finite: {}", t[k])));
    }
    if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(SsError::InvalidArgument(format!(
            "the time grid must increase strictly, but t[{}] = {} ≤ t[{k}] = {}",
            k + 1,
            t[k + 1],
            t[k]
        )));
    }
    Ok(())
}

/// Simulates the response to the input samples `u` (samples × inputs) on the grid `t`, with
/// first-order hold and initial state `x0` (zero when `None`).
///
/// # Errors
/// As [`lsim_with`].
///
/// # Example
/// ```
/// use faer::{Mat, mat};
/// use statespace::{Ss, time::lsim};
/// // ẋ = −x + u with u = 1: y(t) = 1 − e^{−t}.
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let t: Vec<f64> = (0..=10).map(|k| 0.1 * k as f64).collect();
/// let u = Mat::<f64>::from_fn(11, 1, |_, _| 1.0);
/// let r = lsim(&g, u.as_ref(), &t, None).unwrap();
/// assert!((r.y[(10, 0)] - (1.0 - (-1.0f64).exp())).abs() < 1e-14);
/// ```
pub fn lsim(sys: &Ss, u: MatRef<'_, f64>, t: &[f64], x0: Option<&[f64]>) -> Result<TimeResponse> {
    lsim_with(sys, u, t, &LsimOptions { x0, ..Default::default() })
}

/// Simulates the response with explicit options (hold, initial state).
///
/// # Arguments
/// * `u` — samples × inputs, one row per entry of `t`.
/// * `t` — strictly increasing sample times (non-uniform allowed for continuous models;
///   spacing `ts` for discrete models).
///
/// # Errors
/// * [`SsError::Dimension`] when `u` is not `len(t) × m` or `x0` has not `n` entries.
/// * [`SsError::InvalidArgument`] for an empty, non-finite or non-increasing grid, a non-finite
///   input, or a discrete model whose grid spacing is not its sample time.
/// * [`SsError::Linalg`] if a matrix exponential overflows.
pub fn lsim_with(
    sys: &Ss,
    u: MatRef<'_, f64>,
    t: &[f64],
    opts: &LsimOptions<'_>,
) -> Result<TimeResponse> {
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    check_grid(t)?;
    let ns = t.len();
    if u.nrows() != ns || u.ncols() != m {
        return Err(SsError::Dimension(format!(
            "u is {}×{} but must be {ns}×{m} (samples × inputs) for {ns} time samples and {m} inputs",
            u.nrows(),
            u.ncols()
        )));
    }
    linalg::error::check_finite("u", u)?;
    let mut x = Mat::<f64>::zeros(n, 1);
    if let Some(x0) = opts.x0 {
        if x0.len() != n {
            return Err(SsError::Dimension(format!(
                "x0 has {} entries but the model has {n} states",
                x0.len()
            )));
        }
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(SsError::InvalidArgument("x0 has a non-finite entry".into()));
        }
        for i in 0..n {
            x[(i, 0)] = x0[i];
        }
    }
    let mut xs = Mat::<f64>::zeros(ns, n);
    let mut discretizations = 0;
    let mut store = |k: usize, x: &Mat<f64>| {
        for i in 0..n {
            xs[(k, i)] = x[(i, 0)];
        }
    };
    store(0, &x);
    match sys.time() {
        Time::Discrete { ts } => {
            if let Some(k) = t
                .windows(2)
                .position(|w| ((w[1] - w[0]) - ts).abs() > tol::DISCRETE_GRID_MATCH * ts)
            {
                return Err(SsError::InvalidArgument(format!(
                    "a discrete model with ts = {ts} needs a grid of spacing ts, but t[{}] − t[{k}] = {}",
                    k + 1,
                    t[k + 1] - t[k]
                )));
            }
            for k in 0..ns - 1 {
                x = sys.a() * &x + sys.b() * u.row(k).transpose().as_mat();
                store(k + 1, &x);
            }
        }
        Time::Continuous => {
            let mut cache: Vec<Step> = Vec::new();
            let mut last = 0usize;
            for k in 0..ns - 1 {
                let h = t[k + 1] - t[k];
                let hit =
                    if cache.get(last).is_some_and(|s| (s.h - h).abs() <= tol::STEP_MATCH * s.h) {
                        Some(last)
                    } else {
                        cache.iter().position(|s| (s.h - h).abs() <= tol::STEP_MATCH * s.h)
                    };
                let idx = match hit {
                    Some(i) => i,
                    None => {
                        let f = linalg::expm::foh(sys.a(), sys.b(), h)?;
                        let (g0m1, g1) = match opts.hold {
                            Hold::Foh => (&f.gamma0 - &f.gamma1, f.gamma1),
                            Hold::Zoh => (f.gamma0, Mat::zeros(n, m)),
                        };
                        cache.push(Step { h, phi: f.ad, g0m1, g1 });
                        discretizations += 1;
                        cache.len() - 1
                    }
                };
                last = idx;
                let s = &cache[idx];
                x = &s.phi * &x
                    + &s.g0m1 * u.row(k).transpose().as_mat()
                    + &s.g1 * u.row(k + 1).transpose().as_mat();
                store(k + 1, &x);
            }
        }
    }
    let y = &xs * sys.c().transpose() + u * sys.d().transpose();
    debug_assert_eq!(y.ncols(), p);
    Ok(TimeResponse { t: t.to_vec(), y, x: xs, discretizations })
}

/// Smallest number of samples of an automatic grid.
pub const AUTO_MIN_SAMPLES: usize = 200;
/// Largest number of samples of an automatic grid.
pub const AUTO_MAX_SAMPLES: usize = 10_000;
/// Samples per fastest time constant (or per period of the fastest oscillation / 2π) of an
/// automatic grid, before clamping to [`AUTO_MIN_SAMPLES`]…[`AUTO_MAX_SAMPLES`].
pub const AUTO_SAMPLES_PER_TIME_CONSTANT: f64 = 10.0;

/// Final time of an automatic grid without stable dynamics (seconds).
pub const AUTO_DEFAULT_FINAL_TIME: f64 = 10.0;
/// An automatic grid stops after this many time constants of the fastest unstable pole.
pub const AUTO_UNSTABLE_TIME_CONSTANTS: f64 = 5.0;

/// An automatic time grid `0, h, …, T` for step and impulse responses.
///
/// `T` lets the slowest stable mode decay by `exp(−tol::SETTLE_DECAY_TIME_CONSTANTS)`
/// (`T = 7.6 / min |Re λ|` over stable poles); an unstable pole caps it at 5 of its time
/// constants; without dynamics (or only poles at 0) `T = 10`. The step resolves the fastest
/// mode with [`AUTO_SAMPLES_PER_TIME_CONSTANT`] points per `1/|λ|`, clamped to the sample
/// bounds. Discrete models use the step `ts` (poles mapped by `ln z / ts`).
///
/// # Errors
/// As [`poles`](crate::analysis::poles()).
pub fn time_grid(sys: &Ss) -> Result<Vec<f64>> {
    let ts = match sys.time() {
        Time::Discrete { ts } => Some(ts),
        Time::Continuous => None,
    };
    let cont: Vec<faer::c64> = poles(sys)?
        .into_iter()
        .map(|z| match ts {
            Some(ts) => faer::c64::new(z.norm().ln(), z.im.atan2(z.re)) / ts,
            None => z,
        })
        .filter(|z| z.re.is_finite())
        .collect();
    // The crate's one per-pole boundary test, applied to the continuous-time equivalents.
    let stable = |z: &faer::c64| crate::analysis::is_pole_stable(Time::Continuous, *z);
    let unstable =
        |z: &faer::c64| crate::analysis::boundary_distance(Time::Continuous, *z) > tol::STABILITY;
    let slow = cont.iter().filter(|z| stable(z)).map(|z| -z.re).fold(f64::INFINITY, f64::min);
    let mut tf = if slow.is_finite() {
        tol::SETTLE_DECAY_TIME_CONSTANTS / slow
    } else {
        AUTO_DEFAULT_FINAL_TIME
    };
    let fastest_unstable = cont.iter().filter(|z| unstable(z)).map(|z| z.re).fold(0.0, f64::max);
    if fastest_unstable > 0.0 {
        tf = tf.min(AUTO_UNSTABLE_TIME_CONSTANTS / fastest_unstable);
    }
    let fast = cont.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let samples = match ts {
        Some(ts) => ((tf / ts).ceil() as usize).clamp(1, AUTO_MAX_SAMPLES) + 1,
        None => {
            ((tf * fast * AUTO_SAMPLES_PER_TIME_CONSTANT).ceil() as usize)
                .clamp(AUTO_MIN_SAMPLES, AUTO_MAX_SAMPLES)
                + 1
        }
    };
    let h = match ts {
        Some(ts) => ts,
        None => tf / (samples - 1) as f64,
    };
    Ok((0..samples).map(|k| k as f64 * h).collect())
}

/// Step responses, one per input: input `j` is 1 from `t = 0` on, the others 0, `x0 = 0`.
///
/// # Arguments
/// * `t` — the grid, or `None` for [`time_grid`].
///
/// # Errors
/// As [`lsim_with`] and [`time_grid`].
pub fn step(sys: &Ss, t: Option<&[f64]>) -> Result<Vec<TimeResponse>> {
    let grid = match t {
        Some(t) => t.to_vec(),
        None => time_grid(sys)?,
    };
    (0..sys.ninputs())
        .map(|j| {
            let u = Mat::<f64>::from_fn(grid.len(), sys.ninputs(), |_, c| f64::from(c == j));
            lsim(sys, u.as_ref(), &grid, None)
        })
        .collect()
}

/// Impulse responses, one per input.
///
/// Continuous: the response to `δ(t)` on input `j`, i.e. the free response from
/// `x(0⁺) = B e_j` (`y = C e^{At} B e_j`; the `D δ(t)` term is omitted, as in MATLAB).
/// Discrete: the response to a pulse of height `1/ts` at `k = 0` (unit area, as MATLAB and
/// python-control).
///
/// # Errors
/// As [`step`].
pub fn impulse(sys: &Ss, t: Option<&[f64]>) -> Result<Vec<TimeResponse>> {
    let grid = match t {
        Some(t) => t.to_vec(),
        None => time_grid(sys)?,
    };
    let (n, m) = (sys.nstates(), sys.ninputs());
    (0..m)
        .map(|j| match sys.time() {
            Time::Continuous => {
                let x0: Vec<f64> = (0..n).map(|i| sys.b()[(i, j)]).collect();
                let u = Mat::<f64>::zeros(grid.len(), m);
                let mut r = lsim(sys, u.as_ref(), &grid, Some(&x0))?;
                // y = C x only (no D u term: u = 0 already).
                r.y = &r.x * sys.c().transpose();
                Ok(r)
            }
            Time::Discrete { ts } => {
                let u = Mat::<f64>::from_fn(grid.len(), m, |k, c| {
                    if k == 0 && c == j { 1.0 / ts } else { 0.0 }
                });
                lsim(sys, u.as_ref(), &grid, None)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::dcgain;
    use faer::mat;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, random_stable, rng};

    #[test]
    fn sine_through_first_order_is_exact() {
        // ẏ = −a y + a u, u = sin(ωt), y(0) = 0:
        // y = a/(a²+ω²)·(a sin ωt − ω cos ωt + ω e^{−at}).
        let (a, w) = (2.0, 3.0);
        let g = Ss::new(mat![[-a]], mat![[a]], mat![[1.0]], mat![[0.0]]).unwrap();
        // Fine grid: FOH interpolation error of the sine is O(h²); compare with a tolerance for it.
        let t: Vec<f64> = (0..=4000).map(|k| k as f64 * 1e-3).collect();
        let u = Mat::<f64>::from_fn(t.len(), 1, |k, _| (w * t[k]).sin());
        let r = lsim(&g, u.as_ref(), &t, None).unwrap();
        for (k, &tk) in t.iter().enumerate() {
            let exact = a / (a * a + w * w)
                * (a * (w * tk).sin() - w * (w * tk).cos() + w * (-a * tk).exp());
            assert!((r.y[(k, 0)] - exact).abs() < 1e-6, "t = {tk}: {} vs {exact}", r.y[(k, 0)]);
        }
        assert_eq!(r.discretizations, 1);
        // A linear input is reproduced exactly by FOH even on a coarse, non-uniform grid:
        // u = t → y = t − 1/a + e^{−at}/a.
        let t = [0.0, 0.3, 0.35, 1.0, 2.5, 2.6];
        let u = Mat::<f64>::from_fn(t.len(), 1, |k, _| t[k]);
        let r = lsim(&g, u.as_ref(), &t, None).unwrap();
        for (k, &tk) in t.iter().enumerate() {
            let exact = tk - 1.0 / a + (-a * tk).exp() / a;
            assert!((r.y[(k, 0)] - exact).abs() < 1e-14);
        }
        assert_eq!(r.discretizations, 5);
        // ZOH: a staircase input; with u = 1 constant it equals FOH.
        let u = Mat::<f64>::from_fn(t.len(), 1, |_, _| 1.0);
        let rz = lsim_with(&g, u.as_ref(), &t, &LsimOptions { hold: Hold::Zoh, x0: None }).unwrap();
        let rf = lsim(&g, u.as_ref(), &t, None).unwrap();
        testkit::assert_mat_close(rz.y.as_ref(), rf.y.as_ref(), 1e-15, 0.0);
    }

    #[test]
    fn bad_arguments() {
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let u = Mat::<f64>::zeros(3, 1);
        assert!(matches!(lsim(&g, u.as_ref(), &[0.0, 1.0], None), Err(SsError::Dimension(_))));
        assert!(matches!(
            lsim(&g, u.as_ref(), &[0.0, 1.0, 1.0], None),
            Err(SsError::InvalidArgument(_))
        ));
        assert!(matches!(
            lsim(&g, u.as_ref(), &[0.0, 1.0, 2.0], Some(&[1.0, 2.0])),
            Err(SsError::Dimension(_))
        ));
        assert!(matches!(
            lsim(&g, Mat::<f64>::zeros(0, 1).as_ref(), &[], None),
            Err(SsError::InvalidArgument(_))
        ));
        let gd = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        assert!(matches!(
            lsim(&gd, u.as_ref(), &[0.0, 0.1, 0.3], None),
            Err(SsError::InvalidArgument(_))
        ));
    }

    #[test]
    fn discrete_and_impulse() {
        // y_{k+1} = 0.5 y_k + u_k: step → 2(1 − 0.5^k).
        let gd = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        let r = &step(&gd, None).unwrap()[0];
        for k in 0..10 {
            assert!((r.y[(k, 0)] - 2.0 * (1.0 - 0.5f64.powi(k as i32))).abs() < 1e-14);
        }
        assert!((r.t[1] - 0.1).abs() < 1e-15);
        // Continuous impulse of 1/(s+1): e^{−t}.
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[5.0]]).unwrap();
        let r = &impulse(&g, Some(&[0.0, 0.5, 1.0])).unwrap()[0];
        assert!((r.y[(0, 0)] - 1.0).abs() < 1e-15 && (r.y[(2, 0)] - (-1.0f64).exp()).abs() < 1e-14);
        // Auto grid reaches 7.6 time constants of the slowest pole.
        let g2 = Ss::new(
            mat![[-0.5, 0.0], [0.0, -20.0]],
            mat![[1.0], [1.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        let t = time_grid(&g2).unwrap();
        assert!((t.last().unwrap() - 7.6 / 0.5).abs() < 1e-9 && t.len() > AUTO_MIN_SAMPLES);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// The step response of a stable system settles at the DC gain.
        #[test]
        fn step_final_value_is_dc_gain(seed in any::<u64>(), n in 1usize..6, m in 1usize..3, p in 1usize..3) {
            let mut r = rng(seed);
            let g = Ss::new(random_stable(&mut r, n), random_mat(&mut r, n, m), random_mat(&mut r, p, n), random_mat(&mut r, p, m)).unwrap();
            let k = dcgain(&g).unwrap();
            let resp = step(&g, None).unwrap();
            for (j, rj) in resp.iter().enumerate() {
                let last = rj.y.nrows() - 1;
                for i in 0..p {
                    let scale = 1.0 + k.norm_l2();
                    prop_assert!((rj.y[(last, i)] - k[(i, j)]).abs() <= 2e-3 * scale, "output {i} input {j}: {} vs {}", rj.y[(last, i)], k[(i, j)]);
                }
            }
        }
    }
}
