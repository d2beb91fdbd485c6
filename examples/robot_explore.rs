//! Weight exploration for the robot joint: H∞ vs μ on one interconnection, with the library.
//!
//! Builds the generalized plant of `dsl-examples/robot/robot.mu` directly with the layers
//! (`uncertain::uconnect` on the uncertain joint, the unmodelled-dynamics block and the
//! weights), designs the nominal H∞ controller (`synth::hinfsyn`) and the μ controller
//! (`synth::musyn`, Doyle's D-K iteration), and evaluates both on the same uncertain
//! interconnection with `uncertain::robperf` (robust performance μ) and `uncertain::robstab`.
//! This is how the weights of `dsl-examples/robot/WEIGHTS.md` were chosen.
//!
//! ```text
//! cargo run --release --example robot_explore -- [a b [wp_dc wp_wc wp_hf wu wm_dc wm_wc wm_hf]]
//! ```
//! Defaults: joint 1 (a = 1/16, b = 1.2) and the weights of WEIGHTS.md,
//! W_p = makeweight(100, 1.3, 0.5), W_u = 0.01, W_m = makeweight(0.1, 5, 2).

// An example program talks to its user on stdout.
#![allow(clippy::print_stdout)]

use dkit::dscale::{Block, BlockStructure, FitOrder};
use dkit::statespace::freq::logspace;
use dkit::statespace::interconnect::Sum;
use dkit::synth::musyn::{IterationRecord, OmegaGrid};
use dkit::synth::{
    HinfOptions, HinfProblem, MusynOptions, MusynProblem, hinfsyn, makeweight, musyn,
};
use dkit::uncertain::{
    Range, RobustOptions, Uss, lft_lower, lftdata, robperf, robstab, uconnect, ultidyn, ureal, utf,
};
use std::error::Error;

/// The `i`-th command-line number, or `default`.
fn arg(args: &[String], i: usize, default: f64) -> f64 {
    args.get(i).and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// A named static gain block.
fn gain(k: f64, input: &str, output: &str) -> Result<Uss, Box<dyn Error>> {
    let m = faer::Mat::from_fn(1, 1, |_, _| k);
    Ok(Uss::constant(m).with_input_names([input])?.with_output_names([output])?)
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (a0, b0) = (arg(&args, 1, 1.0 / 16.0), arg(&args, 2, 1.2));
    let (p_dc, p_wc, p_hf) = (arg(&args, 3, 100.0), arg(&args, 4, 1.3), arg(&args, 5, 0.5));
    let wu = arg(&args, 6, 0.01);
    let (m_dc, m_wc, m_hf) = (arg(&args, 7, 0.1), arg(&args, 8, 5.0), arg(&args, 9, 2.0));

    // The joint b/(s² + 10 s + a) with a, b ±15 %, and the input-multiplicative Δ.
    let a = ureal("a", a0, Range::Percent(15.0))?;
    let b = ureal("b", b0, Range::Percent(15.0))?;
    let g = utf(&[b], &[1.0.into(), 10.0.into(), a])?
        .with_input_names(["gin"])?
        .with_output_names(["y"])?;
    let wm = Uss::certain(makeweight(m_dc, m_wc, m_hf, 1)?);
    let md =
        wm.times(&ultidyn("Dm", 1, 1, 1.0)?)?.with_input_names(["u"])?.with_output_names(["md"])?;
    let wp = Uss::certain(makeweight(p_dc, p_wc, p_hf, 1)?)
        .with_input_names(["e"])?
        .with_output_names(["z1"])?;
    let blocks = vec![g, md, wp, gain(wu, "u", "z2")?];
    let sums = vec![Sum::parse("gin = u + md + d")?, Sum::parse("e = r - y")?];
    let p = uconnect(&blocks, &sums, &["r", "d", "u"], &["z1", "z2", "e"])?;
    println!("joint a = {a0}, b = {b0}: generalized plant with {} states", p.nstates());

    // Nominal H∞ design (the uncertainty is not seen).
    let pn = p.nominal()?;
    let kh = hinfsyn(&HinfProblem { plant: &pn, nmeas: 1, ncon: 1 }, &HinfOptions::default())?;
    println!("hinfsyn: gamma {:.4}, controller order {}", kh.gamma, kh.controller.nstates());

    // μ design: Δ = diag(δ_a, δ_b, Δ_m) plus the full 2×2 performance block.
    let data = lftdata(&p)?;
    let mut structure = data.structure.blocks().to_vec();
    structure.push(Block::Full { rows: 2, cols: 2 });
    let structure = BlockStructure::new(structure)?;
    let progress = |h: &IterationRecord| println!("  {h}");
    let opts = MusynOptions {
        max_iter: 8,
        fit_order: FitOrder::Auto { max: 2 },
        omega: OmegaGrid::Given(logspace(-2.0, 3.0, 51)),
        progress: Some(&progress),
        ..MusynOptions::default()
    };
    let prob = MusynProblem { plant: &data.m, structure: &structure, nmeas: 1, ncon: 1 };
    let km = musyn(&prob, &opts)?;
    println!("musyn: peak mu {:.4}, stop {:?}", km.mu_peak, km.stop);

    // Both on the same uncertain interconnection.
    let ro = RobustOptions::default();
    for (name, k) in [("H-infinity", &kh.controller), ("mu", &km.controller)] {
        let cl = lft_lower(&p, &Uss::certain(k.clone()), 1, 1)?;
        let rp = robperf(&cl, &ro)?;
        let rs = robstab(&cl, &ro)?;
        println!(
            "{name:>10}: robust performance mu {:.4} (lower {:.4}) at {:.3} rad/s; robust stability margin {:.3}",
            1.0 / rp.margin_lower,
            1.0 / rp.margin_upper,
            rp.critical_frequency,
            rs.margin_lower
        );
    }
    Ok(())
}
