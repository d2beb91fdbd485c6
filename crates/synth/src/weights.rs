//! `makeweight`: stable weighting functions with a monotonic gain profile.
//!
//! First order (MATLAB `makeweight(dc, [freq, mag], hf)`):
//! $$ W(s) = \frac{h\,s + a\,d}{s + a}, \qquad
//!    a = \omega\sqrt{\frac{m^2 - h^2}{d^2 - m^2}}, $$
//! so that `W(0) = d`, `W(∞) = h` and `|W(jω)| = m`. Order `N` (MATLAB's fifth argument,
//! "poles and zeros in a Butterworth pattern"): poles on the circle of radius `a` and zeros on
//! the circle of radius `a·(d/h)^{1/N}`, both at the left-half-plane Butterworth angles
//! `θ_k = π/2 + (2k − 1)π/(2N)`, and gain `h`:
//! $$ |W(j\omega)|^2 = \frac{d^2 a^{2N} + h^2 \omega^{2N}}{a^{2N} + \omega^{2N}}, \qquad
//!    a = \omega_m \Big(\frac{m^2 - h^2}{d^2 - m^2}\Big)^{1/(2N)}. $$
//! For `N = 1` this is the first-order weight; the gain passes from `d` to `h` over about
//! `1/N` of the decades the first-order weight needs.
//!
//! Reference: MathWorks, Robust Control Toolbox, `makeweight` ("weighting function with
//! monotonic gain profile"); S. Butterworth, "On the theory of filter amplifiers", *Wireless
//! Engineer* 7 (1930) (the pole pattern). The realization is a cascade of first- and
//! second-order sections in controllable canonical form.

use faer::Mat;
use statespace::Ss;

use crate::error::{Result, SynthError};

/// A continuous-time weight `W` with `W(0) = dc`, `W(∞) = hf` and `|W(j·crossover)| = 1`
/// (MATLAB `makeweight(dc, wc, hf)`, and `makeweight(dc, wc, hf, 0, order)` for `order > 1`).
///
/// # Arguments
///
/// `dc`, `hf` — nonnegative gains on opposite sides of 1; `crossover` — the frequency
/// (rad/s, positive) where the gain is 1; `order` — number of poles (≥ 1).
///
/// # Errors
///
/// [`SynthError::InvalidArgument`] for non-finite or negative gains, a non-positive frequency,
/// `order = 0`, or gains that do not bracket 1.
///
/// # Example
///
/// ```
/// // MATLAB: makeweight(100, 10, 0.1) = (0.1 s + 9.95)/(s + 0.0995).
/// let w = synth::makeweight(100.0, 10.0, 0.1, 1)?;
/// assert!((w.a()[(0, 0)] + 0.0995037190209989).abs() < 1e-12);
/// assert!((w.d()[(0, 0)] - 0.1).abs() < 1e-15);
/// # Ok::<(), synth::SynthError>(())
/// ```
pub fn makeweight(dc: f64, crossover: f64, hf: f64, order: usize) -> Result<Ss> {
    makeweight_at(dc, crossover, 1.0, hf, order)
}

