//! Recursive-descent parser for `.mu` with statement-level error recovery.
//!
//! Tokens come from the nom-based lexer (`syntax/lexer.rs`); expressions are parsed by precedence
//! climbing (`+ -` < `* /` < unary `- +` < `^` < postfix `'`/call), the classic layering of
//! Wirth, *Compiler Construction* (1996), ch. 5. Recovery follows rust-analyzer's `(T, Vec<Error>)`
//! shape: the first syntax error of a statement is reported, the rest of that line is skipped,
//! and parsing resumes at the next line, so every broken statement of a file is reported.
//!
//! Newlines end statements. Inside `( … )` they are ignored; inside `[ … ]` they separate rows.
//! A line that starts with a statement keyword (or `}`) ends any open bracket, so an unclosed
//! `(` or `[` is reported where it was opened instead of swallowing the rest of the file.

use super::ast::*;
use super::lexer::{Keyword, TokKind, Token, tokenize};
use super::span::Span;
use crate::diagnostic::Diagnostic;

/// Deepest expression nesting the parser accepts (parentheses, brackets, unary operators and
/// operator chains all count). It bounds recursion in the parser and in every later tree walk,
/// so hostile input cannot overflow the stack; real designs stay far below it.
pub const MAX_DEPTH: u32 = 256;

/// The output of [`parse`]: a syntax tree (always present) and the syntax errors found.
#[derive(Clone, Debug)]
pub struct Parse {
    /// The tree; statements that failed to parse are left out.
    pub file: File,
    /// Lexical and syntax errors, in source order.
    pub errors: Vec<Diagnostic>,
}

/// Parses a `.mu` source. Never fails and never panics: problems are returned in
/// [`Parse::errors`].
pub fn parse(src: &str) -> Parse {
    let mut errors = Vec::new();
    if u32::try_from(src.len()).is_err() {
        errors.push(Diagnostic::error(
            Span::empty(0),
            format!("source is {} bytes; at most {} are supported", src.len(), u32::MAX),
        ));
        return Parse { file: File { items: Vec::new(), span: Span::empty(0) }, errors };
    }
    let toks = tokenize(src, &mut errors);
    let mut p = Parser {
        src,
        toks,
        pos: 0,
        ctx: vec![Ctx::Line],
        depth: 0,
        diags: errors,
        stmt_failed: false,
        stmt_start: 0,
    };
    let items = p.file();
    let mut errors = p.diags;
    errors.sort_by_key(|d| d.span.start);
    Parse { file: File { items, span: Span::new(0, src.len() as u32) }, errors }
}

/// What newlines mean at the current position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ctx {
    /// Statement level: a newline ends the statement.
    Line,
    /// Inside `( … )`: newlines are ignored.
    Paren,
    /// Inside `[ … ]`: newlines separate rows, spaces separate entries.
    Bracket,
}

struct Parser<'s> {
    src: &'s str,
    toks: Vec<Token>,
    pos: usize,
    ctx: Vec<Ctx>,
    depth: u32,
    diags: Vec<Diagnostic>,
    /// Set by the first error of a statement; later errors of the same statement are dropped.
    stmt_failed: bool,
    /// Index of the first token of the current statement.
    stmt_start: usize,
}

/// `true` for tokens that can begin an expression.
fn can_start_expr(k: TokKind) -> bool {
    matches!(
        k,
        TokKind::Number(_)
            | TokKind::Imag(_)
            | TokKind::Percent(_)
            | TokKind::Str
            | TokKind::Ident
            | TokKind::LParen
            | TokKind::LBracket
            | TokKind::Minus
            | TokKind::Plus
            | TokKind::Error
    )
}

/// Turns the pending entries of a matrix literal into a row (none when empty).
fn finish_row(entries: &mut Vec<Expr>) -> Option<Row> {
    let first = entries.first()?.span;
    let last = entries.last().map_or(first, |e| e.span);
    Some(Row { entries: std::mem::take(entries), span: first.join(last) })
}

