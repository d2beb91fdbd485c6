//! Frequency response on a grid through one Hessenberg reduction:
//!
//! $$ G(s) = C (sI - A)^{-1} B + D = \tilde C (sI - H)^{-1} \tilde B + D,\qquad
//!    A = Q H Q^\top,\ \tilde B = Q^\top B,\ \tilde C = C Q, $$
//!
//! at `s = jω` (continuous) or `s = e^{jωT}` (discrete, sample time `T`).
//!
//! Method: Laub, "Efficient multivariable frequency response computations", *IEEE Trans.
//! Automat. Control* 26(2):407–408, 1981. `A` is reduced once to upper Hessenberg form `H` by
//! orthogonal (Householder) similarity (faer's `hessenberg_in_place`, Golub & Van Loan §7.4.3);
//! then each point costs one LU factorization of the shifted Hessenberg matrix `sI − H` with
//! partial pivoting between adjacent rows (`O(n²)`), applied to the `m` right-hand sides, and
//! a back substitution (`O(n²m)`), instead of `O(n³)` for a dense solve.
//!
//! Implementation: the elimination works on row operations, so each point copies
//! `[sI − H | B̃]` into a **row-major** per-thread workspace (reused across points and calls,
//! no allocation but the `p × m` result); the row swap, the row axpy and the dot products of
//! the back substitution then all run at unit stride (on faer's column-major storage the same
//! row operations stride by `n`, a cache miss per entry for large `n`).
//!
//! # Numerical aspects
//! The reduction is backward stable, and Hessenberg LU with partial pivoting has growth at
//! most `n` (Wilkinson). A pivot below `tol::SINGULAR · n · (‖H‖_F + |s|√n)` means that
//! `sI − A` is nearly singular *relative to `‖A‖`*, which a slow stable pole next to fast ones
//! (`−10⁻⁶` and `−10⁹`) makes it at `s = 0` without `s` being a pole. Such a point is a pole
//! only when it passes the crate's per-pole boundary test against an actual eigenvalue `λ`
//! of `A`: `|s − λ| ≤ tol::STABILITY · max(1, |λ|)` (the poles are computed once, on the
//! first near-singular point); it is then reported as [`SsError::PoleAt`]. Otherwise the point
//! is evaluated by a dense complex LU with partial pivoting on the original `(A, B, C, D)`
//! (`dense_response`, `O(n³)`, rare), and only a non-finite value there is a pole.

use crate::analysis::poles::eigenvalues;
use crate::analysis::{poles, zeros};
use crate::error::{Result, SsError};
use crate::model::{Ss, Time};
use crate::tol;
use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, c64};
use linalg::LinalgError;
use std::sync::OnceLock;

/// Frequency response samples `G(jω_k)` (or `G(e^{jω_k T})`).
#[derive(Debug, Clone, PartialEq)]
pub struct FreqResponse {
    /// Frequencies in rad/s.
    pub omega: Vec<f64>,
    /// `values[k]` is the p×m complex matrix at `omega[k]`.
    pub values: Vec<Mat<c64>>,
    /// Smallest relative pivot `|u_kk| / (‖H‖_F + |s|√n)` met over the grid (1 without states):
    /// how close `sI − A` came to singularity relative to `‖A‖`. Points whose pivot was below
    /// the threshold but which are not poles were evaluated by the dense fallback.
    pub min_relative_pivot: f64,
}

/// A realization `(H, Q^T B, C Q, D)` with `H` upper Hessenberg, ready for fast evaluation of
/// `G(s)` at many points. Built once per system by [`HessenbergRealization::new`].
#[derive(Debug, Clone)]
pub struct HessenbergRealization {
    /// Upper Hessenberg `H = Qᵀ A Q` (entries below the subdiagonal are exactly zero).
    pub h: Mat<f64>,
    /// `Qᵀ B`.
    pub b: Mat<f64>,
    /// `C Q`.
    pub c: Mat<f64>,
    /// `D`.
    pub d: Mat<f64>,
    /// `‖H‖_F`, used by the singularity test.
    pub h_norm: f64,
    /// The original `A`, `B`, `C` for the dense fallback at near-singular points.
    a0: Mat<f64>,
    b0: Mat<f64>,
    c0: Mat<f64>,
    /// The poles (eigenvalues of `A`), computed at the first near-singular point; `None` when
    /// the eigenvalue computation failed (then only a non-finite dense value is a pole).
    poles: OnceLock<Option<Vec<c64>>>,
}

