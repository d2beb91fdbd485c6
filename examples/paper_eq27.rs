//! The paper's reduced μ controller (eq. 27) and a PID baseline, evaluated on the joint models.
//!
//! The paper prints its 4th-order Hankel-norm-reduced μ controller as
//!
//! ```text
//! K_μ(s) = −30 (s + 28.6)(s² + 2.5 s + 1.8) / ((s + 5.2)(s + 0.5)(s² + 10.5 s + 116.2))   (eq. 27)
//! ```
//!
//! but not the sign convention of its loop. This example closes it around each joint
//! `Gᵢ(s) = bᵢ / (s² + (R/L) s + aᵢ)` (R/L = 10; the reading of eq. 16 documented in
//! `docs/paper-reproduction.md`) in both ways:
//!
//! * `u = K(r − y)` — the usual negative feedback, characteristic polynomial `1 + K G`;
//! * `u = −K(r − y)` — the sign flipped, `1 − K G` (the same poles as the positive feedback
//!   `u = K(r + y)`, whose step response is inverted).
//!
//! For every stable loop it reports the step metrics of Table 1 (rise time 10–90 %,
//! overshoot, 2 % settling time) and the final value (K has no integrator), nominally and at
//! the eight corners of the ±5/10/15 % box on (aᵢ, bᵢ, R/L) — the paper's "structure
//! perturbation". It then tunes a PID for joint 1 by the SIMC rules (Skogestad 2003) and
//! reports the same table and its gain/phase margins.
//!
//! Run with `cargo run --example paper_eq27`.

// An example program talks to its user on stdout.
#![allow(clippy::print_stdout)]

use dkit::statespace::analysis::{dcgain, poles};
use dkit::statespace::interconnect::{FeedbackSign, feedback, negate, series};
use dkit::statespace::time::{StepInfo, StepInfoOptions, step, stepinfo_response};
use dkit::statespace::{Poly, Ss, SsError, Tf, tf_to_ss};
use faer::{Mat, c64};
use std::error::Error;

/// (joint, type, aᵢ, bᵢ) of the seven joints (paper eq. 16, consistent reading).
const JOINTS: [(usize, &str, f64, f64); 7] = [
    (1, "stretch", 1.0 / 16.0, 1.2),
    (2, "stretch", 1.0 / 16.0, 1.2),
    (3, "vertical", 1.0 / 25.0, 1.2),
    (4, "horizontal", 1.0 / 25.0, 0.8),
    (5, "horizontal", 1.0 / 25.0, 0.8),
    (6, "rotation", 5.0 / 11.0, 9.1),
    (7, "rotation", 1.0 / 5.0, 4.0),
];
/// The nominal R/L of every joint (eq. 16).
const R_OVER_L: f64 = 10.0;
/// Table 1's structure-perturbation levels.
const LEVELS: [f64; 3] = [0.05, 0.10, 0.15];
/// A pole counts as unstable when its real part is above this (the loops here have no poles
/// anywhere near the axis, so any small margin separates them).
const STABLE_ABSCISSA: f64 = -1e-9;

/// K_μ of eq. 27 as a transfer function.
fn k_mu() -> Result<Tf, SsError> {
    let num = &(&Poly::new(vec![1.0, 28.6]) * &Poly::new(vec![1.0, 2.5, 1.8])) * -30.0;
    let den = &(&Poly::new(vec![1.0, 5.2]) * &Poly::new(vec![1.0, 0.5]))
        * &Poly::new(vec![1.0, 10.5, 116.2]);
    Tf::siso(num, den)
}

/// Joint model `ẋ = [0 1; −a −rl] x + [0; b] u`, `y = ω`.
fn joint(a: f64, b: f64, rl: f64) -> Result<Ss, SsError> {
    let am = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-a, -rl]][i][j]);
    let bm = Mat::from_fn(2, 1, |i, _| [0.0, b][i]);
    let cm = Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]);
    Ss::new(am, bm, cm, Mat::zeros(1, 1))
}

