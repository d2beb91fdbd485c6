//! Property tests (seeded random problems) and one test per wrong argument.

use faer::Mat;
use proptest::prelude::*;
use riccati::{
    CareMethod, CareOptions, CareProblem, DareOptions, RiccatiError, care, care_hamiltonian, dare,
};
use testkit::strategies::{random_mat, random_stable, rng, with_spectrum};

fn gram(m: &Mat<f64>) -> Mat<f64> {
    m * m.transpose()
}

fn asym(x: &Mat<f64>) -> f64 {
    (x - x.transpose()).norm_max()
}

fn config() -> ProptestConfig {
    ProptestConfig::with_cases(32)
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn care_random_stabilizable(seed in any::<u64>(), n in 1usize..=10, m in 1usize..=3, pencil in any::<bool>()) {
        let mut g = rng(seed);
        // Random A (unstable in general), full B: stabilizable; Q = CᵀC + I: detectable.
        let a = random_mat(&mut g, n, n);
        let b = random_mat(&mut g, n, m);
        let c = random_mat(&mut g, n, n);
        let q = gram(&c.transpose().to_owned()) + Mat::<f64>::identity(n, n);
        let r = gram(&random_mat(&mut g, m, m)) + Mat::<f64>::identity(m, m);
        let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
        let method = if pencil { CareMethod::ExtendedPencil } else { CareMethod::Schur };
        let sol = care(&p, &CareOptions { method, ..Default::default() }).unwrap();
        prop_assert!(sol.closed_loop_poles.iter().all(|l| l.re < 0.0));
        // An ill-conditioned stable-subspace basis raises the refined residual's rounding
        // floor, as for `dare` below (seed 16318691634894287333, n = 8, m = 1: rcond 3.2e-8,
        // residual 1.5e-13 Schur / 2.0e-13 pencil after the accepted Newton step).
        let tol = 1e-13 * (1.0 + 1e-7 / sol.rcond);
        prop_assert!(sol.residual < tol, "residual {} (rcond {})", sol.residual, sol.rcond);
        prop_assert_eq!(asym(&sol.x), 0.0);
        // X ≥ 0 for Q ≥ 0: smallest eigenvalue non-negative.
        let ev = sol.x.self_adjoint_eigenvalues(faer::Side::Lower).unwrap();
        prop_assert!(ev[0] > -1e-10 * ev[n - 1].abs().max(1.0));
    }

    #[test]
    fn dare_random_stabilizable(seed in any::<u64>(), n in 1usize..=8, m in 1usize..=3) {
        let mut g = rng(seed);
        let a = random_mat(&mut g, n, n) * 1.5;
        let b = random_mat(&mut g, n, m);
        let q = gram(&random_mat(&mut g, n, n)) + Mat::<f64>::identity(n, n);
        let r = Mat::<f64>::identity(m, m);
        let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
        let sol = dare(&p, &DareOptions::default()).unwrap();
        prop_assert!(sol.closed_loop_poles.iter().all(|l| l.norm() < 1.0));
        // Random 1.5·A has nearly-reciprocal eigenvalue pairs now and then, which make the
        // pencil's basis ill conditioned (seed 6230346820846938722: rcond 8.5e-9) and raise the
        // refined residual's rounding floor (3.3e-13 there; a second Hewer step is rejected).
        let tol = 1e-13 * (1.0 + 1e-7 / sol.rcond);
        prop_assert!(sol.residual < tol, "residual {} (rcond {})", sol.residual, sol.rcond);
        prop_assert_eq!(asym(&sol.x), 0.0);
    }

    #[test]
    fn lyap_and_hammarling_agree(seed in any::<u64>(), n in 1usize..=12, m in 1usize..=4) {
        let mut g = rng(seed);
        let a = random_stable(&mut g, n);
        let b = random_mat(&mut g, n, m);
        let bb = gram(&b);
        let x = riccati::lyap(a.as_ref(), bb.as_ref()).unwrap();
        prop_assert!(x.residual < 1e-14, "lyap residual {}", x.residual);
        let f = riccati::lyap_cholesky(a.as_ref(), b.as_ref()).unwrap();
        prop_assert!(f.residual < 1e-14, "factor residual {}", f.residual);
        let xf = &f.u * f.u.transpose();
        testkit::assert_mat_close(xf.as_ref(), x.x.as_ref(), 1e-13, 1e-12);
        for j in 0..n {
            for i in j + 1..n {
                prop_assert_eq!(f.u[(i, j)], 0.0);
            }
        }
    }

    #[test]
    fn stein_and_discrete_hammarling_agree(seed in any::<u64>(), n in 1usize..=10) {
        let mut g = rng(seed);
        let re: Vec<f64> = (0..n % 3).map(|i| 0.9 - 0.5 * i as f64).collect();
        let pairs: Vec<(f64, f64)> = (0..(n - n % 3) / 2).map(|i| (0.3 - 0.2 * i as f64, 0.5)).collect();
        let a0 = with_spectrum(&mut g, &re, &pairs);
        let k = a0.nrows();
        let b = random_mat(&mut g, k, 2);
        let bb = gram(&b);
        let x = riccati::dlyap(a0.as_ref(), bb.as_ref()).unwrap();
        prop_assert!(x.residual < 1e-13, "dlyap residual {}", x.residual);
        let f = riccati::dlyap_cholesky(a0.as_ref(), b.as_ref()).unwrap();
        let xf = &f.u * f.u.transpose();
        testkit::assert_mat_close(xf.as_ref(), x.x.as_ref(), 1e-12, 1e-11);
    }

    #[test]
    fn sylvester_residual(seed in any::<u64>(), m in 1usize..=10, n in 1usize..=10) {
        let mut g = rng(seed);
        let a = random_stable(&mut g, m);
        let b = random_stable(&mut g, n);
        let c = random_mat(&mut g, m, n);
        let sol = riccati::sylvester(a.as_ref(), b.as_ref(), c.as_ref()).unwrap();
        prop_assert!(sol.residual < 1e-14, "residual {}", sol.residual);
        prop_assert!(!sol.near_singular);
    }
}

