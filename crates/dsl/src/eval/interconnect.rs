//! `interconnect` blocks: signal equations → one state-space model by `connect`.
//!
//! Every signal is a list of scalar channels. Inputs have one channel each, unless the first
//! system applied directly to an input (`G * u`) has `m > 1` inputs, which makes `u` an
//! `m`-vector. Each sub-expression becomes a block of a block diagram:
//!
//! * `a ± b` → one summing junction per channel;
//! * `K * a` (a system or a gain applied to a signal) → the block `K` with `a`'s channels as
//!   inputs (a 1×1 `K` acts on every channel);
//! * `a / k`, `-a` → static gains;
//! * `[a; b]` → the channels of `a` then those of `b`.
//!
//! Identical sub-expressions are one block (common-subexpression elimination on the syntax
//! tree), so `r - G * (u + d)` written in two outputs uses one copy of `G`'s states. The
//! diagram is closed with [`connect()`](statespace::interconnect::connect()) (MATLAB `connect`, μ-Tools
//! `sysic`); its outputs are named after the interconnect's outputs (`z1`, or `z1(1)`, `z1(2)`
//! for vector outputs) and its inputs after the input signals.
//!
//! When a block depends on uncertain atoms, the same diagram is also closed on the blocks'
//! uncertainty models with [`uncertain::uconnect`], so the interconnection carries its
//! `F_u(M, Δ)` (what `musyn` and `robstab` need) next to its nominal model.

use std::collections::HashMap;

use faer::Mat;
use statespace::Ss;
use statespace::interconnect::{Sum, SumSign, connect};

use super::umodel::UModel;
use super::value::{Atom, Value, merge_atoms};
use super::{Ctx, Failure, eval_expr};
use crate::ast::{BinOp, Expr, ExprKind, Interconnect, SignalItemKind, UnOp};

/// The diagram being built.
struct Builder<'c, 'a> {
    ctx: &'c Ctx<'a>,
    signals: HashMap<String, Vec<String>>,
    inputs: Vec<String>,
    widths: HashMap<String, usize>,
    blocks: Vec<Ss>,
    /// The blocks' uncertainty models (same order and names as `blocks`).
    ublocks: Vec<uncertain::Uss>,
    /// Why the uncertainty model of some block could not be formed.
    model_err: Option<String>,
    sums: Vec<Sum>,
    memo: HashMap<String, Vec<String>>,
    atoms: Vec<Atom>,
    fresh: usize,
}

/// A span-free canonical form of an expression (the memo key).
fn key(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Number(x) => format!("{x:e}"),
        ExprKind::Imag(x) => format!("{x:e}j"),
        ExprKind::Percent(x) => format!("{x:e}%"),
        ExprKind::Str(s) => format!("{s:?}"),
        ExprKind::Name(id) => id.name.clone(),
        ExprKind::Matrix(rows) => {
            let r: Vec<String> = rows
                .iter()
                .map(|r| r.entries.iter().map(key).collect::<Vec<_>>().join(","))
                .collect();
            format!("[{}]", r.join(";"))
        }
        ExprKind::Unary { op, operand } => {
            format!("({}{})", if *op == UnOp::Neg { "-" } else { "+" }, key(operand))
        }
        ExprKind::Binary { op, lhs, rhs } => format!("({}{}{})", key(lhs), op.symbol(), key(rhs)),
        ExprKind::Transpose(x) => format!("({})'", key(x)),
        ExprKind::Call(c) => {
            let a: Vec<String> = c
                .args
                .iter()
                .map(|a| {
                    format!("{}{}", a.name.as_ref().map_or("", |n| n.name.as_str()), key(&a.value))
                })
                .collect();
            format!("{}({})", c.callee.name, a.join(","))
        }
        ExprKind::Error => "!".into(),
    }
}

/// Channel names of a signal of width `w`.
fn channels(name: &str, w: usize) -> Vec<String> {
    if w == 1 { vec![name.to_owned()] } else { (1..=w).map(|k| format!("{name}({k})")).collect() }
}

impl Builder<'_, '_> {
    fn fresh(&mut self, w: usize) -> Vec<String> {
        (0..w)
            .map(|_| {
                self.fresh += 1;
                format!("#{}", self.fresh)
            })
            .collect()
    }

