//! Property tests of the complex upper bounds:
//! ρ(M) ≤ bound ≤ σ̄(M), single full block ⇒ σ̄(M), invariance under structure-commuting
//! scalings, homogeneity, and fast ≈ LMI on ≤ 3 full blocks (where the D bound is μ).

use dscale::{
    Block, BlockStructure, FastOptions, LmiOptions, Scalings, upper_bound_fast, upper_bound_lmi,
};
use faer::{Mat, MatRef, c64};
use proptest::prelude::*;
use rand::Rng;
use testkit::strategies::{random_mat, rng};

fn cmat(g: &mut impl Rng, r: usize, c: usize) -> Mat<c64> {
    let re = random_mat(g, r, c);
    let im = random_mat(g, r, c);
    Mat::from_fn(r, c, |i, j| c64::new(re[(i, j)], im[(i, j)]))
}

/// A random complex structure of 1..=max_blocks blocks (full blocks square or not, repeated
/// complex scalars) with at most `max_dim` rows of Δ in all.
fn random_structure(g: &mut impl Rng, max_blocks: usize, square: bool) -> BlockStructure {
    let nb = g.random_range(1..=max_blocks);
    let blocks = (0..nb)
        .map(|_| match g.random_range(0..3) {
            0 => Block::RepeatedComplex { size: g.random_range(1..=3) },
            _ => {
                let r = g.random_range(1..=3);
                let c = if square { r } else { g.random_range(1..=3) };
                Block::Full { rows: r, cols: c }
            }
        })
        .collect();
    BlockStructure::new(blocks).expect("non-empty blocks")
}

fn sigma_max(m: MatRef<'_, c64>) -> f64 {
    m.singular_values().expect("svd")[0]
}

fn rho(m: MatRef<'_, c64>) -> f64 {
    m.eigenvalues().expect("eig").iter().map(|z| z.norm()).fold(0.0, f64::max)
}

