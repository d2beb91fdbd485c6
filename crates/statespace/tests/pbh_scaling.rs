//! PBH stabilizability/detectability tests under badly scaled state coordinates (dkit issues
//! #4/#8).
//!
//! Regression: in D-K iteration (`dsl-examples/distillation.mu`, iteration 7) the D-scaled plant
//! has states scaled by 10⁶–10⁹ next to the slow pole `−10⁻⁶` of the performance weight, and
//! `synth`'s K-step was refused with "(A, B2) is not stabilizable: the modes [+1.978e-5] cannot be
//! moved". The PBH test is invariant under a state similarity, but its rank tolerance
//! (`tol::PBH_RANK · n · ‖[A B]‖_F`) and the eigenvalues computed by QR are not: the test now
//! runs on the `TB01ID`-equilibrated pair. Each case here is a diagonal similarity
//! `(T⁻¹A₀T, T⁻¹B₀)` of a well-scaled pair whose answer is known.

use faer::{Mat, MatRef, c64};
use proptest::prelude::*;
use rand::Rng;
use statespace::Ss;
use statespace::analysis::structure::{
    controllability, detectability, is_detectable, is_stabilizable, stabilizability,
};
use statespace::tol;
use testkit::strategies::{random_mat, random_stable, rng};

/// `(T⁻¹A₀T, T⁻¹B₀)` with `T = diag(t)`.
fn scale(a0: MatRef<'_, f64>, b0: MatRef<'_, f64>, t: &[f64]) -> (Mat<f64>, Mat<f64>) {
    let a = Mat::from_fn(a0.nrows(), a0.ncols(), |i, j| a0[(i, j)] * t[j] / t[i]);
    let b = Mat::from_fn(b0.nrows(), b0.ncols(), |i, j| b0[(i, j)] / t[i]);
    (a, b)
}

fn system(a: Mat<f64>, b: Mat<f64>) -> Ss {
    let (n, m) = (a.nrows(), b.ncols());
    Ss::new(a, b, Mat::from_fn(1, n, |_, j| 1.0 + j as f64), Mat::zeros(1, m)).unwrap()
}

/// The chain `x₁ ← x₂ ← x₃ ← u` with a slow first mode `slow` coupled by 1:
/// controllable, and well scaled.
fn slow_chain(slow: f64) -> (Mat<f64>, Mat<f64>) {
    let a0 = Mat::from_fn(3, 3, |i, j| match (i, j) {
        (0, 0) => slow,
        (1, 1) => -1.0,
        (2, 2) => -2.0,
        (0, 1) | (1, 2) => 1.0,
        _ => 0.0,
    });
    let b0 = Mat::from_fn(3, 1, |i, _| if i == 2 { 1.0 } else { 0.0 });
    (a0, b0)
}

