//! Identifier checks and number formatting shared by the writers.

use crate::error::{ExportError, Result};

/// Reserved words of C99, Rust 2021 and MATLAB that a controller name must avoid (it becomes a
/// C prefix, a Rust module and a MATLAB variable).
const RESERVED: &[&str] = &[
    // C99 keywords.
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    // Rust keywords (strict and reserved) not already listed.
    "as",
    "async",
    "await",
    "crate",
    "dyn",
    "false",
    "fn",
    "impl",
    "in",
    "let",
    "loop",
    "match",
    "mod",
    "move",
    "mut",
    "pub",
    "ref",
    "self",
    "super",
    "trait",
    "true",
    "type",
    "unsafe",
    "use",
    "where",
    "abstract",
    "become",
    "box",
    "final",
    "macro",
    "override",
    "priv",
    "try",
    "typeof",
    "unsized",
    "virtual",
    "yield",
    "core",
    "std",
    // MATLAB keywords not already listed.
    "catch",
    "classdef",
    "elseif",
    "end",
    "function",
    "global",
    "methods",
    "otherwise",
    "parfor",
    "persistent",
    "properties",
    "events",
    "spmd",
    // Names the generated code itself uses.
    "ss",
    "state",
];

/// Longest accepted name (MATLAB's `namelengthmax`).
const MAX_LEN: usize = 63;

/// Checks that `name` is usable as a C prefix, a Rust module name and a MATLAB variable:
/// an ASCII letter followed by ASCII letters, digits or `_`, at most 63 characters, not a
/// reserved word of any of the three languages.
///
/// # Errors
/// [`ExportError::InvalidName`] saying which rule failed.
pub fn check_identifier(name: &str) -> Result<()> {
    let bad = |reason| Err(ExportError::InvalidName { name: name.to_owned(), reason });
    let mut chars = name.chars();
    match chars.next() {
        None => return bad("it is empty"),
        Some(c) if !c.is_ascii_alphabetic() => return bad("it must start with an ASCII letter"),
        Some(_) => {}
    }
    if !chars.all(|c| c.is_ascii_alphanumeric() || c == '_') {
        return bad("only ASCII letters, digits and `_` are allowed");
    }
    if name.len() > MAX_LEN {
        return bad("it is longer than 63 characters");
    }
    if RESERVED.contains(&name.to_ascii_lowercase().as_str()) {
        return bad("it is a reserved word of C, Rust or MATLAB (or used by the generated code)");
    }
    Ok(())
}

/// `x` with 17 significant digits in scientific notation (C's `%.17e` minus one digit, i.e.
/// the precision of `%.17g`): enough to round-trip every `f64` exactly. Zero prints as `0.0`.
pub(crate) fn f64_17(x: f64) -> String {
    if x == 0.0 { "0.0".to_owned() } else { format!("{x:.16e}") }
}

/// `x` rounded to `f32`, with 9 significant digits (enough to round-trip every `f32`).
pub(crate) fn f32_9(x: f64) -> String {
    let y = x as f32;
    if y == 0.0 { "0.0".to_owned() } else { format!("{y:.8e}") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers() {
        assert!(check_identifier("K_robot2").is_ok());
        for bad in ["", "2k", "_k", "k-1", "kö", "for", "Double", "end", "state"] {
            assert!(
                matches!(check_identifier(bad), Err(ExportError::InvalidName { .. })),
                "{bad} accepted"
            );
        }
        assert!(check_identifier(&"k".repeat(64)).is_err());
    }

    #[test]
    fn numbers_round_trip() {
        for x in [0.1, -1.0 / 3.0, 1e-300, 6.02214076e23, f64::MIN_POSITIVE, -2.5] {
            assert_eq!(f64_17(x).parse::<f64>().unwrap(), x);
            let y = x as f32;
            if y.is_finite() {
                assert_eq!(f32_9(x).parse::<f32>().unwrap(), y);
            }
        }
        assert_eq!(f64_17(0.0), "0.0");
    }
}
