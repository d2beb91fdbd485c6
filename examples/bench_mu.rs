//! dkit's side of the μ benchmark (issue 5) and of the peer comparison `bench/mu_peers.py`.
//!
//! Usage: `RAYON_NUM_THREADS=1 cargo run --release --example bench_mu -- [out.json]`
//! (default `bench/out/mu_points.json`).
//!
//! * One 12×12 complex matrix with four 3×3 full complex blocks: median time of `mu::mussv`
//!   (fast bounds) and of `dscale::upper_bound_lmi` (the exact D LMI on clarabel).
//! * A 1000-point sweep (ω = 10⁻²…10², log-spaced) of a 20-state system with 12 inputs and 12
//!   outputs and that structure: median time of `mu::mussv_system` with default options
//!   (faer `Par::Seq`; rayon uses `RAYON_NUM_THREADS` threads), and the accuracy of its upper
//!   bounds against `upper_bound_lmi` on every 50th grid point plus the peak.
//!
//! Writes a JSON with the structure, the sample points' ω and M(jω) (row-major `re`/`im`),
//! our sweep and LMI bounds there and the timings, which `bench/mu_peers.py` reads to solve
//! the same LMI with cvxpy; prints a one-line JSON summary on stdout. The matrices come from a
//! fixed splitmix64 stream, so every run (and the peers) sees the same problem.

// This program's output *is* its stdout and its JSON file; errors go to stderr.
#![allow(clippy::print_stdout, clippy::print_stderr)]

use dkit::dscale::{Block, BlockStructure, LmiOptions, upper_bound_lmi};
use dkit::mu::{MussvOptions, SweepOptions, mussv, mussv_system};
use dkit::statespace::Ss;
use dkit::statespace::freq::{HessenbergRealization, logspace};
use faer::{Mat, c64};
use serde_json::{Value, json};
use std::process::ExitCode;
use std::time::Instant;

/// splitmix64 → standard normal (Box–Muller): the benchmark's only source of randomness.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (((z ^ (z >> 31)) >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }

    fn mat(&mut self, r: usize, c: usize) -> Mat<f64> {
        Mat::from_fn(r, c, |_, _| self.normal())
    }
}

/// A random stable 20-state system with 12 inputs and outputs: A = S/√n shifted so that its
/// rightmost eigenvalue is at −0.05 (lightly damped modes give a peaked μ).
fn system(rng: &mut Rng) -> Result<Ss, String> {
    let n = 20;
    let s = rng.mat(n, n);
    let s = Mat::from_fn(n, n, |i, j| s[(i, j)] / (n as f64).sqrt());
    let ev = s.eigenvalues().map_err(|e| format!("eigenvalues: {e:?}"))?;
    let shift = ev.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max) + 0.05;
    let a = Mat::from_fn(n, n, |i, j| s[(i, j)] - if i == j { shift } else { 0.0 });
    let (b, c, d) = (rng.mat(n, 12), rng.mat(12, n), rng.mat(12, 12));
    let d = Mat::from_fn(12, 12, |i, j| 0.1 * d[(i, j)]);
    Ss::new(a, b, c, d).map_err(|e| e.to_string())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let k = v.len();
    if k == 0 {
        f64::NAN
    } else if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    }
}

/// Median wall-clock seconds of `f` over `runs` runs after one warm-up.
fn time<T>(runs: usize, mut f: impl FnMut() -> Result<T, String>) -> Result<(f64, T), String> {
    let mut last = f()?;
    let mut times = Vec::with_capacity(runs);
    for _ in 0..runs {
        let t0 = Instant::now();
        last = f()?;
        times.push(t0.elapsed().as_secs_f64());
    }
    Ok((median(times), last))
}

fn cjson(m: &Mat<c64>) -> Value {
    let re: Vec<Vec<f64>> =
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)].re).collect()).collect();
    let im: Vec<Vec<f64>> =
        (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)].im).collect()).collect();
    json!({ "re": re, "im": im })
}