#[test]
fn hinf_care_with_indefinite_g() {
    let mut g = rng(42);
    let n = 6;
    let a = random_stable(&mut g, n);
    let b1 = random_mat(&mut g, n, 2);
    let b2 = random_mat(&mut g, n, 2);
    let c = random_mat(&mut g, 2, n);
    let q = c.transpose() * &c;
    // Large γ: the H∞ Riccati equation has a stabilizing solution.
    let gamma: f64 = 100.0;
    let gm = &b1 * b1.transpose() * (1.0 / (gamma * gamma)) - &b2 * b2.transpose();
    let sol =
        care_hamiltonian(a.as_ref(), gm.as_ref(), q.as_ref(), &CareOptions::default()).unwrap();
    assert!(sol.residual < 1e-14, "{}", sol.residual);
    assert!(sol.closed_loop_poles.iter().all(|l| l.re < 0.0));
}

#[test]
fn imaginary_axis_eigenvalue_is_named() {
    // A = [[0, 1], [-1, 0]] (poles ±i), G = 0, Q = 0: H has the eigenvalues ±i twice.
    let a = faer::mat![[0.0, 1.0], [-1.0, 0.0]];
    let z = Mat::<f64>::zeros(2, 2);
    let err =
        care_hamiltonian(a.as_ref(), z.as_ref(), z.as_ref(), &CareOptions::default()).unwrap_err();
    match err {
        RiccatiError::ImaginaryAxisEigenvalues { eigenvalue, count, .. } => {
            assert!((eigenvalue.im.abs() - 1.0).abs() < 1e-12, "{eigenvalue}");
            assert_eq!(count, 4);
        }
        other => panic!("unexpected {other}"),
    }
}

