//! Step-response characteristics (MATLAB `stepinfo`): rise time, settling time, overshoot,
//! undershoot, peak.
//!
//! With `y₀ = y(t₀)`, final value `y_f` and the normalized response `e(t) = (y(t) − y₀)/(y_f − y₀)`:
//! * rise time — from the first time `e` reaches `rise.0` (10 %) to the first time it reaches
//!   `rise.1` (90 %), linearly interpolated between samples;
//! * settling time — the time after which `|e(t) − 1| ≤ settling_band` (2 %) for good, i.e. the
//!   interpolated instant the response last enters the band (measured from `t₀`); NaN when the
//!   last sample is still outside;
//! * overshoot — `100 · max(0, max e − 1)` %, undershoot — `100 · max(0, −min e)` %;
//! * peak — `max |y|` and its first time.
//!
//! The band is relative to the step size `|y_f − y₀|`, as in MATLAB's `stepinfo(y, t)`
//! (`SettlingTimeThreshold` = 2 %, `RiseTimeLimits` = [10 %, 90 %]).

use crate::error::{Result, SsError};
use crate::time::lsim::TimeResponse;

/// Definitions used by [`stepinfo`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfoOptions {
    /// Settling band as a fraction of the step size (default 0.02).
    pub settling_band: f64,
    /// Rise-time limits as fractions of the step size (default `(0.1, 0.9)`).
    pub rise: (f64, f64),
    /// Final value; `None` takes the last sample (pass the DC gain for a response that is not
    /// yet settled).
    pub final_value: Option<f64>,
}

impl Default for StepInfoOptions {
    fn default() -> Self {
        StepInfoOptions { settling_band: 0.02, rise: (0.1, 0.9), final_value: None }
    }
}

/// Step-response characteristics of one output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepInfo {
    /// Rise time (s) between the two rise limits; NaN if never reached.
    pub rise_time: f64,
    /// Settling time (s) into the settling band, from `t₀`; NaN if not settled by the last sample.
    pub settling_time: f64,
    /// Overshoot in percent of the step size.
    pub overshoot: f64,
    /// Undershoot in percent of the step size.
    pub undershoot: f64,
    /// Peak absolute value `max |y|`.
    pub peak: f64,
    /// Time of the peak.
    pub peak_time: f64,
    /// Final value used.
    pub final_value: f64,
}

/// First interpolated time where `e` reaches `level` (upward crossing), NaN if never.
fn first_reach(t: &[f64], e: &[f64], level: f64) -> f64 {
    if e[0] >= level {
        return t[0];
    }
    for k in 1..e.len() {
        if e[k] >= level {
            let (ea, eb) = (e[k - 1], e[k]);
            return t[k - 1] + (t[k] - t[k - 1]) * (level - ea) / (eb - ea);
        }
    }
    f64::NAN
}

/// Step characteristics of the samples `y` on the grid `t` (same length).
///
/// # Errors
/// [`SsError::InvalidArgument`] when the lengths differ, the data are empty or not finite,
/// or the options are out of range (band ≤ 0, rise limits not `0 ≤ lo < hi ≤ 1`).
pub fn stepinfo(t: &[f64], y: &[f64], opts: &StepInfoOptions) -> Result<StepInfo> {
    if t.len() != y.len() || t.is_empty() {
        return Err(SsError::InvalidArgument(format!(
            "stepinfo needs equal, non-zero numbers of times and values; got {} and {}",
            t.len(),
            y.len()
        )));
    }
    if t.iter().chain(y.iter()).any(|v| !v.is_finite()) {
        return Err(SsError::InvalidArgument("stepinfo: times and values must be finite".into()));
    }
    let (lo, hi) = opts.rise;
    if !(opts.settling_band > 0.0 && 0.0 <= lo && lo < hi && hi <= 1.0) {
        return Err(SsError::InvalidArgument(format!(
            "stepinfo: need settling band > 0 and 0 ≤ rise.0 < rise.1 ≤ 1, got band {} and rise {:?}",
            opts.settling_band, opts.rise
        )));
    }
    let n = y.len();
    let yf = opts.final_value.unwrap_or(y[n - 1]);
    let y0 = y[0];
    let (mut peak, mut peak_time) = (y[0].abs(), t[0]);
    for k in 1..n {
        if y[k].abs() > peak {
            peak = y[k].abs();
            peak_time = t[k];
        }
    }
    let step = yf - y0;
    if step == 0.0 {
        return Ok(StepInfo {
            rise_time: f64::NAN,
            settling_time: f64::NAN,
            overshoot: 0.0,
            undershoot: 0.0,
            peak,
            peak_time,
            final_value: yf,
        });
    }
    let e: Vec<f64> = y.iter().map(|v| (v - y0) / step).collect();
    let rise_time = first_reach(t, &e, hi) - first_reach(t, &e, lo);
    let emax = e.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let emin = e.iter().copied().fold(f64::INFINITY, f64::min);
    let band = opts.settling_band;
    let outside = |k: usize| (e[k] - 1.0).abs() > band;
    let settling_time = match (0..n).rev().find(|&k| outside(k)) {
        None => 0.0,
        Some(k) if k == n - 1 => f64::NAN,
        Some(k) => {
            // Interpolate where |e − 1| crosses the band between samples k and k+1.
            let (da, db) = ((e[k] - 1.0).abs(), (e[k + 1] - 1.0).abs());
            let frac = if da > db { (da - band) / (da - db) } else { 0.0 };
            t[k] + (t[k + 1] - t[k]) * frac - t[0]
        }
    };
    Ok(StepInfo {
        rise_time,
        settling_time,
        overshoot: 100.0 * (emax - 1.0).max(0.0),
        undershoot: 100.0 * (-emin).max(0.0),
        peak,
        peak_time,
        final_value: yf,
    })
}

