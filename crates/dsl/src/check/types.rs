//! Simple static types of `.mu` values and the typing rules of the operators.
//!
//! The types are coarse on purpose — enough to reject meaningless programs before any
//! numerical job runs: matrices (with their shape when it is known statically), systems (with
//! their output×input count when known), interconnect signals, percents, strings, uncertainty
//! blocks, interconnects and opaque job results. Each [`Type`] also records whether the value
//! depends on an uncertain atom (`ureal`, `ucomplex`, `ultidyn`).
//!
//! Shape rules are those of matrix algebra (MATLAB's): `+`/`-` need equal shapes unless one
//! side is 1×1; `*` needs matching inner dimensions unless one side is 1×1; `/` divides by a
//! square right operand; `^` needs a square base. Systems follow the same rules with
//! outputs×inputs as their shape (series product `G*K`, parallel sum `G+K`).

use std::fmt;

/// A statically known dimension, or `None` when it is only known at run time.
pub type Dim = Option<u32>;

/// Rows × columns (for systems: outputs × inputs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    /// Number of rows (outputs).
    pub rows: Dim,
    /// Number of columns (inputs).
    pub cols: Dim,
}

impl Shape {
    /// A known `rows × cols` shape.
    pub const fn new(rows: u32, cols: u32) -> Self {
        Self { rows: Some(rows), cols: Some(cols) }
    }

    /// 1×1.
    pub const SCALAR: Shape = Shape::new(1, 1);

    /// Both dimensions unknown.
    pub const UNKNOWN: Shape = Shape { rows: None, cols: None };

    /// `true` when known to be 1×1.
    pub fn is_scalar(self) -> bool {
        self == Shape::SCALAR
    }

    /// The transposed shape.
    pub fn transposed(self) -> Shape {
        Shape { rows: self.cols, cols: self.rows }
    }

    /// `false` only when both dimensions are known and differ.
    pub fn maybe_square(self) -> bool {
        !matches!((self.rows, self.cols), (Some(r), Some(c)) if r != c)
    }
}

fn dim(d: Dim) -> String {
    d.map_or_else(|| "?".to_owned(), |d| d.to_string())
}

impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}×{}", dim(self.rows), dim(self.cols))
    }
}

/// `true` when two dimensions may be equal (either unknown, or equal).
pub fn dims_agree(a: Dim, b: Dim) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => a == b,
        _ => true,
    }
}

/// The kind of a value.
#[derive(Clone, Debug, PartialEq)]
pub enum Ty {
    /// A constant matrix; scalars are 1×1.
    Num {
        /// Its shape.
        shape: Shape,
        /// Has (possibly) complex entries.
        complex: bool,
    },
    /// A linear time-invariant system (transfer function or state space).
    System(Shape),
    /// A signal inside an `interconnect` body.
    Signal,
    /// A percent literal such as `15%`.
    Percent,
    /// A list of percents such as `[0%, 5%]`.
    PercentList,
    /// A string.
    Str,
    /// A list of strings such as `["json", "c"]`.
    StrList,
    /// `true` or `false`.
    Bool,
    /// A time signal (a function of time such as `square(period: 4, amplitude: 1)`), an
    /// input of `lsim`.
    Waveform,
    /// A list of time signals `[r, d]`, one per input of a system.
    Waveforms(u32),
    /// One uncertainty block for `mussv`: Δᵢ of size rows×cols.
    Block(Shape),
    /// A list of uncertainty blocks; the shape is the size of the block-diagonal Δ.
    Blocks(Shape),
    /// An `interconnect`, with its number of input and output signals.
    Interconnect {
        /// Number of declared input signals.
        inputs: u32,
        /// Number of output signals.
        outputs: u32,
    },
    /// The result of a job that cannot be used in expressions (e.g. a step response).
    Result(&'static str),
    /// Unknown because of an earlier error: compatible with everything, never reported.
    Unknown,
}

impl Ty {
    /// A real scalar.
    pub const REAL: Ty = Ty::Num { shape: Shape::SCALAR, complex: false };

    /// A real matrix of the given shape.
    pub const fn real(shape: Shape) -> Ty {
        Ty::Num { shape, complex: false }
    }

    /// The shape of a matrix or system.
    pub fn shape(&self) -> Option<Shape> {
        match self {
            Ty::Num { shape, .. } | Ty::System(shape) => Some(*shape),
            _ => None,
        }
    }

