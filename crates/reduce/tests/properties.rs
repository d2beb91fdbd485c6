//! Property tests on random stable systems (seeded `testkit` generators): the a priori error
//! bounds hold (checked with the H∞ norm, `statespace::norm::hinfnorm`), reduction to full
//! order is an equivalent system, and Hankel singular values are invariant under state
//! transformations. Plus the robot study's use case: a 10th-order SISO controller reduced to
//! 4th order by the Hankel-norm method.

use faer::Mat;
use proptest::prelude::*;
use reduce::controller::{ControllerMethod, reduce_controller};
use reduce::{
    BalredOptions, HankelOptions, Method, Order, Projection, balanced_truncation,
    hankel_norm_approximation, hsvd,
};
use statespace::Ss;
use statespace::interconnect::difference;
use statespace::norm::hinfnorm;
use testkit::strategies::{random_mat, random_stable, rng, with_spectrum};

fn random_sys(seed: u64, n: usize, m: usize, p: usize) -> Ss {
    let mut r = rng(seed);
    let a = random_stable(&mut r, n);
    Ss::new(a, random_mat(&mut r, n, m), random_mat(&mut r, p, n), random_mat(&mut r, p, m))
        .unwrap()
}

fn err(g: &Ss, h: &Ss) -> f64 {
    hinfnorm(&difference(g, h).unwrap(), 0.0).unwrap().norm
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn bounds_hold(seed in any::<u64>(), n in 2usize..9, m in 1usize..3, p in 1usize..3, frac in 0.0f64..1.0) {
        let g = random_sys(seed, n, m, p);
        let r = ((n as f64) * frac) as usize;
        for (method, projection) in [
            (Method::Truncate, Projection::SquareRoot),
            (Method::Truncate, Projection::BalancingFree),
            (Method::SingularPerturbation, Projection::SquareRoot),
            (Method::SingularPerturbation, Projection::BalancingFree),
        ] {
            let o = BalredOptions { order: Order::Fixed(r), method, projection, zero_tol: 0.0 };
            let red = balanced_truncation(&g, &o).unwrap();
            let e = err(&g, &red.system);
            let slack = 1e-9 * (1.0 + red.hsv[0]);
            prop_assert!(e <= red.error_bound + slack, "{method:?}/{projection:?} r={}: {e} > {}", red.order, red.error_bound);
        }
        let red = hankel_norm_approximation(&g, &HankelOptions::order(r)).unwrap();
        let e = err(&g, &red.system);
        let slack = 1e-9 * (1.0 + red.hsv[0]);
        prop_assert!(e <= red.error_bound + slack, "HNA r={}: {e} > {}", red.order, red.error_bound);
        if red.order < red.minimal_order {
            prop_assert!(e >= red.hankel_error.unwrap() - slack);
        }
    }

    #[test]
    fn full_order_is_equivalent(seed in any::<u64>(), n in 1usize..8) {
        let g = random_sys(seed, n, 2, 1);
        let h = hsvd(&g, 0.0).unwrap();
        let scale = 1.0 + h.values[0];
        let bt = balanced_truncation(&g, &BalredOptions::order(n)).unwrap();
        prop_assert!(err(&g, &bt.system) <= 1e-8 * scale);
        let hna = hankel_norm_approximation(&g, &HankelOptions::order(n)).unwrap();
        prop_assert!(err(&g, &hna.system) <= 1e-8 * scale);
    }

    #[test]
    fn hsv_invariant_under_state_transformation(seed in any::<u64>(), n in 1usize..9) {
        let g = random_sys(seed, n, 2, 2);
        let mut r = rng(seed ^ 0x5eed);
        // T = I + 0.5·random keeps the transformation reasonably conditioned.
        let t = Mat::<f64>::identity(n, n) + random_mat(&mut r, n, n) * 0.5;
        let lu = t.partial_piv_lu();
        let ti = faer::linalg::solvers::DenseSolveCore::inverse(&lu);
        let gt = Ss::new(&ti * g.a() * &t, &ti * g.b(), g.c() * &t, g.d().to_owned()).unwrap();
        let h1 = hsvd(&g, 0.0).unwrap();
        let h2 = hsvd(&gt, 0.0).unwrap();
        let cond = t.norm_l2() * ti.norm_l2();
        for (a, b) in h1.values.iter().zip(&h2.values) {
            prop_assert!((a - b).abs() <= 1e-11 * cond * cond * h1.values[0], "{a} vs {b}");
        }
    }
}

/// The robot study's use case: a 10th-order stable SISO controller reduced to order 4 by
/// Hankel-norm approximation (its eq. 27), with the bound checked and the closed loop
/// re-evaluated.
#[test]
fn tenth_order_controller_to_fourth_order() {
    let mut r = rng(2024);
    let a = with_spectrum(
        &mut r,
        &[-0.5, -2.0, -40.0, -80.0],
        &[(-0.3, 3.0), (-1.0, 10.0), (-60.0, 30.0)],
    );
    let k =
        Ss::new(a, random_mat(&mut r, 10, 1), random_mat(&mut r, 1, 10), Mat::zeros(1, 1)).unwrap();
    let red = hankel_norm_approximation(&k, &HankelOptions::order(4)).unwrap();
    assert_eq!(red.order, 4);
    let e = err(&k, &red.system);
    assert!(e <= red.error_bound * (1.0 + 1e-9), "{e} > {}", red.error_bound);
    assert!(e >= red.hsv[4] * (1.0 - 1e-9));
    // Close a loop with a stable plant P (z = [y; u], y = G u + w, G stable), K in positive
    // feedback through P's sign convention; small gain keeps both loops stable.
    let g = random_sys(99, 3, 1, 1);
    let kn = hinfnorm(&k, 0.0).unwrap().norm;
    let gn = hinfnorm(&g, 0.0).unwrap().norm;
    let s = 0.5 / (kn * gn);
    let (ga, gb, gc, _) = g.clone().into_matrices();
    let gc = gc * s;
    // P: inputs (w, u), outputs (z1 = y, z2 = u, y): ẋ = A x + B u, y = C x + w.
    let pb = Mat::from_fn(3, 2, |i, j| if j == 1 { gb[(i, 0)] } else { 0.0 });
    let pc = Mat::from_fn(3, 3, |i, j| if i != 1 { gc[(0, j)] } else { 0.0 });
    let pd = faer::mat![[1.0, 0.0], [0.0, 1.0], [1.0, 0.0]];
    let p = Ss::new(ga, pb, pc, pd).unwrap();
    let cr =
        reduce_controller(&p, &k, 1, 1, &ControllerMethod::HankelNorm(HankelOptions::order(4)))
            .unwrap();
    assert!(cr.closed_loop_stable);
    assert!(cr.full_norm.is_finite() && cr.reduced_norm.is_finite());
    assert_eq!(cr.reduced.order, 4);
    // Small-gain loop: the closed-loop change is bounded by the controller error's effect.
    assert!(cr.relative_change.abs() < 1.0);
    let bt = reduce_controller(&p, &k, 1, 1, &ControllerMethod::Balanced(BalredOptions::order(4)))
        .unwrap();
    assert!(bt.closed_loop_stable);
}
