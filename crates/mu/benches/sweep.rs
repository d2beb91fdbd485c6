//! Criterion benches of `mussv` (one 12×12 matrix, four 3×3 full blocks) and of a 1000-point
//! frequency sweep of a 20-state system with that structure, on one core (faer `Par::Seq`
//! and a one-thread rayon pool) and on all cores.
//!
//! Run with `cargo bench -p mu --bench sweep`.

use criterion::{Criterion, criterion_group, criterion_main};
use dscale::{Block, BlockStructure};
use faer::{Mat, c64};
use mu::{MussvOptions, SweepOptions, mussv, mussv_system};
use statespace::Ss;
use statespace::freq::logspace;
use std::hint::black_box;
use testkit::strategies::{random_mat, random_stable, rng};

fn structure() -> BlockStructure {
    BlockStructure::new(vec![Block::Full { rows: 3, cols: 3 }; 4]).expect("valid structure")
}

fn matrix() -> Mat<c64> {
    let mut r = rng(12);
    let re = random_mat(&mut r, 12, 12);
    let im = random_mat(&mut r, 12, 12);
    Mat::from_fn(12, 12, |i, j| c64::new(re[(i, j)], im[(i, j)]))
}

fn system() -> Ss {
    let mut r = rng(20);
    let a = random_stable(&mut r, 20);
    Ss::new(a, random_mat(&mut r, 20, 12), random_mat(&mut r, 12, 20), random_mat(&mut r, 12, 12))
        .expect("consistent sizes")
}

fn benches(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Par::Seq);
    let s = structure();
    let m = matrix();
    let sys = system();
    let omega = logspace(-2.0, 2.0, 1000);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("thread pool");
    let mut group = c.benchmark_group("mu");
    group.sample_size(10);
    group.bench_function("mussv_12x12_four_3x3", |b| {
        b.iter(|| mussv(black_box(m.as_ref()), &s, &MussvOptions::default()).expect("valid"))
    });
    group.bench_function("sweep_1000_n20_one_core", |b| {
        b.iter(|| {
            one.install(|| {
                mussv_system(black_box(&sys), &s, Some(&omega), &SweepOptions::default())
                    .expect("valid")
            })
        })
    });
    group.bench_function("sweep_1000_n20_all_cores", |b| {
        b.iter(|| {
            mussv_system(black_box(&sys), &s, Some(&omega), &SweepOptions::default())
                .expect("valid")
        })
    });
    group.finish();
}

criterion_group!(mu_benches, benches);
criterion_main!(mu_benches);
