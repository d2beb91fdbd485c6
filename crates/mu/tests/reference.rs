//! Reference values from `tests/data/mu.json` (cvxpy + clarabel SDP with bisection and SLICOT
//! ab13md for the upper bounds; power-iteration lower bounds with certified Δ; see the file's
//! `conventions`).
//!
//! Checks: our lower bound ≥ their lower bound·(1 − 1e-3), our upper bound ≤ their best
//! certified upper bound·(1 + 1e-3), and on the frequency cases the peak of the upper bound
//! within 1e-3 of theirs. The rank-one mixed cases are also checked against the closed form
//! of rank-one μ (Young 1994), computed here independently of the file.

use dscale::{Block, BlockStructure};
use faer::{Mat, c64};
use mu::{MussvOptions, Refinement, SweepOptions, UpperChoice, mussv, mussv_system};
use serde_json::Value;
use statespace::Ss;
use testkit::refdata;

mod common;
use common::rank_one_mixed_mu;

fn cmat(v: &Value) -> Mat<c64> {
    let re = refdata::mat(&v["re"]);
    let im = refdata::mat(&v["im"]);
    Mat::from_fn(re.nrows(), re.ncols(), |i, j| c64::new(re[(i, j)], im[(i, j)]))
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
                other => panic!("unknown block type {other}"),
            }
        })
        .collect();
    BlockStructure::new(blocks).expect("valid structure")
}

#[test]
fn constant_matrices_match_the_reference_bounds() {
    let data = refdata::load("mu.json");
    let cases = data["cases"].as_array().expect("cases");
    assert!(cases.len() >= 20);
    let mut failures = Vec::new();
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        let s = structure(&case["structure"]);
        let m = cmat(&case["M"]);
        let upper = if s.has_real() { UpperChoice::Lmi } else { UpperChoice::Fast };
        let b = mussv(m.as_ref(), &s, &MussvOptions { upper, ..MussvOptions::default() })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let lb = refdata::num(&case["lb"]);
        let ub = refdata::num(&case["mu_upper"]);
        if b.lower < lb * (1.0 - 1e-3) {
            failures.push(format!("{name}: lower {} < reference {lb}", b.lower));
        }
        if b.upper > ub * (1.0 + 1e-3) {
            failures.push(format!("{name}: upper {} > reference {ub}", b.upper));
        }
        assert!(b.lower <= b.upper * (1.0 + 1e-9), "{name}: lower {} > upper {}", b.lower, b.upper);
        assert!(b.singularity_residual < 1e-6, "{name}: residual {}", b.singularity_residual);
        if case["kind"] == "exact" {
            assert!(b.gap < 1e-3, "{name}: gap {} on an exact case", b.gap);
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn frequency_sweeps_match_the_reference_peak() {
    let data = refdata::load("mu.json");
    for case in data["frequency_cases"].as_array().expect("frequency cases") {
        let name = case["name"].as_str().unwrap_or("?");
        let s = structure(&case["structure"]);
        let sys = Ss::new(
            refdata::mat(&case["A"]),
            refdata::mat(&case["B"]),
            refdata::mat(&case["C"]),
            refdata::mat(&case["D"]),
        )
        .expect("consistent system");
        let omega = refdata::vec(&case["omega"]);
        let ub_ref = refdata::vec(&case["mu_upper"]);
        let upper = if s.has_real() { UpperChoice::Lmi } else { UpperChoice::Fast };
        let opts = SweepOptions { upper, refinement: Refinement::Off, ..SweepOptions::default() };
        let r =
            mussv_system(&sys, &s, Some(&omega), &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
        for (k, (&ours, &theirs)) in r.upper.iter().zip(&ub_ref).enumerate() {
            assert!(ours <= theirs * (1.0 + 1e-3), "{name}: ω[{k}] upper {ours} > {theirs}");
        }
        let peak = refdata::num(&case["peak_ub"]);
        let rel = (r.peak_upper - peak).abs() / peak;
        assert!(rel < 1e-3, "{name}: peak {} vs {peak}", r.peak_upper);
        let peak_lb = refdata::num(&case["peak_lb_on_grid"]);
        assert!(
            r.peak_lower >= peak_lb * (1.0 - 1e-3),
            "{name}: peak lower {} < {peak_lb}",
            r.peak_lower
        );
    }
}

#[test]
fn rank_one_mixed_cases_reach_the_closed_form() {
    let data = refdata::load("mu.json");
    let mut checked = 0;
    for case in data["cases"].as_array().expect("cases") {
        let name = case["name"].as_str().unwrap_or("?");
        let s = structure(&case["structure"]);
        if !s.has_real() {
            continue;
        }
        let m = cmat(&case["M"]);
        let Some(exact) = rank_one_mixed_mu(&m, &s) else { continue };
        checked += 1;
        let b = mussv(
            m.as_ref(),
            &s,
            &MussvOptions { upper: UpperChoice::Lmi, ..MussvOptions::default() },
        )
        .unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(b.lower >= exact * (1.0 - 1e-6), "{name}: lower {} < exact {exact}", b.lower);
        assert!(b.lower <= exact * (1.0 + 1e-7), "{name}: lower {} > exact {exact}", b.lower);
        assert!(b.upper >= exact * (1.0 - 1e-9), "{name}: upper {} < exact {exact}", b.upper);
        if case["kind"] == "rank1_exact" {
            let lb = refdata::num(&case["lb"]);
            assert!((exact - lb).abs() <= 1e-6 * lb, "{name}: closed form {exact} vs file {lb}");
        }
    }
    assert!(checked >= 2, "expected the rank-one mixed cases in mu.json, found {checked}");
}
