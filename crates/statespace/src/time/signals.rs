//! Test-signal generators for [`lsim`](crate::time::lsim()): each [`Signal`] is a function of
//! time, sampled on a grid by [`Signal::sample`]; [`input_matrix`] stacks several into the
//! samples × inputs matrix that `lsim` takes.
//!
//! Periodic waveforms follow the usual definitions (MATLAB `gensig`, scipy `signal.square` /
//! `signal.sawtooth`): period `P`, amplitude `A`, phase `f = frac(t/P)`.

use crate::error::{Result, SsError};
use faer::Mat;

/// A scalar input signal `u(t)`.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// `u(t) = value`.
    Constant(f64),
    /// `u(t) = amplitude` for `t ≥ at`, 0 before.
    Step {
        /// Switching time.
        at: f64,
        /// Height.
        amplitude: f64,
    },
    /// `u(t) = amplitude · sin(omega·t + phase)`.
    Sine {
        /// Amplitude.
        amplitude: f64,
        /// Angular frequency (rad/s).
        omega: f64,
        /// Phase (rad).
        phase: f64,
    },
    /// `Σ_i a_i sin(ω_i t + φ_i)` over `(a_i, ω_i, φ_i)`.
    SumOfSines(Vec<(f64, f64, f64)>),
    /// `+A` for `f < duty`, `−A` otherwise (`duty ∈ [0, 1]`, 0.5 for a symmetric square wave).
    Square {
        /// Amplitude `A`.
        amplitude: f64,
        /// Period `P` (s).
        period: f64,
        /// Fraction of the period at `+A`.
        duty: f64,
    },
    /// Rising ramp from `−A` to `+A` over each period: `A(2f − 1)`.
    Sawtooth {
        /// Amplitude `A`.
        amplitude: f64,
        /// Period `P` (s).
        period: f64,
    },
    /// `−A` at the start of each period, `+A` at mid-period, linear in between: `A(1 − 4|f − ½|)`.
    Triangle {
        /// Amplitude `A`.
        amplitude: f64,
        /// Period `P` (s).
        period: f64,
    },
    /// Rectangular pulse of height `amplitude` on `[start, start + width)`: with
    /// `amplitude = 1/width` an impulse-like unit-area pulse.
    Pulse {
        /// Start time.
        start: f64,
        /// Duration.
        width: f64,
        /// Height.
        amplitude: f64,
    },
    /// Periodic pulses: height `amplitude` for `f·P < width`, 0 otherwise.
    PulseTrain {
        /// Height.
        amplitude: f64,
        /// Period `P` (s).
        period: f64,
        /// Duration of each pulse (s).
        width: f64,
    },
    /// Linear interpolation of samples `(t_k, v_k)`; constant before the first and after the
    /// last sample. Build with [`Signal::from_samples`], which checks the samples.
    Samples {
        /// Strictly increasing sample times.
        t: Vec<f64>,
        /// Values, one per time.
        values: Vec<f64>,
    },
}

fn frac(x: f64) -> f64 {
    x - x.floor()
}

impl Signal {
    /// A signal interpolating the given samples.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] when the lengths differ, the list is empty, a value is not
    /// finite or the times do not increase strictly.
    pub fn from_samples(t: Vec<f64>, values: Vec<f64>) -> Result<Signal> {
        if t.len() != values.len() || t.is_empty() {
            return Err(SsError::InvalidArgument(format!(
                "signal samples need equal, non-zero numbers of times and values; got {} and {}",
                t.len(),
                values.len()
            )));
        }
        if t.iter().chain(values.iter()).any(|v| !v.is_finite()) {
            return Err(SsError::InvalidArgument("signal samples must be finite".into()));
        }
        if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
            return Err(SsError::InvalidArgument(format!(
                "signal sample times must increase strictly (t[{}] ≤ t[{k}])",
                k + 1
            )));
        }
        Ok(Signal::Samples { t, values })
    }

    /// `u(t)`. Periodic signals with a non-positive period evaluate to 0.
    pub fn eval(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Step { at, amplitude } => {
                if t >= *at {
                    *amplitude
                } else {
                    0.0
                }
            }
            Signal::Sine { amplitude, omega, phase } => amplitude * (omega * t + phase).sin(),
            Signal::SumOfSines(terms) => terms.iter().map(|(a, w, p)| a * (w * t + p).sin()).sum(),
            Signal::Square { amplitude, period, duty } => {
                periodic(*period, t, |f| if f < *duty { *amplitude } else { -amplitude })
            }
            Signal::Sawtooth { amplitude, period } => {
                periodic(*period, t, |f| amplitude * (2.0 * f - 1.0))
            }
            Signal::Triangle { amplitude, period } => {
                periodic(*period, t, |f| amplitude * (1.0 - 4.0 * (f - 0.5).abs()))
            }
            Signal::Pulse { start, width, amplitude } => {
                if t >= *start && t < start + width {
                    *amplitude
                } else {
                    0.0
                }
            }
            Signal::PulseTrain { amplitude, period, width } => {
                periodic(*period, t, |f| if f * period < *width { *amplitude } else { 0.0 })
            }
            Signal::Samples { t: ts, values } => interpolate(ts, values, t),
        }
    }

    /// `u(t_k)` for every `t_k` of the grid.
    pub fn sample(&self, t: &[f64]) -> Vec<f64> {
        t.iter().map(|&x| self.eval(x)).collect()
    }
}

