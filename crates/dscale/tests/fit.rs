//! D-scale fitting: exact recovery of known stable, minimum-phase D(s) of order 1–3 from
//! samples of |D(jω)|, stability and minimum phase of every fit, reported errors, automatic
//! order selection, and fits of scalings of a block structure.

use dscale::fit::{FitCache, fit_scalings_cached};
use dscale::{Block, BlockStructure, FitOptions, FitOrder, Scalings, fit_magnitude, fit_scalings};
use faer::{Mat, c64};
use proptest::prelude::*;
use rand::Rng;
use statespace::analysis::{is_stable, poles, zeros};
use statespace::freq::{freqresp, logspace};
use testkit::strategies::rng;

/// `|k ∏(jω − zᵢ)/∏(jω − pᵢ)|`.
fn zpk_mag(z: &[c64], p: &[c64], k: f64, w: f64) -> f64 {
    let s = c64::new(0.0, w);
    let mut v = c64::new(k, 0.0);
    for zi in z {
        v *= s - zi;
    }
    for pi in p {
        v /= s - pi;
    }
    v.norm()
}

/// A random conjugate-closed set of `n` left-half-plane roots with moduli in [0.1, 10]
/// (D-scales vary over a few decades; with roots spread over six decades the magnitude
/// data spans twelve and the LPs become too ill conditioned for double precision).
fn random_roots(g: &mut impl Rng, n: usize) -> Vec<c64> {
    let mut out = Vec::new();
    while out.len() < n {
        let r = 10f64.powf(g.random_range(-1.0..1.0));
        if n - out.len() >= 2 && g.random_bool(0.4) {
            // Damping ζ ∈ [0.3, 0.9].
            let zeta: f64 = g.random_range(0.3..0.9);
            let re = -zeta * r;
            let im = r * (1.0 - zeta * zeta).sqrt();
            out.push(c64::new(re, im));
            out.push(c64::new(re, -im));
        } else {
            out.push(c64::new(-r, 0.0));
        }
    }
    out
}

fn check_fit_is_stable_min_phase(f: &dscale::ScalarFit) {
    assert!(is_stable(&f.system).unwrap(), "D not stable: {:?}", poles(&f.system));
    assert!(is_stable(&f.inverse).unwrap(), "D⁻¹ not stable: {:?}", poles(&f.inverse));
    if f.order > 0 {
        assert!(zeros(&f.system).unwrap().iter().all(|z| z.re < 0.0), "not minimum phase");
    }
    assert_eq!(f.system.nstates(), f.order);
    assert_eq!(f.inverse.nstates(), f.order);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A D of order r ∈ 1..=3 sampled on 4 decades is recovered at order r to a small error,
    /// and the fit and its inverse are stable (D minimum phase); D·D⁻¹ = 1 on the grid.
    #[test]
    fn known_minimum_phase_d_is_recovered(seed in any::<u64>(), r in 1usize..=3) {
        let mut g = rng(seed);
        let z = random_roots(&mut g, r);
        let p = random_roots(&mut g, r);
        let k = 10f64.powf(g.random_range(-0.5..0.5));
        let w = logspace(-2.0, 2.0, 41);
        let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, k, w)).collect();
        let f = fit_magnitude(&w, &d, &FitOptions { order: FitOrder::Fixed(r), ..FitOptions::default() }).unwrap();
        prop_assert!(f.order <= r);
        prop_assert!(f.max_log_error < 2e-2, "order {r}: error {} ({:?})", f.max_log_error, f.errors_by_order);
        check_fit_is_stable_min_phase(&f);
        // The reported error is the error of the realization.
        let resp = freqresp(&f.system, &w).unwrap();
        let inv = freqresp(&f.inverse, &w).unwrap();
        let mut worst = 0.0_f64;
        for k in 0..w.len() {
            let v = resp.values[k][(0, 0)];
            worst = worst.max((v.norm().ln() - d[k].ln()).abs());
            prop_assert!((v * inv.values[k][(0, 0)] - c64::new(1.0, 0.0)).norm() < 1e-9);
        }
        prop_assert!((worst - f.max_log_error).abs() < 1e-12);
    }

    /// Automatic order: the error is within the threshold (or the best possible at order
    /// 5), orders below the chosen one were not acceptable, and errors never grow with the
    /// order.
    #[test]
    fn automatic_order_is_the_smallest_acceptable(seed in any::<u64>()) {
        let mut g = rng(seed);
        let r = g.random_range(0..=3);
        let z = random_roots(&mut g, r);
        let p = random_roots(&mut g, r);
        let w = logspace(-2.0, 2.0, 41);
        let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 1.0, w)).collect();
        let f = fit_magnitude(&w, &d, &FitOptions::default()).unwrap();
        check_fit_is_stable_min_phase(&f);
        prop_assert!(f.accepted);
        prop_assert!(f.max_log_error <= 0.05);
        prop_assert!(f.order <= r.max(1));
        for (i, e) in f.errors_by_order.iter().enumerate() {
            if i < f.order { prop_assert!(*e > 0.05, "order {i} had error {e} but {} was chosen", f.order); }
            if i > 0 { prop_assert!(*e <= f.errors_by_order[i - 1] + 1e-12); }
        }
    }
}