/// The SIMC PID in series form with a derivative filter:
/// `C(s) = Kc (τI s + 1)/(τI s) · (τD s + 1)/(τD/N s + 1)`.
#[derive(Debug, Clone, Copy)]
struct Pid {
    kc: f64,
    ti: f64,
    td: f64,
    n: f64,
}

impl Pid {
    /// SIMC (Skogestad 2003, Table 1, second-order process without delay) for
    /// `k / ((τ1 s + 1)(τ2 s + 1))`, τ1 ≥ τ2, and closed-loop time constant `tau_c`:
    /// `Kc = τ1/(k τc)`, `τI = min(τ1, 4 τc)`, `τD = τ2`.
    fn simc(k: f64, tau1: f64, tau2: f64, tau_c: f64, n: f64) -> Pid {
        Pid { kc: tau1 / (k * tau_c), ti: tau1.min(4.0 * tau_c), td: tau2, n }
    }

    fn tf(&self) -> Result<Tf, SsError> {
        let num = &(&Poly::new(vec![self.ti, 1.0]) * &Poly::new(vec![self.td, 1.0])) * self.kc;
        let den = &Poly::new(vec![self.ti, 0.0]) * &Poly::new(vec![self.td / self.n, 1.0]);
        Tf::siso(num, den)
    }
}

/// Closed loop from r to y of `u = C (r − y)`, `y = G u`.
fn closed_loop(c: &Ss, g: &Ss) -> Result<Ss, SsError> {
    feedback(&series(c, g)?, &Ss::gain(Mat::identity(1, 1)), FeedbackSign::Negative)
}

/// What one closed loop does.
struct LoopReport {
    poles: Vec<c64>,
    abscissa: f64,
    /// Step metrics (None when unstable).
    info: Option<StepInfo>,
}

/// A grid fine at the start (the fast transient) and coarse later (the slow modes):
/// `dt = 2 ms` to 20 s, then 4000 steps to `t_end`.
fn grid(t_end: f64) -> Vec<f64> {
    let fine = 20.0_f64.min(t_end);
    let mut t: Vec<f64> = (0..=10_000).map(|k| fine * k as f64 / 10_000.0).collect();
    if t_end > fine {
        t.extend((1..=4000).map(|k| fine + (t_end - fine) * k as f64 / 4000.0));
    }
    t
}

fn evaluate(cl: &Ss) -> Result<LoopReport, Box<dyn Error>> {
    let p = poles(cl)?;
    let abscissa = p.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if abscissa > STABLE_ABSCISSA {
        return Ok(LoopReport { poles: p, abscissa, info: None });
    }
    // Long enough for the slowest mode to decay by e^{-12}.
    let t_end = (12.0 / -abscissa).clamp(20.0, 20_000.0);
    let dc = dcgain(cl)?[(0, 0)];
    let opts = StepInfoOptions { final_value: Some(dc), ..Default::default() };
    let resp = step(cl, Some(&grid(t_end)))?;
    let info = stepinfo_response(&resp[0], &opts)?[0];
    Ok(LoopReport { poles: p, abscissa, info: Some(info) })
}

