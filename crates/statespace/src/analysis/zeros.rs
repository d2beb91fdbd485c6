//! Transmission (invariant) zeros of a state-space model: the finite values `λ` where the
//! Rosenbrock system pencil loses rank,
//!
//! $$ S(\lambda) = \begin{bmatrix} A - \lambda I & B \\ C & D \end{bmatrix}, \qquad
//!    \operatorname{rank} S(z) < \operatorname{normal\ rank} S. $$
//!
//! Method: Emami-Naeini & Van Dooren, "Computation of zeros of linear multivariable systems",
//! *Automatica* 18(4):415–430, 1982 (the algorithm behind SLICOT `AB08ND`). Orthogonal row
//! compressions of `D` and column compressions of the part of `C` that `D` does not reach
//! remove, step by step, blocks of the pencil without finite zeros, until `D` has full row rank;
//! the same reduction on the dual system then makes `D` square and invertible. A last orthogonal
//! column compression `[C_f D_f] Z = [0 D̃]` leaves a regular `n_f × n_f` pencil
//! `A_z − λ B_z` whose finite generalized eigenvalues (faer's QZ) are the zeros. Every step is
//! orthogonal or a deletion of a block with constant invertible part, so finite zeros and their
//! multiplicities are preserved and non-square or rank-deficient systems need no special case.
//!
//! The invariant zeros of a non-minimal realization include its decoupling zeros
//! (uncontrollable/unobservable modes), as in MATLAB's `tzero` and SLICOT.

use crate::analysis::poles::frob;
use crate::error::Result;
use crate::model::Ss;
use crate::tol;
use faer::{Mat, MatRef, c64};
use linalg::LinalgError;

/// Transmission zeros with the facts of the reduction.
#[derive(Debug, Clone, PartialEq)]
pub struct Zeros {
    /// The finite zeros (with multiplicity), complex pairs adjacent.
    pub zeros: Vec<c64>,
    /// Normal rank of the transfer matrix `G(s)` (the size of the final invertible `D_f`).
    pub normal_rank: usize,
    /// Order `n_f` of the reduced regular pencil (number of finite generalized eigenvalues
    /// before infinite ones were dropped).
    pub reduced_order: usize,
    /// Number of generalized eigenvalues dropped as infinite (0 in exact arithmetic).
    pub dropped_infinite: usize,
    /// Rank tolerance used: `tol::ZEROS_RANK · max(n+p, n+m) · ‖[A B; C D]‖_F`.
    pub rank_tol: f64,
}

/// SVD pieces of `m`: (U, singular values, V), rank by `tol`. Empty dimensions give rank 0
/// and identity factors.
struct Svd {
    u: Mat<f64>,
    v: Mat<f64>,
    rank: usize,
}

fn svd(m: MatRef<'_, f64>, tol: f64) -> Result<Svd> {
    let (r, c) = (m.nrows(), m.ncols());
    if r == 0 || c == 0 {
        return Ok(Svd { u: Mat::identity(r, r), v: Mat::identity(c, c), rank: 0 });
    }
    let s = m
        .svd()
        .map_err(|_| LinalgError::NoConvergence { what: "SVD (zero reduction)", iterations: 0 })?;
    let sv = s.S().column_vector();
    let rank = (0..r.min(c)).filter(|&i| sv[i] > tol).count();
    Ok(Svd { u: s.U().to_owned(), v: s.V().to_owned(), rank })
}

/// Columns `[rank..] ++ [..rank]` of an orthogonal factor: null-space directions first.
fn null_first(q: &Mat<f64>, rank: usize) -> Mat<f64> {
    let k = q.ncols();
    Mat::from_fn(
        q.nrows(),
        k,
        |i, j| if j < k - rank { q[(i, rank + j)] } else { q[(i, j - (k - rank))] },
    )
}

/// Stacks `top` over `bottom` (same column count).
fn vstack(top: MatRef<'_, f64>, bottom: MatRef<'_, f64>) -> Mat<f64> {
    let r = top.nrows();
    Mat::from_fn(r + bottom.nrows(), top.ncols(), |i, j| {
        if i < r { top[(i, j)] } else { bottom[(i - r, j)] }
    })
}

/// Reduced system `(A, B, C, D)` as owned matrices.
struct Quad {
    a: Mat<f64>,
    b: Mat<f64>,
    c: Mat<f64>,
    d: Mat<f64>,
}

impl Quad {
    fn dual(self) -> Quad {
        Quad {
            a: self.a.transpose().to_owned(),
            b: self.c.transpose().to_owned(),
            c: self.b.transpose().to_owned(),
            d: self.d.transpose().to_owned(),
        }
    }
}