/// One evaluation: the value and the smallest relative pivot of the Hessenberg LU.
struct Eval {
    value: Mat<c64>,
    rel_pivot: f64,
}

impl HessenbergRealization {
    /// Reduces `A` to Hessenberg form and transforms `B` and `C` (Laub 1981).
    ///
    /// # Errors
    /// None in practice: the Householder reduction cannot fail; kept `Result` for symmetry.
    pub fn new(sys: &Ss) -> Result<HessenbergRealization> {
        let n = sys.nstates();
        let (h, q) = hessenberg(sys.a());
        let b = match &q {
            Some(q) => q.transpose() * sys.b(),
            None => sys.b().to_owned(),
        };
        let c = match &q {
            Some(q) => sys.c() * q,
            None => sys.c().to_owned(),
        };
        let h_norm = if n == 0 { 0.0 } else { h.norm_l2() };
        Ok(HessenbergRealization {
            h,
            b,
            c,
            d: sys.d().to_owned(),
            h_norm,
            a0: sys.a().to_owned(),
            b0: sys.b().to_owned(),
            c0: sys.c().to_owned(),
            poles: OnceLock::new(),
        })
    }

    /// `G(s) = C̃ (sI − H)⁻¹ B̃ + D` at a complex point `s`, or `None` when `s` is a pole to
    /// working precision. Uses this thread's reusable workspace (see [`WORKSPACE`]); at a
    /// near-singular point that is not a pole, the dense fallback (see the module docs).
    fn eval(&self, s: c64) -> Option<Eval> {
        let fast = WORKSPACE.with(|w| match w.try_borrow_mut() {
            Ok(mut buf) => self.eval_in(s, &mut buf),
            // Only reachable through re-entrancy, which `eval_in` never does; stay correct anyway.
            Err(_) => self.eval_in(s, &mut Vec::new()),
        });
        match fast {
            Ok(e) => Some(e),
            Err(rel_pivot) => self.eval_near_singular(s, rel_pivot),
        }
    }

    /// The point `s` where the Hessenberg LU met a pivot below the singularity threshold
    /// (relative pivot `rel_pivot`): `None` if `s` is within the per-pole boundary test of a
    /// pole, else the dense complex LU value (`None` if that is not finite).
    fn eval_near_singular(&self, s: c64, rel_pivot: f64) -> Option<Eval> {
        if self.is_near_pole(s) {
            return None;
        }
        let value = dense_response_parts(
            self.a0.as_ref(),
            self.b0.as_ref(),
            self.c0.as_ref(),
            self.d.as_ref(),
            s,
        );
        let finite = (0..value.ncols()).all(|j| {
            (0..value.nrows()).all(|i| value[(i, j)].re.is_finite() && value[(i, j)].im.is_finite())
        });
        finite.then_some(Eval { value, rel_pivot })
    }

    /// `true` when `|s − λ| ≤ tol::STABILITY · max(1, |λ|)` for a pole `λ` (the per-pole
    /// boundary test of [`crate::analysis::poles::is_pole_on_boundary`], centred at `s`).
    fn is_near_pole(&self, s: c64) -> bool {
        let poles = self
            .poles
            .get_or_init(|| eigenvalues(self.a0.as_ref(), "eigenvalues of A (pole test)").ok());
        match poles {
            Some(p) => p.iter().any(|&l| (s - l).norm() <= tol::STABILITY * l.norm().max(1.0)),
            None => false,
        }
    }

