//! Continuous algebraic Riccati equation by the ordered real Schur form of the Hamiltonian
//! matrix (Laub's Schur method).
//!
//! $$A^\top X + XA - XGX + Q = 0,\qquad
//!   H = \begin{pmatrix} A & -G \\ -Q & -A^\top \end{pmatrix}$$
//!
//! The real Schur form `H = U T Uᵀ` is reordered so that the `n` eigenvalues with `Re λ < 0`
//! lead; the first `n` Schur vectors `[U₁₁; U₂₁]` span the stable invariant subspace, which
//! is the graph of the stabilizing solution: `X = U₂₁ U₁₁⁻¹`.
//!
//! Before the Schur form the Hamiltonian is scaled twice, both times by symplectic
//! similarities that keep its structure and spectrum: `G` and `Q` by the scalar
//! `σ = √(‖Q‖_F/‖G‖_F)` (SLICOT `SB02MD` with SCAL = 'G', `X = σX̂`), then by the diagonal
//! symplectic balancing `diag(D, D⁻¹)` of Benner (2001) ([`crate::hamiltonian_balance`],
//! `X̂ = D⁻¹X̃D⁻¹`). After the reordering (whose block swaps pass the Bai–Demmel stability
//! tests, [`linalg::schur::reorder_real_schur`]) the leading block is checked to hold exactly
//! the `n` stable eigenvalues. `X̃` is computed from the transposed system `U₁₁ᵀX̃ = U₂₁ᵀ`
//! (one LU of `U₁₁ᵀ` with partial pivoting, the solution being symmetric) and symmetrized.
//!
//! Two by-products are returned for the callers: the eigenvalues of `T₁₁` (the closed-loop
//! poles, as `SB02MD`'s `WR`/`WI`) and the closed loop in the form `A − GX = D U₁₁ T₁₁ U₁₁⁻¹
//! D⁻¹`, on which the first Newton step is solved without a new Schur form.
//!
//! # References
//!
//! * A. J. Laub, "A Schur method for solving algebraic Riccati equations", *IEEE Trans.
//!   Autom. Control* 24(6):913–921, 1979.
//! * SLICOT `SB02MD` (the same method, with the same scalar scaling and `RCOND` of `U₁₁`).
//! * P. Benner, "Symplectic balancing of Hamiltonian matrices", *SIAM J. Sci. Comput.*
//!   22(5):1885–1904, 2001.

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{Mat, MatRef, c64};

use crate::check;
use crate::error::RiccatiError;
use crate::hamiltonian_balance::{scale, symplectic_balance};
use crate::sylvester_recursive::solve_lyapunov;
use crate::tol::{EPS, IMAG_AXIS_FACTOR, or_default};

/// The stabilizing solution from the ordered Schur form, with what the callers reuse of it.
pub(crate) struct SchurCare {
    /// The solution `X` (symmetrized).
    pub(crate) x: Mat<f64>,
    /// Reciprocal 1-norm condition number of `U₁₁`.
    pub(crate) rcond: f64,
    /// The eigenvalues of `T₁₁`: the `n` stable eigenvalues of the Hamiltonian, which are
    /// the eigenvalues of the closed loop `A − GX` of the stabilizing solution (SB02MD's
    /// `WR`/`WI`).
    pub(crate) stable_eigenvalues: Vec<c64>,
    /// The closed loop in Schur-like form, for a Newton step without a new Schur form.
    pub(crate) closed_loop: ClosedLoopSchur,
}

/// The closed loop of the Schur solution in the form `A − GX₀ = W T₁₁ W⁻¹`, `W = D U₁₁`
/// (`D` the symplectic balancing; the scalar `σ` scales only `G`, `Q` and `X`): from
/// `H̃ [U₁₁; U₂₁] = [U₁₁; U₂₁] T₁₁` with `X̃ = U₂₁U₁₁⁻¹`, `Ã − G̃X̃ = U₁₁T₁₁U₁₁⁻¹`, and
/// `Ã − G̃X̃ = D⁻¹(A − GX₀)D`.
pub(crate) struct ClosedLoopSchur {
    /// `J T₁₁ᵀ J` (upper quasi-triangular).
    t_flip: Mat<f64>,
    /// `U₁₁`.
    u11: Mat<f64>,
    /// LU factorization of `U₁₁ᵀ` (the one `X` was computed with).
    lu: PartialPivLu<f64>,
    /// The balancing `D`.
    d: Vec<f64>,
}

