//! The paper's robot joint (μ-synthesis motion control of a live-maintenance robot, joints
//! 1–2): D-K iteration from an H∞ design that violates robust performance to a μ controller
//! that meets it, then Hankel-norm reduction of the μ controller to 4th order (dkit issue #8).
//!
//! Plant (paper eq. 12): G(s) = b/(s² + 10 s + a), a = 1/16, b = 1.2, both `ureal` ±15 %.
//! The weights are those of `dsl-examples/robot/WEIGHTS.md` (the robot designs' choice; the
//! paper does not print its weights):
//! * input-multiplicative unmodelled dynamics `G·(1 + W_m Δ_m)`, ‖Δ_m‖∞ ≤ 1,
//!   `W_m = makeweight(0.1, 5, 2)` (10 % gain uncertainty at low frequency, 100 % at 5 rad/s,
//!   200 % at high frequency: the second-order model is not trusted above a few rad/s);
//! * performance on the sensitivity `W_p = makeweight(100, 1.3, 0.5)` (|S(0)| ≤ 1 %,
//!   bandwidth about 1.3 rad/s, sensitivity peak ≤ 2), effort `W_u = 0.01`;
//! * generalized plant with inputs `[u_Δa, u_Δb, u_Δm; r, d; u]`, outputs
//!   `[y_Δa, y_Δb, y_Δm; z1, z2; e]`: v = u + u_Δm, y = G(v + d), z1 = W_p(r − y),
//!   z2 = W_u u, e = r − y; blocks δ_a, δ_b, Δ_m (1×1 each) and the full 2×2 performance
//!   block from `[z1, z2]` to `[r, d]`.
//!
//! The real parameters are treated as complex blocks (complex-μ D-K iteration, conservative:
//! a μ < 1 certified this way holds for the real parameters too). D-K options as in
//! `WEIGHTS.md`: fit order 2, 51 frequencies on 10⁻² … 10³ rad/s, at most 8 iterations.
//!
//! The paper reports peak μ 1.1533 → 0.996 in 4 iterations with its (unknown) weights.

use dscale::{BlockStructure, FitOrder};
use faer::Mat;
use mu::{Refinement, SweepOptions, mussv_system};
use statespace::Ss;
use statespace::analysis::is_stable;
use statespace::freq::logspace;
use statespace::interconnect::lft_lower;
use synth::musyn::{MusynOptions, MusynProblem, OmegaGrid, musyn};
use synth::{HinfOptions, HinfProblem, hinfsyn, makeweight};

const A0: f64 = 1.0 / 16.0;
const B0: f64 = 1.2;
const SPREAD: f64 = 0.15;
const W_U: f64 = 0.01;

/// `(A, B, C, D)` of a first-order weight as scalars.
fn first_order(w: &Ss) -> (f64, f64, f64, f64) {
    assert_eq!(w.nstates(), 1);
    (w.a()[(0, 0)], w.b()[(0, 0)], w.c()[(0, 0)], w.d()[(0, 0)])
}

