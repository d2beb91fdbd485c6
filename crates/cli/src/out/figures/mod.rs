//! The figures of a report, built from its JSON: singular values (`hinfnorm`, `hinfsyn`), μ
//! bounds over frequency (`mussv`, `robstab`, `robperf`), pole maps (`poles`, `codegen`), the
//! D-K history of `musyn` (`dk`: peak μ per iteration, μ(ω) per iteration), time responses
//! (`time`: `step` with one trace per perturbation, `lsim` with the reference and
//! per-perturbation traces) and, when a file has several jobs of a kind, comparison figures
//! across them (`compare`: steps at one set-point, tracking of one reference, μ bounds).
//! Drawn by [`super::svg`].

use serde_json::Value;

mod compare;
mod dk;
mod time;

use super::data::{complex_at, field, file_stem, nums_at, ok_jobs, rows_at};
use super::md::num;
use super::svg::{HLine, Line, Plot, Scale, Series};

/// Palette index of reference signals (grey).
const GREY: usize = 9;
/// Palette index of other inputs (disturbances).
const OLIVE: usize = 8;
/// Values spanning more than this ratio (peak μ over the D-K iterations, μ curves of
/// different controllers) are drawn on a log axis.
const LOG_AXIS_RATIO: f64 = 10.0;

/// One figure: the file it goes to and the plot.
#[derive(Clone, Debug)]
pub struct Figure {
    /// File name (`<job>.svg`, `<job>_<what>.svg`).
    pub file: String,
    /// The plot (its title is the link text in `report.md`).
    pub plot: Plot,
}

/// `max/min` of the positive finite values (1 when there are none).
fn spread(v: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = v
        .filter(|m| m.is_finite() && *m > 0.0)
        .fold((f64::INFINITY, 0.0f64), |(a, b), m| (a.min(m), b.max(m)));
    if hi > 0.0 { hi / lo } else { 1.0 }
}

fn mu_one() -> HLine {
    HLine { y: 1.0, label: "μ = 1".into() }
}

fn sigma(title: String, s: Option<&Value>) -> Option<Plot> {
    let s = s?;
    let omega = nums_at(s, "omega");
    let values = rows_at(s, "values");
    let n = values.first().map_or(0, Vec::len);
    let mut p = Plot::new(title, "frequency (rad/s)", "singular value", Scale::Log, Scale::Log);
    p.series = (0..n)
        .map(|i| {
            let y = values.iter().map(|v| v.get(i).copied().unwrap_or(f64::NAN)).collect();
            Series::new(format!("σ{}", i + 1), omega.clone(), y)
        })
        .collect();
    Some(p)
}

