//! Minimal realization by the orthogonal controllability staircase and its dual.
//!
//! The controllability staircase finds an orthogonal `Z` with
//! $$ Z^\top A Z = \begin{bmatrix} A_c & A_{12} \\ 0 & A_{\bar c} \end{bmatrix},\quad
//!    Z^\top B = \begin{bmatrix} B_c \\ 0 \end{bmatrix}, $$
//! where `(A_c, B_c)` is controllable and in block upper Hessenberg ("staircase") form: `B_c` has
//! `r₁` nonzero rows and full row rank, each sub-diagonal block `A_{k+1,k}` (`r_{k+1} × r_k`) has
//! full row rank. Every rank decision is an SVD, the most reliable rank-revealing tool.
//! Applied to `(A, B)` it removes uncontrollable modes; applied to the dual `(Aᵀ, Cᵀ)` of the
//! controllable part it removes unobservable ones, leaving a minimal realization of
//! `C(sI − A)⁻¹B + D`.
//!
//! References: A. Varga, "Numerically stable algorithm for standard controllability form
//! determination", Electronics Letters 17(2), 1981; P. Van Dooren, "The generalized eigenstructure
//! problem in linear system theory", IEEE TAC 26(1), 1981; SLICOT `TB01UD` (staircase) and
//! `TB01PD` (minimal realization).

use crate::error::{Result, SsError};
use crate::model::Ss;
use crate::tol::STAIRCASE_RANK;
use faer::{Mat, MatRef};

/// The controllability staircase form of `(A, B)` (see the module documentation).
#[derive(Debug, Clone)]
pub struct Staircase {
    /// `Zᵀ A Z` (n×n); its leading `ncont × ncont` block is the controllable part `A_c`, and
    /// the block below it is zero.
    pub a: Mat<f64>,
    /// `Zᵀ B` (n×m); rows `ncont..` are zero.
    pub b: Mat<f64>,
    /// The orthogonal transformation `Z` (n×n); `x = Z x̃`.
    pub z: Mat<f64>,
    /// Dimension of the controllable subspace (the first `ncont` columns of `Z` span it).
    pub ncont: usize,
    /// Sizes `r₁, r₂, …` of the staircase blocks (they sum to `ncont`).
    pub blocks: Vec<usize>,
    /// The absolute rank tolerance that was used.
    pub tol: f64,
    /// Smallest singular value that was counted as nonzero (`∞` if none): how far the kept
    /// directions are from being dropped.
    pub smallest_kept: f64,
    /// Largest singular value that was counted as zero (0 if none): the size of what was
    /// neglected. A clear decision has `largest_dropped ≪ tol ≪ smallest_kept`.
    pub largest_dropped: f64,
}

/// Result of [`minreal`]: a minimal realization and what was removed.
#[derive(Debug, Clone)]
pub struct Minreal {
    /// The minimal realization (same time domain and signal names as the input).
    pub system: Ss,
    /// Number of uncontrollable states removed.
    pub removed_uncontrollable: usize,
    /// Number of unobservable states removed (among the controllable ones).
    pub removed_unobservable: usize,
    /// The absolute rank tolerance that was used (on the equilibrated realization).
    pub tol: f64,
    /// Smallest singular value counted as nonzero in either staircase (`∞` if none).
    pub smallest_kept: f64,
    /// Largest singular value counted as zero in either staircase (0 if none).
    pub largest_dropped: f64,
}

fn no_conv(r: usize, c: usize) -> SsError {
    SsError::NoConvergence { what: format!("SVD of the {r}×{c} staircase block") }
}

fn check_tol(tol: f64) -> Result<()> {
    if tol.is_nan() || tol.is_infinite() {
        return Err(SsError::InvalidArgument(format!("rank tolerance must be finite, got {tol}")));
    }
    Ok(())
}

/// Applies `diag(I_off, U)` as a similarity to `a`, from the left to `b` and from the right to
/// `z`, where `U` acts on indices `off..n`.
fn apply(a: &mut Mat<f64>, b: &mut Mat<f64>, z: &mut Mat<f64>, off: usize, u: MatRef<'_, f64>) {
    let n = a.nrows();
    let k = n - off;
    let rows = a.as_ref().subrows(off, k).to_owned();
    a.as_mut().subrows_mut(off, k).copy_from(u.transpose() * rows.as_ref());
    let cols = a.as_ref().subcols(off, k).to_owned();
    a.as_mut().subcols_mut(off, k).copy_from(cols.as_ref() * u);
    let brows = b.as_ref().subrows(off, k).to_owned();
    b.as_mut().subrows_mut(off, k).copy_from(u.transpose() * brows.as_ref());
    let zc = z.as_ref().subcols(off, k).to_owned();
    z.as_mut().subcols_mut(off, k).copy_from(zc.as_ref() * u);
}

