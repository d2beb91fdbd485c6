//! Spectral factorisation of a fitted magnitude-squared ratio and a balanced-section
//! realization of the stable, minimum-phase factor:
//!
//! $$\frac{N(\omega^2)}{M(\omega^2)} = |D(j\omega)|^2,\qquad
//!   D(s) = k\,\frac{\prod_i (s - z_i)}{\prod_i (s - p_i)},\ \operatorname{Re} z_i, \operatorname{Re} p_i < 0.$$
//!
//! # Method
//! A polynomial N(x) > 0 on x ≥ 0 factors as `N(x) = a_r ∏ (x − x_i)`; with x = −s² each
//! root gives the pair `s = ±√(−x_i)`, and `|jω − s_i|² |jω + s_i|²`-symmetry shows
//! `N(ω²) = a_r ∏ |jω − s_i|²` for the left-half-plane choice of each pair (the classical
//! spectral factorisation of a scalar para-Hermitian polynomial, Youla 1961, IRE Trans.
//! Inf. Theory 7(3)). Factoring in x halves the degree of the root problem compared with
//! N(−s²). D is realized as a cascade of first- and second-order biproper sections, zeros
//! and poles sorted by natural frequency and paired section by section; each second-order
//! section is in a scaled companion form with entries of the size of its natural
//! frequency, which keeps the realization well conditioned when the roots span decades
//! (unlike one companion form of the whole polynomial).

use super::log_chebyshev::roots_ascending;
use crate::error::DscaleError;
use crate::tol;
use faer::{Mat, c64};
use statespace::Ss;
use statespace::interconnect::series;

/// The stable, minimum-phase factor: zeros, poles (rad/s) and high-frequency gain.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Factor {
    pub(crate) zeros: Vec<c64>,
    pub(crate) poles: Vec<c64>,
    pub(crate) gain: f64,
}

/// Left-half-plane roots in s (unscaled, rad/s) of the polynomial `c(x̃)`, x̃ = (ω/ω_c)².
fn lhp_roots(c: &[f64], omega_c: f64, order: usize) -> Result<Vec<c64>, DscaleError> {
    let mut out = Vec::new();
    for x in roots_ascending(c)? {
        // s̃ = ±√(−x̃); principal root has Re ≥ 0, take its negative.
        let s = -(-x).sqrt() * omega_c;
        if s.re >= -tol::FIT_AXIS_ROOT * s.norm() * 0.5 {
            return Err(DscaleError::FitAxisRoot { order, root: format!("{s}") });
        }
        // Clean the imaginary part of (numerically) real roots, so conjugates pair exactly.
        let s = if s.im.abs() <= tol::FIT_AXIS_ROOT * s.norm() { c64::new(s.re, 0.0) } else { s };
        out.push(s);
    }
    Ok(out)
}

/// The spectral factor of `N/M` (ascending coefficients in the scaled x, same degree),
/// with the magnitude scale `g` of the data put back (`|D|² = g² N/M`).
pub(crate) fn factor(
    num: &[f64],
    den: &[f64],
    omega_c: f64,
    g: f64,
) -> Result<Factor, DscaleError> {
    let order = num.len() - 1;
    let zeros = lhp_roots(num, omega_c, order)?;
    let poles = lhp_roots(den, omega_c, order)?;
    // Leading coefficients carry the high-frequency gain (ω_c factors cancel: same degree).
    let (an, am) = (lead(num), lead(den));
    let gain = g * (an / am).sqrt();
    Ok(Factor { zeros, poles, gain })
}

fn lead(c: &[f64]) -> f64 {
    c.iter().rev().copied().find(|v| *v != 0.0).unwrap_or(0.0)
}

/// Real monic factors (ascending: `[c0, c1]` for s + c0, `[c0, c1, 1]` for s² + c1 s + c0)
/// of a conjugate-closed root set, complex pairs and pairs of real roots as quadratics
/// and at most one linear factor, sorted by natural frequency.
fn real_factors(roots: &[c64]) -> (Vec<[f64; 2]>, Option<f64>) {
    let mut reals: Vec<f64> = roots.iter().filter(|z| z.im == 0.0).map(|z| z.re).collect();
    reals.sort_by(|a, b| b.total_cmp(a)); // −0.1, −1, −10: increasing |root|
    let mut quads: Vec<[f64; 2]> =
        roots.iter().filter(|z| z.im > 0.0).map(|z| [z.norm_sqr(), -2.0 * z.re]).collect();
    let mut it = reals.chunks_exact(2);
    for pair in &mut it {
        quads.push([pair[0] * pair[1], -(pair[0] + pair[1])]);
    }
    let linear = it.remainder().first().map(|r| -r);
    quads.sort_by(|a, b| a[0].total_cmp(&b[0]));
    (quads, linear)
}