fn bounds(title: String, omega: Vec<f64>, upper: Vec<f64>, lower: Vec<f64>) -> Plot {
    let mut p = Plot::new(title, "frequency (rad/s)", "μ", Scale::Log, Scale::Linear);
    p.hlines.push(mu_one());
    p.series.push(Series::new("upper bound", omega.clone(), upper));
    p.series.push(Series::new("lower bound", omega, lower).with_line(Line::Dashed));
    p
}
/// Poles in the complex plane (`poles`: the s plane with the imaginary axis; `codegen`: the
/// z plane with the unit circle).
fn pole_map(name: &str, r: &Value, discrete: bool) -> Plot {
    let key = if discrete { "poles_discrete" } else { "poles" };
    let z = complex_at(r, key);
    let title = if discrete {
        format!("{name} — discrete controller poles (ts = {} s)", num(field(r, "ts")))
    } else {
        let stable = match r.get("stable").and_then(Value::as_bool) {
            Some(true) => "stable",
            Some(false) => "unstable",
            None => "stability unknown",
        };
        format!("{name} — poles ({stable}, max real part {})", num(field(r, "max_real")))
    };
    let mut p = Plot::new(title, "real part", "imaginary part", Scale::Linear, Scale::Linear);
    if discrete {
        let n = 181;
        let th: Vec<f64> =
            (0..n).map(|k| std::f64::consts::TAU * k as f64 / (n - 1) as f64).collect();
        p.series.push(
            Series::new(
                "unit circle",
                th.iter().map(|t| t.cos()).collect(),
                th.iter().map(|t| t.sin()).collect(),
            )
            .with_line(Line::Dotted)
            .with_color(GREY),
        );
    } else {
        // The imaginary axis, over the poles' vertical extent.
        let m = z.iter().map(|(_, b)| b.abs()).fold(1.0, f64::max);
        p.series.push(
            Series::new("imaginary axis", vec![0.0, 0.0], vec![-m, m])
                .with_line(Line::Dotted)
                .with_color(GREY),
        );
    }
    p.series.push(
        Series::new(
            format!("{} poles", z.len()),
            z.iter().map(|w| w.0).collect(),
            z.iter().map(|w| w.1).collect(),
        )
        .with_line(Line::Markers),
    );
    p
}
/// Every figure of a serialized report, with unique file names, in job order then the
/// comparisons.
pub fn figures(report: &Value) -> Vec<Figure> {
    let jobs = ok_jobs(report);
    let mut out: Vec<(String, Plot)> = Vec::new();
    for (name, kind, r) in &jobs {
        let stem = file_stem(name);
        match *kind {
            "hinfnorm" => {
                let title = format!("{name} — singular values (‖G‖∞ = {})", num(field(r, "norm")));
                out.extend(sigma(title, r.get("sigma")).map(|p| (format!("{stem}.svg"), p)));
            }
            "hinfsyn" | "h2syn" => {
                let title = format!(
                    "{name} — closed-loop singular values (γ = {})",
                    num(field(r, "gamma"))
                );
                out.extend(sigma(title, r.get("sigma")).map(|p| (format!("{stem}.svg"), p)));
            }
            "mussv" => {
                let title = format!("{name} — μ bounds");
                let (w, u, l) =
                    (nums_at(r, "omega"), nums_at(r, "upper_curve"), nums_at(r, "lower_curve"));
                out.push((format!("{stem}.svg"), bounds(title, w, u, l)));
            }
            "robstab" => {
                let title = format!(
                    "{name} — robust stability μ bounds (margin ≥ {})",
                    num(super::data::field_or_inf(r, "margin_lower"))
                );
                let (w, u, l) =
                    (nums_at(r, "omega"), nums_at(r, "upper_curve"), nums_at(r, "lower_curve"));
                out.push((format!("{stem}.svg"), bounds(title, w, u, l)));
            }
            "robperf" => {
                let title = format!(
                    "{name} — robust performance μ bounds (peak μ ≤ {})",
                    num(super::data::field_or_inf(r, "mu_peak_upper"))
                );
                let (w, u, l) =
                    (nums_at(r, "omega"), nums_at(r, "mu_upper"), nums_at(r, "mu_lower"));
                out.push((format!("{stem}.svg"), bounds(title, w, u, l)));
            }
            "musyn" => {
                out.push((format!("{stem}_iterations.svg"), dk::dk_peaks(name, r)));
                out.extend(dk::dk_curves(name, r).map(|p| (format!("{stem}_mu.svg"), p)));
            }
            "step" | "lsim" => out.extend(time::time_figures(name, kind, r)),
            "poles" => out.push((format!("{stem}.svg"), pole_map(name, r, false))),
            "codegen" => out.push((format!("{stem}_poles.svg"), pole_map(name, r, true))),
            _ => {}
        }
    }
    let steps = compare::step_comparisons(&jobs);
    let one = steps.len() == 1;
    for (k, p) in steps.into_iter().enumerate() {
        let file =
            if one { "compare_step.svg".to_owned() } else { format!("compare_step_{}.svg", k + 1) };
        out.push((file, p));
    }
    for (k, p) in compare::lsim_comparisons(&jobs).into_iter().enumerate() {
        out.push((format!("compare_lsim_{}.svg", k + 1), p));
    }
    for (kind, curve, what) in [
        ("robstab", "upper_curve", "Robust stability"),
        ("robperf", "mu_upper", "Robust performance"),
    ] {
        out.extend(
            compare::mu_comparison(&jobs, kind, curve, what)
                .map(|p| (format!("compare_{kind}.svg"), p)),
        );
    }
    let mut used: Vec<String> = Vec::new();
    out.into_iter()
        .filter(|(_, p)| p.has_curve())
        .map(|(file, plot)| {
            let mut f = file.clone();
            let mut n = 2;
            while used.contains(&f) {
                f = format!("{}_{n}.svg", file.trim_end_matches(".svg"));
                n += 1;
            }
            used.push(f.clone());
            Figure { file: f, plot }
        })
        .collect()
}
#[cfg(test)]
mod tests {
    use super::*;
    use crate::out::svg::Scale;
    use crate::out::svg::{render, tests::assert_well_formed};
    use serde_json::json;

    fn ok(name: &str, kind: &str, result: Value) -> Value {
        json!({"name": name, "kind": kind, "status": "ok", "result": result, "error": null, "seconds": 0.5})
    }

    fn lsim(name: &str, y: [f64; 4]) -> Value {
        ok(
            name,
            "lsim",
            json!({"t": [0, 1, 2, 3], "y": [y], "u": [[0, 1, 1, 1], [0, 0, 0.1, 0]],
            "channels": ["y1"], "reference": 1, "rise_time": [], "overshoot": [], "settling_time": [],
            "final_value": [1], "error_rms": [0.3], "error_max": [0.9],
            "perturbations": [
                {"percent": 0, "corners": 1, "stable": true, "y": [y], "error_rms": [0.3], "error_max": [0.9]},
                {"percent": 10, "corners": 4, "stable": true, "y": [[0, 0.5, 1.1, 1.0]], "error_rms": [0.35], "error_max": [0.95]},
                {"percent": 15, "corners": 4, "stable": false, "y": [[0, 0.5, 10, 1e6]], "error_rms": [1e5], "error_max": [1e6]}
            ]}),
        )
    }

