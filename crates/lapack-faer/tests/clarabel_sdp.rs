//! placeholder
#![allow(non_snake_case)]
use clarabel::{algebra::*, solver::*};
use lapack_faer as _;
#[test]
fn builds() {
    let P = CscMatrix::identity(6);
    let A = CscMatrix::identity(6);
    let c = vec![0.0; 6];
    let b = vec![-3., 1., 4., 1., 2., 5.];
    let cones = vec![PSDTriangleConeT(3)];
    let settings = DefaultSettings::default();
    let mut solver = DefaultSolver::new(&P, &c, &A, &b, &cones, settings).unwrap();
    solver.solve();
}
