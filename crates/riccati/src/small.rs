//! Dense solves of the tiny (at most 4×4) linear systems that appear on the diagonal blocks
//! of the Bartels–Stewart and Hammarling recurrences.
//!
//! Gaussian elimination with complete pivoting, as LAPACK's `dlasy2`: a pivot smaller than
//! `smin = max(PIVOT_FACTOR · ε · max|K|, SAFE_MIN)` is replaced by `smin` and reported, so
//! that a (near-)singular block never divides by zero and the caller can flag the solve.

use crate::tol::{EPS, PIVOT_FACTOR, SAFE_MIN};

/// Largest system size handled.
pub(crate) const MAX: usize = 4;

/// Solves `K x = b` in place for `K` of order `n ≤ MAX` stored row-major in `k[..n*n]`, `b`
/// in `b[..n]`. Returns `true` if a pivot had to be perturbed (near-singular `K`).
pub(crate) fn solve(n: usize, k: &mut [f64; MAX * MAX], b: &mut [f64; MAX]) -> bool {
    let mut kmax: f64 = 0.0;
    for i in 0..n * n {
        kmax = kmax.max(k[i].abs());
    }
    let smin = (PIVOT_FACTOR * EPS * kmax).max(SAFE_MIN);
    let mut perturbed = false;
    let mut colperm = [0usize, 1, 2, 3];
    for p in 0..n {
        // Complete pivoting: largest entry of the trailing block.
        let (mut pi, mut pj, mut pv) = (p, p, -1.0);
        for i in p..n {
            for j in p..n {
                let v = k[i * MAX + j].abs();
                if v > pv {
                    (pi, pj, pv) = (i, j, v);
                }
            }
        }
        if pi != p {
            for j in 0..n {
                k.swap(p * MAX + j, pi * MAX + j);
            }
            b.swap(p, pi);
        }
        if pj != p {
            for i in 0..n {
                k.swap(i * MAX + p, i * MAX + pj);
            }
            colperm.swap(p, pj);
        }
        if k[p * MAX + p].abs() < smin {
            k[p * MAX + p] = if k[p * MAX + p] < 0.0 { -smin } else { smin };
            perturbed = true;
        }
        let piv = k[p * MAX + p];
        for i in p + 1..n {
            let l = k[i * MAX + p] / piv;
            if l != 0.0 {
                for j in p + 1..n {
                    k[i * MAX + j] -= l * k[p * MAX + j];
                }
                b[i] -= l * b[p];
            }
        }
    }
    for p in (0..n).rev() {
        let mut s = b[p];
        for j in p + 1..n {
            s -= k[p * MAX + j] * b[j];
        }
        b[p] = s / k[p * MAX + p];
    }
    let mut x = [0.0; MAX];
    for p in 0..n {
        x[colperm[p]] = b[p];
    }
    b[..n].copy_from_slice(&x[..n]);
    perturbed
}

