//! Mixed-μ (D, G)-K iteration (dkit issue #8) on a spring–mass–damper with real uncertain
//! mass, damping and stiffness: against complex D-K with the same mixed analysis.

use dscale::BlockStructure;
use faer::Mat;
use mu::{Refinement, SweepOptions, UpperChoice, mussv_system};
use statespace::Ss;
use statespace::freq::logspace;
use statespace::interconnect::lft_lower;
use synth::musyn::{MusynOptions, MusynProblem, OmegaGrid, musyn};

/// m ẍ + c ẋ + k x = u + d with m = 3(1 + 0.4δm), c = 1(1 + 0.2δc), k = 2(1 + 0.3δk), δ real
/// in [−1, 1]; performance z1 = Wp·x (Wp = kp/(s + 0.01)), z2 = wu·u; measurement
/// y = x + wn·n. Inputs [u_m, u_c, u_k, d, n, u], outputs [y_m, y_c, y_k, z1, z2, y].
fn msd(kp: f64, wu: f64, wn: f64) -> Ss {
    let (m, c, k) = (3.0, 1.0, 2.0);
    let (pm, pc, pk) = (0.4, 0.2, 0.3);
    // f = u + d − k x1 − u_k − c x2 − u_c; ẍ = f/m − pm u_m.
    // inputs:        u_m  u_c   u_k   d    n    u
    let fin = [0.0, -1.0, -1.0, 1.0, 0.0, 1.0];
    let a = Mat::from_fn(3, 3, |i, j| match (i, j) {
        (0, 1) => 1.0,
        (1, 0) => -k / m,
        (1, 1) => -c / m,
        (2, 0) => 1.0,
        (2, 2) => -0.01,
        _ => 0.0,
    });
    let b = Mat::from_fn(3, 6, |i, j| match i {
        1 => fin[j] / m - if j == 0 { pm } else { 0.0 },
        _ => 0.0,
    });
    let c_ = Mat::from_fn(6, 3, |i, j| match (i, j) {
        (0, 0) => -k / m,
        (0, 1) => -c / m,
        (1, 1) => pc * c,
        (2, 0) => pk * k,
        (3, 2) => kp,
        (5, 0) => 1.0,
        _ => 0.0,
    });
    let d = Mat::from_fn(6, 6, |i, j| match i {
        0 => fin[j] / m - if j == 0 { pm } else { 0.0 },
        4 if j == 5 => wu,
        5 if j == 4 => wn,
        _ => 0.0,
    });
    Ss::new(a, b, c_, d).unwrap()
}

fn structure() -> BlockStructure {
    BlockStructure::from_matlab(&[[-1, 0], [-1, 0], [-1, 0], [2, 2]]).unwrap()
}

fn mixed_peak(p: &Ss, k: &Ss, omega: &[f64]) -> f64 {
    let cl = lft_lower(p, k, 1, 1).unwrap();
    let opts = SweepOptions {
        upper: UpperChoice::Lmi,
        refinement: Refinement::Off,
        ..SweepOptions::default()
    };
    mussv_system(&cl, &structure(), Some(omega), &opts).unwrap().peak_upper
}

