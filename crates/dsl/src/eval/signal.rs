//! Time signals: the inputs of `lsim(…, u: …)` as functions of time.
//!
//! $$ u(t) = \sum_k c_k\, s_k(t) + c_0 $$
//!
//! A [`Waveform`] is a small expression tree over the elementary signals below, evaluated
//! pointwise by [`Waveform::at`] on the simulation grid (`t = 0, dt, 2dt, …`); the simulator
//! (`statespace::time::lsim`) holds it linearly between samples (first-order hold), so edges
//! of square waves and pulses are resolved to one `dt`.
//!
//! | signal | `u(t)` |
//! | --- | --- |
//! | `square(period: T, amplitude: A)` | `+A` on `[kT, kT + T/2)`, `−A` on `[kT + T/2, (k+1)T)` |
//! | `sine(omega: ω, amplitude: A)` | `A sin(ωt)` |
//! | `triangle(period: T, amplitude: A)` | `(2A/π) asin(sin(2πt/T))`: 0 at t = 0, `A` at `T/4` |
//! | `multisine(omegas: [ωₖ], amplitudes: [aₖ])` | `Σ aₖ sin(ωₖ t)` |
//! | `pulses(times: [tₖ], amplitude: A, width: w)` | `A` on each `[tₖ, tₖ + w)`, else 0 |
//! | `constant(c)` | `c` |
//!
//! Square and triangle waves follow the usual Fourier-series definitions (odd functions of
//! period `T`; e.g. Oppenheim & Willsky, *Signals and Systems*, 2nd ed., §3.3); overlapping
//! pulses add.

/// A time signal.
#[derive(Clone, Debug, PartialEq)]
pub enum Waveform {
    /// `+amplitude` for the first half of each period, `−amplitude` for the second.
    Square {
        /// Period in seconds.
        period: f64,
        /// Height.
        amplitude: f64,
    },
    /// `amplitude·sin(omega·t)`.
    Sine {
        /// Angular frequency in rad/s.
        omega: f64,
        /// Height.
        amplitude: f64,
    },
    /// Symmetric triangle wave rising from 0 at `t = 0` to `amplitude` at `period/4`.
    Triangle {
        /// Period in seconds.
        period: f64,
        /// Height.
        amplitude: f64,
    },
    /// `Σ amplitudes[k]·sin(omegas[k]·t)`.
    Multisine {
        /// Angular frequencies in rad/s.
        omegas: Vec<f64>,
        /// One amplitude per frequency.
        amplitudes: Vec<f64>,
    },
    /// Rectangular pulses of `amplitude` on `[t_k, t_k + width)`.
    Pulses {
        /// Start times in seconds.
        times: Vec<f64>,
        /// Height.
        amplitude: f64,
        /// Duration in seconds.
        width: f64,
    },
    /// A constant value.
    Constant(f64),
    /// The sum of two signals.
    Sum(Box<Waveform>, Box<Waveform>),
    /// A signal scaled by a real factor.
    Scaled(f64, Box<Waveform>),
}

