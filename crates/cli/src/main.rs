//! `dkit`: the command-line entry point. Exit codes are decided in one `match` below:
//! 0 success, 1 the file (or a job) failed, 2 usage error.

use std::process::ExitCode;

use clap::Parser;
use cli::args::Args;
use cli::plan::{Outcome, execute};

fn main() -> ExitCode {
    let outcome = match Args::try_parse() {
        Ok(args) => execute(&args),
        Err(e) => {
            // clap renders help, version and usage errors itself.
            let _ = e.print();
            if e.use_stderr() { Outcome::Usage } else { Outcome::Success }
        }
    };
    match outcome {
        Outcome::Success => ExitCode::SUCCESS,
        Outcome::Failure => ExitCode::from(1),
        Outcome::Usage => ExitCode::from(2),
    }
}