/// The generalized plant, states `[y, ẏ, x_m, x_p]`.
fn joint_plant() -> Ss {
    let (am, bm, cm, dm) = first_order(&makeweight(0.1, 5.0, 2.0, 1).unwrap());
    let (ap, bp, cp, dp) = first_order(&makeweight(100.0, 1.3, 0.5, 1).unwrap());
    // Inputs: 0 u_Δa, 1 u_Δb, 2 u_Δm, 3 r, 4 d, 5 u. Outputs: 0 y_Δa, 1 y_Δb, 2 y_Δm,
    // 3 z1, 4 z2, 5 e.
    let mut a = Mat::<f64>::zeros(4, 4);
    let mut b = Mat::<f64>::zeros(4, 6);
    let mut c = Mat::<f64>::zeros(6, 4);
    let mut d = Mat::<f64>::zeros(6, 6);
    // ÿ = −a y − 10 ẏ + b (u + u_Δm + d), with a = a0 + u_Δa-channel, b = b0 + u_Δb-channel.
    a[(0, 1)] = 1.0;
    a[(1, 0)] = -A0;
    a[(1, 1)] = -10.0;
    b[(1, 0)] = -1.0;
    b[(1, 1)] = 1.0;
    for j in [2, 4, 5] {
        b[(1, j)] = B0;
    }
    // W_m on u, W_p on r − y.
    a[(2, 2)] = am;
    b[(2, 5)] = bm;
    a[(3, 3)] = ap;
    a[(3, 0)] = -bp;
    b[(3, 3)] = bp;
    // y_Δa = 0.15 a0 y (δ_a multiplies a0·y), y_Δb = 0.15 b0 (u + u_Δm + d).
    c[(0, 0)] = SPREAD * A0;
    for j in [2, 4, 5] {
        d[(1, j)] = SPREAD * B0;
    }
    // y_Δm = W_m u.
    c[(2, 2)] = cm;
    d[(2, 5)] = dm;
    // z1 = W_p (r − y), z2 = W_u u, e = r − y.
    c[(3, 3)] = cp;
    c[(3, 0)] = -dp;
    d[(3, 3)] = dp;
    d[(4, 5)] = W_U;
    c[(5, 0)] = -1.0;
    d[(5, 3)] = 1.0;
    Ss::new(a, b, c, d).unwrap()
}

/// The nominal plant: the Δ channels removed (inputs `[r, d, u]`, outputs `[z1, z2, e]`).
fn nominal(p: &Ss) -> Ss {
    let keep = [3, 4, 5];
    Ss::new(
        p.a().to_owned(),
        Mat::from_fn(4, 3, |i, j| p.b()[(i, keep[j])]),
        Mat::from_fn(3, 4, |i, j| p.c()[(keep[i], j)]),
        Mat::from_fn(3, 3, |i, j| p.d()[(keep[i], keep[j])]),
    )
    .unwrap()
}

fn structure() -> BlockStructure {
    BlockStructure::from_matlab(&[[1, 1], [1, 1], [1, 1], [2, 2]]).unwrap()
}

#[test]
fn joint_plant_has_the_model_of_the_paper() {
    // Nominal G(0) = b/a = 19.2 from (d → y) = −e with r = 0.
    let p = joint_plant();
    let g0 = statespace::freq::freqresp(&p, &[1e-9]).unwrap().values[0][(5, 4)];
    assert!((g0.re + B0 / A0).abs() < 1e-6, "{g0}");
    assert_eq!(nominal(&p).ninputs(), 3);
}

#[test]
fn nominal_hinf_design_violates_robust_performance() {
    let p = joint_plant();
    let omega = logspace(-2.0, 3.0, 51);
    let sweep_opts = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };
    let hinf =
        hinfsyn(&HinfProblem { plant: &nominal(&p), nmeas: 1, ncon: 1 }, &HinfOptions::default())
            .unwrap();
    // Nominal performance holds (γ < 1) ...
    assert!(hinf.gamma < 1.0, "nominal performance γ = {}", hinf.gamma);
    let cl = lft_lower(&p, &hinf.controller, 1, 1).unwrap();
    assert!(is_stable(&cl).unwrap());
    // ... robust performance does not.
    let mu_hinf = mussv_system(&cl, &structure(), Some(&omega), &sweep_opts).unwrap().peak_upper;
    assert!(mu_hinf > 1.0, "H∞ controller: robust-performance μ = {mu_hinf}");
}

