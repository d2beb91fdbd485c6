//! From parsed arguments to an outcome: read the file, analyse it, render diagnostics.

use std::io::{self, IsTerminal, Write};
use std::path::Path;

use crate::args::{Args, ColorChoice, Command};
use crate::render::render_all;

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
        Command::Run { file, .. } => {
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
            let jobs: Vec<String> = report
                .analysis
                .program
                .jobs()
                .map(|b| format!("{} ({})", b.name.name, b.job.unwrap_or("?")))
                .collect();
            eprint(&format!(
                "error: job execution is not available yet in this build of dkit; {name} checked \
                 without errors, but its {} job(s) were not run: {}\n",
                jobs.len(),
                if jobs.is_empty() { "none".to_owned() } else { jobs.join(", ") }
            ));
            Outcome::Failure
        }
    }
}
