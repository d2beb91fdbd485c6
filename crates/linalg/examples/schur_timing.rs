//! Timing of [`linalg::schur::real_schur`] on random and Hamiltonian matrices, split into the
//! Hessenberg reduction (faer, with `Q` accumulated) and the Francis QR iteration.
//!
//! Run single-threaded in release mode:
//! `RAYON_NUM_THREADS=1 cargo run --release -p linalg --example schur_timing`.
//! Output (stderr): one line per matrix with the best of several runs in milliseconds and the
//! backward error of the factorisation.

// A timing tool: its output is the report, printed to stderr.
#![allow(clippy::print_stderr)]

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::hessenberg;
use faer::linalg::householder;
use faer::{Mat, MatRef, Par};
use std::time::Instant;
use testkit::strategies::{random_mat, rng};

/// Hessenberg reduction with `Q` accumulated, as `linalg::schur` does it (for the time split).
fn hessenberg_time(a: MatRef<'_, f64>) -> f64 {
    let n = a.nrows();
    let start = Instant::now();
    let mut h = a.to_owned();
    let mut q = Mat::<f64>::identity(n, n);
    let bs = faer::linalg::qr::no_pivoting::factor::recommended_block_size::<f64>(n - 1, n - 1);
    let mut factors = Mat::<f64>::zeros(bs, n - 1);
    let req = hessenberg::hessenberg_in_place_scratch::<f64>(n, bs, Par::Seq, Default::default())
        .or(householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
            n - 1,
            bs,
            n - 1,
        ));
    let mut mem = MemBuffer::new(req);
    let stack = MemStack::new(&mut mem);
    hessenberg::hessenberg_in_place(
        h.as_mut(),
        factors.as_mut(),
        Par::Seq,
        stack,
        Default::default(),
    );
    householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        h.as_ref().submatrix(1, 0, n - 1, n - 1),
        factors.as_ref(),
        faer::Conj::No,
        q.as_mut().submatrix_mut(1, 1, n - 1, n - 1),
        Par::Seq,
        stack,
    );
    std::hint::black_box((&h, &q));
    start.elapsed().as_secs_f64() * 1e3
}

/// Hamiltonian `[[A, −B Bᵀ], [−Cᵀ C, −Aᵀ]]` of order `2·half`.
fn hamiltonian(seed: u64, half: usize) -> Mat<f64> {
    let mut r = rng(seed);
    let a = random_mat(&mut r, half, half);
    let b = random_mat(&mut r, half, half / 4 + 1);
    let c = random_mat(&mut r, half / 4 + 1, half);
    let g = &b * b.transpose();
    let q = c.transpose() * &c;
    Mat::from_fn(2 * half, 2 * half, |i, j| match (i < half, j < half) {
        (true, true) => a[(i, j)],
        (true, false) => -g[(i, j - half)],
        (false, true) => -q[(i - half, j)],
        (false, false) => -a[(j - half, i - half)],
    })
}

fn main() {
    let reps = 3;
    for n in [100usize, 200, 400] {
        let cases = [
            ("random", random_mat(&mut rng(n as u64), n, n)),
            ("hamiltonian", hamiltonian(n as u64, n / 2)),
        ];
        for (kind, a) in cases {
            let mut best_total = f64::INFINITY;
            let mut best_hess = f64::INFINITY;
            let mut berr = 0.0;
            for _ in 0..reps {
                best_hess = best_hess.min(hessenberg_time(a.as_ref()));
                let start = Instant::now();
                let s = linalg::schur::real_schur(a.as_ref());
                best_total = best_total.min(start.elapsed().as_secs_f64() * 1e3);
                berr = s.map_or(f64::NAN, |s| s.backward_error(a.as_ref()).unwrap_or(f64::NAN));
            }
            eprintln!(
                "n={n:4} {kind:12} total {best_total:8.2} ms  hessenberg {best_hess:7.2} ms  QR {:8.2} ms  berr {berr:.1e}",
                best_total - best_hess
            );
        }
    }
}