/// The (D, G)-K iteration against complex D-K, both judged by the same mixed analysis (LMI
/// D, G upper bound on the grid): same first iteration (same K-step on the unscaled plant),
/// a lower final mixed bound for the mixed design, never above its first iteration, every H
/// fit stable and minimum phase, the G fits and their errors reported.
#[test]
fn mixed_design_beats_complex_design_on_real_parameters() {
    let p = msd(0.1, 0.1, 0.05);
    let omega = logspace(-2.0, 2.0, 41);
    let s = structure();
    let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
    let run = |mixed: bool| {
        let opts = MusynOptions {
            max_iter: 4,
            mixed_mu: mixed,
            omega: OmegaGrid::Given(omega.clone()),
            ..MusynOptions::default()
        };
        musyn(&prob, &opts).unwrap()
    };
    let complex = run(false);
    let mixed = run(true);
    let complex_mixed_peak = mixed_peak(&p, &complex.controller, &omega);
    // The reported μ of the mixed design is the mixed bound of its closed loop.
    let again = mixed_peak(&p, &mixed.controller, &omega);
    assert!((again - mixed.mu_peak).abs() <= 1e-6 * again, "{again} vs {}", mixed.mu_peak);
    assert!(
        mixed.mu_peak < complex_mixed_peak,
        "mixed design {} not below the complex design's mixed μ {complex_mixed_peak}",
        mixed.mu_peak
    );
    // Iteration 1 is the same K-step: same γ and controller order; its mixed μ is the
    // complex design's first controller analysed with the mixed bound.
    let (c1, m1) = (&complex.history[0], &mixed.history[0]);
    assert!((c1.gamma - m1.gamma).abs() <= 1e-9 * c1.gamma);
    assert_eq!(c1.controller_order, m1.controller_order);
    assert!(m1.mu_peak <= c1.mu_peak * (1.0 + 1e-6));
    assert!(m1.g_fit.is_none() && c1.g_fit.is_none());
    // Never above the first iteration.
    assert!(mixed.mu_peak <= m1.mu_peak);
    // Every later iteration carries its G fit: stable, minimum-phase H, errors reported.
    assert!(mixed.history.len() >= 2);
    for r in &mixed.history[1..] {
        let g = r.g_fit.as_ref().expect("G fit of a mixed iteration");
        assert!(g.h_minimum_phase, "{g:?}");
        assert_eq!(g.real_blocks, vec![0, 1, 2]);
        assert_eq!(g.h_orders.len(), 3);
        assert!(g.order <= synth::tol::MUSYN_MIXED_G_MAX_ORDER);
        assert!(g.max_scaled_error.is_finite() && g.max_weighted_error.is_finite());
        assert!(g.scaled_peak.is_finite() && g.scaled_norm >= g.scaled_peak * (1.0 - 1e-3));
        assert!(g.beta > 0.0 && g.beta.is_finite());
    }
    assert!(complex.history.iter().all(|r| r.g_fit.is_none()));
    assert!(mixed.g_scalings.is_some() || mixed.best_iteration == mixed.history.len());
}

/// A random stable 2-state plant with one real parameter and a 1×1 performance block:
/// inputs [u_r, w, u], outputs [y_r, z, y] (D12, D21 nonzero so the K-step is regular).
fn random_plant(seed: u64) -> Ss {
    let mut g = testkit::strategies::rng(seed);
    let a = testkit::strategies::random_stable(&mut g, 2);
    let b = testkit::strategies::random_mat(&mut g, 2, 3);
    let c = testkit::strategies::random_mat(&mut g, 3, 2);
    let d = Mat::from_fn(3, 3, |i, j| match (i, j) {
        (0, 2) | (1, 2) => 0.5,
        (2, 1) => 1.0,
        _ => 0.0,
    });
    Ss::new(a, b, c, d).unwrap()
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(8))]

    /// Without the β search: the best mixed peak is never above the first iteration's, every
    /// reported μ is the mixed bound of its loop, and every H fit is stable and minimum phase.
    #[test]
    fn mixed_peak_never_exceeds_the_first_iteration(seed in 0u64..10_000) {
        let p = random_plant(seed);
        let s = BlockStructure::from_matlab(&[[-1, 0], [1, 1]]).unwrap();
        let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
        let opts = MusynOptions {
            max_iter: 3,
            mixed_mu: true,
            // The K-step at the sweep's peak β (the β search has its own property below).
            mixed_beta_search: false,
            omega: OmegaGrid::Given(logspace(-1.0, 1.0, 9)),
            ..MusynOptions::default()
        };
        let sol = musyn(&prob, &opts).unwrap();
        proptest::prop_assert!(sol.mu_peak <= sol.history[0].mu_peak);
        for r in &sol.history {
            if let Some(g) = &r.g_fit {
                proptest::prop_assert!(g.h_minimum_phase, "{g:?}");
            }
        }
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(4))]

    /// With the K-step's β search: the best mixed peak is still never above the first
    /// iteration's; every G-step's chosen β is its smallest feasible trial (if any trial was
    /// feasible) and the search keeps to its trial budget.
    #[test]
    fn beta_search_keeps_the_peak_at_or_below_the_first_iteration(seed in 0u64..10_000) {
        let p = random_plant(seed);
        let s = BlockStructure::from_matlab(&[[-1, 0], [1, 1]]).unwrap();
        let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
        let opts = MusynOptions {
            max_iter: 3,
            mixed_mu: true,
            mixed_beta_search: true,
            omega: OmegaGrid::Given(logspace(-1.0, 1.0, 9)),
            ..MusynOptions::default()
        };
        let sol = musyn(&prob, &opts).unwrap();
        proptest::prop_assert!(sol.mu_peak <= sol.history[0].mu_peak);
        for r in &sol.history {
            if let Some(g) = &r.g_fit {
                // (Empty after a failed K-step: the restart's G-step keeps β at the peak.)
                let t = &g.beta_trials;
                proptest::prop_assert!(t.len() <= synth::tol::MUSYN_MIXED_BETA_MAX_TRIALS + 1);
                if let Some(min_feasible) =
                    t.iter().filter(|t| t.feasible).map(|t| t.beta).reduce(f64::min)
                {
                    proptest::prop_assert_eq!(g.beta, min_feasible);
                }
            }
        }
    }
}

