//! Tests of the real generalized Schur form and its reordering.

use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef, c64};
use proptest::prelude::*;
use testkit::strategies::{random_mat, random_orthogonal, random_stable, rng, seed};

use super::*;
use crate::error::LinalgError;

const TOL: f64 = 1e-12;

/// Checks every invariant of a generalized Schur form of `(a, b)`.
#[track_caller]
fn check_form(g: &GeneralizedSchur, a: MatRef<'_, f64>, b: MatRef<'_, f64>) {
    let n = a.nrows();
    assert_eq!(g.order(), n);
    let (ea, eb) = g.backward_errors(a, b).unwrap();
    let nn = (n.max(1)) as f64;
    assert!(ea <= TOL * nn, "backward error of A: {ea:e}");
    assert!(eb <= TOL * nn, "backward error of B: {eb:e}");
    let (dq, dz) = g.orthogonality_defects();
    assert!(dq <= TOL * nn && dz <= TOL * nn, "orthogonality: {dq:e} {dz:e}");
    for j in 0..n {
        for i in j + 1..n {
            assert_eq!(g.t[(i, j)], 0.0, "T not triangular at ({i},{j})");
            if i > j + 1 {
                assert_eq!(g.s[(i, j)], 0.0, "S not quasi-triangular at ({i},{j})");
            }
        }
        assert!(g.t[(j, j)] >= 0.0, "T[{j},{j}] = {} < 0", g.t[(j, j)]);
    }
    for j in 0..n.saturating_sub(2) {
        assert!(g.s[(j + 1, j)] == 0.0 || g.s[(j + 2, j + 1)] == 0.0, "overlapping blocks at {j}");
    }
    for blk in g.blocks() {
        if blk.len() == 2 {
            let j = blk.start;
            assert_eq!(g.t[(j, j + 1)], 0.0, "2×2 T block not diagonal at {j}");
            assert!(g.t[(j, j)] > 0.0 && g.t[(j + 1, j + 1)] > 0.0);
            let e = g.eigenvalues();
            assert!(e[j].alpha.im > 0.0 && e[j + 1].alpha.im < 0.0, "2×2 block with real pair");
        }
    }
}