impl ClosedLoopSchur {
    /// The solution `Δ` of the Newton (Lyapunov) equation `A₀ᵀΔ + ΔA₀ + R = 0` of the
    /// closed loop `A₀ = A − GX₀` of the Schur solution, computed on `T₁₁` instead of a new
    /// Schur form: with `Y = WᵀΔW` it reads `T₁₁ᵀY + YT₁₁ + WᵀRW = 0`, solved as
    /// `T′Y′ + Y′T′ᵀ = −J WᵀRW J` for `T′ = JT₁₁ᵀJ`, `Y′ = JYJ`; then
    /// `Δ = D⁻¹U₁₁⁻ᵀ Y U₁₁⁻¹D⁻¹` by two solves with the LU of `U₁₁ᵀ`.
    ///
    /// The similarity `W` is not orthogonal: the step is exact only up to errors of order
    /// `ε·cond(U₁₁)`, so the caller treats it as an inexact Newton step (see
    /// [`crate::newton::refine`]).
    pub(crate) fn newton_direction(&self, r: MatRef<'_, f64>) -> Mat<f64> {
        let n = self.d.len();
        let d = &self.d;
        let drd = Mat::from_fn(n, n, |i, j| d[i] * r[(i, j)] * d[j]);
        let m = self.u11.transpose() * &drd * &self.u11;
        // C′ = −J M J.
        let mut y = Mat::from_fn(n, n, |i, j| {
            -0.5 * (m[(n - 1 - i, n - 1 - j)] + m[(n - 1 - j, n - 1 - i)])
        });
        solve_lyapunov(self.t_flip.as_ref(), y.as_mut());
        // Y = J Y′ J; Z = U₁₁⁻ᵀ Y; Δ̂ᵀ = U₁₁⁻ᵀ Zᵀ.
        let y = Mat::from_fn(n, n, |i, j| y[(n - 1 - i, n - 1 - j)]);
        let z = self.lu.solve(y.as_ref());
        let dh = self.lu.solve(z.transpose());
        let mut delta = Mat::from_fn(n, n, |i, j| dh[(j, i)] / (d[i] * d[j]));
        check::symmetrize(&mut delta);
        delta
    }
}

/// Stabilizing solution of `AᵀX + XA − XGX + Q = 0` for symmetric `G`, `Q` (checked by the
/// caller), the reciprocal condition number of `U₁₁`, the closed-loop eigenvalues and the
/// closed loop's Schur-like form.
///
/// `imag_axis_tol ≤ 0` selects the default `IMAG_AXIS_FACTOR · 2n · ε · ‖H‖₁`; it is
/// interpreted relative to `‖H‖₁` when positive (`|Re λ| ≤ imag_axis_tol · ‖H‖₁`).
pub(crate) fn solve(
    a: MatRef<'_, f64>,
    g: MatRef<'_, f64>,
    q: MatRef<'_, f64>,
    imag_axis_tol: f64,
) -> Result<SchurCare, RiccatiError> {
    let n = a.nrows();
    if n == 0 {
        let u0 = Mat::<f64>::zeros(0, 0);
        let lu = u0.partial_piv_lu();
        return Ok(SchurCare {
            x: Mat::zeros(0, 0),
            rcond: 1.0,
            stable_eigenvalues: Vec::new(),
            closed_loop: ClosedLoopSchur { t_flip: Mat::zeros(0, 0), u11: u0, lu, d: Vec::new() },
        });
    }
    let gn = check::frob(g);
    let qn = check::frob(q);
    let sigma = if gn > 0.0 && qn > 0.0 { (qn / gn).sqrt() } else { 1.0 };
    let gs = Mat::from_fn(n, n, |i, j| sigma * g[(i, j)]);
    let qs = Mat::from_fn(n, n, |i, j| q[(i, j)] / sigma);
    let d = symplectic_balance(a, gs.as_ref(), qs.as_ref());
    let ab = scale(a, &d, true, false);
    let gb = scale(gs.as_ref(), &d, true, true);
    let qb = scale(qs.as_ref(), &d, false, false);
    let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
    for j in 0..n {
        for i in 0..n {
            h[(i, j)] = ab[(i, j)];
            h[(i, j + n)] = -gb[(i, j)];
            h[(i + n, j)] = -qb[(i, j)];
            h[(i + n, j + n)] = -ab[(j, i)];
        }
    }
    let hnorm = linalg::cond::norm1(h.as_ref());
    let margin = or_default(imag_axis_tol, IMAG_AXIS_FACTOR * (2 * n) as f64 * EPS) * hnorm;
    let mut schur = linalg::schur::real_schur(h.as_ref())?;
    check_imaginary_axis(&schur.eigenvalues(), margin)?;
    let m = linalg::schur::reorder_real_schur(&mut schur, linalg::schur::stable_continuous)?;
    // The reordering is trusted only if it did what was asked: the leading n×n block holds
    // the stable eigenvalues, the trailing one the antistable ones.
    let eigs = schur.eigenvalues();
    let stable_lead = eigs[..m.min(2 * n)].iter().all(|l| l.re < 0.0);
    let antistable_tail = eigs[m.min(2 * n)..].iter().all(|l| l.re > 0.0);
    let z = &schur.z;
    let u11 = z.submatrix(0, 0, n, n);
    let u21 = z.submatrix(n, 0, n, n);
    let rcond = linalg::cond::rcond1(u11)?;
    let stable = eigs.iter().filter(|l| l.re < 0.0).count();
    // rcond(U₁₁) ≤ ε (SB02MD's INFO = 5) is not final here: X is formed anyway and the
    // callers keep it only if Newton refinement makes it stabilizing with a small residual
    // (see `SINGULAR_U11_FACTOR`); an exactly singular or non-finite basis is final.
    if m != n || !stable_lead || !antistable_tail || rcond.is_nan() || rcond <= 0.0 {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable, n });
    }
    // X̃ U₁₁ = U₂₁  ⇔  U₁₁ᵀ X̃ᵀ = U₂₁ᵀ.
    let lu = u11.transpose().partial_piv_lu();
    let xt = lu.solve(u21.transpose());
    // X = σ D⁻¹ X̃ D⁻¹ (X̃ᵀ = X̃ in exact arithmetic).
    let mut x = Mat::from_fn(n, n, |i, j| sigma * xt[(j, i)] / (d[i] * d[j]));
    check::symmetrize(&mut x);
    if check::finite("X", x.as_ref()).is_err() {
        return Err(RiccatiError::NoStabilizingSolution { rcond, stable, n });
    }
    let t_flip = check::flip_transpose(schur.t.submatrix(0, 0, n, n));
    Ok(SchurCare {
        x,
        rcond,
        stable_eigenvalues: eigs[..n].to_vec(),
        closed_loop: ClosedLoopSchur { t_flip, u11: u11.to_owned(), lu, d },
    })
}

