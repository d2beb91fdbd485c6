//! Discretization of a controller for a fixed sample time, with a report on its quality.
//!
//! $$ K(s) \xrightarrow{\text{c2d}} K_d(z),\qquad
//!    e(\omega) = \frac{\bar\sigma\big(K_d(e^{j\omega t_s}) - K(j\omega)\big)}{\bar\sigma\big(K(j\omega)\big)},
//!    \quad 0 < \omega < \pi/t_s $$
//!
//! * The conversion is `statespace::time::c2d` (zero-order hold: `A_d = e^{A t_s}`, Van Loan's
//!   block exponential; Tustin `s = k(z−1)/(z+1)`, `k = 2/t_s` or `ω₀/tan(ω₀t_s/2)` when
//!   pre-warped at `ω₀`).
//! * Sample-time check: the Nyquist frequency `ω_N = π/t_s` against the magnitude of the
//!   controller's fastest pole, `ω_N ≥ margin·|λ|_max` (default margin
//!   [`tol::NYQUIST_MARGIN`]: Franklin, Powell & Workman, *Digital Control of Dynamic
//!   Systems*, 3rd ed., §11.4, sample at ≥ 20× the bandwidth).
//! * Deviation over frequency, on a logarithmic grid from [`tol::LOW_FREQUENCY_DECADES`]
//!   decades below the slowest non-zero pole up to [`tol::NYQUIST_GRID_FRACTION`]`·ω_N`:
//!   `e(ω)` above compares the implemented controller with the design at the same physical
//!   frequency (what the loop sees); the *Tustin-mapped* error `e_w(ω)` compares
//!   `K_d(e^{jωt_s})` with `K(jω_c)` at the bilinear image `ω_c = k·tan(ωt_s/2)` of `ω`, i.e.
//!   it removes the frequency warping that a Tustin discretization introduces by
//!   construction: it is zero up to rounding for Tustin, and for ZOH it isolates the hold's
//!   phase lag and the aliasing of fast poles. Points where `K` or `K_d` has a pole on the
//!   grid are skipped and counted.

use faer::{Mat, c64};
use statespace::Ss;
use statespace::analysis::poles;
use statespace::freq::{HessenbergRealization, logspace};
use statespace::time::{Discretization, c2d};

use crate::error::{ExportError, Result};
use crate::tol;

/// Options of [`discretize`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscretizeOptions {
    /// Discretization method (ZOH, Tustin with optional pre-warping, FOH).
    pub method: Discretization,
    /// Margin factor of the sample-time check (`0.0` → [`tol::NYQUIST_MARGIN`]).
    pub nyquist_margin: f64,
    /// Points of the deviation sweep (`0` → [`tol::FREQUENCY_POINTS`]).
    pub frequency_points: usize,
}

impl Default for DiscretizeOptions {
    fn default() -> Self {
        DiscretizeOptions { method: Discretization::Zoh, nyquist_margin: 0.0, frequency_points: 0 }
    }
}

/// The discretized controller and what the discretization did to it.
#[derive(Debug, Clone)]
pub struct DiscretizationReport {
    /// The discrete controller `K_d` (same signal names).
    pub discrete: Ss,
    /// Sample time in seconds.
    pub ts: f64,
    /// The method used.
    pub method: Discretization,
    /// Poles of `K_d` (the `z` plane).
    pub poles: Vec<c64>,
    /// Poles of the continuous controller (the `s` plane).
    pub continuous_poles: Vec<c64>,
    /// Nyquist frequency `π/ts` in rad/s.
    pub nyquist: f64,
    /// Magnitude of the fastest continuous pole `max |λ|` in rad/s (0 without poles).
    pub fastest_pole: f64,
    /// `nyquist / fastest_pole` (∞ without non-zero poles).
    pub nyquist_ratio: f64,
    /// The margin factor the check used.
    pub margin: f64,
    /// `nyquist_ratio ≥ margin`.
    pub sample_time_ok: bool,
    /// Frequency grid of the deviation sweep (rad/s).
    pub omega: Vec<f64>,
    /// `e(ω)` on the grid (NaN at skipped points).
    pub relative_error: Vec<f64>,
    /// Tustin-mapped `e_w(ω)` on the grid (NaN at skipped points).
    pub relative_error_warped: Vec<f64>,
    /// `max e(ω)`.
    pub max_relative_error: f64,
    /// Frequency of `max e(ω)`.
    pub worst_frequency: f64,
    /// `max e_w(ω)`.
    pub max_relative_error_warped: f64,
    /// Edge of the controller's working band, `nyquist / margin` (rad/s).
    pub band_edge: f64,
    /// `max e(ω)` over `ω ≤ band_edge`: the deviation where the controller is meant to act
    /// (near Nyquist every hold deviates by construction).
    pub max_relative_error_in_band: f64,
    /// Grid points skipped because a pole lies on them.
    pub skipped_points: usize,
    /// Human-readable warnings (coarse sample time, unstable controller, poles close to
    /// `z = 1` for single precision, pre-warping and aliasing issues).
    pub warnings: Vec<String>,
}