fn run(out: &str) -> Result<(), String> {
    faer::set_global_parallelism(faer::Par::Seq);
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".to_string());
    let s = BlockStructure::new(vec![Block::Full { rows: 3, cols: 3 }; 4])
        .map_err(|e| e.to_string())?;
    let mut rng = Rng(12);
    let (re, im) = (rng.mat(12, 12), rng.mat(12, 12));
    let m12 = Mat::from_fn(12, 12, |i, j| c64::new(re[(i, j)], im[(i, j)]));
    let (t_mussv, b12) =
        time(20, || mussv(m12.as_ref(), &s, &MussvOptions::default()).map_err(|e| e.to_string()))?;
    let (t_lmi12, l12) = time(3, || {
        upper_bound_lmi(m12.as_ref(), &s, &LmiOptions::default()).map_err(|e| e.to_string())
    })?;

    let sys = system(&mut rng)?;
    let omega = logspace(-2.0, 2.0, 1000);
    let opts = SweepOptions::default();
    let (t_sweep, sweep) =
        time(5, || mussv_system(&sys, &s, Some(&omega), &opts).map_err(|e| e.to_string()))?;

    // Accuracy against the LMI optimum on a subsample of the grid and at the peak.
    let hr = HessenbergRealization::new(&sys).map_err(|e| e.to_string())?;
    let mut sample: Vec<f64> = omega.iter().copied().step_by(50).collect();
    sample.push(sweep.peak_frequency);
    let mut points = Vec::new();
    let mut worst_rel: f64 = 0.0;
    let mut lmi_times = Vec::new();
    for &w in &sample {
        let k = sweep.omega.iter().position(|x| *x == w).ok_or("sample point not in sweep")?;
        let m = hr.evaluate(c64::new(0.0, w)).map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        let lmi =
            upper_bound_lmi(m.as_ref(), &s, &LmiOptions::default()).map_err(|e| e.to_string())?;
        lmi_times.push(t0.elapsed().as_secs_f64());
        let rel = (sweep.upper[k] - lmi.bound) / lmi.bound;
        worst_rel = worst_rel.max(rel.abs());
        points.push(json!({
            "omega": w,
            "M": cjson(&m),
            "sweep_upper": sweep.upper[k],
            "sweep_lower": sweep.lower[k],
            "lmi_upper": lmi.bound,
            "lmi_lower_bracket": lmi.lower_bracket,
            "lmi_solves": lmi.iterations,
            "lmi_seconds": lmi_times[lmi_times.len() - 1],
            "rel_sweep_vs_lmi": rel,
        }));
    }
    let summary = json!({
        "rayon_threads": threads,
        "mussv_12x12_seconds": t_mussv,
        "mussv_12x12": { "lower": b12.lower, "upper": b12.upper },
        "lmi_12x12_seconds": t_lmi12,
        "lmi_12x12_upper": l12.bound,
        "sweep_points": omega.len(),
        "sweep_evaluated": sweep.omega.len(),
        "sweep_seconds": t_sweep,
        "sweep_peak_upper": sweep.peak_upper,
        "sweep_peak_frequency": sweep.peak_frequency,
        "sweep_max_gap": sweep.max_gap,
        "sample_points": sample.len(),
        "worst_rel_sweep_vs_lmi": worst_rel,
        "lmi_seconds_per_point_median": median(lmi_times),
    });
    let doc = json!({
        "description": "mu benchmark: 12x12 M, four 3x3 full complex blocks; sweep of a 20-state system (examples/bench_mu.rs)",
        "structure": [[3, 3], [3, 3], [3, 3], [3, 3]],
        "M12": cjson(&m12),
        "summary": summary,
        "points": points,
    });
    if let Some(dir) = std::path::Path::new(out).parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let text = serde_json::to_string(&doc).map_err(|e| e.to_string())?;
    std::fs::write(out, text).map_err(|e| format!("{out}: {e}"))?;
    println!("{summary}");
    Ok(())
}

fn main() -> ExitCode {
    let out = std::env::args().nth(1).unwrap_or_else(|| "bench/out/mu_points.json".to_string());
    match run(&out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("bench_mu: {e}");
            ExitCode::FAILURE
        }
    }
}
