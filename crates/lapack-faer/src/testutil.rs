//! Test helpers: column-major buffers with padding rows, option characters, and a
//! seeded random matrix source.

use std::ffi::{c_char, c_int};

use faer::{Mat, MatRef};

/// Value stored in the padding rows `m..ld`; a routine that writes outside the
/// matrix changes it.
pub(crate) const PAD: f64 = -777.25;

/// A column-major `m × n` matrix stored with leading dimension `ld ≥ m`.
pub(crate) struct Buf {
    pub(crate) data: Vec<f64>,
    pub(crate) m: usize,
    pub(crate) n: usize,
    pub(crate) ld: usize,
}

impl Buf {
    /// Stores `a` with `extra` padding rows.
    pub(crate) fn from_mat(a: MatRef<'_, f64>, extra: usize) -> Self {
        let (m, n) = a.shape();
        let ld = (m + extra).max(1);
        let mut data = vec![PAD; ld * n.max(1)];
        for j in 0..n {
            for i in 0..m {
                data[i + j * ld] = a[(i, j)];
            }
        }
        Self { data, m, n, ld }
    }

    /// An `m × n` buffer filled with `v` (padding rows hold [`PAD`]).
    pub(crate) fn filled(m: usize, n: usize, extra: usize, v: f64) -> Self {
        Self::from_mat(Mat::<f64>::full(m, n, v).as_ref(), extra)
    }

    /// The stored matrix.
    pub(crate) fn to_mat(&self) -> Mat<f64> {
        Mat::from_fn(self.m, self.n, |i, j| self.data[i + j * self.ld])
    }

    /// Leading dimension as a Fortran integer.
    pub(crate) fn ld(&self) -> c_int {
        self.ld as c_int
    }

    pub(crate) fn ptr(&self) -> *const f64 {
        self.data.as_ptr()
    }

    pub(crate) fn ptr_mut(&mut self) -> *mut f64 {
        self.data.as_mut_ptr()
    }

    /// Asserts that no padding entry was written.
    #[track_caller]
    pub(crate) fn assert_padding(&self) {
        for j in 0..self.n {
            for i in self.m..self.ld {
                assert_eq!(self.data[i + j * self.ld], PAD, "padding ({i},{j}) was written");
            }
        }
    }
}

/// Absolute tolerance of the comparisons with faer reference computations: the test
/// matrices have entries of order 1, sizes ≤ 40 and condition numbers ≤ ~10³, so
/// backward-stable results agree to ~10³·n·ε ≈ 10⁻¹¹.
pub(crate) const TOL: f64 = 1e-10;

/// An option character.
pub(crate) fn ch(c: u8) -> c_char {
    c as c_char
}

/// A Fortran integer from a size.
pub(crate) fn int(x: usize) -> c_int {
    x as c_int
}

/// A seeded random `r × c` matrix with entries in [-1, 1).
pub(crate) fn rand_mat(seed: u64, r: usize, c: usize) -> Mat<f64> {
    let mut g = testkit::strategies::rng(seed);
    testkit::strategies::random_mat(&mut g, r, c)
}

/// A seeded random symmetric positive definite `n × n` matrix `G Gᵀ + n I`.
pub(crate) fn rand_spd(seed: u64, n: usize) -> Mat<f64> {
    let g = rand_mat(seed, n, n);
    let mut s = &g * g.transpose();
    for i in 0..n {
        s[(i, i)] += n as f64;
    }
    s
}

/// A seeded random symmetric `n × n` matrix.
pub(crate) fn rand_sym(seed: u64, n: usize) -> Mat<f64> {
    let g = rand_mat(seed, n, n);
    &g + g.transpose()
}
