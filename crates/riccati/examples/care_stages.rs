//! Stage timing of `riccati::care` on the peer benchmark's own problems
//! (`bench/out/problems.json`, written by `bench/peers.py`), to see where the time of one
//! problem goes and how the QR kernels of `linalg::schur::real_schur_with` compare on its
//! Hamiltonian.
//!
//! Run single-threaded in release mode:
//! `RAYON_NUM_THREADS=1 cargo run --release -p riccati --example care_stages --
//! bench/out/problems.json "care n=100" ...` (default: the four `care n=…` problems).
//!
//! Output (stderr), per problem, medians of several runs in milliseconds: `care` (default
//! options) and `care` without Newton refinement; the real Schur form of the scaled
//! Hamiltonian `[[A, −σG], [−Q/σ, −Aᵀ]]` (`σ = √(‖Q‖_F/‖G‖_F)`, as `care` scales it; the
//! symplectic balancing is left out, so this is close to, not exactly, the matrix `care`
//! factors) by the default kernel, the double-shift kernel and the multishift kernel; its
//! reordering; and the eigenvalues of the `n×n` `A` (the cost of an `n×n` eigenvalue
//! computation such as the closed-loop poles').
//!
//! A problem name `random n=N` makes a problem of the same shape with testkit's generator
//! (for orders the file does not have). `CARE_STAGES_LOOP=double|multi|auto|eig|care`
//! repeats only one computation (`CARE_STAGES_REPS` times, default 200) and prints its
//! median (and, for the Schur kernels, the minimum): the Schur form of the Hamiltonian by that kernel, its eigenvalues
//! only, or the whole `care` call — for `perf record` and `valgrind --tool=callgrind`
//! (deterministic instruction counts when the machine is too loaded for wall-clock
//! comparisons).

// A timing tool: its output is the report, printed to stderr.
#![allow(clippy::print_stderr)]

use faer::Mat;
use faer::linalg::solvers::Solve;
use linalg::schur::{QrKernel, real_schur_with, reorder_real_schur, stable_continuous};
use riccati::{CareOptions, CareProblem, care};
use serde_json::Value;
use std::time::Instant;

/// Median wall-clock time (ms) of `reps` calls of `f`, after one warm-up call.
fn median<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    std::hint::black_box(f());
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            std::hint::black_box(f());
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

