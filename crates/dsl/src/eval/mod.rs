//! Evaluation of checked `.mu` expressions into [`Value`]s.
//!
//! [`eval_expr`] walks an expression with the values of the bindings it depends on. Value
//! built-ins (`ss`, `tf`, `eye`, `load`, `feedback`, `makeweight`, `ureal`, `pid`, `lft`, the
//! time signals of [`signal`], …) are evaluated here; job built-ins are delegated to [`crate::jobs::run`] (a job nested inside an
//! expression contributes its value, e.g. `2 * hinfnorm(G)`). Every failure is a [`Failure`]
//! at the span of the sub-expression that caused it, so numerical problems still point at the
//! source.

pub mod interconnect;
pub mod load;
pub mod signal;
pub mod umodel;
pub mod value;

use std::collections::HashMap;

use faer::{Mat, c64};
use statespace::Ss;
use statespace::tf::Tf;

use crate::ast::{Call, Expr, ExprKind, UnOp};
use crate::check::builtins::{Builtin, builtin};
use crate::diagnostic::Diagnostic;
use crate::syntax::span::Span;
pub use load::{FsLoader, Loader, NoLoader};
pub use value::{Atom, AtomKind, Value};

/// Why an evaluation or a job failed, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The offending span.
    pub span: Span,
    /// What went wrong (the solver's reason for numerical failures).
    pub message: String,
    /// How to fix it, when known.
    pub hints: Vec<String>,
}

impl Failure {
    /// A failure at `span`.
    pub fn new(span: Span, message: impl Into<String>) -> Self {
        Failure { span, message: message.into(), hints: Vec::new() }
    }

    /// Adds a hint.
    #[must_use]
    pub fn hint(mut self, h: impl Into<String>) -> Self {
        self.hints.push(h.into());
        self
    }

    /// The failure as an error diagnostic.
    pub fn to_diagnostic(&self) -> Diagnostic {
        let mut d = Diagnostic::error(self.span, self.message.clone());
        for h in &self.hints {
            d = d.with_hint(h.clone());
        }
        d
    }
}

/// What an expression can see while it is evaluated.
pub struct Ctx<'a> {
    /// Values of the top-level bindings computed so far.
    pub globals: &'a HashMap<String, Value>,
    /// Source of `load()` bytes.
    pub loader: &'a dyn Loader,
    /// The binding being evaluated (names uncertain atoms).
    pub binding: &'a str,
}

/// One evaluated call argument.
#[derive(Clone, Debug)]
pub struct ArgValue {
    /// Its value.
    pub value: Value,
    /// Where it is written.
    pub span: Span,
}

/// The evaluated arguments of a built-in call, by parameter slot.
#[derive(Clone, Debug)]
pub struct CallArgs {
    /// The built-in called.
    pub builtin: &'static Builtin,
    /// One entry per parameter of [`Builtin::params`], `None` when not given.
    pub slots: Vec<Option<ArgValue>>,
    /// The span of the whole call.
    pub span: Span,
    /// The binding whose value the call computes (names exported files and atoms).
    pub binding: String,
}

impl CallArgs {
    /// The argument in slot `i`, if given.
    pub fn get(&self, i: usize) -> Option<&ArgValue> {
        self.slots.get(i).and_then(Option::as_ref)
    }

    /// The argument named `name`, if given.
    pub fn named(&self, name: &str) -> Option<&ArgValue> {
        let i = self.builtin.params.iter().position(|p| p.name == name)?;
        self.get(i)
    }

    /// The required argument named `name` (the checker guarantees presence).
    ///
    /// # Errors
    /// A failure at the call when it is missing.
    pub fn req(&self, name: &str) -> Result<&ArgValue, Failure> {
        self.named(name).ok_or_else(|| {
            Failure::new(self.span, format!("`{}` is missing argument `{name}`", self.builtin.name))
        })
    }

    /// Converts with `f`, turning its message into a failure at the argument's span.
    ///
    /// # Errors
    /// The conversion's message at the argument's span.
    pub fn with<T>(
        &self,
        name: &str,
        f: impl FnOnce(&Value, &str) -> Result<T, String>,
    ) -> Result<T, Failure> {
        let a = self.req(name)?;
        f(&a.value, &format!("`{name}`")).map_err(|m| Failure::new(a.span, m))
    }

