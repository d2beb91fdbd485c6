//! `report.md`: the report as human tables (norms, Riccati residuals, step metrics, γ, μ),
//! one section per job kind family, failures listed with their reason.

use std::fmt::Write as _;

use dsl::report::{JobResult, Report, Status};

/// Formats a number compactly (`—` for non-finite values).
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() {
            "—".into()
        } else if x > 0.0 {
            "∞".into()
        } else {
            "−∞".into()
        };
    }
    let a = x.abs();
    if a != 0.0 && !(1e-3..1e5).contains(&a) {
        format!("{x:.4e}")
    } else {
        format!("{x:.6}").trim_end_matches('0').trim_end_matches('.').to_owned()
    }
}

fn list(v: &[f64]) -> String {
    v.iter().map(|x| num(*x)).collect::<Vec<_>>().join(", ")
}

/// Renders the Markdown report; `plots` are the SVG file names written next to it.
pub fn render(report: &Report, plots: &[(String, String)]) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "# dkit report: `{}`\n", report.file);
    let ok = report.jobs.iter().filter(|j| j.status == Status::Ok).count();
    let _ = writeln!(o, "{ok} of {} jobs succeeded.\n", report.jobs.len());
    let _ = writeln!(o, "| job | kind | status | seconds |\n| --- | --- | --- | --- |");
    for j in &report.jobs {
        let st = if j.status == Status::Ok { "ok" } else { "error" };
        let _ = writeln!(o, "| `{}` | {} | {st} | {:.3} |", j.name, j.kind, j.seconds);
    }
    let section = |o: &mut String, title: &str, header: &str, rows: Vec<String>| {
        if !rows.is_empty() {
            let _ = writeln!(o, "\n## {title}\n\n{header}");
            for r in rows {
                let _ = writeln!(o, "{r}");
            }
        }
    };
    let mut norms = Vec::new();
    let mut riccati = Vec::new();
    let mut steps = Vec::new();
    let mut synth = Vec::new();
    let mut mu = Vec::new();
    let mut red = Vec::new();
    let mut robust = Vec::new();
    for j in &report.jobs {
        let Some(r) = &j.result else { continue };
        match r {
            JobResult::Hinf(h) => norms.push(format!(
                "| `{}` | H∞ | {} | {} |",
                j.name,
                num(h.norm),
                num(h.peak_frequency)
            )),
            JobResult::H2(h) => norms.push(format!("| `{}` | H2 | {} | |", j.name, num(h.norm))),
            JobResult::Riccati(x) => riccati.push(format!(
                "| `{}` | {} | {} | {} |",
                j.name,
                j.kind,
                num(x.residual),
                num(x.rcond)
            )),
            JobResult::Lyapunov(x) => riccati.push(format!(
                "| `{}` | {} | {} | sep {} |",
                j.name,
                j.kind,
                num(x.residual),
                num(x.sep)
            )),
            JobResult::Time(t) => {
                for (k, ch) in t.channels.iter().enumerate() {
                    let g = |v: &[f64]| v.get(k).map_or("—".to_owned(), |x| num(*x));
                    steps.push(format!(
                        "| `{}` | {ch} | {} | {} | {} | {} |",
                        j.name,
                        g(&t.rise_time),
                        g(&t.overshoot),
                        g(&t.settling_time),
                        g(&t.final_value)
                    ));
                }
                for p in t.perturbations.iter().flatten() {
                    for (k, ch) in t.channels.iter().enumerate() {
                        let g = |v: &[f64]| v.get(k).map_or("—".to_owned(), |x| num(*x));
                        steps.push(format!(
                            "| `{}` at {}% (worst of {}{}) | {ch} | {} | {} | {} | {} |",
                            j.name,
                            num(p.percent),
                            p.corners,
                            if p.stable { "" } else { ", unstable" },
                            g(&p.rise_time),
                            g(&p.overshoot),
                            g(&p.settling_time),
                            g(&p.final_value)
                        ));
                    }
                }
            }
            JobResult::RobStab(r) => robust.push(format!(
                "| `{}` | {} | {} | {} | {} |",
                j.name,
                num(r.margin_lower),
                num(r.margin_upper),
                num(r.critical_frequency),
                r.worst
                    .iter()
                    .map(|(n, v)| match v {
                        dsl::report::WorstData::Real(x) => format!("{n} = {}", num(*x)),
                        dsl::report::WorstData::Complex([re, im]) => {
                            format!("{n} = {} + {}j", num(*re), num(*im))
                        }
                        dsl::report::WorstData::Dynamics(_) => format!("{n}: dynamics"),
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
            JobResult::Synthesis(s) => synth.push(format!(
                "| `{}` | {} | {} | {} | {} |",
                j.name,
                j.kind,
                num(s.gamma),
                num(s.closed_loop_norm),
                s.controller.a.len()
            )),
            JobResult::Musyn(s) => synth.push(format!(
                "| `{}` | {} (μ peak, {} iterations) | {} | {} | {} |",
                j.name,
                j.kind,
                s.history.len(),
                num(s.mu_peak),
                num(s.closed_loop_norm),
                s.controller.a.len()
            )),
            JobResult::Mu(m) => mu.push(format!(
                "| `{}` | {} | {} | {} |",
                j.name,
                num(m.lower),
                num(m.upper),
                m.peak_frequency.map_or("—".into(), num)
            )),
            JobResult::Hsv(h) => {
                red.push(format!("| `{}` | hsvd | {} | | |", j.name, list(&h.hsv)))
            }
            JobResult::Reduction(r) => red.push(format!(
                "| `{}` | {} | {} | {} | {} |",
                j.name,
                j.kind,
                list(&r.hsv),
                r.order,
                num(r.error_bound)
            )),
        }
    }
    section(
        &mut o,
        "Norms",
        "| job | norm | value | peak frequency (rad/s) |\n| --- | --- | --- | --- |",
        norms,
    );
    section(
        &mut o,
        "Matrix equations",
        "| job | kind | relative residual | rcond |\n| --- | --- | --- | --- |",
        riccati,
    );
    section(
        &mut o,
        "Time responses",
        "| job | channel | rise time (s) | overshoot (%) | settling time (s) | final value |\n| --- | --- | --- | --- | --- | --- |",
        steps,
    );
    section(
        &mut o,
        "Synthesis",
        "| job | kind | γ or μ peak | closed-loop ‖·‖∞ | controller states |\n| --- | --- | --- | --- | --- |",
        synth,
    );
    section(
        &mut o,
        "Structured singular value",
        "| job | μ lower | μ upper | peak frequency (rad/s) |\n| --- | --- | --- | --- |",
        mu,
    );
    section(
        &mut o,
        "Robust stability",
        "| job | margin lower | margin upper | critical frequency (rad/s) | destabilising values |\n| --- | --- | --- | --- | --- |",
        robust,
    );
    section(
        &mut o,
        "Model reduction",
        "| job | kind | Hankel singular values | order | error bound |\n| --- | --- | --- | --- | --- |",
        red,
    );
    let failed: Vec<String> = report
        .jobs
        .iter()
        .filter(|j| j.status == Status::Error)
        .map(|j| format!("- `{}` ({}): {}", j.name, j.kind, j.error.as_deref().unwrap_or("failed")))
        .collect();
    if !failed.is_empty() {
        let _ = writeln!(o, "\n## Failures\n");
        for f in failed {
            let _ = writeln!(o, "{f}");
        }
    }
    if !plots.is_empty() {
        let _ = writeln!(o, "\n## Plots\n");
        for (title, file) in plots {
            let _ = writeln!(o, "![{title}]({file})\n");
        }
    }
    o
}
