//! The combined "Time responses" tables of `report.md`: every `step` and `lsim` job of the file,
//! one row per controller (= job name), perturbation and channel, sorted by controller then
//! perturbation so that several designs read side by side; then pivot tables with one column
//! per perturbation (the layout of a paper's comparison table: rise time, overshoot and
//! settling time per controller and perturbation; tracking-error RMS and maximum).

use std::cmp::Ordering;
use std::fmt::Write as _;

use serde_json::Value;

use super::data::{field, list, nums_at};
use super::md::num;

/// One response of one channel.
#[derive(Clone, Debug)]
pub struct TimeRow {
    /// The job name (the controller, in a comparison).
    pub controller: String,
    /// `step` or `lsim`.
    pub kind: String,
    /// Step height (NaN when not reported).
    pub amplitude: f64,
    /// `None` for the nominal response, else the perturbation in percent.
    pub percent: Option<f64>,
    /// Corners simulated for the worst case (perturbed rows).
    pub corners: Option<u64>,
    /// Whether the (worst-case) loop is stable.
    pub stable: bool,
    /// Channel name and its position in the job.
    pub channel: (usize, String),
    /// 10–90 % rise time (s).
    pub rise: f64,
    /// Overshoot (%).
    pub overshoot: f64,
    /// 2 % settling time (s).
    pub settling: f64,
    /// Final value.
    pub final_value: f64,
    /// RMS tracking error (NaN without a reference).
    pub error_rms: f64,
    /// Maximum absolute tracking error.
    pub error_max: f64,
}

impl TimeRow {
    fn perturbation(&self) -> String {
        match self.percent {
            None => "nominal".into(),
            Some(p) => {
                let corners = match self.corners {
                    Some(c) if c > 1 => format!(" (worst of {c})"),
                    _ => String::new(),
                };
                format!("{} %{corners}", num(p))
            }
        }
    }
}

fn at(v: &[f64], k: usize) -> f64 {
    v.get(k).copied().unwrap_or(f64::NAN)
}

/// The rows of one `step`/`lsim` result `r` of job `name`.
pub fn rows(name: &str, kind: &str, r: &Value) -> Vec<TimeRow> {
    let channels: Vec<String> = list(r, "channels")
        .iter()
        .enumerate()
        .map(|(k, c)| c.as_str().map_or_else(|| format!("y{}", k + 1), str::to_owned))
        .collect();
    let amplitude = field(r, "amplitude");
    let perturbations = list(r, "perturbations");
    let has_zero = perturbations.iter().any(|p| field(p, "percent") == 0.0);
    let mut out = Vec::new();
    let mut push = |resp: &Value, percent: Option<f64>| {
        let (rise, os, settle, fin, rms, max) = (
            nums_at(resp, "rise_time"),
            nums_at(resp, "overshoot"),
            nums_at(resp, "settling_time"),
            nums_at(resp, "final_value"),
            nums_at(resp, "error_rms"),
            nums_at(resp, "error_max"),
        );
        for (k, ch) in channels.iter().enumerate() {
            out.push(TimeRow {
                controller: name.to_owned(),
                kind: kind.to_owned(),
                amplitude,
                percent,
                corners: resp.get("corners").and_then(Value::as_u64),
                stable: resp.get("stable").and_then(Value::as_bool).unwrap_or(true),
                channel: (k, ch.clone()),
                rise: at(&rise, k),
                overshoot: at(&os, k),
                settling: at(&settle, k),
                final_value: at(&fin, k),
                error_rms: at(&rms, k),
                error_max: at(&max, k),
            });
        }
    };
    // The 0 % entry is the nominal plant realised through the uncertainty model: the nominal
    // row would repeat it.
    if !has_zero {
        push(r, None);
    }
    for p in perturbations {
        push(p, Some(field(p, "percent")));
    }
    out
}

/// Sort order: controller, then nominal before perturbations in increasing size, then
/// channel.
pub fn sort(rows: &mut [TimeRow]) {
    rows.sort_by(|a, b| {
        a.controller
            .cmp(&b.controller)
            .then_with(|| {
                let p = |r: &TimeRow| r.percent.unwrap_or(f64::NEG_INFINITY);
                p(a).partial_cmp(&p(b)).unwrap_or(Ordering::Equal)
            })
            .then_with(|| a.channel.0.cmp(&b.channel.0))
    });
}

