//! Conversions between faer matrices and nalgebra's `DMatrix` (feature `nalgebra`).
//!
//! Both libraries store dense matrices column-major; the conversions copy entry by entry and
//! accept any faer view (strided, transposed, submatrix). `faer::c64` and
//! `nalgebra::Complex<f64>` are the same type (`num_complex::Complex<f64>`), so complex
//! matrices convert without any per-entry work beyond the copy.
//!
//! Architecture invariant: nalgebra appears only behind this feature.

use faer::{Mat, MatRef, c64};
use nalgebra::{Complex, DMatrix};

/// Copies a real faer matrix (or view) into a nalgebra `DMatrix`.
///
/// # Example
///
/// ```
/// let a = faer::mat![[1.0, 2.0], [3.0, 4.0]];
/// let m = linalg::interop::to_nalgebra(a.as_ref());
/// assert_eq!(m[(1, 0)], 3.0);
/// ```
pub fn to_nalgebra(a: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Copies a nalgebra `DMatrix` into a faer `Mat`.
///
/// # Example
///
/// ```
/// let m = nalgebra::DMatrix::from_row_slice(2, 3, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
/// let a = linalg::interop::from_nalgebra(&m);
/// assert_eq!(a[(1, 2)], 6.0);
/// ```
pub fn from_nalgebra(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// Copies a complex faer matrix (or view) into a nalgebra `DMatrix<Complex<f64>>`.
pub fn to_nalgebra_c64(a: MatRef<'_, c64>) -> DMatrix<Complex<f64>> {
    DMatrix::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Copies a nalgebra `DMatrix<Complex<f64>>` into a faer `Mat<c64>`.
pub fn from_nalgebra_c64(m: &DMatrix<Complex<f64>>) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    #[test]
    fn real_round_trip_and_layout() {
        let mut g = rng(1);
        for (r, c) in [(0, 0), (0, 3), (3, 0), (1, 1), (4, 7)] {
            let a = random_mat(&mut g, r, c);
            let m = to_nalgebra(a.as_ref());
            assert_eq!((m.nrows(), m.ncols()), (r, c));
            for i in 0..r {
                for j in 0..c {
                    assert_eq!(m[(i, j)], a[(i, j)]);
                }
            }
            assert_eq!(from_nalgebra(&m), a);
        }
    }

    #[test]
    fn views_convert_as_seen() {
        let a = faer::mat![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let m = to_nalgebra(a.as_ref().transpose());
        assert_eq!(m, DMatrix::from_row_slice(3, 2, &[1.0, 4.0, 2.0, 5.0, 3.0, 6.0]));
        let s = to_nalgebra(a.as_ref().submatrix(0, 1, 2, 2));
        assert_eq!(s, DMatrix::from_row_slice(2, 2, &[2.0, 3.0, 5.0, 6.0]));
    }

    #[test]
    fn products_agree() {
        let mut g = rng(2);
        let a = random_mat(&mut g, 3, 4);
        let b = random_mat(&mut g, 4, 2);
        let p = from_nalgebra(&(to_nalgebra(a.as_ref()) * to_nalgebra(b.as_ref())));
        testkit::approx::assert_mat_close(p.as_ref(), (&a * &b).as_ref(), 1e-15, 0.0);
    }

    #[test]
    fn complex_round_trip() {
        let a = Mat::<c64>::from_fn(3, 2, |i, j| c64::new(i as f64, -(j as f64) - 0.5));
        let m = to_nalgebra_c64(a.as_ref());
        assert_eq!(m[(2, 1)], Complex::new(2.0, -1.5));
        assert_eq!(from_nalgebra_c64(&m), a);
    }
}