/// Diagonal equilibration of the system matrix `S = [A B; C 0]` by a state scaling
/// `T = diag(t)`, `t_i` powers of 2: returns `(T⁻¹AT, T⁻¹B, CT)`.
///
/// Parlett–Reinsch sweeps as in LAPACK `dgebal` (the 2-norms and the acceptance factor
/// [`linalg::tol::BALANCE_FACTOR`] of LAPACK 3.5), but with SLICOT `TB01ID`'s system-matrix
/// norms: the "column" of state `i` is column `i` of `[A; C]` and its "row" is row `i` of
/// `[A B]`, diagonal excluded, so that `B` and `C` are balanced against `A` too. A state whose
/// row or column is zero is left alone. Powers of 2 scale without rounding, so the result is
/// exactly a realization of the same transfer matrix. The sweeps stop when none changes a
/// scale, or after [`linalg::tol::BALANCE_MAX_SWEEPS`] (any scaling is valid: it only
/// conditions the rank decisions that follow). Also used by the PBH tests of
/// [`crate::analysis::structure`] (with `C` empty, `0 × n`).
pub(crate) fn equilibrate(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
    const RADIX: f64 = 2.0;
    let (mut a, mut b, mut c) = (a.to_owned(), b.to_owned(), c.to_owned());
    let n = a.nrows();
    // Keep every scale factor (and so every entry) far from over/underflow, as dgebal's SFMIN.
    let limit = 1.0 / (f64::MIN_POSITIVE / f64::EPSILON).sqrt();
    let mut t = vec![1.0_f64; n];
    for _ in 0..linalg::tol::BALANCE_MAX_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let col2: f64 = (0..n).filter(|&k| k != i).map(|k| a[(k, i)] * a[(k, i)]).sum::<f64>()
                + (0..c.nrows()).map(|k| c[(k, i)] * c[(k, i)]).sum::<f64>();
            let row2: f64 = (0..n).filter(|&k| k != i).map(|k| a[(i, k)] * a[(i, k)]).sum::<f64>()
                + (0..b.ncols()).map(|k| b[(i, k)] * b[(i, k)]).sum::<f64>();
            let (mut col, mut row) = (col2.sqrt(), row2.sqrt());
            if col == 0.0 || row == 0.0 {
                continue;
            }
            let before = col + row;
            let mut f = 1.0_f64;
            while col < row / RADIX && f * t[i] < limit {
                (f, col, row) = (f * RADIX, col * RADIX, row / RADIX);
            }
            while col >= row * RADIX && f * t[i] > 1.0 / limit {
                (f, col, row) = (f / RADIX, col / RADIX, row * RADIX);
            }
            if col + row >= linalg::tol::BALANCE_FACTOR * before {
                continue;
            }
            changed = true;
            t[i] *= f;
            // Column i of [A; C] times f, row i of [A B] divided by f.
            for k in 0..n {
                a[(k, i)] *= f;
            }
            for k in 0..c.nrows() {
                c[(k, i)] *= f;
            }
            for k in 0..n {
                a[(i, k)] /= f;
            }
            for k in 0..b.ncols() {
                b[(i, k)] /= f;
            }
        }
        if !changed {
            break;
        }
    }
    (a, b, c)
}