/// Every time-response row of a serialized report, sorted.
pub fn collect(report: &Value) -> Vec<TimeRow> {
    let mut all: Vec<TimeRow> = super::data::ok_jobs(report)
        .into_iter()
        .filter(|(_, k, _)| matches!(*k, "step" | "lsim"))
        .flat_map(|(n, k, r)| rows(n, k, r))
        .collect();
    sort(&mut all);
    all
}

/// Renders the combined table and the pivots (empty when there are no rows).
pub fn render(rows: &[TimeRow]) -> String {
    let mut o = String::new();
    if rows.is_empty() {
        return o;
    }
    let has_step = rows.iter().any(|r| r.kind == "step" || r.rise.is_finite());
    let has_err = rows.iter().any(|r| r.error_rms.is_finite() || r.error_max.is_finite());
    let mut head = vec!["controller", "kind", "perturbation", "channel"];
    if has_step {
        head.extend(["rise time (s)", "overshoot (%)", "settling time (s)"]);
    }
    head.push("final value");
    if has_err {
        head.extend(["error RMS", "error max"]);
    }
    let _ = writeln!(o, "\n## Time responses\n");
    let _ = writeln!(
        o,
        "Sorted by controller (the job name), then perturbation (worst case over the uncertain parameters' corners at that fraction of their range).\n"
    );
    let _ = writeln!(o, "| {} |", head.join(" | "));
    let _ = writeln!(o, "|{}", " --- |".repeat(head.len()));
    for r in rows {
        let kind = if r.amplitude.is_finite() {
            format!("{} {}", r.kind, num(r.amplitude))
        } else {
            r.kind.clone()
        };
        let unstable = if r.stable { "" } else { ", unstable" };
        let mut cells =
            vec![format!("`{}`", r.controller), kind, format!("{}{unstable}", r.perturbation())];
        cells.push(r.channel.1.clone());
        if has_step {
            cells.extend([num(r.rise), num(r.overshoot), num(r.settling)]);
        }
        cells.push(num(r.final_value));
        if has_err {
            cells.extend([num(r.error_rms), num(r.error_max)]);
        }
        let _ = writeln!(o, "| {} |", cells.join(" | "));
    }
    pivot(
        &mut o,
        rows,
        "Step metrics by perturbation",
        "rise time (s) / overshoot (%) / settling time (s)",
        |r| r.kind == "step",
        |r| format!("{} / {} / {}", num(r.rise), num(r.overshoot), num(r.settling)),
    );
    pivot(
        &mut o,
        rows,
        "Tracking error by perturbation",
        "RMS / max of y − reference",
        |r| r.error_rms.is_finite() || r.error_max.is_finite(),
        |r| format!("{} / {}", num(r.error_rms), num(r.error_max)),
    );
    o
}

