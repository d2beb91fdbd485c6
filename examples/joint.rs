//! The paper's seven joint models, analysed with dkit's layers.
//!
//! Each joint of the live-maintenance robot's arms is a DC motor driving a link (paper eq. 12,
//! with the consistent reading of eq. 16 documented in `docs/paper-reproduction.md`):
//!
//! ```text
//! ẋ = [0 1; −aᵢ −10] x + [0; bᵢ] u,   y = ω = [1 0] x,   Gᵢ(s) = bᵢ / (s² + 10 s + aᵢ)
//! ```
//!
//! This example builds the seven joints and their 14-state stack (eq. 13–16), and for each
//! joint reports poles, DC gain, the open-loop step response, and an LQR state-feedback
//! design (CARE by Laub's Schur method) with its closed-loop step response.
//!
//! Run with `cargo run --example joint`.

// An example program talks to its user on stdout.
#![allow(clippy::print_stdout)]

use dkit::riccati::lqr;
use dkit::statespace::analysis::{dcgain, poles};
use dkit::statespace::interconnect::append;
use dkit::statespace::time::{StepInfoOptions, linspace, step, stepinfo_response};
use dkit::statespace::{Ss, SsError};
use faer::Mat;
use std::error::Error;

/// aᵢ and bᵢ of the seven joints (paper eq. 16, consistent reading).
const JOINTS: [(f64, f64); 7] = [
    (1.0 / 16.0, 1.2),
    (1.0 / 16.0, 1.2),
    (1.0 / 25.0, 1.2),
    (1.0 / 25.0, 0.8),
    (1.0 / 25.0, 0.8),
    (5.0 / 11.0, 9.1),
    (1.0 / 5.0, 4.0),
];

fn joint(a: f64, b: f64) -> Result<Ss, SsError> {
    let am = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-a, -10.0]][i][j]);
    let bm = Mat::from_fn(2, 1, |i, _| [0.0, b][i]);
    let cm = Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]);
    Ss::new(am, bm, cm, Mat::zeros(1, 1))
}

fn fmt_poles(p: &[faer::c64]) -> String {
    p.iter()
        .map(
            |z| {
                if z.im == 0.0 {
                    format!("{:.5}", z.re)
                } else {
                    format!("{:.4}{:+.4}j", z.re, z.im)
                }
            },
        )
        .collect::<Vec<_>>()
        .join(", ")
}

fn main() -> Result<(), Box<dyn Error>> {
    println!("dkit: the paper's joint models (docs/paper-reproduction.md)\n");
    println!(
        "{:<6}{:>8}{:>6}  {:<26}{:>9}{:>12}{:>12}  {:<26}{:>9}{:>9}",
        "joint",
        "a",
        "b",
        "open-loop poles",
        "DC gain",
        "rise (s)",
        "settle (s)",
        "LQR closed-loop poles",
        "rise (s)",
        "OS (%)"
    );
    let opts = StepInfoOptions::default();
    let mut joints = Vec::new();
    for (i, &(a, b)) in JOINTS.iter().enumerate() {
        let g = joint(a, b)?;
        let p = poles(&g)?;
        let dc = dcgain(&g)?[(0, 0)];
        let open = step(&g, Some(&linspace(0.0, 1500.0, 3001)))?;
        let open_info = &stepinfo_response(&open[0], &opts)?[0];

        // LQR on velocity error and its rate: Q = diag(100, 1), R = 1.
        let q = Mat::from_fn(2, 2, |r, c| if r == c { [100.0, 1.0][r] } else { 0.0 });
        let r = Mat::from_fn(1, 1, |_, _| 1.0);
        let sol = lqr(g.a(), g.b(), q.as_ref(), r.as_ref())?;
        // Closed loop u = −K x + N r, with N chosen for unit DC gain from r to ω.
        let acl = g.a() - g.b() * &sol.k;
        let unscaled = Ss::new(acl.clone(), g.b().to_owned(), g.c().to_owned(), Mat::zeros(1, 1))?;
        let n_ref = 1.0 / dcgain(&unscaled)?[(0, 0)];
        let closed = Ss::new(acl, g.b() * n_ref, g.c().to_owned(), Mat::zeros(1, 1))?;
        let resp = step(&closed, Some(&linspace(0.0, 5.0, 2001)))?;
        let info = &stepinfo_response(&resp[0], &opts)?[0];
        println!(
            "{:<6}{:>8.4}{:>6.1}  {:<26}{:>9.3}{:>12.1}{:>12.1}  {:<26}{:>9.3}{:>9.2}",
            i + 1,
            a,
            b,
            fmt_poles(&p),
            dc,
            open_info.rise_time,
            open_info.settling_time,
            fmt_poles(&sol.closed_loop_poles),
            info.rise_time,
            info.overshoot
        );
        joints.push(g);
    }

    let refs: Vec<&Ss> = joints.iter().collect();
    let stack = append(&refs)?;
    let mut all = poles(&stack)?;
    all.sort_by(|x, y| x.re.total_cmp(&y.re));
    println!(
        "\n7-joint stack (eq. 13-16): {} states, {} inputs, {} outputs; slowest pole {:.5}, fastest {:.5}",
        stack.nstates(),
        stack.ninputs(),
        stack.noutputs(),
        all[all.len() - 1].re,
        all[0].re
    );
    Ok(())
}