#[test]
fn exact_recovery_of_a_third_order_scaling() {
    // D = 3 (s + 0.05)(s² + 1.2 s + 4)/((s + 0.5)(s + 20)(s + 2)).
    let z = [c64::new(-0.05, 0.0), c64::new(-0.6, 1.908_9), c64::new(-0.6, -1.908_9)];
    let p = [c64::new(-0.5, 0.0), c64::new(-20.0, 0.0), c64::new(-2.0, 0.0)];
    let w = logspace(-3.0, 3.0, 61);
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 3.0, w)).collect();
    let f =
        fit_magnitude(&w, &d, &FitOptions { order: FitOrder::Fixed(3), ..FitOptions::default() })
            .unwrap();
    assert_eq!(f.order, 3);
    assert!(f.max_log_error < 5e-3, "{} {:?}", f.max_log_error, f.errors_by_order);
    check_fit_is_stable_min_phase(&f);
    // Lower orders cannot fit it (a decade-wide bump and a notch).
    let auto =
        fit_magnitude(&w, &d, &FitOptions { accept_log_error: 1e-2, ..FitOptions::default() })
            .unwrap();
    assert!(auto.order >= 3, "{:?}", auto.errors_by_order);
    assert!(auto.max_log_error <= 1e-2);
}

#[test]
fn scalings_of_a_structure_are_fitted_per_block_and_assembled() {
    // Two full 1×1 blocks and a 2×2 full block (normalised to 1), as in robust performance.
    let s = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap();
    let w = logspace(-2.0, 2.0, 31);
    let dz = [c64::new(-1.0, 0.0)];
    let dp = [c64::new(-10.0, 0.0)];
    let d: Vec<Scalings> = w
        .iter()
        .map(|&w| {
            let d1 = zpk_mag(&dz, &dp, 5.0, w);
            let one = |v: f64| Mat::from_fn(1, 1, |_, _| c64::new(v, 0.0));
            Scalings::from_blocks(&s, vec![one(d1), one(2.0), one(1.0)]).unwrap()
        })
        .collect();
    let fit = fit_scalings(&w, &d, None, &FitOptions::default()).unwrap();
    assert_eq!(fit.orders(), vec![1, 0, 0]);
    assert_eq!(fit.system.noutputs(), 4);
    assert_eq!(fit.right_inverse.ninputs(), 4);
    assert_eq!(fit.system.nstates(), 1);
    assert!(fit.max_log_error < 1e-2);
    let l = freqresp(&fit.system, &[1.0]).unwrap().values[0].clone();
    let ri = freqresp(&fit.right_inverse, &[1.0]).unwrap().values[0].clone();
    assert!((l[(1, 1)].norm() - 2.0).abs() < 1e-9 && (ri[(1, 1)].norm() - 0.5).abs() < 1e-9);
    assert!((l[(0, 0)].norm() - zpk_mag(&dz, &dp, 5.0, 1.0)).abs() < 1e-2);
    assert!((l[(3, 3)].norm() - 1.0).abs() < 1e-12);
    // Different structures are rejected.
    let other = BlockStructure::new(vec![Block::Full { rows: 4, cols: 4 }]).unwrap();
    let mut mixed = d.clone();
    mixed[3] = Scalings::identity(&other);
    assert!(fit_scalings(&w, &mixed, None, &FitOptions::default()).is_err());
    assert!(fit_scalings(&w[..3], &d, None, &FitOptions::default()).is_err());
}