    /// Like [`CallArgs::with`] for an optional argument.
    ///
    /// # Errors
    /// The conversion's message at the argument's span.
    pub fn opt<T>(
        &self,
        name: &str,
        f: impl FnOnce(&Value, &str) -> Result<T, String>,
    ) -> Result<Option<T>, Failure> {
        match self.named(name) {
            None => Ok(None),
            Some(a) => {
                f(&a.value, &format!("`{name}`")).map(Some).map_err(|m| Failure::new(a.span, m))
            }
        }
    }
}

/// Evaluates `e`.
///
/// # Errors
/// A [`Failure`] at the sub-expression that failed.
pub fn eval_expr(ctx: &Ctx<'_>, e: &Expr) -> Result<Value, Failure> {
    let at = |m: String| Failure::new(e.span, m);
    match &e.kind {
        ExprKind::Number(x) => Ok(Value::scalar(*x)),
        ExprKind::Imag(x) => Ok(Value::Complex(Mat::from_fn(1, 1, |_, _| c64::new(0.0, *x)))),
        ExprKind::Percent(p) => Ok(Value::Percent(*p)),
        ExprKind::Str(s) => Ok(Value::Str(s.clone())),
        ExprKind::Error => Err(at("this expression did not parse".into())),
        ExprKind::Name(id) => {
            if id.name == "s" {
                return Ok(Value::Tf(Tf::s()));
            }
            match ctx.globals.get(&id.name) {
                Some(v) => Ok(v.clone()),
                None if id.name == "true" => Ok(Value::Bool(true)),
                None if id.name == "false" => Ok(Value::Bool(false)),
                None => Err(at(format!("`{}` has no value", id.name))),
            }
        }
        ExprKind::Matrix(rows) => {
            let vals: Vec<Vec<Value>> = rows
                .iter()
                .map(|r| r.entries.iter().map(|x| eval_expr(ctx, x)).collect())
                .collect::<Result<_, _>>()?;
            value::concat(&vals).map_err(at)
        }
        ExprKind::Unary { op, operand } => {
            let v = eval_expr(ctx, operand)?;
            match op {
                UnOp::Neg => value::negate(&v).map_err(at),
                UnOp::Plus => Ok(v),
            }
        }
        ExprKind::Binary { op, lhs, rhs } => {
            let l = eval_expr(ctx, lhs)?;
            let r = eval_expr(ctx, rhs)?;
            value::binary(*op, &l, &r).map_err(at)
        }
        ExprKind::Transpose(inner) => {
            let v = eval_expr(ctx, inner)?;
            value::transpose(&v).map_err(at)
        }
        ExprKind::Call(call) => {
            let args = eval_args(ctx, call, e.span)?;
            if args.builtin.job {
                crate::jobs::run::run_job(&args).map(|o| o.value)
            } else {
                call_value(ctx, &args)
            }
        }
    }
}

/// Evaluates the arguments of `call` into parameter slots.
///
/// # Errors
/// An unknown function, a misplaced argument (both rejected by the checker already), or a
/// failing argument.
pub fn eval_args(ctx: &Ctx<'_>, call: &Call, span: Span) -> Result<CallArgs, Failure> {
    let b = builtin(&call.callee.name).ok_or_else(|| {
        Failure::new(call.callee.span, format!("unknown function `{}`", call.callee.name))
    })?;
    let mut slots: Vec<Option<ArgValue>> = vec![None; b.params.len()];
    let mut next = 0usize;
    for a in &call.args {
        let slot = match &a.name {
            Some(kw) => b.params.iter().position(|p| p.name == kw.name),
            None => {
                while next < b.params.len() && b.params[next].keyword_only {
                    next += 1;
                }
                next += 1;
                (next <= b.params.len()).then(|| next - 1)
            }
        }
        .ok_or_else(|| Failure::new(a.span, format!("`{}` does not take this argument", b.name)))?;
        let value = eval_expr(ctx, &a.value)?;
        slots[slot] = Some(ArgValue { value, span: a.value.span });
    }
    Ok(CallArgs { builtin: b, slots, span, binding: ctx.binding.to_owned() })
}

