//! Tests of the interconnections: every result's frequency response at random complex
//! points against the matrix formula, plus one test per documented error.

use super::*;
use crate::error::SsError;
use crate::model::{Ss, Time};
use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Mat, MatRef, c64, mat};
use proptest::prelude::*;
use rand::Rng;
use rand::rngs::StdRng;
use testkit::strategies::{random_mat, random_stable, rng};

// ---------------------------------------------------------------------------------------
// Helpers: dense frequency response and complex matrix algebra.

fn to_c(m: MatRef<'_, f64>) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
}

/// `G(s) = C (sI − A)⁻¹ B + D` by a dense complex LU solve.
fn freq(g: &Ss, s: c64) -> Mat<c64> {
    let n = g.nstates();
    let mut d = to_c(g.d());
    if n > 0 {
        let si_a = Mat::from_fn(n, n, |i, j| {
            let a = c64::new(-g.a()[(i, j)], 0.0);
            if i == j { a + s } else { a }
        });
        let x = si_a.partial_piv_lu().solve(to_c(g.b()));
        d += to_c(g.c()) * x;
    }
    d
}

fn cinv(m: &Mat<c64>) -> Mat<c64> {
    m.partial_piv_lu().inverse()
}

fn eye(n: usize) -> Mat<c64> {
    Mat::from_fn(n, n, |i, j| if i == j { c64::new(1.0, 0.0) } else { c64::new(0.0, 0.0) })
}

fn cmax(m: &Mat<c64>) -> f64 {
    let mut v: f64 = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            v = v.max(m[(i, j)].norm());
        }
    }
    v
}

/// `‖a − b‖_max ≤ tol·(1 + ‖b‖_max)`.
fn assert_cclose(a: &Mat<c64>, b: &Mat<c64>, tol: f64) {
    assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()), "shapes differ");
    let diff = cmax(&(a - b));
    let bound = tol * (1.0 + cmax(b));
    assert!(diff <= bound, "responses differ by {diff:e} > {bound:e}\n{a:?}\nvs\n{b:?}");
}

fn random_ss(r: &mut StdRng, n: usize, p: usize, m: usize) -> Ss {
    Ss::new(random_stable(r, n), random_mat(r, n, m), random_mat(r, p, n), random_mat(r, p, m))
        .expect("random model")
}

/// A point with positive real part (right of every pole of `random_stable` matrices).
fn random_s(r: &mut StdRng) -> c64 {
    c64::new(r.random_range(0.1..1.0), r.random_range(-2.0..2.0))
}

fn is_ill_posed<T>(r: &Result<T, SsError>) -> bool {
    matches!(r, Err(SsError::IllPosed { .. }))
}

/// Rows `r0..r0+nr`, columns `c0..c0+nc`.
fn blk(m: &Mat<c64>, r0: usize, c0: usize, nr: usize, nc: usize) -> Mat<c64> {
    m.as_ref().submatrix(r0, c0, nr, nc).to_owned()
}

const TOL: f64 = 1e-9;

fn cfg() -> ProptestConfig {
    ProptestConfig::with_cases(40)
}

