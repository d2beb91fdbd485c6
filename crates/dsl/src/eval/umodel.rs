//! The uncertainty model carried by uncertain `.mu` values: an [`uncertain::Uss`] (an upper
//! LFT `F_u(M, Δ)` of the atoms), or, while every operand is SISO, an exact rational function
//! of `s` whose coefficients are static uncertain scalars.
//!
//! The rational form exists because the DSL writes uncertain plants coefficient by
//! coefficient — `tf(b, s^2 + 10*s + a)` — and `s` alone is not a proper system, so it has no
//! LFT. Polynomial arithmetic on uncertain coefficients (sums and products of 1×1 static
//! `Uss`, i.e. LFT algebra on constants) keeps `s^2 + 10*s + a` exact; when the value meets a
//! state-space model (`G * K`) or a job needs the system, [`UModel::to_uss`] realises it with
//! [`uncertain::utf()`] (observable canonical form with the coefficients pulled out, Zhou, Doyle
//! & Glover, *Robust and Optimal Control*, 1996, §10.2). From there on arithmetic is
//! [`uncertain`]'s LFT algebra (`plus`, `times`, `inverse`, `feedback`).

use statespace::interconnect::FeedbackSign;
use statespace::poly::Poly;
use uncertain::Uss;

use super::value::{VResult, Value};
use crate::ast::BinOp;

/// The uncertainty model of an uncertain value.
#[derive(Clone, Debug, PartialEq)]
pub enum UModel {
    /// A SISO rational function `num(s)/den(s)`, coefficients in ascending powers of `s`,
    /// each a 1×1 static [`Uss`].
    Rational {
        /// Numerator coefficients `n₀, n₁, …`.
        num: Vec<Uss>,
        /// Denominator coefficients `d₀, d₁, …` (never empty).
        den: Vec<Uss>,
    },
    /// A general uncertain system or matrix.
    Sys(Box<Uss>),
}

impl From<Uss> for UModel {
    fn from(u: Uss) -> UModel {
        UModel::Sys(Box::new(u))
    }
}

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// `true` for a certain coefficient equal to `x`.
fn is_const(c: &Uss, x: f64) -> bool {
    c.is_certain() && c.nominal().is_ok_and(|s| s.nstates() == 0 && s.d()[(0, 0)] == x)
}

/// The value of a certain constant coefficient.
fn const_value(c: &Uss) -> Option<f64> {
    if c.is_certain() {
        c.nominal().ok().filter(|s| s.nstates() == 0).map(|s| s.d()[(0, 0)])
    } else {
        None
    }
}

/// Drops certain zero coefficients of the highest powers (keeps at least one).
fn trim(mut p: Vec<Uss>) -> Vec<Uss> {
    while p.len() > 1 && p.last().is_some_and(|c| is_const(c, 0.0)) {
        p.pop();
    }
    p
}

fn poly_add(a: &[Uss], b: &[Uss], sign: f64) -> VResult<Vec<Uss>> {
    let n = a.len().max(b.len());
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let c = match (a.get(k), b.get(k)) {
            (Some(x), Some(y)) if sign > 0.0 => x.plus(y).map_err(err)?,
            (Some(x), Some(y)) => x.minus(y).map_err(err)?,
            (Some(x), None) => x.clone(),
            (None, Some(y)) => y.scale(sign).map_err(err)?,
            (None, None) => Uss::from(0.0),
        };
        out.push(c);
    }
    Ok(trim(out))
}

fn poly_mul(a: &[Uss], b: &[Uss]) -> VResult<Vec<Uss>> {
    if a.is_empty() || b.is_empty() {
        return Ok(vec![Uss::from(0.0)]);
    }
    let mut out: Vec<Option<Uss>> = vec![None; a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        if is_const(x, 0.0) {
            continue;
        }
        for (j, y) in b.iter().enumerate() {
            if is_const(y, 0.0) {
                continue;
            }
            let term = match (const_value(x), const_value(y)) {
                (Some(u), _) => y.scale(u).map_err(err)?,
                (_, Some(v)) => x.scale(v).map_err(err)?,
                _ => x.times(y).map_err(err)?,
            };
            out[i + j] = Some(match out[i + j].take() {
                Some(acc) => acc.plus(&term).map_err(err)?,
                None => term,
            });
        }
    }
    Ok(trim(out.into_iter().map(|c| c.unwrap_or_else(|| Uss::from(0.0))).collect()))
}

fn poly_scale(p: &[Uss], k: f64) -> VResult<Vec<Uss>> {
    p.iter().map(|c| c.scale(k).map_err(err)).collect()
}