fn mat_of(rows: usize, cols: usize, f: impl Fn(usize, usize) -> f64) -> Value {
    Value::Real(Mat::from_fn(rows, cols, f))
}

/// Evaluates a value (non-job) built-in.
///
/// # Errors
/// A failure at the offending argument (or the call).
pub fn call_value(ctx: &Ctx<'_>, a: &CallArgs) -> Result<Value, Failure> {
    let name = a.builtin.name;
    match name {
        "eye" | "zeros" | "ones" => {
            let r = a.with("rows", Value::as_usize)?;
            let c = a.opt("cols", Value::as_usize)?.unwrap_or(r);
            Ok(match name {
                "eye" => mat_of(r, c, |i, j| f64::from(i == j)),
                "zeros" => mat_of(r, c, |_, _| 0.0),
                _ => mat_of(r, c, |_, _| 1.0),
            })
        }
        "ss" => {
            let am = a.with("a", Value::as_real)?;
            let bm = a.with("b", Value::as_real)?;
            let cm = a.with("c", Value::as_real)?;
            let mut dm = a.with("d", Value::as_real)?;
            if dm.nrows() == 1 && dm.ncols() == 1 && dm[(0, 0)] == 0.0 {
                dm = Mat::zeros(cm.nrows(), bm.ncols());
            }
            let atoms = ["a", "b", "c", "d"]
                .iter()
                .filter_map(|n| a.named(n))
                .fold(Vec::new(), |acc, v| value::merge_atoms(&acc, v.value.atoms()));
            let sys = Ss::new(am, bm, cm, dm).map_err(|e| Failure::new(a.span, e.to_string()))?;
            Ok(Value::with_atoms(Value::Ss(sys), atoms, "`ss(…)` of uncertain matrices"))
        }
        "tf" => {
            let num = &a.req("num")?.value;
            match a.named("den") {
                None => match num.nominal() {
                    Value::Real(m) => Tf::gain(m.as_ref())
                        .map(|t| num.replace_nominal(Value::Tf(t)))
                        .map_err(|e| Failure::new(a.span, e.to_string())),
                    _ => Ok(num.clone()),
                },
                Some(den) => {
                    let v = value::binary(crate::ast::BinOp::Div, num, &den.value)
                        .map_err(|m| Failure::new(a.span, m))?;
                    // A constant ratio is still a (static) transfer function.
                    match v.nominal() {
                        Value::Real(m) => Tf::gain(m.as_ref())
                            .map(|t| v.replace_nominal(Value::Tf(t)))
                            .map_err(|e| Failure::new(a.span, e.to_string())),
                        _ => Ok(v),
                    }
                }
            }
        }
        "load" => {
            let path = match &a.req("path")?.value {
                Value::Str(s) => s.clone(),
                v => {
                    return Err(Failure::new(
                        a.span,
                        format!("`path` must be a string, found {}", v.describe()),
                    ));
                }
            };
            let span = a.req("path")?.span;
            let bytes = ctx.loader.read(&path).map_err(|m| Failure::new(span, m))?;
            let m = if path.to_ascii_lowercase().ends_with(".mat") {
                let var = match a.named("var").map(|v| &v.value) {
                    Some(Value::Str(s)) => s.clone(),
                    _ => {
                        return Err(Failure::new(
                            span,
                            "loading a .mat file needs the variable name",
                        ));
                    }
                };
                load::read_mat(&bytes, &var)
            } else {
                let text = String::from_utf8(bytes)
                    .map_err(|_| Failure::new(span, format!("`{path}` is not UTF-8 text")))?;
                load::parse_csv(&text)
            }
            .map_err(|m| Failure::new(span, format!("{path}: {m}")))?;
            Ok(Value::Real(m))
        }
        "feedback" => {
            let sys = &a.req("sys")?.value;
            let k = a.named("k").map_or_else(|| Value::scalar(1.0), |v| v.value.clone());
            let positive = a.opt("sign", Value::as_f64)?.is_some_and(|s| s > 0.0);
            value::feedback(sys, &k, positive).map_err(|m| Failure::new(a.span, m))
        }
        "makeweight" => {
            let dc = a.with("dc", Value::as_f64)?;
            let wc = a.with("crossover", Value::as_f64)?;
            let hf = a.with("hf", Value::as_f64)?;
            synth::makeweight(dc, wc, hf, 1)
                .map(Value::Ss)
                .map_err(|e| Failure::new(a.span, format!("makeweight: {e}")))
        }
        "full" => {
            let rows = a.with("rows", Value::as_usize)?;
            let cols = a.with("cols", Value::as_usize)?;
            Ok(Value::Blocks(vec![dscale::Block::Full { rows, cols }]))
        }
        "rep" => {
            let size = a.with("size", Value::as_usize)?;
            Ok(Value::Blocks(vec![dscale::Block::RepeatedComplex { size }]))
        }
        "real" => {
            let size = a.with("size", Value::as_usize)?;
            Ok(Value::Blocks(vec![dscale::Block::RepeatedReal { size }]))
        }
        "ureal" => {
            let nominal = a.with("nominal", Value::as_f64)?;
            let pct = |v: &Value, w: &str| match v {
                Value::Percent(p) => Ok(*p),
                v => v.as_f64(w),
            };
            let half = match (a.opt("percent", pct)?, a.opt("plusminus", Value::as_f64)?) {
                (Some(p), _) => nominal.abs() * p / 100.0,
                (None, Some(pm)) => pm,
                (None, None) => {
                    return Err(Failure::new(a.span, "`ureal` needs `percent:` or `plusminus:`"));
                }
            };
            let atom = Atom {
                name: ctx.binding.to_owned(),
                kind: AtomKind::Real { nominal, lower: nominal - half, upper: nominal + half },
            };
            let model = uncertain::ureal(ctx.binding, nominal, uncertain::Range::PlusMinus(half))
                .map(|u| umodel::UModel::Rational { num: vec![u], den: vec![1.0.into()] })
                .map_err(|e| e.to_string());
            if let Err(e) = &model {
                return Err(Failure::new(a.span, format!("ureal: {e}")));
            }
            Ok(Value::uncertain(Value::scalar(nominal), vec![atom], model))
        }
        "ucomplex" => {
            let nominal = a.with("nominal", Value::as_complex)?;
            if nominal.nrows() != 1 || nominal.ncols() != 1 {
                return Err(Failure::new(a.req("nominal")?.span, "`nominal` must be a scalar"));
            }
            let z = nominal[(0, 0)];
            let pct = |v: &Value, w: &str| match v {
                Value::Percent(p) => Ok(*p),
                v => v.as_f64(w),
            };
            let radius = match (a.opt("radius", Value::as_f64)?, a.opt("percent", pct)?) {
                (Some(r), _) => r,
                (None, Some(p)) => z.norm() * p / 100.0,
                (None, None) => {
                    return Err(Failure::new(a.span, "`ucomplex` needs `radius:` or `percent:`"));
                }
            };
            let atom = Atom {
                name: ctx.binding.to_owned(),
                kind: AtomKind::Complex { nominal: z, radius },
            };
            let model = if z.im == 0.0 {
                uncertain::ucomplex(ctx.binding, z.re, radius)
                    .map(|u| umodel::UModel::Rational { num: vec![u], den: vec![1.0.into()] })
                    .map_err(|e| e.to_string())
            } else {
                Err(format!(
                    "ucomplex `{}`: the uncertainty model needs a real nominal value",
                    ctx.binding
                ))
            };
            Ok(Value::uncertain(Value::Complex(nominal), vec![atom], model))
        }
        "ultidyn" => {
            let rows = a.with("rows", Value::as_usize)?;
            let cols = a.with("cols", Value::as_usize)?;
            let bound = a.opt("bound", Value::as_f64)?.unwrap_or(1.0);
            let atom = Atom {
                name: ctx.binding.to_owned(),
                kind: AtomKind::Dynamic { rows, cols, bound },
            };
            let model = uncertain::ultidyn(ctx.binding, rows, cols, bound)
                .map(umodel::UModel::from)
                .map_err(|e| e.to_string());
            Ok(Value::uncertain(Value::Ss(Ss::gain(Mat::zeros(rows, cols))), vec![atom], model))
        }
        "square" | "triangle" | "sine" | "multisine" | "pulses" | "constant" => {
            signal_value(a).map(Value::Signal)
        }
        "pid" => pid(a),
        "lft" => lft(a),
        other => Err(Failure::new(a.span, format!("`{other}` cannot be evaluated"))),
    }
}

