//! Controllability and observability: the Kalman matrices and the Popov–Belevitch–Hautus
//! (PBH) rank tests
//!
//! $$ \operatorname{rank}\,[A - \lambda I,\; B] = n \quad\text{and}\quad
//!    \operatorname{rank}\begin{bmatrix} A - \lambda I \\ C \end{bmatrix} = n
//!    \quad\text{for every eigenvalue } \lambda \text{ of } A. $$
//!
//! Method: Hautus, "Controllability and observability conditions of linear autonomous
//! systems", *Indag. Math.* 31 (1969); see also Kailath, *Linear Systems* (1980), §2.4. The
//! rank at each computed eigenvalue is decided from the smallest singular value of the
//! complex matrix (faer's SVD), which, unlike the rank of the Kalman matrix
//! `[B AB … Aⁿ⁻¹B]`, does not suffer from the growth of the powers of `A`. Stabilizability and
//! detectability apply the same test only to the modes that are not stable.
//!
//! The test is invariant under a state similarity, so it is carried out on the pair after the
//! diagonal equilibration of SLICOT `TB01ID` (Parlett–Reinsch sweeps on `[A B]`, powers of 2,
//! exact; `crate::minreal`), after the states that are exactly uncontrollable by structure
//! (a zero row of `[A B]` off the diagonal) have been isolated by permutation as in LAPACK
//! `dgebal` (Parlett & Reinsch, *Numer. Math.* 13, 1969): both the eigenvalues (QR on the
//! equilibrated `A`, whose error is `ε·‖A_s‖·κ(λ)` instead of `ε·‖A‖·κ(λ)`) and the rank
//! tolerance (relative to
//! `‖[A_s B_s]‖_F`) are taken on the equilibrated blocks. Without this, a plant whose states
//! are scaled by 10⁶–10⁹ (the D-scaled plants of D-K iteration, dkit issues #4/#8) has a slow
//! stable pole computed on the wrong side of the axis and a weakly but truly controllable slow
//! mode declared uncontrollable by a tolerance proportional to the huge unscaled `‖A‖`.

use crate::analysis::poles::{eigenvalues, frob, is_pole_stable};
use crate::error::Result;
use crate::minreal::equilibrate;
use crate::model::{Ss, Time};
use crate::tol;
use faer::{Mat, MatRef, c64};
use linalg::LinalgError;

/// Controllability matrix `[B, AB, A²B, …, Aⁿ⁻¹B]` (n × n·m).
///
/// Prefer the PBH tests ([`controllability`]) for deciding controllability: the powers of `A`
/// make this matrix badly scaled.
pub fn ctrb(sys: &Ss) -> Mat<f64> {
    krylov(sys.a(), sys.b())
}

/// Observability matrix `[C; CA; CA²; …; CAⁿ⁻¹]` (n·p × n).
pub fn obsv(sys: &Ss) -> Mat<f64> {
    krylov(sys.a().transpose(), sys.c().transpose()).transpose().to_owned()
}

fn krylov(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let (n, m) = (b.nrows(), b.ncols());
    let mut k = Mat::<f64>::zeros(n, n * m);
    let mut blk = b.to_owned();
    for i in 0..n {
        k.submatrix_mut(0, i * m, n, m).copy_from(&blk);
        if i + 1 < n {
            blk = a * &blk;
        }
    }
    k
}

/// The PBH test at one eigenvalue.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PbhMode {
    /// The eigenvalue `λ` of `A` tested.
    pub eigenvalue: c64,
    /// Smallest singular value of `[A − λI, B]` (controllability) or `[A − λI; C]` (observability).
    pub sigma_min: f64,
    /// `sigma_min > tol`: the mode is controllable (observable).
    pub passes: bool,
}

/// Outcome of a PBH test over a set of modes.
#[derive(Debug, Clone, PartialEq)]
pub struct PbhTest {
    /// Every mode tested (all eigenvalues for controllability/observability, the non-stable
    /// ones for stabilizability/detectability), complex pairs both listed.
    pub modes: Vec<PbhMode>,
    /// Rank tolerance: `tol::PBH_RANK · n_r · max(1, ‖[A_s B_s]‖_F)` (resp. `‖[A_s; C_s]‖_F`),
    /// on the equilibrated blocks (see the module doc; `n_r` states remain after the exactly
    /// uncontrollable ones are isolated by permutation, which are reported with
    /// `sigma_min = 0`); `sigma_min` is measured on the same equilibrated realization.
    pub tol: f64,
    /// `true` when every tested mode passes.
    pub passed: bool,
}

