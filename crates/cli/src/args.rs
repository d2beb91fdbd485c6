//! Command-line arguments (clap derive).

use std::path::PathBuf;

use clap::{Parser, Subcommand, ValueEnum};

/// `dkit`: robust control design from `.mu` files.
#[derive(Debug, Parser)]
#[command(name = "dkit", version, about = "Robust control design from .mu files")]
pub struct Args {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
    /// When to colour diagnostics.
    #[arg(long, global = true, value_enum, default_value_t = ColorChoice::Auto)]
    pub color: ColorChoice,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse and check a .mu file without running any job.
    Check {
        /// The .mu file.
        file: PathBuf,
    },
    /// Check a .mu file, run its jobs and report (exit 1 if any job fails).
    Run {
        /// The .mu file.
        file: PathBuf,
        /// Directory for report.json, report.md and plots.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the report as JSON on stdout.
        #[arg(long)]
        json: bool,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
    },
}

/// `--color` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ColorChoice {
    /// Colour when stderr is a terminal and `NO_COLOR` is unset.
    Auto,
    /// Always colour.
    Always,
    /// Never colour.
    Never,
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn parses_subcommands() {
        Args::command().debug_assert();
        let a = Args::try_parse_from(["dkit", "check", "x.mu", "--color", "never"]).unwrap();
        assert!(matches!(a.command, Command::Check { .. }));
        assert_eq!(a.color, ColorChoice::Never);
        let a = Args::try_parse_from(["dkit", "run", "x.mu", "--json", "--out", "o"]).unwrap();
        assert!(matches!(a.command, Command::Run { json: true, .. }));
        assert!(Args::try_parse_from(["dkit", "check"]).is_err());
        assert!(Args::try_parse_from(["dkit", "frobnicate", "x.mu"]).is_err());
    }
}
