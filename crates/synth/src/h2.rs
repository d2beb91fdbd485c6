//! `h2syn`: optimal H2 output feedback (LQG) by two Riccati equations.
//!
//! $$ \min_{K \text{ stabilizing}} \| F_l(P, K) \|_2 $$
//!
//! With `D11 = 0`, `D12` of full column rank and `D21` of full row rank, the optimal
//! controller is the observer-based one of the two decoupled Riccati equations
//! $$ A^\top X + X A - (X B_2 + C_1^\top D_{12})(D_{12}^\top D_{12})^{-1}(B_2^\top X + D_{12}^\top C_1) +
//!    C_1^\top C_1 = 0, $$
//! $$ A Y + Y A^\top - (Y C_2^\top + B_1 D_{21}^\top)(D_{21} D_{21}^\top)^{-1}(C_2 Y + D_{21} B_1^\top) +
//!    B_1 B_1^\top = 0, $$
//! `F = −(D12ᵀD12)⁻¹(B2ᵀX + D12ᵀC1)`, `L = −(YC2ᵀ + B1D21ᵀ)(D21D21ᵀ)⁻¹` and
//! `K = [A + B2F + LC2, −L; F, 0]`, shifted back for `D22 ≠ 0`.
//!
//! References: J. C. Doyle, K. Glover, P. P. Khargonekar, B. A. Francis, *IEEE TAC* 34(8)
//! (1989), §III; K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control* (1996),
//! Theorem 14.7 (general `D12`, `D21` without normalisation); SLICOT `SB10HD`.

use faer::Mat;
use riccati::{CareOptions, CareProblem, care};
use statespace::Ss;
use statespace::interconnect::lft_lower;

use crate::error::{Result, SynthError};
use crate::plant::{self, Controller, SynthProblem, frob};
use crate::tol;

/// An H2 synthesis problem (see [`SynthProblem`]).
pub type H2Problem<'a> = SynthProblem<'a>;

/// Options of [`h2syn`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct H2Options {
    /// Options of the two Riccati solves.
    pub riccati: CareOptions,
}

/// The optimal H2 controller and its certificates.
#[derive(Debug, Clone)]
pub struct H2Solution {
    /// The optimal controller `K` (`ncon × nmeas`, strictly proper unless `D22 ≠ 0`).
    pub controller: Ss,
    /// The closed loop `F_l(P, K)`.
    pub closed_loop: Ss,
    /// `‖F_l(P, K)‖₂` ([`statespace::norm::h2norm`] of the closed loop).
    pub h2_norm: f64,
    /// Control Riccati solution `X2`.
    pub x2: Mat<f64>,
    /// Filter Riccati solution `Y2`.
    pub y2: Mat<f64>,
    /// Relative residuals of the two Riccati equations.
    pub residual: [f64; 2],
    /// Reciprocal condition numbers of the Riccati bases (control, filter), as
    /// [`riccati::CareSolution::rcond`].
    pub rcond: [f64; 2],
}

