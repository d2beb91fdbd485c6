//! Name resolution: the global scope, duplicate bindings, "did you mean" suggestions, and the
//! signal scope of `interconnect` bodies.
//!
//! Bindings are visible to the items after them (a `.mu` file reads top to bottom, so the job
//! graph built later is acyclic by construction). Suggestions use the optimal-string-alignment
//! edit distance (Levenshtein distance with adjacent transpositions; Damerau, *A technique for
//! computer detection and correction of spelling errors*, CACM 7(3), 1964), accepting a
//! candidate within a third of the name's length, as rustc does.

use std::collections::HashMap;

use super::Checker;
use super::builtins::builtin;
use super::types::{Ty, Type};
use crate::ast::{Expr, File, Ident, Interconnect, Item, SignalItemKind};
use crate::diagnostic::Diagnostic;
use crate::syntax::span::Span;

/// Edit distance between `a` and `b` (insertions, deletions, substitutions and adjacent
/// transpositions each cost 1), computed over Unicode scalar values.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let (n, m) = (a.len(), b.len());
    // Three rolling rows: i-2, i-1, i.
    let mut prev2 = vec![0usize; m + 1];
    let mut prev: Vec<usize> = (0..=m).collect();
    let mut cur = vec![0usize; m + 1];
    for i in 1..=n {
        cur[0] = i;
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(prev2[j - 2] + 1);
            }
            cur[j] = d;
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m]
}

/// The closest candidate to `name` within `max(1, len/3)` edits (ties: alphabetical first);
/// a case-insensitive match always qualifies. One-letter names only get case-insensitive
/// matches: any other one-letter name is one edit away, which suggests nothing useful.
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let len = name.chars().count();
    let limit = if len < 2 { 0 } else { (len / 3).max(1) };
    candidates
        .into_iter()
        .filter(|c| *c != name)
        .filter_map(|c| {
            let d = if c.eq_ignore_ascii_case(name) { 0 } else { edit_distance(name, c) };
            (d <= limit).then_some((d, c))
        })
        .min()
        .map(|(_, c)| c)
}

/// A top-level binding as seen by the items after it.
#[derive(Clone, Debug)]
pub(crate) struct Global {
    /// Index of the defining item.
    pub(crate) index: usize,
    /// Span of the defining name.
    pub(crate) span: Span,
    /// `let`, `plant`, …, `interconnect`.
    pub(crate) keyword: &'static str,
    /// Its type, once the item has been checked.
    pub(crate) ty: Type,
    /// Its value when it is a constant real scalar.
    pub(crate) konst: Option<f64>,
}

/// The name Laplace variable.
pub(crate) const LAPLACE: &str = "s";

/// Collects top-level names; reports duplicates and reserved names.
pub(crate) fn collect(file: &File, diags: &mut Vec<Diagnostic>) -> HashMap<String, Global> {
    let mut globals: HashMap<String, Global> = HashMap::new();
    for (index, item) in file.items.iter().enumerate() {
        let name = item.name();
        let keyword = match item {
            Item::Binding(b) => b.kind.keyword(),
            Item::Interconnect(_) => "interconnect",
        };
        if name.name == LAPLACE {
            diags.push(
                Diagnostic::error(name.span, "`s` is the Laplace variable and cannot be redefined")
                    .with_hint("choose another name"),
            );
            continue;
        }
        if let Some(b) = builtin(&name.name) {
            diags.push(
                Diagnostic::warning(
                    name.span,
                    format!("`{}` has the name of a built-in function", name.name),
                )
                .with_hint(format!(
                    "calls `{}` still mean the built-in {}; consider renaming",
                    name.name,
                    b.signature()
                )),
            );
        }
        if let Some(first) = globals.get(&name.name) {
            diags.push(
                Diagnostic::error(name.span, format!("`{}` defined twice", name.name))
                    .with_label(first.span, "first defined here")
                    .with_hint("rename one of the two bindings"),
            );
            continue;
        }
        globals.insert(
            name.name.clone(),
            Global { index, span: name.span, keyword, ty: Type::UNKNOWN, konst: None },
        );
    }
    globals
}

/// What a signal of an interconnect body is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SignalRole {
    Input,
    Output,
    Wire,
}

/// One signal of an interconnect body.
#[derive(Clone, Debug)]
pub(crate) struct Signal {
    pub(crate) role: SignalRole,
    /// Where the name was declared (input/output list or wire assignment).
    pub(crate) decl: Span,
    /// Where it was defined (inputs: their declaration).
    pub(crate) defined: Option<Span>,
    pub(crate) used: bool,
}

/// Signals of the interconnect being checked.
#[derive(Clone, Debug, Default)]
pub(crate) struct SignalScope {
    pub(crate) signals: HashMap<String, Signal>,
    /// Declaration order.
    pub(crate) order: Vec<String>,
}