    /// Does `e` denote a signal (as opposed to a system or a gain)?
    fn is_signal(&self, e: &Expr) -> bool {
        match &e.kind {
            ExprKind::Name(id) => {
                self.signals.contains_key(&id.name) || self.widths.contains_key(&id.name)
            }
            ExprKind::Unary { operand, .. } => self.is_signal(operand),
            ExprKind::Binary { op: BinOp::Mul | BinOp::Div, rhs, lhs, .. } => {
                self.is_signal(rhs) || self.is_signal(lhs)
            }
            ExprKind::Binary { lhs, rhs, .. } => self.is_signal(lhs) || self.is_signal(rhs),
            ExprKind::Matrix(rows) => {
                rows.iter().flat_map(|r| &r.entries).any(|x| self.is_signal(x))
            }
            _ => false,
        }
    }

    /// Value of a non-signal operand (a system or a gain), as a model.
    fn system(&mut self, e: &Expr) -> Result<(Ss, Value), Failure> {
        let v = eval_expr(self.ctx, e)?;
        self.atoms = merge_atoms(&self.atoms, v.atoms());
        let g = v.as_ss("the operand").map_err(|m| Failure::new(e.span, m))?;
        Ok((g, v))
    }

    /// Adds the uncertainty model of block `v` acting on `x` (`copies` times for a SISO
    /// block on a vector), named as its nominal `block`.
    fn push_model(&mut self, v: &Value, copies: usize, block: &Ss) {
        if self.model_err.is_some() {
            return;
        }
        let named = UModel::of(v)
            .and_then(|m| m.to_uss())
            .and_then(|u| {
                if copies > 1 {
                    uncertain::uappend(&vec![&u; copies]).map_err(|e| e.to_string())
                } else {
                    Ok(u)
                }
            })
            .and_then(|u| {
                u.with_input_names(block.input_names().iter().cloned())
                    .and_then(|u| u.with_output_names(block.output_names().iter().cloned()))
                    .map_err(|e| e.to_string())
            });
        match named {
            Ok(u) => self.ublocks.push(u),
            Err(e) => self.model_err = Some(e),
        }
    }