fn fmt_poles(p: &[c64]) -> String {
    let mut p = p.to_vec();
    p.sort_by(|x, y| y.re.total_cmp(&x.re));
    p.iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| {
            if z.im == 0.0 { format!("{:.4}", z.re) } else { format!("{:.3}±{:.3}j", z.re, z.im) }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// A stability margin and the frequency (rad/s) where it is measured.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    margin: f64,
    omega: f64,
}

/// Classical loop margins; `None` when the loop has no such crossover.
struct Margins {
    /// Gain margin in dB at the phase crossover nearest 0 dB.
    gain: Option<Crossing>,
    /// Smallest phase margin in degrees over the gain crossovers.
    phase: Option<Crossing>,
}

/// Gain and phase margins of the loop `L(s)` from a dense log grid (10⁻⁵…10⁵ rad/s),
/// each crossing refined by bisection.
fn margins(l: &Tf) -> Margins {
    let at = |w: f64| l.eval(c64::new(0.0, w))[(0, 0)];
    let w = dkit::statespace::freq::logspace(-5.0, 5.0, 20_001);
    let refine = |mut lo: f64, mut hi: f64, f: &dyn Fn(f64) -> f64| {
        let flo = f(lo);
        for _ in 0..60 {
            let mid = (lo * hi).sqrt();
            if (f(mid) > 0.0) == (flo > 0.0) { lo = mid } else { hi = mid }
        }
        (lo * hi).sqrt()
    };
    let mut gm: Option<Crossing> = None;
    let mut pm: Option<Crossing> = None;
    for k in 1..w.len() {
        let (l0, l1) = (at(w[k - 1]), at(w[k]));
        // Phase crossover: Im L changes sign on the negative real axis.
        if (l0.im > 0.0) != (l1.im > 0.0) && (l0.re + l1.re) < 0.0 {
            let wc = refine(w[k - 1], w[k], &|x| at(x).im);
            let g = -20.0 * (-at(wc).re).log10();
            if gm.is_none_or(|best| g.abs() < best.margin.abs()) {
                gm = Some(Crossing { margin: g, omega: wc });
            }
        }
        // Gain crossover: |L| crosses 1.
        if (l0.norm() > 1.0) != (l1.norm() > 1.0) {
            let wc = refine(w[k - 1], w[k], &|x| at(x).norm() - 1.0);
            let lc = at(wc);
            let phi = (-lc.im).atan2(-lc.re).to_degrees(); // arg(−L)
            if pm.is_none_or(|best| phi < best.margin) {
                pm = Some(Crossing { margin: phi, omega: wc });
            }
        }
    }
    Margins { gain: gm, phase: pm }
}

fn print_row(label: &str, r: &LoopReport) {
    match &r.info {
        None => println!(
            "  {label:<28} UNSTABLE (abscissa {:+.4})  poles {}",
            r.abscissa,
            fmt_poles(&r.poles)
        ),
        Some(i) => println!(
            "  {label:<28} stable   rise {:>7.3} s  OS {:>7.2} %  settle {:>8.3} s  final {:>7.4}  poles {}",
            i.rise_time,
            i.overshoot,
            i.settling_time,
            i.final_value,
            fmt_poles(&r.poles)
        ),
    }
}

/// Worst case over the 8 corners of the ±level box on (a, b, R/L).
fn print_box(label: &str, c: &Ss, a: f64, b: f64, level: f64) -> Result<(), Box<dyn Error>> {
    let mut unstable = 0;
    let (mut rise, mut os, mut settle) = (0.0_f64, 0.0_f64, 0.0_f64);
    let (mut fmin, mut fmax) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut worst_abscissa = f64::NEG_INFINITY;
    for corner in 0..8 {
        let s = |bit: usize| if corner & (1 << bit) == 0 { 1.0 - level } else { 1.0 + level };
        let g = joint(a * s(0), b * s(1), R_OVER_L * s(2))?;
        let r = evaluate(&closed_loop(c, &g)?)?;
        worst_abscissa = worst_abscissa.max(r.abscissa);
        match r.info {
            None => unstable += 1,
            Some(i) => {
                rise = rise.max(i.rise_time);
                os = os.max(i.overshoot);
                settle = settle.max(i.settling_time);
                fmin = fmin.min(i.final_value);
                fmax = fmax.max(i.final_value);
            }
        }
    }
    if unstable == 8 {
        println!("  {label:<28} all 8 corners UNSTABLE (largest abscissa {worst_abscissa:+.4})");
    } else {
        println!(
            "  {label:<28} {unstable}/8 unstable; worst: rise {rise:>7.3} s  OS {os:>7.2} %  \
             settle {settle:>8.3} s  final {fmin:.4}…{fmax:.4}  (abscissa ≤ {worst_abscissa:+.4})"
        );
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn Error>> {
    let k_tf = k_mu()?;
    let k = tf_to_ss(&k_tf)?;
    let k_flip = negate(&k)?;
    println!("dkit: the paper's eq. 27 controller on the joint models\n");
    println!("K_mu(s) = {k_tf}");
    println!("K_mu poles {}, DC gain {:.4}\n", fmt_poles(&poles(&k)?), dcgain(&k)?[(0, 0)]);

    println!("Nominal joints, u = K(r - y) [negative] and u = -K(r - y) [sign flipped]:");
    for &(i, kind, a, b) in &JOINTS {
        let g = joint(a, b, R_OVER_L)?;
        println!("joint {i} ({kind}, a = {a:.4}, b = {b}):");
        print_row("negative feedback", &evaluate(&closed_loop(&k, &g)?)?);
        print_row("sign flipped", &evaluate(&closed_loop(&k_flip, &g)?)?);
    }

    println!("\nTable 1 conditions (8 corners of the box on a, b, R/L), joint types 1, 4, 6, 7:");
    for &(i, kind, a, b) in JOINTS.iter().filter(|j| [1, 4, 6, 7].contains(&j.0)) {
        println!("joint {i} ({kind}):");
        for &lvl in &LEVELS {
            print_box(&format!("negative, ±{:.0} %", 100.0 * lvl), &k, a, b, lvl)?;
        }
        for &lvl in &LEVELS {
            print_box(&format!("sign flipped, ±{:.0} %", 100.0 * lvl), &k_flip, a, b, lvl)?;
        }
    }

    println!("\nLoop margins of eq. 27 (sign flipped, L = -K G):");
    for &(i, _, a, b) in JOINTS.iter().filter(|j| [1, 4, 6, 7].contains(&j.0)) {
        let g = Tf::siso(Poly::constant(b), Poly::new(vec![1.0, R_OVER_L, a]))?;
        print_margins(&format!("joint {i}"), &margins(&k_tf.neg().times(&g)?));
    }

    // PID baseline on joint 1: G1 = k/((τ1 s + 1)(τ2 s + 1)).
    let (a1, b1) = (JOINTS[0].2, JOINTS[0].3);
    let den = Poly::new(vec![1.0, R_OVER_L, a1]);
    let roots = den.roots()?;
    let (slow, fast) = roots
        .iter()
        .fold((f64::NEG_INFINITY, f64::INFINITY), |(s, f), z| (s.max(z.re), f.min(z.re)));
    let (k1, tau1, tau2) = (b1 / a1, -1.0 / slow, -1.0 / fast);
    let tau_c = 0.25;
    let pid = Pid::simc(k1, tau1, tau2, tau_c, 10.0);
    println!(
        "\nPID baseline, SIMC on joint 1: k = {k1:.3}, tau1 = {tau1:.3} s, tau2 = {tau2:.5} s, \
         tau_c = {tau_c} s, N = {}",
        pid.n
    );
    println!("  Kc = {:.4}, tau_I = {:.4} s, tau_D = {:.5} s", pid.kc, pid.ti, pid.td);
    let c_tf = pid.tf()?;
    println!("  C(s) = {c_tf}");
    let c = tf_to_ss(&c_tf)?;
    print_row("nominal", &evaluate(&closed_loop(&c, &joint(a1, b1, R_OVER_L)?)?)?);
    for &lvl in &LEVELS {
        print_box(&format!("±{:.0} %", 100.0 * lvl), &c, a1, b1, lvl)?;
    }
    let g1 = Tf::siso(Poly::constant(b1), den)?;
    print_margins("PID margins", &margins(&c_tf.times(&g1)?));
    Ok(())
}

fn print_margins(label: &str, m: &Margins) {
    let gm = m
        .gain
        .map_or("GM inf".to_string(), |c| format!("GM {:.2} dB at {:.3} rad/s", c.margin, c.omega));
    let pm = m.phase.map_or("PM none".to_string(), |c| {
        format!("PM {:.2} deg at {:.3} rad/s", c.margin, c.omega)
    });
    println!("  {label:<12} {gm}, {pm}");
}
