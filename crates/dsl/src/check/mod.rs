//! Semantic checks: name resolution, binding kinds, call signatures, static types and shapes.
//!
//! [`check`] walks the items of a parsed [`File`] in order and returns a [`Checked`]: every
//! diagnostic found, and a [`Program`] — the typed hand-off to the job graph — with one
//! [`BindingInfo`] per top-level name (its kind, static type, job, dependencies and span).
//!
//! Errors never cascade: an expression whose type cannot be known (after an error) gets
//! [`types::Ty::Unknown`], which every later rule accepts silently.

pub mod builtins;
pub mod calls;
pub mod resolve;
pub mod types;

use std::collections::HashMap;

use builtins::{ArgKind, BUILTINS, Builtin, builtin};
use resolve::{Global, SignalScope, did_you_mean};
use types::{Shape, Side, Ty, Type, dims_agree};

use crate::ast::{Arg, BinOp, Binding, BindingKind, Call, Expr, ExprKind, File, Ident, Item, UnOp};
use crate::diagnostic::Diagnostic;
use crate::syntax::span::Span;

/// What introduced a top-level name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A `let`/`param`/`plant`/`weight`/`delta`/`design`/`export` binding.
    Binding(BindingKind),
    /// An `interconnect` block.
    Interconnect,
}

/// One checked top-level binding (the IR handed to the job graph).
#[derive(Clone, Debug)]
pub struct BindingInfo {
    /// The bound name and where it is written.
    pub name: Ident,
    /// What kind of binding it is.
    pub role: Role,
    /// Its static type.
    pub ty: Type,
    /// The built-in job it runs (`hinfnorm`, `musyn`, …), if its value is a job call.
    pub job: Option<&'static str>,
    /// Top-level names its value refers to, in first-use order, without repeats.
    pub deps: Vec<String>,
    /// The whole item.
    pub span: Span,
}

/// The checked program: bindings in source order (duplicates and `s` left out).
#[derive(Clone, Debug, Default)]
pub struct Program {
    /// Top-level bindings in source order.
    pub bindings: Vec<BindingInfo>,
}

impl Program {
    /// Looks a binding up by name.
    pub fn get(&self, name: &str) -> Option<&BindingInfo> {
        self.bindings.iter().find(|b| b.name.name == name)
    }

    /// The bindings that are numerical jobs, in source order.
    pub fn jobs(&self) -> impl Iterator<Item = &BindingInfo> {
        self.bindings.iter().filter(|b| b.job.is_some())
    }
}

/// Result of [`check`].
#[derive(Clone, Debug)]
pub struct Checked {
    /// The typed program.
    pub program: Program,
    /// Semantic errors and warnings, in the order found.
    pub diagnostics: Vec<Diagnostic>,
}

/// Checks a parsed file. Never panics; problems are returned as diagnostics.
pub fn check(file: &File) -> Checked {
    let mut diags = Vec::new();
    let globals = resolve::collect(file, &mut diags);
    let mut c = Checker { diags, globals, current: 0, signals: None, deps: Vec::new() };
    let mut bindings = Vec::new();
    for (index, item) in file.items.iter().enumerate() {
        c.current = index;
        c.deps.clear();
        let (ty, role, job) = match item {
            Item::Binding(b) => {
                let ty = c.expr(&b.value);
                c.binding_kind(b, &ty);
                (ty, Role::Binding(b.kind), job_of(&b.value))
            }
            Item::Interconnect(ic) => (c.interconnect(ic), Role::Interconnect, None),
        };
        let name = item.name();
        let konst = match item {
            Item::Binding(b) if ty.ty.is_real_scalar() && !ty.uncertain => c.konst(&b.value),
            _ => None,
        };
        let Some(g) = c.globals.get_mut(&name.name).filter(|g| g.index == index) else {
            continue; // a duplicate or reserved name, already reported
        };
        g.ty = ty.clone();
        g.konst = konst;
        let mut deps: Vec<String> = Vec::new();
        for d in c.deps.drain(..) {
            if !deps.contains(&d) {
                deps.push(d);
            }
        }
        bindings.push(BindingInfo { name: name.clone(), role, ty, job, deps, span: item.span() });
    }
    Checked { program: Program { bindings }, diagnostics: c.diags }
}

/// The job a binding's value runs, when it is a call of a job built-in.
fn job_of(e: &Expr) -> Option<&'static str> {
    match &e.kind {
        ExprKind::Call(c) => builtin(&c.callee.name).filter(|b| b.job).map(|b| b.name),
        _ => None,
    }
}

/// The checker state while walking a file.
pub(crate) struct Checker {
    pub(crate) diags: Vec<Diagnostic>,
    pub(crate) globals: HashMap<String, Global>,
    /// Index of the item being checked: only earlier globals are visible.
    pub(crate) current: usize,
    /// The signal scope inside an `interconnect` body.
    pub(crate) signals: Option<SignalScope>,
    /// Globals referenced by the current item.
    pub(crate) deps: Vec<String>,
}

/// A checked call argument.
struct ArgVal<'a> {
    ty: Type,
    konst: Option<f64>,
    arg: &'a Arg,
}

impl Checker {
    fn err(&mut self, span: Span, msg: impl Into<String>) {
        self.diags.push(Diagnostic::error(span, msg));
    }

