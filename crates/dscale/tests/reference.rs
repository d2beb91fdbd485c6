//! Reference values: `tests/data/mu.json` (LMI upper bounds from cvxpy + clarabel with
//! bisection, and SLICOT ab13md; `mu_upper` is the smallest certified one, see the file's
//! `conventions`). Our LMI bound must be within 1e-4 relative of it, the fast bound (complex
//! structures) within 1e-3, and every upper bound must lie above the file's certified lower
//! bound `lb`.

use dscale::{
    Block, BlockStructure, FastOptions, LmiOptions, SolverStatus, UpperMethod, certify,
    upper_bound_fast, upper_bound_lmi,
};
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};
use serde_json::Value;
use testkit::refdata::{load, mat, num};

/// A complex matrix `{"re": [[..]], "im": [[..]]}` (or a real nested list).
fn cmat(v: &Value) -> Mat<c64> {
    match v {
        Value::Object(o) => {
            let re = mat(&o["re"]);
            let im = mat(&o["im"]);
            Mat::from_fn(re.nrows(), re.ncols(), |i, j| c64::new(re[(i, j)], im[(i, j)]))
        }
        other => {
            let re = mat(other);
            Mat::from_fn(re.nrows(), re.ncols(), |i, j| c64::new(re[(i, j)], 0.0))
        }
    }
}

fn structure(v: &Value) -> BlockStructure {
    let blocks = v
        .as_array()
        .expect("structure list")
        .iter()
        .map(|b| {
            let size = b["size"].as_u64().expect("size") as usize;
            match b["type"].as_str().expect("type") {
                "full_complex" => Block::Full { rows: size, cols: size },
                "repeated_complex_scalar" => Block::RepeatedComplex { size },
                "real_scalar" => Block::RepeatedReal { size },
                t => panic!("unknown block type {t}"),
            }
        })
        .collect();
    BlockStructure::new(blocks).expect("valid structure")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn constant_matrices_match_the_reference_lmi_bounds() {
    let data = load("mu.json");
    let cases = data["cases"].as_array().expect("cases");
    assert!(!cases.is_empty());
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        let s = structure(&case["structure"]);
        let m = cmat(&case["M"]);
        let reference = num(&case["mu_upper"]);
        let lb = num(&case["lb"]);

        let lmi = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
        assert!(rel(lmi.bound, reference) <= 1e-4, "{name}: LMI {} vs {reference}", lmi.bound);
        assert!(lmi.bound >= lb * (1.0 - 1e-9), "{name}: LMI {} below lb {lb}", lmi.bound);
        // On rank-one mixed cases the D, G optimum is approached only as (D, G) → ∞, where
        // the certificate's rounding allowance (`certify`) keeps the bracket from closing to
        // 1e-7: the bracketing may end at its SDP budget with a bound still within 1e-4.
        let unbounded_optimum = case["kind"] == "rank1_exact" && s.has_real();
        assert!(
            matches!(lmi.status, SolverStatus::Converged | SolverStatus::ReducedAccuracy)
                || unbounded_optimum && lmi.status == SolverStatus::MaxIterations,
            "{name}: {:?}",
            lmi.status
        );
        let expect = if s.has_real() { UpperMethod::LmiDG } else { UpperMethod::LmiD };
        assert_eq!(lmi.method, expect);
        // The bound is the certificate of the returned scalings.
        let again = certify(m.as_ref(), &lmi.d, lmi.g.as_ref()).unwrap();
        assert!(rel(again, lmi.bound) <= 1e-12, "{name}");

        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        assert!(fast.bound >= lb * (1.0 - 1e-9), "{name}: fast {} below lb {lb}", fast.bound);
        assert!(
            fast.bound >= lmi.bound * (1.0 - 1e-6),
            "{name}: fast {} < LMI {}",
            fast.bound,
            lmi.bound
        );
        if !s.has_real() {
            assert!(
                rel(fast.bound, reference) <= 1e-3,
                "{name}: fast {} vs {reference}",
                fast.bound
            );
        }
    }
}

/// M(jω) = C (jωI − A)⁻¹ B + D.
fn freq_response(a: &Mat<f64>, b: &Mat<f64>, c: &Mat<f64>, d: &Mat<f64>, w: f64) -> Mat<c64> {
    let n = a.nrows();
    let lhs = Mat::from_fn(n, n, |i, j| c64::new(-a[(i, j)], if i == j { w } else { 0.0 }));
    let bc = Mat::from_fn(b.nrows(), b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
    let x = lhs.partial_piv_lu().solve(&bc);
    let cc = Mat::from_fn(c.nrows(), c.ncols(), |i, j| c64::new(c[(i, j)], 0.0));
    let y = cc * x;
    Mat::from_fn(y.nrows(), y.ncols(), |i, j| y[(i, j)] + c64::new(d[(i, j)], 0.0))
}

#[test]
fn frequency_sweeps_match_the_reference_at_sample_points() {
    let data = load("mu.json");
    for case in data["frequency_cases"].as_array().expect("frequency cases") {
        let name = case["name"].as_str().unwrap_or("?");
        let s = structure(&case["structure"]);
        let (a, b, c, d) = (mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), mat(&case["D"]));
        let omega = testkit::refdata::vec(&case["omega"]);
        let upper = testkit::refdata::vec(&case["mu_upper"]);
        // Every 6th grid point keeps the test quick; warm starts carry D along the grid.
        let mut warm = None;
        for k in (0..omega.len()).step_by(6) {
            let m = freq_response(&a, &b, &c, &d, omega[k]);
            let opts = LmiOptions { warm_start: warm.take(), ..LmiOptions::default() };
            let lmi = upper_bound_lmi(m.as_ref(), &s, &opts).unwrap();
            assert!(
                rel(lmi.bound, upper[k]) <= 1e-4,
                "{name} ω = {}: LMI {} vs {}",
                omega[k],
                lmi.bound,
                upper[k]
            );
            if !s.has_real() {
                let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
                assert!(rel(fast.bound, upper[k]) <= 1e-3, "{name} ω = {}", omega[k]);
            }
            warm = Some(lmi.d);
        }
    }
}