    /// `true` for [`Ty::Unknown`].
    pub fn is_unknown(&self) -> bool {
        matches!(self, Ty::Unknown)
    }

    /// `true` for a real 1×1 matrix (or unknown).
    pub fn is_real_scalar(&self) -> bool {
        matches!(self, Ty::Num { shape, complex: false } if shape.is_scalar()) || self.is_unknown()
    }

    /// "a 2×2 matrix", "a system with 1 output and 2 inputs", … for messages.
    pub fn describe(&self) -> String {
        match self {
            Ty::Num { shape, complex } => {
                let c = if *complex { "complex " } else { "" };
                if shape.is_scalar() {
                    format!("a {c}scalar")
                } else {
                    format!("a {c}{shape} matrix")
                }
            }
            Ty::System(s) => match (s.rows, s.cols) {
                (Some(o), Some(i)) => format!(
                    "a system with {o} output{} and {i} input{}",
                    if o == 1 { "" } else { "s" },
                    if i == 1 { "" } else { "s" }
                ),
                _ => "a system".to_owned(),
            },
            Ty::Signal => "a signal".to_owned(),
            Ty::Percent => "a percent".to_owned(),
            Ty::PercentList => "a list of percents".to_owned(),
            Ty::Str => "a string".to_owned(),
            Ty::StrList => "a list of strings".to_owned(),
            Ty::Bool => "a boolean".to_owned(),
            Ty::Waveform => "a time signal".to_owned(),
            Ty::Waveforms(n) => {
                format!("a list of {n} time signal{}", if *n == 1 { "" } else { "s" })
            }
            Ty::Block(_) => "an uncertainty block".to_owned(),
            Ty::Blocks(_) => "a block structure".to_owned(),
            Ty::Interconnect { .. } => "an interconnect".to_owned(),
            Ty::Result(what) => format!("a {what}"),
            Ty::Unknown => "an unknown value".to_owned(),
        }
    }
}

/// A value's type plus whether it depends on an uncertain atom.
#[derive(Clone, Debug, PartialEq)]
pub struct Type {
    /// The kind of value.
    pub ty: Ty,
    /// Depends on `ureal`/`ucomplex`/`ultidyn`.
    pub uncertain: bool,
}

impl Type {
    /// A certain value of kind `ty`.
    pub const fn of(ty: Ty) -> Self {
        Self { ty, uncertain: false }
    }

    /// The unknown type (after an error).
    pub const UNKNOWN: Type = Type::of(Ty::Unknown);
}

/// Which operand of a binary operator is at fault.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The left operand.
    Left,
    /// The right operand.
    Right,
    /// Both together.
    Both,
}

/// A typing error: message, optional hint, and which operand to blame.
#[derive(Clone, Debug, PartialEq)]
pub struct TypeError {
    /// What is wrong.
    pub message: String,
    /// How to fix it, if known.
    pub hint: Option<String>,
    /// Where to point.
    pub side: Side,
}

fn err(side: Side, message: String, hint: Option<&str>) -> TypeError {
    TypeError { message, hint: hint.map(str::to_owned), side }
}

/// `true` for values that may appear in arithmetic at all.
fn arithmetic_operand(t: &Ty) -> bool {
    matches!(t, Ty::Num { .. } | Ty::System(_) | Ty::Signal | Ty::Waveform | Ty::Unknown)
}

/// Why a value cannot be an operand, if it cannot.
pub fn operand_error(t: &Ty) -> Option<(String, Option<&'static str>)> {
    Some(match t {
        Ty::Percent | Ty::PercentList => (
            "percent literals are only allowed as `perturb:` entries and `percent:` arguments"
                .to_owned(),
            Some("write the fraction as a number, e.g. `0.15` instead of `15%`"),
        ),
        Ty::Str | Ty::StrList => ("a string cannot be used in arithmetic".to_owned(), None),
        Ty::Bool => ("`true`/`false` cannot be used in arithmetic".to_owned(), None),
        Ty::Waveforms(_) => (
            "a list of time signals cannot be used in arithmetic".to_owned(),
            Some("combine the signals one by one, e.g. `[r1 + r2, d]`"),
        ),
        Ty::Block(_) | Ty::Blocks(_) => {
            ("uncertainty blocks can only be passed to `mussv`".to_owned(), None)
        }
        Ty::Interconnect { .. } => (
            "an interconnect cannot be used in arithmetic".to_owned(),
            Some("pass it to `hinfsyn`, `h2syn` or `musyn`"),
        ),
        Ty::Result(what) => {
            (format!("{} cannot be used in arithmetic", Ty::Result(what).describe()), None)
        }
        _ => return None,
    })
}