// ---------------------------------------------------------------------------------------
// Property tests: frequency responses against the matrix formulas.

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn series_is_product(seed in any::<u64>(), n1 in 0usize..4, n2 in 0usize..4, m in 0usize..4, k in 0usize..4, p in 0usize..4) {
        let mut r = rng(seed);
        let g1 = random_ss(&mut r, n1, k, m);
        let g2 = random_ss(&mut r, n2, p, k);
        let g = series(&g1, &g2).unwrap();
        prop_assert_eq!(g.nstates(), n1 + n2);
        let s = random_s(&mut r);
        assert_cclose(&freq(&g, s), &(freq(&g2, s) * freq(&g1, s)), TOL);
        // The operator gives the same realization.
        prop_assert_eq!((&g2 * &g1).unwrap(), g.clone());
        prop_assert_eq!(g1.then(&g2).unwrap(), g);
    }

    #[test]
    fn parallel_and_difference(seed in any::<u64>(), n1 in 0usize..4, n2 in 0usize..4, m in 0usize..4, p in 0usize..4) {
        let mut r = rng(seed);
        let g1 = random_ss(&mut r, n1, p, m);
        let g2 = random_ss(&mut r, n2, p, m);
        let s = random_s(&mut r);
        let sum = (&g1 + &g2).unwrap();
        assert_cclose(&freq(&sum, s), &(freq(&g1, s) + freq(&g2, s)), TOL);
        let dif = (&g1 - &g2).unwrap();
        assert_cclose(&freq(&dif, s), &(freq(&g1, s) - freq(&g2, s)), TOL);
        prop_assert_eq!(sum.input_names(), g1.input_names());
    }

    #[test]
    fn feedback_matches_formula(seed in any::<u64>(), ng in 0usize..4, nk in 0usize..4, m in 0usize..4, p in 0usize..4, positive in any::<bool>()) {
        let mut r = rng(seed);
        let g = random_ss(&mut r, ng, p, m);
        let k = random_ss(&mut r, nk, m, p);
        let sign = if positive { FeedbackSign::Positive } else { FeedbackSign::Negative };
        let t = feedback(&g, &k, sign);
        prop_assume!(!is_ill_posed(&t));
        let t = t.unwrap();
        let s = random_s(&mut r);
        let (gs, ks) = (freq(&g, s), freq(&k, s));
        let loop_gain = if positive { eye(p) - &gs * &ks } else { eye(p) + &gs * &ks };
        assert_cclose(&freq(&t, s), &(cinv(&loop_gain) * &gs), TOL);
        prop_assert_eq!(t.nstates(), ng + nk);
    }

    #[test]
    fn feedback_on_selected_channels(seed in any::<u64>(), n in 0usize..4, nk in 0usize..3) {
        let mut r = rng(seed);
        let (m, p) = (3, 3);
        let g = random_ss(&mut r, n, p, m);
        let feedin = [2usize, 0];
        let feedout = [1usize];
        let k = random_ss(&mut r, nk, feedin.len(), feedout.len());
        let t = feedback_channels(&g, &k, &feedin, &feedout, FeedbackSign::Negative);
        prop_assume!(!is_ill_posed(&t));
        let t = t.unwrap();
        let s = random_s(&mut r);
        // u = r − E K F y with E scattering into `feedin` and F gathering `feedout`.
        let e = Mat::from_fn(m, feedin.len(), |i, j| c64::new(if feedin[j] == i { 1.0 } else { 0.0 }, 0.0));
        let f = Mat::from_fn(feedout.len(), p, |i, j| c64::new(if feedout[i] == j { 1.0 } else { 0.0 }, 0.0));
        let gs = freq(&g, s);
        let expected = cinv(&(eye(p) + &gs * e * freq(&k, s) * f)) * &gs;
        assert_cclose(&freq(&t, s), &expected, TOL);
    }

    #[test]
    fn lower_lft_matches_formula(seed in any::<u64>(), np in 0usize..4, nk in 0usize..3, nw in 0usize..3, nz in 0usize..3, nmeas in 1usize..3, ncon in 1usize..3) {
        let mut r = rng(seed);
        let p = random_ss(&mut r, np, nz + nmeas, nw + ncon);
        let k = random_ss(&mut r, nk, ncon, nmeas);
        let cl = lft_lower(&p, &k, nmeas, ncon);
        prop_assume!(!is_ill_posed(&cl));
        let cl = cl.unwrap();
        let s = random_s(&mut r);
        let ps = freq(&p, s);
        let ks = freq(&k, s);
        let (p11, p12) = (blk(&ps, 0, 0, nz, nw), blk(&ps, 0, nw, nz, ncon));
        let (p21, p22) = (blk(&ps, nz, 0, nmeas, nw), blk(&ps, nz, nw, nmeas, ncon));
        let expected = &p11 + &p12 * &ks * cinv(&(eye(nmeas) - &p22 * &ks)) * &p21;
        assert_cclose(&freq(&cl, s), &expected, TOL);
        prop_assert_eq!(cl.nstates(), np + nk);
        prop_assert_eq!(cl.input_names(), &p.input_names()[..nw]);
        prop_assert_eq!(cl.output_names(), &p.output_names()[..nz]);
    }

    #[test]
    fn upper_lft_matches_formula(seed in any::<u64>(), np in 0usize..4, nd in 0usize..3, nw in 0usize..3, nz in 0usize..3, qi in 1usize..3, qo in 1usize..3) {
        let mut r = rng(seed);
        // Δ: qi inputs (first qi outputs of P), qo outputs (first qo inputs of P).
        let p = random_ss(&mut r, np, qi + nz, qo + nw);
        let delta = random_ss(&mut r, nd, qo, qi);
        let cl = lft_upper(&delta, &p);
        prop_assume!(!is_ill_posed(&cl));
        let cl = cl.unwrap();
        let s = random_s(&mut r);
        let ps = freq(&p, s);
        let ds = freq(&delta, s);
        let (p11, p12) = (blk(&ps, 0, 0, qi, qo), blk(&ps, 0, qo, qi, nw));
        let (p21, p22) = (blk(&ps, qi, 0, nz, qo), blk(&ps, qi, qo, nz, nw));
        let expected = &p22 + &p21 * &ds * cinv(&(eye(qi) - &p11 * &ds)) * &p12;
        assert_cclose(&freq(&cl, s), &expected, TOL);
        prop_assert_eq!(p.lft_upper(&delta).unwrap(), cl);
    }

    #[test]
    fn star_product_matches_formula(seed in any::<u64>(), n1 in 0usize..3, n2 in 0usize..3, w1 in 0usize..3, z1 in 0usize..3, w2 in 0usize..3, z2 in 0usize..3, nu in 0usize..3, ny in 0usize..3) {
        let mut r = rng(seed);
        let p1 = random_ss(&mut r, n1, z1 + nu, w1 + ny);
        let p2 = random_ss(&mut r, n2, ny + z2, nu + w2);
        let st = star(&p1, &p2, nu, ny);
        prop_assume!(!is_ill_posed(&st));
        let st = st.unwrap();
        let s = random_s(&mut r);
        let a = freq(&p1, s);
        let b = freq(&p2, s);
        let (a11, a12, a21, a22) = (blk(&a, 0, 0, z1, w1), blk(&a, 0, w1, z1, ny), blk(&a, z1, 0, nu, w1), blk(&a, z1, w1, nu, ny));
        let (b11, b12, b21, b22) = (blk(&b, 0, 0, ny, nu), blk(&b, 0, nu, ny, w2), blk(&b, ny, 0, z2, nu), blk(&b, ny, nu, z2, w2));
        // u1 = B11 u2 + B12 w2, u2 = A21 w1 + A22 u1.
        let mut rhs = Mat::<c64>::zeros(ny, w1 + w2);
        rhs.as_mut().submatrix_mut(0, 0, ny, w1).copy_from(&b11 * &a21);
        rhs.as_mut().submatrix_mut(0, w1, ny, w2).copy_from(&b12);
        let u1 = cinv(&(eye(ny) - &b11 * &a22)) * rhs;
        let mut u2 = &a22 * &u1;
        let u2_w1 = blk(&u2, 0, 0, nu, w1) + &a21;
        u2.as_mut().submatrix_mut(0, 0, nu, w1).copy_from(&u2_w1);
        let mut top = &a12 * &u1;
        let top_w1 = blk(&top, 0, 0, z1, w1) + &a11;
        top.as_mut().submatrix_mut(0, 0, z1, w1).copy_from(&top_w1);
        let mut bottom = &b21 * &u2;
        let bottom_w2 = blk(&bottom, 0, w1, z2, w2) + &b22;
        bottom.as_mut().submatrix_mut(0, w1, z2, w2).copy_from(&bottom_w2);
        let mut expected = Mat::<c64>::zeros(z1 + z2, w1 + w2);
        expected.as_mut().submatrix_mut(0, 0, z1, w1 + w2).copy_from(&top);
        expected.as_mut().submatrix_mut(z1, 0, z2, w1 + w2).copy_from(&bottom);
        assert_cclose(&freq(&st, s), &expected, TOL);
        prop_assert_eq!(st.nstates(), n1 + n2);
    }

    #[test]
    fn inverse_inverts(seed in any::<u64>(), n in 0usize..5, m in 1usize..4) {
        let mut r = rng(seed);
        let mut d = random_mat(&mut r, m, m);
        for i in 0..m {
            d[(i, i)] += 3.0;
        }
        let g = Ss::new(random_stable(&mut r, n), random_mat(&mut r, n, m), random_mat(&mut r, m, n), d).unwrap();
        let gi = inverse(&g).unwrap();
        let s = random_s(&mut r);
        // The inverse's poles are the zeros of G, possibly near s: compare G(s)·G⁻¹(s) with I.
        assert_cclose(&(freq(&g, s) * freq(&gi, s)), &eye(m), 1e-8 * (1.0 + cmax(&freq(&gi, s))));
        prop_assert_eq!(gi.input_names(), g.output_names());
    }

    #[test]
    fn transpose_is_dual(seed in any::<u64>(), n in 0usize..5, m in 0usize..4, p in 0usize..4) {
        let mut r = rng(seed);
        let g = random_ss(&mut r, n, p, m);
        let gt = transpose(&g).unwrap();
        let s = random_s(&mut r);
        assert_cclose(&freq(&gt, s), &freq(&g, s).transpose().to_owned(), TOL);
        prop_assert_eq!(gt.transpose().unwrap(), g);
    }

    #[test]
    fn append_and_concatenations(seed in any::<u64>(), n1 in 0usize..3, n2 in 0usize..3, m1 in 1usize..3, m2 in 1usize..3, p1 in 1usize..3, p2 in 1usize..3) {
        let mut r = rng(seed);
        let s = random_s(&mut r);
        let g1 = random_ss(&mut r, n1, p1, m1);
        let g2 = random_ss(&mut r, n2, p2, m2);
        let ap = append(&[&g1, &g2]).unwrap();
        let f = freq(&ap, s);
        assert_cclose(&blk(&f, 0, 0, p1, m1), &freq(&g1, s), TOL);
        assert_cclose(&blk(&f, p1, m1, p2, m2), &freq(&g2, s), TOL);
        prop_assert!(cmax(&blk(&f, 0, m1, p1, m2)) == 0.0 && cmax(&blk(&f, p1, 0, p2, m1)) == 0.0);

        let h2 = random_ss(&mut r, n2, p1, m2);
        let h = hconcat(&[&g1, &h2]).unwrap();
        let f = freq(&h, s);
        assert_cclose(&blk(&f, 0, 0, p1, m1), &freq(&g1, s), TOL);
        assert_cclose(&blk(&f, 0, m1, p1, m2), &freq(&h2, s), TOL);

        let v2 = random_ss(&mut r, n2, p2, m1);
        let v = vconcat(&[&g1, &v2]).unwrap();
        let f = freq(&v, s);
        assert_cclose(&blk(&f, 0, 0, p1, m1), &freq(&g1, s), TOL);
        assert_cclose(&blk(&f, p1, 0, p2, m1), &freq(&v2, s), TOL);
        prop_assert_eq!(v.ninputs(), m1);
        prop_assert_eq!(v.noutputs(), p1 + p2);
    }

    #[test]
    fn gains_and_selection(seed in any::<u64>(), n in 0usize..4, m in 1usize..4, p in 1usize..4) {
        let mut r = rng(seed);
        let g = random_ss(&mut r, n, p, m);
        let s = random_s(&mut r);
        let gs = freq(&g, s);
        let k = r.random_range(-3.0..3.0);
        assert_cclose(&freq(&(&g * k).unwrap(), s), &(&gs * faer::Scale(c64::new(k, 0.0))), TOL);
        assert_cclose(&freq(&(k * &g).unwrap(), s), &(&gs * faer::Scale(c64::new(k, 0.0))), TOL);
        assert_cclose(&freq(&(-&g).unwrap(), s), &(&gs * faer::Scale(c64::new(-1.0, 0.0))), TOL);
        let mo = random_mat(&mut r, 2, p);
        assert_cclose(&freq(&scale_output(&g, mo.as_ref()).unwrap(), s), &(to_c(mo.as_ref()) * &gs), TOL);
        let mi = random_mat(&mut r, m, 3);
        assert_cclose(&freq(&scale_input(&g, mi.as_ref()).unwrap(), s), &(&gs * to_c(mi.as_ref())), TOL);
        let outs = [p - 1, 0];
        let ins = [0, m - 1, 0];
        let sub = select(&g, &outs, &ins).unwrap();
        let fs = freq(&sub, s);
        for (i, &oi) in outs.iter().enumerate() {
            for (j, &ij) in ins.iter().enumerate() {
                prop_assert!((fs[(i, j)] - gs[(oi, ij)]).norm() <= TOL * (1.0 + cmax(&gs)));
            }
        }
        prop_assert_eq!(&sub.output_names()[0], &g.output_names()[p - 1]);
    }
}