/// `true` for tokens that can start a line-level construct and so end any open bracket.
fn starts_statement(k: TokKind) -> bool {
    matches!(k, TokKind::Keyword(_) | TokKind::RBrace | TokKind::Eof)
}

impl<'s> Parser<'s> {
    // ----- token access -------------------------------------------------------------------

    fn top(&self) -> Ctx {
        self.ctx.last().copied().unwrap_or(Ctx::Line)
    }

    fn tok_at(&self, i: usize) -> Token {
        self.toks.get(i).or(self.toks.last()).copied().unwrap_or(Token {
            kind: TokKind::Eof,
            span: Span::empty(self.src.len() as u32),
            space_before: true,
        })
    }

    /// Index of the first token after a run of newlines starting at `i`.
    fn skip_newlines_from(&self, mut i: usize) -> usize {
        while self.tok_at(i).kind == TokKind::Newline && i + 1 < self.toks.len() {
            i += 1;
        }
        i
    }

    /// The current token. Inside parentheses newlines are skipped, unless the next line starts
    /// a statement (then the newline is returned, which ends the bracket).
    fn peek(&mut self) -> Token {
        if self.top() == Ctx::Paren && self.tok_at(self.pos).kind == TokKind::Newline {
            let j = self.skip_newlines_from(self.pos);
            if !starts_statement(self.tok_at(j).kind) {
                self.pos = j;
            }
        }
        self.tok_at(self.pos)
    }

    fn peek_kind(&mut self) -> TokKind {
        self.peek().kind
    }

    /// The token after the current one (no newline skipping).
    fn peek2(&mut self) -> Token {
        self.peek();
        self.tok_at(self.pos + 1)
    }

    fn bump(&mut self) -> Token {
        let t = self.peek();
        if self.pos + 1 < self.toks.len() {
            self.pos += 1;
        }
        t
    }

    fn eat(&mut self, k: TokKind) -> Option<Token> {
        (self.peek_kind() == k).then(|| self.bump())
    }

    fn prev_end(&self) -> u32 {
        if self.pos == 0 { 0 } else { self.tok_at(self.pos - 1).span.end }
    }