/// [`stepinfo`] of every output of a simulated response.
///
/// # Errors
/// As [`stepinfo`].
pub fn stepinfo_response(r: &TimeResponse, opts: &StepInfoOptions) -> Result<Vec<StepInfo>> {
    (0..r.y.ncols())
        .map(|i| {
            let y: Vec<f64> = (0..r.y.nrows()).map(|k| r.y[(k, i)]).collect();
            stepinfo(&r.t, &y, opts)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Ss;
    use crate::time::{linspace, step};
    use faer::mat;

    #[test]
    fn first_order_characteristics() {
        // 1 − e^{−t}: rise time ln 9, settling (2 %) ln 50, no overshoot.
        let t = linspace(0.0, 20.0, 200_001);
        let y: Vec<f64> = t.iter().map(|x| 1.0 - (-x).exp()).collect();
        let s = stepinfo(&t, &y, &StepInfoOptions { final_value: Some(1.0), ..Default::default() })
            .unwrap();
        assert!((s.rise_time - 9f64.ln()).abs() < 1e-6);
        assert!((s.settling_time - 50f64.ln()).abs() < 1e-6);
        assert_eq!(s.overshoot, 0.0);
        assert!((s.peak - y[y.len() - 1]).abs() < 1e-15);
    }

    #[test]
    fn second_order_overshoot() {
        // ζ = 0.3: overshoot 100·exp(−πζ/√(1−ζ²)) %, peak time π/(ω_n√(1−ζ²)).
        let (z, wn) = (0.3f64, 2.0);
        let g = Ss::new(
            mat![[0.0, 1.0], [-wn * wn, -2.0 * z * wn]],
            mat![[0.0], [wn * wn]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        let t = linspace(0.0, 30.0, 30_001);
        let r = &step(&g, Some(&t)).unwrap()[0];
        let s =
            stepinfo_response(r, &StepInfoOptions { final_value: Some(1.0), ..Default::default() })
                .unwrap()[0];
        let wd = wn * (1.0 - z * z).sqrt();
        assert!(
            (s.overshoot - 100.0 * (-std::f64::consts::PI * z / (1.0 - z * z).sqrt()).exp()).abs()
                < 1e-3
        );
        assert!((s.peak_time - std::f64::consts::PI / wd).abs() < 2e-3);
        assert!(s.settling_time > 0.0 && s.settling_time < 30.0 && s.rise_time > 0.0);
        assert!(s.undershoot == 0.0);
    }

    #[test]
    fn degenerate_and_bad_input() {
        assert!(stepinfo(&[0.0, 1.0], &[1.0], &StepInfoOptions::default()).is_err());
        assert!(stepinfo(&[0.0, 1.0], &[0.0, f64::NAN], &StepInfoOptions::default()).is_err());
        assert!(
            stepinfo(
                &[0.0, 1.0],
                &[0.0, 1.0],
                &StepInfoOptions { rise: (0.9, 0.1), ..Default::default() }
            )
            .is_err()
        );
        let s = stepinfo(&[0.0, 1.0], &[2.0, 2.0], &StepInfoOptions::default()).unwrap();
        assert!(s.rise_time.is_nan() && s.peak == 2.0);
        // Not settled at the end.
        let s = stepinfo(
            &[0.0, 1.0, 2.0],
            &[0.0, 2.0, 0.5],
            &StepInfoOptions { final_value: Some(1.0), ..Default::default() },
        )
        .unwrap();
        assert!(s.settling_time.is_nan() && (s.overshoot - 100.0).abs() < 1e-12);
    }
}