// ---------------------------------------------------------------------------------------
// Unit tests.

fn named(sys: Ss, inputs: &[&str], outputs: &[&str]) -> Ss {
    sys.with_input_names(inputs.iter().copied())
        .unwrap()
        .with_output_names(outputs.iter().copied())
        .unwrap()
}

fn integrator() -> Ss {
    Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap()
}

#[test]
fn feedback_ill_posed_names_the_loop_matrix() {
    let one = Ss::gain(mat![[1.0]]);
    assert!(feedback(&one, &one, FeedbackSign::Negative).is_ok());
    let err = feedback(&one, &one, FeedbackSign::Positive).unwrap_err();
    match &err {
        SsError::IllPosed { what } => assert!(what.starts_with("I − DK·DG"), "{what}"),
        other => panic!("expected IllPosed, got {other:?}"),
    }
    assert!(
        err.to_string().starts_with("the interconnection is not well posed: I − DK·DG"),
        "{err}"
    );
    let minus_one = Ss::gain(mat![[-1.0]]);
    let err = feedback(&one, &minus_one, FeedbackSign::Negative).unwrap_err();
    assert!(
        matches!(err, SsError::IllPosed { ref what } if what.starts_with("I + DK·DG")),
        "{err}"
    );
}

#[test]
fn feedback_of_integrator_is_first_order_lag() {
    let t = integrator().feedback(&Ss::gain(mat![[2.0]]), FeedbackSign::default()).unwrap();
    assert_eq!((t.a()[(0, 0)], t.b()[(0, 0)], t.c()[(0, 0)], t.d()[(0, 0)]), (-2.0, 1.0, 1.0, 0.0));
}