/// One pass of Emami-Naeini & Van Dooren: reduces until `D` has full row rank, preserving the
/// finite zeros of the pencil.
fn reduce(mut q: Quad, tol: f64) -> Result<Quad> {
    loop {
        let (n, p) = (q.a.nrows(), q.c.nrows());
        if p == 0 {
            return Ok(q);
        }
        // Row compression of D: U'ᵀD = [0; D̄], D̄ with full row rank ρ.
        let sd = svd(q.d.as_ref(), tol)?;
        let rho = sd.rank;
        if rho == p {
            return Ok(q);
        }
        let u = null_first(&sd.u, rho);
        let ct = u.transpose() * &q.c;
        let dt = u.transpose() * &q.d;
        let z = p - rho;
        let c1 = ct.subrows(0, z);
        let c2 = ct.subrows(z, rho);
        let dbar = dt.subrows(z, rho).to_owned();
        // Column compression of C1: C1 V' = [0, C̄1], C̄1 with full column rank τ.
        let sc = svd(c1, tol)?;
        let tau = sc.rank;
        if tau == 0 {
            // The rows [C1 0] vanish: delete them; D̄ has full row rank.
            q.c = c2.to_owned();
            q.d = dbar;
            return Ok(q);
        }
        let v = null_first(&sc.v, tau);
        let at = v.transpose() * &q.a * &v;
        let bt = v.transpose() * &q.b;
        let c2v = c2 * &v;
        let k = n - tau;
        // The τ rows [0 Y 0] (Y invertible) and the τ state columns they cover form a block
        // without finite zeros: delete them.
        q = Quad {
            a: at.submatrix(0, 0, k, k).to_owned(),
            b: bt.subrows(0, k).to_owned(),
            c: vstack(at.submatrix(k, 0, tau, k), c2v.subcols(0, k)),
            d: vstack(bt.subrows(k, tau), dbar.as_ref()),
        };
    }
}