#[test]
fn weighted_fit_measures_error_beyond_the_mu_allowance() {
    let w = logspace(-2.0, 2.0, 41);
    let z = [c64::new(-0.3, 0.0), c64::new(-3.0, 0.0)];
    let p = [c64::new(-1.0, 0.0), c64::new(-10.0, 0.0)];
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 1.0, w)).collect();
    let o = FitOptions { order: FitOrder::Fixed(1), ..FitOptions::default() };
    // A flat μ curve gives no allowance: the same as the plain fit.
    let plain = fit_magnitude(&w, &d, &o).unwrap();
    let flat = dscale::fit_magnitude_weighted(&w, &d, &vec![0.7; w.len()], &o).unwrap();
    assert!((plain.max_weighted_error - flat.max_weighted_error).abs() < 1e-6);
    assert!((plain.max_log_error - plain.max_weighted_error).abs() < 1e-15);
    // μ far below its peak away from ω = 1: the weighted error is at most the plain one,
    // and each point's error minus its allowance is within the reported weighted error.
    let mu: Vec<f64> = w.iter().map(|&w| 1.0 / (1.0 + (w.ln()).powi(2))).collect();
    let f = dscale::fit_magnitude_weighted(&w, &d, &mu, &o).unwrap();
    check_fit_is_stable_min_phase(&f);
    assert!(f.max_weighted_error <= plain.max_weighted_error + 1e-9);
    // The allowance is the fraction κ of ln(μ_max/μ_k), and the reported weighted error is
    // the measured largest excess over it.
    let peak = mu.iter().copied().fold(0.0_f64, f64::max);
    let kappa = dscale::tol::FIT_MU_ALLOWANCE_FRACTION;
    let mut worst = 0.0_f64;
    for (k, &wk) in w.iter().enumerate() {
        let e = (f.magnitude(wk).ln() - d[k].ln()).abs() - kappa * (peak / mu[k]).ln();
        worst = worst.max(e);
    }
    assert!((worst - f.max_weighted_error).abs() < 1e-9, "{worst} vs {}", f.max_weighted_error);
    assert!(dscale::fit_magnitude_weighted(&w, &d, &mu[..3], &o).is_err());
}

/// Regression (dkit issue #8): `automatic_order_is_the_smallest_acceptable` failed with
/// `seed = 860369309732275159`, an exact order-3 D whose magnitude spans 3.4 decades
/// (poles near 0.14 rad/s, zeros near 2 rad/s). The order-3 fit stalled at 0.57 neper:
/// the sums-of-squares positivity constraints of the LP steps were so badly scaled that
/// clarabel reported "solved" steps worse than the known start, and the bisection took them
/// as proofs of infeasibility. The fit must reach the data at order 3.
#[test]
fn automatic_order_regression_seed_860369309732275159() {
    let mut g = rng(860369309732275159);
    let r = g.random_range(0..=3);
    let z = random_roots(&mut g, r);
    let p = random_roots(&mut g, r);
    assert_eq!(r, 3);
    let w = logspace(-2.0, 2.0, 41);
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 1.0, w)).collect();
    let f = fit_magnitude(&w, &d, &FitOptions::default()).unwrap();
    check_fit_is_stable_min_phase(&f);
    assert!(f.accepted, "{:?}", f.errors_by_order);
    assert!(f.order <= 3 && f.max_log_error <= 0.05, "{} {:?}", f.order, f.errors_by_order);
    for (i, e) in f.errors_by_order.iter().enumerate().take(f.order) {
        assert!(*e > 0.05, "order {i} had error {e} but {} was chosen", f.order);
    }
    let exact =
        fit_magnitude(&w, &d, &FitOptions { order: FitOrder::Fixed(3), ..FitOptions::default() })
            .unwrap();
    assert!(exact.max_log_error < 1e-3, "{:?}", exact.errors_by_order);
}