#[test]
fn dimension_errors_carry_sizes() {
    let g = Ss::gain(Mat::zeros(2, 3));
    let h = Ss::gain(Mat::zeros(4, 5));
    let msg = |e: SsError| e.to_string();
    assert_eq!(msg(series(&g, &h).unwrap_err()), "series: G1 has 2 outputs but G2 has 5 inputs");
    assert_eq!(
        msg(parallel(&g, &h).unwrap_err()),
        "parallel: G1 has 2 outputs × 3 inputs but G2 has 4 outputs × 5 inputs"
    );
    assert!(
        matches!(feedback(&g, &h, FeedbackSign::Negative), Err(SsError::Dimension(m)) if m.contains("K is 4×5"))
    );
    assert!(
        matches!(hconcat(&[&g, &h]), Err(SsError::Dimension(m)) if m.contains("system 1 has 4"))
    );
    assert!(
        matches!(vconcat(&[&g, &h]), Err(SsError::Dimension(m)) if m.contains("system 1 has 5"))
    );
    assert!(matches!(append(&[]), Err(SsError::InvalidArgument(_))));
    assert!(
        matches!(select(&g, &[2], &[0]), Err(SsError::Dimension(m)) if m == "select: output index 2 is out of range: the system has 2 outputs")
    );
    assert!(matches!(scale_output(&g, Mat::zeros(1, 3).as_ref()), Err(SsError::Dimension(_))));
    assert!(matches!(scale_input(&g, Mat::zeros(2, 1).as_ref()), Err(SsError::Dimension(_))));
    assert!(matches!(scale(&g, f64::NAN), Err(SsError::InvalidArgument(_))));
    assert!(
        matches!(lft_lower(&g, &Ss::gain(Mat::zeros(1, 1)), 1, 2), Err(SsError::Dimension(m)) if m.contains("K must be 2×1"))
    );
    assert!(matches!(lft_lower(&g, &Ss::gain(Mat::zeros(4, 3)), 3, 4), Err(SsError::Dimension(_))));
    assert!(matches!(lft_upper(&h, &g), Err(SsError::Dimension(_))));
    assert!(matches!(star(&g, &h, 3, 0), Err(SsError::Dimension(_))));
    assert!(
        matches!(feedback_channels(&g, &Ss::gain(Mat::zeros(1, 1)), &[3], &[0], FeedbackSign::Negative), Err(SsError::Dimension(m)) if m.contains("feedin index 3"))
    );
}

