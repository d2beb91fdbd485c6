//! The `dkit` command-line tool, as a library so that tests drive the same code as the binary.
//!
//! Two stages, ripgrep style: [`args`] parses the command line with clap into [`args::Args`],
//! and [`plan`] turns that plus the file into an [`plan::Outcome`] that `main` maps to an exit
//! code in one `match`. [`render`] turns `dsl` diagnostics into text; [`out`] writes the
//! report (JSON, Markdown, SVG plots). This crate is the only
//! one that prints or touches the file system (beyond `dsl`'s `load()`).

pub mod args;
pub mod out;
pub mod plan;
pub mod render;