/// dkit issue #8, item 6: beyond the grid a fit stays near the end samples. Data that has
/// not flattened at the ends (|D| = |(s + 0.01)(s + 0.05)/((s + 20)(s + 100))| on 0.1 … 10
/// rad/s, still rising with slope 2 at both ends: the true D changes by 10⁴ per two decades
/// beyond the grid) must give a D whose magnitude at every frequency off the grid, and at
/// 0 and ∞, is within `FIT_OFFGRID_SLACK` on |D|² (a factor 2 on |D|) of the nearer end
/// sample, widened by the fit's own error. The band is imposed on the fit's range grid
/// (`FIT_RANGE_POINTS_PER_DECADE` points per decade, and 0 and ∞), so between those points
/// the magnitude may leave it slightly: 10 % is allowed (measured: 1.3 % at order 3).
#[test]
fn fit_stays_near_the_end_samples_off_the_grid() {
    let w = logspace(-1.0, 1.0, 21);
    let z = [c64::new(-0.01, 0.0), c64::new(-0.05, 0.0)];
    let p = [c64::new(-20.0, 0.0), c64::new(-100.0, 0.0)];
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 1.0, w)).collect();
    for order in [1, 2, 3] {
        let f = fit_magnitude(
            &w,
            &d,
            &FitOptions { order: FitOrder::Fixed(order), ..FitOptions::default() },
        )
        .unwrap();
        check_fit_is_stable_min_phase(&f);
        let bound = dscale::tol::FIT_OFFGRID_SLACK.sqrt() * f.max_log_error.exp() * 1.1;
        let (first, last) = (d[0], d[d.len() - 1]);
        for k in 1..=40 {
            let below = 0.1 * 10f64.powf(-0.25 * k as f64);
            let above = 10.0 * 10f64.powf(0.25 * k as f64);
            for (wk, end) in [(below, first), (above, last)] {
                let ratio = f.magnitude(wk) / end;
                assert!(
                    ratio <= bound && ratio >= 1.0 / bound,
                    "order {order}: |D(j{wk:e})| = {} vs end sample {end} (bound {bound})",
                    f.magnitude(wk)
                );
            }
        }
        // D(∞) = gain, D(0) = gain·∏ z/p.
        let d0 = f.zeros.iter().zip(&f.poles).fold(f.gain, |v, (z, p)| v * (z / p).norm());
        assert!(f.gain / last <= bound && last / f.gain <= bound, "D(∞) = {}", f.gain);
        assert!(d0 / first <= bound && first / d0 <= bound, "D(0) = {d0}");
    }
}