#[test]
fn inverse_errors() {
    let err = inverse(&Ss::gain(Mat::zeros(2, 3))).unwrap_err();
    assert!(
        matches!(&err, SsError::NotInvertible(m) if m.contains("2 outputs and 3 inputs")),
        "{err}"
    );
    let err = inverse(&Ss::gain(mat![[1.0, 2.0], [2.0, 4.0]])).unwrap_err();
    assert!(matches!(&err, SsError::NotInvertible(m) if m.contains("singular")), "{err}");
    let g = Ss::gain(mat![[2.0]]).inverse().unwrap();
    assert_eq!(g.d()[(0, 0)], 0.5);
}

#[test]
fn mixed_time_domains_are_rejected() {
    let c = integrator();
    let d = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
    let d2 = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.2).unwrap();
    let mismatch = |r: Result<Ss, SsError>| matches!(r, Err(SsError::TimeDomainMismatch { .. }));
    assert!(mismatch(series(&c, &d)));
    assert!(mismatch(parallel(&d, &d2)));
    assert!(mismatch(feedback(&c, &d, FeedbackSign::Negative)));
    assert!(mismatch(append(&[&d, &d, &c])));
    assert!(mismatch(lft_lower(&append(&[&c, &c]).unwrap(), &d, 1, 1)));
    assert!(mismatch(star(&c, &d, 1, 1)));
    // A continuous static gain fits a discrete system; a discrete one does not fit a continuous one.
    let t = feedback(&d, &Ss::gain(mat![[1.0]]), FeedbackSign::Negative).unwrap();
    assert_eq!(t.time(), Time::Discrete { ts: 0.1 });
    assert_eq!(t.a()[(0, 0)], -0.5);
    let dgain = Ss::gain(mat![[1.0]]).with_time_domain(Time::Discrete { ts: 0.1 }).unwrap();
    assert!(mismatch(series(&c, &dgain)));
}