/// Optimal H2 synthesis for a generalized plant.
///
/// # Arguments
///
/// `p` — the plant and its partition (as for [`crate::hinfsyn`]); `opts` — Riccati options.
///
/// # Tolerances
///
/// `D11 = 0` when `‖D11‖_F ≤ tol::D11_ZERO · max(1, ‖D‖_F)`; rank tests as
/// [`crate::hinfsyn`].
///
/// # Errors
///
/// * [`SynthError::Partition`], [`SynthError::DiscreteTime`] for bad input.
/// * [`SynthError::NotStabilizable`], [`SynthError::NotDetectable`],
///   [`SynthError::D12RankDeficient`], [`SynthError::D21RankDeficient`],
///   [`SynthError::P12ImaginaryAxisZero`], [`SynthError::P21ImaginaryAxisZero`] — violated
///   assumptions.
/// * [`SynthError::D11NonZero`] — the H2 norm would be infinite.
/// * [`SynthError::Riccati`] if a Riccati equation cannot be solved.
///
/// # Method
///
/// Doyle–Glover–Khargonekar–Francis (1989) / Zhou–Doyle–Glover Theorem 14.7: two
/// stabilizing CARE solutions with cross terms ([`riccati::care`], Laub's Schur method and
/// Newton refinement), observer-based controller.
///
/// # Example
///
/// ```
/// use faer::mat;
/// use statespace::Ss;
/// use synth::{H2Options, H2Problem, h2syn};
/// let p = Ss::new(
///     mat![[1.0]],
///     mat![[1.0, 0.0, 1.0]],
///     mat![[1.0], [0.0], [1.0]],
///     mat![[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
/// )?;
/// let sol = h2syn(&H2Problem { plant: &p, nmeas: 1, ncon: 1 }, &H2Options::default())?;
/// assert!(statespace::analysis::is_stable(&sol.closed_loop)?);
/// assert!(sol.h2_norm > 0.0);
/// # Ok::<(), synth::SynthError>(())
/// ```
#[doc(alias = "lqg")]
pub fn h2syn(p: &H2Problem<'_>, opts: &H2Options) -> Result<H2Solution> {
    let parts = plant::partition(p)?;
    plant::check_stabilizable_detectable(&parts)?;
    // Rank checks (the normalised plant itself is not needed).
    plant::normalize(&parts)?;
    plant::check_axis_zeros(&parts)?;
    let dn = frob(p.plant.d());
    let d11 = frob(parts.d11.as_ref());
    let d11_tol = tol::D11_ZERO * dn.max(1.0);
    if d11 > d11_tol {
        return Err(SynthError::D11NonZero { norm: d11, tol: d11_tol });
    }
    let (a, b1, b2, c1, c2) = (&parts.a, &parts.b1, &parts.b2, &parts.c1, &parts.c2);
    let (d12, d21) = (&parts.d12, &parts.d21);
    let sym = |m: Mat<f64>| -> Mat<f64> {
        let n = m.nrows();
        Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
    };
    let qx = sym(c1.transpose() * c1);
    let rx = sym(d12.transpose() * d12);
    let sx = c1.transpose() * d12;
    let xs = care(
        &CareProblem {
            a: a.as_ref(),
            b: b2.as_ref(),
            q: qx.as_ref(),
            r: rx.as_ref(),
            s: Some(sx.as_ref()),
        },
        &opts.riccati,
    )?;
    let qy = sym(b1 * b1.transpose());
    let ry = sym(d21 * d21.transpose());
    let sy = b1 * d21.transpose();
    let at = a.transpose().to_owned();
    let c2t = c2.transpose().to_owned();
    let ys = care(
        &CareProblem {
            a: at.as_ref(),
            b: c2t.as_ref(),
            q: qy.as_ref(),
            r: ry.as_ref(),
            s: Some(sy.as_ref()),
        },
        &opts.riccati,
    )?;
    let f = -&xs.k; // m2×n
    let l = -ys.k.transpose().to_owned(); // n×p2
    let m2 = parts.m2();
    let p2 = parts.p2();
    let k0 = Controller { a: a + b2 * &f + &l * c2, b: -&l, c: f, d: Mat::zeros(m2, p2) };
    let controller = k0.shift_d22(parts.d22.as_ref())?.into_ss()?;
    let controller = controller
        .with_input_names(p.plant.output_names()[parts.p1()..].to_vec())?
        .with_output_names(p.plant.input_names()[parts.m1()..].to_vec())?;
    let closed_loop = lft_lower(p.plant, &controller, p.nmeas, p.ncon)?;
    let h2_norm = statespace::norm::h2norm(&closed_loop)?.norm;
    Ok(H2Solution {
        controller,
        closed_loop,
        h2_norm,
        x2: xs.x,
        y2: ys.x,
        residual: [xs.residual, ys.residual],
        rcond: [xs.rcond, ys.rcond],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use testkit::strategies::{random_mat, rng};

    /// LQG of a scalar unstable plant against the closed form: ẋ = x + w1 + u, z = [x; u],
    /// y = x + w2 give X = Y = 1 + √2, F = −X, and (Zhou–Doyle–Glover Theorem 14.7)
    /// ‖T‖₂² = tr(B1ᵀXB1) + tr(F Y Fᵀ) = X + X³.
    #[test]
    fn scalar_lqg_closed_form() {
        let p = Ss::new(
            mat![[1.0]],
            mat![[1.0, 0.0, 1.0]],
            mat![[1.0], [0.0], [1.0]],
            mat![[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        )
        .unwrap();
        let sol =
            h2syn(&H2Problem { plant: &p, nmeas: 1, ncon: 1 }, &H2Options::default()).unwrap();
        let x = 1.0 + 2f64.sqrt();
        assert!((sol.x2[(0, 0)] - x).abs() < 1e-12);
        assert!((sol.y2[(0, 0)] - x).abs() < 1e-12);
        let expected = (x + x * x * x).sqrt();
        assert!((sol.h2_norm - expected).abs() < 1e-10 * expected, "{} vs {expected}", sol.h2_norm);
        assert!(statespace::analysis::is_stable(&sol.closed_loop).unwrap());
    }

    /// Optimality: perturbing the optimal controller's matrices never lowers the H2 norm.
    #[test]
    fn random_plants_are_locally_optimal() {
        for seed in 0..4u64 {
            let mut r = rng(seed);
            let (n, m1, m2, p1, p2) = (4, 3, 1, 3, 1);
            let a = random_mat(&mut r, n, n);
            let b = random_mat(&mut r, n, m1 + m2);
            let c = random_mat(&mut r, p1 + p2, n);
            let mut d = Mat::<f64>::zeros(p1 + p2, m1 + m2);
            d[(p1 - 1, m1)] = 1.0; // D12
            d[(p1, m1 - 1)] = 1.0; // D21
            d[(p1, m1)] = 0.5; // D22 ≠ 0 exercises the loop shift
            let plant = Ss::new(a, b, c, d).unwrap();
            let prob = H2Problem { plant: &plant, nmeas: p2, ncon: m2 };
            let sol = h2syn(&prob, &H2Options::default()).unwrap();
            assert!(statespace::analysis::is_stable(&sol.closed_loop).unwrap());
            let k = &sol.controller;
            for trial in 0..4 {
                let mut rr = rng(100 + trial);
                let eps = 1e-3;
                let da = random_mat(&mut rr, k.nstates(), k.nstates()) * eps;
                let db = random_mat(&mut rr, k.nstates(), p2) * eps;
                let dc = random_mat(&mut rr, m2, k.nstates()) * eps;
                let kp =
                    k.rebuild(k.a() + &da, k.b() + &db, k.c() + &dc, k.d().to_owned()).unwrap();
                let cl = lft_lower(&plant, &kp, p2, m2).unwrap();
                if statespace::analysis::is_stable(&cl).unwrap() {
                    let h = statespace::norm::h2norm(&cl).unwrap().norm;
                    assert!(h >= sol.h2_norm * (1.0 - 1e-9), "seed {seed}: {h} < {}", sol.h2_norm);
                }
            }
        }
    }

    #[test]
    fn d11_nonzero_is_rejected() {
        let p = Ss::new(
            mat![[-1.0]],
            mat![[1.0, 1.0]],
            mat![[1.0], [1.0]],
            mat![[0.5, 1.0], [1.0, 0.0]],
        )
        .unwrap();
        let e =
            h2syn(&H2Problem { plant: &p, nmeas: 1, ncon: 1 }, &H2Options::default()).unwrap_err();
        assert!(matches!(e, SynthError::D11NonZero { .. }), "{e}");
    }
}
