//! `hinfsyn` on random generalized plants of order 20, 50 and 100 with
//! `nmeas = ncon = 2` (and two extra exogenous inputs and regulated outputs), the rows of
//! `docs/performance.md`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use statespace::Ss;
use synth::{HinfOptions, HinfProblem, hinfsyn};
use testkit::strategies::{random_mat, random_stable, rng};

/// A plant with stable `A`, 4 exogenous inputs, 4 regulated outputs, 2 measurements and
/// 2 controls; `D12 = [0; I]`, `D21 = [0 I]`, `D11 = D22 = 0`.
fn plant(n: usize) -> Ss {
    let mut r = rng(n as u64);
    let a = random_stable(&mut r, n);
    let b = random_mat(&mut r, n, 6);
    let c = random_mat(&mut r, 6, n);
    let mut d = Mat::<f64>::zeros(6, 6);
    d[(2, 4)] = 1.0;
    d[(3, 5)] = 1.0;
    d[(4, 2)] = 1.0;
    d[(5, 3)] = 1.0;
    Ss::new(a, b, c, d).expect("benchmark plant")
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("hinfsyn");
    group.sample_size(10);
    for n in [20, 50, 100] {
        let p = plant(n);
        group.bench_with_input(BenchmarkId::from_parameter(n), &p, |b, p| {
            b.iter(|| {
                hinfsyn(&HinfProblem { plant: p, nmeas: 2, ncon: 2 }, &HinfOptions::default())
                    .expect("benchmark synthesis")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
