//! Criterion benches of model reduction at n = 50, 100 (2 inputs, 2 outputs), single-threaded
//! (faer `Par::Seq`):
//!
//! * `hsvd` — Hankel singular values from the Cholesky factors of the Gramians;
//! * `balred` — square-root balanced truncation to order 10 (`balanced_truncation`, Moore
//!   1981 / Laub et al. 1987);
//! * `hankelmr` — Glover's optimal Hankel-norm approximation to order 10
//!   (`hankel_norm_approximation`, Glover 1984).
//!
//! The systems are stable with a spread spectrum: `A = √(3/n)·U(-1, 1)` shifted so that its
//! spectral abscissa is −0.5 (as `bench/peers.py`'s balred problems), `B`, `C` uniform, seeded.
//! These benches track dkit's own speed between changes; the comparison with slycot's `ab09ad`
//! is `bench/compare.py`'s job.
//!
//! Run with `cargo bench -p reduce --bench reduction`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use reduce::{BalredOptions, HankelOptions, balanced_truncation, hankel_norm_approximation, hsvd};
use statespace::Ss;
use std::hint::black_box;
use testkit::strategies::{random_mat, rng};

const SIZES: [usize; 2] = [50, 100];
const ORDER: usize = 10;

fn system(n: usize) -> Ss {
    let mut r = rng(1000 + n as u64);
    let mut a = random_mat(&mut r, n, n) * faer::Scale((3.0 / n as f64).sqrt());
    let abscissa = a
        .eigenvalues()
        .expect("eigenvalues of a finite matrix")
        .iter()
        .map(|l| l.re)
        .fold(f64::NEG_INFINITY, f64::max);
    for i in 0..n {
        a[(i, i)] -= abscissa + 0.5;
    }
    Ss::new(a, random_mat(&mut r, n, 2), random_mat(&mut r, 2, n), Mat::zeros(2, 2))
        .expect("consistent sizes")
}

fn reduction(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("reduce");
    group.sample_size(10);
    for n in SIZES {
        let g = system(n);
        group.bench_with_input(BenchmarkId::new("hsvd", n), &g, |bch, g| {
            bch.iter(|| hsvd(black_box(g), 0.0).expect("stable system"))
        });
        let opts = BalredOptions::order(ORDER);
        group.bench_with_input(BenchmarkId::new("balred", n), &g, |bch, g| {
            bch.iter(|| balanced_truncation(black_box(g), &opts).expect("stable system"))
        });
        let opts = HankelOptions::order(ORDER);
        group.bench_with_input(BenchmarkId::new("hankelmr", n), &g, |bch, g| {
            bch.iter(|| hankel_norm_approximation(black_box(g), &opts).expect("stable system"))
        });
    }
    group.finish();
}

criterion_group!(benches, reduction);
criterion_main!(benches);
