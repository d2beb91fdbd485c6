//! Report outputs: `report.json` ([`json`]), `report.md` ([`md`]) and SVG plots ([`svg`]).
//! This is the only place that writes files.

pub mod md;
pub mod svg;

use std::path::{Path, PathBuf};

use dsl::report::{JobResult, Report, SigmaCurve};
use svg::{Plot, Scale, Series};

/// The report as pretty-printed JSON (the schema of `docs/report-schema.md`).
pub fn json(report: &Report) -> String {
    // Serializing plain data (strings, numbers, vectors) cannot fail.
    let mut s =
        serde_json::to_string_pretty(report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

fn sigma_plot(title: String, c: &SigmaCurve) -> Option<Plot> {
    let n = c.values.first().map_or(0, Vec::len);
    if c.omega.is_empty() || n == 0 {
        return None;
    }
    let series = (0..n)
        .map(|i| Series {
            label: format!("σ{}", i + 1),
            x: c.omega.clone(),
            y: c.values.iter().map(|v| v.get(i).copied().unwrap_or(f64::NAN)).collect(),
            dashed: false,
        })
        .collect();
    Some(Plot {
        title,
        x_label: "frequency (rad/s)".into(),
        y_label: "singular value".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    })
}

/// The plots of a report: `(file name, title, SVG text)`.
pub fn plots(report: &Report) -> Vec<(String, String, String)> {
    let mut out = Vec::new();
    for j in &report.jobs {
        let Some(r) = &j.result else { continue };
        let plot = match r {
            JobResult::Time(t) => Some(Plot {
                title: format!("{} — {} response", j.name, j.kind),
                x_label: "time (s)".into(),
                y_label: "output".into(),
                x_scale: Scale::Linear,
                y_scale: Scale::Linear,
                series: t
                    .channels
                    .iter()
                    .zip(&t.y)
                    .map(|(c, y)| Series {
                        label: c.clone(),
                        x: t.t.clone(),
                        y: y.clone(),
                        dashed: false,
                    })
                    .chain(t.perturbations.iter().flatten().filter(|p| p.percent != 0.0).flat_map(
                        |p| {
                            t.channels.iter().zip(&p.y).map(move |(c, y)| Series {
                                label: format!("{c} at {}%", md::num(p.percent)),
                                x: t.t.clone(),
                                y: y.clone(),
                                dashed: true,
                            })
                        },
                    ))
                    .collect(),
            }),
            JobResult::RobStab(r) => Some(Plot {
                title: format!("{} — μ bounds (margin ≥ {})", j.name, md::num(r.margin_lower)),
                x_label: "frequency (rad/s)".into(),
                y_label: "μ".into(),
                x_scale: Scale::Log,
                y_scale: Scale::Linear,
                series: vec![
                    Series {
                        label: "upper".into(),
                        x: r.omega.clone(),
                        y: r.upper_curve.clone(),
                        dashed: false,
                    },
                    Series {
                        label: "lower".into(),
                        x: r.omega.clone(),
                        y: r.lower_curve.clone(),
                        dashed: true,
                    },
                ],
            }),
            JobResult::Hinf(h) => sigma_plot(
                format!("{} — singular values (‖G‖∞ = {})", j.name, md::num(h.norm)),
                &h.sigma,
            ),
            JobResult::Synthesis(s) => sigma_plot(
                format!("{} — closed-loop singular values (γ = {})", j.name, md::num(s.gamma)),
                &s.sigma,
            ),
            JobResult::Mu(m) => match (&m.omega, &m.upper_curve, &m.lower_curve) {
                (Some(w), Some(u), Some(l)) => Some(Plot {
                    title: format!("{} — μ bounds", j.name),
                    x_label: "frequency (rad/s)".into(),
                    y_label: "μ".into(),
                    x_scale: Scale::Log,
                    y_scale: Scale::Linear,
                    series: vec![
                        Series { label: "upper".into(), x: w.clone(), y: u.clone(), dashed: false },
                        Series { label: "lower".into(), x: w.clone(), y: l.clone(), dashed: true },
                    ],
                }),
                _ => None,
            },
            _ => None,
        };
        if let Some(p) = plot {
            let file: String = j
                .name
                .chars()
                .map(|c| if c.is_alphanumeric() || c == '_' { c } else { '_' })
                .collect();
            out.push((format!("{file}.svg"), p.title.clone(), svg::render(&p)));
        }
    }
    out
}

/// Writes `report.json`, `report.md` and the plots into `dir` (created if needed); returns the
/// paths written.
///
/// # Errors
/// The first I/O error, with the path in the message.
pub fn write_all(dir: &Path, report: &Report) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut write = |name: &str, text: &str| -> Result<(), String> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| format!("cannot write `{}`: {e}", p.display()))?;
        written.push(p);
        Ok(())
    };
    write("report.json", &json(report))?;
    let plots = plots(report);
    let links: Vec<(String, String)> =
        plots.iter().map(|(f, t, _)| (t.clone(), f.clone())).collect();
    write("report.md", &md::render(report, &links))?;
    for (f, _, s) in &plots {
        write(f, s)?;
    }
    Ok(written)
}
