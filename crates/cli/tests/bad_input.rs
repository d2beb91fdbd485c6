//! Golden-file tests: every `tests/bad-input/NNN-name.mu` (workspace root) is checked and its
//! rendered diagnostics (no colour) must equal `NNN-name.expected`. Run with `UPDATE_EXPECT=1`
//! to rewrite the expected files after an intended change.

use std::fs;
use std::path::{Path, PathBuf};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad-input")
}

/// The single place that renders a `.mu` file for comparison.
fn check(path: &Path) -> String {
    let src = fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    cli::plan::check_source(&name, &src, false).text
}

#[test]
fn bad_inputs_match_expected() {
    let update = std::env::var_os("UPDATE_EXPECT").is_some();
    let mut files: Vec<PathBuf> = fs::read_dir(dir())
        .expect("tests/bad-input exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mu"))
        .collect();
    files.sort();
    assert!(files.len() >= 40, "only {} bad-input files", files.len());
    let mut failures = Vec::new();
    for mu in &files {
        let got = check(mu);
        let exp_path = mu.with_extension("expected");
        if update {
            fs::write(&exp_path, &got).expect("write expected");
            continue;
        }
        assert!(
            got.contains("error"),
            "{}: a bad input must produce an error:\n{got}",
            mu.display()
        );
        let expected = fs::read_to_string(&exp_path).unwrap_or_default();
        if got != expected {
            failures.push(format!("--- {}\n{expected}+++ got\n{got}", exp_path.display()));
        }
    }
    assert!(
        failures.is_empty(),
        "{} golden mismatches (UPDATE_EXPECT=1 to accept):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn contract_examples_check_clean() {
    let ex = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../dsl-examples");
    for name in ["primitives.mu", "joint_mixsyn.mu"] {
        let text = check(&ex.join(name));
        assert_eq!(text, "", "{name}");
    }
}
