//! End-to-end check that clarabel's SDP path links against and runs on `lapack-faer`:
//! clarabel's own PSD-cone example and test problem, and LMIs with a known answer.
#![allow(non_snake_case)]

use clarabel::algebra::*;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::PSDTriangleConeT,
    SupportedConeT::ZeroConeT,
};
use faer::{Mat, Side};
// Referencing the crate keeps its BLAS/LAPACK symbols in the test binary.
use lapack_faer as _;

/// clarabel's default tolerances give about 1e-8 relative accuracy; its own tests
/// compare with 1e-6.
const SOLVER_TOL: f64 = 1e-6;

fn quiet() -> DefaultSettings<f64> {
    DefaultSettings { verbose: false, ..DefaultSettings::default() }
}

/// clarabel's svec of a symmetric `n × n` matrix: the upper triangle column by
/// column, off-diagonal entries scaled by √2.
fn svec(m: &Mat<f64>) -> Vec<f64> {
    let n = m.nrows();
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for j in 0..n {
        for i in 0..=j {
            v.push(if i == j { m[(i, j)] } else { std::f64::consts::SQRT_2 * m[(i, j)] });
        }
    }
    v
}

fn lambda_max(m: &Mat<f64>) -> f64 {
    let w = m.self_adjoint_eigenvalues(Side::Lower).unwrap_or_default();
    w.last().copied().unwrap_or(f64::NAN)
}

/// Solves `min t` s.t. `t·I − M ⪰ 0`; the optimum is λ_max(M).
fn lmi_lambda_max(m: &Mat<f64>) -> (SolverStatus, f64) {
    let n = m.nrows();
    let nvec = n * (n + 1) / 2;
    // s = b − A t = svec(t I − M): b = −svec(M), A = −svec(I) as a column.
    let b: Vec<f64> = svec(m).iter().map(|x| -x).collect();
    let id = svec(&Mat::<f64>::identity(n, n));
    let (rows, vals): (Vec<usize>, Vec<f64>) =
        id.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(i, v)| (i, -v)).unzip();
    let A = CscMatrix::new(nvec, 1, vec![0, rows.len()], rows, vals);
    let P = CscMatrix::zeros((1, 1));
    let cones = [PSDTriangleConeT(n)];
    let Ok(mut solver) = DefaultSolver::new(&P, &[1.0], &A, &b, &cones, quiet()) else {
        panic!("clarabel rejected a well-formed LMI");
    };
    solver.solve();
    (solver.solution.status, solver.solution.x[0])
}

#[test]
fn clarabel_example_sdp() {
    // examples/rust/example_sdp.rs of clarabel 0.11: min tr(X) s.t. ⟨M, X⟩ = 1, X ⪰ 0
    // with M = [[1,2,4],[2,3,5],[4,5,6]]; by duality the optimum is 1/λ_max(M).
    let P = CscMatrix::zeros((6, 6));
    let c = [1., 0., 1., 0., 0., 1.];
    let s2 = std::f64::consts::SQRT_2;
    let A = CscMatrix::from(&[
        [-1., 0., 0., 0., 0., 0.],
        [0., -s2, 0., 0., 0., 0.],
        [0., 0., -1., 0., 0., 0.],
        [0., 0., 0., -s2, 0., 0.],
        [0., 0., 0., 0., -s2, 0.],
        [0., 0., 0., 0., 0., -1.],
        [1., 4., 3., 8., 10., 6.],
    ]);
    let b = [0., 0., 0., 0., 0., 0., 1.];
    let cones = [PSDTriangleConeT(3), ZeroConeT(1)];
    let Ok(mut solver) = DefaultSolver::new(&P, &c, &A, &b, &cones, quiet()) else {
        panic!("clarabel rejected its own example");
    };
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    let m = faer::mat![[1.0, 2.0, 4.0], [2.0, 3.0, 5.0], [4.0, 5.0, 6.0]];
    let want = 1.0 / lambda_max(&m);
    assert!(
        (solver.solution.obj_val - want).abs() <= SOLVER_TOL,
        "{} vs {want}",
        solver.solution.obj_val
    );
}

/// clarabel's tests/basic_sdp.rs problem: min ½‖x‖² + 0 s.t. x − b ∈ PSD (3×3), with
/// its reference solution.
fn basic_sdp(extra_neg: bool, extra_empty: bool) -> DefaultSolver<f64> {
    let P = CscMatrix::identity(6);
    let mut A = CscMatrix::identity(6);
    let c = [0.0; 6];
    let mut b = vec![-3., 1., 4., 1., 2., 5.];
    let mut cones = vec![PSDTriangleConeT(3)];
    if extra_neg {
        let mut A2 = A.clone();
        A2.negate();
        let Ok(stacked) = CscMatrix::vcat(&A, &A2) else { panic!("vcat of equal widths") };
        A = stacked;
        b.extend([0.0; 6]);
        cones.push(PSDTriangleConeT(3));
    }
    if extra_empty {
        cones.push(PSDTriangleConeT(0));
    }
    let Ok(mut solver) = DefaultSolver::new(&P, &c, &A, &b, &cones, quiet()) else {
        panic!("clarabel rejected its own test problem");
    };
    solver.solve();
    solver
}

#[test]
fn clarabel_basic_sdp_reference_solution() {
    let refsol = [
        -3.0729833267361095,
        0.3696004167288786,
        -0.022226685581313674,
        0.31441213129613066,
        -0.026739700851545107,
        -0.016084530571308823,
    ];
    let refobj = 4.840076866013861;
    for empty in [false, true] {
        let solver = basic_sdp(false, empty);
        assert_eq!(solver.solution.status, SolverStatus::Solved);
        let dist =
            solver.solution.x.iter().zip(&refsol).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt();
        assert!(dist <= SOLVER_TOL, "distance to reference {dist}");
        assert!((solver.info.cost_primal - refobj).abs() <= SOLVER_TOL);
    }
}

#[test]
fn clarabel_basic_sdp_primal_infeasible() {
    assert_eq!(basic_sdp(true, false).solution.status, SolverStatus::PrimalInfeasible);
}

#[test]
fn lmi_gives_lambda_max_of_a_4x4_matrix() {
    let m = faer::mat![
        [2.0, -1.0, 0.0, 0.5],
        [-1.0, 3.0, 1.0, 0.0],
        [0.0, 1.0, 1.0, -2.0],
        [0.5, 0.0, -2.0, 4.0],
    ];
    let (status, t) = lmi_lambda_max(&m);
    assert_eq!(status, SolverStatus::Solved);
    let want = lambda_max(&m);
    assert!((t - want).abs() <= SOLVER_TOL * (1.0 + want.abs()), "{t} vs {want}");
}

#[test]
fn lmi_gives_lambda_max_of_larger_random_matrices() {
    for (seed, n) in [(1u64, 6usize), (2, 12)] {
        let mut g = testkit::strategies::rng(seed);
        let r = testkit::strategies::random_mat(&mut g, n, n);
        let m = &r + r.transpose();
        let (status, t) = lmi_lambda_max(&m);
        assert_eq!(status, SolverStatus::Solved);
        let want = lambda_max(&m);
        assert!((t - want).abs() <= SOLVER_TOL * (1.0 + want.abs()), "n = {n}: {t} vs {want}");
    }
}
