//! The one per-pole stability-boundary test (`tol::STABILITY`, relative to each `|λ|`) as seen
//! by `is_stable`, `stability_margin`, `h2norm`, `hinfnorm` and the frequency response.
//!
//! Regression: a stable model with a slow pole (`−10⁻⁶`, as left by a weight such as
//! `0.5(10s + 1)/(10s + 10⁻⁵)`) next to fast ones (`|λ| ≈ 10⁹`) used to be called unstable by
//! `is_stable` (test relative to `‖A‖_F`), infinite by `h2norm` (the same test and the
//! Gramian solver's `‖A‖₁`-relative check), and `freqresp` reported `PoleAt` at `ω = 0`
//! because the Hessenberg pivot `~10⁻⁶` is below `SINGULAR·n·‖A‖`.

use faer::{Mat, MatRef, c64, mat};
use proptest::prelude::*;
use rand::Rng;
use statespace::analysis::{
    boundary_distance, is_pole_on_boundary, is_pole_stable, is_stable, stability_margin,
};
use statespace::freq::{HessenbergRealization, evalfr, freqresp};
use statespace::norm::{h2norm, hinfnorm};
use statespace::{Ss, SsError, Time};
use testkit::strategies::rng;

/// `[X 0; 0 Y]`.
fn blkdiag(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Mat<f64> {
    let (n1, n2) = (x.nrows(), y.nrows());
    Mat::from_fn(n1 + n2, n1 + n2, |i, j| match (i < n1, j < n1) {
        (true, true) => x[(i, j)],
        (false, false) => y[(i - n1, j - n1)],
        _ => 0.0,
    })
}

/// Slow block (poles −10⁻⁶, −3·10⁻⁶), fast block (poles −10⁹ ± 2·10⁹ j); the fast part's B and
/// C are scaled so that both parts contribute to ‖G‖₂ and ‖G‖∞.
struct SlowFast {
    slow: Mat<f64>,
    fast: Mat<f64>,
    b1: Mat<f64>,
    b2: Mat<f64>,
    c1: Mat<f64>,
    c2: Mat<f64>,
}

impl SlowFast {
    fn new() -> SlowFast {
        SlowFast {
            slow: mat![[-1e-6, 1e-6], [0.0, -3e-6]],
            fast: mat![[-1e9, 2e9], [-2e9, -1e9]],
            b1: mat![[1.0, 0.5], [-0.3, 1.0]],
            b2: mat![[1e4, 2e4], [0.7e4, -1e4]],
            c1: mat![[1.0, 0.2], [-0.4, 0.8]],
            c2: mat![[3e3, -1e3], [0.5e3, 2e3]],
        }
    }

    fn sys(&self) -> Ss {
        let a = blkdiag(self.slow.as_ref(), self.fast.as_ref());
        let b =
            Mat::from_fn(4, 2, |i, j| if i < 2 { self.b1[(i, j)] } else { self.b2[(i - 2, j)] });
        let c =
            Mat::from_fn(2, 4, |i, j| if j < 2 { self.c1[(i, j)] } else { self.c2[(i, j - 2)] });
        Ss::new(a, b, c, Mat::zeros(2, 2)).unwrap()
    }

    /// ‖G‖₂² = tr(C W Cᵀ) with the Gramian W assembled from well-conditioned pieces: the
    /// diagonal blocks are the Gramians of the slow and the fast subsystem alone (each with
    /// ‖A_i‖ of the order of its own poles), the off-diagonal block solves the Sylvester
    /// equation `S W₁₂ + W₁₂ Fᵀ + B₁B₂ᵀ = 0`.
    fn h2_reference(&self) -> f64 {
        self.h2_reference_with(&self.c1, &self.c2)
    }

    /// [`Self::h2_reference`] with other output matrices `C₁`, `C₂` (same column split).
    fn h2_reference_with(&self, c1: &Mat<f64>, c2: &Mat<f64>) -> f64 {
        let w11 = riccati::gram_c(self.slow.as_ref(), self.b1.as_ref()).unwrap().x;
        let w22 = riccati::gram_c(self.fast.as_ref(), self.b2.as_ref()).unwrap().x;
        let rhs = -(&self.b1 * self.b2.transpose());
        let w12 =
            riccati::sylvester(self.slow.as_ref(), self.fast.transpose(), rhs.as_ref()).unwrap().x;
        let tr = |x: Mat<f64>| (0..x.nrows()).map(|i| x[(i, i)]).sum::<f64>();
        tr(c1 * &w11 * c1.transpose())
            + tr(c2 * &w22 * c2.transpose())
            + 2.0 * tr(c1 * &w12 * c2.transpose())
    }

    /// `G(0) = −C₁S⁻¹B₁ − C₂F⁻¹B₂`, each block inverted on its own.
    fn dc_reference(&self) -> Mat<f64> {
        use faer::prelude::Solve;
        let x1 = self.slow.partial_piv_lu().solve(&self.b1);
        let x2 = self.fast.partial_piv_lu().solve(&self.b2);
        -(&self.c1 * x1) - &self.c2 * x2
    }
}

fn max_diff(a: MatRef<'_, c64>, b: MatRef<'_, f64>) -> f64 {
    let mut d = 0.0_f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            d = d.max((a[(i, j)] - c64::new(b[(i, j)], 0.0)).norm());
        }
    }
    d
}

