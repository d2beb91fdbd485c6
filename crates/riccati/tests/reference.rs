//! Reference-value tests against `tests/data/care.json` and `tests/data/lyap.json`
//! (SLICOT sb02md/sb02od/sb03md/sb04md, scipy and Octave runs, with Newton-refined
//! solutions; see `tests/data/README.md`).
//!
//! Acceptance: our relative residual (the same formula as the file's `relres`) is no worse
//! than 10× the best peer's, with a floor of `n·ε` below which residuals are rounding noise
//! (one peer reports 2e-29 on a 2×2 case where every double-precision residual evaluation
//! has an error of order ε). The solution is also compared with the refined `X`: within
//! 100× the best peer's error for CARE, and within 10× the worst peer's for the linear
//! equations (whose forward error is governed by `1/sep` and the Schur forms' backward
//! error).

use faer::Mat;
use riccati::{CareMethod, CareOptions, CareProblem, care};
use serde_json::Value;
use testkit::refdata::{load, mat, num};

fn peers_best(v: &Value) -> f64 {
    v.as_object().expect("relres is an object").values().map(num).fold(f64::INFINITY, f64::min)
}

fn peers_worst(v: &Value) -> f64 {
    v.as_object().expect("an object of peers").values().map(num).fold(0.0, f64::max)
}

fn rel_diff(a: &Mat<f64>, b: &Mat<f64>) -> f64 {
    testkit::frob((a - b).as_ref()) / testkit::frob(b.as_ref()).max(f64::MIN_POSITIVE)
}

/// `x ≤ bound`, false for NaN.
fn within(x: f64, bound: f64) -> bool {
    x <= bound
}

fn floor(n: usize) -> f64 {
    n as f64 * f64::EPSILON
}

fn run_care(method: CareMethod) -> Vec<String> {
    let data = load("care.json");
    let mut failures = Vec::new();
    for case in data["cases"].as_array().expect("cases") {
        let name = case["name"].as_str().unwrap_or("?");
        let (a, b, q, r) = (mat(&case["A"]), mat(&case["B"]), mat(&case["Q"]), mat(&case["R"]));
        let x_ref = mat(&case["X"]);
        let n = a.nrows();
        let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
        let opts = CareOptions { method, ..CareOptions::default() };
        match care(&p, &opts) {
            Err(e) => failures.push(format!("{name} ({method:?}): error {e}")),
            Ok(sol) => {
                let best = peers_best(&case["relres"]);
                let bound = 10.0 * best.max(floor(n));
                if !within(sol.residual, bound) {
                    failures.push(format!(
                        "{name} ({method:?}): relres {:e} > 10 × max(best peer {best:e}, nε)",
                        sol.residual
                    ));
                }
                if !sol.closed_loop_poles.iter().all(|l| l.re < 0.0) {
                    failures.push(format!("{name} ({method:?}): not stabilizing"));
                }
                // The refined X is exact to about cond·ε; peers' errors (relerr_vs_refined)
                // show what double precision attains on each case.
                let peer_err = case["relerr_vs_refined"]
                    .as_object()
                    .map(|o| o.values().map(num).fold(f64::INFINITY, f64::min))
                    .unwrap_or(f64::NAN);
                let err = rel_diff(&sol.x, &x_ref);
                if !within(err, 100.0 * peer_err.max(floor(n))) {
                    failures.push(format!(
                        "{name} ({method:?}): ‖X − X_ref‖/‖X_ref‖ = {err:e}, best peer {peer_err:e}"
                    ));
                }
            }
        }
    }
    failures
}

#[test]
fn care_schur_matches_peers() {
    let f = run_care(CareMethod::Schur);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

#[test]
fn care_extended_pencil_matches_peers() {
    let f = run_care(CareMethod::ExtendedPencil);
    assert!(f.is_empty(), "{}", f.join("\n"));
}

#[test]
fn lyapunov_sylvester_stein_match_peers() {
    let data = load("lyap.json");
    let mut failures = Vec::new();
    for case in data["lyapunov"].as_array().expect("lyapunov") {
        let name = case["name"].as_str().unwrap_or("?");
        let (a, q, x_ref) = (mat(&case["A"]), mat(&case["Q"]), mat(&case["X"]));
        let n = a.nrows();
        match riccati::lyap(a.as_ref(), q.as_ref()) {
            Err(e) => failures.push(format!("{name}: error {e}")),
            Ok(sol) => {
                let best = peers_best(&case["relres"]);
                if !within(sol.residual, 10.0 * best.max(floor(n))) {
                    failures
                        .push(format!("{name}: relres {:e} vs best peer {best:e}", sol.residual));
                }
                let peer_err = peers_worst(&case["relerr_vs_refined"]);
                let err = rel_diff(&sol.x, &x_ref);
                if !within(err, 10.0 * peer_err.max(floor(n))) {
                    failures.push(format!("{name}: relerr {err:e} vs worst peer {peer_err:e}"));
                }
            }
        }
    }
    for case in data["sylvester"].as_array().expect("sylvester") {
        let name = case["name"].as_str().unwrap_or("?");
        let (a, b, c, x_ref) = (mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), mat(&case["X"]));
        // The file's convention is AX + XB + C = 0; ours is AX + XB = C.
        let neg_c = Mat::from_fn(c.nrows(), c.ncols(), |i, j| -c[(i, j)]);
        match riccati::sylvester(a.as_ref(), b.as_ref(), neg_c.as_ref()) {
            Err(e) => failures.push(format!("{name}: error {e}")),
            Ok(sol) => {
                let best = peers_best(&case["relres"]);
                let n = a.nrows().max(b.nrows());
                if !within(sol.residual, 10.0 * best.max(floor(n))) {
                    failures
                        .push(format!("{name}: relres {:e} vs best peer {best:e}", sol.residual));
                }
                let peer_err = peers_worst(&case["relerr_vs_refined"]);
                let err = rel_diff(&sol.x, &x_ref);
                if !within(err, 10.0 * peer_err.max(floor(n))) {
                    failures.push(format!("{name}: relerr {err:e} vs worst peer {peer_err:e}"));
                }
            }
        }
    }
    for case in data["stein"].as_array().expect("stein") {
        let name = case["name"].as_str().unwrap_or("?");
        let (a, q, x_ref) = (mat(&case["A"]), mat(&case["Q"]), mat(&case["X"]));
        let n = a.nrows();
        match riccati::dlyap(a.as_ref(), q.as_ref()) {
            Err(e) => failures.push(format!("{name}: error {e}")),
            Ok(sol) => {
                let peer_err = peers_worst(&case["relerr_vs_refined"]);
                let err = rel_diff(&sol.x, &x_ref);
                if !within(err, 10.0 * peer_err.max(floor(n))) {
                    failures.push(format!("{name}: relerr {err:e} vs worst peer {peer_err:e}"));
                }
                if !within(sol.residual, 10.0 * floor(n)) {
                    failures.push(format!("{name}: relres {:e}", sol.residual));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
