//! The `.mu` abstract syntax tree. Every node carries the [`Span`] it was parsed from.
//!
//! The tree is produced by [`parse`](crate::parse), which always returns one, even for invalid
//! input: unparsable expressions become [`ExprKind::Error`] and unparsable statements are
//! dropped (the reason is in [`Parse::errors`](crate::Parse::errors)). The grammar is documented
//! in `docs/dsl.md`.

use super::span::Span;

/// A whole `.mu` file: a sequence of items in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// Top-level items in source order.
    pub items: Vec<Item>,
    /// The whole source.
    pub span: Span,
}

/// A name as written in the source.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// A top-level item.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `let|param|plant|weight|delta|design|export NAME = EXPR`.
    Binding(Binding),
    /// `interconnect NAME { … }`.
    Interconnect(Interconnect),
}

impl Item {
    /// The span of the whole item.
    pub fn span(&self) -> Span {
        match self {
            Item::Binding(b) => b.span,
            Item::Interconnect(i) => i.span,
        }
    }

    /// The name the item binds.
    pub fn name(&self) -> &Ident {
        match self {
            Item::Binding(b) => &b.name,
            Item::Interconnect(i) => &i.name,
        }
    }
}

/// The keyword that introduces a binding; it states what the value is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BindingKind {
    /// `let`: any value or job.
    Let,
    /// `param`: an uncertain (or fixed) scalar parameter, e.g. `ureal(...)`.
    Param,
    /// `plant`: a system to be controlled.
    Plant,
    /// `weight`: a (stable) weighting system or constant.
    Weight,
    /// `delta`: an uncertainty block, e.g. `ultidyn(1, 1)`.
    Delta,
    /// `design`: a controller produced by a synthesis or reduction job.
    Design,
    /// `export`: a controller exported as code (a `codegen(…)` job).
    Export,
}

impl BindingKind {
    /// The keyword as written.
    pub fn keyword(self) -> &'static str {
        match self {
            BindingKind::Let => "let",
            BindingKind::Param => "param",
            BindingKind::Plant => "plant",
            BindingKind::Weight => "weight",
            BindingKind::Delta => "delta",
            BindingKind::Design => "design",
            BindingKind::Export => "export",
        }
    }
}

/// `KIND NAME = VALUE`.
#[derive(Clone, Debug, PartialEq)]
pub struct Binding {
    /// Which keyword introduced it.
    pub kind: BindingKind,
    /// Span of the keyword.
    pub kind_span: Span,
    /// The bound name.
    pub name: Ident,
    /// The right-hand side.
    pub value: Expr,
    /// The whole statement.
    pub span: Span,
}

/// `interconnect NAME { input …; output … = …; wire = … }`: a generalized plant built from
/// named scalar-or-vector signals.
#[derive(Clone, Debug, PartialEq)]
pub struct Interconnect {
    /// The interconnect's name.
    pub name: Ident,
    /// The statements between the braces.
    pub items: Vec<SignalItem>,
    /// The whole item, keyword to closing brace.
    pub span: Span,
}

/// One statement inside an `interconnect` body.
#[derive(Clone, Debug, PartialEq)]
pub struct SignalItem {
    /// What the statement says.
    pub kind: SignalItemKind,
    /// The whole statement.
    pub span: Span,
}

/// The statements allowed in an `interconnect` body.
#[derive(Clone, Debug, PartialEq)]
pub enum SignalItemKind {
    /// `input r, d, u`: exogenous and control inputs, in order.
    Input(Vec<Ident>),
    /// `output z1, z2` (declaration, defined later by `z1 = …`) or `output z1 = EXPR`.
    Output {
        /// Declared output names, in order.
        names: Vec<Ident>,
        /// The definition when written as `output NAME = EXPR`.
        value: Option<Expr>,
    },
    /// `NAME = EXPR`: defines a declared output, or an internal signal (a wire).
    Assign {
        /// The assigned signal.
        name: Ident,
        /// Its definition.
        value: Expr,
    },
}

/// An expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What the expression is.
    pub kind: ExprKind,
    /// Where it is written (parentheses included).
    pub span: Span,
}

/// Expression forms.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A real literal, `1`, `0.5`, `1e-3`.
    Number(f64),
    /// An imaginary literal, `2j` (also `2i`): the value is the imaginary part.
    Imag(f64),
    /// A percent literal, `15%`: the value is the number before `%` (15, not 0.15).
    Percent(f64),
    /// A string literal with escapes resolved.
    Str(String),
    /// A name: a binding, an interconnect signal, or `s` (the Laplace variable).
    Name(Ident),
    /// A matrix literal `[a b; c d]`: rows separated by `;` or newlines, entries by `,` or spaces.
    Matrix(Vec<Row>),
    /// `-x` or `+x`.
    Unary {
        /// The operator.
        op: UnOp,
        /// Its operand.
        operand: Box<Expr>,
    },
    /// `lhs op rhs`.
    Binary {
        /// The operator.
        op: BinOp,
        /// Left operand.
        lhs: Box<Expr>,
        /// Right operand.
        rhs: Box<Expr>,
    },
    /// `x'`: (conjugate) transpose.
    Transpose(Box<Expr>),
    /// `f(args)`.
    Call(Box<Call>),
    /// An expression that failed to parse (already reported).
    Error,
}

/// A function call `callee(arg, …, name: arg, …)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The called function.
    pub callee: Ident,
    /// Arguments in source order.
    pub args: Vec<Arg>,
    /// Span of the parenthesised argument list.
    pub args_span: Span,
}

/// One call argument, positional (`x`) or keyword (`order: 1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Arg {
    /// The keyword, for keyword arguments.
    pub name: Option<Ident>,
    /// The value.
    pub value: Expr,
    /// The whole argument.
    pub span: Span,
}

/// One row of a matrix literal.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    /// The entries, left to right.
    pub entries: Vec<Expr>,
    /// The row's extent.
    pub span: Span,
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnOp {
    /// `-x`.
    Neg,
    /// `+x`.
    Plus,
}

/// Binary operators, lowest precedence first.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinOp {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*` (matrix / series product).
    Mul,
    /// `/` (right division).
    Div,
    /// `^` (power; right-associative).
    Pow,
}

impl BinOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Pow => "^",
        }
    }
}
