//! Renders `dsl` diagnostics as text: `file:line:col: severity: message`, then the source
//! lines with `^` under the primary span and `-` under labelled spans, then hints.
//!
//! A small hand renderer (rather than ariadne/miette) keeps the output plain, stable for the
//! golden files in `tests/bad-input/`, and free of box-drawing characters. Colour is ANSI and
//! optional.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use dsl::{Diagnostic, LineIndex, Severity, Span};

/// ANSI styles, empty when colour is off.
struct Style {
    error: &'static str,
    warning: &'static str,
    gutter: &'static str,
    hint: &'static str,
    bold: &'static str,
    reset: &'static str,
}

impl Style {
    fn new(color: bool) -> Self {
        if color {
            Style {
                error: "\x1b[1;31m",
                warning: "\x1b[1;33m",
                gutter: "\x1b[1;34m",
                hint: "\x1b[1;36m",
                bold: "\x1b[1m",
                reset: "\x1b[0m",
            }
        } else {
            Style { error: "", warning: "", gutter: "", hint: "", bold: "", reset: "" }
        }
    }
}

/// One underline to draw.
struct Mark<'a> {
    span: Span,
    primary: bool,
    text: &'a str,
}

/// Renders one diagnostic of source `src` (named `file`) into a string ending in `\n`.
pub fn render(file: &str, src: &str, lines: &LineIndex, d: &Diagnostic, color: bool) -> String {
    let st = Style::new(color);
    let mut out = String::new();
    let pos = lines.line_col(src, d.span.start);
    let (sev, sev_style) = match d.severity {
        Severity::Error => ("error", st.error),
        Severity::Warning => ("warning", st.warning),
    };
    let _ = writeln!(
        out,
        "{}{file}:{}:{}{}: {sev_style}{sev}{}: {}{}{}",
        st.bold, pos.line, pos.col, st.reset, st.reset, st.bold, d.message, st.reset
    );
    let mut by_line: BTreeMap<usize, Vec<Mark<'_>>> = BTreeMap::new();
    by_line.entry(lines.line_of(d.span.start)).or_default().push(Mark {
        span: d.span,
        primary: true,
        text: "",
    });
    for (span, text) in &d.labels {
        by_line.entry(lines.line_of(span.start)).or_default().push(Mark {
            span: *span,
            primary: false,
            text,
        });
    }
    let width = by_line.keys().last().map_or(1, |l| (l + 1).to_string().len());
    let pad = " ".repeat(width);
    let _ = writeln!(out, "{pad} {}|{}", st.gutter, st.reset);
    let mut prev: Option<usize> = None;
    for (line, marks) in &mut by_line {
        if prev.is_some_and(|p| *line > p + 1) {
            let _ = writeln!(out, "{pad} {}:{}", st.gutter, st.reset);
        }
        prev = Some(*line);
        let text = lines.line_text(src, *line);
        let shown: String = text.chars().map(|c| if c == '\t' { ' ' } else { c }).collect();
        let _ =
            writeln!(out, "{}{:>width$} |{} {}", st.gutter, line + 1, st.reset, shown.trim_end());
        marks.sort_by_key(|m| (m.span.start, !m.primary));
        let line_span = lines.line_span(src, *line);
        let line_chars = text.chars().count();
        for m in marks.iter() {
            let start = lines.line_col(src, m.span.start).col as usize - 1;
            let end_off = m.span.end.min(line_span.end).max(m.span.start);
            let end = lines.line_col(src, end_off).col as usize - 1;
            let len = end.saturating_sub(start).max(1);
            let len = if start >= line_chars { 1 } else { len.min(line_chars - start).max(1) };
            let (ch, style) = if m.primary { ('^', sev_style) } else { ('-', st.gutter) };
            let under: String = std::iter::repeat_n(ch, len).collect();
            let label = if m.text.is_empty() { String::new() } else { format!(" {}", m.text) };
            let _ = writeln!(
                out,
                "{pad} {}|{} {}{style}{under}{label}{}",
                st.gutter,
                st.reset,
                " ".repeat(start),
                st.reset
            );
        }
    }
    for h in &d.hints {
        let _ = writeln!(out, "{pad} {}= hint:{} {h}", st.hint, st.reset);
    }
    out
}

/// Renders every diagnostic, a blank line between them, then a summary line when there are
/// any ("2 errors, 1 warning").
pub fn render_all(file: &str, src: &str, diags: &[Diagnostic], color: bool) -> String {
    let lines = LineIndex::new(src);
    let mut out = String::new();
    for d in diags {
        out.push_str(&render(file, src, &lines, d, color));
        out.push('\n');
    }
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let warnings = diags.len() - errors;
    if !diags.is_empty() {
        let plural = |n: usize, w: &str| format!("{n} {w}{}", if n == 1 { "" } else { "s" });
        let _ =
            writeln!(out, "{file}: {}, {}", plural(errors, "error"), plural(warnings, "warning"));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn caret_under_span_with_label_and_hint() {
        let src = "let G = 1\nlet G = 2\n";
        let a = dsl::analyze(src);
        let text = render_all("t.mu", src, &a.diagnostics, false);
        let expected = "\
t.mu:2:5: error: `G` defined twice
  |
1 | let G = 1
  |     - first defined here
2 | let G = 2
  |     ^
  = hint: rename one of the two bindings

t.mu: 1 error, 0 warnings
";
        assert_eq!(text, expected);
    }

    #[test]
    fn empty_span_at_end_of_line_gets_one_caret() {
        let src = "let x = (1";
        let a = dsl::analyze(src);
        let text = render_all("t.mu", src, &a.diagnostics, false);
        assert!(text.starts_with("t.mu:1:11: error: unclosed `(`"), "{text}");
        assert!(
            text.contains("1 | let x = (1\n  |         - opened here\n  |           ^\n"),
            "{text}"
        );
    }

    #[test]
    fn color_only_when_asked() {
        let src = "let x = y";
        let a = dsl::analyze(src);
        assert!(!render_all("t.mu", src, &a.diagnostics, false).contains('\x1b'));
        assert!(render_all("t.mu", src, &a.diagnostics, true).contains('\x1b'));
    }
}
