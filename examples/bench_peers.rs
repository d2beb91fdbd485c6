//! dkit's side of the peer timing comparison (`bench/compare.py`, issue 3).
//!
//! Usage: `cargo run --release --example bench_peers -- bench/out/problems.json`
//!
//! Reads the problems written by `bench/peers.py` (a JSON object `{name: problem}`, matrices
//! as row-major nested lists; kinds `care` {A, B, Q, R}, `hinfnorm` {A, B, C, D}, `balred` {A, B, C, D, order} and
//! `hinfsyn` {A, B, C, D, nmeas, ncon}), times `riccati::care` (Hamiltonian Schur method,
//! default options), `statespace::norm::hinfnorm` (default tolerance),
//! `reduce::balanced_truncation` (square-root, given order) and `synth::hinfsyn` (Riccati
//! method, default γ tolerance) single-threaded (faer `Par::Seq`), and
//! prints `{name: median seconds}` to stdout in the order (kind, n). Timing follows
//! `bench/peers.py`: one warm-up run, then at least 3 and at most 50 runs within ~0.5 s.

// This program's output *is* its stdout (read by bench/compare.py); errors go to stderr.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use faer::Mat;
use serde_json::Value;
use std::process::ExitCode;
use std::time::Instant;

fn matrix(v: &Value, what: &str) -> Result<Mat<f64>, String> {
    let rows = v.as_array().ok_or_else(|| format!("{what} is not a list of rows"))?;
    let ncols = rows.first().and_then(Value::as_array).map_or(0, Vec::len);
    let mut m = Mat::<f64>::zeros(rows.len(), ncols);
    for (i, row) in rows.iter().enumerate() {
        let row = row.as_array().ok_or_else(|| format!("{what}: row {i} is not a list"))?;
        if row.len() != ncols {
            return Err(format!("{what}: row {i} has {} entries, row 0 has {ncols}", row.len()));
        }
        for (j, x) in row.iter().enumerate() {
            m[(i, j)] = x.as_f64().ok_or_else(|| format!("{what}[{i}][{j}] is not a number"))?;
        }
    }
    Ok(m)
}

/// Median wall-clock seconds of `f`, timed as bench/peers.py does.
fn median_time(mut f: impl FnMut() -> Result<(), String>) -> Result<f64, String> {
    f()?;
    let mut times = Vec::new();
    let start = Instant::now();
    while times.len() < 3 || (start.elapsed().as_secs_f64() < 0.5 && times.len() < 50) {
        let t0 = Instant::now();
        f()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let k = times.len();
    Ok(if k % 2 == 1 { times[k / 2] } else { 0.5 * (times[k / 2 - 1] + times[k / 2]) })
}

fn time_problem(name: &str, p: &Value) -> Result<f64, String> {
    let get = |k: &str| matrix(&p[k], &format!("{name}: {k}"));
    match p["kind"].as_str() {
        Some("care") => {
            let (a, b, q, r) = (get("A")?, get("B")?, get("Q")?, get("R")?);
            let problem = riccati::CareProblem {
                a: a.as_ref(),
                b: b.as_ref(),
                q: q.as_ref(),
                r: r.as_ref(),
                s: None,
            };
            let opts = riccati::CareOptions::default();
            median_time(|| {
                riccati::care(&problem, &opts).map(|_| ()).map_err(|e| format!("{name}: {e}"))
            })
        }
        Some("hinfnorm") => {
            let sys = statespace::Ss::new(get("A")?, get("B")?, get("C")?, get("D")?)
                .map_err(|e| format!("{name}: {e}"))?;
            median_time(|| {
                statespace::norm::hinfnorm(&sys, 0.0)
                    .map(|_| ())
                    .map_err(|e| format!("{name}: {e}"))
            })
        }
        Some("balred") => {
            let sys = statespace::Ss::new(get("A")?, get("B")?, get("C")?, get("D")?)
                .map_err(|e| format!("{name}: {e}"))?;
            let order = p["order"].as_u64().ok_or_else(|| format!("{name}: no order"))? as usize;
            let opts = reduce::BalredOptions::order(order);
            median_time(|| {
                reduce::balanced_truncation(&sys, &opts)
                    .map(|_| ())
                    .map_err(|e| format!("{name}: {e}"))
            })
        }
        Some("hinfsyn") => {
            let plant = statespace::Ss::new(get("A")?, get("B")?, get("C")?, get("D")?)
                .map_err(|e| format!("{name}: {e}"))?;
            let count = |k: &str| {
                p[k].as_u64().map(|v| v as usize).ok_or_else(|| format!("{name}: no {k}"))
            };
            let problem =
                synth::HinfProblem { plant: &plant, nmeas: count("nmeas")?, ncon: count("ncon")? };
            let opts = synth::HinfOptions::default();
            median_time(|| {
                synth::hinfsyn(&problem, &opts).map(|_| ()).map_err(|e| format!("{name}: {e}"))
            })
        }
        other => Err(format!("{name}: unknown problem kind {other:?}")),
    }
}

fn run(path: &str) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
    let problems: Value =
        serde_json::from_str(&text).map_err(|e| format!("bad JSON in {path}: {e}"))?;
    let problems = problems
        .as_object()
        .ok_or_else(|| format!("{path}: expected an object {{name: problem}}"))?;
    let mut order: Vec<(&String, &Value)> = problems.iter().collect();
    let key = |p: &Value| {
        (p["kind"].as_str().unwrap_or("").to_owned(), p["A"].as_array().map_or(0, Vec::len))
    };
    order.sort_by_key(|(_, p)| key(p));
    let mut out = Vec::new();
    for (name, p) in order {
        // A solver failure on one problem is reported (stderr, and as `null` so the table
        // shows it) instead of ending the run: every other comparison still lands.
        let k = serde_json::to_string(name).map_err(|e| e.to_string())?;
        match time_problem(name, p) {
            Ok(t) => out.push(format!("{k}: {t:e}")),
            Err(e) => {
                eprintln!("bench_peers: {e}");
                out.push(format!("{k}: null"));
            }
        }
    }
    Ok(format!("{{{}}}", out.join(", ")))
}

fn main() -> ExitCode {
    faer::set_global_parallelism(faer::Par::Seq);
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: bench_peers <problems.json>");
        return ExitCode::from(2);
    };
    match run(&path) {
        Ok(json) => {
            println!("{json}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("bench_peers: {e}");
            ExitCode::FAILURE
        }
    }
}