    fn text(&self, span: Span) -> &'s str {
        span.text(self.src)
    }

    fn ident(&self, t: Token) -> Ident {
        Ident { name: self.text(t.span).to_owned(), span: t.span }
    }

    /// Records a syntax error unless this statement already has one (a lexical error in the
    /// statement so far counts: its consequences are not reported again).
    fn error(&mut self, d: Diagnostic) {
        let end = (self.pos + 1).min(self.toks.len());
        let lexical = self
            .toks
            .get(self.stmt_start.min(end)..end)
            .is_some_and(|ts| ts.iter().any(|t| t.kind == TokKind::Error));
        if !self.stmt_failed && !lexical {
            self.diags.push(d);
        }
        self.stmt_failed = true;
    }

    fn found(&mut self) -> String {
        let t = self.peek();
        match t.kind {
            TokKind::Ident | TokKind::Number(_) | TokKind::Imag(_) | TokKind::Percent(_) => {
                format!("`{}`", self.text(t.span))
            }
            k => k.describe().to_owned(),
        }
    }

    /// Error "expected WHAT, found …" at the current token.
    fn expected(&mut self, what: &str) {
        let t = self.peek();
        let found = self.found();
        let span = if t.kind == TokKind::Newline || t.kind == TokKind::Eof {
            Span::empty(self.prev_end())
        } else {
            t.span
        };
        self.error(Diagnostic::error(span, format!("expected {what}, found {found}")));
    }

    // ----- statements -----------------------------------------------------------------------

    fn file(&mut self) -> Vec<Item> {
        let mut items = Vec::new();
        loop {
            while matches!(self.peek_kind(), TokKind::Newline | TokKind::Semi) {
                self.bump();
            }
            if self.peek_kind() == TokKind::Eof {
                break;
            }
            self.stmt_failed = false;
            let start = self.pos;
            self.stmt_start = start;
            let item = self.item();
            if !self.stmt_failed {
                self.end_of_statement();
            }
            if self.stmt_failed {
                self.recover_line();
            }
            if let Some(item) = item {
                items.push(item);
            }
            if self.pos == start {
                // Guarantee progress on any input.
                self.bump();
            }
        }
        items
    }

    /// After a statement: a newline, `;` or end of file must follow.
    fn end_of_statement(&mut self) {
        match self.peek_kind() {
            TokKind::Newline | TokKind::Semi | TokKind::Eof => {}
            TokKind::RBrace => {
                let t = self.peek();
                self.error(
                    Diagnostic::error(t.span, "unmatched `}`")
                        .with_hint("`{ … }` only encloses the body of an `interconnect`"),
                );
            }
            _ => self.expected("end of line"),
        }
    }

    /// Skips to the end of the line (used after a syntax error). A statement keyword that
    /// starts a line also stops the skip, so an unclosed bracket or brace does not hide the
    /// statement after it.
    fn recover_line(&mut self) {
        self.ctx.truncate(1);
        loop {
            let k = self.tok_at(self.pos).kind;
            let at_line_start = self.pos == 0 || self.tok_at(self.pos - 1).kind == TokKind::Newline;
            if matches!(k, TokKind::Newline | TokKind::Eof)
                || (matches!(k, TokKind::Keyword(_)) && at_line_start)
                || self.pos + 1 >= self.toks.len()
            {
                break;
            }
            self.pos += 1;
        }
    }

    fn item(&mut self) -> Option<Item> {
        let t = self.peek();
        let kind = match t.kind {
            TokKind::Keyword(Keyword::Interconnect) => return self.interconnect(),
            TokKind::Keyword(Keyword::Let) => BindingKind::Let,
            TokKind::Keyword(Keyword::Param) => BindingKind::Param,
            TokKind::Keyword(Keyword::Plant) => BindingKind::Plant,
            TokKind::Keyword(Keyword::Weight) => BindingKind::Weight,
            TokKind::Keyword(Keyword::Delta) => BindingKind::Delta,
            TokKind::Keyword(Keyword::Design) => BindingKind::Design,
            TokKind::Keyword(Keyword::Export) => BindingKind::Export,
            TokKind::Ident if self.peek2().kind == TokKind::Eq => {
                let name = self.text(t.span).to_owned();
                self.error(
                    Diagnostic::error(t.span, format!("missing binding keyword before `{name}`"))
                        .with_hint(format!("write `let {name} = …` (or `param`, `plant`, `weight`, `delta`, `design`, `export`)")),
                );
                return None;
            }
            TokKind::RBrace => {
                self.error(Diagnostic::error(t.span, "unmatched `}`"));
                return None;
            }
            _ => {
                self.expected("a statement (`let`, `param`, `plant`, `weight`, `delta`, `design`, `export` or `interconnect`)");
                return None;
            }
        };
        self.bump();
        let name = self.binding_name(kind.keyword())?;
        if self.eat(TokKind::Eq).is_none() {
            let found = self.found();
            let at = self.peek();
            let span = if matches!(at.kind, TokKind::Newline | TokKind::Eof) {
                Span::empty(self.prev_end())
            } else {
                at.span
            };
            self.error(
                Diagnostic::error(
                    span,
                    format!("expected `=` after `{} {}`, found {found}", kind.keyword(), name.name),
                )
                .with_hint(format!("write `{} {} = …`", kind.keyword(), name.name)),
            );
            // Keep the name bound (to an error value) so later uses do not cascade.
            let value = self.error_expr(Span::empty(name.span.end));
            let span = t.span.join(name.span);
            return Some(Item::Binding(Binding { kind, kind_span: t.span, name, value, span }));
        }
        let value = self.expr();
        let span = t.span.join(value.span);
        Some(Item::Binding(Binding { kind, kind_span: t.span, name, value, span }))
    }

    /// The name after a binding keyword.
    fn binding_name(&mut self, keyword: &str) -> Option<Ident> {
        let t = self.peek();
        match t.kind {
            TokKind::Ident => {
                self.bump();
                Some(self.ident(t))
            }
            TokKind::Keyword(k) => {
                self.error(
                    Diagnostic::error(
                        t.span,
                        format!("`{}` is a keyword and cannot be used as a name", k.as_str()),
                    )
                    .with_hint("choose another name"),
                );
                None
            }
            _ => {
                self.expected(&format!("a name after `{keyword}`"));
                None
            }
        }
    }

    fn interconnect(&mut self) -> Option<Item> {
        let kw = self.bump();
        let name = self.binding_name("interconnect")?;
        let Some(open) = self.eat(TokKind::LBrace) else {
            self.expected(&format!("`{{` after `interconnect {}`", name.name));
            return None;
        };
        let mut items = Vec::new();
        let close = loop {
            while matches!(self.peek_kind(), TokKind::Newline | TokKind::Semi) {
                self.bump();
            }
            let t = self.peek();
            match t.kind {
                TokKind::RBrace => break self.bump().span,
                TokKind::Eof | TokKind::Keyword(_) => {
                    self.error(
                        Diagnostic::error(Span::empty(self.prev_end()), "unclosed `{`")
                            .with_label(
                                open.span,
                                format!("`interconnect {}` opened here", name.name),
                            )
                            .with_hint("close the interconnect body with `}`"),
                    );
                    break Span::empty(self.prev_end());
                }
                _ => {}
            }
            let failed_before = self.stmt_failed;
            self.stmt_failed = false;
            self.stmt_start = self.pos;
            if let Some(it) = self.signal_item() {
                items.push(it);
            }
            if !self.stmt_failed
                && !matches!(
                    self.peek_kind(),
                    TokKind::Newline | TokKind::Semi | TokKind::RBrace | TokKind::Eof
                )
            {
                self.expected("end of line");
            }
            if self.stmt_failed {
                self.recover_line();
            }
            self.stmt_failed |= failed_before;
        };
        // Errors inside a closed body were recovered line by line; the item itself is fine.
        if self.tok_at(self.pos.saturating_sub(1)).kind == TokKind::RBrace {
            self.stmt_failed = false;
        }
        Some(Item::Interconnect(Interconnect { name, items, span: kw.span.join(close) }))
    }

    fn signal_item(&mut self) -> Option<SignalItem> {
        let t = self.peek();
        if t.kind != TokKind::Ident {
            self.expected("`input`, `output` or `NAME = …` inside `interconnect`");
            return None;
        }
        let word = self.text(t.span);
        let next = self.peek2();
        if (word == "input" || word == "output") && next.kind != TokKind::Eq {
            self.bump();
            let mut names = Vec::new();
            loop {
                let n = self.peek();
                if n.kind != TokKind::Ident {
                    self.expected(&format!("a signal name after `{word}`"));
                    return None;
                }
                self.bump();
                names.push(self.ident(n));
                if self.eat(TokKind::Comma).is_none() {
                    break;
                }
            }
            let mut span = t.span.join(names.last().map_or(t.span, |n| n.span));
            if word == "input" {
                if self.peek_kind() == TokKind::Eq {
                    let e = self.peek();
                    self.error(
                        Diagnostic::error(e.span, "inputs cannot be assigned")
                            .with_hint("inputs are the interconnect's free signals; use `output NAME = …` or a wire `NAME = …`"),
                    );
                    return None;
                }
                return Some(SignalItem { kind: SignalItemKind::Input(names), span });
            }
            let mut value = None;
            if let Some(eq) = self.eat(TokKind::Eq) {
                if names.len() > 1 {
                    self.error(
                        Diagnostic::error(
                            eq.span,
                            "only one output can be defined per `output … =` line",
                        )
                        .with_hint(
                            "declare them with `output z1, z2` and define each with `z1 = …`",
                        ),
                    );
                    return None;
                }
                let e = self.expr();
                span = span.join(e.span);
                value = Some(e);
            }
            return Some(SignalItem { kind: SignalItemKind::Output { names, value }, span });
        }
        self.bump();
        let name = self.ident(t);
        if self.eat(TokKind::Eq).is_none() {
            self.expected(&format!("`=` after signal `{}`", name.name));
            return None;
        }
        let value = self.expr();
        let span = t.span.join(value.span);
        Some(SignalItem { kind: SignalItemKind::Assign { name, value }, span })
    }

    // ----- expressions ----------------------------------------------------------------------

    fn error_expr(&self, span: Span) -> Expr {
        Expr { kind: ExprKind::Error, span }
    }

    /// `true` when, inside a matrix row, token `t` starts a new entry rather than continuing
    /// the current one: `[1 -2]` is two entries, `[1 - 2]` and `[1-2]` one.
    fn starts_entry(&mut self, t: Token) -> bool {
        if self.top() != Ctx::Bracket || !t.space_before {
            return false;
        }
        let next = self.tok_at(self.pos + 1);
        matches!(t.kind, TokKind::Plus | TokKind::Minus) && !next.space_before
    }

    fn expr(&mut self) -> Expr {
        let lhs = self.mul();
        self.binary_chain(
            lhs,
            &[(TokKind::Plus, BinOp::Add), (TokKind::Minus, BinOp::Sub)],
            Self::mul,
        )
    }

    fn mul(&mut self) -> Expr {
        let lhs = self.unary();
        self.binary_chain(
            lhs,
            &[(TokKind::Star, BinOp::Mul), (TokKind::Slash, BinOp::Div)],
            Self::unary,
        )
    }

    fn binary_chain(
        &mut self,
        mut lhs: Expr,
        ops: &[(TokKind, BinOp)],
        operand: fn(&mut Self) -> Expr,
    ) -> Expr {
        let saved = self.depth;
        loop {
            let t = self.peek();
            let Some(&(_, op)) = ops.iter().find(|(k, _)| *k == t.kind) else { break };
            if self.starts_entry(t) || self.stmt_failed {
                break;
            }
            if !self.enter() {
                break;
            }
            self.bump();
            let rhs = operand(self);
            let span = lhs.span.join(rhs.span);
            lhs = Expr {
                kind: ExprKind::Binary { op, lhs: Box::new(lhs), rhs: Box::new(rhs) },
                span,
            };
        }
        self.depth = saved;
        lhs
    }

    /// Counts one nesting level; reports and returns `false` past [`MAX_DEPTH`].
    fn enter(&mut self) -> bool {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            let t = self.peek();
            self.error(
                Diagnostic::error(
                    t.span,
                    format!("expression nested too deeply (more than {MAX_DEPTH} levels)"),
                )
                .with_hint("split it into several `let` bindings"),
            );
            return false;
        }
        true
    }

    fn unary(&mut self) -> Expr {
        let t = self.peek();
        let op = match t.kind {
            TokKind::Minus => UnOp::Neg,
            TokKind::Plus => UnOp::Plus,
            _ => return self.power(),
        };
        if !self.enter() {
            self.depth -= 1;
            return self.error_expr(t.span);
        }
        self.bump();
        let operand = self.unary();
        self.depth -= 1;
        let span = t.span.join(operand.span);
        Expr { kind: ExprKind::Unary { op, operand: Box::new(operand) }, span }
    }

    fn power(&mut self) -> Expr {
        let base = self.postfix();
        let t = self.peek();
        if t.kind != TokKind::Caret || self.stmt_failed {
            return base;
        }
        if !self.enter() {
            self.depth -= 1;
            return base;
        }
        self.bump();
        // Right-associative, and the exponent may be signed: `s^-1`, `2^3^2 = 2^9`.
        let exp = self.unary();
        self.depth -= 1;
        let span = base.span.join(exp.span);
        Expr {
            kind: ExprKind::Binary { op: BinOp::Pow, lhs: Box::new(base), rhs: Box::new(exp) },
            span,
        }
    }

    fn postfix(&mut self) -> Expr {
        let mut e = self.primary();
        loop {
            let t = self.peek();
            match t.kind {
                TokKind::Quote if !(self.top() == Ctx::Bracket && t.space_before) => {
                    self.bump();
                    let span = e.span.join(t.span);
                    e = Expr { kind: ExprKind::Transpose(Box::new(e)), span };
                }
                TokKind::LParen if !(self.top() == Ctx::Bracket && t.space_before) => {
                    let ExprKind::Name(callee) = &e.kind else {
                        self.error(
                            Diagnostic::error(t.span, "only a function name can be called")
                                .with_hint("write `*` for a product, e.g. `(a) * (b)`"),
                        );
                        return e;
                    };
                    let callee = callee.clone();
                    let (args, args_span) = self.args();
                    let span = e.span.join(args_span);
                    e = Expr {
                        kind: ExprKind::Call(Box::new(Call { callee, args, args_span })),
                        span,
                    };
                }
                _ => return e,
            }
        }
    }

    fn args(&mut self) -> (Vec<Arg>, Span) {
        let open = self.bump();
        self.ctx.push(Ctx::Paren);
        let mut args = Vec::new();
        let close = loop {
            if let Some(t) = self.eat(TokKind::RParen) {
                break t.span;
            }
            let mut name = None;
            let t = self.peek();
            if t.kind == TokKind::Ident && self.peek2().kind == TokKind::Colon {
                self.bump();
                self.bump();
                name = Some(self.ident(t));
            }
            let value = self.expr();
            let span = name.as_ref().map_or(value.span, |n: &Ident| n.span.join(value.span));
            args.push(Arg { name, value, span });
            if self.stmt_failed {
                break Span::empty(self.prev_end());
            }
            match self.peek_kind() {
                TokKind::Comma => {
                    self.bump();
                }
                TokKind::RParen => {}
                k => {
                    self.unclosed_or_expected(
                        k,
                        open.span,
                        "`(`",
                        "`,` or `)` in the argument list",
                    );
                    break Span::empty(self.prev_end());
                }
            }
        };
        self.ctx.pop();
        (args, open.span.join(close))
    }

    /// At a token that cannot continue a bracketed list: "unclosed" when the line ended,
    /// "expected …" otherwise.
    fn unclosed_or_expected(&mut self, k: TokKind, open: Span, what: &str, expected: &str) {
        if matches!(k, TokKind::Newline | TokKind::Eof) || starts_statement(k) {
            let close = if what == "`(`" { ")" } else { "]" };
            self.error(
                Diagnostic::error(Span::empty(self.prev_end()), format!("unclosed {what}"))
                    .with_label(open, "opened here")
                    .with_hint(format!("add `{close}`")),
            );
        } else {
            self.expected(expected);
        }
    }

    fn primary(&mut self) -> Expr {
        let t = self.peek();
        let kind = match t.kind {
            TokKind::Number(v) => ExprKind::Number(v),
            TokKind::Imag(v) => ExprKind::Imag(v),
            TokKind::Percent(v) => ExprKind::Percent(v),
            TokKind::Error => ExprKind::Error,
            TokKind::Str => ExprKind::Str(self.string_value(t.span)),
            TokKind::Ident => ExprKind::Name(self.ident(t)),
            TokKind::LParen => return self.paren(),
            TokKind::LBracket => return self.matrix(),
            TokKind::Keyword(k) => {
                self.error(Diagnostic::error(
                    t.span,
                    format!("expected an expression, found keyword `{}`", k.as_str()),
                ));
                return self.error_expr(t.span);
            }
            TokKind::Quote => {
                self.error(
                    Diagnostic::error(t.span, "expected an expression, found `'`").with_hint(
                        "strings use double quotes: \"…\"; `'` is the transpose, as in `B'`",
                    ),
                );
                return self.error_expr(t.span);
            }
            _ => {
                self.expected("an expression");
                return self.error_expr(Span::empty(t.span.start));
            }
        };
        self.bump();
        Expr { kind, span: t.span }
    }

    fn paren(&mut self) -> Expr {
        let open = self.bump();
        if !self.enter() {
            self.depth -= 1;
            return self.error_expr(open.span);
        }
        self.ctx.push(Ctx::Paren);
        let mut inner = self.expr();
        let k = self.peek_kind();
        let close = if k == TokKind::RParen {
            self.bump().span
        } else {
            self.unclosed_or_expected(k, open.span, "`(`", "`)`");
            Span::empty(self.prev_end())
        };
        self.ctx.pop();
        self.depth -= 1;
        inner.span = open.span.join(close);
        inner
    }

    fn matrix(&mut self) -> Expr {
        let open = self.bump();
        if !self.enter() {
            self.depth -= 1;
            return self.error_expr(open.span);
        }
        self.ctx.push(Ctx::Bracket);
        let mut rows: Vec<Row> = Vec::new();
        let mut entries: Vec<Expr> = Vec::new();
        let close = loop {
            let t = self.peek();
            match t.kind {
                TokKind::RBracket => {
                    self.bump();
                    break t.span;
                }
                TokKind::Semi | TokKind::Newline => {
                    if t.kind == TokKind::Newline {
                        let j = self.skip_newlines_from(self.pos);
                        if starts_statement(self.tok_at(j).kind) {
                            self.unclosed_or_expected(TokKind::Newline, open.span, "`[`", "");
                            break Span::empty(self.prev_end());
                        }
                    }
                    self.bump();
                    // Newlines or `;` right after `[`, after `;`, or before `]` add no row.
                    if let Some(row) = finish_row(&mut entries) {
                        rows.push(row);
                    }
                }
                TokKind::Comma => {
                    if entries.is_empty() {
                        self.expected("a matrix entry before `,`");
                        break Span::empty(self.prev_end());
                    }
                    self.bump();
                    let k = self.peek_kind();
                    if matches!(
                        k,
                        TokKind::Comma | TokKind::Semi | TokKind::RBracket | TokKind::Newline
                    ) {
                        self.expected("a matrix entry after `,`");
                        break Span::empty(self.prev_end());
                    }
                }
                TokKind::Eof | TokKind::Keyword(_) | TokKind::RBrace | TokKind::RParen => {
                    self.unclosed_or_expected(
                        t.kind,
                        open.span,
                        "`[`",
                        "`,`, `;` or `]` in the matrix literal",
                    );
                    break Span::empty(self.prev_end());
                }
                k if !entries.is_empty() && !can_start_expr(k) => {
                    self.expected("`,`, `;` or `]` in the matrix literal");
                    break Span::empty(self.prev_end());
                }
                _ => {
                    let before = self.pos;
                    let e = self.expr();
                    let failed = matches!(e.kind, ExprKind::Error) && self.pos == before;
                    entries.push(e);
                    if self.stmt_failed || failed {
                        break Span::empty(self.prev_end());
                    }
                }
            }
        };
        if let Some(row) = finish_row(&mut entries) {
            rows.push(row);
        }
        self.ctx.pop();
        self.depth -= 1;
        Expr { kind: ExprKind::Matrix(rows), span: open.span.join(close) }
    }

    /// Resolves escapes in a string token (quotes included in `span`).
    fn string_value(&mut self, span: Span) -> String {
        let raw = self.text(span);
        let inner = raw.get(1..raw.len().saturating_sub(1)).unwrap_or("");
        let mut out = String::with_capacity(inner.len());
        let mut chars = inner.char_indices();
        while let Some((i, c)) = chars.next() {
            if c != '\\' {
                out.push(c);
                continue;
            }
            match chars.next() {
                Some((_, 'n')) => out.push('\n'),
                Some((_, 't')) => out.push('\t'),
                Some((_, '\\')) => out.push('\\'),
                Some((_, '"')) => out.push('"'),
                Some((j, other)) => {
                    let s = span.start + 1 + i as u32;
                    let e = span.start + 1 + (j + other.len_utf8()) as u32;
                    self.error(
                        Diagnostic::error(
                            Span::new(s, e),
                            format!("unknown escape `\\{other}` in string"),
                        )
                        .with_hint("known escapes are \\n, \\t, \\\\ and \\\""),
                    );
                }
                None => {}
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ok(src: &str) -> File {
        let p = parse(src);
        assert!(p.errors.is_empty(), "{src}: {:?}", p.errors);
        p.file
    }

    fn value(src: &str) -> Expr {
        match ok(src).items.into_iter().next() {
            Some(Item::Binding(b)) => b.value,
            other => panic!("{other:?}"),
        }
    }

    fn shape(e: &Expr) -> Vec<usize> {
        match &e.kind {
            ExprKind::Matrix(rows) => rows.iter().map(|r| r.entries.len()).collect(),
            k => panic!("not a matrix: {k:?}"),
        }
    }

    #[test]
    fn matlab_spacing_rule() {
        assert_eq!(shape(&value("let A = [0 1; -1/16 -10]")), vec![2, 2]);
        assert_eq!(shape(&value("let A = [1 - 2]")), vec![1]);
        assert_eq!(shape(&value("let A = [1 -2]")), vec![2]);
        assert_eq!(shape(&value("let A = [1-2, 3]")), vec![2]);
        assert_eq!(shape(&value("let A = [f(1, -2) (3) -4]")), vec![3]);
        assert_eq!(shape(&value("let A = [\n 1 2\n 3 4\n]")), vec![2, 2]);
        assert_eq!(shape(&value("let A = [1+2j, 0.5; -1j, 3]")), vec![2, 2]);
        assert_eq!(shape(&value("let A = []")), Vec::<usize>::new());
    }

    #[test]
    fn precedence_and_spans() {
        let src = "let H = -s^2 + 10*s/2";
        let e = value(src);
        assert_eq!(e.span.text(src), "-s^2 + 10*s/2");
        let ExprKind::Binary { op: BinOp::Add, lhs, rhs } = &e.kind else { panic!("{e:?}") };
        assert!(
            matches!(&lhs.kind, ExprKind::Unary { op: UnOp::Neg, operand } if matches!(operand.kind, ExprKind::Binary { op: BinOp::Pow, .. }))
        );
        assert!(matches!(&rhs.kind, ExprKind::Binary { op: BinOp::Div, .. }));
        assert_eq!(rhs.span.text(src), "10*s/2");
    }

    #[test]
    fn calls_keywords_and_multiline_args() {
        let src = "let st = step(feedback(H, 1),\n   t_final: 10)";
        let e = value(src);
        let ExprKind::Call(c) = &e.kind else { panic!() };
        assert_eq!(c.callee.name, "step");
        assert_eq!(c.args.len(), 2);
        assert_eq!(c.args[1].name.as_ref().map(|n| n.name.as_str()), Some("t_final"));
        assert_eq!(c.args[1].span.text(src), "t_final: 10");
    }

    #[test]
    fn interconnect_body() {
        let f = ok(
            "interconnect P {\n input r, u\n output y1, y2\n output z = r - u\n y1 = r\n e = r\n y2 = e\n}\n",
        );
        let Item::Interconnect(ic) = &f.items[0] else { panic!() };
        assert_eq!(ic.items.len(), 6);
        assert!(matches!(&ic.items[0].kind, SignalItemKind::Input(n) if n.len() == 2));
    }

    #[test]
    fn recovers_and_reports_every_statement() {
        let p = parse("let a = (1\nlet b = 2\nlet c 3\nlet d = [1 2\nlet e = 4\n");
        assert_eq!(p.errors.len(), 3, "{:?}", p.errors);
        let names: Vec<_> = p.file.items.iter().map(|i| i.name().name.clone()).collect();
        // Broken statements keep their names bound, so later uses do not cascade.
        assert_eq!(names, vec!["a", "b", "c", "d", "e"]);
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let src = format!("let x = {}1{}", "(".repeat(5000), ")".repeat(5000));
        let p = parse(&src);
        assert_eq!(p.errors.len(), 1);
        let src = format!("let x = {}1", "-".repeat(5000));
        assert_eq!(parse(&src).errors.len(), 1);
        let src = format!("let x = 1{}", "+1".repeat(5000));
        assert_eq!(parse(&src).errors.len(), 1);
    }
}