    /// Value of a constant real expression (numbers, operators, constant `let`s).
    pub(crate) fn konst(&self, e: &Expr) -> Option<f64> {
        let v = match &e.kind {
            ExprKind::Number(v) => *v,
            ExprKind::Unary { op, operand } => {
                let v = self.konst(operand)?;
                if *op == UnOp::Neg { -v } else { v }
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let (a, b) = (self.konst(lhs)?, self.konst(rhs)?);
                match op {
                    BinOp::Add => a + b,
                    BinOp::Sub => a - b,
                    BinOp::Mul => a * b,
                    BinOp::Div => a / b,
                    BinOp::Pow => a.powf(b),
                }
            }
            ExprKind::Name(id) if self.signals.is_none() => {
                self.globals.get(&id.name).filter(|g| g.index < self.current)?.konst?
            }
            _ => return None,
        };
        v.is_finite().then_some(v)
    }

    /// The type of an expression, reporting problems.
    pub(crate) fn expr(&mut self, e: &Expr) -> Type {
        match &e.kind {
            ExprKind::Number(_) => Type::of(Ty::REAL),
            ExprKind::Imag(_) => Type::of(Ty::Num { shape: Shape::SCALAR, complex: true }),
            ExprKind::Percent(_) => Type::of(Ty::Percent),
            ExprKind::Str(_) => Type::of(Ty::Str),
            ExprKind::Error => Type::UNKNOWN,
            ExprKind::Name(id) => self.name(id),
            ExprKind::Matrix(rows) => {
                let types: Vec<Vec<Type>> =
                    rows.iter().map(|r| r.entries.iter().map(|x| self.expr(x)).collect()).collect();
                match types::matrix(&types) {
                    Ok(t) => t,
                    Err((i, j, msg, hint)) => {
                        let span = match j {
                            Some(j) => rows[i].entries[j].span,
                            None => rows[i].span,
                        };
                        let mut d = Diagnostic::error(span, msg);
                        if j.is_none() && i > 0 {
                            d = d.with_label(rows[0].span, "row 1");
                        }
                        if let Some(h) = hint {
                            d = d.with_hint(h);
                        }
                        self.diags.push(d);
                        Type::UNKNOWN
                    }
                }
            }
            ExprKind::Unary { operand, .. } => {
                let t = self.expr(operand);
                if let Some((m, h)) = types::operand_error(&t.ty) {
                    let mut d = Diagnostic::error(operand.span, m);
                    if let Some(h) = h {
                        d = d.with_hint(h);
                    }
                    self.diags.push(d);
                    return Type::UNKNOWN;
                }
                t
            }
            ExprKind::Transpose(inner) => {
                let t = self.expr(inner);
                match t.ty {
                    Ty::Num { shape, complex } => {
                        Type { ty: Ty::Num { shape: shape.transposed(), complex }, ..t }
                    }
                    Ty::System(shape) => Type { ty: Ty::System(shape.transposed()), ..t },
                    Ty::Unknown => t,
                    ref other => {
                        let m = format!("cannot transpose {}", other.describe());
                        self.err(inner.span, m);
                        Type::UNKNOWN
                    }
                }
            }
            ExprKind::Binary { op, lhs, rhs } => {
                let l = self.expr(lhs);
                let r = self.expr(rhs);
                let exp = if *op == BinOp::Pow { self.konst(rhs) } else { None };
                match types::binary(*op, &l, &r, exp) {
                    Ok(t) => t,
                    Err(te) => {
                        let span = match te.side {
                            Side::Left => lhs.span,
                            Side::Right => rhs.span,
                            Side::Both => e.span,
                        };
                        let mut d = Diagnostic::error(span, te.message);
                        if te.side == Side::Both {
                            d = d
                                .with_label(lhs.span, l.ty.describe())
                                .with_label(rhs.span, r.ty.describe());
                        }
                        if let Some(h) = te.hint {
                            d = d.with_hint(h);
                        }
                        self.diags.push(d);
                        Type::UNKNOWN
                    }
                }
            }
            ExprKind::Call(call) => self.call(call),
        }
    }

