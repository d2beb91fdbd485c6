//! Run-time values of `.mu` and their arithmetic.
//!
//! Matrices follow MATLAB's algebra: `+`/`-` elementwise with 1×1 broadcasting, `*` the matrix
//! product (or scaling by a 1×1), `/` right division `A/B = A·B⁻¹` (by LU with partial
//! pivoting), `^` an integer matrix power by repeated squaring (negative powers invert), and
//! `'` the conjugate transpose. Real matrices are promoted to complex ones when combined with
//! a complex operand.
//!
//! Systems are transfer functions ([`Tf`]) while every operand is SISO, so that
//! `tf(1.2, s^2 + 10*s + 1/16)` stays an exact rational function; anything else is a
//! state-space model ([`Ss`]) combined with `statespace::interconnect` (series for `*`,
//! parallel for `+`, inverse for `/` and negative powers).
//!
//! Values that depend on uncertain atoms (`ureal`, `ucomplex`, `ultidyn`) are
//! [`Value::Uncertain`]: the nominal value, the atoms it depends on, and its uncertainty model
//! ([`UModel`]: an [`uncertain::Uss`], or an exact rational function of `s` with uncertain
//! coefficients while everything is SISO). Arithmetic computes the nominal value as for
//! certain values and, alongside, the model by LFT algebra; when the model cannot be formed
//! (complex matrices, an improper intermediate, …) the value keeps the reason, and only the
//! jobs that need the model (`robstab`, `musyn`, `step(…, perturb: …)`) report it.

use faer::{Mat, c64};
use statespace::Ss;
use statespace::convert::tf_to_ss;
use statespace::interconnect::{self, FeedbackSign};
use statespace::poly::Poly;
use statespace::tf::Tf;

use super::signal::Waveform;
use super::umodel::UModel;
use crate::ast::BinOp;

/// An uncertain atom, named after the binding that introduced it.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The binding name (`a` in `param a = ureal(…)`).
    pub name: String,
    /// What kind of uncertainty it is.
    pub kind: AtomKind,
}

/// The kinds of uncertain atoms.
#[derive(Clone, Debug, PartialEq)]
pub enum AtomKind {
    /// A real parameter in `[lower, upper]` around `nominal`.
    Real {
        /// Nominal value.
        nominal: f64,
        /// Lower end of the range.
        lower: f64,
        /// Upper end of the range.
        upper: f64,
    },
    /// A complex parameter in the disc of `radius` around `nominal`.
    Complex {
        /// Nominal value.
        nominal: c64,
        /// Radius of the disc.
        radius: f64,
    },
    /// Unknown stable dynamics with `‖Δ‖∞ ≤ bound`, `rows×cols` (nominal value 0).
    Dynamic {
        /// Outputs of Δ.
        rows: usize,
        /// Inputs of Δ.
        cols: usize,
        /// The norm bound.
        bound: f64,
    },
}

/// A value computed while running a `.mu` file.
#[derive(Clone, Debug)]
pub enum Value {
    /// A real matrix (scalars are 1×1).
    Real(Mat<f64>),
    /// A complex matrix.
    Complex(Mat<c64>),
    /// A transfer function (SISO arithmetic stays exact here).
    Tf(Tf),
    /// A state-space model.
    Ss(Ss),
    /// A string.
    Str(String),
    /// A list of strings.
    Strs(Vec<String>),
    /// `true` or `false`.
    Bool(bool),
    /// A time signal (an `lsim` input).
    Signal(Waveform),
    /// A list of time signals, one per system input.
    Signals(Vec<Waveform>),
    /// A percent literal (the number before `%`).
    Percent(f64),
    /// A list of percents.
    Percents(Vec<f64>),
    /// A block structure for `mussv`.
    Blocks(Vec<dscale::Block>),
    /// A value depending on uncertain atoms: its nominal value, the atoms and the model.
    Uncertain {
        /// The value at the nominal point of every atom.
        nominal: Box<Value>,
        /// The atoms it depends on (no repeats).
        atoms: Vec<Atom>,
        /// The uncertainty model, or why it could not be formed.
        model: Box<VResult<UModel>>,
    },
    /// The result of a job that has no value in expressions (e.g. a step response).
    Opaque(&'static str),
}

/// Shorthand for evaluation errors: a message (the caller adds the span).
pub type VResult<T> = Result<T, String>;

impl Value {
    /// A real 1×1 value.
    pub fn scalar(x: f64) -> Value {
        Value::Real(Mat::from_fn(1, 1, |_, _| x))
    }

    /// What the value is, for messages.
    pub fn describe(&self) -> String {
        match self {
            Value::Real(m) if m.nrows() == 1 && m.ncols() == 1 => "a scalar".into(),
            Value::Real(m) => format!("a {}×{} matrix", m.nrows(), m.ncols()),
            Value::Complex(m) => format!("a complex {}×{} matrix", m.nrows(), m.ncols()),
            Value::Tf(t) => format!("a transfer function ({}×{})", t.noutputs(), t.ninputs()),
            Value::Ss(s) => format!(
                "a system with {} output(s), {} input(s) and {} state(s)",
                s.noutputs(),
                s.ninputs(),
                s.nstates()
            ),
            Value::Str(_) => "a string".into(),
            Value::Strs(_) => "a list of strings".into(),
            Value::Bool(_) => "a boolean".into(),
            Value::Signal(_) => "a time signal".into(),
            Value::Signals(v) => format!("a list of {} time signals", v.len()),
            Value::Percent(_) => "a percent".into(),
            Value::Percents(_) => "a list of percents".into(),
            Value::Blocks(_) => "a block structure".into(),
            Value::Uncertain { nominal, .. } => format!("uncertain {}", nominal.describe()),
            Value::Opaque(what) => format!("a {what}"),
        }
    }