/// A random scaling commuting with the structure: Hermitian PD blocks / positive scalars.
fn random_scalings(g: &mut impl Rng, s: &BlockStructure) -> Scalings {
    let blocks = s
        .blocks()
        .iter()
        .map(|b| match *b {
            Block::Full { .. } => {
                Mat::from_fn(1, 1, |_, _| c64::new(g.random_range(-2.0f64..2.0).exp(), 0.0))
            }
            Block::RepeatedComplex { size } | Block::RepeatedReal { size } => {
                let a = cmat(g, size, size);
                let mut h = a.adjoint() * &a;
                for i in 0..size {
                    h[(i, i)] += c64::new(0.1, 0.0);
                }
                h
            }
        })
        .collect();
    Scalings::from_blocks(s, blocks).expect("sizes")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn bound_lies_between_spectral_radius_and_sigma_max(seed in any::<u64>()) {
        let mut g = rng(seed);
        let s = random_structure(&mut g, 4, true);
        let n = s.delta_rows();
        let m = cmat(&mut g, n, n);
        let ub = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        let (r, sm) = (rho(m.as_ref()), sigma_max(m.as_ref()));
        prop_assert!(ub.bound >= r * (1.0 - 1e-10), "bound {} < rho {}", ub.bound, r);
        prop_assert!(ub.bound <= sm * (1.0 + 1e-10), "bound {} > sigma {}", ub.bound, sm);
        prop_assert!(ub.lower_bracket <= ub.bound);
    }

    #[test]
    fn nonsquare_structures_stay_below_sigma_max(seed in any::<u64>()) {
        let mut g = rng(seed);
        let s = random_structure(&mut g, 3, false);
        let m = cmat(&mut g, s.delta_cols(), s.delta_rows());
        let ub = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        prop_assert!(ub.bound <= sigma_max(m.as_ref()) * (1.0 + 1e-10));
        prop_assert!(ub.bound > 0.0);
    }

    #[test]
    fn single_full_block_is_sigma_max(seed in any::<u64>(), r in 1usize..5, c in 1usize..5) {
        let mut g = rng(seed);
        let s = BlockStructure::new(vec![Block::Full { rows: r, cols: c }]).unwrap();
        let m = cmat(&mut g, c, r);
        let sm = sigma_max(m.as_ref());
        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        prop_assert!((fast.bound - sm).abs() <= 1e-12 * sm);
    }

    #[test]
    fn bound_is_invariant_under_commuting_scalings_and_homogeneous(seed in any::<u64>()) {
        let mut g = rng(seed);
        let s = random_structure(&mut g, 3, true);
        let n = s.delta_rows();
        let m = cmat(&mut g, n, n);
        let d = random_scalings(&mut g, &s);
        let scaled = d.apply(m.as_ref()).unwrap();
        let alpha = c64::new(g.random_range(-3.0..3.0), g.random_range(-3.0..3.0));
        let am = Mat::from_fn(n, n, |i, j| m[(i, j)] * alpha);
        let opts = FastOptions::default();
        let b0 = upper_bound_fast(m.as_ref(), &s, &opts).unwrap().bound;
        let b1 = upper_bound_fast(scaled.as_ref(), &s, &opts).unwrap().bound;
        let b2 = upper_bound_fast(am.as_ref(), &s, &opts).unwrap().bound;
        prop_assert!((b1 - b0).abs() <= 1e-4 * b0, "D M D^-1: {b1} vs {b0}");
        prop_assert!((b2 - alpha.norm() * b0).abs() <= 1e-4 * alpha.norm() * b0, "alpha M: {b2}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn fast_bound_is_within_1e3_of_the_lmi_on_full_blocks(seed in any::<u64>()) {
        let mut g = rng(seed);
        let nb = g.random_range(2..=3);
        let blocks: Vec<Block> = (0..nb)
            .map(|_| {
                let r = g.random_range(1..=3);
                Block::Full { rows: r, cols: r }
            })
            .collect();
        let s = BlockStructure::new(blocks).unwrap();
        let n = s.delta_rows();
        let m = cmat(&mut g, n, n);
        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap();
        let lmi = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap();
        prop_assert!(lmi.bound <= fast.bound * (1.0 + 1e-7), "lmi {} fast {}", lmi.bound, fast.bound);
        prop_assert!(fast.bound <= lmi.bound * (1.0 + 1e-3), "lmi {} fast {}", lmi.bound, fast.bound);
        prop_assert!(lmi.bound >= rho(m.as_ref()) * (1.0 - 1e-9));
    }

    #[test]
    fn lmi_scaling_invariance_with_repeated_blocks(seed in any::<u64>()) {
        let mut g = rng(seed);
        let s = BlockStructure::new(vec![
            Block::RepeatedComplex { size: 2 },
            Block::Full { rows: 2, cols: 2 },
        ])
        .unwrap();
        let m = cmat(&mut g, 4, 4);
        let d = random_scalings(&mut g, &s);
        let scaled = d.apply(m.as_ref()).unwrap();
        let b0 = upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap().bound;
        let b1 = upper_bound_lmi(scaled.as_ref(), &s, &LmiOptions::default()).unwrap().bound;
        prop_assert!((b1 - b0).abs() <= 1e-5 * b0, "{b1} vs {b0}");
        let fast = upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap().bound;
        prop_assert!(fast <= b0 * (1.0 + 1e-3), "fast {fast} vs lmi {b0}");
    }
}

/// 12×12, four 3×3 full blocks: times of the fast and the LMI bound (run with
/// `cargo test -p dscale --release -- --ignored --nocapture timing`).
#[test]
#[ignore = "timing, not a check"]
#[allow(clippy::print_stderr)] // the timing is the output of this test
fn timing_twelve_by_twelve_four_full_blocks() {
    let s = BlockStructure::new(vec![Block::Full { rows: 3, cols: 3 }; 4]).unwrap();
    let mut g = rng(2024);
    let ms: Vec<Mat<c64>> = (0..20).map(|_| cmat(&mut g, 12, 12)).collect();
    let t0 = std::time::Instant::now();
    let fast: Vec<f64> = ms
        .iter()
        .map(|m| upper_bound_fast(m.as_ref(), &s, &FastOptions::default()).unwrap().bound)
        .collect();
    let t_fast = t0.elapsed().as_secs_f64() / ms.len() as f64;
    let t0 = std::time::Instant::now();
    let lmi: Vec<f64> = ms
        .iter()
        .map(|m| upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).unwrap().bound)
        .collect();
    let t_lmi = t0.elapsed().as_secs_f64() / ms.len() as f64;
    let worst = fast.iter().zip(&lmi).map(|(f, l)| (f - l) / l).fold(0.0, f64::max);
    eprintln!(
        "12x12, 4 full 3x3 blocks: fast {:.3} ms, LMI {:.3} ms, worst rel gap {worst:.2e}",
        t_fast * 1e3,
        t_lmi * 1e3
    );
    assert!(worst <= 1e-3);
}

