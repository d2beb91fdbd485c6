//! Regression tests of the indefinite (H∞) CARE `AᵀX + XA + XGX + Q = 0` on the random
//! unstable plants of the peer benchmark (`bench/peers.py`, `hinfsyn n=…`), issue #3.
//!
//! Session 1: at n ≥ 50 `care_hamiltonian` returned relative residuals ~1e-5 and solutions
//! that were not stabilizing, while `care` (LQ form) was fine. Cause: `XGX` was evaluated
//! unfactored, with a rounding error `ε‖X‖²‖G‖` far above the quadratic term for the large
//! `X` (‖X‖ ~ 10¹⁰) of these plants, so Newton's corrections were noise and were rejected.

use faer::Mat;
use riccati::{CareOptions, CareProblem, RiccatiError, care, care_hamiltonian};
use testkit::strategies::{random_mat, rng};

/// `A` with entries of variance `1/n` (about half its eigenvalues unstable), `B1` `n×4`,
/// `B2` `n×2`, `C1` `2×n` with unit-variance entries, as `bench/peers.py`.
fn plant(seed: u64, n: usize) -> (Mat<f64>, Mat<f64>, Mat<f64>, Mat<f64>) {
    let mut r = rng(seed);
    let s = 3f64.sqrt();
    let a = random_mat(&mut r, n, n) * (3.0 / n as f64).sqrt();
    let b1 = random_mat(&mut r, n, 4) * s;
    let b2 = random_mat(&mut r, n, 2) * s;
    let c1 = random_mat(&mut r, 2, n) * s;
    (a, b1, b2, c1)
}

/// `G = B₁B₁ᵀ/γ² − B₂B₂ᵀ`, `Q = C₁ᵀC₁` (the `X∞` equation of the plant with `D12 = [0; I]`).
fn hinf_data(b1: &Mat<f64>, b2: &Mat<f64>, c1: &Mat<f64>, gamma: f64) -> (Mat<f64>, Mat<f64>) {
    let g = b1 * b1.transpose() * (1.0 / (gamma * gamma)) - b2 * b2.transpose();
    (g, c1.transpose() * c1)
}

/// The indefinite equation in both forms: `care_hamiltonian` with `G` formed, and `care`
/// with the factors (`B̃ = [B₁/γ, B₂]`, `R̃ = diag(−I, I)`, the route `synth` takes). Both
/// must be stabilizing with small residuals; for the factored form the residual is also
/// recomputed independently from the plant's data.
#[test]
fn hinf_care_on_benchmark_plants_is_accurate_and_stabilizing() {
    for (n, tol) in [(20usize, 1e-12), (50, 1e-9)] {
        let (a, b1, b2, c1) = plant(n as u64, n);
        for gamma in [1e2, 1e4, 1e6] {
            let (g, q) = hinf_data(&b1, &b2, &c1, gamma);
            let sol = care_hamiltonian(a.as_ref(), g.as_ref(), q.as_ref(), &CareOptions::default())
                .unwrap_or_else(|e| panic!("n = {n}, γ = {gamma:e}: {e}"));
            assert!(sol.residual < tol, "n = {n}, γ = {gamma:e}: residual {:e}", sol.residual);
            assert!(
                sol.closed_loop_poles.iter().all(|l| l.re < 0.0),
                "n = {n}, γ = {gamma:e}: not stabilizing"
            );
            let bt =
                Mat::from_fn(n, 6, |i, j| if j < 4 { b1[(i, j)] / gamma } else { b2[(i, j - 4)] });
            let rt = Mat::from_fn(6, 6, |i, j| match (i == j, i < 4) {
                (true, true) => -1.0,
                (true, false) => 1.0,
                _ => 0.0,
            });
            let p = CareProblem {
                a: a.as_ref(),
                b: bt.as_ref(),
                q: q.as_ref(),
                r: rt.as_ref(),
                s: None,
            };
            let f = care(&p, &CareOptions::default())
                .unwrap_or_else(|e| panic!("factored, n = {n}, γ = {gamma:e}: {e}"));
            assert!(
                f.residual < tol,
                "factored, n = {n}, γ = {gamma:e}: residual {:e}",
                f.residual
            );
            assert!(f.closed_loop_poles.iter().all(|l| l.re < 0.0));
            let xb1 = &f.x * &b1;
            let xb2 = &f.x * &b2;
            let atx = a.transpose() * &f.x;
            let quad = &xb1 * xb1.transpose() * (1.0 / (gamma * gamma)) - &xb2 * xb2.transpose();
            let res = &atx + atx.transpose() + &quad + &q;
            let rel = res.norm_l2() / (2.0 * atx.norm_l2() + quad.norm_l2() + q.norm_l2());
            assert!(rel < 10.0 * tol, "n = {n}, γ = {gamma:e}: recomputed residual {rel:e}");
        }
    }
}

/// For γ → ∞ the H∞ equation becomes the LQ one, `G = −B₂B₂ᵀ`: both drivers must give the
/// same stabilizing solution (the closed loops agree; `X` itself is ill conditioned).
#[test]
fn hinf_care_tends_to_the_lq_solution() {
    let n = 50;
    let (a, b1, b2, c1) = plant(7, n);
    let (g, q) = hinf_data(&b1, &b2, &c1, 1e8);
    let h = care_hamiltonian(a.as_ref(), g.as_ref(), q.as_ref(), &CareOptions::default()).unwrap();
    let r = Mat::<f64>::identity(2, 2);
    let p = CareProblem { a: a.as_ref(), b: b2.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
    let lq = care(&p, &CareOptions::default()).unwrap();
    assert!(lq.residual < 1e-9 && h.residual < 1e-9, "{:e} {:e}", lq.residual, h.residual);
    // Gains K = B₂ᵀX agree to the accuracy the conditioning allows.
    let kh = b2.transpose() * &h.x;
    let rel = (&kh - &lq.k).norm_l2() / lq.k.norm_l2();
    assert!(rel < 1e-5, "gains differ by {rel:e}");
}

/// Beyond working precision (n = 100, γ = 10⁶: the basis `U₁₁` of the stable subspace has
/// `rcond ≈ 10⁻¹⁶`) the solver must say so — never return a "solution" whose closed loop is
/// unstable.
#[test]
fn hinf_care_beyond_working_precision_is_an_error_not_a_wrong_answer() {
    let n = 100;
    let (a, b1, b2, c1) = plant(100, n);
    for gamma in [1e4, 1e6, 1e10] {
        let (g, q) = hinf_data(&b1, &b2, &c1, gamma);
        match care_hamiltonian(a.as_ref(), g.as_ref(), q.as_ref(), &CareOptions::default()) {
            Ok(sol) => {
                assert!(sol.closed_loop_poles.iter().all(|l| l.re < 0.0), "γ = {gamma:e}");
                assert!(sol.residual < 1e-8, "γ = {gamma:e}: residual {:e}", sol.residual);
            }
            Err(
                RiccatiError::NoStabilizingSolution { .. } | RiccatiError::NotStabilizing { .. },
            ) => {}
            Err(e) => panic!("γ = {gamma:e}: unexpected error {e}"),
        }
    }
}
