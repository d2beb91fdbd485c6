//! Symplectic balancing of a Hamiltonian matrix by a diagonal symplectic similarity.
//!
//! $$\tilde H = S^{-1} H S,\quad S = \begin{pmatrix} D & 0 \\ 0 & D^{-1}\end{pmatrix},\quad
//!   H = \begin{pmatrix} A & -G \\ -Q & -A^\top \end{pmatrix}
//!   \;\Rightarrow\;
//!   \tilde H = \begin{pmatrix} D^{-1}AD & -D^{-1}GD^{-1} \\ -DQD & -(D^{-1}AD)^\top\end{pmatrix}$$
//!
//! `S` is symplectic, so `H̃` is again Hamiltonian: its blocks are those of the Riccati
//! equation `ÃᵀX̃ + X̃Ã − X̃G̃X̃ + Q̃ = 0` with `Ã = D⁻¹AD`, `G̃ = D⁻¹GD⁻¹`, `Q̃ = DQD`, whose
//! solution is `X̃ = DXD` (the residuals are related by `𝓡̃(X̃) = D𝓡(X)D`). The general
//! (unstructured) balancing of LAPACK `gebal` would destroy this structure.
//!
//! `D = diag(d₁, …, dₙ)` with powers of 2 for `dᵢ` (so the scaling is exact) is found by
//! Parlett–Reinsch sweeps in which index `i` of `H` and its partner `n + i` are scaled
//! together: scaling `dᵢ` multiplies column `i` and row `n + i` of `H` by `dᵢ` and divides
//! row `i` and column `n + i` by it. By the Hamiltonian structure, row `n + i` has the
//! norm of column `i` and column `n + i` the norm of row `i`, so one Parlett–Reinsch step
//! on the pair balances both: `dᵢ ≈ √(rᵢ/cᵢ)` with `cᵢ = Σ_{k≠i}|a_{ki}| + Σ_k|q_{ki}|`
//! and `rᵢ = Σ_{l≠i}|a_{il}| + Σ_l|g_{il}|`. A step is taken only if it reduces
//! `cᵢ + rᵢ` by the Parlett–Reinsch factor [`crate::tol::BALANCE_GAIN`]; sweeps stop when
//! no step is taken. The permutation stage of Benner's algorithm (isolating eigenvalues) is
//! not done: Riccati solvers need the full stable subspace, not isolated eigenvalues.
//!
//! Balancing matters for badly scaled plants (weights with poles at 10⁻³ next to gains of
//! 10⁶, states in mixed units), where it shrinks `‖H‖` by orders of magnitude and with it the
//! backward error of the Schur form; on well-scaled data it returns `D ≈ I`.
//!
//! # References
//!
//! * P. Benner, "Symplectic balancing of Hamiltonian matrices", *SIAM J. Sci. Comput.*
//!   22(5):1885–1904, 2001.
//! * B. N. Parlett and C. Reinsch, "Balancing a matrix for calculation of eigenvalues and
//!   eigenvectors", *Numer. Math.* 13:293–304, 1969.

use faer::{Mat, MatRef};

use crate::tol::{BALANCE_GAIN, BALANCE_MAX_SWEEPS};

/// The diagonal `D` of the symplectic balancing of `H = [[A, −G], [−Q, −Aᵀ]]` (see the
/// module documentation). `G`, `Q` must be symmetric.
pub(crate) fn symplectic_balance(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0f64; n];
    // Scaled entries are a_{ki}·d_i/d_k, g_{il}/(d_i d_l), q_{ki}·d_k d_i.
    for _sweep in 0..BALANCE_MAX_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for k in 0..n {
                if k != i {
                    c += (a[(k, i)] * d[i] / d[k]).abs();
                    r += (a[(i, k)] * d[k] / d[i]).abs();
                }
                c += (q[(k, i)] * d[k] * d[i]).abs();
                r += (g[(i, k)] / (d[i] * d[k])).abs();
            }
            if !(c > 0.0 && r > 0.0 && c.is_finite() && r.is_finite()) {
                continue;
            }
            // f = 2^k with c·f ≈ r/f (Parlett–Reinsch with radix 2).
            let mut f = 1.0;
            let (mut cf, mut rf) = (c, r);
            while cf < 0.5 * rf {
                f *= 2.0;
                cf *= 2.0;
                rf *= 0.5;
            }
            while cf > 2.0 * rf {
                f *= 0.5;
                cf *= 0.5;
                rf *= 2.0;
            }
            if f != 1.0 && cf + rf < BALANCE_GAIN * (c + r) {
                d[i] *= f;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    d
}

/// `D⁻¹ M D` (`(row_inv, col_inv) = (true, false)`), `D⁻¹ M D⁻¹` (`(true, true)`) or
/// `D M D` (`(false, false)`) for `D = diag(d)`: rows scaled by `d` or `1/d`, columns by `d`
/// or `1/d`.
pub(crate) fn scale(m: MatRef<'_, f64>, d: &[f64], row_inv: bool, col_inv: bool) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| {
        let ri = if row_inv { 1.0 / d[i] } else { d[i] };
        let cj = if col_inv { 1.0 / d[j] } else { d[j] };
        m[(i, j)] * ri * cj
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    #[test]
    fn badly_scaled_hamiltonian_is_balanced_and_structure_kept() {
        let mut r = rng(3);
        let n = 6;
        // A = T⁻¹ A₀ T with T = diag(10^{±3}): the balancing must undo most of the grading.
        let t: Vec<f64> = (0..n).map(|i| 10f64.powi(3 * (i as i32 % 3) - 3)).collect();
        let a0 = random_mat(&mut r, n, n);
        let b0 = random_mat(&mut r, n, 2);
        let c0 = random_mat(&mut r, 2, n);
        let a = scale(a0.as_ref(), &t, true, false);
        let b = Mat::from_fn(n, 2, |i, j| b0[(i, j)] / t[i]);
        let c = Mat::from_fn(2, n, |i, j| c0[(i, j)] * t[j]);
        let g = &b * b.transpose();
        let q = c.transpose() * &c;
        let d = symplectic_balance(a.as_ref(), g.as_ref(), q.as_ref());
        let ab = scale(a.as_ref(), &d, true, false);
        let gb = scale(g.as_ref(), &d, true, true);
        let qb = scale(q.as_ref(), &d, false, false);
        let norm = |a: &Mat<f64>, g: &Mat<f64>, q: &Mat<f64>| {
            linalg::cond::norm1(a.as_ref())
                + linalg::cond::norm1(g.as_ref())
                + linalg::cond::norm1(q.as_ref())
        };
        let before = norm(&a, &g, &q);
        let after = norm(&ab, &gb, &qb);
        assert!(after < 1e-3 * before, "‖H‖ {before:e} → {after:e}, d = {d:?}");
        // Powers of two.
        assert!(d.iter().all(|x| x.log2().fract() == 0.0));
        // Symmetry of the scaled blocks is exact.
        assert_eq!((&gb - gb.transpose()).norm_max(), 0.0);
        assert_eq!((&qb - qb.transpose()).norm_max(), 0.0);
    }

    #[test]
    fn well_scaled_data_is_left_alone() {
        let mut r = rng(5);
        let a = random_mat(&mut r, 5, 5);
        let b = random_mat(&mut r, 5, 5);
        let g = &b * b.transpose();
        let q = b.transpose() * &b;
        let d = symplectic_balance(a.as_ref(), g.as_ref(), q.as_ref());
        assert!(d.iter().all(|&x| (0.25..=4.0).contains(&x)), "{d:?}");
    }
}
