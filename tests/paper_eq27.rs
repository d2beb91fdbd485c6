//! The paper's reduced μ controller (eq. 27) and an SIMC PID on the joint models: the facts
//! `examples/paper_eq27.rs` reports and `docs/paper-reproduction.md` records, checked against
//! independent computations (characteristic polynomials by `Poly` arithmetic, Routh's
//! criterion, closed-form DC gains, a second realization of the same closed loop).

use dkit::statespace::analysis::{dcgain, is_stable, poles};
use dkit::statespace::interconnect::{FeedbackSign, feedback, negate, series};
use dkit::statespace::time::{StepInfo, StepInfoOptions, step, stepinfo_response};
use dkit::statespace::{Poly, Ss, Tf, tf_to_ss};
use faer::{Mat, c64};

/// (joint, aᵢ, bᵢ) of the four joint types (joints 1, 4, 6, 7 of eq. 16).
const JOINT_TYPES: [(usize, f64, f64); 4] =
    [(1, 1.0 / 16.0, 1.2), (4, 1.0 / 25.0, 0.8), (6, 5.0 / 11.0, 9.1), (7, 1.0 / 5.0, 4.0)];
const R_OVER_L: f64 = 10.0;
const LEVELS: [f64; 3] = [0.05, 0.10, 0.15];

fn k_num() -> Poly {
    &(&Poly::new(vec![1.0, 28.6]) * &Poly::new(vec![1.0, 2.5, 1.8])) * -30.0
}

fn k_den() -> Poly {
    &(&Poly::new(vec![1.0, 5.2]) * &Poly::new(vec![1.0, 0.5])) * &Poly::new(vec![1.0, 10.5, 116.2])
}

fn k_mu() -> Ss {
    tf_to_ss(&Tf::siso(k_num(), k_den()).unwrap()).unwrap()
}

fn joint(a: f64, b: f64, rl: f64) -> Ss {
    let am = Mat::from_fn(2, 2, |i, j| [[0.0, 1.0], [-a, -rl]][i][j]);
    let bm = Mat::from_fn(2, 1, |i, _| [0.0, b][i]);
    let cm = Mat::from_fn(1, 2, |_, j| [1.0, 0.0][j]);
    Ss::new(am, bm, cm, Mat::zeros(1, 1)).unwrap()
}

/// `u = C (r − y)`, `y = G u`: closed loop from r to y.
fn closed_loop(c: &Ss, g: &Ss) -> Ss {
    feedback(&series(c, g).unwrap(), &Ss::gain(Mat::identity(1, 1)), FeedbackSign::Negative)
        .unwrap()
}

/// `den_C·den_G + sign·num_C·num_G` for `u = sign·C(r − y)` (sign = ±1).
fn char_poly(c_num: &Poly, c_den: &Poly, a: f64, b: f64, rl: f64, sign: f64) -> Poly {
    let g_den = Poly::new(vec![1.0, rl, a]);
    &(c_den * &g_den) + &(&(c_num * b) * sign)
}

/// Number of roots in the open right half plane by Routh's array (no zero pivots occur for
/// these polynomials; the test fails loudly if one does).
fn routh_rhp_count(p: &Poly) -> usize {
    let c = p.coeffs();
    let n = c.len();
    let mut rows: Vec<Vec<f64>> = vec![
        c.iter().step_by(2).copied().collect(),
        c.iter().skip(1).step_by(2).copied().collect(),
    ];
    let width = rows[0].len();
    for r in rows.iter_mut() {
        r.resize(width + 1, 0.0);
    }
    while rows.len() < n {
        let (r0, r1) = (&rows[rows.len() - 2], &rows[rows.len() - 1]);
        assert!(r1[0] != 0.0, "zero pivot in Routh's array of {p}");
        let next: Vec<f64> = (0..width)
            .map(|j| (r1[0] * r0[j + 1] - r0[0] * r1[j + 1]) / r1[0])
            .chain(std::iter::once(0.0))
            .collect();
        rows.push(next);
    }
    rows.windows(2).filter(|w| (w[0][0] > 0.0) != (w[1][0] > 0.0)).count()
}

