//! Timing breakdown of a mixed real/complex μ sweep (dkit issue #8): per point, the complex
//! fast bound that starts the LMI, the D, G LMI bound (`dscale::upper_bound_lmi`) with its
//! number of SDP solves, and the whole `mussv_system` with the LMI upper bound.
//!
//! The structure is that of `dsl-examples/mixed_msd.mu` (three real scalars and a 2×2 full
//! performance block); the system is random and stable (8 states), on 41 points from 10⁻² to
//! 10² rad/s.
//!
//! Run with `RAYON_NUM_THREADS=1 cargo run --release -p mu --example profile_mixed [seed]`.

// A profiling tool talks to its user on stdout.
#![allow(clippy::print_stdout)]

use dscale::{Block, BlockStructure, FastOptions, LmiOptions, upper_bound_fast, upper_bound_lmi};
use faer::{Mat, c64};
use mu::{
    LowerOptions, MussvOptions, SweepOptions, UpperChoice, lower_bound_power, mussv, mussv_system,
};
use statespace::Ss;
use statespace::freq::{HessenbergRealization, logspace};
use std::time::Instant;
use testkit::strategies::{random_mat, random_stable, rng};

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    faer::set_global_parallelism(faer::Par::Seq);
    let s = BlockStructure::new(vec![
        Block::RepeatedReal { size: 1 },
        Block::RepeatedReal { size: 1 },
        Block::RepeatedReal { size: 1 },
        Block::Full { rows: 2, cols: 2 },
    ])?;
    let seed = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(3);
    let mut r = rng(seed);
    let n = 8;
    let a = random_stable(&mut r, n);
    let (b, c, d) = (random_mat(&mut r, n, 5), random_mat(&mut r, 5, n), random_mat(&mut r, 5, 5));
    let sys = Ss::new(a, b, c, d * 0.1)?;
    let omega = logspace(-2.0, 2.0, 41);
    let hr = HessenbergRealization::new(&sys)?;
    let ms_: Vec<Mat<c64>> =
        omega.iter().map(|w| hr.evaluate(c64::new(0.0, *w))).collect::<Result<_, _>>()?;

    let t = Instant::now();
    let mut prev = None;
    for m in &ms_ {
        let o = FastOptions { warm_start: prev.take(), ..FastOptions::default() };
        prev = Some(upper_bound_fast(m.as_ref(), &s, &o)?.d);
    }
    println!("complex fast bound (warm) {:8.1} ms for {} points", ms(t), ms_.len());

    let t = Instant::now();
    let (mut prev, mut solves, mut sum) = (None, 0, 0.0);
    for m in &ms_ {
        let o = LmiOptions { warm_start: prev.take(), ..LmiOptions::default() };
        let u = upper_bound_lmi(m.as_ref(), &s, &o)?;
        solves += u.iterations;
        sum += u.bound;
        prev = Some(u.d);
    }
    let el = ms(t);
    println!(
        "D,G LMI bound (warm D)    {el:8.1} ms  ({solves} SDP solves, {:.2} ms per solve, {:.2} ms per point; Σ bound {sum:.9})",
        el / solves as f64,
        el / ms_.len() as f64
    );

    let t = Instant::now();
    let (mut prev, mut solves, mut sum) = (None::<dscale::UpperBound>, 0, 0.0);
    for m in &ms_ {
        let o = LmiOptions {
            warm_start: prev.as_ref().map(|p| p.d.clone()),
            warm_start_g: prev.as_ref().and_then(|p| p.g.clone()),
            ..LmiOptions::default()
        };
        let u = upper_bound_lmi(m.as_ref(), &s, &o)?;
        solves += u.iterations;
        sum += u.bound;
        prev = Some(u);
    }
    let el = ms(t);
    println!(
        "D,G LMI bound (warm D, G) {el:8.1} ms  ({solves} SDP solves, {:.2} ms per solve, {:.2} ms per point; Σ bound {sum:.9})",
        el / solves as f64,
        el / ms_.len() as f64
    );

    let sweep_opts = SweepOptions::default();
    let t = Instant::now();
    let (mut prev, mut iters, mut worst_gap) = (None::<mu::LowerBound>, 0, 0.0f64);
    let mut restarted = 0;
    for m in &ms_ {
        let o = LowerOptions {
            warm_start: prev.as_ref().map(|p| p.vectors.clone()),
            restarts: 0,
            ..sweep_opts.lower.clone()
        };
        let l = lower_bound_power(m.as_ref(), &s, &o)?;
        iters += l.iterations;
        prev = Some(l);
    }
    println!("power iteration (lower)   {:8.1} ms  ({iters} iterations)", ms(t));
    let t = Instant::now();
    let mut prev: Option<mu::MuBounds> = None;
    for m in &ms_ {
        let mut o = MussvOptions {
            upper: UpperChoice::Lmi,
            gap_target: sweep_opts.gap_target,
            ..MussvOptions::default()
        };
        o.lower = LowerOptions { restarts: 0, ..sweep_opts.lower.clone() };
        if let Some(p) = &prev {
            o.lower.warm_start = Some(p.lower_detail.vectors.clone());
            o.lmi.warm_start = Some(p.d.clone());
        }
        let bnd = mussv(m.as_ref(), &s, &o)?;
        worst_gap = worst_gap.max(bnd.gap);
        if bnd.gap > 1e-2 {
            restarted += 1;
        }
        prev = Some(bnd);
    }
    println!(
        "mussv per point (warm)    {:8.1} ms  (max gap {worst_gap:.2}, {restarted} points with gap > 1 %)",
        ms(t)
    );

    let opts = SweepOptions {
        upper: UpperChoice::Lmi,
        refinement: mu::Refinement::Off,
        ..SweepOptions::default()
    };
    for _ in 0..2 {
        let t = Instant::now();
        let r = mussv_system(&sys, &s, Some(&omega), &opts)?;
        println!(
            "mussv_system (LMI)        {:8.1} ms  (peak {:.9}, {:.2} ms per point)",
            ms(t),
            r.peak_upper,
            ms(t) / omega.len() as f64
        );
    }
    Ok(())
}
