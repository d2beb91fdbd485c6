//! Reference-value tests of `hinfsyn` against `tests/data/hinfsyn.json` (optimal γ from a
//! Riccati bisection to 10⁻¹⁰, cross-checked with SLICOT `SB10AD` through python-control) and
//! the paper's joint-1 mixed-sensitivity design in `tests/data/robot.json` (SLICOT `SB10AD`
//! γ ≈ 1.03956).
//!
//! Compared are coordinate-free facts: the achieved γ, closed-loop stability, and the
//! closed-loop H∞ norm computed by our own `statespace::norm::hinfnorm`.

use faer::Mat;
use serde_json::Value;
use statespace::Ss;
use statespace::analysis::is_stable;
use statespace::interconnect::lft_lower;
use statespace::norm::hinfnorm;
use synth::{HinfOptions, HinfProblem, augw, hinfsyn};
use testkit::refdata::{load, mat, num};

/// Relative tolerance of the achieved γ against the optimum (the bisection stops at 10⁻³).
const GAMMA_REL: f64 = 1e-2;
/// Slack of the closed-loop norm against γ. The "hard" Skogestad case (weight poles at
/// −10⁻³, controller gains ~10⁸, where SLICOT's own controller misses its γ) comes out
/// 2·10⁻⁶ above γ; every other case is below γ.
const NORM_SLACK: f64 = 1e-5;

fn block(c: &Value, key: &str, rows: usize, cols: usize) -> Mat<f64> {
    let m = mat(&c[key]);
    if m.nrows() == rows && m.ncols() == cols { m } else { Mat::zeros(rows, cols) }
}

fn plant_of(c: &Value) -> (Ss, usize, usize) {
    let n = c["n"].as_u64().unwrap() as usize;
    let (m1, p1) = (c["m1"].as_u64().unwrap() as usize, c["p1"].as_u64().unwrap() as usize);
    let nmeas = c["nmeas"].as_u64().unwrap() as usize;
    let ncon = c["ncon"].as_u64().unwrap() as usize;
    let a = block(c, "A", n, n);
    let b1 = block(c, "B1", n, m1);
    let b2 = block(c, "B2", n, ncon);
    let c1 = block(c, "C1", p1, n);
    let c2 = block(c, "C2", nmeas, n);
    let d11 = block(c, "D11", p1, m1);
    let d12 = block(c, "D12", p1, ncon);
    let d21 = block(c, "D21", nmeas, m1);
    let d22 = block(c, "D22", nmeas, ncon);
    let b = Mat::from_fn(n, m1 + ncon, |i, j| if j < m1 { b1[(i, j)] } else { b2[(i, j - m1)] });
    let cc = Mat::from_fn(p1 + nmeas, n, |i, j| if i < p1 { c1[(i, j)] } else { c2[(i - p1, j)] });
    let d = Mat::from_fn(p1 + nmeas, m1 + ncon, |i, j| match (i < p1, j < m1) {
        (true, true) => d11[(i, j)],
        (true, false) => d12[(i, j - m1)],
        (false, true) => d21[(i - p1, j)],
        (false, false) => d22[(i - p1, j - m1)],
    });
    (Ss::new(a, b, cc, d).unwrap(), nmeas, ncon)
}

#[test]
fn hinfsyn_reference_cases() {
    let data = load("hinfsyn.json");
    let cases = data["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for c in cases {
        let name = c["name"].as_str().unwrap();
        let gamma_opt = num(&c["gamma_opt"]);
        let (p, nmeas, ncon) = plant_of(c);
        let sol = hinfsyn(&HinfProblem { plant: &p, nmeas, ncon }, &HinfOptions::default())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        if gamma_opt == 0.0 {
            // Infimum 0, not attained: the bisection stops at its floor.
            assert!(sol.gamma < 1e-6, "{name}: γ = {}", sol.gamma);
        } else {
            assert!(
                sol.gamma <= gamma_opt * (1.0 + GAMMA_REL),
                "{name}: γ = {} vs γ_opt = {gamma_opt}",
                sol.gamma
            );
            assert!(
                sol.gamma >= gamma_opt * (1.0 - 1e-6),
                "{name}: γ = {} below the optimum {gamma_opt}",
                sol.gamma
            );
            assert!(
                sol.gamma_lower <= gamma_opt * (1.0 + 1e-6),
                "{name}: lower bound {}",
                sol.gamma_lower
            );
        }
        assert!(is_stable(&sol.closed_loop).unwrap(), "{name}: closed loop unstable");
        // Our own closed loop, from scratch.
        let cl = lft_lower(&p, &sol.controller, nmeas, ncon).unwrap();
        let h = hinfnorm(&cl, 1e-8).unwrap();
        assert!(
            h.norm <= sol.gamma * (1.0 + NORM_SLACK) + 1e-9,
            "{name}: ‖F_l(P,K)‖∞ = {} > γ = {}",
            h.norm,
            sol.gamma
        );
        assert!(sol.rho_xy < sol.gamma * sol.gamma);
        assert!(sol.history.iter().any(|s| s.feasible()));
        assert!(
            sol.rcond.iter().all(|r| *r > 0.0 && *r <= 1.0 + 1e-12),
            "{name}: rcond {:?}",
            sol.rcond
        );
    }
}

