//! Skogestad & Postlethwaite's distillation-column μ-synthesis by D-K iteration
//! ("Multivariable Feedback Control", 2nd ed. 2005, §8.12.4, Table 8.2).
//!
//! Plant and weights: G = 1/(75s+1)·[87.8 −86.4; 108.2 −109.6], input uncertainty
//! W_I = (s+0.2)/(0.5s+1)·I₂, performance W_P = 0.5(10s+1)/(10s+10⁻⁵)·I₂ (the book's
//! MATLAB code: `Wp = 0.5*tf([10 1],[10 1.e-5])`), blk = [1 1; 1 1; 2 2],
//! ω = logspace(−3, 3, 61).
//!
//! The generalized plant is the book's `sysic` interconnection: inputs
//! `[u_Δ (2); w (2); u (2)]`, outputs `[y_Δ (2); z (2); v (2)]` with
//!   y_Δ = W_I u,  z = W_P (G (u + u_Δ) + w),  v = −(G (u + u_Δ) + w),
//! i.e. `outputvar = '[Wi; Wp; -G-w]'`, `input_to_G = '[u+ydel]'`, `input_to_Wp = '[G+w]'`,
//! `input_to_Wi = '[u]'`.
//!
//! Published peak μ per iteration: MATLAB (Robust Control Toolbox) 1.1798, 1.0275, 1.0207,
//! …, ≈ 0.9975; μ-Tools 1.1818, 1.0238, 1.0189; the μ-optimal controller reaches 0.974.

use std::cell::RefCell;

use dscale::BlockStructure;
use faer::Mat;
use statespace::Ss;
use statespace::analysis::{is_stable, zeros};
use statespace::freq::logspace;
use synth::musyn::{DFitMethod, MusynOptions, MusynProblem, OmegaGrid, musyn};

/// The book's interconnection, with states `[x_G (2); x_I (2); x_P (2)]`:
/// G = G0/(75s+1): ẋ_G = −x_G/75 + (u + u_Δ)/75, G·(u+u_Δ) = G0 x_G;
/// W_I = 2 − 3.6/(s+2): ẋ_I = −2x_I + u, y_Δ = −3.6 x_I + 2u;
/// W_P = 0.5(s+0.1)/(s+10⁻⁶) = 0.5 + 0.5(0.1−10⁻⁶)/(s+10⁻⁶): ẋ_P = −10⁻⁶ x_P + e,
/// z = 0.5(0.1−10⁻⁶) x_P + 0.5 e with e = G0 x_G + w.
fn distillation_plant() -> Ss {
    let g0 = [[87.8, -86.4], [108.2, -109.6]];
    let eps = 1e-6;
    let mut a = Mat::<f64>::zeros(6, 6);
    let mut b = Mat::<f64>::zeros(6, 6);
    let mut c = Mat::<f64>::zeros(6, 6);
    let mut d = Mat::<f64>::zeros(6, 6);
    for i in 0..2 {
        // x_G
        a[(i, i)] = -1.0 / 75.0;
        b[(i, i)] = 1.0 / 75.0; // u_Δ
        b[(i, 4 + i)] = 1.0 / 75.0; // u
        // x_I
        a[(2 + i, 2 + i)] = -2.0;
        b[(2 + i, 4 + i)] = 1.0;
        // x_P
        a[(4 + i, 4 + i)] = -eps;
        for j in 0..2 {
            a[(4 + i, j)] = g0[i][j];
        }
        b[(4 + i, 2 + i)] = 1.0; // w
        // y_Δ
        c[(i, 2 + i)] = -3.6;
        d[(i, 4 + i)] = 2.0;
        // z
        for j in 0..2 {
            c[(2 + i, j)] = 0.5 * g0[i][j];
            c[(4 + i, j)] = -g0[i][j];
        }
        c[(2 + i, 4 + i)] = 0.5 * (0.1 - eps);
        d[(2 + i, 2 + i)] = 0.5;
        // v
        d[(4 + i, 2 + i)] = -1.0;
    }
    Ss::new(a, b, c, d).unwrap()
}

