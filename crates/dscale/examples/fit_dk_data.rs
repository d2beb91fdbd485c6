//! Fits the D-scale data of D-K iterations written by `synth`'s `dk_fit_data` example and
//! reports, per file: order, fit error, LP solves, time, and the μ bound the fitted D gives,
//! `max_k σ̄(D̂ M D̂⁻¹)(ω_k)` against the sweep's `max_k μ̄(ω_k)` (dkit issue #8).
//!
//! `cargo run --release -p dscale --example fit_dk_data -- FILE.json... [--weighted | --band=δ]`
//!
//! `--band=δ`: fits within the sensitivity bands of target μ(ω)·(1 + δ)
//! ([`dscale::scaling_bands`], [`dscale::fit_scalings_band`]; structure `[1 1; 1 1; 2 2]`,
//! the last block the reference) and also reports the bands' narrowest and median widths
//! and the fits' largest excess over them.

use std::io::Write;
use std::time::Instant;

use dscale::{
    BlockStructure, FitOptions, ScalarFit, Scalings, fit_magnitude, fit_magnitude_weighted,
    fit_scalings_band, scaling_bands,
};
use faer::{Mat, c64};
use serde_json::Value;

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let weighted = args.iter().any(|a| a == "--weighted");
    // `--kappa=K`: allowances K·ln(μ_max/μ_k), by passing μ_max^(1−K)·μ_k^K as the μ curve.
    let kappa: f64 =
        args.iter().find_map(|a| a.strip_prefix("--kappa=")).map_or(Ok(1.0), str::parse)?;
    let band: Option<f64> =
        args.iter().find_map(|a| a.strip_prefix("--band=")).map(str::parse).transpose()?;
    let out = std::io::stdout();
    let mut out = out.lock();
    for path in args.iter().filter(|a| !a.starts_with("--")) {
        let v: Value = serde_json::from_str(&std::fs::read_to_string(path)?)?;
        let omega = floats(&v["omega"]);
        let mu = floats(&v["mu"]);
        let d: Vec<Vec<f64>> = v["d"].as_array().ok_or("d")?.iter().map(floats).collect();
        let (rows, cols) = (
            v["rows"].as_u64().ok_or("rows")? as usize,
            v["cols"].as_u64().ok_or("cols")? as usize,
        );
        let re: Vec<Vec<f64>> = v["m_re"].as_array().ok_or("m_re")?.iter().map(floats).collect();
        let im: Vec<Vec<f64>> = v["m_im"].as_array().ok_or("m_im")?.iter().map(floats).collect();
        let opts = FitOptions { accept_log_error: 5e-3, ..FitOptions::default() };
        let reference = d.len() - 1;
        let t0 = Instant::now();
        let mut fits: Vec<Option<ScalarFit>> = Vec::new();
        if let Some(delta) = band {
            let blk = BlockStructure::from_matlab(&[[1, 1], [1, 1], [2, 2]])?;
            let ms: Vec<Mat<c64>> = (0..omega.len())
                .map(|k| {
                    Mat::from_fn(rows, cols, |i, j| {
                        c64::new(re[k][i * cols + j], im[k][i * cols + j])
                    })
                })
                .collect();
            let sc: Vec<Scalings> = (0..omega.len())
                .map(|k| {
                    let blocks = d
                        .iter()
                        .map(|db| Mat::from_fn(1, 1, |_, _| c64::new(db[k], 0.0)))
                        .collect();
                    Scalings::from_blocks(&blk, blocks)
                })
                .collect::<Result<_, _>>()?;
            let target: Vec<f64> = mu.iter().map(|m| m * (1.0 + delta)).collect();
            let bands = scaling_bands(&ms, &sc, &target, reference)?;
            let fit = fit_scalings_band(&omega, &bands, &opts)?;
            let mut shrink = bands.shrink.clone();
            shrink.sort_by(f64::total_cmp);
            write!(out, "  shrink min {:.3} median {:.3}", shrink[0], shrink[shrink.len() / 2])?;
            for b in 0..reference {
                let mut widths: Vec<f64> = bands.lower[b]
                    .iter()
                    .zip(&bands.upper[b])
                    .map(|(l, h)| 0.5 * (h / l).ln())
                    .collect();
                widths.sort_by(f64::total_cmp);
                write!(
                    out,
                    "  band {b}: half-width min {:.4} median {:.4}",
                    widths[0],
                    widths[widths.len() / 2]
                )?;
            }
            if args.iter().any(|a| a == "--dump") {
                // Per point: ω, μ, then per block: centre, lower, upper, fitted |D|.
                for k in 0..omega.len() {
                    write!(out, "\n{:.4e} {:.5}", omega[k], mu[k])?;
                    for b in 0..reference {
                        let f = &fit.per_block[b].entries[0];
                        write!(
                            out,
                            " | {:.5} {:+.4} {:+.4} {:+.4}",
                            bands.centre[b][k],
                            (bands.lower[b][k] / bands.centre[b][k]).ln(),
                            (bands.upper[b][k] / bands.centre[b][k]).ln(),
                            (f.magnitude(omega[k]) / bands.centre[b][k]).ln()
                        )?;
                    }
                }
                writeln!(out)?;
            }
            fits = fit.per_block.into_iter().map(|b| b.entries.into_iter().next()).collect();
            fits[reference] = None;
        }
        for (b, db) in d.iter().enumerate() {
            if band.is_some() {
                break;
            }
            if b == reference {
                fits.push(None);
                continue;
            }
            let data: Vec<f64> = db.iter().zip(&d[reference]).map(|(a, r)| a / r).collect();
            let f = if weighted {
                let peak = mu.iter().copied().fold(0.0_f64, f64::max);
                let mu_k: Vec<f64> =
                    mu.iter().map(|m| peak.powf(1.0 - kappa) * m.powf(kappa)).collect();
                fit_magnitude_weighted(&omega, &data, &mu_k, &opts)?
            } else {
                fit_magnitude(&omega, &data, &opts)?
            };
            fits.push(Some(f));
        }
        let secs = t0.elapsed().as_secs_f64();
        // σ̄(D̂ M D̂⁻¹) per frequency, blocks 1×1, 1×1, 2×2 (channels 0, 1, then 2..).
        let chan = |i: usize| if i < d.len() - 1 { i } else { d.len() - 1 };
        let mut worst = 0.0_f64;
        let mut worst_rel = 0.0_f64;
        let mut at = 0.0;
        for k in 0..omega.len() {
            let scale = |i: usize| fits[chan(i)].as_ref().map_or(1.0, |f| f.magnitude(omega[k]));
            let m = Mat::from_fn(rows, cols, |i, j| {
                c64::new(re[k][i * cols + j], im[k][i * cols + j]) * (scale(i) / scale(j))
            });
            let s = m
                .singular_values()
                .map_err(|e| format!("{e:?}"))?
                .into_iter()
                .fold(0.0_f64, f64::max);
            if s > worst {
                worst = s;
                at = omega[k];
            }
            worst_rel = worst_rel.max(s / mu[k]);
        }
        let peak = mu.iter().copied().fold(0.0_f64, f64::max);
        write!(
            out,
            "{path}: {secs:.3} s, μ peak {peak:.5}, fitted-D bound {worst:.5} at {at:.3e} (×{:.5}; worst pointwise ×{worst_rel:.5})",
            worst / peak
        )?;
        for f in fits.iter().flatten() {
            write!(
                out,
                "  [order {} err {:.4} werr {:.4} lp {} by order {:?}]",
                f.order,
                f.max_log_error,
                f.max_weighted_error,
                f.lp_solves,
                f.errors_by_order.iter().map(|e| (e * 1e4).round() / 1e4).collect::<Vec<_>>()
            )?;
        }
        writeln!(out)?;
    }
    Ok(())
}