/// The reciprocal of a fit is the fit of the reciprocal data: same errors, D and D⁻¹
/// swapped, still stable and minimum phase; and the D-step's cache (dkit issue #8) reuses it
/// without an LP when the same scalings are normalised by another block.
#[test]
fn reciprocal_data_reuse_the_inverted_fit() {
    let w = logspace(-2.0, 2.0, 41);
    let z = [c64::new(-0.2, 0.0), c64::new(-1.0, 1.5), c64::new(-1.0, -1.5)];
    let p = [c64::new(-0.05, 0.0), c64::new(-3.0, 0.0), c64::new(-8.0, 0.0)];
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 2.0, w)).collect();
    let opts = FitOptions { accept_log_error: 5e-3, ..FitOptions::default() };
    let f = fit_magnitude(&w, &d, &opts).unwrap();
    let inv = f.inverted();
    check_fit_is_stable_min_phase(&inv);
    assert_eq!(inv.order, f.order);
    let mut worst = 0.0_f64;
    for (k, &wk) in w.iter().enumerate() {
        assert!((inv.magnitude(wk) * f.magnitude(wk) - 1.0).abs() < 1e-12);
        worst = worst.max((inv.magnitude(wk).ln() + d[k].ln()).abs());
    }
    assert!((worst - f.max_log_error).abs() < 1e-12);

    // Scalings [d, 1, 1] normalised by block 0 are [1, 1/d, 1/d]: with the cache of the
    // first fit, the second needs no LP, and the error is remeasured on its own data.
    let s = BlockStructure::from_matlab(&[[1, 1], [1, 1], [1, 1]]).unwrap();
    let one = |v: f64| Mat::from_fn(1, 1, |_, _| c64::new(v, 0.0));
    let data = |a: &dyn Fn(f64) -> [f64; 3]| -> Vec<Scalings> {
        d.iter()
            .map(|&dk| {
                let [x, y, z] = a(dk);
                Scalings::from_blocks(&s, vec![one(x), one(y), one(z)]).unwrap()
            })
            .collect()
    };
    let by_last = data(&|dk| [dk, 1.0, 1.0]);
    let by_first = data(&|dk| [1.0, 1.0 / dk, 1.0 / dk]);
    let mut cache = FitCache::new();
    let a = fit_scalings_cached(&w, &by_last, None, &opts, &mut cache).unwrap();
    let b = fit_scalings_cached(&w, &by_first, None, &opts, &mut cache).unwrap();
    let fresh = fit_scalings(&w, &by_first, None, &opts).unwrap();
    assert!(a.per_block[0].entries[0].lp_solves > 0);
    for e in b.per_block.iter().flat_map(|x| &x.entries) {
        assert_eq!(e.lp_solves, 0, "reused fits solve no LP");
        check_fit_is_stable_min_phase(e);
    }
    assert_eq!(b.orders(), vec![0, f.order, f.order]);
    assert!((b.max_log_error - a.max_log_error).abs() < 1e-12);
    assert!(b.max_log_error <= fresh.max_log_error + dscale::tol::FIT_REUSE_LOG);
    // The cached result's errors are those measured on its data.
    let resp = freqresp(&b.per_block[1].entries[0].system, &w).unwrap();
    let measured = resp
        .values
        .iter()
        .zip(&d)
        .map(|(v, dk)| (v[(0, 0)].norm().ln() + dk.ln()).abs())
        .fold(0.0_f64, f64::max);
    assert!((measured - b.per_block[1].entries[0].max_log_error).abs() < 1e-12);
}

/// Automatic order on a six-decade grid (the D-K grids' width): the errors per order never
/// grow, the chosen order is the first acceptable one, and the LP count covers every order
/// tried (also those that gained nothing).
#[test]
fn automatic_order_on_a_six_decade_grid() {
    let w = logspace(-3.0, 3.0, 61);
    let z = [c64::new(-0.01, 0.0), c64::new(-0.3, 0.8), c64::new(-0.3, -0.8), c64::new(-20.0, 0.0)];
    let p =
        [c64::new(-0.003, 0.0), c64::new(-0.1, 0.0), c64::new(-2.0, 0.0), c64::new(-300.0, 0.0)];
    let d: Vec<f64> = w.iter().map(|&w| zpk_mag(&z, &p, 1.0, w)).collect();
    let f = fit_magnitude(&w, &d, &FitOptions { accept_log_error: 5e-3, ..FitOptions::default() })
        .unwrap();
    check_fit_is_stable_min_phase(&f);
    assert!(f.accepted && f.max_log_error <= 5e-3, "{:?}", f.errors_by_order);
    assert!(f.order <= 4);
    for (i, e) in f.errors_by_order.iter().enumerate() {
        if i < f.order {
            assert!(*e > 5e-3, "order {i} had error {e} but {} was chosen", f.order);
        }
        if i > 0 {
            assert!(*e <= f.errors_by_order[i - 1] + 1e-12);
        }
    }
    assert!(f.lp_solves >= f.order, "{} LPs for order {}", f.lp_solves, f.order);
}

// ---- sensitivity bands and the band fit (dkit issue #8) ----

/// σ̄ of `D M D⁻¹` for scalar scalings `d` per block of `[1 1; 1 1; 2 2]`.
fn scaled_sigma(m: &Mat<c64>, d: [f64; 3]) -> f64 {
    let chan = |i: usize| d[i.min(2)];
    let x = Mat::from_fn(4, 4, |i, j| m[(i, j)] * (chan(i) / chan(j)));
    x.singular_values().unwrap()[0]
}