    fn polylines(p: &Plot) -> usize {
        let s = render(p);
        let names = assert_well_formed(&s);
        names.iter().filter(|n| *n == "polyline").count()
    }

    #[test]
    fn musyn_history_and_curves() {
        let r = json!({"file": "t.mu", "jobs": [ok("Km", "musyn", json!({
        "mu_peak": 0.98, "best_iteration": 3, "omega": [1, 10], "mu_curve": [0.5, 0.98],
        "history": [
            {"iteration": 1, "gamma": 1.3, "mu_peak": 1.15, "omega": [1, 10, 100], "mu": [1, 1.15, 0.2]},
            {"iteration": 2, "gamma": 1.1, "mu_peak": 1.01, "omega": [1, 10, 100], "mu": [0.9, 1.01, 0.2]},
            {"iteration": 3, "gamma": 1.0, "mu_peak": 0.98, "omega": [1, 10, 100], "mu": [0.8, 0.98, 0.2]}
        ]}))]});
        let f = figures(&r);
        let files: Vec<&str> = f.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(files, ["Km_iterations.svg", "Km_mu.svg"]);
        assert!(f[0].plot.integer_x);
        assert_eq!(f[0].plot.y_scale, Scale::Linear);
        assert_eq!(polylines(&f[0].plot), 2, "μ and γ per iteration");
        let s = render(&f[0].plot);
        assert_eq!(s.matches("<circle").count(), 3 * 2 + 2, "markers + legend dots");
        assert!(s.contains("μ = 1"));
        assert_eq!(polylines(&f[1].plot), 3, "one curve per iteration");
        let s = render(&f[1].plot);
        assert!(s.contains(">iteration 3 (best)</text>"));
        assert_eq!(s.matches("stroke-width=\"3.2\"").count(), 1, "the best curve is bold");
        assert_eq!(f[1].plot.y_scale, Scale::Linear);
        // A diverging iteration switches the axis to log.
        let r3 = json!({"jobs": [ok("Km", "musyn", json!({"history": [
            {"iteration": 1, "gamma": 180, "mu_peak": 1.2}, {"iteration": 2, "gamma": 1, "mu_peak": 12.9},
            {"iteration": 3, "gamma": 1, "mu_peak": 0.98}]}))]});
        assert_eq!(figures(&r3)[0].plot.y_scale, Scale::Log);
        // Without per-iteration curves, the best iteration's curve is drawn.
        let r2 = json!({"jobs": [ok("Km", "musyn", json!({"best_iteration": 1, "omega": [1, 10],
            "mu_curve": [0.5, 0.9], "history": [{"iteration": 1, "gamma": 1, "mu_peak": 0.9}]}))]});
        let f2 = figures(&r2);
        assert_eq!(f2.len(), 2, "a single iteration still gets its marker plot");
        assert_eq!(polylines(&f2[0].plot), 0);
        assert!(render(&f2[0].plot).contains("<circle"));
        assert_eq!(polylines(&f2[1].plot), 1);
    }

    #[test]
    fn lsim_with_reference_and_perturbations_and_comparison() {
        let r = json!({"jobs": [lsim("tr_mu", [0.0, 0.8, 1.0, 1.0]), lsim("tr_hinf", [0.0, 0.6, 1.2, 1.0])]});
        let f = figures(&r);
        let files: Vec<&str> = f.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(files, ["tr_mu.svg", "tr_hinf.svg", "compare_lsim_1.svg"]);
        // reference + input u2 (a disturbance) + nominal + 10 % + 15 % (the 0 % entry repeats
        // the nominal).
        assert_eq!(polylines(&f[0].plot), 5);
        let s = render(&f[0].plot);
        assert!(
            s.contains(">reference (u1)</text>")
                && s.contains(">15 % (worst of 4), unstable</text>"),
            "{s}"
        );
        assert!(f[0].plot.title.contains("tracking (RMS error 0.3)"), "{}", f[0].plot.title);
        // The unstable trace does not set the range (clipped instead).
        assert!(!s.contains(">1.0e6<") && !s.contains(">1000000<"), "{s}");
        // Comparison: reference + one output per job.
        assert_eq!(polylines(&f[2].plot), 3);
        assert!(render(&f[2].plot).contains("tr_hinf (RMS error 0.3)"));
    }