    /// The kernel of [`Self::eval`] on the workspace `buf` (grown as needed, never shrunk).
    ///
    /// Layout: `buf` holds the augmented matrix `W = [sI − H | B̃]` (n × (n+m)) **row-major**,
    /// row `i` at `buf[i·ld ..][..ld]` with `ld = n + m`, followed by `X` (n × m, column-major).
    /// Gaussian elimination of the subdiagonal with partial pivoting between rows `k` and
    /// `k+1` is then a swap and an axpy of two contiguous row segments, and the back
    /// substitution `U X = Y` runs dot products along contiguous rows of `U`: every inner loop
    /// is unit-stride, whereas the same row operations on a column-major matrix stride by `n`.
    /// Returns `Err(relative pivot)` when a pivot is below the singularity threshold.
    fn eval_in(&self, s: c64, buf: &mut Vec<c64>) -> std::result::Result<Eval, f64> {
        let n = self.h.nrows();
        let (p, m) = (self.d.nrows(), self.d.ncols());
        let mut value = Mat::<c64>::from_fn(p, m, |i, j| c64::new(self.d[(i, j)], 0.0));
        if n == 0 {
            return Ok(Eval { value, rel_pivot: 1.0 });
        }
        let scale = self.h_norm + s.norm() * (n as f64).sqrt();
        let tiny = tol::SINGULAR * n as f64 * scale.max(1.0);
        let rel = |piv: f64| piv / scale.max(f64::MIN_POSITIVE);
        let zero = c64::new(0.0, 0.0);
        let ld = n + m;
        let need = n * ld + n * m;
        if buf.len() < need {
            buf.resize(need, zero);
        }
        let (w, xs) = buf.split_at_mut(n * ld);
        let xs = &mut xs[..n * m];
        self.fill_augmented(s, w, ld);

        // Hessenberg LU with partial pivoting between rows k and k+1, on [M | B̃].
        for k in 0..n - 1 {
            let (head, tail) = w.split_at_mut((k + 1) * ld);
            let rk = &mut head[k * ld + k..];
            let rk1 = &mut tail[k..ld];
            if rk1[0].norm() > rk[0].norm() {
                rk.swap_with_slice(rk1);
            }
            let piv = rk[0];
            if piv.norm() <= tiny {
                return Err(rel(piv.norm()));
            }
            let l = rk1[0] / piv;
            rk1[0] = zero;
            axpy_neg(l, &rk[1..], &mut rk1[1..]);
        }
        let mut min_piv = f64::INFINITY;
        for k in 0..n {
            min_piv = min_piv.min(w[k * ld + k].norm());
        }
        if min_piv <= tiny {
            return Err(rel(min_piv));
        }

        // Back substitution U X = Y, Y = the last m columns of W, by rows of U.
        for j in 0..m {
            let x = &mut xs[j * n..(j + 1) * n];
            for i in (0..n).rev() {
                let row = &w[i * ld..(i + 1) * ld];
                let acc = row[n + j] - dot(&row[i + 1..n], &x[i + 1..n]);
                x[i] = acc / row[i];
            }
        }
        // value += C̃ X, column by column of C̃ (unit stride).
        for j in 0..m {
            let x = &xs[j * n..(j + 1) * n];
            for (k, &xk) in x.iter().enumerate() {
                let ck = self.c.col(k);
                for i in 0..p {
                    value[(i, j)] += xk * ck[i];
                }
            }
        }
        Ok(Eval { value, rel_pivot: rel(min_piv) })
    }