    /// Pre-pass: input widths from the first system applied directly to an input.
    fn infer_widths(&mut self, e: &Expr) -> Result<(), Failure> {
        match &e.kind {
            ExprKind::Binary { op: BinOp::Mul, lhs, rhs } => {
                if let ExprKind::Name(id) = &rhs.kind
                    && self.inputs.contains(&id.name)
                    && !self.is_signal(lhs)
                    && !self.widths.contains_key(&id.name)
                {
                    let (g, _) = self.system(lhs)?;
                    self.widths.insert(id.name.clone(), g.ninputs().max(1));
                }
                self.infer_widths(lhs)?;
                self.infer_widths(rhs)
            }
            ExprKind::Binary { lhs, rhs, .. } => {
                self.infer_widths(lhs)?;
                self.infer_widths(rhs)
            }
            ExprKind::Unary { operand, .. } => self.infer_widths(operand),
            ExprKind::Matrix(rows) => {
                for x in rows.iter().flat_map(|r| &r.entries) {
                    self.infer_widths(x)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    fn gain_block(&mut self, x: &[String], k: f64) -> Result<Vec<String>, Failure> {
        let out = self.fresh(x.len());
        let d = Mat::from_fn(x.len(), x.len(), |i, j| if i == j { k } else { 0.0 });
        let block = Ss::gain(d)
            .with_input_names(x.iter().cloned())
            .and_then(|g| g.with_output_names(out.iter().cloned()))
            .map_err(|e| Failure::new(crate::Span::default(), e.to_string()))?;
        self.ublocks.push(uncertain::Uss::certain(block.clone()));
        self.blocks.push(block);
        Ok(out)
    }

    /// The channels of signal expression `e`, adding blocks as needed.
    fn signal(&mut self, e: &Expr) -> Result<Vec<String>, Failure> {
        let k = key(e);
        if let Some(ch) = self.memo.get(&k) {
            return Ok(ch.clone());
        }
        let at = |m: String| Failure::new(e.span, m);
        let out = match &e.kind {
            ExprKind::Name(id) => match self.signals.get(&id.name) {
                Some(ch) => ch.clone(),
                None => return Err(at(format!("`{}` is not a signal", id.name))),
            },
            ExprKind::Unary { op: UnOp::Plus, operand } => self.signal(operand)?,
            ExprKind::Unary { op: UnOp::Neg, operand } => {
                let x = self.signal(operand)?;
                self.gain_block(&x, -1.0).map_err(|f| Failure::new(e.span, f.message))?
            }
            ExprKind::Binary { op: op @ (BinOp::Add | BinOp::Sub), lhs, rhs } => {
                let l = self.signal(lhs)?;
                let r = self.signal(rhs)?;
                if l.len() != r.len() {
                    return Err(at(format!(
                        "cannot {} signals of widths {} and {}",
                        if *op == BinOp::Add { "add" } else { "subtract" },
                        l.len(),
                        r.len()
                    )));
                }
                let out = self.fresh(l.len());
                let sign = if *op == BinOp::Add { SumSign::Plus } else { SumSign::Minus };
                for ((o, a), b) in out.iter().zip(&l).zip(&r) {
                    let s = Sum::new(o.clone(), [(SumSign::Plus, a.clone()), (sign, b.clone())])
                        .map_err(|e| at(e.to_string()))?;
                    self.sums.push(s);
                }
                out
            }
            ExprKind::Binary { op: BinOp::Mul, lhs, rhs } => {
                let x = self.signal(rhs)?;
                let (g, v) = self.system(lhs)?;
                let copies = if g.ninputs() == 1 && g.noutputs() == 1 { x.len() } else { 1 };
                let g = if g.ninputs() == 1 && g.noutputs() == 1 && x.len() > 1 {
                    // A SISO system acts on every channel.
                    let copies: Vec<&Ss> = std::iter::repeat_n(&g, x.len()).collect();
                    statespace::interconnect::append(&copies).map_err(|e| at(e.to_string()))?
                } else {
                    g
                };
                if g.ninputs() != x.len() {
                    return Err(at(format!(
                        "a system with {} input(s) cannot act on a signal of width {}",
                        g.ninputs(),
                        x.len()
                    )));
                }
                let out = self.fresh(g.noutputs());
                let block = g
                    .with_input_names(x.iter().cloned())
                    .and_then(|g| g.with_output_names(out.iter().cloned()))
                    .map_err(|e| at(e.to_string()))?;
                self.push_model(&v, copies, &block);
                self.blocks.push(block);
                out
            }
            ExprKind::Binary { op: BinOp::Div, lhs, rhs } => {
                let x = self.signal(lhs)?;
                let k = eval_expr(self.ctx, rhs)?;
                let k = k.as_f64("the divisor").map_err(|m| Failure::new(rhs.span, m))?;
                if k == 0.0 {
                    return Err(Failure::new(rhs.span, "division of a signal by zero"));
                }
                self.gain_block(&x, 1.0 / k).map_err(|f| at(f.message))?
            }
            ExprKind::Matrix(rows) => {
                let mut out = Vec::new();
                for x in rows.iter().flat_map(|r| &r.entries) {
                    out.extend(self.signal(x)?);
                }
                out
            }
            _ => return Err(at("not a signal expression".into())),
        };
        self.memo.insert(k, out.clone());
        Ok(out)
    }
}

/// Builds the generalized plant of an `interconnect` block.
///
/// # Errors
/// A failure at the offending signal expression (width mismatches, an ill-posed algebraic
/// loop reported by `connect`, a system that cannot be realized).
pub fn build(ctx: &Ctx<'_>, ic: &Interconnect) -> Result<Value, Failure> {
    let mut b = Builder {
        ctx,
        signals: HashMap::new(),
        inputs: Vec::new(),
        widths: HashMap::new(),
        blocks: Vec::new(),
        ublocks: Vec::new(),
        model_err: None,
        sums: Vec::new(),
        memo: HashMap::new(),
        atoms: Vec::new(),
        fresh: 0,
    };
    for item in &ic.items {
        if let SignalItemKind::Input(names) = &item.kind {
            b.inputs.extend(names.iter().map(|n| n.name.clone()));
        }
    }
    for item in &ic.items {
        match &item.kind {
            SignalItemKind::Output { value: Some(v), .. }
            | SignalItemKind::Assign { value: v, .. } => {
                b.infer_widths(v)?;
            }
            _ => {}
        }
    }
    let mut input_channels = Vec::new();
    for name in b.inputs.clone() {
        let w = b.widths.get(&name).copied().unwrap_or(1);
        let ch = channels(&name, w);
        input_channels.extend(ch.iter().cloned());
        b.signals.insert(name, ch);
    }
    let mut output_order: Vec<String> = Vec::new();
    let mut defined: HashMap<String, Vec<String>> = HashMap::new();
    for item in &ic.items {
        match &item.kind {
            SignalItemKind::Input(_) => {}
            SignalItemKind::Output { names, value } => {
                output_order.extend(names.iter().map(|n| n.name.clone()));
                if let (Some(v), Some(n)) = (value, names.first()) {
                    let ch = b.signal(v)?;
                    defined.insert(n.name.clone(), ch.clone());
                    b.signals.insert(n.name.clone(), ch);
                }
            }
            SignalItemKind::Assign { name, value } => {
                let ch = b.signal(value)?;
                if output_order.contains(&name.name) {
                    defined.insert(name.name.clone(), ch.clone());
                }
                b.signals.insert(name.name.clone(), ch);
            }
        }
    }
    let mut out_channels = Vec::new();
    let mut out_names = Vec::new();
    for name in &output_order {
        let ch = defined.get(name).ok_or_else(|| {
            Failure::new(ic.name.span, format!("output `{name}` is never defined"))
        })?;
        out_names.extend(channels(name, ch.len()));
        out_channels.extend(ch.iter().cloned());
    }
    let ins: Vec<&str> = input_channels.iter().map(String::as_str).collect();
    let outs: Vec<&str> = out_channels.iter().map(String::as_str).collect();
    let sys = if b.blocks.is_empty() && b.sums.is_empty() {
        // Outputs are inputs: a static selection.
        let d = Mat::from_fn(outs.len(), ins.len(), |i, j| f64::from(outs[i] == ins[j]));
        Ok(Ss::gain(d))
    } else {
        connect(&b.blocks, &b.sums, &ins, &outs)
    }
    .and_then(|s| s.with_input_names(input_channels.iter().cloned()))
    .and_then(|s| s.with_output_names(out_names.clone()))
    .map_err(|e| Failure::new(ic.span, format!("interconnect `{}`: {e}", ic.name.name)))?;
    if b.atoms.is_empty() {
        return Ok(Value::Ss(sys));
    }
    let model = match b.model_err.take() {
        Some(e) => Err(e),
        None => uncertain::uconnect(&b.ublocks, &b.sums, &ins, &outs)
            .and_then(|u| u.with_input_names(input_channels.iter().cloned()))
            .and_then(|u| u.with_output_names(out_names))
            .map(UModel::from)
            .map_err(|e| format!("interconnect `{}`: {e}", ic.name.name)),
    };
    Ok(Value::uncertain(Value::Ss(sys), b.atoms, model))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::NoLoader;
    use faer::c64;

    fn plant(src: &str) -> Ss {
        let a = crate::analyze(src);
        assert!(!crate::has_errors(&a.diagnostics), "{:?}", a.diagnostics);
        let mut globals = HashMap::new();
        for item in &a.file.items {
            let ctx = Ctx { globals: &globals, loader: &NoLoader, binding: &item.name().name };
            let v = match item {
                crate::ast::Item::Binding(bd) => eval_expr(&ctx, &bd.value).unwrap(),
                crate::ast::Item::Interconnect(ic) => build(&ctx, ic).unwrap(),
            };
            globals.insert(item.name().name.clone(), v);
        }
        globals["P"].as_ss("P").unwrap()
    }

    #[test]
    fn mixed_sensitivity_plant_matches_hand_formula() {
        let p = plant(
            "let G = tf(1, s + 1)\nlet W = 2\ninterconnect P {\n  input r, u\n  output z = W * (r - G * u)\n  output y = r - G * u\n}\n",
        );
        assert_eq!((p.noutputs(), p.ninputs()), (2, 2));
        // One copy of G's state: the repeated `r - G * u` is shared.
        assert_eq!(p.nstates(), 1);
        assert_eq!(p.output_names(), ["z", "y"]);
        assert_eq!(p.input_names(), ["r", "u"]);
        let w = c64::new(0.0, 0.7);
        let h = statespace::freq::evalfr(&p, w).unwrap();
        let g = c64::new(1.0, 0.0) / (w + 1.0);
        let expect = [[c64::new(2.0, 0.0), -g * 2.0], [c64::new(1.0, 0.0), -g]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((h[(i, j)] - expect[i][j]).norm() < 1e-12, "{i},{j}");
            }
        }
    }

    #[test]
    fn declared_outputs_wires_and_vector_inputs() {
        let p = plant(
            "let K = [1 2]\ninterconnect P {\n  input w, u\n  output e\n  v = K * u\n  e = w - v / 2\n}\n",
        );
        // u is a 2-vector because K has 2 columns.
        assert_eq!(p.input_names(), ["w", "u(1)", "u(2)"]);
        assert_eq!(p.d()[(0, 0)], 1.0);
        assert_eq!(p.d()[(0, 1)], -0.5);
        assert_eq!(p.d()[(0, 2)], -1.0);
    }
}
