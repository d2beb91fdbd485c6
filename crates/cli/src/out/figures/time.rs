//! Time-response figures of one `step` or `lsim` job: the nominal response, one dashed trace
//! per perturbation (unstable ones clipped), the step height or the reference signal and the
//! other acting inputs.

use serde_json::Value;

use super::super::data::{field, file_stem, list, nums_at, rows_at};
use super::super::md::num;
use super::super::svg::{HLine, Line, Plot, Scale, Series};
use super::{GREY, OLIVE};

/// The reference trace of an `lsim` result: input `reference` (1-based) of `u`, as the report
/// names it (`lsim(…, reference: k)`); `None` without a reference.
pub(super) fn reference(r: &Value) -> Option<(usize, Vec<f64>)> {
    let t = nums_at(r, "t");
    // One row per input, each on `t`.
    let u: Vec<Vec<f64>> = rows_at(r, "u").into_iter().filter(|row| row.len() == t.len()).collect();
    let k = r.get("reference").and_then(Value::as_u64)?;
    let k = usize::try_from(k).ok().filter(|k| *k >= 1 && *k <= u.len())?;
    Some((k, u[k - 1].clone()))
}

pub(super) fn pct_label(p: &Value) -> String {
    let unstable =
        if p.get("stable").and_then(Value::as_bool) == Some(false) { ", unstable" } else { "" };
    let worst = match p.get("corners").and_then(Value::as_u64) {
        Some(c) if c > 1 => format!(" (worst of {c})"),
        _ => String::new(),
    };
    format!("{} %{worst}{unstable}", num(field(p, "percent")))
}

/// Figures of one `step`/`lsim` job: one per channel when perturbations or a reference make
/// a single figure crowded, else one with every channel.
pub(super) fn time_figures(name: &str, kind: &str, r: &Value) -> Vec<(String, Plot)> {
    let t = nums_at(r, "t");
    let y = rows_at(r, "y");
    let channels: Vec<String> = list(r, "channels")
        .iter()
        .enumerate()
        .map(|(k, c)| c.as_str().map_or_else(|| format!("y{}", k + 1), str::to_owned))
        .collect();
    let perturbed: Vec<&Value> =
        list(r, "perturbations").iter().filter(|p| field(p, "percent") != 0.0).collect();
    let reference = reference(r);
    let amplitude = field(r, "amplitude");
    let what = match (kind, &reference) {
        ("step", _) => "step response",
        (_, Some(_)) => "tracking",
        _ => "time response",
    };
    let rms = nums_at(r, "error_rms");
    let per_channel = channels.len() > 1 && (!perturbed.is_empty() || reference.is_some());
    let groups: Vec<Vec<usize>> = if per_channel {
        (0..channels.len()).map(|k| vec![k]).collect()
    } else {
        vec![(0..channels.len()).collect()]
    };
    let mut out = Vec::new();
    for g in groups {
        let mut title = format!("{name} — {what}");
        if per_channel {
            title.push_str(&format!(" of {}", channels[g[0]]));
        }
        if g.len() == 1 && rms.get(g[0]).is_some_and(|e| e.is_finite()) {
            title.push_str(&format!(" (RMS error {})", num(rms[g[0]])));
        }
        let mut p = Plot::new(title, "time (s)", "output", Scale::Linear, Scale::Linear);
        if let Some((k, u)) = &reference {
            p.series.push(
                Series::new(format!("reference (u{k})"), t.clone(), u.clone())
                    .with_line(Line::Dotted)
                    .with_color(GREY),
            );
            // The other inputs that act (a load disturbance), drawn thin without setting the
            // range.
            for (i, ui) in rows_at(r, "u").into_iter().enumerate() {
                if i + 1 != *k && ui.len() == t.len() && ui.iter().any(|v| *v != 0.0) {
                    p.series.push(
                        Series::new(format!("input u{}", i + 1), t.clone(), ui)
                            .with_line(Line::Dotted)
                            .with_color(OLIVE)
                            .with_autoscale(false),
                    );
                }
            }
        } else if kind == "step" && amplitude.is_finite() {
            p.hlines.push(HLine { y: amplitude, label: format!("step height {}", num(amplitude)) });
        }
        let nominal = if perturbed.is_empty() { String::new() } else { " nominal".to_owned() };
        for (c, &k) in g.iter().enumerate() {
            let label = if g.len() == 1 && !nominal.is_empty() {
                "nominal".to_owned()
            } else {
                format!("{}{nominal}", channels[k])
            };
            let yk = y.get(k).cloned().unwrap_or_default();
            p.series.push(Series::new(label, t.clone(), yk).with_color(c));
        }
        for (m, pert) in perturbed.iter().enumerate() {
            let py = rows_at(pert, "y");
            let stable = pert.get("stable").and_then(Value::as_bool) != Some(false);
            for &k in &g {
                let label = if g.len() == 1 {
                    pct_label(pert)
                } else {
                    format!("{} at {}", channels[k], pct_label(pert))
                };
                let yk = py.get(k).cloned().unwrap_or_default();
                p.series.push(
                    Series::new(label, t.clone(), yk)
                        .with_line(Line::Dashed)
                        .with_color(g.len() + m)
                        .with_autoscale(stable),
                );
            }
        }
        let file = if per_channel {
            format!("{}_{}.svg", file_stem(name), file_stem(&channels[g[0]]))
        } else {
            format!("{}.svg", file_stem(name))
        };
        out.push((file, p));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn reference_is_the_named_input() {
        let mut r = json!({"t": [0, 1, 2], "y": [[0, 0.5, 0.9]], "u": [[0, 0.1, 0], [1, 1, 1]],
            "error_max": [1.0]});
        // Without `reference` there is no reference trace (nothing is guessed).
        assert_eq!(reference(&r), None);
        r["reference"] = json!(2);
        assert_eq!(reference(&r), Some((2, vec![1.0, 1.0, 1.0])));
        r["reference"] = json!(1);
        assert_eq!(reference(&r).map(|x| x.0), Some(1));
        r["reference"] = json!(3);
        assert_eq!(reference(&r), None);
        r["reference"] = json!(0);
        assert_eq!(reference(&r), None);
    }
}