/// Smallest singular value of `[A − λI, B]`.
fn pbh_sigma_min(a: MatRef<'_, f64>, b: MatRef<'_, f64>, l: f64) -> f64 {
    let n = a.nrows();
    let p = Mat::<c64>::from_fn(n, n + b.ncols(), |i, j| {
        if j < n {
            c64::new(a[(i, j)] - if i == j { l } else { 0.0 }, 0.0)
        } else {
            c64::new(b[(i, j - n)], 0.0)
        }
    });
    p.singular_values().unwrap().iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn slow_unstable_mode_behind_scaled_states_is_stabilizable() {
    // A slow unstable mode +10⁻⁶, reached through the chain; states scaled by 1, 10⁶, 10⁹.
    let (a0, b0) = slow_chain(1e-6);
    let (a, b) = scale(a0.as_ref(), b0.as_ref(), &[1.0, 1e6, 1e9]);
    // The defect, reproduced: in these coordinates σ_min([A − λI, B]) ≈ 10⁻⁹ is below the
    // tolerance relative to the unscaled ‖[A B]‖_F ≈ 10⁶, so the old test called it uncontrollable.
    let norm = (a.norm_l2().powi(2) + b.norm_l2().powi(2)).sqrt();
    let old_tol = tol::PBH_RANK * 3.0 * norm.max(1.0);
    assert!(pbh_sigma_min(a.as_ref(), b.as_ref(), 1e-6) < old_tol);
    let g = system(a, b);
    let s = stabilizability(&g).unwrap();
    assert_eq!(s.modes.len(), 1, "{s:?}");
    assert!((s.modes[0].eigenvalue.re - 1e-6).abs() < 1e-12, "{s:?}");
    assert!(s.passed, "{s:?}");
    assert!(controllability(&g).unwrap().passed);
    // The dual: (A₀ᵀ, B₀ᵀ) scaled the other way is detectable.
    let gd = Ss::new(
        g.a().transpose().to_owned(),
        Mat::zeros(3, 1),
        g.b().transpose().to_owned(),
        Mat::zeros(1, 1),
    )
    .unwrap();
    assert!(is_detectable(&gd).unwrap());
    assert!(detectability(&gd).unwrap().passed);
}

#[test]
fn slow_stable_mode_behind_scaled_states_is_not_tested() {
    let (a0, b0) = slow_chain(-1e-6);
    let (a, b) = scale(a0.as_ref(), b0.as_ref(), &[1.0, 1e6, 1e9]);
    let g = system(a, b);
    let s = stabilizability(&g).unwrap();
    assert!(s.modes.is_empty() && s.passed, "{s:?}");
    let c = controllability(&g).unwrap();
    assert!(c.passed, "{c:?}");
}

#[test]
fn uncontrollable_unstable_mode_hidden_by_the_same_scaling_is_found() {
    // x₄ (pole +0.5) drives x₁ but is driven by nothing: uncontrollable; scaled by 10⁷.
    let (c0, b3) = slow_chain(1e-6);
    let a0 = Mat::from_fn(4, 4, |i, j| match (i, j) {
        (3, 3) => 0.5,
        (0, 3) => 1.0,
        (i, j) if i < 3 && j < 3 => c0[(i, j)],
        _ => 0.0,
    });
    let b0 = Mat::from_fn(4, 1, |i, _| if i < 3 { b3[(i, 0)] } else { 0.0 });
    let (a, b) = scale(a0.as_ref(), b0.as_ref(), &[1.0, 1e6, 1e9, 1e7]);
    let g = system(a, b);
    let s = stabilizability(&g).unwrap();
    let f = s.failing();
    assert_eq!(f.len(), 1, "{s:?}");
    assert!((f[0].re - 0.5).abs() < 1e-10 && f[0].im == 0.0, "{s:?}");
    assert!(!is_stabilizable(&g).unwrap());
    // The slow controllable mode +10⁻⁶ is tested too, and passes.
    assert_eq!(s.modes.len(), 2, "{s:?}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    /// A random stable controllable part with a slow mode `±10⁻⁶` coupled by 1 (and, when
    /// `hidden`, an unstable mode +0.5 that u does not reach), in coordinates scaled by random
    /// powers of 2 up to 2^±30 ≈ 10^±9: stabilizability fails at exactly the hidden mode.
    #[test]
    fn random_scalings_do_not_change_the_answer(
        seed in any::<u64>(),
        n1 in 2usize..5,
        slow_unstable in any::<bool>(),
        hidden in any::<bool>(),
    ) {
        let mut r = rng(seed);
        let n = n1 + 1 + usize::from(hidden);
        let a1 = random_stable(&mut r, n1);
        let mut a0 = Mat::<f64>::zeros(n, n);
        a0[(0, 0)] = if slow_unstable { 1e-6 } else { -1e-6 };
        a0[(0, 1)] = 1.0;
        a0.submatrix_mut(1, 1, n1, n1).copy_from(&a1);
        let mut b0 = Mat::<f64>::zeros(n, 1);
        b0.submatrix_mut(1, 0, n1, 1).copy_from(&random_mat(&mut r, n1, 1));
        if hidden {
            a0[(n - 1, n - 1)] = 0.5;
            for i in 0..n - 1 {
                a0[(i, n - 1)] = r.random_range(-1.0..1.0);
            }
        }
        // Keep the well-scaled pair clearly controllable (apart from the hidden mode).
        let (a0c, b0c) = (a0.as_ref().submatrix(0, 0, n1 + 1, n1 + 1), b0.as_ref().subrows(0, n1 + 1));
        let margin = pbh_sigma_min(a0c, b0c, a0[(0, 0)]);
        prop_assume!(margin > 1e-3);
        let t: Vec<f64> = (0..n).map(|_| 2f64.powi(r.random_range(-30..=30))).collect();
        let (a, b) = scale(a0.as_ref(), b0.as_ref(), &t);
        let g = system(a, b);
        let s = stabilizability(&g).unwrap();
        let f = s.failing();
        if hidden {
            prop_assert_eq!(f.len(), 1, "{:?}", s);
            prop_assert!((f[0].re - 0.5).abs() < 1e-8, "{:?}", s);
        } else {
            prop_assert!(s.passed, "{:?}", s);
        }
        prop_assert_eq!(s.modes.len(), usize::from(slow_unstable) + usize::from(hidden), "{:?}", s);
    }
}