/// Measured (fit order 2, 51 frequencies on 10⁻² … 10³ rad/s), with the fits kept near
/// the end data beyond the grid and the performance block as the D-step's reference:
/// peak μ per iteration 2.354, 1.205, 0.983, 0.953, 0.9525, 0.9525, 0.9525 (γ within 1 %
/// of μ in every iteration; stop: no improvement), best 0.9525 at iteration 5; the
/// 4th-order Hankel-norm reduction of that 16-state controller has μ = 0.957. Before
/// (fits free to drift by 10× beyond the grid): 2.354, 1.809, 1.121, 1.016, 0.953, 1.006,
/// 0.955, 1.387 with γ = 3.47 at iteration 2 and 2.78 at iteration 8: the scaled plant's
/// H∞ norm peaked off the grid (1.94 at 10⁷ rad/s against 0.98 on it).
#[test]
fn joint_dk_iteration_reaches_robust_performance_and_survives_reduction() {
    let p = joint_plant();
    let blk = structure();
    let omega = logspace(-2.0, 3.0, 51);
    let sweep_opts = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };

    // The nominal H∞ design violates robust performance.
    let hinf =
        hinfsyn(&HinfProblem { plant: &nominal(&p), nmeas: 1, ncon: 1 }, &HinfOptions::default())
            .unwrap();
    assert!(hinf.gamma < 1.0, "nominal performance γ = {}", hinf.gamma);
    let cl = lft_lower(&p, &hinf.controller, 1, 1).unwrap();
    let mu_hinf = mussv_system(&cl, &blk, Some(&omega), &sweep_opts).unwrap().peak_upper;
    assert!(mu_hinf > 1.0, "H∞ controller: robust-performance μ = {mu_hinf}");

    let opts = MusynOptions {
        max_iter: 8,
        fit_order: FitOrder::Fixed(2),
        omega: OmegaGrid::Given(omega.clone()),
        target_mu: None,
        reduce_to: Some(4),
        ..MusynOptions::default()
    };
    let sol =
        musyn(&MusynProblem { plant: &p, structure: &blk, nmeas: 1, ncon: 1 }, &opts).unwrap();
    let peaks: Vec<f64> = sol.history.iter().map(|r| r.mu_peak).collect();
    // The first D-K iteration (H∞ with the Δ channels unscaled) is far from robust
    // performance; the iteration reaches μ < 1 (the paper: in 4 iterations; here 4 or 5
    // in the runs measured).
    assert!(peaks[0] > 1.0, "{peaks:?}");
    let best_full = peaks.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(best_full < 1.0, "{peaks:?} ({:?})", sol.stop);
    assert!(sol.mu_peak <= peaks[0]);
    // Off-grid behaviour of the fits (issue #8, item 6): each K-step's γ bounds the scaled
    // loop's H∞ norm over all frequencies, μ is its structured value on the grid; with
    // fits that stay near the data beyond the grid the two stay close.
    for r in sol.history.iter().skip(1).filter(|r| r.k_step_failure.is_none()) {
        assert!(
            r.gamma <= 1.1 * r.mu_peak,
            "iteration {}: γ {} vs μ {}",
            r.iteration,
            r.gamma,
            r.mu_peak
        );
    }
    // A damped D-step only follows an iteration worse than the best by the restart margin,
    // or a failed K-step.
    for k in 1..sol.history.len() {
        if sol.history[k].damping < 1.0 {
            let prev = &sol.history[k - 1];
            let best_before = peaks[..k - 1].iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                prev.k_step_failure.is_some()
                    || prev.mu_peak > best_before * (1.0 + synth::tol::MUSYN_RESTART_MARGIN),
                "{:?}",
                sol.history.iter().map(ToString::to_string).collect::<Vec<_>>()
            );
        }
    }

    // The 4th-order Hankel-norm reduction keeps μ < 1.
    let red = sol.reduction.as_ref().expect("reduction requested");
    assert!(red.stable && red.accepted, "{red:?} (full-order μ {best_full})");
    assert_eq!(red.order, 4);
    assert_eq!(sol.controller.nstates(), 4);
    assert!(red.mu_peak < 1.0, "reduced μ {}", red.mu_peak);
    assert_eq!(sol.mu_peak, red.mu_peak);
    assert!(is_stable(&sol.closed_loop).unwrap());
    // Independent check of the reduced controller's μ on the grid.
    let cl = lft_lower(&p, &sol.controller, 1, 1).unwrap();
    let check = mussv_system(&cl, &blk, Some(&omega), &sweep_opts).unwrap();
    assert!((check.peak_upper - red.mu_peak).abs() <= 1e-6 * red.mu_peak);
    assert!(sol.timing.total > 0.0);
}