#[test]
fn slow_and_fast_poles_are_stable_with_finite_norms() {
    let sf = SlowFast::new();
    let g = sf.sys();
    assert!(is_stable(&g).unwrap());
    let m = stability_margin(&g).unwrap();
    assert!(m.stable && (m.abscissa + 1e-6).abs() < 1e-15, "{m:?}");
    assert!((m.relative_margin - 1e-6).abs() < 1e-15, "{m:?}");

    let want = sf.h2_reference().sqrt();
    let h2 = h2norm(&g).unwrap();
    assert!(h2.norm.is_finite() && (h2.norm - want).abs() <= 1e-9 * want, "{h2:?} vs {want}");
    assert!(h2.residual < 1e-12, "{h2:?}");

    // One output, two inputs: h2norm takes the observability form (p < m).
    let (c1, c2) = (sf.c1.subrows(0, 1).to_owned(), sf.c2.subrows(0, 1).to_owned());
    let g1 = Ss::new(
        g.a().to_owned(),
        g.b().to_owned(),
        g.c().subrows(0, 1).to_owned(),
        Mat::zeros(1, 2),
    )
    .unwrap();
    let want1 = sf.h2_reference_with(&c1, &c2).sqrt();
    let h1 = h2norm(&g1).unwrap();
    assert!((h1.norm - want1).abs() <= 1e-9 * want1 && h1.residual < 1e-12, "{h1:?} vs {want1}");

    // The slow pole makes sI − A nearly singular relative to ‖A‖ at s = 0 without being a
    // pole: the Hessenberg path falls back to the dense solve instead of reporting PoleAt.
    let g0 = sf.dc_reference();
    let r = freqresp(&g, &[0.0, 1e-6, 1e9]).unwrap();
    let scale = g0.norm_l2();
    assert!(max_diff(r.values[0].as_ref(), g0.as_ref()) <= 1e-10 * scale);
    assert!(r.min_relative_pivot < 1e-12, "the fallback was not exercised: {r:?}");
    let hr = HessenbergRealization::new(&g).unwrap();
    let v = hr.evaluate(c64::new(0.0, 0.0)).unwrap();
    assert!(max_diff(v.as_ref(), g0.as_ref()) <= 1e-10 * scale);

    // So is the DC gain (σ_min(A) = O(10⁻⁶) is below SINGULAR·n·‖A‖_F, but s = 0 is no pole).
    let k = statespace::analysis::dc_gain(&g).unwrap();
    testkit::approx::assert_mat_close(k.gain.as_ref(), g0.as_ref(), 0.0, 1e-10);
    assert!(k.rcond < 1e-14, "{k:?}");

    // ‖G‖∞ is finite and at least σ̄(G(0)).
    let hinf = hinfnorm(&g, 0.0).unwrap();
    let s0 = g0.singular_values().unwrap().iter().fold(0.0_f64, |a, &b| a.max(b));
    assert!(hinf.norm.is_finite() && hinf.norm >= s0 * (1.0 - 1e-9), "{hinf:?} vs {s0}");
}

