//! Criterion bench of `hinfnorm` (Bruinsma–Steinbuch) on random stable 2×2 systems,
//! n = 50, 100, 200, single-threaded (faer `Par::Seq`), of `h2norm` for comparison, and of one
//! frequency-response point `HessenbergRealization::evaluate` (Laub 1981), the inner kernel
//! of `hinfnorm` and of the μ sweep, and of one Hamiltonian eigenvalue problem of `hinfnorm`
//! by Van Loan's square-reduced method against the unstructured QR of order `2n`.
//!
//! Run with `cargo bench -p statespace --bench norms`.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::Mat;
use faer::c64;
use statespace::Ss;
use statespace::freq::HessenbergRealization;
use statespace::norm::{h2norm, hinfnorm};
use std::hint::black_box;
use testkit::strategies::{random_mat, random_stable, rng};

fn system(n: usize) -> Ss {
    let mut r = rng(n as u64);
    let a = random_stable(&mut r, n);
    Ss::new(a, random_mat(&mut r, n, 2), random_mat(&mut r, 2, n), Mat::zeros(2, 2))
        .expect("consistent sizes")
}

/// `H(γ)` of a model with `D = 0` in `hinfnorm`'s balanced form.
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
        // One Hamiltonian eigenvalue problem of hinfnorm: H(γ) = [[A, BBᵀ/γ], [−CᵀC/γ, −Aᵀ]]
        // by the square-reduced method and by the unstructured QR of order 2n.
        let h = hamiltonian(&g, hinfnorm(&g, 0.0).expect("stable system").norm);
        group.bench_with_input(BenchmarkId::new("hamiltonian_square_reduced", n), &h, |bch, h| {
            bch.iter(|| linalg::schur::hamiltonian_eigenvalues(black_box(h.as_ref())))
        });
        group.bench_with_input(BenchmarkId::new("hamiltonian_unstructured_qr", n), &h, |bch, h| {
            bch.iter(|| linalg::schur::real_schur_eigenvalues(black_box(h.as_ref())))
        });
        let hr = HessenbergRealization::new(&g).expect("Householder reduction");
        group.bench_with_input(BenchmarkId::new("evaluate", n), &hr, |bch, hr| {
            bch.iter(|| hr.evaluate(black_box(c64::new(0.0, 1.3))).expect("not a pole"))
        });
    }
    group.finish();
}

criterion_group!(benches, norms);
criterion_main!(benches);