/// A continuous-time weight with `W(0) = dc`, `W(∞) = hf` and `|W(j·freq)| = mag` (MATLAB
/// `makeweight(dc, [freq, mag], hf, 0, order)`); see the module documentation for the form.
///
/// # Errors
///
/// [`SynthError::InvalidArgument`] when an argument is not finite, `dc` or `hf` is negative,
/// `freq ≤ 0`, `mag ≤ 0`, `order = 0`, or `mag` is not strictly between `dc` and `hf`.
pub fn makeweight_at(dc: f64, freq: f64, mag: f64, hf: f64, order: usize) -> Result<Ss> {
    let bad = |what, detail: String| Err(SynthError::InvalidArgument { what, detail });
    for (what, v) in [("dc", dc), ("freq", freq), ("mag", mag), ("hf", hf)] {
        if !v.is_finite() {
            return bad(what, format!("must be finite, got {v}"));
        }
    }
    if dc < 0.0 || hf < 0.0 {
        return bad("dc/hf", format!("gains must be nonnegative, got dc = {dc}, hf = {hf}"));
    }
    if freq <= 0.0 {
        return bad("freq", format!("must be positive, got {freq}"));
    }
    if mag <= 0.0 {
        return bad("mag", format!("must be positive, got {mag}"));
    }
    if order == 0 {
        return bad("order", "must be at least 1".into());
    }
    let ratio = (mag * mag - hf * hf) / (dc * dc - mag * mag);
    if !(ratio > 0.0 && ratio.is_finite()) {
        return bad(
            "mag",
            format!("|W(j·freq)| = {mag} must lie strictly between dc = {dc} and hf = {hf}"),
        );
    }
    let nn = order as f64;
    let a = freq * ratio.powf(0.5 / nn);
    // Per pole: numerator α s − a β e^{jθ}, denominator s − a e^{jθ}, α = hf^{1/N}, β = dc^{1/N}.
    let alpha = hf.powf(1.0 / nn);
    let beta = dc.powf(1.0 / nn);
    let theta = |k: usize| {
        std::f64::consts::FRAC_PI_2 + (2 * k - 1) as f64 * std::f64::consts::PI / (2.0 * nn)
    };
    let mut sections: Vec<Ss> = Vec::new();
    for k in 1..=order / 2 {
        let c = theta(k).cos();
        // (α²s² − 2αaβ cosθ s + a²β²) / (s² − 2a cosθ s + a²)
        let (n2, n1, n0) = (alpha * alpha, -2.0 * alpha * a * beta * c, a * a * beta * beta);
        let (d1, d0) = (-2.0 * a * c, a * a);
        sections.push(Ss::new(
            faer::mat![[0.0, 1.0], [-d0, -d1]],
            faer::mat![[0.0], [1.0]],
            faer::mat![[n0 - n2 * d0, n1 - n2 * d1]],
            faer::mat![[n2]],
        )?);
    }
    if order % 2 == 1 {
        // θ = π: (α s + a β)/(s + a) = α + (aβ − aα)/(s + a).
        sections.push(Ss::new(
            faer::mat![[-a]],
            faer::mat![[1.0]],
            faer::mat![[a * beta - a * alpha]],
            faer::mat![[alpha]],
        )?);
    }
    let mut w = Ss::gain(Mat::from_fn(1, 1, |_, _| 1.0));
    for s in &sections {
        w = statespace::interconnect::series(&w, s)?;
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;
    use statespace::freq::evalfr;

    fn gain(w: &Ss, omega: f64) -> f64 {
        evalfr(w, c64::new(0.0, omega)).unwrap()[(0, 0)].norm()
    }

    #[test]
    fn matlab_first_order_example() {
        // makeweight(100, 10, 0.1) = (0.1 s + 9.95)/(s + 0.0995) (MathWorks answer 1947288).
        let w = makeweight(100.0, 10.0, 0.1, 1).unwrap();
        let s = c64::new(0.3, 2.0);
        let h = evalfr(&w, s).unwrap()[(0, 0)];
        let a = 10.0 * (0.99f64 / 9999.0).sqrt();
        let expected = (s * 0.1 + 100.0 * a) / (s + a);
        assert!((h - expected).norm() < 1e-12 * expected.norm());
        assert!((a - 0.0995).abs() < 1e-4);
    }

    #[test]
    fn constraints_hold_for_every_order() {
        for order in 1..=6 {
            for &(dc, freq, mag, hf) in &[
                (100.0, 10.0, 1.0, 0.1),
                (0.01, 3.0, 1.0, 50.0),
                (0.0, 1.0, 0.5, 2.0),
                (4.0, 2.0, 1.0, 0.0),
            ] {
                let w = makeweight_at(dc, freq, mag, hf, order).unwrap();
                assert_eq!(w.nstates(), order);
                let dcg = statespace::analysis::dcgain(&w).unwrap()[(0, 0)];
                assert!((dcg - dc).abs() <= 1e-10 * dc.max(1.0), "order {order}: W(0) = {dcg}");
                assert!((w.d()[(0, 0)] - hf).abs() <= 1e-12 * hf.max(1.0));
                assert!((gain(&w, freq) - mag).abs() <= 1e-10 * mag, "order {order}");
                assert!(statespace::analysis::is_stable(&w).unwrap());
                // Monotonic gain profile between the two asymptotes.
                let grid = statespace::freq::logspace(-3.0, 3.0, 61);
                let g: Vec<f64> = grid.iter().map(|&om| gain(&w, om * freq)).collect();
                let increasing = hf > dc;
                for pair in g.windows(2) {
                    let slack = 1e-9 * pair[0].max(pair[1]) + 1e-12 * dc.max(hf);
                    let ok = if increasing {
                        pair[1] >= pair[0] - slack
                    } else {
                        pair[1] <= pair[0] + slack
                    };
                    assert!(
                        ok,
                        "order {order} ({dc}, {freq}, {mag}, {hf}): not monotonic: {pair:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn higher_order_is_steeper() {
        let w1 = makeweight(100.0, 1.0, 0.01, 1).unwrap();
        let w3 = makeweight(100.0, 1.0, 0.01, 3).unwrap();
        // One decade below crossover the 3rd-order weight is closer to its DC gain.
        assert!(gain(&w3, 0.1) > gain(&w1, 0.1));
        assert!(gain(&w3, 10.0) < gain(&w1, 10.0));
    }

    #[test]
    fn bad_arguments_are_rejected() {
        for (dc, f, m, hf, n) in [
            (100.0, 1.0, 1.0, 0.1, 0),
            (100.0, 0.0, 1.0, 0.1, 1),
            (100.0, 1.0, 0.0, 0.1, 1),
            (-1.0, 1.0, 1.0, 0.1, 1),
            (2.0, 1.0, 1.0, 3.0, 1),
            (0.5, 1.0, 1.0, 0.1, 1),
            (f64::NAN, 1.0, 1.0, 0.1, 1),
        ] {
            let e = makeweight_at(dc, f, m, hf, n).unwrap_err();
            assert!(matches!(e, SynthError::InvalidArgument { .. }), "{e}");
        }
    }
}