    /// The nominal value (the value itself when it is certain).
    pub fn nominal(&self) -> &Value {
        match self {
            Value::Uncertain { nominal, .. } => nominal.nominal(),
            v => v,
        }
    }

    /// The uncertain atoms the value depends on.
    pub fn atoms(&self) -> &[Atom] {
        match self {
            Value::Uncertain { atoms, .. } => atoms,
            _ => &[],
        }
    }

    /// Wraps `nominal` as depending on `atoms` with the uncertainty model `model` (a certain
    /// value when `atoms` is empty).
    pub fn uncertain(nominal: Value, atoms: Vec<Atom>, model: VResult<UModel>) -> Value {
        if atoms.is_empty() {
            nominal
        } else {
            Value::Uncertain {
                nominal: Box::new(nominal.nominal().clone()),
                atoms,
                model: Box::new(model),
            }
        }
    }

    /// Wraps `nominal` as depending on `atoms`, for operations the uncertainty model does not
    /// follow (`what` names the operation in the model's failure).
    pub fn with_atoms(nominal: Value, atoms: Vec<Atom>, what: &str) -> Value {
        let why = format!("the uncertainty model does not follow {what}");
        Value::uncertain(nominal, atoms, Err(why))
    }

    /// The same uncertain value (atoms and model) with another nominal value; `nominal` itself
    /// for certain values.
    pub fn replace_nominal(&self, nominal: Value) -> Value {
        match self {
            Value::Uncertain { atoms, model, .. } => {
                Value::uncertain(nominal, atoms.clone(), model.as_ref().clone())
            }
            _ => nominal,
        }
    }

    /// The uncertainty model as an uncertain system.
    ///
    /// # Errors
    /// Why the model could not be formed, or the value is not a system or matrix.
    pub fn as_uss(&self, what: &str) -> VResult<uncertain::Uss> {
        UModel::of(self).and_then(|m| m.to_uss()).map_err(|e| format!("{what}: {e}"))
    }

    /// The value as a real matrix.
    pub fn as_real(&self, what: &str) -> VResult<Mat<f64>> {
        match self.nominal() {
            Value::Real(m) => Ok(m.clone()),
            Value::Complex(m) => {
                if (0..m.nrows()).all(|i| (0..m.ncols()).all(|j| m[(i, j)].im == 0.0)) {
                    Ok(Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)].re))
                } else {
                    Err(format!("{what} must be real, found a complex matrix"))
                }
            }
            v => Err(format!("{what} must be a real matrix, found {}", v.describe())),
        }
    }

    /// The value as a real scalar.
    pub fn as_f64(&self, what: &str) -> VResult<f64> {
        let m = self.as_real(what)?;
        if m.nrows() == 1 && m.ncols() == 1 {
            Ok(m[(0, 0)])
        } else {
            Err(format!("{what} must be a scalar, found a {}×{} matrix", m.nrows(), m.ncols()))
        }
    }

    /// The value as a positive integer.
    pub fn as_usize(&self, what: &str) -> VResult<usize> {
        let x = self.as_f64(what)?;
        if x.fract() != 0.0 || x < 1.0 || x > f64::from(u32::MAX) {
            return Err(format!("{what} must be a positive integer, found {x}"));
        }
        Ok(x as usize)
    }

    /// The value as a complex matrix.
    pub fn as_complex(&self, what: &str) -> VResult<Mat<c64>> {
        match self.nominal() {
            Value::Real(m) => {
                Ok(Mat::from_fn(m.nrows(), m.ncols(), |i, j| c64::new(m[(i, j)], 0.0)))
            }
            Value::Complex(m) => Ok(m.clone()),
            v => Err(format!("{what} must be a matrix, found {}", v.describe())),
        }
    }

    /// The value as a state-space model (matrices are static gains).
    pub fn as_ss(&self, what: &str) -> VResult<Ss> {
        match self.nominal() {
            Value::Ss(s) => Ok(s.clone()),
            Value::Tf(t) => tf_to_ss(t).map_err(|e| format!("{what}: {e}")),
            Value::Real(m) => Ok(Ss::gain(m.clone())),
            v => Err(format!("{what} must be a system, found {}", v.describe())),
        }
    }

    /// `true` for a transfer function or a real 1×1 value (operands that keep `Tf` exact).
    fn siso_tf(&self) -> Option<Tf> {
        match self {
            Value::Tf(t) if t.is_siso() => Some(t.clone()),
            Value::Real(m) if m.nrows() == 1 && m.ncols() == 1 => Tf::gain(m.as_ref()).ok(),
            _ => None,
        }
    }

    fn is_system(&self) -> bool {
        matches!(self, Value::Tf(_) | Value::Ss(_))
    }
}

