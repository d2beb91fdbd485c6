//! The robot design of the paper, run from its `.mu` files through the `dsl` library (the
//! same path as `dkit run`), with the properties of issue #10 asserted on the report:
//!
//! - the μ controller's peak μ (D-K and an independent `robperf`) is below 1;
//! - the H∞ controller's robust-performance μ on the same interconnection is above 1;
//! - the reduced controller has order 4, is robustly stable and keeps robust performance;
//! - at 15 % structural perturbation the μ controller overshoots less than the H∞ one;
//! - every closed loop of Table 1 is stable at every perturbation (nominal, 5, 10, 15 %);
//! - the paper's eq. 27 controller is unstable with u = K(r − y) and stable sign-flipped;
//! - the four joint types (Fig. 13) and the 7-joint block-diagonal model (14 plant states) are
//!   robustly stable with their μ controllers.
//!
//! The bounds are the design's measured values with margins (`docs/paper-reproduction.md`
//! lists the measurements); they are properties, not golden numbers: a change in a solver
//! that keeps the design valid keeps them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use dkit::dsl;
use serde_json::Value;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("dsl-examples/robot").join(name)
}

/// Runs a `.mu` file as `dkit run` does and returns its jobs by name (as report JSON).
fn run(name: &str) -> BTreeMap<String, Value> {
    let path = example(name);
    let src = std::fs::read_to_string(&path).expect("the example exists");
    let analysis = dsl::analyze(&src);
    let errors: Vec<_> = analysis
        .diagnostics
        .iter()
        .filter(|d| d.severity == dsl::Severity::Error)
        .map(|d| d.message.clone())
        .collect();
    assert!(errors.is_empty(), "{name} does not check: {errors:?}");
    let loader = dsl::eval::FsLoader { base: path.parent().expect("a folder").to_path_buf() };
    let out = dsl::run_program(&analysis, name, &loader, &|_| {});
    let failed: Vec<String> = out
        .report
        .jobs
        .iter()
        .filter(|j| j.error.is_some())
        .map(|j| format!("{}: {}", j.name, j.error.clone().unwrap_or_default()))
        .collect();
    assert!(failed.is_empty(), "{name}: jobs failed: {failed:#?}");
    let report = serde_json::to_value(&out.report).expect("the report serializes");
    report["jobs"]
        .as_array()
        .expect("jobs")
        .iter()
        .map(|j| (j["name"].as_str().expect("a name").to_owned(), j["result"].clone()))
        .collect()
}

fn num(v: &Value, what: &str) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{what} is not a number: {v}"))
}

/// Per perturbation (percent) of a `step` result: (stable, overshoot %).
fn step_rows(r: &Value) -> Vec<(f64, bool, f64)> {
    r["perturbations"]
        .as_array()
        .expect("perturbations")
        .iter()
        .map(|p| {
            let os = p["overshoot"].as_array().and_then(|a| a.first()).and_then(Value::as_f64);
            (
                num(&p["percent"], "percent"),
                p["stable"].as_bool().expect("stable"),
                os.unwrap_or(f64::INFINITY),
            )
        })
        .collect()
}

#[test]
fn robot_joint_mu_beats_hinf_and_every_loop_is_stable() {
    let jobs = run("robot.mu");

    // μ controller: robust performance by D-K and by an independent robperf sweep.
    let km = &jobs["Km"];
    let mu = num(&km["mu_peak"], "Km mu_peak");
    assert!(mu < 1.0, "μ controller peak μ {mu} ≥ 1");
    let history = km["history"].as_array().expect("history");
    assert!(history.len() >= 2, "D-K ran {} iteration(s)", history.len());
    let first = num(&history[0]["mu_peak"], "first iteration μ");
    assert!(first > 1.0 && first > mu, "first D-K iteration μ {first} vs best {mu}");
    let rp_m = num(&jobs["rp_m"]["mu_peak_upper"], "rp_m");
    assert!(rp_m < 1.0, "robperf of the μ controller: μ {rp_m} ≥ 1");

    // H∞ controller on the same interconnection: robust performance violated.
    let rp_h = num(&jobs["rp_h"]["mu_peak_upper"], "rp_h");
    assert!(rp_h > 1.0, "H∞ controller's robust-performance μ {rp_h} ≤ 1");
    assert!(rp_h > rp_m, "H∞ μ {rp_h} not above μ controller's {rp_m}");
    let gamma = num(&jobs["Kh"]["gamma"], "Kh gamma");
    assert!(gamma < 1.0, "the nominal H∞ design meets nominal performance: γ = {gamma}");

    // Reduced μ controller: order 4, robustly stable, robust performance kept.
    assert_eq!(jobs["Kr"]["order"].as_u64(), Some(4));
    assert_eq!(jobs["Kr"]["system"]["a"].as_array().map(Vec::len), Some(4));
    let rs_r = num(&jobs["rs_r"]["margin_lower"], "rs_r");
    assert!(rs_r > 1.0, "reduced controller's robust stability margin {rs_r} ≤ 1");
    let rp_r = num(&jobs["rp_r"]["mu_peak_upper"], "rp_r");
    assert!(rp_r < 1.0, "reduced controller's robust-performance μ {rp_r} ≥ 1");

    // Robust stability of every designed controller (a, b and the unmodelled dynamics).
    for name in ["rs_h", "rs_m", "rs_pid", "rs_27n"] {
        let m = num(&jobs[name]["margin_lower"], name);
        assert!(m > 1.0, "{name}: robust stability margin {m} ≤ 1");
    }

    // Table 1: every loop stable at every perturbation; μ overshoots less than H∞ at 15 %.
    let mut at15 = BTreeMap::new();
    for name in ["step_h", "step_m", "step_r", "step_pid", "step_27n"] {
        let rows = step_rows(&jobs[name]);
        let percents: Vec<f64> = rows.iter().map(|r| r.0).collect();
        assert_eq!(percents, [0.0, 5.0, 10.0, 15.0], "{name}");
        for (p, stable, _) in &rows {
            assert!(stable, "{name}: unstable at {p} %");
        }
        at15.insert(name, rows[3].2);
    }
    assert!(
        at15["step_m"] < at15["step_h"],
        "overshoot at 15 %: μ {} vs H∞ {}",
        at15["step_m"],
        at15["step_h"]
    );

    // Nominal poles: the designs are stable; eq. 27 as printed (u = K(r − y)) is not.
    for name in ["poles_h", "poles_m", "poles_r", "poles_pid", "poles_27n"] {
        assert_eq!(jobs[name]["stable"].as_bool(), Some(true), "{name}");
    }
    assert_eq!(jobs["poles_27"]["stable"].as_bool(), Some(false), "eq. 27 with u = K(r − y)");

    // Fig. 11: every tracking run stays bounded and stable; the error summaries exist.
    for name in ["sq_h", "sq_m", "sq_pid", "sin_h", "sin_m", "sin_pid", "ms_h", "ms_m", "ms_pid"] {
        let r = &jobs[name];
        let rms = num(&r["error_rms"][0], name);
        let max = num(&r["error_max"][0], name);
        assert!(rms.is_finite() && rms > 0.0 && rms <= max, "{name}: rms {rms}, max {max}");
        for p in r["perturbations"].as_array().expect("perturbations") {
            assert_eq!(p["stable"].as_bool(), Some(true), "{name} at {}", p["percent"]);
        }
    }

    // The export of the reduced controller: four discrete poles inside the unit circle.
    let kc = &jobs["Kc"];
    let poles = kc["poles_discrete"].as_array().expect("poles_discrete");
    assert_eq!(poles.len(), 4);
    for p in poles {
        let (re, im) = (num(&p[0], "re"), num(&p[1], "im"));
        assert!(re.hypot(im) < 1.0, "discrete pole {re}+{im}j outside the unit circle");
    }
}

