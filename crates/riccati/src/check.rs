//! Argument validation shared by the public entry points (sizes, finiteness, symmetry), and
//! the small matrix helpers (norms, symmetrization, reversal) that the solvers share.
//!
//! faer's own size checks are assertions (preconditions that panic); every public function
//! of this crate calls these checks first so that bad input becomes a [`RiccatiError`].

use faer::{Mat, MatRef};

use crate::error::RiccatiError;
use crate::tol::{EPS, SYMMETRY_FACTOR};

/// `m` must be square; returns its order.
pub(crate) fn square(what: &'static str, m: MatRef<'_, f64>) -> Result<usize, RiccatiError> {
    if m.nrows() != m.ncols() {
        return Err(RiccatiError::NotSquare { what, rows: m.nrows(), cols: m.ncols() });
    }
    Ok(m.nrows())
}

/// `m` must be `rows×cols`.
pub(crate) fn shape(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), RiccatiError> {
    if m.nrows() != rows || m.ncols() != cols {
        return Err(RiccatiError::DimensionMismatch {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: cols,
        });
    }
    Ok(())
}

/// `m` must have `rows` rows (any column count); returns the column count.
pub(crate) fn rows(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
) -> Result<usize, RiccatiError> {
    if m.nrows() != rows {
        return Err(RiccatiError::DimensionMismatch {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: rows,
            expected_cols: m.ncols(),
        });
    }
    Ok(m.ncols())
}

/// `m` must have `cols` columns (any row count); returns the row count.
pub(crate) fn cols(
    what: &'static str,
    m: MatRef<'_, f64>,
    cols: usize,
) -> Result<usize, RiccatiError> {
    if m.ncols() != cols {
        return Err(RiccatiError::DimensionMismatch {
            what,
            rows: m.nrows(),
            cols: m.ncols(),
            expected_rows: m.nrows(),
            expected_cols: cols,
        });
    }
    Ok(m.nrows())
}

/// Every entry of `m` must be finite.
pub(crate) fn finite(what: &'static str, m: MatRef<'_, f64>) -> Result<(), RiccatiError> {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            if !m[(i, j)].is_finite() {
                return Err(RiccatiError::NonFinite { what, row: i, col: j });
            }
        }
    }
    Ok(())
}

/// The square matrix `m` must be symmetric within
/// `SYMMETRY_FACTOR · n · ε · max(‖m‖_max, 1)` (see [`SYMMETRY_FACTOR`]).
pub(crate) fn symmetric(what: &'static str, m: MatRef<'_, f64>) -> Result<(), RiccatiError> {
    let n = m.nrows();
    let scale = max_abs(m).max(1.0);
    let tolerance = SYMMETRY_FACTOR * (n.max(1) as f64) * EPS * scale;
    let mut worst = (0.0, 0, 0);
    for j in 0..n {
        for i in 0..j {
            let d = (m[(i, j)] - m[(j, i)]).abs();
            if d > worst.0 {
                worst = (d, i, j);
            }
        }
    }
    if worst.0 > tolerance {
        return Err(RiccatiError::NotSymmetric {
            what,
            row: worst.1,
            col: worst.2,
            asymmetry: worst.0,
            tolerance,
        });
    }
    Ok(())
}

/// Largest absolute entry.
pub(crate) fn max_abs(m: MatRef<'_, f64>) -> f64 {
    let mut s: f64 = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s = s.max(m[(i, j)].abs());
        }
    }
    s
}

/// Frobenius norm.
pub(crate) fn frob(m: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

/// `(m + mᵀ)/2`.
pub(crate) fn symmetrize(m: &mut Mat<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}

/// `J m J` for the reversal permutations `J` of matching orders: entry `(i, j)` of the result
/// is `m[(r−1−i, c−1−j)]`.
pub(crate) fn flip(m: MatRef<'_, f64>) -> Mat<f64> {
    let (r, c) = (m.nrows(), m.ncols());
    Mat::from_fn(r, c, |i, j| m[(r - 1 - i, c - 1 - j)])
}

/// `J mᵀ J`: the transpose reflected in the anti-diagonal. It maps an upper (quasi-)
/// triangular matrix to an upper (quasi-)triangular one with the same eigenvalues.
pub(crate) fn flip_transpose(m: MatRef<'_, f64>) -> Mat<f64> {
    let (r, c) = (m.nrows(), m.ncols());
    Mat::from_fn(c, r, |i, j| m[(r - 1 - j, c - 1 - i)])
}