    #[test]
    fn codegen_pole_map_in_the_unit_circle() {
        let r = json!({"jobs": [ok("Kc", "codegen", json!({"ts": 0.01,
            "poles_discrete": [[1, 0], [0.5, 0.2], [0.5, -0.2]]}))]});
        let f = figures(&r);
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].file, "Kc_poles.svg");
        let s = render(&f[0].plot);
        assert_eq!(s.matches("<polyline").count(), 1, "the unit circle");
        assert_eq!(s.matches("<circle").count(), 4);
        assert!(s.contains(">3 poles</text>") && f[0].plot.title.contains("ts = 0.01 s"));
    }

    #[test]
    fn steps_per_perturbation_per_channel_and_compared() {
        let pert = |pc: f64, y: [[f64; 3]; 2]| json!({"percent": pc, "corners": 4, "stable": true, "y": y});
        let st = |name: &str| {
            ok(
                name,
                "step",
                json!({"t": [0, 1, 2], "y": [[0, 0.9, 1], [0, 0.1, 0]],
            "channels": ["y1<-u1", "y2<-u1"], "amplitude": 0.8,
            "perturbations": [pert(0.0, [[0.0, 0.9, 1.0], [0.0, 0.1, 0.0]]),
                              pert(5.0, [[0.0, 1.0, 1.0], [0.0, 0.2, 0.0]]),
                              pert(15.0, [[0.0, 1.2, 1.0], [0.0, 0.3, 0.0]])]}),
            )
        };
        let mut other = st("s_other");
        other["result"]["amplitude"] = json!(0.6);
        let r = json!({"jobs": [st("s_mu"), st("s-pid"), other]});
        let f = figures(&r);
        let files: Vec<&str> = f.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(
            files,
            [
                "s_mu_y1__u1.svg",
                "s_mu_y2__u1.svg",
                "s_pid_y1__u1.svg",
                "s_pid_y2__u1.svg",
                "s_other_y1__u1.svg",
                "s_other_y2__u1.svg",
                "compare_step.svg"
            ]
        );
        // nominal + 5 % + 15 %, legend per percentage, step height line.
        assert_eq!(polylines(&f[0].plot), 3);
        let s = render(&f[0].plot);
        assert!(
            s.contains(">nominal</text>")
                && s.contains(">5 % (worst of 4)</text>")
                && s.contains(">15 % (worst of 4)</text>")
        );
        assert!(s.contains("step height 0.8"));
        // Comparison: nominal + largest perturbation per job.
        // Comparison (the jobs at height 0.8 only): nominal + largest perturbation per job.
        assert_eq!(polylines(&f[6].plot), 4);
        let s = render(&f[6].plot);
        assert!(s.contains(">s-pid at 15 % (worst of 4)</text>") && !s.contains("s_other"));
        assert!(f[6].plot.title.contains("height 0.8"));
    }

    #[test]
    fn bounds_and_sigma_and_unknown_kinds() {
        let r = json!({"jobs": [
            ok("rp", "robperf", json!({"mu_peak_upper": 0.95, "omega": [0.1, 1, 10], "mu_upper": [0.2, 0.95, 0.1], "mu_lower": [0.2, 0.9, 0.1]})),
            ok("n", "hinfnorm", json!({"norm": 2, "sigma": {"omega": [0.1, 1, 10], "values": [[2, 1], [1, 0.5], [0.1, 0.05]]}})),
            ok("p", "poles", json!({"poles": [[-1, 0]], "stable": true, "max_real": -1})),
            ok("e", "rs", json!({"omega": []})),
            ok("same", "robstab", json!({"margin_lower": 2, "omega": [1, 2], "upper_curve": [0.5, 0.4], "lower_curve": [0.5, 0.4]})),
            ok("same", "robstab", json!({"margin_lower": 2, "omega": [1, 2], "upper_curve": [0.5, 0.4], "lower_curve": [0.5, 0.4]}))
        ]});
        let f = figures(&r);
        let files: Vec<&str> = f.iter().map(|f| f.file.as_str()).collect();
        assert_eq!(
            files,
            ["rp.svg", "n.svg", "p.svg", "same.svg", "same_2.svg", "compare_robstab.svg"]
        );
        assert_eq!(polylines(&f[5].plot), 2);
        assert!(render(&f[5].plot).contains(">same (peak 0.5)</text>"));
        // The pole map: the imaginary axis (a line) and one marker per pole, no pole line.
        let s = render(&f[2].plot);
        assert_eq!(s.matches("<polyline").count(), 1);
        assert_eq!(s.matches("<circle").count(), 2, "the pole and its legend marker");
        assert_eq!(polylines(&f[0].plot), 2);
        assert!(f[0].plot.title.contains("peak μ ≤ 0.95"));
        assert_eq!(polylines(&f[1].plot), 2);
    }
}