impl SignalScope {
    pub(crate) fn inputs(&self) -> Vec<&str> {
        self.order
            .iter()
            .filter(|n| self.signals.get(*n).is_some_and(|s| s.role == SignalRole::Input))
            .map(String::as_str)
            .collect()
    }
}

impl Checker {
    /// Declares a signal, reporting duplicates and clashes with top-level names.
    fn declare(
        &mut self,
        scope: &mut SignalScope,
        id: &Ident,
        role: SignalRole,
        defined: bool,
    ) -> bool {
        if let Some(prev) = scope.signals.get(&id.name) {
            self.diags.push(
                Diagnostic::error(id.span, format!("signal `{}` declared twice", id.name))
                    .with_label(prev.decl, "first declared here"),
            );
            return false;
        }
        if let Some(g) = self.globals.get(&id.name).filter(|g| g.index < self.current) {
            self.diags.push(
                Diagnostic::error(
                    id.span,
                    format!("signal `{}` has the same name as the binding `{}`", id.name, id.name),
                )
                .with_label(g.span, format!("`{}` is defined here", id.name))
                .with_hint("signal names must differ from top-level names"),
            );
            return false;
        }
        if id.name == LAPLACE {
            self.diags.push(Diagnostic::error(
                id.span,
                "`s` is the Laplace variable and cannot name a signal",
            ));
            return false;
        }
        scope.signals.insert(
            id.name.clone(),
            Signal { role, decl: id.span, defined: defined.then_some(id.span), used: false },
        );
        scope.order.push(id.name.clone());
        true
    }

    /// Checks an `interconnect` body and returns its type.
    pub(crate) fn interconnect(&mut self, ic: &Interconnect) -> Type {
        let mut scope = SignalScope::default();
        // Pass 1: declarations (inputs, declared outputs), so order of `output z` lines is free.
        for it in &ic.items {
            match &it.kind {
                SignalItemKind::Input(names) => {
                    for n in names {
                        self.declare(&mut scope, n, SignalRole::Input, true);
                    }
                }
                SignalItemKind::Output { names, .. } => {
                    for n in names {
                        self.declare(&mut scope, n, SignalRole::Output, false);
                    }
                }
                SignalItemKind::Assign { .. } => {}
            }
        }
        // Pass 2: definitions in order; a signal is usable after its definition.
        let mut uncertain = false;
        self.signals = Some(scope);
        for it in &ic.items {
            let (name, value): (&Ident, &Expr) = match &it.kind {
                SignalItemKind::Input(_) => continue,
                SignalItemKind::Output { names, value: Some(v) } => match names.first() {
                    Some(n) => (n, v),
                    None => continue,
                },
                SignalItemKind::Output { value: None, .. } => continue,
                SignalItemKind::Assign { name, value } => (name, value),
            };
            let t = self.expr(value);
            uncertain |= t.uncertain;
            if !matches!(t.ty, Ty::Signal | Ty::Unknown) {
                self.diags.push(
                    Diagnostic::error(
                        value.span,
                        format!(
                            "signal `{}` must be built from signals, found {}",
                            name.name,
                            t.ty.describe()
                        ),
                    )
                    .with_hint("apply systems and gains to inputs, e.g. `G * u`"),
                );
            }
            let mut scope = self.signals.take().unwrap_or_default();
            match scope.signals.get_mut(&name.name) {
                Some(sig) if sig.role == SignalRole::Input => {
                    self.diags.push(
                        Diagnostic::error(
                            name.span,
                            format!("input `{}` cannot be assigned", name.name),
                        )
                        .with_label(sig.decl, "declared as an input here"),
                    );
                }
                Some(sig) => {
                    if let Some(first) = sig.defined {
                        let what = if sig.role == SignalRole::Output { "output" } else { "signal" };
                        self.diags.push(
                            Diagnostic::error(
                                name.span,
                                format!("{what} `{}` defined twice", name.name),
                            )
                            .with_label(first, "first defined here"),
                        );
                    } else {
                        sig.defined = Some(name.span);
                    }
                }
                None => {
                    if self.declare(&mut scope, name, SignalRole::Wire, true)
                        && let Some(sig) = scope.signals.get_mut(&name.name)
                    {
                        sig.defined = Some(name.span);
                    }
                }
            }
            self.signals = Some(scope);
        }
        let scope = self.signals.take().unwrap_or_default();
        let mut inputs = 0u32;
        let mut outputs = 0u32;
        for name in &scope.order {
            let Some(sig) = scope.signals.get(name) else { continue };
            match sig.role {
                SignalRole::Input => {
                    inputs += 1;
                    if !sig.used {
                        self.diags.push(Diagnostic::warning(
                            sig.decl,
                            format!("input `{name}` is never used"),
                        ));
                    }
                }
                SignalRole::Output => {
                    outputs += 1;
                    if sig.defined.is_none() {
                        self.diags.push(
                            Diagnostic::error(
                                sig.decl,
                                format!("output `{name}` is never defined"),
                            )
                            .with_hint(format!(
                                "define it with `{name} = …` or declare it as `output {name} = …`"
                            )),
                        );
                    }
                }
                SignalRole::Wire => {}
            }
        }
        if inputs == 0 {
            self.diags.push(
                Diagnostic::error(
                    ic.name.span,
                    format!("interconnect `{}` has no inputs", ic.name.name),
                )
                .with_hint("declare them with `input r, d, u`"),
            );
        }
        if outputs == 0 {
            self.diags.push(
                Diagnostic::error(
                    ic.name.span,
                    format!("interconnect `{}` has no outputs", ic.name.name),
                )
                .with_hint("declare them with `output z = …`"),
            );
        }
        Type { ty: Ty::Interconnect { inputs, outputs }, uncertain }
    }

