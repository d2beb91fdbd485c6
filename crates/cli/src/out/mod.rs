//! Report outputs: `report.json` ([`json`]), `report.md` ([`md`], [`timetable`]), SVG plots
//! ([`figures`] drawn by [`svg`]) and the files of `codegen` jobs ([`exports`]). This is the
//! only place that writes files.
//!
//! Markdown and SVG are rendered from the serialized report ([`data`]): the JSON schema of
//! `docs/report-schema.md` is their only input, so what the report says and what the tables
//! and plots show cannot drift apart.

pub mod data;
pub mod exports;
pub mod figures;
pub mod md;
pub mod svg;
pub mod timetable;

use std::path::{Path, PathBuf};

use dsl::report::Report;
use serde_json::Value;

/// The report as pretty-printed JSON (the schema of `docs/report-schema.md`).
pub fn json(report: &Report) -> String {
    // Serializing plain data (strings, numbers, vectors) cannot fail.
    let mut s =
        serde_json::to_string_pretty(report).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    s.push('\n');
    s
}

/// The report as a JSON value (what [`md`] and [`figures`] read).
pub fn value(report: &Report) -> Value {
    serde_json::to_value(report).unwrap_or(Value::Null)
}

/// The plots of a report: `(file name, title, SVG text)`.
pub fn plots(report: &Report) -> Vec<(String, String, String)> {
    figures::figures(&value(report))
        .into_iter()
        .map(|f| {
            let svg = svg::render(&f.plot);
            (f.file, f.plot.title, svg)
        })
        .collect()
}

/// What [`write_all`] wrote.
#[derive(Clone, Debug, Default)]
pub struct Written {
    /// `report.json`, `report.md` and the plots.
    pub report: Vec<PathBuf>,
    /// The files of `codegen` jobs.
    pub exports: Vec<exports::ExportFile>,
}

/// Writes `report.json`, `report.md`, the plots and the generated code of `codegen` jobs
/// into `dir` (created if needed).
///
/// # Errors
/// The first I/O error, with the path in the message; an exported file name that is not a
/// plain file name or collides with a report file or another export (checked before
/// anything is written).
pub fn write_all(dir: &Path, report: &Report) -> Result<Written, String> {
    let plots = plots(report);
    let files = exports::collect(report);
    let mut reserved = vec!["report.json".to_owned(), "report.md".to_owned()];
    reserved.extend(plots.iter().map(|(f, _, _)| f.clone()));
    exports::check_all(&files, &reserved)?;
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create `{}`: {e}", dir.display()))?;
    let mut written = Vec::new();
    let mut write = |name: &str, text: &str| -> Result<(), String> {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(|e| format!("cannot write `{}`: {e}", p.display()))?;
        written.push(p);
        Ok(())
    };
    write("report.json", &json(report))?;
    let links: Vec<(String, String)> =
        plots.iter().map(|(f, t, _)| (t.clone(), f.clone())).collect();
    write("report.md", &md::render(&value(report), &links))?;
    for (f, _, s) in &plots {
        write(f, s)?;
    }
    exports::write(dir, &files, &reserved)?;
    Ok(Written { report: written, exports: files })
}