/// The mixed structure of `dsl-examples/mixed_msd.mu`: three real scalars and a 2×2 full
/// (performance) block.
fn mixed_structure() -> BlockStructure {
    BlockStructure::new(vec![
        Block::RepeatedReal { size: 1 },
        Block::RepeatedReal { size: 1 },
        Block::RepeatedReal { size: 1 },
        Block::Full { rows: 2, cols: 2 },
    ])
    .expect("blocks")
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Warm-starting the D, G LMI from the (D, G) of a nearby matrix (as a sweep does from
    /// the previous frequency) gives the cold bound to the bracket and solver tolerance, and
    /// its scalings certify it.
    #[test]
    fn warm_dg_start_gives_the_cold_mixed_bound(seed in any::<u64>(), eps in 0.0f64..0.05) {
        let s = mixed_structure();
        let mut g = rng(seed);
        let m0 = cmat(&mut g, 5, 5);
        let dm = cmat(&mut g, 5, 5);
        let m1 = Mat::from_fn(5, 5, |i, j| m0[(i, j)] + dm[(i, j)] * eps);
        let prev = upper_bound_lmi(m0.as_ref(), &s, &LmiOptions::default()).unwrap();
        let cold = upper_bound_lmi(m1.as_ref(), &s, &LmiOptions::default()).unwrap();
        let warm_opts = LmiOptions {
            warm_start: Some(prev.d.clone()),
            warm_start_g: prev.g.clone(),
            ..LmiOptions::default()
        };
        let warm = upper_bound_lmi(m1.as_ref(), &s, &warm_opts).unwrap();
        let rel = (warm.bound - cold.bound) / cold.bound;
        prop_assert!(rel.abs() < 1e-5, "warm {} vs cold {} (rel {rel:e})", warm.bound, cold.bound);
        let cert = dscale::certify(m1.as_ref(), &warm.d, warm.g.as_ref()).unwrap();
        prop_assert!(cert <= warm.bound * (1.0 + 1e-12), "certificate {cert} above {}", warm.bound);
        prop_assert!(warm.lower_bracket <= warm.bound);
        // The warm pair's own certificate on m1 bounds the result from above.
        let start = dscale::certify(m1.as_ref(), &prev.d, prev.g.as_ref()).unwrap();
        prop_assert!(warm.bound <= start * (1.0 + 1e-9), "{} above the warm start's {start}", warm.bound);
    }
}

#[test]
fn warm_start_g_of_another_structure_is_an_error() {
    let s = mixed_structure();
    let m = cmat(&mut rng(7), 5, 5);
    let other = BlockStructure::new(vec![
        Block::RepeatedReal { size: 1 },
        Block::Full { rows: 1, cols: 1 },
        Block::RepeatedReal { size: 1 },
        Block::Full { rows: 2, cols: 2 },
    ])
    .expect("blocks");
    let d = Scalings::identity(&s);
    // A G on a complex block (block 1 of `s` is real, of `other` full).
    let g = dscale::GScalings::zero(&other);
    let o =
        LmiOptions { warm_start: Some(d.clone()), warm_start_g: Some(g), ..LmiOptions::default() };
    assert!(matches!(
        upper_bound_lmi(m.as_ref(), &s, &o),
        Err(dscale::DscaleError::ScalingMismatch { index: 1, need: 1, rows: 0, .. })
    ));
    // Too few blocks.
    let short = BlockStructure::new(vec![Block::RepeatedReal { size: 1 }]).expect("blocks");
    let o = LmiOptions {
        warm_start: Some(d),
        warm_start_g: Some(dscale::GScalings::zero(&short)),
        ..LmiOptions::default()
    };
    assert!(matches!(
        upper_bound_lmi(m.as_ref(), &s, &o),
        Err(dscale::DscaleError::ScalingCount { got: 1, need: 4 })
    ));
}