/// A real vector argument (a 1×n or n×1 matrix) as a list.
fn real_list(a: &CallArgs, name: &str) -> Result<Vec<f64>, Failure> {
    a.with(name, |v, w| {
        let m = v.as_real(w)?;
        if m.nrows() != 1 && m.ncols() != 1 {
            return Err(format!("{w} must be a list, found a {}×{} matrix", m.nrows(), m.ncols()));
        }
        let out: Vec<f64> = (0..m.nrows())
            .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect();
        if out.iter().any(|x| !x.is_finite()) {
            return Err(format!("{w} must be finite"));
        }
        Ok(out)
    })
}

/// A finite argument, positive when `positive`.
fn real_arg(a: &CallArgs, name: &str, positive: bool) -> Result<Option<f64>, Failure> {
    a.opt(name, |v, w| {
        let x = v.as_f64(w)?;
        if !x.is_finite() || (positive && x <= 0.0) {
            let what = if positive { "positive" } else { "finite" };
            return Err(format!("{w} must be {what}, found {x}"));
        }
        Ok(x)
    })
}

/// The elementary time signals (see [`signal`]).
fn signal_value(a: &CallArgs) -> Result<signal::Waveform, Failure> {
    use signal::Waveform;
    let amplitude = real_arg(a, "amplitude", false)?.unwrap_or(1.0);
    let need = |name: &str, positive: bool| {
        real_arg(a, name, positive)?.ok_or_else(|| {
            Failure::new(a.span, format!("`{}` is missing argument `{name}`", a.builtin.name))
        })
    };
    Ok(match a.builtin.name {
        "square" => Waveform::Square { period: need("period", true)?, amplitude },
        "triangle" => Waveform::Triangle { period: need("period", true)?, amplitude },
        "sine" => Waveform::Sine { omega: need("omega", true)?, amplitude },
        "constant" => Waveform::Constant(need("value", false)?),
        "pulses" => Waveform::Pulses {
            times: real_list(a, "times")?,
            amplitude,
            width: need("width", true)?,
        },
        _ => {
            let omegas = real_list(a, "omegas")?;
            if let Some(w) = omegas.iter().find(|w| **w <= 0.0) {
                return Err(Failure::new(
                    a.req("omegas")?.span,
                    format!("frequencies must be positive, found {w}"),
                ));
            }
            let amplitudes = match a.named("amplitudes") {
                Some(_) => real_list(a, "amplitudes")?,
                None => vec![1.0; omegas.len()],
            };
            if amplitudes.len() != omegas.len() {
                return Err(Failure::new(
                    a.req("amplitudes")?.span,
                    format!("{} amplitudes for {} frequencies", amplitudes.len(), omegas.len()),
                ));
            }
            Waveform::Multisine { omegas, amplitudes }
        }
    })
}

