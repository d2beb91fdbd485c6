//! From parsed arguments to an outcome: read the file, analyse it, run its jobs, render
//! diagnostics and progress on stderr, print or write the report.

use std::io::{self, IsTerminal, Write};
use std::path::Path;

use crate::args::{Args, ColorChoice, Command};
use crate::render::render_all;
use dsl::report::Status;

/// How a command ended; `main` maps it to the exit status.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Everything succeeded (exit 0).
    Success,
    /// The file has errors, or jobs could not run (exit 1).
    Failure,
    /// Bad usage: the file could not be read (exit 2; clap reports argument errors itself).
    Usage,
}

/// Result of checking one source: rendered diagnostics and whether it has errors.
#[derive(Clone, Debug)]
pub struct CheckReport {
    /// Rendered diagnostics and summary (empty when the file is clean).
    pub text: String,
    /// `true` when any diagnostic is an error.
    pub failed: bool,
    /// The analysis, for callers that go on (e.g. `run`).
    pub analysis: dsl::Analysis,
}

/// Parses and checks `src` (named `name` in messages). No I/O.
pub fn check_source(name: &str, src: &str, color: bool) -> CheckReport {
    let analysis = dsl::analyze(src);
    let text = render_all(name, src, &analysis.diagnostics, color);
    CheckReport { text, failed: dsl::has_errors(&analysis.diagnostics), analysis }
}

fn use_color(choice: ColorChoice) -> bool {
    match choice {
        ColorChoice::Always => true,
        ColorChoice::Never => false,
        ColorChoice::Auto => io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
    }
}

/// Writes to stderr, ignoring failures (a closed stderr is not our error).
fn eprint(text: &str) {
    let _ = io::stderr().lock().write_all(text.as_bytes());
}

/// Writes to stdout, ignoring failures (a broken pipe, as in `| head`, counts as success).
fn print(text: &str) {
    let _ = io::stdout().lock().write_all(text.as_bytes());
}

fn read(path: &Path) -> Result<String, Outcome> {
    std::fs::read_to_string(path).map_err(|e| {
        eprint(&format!("error: cannot read `{}`: {e}\n", path.display()));
        Outcome::Usage
    })
}

/// Executes the command.
pub fn execute(args: &Args) -> Outcome {
    let color = use_color(args.color);
    match &args.command {
        Command::Check { file } => {
            let src = match read(file) {
                Ok(s) => s,
                Err(o) => return o,
            };
            let name = file.display().to_string();
            let report = check_source(&name, &src, color);
            eprint(&report.text);
            if report.failed {
                return Outcome::Failure;
            }
            let p = &report.analysis.program;
            print(&format!(
                "{name}: ok ({} bindings, {} jobs)\n",
                p.bindings.len(),
                p.jobs().count()
            ));
            Outcome::Success
        }
        Command::Run { file, out, json, quiet } => {
            let src = match read(file) {
                Ok(s) => s,
                Err(o) => return o,
            };
            let name = file.display().to_string();
            let opts = RunFlags { out: out.as_deref(), json: *json, quiet: *quiet, color };
            run_source(&name, &src, file.parent().unwrap_or(Path::new(".")), &opts)
        }
    }
}

/// The flags of `dkit run`.
#[derive(Clone, Copy, Debug)]
pub struct RunFlags<'a> {
    /// Directory for report.json, report.md and the plots.
    pub out: Option<&'a Path>,
    /// Print the report as JSON on stdout.
    pub json: bool,
    /// No progress lines.
    pub quiet: bool,
    /// Colour diagnostics.
    pub color: bool,
}

/// One progress line for a finished job.
fn progress_line(j: &dsl::report::JobReport) -> String {
    match j.status {
        Status::Ok => format!("  ok     {} ({}) in {:.3} s\n", j.name, j.kind, j.seconds),
        Status::Error => format!(
            "  error  {} ({}): {}\n",
            j.name,
            j.kind,
            j.error.as_deref().unwrap_or("failed")
        ),
    }
}

/// Checks and runs `src` (named `name`, `load()` relative to `base`), then reports.
pub fn run_source(name: &str, src: &str, base: &Path, flags: &RunFlags<'_>) -> Outcome {
    let report = check_source(name, src, flags.color);
    eprint(&report.text);
    if report.failed {
        return Outcome::Failure;
    }
    let analysis = &report.analysis;
    let jobs = analysis.program.jobs().count();
    if !flags.quiet {
        eprint(&format!("running {jobs} job(s) of {name}\n"));
    }
    let loader = dsl::eval::FsLoader { base: base.to_path_buf() };
    let quiet = flags.quiet;
    let progress = move |j: &dsl::report::JobReport| {
        if !quiet {
            eprint(&progress_line(j));
        }
    };
    let run = dsl::run_program(analysis, name, &loader, &progress);
    // Failures with their source location (file:line:col, caret, solver's reason).
    let failures: Vec<dsl::Diagnostic> = run.diagnostics.clone();
    if !failures.is_empty() {
        eprint(&render_all(name, src, &failures, flags.color));
    }
    let mut outcome = if run.success() { Outcome::Success } else { Outcome::Failure };
    if flags.json {
        print(&crate::out::json(&run.report));
    }
    if let Some(dir) = flags.out {
        match crate::out::write_all(dir, &run.report) {
            Ok(w) => {
                if !flags.quiet {
                    eprint(&crate::out::exports::summary(&w.exports, Some(dir)));
                    eprint(&format!(
                        "wrote {} report file(s) to {}\n",
                        w.report.len(),
                        dir.display()
                    ));
                }
            }
            Err(e) => {
                eprint(&format!("error: {e}\n"));
                outcome = Outcome::Failure;
            }
        }
    } else if !flags.quiet {
        // Without --out nothing is written: say where the generated code would go.
        eprint(&crate::out::exports::summary(&crate::out::exports::collect(&run.report), None));
    }
    if !flags.quiet {
        let ok = run.report.jobs.iter().filter(|j| j.status == Status::Ok).count();
        eprint(&format!("{name}: {ok} of {} job(s) succeeded\n", run.report.jobs.len()));
    }
    outcome
}