#[test]
fn select_by_name_errors() {
    let g = named(Ss::gain(Mat::zeros(2, 2)), &["a", "a"], &["y", "z"]);
    let sub = g.select_by_name(&["z"], &[]).unwrap();
    assert_eq!(sub.output_names(), ["z"]);
    let err = g.select_by_name(&["w"], &[]).unwrap_err();
    assert_eq!(err.to_string(), "signal `w` is not an output of the system (its outputs are y, z)");
    let err = g.select_by_name(&[], &["a"]).unwrap_err();
    assert!(
        err.to_string().starts_with("signal `a` names 2 inputs of the system (indices 0, 1)"),
        "{err}"
    );
}

#[test]
fn star_without_loop_channels_is_append() {
    let mut r = rng(7);
    let p1 = random_ss(&mut r, 2, 2, 1);
    let p2 = random_ss(&mut r, 1, 1, 2);
    assert_eq!(star(&p1, &p2, 0, 0).unwrap(), append(&[&p1, &p2]).unwrap());
}

#[test]
fn lft_ill_posed_names_d22_dk() {
    let p = Ss::gain(mat![[0.0, 1.0], [1.0, 1.0]]);
    let err = lft_lower(&p, &Ss::gain(mat![[1.0]]), 1, 1).unwrap_err();
    assert!(matches!(&err, SsError::IllPosed { what } if what.starts_with("I − D22·DK")), "{err}");
    let err =
        lft_upper(&Ss::gain(mat![[1.0]]), &Ss::gain(mat![[1.0, 0.0], [0.0, 0.0]])).unwrap_err();
    assert!(matches!(&err, SsError::IllPosed { what } if what.starts_with("I − DΔ·D11")), "{err}");
}