/// Timing breakdown of the mixed sweep of the first (D, G)-K controller of the
/// spring–mass–damper (issue #8 profile; `cargo test --release -p synth --test musyn_mixed
/// -- --ignored --nocapture profile`): per point the D, G LMI bound warm-started from the
/// previous point, the power-iteration lower bound, and the whole sweep.
#[test]
#[ignore = "profile, prints timings"]
#[allow(clippy::print_stderr)]
fn profile_mixed_sweep_of_the_first_controller() {
    use std::time::Instant;
    let p = msd(0.1, 0.1, 0.05);
    let k = synth::hinfsyn(
        &synth::HinfProblem { plant: &p, nmeas: 1, ncon: 1 },
        &synth::HinfOptions::default(),
    )
    .unwrap()
    .controller;
    let cl = lft_lower(&p, &k, 1, 1).unwrap();
    let s = structure();
    let omega = logspace(-2.0, 2.0, 41);
    let r = statespace::freq::freqresp(&cl, &omega).unwrap();
    let t = Instant::now();
    let (mut prev, mut solves) = (None::<dscale::UpperBound>, 0);
    for m in &r.values {
        let o = dscale::LmiOptions {
            warm_start: prev.as_ref().map(|p| p.d.clone()),
            warm_start_g: prev.as_ref().and_then(|p| p.g.clone()),
            ..dscale::LmiOptions::default()
        };
        let u = dscale::upper_bound_lmi(m.as_ref(), &s, &o).unwrap();
        solves += u.iterations;
        eprintln!(
            "  {} solves, {:?}, bound {:.9}, rel bracket {:.1e}, max |G|/d² {:.1e}",
            u.iterations,
            u.status,
            u.bound,
            (u.bound - u.lower_bracket) / u.bound,
            u.g.as_ref().map_or(0.0, |g| g
                .blocks()
                .iter()
                .zip(u.d.blocks())
                .filter_map(|(g, d)| g
                    .as_ref()
                    .map(|g| g[(0, 0)].re.abs() / d[(0, 0)].norm().powi(2)))
                .fold(0.0, f64::max))
        );
        prev = Some(u);
    }
    // Bound against the SDP budget at the points whose optimum looks unbounded.
    for (i, m) in r.values.iter().enumerate().skip(16).step_by(3).take(6) {
        let full = dscale::upper_bound_lmi(m.as_ref(), &s, &dscale::LmiOptions::default()).unwrap();
        let line: Vec<String> = [8usize, 10, 12, 15, 20, 25, 30]
            .iter()
            .map(|&n| {
                let o = dscale::LmiOptions { max_solves: n, ..dscale::LmiOptions::default() };
                let u = dscale::upper_bound_lmi(m.as_ref(), &s, &o).unwrap();
                format!(
                    "{n}: {:.1e}/{:.1e}",
                    u.bound / full.bound - 1.0,
                    (u.bound - u.lower_bracket) / u.bound
                )
            })
            .collect();
        eprintln!("  point {i} ({} solves): {}", full.iterations, line.join("  "));
    }
    eprintln!("LMI warm D, G: {:.1} ms, {solves} solves", t.elapsed().as_secs_f64() * 1e3);
    let t = Instant::now();
    let (mut prev, mut solves) = (None::<dscale::UpperBound>, 0);
    for m in &r.values {
        let o = dscale::LmiOptions {
            warm_start: prev.as_ref().map(|p| p.d.clone()),
            ..dscale::LmiOptions::default()
        };
        let u = dscale::upper_bound_lmi(m.as_ref(), &s, &o).unwrap();
        solves += u.iterations;
        prev = Some(u);
    }
    eprintln!("LMI warm D: {:.1} ms, {solves} solves", t.elapsed().as_secs_f64() * 1e3);
    let sw = SweepOptions::default();
    let t = Instant::now();
    let mut prev: Option<mu::LowerBound> = None;
    for m in &r.values {
        let o = mu::LowerOptions {
            warm_start: prev.as_ref().map(|p| p.vectors.clone()),
            restarts: 0,
            ..sw.lower.clone()
        };
        prev = Some(mu::lower_bound_power(m.as_ref(), &s, &o).unwrap());
    }
    eprintln!("lower warm, no restarts: {:.1} ms", t.elapsed().as_secs_f64() * 1e3);
    let t = Instant::now();
    for m in &r.values {
        let _ = mu::lower_bound_power(m.as_ref(), &s, &sw.lower).unwrap();
    }
    eprintln!(
        "lower cold with {} restarts: {:.1} ms",
        sw.lower.restarts,
        t.elapsed().as_secs_f64() * 1e3
    );
    let t = Instant::now();
    let peak = mixed_peak(&p, &k, &omega);
    eprintln!("sweep: {:.1} ms, peak {peak}", t.elapsed().as_secs_f64() * 1e3);
}