    /// Checks a call: the function exists, arguments match its parameters, argument kinds,
    /// and function-specific size rules. Returns the result type.
    fn call(&mut self, call: &Call) -> Type {
        let name = &call.callee.name;
        let Some(b) = builtin(name) else {
            let mut d = match self.globals.get(name).filter(|g| g.index < self.current) {
                Some(g) => {
                    Diagnostic::error(call.callee.span, format!("`{name}` is not a function"))
                        .with_label(g.span, format!("`{name}` is a `{}` binding", g.keyword))
                        .with_hint("use `*` to apply a system: `G * u`")
                }
                None => Diagnostic::error(call.callee.span, format!("unknown function `{name}`")),
            };
            if let Some(best) = did_you_mean(name, BUILTINS.iter().map(|b| b.name)) {
                d = d.with_hint(format!("did you mean `{best}`?"));
            }
            self.diags.push(d);
            for a in &call.args {
                self.expr(&a.value);
            }
            return Type::UNKNOWN;
        };
        let mut slots: Vec<Option<ArgVal<'_>>> = (0..b.params.len()).map(|_| None).collect();
        let mut ok = true;
        let mut seen_keyword: Option<Span> = None;
        let mut next_positional = 0usize;
        for arg in &call.args {
            let ty = self.expr(&arg.value);
            let konst = self.konst(&arg.value);
            let val = ArgVal { ty, konst, arg };
            let slot = match &arg.name {
                Some(kw) => {
                    seen_keyword.get_or_insert(kw.span);
                    match b.params.iter().position(|p| p.name == kw.name) {
                        Some(i) => i,
                        None => {
                            let mut d = Diagnostic::error(
                                kw.span,
                                format!("`{}` has no argument named `{}`", b.name, kw.name),
                            );
                            if let Some(best) =
                                did_you_mean(&kw.name, b.params.iter().map(|p| p.name))
                            {
                                d = d.with_hint(format!("did you mean `{best}`?"));
                            }
                            d = d.with_hint(format!("signature: {}", b.signature()));
                            self.diags.push(d);
                            ok = false;
                            continue;
                        }
                    }
                }
                None => {
                    if let Some(kw) = seen_keyword {
                        self.diags.push(
                            Diagnostic::error(
                                arg.span,
                                "positional argument after keyword arguments",
                            )
                            .with_label(kw, "first keyword argument")
                            .with_hint(format!("signature: {}", b.signature())),
                        );
                        ok = false;
                        continue;
                    }
                    while next_positional < b.params.len() && b.params[next_positional].keyword_only
                    {
                        next_positional += 1;
                    }
                    if next_positional >= b.params.len() {
                        let max = b.params.iter().filter(|p| !p.keyword_only).count();
                        let given = call.args.iter().filter(|a| a.name.is_none()).count();
                        self.diags.push(
                            Diagnostic::error(
                                arg.span,
                                format!(
                                    "`{}` takes at most {max} positional argument{}, but {given} were given",
                                    b.name,
                                    if max == 1 { "" } else { "s" }
                                ),
                            )
                            .with_hint(format!("signature: {}", b.signature())),
                        );
                        ok = false;
                        break;
                    }
                    next_positional += 1;
                    next_positional - 1
                }
            };
            if let Some(prev) = &slots[slot] {
                self.diags.push(
                    Diagnostic::error(
                        arg.span,
                        format!("argument `{}` given twice", b.params[slot].name),
                    )
                    .with_label(prev.arg.span, "first given here"),
                );
                ok = false;
                continue;
            }
            if !self.arg_kind(b, slot, &val) {
                ok = false;
            }
            slots[slot] = Some(val);
        }
        let missing: Vec<&str> = b
            .params
            .iter()
            .zip(&slots)
            .filter(|(p, s)| p.required && s.is_none())
            .map(|(p, _)| p.name)
            .collect();
        if !missing.is_empty() && ok {
            let list: Vec<String> = missing.iter().map(|m| format!("`{m}`")).collect();
            self.diags.push(
                Diagnostic::error(
                    call.callee.span.join(call.args_span),
                    format!(
                        "`{}` is missing argument{} {}",
                        b.name,
                        if missing.len() == 1 { "" } else { "s" },
                        list.join(", ")
                    ),
                )
                .with_hint(format!("signature: {}", b.signature())),
            );
            ok = false;
        }
        if !ok {
            return Type::UNKNOWN;
        }
        self.call_rules(b, call, &slots)
    }

    /// Checks one argument against its parameter's kind.
    fn arg_kind(&mut self, b: &Builtin, slot: usize, v: &ArgVal<'_>) -> bool {
        let p = &b.params[slot];
        let t = &v.ty.ty;
        if t.is_unknown() {
            return true;
        }
        let is_num = matches!(t, Ty::Num { .. });
        let accepted = match p.kind {
            ArgKind::Real | ArgKind::PosInt => t.is_real_scalar() && !v.ty.uncertain,
            ArgKind::RealMatrix => matches!(t, Ty::Num { complex: false, .. }) && !v.ty.uncertain,
            ArgKind::Matrix => is_num,
            ArgKind::System => is_num || matches!(t, Ty::System(_)),
            ArgKind::Plant => matches!(t, Ty::System(_) | Ty::Interconnect { .. }),
            ArgKind::AnyPlant => is_num || matches!(t, Ty::System(_) | Ty::Interconnect { .. }),
            ArgKind::MatrixOrSystem => is_num || matches!(t, Ty::System(_)),
            ArgKind::Str => matches!(t, Ty::Str),
            ArgKind::Blocks => matches!(t, Ty::Blocks(_) | Ty::Block(_)),
            ArgKind::Percent => matches!(t, Ty::Percent) || t.is_real_scalar(),
            ArgKind::PercentList => matches!(t, Ty::PercentList | Ty::Percent),
            ArgKind::Bool => matches!(t, Ty::Bool),
            ArgKind::StrList => matches!(t, Ty::StrList | Ty::Str),
            ArgKind::Grid | ArgKind::RealList => {
                matches!(t, Ty::Num { complex: false, .. }) && !v.ty.uncertain
            }
            ArgKind::FitOrder => (t.is_real_scalar() && !v.ty.uncertain) || matches!(t, Ty::Str),
            ArgKind::Input => {
                matches!(t, Ty::Waveform | Ty::Waveforms(_))
                    || (matches!(t, Ty::Num { complex: false, .. }) && !v.ty.uncertain)
            }
        };
        let span = v.arg.value.span;
        if !accepted {
            let found = if v.ty.uncertain && is_num {
                "an uncertain value".to_owned()
            } else {
                t.describe()
            };
            let mut d = Diagnostic::error(
                span,
                format!(
                    "`{}` argument `{}` must be {}, found {found}",
                    b.name,
                    p.name,
                    p.kind.describe()
                ),
            );
            if matches!(t, Ty::Percent | Ty::PercentList) {
                d = d.with_hint("percent literals are only allowed as `perturb:` entries and `percent:` arguments");
            } else if matches!(t, Ty::Interconnect { .. }) {
                d = d.with_hint(
                    "an interconnect can only be passed to `hinfsyn`, `h2syn` or `musyn`",
                );
            }
            self.diags.push(d);
            return false;
        }
        if p.kind == ArgKind::PosInt
            && let Some(k) = v.konst
            && (k.fract() != 0.0 || k < 1.0)
        {
            self.err(span, format!("`{}` must be a positive integer, found {k}", p.name));
            return false;
        }
        self.arg_values(b, p, v)
    }

