//! Tokenizer for `.mu` sources, built from nom combinators.
//!
//! The lexer turns the source into a flat `Vec<Token>` in one pass. Each token records its
//! [`Span`] and whether whitespace precedes it: inside matrix literals `[1 -2]` has two entries
//! while `[1 - 2]` and `[1-2]` have one (MATLAB's rule), and the parser needs that fact.
//! Numbers are converted with `str::parse::<f64>` on the source slice, and identifiers and
//! strings are kept as spans, so no per-character strings are built.
//!
//! Lexical errors (bad number, unterminated string, stray character) become diagnostics and
//! a [`TokKind::Error`] token, so lexing never stops early and the parser can stay quiet about
//! a statement whose tokens were already reported.

use nom::{
    IResult, Parser,
    branch::alt,
    bytes::complete::{take_till, take_while, take_while1},
    character::complete::{char, digit0, digit1, one_of, satisfy},
    combinator::{opt, recognize},
};

use super::span::Span;
use crate::diagnostic::Diagnostic;

/// Reserved words that start a top-level statement.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Keyword {
    Let,
    Param,
    Plant,
    Weight,
    Delta,
    Design,
    Export,
    Interconnect,
}

impl Keyword {
    fn from_ident(s: &str) -> Option<Keyword> {
        Some(match s {
            "let" => Keyword::Let,
            "param" => Keyword::Param,
            "plant" => Keyword::Plant,
            "weight" => Keyword::Weight,
            "delta" => Keyword::Delta,
            "design" => Keyword::Design,
            "export" => Keyword::Export,
            "interconnect" => Keyword::Interconnect,
            _ => return None,
        })
    }

    pub(crate) fn as_str(self) -> &'static str {
        match self {
            Keyword::Let => "let",
            Keyword::Param => "param",
            Keyword::Plant => "plant",
            Keyword::Weight => "weight",
            Keyword::Delta => "delta",
            Keyword::Design => "design",
            Keyword::Export => "export",
            Keyword::Interconnect => "interconnect",
        }
    }
}

/// Token kinds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum TokKind {
    Ident,
    Keyword(Keyword),
    Number(f64),
    Imag(f64),
    Percent(f64),
    /// A string literal; the span includes the quotes.
    Str,
    LParen,
    RParen,
    LBracket,
    RBracket,
    LBrace,
    RBrace,
    Comma,
    Semi,
    Colon,
    Eq,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    Quote,
    Newline,
    /// A malformed literal, already reported.
    Error,
    Eof,
}

impl TokKind {
    /// How the token is named in "expected …, found …" messages.
    pub(crate) fn describe(self) -> &'static str {
        match self {
            TokKind::Ident => "a name",
            TokKind::Keyword(k) => match k {
                Keyword::Let => "keyword `let`",
                Keyword::Param => "keyword `param`",
                Keyword::Plant => "keyword `plant`",
                Keyword::Weight => "keyword `weight`",
                Keyword::Delta => "keyword `delta`",
                Keyword::Design => "keyword `design`",
                Keyword::Export => "keyword `export`",
                Keyword::Interconnect => "keyword `interconnect`",
            },
            TokKind::Number(_) => "a number",
            TokKind::Imag(_) => "an imaginary number",
            TokKind::Percent(_) => "a percent literal",
            TokKind::Str => "a string",
            TokKind::LParen => "`(`",
            TokKind::RParen => "`)`",
            TokKind::LBracket => "`[`",
            TokKind::RBracket => "`]`",
            TokKind::LBrace => "`{`",
            TokKind::RBrace => "`}`",
            TokKind::Comma => "`,`",
            TokKind::Semi => "`;`",
            TokKind::Colon => "`:`",
            TokKind::Eq => "`=`",
            TokKind::Plus => "`+`",
            TokKind::Minus => "`-`",
            TokKind::Star => "`*`",
            TokKind::Slash => "`/`",
            TokKind::Caret => "`^`",
            TokKind::Quote => "`'`",
            TokKind::Newline => "end of line",
            TokKind::Error => "a malformed literal",
            TokKind::Eof => "end of file",
        }
    }
}

/// One token.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Token {
    pub(crate) kind: TokKind,
    pub(crate) span: Span,
    /// Whitespace or a comment directly precedes the token.
    pub(crate) space_before: bool,
}

type Res<'a, O> = IResult<&'a str, O>;

