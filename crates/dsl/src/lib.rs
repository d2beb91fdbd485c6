//! The `.mu` design language front end.
//!
//! Pipeline, one module per stage with typed hand-offs:
//!
//! 1. [`syntax`]: [`parse`] turns source text into a [`Parse`] — an [`ast::File`] with a
//!    [`Span`] on every node, plus every syntax error found (the parser recovers at line
//!    boundaries instead of stopping at the first error).
//! 2. [`mod@check`]: [`check()`] resolves names, checks binding kinds, call signatures, matrix
//!    literal shapes, interconnect signals and simple static types, and lowers the file to a
//!    [`check::Program`] (bindings with kinds, types and spans).
//!
//! 3. [`eval`]: values (matrices, transfer functions, state-space models, block structures,
//!    uncertain atoms) and expression evaluation with spans; `load()` of CSV and MATLAB v5
//!    files through a [`eval::Loader`]; `interconnect` blocks built with `connect`.
//! 4. [`jobs`]: the job graph (a DAG over the bindings, levels run in parallel with rayon) and
//!    one function per job kind calling the solver crates.
//! 5. [`report`]: the [`report::Report`] data (serde `Serialize`, schema in
//!    `docs/report-schema.md`).
//!
//! Diagnostics and reports are data; nothing here prints or writes files (only `load()`
//! reads them). The `cli` crate renders diagnostics and writes the report.
//!
//! ```
//! let src = "let A = [0 1; -2 -3]\nlet G = ss(A, [0; 1], [1 0], 0)\nlet n = hinfnorm(G)\n";
//! let analysis = dsl::analyze(src);
//! assert!(analysis.diagnostics.is_empty());
//! assert_eq!(analysis.program.bindings.len(), 3);
//! ```

pub mod check;
pub mod diagnostic;
pub mod eval;
pub mod jobs;
pub mod report;
pub mod syntax;
pub mod tol;

pub use check::{Program, check};
pub use diagnostic::{Diagnostic, Severity, has_errors};
pub use jobs::{RunOutput, run_program};
pub use syntax::ast;
pub use syntax::lines::{LineCol, LineIndex};
pub use syntax::parser::{Parse, parse};
pub use syntax::span::{Span, Spanned};

/// Parse and check results of one source.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The syntax tree.
    pub file: ast::File,
    /// The checked program (bindings that resolved, with their types).
    pub program: Program,
    /// Syntax and semantic diagnostics, sorted by position.
    pub diagnostics: Vec<Diagnostic>,
}

/// Parses and checks `src`: the entry point of `dkit check`.
pub fn analyze(src: &str) -> Analysis {
    let Parse { file, mut errors } = parse(src);
    let checked = check(&file);
    errors.extend(checked.diagnostics);
    errors.sort_by_key(|d| (d.span.start, d.span.end));
    Analysis { file, program: checked.program, diagnostics: errors }
}