#[test]
fn suboptimal_design_at_fixed_gamma() {
    let data = load("hinfsyn.json");
    for c in data["cases"].as_array().unwrap() {
        let gamma_opt = num(&c["gamma_opt"]);
        if gamma_opt == 0.0 {
            continue;
        }
        let (p, nmeas, ncon) = plant_of(c);
        let g = 1.1 * gamma_opt;
        let opts = HinfOptions { gamma_range: Some((g, g)), ..HinfOptions::default() };
        let sol = hinfsyn(&HinfProblem { plant: &p, nmeas, ncon }, &opts).unwrap();
        assert_eq!(sol.gamma, g);
        assert_eq!(sol.history.len(), 1);
        let h = hinfnorm(&sol.closed_loop, 1e-8).unwrap();
        assert!(h.norm < g, "{}: {} ≥ {g}", c["name"], h.norm);
        // Below the optimum the fixed-γ design must fail.
        let g = 0.95 * gamma_opt;
        let opts = HinfOptions { gamma_range: Some((g, g)), ..HinfOptions::default() };
        let e = hinfsyn(&HinfProblem { plant: &p, nmeas, ncon }, &opts).unwrap_err();
        assert!(matches!(e, synth::SynthError::InfeasibleAtUpperBound { .. }), "{e}");
    }
}

/// The paper's joint 1: G1 = 1.2/(s² + 10s + 1/16), W1 = (s/M + ωb)/(s + ωb·A) with M = 2,
/// ωb = 1, A = 10⁻³, W2 = 0.1; SLICOT `SB10AD` gives γ = 1.03956.
#[test]
fn robot_joint1_mixed_sensitivity() {
    let data = load("robot.json");
    let r = &data["mixsyn_joint1"];
    let gamma_ref = num(&r["gamma_sb10ad"]);
    let g = Ss::new(
        faer::mat![[0.0, 1.0], [-1.0 / 16.0, -10.0]],
        faer::mat![[0.0], [1.2]],
        faer::mat![[1.0, 0.0]],
        faer::mat![[0.0]],
    )
    .unwrap();
    let (m, wb, a) = (2.0, 1.0, 1e-3);
    // (s/M + ωb)/(s + ωb A) = 1/M + (ωb − ωb A/M)/(s + ωb A).
    let w1 = Ss::new(
        faer::mat![[-wb * a]],
        faer::mat![[1.0]],
        faer::mat![[wb - wb * a / m]],
        faer::mat![[1.0 / m]],
    )
    .unwrap();
    let w2 = Ss::gain(faer::mat![[0.1]]);
    let p = augw(&g, Some(&w1), Some(&w2), None).unwrap();
    let sol =
        hinfsyn(&HinfProblem { plant: &p, nmeas: 1, ncon: 1 }, &HinfOptions::default()).unwrap();
    assert!(sol.gamma <= gamma_ref * (1.0 + GAMMA_REL), "γ = {} vs {gamma_ref}", sol.gamma);
    assert!(sol.gamma >= gamma_ref * (1.0 - 1e-6), "γ = {} below {gamma_ref}", sol.gamma);
    assert_eq!(sol.controller.nstates(), 3);
    assert!(is_stable(&sol.closed_loop).unwrap());
    let h = hinfnorm(&sol.closed_loop, 1e-8).unwrap();
    assert!(h.norm <= sol.gamma * (1.0 + NORM_SLACK), "{} > {}", h.norm, sol.gamma);
    // The closed loop is [W1 S; W2 K S]: check against loopsens at a frequency.
    let ls = synth::loopsens(&g, &sol.controller).unwrap();
    assert!(ls.stable);
    let s = faer::c64::new(0.0, 0.7);
    let hcl = statespace::freq::evalfr(&sol.closed_loop, s).unwrap();
    let so = statespace::freq::evalfr(&ls.so, s).unwrap()[(0, 0)];
    let hw1 = statespace::freq::evalfr(&w1, s).unwrap()[(0, 0)];
    assert!((hcl[(0, 0)] - hw1 * so).norm() < 1e-8 * (1.0 + (hw1 * so).norm()));
}