/// Core staircase with an absolute tolerance already resolved.
fn staircase_abs(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64) -> Result<Staircase> {
    let n = a.nrows();
    let m = b.ncols();
    let mut at = a.to_owned();
    let mut bt = b.to_owned();
    let mut z = Mat::<f64>::identity(n, n);
    let mut blocks = Vec::new();
    let mut smallest_kept = f64::INFINITY;
    let mut largest_dropped = 0.0_f64;
    let mut off = 0; // rows/cols already in the staircase
    let mut prev: Option<(usize, usize)> = None; // (start, size) of the previous block
    while off < n {
        // The block whose rank is decided: B's remaining rows first, then A_{k+1,k}.
        let (c0, w) = match prev {
            None => (0, m),
            Some(p) => p,
        };
        if w == 0 {
            break;
        }
        let k = n - off;
        let block = match prev {
            None => bt.as_ref().subrows(off, k).to_owned(),
            Some(_) => at.as_ref().submatrix(off, c0, k, w).to_owned(),
        };
        let svd = block.svd().map_err(|_| no_conv(k, w))?;
        let s: Vec<f64> = svd.S().column_vector().iter().copied().collect();
        let rank = s.iter().filter(|&&x| x > tol).count();
        for &x in &s {
            if x > tol {
                smallest_kept = smallest_kept.min(x);
            } else {
                largest_dropped = largest_dropped.max(x);
            }
        }
        let u = svd.U().to_owned();
        apply(&mut at, &mut bt, &mut z, off, u.as_ref());
        // What the rank decision declared zero is set to exact zero.
        match prev {
            None => bt.as_mut().subrows_mut(off + rank, k - rank).fill(0.0),
            Some(_) => at.as_mut().submatrix_mut(off + rank, c0, k - rank, w).fill(0.0),
        }
        if rank == 0 {
            break;
        }
        blocks.push(rank);
        prev = Some((off, rank));
        off += rank;
    }
    // Everything below the controllable part in the block columns of A_c is zero by
    // construction of the staircase (the A_{k+1,k} blocks beyond the last rank were zeroed).
    Ok(Staircase { a: at, b: bt, z, ncont: off, blocks, tol, smallest_kept, largest_dropped })
}

fn default_tol(norm: f64) -> f64 {
    STAIRCASE_RANK * norm
}

/// Orthogonal controllability staircase form of `(A, B)`.
///
/// Computes orthogonal `Z` with `ZᵀAZ = [A_c A₁₂; 0 A_c̄]`, `ZᵀB = [B_c; 0]` and `(A_c, B_c)`
/// controllable in staircase form.
///
/// # Arguments
/// * `a` — n×n state matrix.
/// * `b` — n×m input matrix.
/// * `tol` — absolute rank tolerance on singular values.
///
/// # Tolerances
/// `tol ≤ 0` → `√ε·max(‖A‖_F, ‖B‖_F)` (see [`STAIRCASE_RANK`](crate::tol::STAIRCASE_RANK) for why
/// not SLICOT TB01UD's tighter `n²·ε`; pass that explicitly for a strict test).
///
/// # Errors
/// * [`SsError::Dimension`] if `A` is not square or `B` has the wrong number of rows.
/// * [`SsError::InvalidArgument`] for a NaN or infinite tolerance.
/// * [`SsError::Linalg`] for non-finite entries.
/// * [`SsError::NoConvergence`] if an SVD fails.
///
/// # Method
/// Varga (1981): at step k the SVD `M = UΣVᵀ` of the block `B` (k = 1) or `A_{k,k−1}`, restricted
/// to the rows not yet in the staircase, gives the rank `r_k` and the rotation `U`, applied as a
/// similarity to the trailing rows/columns. The process stops when a rank is zero (the rest is
/// uncontrollable) or all states are reached. Cost `O(n³)` per step.
///
/// # Numerical aspects
/// Only orthogonal transformations are used, so the computed form is exact for a perturbation
/// of `(A, B)` of norm `O(n·ε·max(‖A‖, ‖B‖))` plus the entries zeroed by rank decisions, whose
/// size is reported as `largest_dropped`.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::minreal::controllable_staircase;
/// // The second state is not reachable from u.
/// let a = mat![[-1.0, 0.0], [0.0, -2.0]];
/// let b = mat![[1.0], [0.0]];
/// let st = controllable_staircase(a.as_ref(), b.as_ref(), 0.0).unwrap();
/// assert_eq!(st.ncont, 1);
/// assert_eq!(st.blocks, vec![1]);
/// ```
pub fn controllable_staircase(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    tol: f64,
) -> Result<Staircase> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(SsError::Dimension(format!(
            "A must be square but is {}×{}",
            a.nrows(),
            a.ncols()
        )));
    }
    if b.nrows() != n {
        return Err(SsError::Dimension(format!("B has {} rows but A is {n}×{n}", b.nrows())));
    }
    check_tol(tol)?;
    linalg::error::check_finite("A", a)?;
    linalg::error::check_finite("B", b)?;
    let tol = if tol > 0.0 { tol } else { default_tol(a.norm_l2().max(b.norm_l2())) };
    staircase_abs(a, b, tol)
}