fn random_complex(g: &mut impl Rng, n: usize) -> Mat<c64> {
    Mat::from_fn(n, n, |_, _| c64::new(g.random_range(-1.0..1.0), g.random_range(-1.0..1.0)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// Every corner of each frequency's box keeps σ̄(D M D⁻¹) within the target, the given
    /// (optimal) scalings lie inside the box, and so do random interior points.
    #[test]
    fn band_box_corners_satisfy_the_target(seed in any::<u64>(), delta in 1e-3f64..5e-2) {
        let mut g = rng(seed);
        let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap();
        let n = 3;
        let ms: Vec<Mat<c64>> = (0..n).map(|_| random_complex(&mut g, 4)).collect();
        let ds: Vec<Scalings> = ms
            .iter()
            .map(|m| dscale::upper_bound_fast(m.as_ref(), &blk, &Default::default()).unwrap().d)
            .collect();
        let bound: Vec<f64> =
            ms.iter().zip(&ds).map(|(m, d)| d.apply(m.as_ref()).unwrap().singular_values().unwrap()[0]).collect();
        let target: Vec<f64> = bound.iter().map(|b| b * (1.0 + delta)).collect();
        let b = dscale::scaling_bands(&ms, &ds, &target, 2).unwrap();
        for k in 0..n {
            prop_assert!((b.bound[k] - bound[k]).abs() <= 1e-10 * bound[k]);
            prop_assert!(b.shrink[k] > 0.0 && b.shrink[k] <= 1.0);
            for i in 0..2 {
                prop_assert!(b.lower[i][k] <= b.centre[i][k] && b.centre[i][k] <= b.upper[i][k]);
                let c = ds[k].blocks()[i][(0, 0)].norm() / ds[k].blocks()[2][(0, 0)].norm();
                prop_assert!((b.centre[i][k] / c - 1.0).abs() < 1e-12);
            }
            prop_assert_eq!((b.lower[2][k], b.upper[2][k]), (1.0, 1.0));
            for mask in 0..4 {
                let pick = |i: usize| if mask & (1 << i) != 0 { b.upper[i][k] } else { b.lower[i][k] };
                let s = scaled_sigma(&ms[k], [pick(0), pick(1), 1.0]);
                prop_assert!(s <= target[k] * (1.0 + 1e-12), "corner {mask}: {s} > {}", target[k]);
            }
            for _ in 0..8 {
                let mut inner = |i: usize| {
                    let t: f64 = g.random_range(0.0..1.0);
                    (b.lower[i][k].ln() * (1.0 - t) + b.upper[i][k].ln() * t).exp()
                };
                let p = [inner(0), inner(1), 1.0];
                prop_assert!(scaled_sigma(&ms[k], p) <= target[k] * (1.0 + 1e-12));
            }
            // Not trivially small: the box reaches the target on at least one face
            // (unless capped at FIT_BAND_MAX_LOG on every side).
            let cap = dscale::tol::FIT_BAND_MAX_LOG;
            let widest = (0..2)
                .map(|i| (b.upper[i][k] / b.centre[i][k]).ln().max((b.centre[i][k] / b.lower[i][k]).ln()))
                .fold(0.0_f64, f64::max);
            prop_assert!(widest > 0.0);
            let grown = |f: f64| {
                (0..4).any(|mask| {
                    let pick = |i: usize| {
                        let c = b.centre[i][k];
                        if mask & (1 << i) != 0 { c * (b.upper[i][k] / c).powf(f) } else { c * (b.lower[i][k] / c).powf(f) }
                    };
                    scaled_sigma(&ms[k], [pick(0), pick(1), 1.0]) > target[k]
                })
            };
            prop_assert!(widest >= cap * (1.0 - 1e-9) || grown(1.01), "box not maximal at {k}");
        }
    }

    /// A band fit that reports itself inside the bands lies in every band; it is stable and
    /// minimum phase.
    #[test]
    fn band_fit_inside_reported_level_lies_in_every_band(seed in any::<u64>(), r in 1usize..=3) {
        let mut g = rng(seed);
        let z = random_roots(&mut g, r);
        let p = random_roots(&mut g, r);
        let w = logspace(-2.0, 2.0, 41);
        let d: Vec<f64> = w.iter().map(|&wk| zpk_mag(&z, &p, 1.0, wk)).collect();
        let half: Vec<f64> = w.iter().map(|_| g.random_range(0.005..0.2)).collect();
        let lo: Vec<f64> = d.iter().zip(&half).map(|(v, h)| v * (-h).exp()).collect();
        let hi: Vec<f64> = d.iter().zip(&half).map(|(v, h)| v * h.exp()).collect();
        let f = dscale::fit_magnitude_band(&w, &lo, &hi, &FitOptions::default()).unwrap();
        check_fit_is_stable_min_phase(&f);
        // The data's own order fits inside (the data are in the bands).
        prop_assert!(f.accepted, "excess {} at order {}", f.max_weighted_error, f.order);
        prop_assert!(f.order <= r);
        let acc = dscale::tol::FIT_BAND_ACCEPT;
        for k in 0..w.len() {
            let m = f.magnitude(w[k]);
            prop_assert!(m.ln() >= lo[k].ln() - acc - 1e-12 && m.ln() <= hi[k].ln() + acc + 1e-12);
        }
        // Measured excess agrees with the magnitudes.
        let excess = (0..w.len())
            .map(|k| {
                let l = f.magnitude(w[k]).ln();
                (l - hi[k].ln()).max(lo[k].ln() - l).max(0.0)
            })
            .fold(0.0_f64, f64::max);
        prop_assert!((excess - f.max_weighted_error).abs() < 1e-9);
    }
}

#[test]
fn band_fit_with_point_bands_is_the_plain_fit() {
    let mut g = rng(7);
    let z = random_roots(&mut g, 3);
    let p = random_roots(&mut g, 3);
    let w = logspace(-2.0, 2.0, 41);
    // A second-order fit of third-order data: not exact, so the LPs decide the result.
    let d: Vec<f64> = w.iter().map(|&wk| zpk_mag(&z, &p, 2.0, wk)).collect();
    for order in [0, 1, 2] {
        let o = FitOptions { order: FitOrder::Fixed(order), ..FitOptions::default() };
        let a = fit_magnitude(&w, &d, &o).unwrap();
        let b = dscale::fit_magnitude_band(&w, &d, &d, &o).unwrap();
        assert_eq!(a.order, b.order);
        assert_eq!(a.gain, b.gain);
        assert_eq!(a.zeros, b.zeros);
        assert_eq!(a.poles, b.poles);
        assert_eq!(a.max_log_error, b.max_log_error);
        // Point bands: the excess over the band is the error.
        assert_eq!(b.max_weighted_error, b.max_log_error);
    }
}

#[test]
fn band_fit_of_a_structure_keeps_the_reference_constant_and_reports_both_errors() {
    let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]]).unwrap();
    let w = logspace(-2.0, 2.0, 21);
    let mut g = rng(11);
    let ms: Vec<Mat<c64>> = w.iter().map(|_| random_complex(&mut g, 4)).collect();
    let ds: Vec<Scalings> = ms
        .iter()
        .map(|m| dscale::upper_bound_fast(m.as_ref(), &blk, &Default::default()).unwrap().d)
        .collect();
    let target: Vec<f64> = ms
        .iter()
        .zip(&ds)
        .map(|(m, d)| 1.01 * d.apply(m.as_ref()).unwrap().singular_values().unwrap()[0])
        .collect();
    let bands = dscale::scaling_bands(&ms, &ds, &target, 2).unwrap();
    let fit = dscale::fit_scalings_band(&w, &bands, &FitOptions::default()).unwrap();
    assert_eq!(fit.per_block.len(), 3);
    assert_eq!(fit.per_block[2].entries[0].order, 0);
    assert_eq!(fit.per_block[2].entries[0].gain, 1.0);
    for i in 0..2 {
        let e = &fit.per_block[i].entries[0];
        check_fit_is_stable_min_phase(e);
        let err = w
            .iter()
            .zip(&bands.centre[i])
            .map(|(wk, c)| (e.magnitude(*wk) / c).ln().abs())
            .fold(0.0_f64, f64::max);
        assert!((err - e.max_log_error).abs() < 1e-12);
        // Where the fit is inside the bands, σ̄(D̂ M D̂⁻¹) is within the target.
        for k in 0..w.len() {
            let m = e.magnitude(w[k]);
            let inside = m >= bands.lower[i][k] && m <= bands.upper[i][k];
            let other = &fit.per_block[1 - i].entries[0];
            let mo = other.magnitude(w[k]);
            let inside_other = mo >= bands.lower[1 - i][k] && mo <= bands.upper[1 - i][k];
            if inside && inside_other {
                let dd = if i == 0 { [m, mo, 1.0] } else { [mo, m, 1.0] };
                assert!(scaled_sigma(&ms[k], dd) <= target[k] * (1.0 + 1e-12));
            }
        }
    }
    assert_eq!(fit.system.noutputs(), 4);
    assert!(fit.max_weighted_error <= fit.max_log_error + 1e-12);
}