/// Type of `l op r` for `+`, `-`, `*`, `/`, and `^` (the exponent's constant value is `exp`).
pub fn binary(
    op: crate::ast::BinOp,
    l: &Type,
    r: &Type,
    exp: Option<f64>,
) -> Result<Type, TypeError> {
    use crate::ast::BinOp::*;
    for (t, side) in [(&l.ty, Side::Left), (&r.ty, Side::Right)] {
        if let Some((m, h)) = operand_error(t) {
            return Err(err(side, m, h));
        }
    }
    let uncertain = l.uncertain || r.uncertain;
    let done = |ty: Ty| Ok(Type { ty, uncertain });
    if l.ty.is_unknown() || r.ty.is_unknown() {
        return done(Ty::Unknown);
    }
    debug_assert!(arithmetic_operand(&l.ty) && arithmetic_operand(&r.ty));
    let sym = op.symbol();
    // Time signals: sums, and scaling or offsets by real constants.
    if matches!(l.ty, Ty::Waveform) || matches!(r.ty, Ty::Waveform) {
        let real_const = |t: &Type| t.ty.is_real_scalar() && !t.uncertain;
        let ok = match (op, &l.ty, &r.ty) {
            (Add | Sub, Ty::Waveform, Ty::Waveform) => true,
            (Add | Sub | Mul, Ty::Waveform, _) => real_const(r),
            (Add | Sub | Mul, _, Ty::Waveform) => real_const(l),
            (Div, Ty::Waveform, _) => real_const(r),
            _ => false,
        };
        if ok {
            return Ok(Type::of(Ty::Waveform));
        }
        return Err(err(
            Side::Both,
            format!(
                "`{sym}` is not defined between {} and {}",
                if l.uncertain { "an uncertain value".to_owned() } else { l.ty.describe() },
                if r.uncertain { "an uncertain value".to_owned() } else { r.ty.describe() }
            ),
            Some(
                "time signals add (`r + d`) and scale by real constants (`0.5 * r`); pass them to a system with `lsim(G, u: r)`",
            ),
        ));
    }
    // Signals: linear combinations, and systems/gains applied to signals.
    if matches!(l.ty, Ty::Signal) || matches!(r.ty, Ty::Signal) {
        return match (op, &l.ty, &r.ty) {
            (Add | Sub, Ty::Signal, Ty::Signal) => done(Ty::Signal),
            (Mul, Ty::Num { .. } | Ty::System(_), Ty::Signal) => done(Ty::Signal),
            (Div, Ty::Signal, Ty::Num { shape, .. }) if shape.is_scalar() => done(Ty::Signal),
            (Add | Sub, _, _) => Err(err(
                Side::Both,
                format!("cannot combine {} and {} with `{sym}`", l.ty.describe(), r.ty.describe()),
                Some("apply a system to a signal with `*`, e.g. `G * u`"),
            )),
            (Mul, Ty::Signal, _) => Err(err(
                Side::Both,
                format!("cannot multiply {} by {}", l.ty.describe(), r.ty.describe()),
                Some("systems act from the left: write `G * u`, not `u * G`"),
            )),
            _ => Err(err(
                Side::Both,
                format!(
                    "`{sym}` is not defined between {} and {}",
                    l.ty.describe(),
                    r.ty.describe()
                ),
                None,
            )),
        };
    }
    let (ls, rs) = match (l.ty.shape(), r.ty.shape()) {
        (Some(a), Some(b)) => (a, b),
        _ => return done(Ty::Unknown),
    };
    let system = matches!(l.ty, Ty::System(_)) || matches!(r.ty, Ty::System(_));
    let complex = matches!(l.ty, Ty::Num { complex: true, .. })
        || matches!(r.ty, Ty::Num { complex: true, .. });
    let make = |shape: Shape| if system { Ty::System(shape) } else { Ty::Num { shape, complex } };
    match op {
        Add | Sub => {
            if ls.is_scalar() {
                return done(make(rs));
            }
            if rs.is_scalar() {
                return done(make(ls));
            }
            if !dims_agree(ls.rows, rs.rows) || !dims_agree(ls.cols, rs.cols) {
                return Err(err(
                    Side::Both,
                    format!(
                        "cannot {} {} and {}",
                        if op == Add { "add" } else { "subtract" },
                        l.ty.describe(),
                        r.ty.describe()
                    ),
                    Some("both sides of `+`/`-` need the same size (or one side 1×1)"),
                ));
            }
            done(make(Shape { rows: ls.rows.or(rs.rows), cols: ls.cols.or(rs.cols) }))
        }
        Mul => {
            if ls.is_scalar() {
                return done(make(rs));
            }
            if rs.is_scalar() {
                return done(make(ls));
            }
            if !dims_agree(ls.cols, rs.rows) {
                return Err(err(
                    Side::Both,
                    format!(
                        "cannot multiply {ls} by {rs}: inner dimensions {} and {} differ",
                        dim(ls.cols),
                        dim(rs.rows)
                    ),
                    Some(
                        "the left operand needs as many columns (inputs) as the right one has rows (outputs)",
                    ),
                ));
            }
            done(make(Shape { rows: ls.rows, cols: rs.cols }))
        }
        Div => {
            if rs.is_scalar() {
                return done(make(ls));
            }
            if !rs.maybe_square() {
                return Err(err(
                    Side::Right,
                    format!("cannot divide by {}: it is not square", r.ty.describe()),
                    None,
                ));
            }
            if !dims_agree(ls.cols, rs.rows) {
                return Err(err(
                    Side::Both,
                    format!(
                        "cannot divide {ls} by {rs}: column counts {} and {} differ",
                        dim(ls.cols),
                        dim(rs.cols)
                    ),
                    None,
                ));
            }
            done(make(Shape { rows: ls.rows, cols: rs.cols }))
        }
        Pow => {
            if !matches!(&r.ty, Ty::Num { shape, complex: false } if shape.is_scalar())
                || r.uncertain
            {
                return Err(err(
                    Side::Right,
                    format!(
                        "the exponent must be a real scalar constant, found {}",
                        r.ty.describe()
                    ),
                    None,
                ));
            }
            if !ls.maybe_square() {
                return Err(err(
                    Side::Left,
                    format!("cannot raise {} to a power: it is not square", l.ty.describe()),
                    None,
                ));
            }
            if system || !ls.is_scalar() {
                match exp {
                    Some(e) if e.fract() == 0.0 => {}
                    Some(e) => {
                        return Err(err(
                            Side::Right,
                            format!(
                                "{} can only be raised to an integer power, not {e}",
                                l.ty.describe()
                            ),
                            None,
                        ));
                    }
                    None => {
                        return Err(err(
                            Side::Right,
                            format!("the power of {} must be a constant integer", l.ty.describe()),
                            None,
                        ));
                    }
                }
            }
            done(make(ls))
        }
    }
}