#[test]
fn four_joint_types_and_the_seven_joint_model_are_robust() {
    let jobs = run("joints.mu");
    for j in ["1", "3", "4", "6", "7"] {
        let mu = num(&jobs[&format!("Km{j}")]["mu_peak"], "mu_peak");
        assert!(mu < 1.0, "joint {j}: μ controller peak μ {mu} ≥ 1");
        let rp_m = num(&jobs[&format!("rp_m{j}")]["mu_peak_upper"], "rp_m");
        let rp_h = num(&jobs[&format!("rp_h{j}")]["mu_peak_upper"], "rp_h");
        assert!(rp_m < 1.0 && rp_h > 1.0, "joint {j}: robperf μ {rp_m} (μ) vs {rp_h} (H∞)");
        let rs = num(&jobs[&format!("rs_m{j}")]["margin_lower"], "rs_m");
        assert!(rs > 1.0, "joint {j}: robust stability margin {rs} ≤ 1");
    }
    // Fig. 13: velocity set-point steps (rotation 0.8, stretch 0.68, horizontal 0.65, vertical
    // 0.6 kr/min): every controller reaches its set-point within 5 % and the loops stay stable
    // at 15 %.
    for (j, setpoint) in [("6", 0.8), ("1", 0.68), ("4", 0.65), ("3", 0.6)] {
        for c in ["h", "m", "pid"] {
            let name = format!("vel_{c}{j}");
            let r = &jobs[&name];
            let fin = num(&r["final_value"][0], "final_value");
            assert!(
                (fin / setpoint - 1.0).abs() < 0.05,
                "{name}: final value {fin} for the set-point {setpoint}"
            );
            for (p, stable, _) in step_rows(r) {
                assert!(stable, "{name}: unstable at {p} %");
            }
        }
    }
    // The 7-joint block-diagonal closed loop: 14 plant states plus the 7 controllers' states,
    // stable. (Its robust stability over the 14 parameters is the smallest per-joint margin,
    // asserted above; the direct sweep, seven_joints.mu, takes minutes: see the ignored test.)
    assert_eq!(jobs["poles_7"]["stable"].as_bool(), Some(true));
    let n = jobs["poles_7"]["poles"].as_array().map_or(0, Vec::len);
    let states: usize = ["Km1", "Km1", "Km3", "Km4", "Km4", "Km6", "Km7"]
        .iter()
        .map(|k| jobs[*k]["controller"]["a"].as_array().map_or(0, Vec::len))
        .sum();
    assert_eq!(n, 14 + states, "the 7-joint loop's poles: 14 plant states + {states}");
}

#[test]
#[ignore = "the μ sweep over 14 real parameters solves one LMI per frequency: 4 to 11 minutes \
            in a debug build (measured); run with `cargo test --test robot -- --ignored`"]
fn seven_joint_model_is_robustly_stable_over_all_fourteen_parameters() {
    let jobs = run("seven_joints.mu");
    assert_eq!(jobs["poles_7"]["stable"].as_bool(), Some(true));
    let rs = num(&jobs["rs_7"]["margin_lower"], "rs_7");
    assert!(rs > 1.0, "7-joint robust stability margin {rs} ≤ 1");
}
