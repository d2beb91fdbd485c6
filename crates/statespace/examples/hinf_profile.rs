//! Stage profile of `statespace::norm::hinfnorm` (Bruinsma–Steinbuch) on the peer benchmark's
//! problems (`bench/peers.py`, `hinfnorm n=N`: `A = randn(n,n)/√n` shifted to spectral
//! abscissa −0.5, `B` `n×2`, `C` `2×n` standard normal, `D = 0`), read from
//! `bench/out/problems.json` when it exists, else drawn with the same shape from `testkit`'s
//! seeded generator (uniform entries rescaled to unit variance).
//!
//! Run single-threaded in release mode:
//! `RAYON_NUM_THREADS=1 cargo run --release -p statespace --example hinf_profile`.
//! Output (stderr): per size the best of several runs (milliseconds) of the whole `hinfnorm`
//! call with its number of Hamiltonian eigenvalue problems (and how many of them fell back to
//! the unstructured QR), the poles (by `statespace::analysis::poles`, and from the Hessenberg
//! form as `hinfnorm` computes them), the Hessenberg realization, one frequency-response point
//! `σ̄(G(jω))`, and one eigenvalue problem of
//! `H(γ)` at `γ = (1 + 2·10⁻¹⁰)‖G‖∞` by the unstructured QR of order `2n`
//! (`linalg::schur::real_schur_eigenvalues`) and by Van Loan's square-reduced method
//! (`linalg::schur::hamiltonian_eigenvalues`, what `hinfnorm` uses unless its verdict is
//! doubtful); the remainder of the `hinfnorm` time is the lower-bound phase (σ̄ evaluations)
//! and set-up.

// A timing tool: its output is the report, printed to stderr.
#![allow(clippy::print_stderr)]

use faer::{Mat, c64};
use statespace::Ss;
use statespace::analysis::poles;
use statespace::freq::HessenbergRealization;
use statespace::norm::hinfnorm;
use std::time::Instant;
use testkit::strategies::{random_mat, rng};

/// Best wall-clock time (ms) of `reps` calls of `f`.
fn best<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t = f64::INFINITY;
    for _ in 0..reps {
        let s = Instant::now();
        std::hint::black_box(f());
        t = t.min(s.elapsed().as_secs_f64() * 1e3);
    }
    t
}

/// The bench problem `hinfnorm n=N` from `bench/out/problems.json`, if that file exists.
fn bench_problem(n: usize) -> Option<Ss> {
    let path = testkit::refdata::data_path("../../bench/out/problems.json");
    if !path.exists() {
        return None;
    }
    let all = testkit::refdata::load("../../bench/out/problems.json");
    let p = &all[format!("hinfnorm n={n}").as_str()];
    if p.is_null() {
        return None;
    }
    let m = testkit::refdata::mat;
    Ss::new(m(&p["A"]), m(&p["B"]), m(&p["C"]), m(&p["D"])).ok()
}

/// A problem of the bench's shape from the seeded generator.
fn synthetic(n: usize) -> Ss {
    let mut g = rng(n as u64);
    let unit = 3f64.sqrt();
    let mut a = random_mat(&mut g, n, n) * (unit / (n as f64).sqrt());
    let abscissa = linalg::schur::real_schur_eigenvalues(a.as_ref())
        .expect("eigenvalues")
        .iter()
        .fold(f64::NEG_INFINITY, |x, l| x.max(l.re));
    for i in 0..n {
        a[(i, i)] -= abscissa + 0.5;
    }
    let b = random_mat(&mut g, n, 2) * unit;
    let c = random_mat(&mut g, 2, n) * unit;
    Ss::new(a, b, c, Mat::zeros(2, 2)).expect("consistent sizes")
}

/// `H(γ)` of a model with `D = 0`, in `hinfnorm`'s balanced form
/// `[[A, BBᵀ/γ], [−CᵀC/γ, −Aᵀ]]`.
fn hamiltonian(sys: &Ss, gamma: f64) -> Mat<f64> {
    let n = sys.nstates();
    let (a, b, c) = (sys.a(), sys.b(), sys.c());
    let g = b * b.transpose() * (1.0 / gamma);
    let q = c.transpose() * c * (1.0 / gamma);
    Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => a[(i, j)],
        (true, false) => g[(i, j - n)],
        (false, true) => -q[(i - n, j)],
        (false, false) => -a[(j - n, i - n)],
    })
}

fn main() {
    faer::set_global_parallelism(faer::Par::Seq);
    for n in [50usize, 100, 200] {
        let reps = if n >= 200 { 5 } else { 15 };
        let (sys, source) = match bench_problem(n) {
            Some(s) => (s, "bench/out/problems.json"),
            None => (synthetic(n), "synthetic"),
        };
        let r = hinfnorm(&sys, 0.0).expect("stable model");
        let t_total = best(reps, || hinfnorm(&sys, 0.0));
        let t_poles = best(reps, || poles(&sys));
        let t_hess = best(reps, || HessenbergRealization::new(&sys));
        let hr = HessenbergRealization::new(&sys).expect("Hessenberg realization");
        let w = if r.peak_frequency.is_finite() { r.peak_frequency } else { 1.0 };
        let t_eval = best(reps * 20, || {
            let g = hr.evaluate(c64::new(0.0, w)).expect("not a pole");
            g.singular_values().map(|s| s[0])
        });
        let gamma = (1.0 + 2e-10) * r.norm;
        let h = hamiltonian(&sys, gamma);
        let t_qr = best(reps, || linalg::schur::real_schur_eigenvalues(h.as_ref()));
        let t_sr = best(reps, || linalg::schur::hamiltonian_eigenvalues(h.as_ref()));
        let t_hpoles = best(reps, || linalg::schur::hessenberg_eigenvalues(hr.h.as_ref()));
        let eig_time = r.iterations as f64 * t_sr + r.unstructured_solves as f64 * t_qr;
        let rest = t_total - eig_time - t_hpoles - t_hess;
        eprintln!(
            "n = {n:3} ({source}): hinfnorm {t_total:7.2} ms, {} eigenvalue problems ({} by the unstructured QR), ‖G‖∞ = {:.12}, peak ω = {:.6}",
            r.iterations, r.unstructured_solves, r.norm, r.peak_frequency
        );
        eprintln!(
            "    poles: statespace::analysis::poles {t_poles:6.2} ms, from the Hessenberg form {t_hpoles:6.2} ms | Hessenberg realization {t_hess:6.2} ms | one σ̄(G(jω)) {:6.1} µs",
            t_eval * 1e3
        );
        eprintln!(
            "    H(γ) eigenvalues: unstructured QR (order {}) {t_qr:6.2} ms, square-reduced {t_sr:6.2} ms (ratio {:.2})",
            2 * n,
            t_sr / t_qr
        );
        eprintln!(
            "    hinfnorm − eigenvalue problems − poles − Hessenberg = {rest:6.2} ms (lower-bound phase and set-up, ≈ {:.0} σ̄ evaluations' worth)",
            (rest / t_eval).max(0.0)
        );
    }
}