    /// Writes `W = [sI − H | B̃]` row-major into `w` (row stride `ld = n + m`). Only entries
    /// from the subdiagonal on are written (`W[i, j]` for `j ≥ i − 1`): the elimination never
    /// reads the others. `H` is column-major, so it is read in tiles of [`TILE`] columns, which
    /// keeps the strided reads within a few cache lines per tile.
    fn fill_augmented(&self, s: c64, w: &mut [c64], ld: usize) {
        let n = self.h.nrows();
        let m = self.b.ncols();
        for jb in (0..n).step_by(TILE) {
            let je = (jb + TILE).min(n);
            // Rows meeting columns jb..je from the subdiagonal on: i ≤ j + 1 < je + 1.
            for i in 0..(je + 1).min(n) {
                let j0 = jb.max(i.saturating_sub(1));
                let row = &mut w[i * ld..(i + 1) * ld];
                for j in j0..je {
                    row[j] = c64::new(-self.h[(i, j)], 0.0);
                }
            }
        }
        for i in 0..n {
            w[i * ld + i] += s;
            let row = &mut w[i * ld + n..(i + 1) * ld];
            for j in 0..m {
                row[j] = c64::new(self.b[(i, j)], 0.0);
            }
        }
    }

    /// `G(s)` at a complex point.
    ///
    /// # Errors
    /// [`SsError::PoleAt`] when `s` is a pole to working precision: the Hessenberg LU is
    /// near-singular and `|s − λ| ≤ tol::STABILITY · max(1, |λ|)` for a pole `λ`, or the dense
    /// fallback is not finite (see the module docs).
    pub fn evaluate(&self, s: c64) -> Result<Mat<c64>> {
        self.eval(s).map(|e| e.value).ok_or_else(|| SsError::PoleAt { point: format!("s = {s}") })
    }
}

/// `G(s) = C(sI − A)⁻¹B + D` by a dense complex LU with partial pivoting (`O(n³)` per point).
/// The fallback where the Hessenberg LU of [`HessenbergRealization`] is near-singular at a
/// point that is not a pole, and the independent reference of the unit tests; entries are
/// non-finite when `sI − A` is exactly singular. (The fallback itself calls
/// `dense_response_parts` on the matrices kept by the realization.)
#[cfg(test)]
pub(crate) fn dense_response(sys: &Ss, s: c64) -> Mat<c64> {
    dense_response_parts(sys.a(), sys.b(), sys.c(), sys.d(), s)
}

/// `dense_response` on the matrices `(A, B, C, D)` (consistent sizes).
fn dense_response_parts(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    s: c64,
) -> Mat<c64> {
    let n = a.nrows();
    let cplx = |m: MatRef<'_, f64>| {
        Mat::<c64>::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0))
    };
    let mut si_a = Mat::<c64>::from_fn(n, n, |i, j| c64::new(-a[(i, j)], 0.0));
    for i in 0..n {
        si_a[(i, i)] += s;
    }
    let x = si_a.partial_piv_lu().solve(cplx(b));
    cplx(c) * x + cplx(d)
}

/// Householder reduction `A = Q H Qᵀ` via faer; `Q` is `None` when it is the identity (n ≤ 2).
fn hessenberg(a: faer::MatRef<'_, f64>) -> (Mat<f64>, Option<Mat<f64>>) {
    use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
    use faer::linalg::{
        evd::hessenberg as hb, householder, qr::no_pivoting::factor::recommended_block_size,
    };
    let n = a.nrows();
    if n <= 2 {
        return (a.to_owned(), None);
    }
    let par = faer::get_global_parallelism();
    let bs = recommended_block_size::<f64>(n - 1, n - 1);
    let req = StackReq::any_of(&[
        hb::hessenberg_in_place_scratch::<f64>(n, bs, par, Default::default()),
        householder::apply_block_householder_sequence_on_the_right_in_place_scratch::<f64>(
            n - 1,
            bs,
            n,
        ),
    ]);
    let mut buf = MemBuffer::new(req);
    let mut h = a.to_owned();
    let mut hh = Mat::<f64>::zeros(bs, n - 1);
    hb::hessenberg_in_place(
        h.as_mut(),
        hh.as_mut(),
        par,
        MemStack::new(&mut buf),
        Default::default(),
    );
    let mut q = Mat::<f64>::identity(n, n);
    householder::apply_block_householder_sequence_on_the_right_in_place_with_conj(
        h.submatrix(1, 0, n - 1, n - 1),
        hh.as_ref(),
        faer::Conj::No,
        q.submatrix_mut(1, 1, n - 1, n - 1),
        par,
        MemStack::new(&mut buf),
    );
    for j in 0..n {
        for i in j + 2..n {
            h[(i, j)] = 0.0;
        }
    }
    (h, Some(q))
}