/// `pid(kp, ki, kd, tf)`: `Kp + Ki/s + Kd·s/(tf·s + 1)` over the common denominator
/// `s(tf·s + 1)` (terms that are zero drop their factor of the denominator).
fn pid(a: &CallArgs) -> Result<Value, Failure> {
    use statespace::poly::Poly;
    let kp = real_arg(a, "kp", false)?.unwrap_or(0.0);
    let ki = real_arg(a, "ki", false)?.unwrap_or(0.0);
    let kd = real_arg(a, "kd", false)?.unwrap_or(0.0);
    let tf = real_arg(a, "tf", true)?;
    let (num, den) = match (ki != 0.0, kd != 0.0) {
        (false, false) => (vec![kp], vec![1.0]),
        (true, false) => (vec![kp, ki], vec![1.0, 0.0]),
        (ki_on, true) => {
            let Some(tf) = tf else {
                return Err(Failure::new(
                    a.req("kd")?.span,
                    "a derivative term needs the filter time constant `tf`",
                ));
            };
            if ki_on {
                (vec![kp * tf + kd, kp + ki * tf, ki], vec![tf, 1.0, 0.0])
            } else {
                (vec![kp * tf + kd, kp], vec![tf, 1.0])
            }
        }
    };
    Tf::siso(Poly::new(num), Poly::new(den))
        .map(|t| Value::Tf(t.normalize()))
        .map_err(|e| Failure::new(a.span, format!("pid: {e}")))
}