    /// Constant values of a list literal `[a, b, c]` (or of one constant), when all known.
    fn konst_list(&self, e: &Expr) -> Option<Vec<f64>> {
        match &e.kind {
            ExprKind::Matrix(rows) => rows
                .iter()
                .flat_map(|r| &r.entries)
                .map(|x| self.konst(x))
                .collect::<Option<Vec<f64>>>(),
            _ => self.konst(e).map(|k| vec![k]),
        }
    }

    /// Value rules of the list-like kinds (grids, real lists, fit orders), when the values
    /// are known statically.
    fn arg_values(&mut self, b: &Builtin, p: &builtins::Param, v: &ArgVal<'_>) -> bool {
        let span = v.arg.value.span;
        let shape = v.ty.ty.shape();
        let is_vector =
            |s: Shape| matches!(s.rows, Some(1) | None) || matches!(s.cols, Some(1) | None);
        match p.kind {
            ArgKind::Grid => {
                let count = shape.and_then(|s| s.rows.zip(s.cols)).map(|(r, c)| r * c);
                if count.is_some_and(|n| n != 3) || shape.is_some_and(|s| !is_vector(s)) {
                    let found = v.ty.ty.describe();
                    self.diags.push(
                        Diagnostic::error(
                            span,
                            format!("`{}` argument `{}` must be a grid `[min, max, points]`, found {found}", b.name, p.name),
                        )
                        .with_hint("e.g. `omega: [1e-3, 1e3, 61]`: 61 points from 10⁻³ to 10³ rad/s, logarithmically spaced"),
                    );
                    return false;
                }
                if let Some(g) = self.konst_list(&v.arg.value)
                    && let [lo, hi, n] = g[..]
                {
                    let msg = if lo <= 0.0 || lo.is_nan() {
                        Some(format!("the grid's lowest frequency must be positive, found {lo}"))
                    } else if hi <= lo || hi.is_nan() {
                        Some(format!(
                            "the grid's highest frequency {hi} must exceed its lowest, {lo}"
                        ))
                    } else if n.fract() != 0.0 || n < 2.0 || n > crate::tol::GRID_MAX_POINTS as f64
                    {
                        Some(format!(
                            "the grid's point count must be an integer from 2 to {}, found {n}",
                            crate::tol::GRID_MAX_POINTS
                        ))
                    } else {
                        None
                    };
                    if let Some(m) = msg {
                        self.diags.push(Diagnostic::error(span, m).with_hint(
                            "a grid is `[min, max, points]` in rad/s, e.g. `[1e-3, 1e3, 61]`",
                        ));
                        return false;
                    }
                }
            }
            ArgKind::RealList => {
                if shape.is_some_and(|s| !is_vector(s)) {
                    let found = v.ty.ty.describe();
                    self.err(
                        span,
                        format!(
                            "`{}` argument `{}` must be a list (one row), found {found}",
                            b.name, p.name
                        ),
                    );
                    return false;
                }
                if shape.is_some_and(|s| s.rows == Some(0) || s.cols == Some(0)) {
                    self.err(span, format!("`{}` argument `{}` must not be empty", b.name, p.name));
                    return false;
                }
            }
            ArgKind::FitOrder => {
                if let ExprKind::Str(text) = &v.arg.value.kind {
                    if text != "auto" {
                        self.diags.push(
                            Diagnostic::error(span, format!("`{}` must be an integer or \"auto\", found \"{text}\"", p.name))
                                .with_hint("`\"auto\"` picks the smallest acceptable order of each D-scale fit"),
                        );
                        return false;
                    }
                } else if let Some(k) = v.konst
                    && (k.fract() != 0.0 || k < 0.0 || k > dscale::tol::FIT_MAX_ORDER as f64)
                {
                    self.err(
                        span,
                        format!(
                            "`{}` must be an integer from 0 to {}, found {k}",
                            p.name,
                            dscale::tol::FIT_MAX_ORDER
                        ),
                    );
                    return false;
                }
            }
            _ => {}
        }
        true
    }

