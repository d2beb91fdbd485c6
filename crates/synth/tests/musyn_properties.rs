//! Properties of `musyn` on random robust-performance problems (dkit issue #8): the kept
//! controller's peak μ is never above the first iteration's, every fitted D used by a
//! K-step is stable and minimum phase with its magnitude error reported, and the per-step
//! timing adds up.

use dscale::BlockStructure;
use proptest::prelude::*;
use statespace::Ss;
use statespace::analysis::is_stable;
use statespace::freq::{freqresp, logspace};
use synth::musyn::{MusynOptions, MusynProblem, OmegaGrid, musyn};
use testkit::strategies::{random_mat, random_stable, rng};

/// A random generalized plant with `n` states, inputs `[u_Δ; w; u]` and outputs
/// `[y_Δ; z; y]` (one channel each), `D22 = 0`, and `D12`, `D21` bounded away from zero so
/// that the H∞ assumptions hold.
fn random_plant(seed: u64, n: usize) -> Ss {
    let mut g = rng(seed);
    let a = random_stable(&mut g, n);
    let b = random_mat(&mut g, n, 3);
    let c = random_mat(&mut g, 3, n);
    let mut d = random_mat(&mut g, 3, 3);
    d[(2, 2)] = 0.0;
    for (i, j) in [(0, 2), (1, 2), (2, 0), (2, 1)] {
        d[(i, j)] = d[(i, j)].signum() * (0.3 + d[(i, j)].abs());
    }
    for i in 0..2 {
        for j in 0..2 {
            d[(i, j)] *= 0.3;
        }
    }
    Ss::new(a, b, c, d).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn dk_iteration_never_ends_above_its_first_peak(seed in any::<u64>(), n in 1usize..=3) {
        let p = random_plant(seed, n);
        let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1]]).unwrap();
        let opts = MusynOptions {
            max_iter: 3,
            omega: OmegaGrid::Given(logspace(-2.0, 2.0, 17)),
            ..MusynOptions::default()
        };
        // A random plant may break an H∞ assumption in the first K-step.
        let Ok(sol) = musyn(&MusynProblem { plant: &p, structure: &blk, nmeas: 1, ncon: 1 }, &opts) else {
            return Err(TestCaseError::reject("first K-step failed"));
        };
        let first = sol.history[0].mu_peak;
        prop_assert!(sol.mu_peak <= first, "final {} above first {first}", sol.mu_peak);
        prop_assert!(is_stable(&sol.closed_loop).unwrap());
        let w = logspace(-2.0, 2.0, 17);
        // The best iteration is the one reported, and a failed K-step leaves no curve.
        let best = sol.history.iter().map(|r| r.mu_peak).fold(f64::INFINITY, f64::min);
        prop_assert_eq!(sol.history[sol.best_iteration - 1].mu_peak, best);
        for r in &sol.history {
            prop_assert!(r.damping > 0.0 && r.damping <= 1.0);
            if r.k_step_failure.is_some() {
                prop_assert!(r.mu_peak.is_infinite() && r.mu_curve.is_empty());
            } else {
                prop_assert_eq!(r.mu_curve.len(), w.len());
            }
        }
        for r in &sol.history[1..] {
            let d = r.d_fit.as_ref().expect("every K-step after the first uses fitted scalings");
            prop_assert_eq!(d.orders(), r.fit_orders.clone());
            prop_assert!((d.max_log_error - r.fit_max_log_error).abs() == 0.0);
            for e in d.per_block.iter().flat_map(|b| &b.entries) {
                prop_assert!(is_stable(&e.system).unwrap() && is_stable(&e.inverse).unwrap());
                prop_assert!(e.poles.iter().chain(&e.zeros).all(|z| z.re < 0.0));
                prop_assert!(e.max_log_error.is_finite() && e.max_log_error >= 0.0);
                prop_assert!(e.max_log_error <= d.max_log_error);
                // D·D⁻¹ = 1: the inverse is the inverse.
                let f = freqresp(&e.system, &w).unwrap();
                let fi = freqresp(&e.inverse, &w).unwrap();
                for k in 0..w.len() {
                    let one = f.values[k][(0, 0)] * fi.values[k][(0, 0)];
                    prop_assert!((one.re - 1.0).abs() < 1e-8 && one.im.abs() < 1e-8);
                }
            }
        }
        let t = sol.timing;
        let sum: f64 = sol.history.iter().map(|r| r.timing.k_step + r.timing.mu_sweep + r.timing.fitting).sum();
        prop_assert!((sum - (t.k_step + t.mu_sweep + t.fitting)).abs() <= 1e-9 * t.total.max(1.0));
        prop_assert!(sum <= t.total * 1.01 + 1e-3);
    }
}

#[test]
fn random_plant_has_the_channels_of_the_structure() {
    let p = random_plant(1, 2);
    assert_eq!((p.ninputs(), p.noutputs(), p.nstates()), (3, 3, 2));
    assert_eq!(p.d()[(2, 2)], 0.0);
}
