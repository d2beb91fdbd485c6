//! Conversions between [`Ss`] and nalgebra `DMatrix` quadruples (feature `nalgebra`).
//!
//! Both libraries store dense matrices column-major; the conversions copy entry by entry.
//! Architecture invariant: nalgebra appears only behind this feature.

use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use faer::{Mat, MatRef};
use nalgebra::DMatrix;

/// A state-space model as nalgebra matrices `(A, B, C, D)` plus its time domain.
#[derive(Debug, Clone, PartialEq)]
pub struct NalgebraSs {
    /// State matrix `A` (n×n).
    pub a: DMatrix<f64>,
    /// Input matrix `B` (n×m).
    pub b: DMatrix<f64>,
    /// Output matrix `C` (p×n).
    pub c: DMatrix<f64>,
    /// Feedthrough `D` (p×m).
    pub d: DMatrix<f64>,
    /// Time domain.
    pub time: Time,
}

fn to_na(m: MatRef<'_, f64>) -> DMatrix<f64> {
    DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

fn from_na(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

impl From<&Ss> for NalgebraSs {
    fn from(sys: &Ss) -> NalgebraSs {
        NalgebraSs {
            a: to_na(sys.a()),
            b: to_na(sys.b()),
            c: to_na(sys.c()),
            d: to_na(sys.d()),
            time: sys.time(),
        }
    }
}

impl TryFrom<&NalgebraSs> for Ss {
    type Error = SsError;
    /// Builds an [`Ss`] (default signal names).
    ///
    /// # Errors
    /// As [`Ss::with_time`]: sizes that do not fit, non-finite entries, bad sample time.
    fn try_from(m: &NalgebraSs) -> Result<Ss> {
        Ss::with_time(from_na(&m.a), from_na(&m.b), from_na(&m.c), from_na(&m.d), m.time)
    }
}

impl TryFrom<NalgebraSs> for Ss {
    type Error = SsError;
    /// As the conversion from `&NalgebraSs`.
    fn try_from(m: NalgebraSs) -> Result<Ss> {
        Ss::try_from(&m)
    }
}

/// `(A, B, C, D)` of a model as nalgebra matrices.
pub fn to_nalgebra(sys: &Ss) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let m = NalgebraSs::from(sys);
    (m.a, m.b, m.c, m.d)
}

/// A model from nalgebra matrices in the given time domain.
///
/// # Errors
/// As [`Ss::with_time`].
pub fn from_nalgebra(
    a: &DMatrix<f64>,
    b: &DMatrix<f64>,
    c: &DMatrix<f64>,
    d: &DMatrix<f64>,
    time: Time,
) -> Result<Ss> {
    Ss::with_time(from_na(a), from_na(b), from_na(c), from_na(d), time)
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    #[test]
    fn round_trip() {
        let mut r = rng(5);
        let g = Ss::new_discrete(
            random_mat(&mut r, 3, 3),
            random_mat(&mut r, 3, 2),
            random_mat(&mut r, 4, 3),
            random_mat(&mut r, 4, 2),
            0.2,
        )
        .unwrap();
        let n = NalgebraSs::from(&g);
        assert_eq!((n.b.nrows(), n.b.ncols()), (3, 2));
        assert_eq!(n.c[(3, 1)], g.c()[(3, 1)]);
        let back = Ss::try_from(&n).unwrap();
        assert_eq!(back, g);
        let (a, b, c, d) = to_nalgebra(&g);
        assert_eq!(from_nalgebra(&a, &b, &c, &d, g.time()).unwrap(), g);
    }

    #[test]
    fn bad_sizes_are_errors() {
        let n = NalgebraSs {
            a: DMatrix::zeros(2, 2),
            b: DMatrix::zeros(3, 1),
            c: DMatrix::zeros(1, 2),
            d: DMatrix::zeros(1, 1),
            time: Time::Continuous,
        };
        assert!(matches!(Ss::try_from(n), Err(SsError::Dimension(_))));
    }
}