#[test]
fn distillation_dk_iteration_follows_the_published_trajectory() {
    let p = distillation_plant();
    let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap();
    let lines = RefCell::new(Vec::new());
    let progress = |r: &synth::musyn::IterationRecord| lines.borrow_mut().push(r.to_string());
    let opts = MusynOptions {
        max_iter: 10,
        omega: OmegaGrid::Given(logspace(-3.0, 3.0, 61)),
        // Run all ten iterations unless μ < 1 is reached (the book's goal).
        tol: 1e-6,
        target_mu: Some(1.0),
        progress: Some(&progress),
        ..MusynOptions::default()
    };
    let sol =
        musyn(&MusynProblem { plant: &p, structure: &blk, nmeas: 2, ncon: 2 }, &opts).unwrap();
    let peaks: Vec<f64> = sol.history.iter().map(|r| r.mu_peak).collect();
    assert_eq!(lines.borrow().len(), sol.history.len());

    // First three iterations within 2 % of the published values (MATLAB's toolbox).
    let matlab = [1.1798, 1.0275, 1.0207];
    for (k, (&ours, &theirs)) in peaks.iter().zip(&matlab).enumerate() {
        let rel = (ours - theirs).abs() / theirs;
        assert!(
            rel <= 0.02,
            "iteration {}: peak μ {ours} vs published {theirs} ({:?})",
            k + 1,
            lines.borrow()
        );
    }
    // ≤ 1.00 within ten iterations (MATLAB ends near 0.9975). Measured 2026-12-25: 1.1793,
    // 1.0262, 1.0192, 1.0141, 1.0105, 1.0071, 1.0040, 1.0022, 1.0011, 0.9999 (earlier builds:
    // …, 1.0005, 0.9993; the margin is thin and moves with rounding-level changes of the
    // K-step's Riccati solvers). The performance block is the D-step's reference: with a Δ
    // block as reference, K-steps 6 and 8 failed hinfsyn's assumption checks, and damped
    // restarts got to 1.0053 only. An earlier μ upper bound gave 0.9994 at iteration 4.
    // Never below the μ-optimal floor 0.974 (that would be a wrong μ bound).
    assert!(sol.mu_peak <= 1.0, "best peak μ {} after {:?}", sol.mu_peak, lines.borrow());
    assert!(sol.history.len() <= 10);
    assert!(sol.mu_peak >= 0.974 * 0.995, "{}", sol.mu_peak);
    // Each K-step's γ (the scaled loop's H∞ norm, over all frequencies) stays close to its
    // μ on the grid: the fitted D's do not misbehave off the grid.
    for r in sol.history.iter().skip(1).filter(|r| r.k_step_failure.is_none()) {
        assert!(r.gamma <= 1.1 * r.mu_peak, "{:?}", lines.borrow());
    }
    // The kept controller is never worse than the first iteration's.
    assert!(sol.mu_peak <= peaks[0]);
    assert!(is_stable(&sol.closed_loop).unwrap());
    assert!((sol.robust_performance_margin - 1.0 / sol.mu_peak).abs() < 1e-12);
    // Every fitted D is stable and minimum phase, with its error reported.
    let d = sol.d_scalings.as_ref().expect("fitted scalings of the best iteration");
    for b in &d.per_block {
        for e in &b.entries {
            assert!(is_stable(&e.system).unwrap() && is_stable(&e.inverse).unwrap());
            assert!(zeros(&e.system).unwrap().iter().all(|z| z.re < 0.0));
            assert!(e.max_log_error.is_finite() && e.max_log_error >= 0.0);
        }
    }
    // One block (the D-step's reference) has the normalised constant scaling 1.
    assert!(d.orders().contains(&0));
    // Every D used by a K-step is stable and minimum phase, with its error reported.
    for r in &sol.history[1..] {
        let d = r.d_fit.as_ref().expect("scalings of every K-step after the first");
        assert_eq!(d.orders(), r.fit_orders);
        for e in d.per_block.iter().flat_map(|b| &b.entries) {
            assert!(e.poles.iter().chain(&e.zeros).all(|z| z.re < 0.0));
            assert!(e.max_log_error.is_finite() && e.max_log_error <= r.fit_max_log_error);
        }
    }
    // Per-step timing, per iteration and in total.
    let t = sol.timing;
    assert!(t.k_step + t.mu_sweep + t.fitting <= t.total * 1.01 + 1e-3);
    let per_iter: f64 = sol.history.iter().map(|r| r.timing.fitting).sum();
    assert!((per_iter - t.fitting).abs() <= 1e-9 * t.total.max(1.0));
    for r in &sol.history {
        let s = r.timing;
        assert!((s.k_step + s.mu_sweep + s.fitting - r.seconds).abs() <= 1e-6 + 1e-6 * r.seconds);
    }
}

/// The band D-step ([`DFitMethod::Band`], dkit issue #8) on the same problem: its first
/// three iterations stay within 2 % of the published values, each K-step's γ stays close to
/// its μ (the band fits behave off the grid), and every fitted D is stable and minimum
/// phase with the reference (performance) block constant. Measured (δ = 0.2 %, release
/// build): 1.1793, 1.0300, 1.0231, …, 1.0117 after ten iterations; it is not the default,
/// because ten iterations end higher than with the optimal-D fit (0.9999; see
/// `DFitMethod::Band`).
#[test]
fn distillation_band_d_step_follows_the_published_start() {
    let p = distillation_plant();
    let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap();
    let opts = MusynOptions {
        max_iter: 3,
        omega: OmegaGrid::Given(logspace(-3.0, 3.0, 61)),
        tol: 1e-6,
        d_fit: DFitMethod::Band { slack: 0.0 },
        ..MusynOptions::default()
    };
    let sol =
        musyn(&MusynProblem { plant: &p, structure: &blk, nmeas: 2, ncon: 2 }, &opts).unwrap();
    let peaks: Vec<f64> = sol.history.iter().map(|r| r.mu_peak).collect();
    assert_eq!(peaks.len(), 3);
    for (k, (&ours, &theirs)) in peaks.iter().zip(&[1.1798, 1.0275, 1.0207]).enumerate() {
        assert!((ours - theirs).abs() / theirs <= 0.02, "iteration {}: {ours}", k + 1);
    }
    for r in &sol.history[1..] {
        assert!(r.gamma <= 1.1 * r.mu_peak, "{r}");
        let d = r.d_fit.as_ref().expect("band scalings");
        assert_eq!(d.orders()[2], 0);
        for e in d.per_block.iter().flat_map(|b| &b.entries) {
            assert!(e.poles.iter().chain(&e.zeros).all(|z| z.re < 0.0));
            assert!(e.max_weighted_error.is_finite() && e.max_weighted_error >= 0.0);
        }
    }
}