/// Ascending coefficients of a (highest-power-first) [`Poly`].
fn certain_poly(p: &Poly) -> Vec<Uss> {
    if p.is_zero() {
        return vec![Uss::from(0.0)];
    }
    p.coeffs().iter().rev().map(|&c| Uss::from(c)).collect()
}

impl UModel {
    /// The model of a value: its own for uncertain values, the certain model otherwise.
    ///
    /// # Errors
    /// When the value is not a matrix or a system, or an uncertain value whose model could
    /// not be built (the reason is kept from where it failed).
    pub fn of(v: &Value) -> VResult<UModel> {
        match v {
            Value::Uncertain { model, .. } => model.as_ref().clone(),
            Value::Real(m) if m.nrows() == 1 && m.ncols() == 1 => {
                Ok(UModel::Rational { num: vec![Uss::from(m[(0, 0)])], den: vec![Uss::from(1.0)] })
            }
            Value::Real(m) => Ok(UModel::from(Uss::constant(m.clone()))),
            Value::Tf(t) if t.is_siso() => {
                let (n, d) = (t.num(0, 0).map_err(err)?, t.den(0, 0).map_err(err)?);
                Ok(UModel::Rational { num: certain_poly(n), den: certain_poly(d) })
            }
            Value::Tf(_) | Value::Ss(_) => Ok(UModel::from(Uss::certain(v.as_ss("the operand")?))),
            v => Err(format!("{} cannot be combined with uncertain values", v.describe())),
        }
    }

    /// The model as an uncertain system.
    ///
    /// # Errors
    /// An improper rational function (more zeros than poles), or a failure of
    /// [`uncertain::utf()`].
    pub fn to_uss(&self) -> VResult<Uss> {
        match self {
            UModel::Sys(u) => Ok(u.as_ref().clone()),
            UModel::Rational { num, den } => {
                let (num, den) = (trim(num.clone()), trim(den.clone()));
                // A zero numerator is the zero gain whatever the denominator (`utf` needs a
                // non-zero numerator).
                if num.iter().all(|c| is_const(c, 0.0)) {
                    return Ok(Uss::constant(faer::Mat::zeros(1, 1)));
                }
                if num.len() > den.len() {
                    return Err(format!(
                        "the uncertain transfer function is improper (numerator degree {}, denominator degree {})",
                        num.len() - 1,
                        den.len() - 1
                    ));
                }
                let desc = |p: &[Uss]| p.iter().rev().cloned().collect::<Vec<_>>();
                uncertain::utf(&desc(&num), &desc(&den)).map_err(err)
            }
        }
    }

    /// `l op r`.
    ///
    /// # Errors
    /// Sizes that do not fit, improper intermediate results, or non-integer powers.
    pub fn binary(op: BinOp, l: &UModel, r: &UModel) -> VResult<UModel> {
        if let (UModel::Rational { num: ln, den: ld }, UModel::Rational { num: rn, den: rd }) =
            (l, r)
        {
            return rational_binary(op, (ln, ld), (rn, rd), r);
        }
        let a = l.to_uss()?;
        if op == BinOp::Pow {
            let k = r.integer_exponent()?;
            return Ok(UModel::from(uss_pow(&a, k)?));
        }
        let b = r.to_uss()?;
        let scalar = |u: &Uss| u.noutputs() == 1 && u.ninputs() == 1;
        let out = match op {
            BinOp::Add | BinOp::Sub => {
                let (a, b) = (broadcast(&a, &b)?, broadcast(&b, &a)?);
                if op == BinOp::Add { a.plus(&b) } else { a.minus(&b) }
            }
            BinOp::Mul if scalar(&a) && !scalar(&b) && a.is_static() => {
                uncertain::uappend(&vec![&a; b.noutputs()]).and_then(|k| k.times(&b))
            }
            BinOp::Mul if scalar(&b) && !scalar(&a) && b.is_static() => {
                uncertain::uappend(&vec![&b; a.ninputs()]).and_then(|k| a.times(&k))
            }
            BinOp::Mul => a.times(&b),
            BinOp::Div => b.inverse().and_then(|bi| a.times(&bi)),
            BinOp::Pow => return Err("internal error: unexpected power".into()),
        };
        out.map(UModel::from).map_err(err)
    }

    /// `-m`.
    ///
    /// # Errors
    /// As [`Uss::neg`].
    pub fn negate(&self) -> VResult<UModel> {
        match self {
            UModel::Rational { num, den } => {
                Ok(UModel::Rational { num: poly_scale(num, -1.0)?, den: den.clone() })
            }
            UModel::Sys(u) => u.neg().map(UModel::from).map_err(err),
        }
    }