/// Eigenvalues λ = α/β of the real pencil (a, b) from faer's complex `gevd_cplx`. (In faer
/// 0.24.4 the high-level `generalized_eigen` under-allocates its eigenvector workspace and
/// panics, and `gevd_real`'s `alpha`/`beta` disagree with eig(B⁻¹A) for some n ≥ 10 random
/// pencils, while `gevd_cplx` with eigenvectors and a generous workspace is right.)
fn faer_eigs(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Vec<c64> {
    let ac = Mat::from_fn(a.nrows(), a.ncols(), |i, j| c64::new(a[(i, j)], 0.0));
    let bc = Mat::from_fn(b.nrows(), b.ncols(), |i, j| c64::new(b[(i, j)], 0.0));
    faer_eigs_c(ac.as_ref(), bc.as_ref())
}

/// Eigenvalues λ = α/β of (a, b) from faer's `gevd_cplx`.
fn faer_eigs_c(a: MatRef<'_, c64>, b: MatRef<'_, c64>) -> Vec<c64> {
    use faer::linalg::gevd::{ComputeEigenvectors, gevd_cplx, gevd_scratch};
    let n = a.nrows();
    let (mut h, mut t) = (a.to_owned(), b.to_owned());
    let (mut al, mut be) = (faer::diag::Diag::<c64>::zeros(n), faer::diag::Diag::<c64>::zeros(n));
    let req = gevd_scratch::<c64>(
        n,
        ComputeEigenvectors::No,
        ComputeEigenvectors::Yes,
        faer::Par::Seq,
        Default::default(),
    )
    .and(faer::dyn_stack::StackReq::new::<c64>(8 * n * n + 64));
    let mut mem = faer::dyn_stack::MemBuffer::new(req);
    let mut u = Mat::<c64>::zeros(n, n);
    gevd_cplx(
        h.as_mut(),
        t.as_mut(),
        al.as_mut(),
        be.as_mut(),
        None,
        Some(u.as_mut()),
        faer::Par::Seq,
        faer::dyn_stack::MemStack::new(&mut mem),
        Default::default(),
    )
    .unwrap();
    (0..n).map(|i| al[i] / be[i]).collect()
}

/// Every eigenvalue of `x` has a match in `y` (greedy, within `tol·(1+|λ|)`).
#[track_caller]
fn assert_same_spectrum(x: &[c64], y: &[c64], tol: f64) {
    assert_eq!(x.len(), y.len());
    let mut used = vec![false; y.len()];
    for &l in x {
        let best = (0..y.len())
            .filter(|&i| !used[i])
            .min_by(|&i, &k| (y[i] - l).norm().total_cmp(&(y[k] - l).norm()))
            .unwrap();
        assert!(
            (y[best] - l).norm() <= tol * (1.0 + l.norm()),
            "eigenvalue {l} not matched ({})",
            y[best]
        );
        used[best] = true;
    }
}

fn lambdas(g: &GeneralizedSchur) -> Vec<c64> {
    g.eigenvalues().iter().map(GenEig::lambda).collect()
}

#[test]
fn random_pencils_all_sizes() {
    let mut r = rng(1);
    for n in [0usize, 1, 2, 3, 10, 40] {
        let a = random_mat(&mut r, n, n);
        let b = random_mat(&mut r, n, n);
        let g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
        check_form(&g, a.as_ref(), b.as_ref());
        if n > 0 {
            assert_same_spectrum(&lambdas(&g), &faer_eigs(a.as_ref(), b.as_ref()), 1e-8);
        }
    }
}

#[test]
fn identity_b_gives_standard_eigenvalues() {
    let mut r = rng(2);
    for n in [1usize, 2, 5, 12] {
        let a = random_mat(&mut r, n, n);
        let b = Mat::<f64>::identity(n, n);
        let g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
        check_form(&g, a.as_ref(), b.as_ref());
        let ev = a.eigenvalues().unwrap();
        assert_same_spectrum(&lambdas(&g), &ev, 1e-9);
    }
}

#[test]
fn singular_b_has_infinite_eigenvalues() {
    let mut r = rng(3);
    let n = 6;
    let a = random_mat(&mut r, n, n);
    // Rank-4 B: two infinite eigenvalues.
    let b = random_mat(&mut r, n, 4) * random_mat(&mut r, 4, n);
    let g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    check_form(&g, a.as_ref(), b.as_ref());
    let inf = g.eigenvalues().iter().filter(|e| !e.is_finite()).count();
    assert_eq!(inf, 2);
    // B = 0 entirely: all eigenvalues infinite.
    let z = Mat::<f64>::zeros(n, n);
    let g0 = generalized_schur(a.as_ref(), z.as_ref()).unwrap();
    check_form(&g0, a.as_ref(), z.as_ref());
    assert!(g0.eigenvalues().iter().all(|e| !e.is_finite()));
}

#[test]
fn known_spectrum_pencil() {
    // (A, B) = (U diag-ish V, U V) with B invertible: eigenvalues of B⁻¹A known.
    let mut r = rng(4);
    let m = testkit::strategies::with_spectrum(&mut r, &[-1.0, 2.0, 0.5], &[(-0.3, 2.0)]);
    let b = random_mat(&mut r, 5, 5) + Mat::<f64>::identity(5, 5) * 3.0;
    let a = &b * &m;
    let g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    check_form(&g, a.as_ref(), b.as_ref());
    let expect = [
        c64::new(-1.0, 0.0),
        c64::new(2.0, 0.0),
        c64::new(0.5, 0.0),
        c64::new(-0.3, 2.0),
        c64::new(-0.3, -2.0),
    ];
    assert_same_spectrum(&lambdas(&g), &expect, 1e-9);
    assert_eq!(g.blocks().iter().filter(|b| b.len() == 2).count(), 1);
}

#[test]
fn bad_input_is_an_error() {
    let a = Mat::<f64>::zeros(2, 3);
    let b = Mat::<f64>::zeros(2, 2);
    assert!(matches!(
        generalized_schur(a.as_ref(), b.as_ref()),
        Err(LinalgError::NotSquare { what: "A", rows: 2, cols: 3 })
    ));
    assert!(matches!(
        generalized_schur(b.as_ref(), a.as_ref()),
        Err(LinalgError::NotSquare { what: "B", .. })
    ));
    let c = Mat::<f64>::zeros(3, 3);
    assert!(matches!(
        generalized_schur(b.as_ref(), c.as_ref()),
        Err(LinalgError::DimensionMismatch { .. })
    ));
    let mut d = Mat::<f64>::identity(3, 3);
    d[(1, 2)] = f64::NAN;
    assert!(matches!(
        generalized_schur(d.as_ref(), c.as_ref()),
        Err(LinalgError::NonFinite { what: "A", row: 1, col: 2 })
    ));
    assert!(matches!(
        generalized_schur(c.as_ref(), d.as_ref()),
        Err(LinalgError::NonFinite { what: "B", row: 1, col: 2 })
    ));
    let g = generalized_schur(c.as_ref(), c.as_ref()).unwrap();
    assert!(matches!(
        g.backward_errors(b.as_ref(), c.as_ref()),
        Err(LinalgError::DimensionMismatch { .. })
    ));
}

#[test]
fn swap_every_adjacent_pair() {
    let mut r = rng(5);
    let n = 9;
    let a = random_mat(&mut r, n, n);
    let b = random_mat(&mut r, n, n);
    let mut g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let before = lambdas(&g);
    let blocks = g.blocks();
    assert!(blocks.iter().any(|b| b.len() == 2), "want a complex pair in the test pencil");
    for w in blocks.windows(2).rev() {
        let (lo, hi) = (w[0].clone(), w[1].clone());
        let mut h = g.clone();
        swap_adjacent_blocks(&mut h, lo.start).unwrap();
        check_form(&h, a.as_ref(), b.as_ref());
        // The eigenvalues of the two blocks exchanged places.
        let e = lambdas(&h);
        let moved: Vec<c64> = e[lo.start..lo.start + hi.len()].to_vec();
        assert_same_spectrum(&moved, &before[hi.clone()], 1e-8);
    }
    // Invalid indices.
    let last = blocks.last().unwrap().start;
    assert!(matches!(
        swap_adjacent_blocks(&mut g, last),
        Err(LinalgError::InvalidBlockIndex { .. })
    ));
    assert!(matches!(
        swap_adjacent_blocks(&mut g, n + 3),
        Err(LinalgError::InvalidBlockIndex { .. })
    ));
    if let Some(p) = blocks.iter().find(|b| b.len() == 2) {
        assert!(matches!(
            swap_adjacent_blocks(&mut g, p.start + 1),
            Err(LinalgError::InvalidBlockIndex { .. })
        ));
    }
}

#[test]
fn swap_with_overflowing_sylvester_solution_is_rejected() {
    // λ₁ − λ₂ ≈ 2e-16 against a coupling of 1e300: R = A₁₂/(λ₁ − λ₂) overflows.
    let s0 = faer::mat![[1.0, 1e300], [0.0, 1.0 + 2.0 * f64::EPSILON]];
    let mut g = GeneralizedSchur {
        s: s0.clone(),
        t: Mat::identity(2, 2),
        q: Mat::identity(2, 2),
        z: Mat::identity(2, 2),
    };
    let before = g.clone();
    assert!(matches!(swap_adjacent_blocks(&mut g, 0), Err(LinalgError::SwapRejected { index: 0 })));
    assert_eq!(g, before, "a rejected swap leaves the form unchanged");
}

#[test]
fn swap_of_a_defective_double_eigenvalue_keeps_the_form() {
    // S = [[1, 1], [0, 1]], T = [[1, 1e-3], [0, 1]]: equal eigenvalues, so any valid result is
    // a swap; the factorization and the form must survive.
    let s0 = faer::mat![[1.0, 1.0], [0.0, 1.0]];
    let t0 = faer::mat![[1.0, 1e-3], [0.0, 1.0]];
    let mut g = GeneralizedSchur {
        s: s0.clone(),
        t: t0.clone(),
        q: Mat::identity(2, 2),
        z: Mat::identity(2, 2),
    };
    swap_adjacent_blocks(&mut g, 0).unwrap();
    check_form(&g, s0.as_ref(), t0.as_ref());
    assert_same_spectrum(&lambdas(&g), &[c64::new(1.0, 0.0), c64::new(1.0, 0.0)], 1e-6);
}

/// Builds (A, B) = (Q₀ S₀ Z₀ᵀ, Q₀ T₀ Z₀ᵀ) with prescribed eigenvalues in given order.
fn pencil_with_eigs(
    r: &mut rand::rngs::StdRng,
    real: &[f64],
    pairs: &[(f64, f64)],
    inf: usize,
) -> (Mat<f64>, Mat<f64>) {
    let n = real.len() + 2 * pairs.len() + inf;
    let mut s = random_mat(r, n, n);
    let mut t = random_mat(r, n, n);
    for j in 0..n {
        for i in j + 1..n {
            s[(i, j)] = 0.0;
            t[(i, j)] = 0.0;
        }
    }
    let mut j = 0;
    for &l in real {
        t[(j, j)] = 1.0 + j as f64 * 0.1;
        s[(j, j)] = l * t[(j, j)];
        j += 1;
    }
    for &(re, im) in pairs {
        t[(j, j)] = 1.0;
        t[(j, j + 1)] = 0.0;
        t[(j + 1, j + 1)] = 1.0;
        s[(j, j)] = re;
        s[(j, j + 1)] = im;
        s[(j + 1, j)] = -im;
        s[(j + 1, j + 1)] = re;
        j += 2;
    }
    for _ in 0..inf {
        t[(j, j)] = 0.0;
        s[(j, j)] = 1.0;
        j += 1;
    }
    let q0 = random_orthogonal(r, n);
    let z0 = random_orthogonal(r, n);
    (&q0 * &s * z0.transpose(), &q0 * &t * z0.transpose())
}

#[test]
fn reorder_moves_exactly_the_selected_first() {
    let mut r = rng(6);
    let real = [0.7, -1.5, 2.0, -0.2, 3.0];
    let pairs = [(0.4, 1.0), (-0.6, 0.8), (1.2, 0.3)];
    let (a, b) = pencil_with_eigs(&mut r, &real, &pairs, 2);
    let mut g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let k = reorder_generalized_schur(&mut g, finite_stable_continuous).unwrap();
    assert_eq!(k, 4); // -1.5, -0.2 and the pair -0.6 ± 0.8i
    check_form(&g, a.as_ref(), b.as_ref());
    let e = g.eigenvalues();
    for (i, ei) in e.iter().enumerate() {
        assert_eq!(finite_stable_continuous(*ei), i < k, "eigenvalue {i}: {:?}", ei.lambda());
    }
    let lead: Vec<c64> = e[..k].iter().map(GenEig::lambda).collect();
    let expect =
        [c64::new(-1.5, 0.0), c64::new(-0.2, 0.0), c64::new(-0.6, 0.8), c64::new(-0.6, -0.8)];
    assert_same_spectrum(&lead, &expect, 1e-9);
    // Deflating subspace: A Z₁ and B Z₁ lie in span Q₁ (k columns).
    let z1 = g.z.as_ref().subcols(0, k);
    let q1 = g.q.as_ref().subcols(0, k);
    for m in [&a, &b] {
        let az = m * z1;
        let proj = &az - q1 * (q1.transpose() * &az);
        assert!(proj.norm_l2() <= 1e-11 * m.norm_l2(), "not a deflating subspace");
    }
    // Discrete selection on the same pencil: |λ| < 1 → 0.7, -0.2, 0.4±i? (|0.4+i|>1) no,
    // -0.6±0.8i has |λ| = 1 exactly (boundary, may go either way) so skip it from the count.
    let mut g2 = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let k2 =
        reorder_generalized_schur(&mut g2, |e| e.is_finite() && e.lambda().norm() < 0.9).unwrap();
    assert_eq!(k2, 2);
    check_form(&g2, a.as_ref(), b.as_ref());
    let lead2: Vec<c64> = g2.eigenvalues()[..2].iter().map(GenEig::lambda).collect();
    assert_same_spectrum(&lead2, &[c64::new(0.7, 0.0), c64::new(-0.2, 0.0)], 1e-9);
}

#[test]
fn reorder_selecting_nothing_or_everything() {
    let mut r = rng(7);
    let a = random_mat(&mut r, 8, 8);
    let b = random_mat(&mut r, 8, 8);
    let g0 = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let mut g = g0.clone();
    assert_eq!(reorder_generalized_schur(&mut g, |_| false).unwrap(), 0);
    assert_eq!(g, g0);
    assert_eq!(reorder_generalized_schur(&mut g, |_| true).unwrap(), 8);
    assert_eq!(g, g0);
}

#[test]
fn selectors() {
    let e = |re: f64, im: f64, beta: f64| GenEig { alpha: c64::new(re, im), beta };
    assert!(finite_stable_continuous(e(-1.0, 3.0, 2.0)));
    assert!(!finite_stable_continuous(e(1.0, 0.0, 2.0)));
    assert!(!finite_stable_continuous(e(-1.0, 0.0, 0.0)));
    assert!(!finite_stable_continuous(e(-1.0, 0.0, 1e-17)));
    assert!(!finite_stable_continuous(e(0.0, 0.0, 0.0)));
    assert!(finite_stable_discrete(e(0.5, 0.5, 1.0)));
    assert!(!finite_stable_discrete(e(0.9, 0.9, 1.0)));
    assert!(!finite_stable_discrete(e(0.0, 0.0, 0.0)));
    assert!(finite_stable_discrete(e(0.0, 0.0, 1.0)));
}

/// The extended Hamiltonian pencil of the CARE `AᵀX + XA − XBR⁻¹BᵀX + Q = 0`
/// (SLICOT `sb02od`, Van Dooren 1981):
///
/// ```text
///       [ A   0   B ]       [ I 0 0 ]
///   L = [ −Q −Aᵀ  0 ],  M = [ 0 I 0 ]
///       [ 0   Bᵀ  R ]       [ 0 0 0 ]
/// ```
///
/// has `n` stable and `n` antistable finite eigenvalues and `m` infinite ones. Moving the `n`
/// stable ones first gives `X = Z₂₁ Z₁₁⁻¹` from the first `n` columns of `Z`.
#[test]
fn extended_hamiltonian_pencil_stable_subspace() {
    let mut r = rng(8);
    let (n, m) = (4usize, 2usize);
    let a = random_stable(&mut r, n);
    let b = random_mat(&mut r, n, m);
    let c = random_mat(&mut r, n, n);
    let q = c.transpose() * &c + Mat::<f64>::identity(n, n);
    let rr = Mat::<f64>::identity(m, m) * 2.0;
    let nn = 2 * n + m;
    let mut l = Mat::<f64>::zeros(nn, nn);
    let mut mm = Mat::<f64>::zeros(nn, nn);
    for i in 0..n {
        for j in 0..n {
            l[(i, j)] = a[(i, j)];
            l[(n + i, j)] = -q[(i, j)];
            l[(n + i, n + j)] = -a[(j, i)];
        }
        for j in 0..m {
            l[(i, 2 * n + j)] = b[(i, j)];
            l[(2 * n + j, n + i)] = b[(i, j)];
        }
        mm[(i, i)] = 1.0;
        mm[(n + i, n + i)] = 1.0;
    }
    for i in 0..m {
        for j in 0..m {
            l[(2 * n + i, 2 * n + j)] = rr[(i, j)];
        }
    }
    let mut g = generalized_schur(l.as_ref(), mm.as_ref()).unwrap();
    check_form(&g, l.as_ref(), mm.as_ref());
    assert_eq!(g.eigenvalues().iter().filter(|e| !e.is_finite()).count(), m);
    let k = reorder_generalized_schur(&mut g, finite_stable_continuous).unwrap();
    assert_eq!(k, n);
    check_form(&g, l.as_ref(), mm.as_ref());
    // X = Z21 Z11⁻¹ solves the CARE.
    let z11 = g.z.as_ref().submatrix(0, 0, n, n).to_owned();
    let z21 = g.z.as_ref().submatrix(n, 0, n, n).to_owned();
    let x = z21 * z11.partial_piv_lu().inverse();
    let rinv_bt = rr.partial_piv_lu().inverse() * b.transpose();
    let res = a.transpose() * &x + &x * &a - &x * &b * &rinv_bt * &x + &q;
    assert!(res.norm_l2() <= 1e-9 * (1.0 + x.norm_l2()), "CARE residual {}", res.norm_l2());
    assert!((&x - x.transpose()).norm_l2() <= 1e-9 * x.norm_l2());
    // The closed loop A − BR⁻¹BᵀX is stable.
    let acl = &a - &b * &rinv_bt * &x;
    assert!(acl.eigenvalues().unwrap().iter().all(|l| l.re < 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn prop_form_and_reorder(sd in seed(), n in 1usize..=10) {
        let mut r = rng(sd);
        let a = random_mat(&mut r, n, n);
        let b = random_mat(&mut r, n, n);
        let mut g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
        check_form(&g, a.as_ref(), b.as_ref());
        let sel = |e: GenEig| e.is_finite() && e.alpha.re * e.beta < 0.0;
        let want = g.eigenvalues().iter().filter(|e| sel(**e)).count();
        match reorder_generalized_schur(&mut g, sel) {
            Ok(k) => {
                // Pairs are selected together, so the count equals the per-eigenvalue count.
                prop_assert_eq!(k, want);
                check_form(&g, a.as_ref(), b.as_ref());
                let e = g.eigenvalues();
                for (i, ei) in e.iter().enumerate() {
                    prop_assert_eq!(sel(*ei), i < k);
                }
            }
            // Random pencils may have nearly equal eigenvalues; the form must still be valid.
            Err(LinalgError::SwapRejected { .. }) => check_form(&g, a.as_ref(), b.as_ref()),
            Err(e) => prop_assert!(false, "unexpected error {e}"),
        }
    }
}

fn random_cmat(r: &mut rand::rngs::StdRng, n: usize) -> Mat<c64> {
    let re = random_mat(r, n, n);
    let im = random_mat(r, n, n);
    Mat::from_fn(n, n, |i, j| c64::new(re[(i, j)], im[(i, j)]))
}

#[track_caller]
fn check_complex_form(g: &ComplexGeneralizedSchur, a: MatRef<'_, c64>, b: MatRef<'_, c64>) {
    let n = a.nrows();
    let nn = n.max(1) as f64;
    let (ea, eb) = g.backward_errors(a, b).unwrap();
    assert!(ea <= TOL * nn && eb <= TOL * nn, "complex backward errors {ea:e} {eb:e}");
    let (dq, dz) = g.orthogonality_defects();
    assert!(dq <= TOL * nn && dz <= TOL * nn, "unitarity {dq:e} {dz:e}");
    for j in 0..n {
        for i in j + 1..n {
            assert_eq!(g.s[(i, j)], c64::new(0.0, 0.0));
            assert_eq!(g.t[(i, j)], c64::new(0.0, 0.0));
        }
        assert!(g.t[(j, j)].im == 0.0 && g.t[(j, j)].re >= 0.0);
    }
}

#[test]
fn complex_form_sizes_and_eigenvalues() {
    let mut r = rng(11);
    for n in [0usize, 1, 2, 3, 10, 40] {
        let a = random_cmat(&mut r, n);
        let b = random_cmat(&mut r, n);
        let g = complex_generalized_schur(a.as_ref(), b.as_ref()).unwrap();
        check_complex_form(&g, a.as_ref(), b.as_ref());
        if n > 0 {
            let want = faer_eigs_c(a.as_ref(), b.as_ref());
            let got: Vec<c64> = g.eigenvalues().iter().map(GenEig::lambda).collect();
            assert_same_spectrum(&got, &want, 1e-8);
        }
    }
}

#[test]
fn complex_bad_input() {
    let a = Mat::<c64>::zeros(2, 3);
    let b = Mat::<c64>::zeros(2, 2);
    assert!(matches!(
        complex_generalized_schur(a.as_ref(), b.as_ref()),
        Err(LinalgError::NotSquare { .. })
    ));
    let c = Mat::<c64>::zeros(3, 3);
    assert!(matches!(
        complex_generalized_schur(b.as_ref(), c.as_ref()),
        Err(LinalgError::DimensionMismatch { .. })
    ));
    let mut d = Mat::<c64>::identity(3, 3);
    d[(2, 0)] = c64::new(0.0, f64::INFINITY);
    assert!(matches!(
        complex_generalized_schur(c.as_ref(), d.as_ref()),
        Err(LinalgError::NonFinite { what: "B", row: 2, col: 0 })
    ));
    let mut g = complex_generalized_schur(c.as_ref(), c.as_ref()).unwrap();
    assert!(matches!(swap_adjacent_complex(&mut g, 2), Err(LinalgError::InvalidBlockIndex { .. })));
}

#[test]
fn complex_reorder_selects_stable_and_keeps_factorization() {
    let mut r = rng(12);
    for n in [2usize, 5, 12] {
        let a = random_cmat(&mut r, n);
        let mut b = random_cmat(&mut r, n);
        if n == 5 {
            // Singular B: an infinite eigenvalue, never selected.
            for j in 0..n {
                b[(n - 1, j)] = b[(0, j)];
            }
        }
        let mut g = complex_generalized_schur(a.as_ref(), b.as_ref()).unwrap();
        let want = g.eigenvalues().iter().filter(|e| finite_stable_continuous(**e)).count();
        let k = reorder_complex_generalized_schur(&mut g, finite_stable_continuous).unwrap();
        assert_eq!(k, want);
        check_complex_form(&g, a.as_ref(), b.as_ref());
        for (i, e) in g.eigenvalues().iter().enumerate() {
            assert_eq!(finite_stable_continuous(*e), i < k);
        }
    }
}

#[test]
fn complex_swap_of_a_defective_double_eigenvalue_keeps_the_form() {
    let one = c64::new(1.0, 0.0);
    let zero = c64::new(0.0, 0.0);
    let s0 = faer::mat![[one, one], [zero, one]];
    let t0 = Mat::<c64>::identity(2, 2);
    let mut g = ComplexGeneralizedSchur {
        s: s0.clone(),
        t: t0.clone(),
        q: Mat::identity(2, 2),
        z: Mat::identity(2, 2),
    };
    swap_adjacent_complex(&mut g, 0).unwrap();
    check_complex_form(&g, s0.as_ref(), t0.as_ref());
}

#[test]
fn complex_swap_exchanges_eigenvalues() {
    let mut r = rng(13);
    let a = random_cmat(&mut r, 6);
    let b = random_cmat(&mut r, 6);
    let g0 = complex_generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let e0: Vec<c64> = g0.eigenvalues().iter().map(GenEig::lambda).collect();
    for j in 0..5 {
        let mut g = g0.clone();
        swap_adjacent_complex(&mut g, j).unwrap();
        check_complex_form(&g, a.as_ref(), b.as_ref());
        let e: Vec<c64> = g.eigenvalues().iter().map(GenEig::lambda).collect();
        assert!((e[j] - e0[j + 1]).norm() <= 1e-9 * (1.0 + e0[j + 1].norm()));
        assert!((e[j + 1] - e0[j]).norm() <= 1e-9 * (1.0 + e0[j].norm()));
    }
}

#[test]
fn reorder_large_random_pencil_discrete_selection() {
    let mut r = rng(14);
    let n = 40;
    let a = random_mat(&mut r, n, n);
    let b = random_mat(&mut r, n, n);
    let mut g = generalized_schur(a.as_ref(), b.as_ref()).unwrap();
    let want = g.eigenvalues().iter().filter(|e| finite_stable_discrete(**e)).count();
    let before = lambdas(&g);
    let k = reorder_generalized_schur(&mut g, finite_stable_discrete).unwrap();
    assert_eq!(k, want);
    assert!(k > 0 && k < n, "want a mixed selection, got {k}");
    check_form(&g, a.as_ref(), b.as_ref());
    for (i, e) in g.eigenvalues().iter().enumerate() {
        assert_eq!(finite_stable_discrete(*e), i < k);
    }
    assert_same_spectrum(&lambdas(&g), &before, 1e-8);
}