/// Combines the entries of a matrix literal into one type.
///
/// `rows[i][j]` are the entry types. Scalars, matrices and systems concatenate as block
/// matrices; percents form a [`Ty::PercentList`], blocks a [`Ty::Blocks`], signals a stacked
/// signal. On error, returns the row/entry index to blame and the message.
pub fn matrix(rows: &[Vec<Type>]) -> Result<Type, (usize, Option<usize>, String, Option<String>)> {
    let uncertain = rows.iter().flatten().any(|t| t.uncertain);
    let entries = || {
        rows.iter().enumerate().flat_map(|(i, r)| r.iter().enumerate().map(move |(j, t)| (i, j, t)))
    };
    let count = entries().count();
    if count == 0 {
        return Ok(Type::of(Ty::real(Shape::new(0, 0))));
    }
    if entries().any(|(_, _, t)| t.ty.is_unknown()) {
        return Ok(Type { ty: Ty::Unknown, uncertain });
    }
    let n_percent = entries().filter(|(_, _, t)| matches!(t.ty, Ty::Percent)).count();
    if n_percent > 0 {
        if n_percent == count {
            return Ok(Type::of(Ty::PercentList));
        }
        let (i, j, _) = entries().find(|(_, _, t)| !matches!(t.ty, Ty::Percent)).unwrap_or((
            0,
            0,
            &Type::UNKNOWN,
        ));
        return Err((
            i,
            Some(j),
            "percent literals cannot be mixed with other entries in a list".to_owned(),
            Some("write every entry with `%`, e.g. `[0%, 5%]`".to_owned()),
        ));
    }
    let n_str = entries().filter(|(_, _, t)| matches!(t.ty, Ty::Str)).count();
    if n_str > 0 {
        if n_str == count {
            return Ok(Type::of(Ty::StrList));
        }
        let (i, j, _) =
            entries().find(|(_, _, t)| !matches!(t.ty, Ty::Str)).unwrap_or((0, 0, &Type::UNKNOWN));
        return Err((
            i,
            Some(j),
            "strings cannot be mixed with other entries in a list".to_owned(),
            Some("write every entry as a string, e.g. `[\"json\", \"c\"]`".to_owned()),
        ));
    }
    if entries().any(|(_, _, t)| matches!(t.ty, Ty::Waveform)) {
        if let Some((i, j, t)) = entries().find(|(_, _, t)| {
            !matches!(t.ty, Ty::Waveform) && (!t.ty.is_real_scalar() || t.uncertain)
        }) {
            let m = format!("a list of time signals cannot contain {}", t.ty.describe());
            return Err((
                i,
                Some(j),
                m,
                Some("entries are signals (`sine(omega: 1)`) or real constants (`0`)".to_owned()),
            ));
        }
        if rows.len() > 1 && rows.iter().any(|r| r.len() > 1) {
            return Err((
                1,
                None,
                "a list of time signals must be a single row or a single column".to_owned(),
                Some("one signal per system input, in order: `[r, d]`".to_owned()),
            ));
        }
        return Ok(Type::of(Ty::Waveforms(u32::try_from(count).unwrap_or(u32::MAX))));
    }
    let n_block = entries().filter(|(_, _, t)| matches!(t.ty, Ty::Block(_))).count();
    if n_block > 0 {
        if n_block == count {
            let mut rows_sum = Some(0u32);
            let mut cols_sum = Some(0u32);
            for (_, _, t) in entries() {
                if let Ty::Block(s) = t.ty {
                    rows_sum = rows_sum.zip(s.rows).map(|(a, b)| a.saturating_add(b));
                    cols_sum = cols_sum.zip(s.cols).map(|(a, b)| a.saturating_add(b));
                }
            }
            return Ok(Type::of(Ty::Blocks(Shape { rows: rows_sum, cols: cols_sum })));
        }
        let (i, j, _) = entries().find(|(_, _, t)| !matches!(t.ty, Ty::Block(_))).unwrap_or((
            0,
            0,
            &Type::UNKNOWN,
        ));
        return Err((
            i,
            Some(j),
            "a block structure can only contain blocks (`full`, `rep`, `real`)".to_owned(),
            None,
        ));
    }
    for (i, j, t) in entries() {
        if let Some((m, h)) = operand_error(&t.ty) {
            let m = format!("{} cannot be a matrix entry ({m})", t.ty.describe());
            return Err((i, Some(j), m, h.map(str::to_owned)));
        }
    }
    if entries().any(|(_, _, t)| matches!(t.ty, Ty::Signal)) {
        if let Some((i, j, t)) = entries().find(|(_, _, t)| matches!(t.ty, Ty::System(_))) {
            let _ = t;
            return Err((
                i,
                Some(j),
                "systems and signals cannot be stacked together".to_owned(),
                Some("apply the system to a signal first, e.g. `G * u`".to_owned()),
            ));
        }
        return Ok(Type { ty: Ty::Signal, uncertain });
    }
    let system = entries().any(|(_, _, t)| matches!(t.ty, Ty::System(_)));
    let complex = entries().any(|(_, _, t)| matches!(t.ty, Ty::Num { complex: true, .. }));
    let all_scalar = entries().all(|(_, _, t)| t.ty.shape().is_some_and(Shape::is_scalar));
    let mut total_rows = Some(0u32);
    let mut width: Option<(usize, Dim)> = None;
    for (i, row) in rows.iter().enumerate() {
        let mut height: Dim = None;
        let mut row_cols = Some(0u32);
        for (j, t) in row.iter().enumerate() {
            let s = t.ty.shape().unwrap_or(Shape::UNKNOWN);
            if let (Some(h), Some(r)) = (height, s.rows)
                && h != r
            {
                return Err((
                    i,
                    Some(j),
                    format!("entries of row {} have different heights: {h} and {r} rows", i + 1),
                    None,
                ));
            }
            height = height.or(s.rows);
            row_cols = row_cols.zip(s.cols).map(|(a, b)| a.saturating_add(b));
        }
        total_rows = total_rows.zip(height).map(|(a, b)| a.saturating_add(b));
        match width {
            None => width = Some((i, row_cols)),
            Some((first, w)) => {
                if let (Some(w), Some(c)) = (w, row_cols)
                    && w != c
                {
                    let m = if all_scalar {
                        format!(
                            "row {} has {c} entr{} but row {} has {w}",
                            i + 1,
                            if c == 1 { "y" } else { "ies" },
                            first + 1
                        )
                    } else {
                        format!(
                            "row {} is {c} column{} wide but row {} is {w}",
                            i + 1,
                            if c == 1 { "" } else { "s" },
                            first + 1
                        )
                    };
                    return Err((
                        i,
                        None,
                        m,
                        Some("every row of a matrix needs the same number of columns".to_owned()),
                    ));
                }
                if w.is_none() {
                    width = Some((first, row_cols));
                }
            }
        }
    }
    let shape = Shape { rows: total_rows, cols: width.and_then(|(_, w)| w) };
    let ty = if system { Ty::System(shape) } else { Ty::Num { shape, complex } };
    Ok(Type { ty, uncertain })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ast::BinOp;

    fn num(r: u32, c: u32) -> Type {
        Type::of(Ty::real(Shape::new(r, c)))
    }

    #[test]
    fn shape_rules() {
        let t = binary(BinOp::Mul, &num(2, 3), &num(3, 4), None).unwrap();
        assert_eq!(t.ty, Ty::real(Shape::new(2, 4)));
        let e = binary(BinOp::Mul, &num(2, 3), &num(2, 2), None).unwrap_err();
        assert!(e.message.contains("inner dimensions 3 and 2"), "{}", e.message);
        assert!(binary(BinOp::Add, &num(2, 2), &num(1, 2), None).is_err());
        assert_eq!(
            binary(BinOp::Add, &num(1, 1), &num(3, 2), None).unwrap().ty,
            Ty::real(Shape::new(3, 2))
        );
        let sys = Type::of(Ty::System(Shape::SCALAR));
        assert!(binary(BinOp::Pow, &sys, &num(1, 1), Some(0.5)).is_err());
        assert_eq!(
            binary(BinOp::Pow, &sys, &num(1, 1), Some(2.0)).unwrap().ty,
            Ty::System(Shape::SCALAR)
        );
        let pct = Type::of(Ty::Percent);
        assert_eq!(binary(BinOp::Add, &num(1, 1), &pct, None).unwrap_err().side, Side::Right);
    }

    #[test]
    fn signal_rules() {
        let sig = Type::of(Ty::Signal);
        let sys = Type::of(Ty::System(Shape::SCALAR));
        assert_eq!(binary(BinOp::Mul, &sys, &sig, None).unwrap().ty, Ty::Signal);
        assert!(binary(BinOp::Mul, &sig, &sys, None).is_err());
        assert!(binary(BinOp::Add, &sig, &sys, None).is_err());
        assert!(binary(BinOp::Mul, &sig, &sig, None).is_err());
    }

    #[test]
    fn matrix_rules() {
        let s = || num(1, 1);
        let t = matrix(&[vec![s(), s()], vec![s(), s()]]).unwrap();
        assert_eq!(t.ty, Ty::real(Shape::new(2, 2)));
        let e = matrix(&[vec![s(), s()], vec![s(), s(), s()]]).unwrap_err();
        assert_eq!(e.2, "row 2 has 3 entries but row 1 has 2");
        let block = matrix(&[vec![num(2, 2), num(2, 1)], vec![num(1, 3)]]).unwrap();
        assert_eq!(block.ty, Ty::real(Shape::new(3, 3)));
        assert!(matrix(&[vec![num(2, 2), num(1, 1)]]).is_err());
        assert_eq!(matrix(&[vec![Type::of(Ty::Percent); 3]]).unwrap().ty, Ty::PercentList);
        assert!(matrix(&[vec![Type::of(Ty::Percent), s()]]).is_err());
    }
}