    /// `feedback(g, k)`: `g/(1 ± k g)`, exactly for rational functions.
    ///
    /// # Errors
    /// Sizes that do not fit or an ill-posed loop.
    pub fn feedback(g: &UModel, k: &UModel, positive: bool) -> VResult<UModel> {
        if let (UModel::Rational { num: gn, den: gd }, UModel::Rational { num: kn, den: kd }) =
            (g, k)
        {
            // g/(1 ∓ k g) = gn·kd / (gd·kd ∓ kn·gn).
            let num = poly_mul(gn, kd)?;
            let loop_gain = poly_mul(kn, gn)?;
            let den = poly_add(&poly_mul(gd, kd)?, &loop_gain, if positive { -1.0 } else { 1.0 })?;
            if den.iter().all(|c| is_const(c, 0.0)) {
                return Err("the feedback loop is ill-posed (1 ± k·g ≡ 0)".into());
            }
            return Ok(UModel::Rational { num, den });
        }
        let sign = if positive { FeedbackSign::Positive } else { FeedbackSign::Negative };
        uncertain::feedback(&g.to_uss()?, &k.to_uss()?, sign).map(UModel::from).map_err(err)
    }

    /// The model as an integer exponent (certain scalar).
    fn integer_exponent(&self) -> VResult<i64> {
        let e = match self {
            UModel::Rational { num, den } if num.len() == 1 && den.len() == 1 => {
                const_value(&num[0]).zip(const_value(&den[0])).map(|(n, d)| n / d)
            }
            _ => None,
        };
        match e {
            Some(e) if e.fract() == 0.0 && e.abs() <= f64::from(u16::MAX) => Ok(e as i64),
            _ => Err("an uncertain value can only be raised to a certain integer power".into()),
        }
    }
}

/// A 1×1 static operand added to a p×m one means that value in every entry.
fn broadcast(u: &Uss, other: &Uss) -> VResult<Uss> {
    let (p, m) = (other.noutputs(), other.ninputs());
    if u.noutputs() == 1 && u.ninputs() == 1 && u.is_static() && (p, m) != (1, 1) {
        let col = uncertain::uvconcat(&vec![u; p]).map_err(err)?;
        uncertain::uhconcat(&vec![&col; m]).map_err(err)
    } else {
        Ok(u.clone())
    }
}

fn uss_pow(a: &Uss, k: i64) -> VResult<Uss> {
    if a.noutputs() != a.ninputs() {
        return Err(format!(
            "cannot raise an uncertain system with {} outputs and {} inputs to a power",
            a.noutputs(),
            a.ninputs()
        ));
    }
    let base = if k < 0 { a.inverse().map_err(err)? } else { a.clone() };
    let mut out = Uss::constant(faer::Mat::identity(a.ninputs(), a.ninputs()));
    for _ in 0..k.unsigned_abs() {
        out = out.times(&base).map_err(err)?;
    }
    Ok(out)
}

type Ratio<'a> = (&'a [Uss], &'a [Uss]);

