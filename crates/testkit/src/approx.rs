//! Approximate comparison of matrices with both absolute and relative tolerance.

use faer::{Mat, MatRef};

/// Frobenius norm of a real matrix.
pub fn frob(a: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            s += a[(i, j)] * a[(i, j)];
        }
    }
    s.sqrt()
}

/// Largest absolute entry-wise difference and where it occurs.
pub fn max_abs_diff(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> (f64, usize, usize) {
    assert_eq!(a.nrows(), b.nrows(), "row counts differ");
    assert_eq!(a.ncols(), b.ncols(), "column counts differ");
    let mut worst = (0.0, 0, 0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            let d = (a[(i, j)] - b[(i, j)]).abs();
            if d > worst.0 || d.is_nan() {
                worst = (d, i, j);
            }
        }
    }
    worst
}

/// Asserts `‖a − b‖_max ≤ abs + rel·‖b‖_F`, naming the worst entry on failure.
#[track_caller]
pub fn assert_mat_close(a: MatRef<'_, f64>, b: MatRef<'_, f64>, abs: f64, rel: f64) {
    let (d, i, j) = max_abs_diff(a, b);
    let tol = abs + rel * frob(b);
    assert!(
        d <= tol,
        "matrices differ: worst entry ({i},{j}): {} vs {} (|diff| = {d:e} > tol {tol:e})",
        a[(i, j)],
        b[(i, j)]
    );
}

/// `a·b − c` as a new matrix (residual helper).
pub fn mul_sub(a: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>) -> Mat<f64> {
    a * b - c
}
