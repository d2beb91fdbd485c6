//! Small helpers shared by the interconnection routines: the common time domain of several
//! systems, block-matrix assembly and the checked inversion of a loop matrix.

use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use crate::tol::{EPS, SINGULAR_RCOND_FACTOR};
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};

/// `true` for a system whose time domain does not matter: a continuous-time static gain
/// (no states), as [`Ss::gain`] builds it. A static gain `y = D u` means the same in every
/// time domain, so it may be combined with discrete systems.
fn is_time_agnostic(sys: &Ss) -> bool {
    sys.nstates() == 0 && sys.time() == Time::Continuous
}

/// The time domain shared by `systems`.
///
/// Continuous-time static gains adopt the domain of the others; every other pair must have
/// the same domain.
///
/// # Errors
/// [`SsError::TimeDomainMismatch`] naming the first system and the first one that differs.
pub(super) fn common_time(systems: &[&Ss]) -> Result<Time> {
    let mut found: Option<Time> = None;
    for sys in systems.iter().filter(|s| !is_time_agnostic(s)) {
        match found {
            None => found = Some(sys.time()),
            Some(t) => {
                t.check_same(sys.time())?;
            }
        }
    }
    Ok(found.unwrap_or(Time::Continuous))
}

/// Copies `src` into `dst` with its top-left corner at `(r, c)`.
pub(super) fn put(dst: &mut Mat<f64>, r: usize, c: usize, src: MatRef<'_, f64>) {
    dst.as_mut().submatrix_mut(r, c, src.nrows(), src.ncols()).copy_from(src);
}

/// Block-diagonal matrix of `blocks`.
pub(super) fn blkdiag(blocks: &[MatRef<'_, f64>]) -> Mat<f64> {
    let rows = blocks.iter().map(|b| b.nrows()).sum();
    let cols = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = Mat::zeros(rows, cols);
    let (mut r, mut c) = (0, 0);
    for b in blocks {
        put(&mut out, r, c, *b);
        r += b.nrows();
        c += b.ncols();
    }
    out
}

/// Blocks side by side (all with the same number of rows).
pub(super) fn hstack(blocks: &[MatRef<'_, f64>], rows: usize) -> Mat<f64> {
    let cols = blocks.iter().map(|b| b.ncols()).sum();
    let mut out = Mat::zeros(rows, cols);
    let mut c = 0;
    for b in blocks {
        put(&mut out, 0, c, *b);
        c += b.ncols();
    }
    out
}

/// Blocks on top of each other (all with the same number of columns).
pub(super) fn vstack(blocks: &[MatRef<'_, f64>], cols: usize) -> Mat<f64> {
    let rows = blocks.iter().map(|b| b.nrows()).sum();
    let mut out = Mat::zeros(rows, cols);
    let mut r = 0;
    for b in blocks {
        put(&mut out, r, 0, *b);
        r += b.nrows();
    }
    out
}

/// Operator 1-norm (largest absolute column sum).
pub(super) fn norm1(m: MatRef<'_, f64>) -> f64 {
    (0..m.ncols()).map(|j| (0..m.nrows()).map(|i| m[(i, j)].abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// Inverts the square matrix `m` by LU with full pivoting and measures its reciprocal
/// 1-norm condition number `rcond = 1/(‖M‖₁‖M⁻¹‖₁)` (`0` when `M` is exactly singular).
///
/// Returns `Err(rcond)` when `m` is singular to working precision in the sense of
/// [`SINGULAR_RCOND_FACTOR`].
pub(super) fn invert(m: MatRef<'_, f64>) -> std::result::Result<Mat<f64>, f64> {
    let k = m.nrows();
    if k == 0 {
        return Ok(Mat::zeros(0, 0));
    }
    let inv = m.full_piv_lu().inverse();
    let finite = (0..k).all(|j| (0..k).all(|i| inv[(i, j)].is_finite()));
    let rcond = if finite {
        let denom = norm1(m) * norm1(inv.as_ref());
        if denom > 0.0 { 1.0 / denom } else { 0.0 }
    } else {
        0.0
    };
    if rcond.is_nan() || rcond <= SINGULAR_RCOND_FACTOR * k as f64 * EPS {
        return Err(rcond);
    }
    Ok(inv)
}

/// Checks a loop matrix for well-posedness, naming it in the error.
///
/// # Errors
/// [`SsError::IllPosed`] with `what` and the measured `rcond`.
pub(super) fn check_loop_matrix(m: MatRef<'_, f64>, what: &str) -> Result<()> {
    invert(m)
        .map(|_| ())
        .map_err(|rcond| SsError::IllPosed { what: format!("{what} (rcond = {rcond:.1e})") })
}

/// `I − X` for a square `X`.
pub(super) fn identity_minus(x: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(x.nrows(), x.ncols(), |i, j| if i == j { 1.0 - x[(i, j)] } else { -x[(i, j)] })
}

/// Builds the result model with explicit signal names.
pub(super) fn assemble(
    time: Time,
    (a, b, c, d): (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>),
    inputs: Vec<String>,
    outputs: Vec<String>,
) -> Result<Ss> {
    Ss::with_time(a, b, c, d, time)?.with_input_names(inputs)?.with_output_names(outputs)
}

/// Copies of the matrices of `sys`.
pub(super) fn matrices(sys: &Ss) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    (sys.a().to_owned(), sys.b().to_owned(), sys.c().to_owned(), sys.d().to_owned())
}

/// The matrices of `diag(systems…)` (no time-domain check, no names).
pub(super) fn append_parts(systems: &[&Ss]) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let pick =
        |f: fn(&Ss) -> MatRef<'_, f64>| blkdiag(&systems.iter().map(|s| f(s)).collect::<Vec<_>>());
    (pick(Ss::a), pick(Ss::b), pick(Ss::c), pick(Ss::d))
}