#[test]
fn unstabilizable_care_is_an_error() {
    // Unstable mode 1 not reachable from B.
    let a = faer::mat![[1.0, 0.0], [0.0, -1.0]];
    let b = faer::mat![[0.0], [1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let r = faer::mat![[1.0]];
    let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
    assert!(care(&p, &CareOptions::default()).is_err());
}

#[test]
fn cross_term_matches_completed_square() {
    // With S, the CARE equals the S = 0 CARE for Ã = A − BR⁻¹Sᵀ, Q̃ = Q − SR⁻¹Sᵀ.
    let mut g = rng(3);
    let n = 4;
    let a = random_mat(&mut g, n, n);
    let b = random_mat(&mut g, n, 2);
    let s = random_mat(&mut g, n, 2) * 0.1;
    let q = Mat::<f64>::identity(n, n) * 2.0;
    let r = Mat::<f64>::identity(2, 2);
    for method in [CareMethod::Schur, CareMethod::ExtendedPencil] {
        let p = CareProblem {
            a: a.as_ref(),
            b: b.as_ref(),
            q: q.as_ref(),
            r: r.as_ref(),
            s: Some(s.as_ref()),
        };
        let sol = care(&p, &CareOptions { method, ..Default::default() }).unwrap();
        let at = &a - &b * s.transpose();
        let qt = &q - &s * s.transpose();
        let p2 =
            CareProblem { a: at.as_ref(), b: b.as_ref(), q: qt.as_ref(), r: r.as_ref(), s: None };
        let sol2 = care(&p2, &CareOptions::default()).unwrap();
        testkit::assert_mat_close(sol.x.as_ref(), sol2.x.as_ref(), 1e-12, 1e-12);
        assert!(sol.residual < 1e-14);
    }
}

#[test]
fn dare_with_singular_a() {
    // A pure delay (A nilpotent) is fine for the pencil method.
    let a = faer::mat![[0.0, 1.0], [0.0, 0.0]];
    let b = faer::mat![[0.0], [1.0]];
    let q = Mat::<f64>::identity(2, 2);
    let r = faer::mat![[1.0]];
    let sol = riccati::dlqr(a.as_ref(), b.as_ref(), q.as_ref(), r.as_ref()).unwrap();
    assert!(sol.residual < 1e-15);
}

#[test]
fn gramian_of_unstable_a_names_the_eigenvalue() {
    let a = faer::mat![[-1.0, 5.0], [0.0, 0.5]];
    let b = faer::mat![[1.0], [1.0]];
    for r in [
        riccati::gram_c(a.as_ref(), b.as_ref()).map(|_| ()),
        riccati::gram_c_cholesky(a.as_ref(), b.as_ref()).map(|_| ()),
    ] {
        match r {
            Err(RiccatiError::Unstable { eigenvalue, .. }) => {
                assert!((eigenvalue.re - 0.5).abs() < 1e-12)
            }
            other => panic!("unexpected {other:?}"),
        }
    }
    let c = faer::mat![[1.0, 0.0]];
    assert!(matches!(riccati::gram_o(a.as_ref(), c.as_ref()), Err(RiccatiError::Unstable { .. })));
    assert!(matches!(riccati::dgram_c(a.as_ref(), b.as_ref()), Err(RiccatiError::Unstable { .. })));
}

#[test]
fn gramian_factors_reproduce_gramians() {
    let mut g = rng(11);
    let a = random_stable(&mut g, 7);
    let b = random_mat(&mut g, 7, 2);
    let c = random_mat(&mut g, 3, 7);
    let wc = riccati::gram_c(a.as_ref(), b.as_ref()).unwrap();
    let uc = riccati::gram_c_cholesky(a.as_ref(), b.as_ref()).unwrap();
    testkit::assert_mat_close((&uc.u * uc.u.transpose()).as_ref(), wc.x.as_ref(), 1e-13, 1e-12);
    let wo = riccati::gram_o(a.as_ref(), c.as_ref()).unwrap();
    let uo = riccati::gram_o_cholesky(a.as_ref(), c.as_ref()).unwrap();
    testkit::assert_mat_close((&uo.u * uo.u.transpose()).as_ref(), wo.x.as_ref(), 1e-13, 1e-12);
    let ad = &a * 0.05;
    let dwc = riccati::dgram_c(ad.as_ref(), b.as_ref()).unwrap();
    let duc = riccati::dgram_c_cholesky(ad.as_ref(), b.as_ref()).unwrap();
    testkit::assert_mat_close((&duc.u * duc.u.transpose()).as_ref(), dwc.x.as_ref(), 1e-13, 1e-12);
    let dwo = riccati::dgram_o(ad.as_ref(), c.as_ref()).unwrap();
    let duo = riccati::dgram_o_cholesky(ad.as_ref(), c.as_ref()).unwrap();
    testkit::assert_mat_close((&duo.u * duo.u.transpose()).as_ref(), dwo.x.as_ref(), 1e-13, 1e-12);
}

// ---- one test per wrong argument ----

fn problem_err(
    a: &Mat<f64>,
    b: &Mat<f64>,
    q: &Mat<f64>,
    r: &Mat<f64>,
    s: Option<&Mat<f64>>,
) -> RiccatiError {
    let p = CareProblem {
        a: a.as_ref(),
        b: b.as_ref(),
        q: q.as_ref(),
        r: r.as_ref(),
        s: s.map(|s| s.as_ref()),
    };
    care(&p, &CareOptions::default()).unwrap_err()
}

#[test]
fn wrong_arguments_are_typed_errors() {
    let i2 = Mat::<f64>::identity(2, 2);
    let b = Mat::<f64>::ones(2, 1);
    let r = Mat::<f64>::identity(1, 1);
    assert!(matches!(
        problem_err(&Mat::zeros(2, 3), &b, &i2, &r, None),
        RiccatiError::NotSquare { what: "A", .. }
    ));
    assert!(matches!(
        problem_err(&i2, &Mat::zeros(3, 1), &i2, &r, None),
        RiccatiError::DimensionMismatch { what: "B", .. }
    ));
    assert!(matches!(
        problem_err(&i2, &b, &Mat::zeros(3, 3), &r, None),
        RiccatiError::DimensionMismatch { what: "Q", .. }
    ));
    assert!(matches!(
        problem_err(&i2, &b, &i2, &i2, None),
        RiccatiError::DimensionMismatch { what: "R", .. }
    ));
    assert!(matches!(
        problem_err(&i2, &b, &i2, &r, Some(&Mat::zeros(1, 1))),
        RiccatiError::DimensionMismatch { what: "S", .. }
    ));
    let qn = faer::mat![[1.0, 0.5], [0.0, 1.0]];
    assert!(matches!(
        problem_err(&i2, &b, &qn, &r, None),
        RiccatiError::NotSymmetric { what: "Q", .. }
    ));
    let mut an = i2.clone();
    an[(1, 0)] = f64::NAN;
    assert!(matches!(
        problem_err(&an, &b, &i2, &r, None),
        RiccatiError::NonFinite { what: "A", row: 1, col: 0 }
    ));
    assert!(matches!(
        problem_err(&i2, &b, &i2, &Mat::zeros(1, 1), None),
        RiccatiError::SingularR { m: 1, .. }
    ));
    assert!(matches!(
        riccati::lyap(i2.as_ref(), Mat::<f64>::zeros(2, 3).as_ref()),
        Err(RiccatiError::DimensionMismatch { what: "Q", .. })
    ));
    assert!(matches!(
        riccati::dlyap(Mat::<f64>::zeros(1, 2).as_ref(), i2.as_ref()),
        Err(RiccatiError::NotSquare { what: "A", .. })
    ));
    assert!(matches!(
        riccati::sylvester(i2.as_ref(), i2.as_ref(), Mat::<f64>::zeros(3, 2).as_ref()),
        Err(RiccatiError::DimensionMismatch {
            what: "C",
            rows: 3,
            cols: 2,
            expected_rows: 2,
            expected_cols: 2
        })
    ));
    assert!(matches!(
        riccati::lyap_cholesky(i2.as_ref(), Mat::<f64>::zeros(3, 1).as_ref()),
        Err(RiccatiError::DimensionMismatch { what: "B", .. })
    ));
    assert!(matches!(
        riccati::gram_o(i2.as_ref(), Mat::<f64>::zeros(1, 3).as_ref()),
        Err(RiccatiError::DimensionMismatch { what: "C", .. })
    ));
    let opts = CareOptions { method: CareMethod::ExtendedPencil, ..Default::default() };
    assert!(matches!(
        care_hamiltonian(i2.as_ref(), i2.as_ref(), i2.as_ref(), &opts),
        Err(RiccatiError::InvalidOption { .. })
    ));
}

#[test]
fn empty_problems_are_fine() {
    let e = Mat::<f64>::zeros(0, 0);
    let b = Mat::<f64>::zeros(0, 1);
    let r = Mat::<f64>::identity(1, 1);
    let p = CareProblem { a: e.as_ref(), b: b.as_ref(), q: e.as_ref(), r: r.as_ref(), s: None };
    assert_eq!(care(&p, &CareOptions::default()).unwrap().x.nrows(), 0);
    assert_eq!(riccati::lyap(e.as_ref(), e.as_ref()).unwrap().x.nrows(), 0);
    assert_eq!(riccati::lyap_cholesky(e.as_ref(), b.as_ref()).unwrap().u.nrows(), 0);
}