// --- connect -------------------------------------------------------------------------

#[test]
fn sum_parse() {
    let s = Sum::parse(" e =r-y + d ").unwrap();
    assert_eq!(s.output(), "e");
    assert_eq!(
        s.terms(),
        [
            (SumSign::Plus, "r".to_string()),
            (SumSign::Minus, "y".to_string()),
            (SumSign::Plus, "d".to_string())
        ]
    );
    assert_eq!(Sum::parse("u = -k").unwrap().terms(), [(SumSign::Minus, "k".to_string())]);
    for bad in ["e", "= r", "e = ", "e = r -", "e = r - - y", "e = r y", "a b = r", "e = r = y"] {
        assert!(matches!(Sum::parse(bad), Err(SsError::InvalidArgument(_))), "{bad}");
    }
    assert!(Sum::new("e", Vec::<(SumSign, String)>::new()).is_err());
}

proptest! {
    #![proptest_config(cfg())]

    #[test]
    fn connect_reproduces_feedback(seed in any::<u64>(), ng in 0usize..4, nk in 0usize..3) {
        let mut r = rng(seed);
        let g = random_ss(&mut r, ng, 2, 2);
        let k = random_ss(&mut r, nk, 2, 2);
        let expected = feedback(&g, &k, FeedbackSign::Negative);
        prop_assume!(!is_ill_posed(&expected));
        let expected = expected.unwrap();
        let gb = named(g, &["u1", "u2"], &["y1", "y2"]);
        let kb = named(k, &["y1", "y2"], &["v1", "v2"]);
        let sums = [Sum::parse("u1 = r1 - v1").unwrap(), Sum::parse("u2 = r2 - v2").unwrap()];
        let t = connect(&[gb, kb], &sums, &["r1", "r2"], &["y1", "y2"]).unwrap();
        prop_assert_eq!(t.input_names(), ["r1", "r2"]);
        prop_assert_eq!(t.output_names(), ["y1", "y2"]);
        // Same state order (G then K), so the same realization up to rounding.
        for (x, y) in [(t.a(), expected.a()), (t.b(), expected.b()), (t.c(), expected.c()), (t.d(), expected.d())] {
            testkit::assert_mat_close(x, y, 1e-10, 1e-10);
        }
        let s = random_s(&mut r);
        assert_cclose(&freq(&t, s), &freq(&expected, s), TOL);
    }
}

#[test]
fn connect_three_block_sysic_example() {
    // Plant P: u → yp, controller K: e → u, weight W: y → z; e = r − y, y = yp + d.
    let mut r = rng(5);
    let p = named(random_ss(&mut r, 2, 1, 1), &["u"], &["yp"]);
    let k = named(random_ss(&mut r, 1, 1, 1), &["e"], &["u"]);
    let w = named(random_ss(&mut r, 1, 1, 1), &["y"], &["z"]);
    let sums = [Sum::parse("e = r - y").unwrap(), Sum::parse("y = yp + d").unwrap()];
    let t = connect(&[p.clone(), k.clone(), w.clone()], &sums, &["r", "d"], &["z", "y", "e", "r"])
        .unwrap();
    assert_eq!(t.nstates(), 4);
    for _ in 0..5 {
        let s = random_s(&mut r);
        let (ps, ks, ws) = (freq(&p, s)[(0, 0)], freq(&k, s)[(0, 0)], freq(&w, s)[(0, 0)]);
        let one = c64::new(1.0, 0.0);
        let sens = one / (one + ps * ks);
        let (y_r, y_d) = (sens * ps * ks, sens);
        let expected = Mat::from_fn(4, 2, |i, j| match (i, j) {
            (0, 0) => ws * y_r,
            (0, 1) => ws * y_d,
            (1, 0) => y_r,
            (1, 1) => y_d,
            (2, 0) => one - y_r,
            (2, 1) => -y_d,
            (3, 0) => one,
            _ => c64::new(0.0, 0.0),
        });
        assert_cclose(&freq(&t, s), &expected, TOL);
    }
}

