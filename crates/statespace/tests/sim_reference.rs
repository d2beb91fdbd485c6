//! Reference-value tests of `step` and `lsim` against `tests/data/sim.json`
//! (exact solutions by augmented matrix exponentials per interval, first-order-hold inputs;
//! cross-checked there with python-control and scipy — see the file's `conventions`).

use faer::Mat;
use statespace::Ss;
use statespace::time::{lsim, step};
use testkit::refdata::{load, mat, num, vec};

/// `max |got − want| ≤ rel · max(1, max |want|)` over one output row (want is p × len(T)).
fn check(name: &str, what: &str, got: &Mat<f64>, want: &Mat<f64>, rel: f64) {
    assert_eq!((got.ncols(), got.nrows()), (want.nrows(), want.ncols()), "{name} {what}: sizes");
    for i in 0..want.nrows() {
        let scale = (0..want.ncols()).map(|k| want[(i, k)].abs()).fold(1.0, f64::max);
        for k in 0..want.ncols() {
            let d = (got[(k, i)] - want[(i, k)]).abs();
            assert!(
                d <= rel * scale,
                "{name} {what}: output {i} sample {k}: {} vs {} (|diff| {d:e})",
                got[(k, i)],
                want[(i, k)]
            );
        }
    }
}

#[test]
fn step_and_forced_responses_match_exact_solutions() {
    let data = load("sim.json");
    let cases = data["cases"].as_array().expect("cases");
    assert!(!cases.is_empty());
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        let g = Ss::new(mat(&case["A"]), mat(&case["B"]), mat(&case["C"]), mat(&case["D"]))
            .expect("model");
        let t = vec(&case["T"]);
        let steps = step(&g, Some(&t)).expect("step");
        for s in case["step"].as_array().expect("step list") {
            let j = num(&s["input"]) as usize;
            check(name, &format!("step from input {j}"), &steps[j].y, &mat(&s["y_exact"]), 1e-9);
        }
        let f = &case["forced"];
        if f.is_null() {
            continue;
        }
        let u = mat(&f["U"]).transpose().to_owned(); // m × len(T) → samples × inputs
        let x0 = vec(&f["x0"]);
        let r = lsim(&g, u.as_ref(), &t, Some(&x0)).expect("lsim");
        check(name, "forced response", &r.y, &mat(&f["y_exact"]), 1e-9);
        let xf = vec(&f["x_exact_final"]);
        let last = r.x.nrows() - 1;
        let scale = xf.iter().fold(1.0_f64, |a, v| a.max(v.abs()));
        for (i, want) in xf.iter().enumerate() {
            assert!((r.x[(last, i)] - want).abs() <= 1e-9 * scale, "{name}: final state {i}");
        }
    }
}
