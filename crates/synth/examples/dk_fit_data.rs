//! Writes the data of the D-steps of the distillation D-K iteration (Skogestad &
//! Postlethwaite §8.12.4, the plant of `tests/distillation_musyn.rs`) to JSON files, for
//! studying the D-scale fit (dkit issue #8).
//!
//! `cargo run --release -p synth --example dk_fit_data -- OUT_DIR [ITERATIONS] [--band=δ | --centred=δ] [--last]`
//!
//! `--band=δ` / `--centred=δ` run D-K with the band D-step ([`DFitMethod::Band`],
//! [`DFitMethod::BandCentred`]); `--last` writes only `iter{ITERATIONS}.json` (its `peaks`
//! are the whole trajectory).
//!
//! For each k in 1..=ITERATIONS (default 4) it runs `musyn` with `max_iter = k`, sweeps μ of
//! the k-th controller's closed loop on the same grid as `musyn`, and writes
//! `OUT_DIR/iter{k}.json` with the grid `omega`, the μ upper bound `mu`, the optimal
//! scalings' magnitudes `d[block][k]` (unnormalised), and the closed-loop response
//! `m_re[k]`, `m_im[k]` (row-major) so that σ̄(D M D⁻¹) of any fitted D can be evaluated.

use std::io::Write;

use dscale::BlockStructure;
use faer::Mat;
use mu::{Refinement, SweepOptions, mussv_system};
use statespace::Ss;
use statespace::freq::{freqresp, logspace};
use synth::musyn::{DFitMethod, MusynOptions, MusynProblem, OmegaGrid, musyn};

/// The distillation plant of `tests/distillation_musyn.rs` (the book's `sysic`).
fn distillation_plant() -> Result<Ss, Box<dyn std::error::Error>> {
    let g0 = [[87.8, -86.4], [108.2, -109.6]];
    let eps = 1e-6;
    let mut a = Mat::<f64>::zeros(6, 6);
    let mut b = Mat::<f64>::zeros(6, 6);
    let mut c = Mat::<f64>::zeros(6, 6);
    let mut d = Mat::<f64>::zeros(6, 6);
    for i in 0..2 {
        a[(i, i)] = -1.0 / 75.0;
        b[(i, i)] = 1.0 / 75.0;
        b[(i, 4 + i)] = 1.0 / 75.0;
        a[(2 + i, 2 + i)] = -2.0;
        b[(2 + i, 4 + i)] = 1.0;
        a[(4 + i, 4 + i)] = -eps;
        for j in 0..2 {
            a[(4 + i, j)] = g0[i][j];
        }
        b[(4 + i, 2 + i)] = 1.0;
        c[(i, 2 + i)] = -3.6;
        d[(i, 4 + i)] = 2.0;
        for j in 0..2 {
            c[(2 + i, j)] = 0.5 * g0[i][j];
            c[(4 + i, j)] = -g0[i][j];
        }
        c[(2 + i, 4 + i)] = 0.5 * (0.1 - eps);
        d[(2 + i, 2 + i)] = 0.5;
        d[(4 + i, 2 + i)] = -1.0;
    }
    Ok(Ss::new(a, b, c, d)?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let all: Vec<String> = std::env::args().collect();
    let flag = |name: &str| all.iter().find_map(|a| a.strip_prefix(name).map(str::to_owned));
    let d_fit = match (flag("--band="), flag("--centred=")) {
        (Some(v), _) => DFitMethod::Band { slack: v.parse()? },
        (None, Some(v)) => DFitMethod::BandCentred { slack: v.parse()? },
        (None, None) => DFitMethod::Optimal,
    };
    let only_last = all.iter().any(|a| a == "--last");
    let args: Vec<&String> = all.iter().filter(|a| !a.starts_with("--")).collect();
    let out = args.get(1).ok_or("usage: dk_fit_data OUT_DIR [ITERATIONS]")?;
    let iterations: usize = args.get(2).map_or(Ok(4), |s| s.parse())?;
    std::fs::create_dir_all(out)?;
    let p = distillation_plant()?;
    let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]])?;
    let omega = logspace(-3.0, 3.0, 61);
    let first = if only_last { iterations } else { 1 };
    for k in first..=iterations {
        let opts = MusynOptions {
            d_fit,
            max_iter: k,
            omega: OmegaGrid::Given(omega.clone()),
            tol: 1e-6,
            target_mu: Some(1.0),
            ..MusynOptions::default()
        };
        let sol = musyn(&MusynProblem { plant: &p, structure: &blk, nmeas: 2, ncon: 2 }, &opts)?;
        let sweep_opts = SweepOptions { refinement: Refinement::Off, ..SweepOptions::default() };
        let sw = mussv_system(&sol.closed_loop, &blk, Some(&omega), &sweep_opts)?;
        let resp = freqresp(&sol.closed_loop, &omega)?;
        let nb = blk.blocks().len();
        let d: Vec<Vec<f64>> =
            (0..nb).map(|b| sw.d.iter().map(|x| x.blocks()[b][(0, 0)].norm()).collect()).collect();
        let flat = |f: &dyn Fn(faer::c64) -> f64| -> Vec<Vec<f64>> {
            resp.values
                .iter()
                .map(|m| {
                    let mut v = Vec::new();
                    for i in 0..m.nrows() {
                        for j in 0..m.ncols() {
                            v.push(f(m[(i, j)]));
                        }
                    }
                    v
                })
                .collect()
        };
        let fit = sol.d_scalings.as_ref();
        let json = serde_json::json!({
            "iteration": k,
            "best_iteration": sol.best_iteration,
            "peaks": sol.history.iter().map(|r| r.mu_peak).collect::<Vec<_>>(),
            "fit_errors": sol.history.iter().map(|r| r.fit_max_log_error).collect::<Vec<_>>(),
            "next_fit_error": fit.map(|f| f.max_log_error),
            "next_fit_orders": fit.map(|f| f.orders()),
            "omega": omega,
            "mu": sw.upper,
            "mu_lower": sw.lower,
            "d": d,
            "rows": resp.values[0].nrows(),
            "cols": resp.values[0].ncols(),
            "m_re": flat(&|z| z.re),
            "m_im": flat(&|z| z.im),
        });
        let mut f = std::fs::File::create(format!("{out}/iter{k}.json"))?;
        writeln!(f, "{json}")?;
    }
    Ok(())
}