fn is_ident_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_ident_continue(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// `[A-Za-z_][A-Za-z0-9_]*` (Unicode letters allowed).
fn identifier(i: &str) -> Res<'_, &str> {
    recognize((satisfy(is_ident_start), take_while(is_ident_continue))).parse(i)
}

/// `digits ('.' digits?)? | '.' digits`, then an optional exponent `e[+-]digits`.
fn number(i: &str) -> Res<'_, &str> {
    recognize((
        alt((recognize((digit1, opt((char('.'), digit0)))), recognize((char('.'), digit1)))),
        opt((one_of("eE"), opt(one_of("+-")), digit1)),
    ))
    .parse(i)
}

/// Horizontal whitespace.
fn blanks(i: &str) -> Res<'_, &str> {
    take_while1(|c: char| c == ' ' || c == '\t' || c == '\r').parse(i)
}

/// `# …` up to (not including) the end of the line.
fn comment(i: &str) -> Res<'_, &str> {
    recognize((char('#'), take_till(|c: char| c == '\n'))).parse(i)
}

/// Offsets in this module fit in `u32`: [`tokenize`] is only called on sources below 4 GiB.
fn off(src: &str, rest: &str) -> u32 {
    (src.len() - rest.len()) as u32
}

/// Splits `src` into tokens, reporting lexical errors into `diags`. The last token is `Eof`.
pub(crate) fn tokenize(src: &str, diags: &mut Vec<Diagnostic>) -> Vec<Token> {
    let mut toks = Vec::with_capacity(src.len() / 3 + 1);
    let mut rest = src;
    let mut space_before = false;
    while let Some(c) = rest.chars().next() {
        let start = off(src, rest);
        if let Ok((r, _)) = blanks(rest) {
            rest = r;
            space_before = true;
            continue;
        }
        if let Ok((r, _)) = comment(rest) {
            rest = r;
            space_before = true;
            continue;
        }
        let single = match c {
            '\n' => Some(TokKind::Newline),
            '(' => Some(TokKind::LParen),
            ')' => Some(TokKind::RParen),
            '[' => Some(TokKind::LBracket),
            ']' => Some(TokKind::RBracket),
            '{' => Some(TokKind::LBrace),
            '}' => Some(TokKind::RBrace),
            ',' => Some(TokKind::Comma),
            ';' => Some(TokKind::Semi),
            ':' => Some(TokKind::Colon),
            '=' => Some(TokKind::Eq),
            '+' => Some(TokKind::Plus),
            '-' => Some(TokKind::Minus),
            '*' => Some(TokKind::Star),
            '/' => Some(TokKind::Slash),
            '^' => Some(TokKind::Caret),
            '\'' => Some(TokKind::Quote),
            _ => None,
        };
        if let Some(kind) = single {
            rest = &rest[1..];
            toks.push(Token { kind, span: Span::new(start, start + 1), space_before });
            space_before = kind == TokKind::Newline;
            continue;
        }
        let (r, kind) = if c.is_ascii_digit()
            || (c == '.' && rest[1..].starts_with(|d: char| d.is_ascii_digit()))
        {
            lex_number(src, rest, diags)
        } else if let Ok((r, word)) = identifier(rest) {
            (r, Keyword::from_ident(word).map_or(TokKind::Ident, TokKind::Keyword))
        } else if c == '"' {
            lex_string(src, rest, diags)
        } else {
            let r = &rest[c.len_utf8()..];
            let span = Span::new(start, off(src, r));
            let d = if c == '%' {
                Diagnostic::error(span, "`%` must directly follow a number, as in `15%`")
                    .with_hint("comments start with `#`")
            } else {
                Diagnostic::error(span, format!("unexpected character `{}`", c.escape_default()))
            };
            diags.push(d);
            toks.push(Token { kind: TokKind::Error, span, space_before });
            rest = r;
            space_before = false;
            continue;
        };
        toks.push(Token { kind, span: Span::new(start, off(src, r)), space_before });
        rest = r;
        space_before = false;
    }
    let end = src.len() as u32;
    toks.push(Token { kind: TokKind::Eof, span: Span::empty(end), space_before });
    toks
}

