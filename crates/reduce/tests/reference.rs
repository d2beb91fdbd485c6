//! Reference values from `tests/data/reduce.json`: Hankel singular values from SLICOT
//! `AB09AD` (peers: `AB13AD` via Octave, python-control), balanced-truncation errors
//! `‖G − G_r‖∞` of SLICOT `AB09AD` (square root), and Hankel-norm-approximation errors of
//! SLICOT `AB09JD` (Octave `hnamodred`). See the file's `conventions` field.
//!
//! Checks: HSVs within `1e-8·σ₁`; our errors are within the a priori bounds and no worse than
//! SLICOT's by more than 1 %. Errors are measured with `statespace::norm::hinfnorm`.

use faer::Mat;
use reduce::{
    BalredOptions, HankelOptions, Method, Order, Projection, balanced_truncation,
    hankel_norm_approximation, hsvd,
};
use serde_json::Value;
use statespace::Ss;
use statespace::interconnect::difference;
use statespace::norm::hinfnorm;
use testkit::refdata::{load, mat, num, vec};

fn system(case: &Value) -> Ss {
    let d = mat(&case["D"]);
    let (p, m) = (num(&case["p"]) as usize, num(&case["m"]) as usize);
    let d = if d.nrows() == p && d.ncols() == m { d } else { Mat::zeros(p, m) };
    Ss::new(mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), d).unwrap()
}

fn err(g: &Ss, h: &Ss) -> f64 {
    hinfnorm(&difference(g, h).unwrap(), 0.0).unwrap().norm
}

fn cases() -> Vec<Value> {
    load("reduce.json")["cases"].as_array().unwrap().clone()
}

#[test]
fn hankel_singular_values_match_slicot() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let g = system(&case);
        let want = vec(&case["hsv"]);
        let h = hsvd(&g, 0.0).unwrap();
        assert_eq!(h.values.len(), want.len());
        let worst = h.values.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(worst <= 1e-8 * want[0], "{name}: max |Δσ| / σ₁ = {:e}", worst / want[0]);
    }
}

#[test]
fn balanced_truncation_errors() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let g = system(&case);
        for red in case["reductions"].as_array().unwrap() {
            let r = num(&red["r"]) as usize;
            let bound = num(&red["bound_2sum_tail_distinct"]);
            let slicot = num(&red["bt_hinf_error"]);
            // Both projections on the moderate cases, the square root alone on n = 120 (test time).
            let projections: &[Projection] = if g.nstates() <= 60 {
                &[Projection::SquareRoot, Projection::BalancingFree]
            } else {
                &[Projection::SquareRoot]
            };
            for &projection in projections {
                let o = BalredOptions { order: Order::Fixed(r), projection, ..Default::default() };
                let out = balanced_truncation(&g, &o).unwrap();
                assert_eq!(out.order, r, "{name} r = {r}");
                assert!(
                    (out.error_bound - bound).abs() <= 1e-6 * bound,
                    "{name} r = {r}: bound {} vs {bound}",
                    out.error_bound
                );
                let e = err(&g, &out.system);
                assert!(
                    e <= bound * (1.0 + 1e-8),
                    "{name} r = {r} {projection:?}: {e} > bound {bound}"
                );
                assert!(
                    e <= slicot * 1.01,
                    "{name} r = {r} {projection:?}: {e} vs SLICOT {slicot}"
                );
            }
        }
    }
}

#[test]
fn singular_perturbation_within_bound() {
    for case in cases().iter().filter(|c| num(&c["n"]) <= 60.0) {
        let name = case["name"].as_str().unwrap();
        let g = system(case);
        for red in case["reductions"].as_array().unwrap() {
            let r = num(&red["r"]) as usize;
            let bound = num(&red["bound_2sum_tail_distinct"]);
            let o = BalredOptions {
                order: Order::Fixed(r),
                method: Method::SingularPerturbation,
                ..Default::default()
            };
            let out = balanced_truncation(&g, &o).unwrap();
            let e = err(&g, &out.system);
            assert!(e <= bound * (1.0 + 1e-8), "{name} r = {r}: SPA {e} > bound {bound}");
        }
    }
}

#[test]
fn hankel_norm_approximation_errors() {
    for case in cases() {
        let name = case["name"].as_str().unwrap();
        let g = system(&case);
        for red in case["reductions"].as_array().unwrap() {
            let r = num(&red["r"]) as usize;
            let bound = num(&red["bound_2sum_tail_distinct"]) / 2.0;
            let lower = num(&red["sigma_r_plus_1"]);
            let slicot = num(&red["hna_hinf_error_octave_ab09jd"]);
            let out = hankel_norm_approximation(&g, &HankelOptions::order(r)).unwrap();
            assert_eq!(out.order, r);
            // The routine measured its error with hinfnorm to choose its D term; check that
            // measurement independently on the smaller cases.
            let e = out.measured_error.unwrap();
            if g.nstates() <= 20 {
                let again = err(&g, &out.system);
                assert!((again - e).abs() <= 1e-8 * e, "{name} r = {r}: {again} vs measured {e}");
            }
            assert!(e >= lower * (1.0 - 1e-8), "{name} r = {r}: {e} below σ_(r+1) = {lower}");
            assert!(e <= bound * (1.0 + 1e-8), "{name} r = {r}: {e} > bound {bound}");
            assert!(e <= slicot * 1.01, "{name} r = {r}: {e} vs SLICOT AB09JD {slicot}");
        }
    }
}
