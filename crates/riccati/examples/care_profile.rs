//! Stage profile of `riccati::care` (Schur method) on problems of the peer benchmark's shape
//! (`bench/peers.py`: `A` with entries of variance `1/n`, `m = n/10` inputs,
//! `Q = CᵀC + 10⁻²I`, `R = I`).
//!
//! Run single-threaded in release mode:
//! `RAYON_NUM_THREADS=1 cargo run --release -p riccati --example care_profile`.
//! Output (stderr): per size the best of several runs of each stage in milliseconds — forming
//! the Hamiltonian, the real Schur form (Hessenberg reduction + QR iteration), the reordering,
//! the solve for `X`, one residual evaluation — next to the whole `care` call, `care` without
//! refinement, their difference (the Newton refinement: residual evaluations, the line
//! search and the Lyapunov solve on the Hamiltonian's `T₁₁`), its number of Newton steps and
//! the relative residual after 0–3 Newton steps. For comparison it also times what `care`
//! no longer does on these problems: a full `lyap` of the closed loop (an `n×n` Schur form,
//! the recursive Lyapunov kernel and the `sep` estimate), the `n×n` Schur form alone (the
//! exact Newton step's, replaced by the step on `T₁₁`) and the closed-loop poles (taken from
//! `T₁₁`, see `riccati::tol::CLOSED_LOOP_REUSE_FACTOR`).

// A timing tool: its output is the report, printed to stderr.
#![allow(clippy::print_stderr)]

use faer::Mat;
use faer::linalg::solvers::Solve;
use riccati::{CareOptions, CareProblem, care};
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

fn main() {
    for n in [50usize, 100, 200, 400] {
        let reps = if n >= 400 { 2 } else { 5 };
        let m = (n / 10).max(1);
        let mut g = rng(n as u64);
        let a = random_mat(&mut g, n, n) * (1.0 / n as f64).sqrt();
        let b = random_mat(&mut g, n, m) * 3f64.sqrt();
        let c = random_mat(&mut g, m, n) * 3f64.sqrt();
        let q = c.transpose() * &c + Mat::<f64>::identity(n, n) * 1e-2;
        let r = Mat::<f64>::identity(m, m);
        let p = CareProblem { a: a.as_ref(), b: b.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
        let gm = &b * b.transpose();
        let form = || {
            Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
                (true, true) => a[(i, j)],
                (true, false) => -gm[(i, j - n)],
                (false, true) => -q[(i - n, j)],
                (false, false) => -a[(j - n, i - n)],
            })
        };
        let t_form = best(reps, form);
        let h = form();
        let t_schur = best(reps, || linalg::schur::real_schur(h.as_ref()));
        let schur = linalg::schur::real_schur(h.as_ref()).expect("Schur form");
        let t_reorder = best(reps, || {
            let mut s = schur.clone();
            linalg::schur::reorder_real_schur(&mut s, linalg::schur::stable_continuous)
        });
        let mut s = schur.clone();
        linalg::schur::reorder_real_schur(&mut s, linalg::schur::stable_continuous)
            .expect("reorder");
        let u11 = s.z.submatrix(0, 0, n, n);
        let u21 = s.z.submatrix(n, 0, n, n);
        let t_solve = best(reps, || {
            let rc = linalg::cond::rcond1(u11);
            let lu = u11.transpose().partial_piv_lu();
            (rc, lu.solve(u21.transpose()))
        });
        let x = u11.transpose().partial_piv_lu().solve(u21.transpose()).transpose().to_owned();
        let t_resid = best(reps, || {
            let xb = &x * &b;
            let atx = a.transpose() * &x;
            let res = &atx + atx.transpose() - &xb * xb.transpose() + &q;
            (res, &a - &b * xb.transpose())
        });
        let acl = &a - &b * (&x * &b).transpose();
        let t_newton = best(reps, || riccati::lyap(acl.transpose(), q.as_ref()));
        let t_poles = best(reps, || acl.eigenvalues());
        let t_schur_n = best(reps, || linalg::schur::real_schur(acl.transpose()));
        let t_care0 =
            best(reps, || care(&p, &CareOptions { refine_steps: 0, ..CareOptions::default() }));
        let t_care = best(reps, || care(&p, &CareOptions::default()));
        let sol = care(&p, &CareOptions::default()).expect("care");
        let relres: Vec<String> = (0..=3)
            .map(|k| {
                care(&p, &CareOptions { refine_steps: k, ..CareOptions::default() })
                    .map_or_else(|e| e.to_string(), |s| format!("{:.2e}", s.residual))
            })
            .collect();
        eprintln!("        relres after 0..=3 Newton steps: {}", relres.join(", "));
        let t_refine = t_care - t_care0;
        eprintln!(
            "n={n:4}  care {t_care:8.2} ms (no Newton {t_care0:8.2}, refinement {t_refine:7.2}; Newton steps {}, relres {:.1e})\n        form H {t_form:6.2}  schur(2n) {t_schur:8.2}  reorder {t_reorder:7.2}  solve X {t_solve:6.2}  residual {t_resid:6.2}  | not in care: lyap(n) {t_newton:7.2} (its Schur(n) {t_schur_n:7.2})  poles(n) {t_poles:6.2}",
            sol.refinement_steps, sol.residual
        );
    }
}