/// Generalized eigenvalue pairs `(α, β)` of a real pencil `(A, B)`, `λ = α/β`, by faer's
/// complex QZ without eigenvectors.
///
/// The complex QZ is used on purpose: faer 0.24's real QZ returns inconsistent `β` for the
/// second member of a complex pair when eigenvectors are not requested, and its
/// `gevd_scratch` does not count the final normalization pass for small `n` (so the workspace
/// here is sized for both).
fn generalized_eigenvalues(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Result<Vec<(c64, c64)>> {
    use faer::diag::Diag;
    use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
    use faer::linalg::{evd::ComputeEigenvectors, gevd, temp_mat_scratch};
    let n = a.nrows();
    let par = faer::get_global_parallelism();
    let req = StackReq::any_of(&[
        gevd::gevd_scratch::<c64>(
            n,
            ComputeEigenvectors::No,
            ComputeEigenvectors::No,
            par,
            Default::default(),
        ),
        temp_mat_scratch::<c64>(n, 2).array(4),
    ]);
    let mut buf = MemBuffer::new(req);
    let mut aa = Mat::<c64>::from_fn(n, n, |i, j| c64::new(a[(i, j)], 0.0));
    let mut bb = Mat::<c64>::from_fn(n, n, |i, j| c64::new(b[(i, j)], 0.0));
    let (mut alpha, mut beta) = (Diag::<c64>::zeros(n), Diag::<c64>::zeros(n));
    gevd::gevd_cplx(
        aa.as_mut(),
        bb.as_mut(),
        alpha.as_mut(),
        beta.as_mut(),
        None,
        None,
        par,
        MemStack::new(&mut buf),
        Default::default(),
    )
    .map_err(|_| LinalgError::NoConvergence { what: "QZ (zero pencil)", iterations: 0 })?;
    Ok((0..n).map(|i| (alpha.column_vector()[i], beta.column_vector()[i])).collect())
}

/// Transmission zeros with diagnostics. See the module documentation for the method.
///
/// # Tolerances
/// Rank decisions use `tol::ZEROS_RANK · max(n+p, n+m) · ‖[A B; C D]‖_F`; generalized
/// eigenvalues with `|β| ≤ tol::INFINITE_EIGENVALUE · n_f · max(1, ‖B_z‖_F)` are infinite.
///
/// # Errors
/// [`crate::SsError::Linalg`] (`NoConvergence`) if an SVD or the QZ iteration fails.
///
/// # Method
/// Emami-Naeini & Van Dooren (1982), SLICOT `AB08ND`; see the module documentation.
#[doc(alias = "tzero")]
pub fn transmission_zeros(sys: &Ss) -> Result<Zeros> {
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    let norm = {
        let (a, b, c, d) = (frob(sys.a()), frob(sys.b()), frob(sys.c()), frob(sys.d()));
        (a * a + b * b + c * c + d * d).sqrt()
    };
    let rank_tol = tol::ZEROS_RANK * ((n + p).max(n + m) as f64) * norm;
    let q = Quad {
        a: sys.a().to_owned(),
        b: sys.b().to_owned(),
        c: sys.c().to_owned(),
        d: sys.d().to_owned(),
    };
    let q = reduce(q, rank_tol)?;
    let q = reduce(q.dual(), rank_tol)?.dual();
    let (nf, mf) = (q.a.nrows(), q.b.ncols());
    // [C_f D_f] Z = [0, D̃]: null-space directions of [C_f D_f] first.
    let cd =
        Mat::from_fn(
            q.c.nrows(),
            nf + mf,
            |i, j| if j < nf { q.c[(i, j)] } else { q.d[(i, j - nf)] },
        );
    let s = svd(cd.as_ref(), rank_tol)?;
    let normal_rank = s.rank;
    let zmat = null_first(&s.v, s.rank);
    let k = nf + mf - s.rank; // columns of the remaining pencil (= nf when D_f is invertible)
    let ab = Mat::from_fn(nf, nf + mf, |i, j| if j < nf { q.a[(i, j)] } else { q.b[(i, j - nf)] });
    let az = (&ab * zmat.subcols(0, k)).to_owned();
    let bz = zmat.submatrix(0, 0, nf, k).to_owned();
    let mut zeros = Vec::new();
    let mut dropped = 0;
    if nf > 0 && k == nf {
        let inf_tol = tol::INFINITE_EIGENVALUE * nf as f64 * frob(bz.as_ref()).max(1.0);
        for (alpha, beta) in generalized_eigenvalues(az.as_ref(), bz.as_ref())? {
            if beta.norm() <= inf_tol {
                dropped += 1;
            } else {
                zeros.push(alpha / beta);
            }
        }
    }
    Ok(Zeros { zeros, normal_rank, reduced_order: nf, dropped_infinite: dropped, rank_tol })
}

/// Transmission (invariant) zeros of the model: the finite zeros of the Rosenbrock pencil
/// `[[A − λI, B], [C, D]]`, for square and non-square systems.
///
/// # Errors
/// As [`transmission_zeros`].
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, analysis::zeros};
/// // G(s) = (s + 2)/(s + 1) = 1 + 1/(s + 1).
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[1.0]]).unwrap();
/// let z = zeros(&g).unwrap();
/// assert!(z.len() == 1 && (z[0].re + 2.0).abs() < 1e-12);
/// ```
pub fn zeros(sys: &Ss) -> Result<Vec<c64>> {
    Ok(transmission_zeros(sys)?.zeros)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, rng};

    /// Every element of `want` is matched by a distinct element of `got` within `tol`.
    fn assert_same_set(got: &[c64], want: &[c64], tol: f64) {
        assert_eq!(got.len(), want.len(), "got {got:?}, want {want:?}");
        let mut used = vec![false; got.len()];
        for w in want {
            let best = (0..got.len())
                .filter(|&i| !used[i])
                .min_by(|&i, &j| (got[i] - w).norm().total_cmp(&(got[j] - w).norm()))
                .unwrap();
            assert!(
                (got[best] - w).norm() <= tol * w.norm().max(1.0),
                "zero {w} not found in {got:?}"
            );
            used[best] = true;
        }
    }

    fn re(v: &[f64]) -> Vec<c64> {
        v.iter().map(|&x| c64::new(x, 0.0)).collect()
    }

    #[test]
    fn siso_zero_and_no_zero() {
        // G(s) = (s+2)/((s+1)(s+3)): controllable canonical form.
        let g = Ss::new(
            mat![[0.0, 1.0], [-3.0, -4.0]],
            mat![[0.0], [1.0]],
            mat![[2.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert_same_set(&zeros(&g).unwrap(), &re(&[-2.0]), 1e-10);
        // 1/((s+1)(s+2)): no finite zeros.
        let g = Ss::new(
            mat![[0.0, 1.0], [-2.0, -3.0]],
            mat![[0.0], [1.0]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert!(zeros(&g).unwrap().is_empty());
        // Static gain: no zeros, full normal rank.
        let z = transmission_zeros(&Ss::gain(mat![[2.0, 0.0], [0.0, 3.0]])).unwrap();
        assert!(z.zeros.is_empty() && z.normal_rank == 2);
    }

    #[test]
    fn mimo_known_rhp_zero() {
        // Skogestad & Postlethwaite: G(s) = 1/(s+2) [[s−1, 4], [4.5, 2(s−1)]], zero at s = 4
        // (the candidate −2 cancels with the pole). Minimal realization of order 1.
        let g = Ss::new(
            mat![[-2.0]],
            mat![[-3.0, 4.0]],
            mat![[1.0], [-1.5]],
            mat![[1.0, 0.0], [0.0, 2.0]],
        )
        .unwrap();
        let z = transmission_zeros(&g).unwrap();
        assert_same_set(&z.zeros, &re(&[4.0]), 1e-10);
        assert_eq!(z.normal_rank, 2);
        // The non-minimal realization A = −2I has the decoupling zero −2 as well.
        let g = Ss::new(
            mat![[-2.0, 0.0], [0.0, -2.0]],
            mat![[1.0, 0.0], [0.0, 1.0]],
            mat![[-3.0, 4.0], [4.5, -6.0]],
            mat![[1.0, 0.0], [0.0, 2.0]],
        )
        .unwrap();
        assert_same_set(&zeros(&g).unwrap(), &re(&[4.0, -2.0]), 1e-10);
    }

    #[test]
    fn non_square_systems() {
        let a = mat![[-2.0, 0.0], [0.0, -3.0]];
        // Tall: both outputs (2s+5)/((s+2)(s+3)) → zero −2.5.
        let g = Ss::new(
            a.clone(),
            mat![[1.0], [1.0]],
            mat![[1.0, 1.0], [2.0, 2.0]],
            mat![[0.0], [0.0]],
        )
        .unwrap();
        let z = transmission_zeros(&g).unwrap();
        assert_same_set(&z.zeros, &re(&[-2.5]), 1e-10);
        assert_eq!(z.normal_rank, 1);
        // Tall with D ≠ 0 in the second output: the outputs share no zero.
        let g = Ss::new(
            a.clone(),
            mat![[1.0], [1.0]],
            mat![[1.0, 1.0], [1.0, 1.0]],
            mat![[0.0], [1.0]],
        )
        .unwrap();
        assert!(zeros(&g).unwrap().is_empty());
        // Wide (dual of the first): same zero.
        let g =
            Ss::new(a, mat![[1.0, 2.0], [1.0, 2.0]], mat![[1.0, 1.0]], mat![[0.0, 0.0]]).unwrap();
        assert_same_set(&zeros(&g).unwrap(), &re(&[-2.5]), 1e-10);
    }

    #[test]
    fn uncontrollable_mode_is_a_zero() {
        // Mode −5 is not driven by u: input-decoupling zero.
        let g = Ss::new(
            mat![[-1.0, 0.0], [0.0, -5.0]],
            mat![[1.0], [0.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert_same_set(&zeros(&g).unwrap(), &re(&[-5.0]), 1e-10);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Square with invertible D: zeros = λ(A − B D⁻¹ C).
        #[test]
        fn square_invertible_d(seed in any::<u64>(), n in 1usize..7, m in 1usize..4) {
            let mut r = rng(seed);
            let a = random_mat(&mut r, n, n);
            let b = random_mat(&mut r, n, m);
            let c = random_mat(&mut r, m, n);
            let mut d = random_mat(&mut r, m, m);
            for i in 0..m { d[(i, i)] += 3.0; }
            let want = (&a - &b * faer::linalg::solvers::DenseSolveCore::inverse(&d.partial_piv_lu()) * &c).eigenvalues().unwrap();
            let g = Ss::new(a, b, c, d).unwrap();
            assert_same_set(&zeros(&g).unwrap(), &want, 1e-7);
        }

        /// Generic tall systems (p > m) have no zeros; each zero of a generic square strictly
        /// proper system makes the pencil singular, and there are at most n − m of them.
        #[test]
        fn generic_structure(seed in any::<u64>(), n in 1usize..7) {
            let mut r = rng(seed);
            let a = random_mat(&mut r, n, n);
            let g = Ss::new(a.clone(), random_mat(&mut r, n, 1), random_mat(&mut r, 2, n), random_mat(&mut r, 2, 1)).unwrap();
            prop_assert!(zeros(&g).unwrap().is_empty());
            let (b, c) = (random_mat(&mut r, n, 1), random_mat(&mut r, 1, n));
            let g = Ss::new(a.clone(), b.clone(), c.clone(), Mat::zeros(1, 1)).unwrap();
            let z = zeros(&g).unwrap();
            prop_assert!(z.len() < n);
            for s in &z {
                let pencil = Mat::<c64>::from_fn(n + 1, n + 1, |i, j| match (i < n, j < n) {
                    (true, true) => c64::new(a[(i, j)], 0.0) - if i == j { *s } else { c64::new(0.0, 0.0) },
                    (true, false) => c64::new(b[(i, 0)], 0.0),
                    (false, true) => c64::new(c[(0, j)], 0.0),
                    (false, false) => c64::new(0.0, 0.0),
                });
                let sv = pencil.singular_values().unwrap();
                let smin = sv.iter().cloned().fold(f64::INFINITY, f64::min);
                prop_assert!(smin <= 1e-6 * sv[0] * s.norm().max(1.0), "σ_min = {smin} at {s}");
            }
        }
    }
}
