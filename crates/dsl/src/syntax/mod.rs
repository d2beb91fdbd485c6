//! Syntax: source text → tokens (nom) → [`ast::File`] with a [`span::Span`] on every node.

pub mod ast;
pub(crate) mod lexer;
pub mod lines;
pub mod parser;
pub mod span;