/// The bilinear constant `k` of `s = k(z−1)/(z+1)` for the Tustin-mapped comparison: that of
/// the method when it is Tustin, else the plain `2/ts`.
fn bilinear_k(method: Discretization, ts: f64) -> f64 {
    match method {
        Discretization::Tustin { prewarp: Some(w) } => w / (w * ts / 2.0).tan(),
        _ => 2.0 / ts,
    }
}

fn sigma_max(m: &Mat<c64>) -> Result<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(0.0);
    }
    if m.nrows() == 1 && m.ncols() == 1 {
        return Ok(m[(0, 0)].norm());
    }
    let sv = m.singular_values().map_err(|_| {
        ExportError::Linalg(linalg::LinalgError::NoConvergence {
            what: "SVD (discretization report)",
            iterations: 0,
        })
    })?;
    Ok(sv.iter().copied().fold(0.0, f64::max))
}

/// Discretizes the continuous controller `k` at sample time `ts` and reports on the result.
///
/// # Arguments
/// * `k` — continuous-time controller.
/// * `ts` — sample time in seconds (finite, positive).
/// * `opts` — method, margin factor, sweep size.
///
/// # Errors
/// * [`ExportError::Ss`] from `c2d` (discrete `k`, bad `ts`, pre-warp frequency outside
///   `(0, π/ts)`, Tustin with a pole at `s = k`).
/// * [`ExportError::InvalidOption`] for a negative or non-finite margin factor.
///
/// # Method
/// See the module documentation.
///
/// # Example
/// ```
/// use faer::mat;
/// use export::{discretize, DiscretizeOptions};
/// let k = statespace::Ss::new(mat![[-10.0]], mat![[10.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let r = discretize(&k, 1e-3, &DiscretizeOptions::default()).unwrap();
/// assert!(r.sample_time_ok && r.warnings.is_empty());
/// assert!((r.poles[0].re - (-10.0e-3f64).exp()).abs() < 1e-14);
/// // Accurate far below Nyquist; the hold's half-sample lag dominates near it.
/// assert!(r.relative_error[0] < 1e-3 && r.max_relative_error > 0.5);
/// ```
#[doc(alias = "c2d")]
pub fn discretize(k: &Ss, ts: f64, opts: &DiscretizeOptions) -> Result<DiscretizationReport> {
    let margin = if opts.nyquist_margin == 0.0 { tol::NYQUIST_MARGIN } else { opts.nyquist_margin };
    if !(margin.is_finite() && margin > 0.0) {
        return Err(ExportError::InvalidOption(format!(
            "the Nyquist margin factor must be finite and positive, got {}",
            opts.nyquist_margin
        )));
    }
    let npts =
        if opts.frequency_points == 0 { tol::FREQUENCY_POINTS } else { opts.frequency_points };
    let kd = c2d(k, ts, opts.method)?;
    let pd = poles(&kd)?;
    let pc = poles(k)?;
    let nyquist = std::f64::consts::PI / ts;
    let fastest = pc.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let nyquist_ratio = if fastest > 0.0 { nyquist / fastest } else { f64::INFINITY };
    let sample_time_ok = nyquist_ratio >= margin;
    let mut warnings = Vec::new();
    if !sample_time_ok {
        warnings.push(format!(
            "sample time {ts} s is too coarse: the Nyquist frequency π/ts = {nyquist:.4e} rad/s is only {nyquist_ratio:.3}× the fastest controller pole |λ| = {fastest:.4e} rad/s (want ≥ {margin}×, i.e. ts ≤ {:.4e} s)",
            std::f64::consts::PI / (margin * fastest)
        ));
    }
    if let Some(z) = pc.iter().find(|z| z.re > 0.0) {
        warnings.push(format!(
            "the continuous controller is unstable (pole {z}): the implementation must start from a known state and stay in closed loop"
        ));
    }
    if let Some(z) = pc.iter().find(|z| z.norm() * ts > std::f64::consts::PI) {
        warnings.push(format!(
            "pole {z} lies beyond the Nyquist frequency (|λ|·ts = {:.3} > π): it aliases under ZOH and is compressed by Tustin",
            z.norm() * ts
        ));
    }
    if let Some(z) =
        pd.iter().filter(|z| z.norm() < 1.0).find(|z| 1.0 - z.norm() < tol::FLOAT_POLE_PROXIMITY)
    {
        warnings.push(format!(
            "discrete pole {z} has 1 − |z| = {:.3e}: in single precision (float) its coefficient rounding changes the low-frequency gain by ≈ {:.1e} relative; prefer double",
            1.0 - z.norm(),
            f64::from(f32::EPSILON) / (1.0 - z.norm())
        ));
    }
    // Frequency grid.
    let slowest = pc
        .iter()
        .map(|z| z.norm())
        .filter(|&r| r > tol::EPS * fastest.max(1.0))
        .fold(f64::INFINITY, f64::min);
    let hi = tol::NYQUIST_GRID_FRACTION * nyquist;
    let lo = slowest.min(nyquist) / 10f64.powf(tol::LOW_FREQUENCY_DECADES);
    let omega = if npts == 1 { vec![hi] } else { logspace(lo.log10(), hi.log10(), npts) };
    let hc = HessenbergRealization::new(k)?;
    let hd = HessenbergRealization::new(&kd)?;
    let kb = bilinear_k(opts.method, ts);
    let mut err = vec![f64::NAN; omega.len()];
    let mut err_w = vec![f64::NAN; omega.len()];
    let mut num = vec![f64::NAN; omega.len()];
    let mut num_w = vec![f64::NAN; omega.len()];
    let mut den = vec![f64::NAN; omega.len()];
    let mut den_w = vec![f64::NAN; omega.len()];
    let mut skipped = 0;
    for (i, &w) in omega.iter().enumerate() {
        let z = c64::new((w * ts).cos(), (w * ts).sin());
        let (Ok(gd), Ok(gc), Ok(gw)) = (
            hd.evaluate(z),
            hc.evaluate(c64::new(0.0, w)),
            hc.evaluate(c64::new(0.0, kb * (w * ts / 2.0).tan())),
        ) else {
            skipped += 1;
            continue;
        };
        num[i] = sigma_max(&(&gd - &gc))?;
        den[i] = sigma_max(&gc)?;
        num_w[i] = sigma_max(&(&gd - &gw))?;
        den_w[i] = sigma_max(&gw)?;
    }
    let peak = den.iter().copied().filter(|x| x.is_finite()).fold(0.0, f64::max);
    let peak_w = den_w.iter().copied().filter(|x| x.is_finite()).fold(0.0, f64::max);
    let (mut max_e, mut worst, mut max_w) = (0.0_f64, f64::NAN, 0.0_f64);
    let band_edge = nyquist / margin;
    let mut max_band = 0.0_f64;
    for i in 0..omega.len() {
        if !num[i].is_finite() {
            continue;
        }
        let floor = tol::RELATIVE_ERROR_FLOOR * peak;
        let e = if den[i].max(floor) > 0.0 { num[i] / den[i].max(floor) } else { num[i] };
        let floor_w = tol::RELATIVE_ERROR_FLOOR * peak_w;
        let ew =
            if den_w[i].max(floor_w) > 0.0 { num_w[i] / den_w[i].max(floor_w) } else { num_w[i] };
        err[i] = e;
        err_w[i] = ew;
        if e > max_e || worst.is_nan() {
            max_e = max_e.max(e);
            worst = omega[i];
        }
        max_w = max_w.max(ew);
        if omega[i] <= band_edge {
            max_band = max_band.max(e);
        }
    }
    Ok(DiscretizationReport {
        discrete: kd,
        ts,
        method: opts.method,
        poles: pd,
        continuous_poles: pc,
        nyquist,
        fastest_pole: fastest,
        nyquist_ratio,
        margin,
        sample_time_ok,
        omega,
        relative_error: err,
        relative_error_warped: err_w,
        max_relative_error: max_e,
        worst_frequency: worst,
        max_relative_error_warped: max_w,
        band_edge,
        max_relative_error_in_band: max_band,
        skipped_points: skipped,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    fn lag(p: f64) -> Ss {
        Ss::new(mat![[-p]], mat![[p]], mat![[1.0]], mat![[0.0]]).unwrap()
    }

    #[test]
    fn tustin_has_no_warped_error_and_zoh_has_some() {
        let k = Ss::new(
            mat![[0.0, 1.0], [-100.0, -2.0]],
            mat![[0.0], [100.0]],
            mat![[1.0, 0.1]],
            mat![[0.5]],
        )
        .unwrap();
        let opts = DiscretizeOptions {
            method: Discretization::Tustin { prewarp: Some(10.0) },
            ..Default::default()
        };
        let t = discretize(&k, 0.01, &opts).unwrap();
        assert!(t.max_relative_error_warped < 1e-10, "{}", t.max_relative_error_warped);
        // Pre-warped at ω = 10: exact there, so the unwarped error is small near 10 rad/s.
        let i = t.omega.iter().position(|&w| w > 10.0).unwrap();
        assert!(t.relative_error[i] < 0.05);
        let z = discretize(&k, 0.01, &DiscretizeOptions::default()).unwrap();
        assert!(z.max_relative_error_warped > 1e-3);
        assert!(z.max_relative_error > 1e-3);
        assert_eq!(z.skipped_points, 0);
    }

    #[test]
    fn coarse_sample_time_is_flagged() {
        let r = discretize(&lag(100.0), 0.01, &DiscretizeOptions::default()).unwrap();
        assert!(!r.sample_time_ok);
        assert!((r.nyquist_ratio - std::f64::consts::PI).abs() < 1e-12);
        assert!(r.warnings.iter().any(|w| w.contains("too coarse")));
        let fine = discretize(&lag(100.0), 1e-4, &DiscretizeOptions::default()).unwrap();
        assert!(fine.sample_time_ok);
        assert!(fine.max_relative_error < r.max_relative_error);
        // The ZOH's half-sample lag at the band edge is ω·ts/2 = π/(2·margin) ≈ 0.157 rad.
        let lag = std::f64::consts::PI / (2.0 * fine.margin);
        assert!(
            (fine.max_relative_error_in_band - lag).abs() < 0.02,
            "{}",
            fine.max_relative_error_in_band
        );
        assert!(fine.max_relative_error_in_band <= fine.max_relative_error);
    }

    #[test]
    fn float_warning_for_slow_pole() {
        let r = discretize(&lag(0.01), 1e-3, &DiscretizeOptions::default()).unwrap();
        assert!(r.warnings.iter().any(|w| w.contains("single precision")), "{:?}", r.warnings);
    }

    #[test]
    fn bad_arguments() {
        let k = lag(1.0);
        assert!(matches!(
            discretize(&k, -1.0, &DiscretizeOptions::default()),
            Err(ExportError::Ss(_))
        ));
        let bad = DiscretizeOptions { nyquist_margin: -2.0, ..Default::default() };
        assert!(matches!(discretize(&k, 0.1, &bad), Err(ExportError::InvalidOption(_))));
        let kd = c2d(&k, 0.1, Discretization::Zoh).unwrap();
        assert!(matches!(
            discretize(&kd, 0.1, &DiscretizeOptions::default()),
            Err(ExportError::Ss(_))
        ));
        let prewarp = DiscretizeOptions {
            method: Discretization::Tustin { prewarp: Some(100.0) },
            ..Default::default()
        };
        assert!(discretize(&k, 0.1, &prewarp).is_err());
    }
}
