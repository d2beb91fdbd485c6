use faer::Mat;
use statespace::Ss;
use synth::{HinfOptions, HinfProblem, hinfsyn};
use testkit::refdata::{load, mat, num};
fn block(c: &serde_json::Value, key: &str, rows: usize, cols: usize) -> Mat<f64> {
    let m = mat(&c[key]);
    if m.nrows() == rows && m.ncols() == cols { m } else { Mat::zeros(rows, cols) }
}
#[test]
fn dbg() {
    let data = load("hinfsyn.json");
    let mut out = String::new();
    for c in data["cases"].as_array().unwrap() {
        let n = c["n"].as_u64().unwrap() as usize;
        let (m1, p1) = (c["m1"].as_u64().unwrap() as usize, c["p1"].as_u64().unwrap() as usize);
        let nmeas = c["nmeas"].as_u64().unwrap() as usize;
        let ncon = c["ncon"].as_u64().unwrap() as usize;
        let a = block(c, "A", n, n);
        let b1 = block(c, "B1", n, m1); let b2 = block(c, "B2", n, ncon);
        let c1 = block(c, "C1", p1, n); let c2 = block(c, "C2", nmeas, n);
        let d11 = block(c, "D11", p1, m1); let d12 = block(c, "D12", p1, ncon);
        let d21 = block(c, "D21", nmeas, m1); let d22 = block(c, "D22", nmeas, ncon);
        let b = Mat::from_fn(n, m1 + ncon, |i, j| if j < m1 { b1[(i, j)] } else { b2[(i, j - m1)] });
        let cc = Mat::from_fn(p1 + nmeas, n, |i, j| if i < p1 { c1[(i, j)] } else { c2[(i - p1, j)] });
        let d = Mat::from_fn(p1 + nmeas, m1 + ncon, |i, j| match (i < p1, j < m1) {
            (true, true) => d11[(i, j)], (true, false) => d12[(i, j - m1)],
            (false, true) => d21[(i - p1, j)], (false, false) => d22[(i - p1, j - m1)] });
        let p = Ss::new(a, b, cc, d).unwrap();
        let t = std::time::Instant::now();
        let sol = hinfsyn(&HinfProblem { plant: &p, nmeas, ncon }, &HinfOptions::default()).unwrap();
        let h = statespace::norm::hinfnorm(&sol.closed_loop, 1e-8).unwrap();
        out += &format!("{}: gamma {} opt {} rel {:.2e} norm {} steps {} rcond {:?} rcz {:e} t {:?}\n", c["name"], sol.gamma, num(&c["gamma_opt"]), sol.gamma/num(&c["gamma_opt"])-1.0, h.norm, sol.history.len(), sol.rcond, sol.rcond_coupling, t.elapsed());
    }
    panic!("{out}");
}