#[test]
fn centred_band_fit_is_inside_and_closer_to_the_centre_than_the_band_edges() {
    let mut g = rng(23);
    let z = random_roots(&mut g, 2);
    let p = random_roots(&mut g, 2);
    let w = logspace(-2.0, 2.0, 41);
    let c: Vec<f64> = w.iter().map(|&wk| zpk_mag(&z, &p, 1.5, wk)).collect();
    // Asymmetric bands of 2–10 %: the data's own order fits with t near 0.
    let lo: Vec<f64> = c.iter().map(|v| v * (-0.02_f64).exp()).collect();
    let hi: Vec<f64> = c.iter().map(|v| v * 0.1_f64.exp()).collect();
    let f = dscale::fit_magnitude_band_centred(&w, &c, &lo, &hi, &FitOptions::default()).unwrap();
    check_fit_is_stable_min_phase(&f);
    assert!(f.accepted && f.max_weighted_error <= 1.0, "{}", f.max_weighted_error);
    let mut t = 0.0_f64;
    for k in 0..w.len() {
        let e = (f.magnitude(w[k]) / c[k]).ln();
        t = t.max(if e > 0.0 { e / 0.1 } else { -e / 0.02 });
        assert!(f.magnitude(w[k]) >= lo[k] && f.magnitude(w[k]) <= hi[k]);
    }
    assert!((t - f.max_weighted_error).abs() < 1e-9, "{t} vs {}", f.max_weighted_error);
    assert!(
        (f.max_log_error
            - (0..w.len()).map(|k| (f.magnitude(w[k]) / c[k]).ln().abs()).fold(0.0, f64::max))
        .abs()
            < 1e-12
    );
    // Third-order data and a fixed second order: weights decide where the error goes; the
    // weighted level is at most that of the plain fit measured with the same weights.
    let z3 = random_roots(&mut g, 3);
    let p3 = random_roots(&mut g, 3);
    let c3: Vec<f64> = w.iter().map(|&wk| zpk_mag(&z3, &p3, 1.0, wk)).collect();
    let half: Vec<f64> = w.iter().map(|_| g.random_range(0.01..0.1)).collect();
    let lo3: Vec<f64> = c3.iter().zip(&half).map(|(v, h)| v * (-h).exp()).collect();
    let hi3: Vec<f64> = c3.iter().zip(&half).map(|(v, h)| v * h.exp()).collect();
    let o = FitOptions { order: FitOrder::Fixed(2), ..FitOptions::default() };
    let fw = dscale::fit_magnitude_band_centred(&w, &c3, &lo3, &hi3, &o).unwrap();
    let fp = fit_magnitude(&w, &c3, &o).unwrap();
    let level = |f: &dscale::ScalarFit| {
        (0..w.len()).map(|k| (f.magnitude(w[k]) / c3[k]).ln().abs() / half[k]).fold(0.0, f64::max)
    };
    assert!(level(&fw) <= level(&fp) * (1.0 + 1e-2) + 1e-3, "{} vs {}", level(&fw), level(&fp));
    check_fit_is_stable_min_phase(&fw);
}