/// A table with one row per (controller, channel) and one column per perturbation, for the
/// rows selected by `keep`; written only when some selected row is perturbed.
fn pivot(
    o: &mut String,
    rows: &[TimeRow],
    title: &str,
    cell_doc: &str,
    keep: impl Fn(&TimeRow) -> bool,
    cell: impl Fn(&TimeRow) -> String,
) {
    let sel: Vec<&TimeRow> = rows.iter().filter(|r| keep(r)).collect();
    if !sel.iter().any(|r| r.percent.is_some_and(|p| p != 0.0)) {
        return;
    }
    let mut cols: Vec<Option<f64>> = Vec::new();
    for r in &sel {
        if !cols.contains(&r.percent) {
            cols.push(r.percent);
        }
    }
    cols.sort_by(|a, b| {
        a.unwrap_or(f64::NEG_INFINITY)
            .partial_cmp(&b.unwrap_or(f64::NEG_INFINITY))
            .unwrap_or(Ordering::Equal)
    });
    let col_name = |p: &Option<f64>| p.map_or("nominal".to_owned(), |p| format!("{} %", num(p)));
    let _ = writeln!(o, "\n### {title}\n\nEach cell: {cell_doc}.\n");
    let names: Vec<String> = cols.iter().map(col_name).collect();
    let _ = writeln!(o, "| controller | channel | {} |", names.join(" | "));
    let _ = writeln!(o, "|{}", " --- |".repeat(cols.len() + 2));
    let mut keys: Vec<(&str, usize, &str)> = Vec::new();
    for r in &sel {
        let k = (r.controller.as_str(), r.channel.0, r.channel.1.as_str());
        if !keys.contains(&k) {
            keys.push(k);
        }
    }
    for (ctrl, ch, ch_name) in keys {
        let cells: Vec<String> = cols
            .iter()
            .map(|p| {
                sel.iter()
                    .find(|r| r.controller == ctrl && r.channel.0 == ch && r.percent == *p)
                    .map_or("".to_owned(), |r| {
                        let c = cell(r);
                        if r.stable { c } else { format!("{c} (unstable)") }
                    })
            })
            .collect();
        let _ = writeln!(o, "| `{ctrl}` | {ch_name} | {} |", cells.join(" | "));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn step_job(name: &str, os: [f64; 3]) -> Value {
        json!({"name": name, "kind": "step", "status": "ok", "error": null, "seconds": 0.1,
        "result": {"t": [0, 1], "y": [[0, 1]], "channels": ["y1<-u1"], "rise_time": [1.0],
            "overshoot": [os[0]], "settling_time": [2.0], "final_value": [1.0], "amplitude": 0.8,
            "perturbations": [
                {"percent": 0, "values": {}, "corners": 1, "stable": true, "y": [[0, 1]],
                 "rise_time": [1.0], "overshoot": [os[0]], "settling_time": [2.0], "final_value": [1.0]},
                {"percent": 15, "values": {"a": 1}, "corners": 4, "stable": os[2] < 100.0, "y": [[0, 1]],
                 "rise_time": [1.1], "overshoot": [os[2]], "settling_time": [null], "final_value": [1.0]},
                {"percent": 5, "values": {"a": 1}, "corners": 4, "stable": true, "y": [[0, 1]],
                 "rise_time": [1.05], "overshoot": [os[1]], "settling_time": [2.1], "final_value": [1.0]}
            ]}})
    }

    #[test]
    fn rows_sorted_by_controller_then_perturbation() {
        let report = json!({"file": "x.mu", "jobs": [
            step_job("st_pid", [10.0, 12.0, 150.0]),
            step_job("st_mu", [1.0, 2.0, 3.0]),
            {"name": "tr", "kind": "lsim", "status": "ok", "error": null, "seconds": 0.1,
             "result": {"t": [0, 1], "y": [[0, 1]], "u": [[1, 1]], "channels": ["y1"],
                "rise_time": [], "overshoot": [], "settling_time": [], "final_value": [1.0],
                "error_rms": [0.25], "error_max": [1.0]}}
        ]});
        let rows = collect(&report);
        let order: Vec<(String, Option<f64>)> =
            rows.iter().map(|r| (r.controller.clone(), r.percent)).collect();
        assert_eq!(
            order,
            [
                ("st_mu".to_owned(), Some(0.0)),
                ("st_mu".to_owned(), Some(5.0)),
                ("st_mu".to_owned(), Some(15.0)),
                ("st_pid".to_owned(), Some(0.0)),
                ("st_pid".to_owned(), Some(5.0)),
                ("st_pid".to_owned(), Some(15.0)),
                ("tr".to_owned(), None),
            ]
        );
        let md = render(&rows);
        assert!(
            md.contains("| controller | kind | perturbation | channel | rise time (s) |"),
            "{md}"
        );
        assert!(
            md.contains(
                "| `st_mu` | step 0.8 | 15 % (worst of 4) | y1<-u1 | 1.1 | 3 | — | 1 | — | — |"
            ),
            "{md}"
        );
        assert!(md.contains("| `st_pid` | step 0.8 | 15 % (worst of 4), unstable |"), "{md}");
        assert!(md.contains("| `tr` | lsim | nominal | y1 | — | — | — | 1 | 0.25 | 1 |"), "{md}");
        // Pivot: one column per perturbation, one row per controller.
        assert!(md.contains("| controller | channel | 0 % | 5 % | 15 % |"), "{md}");
        assert!(
            md.contains("| `st_mu` | y1<-u1 | 1 / 1 / 2 | 1.05 / 2 / 2.1 | 1.1 / 3 / — |"),
            "{md}"
        );
        assert!(md.contains("1.1 / 150 / — (unstable)"), "{md}");
        // No perturbed lsim: no tracking pivot.
        assert!(!md.contains("Tracking error by perturbation"), "{md}");
    }

    #[test]
    fn nominal_row_kept_without_zero_percent_and_empty_without_rows() {
        let r = json!({"t": [0], "y": [[0], [1]], "channels": ["a", "b"], "rise_time": [1, 2],
            "overshoot": [0, 0], "settling_time": [1, 1], "final_value": [1, 1]});
        let rows = rows("s", "step", &r);
        assert_eq!(rows.len(), 2);
        assert!(rows.iter().all(|r| r.percent.is_none()));
        assert_eq!(rows[1].channel, (1, "b".to_owned()));
        assert_eq!(rows[1].rise, 2.0);
        assert_eq!(render(&[]), "");
    }
}