/// Each computed pole has a distinct root of `p` within `tol·max(1, |root|)`.
fn assert_poles_are_roots(computed: &[c64], p: &Poly, tol: f64) {
    let roots = p.roots().unwrap();
    assert_eq!(computed.len(), roots.len(), "pole count vs degree of {p}");
    let mut used = vec![false; roots.len()];
    for z in computed {
        let (j, d) = roots
            .iter()
            .enumerate()
            .filter(|(j, _)| !used[*j])
            .map(|(j, r)| (j, (*r - *z).norm() / r.norm().max(1.0)))
            .min_by(|x, y| x.1.total_cmp(&y.1))
            .unwrap();
        assert!(d <= tol, "pole {z} is {d:.2e} from the nearest root {} of {p}", roots[j]);
        used[j] = true;
    }
}

fn corners(level: f64) -> impl Iterator<Item = [f64; 3]> {
    (0..8).map(move |c: usize| {
        std::array::from_fn(|bit| if c & (1 << bit) == 0 { 1.0 - level } else { 1.0 + level })
    })
}

fn step_info(cl: &Ss, t_end: f64, n: usize) -> (StepInfo, f64) {
    let t: Vec<f64> = (0..=n).map(|k| t_end * k as f64 / n as f64).collect();
    let dc = dcgain(cl).unwrap()[(0, 0)];
    let r = step(cl, Some(&t)).unwrap();
    let info =
        stepinfo_response(&r[0], &StepInfoOptions { final_value: Some(dc), ..Default::default() })
            .unwrap()[0];
    (info, r[0].y[(n, 0)])
}

#[test]
fn eq27_is_built_as_printed() {
    let k = k_mu();
    assert_eq!(k.nstates(), 4);
    // Poles in closed form: −5.2, −0.5, −5.25 ± j√(116.2 − 5.25²).
    let wd = (116.2_f64 - 5.25 * 5.25).sqrt();
    let expected = Poly::from_roots(&[
        c64::new(-5.2, 0.0),
        c64::new(-0.5, 0.0),
        c64::new(-5.25, wd),
        c64::new(-5.25, -wd),
    ])
    .unwrap();
    assert_poles_are_roots(&poles(&k).unwrap(), &expected, 1e-9);
    // DC gain −30·28.6·1.8 / (5.2·0.5·116.2).
    let k0 = -30.0 * 28.6 * 1.8 / (5.2 * 0.5 * 116.2);
    assert!((dcgain(&k).unwrap()[(0, 0)] - k0).abs() < 1e-10 * k0.abs());
}

#[test]
fn eq27_closed_loop_poles_are_the_roots_of_the_characteristic_polynomial() {
    let k = k_mu();
    let k_flip = negate(&k).unwrap();
    for &(j, a, b) in &JOINT_TYPES {
        for (ctrl, sign) in [(&k, 1.0), (&k_flip, -1.0)] {
            let cl = closed_loop(ctrl, &joint(a, b, R_OVER_L));
            assert_eq!(cl.nstates(), 6, "joint {j}");
            let p = char_poly(&k_num(), &k_den(), a, b, R_OVER_L, sign);
            assert_poles_are_roots(&poles(&cl).unwrap(), &p, 1e-8);
        }
    }
}

#[test]
fn eq27_with_negative_feedback_is_unstable_on_every_joint_and_perturbation() {
    let k = k_mu();
    for &(j, a, b) in &JOINT_TYPES {
        // Independent argument: the characteristic polynomial is monic with a negative value
        // at s = 0 (K(0)·G(0) < −1), so it has a positive real root.
        let p = char_poly(&k_num(), &k_den(), a, b, R_OVER_L, 1.0);
        assert!(p.eval_real(0.0) < 0.0, "joint {j}");
        let cl = closed_loop(&k, &joint(a, b, R_OVER_L));
        assert!(!is_stable(&cl).unwrap(), "joint {j}");
        let pl = poles(&cl).unwrap();
        assert!(pl.iter().any(|z| z.re > 0.0 && z.im == 0.0), "joint {j}: {pl:?}");
        // Exactly one right-half-plane pole, by Routh and by the eigenvalues.
        assert_eq!(routh_rhp_count(&p), 1, "joint {j}");
        assert_eq!(pl.iter().filter(|z| z.re > 0.0).count(), 1, "joint {j}");
        for level in LEVELS {
            for [sa, sb, sr] in corners(level) {
                let p = char_poly(&k_num(), &k_den(), a * sa, b * sb, R_OVER_L * sr, 1.0);
                assert_eq!(routh_rhp_count(&p), 1, "joint {j} at ±{level}: {p}");
            }
        }
    }
}

