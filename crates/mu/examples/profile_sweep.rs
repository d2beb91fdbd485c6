//! Timing breakdown of the benchmark sweep of issue 5 (1000 points, 20 states, four 3×3 full
//! complex blocks), stage by stage, on one core.
//!
//! Run with `RAYON_NUM_THREADS=1 cargo run --release -p mu --example profile_sweep [seed]`
//! (seed of the random system, default 20 as in `benches/sweep.rs`).
//!
//! Stages, each over the whole grid with warm starts from the previous point as the sweep
//! does: frequency response (one Hessenberg reduction, then one solve per point), the
//! power-iteration lower bound, the full per-point `mussv` (power iteration + power-scaling
//! certificate, descent only where that fails), the quasi-Newton descent alone (the upper bound
//! of the previous design), and the whole `mussv_system`.

// A profiling tool talks to its user on stdout.
#![allow(clippy::print_stdout)]

use dscale::{Block, BlockStructure, FastOptions, UpperMethod, upper_bound_fast};
use faer::{Mat, c64};
use mu::{LowerOptions, MussvOptions, SweepOptions, lower_bound_power, mussv, mussv_system};
use statespace::Ss;
use statespace::freq::{HessenbergRealization, logspace};
use std::time::Instant;
use testkit::strategies::{random_mat, random_stable, rng};

fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    faer::set_global_parallelism(faer::Par::Seq);
    let s = BlockStructure::new(vec![Block::Full { rows: 3, cols: 3 }; 4])?;
    let seed = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(20);
    let mut r = rng(seed);
    let a = random_stable(&mut r, 20);
    let (b, c, d) =
        (random_mat(&mut r, 20, 12), random_mat(&mut r, 12, 20), random_mat(&mut r, 12, 12));
    let sys = Ss::new(a, b, c, d)?;
    let omega = logspace(-2.0, 2.0, 1000);
    let sweep_opts = SweepOptions::default();

    let t = Instant::now();
    let hr = HessenbergRealization::new(&sys)?;
    let ms_: Vec<Mat<c64>> =
        omega.iter().map(|w| hr.evaluate(c64::new(0.0, *w))).collect::<Result<_, _>>()?;
    println!("frequency response        {:7.1} ms", ms(t));

    let t = Instant::now();
    let (mut prev, mut iters) = (None, 0);
    for m in &ms_ {
        let o = LowerOptions { warm_start: prev.take(), restarts: 0, ..sweep_opts.lower.clone() };
        let l = lower_bound_power(m.as_ref(), &s, &o)?;
        iters += l.iterations;
        prev = Some(l.vectors);
    }
    println!("power iteration (lower)   {:7.1} ms  ({iters} iterations)", ms(t));

    let t = Instant::now();
    let (mut prev, mut fallbacks, mut worst_gap) = (None::<mu::MuBounds>, 0, 0.0f64);
    for m in &ms_ {
        let mut o = MussvOptions { gap_target: sweep_opts.gap_target, ..MussvOptions::default() };
        o.lower = LowerOptions { restarts: 0, ..sweep_opts.lower.clone() };
        if let Some(p) = &prev {
            o.lower.warm_start = Some(p.lower_detail.vectors.clone());
            o.fast.warm_start = Some(p.d.clone());
        }
        let bnd = mussv(m.as_ref(), &s, &o)?;
        if bnd.upper_detail.method != UpperMethod::PowerScaling {
            fallbacks += 1;
        }
        worst_gap = worst_gap.max(bnd.gap);
        prev = Some(bnd);
    }
    println!(
        "mussv per point (warm)    {:7.1} ms  ({fallbacks} points needed the descent, max gap {worst_gap:.1e})",
        ms(t)
    );

    let t = Instant::now();
    let (mut prev, mut iters) = (None, 0);
    for m in &ms_ {
        let o = FastOptions { warm_start: prev.take(), ..FastOptions::default() };
        let u = upper_bound_fast(m.as_ref(), &s, &o)?;
        iters += u.iterations;
        prev = Some(u.d);
    }
    println!("descent alone (old upper) {:7.1} ms  ({iters} quasi-Newton steps)", ms(t));

    for _ in 0..3 {
        let t = Instant::now();
        let r = mussv_system(&sys, &s, Some(&omega), &sweep_opts)?;
        println!(
            "mussv_system              {:7.1} ms  (peak {:.6}, max gap {:.1e}, {} refinement points)",
            ms(t),
            r.peak_upper,
            r.max_gap,
            r.refinement_points
        );
    }
    Ok(())
}