#[test]
fn poles_on_the_axis_stay_unstable_and_infinite() {
    let sf = SlowFast::new();
    // Replace the slow block by an undamped oscillator at ω = 1: ±j is on the boundary.
    let osc = mat![[0.0, 1.0], [-1.0, 0.0]];
    let a = blkdiag(osc.as_ref(), sf.fast.as_ref());
    let g = Ss::new(a, sf.sys().b().to_owned(), sf.sys().c().to_owned(), Mat::zeros(2, 2)).unwrap();
    assert!(!is_stable(&g).unwrap());
    assert!(!stability_margin(&g).unwrap().stable);
    assert_eq!(h2norm(&g).unwrap().norm, f64::INFINITY);
    let h = hinfnorm(&g, 0.0).unwrap();
    assert!(h.norm == f64::INFINITY && (h.peak_frequency - 1.0).abs() < 1e-12, "{h:?}");
    assert!(matches!(freqresp(&g, &[1.0]), Err(SsError::PoleAt { .. })));
    assert!(matches!(evalfr(&g, c64::new(0.0, 1.0)), Err(SsError::PoleAt { .. })));

    // A pole within the floor of the origin is an integrator; a pole whose real part is
    // within STABILITY of its modulus is on the axis.
    for slow in [mat![[-1e-14]], mat![[-1e-10, 1e3], [-1e3, -1e-10]]] {
        let n = slow.nrows();
        let a = blkdiag(slow.as_ref(), sf.fast.as_ref());
        let g = Ss::new(
            a,
            Mat::from_fn(n + 2, 1, |i, _| 1.0 + i as f64),
            Mat::from_fn(1, n + 2, |_, j| 1.0 - 0.1 * j as f64),
            mat![[0.0]],
        )
        .unwrap();
        assert!(!is_stable(&g).unwrap(), "{slow:?}");
        assert_eq!(h2norm(&g).unwrap().norm, f64::INFINITY);
        assert_eq!(hinfnorm(&g, 0.0).unwrap().norm, f64::INFINITY);
    }
    // Strictly unstable: NaN peak frequency.
    let g = Ss::new(
        blkdiag(mat![[1e-6]].as_ref(), sf.fast.as_ref()),
        Mat::from_fn(3, 1, |_, _| 1.0),
        Mat::from_fn(1, 3, |_, _| 1.0),
        mat![[0.0]],
    )
    .unwrap();
    assert!(!is_stable(&g).unwrap());
    assert!(hinfnorm(&g, 0.0).unwrap().peak_frequency.is_nan());
}

#[test]
fn per_pole_test_values() {
    let c = Time::Continuous;
    let d = Time::Discrete { ts: 0.1 };
    assert!((boundary_distance(c, c64::new(-1e-6, 0.0)) + 1e-6).abs() < 1e-20);
    assert!((boundary_distance(c, c64::new(-3.0, 4.0)) + 0.6).abs() < 1e-15);
    assert!((boundary_distance(d, c64::new(0.0, 2.0)) - 0.5).abs() < 1e-15);
    assert!(is_pole_stable(c, c64::new(-1e-6, 1e3)));
    assert!(
        !is_pole_stable(c, c64::new(-1e-10, 1e3)) && is_pole_on_boundary(c, c64::new(-1e-10, 1e3))
    );
    assert!(!is_pole_stable(c, c64::new(f64::NAN, 0.0)));
    assert!(is_pole_stable(d, c64::new(1.0 - 1e-9, 0.0)));
    assert!(
        is_pole_on_boundary(d, c64::new(-1.0, 1e-14)) && !is_pole_stable(d, c64::new(-1.0, 0.0))
    );
    assert!(!is_pole_stable(d, c64::new(1.2, 0.0)) && !is_pole_on_boundary(d, c64::new(1.2, 0.0)));
}

/// Discrete analogue: a slow pole `1 − 10⁻⁶` coupled to a fast one (`−0.5`) by a large entry,
/// so `‖A‖ = 10¹⁰` (the old `‖A‖`-relative test and the Gramian solver's check both refuse it).
/// The diagonal similarity `T = diag(10¹⁰, 1)` gives the well-conditioned equivalent
/// `(T⁻¹AT, T⁻¹B, CT)` with `‖A‖ ≈ 1.1`, whose Gramian the factored solver accepts.
#[test]
fn discrete_slow_pole_with_large_coupling() {
    let k = 1e10;
    let a = mat![[1.0 - 1e-6, k], [0.0, -0.5]];
    let b = mat![[0.3], [1.0]];
    let c = mat![[1.0, 2.0]];
    let d = mat![[0.25]];
    let g = Ss::new_discrete(a, b.clone(), c.clone(), d.clone(), 0.01).unwrap();
    assert!(is_stable(&g).unwrap());
    assert!((stability_margin(&g).unwrap().relative_margin - 1e-6).abs() < 1e-15);
    let t = [k, 1.0];
    let g_eq = Ss::new_discrete(
        mat![[1.0 - 1e-6, 1.0], [0.0, -0.5]],
        Mat::from_fn(2, 1, |i, j| b[(i, j)] / t[i]),
        Mat::from_fn(1, 2, |i, j| c[(i, j)] * t[j]),
        d,
        0.01,
    )
    .unwrap();
    let want = h2norm(&g_eq).unwrap();
    assert!(want.norm.is_finite() && want.residual < 1e-12);
    let got = h2norm(&g).unwrap();
    assert!((got.norm - want.norm).abs() <= 1e-8 * want.norm, "{got:?} vs {want:?}");
    // The response at z = 1 (ω = 0) is finite and equal on both realizations.
    let r = freqresp(&g, &[0.0]).unwrap();
    let r_eq = freqresp(&g_eq, &[0.0]).unwrap();
    let v = r_eq.values[0][(0, 0)];
    assert!((r.values[0][(0, 0)] - v).norm() <= 1e-8 * v.norm(), "{r:?} vs {r_eq:?}");
}