fn periodic(period: f64, t: f64, f: impl Fn(f64) -> f64) -> f64 {
    if period > 0.0 { f(frac(t / period)) } else { 0.0 }
}

fn interpolate(ts: &[f64], vs: &[f64], t: f64) -> f64 {
    let (Some(&t0), Some(&tn)) = (ts.first(), ts.last()) else {
        return 0.0;
    };
    if t <= t0 {
        return vs[0];
    }
    if t >= tn {
        return vs[vs.len() - 1];
    }
    // First index with ts[k] > t (k ≥ 1 here).
    let k = ts.partition_point(|&x| x <= t).clamp(1, ts.len() - 1);
    let (ta, tb, va, vb) = (ts[k - 1], ts[k], vs[k - 1], vs[k]);
    if tb > ta { va + (vb - va) * (t - ta) / (tb - ta) } else { va }
}

/// `n` equally spaced points from `t0` to `t1` inclusive (`n = 1` gives `[t0]`).
pub fn linspace(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![t0],
        _ => (0..n).map(|k| t0 + (t1 - t0) * k as f64 / (n - 1) as f64).collect(),
    }
}

/// The samples × inputs matrix of several signals on a grid (column `j` is `signals[j]`).
pub fn input_matrix(signals: &[Signal], t: &[f64]) -> Mat<f64> {
    Mat::from_fn(t.len(), signals.len(), |k, j| signals[j].eval(t[k]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn waveforms() {
        let sq = Signal::Square { amplitude: 2.0, period: 1.0, duty: 0.25 };
        assert_eq!(sq.sample(&[0.0, 0.2, 0.3, 1.1, 1.9]), vec![2.0, 2.0, -2.0, 2.0, -2.0]);
        let saw = Signal::Sawtooth { amplitude: 1.0, period: 2.0 };
        assert!((saw.eval(0.5) + 0.5).abs() < 1e-15 && (saw.eval(3.0) - 0.0).abs() < 1e-15);
        let tri = Signal::Triangle { amplitude: 1.0, period: 4.0 };
        assert_eq!(tri.sample(&[0.0, 1.0, 2.0, 3.0]), vec![-1.0, 0.0, 1.0, 0.0]);
        let s = Signal::SumOfSines(vec![(1.0, 1.0, 0.0), (0.5, 2.0, std::f64::consts::FRAC_PI_2)]);
        assert!((s.eval(0.0) - 0.5).abs() < 1e-15);
        let p = Signal::Pulse { start: 1.0, width: 0.5, amplitude: 2.0 };
        assert_eq!(p.sample(&[0.9, 1.0, 1.49, 1.5]), vec![0.0, 2.0, 2.0, 0.0]);
        let pt = Signal::PulseTrain { amplitude: 1.0, period: 1.0, width: 0.1 };
        assert_eq!(pt.sample(&[0.05, 0.5, 1.05]), vec![1.0, 0.0, 1.0]);
        assert_eq!(Signal::Step { at: 1.0, amplitude: 3.0 }.sample(&[0.0, 1.0]), vec![0.0, 3.0]);
        assert_eq!(Signal::Square { amplitude: 1.0, period: 0.0, duty: 0.5 }.eval(1.0), 0.0);
    }

    #[test]
    fn samples_and_grids() {
        let s = Signal::from_samples(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 0.0]).unwrap();
        assert_eq!(s.sample(&[-1.0, 0.5, 2.0, 5.0]), vec![0.0, 1.0, 1.0, 0.0]);
        assert!(Signal::from_samples(vec![0.0, 0.0], vec![1.0, 2.0]).is_err());
        assert!(Signal::from_samples(vec![0.0], vec![1.0, 2.0]).is_err());
        assert!(Signal::from_samples(vec![], vec![]).is_err());
        let t = linspace(0.0, 1.0, 5);
        assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        let u = input_matrix(
            &[Signal::Constant(1.0), Signal::Sine { amplitude: 1.0, omega: 1.0, phase: 0.0 }],
            &t,
        );
        assert_eq!((u.nrows(), u.ncols()), (5, 2));
        assert!((u[(4, 1)] - 1f64.sin()).abs() < 1e-15);
    }
}