/// A number literal with optional `j`/`i` (imaginary) or `%` (percent) suffix.
fn lex_number<'a>(src: &str, rest: &'a str, diags: &mut Vec<Diagnostic>) -> (&'a str, TokKind) {
    let start = off(src, rest);
    let Ok((after, digits)) = number(rest) else {
        // Unreachable in practice: the caller checked for a digit or `.digit`.
        let r = &rest[1..];
        diags.push(Diagnostic::error(Span::new(start, start + 1), "malformed number"));
        return (r, TokKind::Error);
    };
    let value: f64 = digits.parse().unwrap_or(f64::NAN);
    let mut chars = after.chars();
    let (r, kind) = match chars.next() {
        Some('j' | 'i') if !chars.next().is_some_and(|c| is_ident_continue(c) || c == '.') => {
            (&after[1..], TokKind::Imag(value))
        }
        Some('%') => (&after[1..], TokKind::Percent(value)),
        _ => (after, TokKind::Number(value)),
    };
    // A literal glued to more letters, digits or dots (`1.2.3`, `12abc`, `1e`) is malformed.
    let tail_len = r.find(|c: char| !(is_ident_continue(c) || c == '.')).unwrap_or(r.len());
    if tail_len > 0 {
        let r = &r[tail_len..];
        let span = Span::new(start, off(src, r));
        let text = span.text(src);
        let mut d = Diagnostic::error(span, format!("invalid number literal `{text}`"));
        d = if text.contains('e') || text.contains('E') {
            d.with_hint("an exponent needs digits, as in `1e-3`")
        } else if text.matches('.').count() > 1 {
            d.with_hint("a number has at most one decimal point")
        } else {
            d.with_hint("numbers are digits with an optional fraction and exponent, then `j` for imaginary or `%` for percent; write `2*x` for a product")
        };
        diags.push(d);
        return (r, TokKind::Error);
    }
    if !value.is_finite() {
        diags.push(Diagnostic::error(
            Span::new(start, off(src, r)),
            format!("number `{digits}` is too large for a 64-bit float"),
        ));
        return (r, TokKind::Error);
    }
    (r, kind)
}

/// A double-quoted string; the closing quote must be on the same line.
fn lex_string<'a>(src: &str, rest: &'a str, diags: &mut Vec<Diagnostic>) -> (&'a str, TokKind) {
    let start = off(src, rest);
    let bytes = rest.as_bytes();
    let mut i = 1;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => return (&rest[i + 1..], TokKind::Str),
            b'\\' if i + 1 < bytes.len() && bytes[i + 1] != b'\n' => i += 2,
            b'\n' => break,
            _ => i += 1,
        }
    }
    // `i` may sit inside a multi-byte char only after a `\` escape; back up to a boundary.
    while !rest.is_char_boundary(i) {
        i -= 1;
    }
    diags.push(
        Diagnostic::error(Span::new(start, start + i as u32), "unterminated string")
            .with_hint("close the string with `\"` on the same line"),
    );
    (&rest[i..], TokKind::Error)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> (Vec<TokKind>, Vec<Diagnostic>) {
        let mut d = Vec::new();
        let t = tokenize(src, &mut d);
        (t.into_iter().map(|t| t.kind).collect(), d)
    }

    #[test]
    fn numbers_and_suffixes() {
        let (k, d) = kinds("1 0.5 .25 1e-3 2j 15% 3.");
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(
            k,
            vec![
                TokKind::Number(1.0),
                TokKind::Number(0.5),
                TokKind::Number(0.25),
                TokKind::Number(1e-3),
                TokKind::Imag(2.0),
                TokKind::Percent(15.0),
                TokKind::Number(3.0),
                TokKind::Eof
            ]
        );
    }

    #[test]
    fn bad_numbers_are_reported_once() {
        for src in ["1.2.3", "12abc", "1e", "2jx", "1e999"] {
            let (k, d) = kinds(src);
            assert_eq!(d.len(), 1, "{src}: {d:?}");
            assert_eq!(k, vec![TokKind::Error, TokKind::Eof], "{src}");
        }
    }

    #[test]
    fn space_before_is_tracked() {
        let mut d = Vec::new();
        let t = tokenize("[1 -2]  # c\nx", &mut d);
        let sp: Vec<bool> = t.iter().map(|t| t.space_before).collect();
        assert_eq!(sp, vec![false, false, true, false, false, true, true, false]);
        assert_eq!(t[6].kind, TokKind::Ident);
    }

    #[test]
    fn strings_and_stray_characters() {
        let (k, d) = kinds(r#"load("a\"b.csv") @"#);
        assert_eq!(d.len(), 1);
        assert_eq!(k[2], TokKind::Str);
        assert_eq!(k[4], TokKind::Error);
        let (k, d) = kinds("\"open\nx");
        assert_eq!(d.len(), 1);
        assert_eq!(k, vec![TokKind::Error, TokKind::Newline, TokKind::Ident, TokKind::Eof]);
    }
}