/// [`solve`] for a system of compile-time order `N ≤ MAX` stored as an array of rows: the same
/// complete-pivoting elimination (same pivots, same operations, hence bitwise the same
/// result), unrolled by the compiler. The Bartels–Stewart kernels call it once per pair of
/// diagonal blocks, where the generic loop bounds of [`solve`] dominated the solve time.
pub(crate) fn solve_fixed<const N: usize>(k: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    let mut kmax: f64 = 0.0;
    for row in k.iter() {
        for v in row {
            kmax = kmax.max(v.abs());
        }
    }
    let smin = (PIVOT_FACTOR * EPS * kmax).max(SAFE_MIN);
    let mut perturbed = false;
    let mut colperm = [0usize; N];
    for (p, c) in colperm.iter_mut().enumerate() {
        *c = p;
    }
    for p in 0..N {
        // The same pivot as `solve` (first largest entry in row-major order), searched and
        // swapped without data-dependent branches: the pivot position is unpredictable, and
        // mispredicted branches were most of the time of a 4×4 solve.
        let (mut pi, mut pj, mut pv) = (p, p, -1.0);
        for i in p..N {
            for j in p..N {
                let v = k[i][j].abs();
                let better = v > pv;
                pv = if better { v } else { pv };
                pi = if better { i } else { pi };
                pj = if better { j } else { pj };
            }
        }
        k.swap(p, pi);
        b.swap(p, pi);
        for row in k.iter_mut() {
            row.swap(p, pj);
        }
        colperm.swap(p, pj);
        if k[p][p].abs() < smin {
            k[p][p] = if k[p][p] < 0.0 { -smin } else { smin };
            perturbed = true;
        }
        let piv = k[p][p];
        for i in p + 1..N {
            let l = k[i][p] / piv;
            if l != 0.0 {
                for j in p + 1..N {
                    k[i][j] -= l * k[p][j];
                }
                b[i] -= l * b[p];
            }
        }
    }
    for p in (0..N).rev() {
        let mut s = b[p];
        for j in p + 1..N {
            s -= k[p][j] * b[j];
        }
        b[p] = s / k[p][p];
    }
    let mut x = [0.0; N];
    for p in 0..N {
        x[colperm[p]] = b[p];
    }
    *b = x;
    perturbed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_4x4_with_pivoting() {
        let a = [
            [0.0, 2.0, 1.0, 0.5],
            [1.0, 0.0, 3.0, 1.0],
            [4.0, 1.0, 0.0, 2.0],
            [1.0, 1.0, 1.0, 0.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let mut k = [0.0; 16];
        let mut b = [0.0; 4];
        for i in 0..4 {
            for j in 0..4 {
                k[i * MAX + j] = a[i][j];
                b[i] += a[i][j] * x[j];
            }
        }
        assert!(!solve(4, &mut k, &mut b));
        for i in 0..4 {
            assert!((b[i] - x[i]).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn fixed_order_solve_is_bitwise_the_generic_one() {
        let mut g = testkit::strategies::rng(11);
        for trial in 0..200 {
            let a = testkit::strategies::random_mat(&mut g, 4, 5);
            // Some trials singular (two equal rows) to exercise the pivot floor.
            let sing = trial % 7 == 0;
            let mut kf = [[0.0; 4]; 4];
            let mut bf = [0.0; 4];
            let mut k = [0.0; 16];
            let mut b = [0.0; 4];
            for i in 0..4 {
                let src = if sing && i == 3 { 0 } else { i };
                for j in 0..4 {
                    kf[i][j] = a[(src, j)];
                    k[i * MAX + j] = a[(src, j)];
                }
                bf[i] = a[(i, 4)];
                b[i] = a[(i, 4)];
            }
            let p = solve(4, &mut k, &mut b);
            let pf = solve_fixed(&mut kf, &mut bf);
            assert_eq!(p, pf);
            assert_eq!(p, sing);
            assert_eq!(b, bf);
            let mut k2 = [0.0; 16];
            let mut b2 = [a[(0, 4)], a[(1, 4)], 0.0, 0.0];
            let mut kf2 = [[a[(0, 0)], a[(0, 1)]], [a[(1, 0)], a[(1, 1)]]];
            let mut bf2 = [a[(0, 4)], a[(1, 4)]];
            for i in 0..2 {
                for j in 0..2 {
                    k2[i * MAX + j] = kf2[i][j];
                }
            }
            assert_eq!(solve(2, &mut k2, &mut b2), solve_fixed(&mut kf2, &mut bf2));
            assert_eq!(b2[..2], bf2[..]);
        }
    }

    #[test]
    fn singular_is_flagged_not_divided_by_zero() {
        let mut k = [0.0; 16];
        k[0] = 1.0;
        k[1] = 1.0;
        k[MAX] = 1.0;
        k[MAX + 1] = 1.0;
        let mut b = [1.0, 1.0, 0.0, 0.0];
        assert!(solve(2, &mut k, &mut b));
        assert!(b[0].is_finite() && b[1].is_finite());
    }
}
