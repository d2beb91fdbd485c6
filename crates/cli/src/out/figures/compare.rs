//! Figures across jobs, one controller per job: step responses at one set-point, tracking of
//! one reference, and the μ upper bounds of the robust stability / performance analyses.

use serde_json::Value;

use super::super::data::{field, list, nums_at, rows_at};
use super::super::md::num;
use super::super::svg::{HLine, Line, Plot, Scale, Series};
use super::time::{pct_label, reference};
use super::{GREY, LOG_AXIS_RATIO, mu_one, spread};

/// Per group of `step` jobs (≥ 2) with the same step height and time grid (several
/// controllers at one set-point), the nominal first-channel responses in one figure, each
/// job's largest perturbation dashed in the same colour.
pub(super) fn step_comparisons(jobs: &[(&str, &str, &Value)]) -> Vec<Plot> {
    /// Jobs on the same step height and time grid: `(height, t, members)`.
    type Group<'a> = (f64, Vec<f64>, Vec<(&'a str, &'a Value)>);
    let mut groups: Vec<Group<'_>> = Vec::new();
    for (name, kind, r) in jobs {
        if *kind != "step" {
            continue;
        }
        let (h, t) = (field(r, "amplitude"), nums_at(r, "t"));
        let same = |g: &Group<'_>| (g.0 == h || (g.0.is_nan() && h.is_nan())) && g.1 == t;
        match groups.iter_mut().find(|g| same(g)) {
            Some(g) => g.2.push((name, r)),
            None => groups.push((h, t, vec![(name, r)])),
        }
    }
    let mut out = Vec::new();
    for (h, t, members) in groups.into_iter().filter(|g| g.2.len() >= 2) {
        let height = if h.is_finite() { format!("height {}, ", num(h)) } else { String::new() };
        let mut p = Plot::new(
            format!(
                "Step responses compared ({height}first channel; dashed: largest perturbation)"
            ),
            "time (s)",
            "output",
            Scale::Linear,
            Scale::Linear,
        );
        if h.is_finite() {
            p.hlines.push(HLine { y: h, label: format!("step height {}", num(h)) });
        }
        for (c, (name, r)) in members.iter().enumerate() {
            let y = rows_at(r, "y").into_iter().next().unwrap_or_default();
            p.series.push(Series::new(name.to_string(), t.clone(), y).with_color(c));
            let worst = list(r, "perturbations")
                .iter()
                .filter(|q| field(q, "percent") != 0.0)
                .max_by(|a, b| field(a, "percent").total_cmp(&field(b, "percent")));
            if let Some(w) = worst {
                let yw = rows_at(w, "y").into_iter().next().unwrap_or_default();
                let stable = w.get("stable").and_then(Value::as_bool) != Some(false);
                p.series.push(
                    Series::new(format!("{name} at {}", pct_label(w)), t.clone(), yw)
                        .with_line(Line::Dashed)
                        .with_color(c)
                        .with_autoscale(stable),
                );
            }
        }
        out.push(p);
    }
    out
}

/// The μ upper bounds of every `kind` job (≥ 2: one per controller) in one figure.
pub(super) fn mu_comparison(
    jobs: &[(&str, &str, &Value)],
    kind: &str,
    curve: &str,
    what: &str,
) -> Option<Plot> {
    let sel: Vec<&(&str, &str, &Value)> = jobs.iter().filter(|j| j.1 == kind).collect();
    if sel.len() < 2 {
        return None;
    }
    let mut p = Plot::new(
        format!("{what} compared: μ upper bounds"),
        "frequency (rad/s)",
        "μ",
        Scale::Log,
        Scale::Linear,
    );
    p.hlines.push(mu_one());
    for (c, (name, _, r)) in sel.iter().enumerate() {
        let (w, mu) = (nums_at(r, "omega"), nums_at(r, curve));
        let peak = mu.iter().copied().filter(|m| m.is_finite()).fold(f64::NAN, f64::max);
        p.series.push(Series::new(format!("{name} (peak {})", num(peak)), w, mu).with_color(c));
    }
    if spread(p.series.iter().flat_map(|s| s.y.iter().copied())) > LOG_AXIS_RATIO {
        p.y_scale = Scale::Log;
    }
    Some(p)
}

/// One figure per group of `lsim` jobs (≥ 2) with the same time grid and reference signal:
/// the reference and each job's first output.
pub(super) fn lsim_comparisons(jobs: &[(&str, &str, &Value)]) -> Vec<Plot> {
    /// Jobs on the same time grid and reference: `(t, reference, members)`.
    type Group<'a> = (Vec<f64>, Vec<f64>, Vec<(&'a str, &'a Value)>);
    let mut groups: Vec<Group<'_>> = Vec::new();
    for (name, kind, r) in jobs {
        if *kind != "lsim" {
            continue;
        }
        let Some((_, u)) = reference(r) else { continue };
        let t = nums_at(r, "t");
        match groups.iter_mut().find(|g| g.0 == t && g.1 == u) {
            Some(g) => g.2.push((name, r)),
            None => groups.push((t, u, vec![(name, r)])),
        }
    }
    groups
        .into_iter()
        .filter(|g| g.2.len() >= 2)
        .map(|(t, u, members)| {
            let names: Vec<&str> = members.iter().map(|m| m.0).collect();
            let mut p = Plot::new(
                format!("Tracking compared: {}", names.join(", ")),
                "time (s)",
                "output",
                Scale::Linear,
                Scale::Linear,
            );
            p.series.push(
                Series::new("reference", t.clone(), u).with_line(Line::Dotted).with_color(GREY),
            );
            for (c, (name, r)) in members.iter().enumerate() {
                let y = rows_at(r, "y").into_iter().next().unwrap_or_default();
                let e = nums_at(r, "error_rms").first().copied().unwrap_or(f64::NAN);
                let label = format!("{name} (RMS error {})", num(e));
                p.series.push(Series::new(label, t.clone(), y).with_color(c));
            }
            p
        })
        .collect()
}