/// The K-step's β search against β fixed at the sweep's peak on the spring–mass–damper
/// (`mixed_msd.mu`'s design: 4 iterations, 41 points), same process, both final mixed μ
/// and times printed (`cargo test --release -p synth --test musyn_mixed -- --ignored
/// --nocapture beta_search`).
#[test]
#[ignore = "measurement, prints μ and times"]
#[allow(clippy::print_stderr)]
fn beta_search_against_fixed_beta_on_the_spring_mass_damper() {
    let p = msd(0.1, 0.1, 0.05);
    let omega = logspace(-2.0, 2.0, 41);
    let s = structure();
    let prob = MusynProblem { plant: &p, structure: &s, nmeas: 1, ncon: 1 };
    for search in [false, true] {
        let opts = MusynOptions {
            max_iter: 4,
            mixed_mu: true,
            mixed_beta_search: search,
            omega: OmegaGrid::Given(omega.clone()),
            ..MusynOptions::default()
        };
        let t = std::time::Instant::now();
        let sol = musyn(&prob, &opts).unwrap();
        let secs = t.elapsed().as_secs_f64();
        let peaks: Vec<String> = sol.history.iter().map(|r| format!("{:.4}", r.mu_peak)).collect();
        eprintln!("β search {search}: μ {:.6} in {secs:.2} s, peaks {peaks:?}", sol.mu_peak);
        for r in &sol.history {
            if let Some(g) = &r.g_fit {
                let tr: Vec<String> = g
                    .beta_trials
                    .iter()
                    .map(|t| format!("{:.4}→γ {:.4}", t.beta, t.gamma))
                    .collect();
                eprintln!("  it {}: β {:.4} trials {tr:?}", r.iteration, g.beta);
            }
        }
        assert!(sol.mu_peak <= sol.history[0].mu_peak);
    }
}
