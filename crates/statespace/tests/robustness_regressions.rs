//! Regressions for robustness bugs reported against `statespace`, each pinned by the case that
//! exposed it, plus the property tests that generalise them.
//!
//! * `tf_to_ss` + `minreal` on the degree-12 closed loop `n·d/(d·(d ± n))` of the robot
//!   joint model `g = 1.2/(s² + 10 s + 1/16)` with the paper's eq.-27 controller
//!   `k = −30(s + 28.6)(s² + 2.5 s + 1.8)/((s + 5.2)(s + 0.5)(s² + 10.5 s + 116.2))`
//!   (`n/d = g·k`) kept 1 (resp. 0) states instead of 6. Cause: the controller canonical form of
//!   a high-degree polynomial has entries from 1 (the shift) to ~10⁸ (the coefficients), and the
//!   staircase's rank tolerance `√ε·‖A‖_F` exceeded the unit couplings. Fixed by equilibrating
//!   the system matrix (SLICOT `TB01ID`) before the staircase.
//! * `hinfnorm` returned ∞ for stable models with a slow pole (`−10⁻⁶`, Skogestad &
//!   Postlethwaite's `W_P = 0.5(10s + 1)/(10s + 10⁻⁵)`) next to fast ones. Causes: the stability
//!   verdict was relative to `‖A‖_F` instead of to each pole, and a frequency point declared a
//!   pole by the Hessenberg LU (pivot below `n·ε·‖A‖`) was evaluated as `+∞`.

use faer::{Mat, c64, mat};
use proptest::prelude::*;
use rand::Rng;
use statespace::analysis::poles;
use statespace::convert::tf_to_ss;
use statespace::freq::evalfr;
use statespace::minreal::minreal;
use statespace::norm::hinfnorm;
use statespace::{Poly, Ss, Tf};
use testkit::strategies::{random_orthogonal, rng};

fn poly(c: &[f64]) -> Poly {
    Poly::new(c.to_vec())
}

fn siso_resp(sys: &Ss, s: c64) -> c64 {
    evalfr(sys, s).unwrap()[(0, 0)]
}

fn ratio(num: &Poly, den: &Poly, s: c64) -> c64 {
    num.eval(s) / den.eval(s)
}

/// `(n, d)` with `n/d = g·k`: the robot joint `g = 1.2/(s² + 10 s + 1/16)` times the paper's
/// eq.-27 controller `k = −30(s + 28.6)(s² + 2.5 s + 1.8)/((s + 5.2)(s + 0.5)(s² + 10.5 s + 116.2))`.
fn eq27_open_loop() -> (Poly, Poly) {
    let (ng, dg) = (poly(&[1.2]), poly(&[1.0, 10.0, 1.0 / 16.0]));
    let nk = &(&poly(&[1.0, 28.6]) * &poly(&[1.0, 2.5, 1.8])) * -30.0;
    let dk = &(&poly(&[1.0, 5.2]) * &poly(&[1.0, 0.5])) * &poly(&[1.0, 10.5, 116.2]);
    (&ng * &nk, &dg * &dk)
}

/// Regression (robot.mu eq.-27 loop, reported by the dsl engineer): the closed loop formed
/// with the open-loop denominator twice, `n·d/(d·(d ± n))`, is of degree 12 with the exact
/// common factor `d` (degree 6): its minimal realization has 6 states, and its poles are the
/// roots of `d ± n`.
#[test]
fn closed_loop_with_redundant_factor_keeps_six_states() {
    let (n, d) = eq27_open_loop();
    for sign in [1.0, -1.0] {
        let char_poly = &d + &n.scale(sign);
        let tf = Tf::siso(&n * &d, &d * &char_poly).unwrap();
        let ss = tf_to_ss(&tf).unwrap();
        assert_eq!(ss.nstates(), 6, "sign {sign}");
        // Same response as the cancelled ratio n/(d ± n).
        for w in [0.0, 0.05, 0.7, 3.0, 11.0, 60.0] {
            let s = c64::new(0.0, w);
            let want = ratio(&n, &char_poly, s);
            let got = siso_resp(&ss, s);
            assert!((got - want).norm() <= 1e-8 * (1.0 + want.norm()), "ω = {w}: {got} vs {want}");
        }
        // Poles: the roots of d ± n.
        let mut got = poles(&ss).unwrap();
        let mut want = char_poly.roots().unwrap();
        let key = |z: &c64| (z.re, z.im);
        got.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
        want.sort_by(|a, b| key(a).partial_cmp(&key(b)).unwrap());
        for (a, b) in got.iter().zip(&want) {
            assert!((a - b).norm() <= 1e-6 * (1.0 + b.norm()), "{got:?} vs {want:?}");
        }
    }
}