#[test]
fn discrete_poles_on_the_circle_are_unstable() {
    let (th, ts) = (0.3_f64, 0.1);
    let rot = mat![[th.cos(), -th.sin()], [th.sin(), th.cos()]];
    let a = blkdiag(rot.as_ref(), mat![[0.5]].as_ref());
    let g = Ss::new_discrete(
        a,
        Mat::from_fn(3, 1, |_, _| 1.0),
        Mat::from_fn(1, 3, |_, _| 1.0),
        mat![[0.0]],
        ts,
    )
    .unwrap();
    assert!(!is_stable(&g).unwrap());
    assert_eq!(h2norm(&g).unwrap().norm, f64::INFINITY);
    let h = hinfnorm(&g, 0.0).unwrap();
    assert!(h.norm == f64::INFINITY && (h.peak_frequency - th / ts).abs() < 1e-9, "{h:?}");
    assert!(matches!(freqresp(&g, &[th / ts]), Err(SsError::PoleAt { .. })));
    for z in [1.0 - 1e-14, -1.0, 1.0] {
        let g = Ss::new_discrete(mat![[z]], mat![[1.0]], mat![[1.0]], mat![[0.0]], ts).unwrap();
        assert!(!is_stable(&g).unwrap(), "z = {z}");
        assert_eq!(h2norm(&g).unwrap().norm, f64::INFINITY);
    }
    // Slow but well inside: 1 − 10⁻⁹ next to a deadbeat pole is stable with a finite norm
    // (G = 1/(z − a) + 1/z: ‖G‖₂² = 1/(1 − a²) + 1).
    let a = 1.0 - 1e-9;
    let g = Ss::new_discrete(
        mat![[a, 0.0], [0.0, 0.0]],
        mat![[1.0], [1.0]],
        mat![[1.0, 1.0]],
        mat![[0.0]],
        ts,
    )
    .unwrap();
    assert!(is_stable(&g).unwrap());
    let want = (1.0 / (1.0 - a * a) + 1.0).sqrt();
    assert!((h2norm(&g).unwrap().norm - want).abs() <= 1e-6 * want);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// Real poles spread over 15 decades (`−10⁻⁶ … −10⁹`) in a diagonal `A`: stable, and the
    /// H2 norm of the SISO model equals the Gramian formula
    /// `‖G‖₂² = Σᵢⱼ rᵢrⱼ/(−(λᵢ + λⱼ))`, `rᵢ = cᵢbᵢ > 0` (no cancellation in the reference).
    #[test]
    fn decades_apart_poles(seed in any::<u64>(), n in 2usize..7) {
        let mut r = rng(seed);
        let lam: Vec<f64> = (0..n).map(|k| {
            let e = if k == 0 { -6.0 } else if k == 1 { 9.0 } else { r.random_range(-6.0..9.0) };
            -(10f64).powf(e)
        }).collect();
        let b: Vec<f64> = (0..n).map(|_| r.random_range(0.5..2.0)).collect();
        let c: Vec<f64> = (0..n).map(|i| r.random_range(0.5..2.0) * (-lam[i]).sqrt()).collect();
        let g = Ss::new(
            Mat::from_fn(n, n, |i, j| if i == j { lam[i] } else { 0.0 }),
            Mat::from_fn(n, 1, |i, _| b[i]),
            Mat::from_fn(1, n, |_, j| c[j]),
            mat![[0.0]],
        ).unwrap();
        prop_assert!(is_stable(&g).unwrap());
        let mut want = 0.0;
        for i in 0..n {
            for j in 0..n {
                want += c[i] * b[i] * c[j] * b[j] / -(lam[i] + lam[j]);
            }
        }
        let want = f64::sqrt(want);
        let got = h2norm(&g).unwrap().norm;
        prop_assert!((got - want).abs() <= 1e-10 * want, "{got} vs {want}");
        prop_assert!(hinfnorm(&g, 0.0).unwrap().norm.is_finite());
        prop_assert!(freqresp(&g, &[0.0, 1.0]).is_ok());
    }
}