fn rational_binary(
    op: BinOp,
    (ln, ld): Ratio<'_>,
    (rn, rd): Ratio<'_>,
    r: &UModel,
) -> VResult<UModel> {
    let rat = |num: Vec<Uss>, den: Vec<Uss>| -> VResult<UModel> {
        // Keep a certain constant denominator at 1 so sums do not grow its degree.
        if den.len() == 1
            && let Some(d) = const_value(&den[0])
            && d != 0.0
        {
            return Ok(UModel::Rational {
                num: poly_scale(&num, 1.0 / d)?,
                den: vec![Uss::from(1.0)],
            });
        }
        if den.iter().all(|c| is_const(c, 0.0)) {
            return Err("division by a zero transfer function".into());
        }
        Ok(UModel::Rational { num: trim(num), den: trim(den) })
    };
    match op {
        BinOp::Add | BinOp::Sub => {
            let sign = if op == BinOp::Add { 1.0 } else { -1.0 };
            if ld == rd
                || (ld.len() == 1
                    && rd.len() == 1
                    && is_const(&ld[0], 1.0)
                    && is_const(&rd[0], 1.0))
            {
                return rat(poly_add(ln, rn, sign)?, ld.to_vec());
            }
            let num = poly_add(&poly_mul(ln, rd)?, &poly_mul(rn, ld)?, sign)?;
            rat(num, poly_mul(ld, rd)?)
        }
        BinOp::Mul => rat(poly_mul(ln, rn)?, poly_mul(ld, rd)?),
        BinOp::Div => {
            if rn.iter().all(|c| is_const(c, 0.0)) {
                return Err("division by a zero transfer function".into());
            }
            rat(poly_mul(ln, rd)?, poly_mul(ld, rn)?)
        }
        BinOp::Pow => {
            let k = r.integer_exponent()?;
            let (bn, bd) = if k < 0 { (ld, ln) } else { (ln, ld) };
            let (mut num, mut den) = (vec![Uss::from(1.0)], vec![Uss::from(1.0)]);
            for _ in 0..k.unsigned_abs() {
                num = poly_mul(&num, bn)?;
                den = poly_mul(&den, bd)?;
            }
            rat(num, den)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;
    use statespace::tf::Tf;
    use uncertain::{AtomValue, Range, usubs};

    fn at(u: &Uss, vals: &[(&str, AtomValue)], w: f64) -> c64 {
        let g = usubs(u, vals).unwrap().to_ss().unwrap();
        statespace::freq::evalfr(&g, c64::new(0.0, w)).unwrap()[(0, 0)]
    }

    #[test]
    fn polynomials_in_s_with_uncertain_coefficients() {
        // b/(s² + 10 s + a) built by DSL arithmetic equals the closed form at sampled values.
        let a = UModel::Rational {
            num: vec![uncertain::ureal("a", 1.0 / 16.0, Range::Percent(15.0)).unwrap()],
            den: vec![Uss::from(1.0)],
        };
        let b = UModel::Rational {
            num: vec![uncertain::ureal("b", 1.2, Range::Percent(15.0)).unwrap()],
            den: vec![Uss::from(1.0)],
        };
        let s = UModel::of(&Value::Tf(Tf::s())).unwrap();
        let s2 = UModel::binary(BinOp::Pow, &s, &UModel::of(&Value::scalar(2.0)).unwrap()).unwrap();
        let ten_s =
            UModel::binary(BinOp::Mul, &UModel::of(&Value::scalar(10.0)).unwrap(), &s).unwrap();
        let den = UModel::binary(BinOp::Add, &UModel::binary(BinOp::Add, &s2, &ten_s).unwrap(), &a)
            .unwrap();
        let g = UModel::binary(BinOp::Div, &b, &den).unwrap().to_uss().unwrap();
        assert_eq!((g.nstates(), g.atoms().len()), (2, 2));
        for (da, db, w) in [(1.0, -1.0, 0.3), (-0.5, 0.25, 2.0), (0.0, 0.0, 0.0)] {
            let (av, bv) = (1.0 / 16.0 * (1.0 + 0.15 * da), 1.2 * (1.0 + 0.15 * db));
            let vals = [("a", AtomValue::Normalized(da)), ("b", AtomValue::Normalized(db))];
            let s = c64::new(0.0, w);
            let want = c64::new(bv, 0.0) / (s * s + s * 10.0 + av);
            assert!((at(&g, &vals, w) - want).norm() < 1e-10 * want.norm());
        }
        // Unit feedback stays exact: b/(s² + 10 s + a + b).
        let one = UModel::of(&Value::scalar(1.0)).unwrap();
        let g_rat = UModel::binary(BinOp::Div, &b, &den).unwrap();
        let cl = UModel::feedback(&g_rat, &one, false).unwrap().to_uss().unwrap();
        assert_eq!(cl.nstates(), 2);
        let vals = [("a", AtomValue::Normalized(1.0)), ("b", AtomValue::Normalized(1.0))];
        let (av, bv) = (1.0 / 16.0 * 1.15, 1.2 * 1.15);
        assert!((at(&cl, &vals, 0.0).re - bv / (av + bv)).abs() < 1e-10);
    }

    #[test]
    fn improper_and_mixed_operands() {
        let s = UModel::of(&Value::Tf(Tf::s())).unwrap();
        let a = UModel::Rational {
            num: vec![uncertain::ureal("a", 2.0, Range::PlusMinus(0.5)).unwrap()],
            den: vec![Uss::from(1.0)],
        };
        let sa = UModel::binary(BinOp::Add, &s, &a).unwrap();
        assert!(sa.to_uss().unwrap_err().contains("improper"));
        // a · K with a state-space K goes through the LFT algebra.
        let k = Value::Ss(
            statespace::Ss::new(
                faer::mat![[-1.0]],
                faer::mat![[1.0]],
                faer::mat![[1.0]],
                faer::mat![[0.0]],
            )
            .unwrap(),
        );
        let ak = UModel::binary(BinOp::Mul, &a, &UModel::of(&k).unwrap()).unwrap();
        let UModel::Sys(u) = &ak else { panic!("{ak:?}") };
        assert!((at(u, &[("a", AtomValue::Real(2.5))], 0.0).re - 2.5).abs() < 1e-12);
        assert!(UModel::binary(BinOp::Pow, &a, &a).is_err());
    }
}