/// Controller canonical form `(A, e₁, c, 0)` of the strictly proper `num/den` (monic `den`).
fn controller_form(num: &Poly, den: &Poly) -> Ss {
    let n = den.degree();
    let (dc, nc) = (den.coeffs_padded(n + 1), num.coeffs_padded(n + 1));
    let a = Mat::from_fn(n, n, |i, j| {
        if i == 0 {
            -dc[j + 1]
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let b = Mat::from_fn(n, 1, |i, _| if i == 0 { 1.0 } else { 0.0 });
    let c = Mat::from_fn(1, n, |_, j| nc[j + 1]);
    Ss::new(a, b, c, Mat::zeros(1, 1)).unwrap()
}

/// The same degree-12 loop handed to `minreal` directly as a controller canonical form (no
/// root cancellation first): the equilibration alone must let the staircase find the 6
/// unobservable states (without it, `√ε·‖A‖_F ≈ 1.5` swamped the unit couplings: 1 and 0
/// states were kept).
#[test]
fn minreal_of_degree_12_canonical_form_keeps_six_states() {
    let (n, d) = eq27_open_loop();
    for sign in [1.0, -1.0] {
        let char_poly = &d + &n.scale(sign);
        let raw = controller_form(&(&n * &d), &(&d * &char_poly));
        let m = minreal(&raw, 0.0).unwrap();
        assert_eq!(m.system.nstates(), 6, "sign {sign}: {m:?}");
        assert_eq!(m.removed_unobservable, 6);
        assert!(m.largest_dropped < m.tol && m.tol < m.smallest_kept, "{m:?}");
        for w in [0.0, 0.3, 5.0, 40.0] {
            let s = c64::new(0.0, w);
            let want = ratio(&n, &char_poly, s);
            let got = siso_resp(&m.system, s);
            assert!((got - want).norm() <= 1e-8 * (1.0 + want.norm()), "ω = {w}: {got} vs {want}");
        }
    }
}

/// The equilibration keeps `minreal` exact on a minimal but badly scaled realization: a
/// diagonal similarity with scales 10⁻⁶…10⁶ must not remove any state.
#[test]
fn minreal_of_badly_scaled_minimal_system_keeps_every_state() {
    let mut g = rng(11);
    let a0 = testkit::strategies::random_stable(&mut g, 6);
    let b0 = testkit::strategies::random_mat(&mut g, 6, 1);
    let c0 = testkit::strategies::random_mat(&mut g, 1, 6);
    let t: Vec<f64> = (0..6).map(|i: i32| 10f64.powi(2 * i - 5)).collect();
    let a = Mat::from_fn(6, 6, |i, j| a0[(i, j)] * t[j] / t[i]);
    let b = Mat::from_fn(6, 1, |i, j| b0[(i, j)] / t[i]);
    let c = Mat::from_fn(1, 6, |i, j| c0[(i, j)] * t[j]);
    let sys = Ss::new(a, b, c, Mat::zeros(1, 1)).unwrap();
    let m = minreal(&sys, 0.0).unwrap();
    assert_eq!(m.system.nstates(), 6, "{m:?}");
    let reference = Ss::new(a0, b0, c0, Mat::zeros(1, 1)).unwrap();
    for w in [0.1, 1.0, 4.0] {
        let s = c64::new(0.0, w);
        let (x, y) = (siso_resp(&m.system, s), siso_resp(&reference, s));
        assert!((x - y).norm() <= 1e-8 * (1.0 + y.norm()), "{x} vs {y}");
    }
}

/// `∏ (s − rᵢ)` over real roots and conjugate pairs `(σ ± jω)`.
fn from_factors(real: &[f64], pairs: &[(f64, f64)]) -> Poly {
    let mut p = Poly::one();
    for &r in real {
        p = &p * &poly(&[1.0, -r]);
    }
    for &(re, im) in pairs {
        p = &p * &poly(&[1.0, -2.0 * re, re * re + im * im]);
    }
    p
}

/// Random stable factor of degree `k`: real roots and pairs with magnitudes 0.05…50 (spread
/// over three decades, as physical models are).
fn stable_factor(g: &mut impl Rng, k: usize) -> Poly {
    let mut real = Vec::new();
    let mut pairs = Vec::new();
    let mut left = k;
    while left > 0 {
        let mag = 10f64.powf(g.random_range(-1.3..1.7));
        if left >= 2 && g.random_bool(0.5) {
            let zeta: f64 = g.random_range(0.05..0.95);
            pairs.push((-zeta * mag, mag * (1.0 - zeta * zeta).sqrt()));
            left -= 2;
        } else {
            real.push(-mag);
            left -= 1;
        }
    }
    from_factors(&real, &pairs)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// A random stable SISO ratio `num/den` (deg den = n₀, minimum-phase-free numerator with
    /// zeros in the right half plane so that it is coprime with every stable factor) times a
    /// planted stable common factor `f` (deg k, n₀ + k ≤ 10): `tf_to_ss` removes exactly `k`
    /// states and the response is that of `num/den`.
    #[test]
    fn planted_common_factor_is_removed_exactly(
        seed in any::<u64>(), n0 in 1usize..7, k in 1usize..5, rel in 0usize..2,
    ) {
        let k = k.min(10 - n0);
        let mut g = rng(seed);
        let den = stable_factor(&mut g, n0).scale(g.random_range(0.5..2.0));
        let nz = n0.saturating_sub(rel);
        let zeros: Vec<f64> = (0..nz).map(|_| 10f64.powf(g.random_range(-1.0..1.5))).collect();
        let num = from_factors(&zeros, &[]).scale(g.random_range(-3.0..3.0));
        prop_assume!(num.norm_inf() > 1e-3);
        let f = stable_factor(&mut g, k);
        let tf = Tf::siso(&num * &f, &den * &f).unwrap();
        let ss = tf_to_ss(&tf).unwrap();
        prop_assert_eq!(ss.nstates(), n0);
        for w in [0.0, 0.1, 1.0, 7.0, 40.0] {
            let s = c64::new(0.0, w);
            let want = ratio(&num, &den, s);
            let got = siso_resp(&ss, s);
            prop_assert!(
                (got - want).norm() <= 1e-7 * (1.0 + want.norm()),
                "ω = {}: {} vs {}", w, got, want
            );
        }
    }
}

/// Reference (closed form): `‖W_P‖∞` of Skogestad & Postlethwaite's performance weight
/// `W_P = 0.5(10s + 1)/(10s + 10⁻⁵)`: `|W_P(jω)|² = 0.25(100ω² + 1)/(100ω² + 10⁻¹⁰)` decreases
/// in ω, so the norm is `W_P(0) = 0.5/10⁻⁵ = 5·10⁴` at ω = 0.
#[test]
fn performance_weight_norm_is_its_dc_gain() {
    let wp = tf_to_ss(&Tf::siso(poly(&[5.0, 0.5]), poly(&[10.0, 1e-5])).unwrap()).unwrap();
    let h = hinfnorm(&wp, 0.0).unwrap();
    assert!((h.norm - 5e4).abs() <= 1e-9 * 5e4, "{h:?}");
    assert_eq!(h.peak_frequency, 0.0);
    assert!(h.lower <= h.upper && h.upper <= h.lower * (1.0 + 1e-9));
}

/// Regression (S&P distillation loop): the slow pole `−10⁻⁶` of `W_P` next to a fast mode
/// `−10⁹` (so `‖A‖_F = 10⁹`). `G(s) = 0.05/(s + 10⁻⁶) + 10⁹/(s + 10⁹) + 0.5` is a sum of
/// positive low-pass terms, so `‖G‖∞ = G(0) = 5·10⁴ + 1.5`. Also in an orthogonally rotated
/// basis (where the slow eigenvalue is computed with an absolute error `~ε·10⁹`): finite.
#[test]
fn slow_stable_pole_next_to_fast_pole_has_finite_norm() {
    let a = mat![[-1e-6, 0.0], [0.0, -1e9]];
    let b = mat![[1.0], [1e9]];
    let c = mat![[0.05, 1.0]];
    let d = mat![[0.5]];
    let sys = Ss::new(a.clone(), b.clone(), c.clone(), d.clone()).unwrap();
    let h = hinfnorm(&sys, 0.0).unwrap();
    let want = 5e4 + 1.5;
    assert!((h.norm - want).abs() <= 1e-9 * want, "{h:?}");
    assert!(h.peak_frequency <= 1e-6, "{h:?}");
    let mut g = rng(3);
    for _ in 0..4 {
        let q = random_orthogonal(&mut g, 2);
        let rot = Ss::new(q.transpose() * &a * &q, q.transpose() * &b, &c * &q, d.clone()).unwrap();
        let h = hinfnorm(&rot, 0.0).unwrap();
        assert!(h.norm.is_finite() && h.lower <= h.upper, "{h:?}");
        // The rotation's rounding (ε·10⁹ per entry) moves the slow pole by up to ~20 %, and
        // G(0) of the rotated model is that ill-conditioned (κ(A) = 10¹⁵): only the order of
        // magnitude is determined.
        assert!(h.norm > 0.7 * want && h.norm < 1.5 * want, "{h:?}");
    }
}

/// The distillation generalized plant (S&P §8.12.4, states `[x_G; x_I; x_P]`, the `x_P` of
/// `W_P` with the pole `−10⁻⁶`) is stable: finite norm, at least `σ̄(P(0))`, certified bracket.
#[test]
fn distillation_plant_has_finite_norm() {
    let g0 = [[87.8, -86.4], [108.2, -109.6]];
    let eps = 1e-6;
    let mut a = Mat::<f64>::zeros(6, 6);
    let mut b = Mat::<f64>::zeros(6, 6);
    let mut c = Mat::<f64>::zeros(6, 6);
    let mut d = Mat::<f64>::zeros(6, 6);
    for i in 0..2 {
        a[(i, i)] = -1.0 / 75.0;
        b[(i, i)] = 1.0 / 75.0;
        b[(i, 4 + i)] = 1.0 / 75.0;
        a[(2 + i, 2 + i)] = -2.0;
        b[(2 + i, 4 + i)] = 1.0;
        a[(4 + i, 4 + i)] = -eps;
        for j in 0..2 {
            a[(4 + i, j)] = g0[i][j];
            c[(2 + i, j)] = 0.5 * g0[i][j];
            c[(4 + i, j)] = -g0[i][j];
        }
        b[(4 + i, 2 + i)] = 1.0;
        c[(i, 2 + i)] = -3.6;
        d[(i, 4 + i)] = 2.0;
        c[(2 + i, 4 + i)] = 0.5 * (0.1 - eps);
        d[(2 + i, 2 + i)] = 0.5;
        d[(4 + i, 2 + i)] = -1.0;
    }
    let p = Ss::new(a, b, c, d).unwrap();
    let h = hinfnorm(&p, 0.0).unwrap();
    let g = evalfr(&p, c64::new(0.0, 0.0)).unwrap();
    let dc = g.singular_values().unwrap().into_iter().fold(0.0, f64::max);
    assert!(h.norm.is_finite() && h.norm >= dc * (1.0 - 1e-12), "{h:?} vs σ̄(P(0)) = {dc}");
    assert!(h.lower <= h.upper && h.upper <= h.lower * (1.0 + 1e-9), "{h:?}");
}

/// Poles on the axis are still reported as an infinite norm when fast modes make `‖A‖` large:
/// an exact integrator next to `−10⁹`, and an undamped pair `±2j` next to it.
#[test]
fn on_axis_poles_next_to_fast_poles_stay_infinite() {
    let int =
        Ss::new(mat![[0.0, 0.0], [0.0, -1e9]], mat![[1.0], [1e9]], mat![[1.0, 1.0]], mat![[0.0]])
            .unwrap();
    let h = hinfnorm(&int, 0.0).unwrap();
    assert!(h.norm.is_infinite() && h.peak_frequency == 0.0, "{h:?}");
    let osc = Ss::new(
        mat![[0.0, 2.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 0.0, -1e9]],
        mat![[0.0], [1.0], [1e9]],
        mat![[1.0, 0.0, 1.0]],
        mat![[0.0]],
    )
    .unwrap();
    let h = hinfnorm(&osc, 0.0).unwrap();
    assert!(h.norm.is_infinite() && (h.peak_frequency - 2.0).abs() < 1e-9, "{h:?}");
    // A pole in the right half plane, however slow: infinite, no boundary frequency.
    let rhp =
        Ss::new(mat![[1e-6, 0.0], [0.0, -1e9]], mat![[1.0], [1e9]], mat![[1.0, 1.0]], mat![[0.0]])
            .unwrap();
    let h = hinfnorm(&rhp, 0.0).unwrap();
    assert!(h.norm.is_infinite() && h.peak_frequency.is_nan(), "{h:?}");
}