    /// Function-specific rules (sizes, consistency of options) and the result type.
    fn call_rules(&mut self, b: &Builtin, call: &Call, a: &[Option<ArgVal<'_>>]) -> Type {
        let shape = |i: usize| a.get(i).and_then(|v| v.as_ref()).and_then(|v| v.ty.ty.shape());
        let konst = |i: usize| a.get(i).and_then(|v| v.as_ref()).and_then(|v| v.konst);
        let given = |i: usize| a.get(i).is_some_and(Option::is_some);
        let span = |i: usize| {
            a.get(i).and_then(|v| v.as_ref()).map_or(call.args_span, |v| v.arg.value.span)
        };
        let uncertain = a.iter().flatten().any(|v| v.ty.uncertain);
        let int = |i: usize| {
            konst(i).and_then(|k| (k >= 0.0 && k <= f64::from(u32::MAX)).then_some(k as u32))
        };
        let ty = match b.name {
            "ss" => {
                let n = self.square(b, "a", shape(0), span(0));
                let (sb, sc, sd) = (shape(1), shape(2), shape(3));
                if let (Some(n), Some(sb)) = (n, sb)
                    && !dims_agree(Some(n), sb.rows)
                {
                    self.size_err(
                        span(1),
                        format!("B has {} rows but A is {n}×{n}", sb.rows.unwrap_or(0)),
                        "B needs one row per state",
                    );
                }
                if let (Some(n), Some(sc)) = (n, sc)
                    && !dims_agree(Some(n), sc.cols)
                {
                    self.size_err(
                        span(2),
                        format!("C has {} columns but A is {n}×{n}", sc.cols.unwrap_or(0)),
                        "C needs one column per state",
                    );
                }
                let (p, m) = (sc.and_then(|s| s.rows), sb.and_then(|s| s.cols));
                if let Some(sd) = sd {
                    let zero_scalar = sd.is_scalar() && konst(3) == Some(0.0);
                    if !zero_scalar && (!dims_agree(sd.rows, p) || !dims_agree(sd.cols, m)) {
                        let want = Shape { rows: p, cols: m };
                        self.size_err(span(3), format!("D is {sd} but C and B make it {want}"), "D has one row per output (rows of C) and one column per input (columns of B); a scalar 0 means all zeros");
                    }
                }
                Ty::System(Shape { rows: p, cols: m })
            }
            "tf" => {
                for i in 0..2 {
                    if let Some(s) = shape(i)
                        && (!dims_agree(s.rows, Some(1)) || !dims_agree(s.cols, Some(1)))
                    {
                        let which = if i == 0 { "numerator" } else { "denominator" };
                        self.err(
                            span(i),
                            format!("the {which} of `tf` must be a scalar polynomial, found {s}"),
                        );
                    }
                }
                Ty::System(Shape::SCALAR)
            }
            "eye" | "zeros" | "ones" => {
                let r = int(0);
                let c = if given(1) { int(1) } else { r };
                Ty::real(Shape { rows: r, cols: c })
            }
            "load" => {
                let path = match a.first().and_then(|v| v.as_ref()).map(|v| &v.arg.value.kind) {
                    Some(ExprKind::Str(p)) => Some(p.clone()),
                    _ => None,
                };
                if let Some(p) = path {
                    let lower = p.to_ascii_lowercase();
                    if lower.ends_with(".mat") {
                        if !given(1) {
                            self.diags.push(
                                Diagnostic::error(
                                    span(0),
                                    "loading a .mat file needs the variable name",
                                )
                                .with_hint(format!("write `load(\"{p}\", \"A\")`")),
                            );
                        }
                    } else if lower.ends_with(".csv") {
                        if given(1) {
                            self.err(span(1), "a variable name only applies to .mat files");
                        }
                    } else {
                        self.diags.push(
                            Diagnostic::error(
                                span(0),
                                format!(
                                    "cannot load `{p}`: only .csv and .mat files are supported"
                                ),
                            )
                            .with_hint("CSV: one matrix row per line, comma-separated"),
                        );
                    }
                }
                Ty::real(Shape::UNKNOWN)
            }
            "hinfnorm" | "h2norm" => Ty::REAL,
            "hsvd" => Ty::real(Shape { rows: None, cols: Some(1) }),
            "care" | "dare" => {
                let n = self.square(b, "a", shape(0), span(0));
                let sb = shape(1);
                if let (Some(n), Some(sb)) = (n, sb)
                    && !dims_agree(Some(n), sb.rows)
                {
                    self.size_err(
                        span(1),
                        format!("B has {} rows but A is {n}×{n}", sb.rows.unwrap_or(0)),
                        "B needs one row per state",
                    );
                }
                if let (Some(n), Some(sq)) = (n, shape(2))
                    && (!dims_agree(sq.rows, Some(n)) || !dims_agree(sq.cols, Some(n)))
                {
                    self.size_err(
                        span(2),
                        format!("Q is {sq} but A is {n}×{n}"),
                        "Q must be n×n like A",
                    );
                }
                if let (Some(m), Some(sr)) = (sb.and_then(|s| s.cols), shape(3))
                    && (!dims_agree(sr.rows, Some(m)) || !dims_agree(sr.cols, Some(m)))
                {
                    self.size_err(
                        span(3),
                        format!("R is {sr} but B has {m} column{}", if m == 1 { "" } else { "s" }),
                        "R must be m×m where m is the number of columns of B",
                    );
                }
                Ty::Result(if b.name == "care" {
                    "Riccati solution"
                } else {
                    "discrete Riccati solution"
                })
            }
            "lyap" => {
                let n = self.square(b, "a", shape(0), span(0));
                if let (Some(n), Some(sq)) = (n, shape(1))
                    && (!dims_agree(sq.rows, Some(n)) || !dims_agree(sq.cols, Some(n)))
                {
                    self.size_err(
                        span(1),
                        format!("Q is {sq} but A is {n}×{n}"),
                        "Q must be n×n like A",
                    );
                }
                Ty::Result("Lyapunov solution")
            }
            "lqr" => {
                self.square(b, "q", shape(1), span(1));
                self.square(b, "r", shape(2), span(2));
                if let (Some(sys), Some(sr)) = (shape(0), shape(2))
                    && !dims_agree(sys.cols, sr.rows)
                {
                    self.size_err(
                        span(2),
                        format!("R is {sr} but the system has {} input(s)", sys.cols.unwrap_or(0)),
                        "R must be m×m for m inputs",
                    );
                }
                Ty::Result("LQR solution")
            }
            "mussv" => {
                let sm = shape(0);
                let blocks = a.get(1).and_then(|v| v.as_ref()).map(|v| match v.ty.ty {
                    Ty::Block(s) | Ty::Blocks(s) => s,
                    _ => Shape::UNKNOWN,
                });
                if let (Some(sm), Some(delta)) = (sm, blocks) {
                    // Δ is (Σ rows)×(Σ cols); the loop MΔ needs M to be (Σ cols)×(Σ rows).
                    let want = delta.transposed();
                    if !dims_agree(sm.rows, want.rows) || !dims_agree(sm.cols, want.cols) {
                        self.diags.push(
                            Diagnostic::error(
                                span(0),
                                format!("M is {sm} but the block structure needs {want}"),
                            )
                            .with_label(span(1), format!("Δ is {delta}"))
                            .with_hint("M must be (Σ block columns)×(Σ block rows)"),
                        );
                    }
                }
                Ty::Result("μ bounds")
            }
            "full" => Ty::Block(Shape { rows: int(0), cols: int(1) }),
            "rep" | "real" => Ty::Block(Shape { rows: int(0), cols: int(0) }),
            "balred" | "hankelmr" => {
                if uncertain {
                    self.diags.push(
                        Diagnostic::error(
                            span(0),
                            format!("`{}` needs a system without uncertain parameters", b.name),
                        )
                        .with_hint("reduce the nominal system or a designed controller"),
                    );
                }
                Ty::System(shape(0).unwrap_or(Shape::UNKNOWN))
            }
            "feedback" => {
                let s1 = shape(0).unwrap_or(Shape::UNKNOWN);
                if let Some(s2) = shape(1) {
                    let want = s1.transposed();
                    if !s2.is_scalar()
                        && (!dims_agree(s2.rows, want.rows) || !dims_agree(s2.cols, want.cols))
                    {
                        self.size_err(
                            span(1),
                            format!(
                                "the feedback path is {s2} but `sys` is {s1}, so it must be {want}"
                            ),
                            "the feedback path maps the outputs of `sys` back to its inputs",
                        );
                    }
                }
                if let Some(sign) = konst(2)
                    && sign != 1.0
                    && sign != -1.0
                {
                    self.err(span(2), format!("`sign` must be 1 or -1, found {sign}"));
                }
                return Type { ty: Ty::System(s1), uncertain };
            }
            "ureal" | "ucomplex" => {
                let (a1, a2) = if b.name == "ureal" { (1, 2) } else { (2, 1) };
                let names = (b.params[a1].name, b.params[a2].name);
                match (given(a1), given(a2)) {
                    (false, false) => {
                        self.diags.push(
                            Diagnostic::error(
                                call.callee.span.join(call.args_span),
                                format!("`{}` needs the size of its range", b.name),
                            )
                            .with_hint(format!("add `{}: …` or `{}: …`", names.0, names.1)),
                        );
                    }
                    (true, true) => {
                        self.err(
                            span(a2),
                            format!("give either `{}` or `{}`, not both", names.0, names.1),
                        );
                    }
                    _ => {}
                }
                for i in [1, 2] {
                    if let Some(k) = konst(i)
                        && k <= 0.0
                    {
                        self.err(
                            span(i),
                            format!("`{}` must be positive, found {k}", b.params[i].name),
                        );
                    }
                }
                if let Some(v) = a.get(1).and_then(|v| v.as_ref()).filter(|_| b.name == "ureal")
                    && let ExprKind::Percent(p) = v.arg.value.kind
                    && p <= 0.0
                {
                    self.err(span(1), format!("`percent` must be positive, found {p}%"));
                }
                let complex = b.name == "ucomplex";
                return Type { ty: Ty::Num { shape: Shape::SCALAR, complex }, uncertain: true };
            }
            "ultidyn" => {
                if let Some(k) = konst(2)
                    && k <= 0.0
                {
                    self.err(span(2), format!("`bound` must be positive, found {k}"));
                }
                return Type {
                    ty: Ty::System(Shape { rows: int(0), cols: int(1) }),
                    uncertain: true,
                };
            }
            "makeweight" => {
                let (dc, wc, hf) = (konst(0), konst(1), konst(2));
                for (i, v) in [(0, dc), (1, wc), (2, hf)] {
                    if let Some(v) = v
                        && v <= 0.0
                    {
                        self.err(
                            span(i),
                            format!("`{}` must be positive, found {v}", b.params[i].name),
                        );
                        return Type::UNKNOWN;
                    }
                }
                if let (Some(dc), Some(hf)) = (dc, hf)
                    && !((dc < 1.0 && hf > 1.0) || (dc > 1.0 && hf < 1.0))
                {
                    self.diags.push(
                            Diagnostic::error(span(0).join(span(2)), format!("`makeweight` needs `dc` and `hf` on opposite sides of 1, found dc = {dc}, hf = {hf}"))
                                .with_hint("the weight's gain crosses 1 at `crossover`: e.g. dc: 100, crossover: 1, hf: 0.5"),
                        );
                }
                Ty::System(Shape::SCALAR)
            }
            "hinfsyn" | "h2syn" | "musyn" => {
                if let Some(sp) = shape(0) {
                    for (i, dim, what) in [(1, sp.rows, "outputs"), (2, sp.cols, "inputs")] {
                        if let (Some(k), Some(d)) = (int(i), dim)
                            && k >= d
                        {
                            self.size_err(span(i), format!("`{}` = {k} but the plant has only {d} {what}", b.params[i].name), "the generalized plant also needs performance signals beyond the measurement and control channels");
                        }
                    }
                }
                if b.name == "musyn" {
                    self.musyn_rules(b, a);
                }
                if b.name == "musyn" && !uncertain {
                    self.diags.push(
                        Diagnostic::warning(
                            span(0),
                            "`musyn` on a plant without uncertain parameters",
                        )
                        .with_hint("without uncertainty μ-synthesis reduces to `hinfsyn`"),
                    );
                }
                return Type::of(Ty::System(Shape { rows: int(2), cols: int(1) }));
            }
            "robstab" => {
                if !uncertain {
                    self.diags.push(
                        Diagnostic::warning(
                            span(0),
                            "`robstab` of a system without uncertain parameters",
                        )
                        .with_hint("build the system from `param`s (ureal) or `delta`s (ultidyn)"),
                    );
                }
                return Type::of(Ty::Result("robust stability result"));
            }
            "step" | "lsim" => return self.time_rules(b, call, a),
            "robperf" => {
                if !uncertain {
                    self.diags.push(
                        Diagnostic::warning(
                            span(0),
                            "`robperf` of a system without uncertain parameters",
                        )
                        .with_hint("build the system from `param`s (ureal) or `delta`s (ultidyn)"),
                    );
                }
                return Type::of(Ty::Result("robust performance result"));
            }
            "poles" => {
                return Type::of(Ty::Num {
                    shape: Shape { rows: None, cols: Some(1) },
                    complex: true,
                });
            }
            "square" | "triangle" | "sine" | "multisine" | "pulses" | "constant" => {
                self.signal_rules(b, call, a);
                return Type::of(Ty::Waveform);
            }
            "pid" => {
                let (kd, tf) = (konst(2), konst(3));
                if !given(0) && !given(1) && !given(2) {
                    self.diags.push(
                        Diagnostic::error(
                            call.callee.span.join(call.args_span),
                            "`pid` needs at least one of `kp`, `ki`, `kd`",
                        )
                        .with_hint("e.g. `pid(kp: 2, ki: 0.5)`"),
                    );
                }
                if let Some(t) = tf
                    && t <= 0.0
                {
                    self.err(span(3), format!("`tf` must be positive, found {t}"));
                }
                if given(2) && kd != Some(0.0) && !given(3) {
                    self.diags.push(
                        Diagnostic::error(
                            span(2),
                            "a derivative term needs the filter time constant `tf`",
                        )
                        .with_hint("Kd·s/(tf·s + 1) is proper only with tf > 0, e.g. `tf: 0.01`"),
                    );
                }
                Ty::System(Shape::SCALAR)
            }
            "lft" => {
                let sk = shape(1);
                let plant = a.first().and_then(|v| v.as_ref()).map(|v| v.ty.ty.clone());
                let sp = match plant {
                    Some(Ty::System(s)) => Some(s),
                    Some(Ty::Num { shape, .. }) => Some(shape),
                    _ => None,
                };
                let nmeas = if given(2) { int(2) } else { sk.and_then(|s| s.cols) };
                let ncon = if given(3) { int(3) } else { sk.and_then(|s| s.rows) };
                if let Some(sk) = sk
                    && (!dims_agree(sk.rows, ncon) || !dims_agree(sk.cols, nmeas))
                {
                    let want = Shape { rows: ncon, cols: nmeas };
                    self.size_err(span(1), format!("the controller is {sk} but `ncon` × `nmeas` is {want}"), "K maps the nmeas measurements (last outputs of P) to the ncon controls (last inputs of P)");
                }
                let mut rows = None;
                let mut cols = None;
                if let Some(sp) = sp {
                    for (dim, k, what, i) in
                        [(sp.rows, nmeas, "outputs", 2), (sp.cols, ncon, "inputs", 3)]
                    {
                        if let (Some(d), Some(k)) = (dim, k)
                            && k >= d
                        {
                            let at = if given(i) { span(i) } else { span(1) };
                            self.size_err(at, format!("the plant has {d} {what}, so it cannot close {k} of them with the controller"), "`lft(P, K)` keeps the first outputs and inputs of P as the closed loop's");
                        }
                    }
                    rows = sp.rows.zip(nmeas).and_then(|(d, k)| d.checked_sub(k));
                    cols = sp.cols.zip(ncon).and_then(|(d, k)| d.checked_sub(k));
                }
                Ty::System(Shape { rows, cols })
            }
            "codegen" => {
                self.codegen_rules(b, call, a);
                if uncertain {
                    self.diags.push(
                        Diagnostic::error(
                            span(0),
                            "`codegen` needs a controller without uncertain parameters",
                        )
                        .with_hint("export a designed controller (`design K = …`)"),
                    );
                }
                return Type::of(Ty::System(shape(0).unwrap_or(Shape::UNKNOWN)));
            }
            _ => Ty::Unknown,
        };
        let uncertain = uncertain && !b.job;
        Type { ty, uncertain }
    }

    /// Checks that a matrix argument is square; returns its order when known.
    fn square(&mut self, b: &Builtin, what: &str, s: Option<Shape>, span: Span) -> Option<u32> {
        let s = s?;
        if !s.maybe_square() {
            self.err(span, format!("`{}` argument `{what}` must be square, found {s}", b.name));
            return None;
        }
        s.rows.or(s.cols)
    }

    fn size_err(&mut self, span: Span, msg: String, hint: &str) {
        self.diags.push(Diagnostic::error(span, msg).with_hint(hint));
    }

    /// What the binding keyword demands of the value.
    fn binding_kind(&mut self, b: &Binding, t: &Type) {
        let ty = &t.ty;
        if ty.is_unknown() {
            return;
        }
        let kw = b.kind.keyword();
        let name = &b.name.name;
        let callee = match &b.value.kind {
            ExprKind::Call(c) => Some(c.callee.name.as_str()),
            _ => None,
        };
        let bad = |what: &str| {
            Diagnostic::error(
                b.value.span,
                format!("`{kw} {name}` must be {what}, found {}", ty.describe()),
            )
            .with_label(b.kind_span, format!("declared as `{kw}`"))
        };
        if b.kind != BindingKind::Export && callee == Some("codegen") {
            self.diags.push(
                Diagnostic::error(b.value.span, format!("`codegen` must be bound with `export`, not `{kw}`"))
                    .with_label(b.kind_span, format!("declared as `{kw}`"))
                    .with_hint(format!("write `export {name} = codegen(…)`: the generated files are named after the binding")),
            );
            return;
        }
        match b.kind {
            BindingKind::Export => {
                if callee != Some("codegen") {
                    let d = Diagnostic::error(
                        b.value.span,
                        format!(
                            "`export {name}` must be computed by `codegen`, found {}",
                            ty.describe()
                        ),
                    )
                    .with_label(b.kind_span, "declared as `export`")
                    .with_hint(format!(
                        "e.g. `export {name} = codegen(K, ts: 0.001, method: \"tustin\")`"
                    ));
                    self.diags.push(d);
                } else if let ExprKind::Call(c) = &b.value.kind
                    && !c.args.iter().any(|a| a.name.as_ref().is_some_and(|n| n.name == "name"))
                    && let Err(e) = export::check_identifier(name)
                {
                    self.diags.push(
                        Diagnostic::error(
                            b.name.span,
                            format!("the binding name prefixes the generated code: {e}"),
                        )
                        .with_hint("rename the binding or give `name: \"ident\"`"),
                    );
                }
            }
            BindingKind::Let => {}
            BindingKind::Param => {
                if !matches!(ty, Ty::Num { shape, .. } if shape.is_scalar()) {
                    let d = bad("a scalar parameter")
                        .with_hint("for example `param a = ureal(nominal: 1, percent: 10)`");
                    self.diags.push(d);
                }
            }
            BindingKind::Plant | BindingKind::Weight => {
                if !matches!(ty, Ty::System(_) | Ty::Num { .. }) {
                    let d = bad("a system or a constant gain");
                    self.diags.push(d);
                } else if b.kind == BindingKind::Weight && t.uncertain {
                    self.diags.push(
                        Diagnostic::error(
                            b.value.span,
                            format!("weight `{name}` depends on uncertain parameters"),
                        )
                        .with_hint(
                            "weights are fixed design choices; use `plant` for uncertain systems",
                        ),
                    );
                }
            }
            BindingKind::Delta => {
                if !matches!(callee, Some("ultidyn" | "ucomplex" | "ureal")) {
                    let d = bad("an uncertainty atom")
                        .with_hint("for example `delta D = ultidyn(1, 1)`");
                    self.diags.push(d);
                }
            }
            BindingKind::Design => match callee {
                Some("hinfsyn" | "h2syn" | "musyn") => {}
                Some("balred" | "hankelmr") => {
                    if let ExprKind::Call(c) = &b.value.kind {
                        let target =
                            c.args.iter().find(|a| a.name.as_ref().is_none_or(|n| n.name == "sys"));
                        if let Some(Arg { value: Expr { kind: ExprKind::Name(id), span }, .. }) =
                            target
                            && let Some(g) =
                                self.globals.get(&id.name).filter(|g| g.keyword != "design")
                        {
                            let d = Diagnostic::error(
                                *span,
                                format!(
                                    "`design {name}` reduces `{}`, which is not a design",
                                    id.name
                                ),
                            )
                            .with_label(
                                g.span,
                                format!("`{}` is a `{}` binding", id.name, g.keyword),
                            )
                            .with_hint(format!("use `let {name} = …` to reduce a plant"));
                            self.diags.push(d);
                        }
                    }
                }
                _ => {
                    let d = Diagnostic::error(
                        b.value.span,
                        format!("`design {name}` must be computed by `hinfsyn`, `h2syn` or `musyn`, or reduce a design with `balred`/`hankelmr`"),
                    )
                    .with_label(b.kind_span, "declared as `design`")
                    .with_hint(format!("use `let {name} = …` for other values"));
                    self.diags.push(d);
                }
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diags(src: &str) -> Vec<String> {
        let a = crate::analyze(src);
        a.diagnostics.iter().map(|d| d.message.clone()).collect()
    }

    #[test]
    fn program_records_types_jobs_and_deps() {
        let a = crate::analyze(
            "let A = [0 1; -2 -3]\nlet G = ss(A, [0; 1], [1 0], 0)\nlet n = hinfnorm(G)\n",
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        let g = a.program.get("G").unwrap();
        assert_eq!(g.ty.ty, Ty::System(Shape::new(1, 1)));
        assert_eq!(g.deps, vec!["A".to_owned()]);
        assert_eq!(a.program.jobs().map(|b| b.name.name.as_str()).collect::<Vec<_>>(), vec!["n"]);
    }

    #[test]
    fn ss_dimension_messages() {
        let d = diags("let A = [0 1; -2 -3]\nlet G = ss(A, [0; 1; 2], [1 0], 0)\n");
        assert_eq!(d, vec!["B has 3 rows but A is 2×2"]);
        let d = diags("let G = ss([1 2 3; 4 5 6], 1, 1, 0)\n");
        assert_eq!(d, vec!["`ss` argument `a` must be square, found 2×3"]);
    }

    #[test]
    fn constants_flow_into_sizes() {
        let a = crate::analyze("let n = 3\nlet I = eye(n)\nlet Z = zeros(2, n)\nlet P = I * Z\n");
        assert_eq!(a.diagnostics.len(), 1);
        assert!(a.diagnostics[0].message.contains("inner dimensions 3 and 2"));
        assert_eq!(a.program.get("Z").unwrap().ty.ty, Ty::real(Shape::new(2, 3)));
    }

    #[test]
    fn uncertainty_propagates() {
        let a = crate::analyze(
            "param a = ureal(nominal: 1, percent: 10)\nplant G = tf(1, s + a)\nlet r = robstab(G)\n",
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        assert!(a.program.get("G").unwrap().ty.uncertain);
        let d = diags("let G = tf(1, s + 1)\nlet r = robstab(G)\n");
        assert_eq!(d, vec!["`robstab` of a system without uncertain parameters"]);
    }
}