/// Merges two atom lists without repeats (by name).
pub fn merge_atoms(a: &[Atom], b: &[Atom]) -> Vec<Atom> {
    let mut out = a.to_vec();
    for x in b {
        if !out.iter().any(|y| y.name == x.name) {
            out.push(x.clone());
        }
    }
    out
}

fn is_scalar_mat<T>(m: &Mat<T>) -> bool {
    m.nrows() == 1 && m.ncols() == 1
}

/// `1/t` for a SISO transfer function.
fn tf_recip(t: &Tf) -> VResult<Tf> {
    let (n, d) = (t.num(0, 0).map_err(|e| e.to_string())?, t.den(0, 0).map_err(|e| e.to_string())?);
    if n.is_zero() {
        return Err("division by a zero transfer function".into());
    }
    Tf::siso(d.clone(), n.clone()).map_err(|e| e.to_string())
}

/// `a · b⁻¹` for SISO transfer functions.
pub fn tf_div(a: &Tf, b: &Tf) -> VResult<Tf> {
    a.times(&tf_recip(b)?).map(|t| t.normalize()).map_err(|e| e.to_string())
}

/// `t^k` for a SISO transfer function and an integer `k`.
fn tf_pow(t: &Tf, k: i64) -> VResult<Tf> {
    let base = if k < 0 { tf_recip(t)? } else { t.clone() };
    let mut out = Tf::siso(Poly::one(), Poly::one()).map_err(|e| e.to_string())?;
    for _ in 0..k.unsigned_abs() {
        out = out.times(&base).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// `g^k` for a square state-space model and an integer `k`.
fn ss_pow(g: &Ss, k: i64) -> VResult<Ss> {
    if g.ninputs() != g.noutputs() {
        return Err(format!(
            "cannot raise a system with {} outputs and {} inputs to a power: it is not square",
            g.noutputs(),
            g.ninputs()
        ));
    }
    let base = if k < 0 { interconnect::inverse(g).map_err(|e| e.to_string())? } else { g.clone() };
    let mut out = Ss::gain(Mat::identity(g.ninputs(), g.ninputs()));
    for _ in 0..k.unsigned_abs() {
        out = (&out * &base).map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// Integer exponent or an error.
fn int_exponent(e: f64, what: &str) -> VResult<i64> {
    if e.fract() != 0.0 || e.abs() > 1e6 {
        return Err(format!("{what} can only be raised to a (moderate) integer power, not {e}"));
    }
    Ok(e as i64)
}

fn real_binary(op: BinOp, a: &Mat<f64>, b: &Mat<f64>) -> VResult<Value> {
    let (ar, ac, br, bc) = (a.nrows(), a.ncols(), b.nrows(), b.ncols());
    let elementwise = |f: &dyn Fn(f64, f64) -> f64| -> VResult<Value> {
        if is_scalar_mat(a) {
            Ok(Value::Real(Mat::from_fn(br, bc, |i, j| f(a[(0, 0)], b[(i, j)]))))
        } else if is_scalar_mat(b) {
            Ok(Value::Real(Mat::from_fn(ar, ac, |i, j| f(a[(i, j)], b[(0, 0)]))))
        } else if (ar, ac) == (br, bc) {
            Ok(Value::Real(Mat::from_fn(ar, ac, |i, j| f(a[(i, j)], b[(i, j)]))))
        } else {
            Err(format!("cannot combine a {ar}×{ac} and a {br}×{bc} matrix elementwise"))
        }
    };
    match op {
        BinOp::Add => elementwise(&|x, y| x + y),
        BinOp::Sub => elementwise(&|x, y| x - y),
        BinOp::Mul => {
            if is_scalar_mat(a) || is_scalar_mat(b) {
                elementwise(&|x, y| x * y)
            } else if ac == br {
                Ok(Value::Real(a * b))
            } else {
                Err(format!(
                    "cannot multiply {ar}×{ac} by {br}×{bc}: inner dimensions {ac} and {br} differ"
                ))
            }
        }
        BinOp::Div => {
            if is_scalar_mat(b) {
                elementwise(&|x, y| x / y)
            } else if br == bc && ac == bc {
                // X = A B⁻¹  ⇔  Bᵀ Xᵀ = Aᵀ.
                use faer::linalg::solvers::Solve;
                let bt = b.transpose().to_owned();
                let xt = bt.partial_piv_lu().solve(a.transpose().to_owned());
                let x = xt.transpose().to_owned();
                if (0..x.nrows()).all(|i| (0..x.ncols()).all(|j| x[(i, j)].is_finite())) {
                    Ok(Value::Real(x))
                } else {
                    Err(format!("cannot divide by the {br}×{bc} matrix: it is singular"))
                }
            } else {
                Err(format!("cannot divide a {ar}×{ac} matrix by a {br}×{bc} matrix"))
            }
        }
        BinOp::Pow => {
            if !is_scalar_mat(b) {
                return Err(format!("the exponent must be a scalar, found {br}×{bc}"));
            }
            let e = b[(0, 0)];
            if is_scalar_mat(a) {
                return Ok(Value::scalar(a[(0, 0)].powf(e)));
            }
            if ar != ac {
                return Err(format!(
                    "cannot raise a {ar}×{ac} matrix to a power: it is not square"
                ));
            }
            let k = int_exponent(e, "a matrix")?;
            let mut base = a.clone();
            if k < 0 {
                let inv = real_binary(BinOp::Div, &Mat::identity(ar, ar), a)?;
                base = match inv {
                    Value::Real(m) => m,
                    _ => unreachable_value()?,
                };
            }
            let mut out = Mat::<f64>::identity(ar, ar);
            let mut p = k.unsigned_abs();
            while p > 0 {
                if p & 1 == 1 {
                    out = &out * &base;
                }
                base = &base * &base;
                p >>= 1;
            }
            Ok(Value::Real(out))
        }
    }
}

/// Never produced: keeps the code free of `unreachable!()` on user-reachable paths.
fn unreachable_value<T>() -> VResult<T> {
    Err("internal error: unexpected value kind".into())
}

fn complex_binary(op: BinOp, a: &Mat<c64>, b: &Mat<c64>) -> VResult<Value> {
    let (ar, ac, br, bc) = (a.nrows(), a.ncols(), b.nrows(), b.ncols());
    let elementwise = |f: &dyn Fn(c64, c64) -> c64| -> VResult<Value> {
        if is_scalar_mat(a) {
            Ok(Value::Complex(Mat::from_fn(br, bc, |i, j| f(a[(0, 0)], b[(i, j)]))))
        } else if is_scalar_mat(b) {
            Ok(Value::Complex(Mat::from_fn(ar, ac, |i, j| f(a[(i, j)], b[(0, 0)]))))
        } else if (ar, ac) == (br, bc) {
            Ok(Value::Complex(Mat::from_fn(ar, ac, |i, j| f(a[(i, j)], b[(i, j)]))))
        } else {
            Err(format!("cannot combine a {ar}×{ac} and a {br}×{bc} matrix elementwise"))
        }
    };
    match op {
        BinOp::Add => elementwise(&|x, y| x + y),
        BinOp::Sub => elementwise(&|x, y| x - y),
        BinOp::Mul => {
            if is_scalar_mat(a) || is_scalar_mat(b) {
                elementwise(&|x, y| x * y)
            } else if ac == br {
                Ok(Value::Complex(a * b))
            } else {
                Err(format!(
                    "cannot multiply {ar}×{ac} by {br}×{bc}: inner dimensions {ac} and {br} differ"
                ))
            }
        }
        BinOp::Div => {
            if is_scalar_mat(b) {
                elementwise(&|x, y| x / y)
            } else if br == bc && ac == bc {
                use faer::linalg::solvers::Solve;
                let bt = b.transpose().to_owned();
                let xt = bt.partial_piv_lu().solve(a.transpose().to_owned());
                let x = xt.transpose().to_owned();
                if (0..x.nrows()).all(|i| {
                    (0..x.ncols()).all(|j| x[(i, j)].re.is_finite() && x[(i, j)].im.is_finite())
                }) {
                    Ok(Value::Complex(x))
                } else {
                    Err(format!("cannot divide by the {br}×{bc} matrix: it is singular"))
                }
            } else {
                Err(format!("cannot divide a {ar}×{ac} matrix by a {br}×{bc} matrix"))
            }
        }
        BinOp::Pow => {
            if !(is_scalar_mat(b) && b[(0, 0)].im == 0.0) {
                return Err("the exponent must be a real scalar".into());
            }
            let e = b[(0, 0)].re;
            if is_scalar_mat(a) {
                return Ok(Value::Complex(Mat::from_fn(1, 1, |_, _| a[(0, 0)].powf(e))));
            }
            if ar != ac {
                return Err(format!(
                    "cannot raise a {ar}×{ac} matrix to a power: it is not square"
                ));
            }
            let k = int_exponent(e, "a matrix")?;
            let mut base = a.clone();
            if k < 0 {
                base = match complex_binary(BinOp::Div, &Mat::identity(ar, ar), a)? {
                    Value::Complex(m) => m,
                    _ => return unreachable_value(),
                };
            }
            let mut out = Mat::<c64>::identity(ar, ar);
            for _ in 0..k.unsigned_abs() {
                out = &out * &base;
            }
            Ok(Value::Complex(out))
        }
    }
}

fn system_binary(op: BinOp, l: &Value, r: &Value) -> VResult<Value> {
    // Exact SISO transfer-function algebra first.
    if let (Some(a), Some(b)) = (l.siso_tf(), r.siso_tf()) {
        let out = match op {
            BinOp::Add => a.plus(&b).map_err(|e| e.to_string())?,
            BinOp::Sub => a.minus(&b).map_err(|e| e.to_string())?,
            BinOp::Mul => a.times(&b).map_err(|e| e.to_string())?,
            BinOp::Div => tf_div(&a, &b)?,
            BinOp::Pow => {
                let e = r.as_f64("the exponent")?;
                tf_pow(&a, int_exponent(e, "a system")?)?
            }
        };
        return Ok(Value::Tf(out.normalize()));
    }
    if op == BinOp::Pow {
        if r.is_system() {
            return Err("the exponent must be a real scalar constant, found a system".into());
        }
        let g = l.as_ss("the base")?;
        let e = r.as_f64("the exponent")?;
        return Ok(Value::Ss(ss_pow(&g, int_exponent(e, "a system")?)?));
    }
    // Scalars scale a system of any size.
    if let Value::Real(k) = l
        && is_scalar_mat(k)
        && op == BinOp::Mul
    {
        let g = r.as_ss("the right operand")?;
        return Ok(Value::Ss(interconnect::scale(&g, k[(0, 0)]).map_err(|e| e.to_string())?));
    }
    if let Value::Real(k) = r
        && is_scalar_mat(k)
        && matches!(op, BinOp::Mul | BinOp::Div)
    {
        let g = l.as_ss("the left operand")?;
        let f = if op == BinOp::Mul { k[(0, 0)] } else { 1.0 / k[(0, 0)] };
        if !f.is_finite() {
            return Err("division of a system by zero".into());
        }
        return Ok(Value::Ss(interconnect::scale(&g, f).map_err(|e| e.to_string())?));
    }
    let a = l.as_ss("the left operand")?;
    let b = r.as_ss("the right operand")?;
    let broadcast = |g: &Ss, other: &Ss| -> VResult<Ss> {
        // A 1×1 static gain added to a p×m system means that gain in every entry.
        if g.nstates() == 0 && g.ninputs() == 1 && g.noutputs() == 1 {
            let k = g.d()[(0, 0)];
            Ok(Ss::gain(Mat::from_fn(other.noutputs(), other.ninputs(), |_, _| k)))
        } else {
            Ok(g.clone())
        }
    };
    let out = match op {
        BinOp::Add | BinOp::Sub => {
            let a2 = broadcast(&a, &b)?;
            let b2 = broadcast(&b, &a)?;
            if op == BinOp::Add { &a2 + &b2 } else { &a2 - &b2 }
        }
        BinOp::Mul => &a * &b,
        BinOp::Div => interconnect::inverse(&b).and_then(|bi| &a * &bi),
        BinOp::Pow => return unreachable_value(),
    };
    out.map(Value::Ss).map_err(|e| e.to_string())
}

/// `l op r` on values.
pub fn binary(op: BinOp, l: &Value, r: &Value) -> VResult<Value> {
    if matches!(l, Value::Uncertain { .. }) || matches!(r, Value::Uncertain { .. }) {
        let atoms = merge_atoms(l.atoms(), r.atoms());
        let v = binary(op, l.nominal(), r.nominal())?;
        let model = UModel::of(l).and_then(|a| UModel::binary(op, &a, &UModel::of(r)?));
        return Ok(Value::uncertain(v, atoms, model));
    }
    if let Some(v) = signal_binary(op, l, r) {
        return v;
    }
    match (l, r) {
        (Value::Real(a), Value::Real(b)) => real_binary(op, a, b),
        (Value::Real(_) | Value::Complex(_), Value::Real(_) | Value::Complex(_)) => complex_binary(
            op,
            &l.as_complex("the left operand")?,
            &r.as_complex("the right operand")?,
        ),
        (Value::Complex(_), _) | (_, Value::Complex(_)) => {
            Err("complex matrices cannot be combined with systems".into())
        }
        _ if l.is_system() || r.is_system() => system_binary(op, l, r),
        _ => Err(format!(
            "`{}` is not defined between {} and {}",
            op.symbol(),
            l.describe(),
            r.describe()
        )),
    }
}

/// `l op r` when an operand is a time signal (`None` otherwise): signals add, and scale by
/// or add real scalars.
fn signal_binary(op: BinOp, l: &Value, r: &Value) -> Option<VResult<Value>> {
    let scalar = |v: &Value| match v {
        Value::Real(m) if is_scalar_mat(m) => Some(m[(0, 0)]),
        _ => None,
    };
    let out = match (op, l, r) {
        (BinOp::Add, Value::Signal(a), Value::Signal(b)) => a.plus(b),
        (BinOp::Sub, Value::Signal(a), Value::Signal(b)) => a.plus(&b.scaled(-1.0)),
        (_, Value::Signal(a), other) => match (op, scalar(other)) {
            (BinOp::Add, Some(k)) => a.plus(&Waveform::Constant(k)),
            (BinOp::Sub, Some(k)) => a.plus(&Waveform::Constant(-k)),
            (BinOp::Mul, Some(k)) => a.scaled(k),
            (BinOp::Div, Some(k)) if k != 0.0 => a.scaled(1.0 / k),
            (BinOp::Div, Some(_)) => return Some(Err("division of a signal by zero".into())),
            _ => return Some(Err(signal_op_error(op, l, r))),
        },
        (_, other, Value::Signal(b)) => match (op, scalar(other)) {
            (BinOp::Add, Some(k)) => b.plus(&Waveform::Constant(k)),
            (BinOp::Sub, Some(k)) => b.scaled(-1.0).plus(&Waveform::Constant(k)),
            (BinOp::Mul, Some(k)) => b.scaled(k),
            _ => return Some(Err(signal_op_error(op, l, r))),
        },
        _ => return None,
    };
    Some(Ok(Value::Signal(out)))
}

fn signal_op_error(op: BinOp, l: &Value, r: &Value) -> String {
    format!("`{}` is not defined between {} and {}", op.symbol(), l.describe(), r.describe())
}

/// `-v`.
pub fn negate(v: &Value) -> VResult<Value> {
    match v {
        Value::Signal(w) => Ok(Value::Signal(w.scaled(-1.0))),
        Value::Uncertain { nominal, atoms, model } => {
            let m = model.as_ref().clone().and_then(|m| m.negate());
            Ok(Value::uncertain(negate(nominal)?, atoms.clone(), m))
        }
        Value::Real(m) => Ok(Value::Real(-m)),
        Value::Complex(m) => Ok(Value::Complex(-m)),
        Value::Tf(t) => Ok(Value::Tf(t.neg())),
        Value::Ss(s) => interconnect::negate(s).map(Value::Ss).map_err(|e| e.to_string()),
        v => Err(format!("cannot negate {}", v.describe())),
    }
}

/// `v'`: the (conjugate) transpose; for systems the transposed transfer matrix `G(s)ᵀ`.
pub fn transpose(v: &Value) -> VResult<Value> {
    match v {
        Value::Uncertain { nominal, atoms, model } => {
            let m = match model.as_ref() {
                Ok(m @ UModel::Rational { .. }) => Ok(m.clone()),
                Ok(UModel::Sys(u)) if u.ninputs() == 1 && u.noutputs() == 1 => {
                    Ok(UModel::Sys(u.clone()))
                }
                Ok(_) => Err("the uncertainty model does not follow `'` of a MIMO value".into()),
                Err(e) => Err(e.clone()),
            };
            Ok(Value::uncertain(transpose(nominal)?, atoms.clone(), m))
        }
        Value::Real(m) => Ok(Value::Real(m.transpose().to_owned())),
        Value::Complex(m) => Ok(Value::Complex(m.adjoint().to_owned())),
        Value::Tf(t) if t.is_siso() => Ok(Value::Tf(t.clone())),
        Value::Tf(_) | Value::Ss(_) => {
            let g = v.as_ss("the operand")?;
            interconnect::transpose(&g).map(Value::Ss).map_err(|e| e.to_string())
        }
        v => Err(format!("cannot transpose {}", v.describe())),
    }
}

/// The block matrix `[v₁₁ v₁₂ …; v₂₁ …]` of numbers or systems.
pub fn concat(rows: &[Vec<Value>]) -> VResult<Value> {
    let atoms = rows.iter().flatten().fold(Vec::new(), |acc, v| merge_atoms(&acc, v.atoms()));
    let nominal: Vec<Vec<&Value>> =
        rows.iter().map(|r| r.iter().map(Value::nominal).collect()).collect();
    let flat = || nominal.iter().flatten();
    if flat().count() == 0 {
        return Ok(Value::Real(Mat::zeros(0, 0)));
    }
    if flat().all(|v| matches!(v, Value::Percent(_))) {
        let p = flat().filter_map(|v| if let Value::Percent(p) = v { Some(*p) } else { None });
        return Ok(Value::Percents(p.collect()));
    }
    if flat().all(|v| matches!(v, Value::Str(_))) {
        let p = flat().filter_map(|v| if let Value::Str(s) = v { Some(s.clone()) } else { None });
        return Ok(Value::Strs(p.collect()));
    }
    if flat().any(|v| matches!(v, Value::Signal(_))) {
        let mut out = Vec::new();
        for v in flat() {
            match v {
                Value::Signal(w) => out.push(w.clone()),
                Value::Real(m) if is_scalar_mat(m) => out.push(Waveform::Constant(m[(0, 0)])),
                other => {
                    return Err(format!(
                        "a list of time signals cannot contain {}",
                        other.describe()
                    ));
                }
            }
        }
        return Ok(Value::Signals(out));
    }
    if flat().all(|v| matches!(v, Value::Blocks(_))) {
        let mut blocks = Vec::new();
        for v in flat() {
            if let Value::Blocks(b) = v {
                blocks.extend_from_slice(b);
            }
        }
        return Ok(Value::Blocks(blocks));
    }
    let out = if flat().any(|v| v.is_system()) {
        let mut row_systems = Vec::new();
        for row in &nominal {
            let parts: Vec<Ss> =
                row.iter().map(|v| v.as_ss("a matrix entry")).collect::<VResult<_>>()?;
            let refs: Vec<&Ss> = parts.iter().collect();
            row_systems.push(interconnect::hconcat(&refs).map_err(|e| e.to_string())?);
        }
        let refs: Vec<&Ss> = row_systems.iter().collect();
        Value::Ss(interconnect::vconcat(&refs).map_err(|e| e.to_string())?)
    } else if flat().any(|v| matches!(v, Value::Complex(_))) {
        let mats: Vec<Vec<Mat<c64>>> = nominal
            .iter()
            .map(|r| r.iter().map(|v| v.as_complex("a matrix entry")).collect())
            .collect::<VResult<_>>()?;
        Value::Complex(block_matrix(&mats, c64::new(0.0, 0.0))?)
    } else {
        let mats: Vec<Vec<Mat<f64>>> = nominal
            .iter()
            .map(|r| r.iter().map(|v| v.as_real("a matrix entry")).collect())
            .collect::<VResult<_>>()?;
        Value::Real(block_matrix(&mats, 0.0)?)
    };
    if atoms.is_empty() {
        return Ok(out);
    }
    Ok(Value::uncertain(out, atoms, concat_model(rows)))
}

/// The uncertainty model of `[v₁₁ v₁₂ …; v₂₁ …]` by LFT concatenation.
fn concat_model(rows: &[Vec<Value>]) -> VResult<UModel> {
    let mut row_models = Vec::new();
    for row in rows {
        let parts: Vec<uncertain::Uss> =
            row.iter().map(|v| v.as_uss("a matrix entry")).collect::<VResult<_>>()?;
        let refs: Vec<&uncertain::Uss> = parts.iter().collect();
        row_models.push(uncertain::uhconcat(&refs).map_err(|e| e.to_string())?);
    }
    let refs: Vec<&uncertain::Uss> = row_models.iter().collect();
    uncertain::uvconcat(&refs).map(UModel::from).map_err(|e| e.to_string())
}

fn block_matrix<T: Copy>(rows: &[Vec<Mat<T>>], zero: T) -> VResult<Mat<T>>
where
    Mat<T>: Clone,
{
    let mut heights = Vec::new();
    let mut width = None;
    for (i, row) in rows.iter().enumerate() {
        let h = row.first().map_or(0, Mat::nrows);
        if let Some(m) = row.iter().find(|m| m.nrows() != h) {
            return Err(format!(
                "entries of row {} have different heights: {h} and {}",
                i + 1,
                m.nrows()
            ));
        }
        let w: usize = row.iter().map(Mat::ncols).sum();
        match width {
            None => width = Some(w),
            Some(w0) if w0 != w => {
                return Err(format!("row {} is {w} columns wide but row 1 is {w0}", i + 1));
            }
            _ => {}
        }
        heights.push(h);
    }
    let total: usize = heights.iter().sum();
    let mut out = Mat::from_fn(total, width.unwrap_or(0), |_, _| zero);
    let mut r0 = 0;
    for (row, h) in rows.iter().zip(&heights) {
        let mut c0 = 0;
        for m in row {
            for i in 0..m.nrows() {
                for j in 0..m.ncols() {
                    out[(r0 + i, c0 + j)] = m[(i, j)];
                }
            }
            c0 += m.ncols();
        }
        r0 += h;
    }
    Ok(out)
}

/// `feedback(sys, k, sign)`: the loop `sys / (1 ± k·sys)`.
pub fn feedback(sys: &Value, k: &Value, positive: bool) -> VResult<Value> {
    let atoms = merge_atoms(sys.atoms(), k.atoms());
    let sign = if positive { FeedbackSign::Positive } else { FeedbackSign::Negative };
    if let (Some(g), Some(kk)) = (sys.nominal().siso_tf(), k.nominal().siso_tf())
        && matches!(sys.nominal(), Value::Tf(_))
    {
        // g/(1 ∓ k g) with g = n_g/d_g, k = n_k/d_k is n_g d_k/(d_g d_k ∓ n_k n_g): formed
        // directly, so no common factor (d_g twice) inflates the degree — a redundant factor
        // would make the later state-space realization ill-conditioned.
        let p = |t: &Tf, num: bool| {
            if num { t.num(0, 0) } else { t.den(0, 0) }.cloned().map_err(|e| e.to_string())
        };
        let (ng, dg, nk, dk) = (p(&g, true)?, p(&g, false)?, p(&kk, true)?, p(&kk, false)?);
        let loop_gain = &nk * &ng;
        let open = &dg * &dk;
        let den = if positive { &open - &loop_gain } else { &open + &loop_gain };
        if den.is_zero() {
            return Err("the feedback loop is singular: 1 ∓ k·sys is identically zero".into());
        }
        let cl = Tf::siso(&ng * &dk, den).map_err(|e| e.to_string())?.normalize();
        let model = feedback_model(sys, k, positive, &atoms);
        return Ok(Value::uncertain(Value::Tf(cl), atoms, model));
    }
    let g = sys.as_ss("`sys`")?;
    let kk = k.as_ss("`k`")?;
    let out = interconnect::feedback(&g, &kk, sign).map_err(|e| e.to_string())?;
    let model = feedback_model(sys, k, positive, &atoms);
    Ok(Value::uncertain(Value::Ss(out), atoms, model))
}

fn feedback_model(sys: &Value, k: &Value, positive: bool, atoms: &[Atom]) -> VResult<UModel> {
    if atoms.is_empty() {
        return Err(String::new());
    }
    UModel::feedback(&UModel::of(sys)?, &UModel::of(k)?, positive)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(rows: &[&[f64]]) -> Value {
        Value::Real(Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j]))
    }

    #[test]
    fn matrix_algebra_follows_matlab() {
        let a = m(&[&[1.0, 2.0], &[3.0, 4.0]]);
        let Value::Real(p) = binary(BinOp::Mul, &a, &a).unwrap() else { panic!() };
        assert_eq!((p[(0, 0)], p[(1, 1)]), (7.0, 22.0));
        let Value::Real(q) = binary(BinOp::Div, &a, &a).unwrap() else { panic!() };
        testkit::approx::assert_mat_close(
            q.as_ref(),
            Mat::<f64>::identity(2, 2).as_ref(),
            1e-14,
            0.0,
        );
        let Value::Real(inv) = binary(BinOp::Pow, &a, &Value::scalar(-1.0)).unwrap() else {
            panic!()
        };
        assert!((inv[(0, 0)] + 2.0).abs() < 1e-14);
        assert!(binary(BinOp::Add, &a, &m(&[&[1.0, 2.0, 3.0]])).is_err());
        let Value::Real(b) = binary(BinOp::Add, &a, &Value::scalar(1.0)).unwrap() else { panic!() };
        assert_eq!(b[(1, 0)], 4.0);
        let sing = m(&[&[1.0, 2.0], &[2.0, 4.0]]);
        assert!(binary(BinOp::Div, &a, &sing).unwrap_err().contains("singular"));
    }

    #[test]
    fn complex_promotion_and_adjoint() {
        let j = Value::Complex(Mat::from_fn(1, 1, |_, _| c64::new(0.0, 1.0)));
        let v = binary(
            BinOp::Add,
            &Value::scalar(1.0),
            &binary(BinOp::Mul, &Value::scalar(2.0), &j).unwrap(),
        )
        .unwrap();
        let Value::Complex(c) = transpose(&v).unwrap() else { panic!() };
        assert_eq!(c[(0, 0)], c64::new(1.0, -2.0));
    }

    #[test]
    fn transfer_functions_stay_exact() {
        let s = Value::Tf(Tf::s());
        let s2 = binary(BinOp::Pow, &s, &Value::scalar(2.0)).unwrap();
        let den = binary(BinOp::Add, &s2, &Value::scalar(1.0)).unwrap();
        let Value::Tf(g) = binary(BinOp::Div, &Value::scalar(2.0), &den).unwrap() else { panic!() };
        // 2/(s² + 1) at s = 2j is 2/(1 − 4).
        let v = g.eval(c64::new(0.0, 2.0));
        assert!((v[(0, 0)] - c64::new(-2.0 / 3.0, 0.0)).norm() < 1e-14);
        let Value::Tf(cl) = feedback(&Value::Tf(g), &Value::scalar(1.0), false).unwrap() else {
            panic!()
        };
        // 2/(s² + 3) at s = 0.
        assert!((cl.dcgain()[(0, 0)] - 2.0 / 3.0).abs() < 1e-14);
    }

    /// Regression (robot.mu's eq.-27 loop): the exact SISO feedback must not carry the plant's
    /// denominator twice; the redundant factor made the realization lose states (one pole
    /// instead of six). The poles must match the state-space loop of separate realizations.
    #[test]
    fn siso_feedback_keeps_every_closed_loop_pole() {
        let poly = |c: &[f64]| Poly::new(c.to_vec());
        let g = Tf::siso(poly(&[1.2]), poly(&[1.0, 10.0, 1.0 / 16.0])).unwrap();
        let nk = &(&poly(&[1.0, 28.6]) * &poly(&[1.0, 2.5, 1.8])) * -30.0;
        let dk = &(&poly(&[1.0, 5.2]) * &poly(&[1.0, 0.5])) * &poly(&[1.0, 10.5, 116.2]);
        let k = Tf::siso(nk, dk).unwrap();
        for positive in [false, true] {
            let open = binary(BinOp::Mul, &Value::Tf(g.clone()), &Value::Tf(k.clone())).unwrap();
            let cl = feedback(&open, &Value::scalar(1.0), positive).unwrap();
            let mut ours = statespace::analysis::poles(&cl.as_ss("cl").unwrap()).unwrap();
            let series = &tf_to_ss(&g).unwrap() * &tf_to_ss(&k).unwrap();
            let sign = if positive { FeedbackSign::Positive } else { FeedbackSign::Negative };
            let reference =
                interconnect::feedback(&series.unwrap(), &Ss::gain(Mat::identity(1, 1)), sign)
                    .unwrap();
            let mut want = statespace::analysis::poles(&reference).unwrap();
            assert_eq!(ours.len(), 6, "{ours:?}");
            let key =
                |z: &c64| (z.re * 1e6).round() as i64 * 1_000_000_000 + (z.im * 1e6).round() as i64;
            ours.sort_by_key(key);
            want.sort_by_key(key);
            for (a, b) in ours.iter().zip(&want) {
                assert!((a - b).norm() < 1e-6 * (1.0 + b.norm()), "{ours:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn systems_combine_in_state_space() {
        let g = Value::Ss(
            Ss::new(
                Mat::from_fn(1, 1, |_, _| -1.0),
                Mat::identity(1, 1),
                Mat::identity(1, 1),
                Mat::zeros(1, 1),
            )
            .unwrap(),
        );
        let two = concat(&[vec![g.clone(), g.clone()]]).unwrap();
        let Value::Ss(t) = &two else { panic!() };
        assert_eq!((t.noutputs(), t.ninputs(), t.nstates()), (1, 2, 2));
        let col = transpose(&two).unwrap();
        let Value::Ss(p) = binary(BinOp::Mul, &two, &col).unwrap() else { panic!() };
        assert_eq!((p.noutputs(), p.ninputs()), (1, 1));
        assert!(binary(BinOp::Mul, &two, &two).is_err());
    }

    #[test]
    fn uncertainty_is_carried_through_arithmetic() {
        let a = Atom {
            name: "a".into(),
            kind: AtomKind::Real { nominal: 2.0, lower: 1.0, upper: 3.0 },
        };
        let model = UModel::of(&Value::scalar(2.0));
        let u = Value::uncertain(Value::scalar(2.0), vec![a], model);
        let v = binary(BinOp::Mul, &u, &Value::scalar(3.0)).unwrap();
        assert_eq!(v.atoms().len(), 1);
        assert_eq!(v.as_f64("x").unwrap(), 6.0);
    }
}
