//! Diagnostics as data (typst's `SourceDiagnostic` shape).
//!
//! The parser and checker never print: they return [`Diagnostic`] values that carry a primary
//! [`Span`], secondary labelled spans ("first defined here") and hints ("did you mean `G`?").
//! Rendering to `file:line:col` with a caret under the span happens in the `cli` crate.

use crate::syntax::span::Span;

/// How serious a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// The file is invalid; `dkit check` exits with status 1.
    Error,
    /// Suspicious but valid; reported, exit status unaffected.
    Warning,
}

/// One problem found in a `.mu` source.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The primary location (underlined with `^` when rendered).
    pub span: Span,
    /// What is wrong, one line, no trailing period.
    pub message: String,
    /// Secondary locations with a short note each (underlined with `-` when rendered).
    pub labels: Vec<(Span, String)>,
    /// Suggestions on how to fix it ("did you mean `G`?").
    pub hints: Vec<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Self {
            severity: Severity::Error,
            span,
            message: message.into(),
            labels: Vec::new(),
            hints: Vec::new(),
        }
    }

    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Self { severity: Severity::Warning, ..Self::error(span, message) }
    }

    /// Adds a secondary labelled span.
    #[must_use]
    pub fn with_label(mut self, span: Span, note: impl Into<String>) -> Self {
        self.labels.push((span, note.into()));
        self
    }

    /// Adds a hint.
    #[must_use]
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hints.push(hint.into());
        self
    }

    /// `true` for [`Severity::Error`].
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// `true` when any diagnostic in `diags` is an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}