#[test]
fn eq27_with_the_sign_flipped_is_stable_on_the_whole_table1_box() {
    let k_flip = negate(&k_mu()).unwrap();
    for &(j, a, b) in &JOINT_TYPES {
        for level in LEVELS {
            for [sa, sb, sr] in corners(level) {
                let (a, b, rl) = (a * sa, b * sb, R_OVER_L * sr);
                let p = char_poly(&k_num(), &k_den(), a, b, rl, -1.0);
                assert_eq!(routh_rhp_count(&p), 0, "joint {j} at ±{level}: {p}");
                assert!(is_stable(&closed_loop(&k_flip, &joint(a, b, rl))).unwrap());
            }
        }
    }
}

#[test]
fn eq27_with_the_sign_flipped_leaves_a_type_0_steady_state_error() {
    let k_flip = negate(&k_mu()).unwrap();
    let k0 = 30.0 * 28.6 * 1.8 / (5.2 * 0.5 * 116.2);
    for &(j, a, b) in &JOINT_TYPES {
        let l0 = k0 * b / a;
        let expected = l0 / (1.0 + l0);
        let cl = closed_loop(&k_flip, &joint(a, b, R_OVER_L));
        let (info, y_end) = step_info(&cl, 60.0, 6000);
        assert!(
            (y_end - expected).abs() < 1e-6,
            "joint {j}: y(60) = {y_end}, L0/(1+L0) = {expected}"
        );
        // A steady-state error of about 1 %, since K has no integrator.
        assert!((0.005..0.02).contains(&(1.0 - expected)), "joint {j}");
        assert!(info.settling_time.is_finite() && info.settling_time < 60.0, "joint {j}");
    }
}

#[test]
fn eq27_step_metrics_agree_between_two_realizations_of_the_loop() {
    // The loop as a series/feedback interconnection and as the transfer function
    // −K G / (1 − K G) realized from its polynomials: same response, same metrics.
    let (a, b) = (1.0 / 16.0, 1.2);
    let cl = closed_loop(&negate(&k_mu()).unwrap(), &joint(a, b, R_OVER_L));
    let num = &(&k_num() * b) * -1.0;
    let den = char_poly(&k_num(), &k_den(), a, b, R_OVER_L, -1.0);
    let cl_tf = tf_to_ss(&Tf::siso(num, den).unwrap()).unwrap();
    let (i1, _) = step_info(&cl, 40.0, 8000);
    let (i2, _) = step_info(&cl_tf, 40.0, 8000);
    for (x, y, what) in [
        (i1.rise_time, i2.rise_time, "rise"),
        (i1.overshoot, i2.overshoot, "overshoot"),
        (i1.settling_time, i2.settling_time, "settling"),
        (i1.final_value, i2.final_value, "final"),
    ] {
        assert!((x - y).abs() <= 1e-6 * x.abs().max(1.0), "{what}: {x} vs {y}");
    }
    // Slow but well damped: the dominant pair is near −0.39 ± 0.37j.
    assert!(i1.rise_time > 1.0 && i1.rise_time < 10.0, "{i1:?}");
    assert!(i1.overshoot > 0.0 && i1.overshoot < 10.0, "{i1:?}");
}

#[test]
fn eq27_rotation_joint_overshoot_grows_with_the_perturbation() {
    // Joint 6 (largest loop gain b/a·|K(0)|): the worst-case overshoot over the box grows
    // strictly with the level.
    let k_flip = negate(&k_mu()).unwrap();
    let (a, b) = (5.0 / 11.0, 9.1);
    let nominal = step_info(&closed_loop(&k_flip, &joint(a, b, R_OVER_L)), 20.0, 4000).0;
    let mut last = nominal.overshoot;
    for level in LEVELS {
        let worst = corners(level)
            .map(|[sa, sb, sr]| {
                let g = joint(a * sa, b * sb, R_OVER_L * sr);
                step_info(&closed_loop(&k_flip, &g), 20.0, 4000).0.overshoot
            })
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(worst > last, "±{level}: {worst} ≤ {last}");
        last = worst;
    }
}