    /// The type of a name used in an expression.
    pub(crate) fn name(&mut self, id: &Ident) -> Type {
        if let Some(scope) = self.signals.as_mut()
            && let Some(sig) = scope.signals.get_mut(&id.name)
        {
            sig.used = true;
            if sig.defined.is_none_or(|d| d.start > id.span.start) && sig.role != SignalRole::Input
            {
                let decl = sig.decl;
                self.diags.push(
                    Diagnostic::error(
                        id.span,
                        format!("signal `{}` is used before it is defined", id.name),
                    )
                    .with_label(decl, "declared here")
                    .with_hint(
                        "define signals before using them (interconnects have no algebraic loops)",
                    ),
                );
                return Type::UNKNOWN;
            }
            return Type::of(Ty::Signal);
        }
        if id.name == LAPLACE {
            return Type::of(Ty::System(super::types::Shape::SCALAR));
        }
        if let Some(g) = self.globals.get(&id.name) {
            if g.index < self.current {
                self.deps.push(id.name.clone());
                return g.ty.clone();
            }
            let d = if g.index == self.current {
                Diagnostic::error(id.span, format!("`{}` is defined in terms of itself", id.name))
            } else {
                Diagnostic::error(id.span, format!("`{}` is used before it is defined", id.name))
                    .with_label(g.span, format!("`{}` is defined here, later", id.name))
                    .with_hint(format!(
                        "move the `{} {}` binding above this line",
                        g.keyword, id.name
                    ))
            };
            self.diags.push(d);
            return Type::UNKNOWN;
        }
        if id.name == "true" || id.name == "false" {
            return Type::of(Ty::Bool);
        }
        if let Some(b) = builtin(&id.name) {
            self.diags.push(
                Diagnostic::error(id.span, format!("`{}` is a function, not a value", id.name))
                    .with_hint(format!("call it: {}", b.signature())),
            );
            return Type::UNKNOWN;
        }
        let mut candidates: Vec<&str> = self
            .globals
            .iter()
            .filter(|(_, g)| g.index < self.current)
            .map(|(n, _)| n.as_str())
            .collect();
        candidates.push(LAPLACE);
        let in_ic = self.signals.as_ref();
        if let Some(scope) = in_ic {
            candidates.extend(scope.order.iter().map(String::as_str));
        }
        let mut d = if in_ic.is_some() {
            Diagnostic::error(id.span, format!("unknown signal or name `{}`", id.name))
        } else {
            Diagnostic::error(id.span, format!("unknown name `{}`", id.name))
        };
        if let Some(best) = did_you_mean(&id.name, candidates) {
            d = d.with_hint(format!("did you mean `{best}`?"));
        }
        if let Some(scope) = in_ic {
            let inputs = scope.inputs();
            if !inputs.is_empty() {
                d = d.with_hint(format!("declared inputs: {}", inputs.join(", ")));
            }
        }
        self.diags.push(d);
        Type::UNKNOWN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("abc", ""), 3);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("hinfsyn", "hifnsyn"), 1);
        assert_eq!(edit_distance("γ", "y"), 1);
    }

    #[test]
    fn suggestions() {
        assert_eq!(did_you_mean("Gg", ["G", "H", "Wp"]), Some("G"));
        assert_eq!(did_you_mean("hinfsin", ["hinfsyn", "h2syn", "hinfnorm"]), Some("hinfsyn"));
        assert_eq!(did_you_mean("wp", ["Wp", "Wu"]), Some("Wp"));
        assert_eq!(did_you_mean("zzz", ["G", "H"]), None);
        assert_eq!(did_you_mean("G", ["G"]), None);
        assert_eq!(did_you_mean("v", ["G", "u"]), None);
        assert_eq!(did_you_mean("g", ["G", "u"]), Some("G"));
    }
}
