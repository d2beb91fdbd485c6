//! Criterion bench of `hinfnorm` (Bruinsma–Steinbuch) on random stable 2×2 systems,
//! n = 50, 100, 200, single-threaded (faer `Par::Seq`), and of `h2norm` for comparison.
//!
//! Run with `cargo bench -p statespace --bench norms`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use statespace::Ss;
use statespace::norm::{h2norm, hinfnorm};
use std::hint::black_box;
use testkit::strategies::{random_mat, random_stable, rng};

fn system(n: usize) -> Ss {
    let mut r = rng(n as u64);
    let a = random_stable(&mut r, n);
    Ss::new(a, random_mat(&mut r, n, 2), random_mat(&mut r, 2, n), Mat::zeros(2, 2))
        .expect("consistent sizes")
}

fn norms(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let mut group = c.benchmark_group("norms");
    group.sample_size(10);
    for n in [50, 100, 200] {
        let g = system(n);
        group.bench_with_input(BenchmarkId::new("hinfnorm", n), &g, |bch, g| {
            bch.iter(|| hinfnorm(black_box(g), 0.0).expect("stable system"))
        });
        group.bench_with_input(BenchmarkId::new("h2norm", n), &g, |bch, g| {
            bch.iter(|| h2norm(black_box(g)).expect("stable system"))
        });
    }
    group.finish();
}

criterion_group!(benches, norms);
criterion_main!(benches);
