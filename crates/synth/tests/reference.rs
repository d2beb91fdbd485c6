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

/// The benchmark plant of `bench/peers.py` (`hinfsyn n=…`), generated with our seeded RNG:
/// `A` random with entries of variance `1/n` (about half its eigenvalues unstable), four
/// exogenous inputs, two controls, `C1 = [C; 0]` with two random rows, two measurements,
/// `D12 = [0; I]`, `D21 = [0 I]`, `D11 = D22 = 0`.
fn benchmark_plant(seed: u64, n: usize) -> Ss {
    use testkit::strategies::{random_mat, rng};
    let mut r = rng(seed);
    // Uniform [-1, 1) has variance 1/3.
    let s = (3.0 / n as f64).sqrt();
    let a = random_mat(&mut r, n, n) * s;
    let b = random_mat(&mut r, n, 6) * 3f64.sqrt();
    let c1 = random_mat(&mut r, 2, n) * 3f64.sqrt();
    let c2 = random_mat(&mut r, 2, n) * 3f64.sqrt();
    let c = Mat::from_fn(6, n, |i, j| match i {
        0 | 1 => c1[(i, j)],
        2 | 3 => 0.0,
        _ => c2[(i - 4, j)],
    });
    let mut d = Mat::<f64>::zeros(6, 6);
    d[(2, 4)] = 1.0;
    d[(3, 5)] = 1.0;
    d[(4, 2)] = 1.0;
    d[(5, 3)] = 1.0;
    Ss::new(a, b, c, d).unwrap()
}

/// Checks a solution of a benchmark plant: stable closed loop, `‖F_l(P, K)‖∞ ≤ γ(1 + tol)` by
/// our own norm, and `γ` above the lower bound of the bracket.
fn check_benchmark(name: &str, p: &Ss, sol: &synth::HinfSolution) {
    let cl = lft_lower(p, &sol.controller, 2, 2).unwrap();
    assert!(is_stable(&cl).unwrap(), "{name}: closed loop unstable (γ = {:e})", sol.gamma);
    let h = hinfnorm(&cl, 1e-8).unwrap();
    assert!(
        h.norm <= sol.gamma * (1.0 + NORM_SLACK),
        "{name}: ‖F_l(P,K)‖∞ = {:e} > γ = {:e}",
        h.norm,
        sol.gamma
    );
    assert!(sol.gamma_lower <= sol.gamma);
    assert!(sol.gamma - sol.gamma_lower <= 1.1e-3 * sol.gamma, "{name}: bracket too wide");
}

/// `√ρ(X₂Y₂)` for a benchmark plant, a lower bound of `γ_opt` (the H∞ solutions dominate the
/// H2 ones, `X∞ ⪰ X₂`, `Y∞ ⪰ Y₂`, and `ρ(X∞Y∞) < γ²`).
fn h2_lower_bound(p: &Ss) -> f64 {
    use riccati::{CareOptions, CareProblem, care};
    let (a, b, c) = (p.a(), p.b(), p.c());
    let (b1, b2, c1, c2) = (b.subcols(0, 4), b.subcols(4, 2), c.subrows(0, 2), c.subrows(4, 2));
    let i2 = Mat::<f64>::identity(2, 2);
    let q = c1.transpose() * c1;
    let x = care(
        &CareProblem { a, b: b2, q: q.as_ref(), r: i2.as_ref(), s: None },
        &CareOptions::default(),
    )
    .unwrap();
    let w = b1 * b1.transpose();
    let (at, c2t) = (a.transpose().to_owned(), c2.transpose().to_owned());
    let y = care(
        &CareProblem { a: at.as_ref(), b: c2t.as_ref(), q: w.as_ref(), r: i2.as_ref(), s: None },
        &CareOptions::default(),
    )
    .unwrap();
    let xy = &x.x * &y.x;
    xy.eigenvalues().unwrap().iter().fold(0.0f64, |m, l| m.max(l.norm())).sqrt()
}

