//! `care` (Schur method plus Newton refinement) and `care_hamiltonian` on random problems of
//! the peer benchmark's shape (`bench/peers.py`): `A` with entries of variance `1/n`
//! (unstable in general), `m = n/10` inputs, `Q = CᵀC + 10⁻²I`, `R = I`; and the same data
//! as an indefinite H∞ equation with four extra disturbance inputs at `γ = 10³`.
//!
//! `cargo bench -p riccati --bench care` (criterion; tracks dkit's own speed, not a peer
//! comparison — that is `bench/compare.py`).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use riccati::{CareOptions, CareProblem, care, care_hamiltonian};
use testkit::strategies::{random_mat, rng};

struct Data {
    a: Mat<f64>,
    b: Mat<f64>,
    q: Mat<f64>,
    r: Mat<f64>,
    g_hinf: Mat<f64>,
}

fn data(n: usize) -> Data {
    let m = (n / 10).max(1);
    let mut g = rng(n as u64);
    let s = 3f64.sqrt();
    let a = random_mat(&mut g, n, n) * (3.0 / n as f64).sqrt();
    let b = random_mat(&mut g, n, m) * s;
    let c = random_mat(&mut g, m, n) * s;
    let b1 = random_mat(&mut g, n, 4) * s;
    let q = c.transpose() * &c + Mat::<f64>::identity(n, n) * 1e-2;
    let gamma: f64 = 1e3;
    let g_hinf = &b1 * b1.transpose() * (1.0 / (gamma * gamma)) - &b * b.transpose();
    Data { a, b, q, r: Mat::identity(m, m), g_hinf }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("care");
    group.sample_size(10);
    for n in [50, 100, 200] {
        let d = data(n);
        group.bench_with_input(BenchmarkId::new("care", n), &d, |bch, d| {
            let p = CareProblem {
                a: d.a.as_ref(),
                b: d.b.as_ref(),
                q: d.q.as_ref(),
                r: d.r.as_ref(),
                s: None,
            };
            bch.iter(|| care(&p, &CareOptions::default()).expect("benchmark CARE"))
        });
        group.bench_with_input(BenchmarkId::new("care_hamiltonian", n), &d, |bch, d| {
            bch.iter(|| {
                care_hamiltonian(
                    d.a.as_ref(),
                    d.g_hinf.as_ref(),
                    d.q.as_ref(),
                    &CareOptions::default(),
                )
                .expect("benchmark H∞ CARE")
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