impl PbhTest {
    /// The eigenvalues that fail the test (uncontrollable / unobservable modes).
    pub fn failing(&self) -> Vec<c64> {
        self.modes.iter().filter(|m| !m.passes).map(|m| m.eigenvalue).collect()
    }
}

/// Which modes to test.
#[derive(Clone, Copy)]
enum Modes {
    All,
    /// Only modes that are not stable in the given time domain.
    Unstable(Time),
}

/// The permutation step of LAPACK `dgebal`, applied to `[A B]`: repeatedly takes out a state
/// `i` whose row of `[A B]` is exactly zero outside the diagonal and the states already taken
/// out. The taken-out set `D` spans a left-invariant subspace with `B_D = 0`, and `A_DD` is
/// triangular in the order of removal, so each `a_ii`, `i ∈ D`, is an uncontrollable
/// eigenvalue, found exactly; the other eigenvalues are those of `A_RR` (`A` is block
/// triangular in the order `R, D`), whose controllability is that of `(A_RR, B_R)`.
/// Returns `(R, D)` as state indices.
///
/// This matters before the equilibration: a state with a zero row cannot be balanced (its
/// scale is free), so a huge coupling column `A_RD` (the scaled weight states of D-K iteration
/// that `u` does not drive) would otherwise inflate `‖[A_s B_s]‖_F` and the rank tolerance.
fn isolate_uncontrollable(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> (Vec<usize>, Vec<usize>) {
    let n = a.nrows();
    let mut kept: Vec<usize> = (0..n).collect();
    let mut isolated = Vec::new();
    while let Some(pos) = kept.iter().position(|&i| {
        kept.iter().all(|&j| j == i || a[(i, j)] == 0.0) && (0..b.ncols()).all(|k| b[(i, k)] == 0.0)
    }) {
        isolated.push(kept.remove(pos));
    }
    (kept, isolated)
}

/// PBH on `[A − λI, B]` for the selected eigenvalues of `A`.
///
/// Exactly uncontrollable states are first isolated by permutation
/// ([`isolate_uncontrollable`]; reported with `sigma_min = 0`), then the rest of the pair is
/// equilibrated (`T⁻¹AT`, `T⁻¹B`, `T` diagonal, powers of 2): eigenvalues, singular values and
/// tolerance all refer to the equilibrated blocks.
fn pbh(a: MatRef<'_, f64>, b: MatRef<'_, f64>, which: Modes) -> Result<PbhTest> {
    let tested = |l: c64| match which {
        Modes::All => true,
        Modes::Unstable(time) => !is_pole_stable(time, l),
    };
    let (kept, isolated) = isolate_uncontrollable(a, b);
    let mut modes = Vec::new();
    for &i in &isolated {
        let l = c64::new(a[(i, i)], 0.0);
        if tested(l) {
            modes.push(PbhMode { eigenvalue: l, sigma_min: 0.0, passes: false });
        }
    }
    let n = kept.len();
    let m = b.ncols();
    let a = Mat::<f64>::from_fn(n, n, |i, j| a[(kept[i], kept[j])]);
    let b = Mat::<f64>::from_fn(n, m, |i, j| b[(kept[i], j)]);
    let (a, b, _) = equilibrate(a.as_ref(), b.as_ref(), Mat::<f64>::zeros(0, n).as_ref());
    let (a, b) = (a.as_ref(), b.as_ref());
    let norm = (frob(a).powi(2) + frob(b).powi(2)).sqrt();
    let tol = tol::PBH_RANK * n as f64 * norm.max(1.0);
    let eigs = eigenvalues(a, "eigenvalues of A (PBH test)")?;
    for &l in eigs.iter().filter(|l| l.im >= 0.0) {
        if !tested(l) {
            continue;
        }
        let p = Mat::<c64>::from_fn(n, n + m, |i, j| {
            if j < n {
                c64::new(a[(i, j)], 0.0) - if i == j { l } else { c64::new(0.0, 0.0) }
            } else {
                c64::new(b[(i, j - n)], 0.0)
            }
        });
        let sv = p
            .singular_values()
            .map_err(|_| LinalgError::NoConvergence { what: "SVD (PBH test)", iterations: 0 })?;
        let sigma_min = sv.iter().copied().fold(f64::INFINITY, f64::min);
        let mode = PbhMode { eigenvalue: l, sigma_min, passes: sigma_min > tol };
        modes.push(mode);
        if l.im > 0.0 {
            modes.push(PbhMode { eigenvalue: l.conj(), ..mode });
        }
    }
    let passed = modes.iter().all(|m| m.passes);
    Ok(PbhTest { modes, tol, passed })
}

/// PBH controllability test at every eigenvalue of `A`; [`PbhTest::failing`] lists the
/// uncontrollable modes.
///
/// # Tolerances
/// `[A_s − λI, B_s]` is rank deficient when `σ_min ≤ tol::PBH_RANK · n · max(1, ‖[A_s B_s]‖_F)`,
/// where `(A_s, B_s) = (T⁻¹AT, T⁻¹B)` is the `TB01ID`-style diagonal equilibration of the pair
/// (the test is invariant under this similarity; see the module doc).
///
/// # Errors
/// [`crate::SsError::Linalg`] if the eigenvalue or singular value computation fails.
pub fn controllability(sys: &Ss) -> Result<PbhTest> {
    pbh(sys.a(), sys.b(), Modes::All)
}

/// PBH observability test at every eigenvalue of `A` (controllability of the dual `(Aᵀ, Cᵀ)`).
///
/// # Errors
/// As [`controllability`].
pub fn observability(sys: &Ss) -> Result<PbhTest> {
    pbh(sys.a().transpose(), sys.c().transpose(), Modes::All)
}

/// PBH test restricted to the modes that are not stable by the per-pole boundary test of
/// [`crate::analysis::poles::is_pole_stable`] (`Re λ ≥ −tol·max(1, |λ|)`, or
/// `|λ| ≥ 1 − tol·max(1, |λ|)` in discrete time, `tol = tol::STABILITY`).
///
/// # Errors
/// As [`controllability`].
pub fn stabilizability(sys: &Ss) -> Result<PbhTest> {
    pbh(sys.a(), sys.b(), Modes::Unstable(sys.time()))
}

/// Detectability: the observability PBH test restricted to the modes that are not stable.
///
/// # Errors
/// As [`controllability`].
pub fn detectability(sys: &Ss) -> Result<PbhTest> {
    pbh(sys.a().transpose(), sys.c().transpose(), Modes::Unstable(sys.time()))
}

/// `true` when every mode is controllable (PBH test; see [`controllability`]).
///
/// # Errors
/// As [`controllability`].
pub fn is_controllable(sys: &Ss) -> Result<bool> {
    Ok(controllability(sys)?.passed)
}

/// `true` when every mode is observable (PBH test; see [`observability`]).
///
/// # Errors
/// As [`controllability`].
pub fn is_observable(sys: &Ss) -> Result<bool> {
    Ok(observability(sys)?.passed)
}

/// `true` when every non-stable mode is controllable (see [`stabilizability`]).
///
/// # Errors
/// As [`controllability`].
pub fn is_stabilizable(sys: &Ss) -> Result<bool> {
    Ok(stabilizability(sys)?.passed)
}

/// `true` when every non-stable mode is observable (see [`detectability`]).
///
/// # Errors
/// As [`controllability`].
pub fn is_detectable(sys: &Ss) -> Result<bool> {
    Ok(detectability(sys)?.passed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, random_orthogonal, random_stable, rng, with_spectrum};

    #[test]
    fn kalman_matrices() {
        let g = Ss::new(
            mat![[0.0, 1.0], [-2.0, -3.0]],
            mat![[0.0], [1.0]],
            mat![[1.0, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        assert_eq!(ctrb(&g), mat![[0.0, 1.0], [1.0, -3.0]]);
        assert_eq!(obsv(&g), mat![[1.0, 0.0], [0.0, 1.0]]);
    }

    #[test]
    fn uncontrollable_and_unobservable_modes() {
        // Mode 2 (unstable) not driven by u; mode −3 not seen by y.
        let g = Ss::new(
            mat![[-1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, -3.0]],
            mat![[1.0], [0.0], [1.0]],
            mat![[1.0, 1.0, 0.0]],
            mat![[0.0]],
        )
        .unwrap();
        let c = controllability(&g).unwrap();
        assert!(!c.passed);
        let f = c.failing();
        assert!(f.len() == 1 && (f[0].re - 2.0).abs() < 1e-12);
        assert!(!is_stabilizable(&g).unwrap());
        let o = observability(&g).unwrap();
        let f = o.failing();
        assert!(f.len() == 1 && (f[0].re + 3.0).abs() < 1e-12);
        // The unobservable mode is stable: detectable.
        assert!(is_detectable(&g).unwrap());
        assert!(!is_observable(&g).unwrap());
    }

    #[test]
    fn hidden_complex_pair_in_rotated_basis() {
        // An uncontrollable oscillatory pair ±2j, hidden by an orthogonal change of basis.
        let mut r = rng(7);
        let a0 = mat![[-1.0, 0.0, 0.0], [0.0, 0.0, 2.0], [0.0, -2.0, 0.0]];
        let b0 = mat![[1.0], [0.0], [0.0]];
        let q = random_orthogonal(&mut r, 3);
        let a = q.transpose() * &a0 * &q;
        let b = q.transpose() * &b0;
        let g = Ss::new(a, b, random_mat(&mut r, 1, 3), mat![[0.0]]).unwrap();
        let c = controllability(&g).unwrap();
        let f = c.failing();
        assert_eq!(f.len(), 2);
        assert!(f.iter().all(|z| z.re.abs() < 1e-10 && (z.im.abs() - 2.0).abs() < 1e-10));
        assert!(!is_stabilizable(&g).unwrap()); // marginal modes count as not stable
        let gd = Ss::new_discrete(
            mat![[0.5, 0.0], [0.0, 0.9]],
            mat![[1.0], [0.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
            0.1,
        )
        .unwrap();
        assert!(!is_controllable(&gd).unwrap() && is_stabilizable(&gd).unwrap());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// A stable controllable part plus an unstable part that u does not reach, in a random
        /// orthogonal basis: exactly the unstable modes fail, and only they.
        #[test]
        fn hidden_unstable_block(seed in any::<u64>(), n1 in 1usize..5, m in 1usize..3) {
            let mut r = rng(seed);
            let real = [0.5, 1.5];
            let a2 = with_spectrum(&mut r, &real, &[]);
            let a1 = random_stable(&mut r, n1);
            let n = n1 + 2;
            let mut a0 = Mat::<f64>::zeros(n, n);
            a0.submatrix_mut(0, 0, n1, n1).copy_from(&a1);
            a0.submatrix_mut(n1, n1, 2, 2).copy_from(&a2);
            let c12 = random_mat(&mut r, n1, 2);
            a0.submatrix_mut(0, n1, n1, 2).copy_from(&c12);
            let mut b0 = Mat::<f64>::zeros(n, m);
            b0.submatrix_mut(0, 0, n1, m).copy_from(&random_mat(&mut r, n1, m));
            let q = random_orthogonal(&mut r, n);
            let g = Ss::new(q.transpose() * &a0 * &q, q.transpose() * &b0, random_mat(&mut r, 1, n), Mat::zeros(1, m)).unwrap();
            let mut f: Vec<f64> = controllability(&g).unwrap().failing().iter().map(|z| z.re).collect();
            f.sort_by(f64::total_cmp);
            prop_assert_eq!(f.len(), 2);
            prop_assert!((f[0] - 0.5).abs() < 1e-8 && (f[1] - 1.5).abs() < 1e-8);
            let s = stabilizability(&g).unwrap();
            prop_assert_eq!(s.modes.len(), 2);
            prop_assert!(!s.passed);
            prop_assert_eq!(ctrb(&g).ncols(), n * m);
        }
    }
}