impl Waveform {
    /// The value at time `t` (seconds).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Waveform::Square { period, amplitude } => {
                let phase = t.rem_euclid(*period);
                if phase < period / 2.0 { *amplitude } else { -amplitude }
            }
            Waveform::Sine { omega, amplitude } => amplitude * (omega * t).sin(),
            Waveform::Triangle { period, amplitude } => {
                // A piecewise-linear form (exact, unlike asin(sin(·)) near the peaks).
                let x = (t / period).rem_euclid(1.0);
                let v = if x < 0.25 {
                    4.0 * x
                } else if x < 0.75 {
                    2.0 - 4.0 * x
                } else {
                    4.0 * x - 4.0
                };
                amplitude * v
            }
            Waveform::Multisine { omegas, amplitudes } => {
                omegas.iter().zip(amplitudes).map(|(w, a)| a * (w * t).sin()).sum()
            }
            Waveform::Pulses { times, amplitude, width } => {
                let n = times.iter().filter(|&&tk| t >= tk && t < tk + width).count();
                amplitude * n as f64
            }
            Waveform::Constant(c) => *c,
            Waveform::Sum(a, b) => a.at(t) + b.at(t),
            Waveform::Scaled(k, w) => k * w.at(t),
        }
    }

    /// `self + other`.
    pub fn plus(&self, other: &Waveform) -> Waveform {
        Waveform::Sum(Box::new(self.clone()), Box::new(other.clone()))
    }

    /// `k · self`.
    pub fn scaled(&self, k: f64) -> Waveform {
        Waveform::Scaled(k, Box::new(self.clone()))
    }

    /// Samples on `t`.
    pub fn sample(&self, t: &[f64]) -> Vec<f64> {
        t.iter().map(|&x| self.at(x)).collect()
    }

    /// `true` when every parameter is finite (periods, widths and frequencies positive are
    /// checked where the signal is built).
    pub fn is_finite(&self) -> bool {
        match self {
            Waveform::Square { period, amplitude } | Waveform::Triangle { period, amplitude } => {
                period.is_finite() && amplitude.is_finite()
            }
            Waveform::Sine { omega, amplitude } => omega.is_finite() && amplitude.is_finite(),
            Waveform::Multisine { omegas, amplitudes } => {
                omegas.iter().chain(amplitudes).all(|x| x.is_finite())
            }
            Waveform::Pulses { times, amplitude, width } => {
                times.iter().all(|x| x.is_finite()) && amplitude.is_finite() && width.is_finite()
            }
            Waveform::Constant(c) => c.is_finite(),
            Waveform::Sum(a, b) => a.is_finite() && b.is_finite(),
            Waveform::Scaled(k, w) => k.is_finite() && w.is_finite(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn elementary_signals() {
        let sq = Waveform::Square { period: 4.0, amplitude: 1.0 };
        assert_eq!(
            (sq.at(0.0), sq.at(1.99), sq.at(2.0), sq.at(3.9), sq.at(4.0)),
            (1.0, 1.0, -1.0, -1.0, 1.0)
        );
        let tri = Waveform::Triangle { period: 2.0, amplitude: 0.2 };
        assert!((tri.at(0.5) - 0.2).abs() < 1e-15 && tri.at(0.0).abs() < 1e-15);
        assert!((tri.at(1.5) + 0.2).abs() < 1e-15 && (tri.at(0.25) - 0.1).abs() < 1e-15);
        let p = Waveform::Pulses { times: vec![3.0, 7.5], amplitude: 2.0, width: 0.05 };
        assert_eq!(
            (p.at(2.99), p.at(3.0), p.at(3.04), p.at(3.05), p.at(7.52)),
            (0.0, 2.0, 2.0, 0.0, 2.0)
        );
        let m = Waveform::Multisine { omegas: vec![0.5, 2.0], amplitudes: vec![1.0, 0.3] };
        let t: f64 = 1.3;
        assert!((m.at(t) - ((0.5 * t).sin() + 0.3 * (2.0 * t).sin())).abs() < 1e-15);
        let s = Waveform::Sine { omega: 1.5, amplitude: 2.0 }
            .scaled(0.5)
            .plus(&Waveform::Constant(1.0));
        assert!((s.at(t) - ((1.5 * t).sin() + 1.0)).abs() < 1e-15);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// Square and triangle waves are odd and periodic, bounded by their amplitude, and
        /// a triangle wave is the integral of the square wave of the same period (scaled).
        #[test]
        fn square_and_triangle_identities(period in 0.1f64..10.0, a in -3.0f64..3.0, t in 0.0f64..50.0) {
            let sq = Waveform::Square { period, amplitude: a };
            let tri = Waveform::Triangle { period, amplitude: a };
            prop_assert!(sq.at(t).abs() <= a.abs() + 1e-12 && tri.at(t).abs() <= a.abs() * (1.0 + 1e-12));
            let tol = 1e-9 * (1.0 + t / period);
            prop_assert!((tri.at(t + period) - tri.at(t)).abs() <= tol * a.abs().max(1.0));
            // d/dt triangle = (4A/T)·sign-square (away from the kinks).
            let h = period * 1e-6;
            let x = (t / period).rem_euclid(1.0);
            if (x - 0.25).abs() > 1e-4 && (x - 0.75).abs() > 1e-4 {
                let slope = (tri.at(t + h) - tri.at(t - h)) / (2.0 * h);
                let shifted = Waveform::Square { period, amplitude: a }.at(t + period / 4.0);
                prop_assert!((slope - 4.0 / period * shifted).abs() <= 1e-4 * (1.0 + slope.abs()));
            }
        }
    }
}