/// `(s² + β₁s + β₀)/(s² + α₁s + α₀)` in the scaled companion form
/// `A = [[0, ω_n], [−ω_n, −α₁]]`, `B = [0; 1]`, `C = [(β₀ − α₀)/ω_n, β₁ − α₁]`, `D = 1`
/// with ω_n = √α₀.
fn quad_section(num: [f64; 2], den: [f64; 2]) -> Result<Ss, DscaleError> {
    let wn = den[0].sqrt();
    let a = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 1) => wn,
        (1, 0) => -wn,
        (1, 1) => -den[1],
        _ => 0.0,
    });
    let b = Mat::from_fn(2, 1, |i, _| if i == 1 { 1.0 } else { 0.0 });
    let c =
        Mat::from_fn(1, 2, |_, j| if j == 0 { (num[0] - den[0]) / wn } else { num[1] - den[1] });
    Ok(Ss::new(a, b, c, Mat::from_fn(1, 1, |_, _| 1.0))?)
}

/// `(s + β₀)/(s + α₀)` as `A = −α₀`, `B = 1`, `C = β₀ − α₀`, `D = 1`.
fn linear_section(num: f64, den: f64) -> Result<Ss, DscaleError> {
    let one = |v: f64| Mat::from_fn(1, 1, |_, _| v);
    Ok(Ss::new(one(-den), one(1.0), one(num - den), one(1.0))?)
}

/// The cascade realization `k ∏ sections` of `k ∏(s − zᵢ)/∏(s − pᵢ)` (as many zeros as
/// poles, both conjugate-closed).
pub(crate) fn realize(zeros: &[c64], poles: &[c64], gain: f64) -> Result<Ss, DscaleError> {
    let (zq, zl) = real_factors(zeros);
    let (pq, pl) = real_factors(poles);
    let mut sections = Vec::new();
    // Both sides have ⌊r/2⌋ quadratics (complex pairs and pairs of reals) and a linear
    // factor iff r is odd, since the number of real roots has the parity of r.
    for (n, d) in zq.iter().zip(&pq) {
        sections.push(quad_section(*n, *d)?);
    }
    if let (Some(n), Some(d)) = (zl, pl) {
        sections.push(linear_section(n, d)?);
    }
    let k = Ss::gain(Mat::from_fn(1, 1, |_, _| gain));
    let mut sys = k;
    for s in &sections {
        sys = series(&sys, s)?;
    }
    Ok(sys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use statespace::freq::freqresp;

    #[test]
    fn cascade_matches_the_zero_pole_gain_form() {
        let z = [c64::new(-1.0, 2.0), c64::new(-1.0, -2.0), c64::new(-30.0, 0.0)];
        let p = [c64::new(-0.1, 0.0), c64::new(-5.0, 0.0), c64::new(-100.0, 0.0)];
        let sys = realize(&z, &p, 2.5).unwrap();
        assert_eq!(sys.nstates(), 3);
        let w = [0.01, 1.0, 7.0, 300.0];
        let r = freqresp(&sys, &w).unwrap();
        for (k, &wk) in w.iter().enumerate() {
            let s = c64::new(0.0, wk);
            let mut v = c64::new(2.5, 0.0);
            for (zi, pi) in z.iter().zip(&p) {
                v = v * (s - zi) / (s - pi);
            }
            let got = r.values[k][(0, 0)];
            assert!((got - v).norm() <= 1e-12 * v.norm(), "{wk}: {got} vs {v}");
        }
    }

    #[test]
    fn factor_of_a_square_recovers_left_half_plane_roots() {
        // |(s + 2)/(s + 1)|² = (x + 4)/(x + 1), x = ω².
        let f = factor(&[4.0, 1.0], &[1.0, 1.0], 1.0, 1.0).unwrap();
        assert!((f.zeros[0] - c64::new(-2.0, 0.0)).norm() < 1e-12);
        assert!((f.poles[0] - c64::new(-1.0, 0.0)).norm() < 1e-12);
        assert!((f.gain - 1.0).abs() < 1e-14);
        // A root on the axis: N(x) = x − 1 vanishes at ω = 1.
        assert!(matches!(
            factor(&[-1.0, 1.0], &[1.0, 1.0], 1.0, 1.0),
            Err(DscaleError::FitAxisRoot { .. })
        ));
    }
}