/// Columns of `H` per tile when [`HessenbergRealization`] copies it into the row-major
/// workspace (8 `f64` = one 64-byte cache line per column; 16 columns keep a tile's reads in
/// 16 lines).
const TILE: usize = 16;

thread_local! {
    /// Per-thread workspace of the frequency-response kernel, reused across points so that an
    /// evaluation allocates only its `p × m` result. It keeps the largest size met on this
    /// thread: `n·(n + 2m)` complex numbers.
    static WORKSPACE: std::cell::RefCell<Vec<c64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// `y ← y − l·x` on complex slices of equal length, in real arithmetic so it vectorises.
#[inline]
fn axpy_neg(l: c64, x: &[c64], y: &mut [c64]) {
    let (lr, li) = (l.re, l.im);
    for (yk, xk) in y.iter_mut().zip(x) {
        let (xr, xi) = (xk.re, xk.im);
        yk.re -= lr * xr - li * xi;
        yk.im -= lr * xi + li * xr;
    }
}

/// `Σ aₖ bₖ` (no conjugation), with four independent accumulators to break the add chain.
#[inline]
fn dot(a: &[c64], b: &[c64]) -> c64 {
    let mut acc = [0.0_f64; 8];
    let (ac, ar) = (a.chunks_exact(4), a.chunks_exact(4).remainder());
    let br = b.chunks_exact(4).remainder();
    for (x, y) in ac.zip(b.chunks_exact(4)) {
        for t in 0..4 {
            acc[2 * t] += x[t].re * y[t].re - x[t].im * y[t].im;
            acc[2 * t + 1] += x[t].re * y[t].im + x[t].im * y[t].re;
        }
    }
    let (mut re, mut im) = (acc[0] + acc[2] + acc[4] + acc[6], acc[1] + acc[3] + acc[5] + acc[7]);
    for (x, y) in ar.iter().zip(br) {
        re += x.re * y.re - x.im * y.im;
        im += x.re * y.im + x.im * y.re;
    }
    c64::new(re, im)
}

/// The evaluation point of frequency `w` (rad/s) in the model's time domain.
fn point(time: Time, w: f64) -> c64 {
    match time {
        Time::Continuous => c64::new(0.0, w),
        Time::Discrete { ts } => c64::new((w * ts).cos(), (w * ts).sin()),
    }
}

fn point_name(time: Time, w: f64) -> String {
    match time {
        Time::Continuous => format!("ω = {w} rad/s (s = {w}j)"),
        Time::Discrete { ts } => format!("ω = {w} rad/s (z = exp(j·{w}·{ts}))"),
    }
}

/// Frequency response `G(jω)` (continuous) or `G(e^{jωT})` (discrete) on a grid.
///
/// # Arguments
/// * `sys` — the model (n states, m inputs, p outputs).
/// * `omega` — frequencies in rad/s (any order, finite; negative values are allowed).
///
/// # Errors
/// * [`SsError::InvalidArgument`] for a non-finite frequency.
/// * [`SsError::PoleAt`] naming the frequency when a grid point is a pole.
///
/// # Method
/// Laub (1981): one Hessenberg reduction, then `O(n²m)` per point; see the module docs.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, freq::freqresp};
/// // G(s) = 1/(s + 1) at ω = 1: 1/(1 + j) = 0.5 − 0.5j.
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
/// let r = freqresp(&g, &[1.0]).unwrap();
/// assert!((r.values[0][(0, 0)].re - 0.5).abs() < 1e-15 && (r.values[0][(0, 0)].im + 0.5).abs() < 1e-15);
/// ```
pub fn freqresp(sys: &Ss, omega: &[f64]) -> Result<FreqResponse> {
    if let Some((k, w)) = omega.iter().enumerate().find(|(_, w)| !w.is_finite()) {
        return Err(SsError::InvalidArgument(format!(
            "frequency {k} of the grid is not finite: {w}"
        )));
    }
    let hr = HessenbergRealization::new(sys)?;
    let mut values = Vec::with_capacity(omega.len());
    let mut min_rel = 1.0_f64;
    for &w in omega {
        let e = hr
            .eval(point(sys.time(), w))
            .ok_or_else(|| SsError::PoleAt { point: point_name(sys.time(), w) })?;
        min_rel = min_rel.min(e.rel_pivot);
        values.push(e.value);
    }
    Ok(FreqResponse { omega: omega.to_vec(), values, min_relative_pivot: min_rel })
}

/// `G(s)` at one complex point `s` (the Laplace or `z` variable, as the model's time domain).
///
/// # Errors
/// [`SsError::InvalidArgument`] for a non-finite `s`; [`SsError::PoleAt`] when `s` is a pole.
pub fn evalfr(sys: &Ss, s: c64) -> Result<Mat<c64>> {
    if !(s.re.is_finite() && s.im.is_finite()) {
        return Err(SsError::InvalidArgument(format!("evaluation point {s} is not finite")));
    }
    HessenbergRealization::new(sys)?.evaluate(s)
}

/// Singular values of `G(jω)` at each grid point, largest first (`sigma[k][i] = σ_i(G(jω_k))`,
/// `min(p, m)` values per point).
///
/// # Errors
/// As [`freqresp`], plus [`SsError::Linalg`] if an SVD fails.
pub fn sigma(sys: &Ss, omega: &[f64]) -> Result<Vec<Vec<f64>>> {
    let r = freqresp(sys, omega)?;
    let (p, m) = (sys.noutputs(), sys.ninputs());
    r.values
        .iter()
        .map(|g| {
            if p == 0 || m == 0 {
                return Ok(Vec::new());
            }
            let mut s = g.singular_values().map_err(|_| {
                SsError::from(LinalgError::NoConvergence { what: "SVD (sigma)", iterations: 0 })
            })?;
            s.sort_by(|a, b| b.total_cmp(a));
            Ok(s)
        })
        .collect()
}

/// `n` points logarithmically spaced from `10^a` to `10^b` inclusive (`n = 1` gives `10^a`).
pub fn logspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![10f64.powf(a)],
        _ => (0..n).map(|k| 10f64.powf(a + (b - a) * k as f64 / (n - 1) as f64)).collect(),
    }
}

