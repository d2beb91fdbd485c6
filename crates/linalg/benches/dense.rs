//! Criterion benches of the dense kernels that the solvers above `linalg` spend their time in,
//! at n = 50, 100, 200, single-threaded (faer `Par::Seq`):
//!
//! * `real_schur` — Hessenberg reduction plus Francis double-shift QR (`schur::francis`);
//! * `reorder` — moving the stable eigenvalues of a computed real Schur form to the top
//!   (`reorder_real_schur`, Bai & Demmel 1993 swaps), the step every Riccati solver takes;
//! * `expm` — Padé scaling and squaring (Higham 2005) of a matrix of 1-norm ≈ 10 (a few
//!   squarings).
//!
//! The matrices are `√(3/n)·U(-1, 1)` (spectral radius ≈ 1, half the eigenvalues in each
//! half-plane), seeded. These benches track dkit's own speed between changes; comparisons
//! with other libraries are `bench/compare.py`'s job.
//!
//! Run with `cargo bench -p linalg --bench dense`.

use criterion::{BatchSize, BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use linalg::expm::expm;
use linalg::schur::{real_schur, reorder_real_schur, stable_continuous};
use std::hint::black_box;
use testkit::strategies::{random_mat, rng};

const SIZES: [usize; 3] = [50, 100, 200];

fn matrix(n: usize) -> Mat<f64> {
    let scale = (3.0 / n as f64).sqrt();
    random_mat(&mut rng(n as u64), n, n) * faer::Scale(scale)
}

/// Operator 1-norm (largest column sum of absolute values).
fn one_norm(a: &Mat<f64>) -> f64 {
    (0..a.ncols()).map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
}

fn schur(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("linalg");
    group.sample_size(10);
    for n in SIZES {
        let a = matrix(n);
        group.bench_with_input(BenchmarkId::new("real_schur", n), &a, |bch, a| {
            bch.iter(|| real_schur(black_box(a.as_ref())).expect("finite square matrix"))
        });
        let s = real_schur(a.as_ref()).expect("finite square matrix");
        group.bench_with_input(BenchmarkId::new("reorder", n), &s, |bch, s| {
            bch.iter_batched(
                || s.clone(),
                |mut s| reorder_real_schur(&mut s, stable_continuous).expect("well separated"),
                BatchSize::LargeInput,
            )
        });
        let big = &a * faer::Scale(10.0 / one_norm(&a));
        group.bench_with_input(BenchmarkId::new("expm", n), &big, |bch, a| {
            bch.iter(|| expm(black_box(a.as_ref())).expect("finite square matrix"))
        });
    }
    group.finish();
}

criterion_group!(benches, schur);
criterion_main!(benches);