#[test]
fn connect_external_input_on_a_signal_is_injected() {
    // u = K e is also an external input: the plant sees u + du.
    let g = named(integrator(), &["u"], &["y"]);
    let k = named(Ss::gain(mat![[2.0]]), &["e"], &["u"]);
    let t =
        connect(&[g, k], &[Sum::parse("e = r - y").unwrap()], &["r", "u"], &["y", "u"]).unwrap();
    // y = (2r + du)/(s + 2); u output = 2(r − y) + du.
    let s = c64::new(0.3, 0.7);
    let f = freq(&t, s);
    let two = c64::new(2.0, 0.0);
    let one = c64::new(1.0, 0.0);
    let yr = two / (s + two);
    let yd = one / (s + two);
    let expected = Mat::from_fn(2, 2, |i, j| match (i, j) {
        (0, 0) => yr,
        (0, 1) => yd,
        (1, 0) => two * (one - yr),
        _ => one - two * yd,
    });
    assert_cclose(&f, &expected, TOL);
}

#[test]
fn connect_errors() {
    let g = named(integrator(), &["u"], &["y"]);
    let k = named(Ss::gain(mat![[2.0]]), &["e"], &["u"]);
    let sum = Sum::parse("e = r - y").unwrap();

    let err = connect(&[g.clone(), integrator(), k.clone()], &[], &["r"], &["y"]).unwrap_err();
    // Block 1's input `u1` is driven by nothing.
    assert_eq!(
        err.to_string(),
        "signal `u1` is never driven: it is an input of block 1 but no block or summing junction outputs it and it is not an external input"
    );
    let err = connect(&[g.clone(), k.clone()], &[], &["r"], &["y"]).unwrap_err();
    assert_eq!(
        err,
        SsError::Signal {
            name: "e".into(),
            problem: "is never driven: it is an input of block 1 but no block or summing junction outputs it and it is not an external input".into()
        }
    );

    let k2 = named(Ss::gain(mat![[1.0]]), &["y"], &["u"]);
    let err = connect(&[g.clone(), k.clone(), k2], std::slice::from_ref(&sum), &["r"], &["y"])
        .unwrap_err();
    assert_eq!(err.to_string(), "signal `u` is driven by two blocks: block 1 and block 2");
    let clash = Sum::parse("u = r").unwrap();
    let err = connect(&[g.clone(), k.clone()], &[sum.clone(), clash], &["r"], &["y"]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "signal `u` is driven by two blocks: block 1 and summing junction 1"
    );

    let err =
        connect(&[g.clone(), k.clone()], std::slice::from_ref(&sum), &["r"], &["q"]).unwrap_err();
    assert!(
        err.to_string().starts_with("signal `q` is requested as an output but does not exist"),
        "{err}"
    );
    let err = connect(&[g.clone(), k.clone()], std::slice::from_ref(&sum), &["r", "r"], &["y"])
        .unwrap_err();
    assert_eq!(err.to_string(), "signal `r` is listed twice as an external input");
    assert!(matches!(connect(&[], &[], &[], &[]), Err(SsError::InvalidArgument(_))));

    // Algebraic loop e = r − y, y = e through unit feedthroughs: I − Q·D is singular.
    let direct = named(Ss::gain(mat![[-1.0]]), &["e"], &["y"]);
    let err = connect(&[direct], std::slice::from_ref(&sum), &["r"], &["y"]).unwrap_err();
    match &err {
        SsError::IllPosed { what } => {
            assert!(
                what.starts_with("the algebraic loop through signals `y`, `e` (I − Q·D)"),
                "{what}"
            )
        }
        other => panic!("expected IllPosed, got {other:?}"),
    }
    // A non-singular algebraic loop closes.
    let half = named(Ss::gain(mat![[1.0]]), &["e"], &["y"]);
    let t = connect(&[half], &[sum], &["r"], &["y"]).unwrap();
    assert!((t.d()[(0, 0)] - 0.5).abs() < 1e-15);

    let dd = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
    let dd = named(dd, &["y"], &["w"]);
    assert!(matches!(
        connect(&[g, k, dd], &[Sum::parse("e = r - y").unwrap()], &["r"], &["w"]),
        Err(SsError::TimeDomainMismatch { .. })
    ));
}
