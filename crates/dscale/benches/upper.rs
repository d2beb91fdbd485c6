//! Upper bounds on a 12×12 matrix with four 3×3 full blocks (the `docs/performance.md` case):
//! the fast bound and the LMI bound.

use criterion::{Criterion, criterion_group, criterion_main};
use dscale::{Block, BlockStructure, FastOptions, LmiOptions, upper_bound_fast, upper_bound_lmi};
use faer::{Mat, c64};
use testkit::strategies::{random_mat, rng};

fn case() -> (Mat<c64>, BlockStructure) {
    let mut g = rng(12);
    let re = random_mat(&mut g, 12, 12);
    let im = random_mat(&mut g, 12, 12);
    let m = Mat::from_fn(12, 12, |i, j| c64::new(re[(i, j)], im[(i, j)]));
    let s = BlockStructure::new(vec![Block::Full { rows: 3, cols: 3 }; 4]).expect("structure");
    (m, s)
}

fn bench(c: &mut Criterion) {
    let (m, s) = case();
    c.bench_function("fast_12x12_4full3", |b| {
        b.iter(|| upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).expect("fast"))
    });
    c.bench_function("lmi_12x12_4full3", |b| {
        b.iter(|| upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).expect("lmi"))
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