/// Minimum wall-clock time (ms) of `reps` calls of `f` (robust to other load).
fn minimum<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    (0..reps)
        .map(|_| {
            let s = Instant::now();
            std::hint::black_box(f());
            s.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

/// A row-major nested JSON list as a matrix (empty on malformed input).
fn matrix(v: &Value) -> Mat<f64> {
    let rows = v.as_array().cloned().unwrap_or_default();
    let ncols = rows.first().and_then(Value::as_array).map_or(0, Vec::len);
    Mat::from_fn(rows.len(), ncols, |i, j| rows[i][j].as_f64().unwrap_or(f64::NAN))
}

/// A problem of `bench/peers.py`'s `_care` shape: `A = randn/√n`, `B` with `n/10` columns,
/// `Q = CᵀC + 10⁻²I`, `R = I`.
fn random_problem(n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let m = (n / 10).max(1);
    let mut g = testkit::strategies::rng(n as u64);
    let a = testkit::strategies::random_mat(&mut g, n, n) * (1.0 / n as f64).sqrt();
    let b = testkit::strategies::random_mat(&mut g, n, m);
    let c = testkit::strategies::random_mat(&mut g, m, n);
    let q = c.transpose() * &c + Mat::<f64>::identity(n, n) * 1e-2;
    (a, b, q, Mat::identity(m, m))
}

fn frob(m: &Mat<f64>) -> f64 {
    m.norm_l2()
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().map_or("bench/out/problems.json", String::as_str);
    let names: Vec<String> = if args.len() > 1 {
        args[1..].to_vec()
    } else {
        ["care n=50", "care n=100", "care n=200", "care n=400"].map(String::from).to_vec()
    };
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("care_stages: {path}: {e}");
            return;
        }
    };
    let all: Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            eprintln!("care_stages: {path}: {e}");
            return;
        }
    };
    for name in &names {
        let p = &all[name.as_str()];
        let (a, b, q, r) = match name.strip_prefix("random n=").and_then(|k| k.parse().ok()) {
            // `random n=N`: a problem of the same shape from testkit's generator.
            Some(n) => random_problem(n),
            None => (matrix(&p["A"]), matrix(&p["B"]), matrix(&p["Q"]), matrix(&p["R"])),
        };
        let n = a.nrows();
        if n == 0 {
            eprintln!("care_stages: no problem {name:?}");
            continue;
        }
        let reps = if n >= 400 {
            3
        } else if n >= 200 {
            7
        } else {
            15
        };
        let prob =
            CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
        let g = &b * r.partial_piv_lu().solve(b.transpose());
        let sigma = (frob(&q) / frob(&g)).sqrt();
        let h = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
            (true, true) => a[(i, j)],
            (true, false) => -sigma * g[(i, j - n)],
            (false, true) => -q[(i - n, j)] / sigma,
            (false, false) => -a[(j - n, i - n)],
        });
        // One computation repeated (`CARE_STAGES_LOOP`, see the module documentation).
        if let Ok(k) = std::env::var("CARE_STAGES_LOOP") {
            let reps = std::env::var("CARE_STAGES_REPS").ok().and_then(|r| r.parse().ok());
            if k == "eig" {
                let t = median(reps.unwrap_or(200), || {
                    linalg::schur::real_schur_eigenvalues(h.as_ref())
                });
                eprintln!("{name}: eigenvalues of H {t:.2} ms");
                continue;
            }
            if k == "care" {
                let t = median(reps.unwrap_or(200), || care(&prob, &CareOptions::default()));
                eprintln!("{name}: care {t:.2} ms");
                continue;
            }
            let kernel = match k.as_str() {
                "double" => QrKernel::DoubleShift,
                "auto" => QrKernel::Auto,
                _ => QrKernel::Multishift,
            };
            let t = median(reps.unwrap_or(200), || real_schur_with(h.as_ref(), kernel));
            let tmin = minimum(reps.unwrap_or(200), || real_schur_with(h.as_ref(), kernel));
            eprintln!("{name}: {k} median {t:.2} ms, min {tmin:.2} ms");
            continue;
        }
        let t_care = median(reps, || care(&prob, &CareOptions::default()));
        let t_care0 = median(reps, || {
            care(&prob, &CareOptions { refine_steps: 0, ..CareOptions::default() })
        });
        let sol = care(&prob, &CareOptions::default());
        let t_auto = median(reps, || real_schur_with(h.as_ref(), QrKernel::Auto));
        let t_ds = median(reps, || real_schur_with(h.as_ref(), QrKernel::DoubleShift));
        let t_ms = median(reps, || real_schur_with(h.as_ref(), QrKernel::Multishift));
        let Ok(s) = real_schur_with(h.as_ref(), QrKernel::Auto) else {
            eprintln!("care_stages: {name}: Schur form failed");
            continue;
        };
        let berr = s.backward_error(h.as_ref()).unwrap_or(f64::NAN);
        let t_reorder = median(reps, || {
            let mut s2 = s.clone();
            reorder_real_schur(&mut s2, stable_continuous)
        });
        let t_eigs = median(reps, || linalg::schur::real_schur_eigenvalues(a.as_ref()));
        let (relres, steps) =
            sol.as_ref().map_or((f64::NAN, 0), |s| (s.residual, s.refinement_steps));
        eprintln!(
            "{name:11} care {t_care:8.2} ms (no Newton {t_care0:8.2}; relres {relres:.1e}, {steps} steps) | \
             schur(2n) auto {t_auto:8.2} double-shift {t_ds:8.2} multishift {t_ms:8.2} (berr {berr:.1e}) \
             reorder {t_reorder:7.2} | eig(n) {t_eigs:6.2}"
        );
    }
}