/// Errors with [`RiccatiError::ImaginaryAxisEigenvalues`] if some `|Re λ| ≤ margin`,
/// naming the eigenvalue closest to the axis.
pub(crate) fn check_imaginary_axis(eigs: &[c64], margin: f64) -> Result<(), RiccatiError> {
    let mut count = 0;
    let mut closest: Option<c64> = None;
    for &l in eigs {
        if l.re.abs() <= margin || l.re.is_nan() {
            count += 1;
            if closest.is_none_or(|c| l.re.abs() < c.re.abs()) {
                closest = Some(l);
            }
        }
    }
    match closest {
        Some(eigenvalue) => {
            Err(RiccatiError::ImaginaryAxisEigenvalues { eigenvalue, margin, count })
        }
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use testkit::strategies::{random_mat, rng};

    /// The Newton direction solved on `T₁₁` equals the one of the Lyapunov equation of the
    /// explicitly formed closed loop `A − GX₀` to the documented accuracy `~ε/rcond(U₁₁)`,
    /// and the reported eigenvalues are its poles.
    #[test]
    fn newton_direction_on_t11_matches_the_explicit_closed_loop() {
        for (seed, n) in [(1u64, 1usize), (2, 5), (3, 12), (4, 40)] {
            let mut g = rng(seed);
            // Badly scaled A so that the balancing D is not the identity.
            let scl: Vec<f64> = (0..n).map(|i| 2f64.powi((i % 3) as i32 * 2 - 2)).collect();
            let a0 = random_mat(&mut g, n, n) * (1.0 / (n as f64).sqrt());
            let a = scale(a0.as_ref(), &scl, true, false);
            let b0 = random_mat(&mut g, n, n);
            let b = Mat::from_fn(n, n, |i, j| b0[(i, j)] / scl[i]);
            let c = random_mat(&mut g, n, n);
            let gm = &b * b.transpose();
            let q = c.transpose() * &c + Mat::<f64>::identity(n, n);
            let sc = solve(a.as_ref(), gm.as_ref(), q.as_ref(), 0.0).unwrap();
            let acl = &a - &gm * &sc.x;
            let w = random_mat(&mut g, n, n);
            let r = &w + w.transpose();
            let exact = crate::lyap(acl.transpose(), r.as_ref()).unwrap().x;
            let fast = sc.closed_loop.newton_direction(r.as_ref());
            let diff = (&fast - &exact).norm_l2() / exact.norm_l2();
            assert!(
                diff < 1e3 * EPS / sc.rcond.min(1.0),
                "n = {n}: {diff:e}, rcond {:e}",
                sc.rcond
            );
            let poles = crate::care::poles(acl.as_ref()).unwrap();
            let mut eigs = sc.stable_eigenvalues.clone();
            assert_eq!(poles.len(), eigs.len());
            let scale = poles.iter().fold(1.0f64, |m, l| m.max(l.norm()));
            // Match each pole with the nearest remaining eigenvalue of T₁₁.
            for p in &poles {
                let (k, d) = eigs
                    .iter()
                    .enumerate()
                    .map(|(k, e)| (k, (p - e).norm()))
                    .fold((0, f64::INFINITY), |best, cur| if cur.1 < best.1 { cur } else { best });
                assert!(
                    d < 1e-8 * scale,
                    "n = {n}: pole {p:?} has no eigenvalue of T11 near it (d = {d:e}, rcond {:e})",
                    sc.rcond
                );
                eigs.swap_remove(k);
            }
        }
    }
}