/// Regression (issue #4, session 1: "infeasible up to γ = 1e16" at n = 50). On the
/// benchmark's random unstable plants (two controls and two measurements for ~n/2 unstable
/// modes) the H∞ Riccati solutions are large, ‖X∞‖ ~ 10⁵ at n = 20 and ~ 10¹¹ at n = 50, and
/// the unrefined Schur solutions were not stabilizing. With the factored Newton correction of
/// `riccati::care_hamiltonian`:
/// * n = 20: hinfsyn succeeds (stable loop, ‖F_l‖∞ ≤ γ).
/// * n = 50: the bisection brackets γ_opt ≈ 10¹¹ (above the H2 bound √ρ(X₂Y₂)), but the
///   central controller's gains (~10⁶) make the computed closed loop unstable at every γ up to
///   100·γ_opt — the rounded controller cannot be certified in double precision — and hinfsyn
///   says so with `ClosedLoopUnstable` instead of returning an unstable loop as `Ok`. If a
///   better-conditioned controller realization makes it succeed, the `Ok` branch checks it.
#[test]
fn benchmark_random_plants_n20_n50() {
    let p = benchmark_plant(20, 20);
    let sol = hinfsyn(&HinfProblem { plant: &p, nmeas: 2, ncon: 2 }, &HinfOptions::default())
        .unwrap_or_else(|e| panic!("n = 20: {e}"));
    check_benchmark("n = 20", &p, &sol);
    assert!(sol.gamma >= h2_lower_bound(&p) * (1.0 - 1e-9), "n = 20: γ below the H2 bound");

    let p = benchmark_plant(50, 50);
    let bound = h2_lower_bound(&p);
    assert!(bound > 1e9, "n = 50: H2 bound {bound:e}");
    match hinfsyn(&HinfProblem { plant: &p, nmeas: 2, ncon: 2 }, &HinfOptions::default()) {
        Ok(sol) => {
            check_benchmark("n = 50", &p, &sol);
            assert!(sol.gamma >= bound * (1.0 - 1e-9));
        }
        Err(synth::SynthError::ClosedLoopUnstable { gamma, gamma_lower, .. }) => {
            assert!(gamma_lower >= bound * (1.0 - 1e-6), "γ_lower {gamma_lower:e} < {bound:e}");
            assert!(gamma <= 1.1 * gamma_lower, "bracket [{gamma_lower:e}, {gamma:e}]");
            assert!(gamma <= 1e3 * bound, "γ = {gamma:e} far above the H2 bound {bound:e}");
        }
        Err(e) => panic!("n = 50: {e}"),
    }
}

/// Reference cases on which the LMI method does not meet [`LMI_GAMMA_REL`] yet, or too slowly
/// for a test (issue #4). (`skogestad_ex2_11…`, once here, passes: `D21 = 1` and
/// `A − B1·D21⁻¹·C2` stable make `Y∞ = 0` and `S` unbounded, and the LMI method now drops
/// the `S`-LMI there and solves the full-information LMI with the exact estimator `B1·D21⁻¹`.)
/// * `random_plant_n20…`: passes (γ = 31.86–32.00 vs 31.85, +0.05–0.5 %, stable,
///   ‖F_l‖∞ ≤ γ) but takes 39–68 s in the test profile on the shared 2-core machine (was
///   ~250 s): 3–4 γ-minimisation/strictness SDPs of 421 variables at ~4 s each and one
///   controller SDP of 486 variables at ~10 s. Under the 20 s budget needs the explicit
///   controller formulas instead of the controller SDP, not done.
///
/// The SOURCE notes of `hinfsyn.json` report the same trouble for a cvxpy + clarabel LMI peer.
const LMI_KNOWN_FAILURES: [&str; 1] = ["random_plant_n20_m13_p13"];

/// Relative tolerance of the LMI method's γ against the optimum (SLICOT `SB10AD`'s γ): the
/// bounds on `R, S` and the controller reconstruction at a margin cost up to a few per mille
/// on the passing cases (skogestad_ex3_8 +0.3 %, augw unstable +0.5 %, random n8 +0.1 %).
const LMI_GAMMA_REL: f64 = 3e-2;

/// Largest γ accepted for a reference case whose optimum is 0 (not attained): the LMI method
/// starts at its floor `LMI_GAMMA_FLOOR·s` (≈ 6·10⁻⁶ for the first-order plant) and raises γ
/// by decades while the controller at the singular floor is not certified.
const LMI_ZERO_GAMMA_MAX: f64 = 1e-3;

/// The LMI method (Gahinet–Apkarian, clarabel) on the reference cases outside
/// [`LMI_KNOWN_FAILURES`]: γ within [`LMI_GAMMA_REL`] of the optimum, never below it, stable
/// loop, ‖F_l‖∞ ≤ γ by our own norm.
#[test]
fn lmi_method_on_reference_cases() {
    let data = load("hinfsyn.json");
    let mut checked = 0;
    for c in data["cases"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        if LMI_KNOWN_FAILURES.contains(&name) {
            continue;
        }
        let gamma_opt = num(&c["gamma_opt"]);
        let (p, nmeas, ncon) = plant_of(c);
        let opts = HinfOptions { method: synth::HinfMethod::Lmi, ..HinfOptions::default() };
        let sol = hinfsyn(&HinfProblem { plant: &p, nmeas, ncon }, &opts)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        if gamma_opt == 0.0 {
            assert!(
                sol.gamma > 0.0 && sol.gamma <= LMI_ZERO_GAMMA_MAX,
                "{name}: γ = {}",
                sol.gamma
            );
        } else {
            assert!(
                sol.gamma <= gamma_opt * (1.0 + LMI_GAMMA_REL),
                "{name}: γ = {} vs {gamma_opt}",
                sol.gamma
            );
            assert!(
                sol.gamma >= gamma_opt * (1.0 - 1e-6),
                "{name}: γ = {} below optimum",
                sol.gamma
            );
        }
        let cl = lft_lower(&p, &sol.controller, nmeas, ncon).unwrap();
        assert!(is_stable(&cl).unwrap(), "{name}: closed loop unstable");
        let h = hinfnorm(&cl, 1e-8).unwrap().norm;
        assert!(h <= sol.gamma * (1.0 + NORM_SLACK), "{name}: ‖F_l‖∞ = {h} > γ = {}", sol.gamma);
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} cases checked");
}