/// SIMC (Skogestad 2003) PID for joint 1 in series form with derivative filter N:
/// numerator and denominator of `Kc (τI s + 1)(τD s + 1) / (τI s (τD/N s + 1))`.
fn simc_pid(tau_c: f64, n: f64) -> (Poly, Poly, [f64; 3]) {
    let (a, b) = (1.0 / 16.0, 1.2);
    // s² + 10 s + a = (τ1 s + 1)(τ2 s + 1)·a, τ = 2/(10 ∓ √(100 − 4a)).
    let disc = (R_OVER_L * R_OVER_L - 4.0 * a).sqrt();
    let (tau1, tau2) = (2.0 / (R_OVER_L - disc), 2.0 / (R_OVER_L + disc));
    let k = b / a;
    let (kc, ti, td) = (tau1 / (k * tau_c), tau1.min(4.0 * tau_c), tau2);
    let num = &(&Poly::new(vec![ti, 1.0]) * &Poly::new(vec![td, 1.0])) * kc;
    let den = &Poly::new(vec![ti, 0.0]) * &Poly::new(vec![td / n, 1.0]);
    (num, den, [kc, ti, td])
}

#[test]
fn simc_pid_on_joint_1_is_robustly_stable_and_tracks_without_error() {
    let (num, den, [kc, ti, td]) = simc_pid(0.25, 10.0);
    assert!((ti - 1.0).abs() < 1e-12, "τI = 4τc when τ1 > 4τc");
    assert!((kc - 33.3125).abs() < 1e-3, "Kc = τ1/(k τc) = {kc}");
    let c = tf_to_ss(&Tf::siso(num.clone(), den.clone()).unwrap()).unwrap();
    let (a, b) = (1.0 / 16.0, 1.2);
    let cl = closed_loop(&c, &joint(a, b, R_OVER_L));
    let p = char_poly(&num, &den, a, b, R_OVER_L, 1.0);
    let pl = poles(&cl).unwrap();
    assert_poles_are_roots(&pl, &p, 1e-8);
    // τD = τ2 cancels the fast plant pole −1/τ2: it stays a closed-loop pole.
    assert!(pl.iter().any(|z| (z.re + 1.0 / td).abs() < 1e-6 && z.im.abs() < 1e-6), "{pl:?}");
    // Integral action: unit DC gain and zero steady-state error.
    assert!((dcgain(&cl).unwrap()[(0, 0)] - 1.0).abs() < 1e-10);
    let (info, y_end) = step_info(&cl, 20.0, 8000);
    assert!((y_end - 1.0).abs() < 1e-4, "y(20) = {y_end}");
    // Faster than the paper's μ row (rise 0.6 s) at the chosen τc, with moderate overshoot.
    assert!(info.rise_time < 0.6 && info.overshoot < 20.0, "{info:?}");
    for level in LEVELS {
        for [sa, sb, sr] in corners(level) {
            let p = char_poly(&num, &den, a * sa, b * sb, R_OVER_L * sr, 1.0);
            assert_eq!(routh_rhp_count(&p), 0, "±{level}: {p}");
        }
    }
}

#[test]
fn simc_pid_phase_margin_is_between_45_and_90_degrees() {
    let (num, den, _) = simc_pid(0.25, 10.0);
    let l = |w: f64| {
        let s = c64::new(0.0, w);
        num.eval(s) * 1.2 / (den.eval(s) * Poly::new(vec![1.0, R_OVER_L, 1.0 / 16.0]).eval(s))
    };
    // |L| falls through 1 once between 0.1 and 100 rad/s: bisect in log ω.
    let (mut lo, mut hi) = (0.1_f64, 100.0_f64);
    assert!(l(lo).norm() > 1.0 && l(hi).norm() < 1.0);
    for _ in 0..80 {
        let mid = (lo * hi).sqrt();
        if l(mid).norm() > 1.0 { lo = mid } else { hi = mid }
    }
    let lc = l(lo);
    let pm = (-lc.im).atan2(-lc.re).to_degrees();
    assert!((45.0..90.0).contains(&pm), "PM = {pm} at {lo} rad/s");
}