/// `lft(P, K)`: the lower LFT `F_l(P, K)`, with the uncertainty model `F_l(P_Δ, K_Δ)` when
/// either side is uncertain (the Δ blocks stay).
fn lft(a: &CallArgs) -> Result<Value, Failure> {
    let p = &a.req("plant")?.value;
    let k = &a.req("k")?.value;
    let pg = a.with("plant", Value::as_ss)?;
    let kg = a.with("k", Value::as_ss)?;
    let nmeas = a.opt("nmeas", Value::as_usize)?.unwrap_or(kg.ninputs());
    let ncon = a.opt("ncon", Value::as_usize)?.unwrap_or(kg.noutputs());
    let nominal = statespace::interconnect::lft_lower(&pg, &kg, nmeas, ncon)
        .map_err(|e| Failure::new(a.span, format!("lft: {e}")))?;
    let atoms = value::merge_atoms(p.atoms(), k.atoms());
    if atoms.is_empty() {
        return Ok(Value::Ss(nominal));
    }
    let model = p
        .as_uss("the plant")
        .and_then(|pu| Ok((pu, k.as_uss("the controller")?)))
        .and_then(|(pu, ku)| {
            uncertain::lft_lower(&pu, &ku, nmeas, ncon)
                .map(umodel::UModel::from)
                .map_err(|e| e.to_string())
        });
    Ok(Value::uncertain(Value::Ss(nominal), atoms, model))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval_src(src: &str) -> Result<HashMap<String, Value>, Failure> {
        let a = crate::analyze(src);
        assert!(!crate::has_errors(&a.diagnostics), "{:?}", a.diagnostics);
        let mut globals = HashMap::new();
        for item in &a.file.items {
            if let crate::ast::Item::Binding(b) = item {
                let ctx = Ctx { globals: &globals, loader: &NoLoader, binding: &b.name.name };
                let v = eval_expr(&ctx, &b.value)?;
                globals.insert(b.name.name.clone(), v);
            }
        }
        Ok(globals)
    }

    #[test]
    fn literals_and_builtins() {
        let g = eval_src("let A = [0 1; -1/16 -10]\nlet I = eye(2)\nlet Z = [A, zeros(2, 1)]\nlet M = [1+2j, 0.5; -1j, 3]\n").unwrap();
        let a = g["A"].as_real("A").unwrap();
        assert_eq!((a[(1, 0)], a[(1, 1)]), (-1.0 / 16.0, -10.0));
        assert_eq!(g["Z"].as_real("Z").unwrap().ncols(), 3);
        let m = g["M"].as_complex("M").unwrap();
        assert_eq!(m[(1, 0)], c64::new(0.0, -1.0));
        assert_eq!(m[(0, 0)], c64::new(1.0, 2.0));
    }

    #[test]
    fn tf_from_polynomials_in_s() {
        let g = eval_src("let H = tf(1.2, s^2 + 10*s + 1/16)\n").unwrap();
        let Value::Tf(h) = &g["H"] else { panic!("{:?}", g["H"]) };
        assert!((h.dcgain()[(0, 0)] - 1.2 * 16.0).abs() < 1e-12);
    }

    #[test]
    fn ureal_is_uncertain_with_nominal() {
        let g =
            eval_src("param a = ureal(nominal: 2, percent: 10)\nplant G = tf(1, s + a)\n").unwrap();
        assert_eq!(g["G"].atoms().len(), 1);
        assert_eq!(g["G"].atoms()[0].name, "a");
        let AtomKind::Real { lower, upper, .. } = g["a"].atoms()[0].kind else { panic!() };
        assert!((lower - 1.8).abs() < 1e-15 && (upper - 2.2).abs() < 1e-15);
    }

    #[test]
    fn failures_point_at_the_subexpression() {
        let src = "let A = [1 2; 2 4]\nlet B = [1 0; 0 1] / A\n";
        let e = eval_src(src).unwrap_err();
        assert_eq!(e.span.text(src), "[1 0; 0 1] / A");
        assert!(e.message.contains("singular"));
        let e = eval_src("let X = load(\"x.csv\")\n").unwrap_err();
        assert!(e.message.contains("no folder"), "{}", e.message);
    }
}