/// An automatic frequency grid: from a decade below the smallest to a decade above the
/// largest nonzero pole/zero magnitude (capped at the Nyquist frequency `π/T` for discrete
/// models), `points_per_decade` log-spaced points, plus each pole's natural frequency `|λ|`
/// and damped frequency `|Im λ|` so that resonance peaks are sampled. Sorted, without
/// duplicates. Without nonzero poles or zeros the grid spans `[0.1, 10]` rad/s.
///
/// For a discrete model the poles and zeros are mapped to continuous frequencies by
/// `|ln z| / T`.
///
/// # Errors
/// [`SsError::InvalidArgument`] when `points_per_decade` is 0; errors of
/// [`poles`](crate::analysis::poles()) and [`zeros`](crate::analysis::zeros()).
pub fn frequency_grid(sys: &Ss, points_per_decade: usize) -> Result<Vec<f64>> {
    if points_per_decade == 0 {
        return Err(SsError::InvalidArgument(
            "frequency grid needs at least one point per decade".into(),
        ));
    }
    let to_cont = |z: c64| -> c64 {
        match sys.time() {
            Time::Continuous => z,
            Time::Discrete { ts } => c64::new(z.norm().ln(), z.im.atan2(z.re)) / ts,
        }
    };
    let p: Vec<c64> = poles(sys)?.into_iter().map(to_cont).collect();
    let z: Vec<c64> = zeros(sys)?.into_iter().map(to_cont).collect();
    let mags: Vec<f64> =
        p.iter().chain(z.iter()).map(|x| x.norm()).filter(|x| x.is_finite() && *x > 0.0).collect();
    let (mut lo, mut hi) =
        mags.iter().fold((f64::INFINITY, 0.0_f64), |(l, h), &x| (l.min(x), h.max(x)));
    if mags.is_empty() {
        (lo, hi) = (1.0, 1.0);
    }
    let (mut a, mut b) = ((lo.log10() - 1.0).floor(), (hi.log10() + 1.0).ceil());
    let nyquist = match sys.time() {
        Time::Discrete { ts } => Some(std::f64::consts::PI / ts),
        Time::Continuous => None,
    };
    if let Some(ny) = nyquist {
        b = b.min(ny.log10());
        a = a.min(b - 1.0);
    }
    let n = ((b - a) * points_per_decade as f64).ceil() as usize + 1;
    let mut grid = logspace(a, b, n);
    if let Some(ny) = nyquist {
        grid.push(ny);
    }
    for x in &p {
        for w in [x.norm(), x.im.abs()] {
            let inside = nyquist.is_none_or(|ny| w <= ny);
            if w > 0.0 && w.is_finite() && inside {
                grid.push(w);
            }
        }
    }
    grid.sort_by(f64::total_cmp);
    grid.dedup();
    Ok(grid)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, rng};

    /// Dense reference: C (sI − A)⁻¹ B + D with a complex LU.
    fn dense(sys: &Ss, s: c64) -> Mat<c64> {
        dense_response(sys, s)
    }

    fn max_diff(a: &Mat<c64>, b: &Mat<c64>) -> f64 {
        let mut d = 0.0_f64;
        for j in 0..a.ncols() {
            for i in 0..a.nrows() {
                d = d.max((a[(i, j)] - b[(i, j)]).norm());
            }
        }
        d
    }

    #[test]
    fn second_order_magnitude() {
        // G(s) = wn²/(s² + 2ζ wn s + wn²) at ω = wn: |G| = 1/(2ζ), phase −90°.
        let (z, wn) = (0.1, 3.0);
        let g = Ss::new(
            mat![[0.0, 1.0], [-wn * wn, -2.0 * z * wn]],
            mat![[0.0], [1.0]],
            mat![[wn * wn, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        let r = freqresp(&g, &[wn]).unwrap();
        let v = r.values[0][(0, 0)];
        assert!((v.norm() - 1.0 / (2.0 * z)).abs() < 1e-12 && v.re.abs() < 1e-12 && v.im < 0.0);
    }

    #[test]
    fn discrete_point_and_pole_error() {
        // Integrator z/(z−1)... here 1/(z − 0.5) at ω = 0: 1/(1 − 0.5) = 2.
        let g = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        let r = freqresp(&g, &[0.0, std::f64::consts::PI / 0.1]).unwrap();
        assert!((r.values[0][(0, 0)].re - 2.0).abs() < 1e-14);
        assert!((r.values[1][(0, 0)].re + 1.0 / 1.5).abs() < 1e-14);
        // Undamped oscillator: pole at ω = 2.
        let g = Ss::new(
            mat![[0.0, 1.0, 0.0], [-4.0, 0.0, 0.0], [1.0, 0.0, -1.0]],
            mat![[0.0], [1.0], [0.0]],
            mat![[0.0, 0.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        match freqresp(&g, &[1.0, 2.0]) {
            Err(SsError::PoleAt { point }) => assert!(point.contains("ω = 2"), "{point}"),
            other => panic!("expected PoleAt, got {other:?}"),
        }
        assert!(matches!(freqresp(&g, &[f64::NAN]), Err(SsError::InvalidArgument(_))));
        assert!(evalfr(&g, c64::new(0.0, 2.0)).is_err());
    }

    #[test]
    fn sigma_and_grids() {
        let g = Ss::new(
            mat![[-1.0, 0.0], [0.0, -10.0]],
            mat![[1.0, 0.0], [0.0, 10.0]],
            mat![[1.0, 0.0], [0.0, 1.0]],
            mat![[0.0, 0.0], [0.0, 0.0]],
        )
        .unwrap();
        let s = sigma(&g, &[0.0]).unwrap();
        assert!((s[0][0] - 1.0).abs() < 1e-14 && (s[0][1] - 1.0).abs() < 1e-14);
        let s = sigma(&g, &[10.0]).unwrap();
        assert!(
            (s[0][0] - 1.0 / 2f64.sqrt()).abs() < 1e-14
                && (s[0][1] - 1.0 / 101f64.sqrt()).abs() < 1e-14
        );
        let l = logspace(-1.0, 2.0, 4);
        assert!(l.iter().zip([0.1, 1.0, 10.0, 100.0]).all(|(a, b)| (a - b).abs() < 1e-12 * b));
        let grid = frequency_grid(&g, 10).unwrap();
        assert!(
            grid[0] <= 0.1
                && *grid.last().unwrap() >= 100.0
                && grid.windows(2).all(|w| w[0] < w[1])
        );
        assert!(grid.contains(&1.0) && grid.contains(&10.0));
        let gd = Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.1).unwrap();
        let grid = frequency_grid(&gd, 10).unwrap();
        assert!((grid.last().unwrap() - std::f64::consts::PI / 0.1).abs() < 1e-12);
    }

    /// Sizes across the copy tile (16) up to n = 200, continuous and discrete, and the per-thread
    /// workspace reused from a large system to a smaller one with more inputs: the Hessenberg
    /// kernel agrees with the dense complex LU solve.
    #[test]
    fn hessenberg_equals_dense_across_tile_sizes() {
        for (n, m, p) in [
            (200, 2, 2),
            (1, 1, 1),
            (2, 3, 1),
            (3, 1, 2),
            (15, 2, 3),
            (16, 1, 1),
            (17, 4, 2),
            (33, 5, 3),
        ] {
            let mut r = rng(n as u64 + 7);
            let a = random_mat(&mut r, n, n);
            let g = Ss::new(
                a,
                random_mat(&mut r, n, m),
                random_mat(&mut r, p, n),
                random_mat(&mut r, p, m),
            )
            .unwrap();
            let hr = HessenbergRealization::new(&g).unwrap();
            for s in [c64::new(0.0, 0.37), c64::new(0.0, 41.0), c64::new(-0.2, 3.0)] {
                let want = dense(&g, s);
                let got = hr.evaluate(s).unwrap();
                let scale = 1.0 + want.norm_l2();
                assert!(max_diff(&got, &want) <= 1e-10 * scale, "n = {n}, s = {s}");
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// The Hessenberg path agrees with the dense solve.
        #[test]
        fn hessenberg_equals_dense(seed in any::<u64>(), n in 0usize..12, m in 1usize..4, p in 1usize..4, disc in any::<bool>()) {
            let mut r = rng(seed);
            let (a, b, c, d) = (random_mat(&mut r, n, n), random_mat(&mut r, n, m), random_mat(&mut r, p, n), random_mat(&mut r, p, m));
            let g = if disc { Ss::new_discrete(a, b, c, d, 0.05).unwrap() } else { Ss::new(a, b, c, d).unwrap() };
            let w = [0.013, 0.7, 1.9, 25.0, 300.0];
            let fr = freqresp(&g, &w).unwrap();
            for (k, &wk) in w.iter().enumerate() {
                let want = dense(&g, point(g.time(), wk));
                let scale = 1.0 + want.norm_l2();
                prop_assert!(max_diff(&fr.values[k], &want) <= 1e-9 * scale, "ω = {wk}");
            }
        }
    }
}