/// Minimal realization of a state-space model: removes uncontrollable, then unobservable
/// states.
///
/// # Arguments
/// * `sys` — any model (continuous or discrete: the algebra is the same).
/// * `tol` — absolute rank tolerance on singular values.
///
/// # Tolerances
/// `tol` applies to the equilibrated realization (see Method). `tol ≤ 0` →
/// `√ε·max(‖A_s‖_F, ‖B_s‖_F, ‖C_s‖_F)` over the *equilibrated* blocks, as MATLAB's `minreal`
/// (see [`STAIRCASE_RANK`](crate::tol::STAIRCASE_RANK)). Relative to the unscaled `‖A‖_F`, the
/// tolerance of a high-degree canonical form (entries 1 to ~10⁸) would exceed its unit
/// couplings and remove controllable, observable states.
/// Raise it to also remove modes that are only nearly uncontrollable or unobservable (near
/// pole–zero cancellations); lower it to keep weakly coupled modes.
///
/// # Errors
/// * [`SsError::InvalidArgument`] for a NaN or infinite tolerance.
/// * [`SsError::NoConvergence`] if an SVD fails.
///
/// # Method
/// First the system matrix `[A B; C 0]` is equilibrated by a diagonal state scaling of powers
/// of 2 (SLICOT `TB01ID`, as `TB01PD` does with `EQUIL = 'S'`; exact, so the transfer matrix
/// is unchanged). Then [`controllable_staircase`] on `(A, B)` keeps the controllable part `(A_c, B_c, C Z_c)`;
/// the staircase of its dual `(A_cᵀ, (C Z_c)ᵀ)` keeps the observable part of that (Varga 1981,
/// as SLICOT TB01PD with `JOB = 'M'`). The transfer matrix `C(sI−A)⁻¹B + D` is unchanged.
///
/// # Numerical aspects
/// The result is an exactly minimal realization of a system within `largest_dropped` (plus
/// `O(n·ε·‖·‖)` rounding) of `sys`.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, minreal::minreal};
/// // x2 is unobservable.
/// let sys = Ss::new(mat![[-1.0, 0.0], [0.0, -3.0]], mat![[1.0], [1.0]], mat![[2.0, 0.0]], mat![[0.0]]).unwrap();
/// let m = minreal(&sys, 0.0).unwrap();
/// assert_eq!(m.system.nstates(), 1);
/// assert_eq!(m.removed_unobservable, 1);
/// ```
#[doc(alias = "tb01pd")]
pub fn minreal(sys: &Ss, tol: f64) -> Result<Minreal> {
    check_tol(tol)?;
    // Equilibrate first: canonical forms of high degree carry polynomial coefficients of
    // wildly different sizes, and a tolerance relative to ‖A‖ would then swamp the unit
    // couplings that make the realization controllable and observable.
    let (a, b, c) = equilibrate(sys.a(), sys.b(), sys.c());
    let (a, b, c) = (a.as_ref(), b.as_ref(), c.as_ref());
    let n = a.nrows();
    let tol =
        if tol > 0.0 { tol } else { default_tol(a.norm_l2().max(b.norm_l2()).max(c.norm_l2())) };
    let st = staircase_abs(a, b, tol)?;
    let nc = st.ncont;
    let zc = st.z.as_ref().subcols(0, nc);
    let ac = st.a.as_ref().submatrix(0, 0, nc, nc).to_owned();
    let bc = st.b.as_ref().subrows(0, nc).to_owned();
    let cc = c * zc;
    // Dual staircase: observability of (A_c, C_c) is controllability of (A_cᵀ, C_cᵀ).
    let act = ac.transpose().to_owned();
    let cct = cc.transpose().to_owned();
    let dual = staircase_abs(act.as_ref(), cct.as_ref(), tol)?;
    let no = dual.ncont;
    let zo = dual.z.as_ref().subcols(0, no);
    let am = zo.transpose() * ac.as_ref() * zo;
    let bm = zo.transpose() * bc.as_ref();
    let cm = cc.as_ref() * zo;
    let system = sys.rebuild(am, bm, cm, sys.d().to_owned())?;
    Ok(Minreal {
        system,
        removed_uncontrollable: n - nc,
        removed_unobservable: nc - no,
        tol,
        smallest_kept: st.smallest_kept.min(dual.smallest_kept),
        largest_dropped: st.largest_dropped.max(dual.largest_dropped),
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use faer::c64;
    use proptest::prelude::*;
    use rand::Rng;
    use testkit::strategies::{random_mat, random_orthogonal, random_stable, rng};

    /// `C(sI − A)⁻¹B + D` by a dense complex LU solve.
    pub(crate) fn freq(sys: &Ss, s: c64) -> Mat<c64> {
        crate::freq::dense_response(sys, s)
    }

    pub(crate) fn max_diff(x: &Mat<c64>, y: &Mat<c64>) -> f64 {
        let mut w = 0.0_f64;
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                w = w.max((x[(i, j)] - y[(i, j)]).norm());
            }
        }
        w
    }

    pub(crate) fn max_abs(x: &Mat<c64>) -> f64 {
        let mut w = 0.0_f64;
        for j in 0..x.ncols() {
            for i in 0..x.nrows() {
                w = w.max(x[(i, j)].norm());
            }
        }
        w
    }

    /// A system with `extra_unc` uncontrollable and `extra_unobs` unobservable modes added to
    /// a random minimal-in-general-position part of order `n`, hidden by an orthogonal change
    /// of basis.
    pub(crate) fn padded(
        seed: u64,
        n: usize,
        m: usize,
        p: usize,
        extra_unc: usize,
        extra_unobs: usize,
    ) -> Ss {
        let mut g = rng(seed);
        let nt = n + extra_unc + extra_unobs;
        let a0 = random_stable(&mut g, nt);
        // Block structure: [x_min; x_unobs; x_unc] with
        // A = [A11 0 A13; A21 A22 A23; 0 0 A33], B = [B1; B2; 0], C = [C1 0 C3].
        let mut a = Mat::<f64>::zeros(nt, nt);
        let (i1, i2) = (n, n + extra_unobs);
        for i in 0..nt {
            for j in 0..nt {
                let zero = (i < i1 && (i1..i2).contains(&j)) || (i >= i2 && j < i2);
                if !zero {
                    a[(i, j)] = a0[(i, j)];
                }
            }
        }
        let mut b = random_mat(&mut g, nt, m);
        for i in i2..nt {
            for j in 0..m {
                b[(i, j)] = 0.0;
            }
        }
        let mut c = random_mat(&mut g, p, nt);
        for i in 0..p {
            for j in i1..i2 {
                c[(i, j)] = 0.0;
            }
        }
        let d = random_mat(&mut g, p, m);
        let q = random_orthogonal(&mut g, nt);
        Ss::new(q.transpose() * &a * &q, q.transpose() * &b, &c * &q, d).unwrap()
    }

    #[test]
    fn staircase_form_is_similar_and_block_structured() {
        let sys = padded(7, 3, 2, 2, 2, 0);
        let st = controllable_staircase(sys.a(), sys.b(), 0.0).unwrap();
        assert_eq!(st.ncont, 3);
        assert_eq!(st.blocks.iter().sum::<usize>(), 3);
        let back = &st.z * &st.a * st.z.transpose();
        testkit::assert_mat_close(back.as_ref(), sys.a(), 1e-12, 1e-12);
        let zb = &st.z * &st.b;
        testkit::assert_mat_close(zb.as_ref(), sys.b(), 1e-12, 1e-12);
        let ztz = st.z.transpose() * &st.z;
        testkit::assert_mat_close(ztz.as_ref(), Mat::<f64>::identity(5, 5).as_ref(), 1e-13, 0.0);
        for i in 3..5 {
            for j in 0..3 {
                assert_eq!(st.a[(i, j)], 0.0);
            }
            assert_eq!(st.b[(i, 0)], 0.0);
        }
        assert!(st.largest_dropped < st.tol && st.tol < st.smallest_kept);
    }

    #[test]
    fn staircase_argument_errors() {
        let a = Mat::<f64>::zeros(2, 3);
        let b = Mat::<f64>::zeros(2, 1);
        assert!(matches!(
            controllable_staircase(a.as_ref(), b.as_ref(), 0.0),
            Err(SsError::Dimension(_))
        ));
        let a = Mat::<f64>::zeros(2, 2);
        let b = Mat::<f64>::zeros(3, 1);
        assert!(matches!(
            controllable_staircase(a.as_ref(), b.as_ref(), 0.0),
            Err(SsError::Dimension(_))
        ));
        let b = Mat::<f64>::zeros(2, 1);
        assert!(matches!(
            controllable_staircase(a.as_ref(), b.as_ref(), f64::NAN),
            Err(SsError::InvalidArgument(_))
        ));
        let mut a = Mat::<f64>::zeros(2, 2);
        a[(0, 1)] = f64::INFINITY;
        assert!(matches!(
            controllable_staircase(a.as_ref(), b.as_ref(), 0.0),
            Err(SsError::Linalg(_))
        ));
    }

    #[test]
    fn no_inputs_and_no_states() {
        let a = Mat::<f64>::identity(2, 2);
        let b = Mat::<f64>::zeros(2, 0);
        assert_eq!(controllable_staircase(a.as_ref(), b.as_ref(), 0.0).unwrap().ncont, 0);
        let b = Mat::<f64>::zeros(2, 1);
        assert_eq!(controllable_staircase(a.as_ref(), b.as_ref(), 0.0).unwrap().ncont, 0);
        let g = Ss::gain(Mat::from_fn(2, 1, |i, _| i as f64));
        let m = minreal(&g, 0.0).unwrap();
        assert_eq!(m.system.nstates(), 0);
        assert_eq!(m.system.d()[(1, 0)], 1.0);
    }

    #[test]
    fn chain_of_integrators_has_unit_blocks() {
        // ẋ1 = x2, ẋ2 = x3, ẋ3 = u: controllable with blocks 1, 1, 1.
        let mut a = Mat::<f64>::zeros(3, 3);
        a[(0, 1)] = 1.0;
        a[(1, 2)] = 1.0;
        let mut b = Mat::<f64>::zeros(3, 1);
        b[(2, 0)] = 1.0;
        let st = controllable_staircase(a.as_ref(), b.as_ref(), 0.0).unwrap();
        assert_eq!(st.blocks, vec![1, 1, 1]);
    }

    #[test]
    fn minreal_keeps_names_and_time() {
        let sys = padded(3, 2, 1, 1, 1, 1)
            .with_time_domain(crate::Time::Discrete { ts: 0.1 })
            .unwrap()
            .with_input_names(["force"])
            .unwrap()
            .with_output_names(["angle"])
            .unwrap();
        let m = minreal(&sys, 0.0).unwrap();
        assert_eq!(m.system.nstates(), 2);
        assert_eq!(m.system.input_names(), &["force".to_string()]);
        assert_eq!(m.system.output_names(), &["angle".to_string()]);
        assert_eq!(m.system.time(), crate::Time::Discrete { ts: 0.1 });
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]

        #[test]
        fn minreal_removes_hidden_modes_and_keeps_response(
            seed in any::<u64>(), n in 1usize..5, m in 1usize..3, p in 1usize..3,
            unc in 0usize..3, unobs in 0usize..3,
        ) {
            let sys = padded(seed, n, m, p, unc, unobs);
            let r = minreal(&sys, 0.0).unwrap();
            prop_assert_eq!(r.removed_uncontrollable, unc);
            prop_assert_eq!(r.removed_unobservable, unobs);
            prop_assert_eq!(r.system.nstates(), n);
            let mut g = rng(seed ^ 0x5eed);
            for _ in 0..4 {
                let s = c64::new(g.random_range(-0.5..0.5), g.random_range(-3.0..3.0));
                let h0 = freq(&sys, s);
                let h1 = freq(&r.system, s);
                prop_assert!(max_diff(&h0, &h1) <= 1e-9 * (1.0 + max_abs(&h0)));
            }
        }

        #[test]
        fn minreal_of_minimal_system_keeps_order(seed in any::<u64>(), n in 1usize..7, m in 1usize..3, p in 1usize..3) {
            let sys = padded(seed, n, m, p, 0, 0);
            let r = minreal(&sys, 0.0).unwrap();
            prop_assert_eq!(r.system.nstates(), n);
            prop_assert_eq!(r.removed_uncontrollable + r.removed_unobservable, 0);
        }
    }
}
