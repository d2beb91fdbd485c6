//! Uncertain atoms: named real parameters, complex parameters and LTI dynamics, each with its
//! normalised block of Δ.
//!
//! # Normalisation
//! Every atom is written as an upper LFT of a normalised perturbation δ (or Δ̂) with
//! |δ| ≤ 1 (‖Δ̂‖∞ ≤ 1) covering exactly the stated uncertainty set:
//!
//! * **`ureal`** — real parameter p with range `[lo, hi]` around its nominal value.
//!   For a symmetric range (`Percent`, `PlusMinus`, or an `Interval` centred on the nominal)
//!   the map is affine,
//!   $$ p(\delta) = p_0 + h\,\delta,\qquad h = \tfrac{hi - lo}{2},\ \delta\in[-1,1]. $$
//!   For an `Interval` that is not centred on the nominal value an affine map cannot send δ = 0
//!   to the nominal *and* ±1 to the ends, so the map is the bilinear (Möbius) one
//!   $$ p(\delta) = p_0 + \frac{a\,\delta}{1 - b\,\delta},\quad
//!   a = \frac{2ul}{u+l},\ b = \frac{u-l}{u+l},\ u = hi - p_0,\ l = p_0 - lo, $$
//!   which is still an LFT (`M = [[b, 1], [a, p₀]]`), monotone on [−1, 1] (|b| < 1), and has
//!   p(0) = p₀, p(±1) = hi / lo (MATLAB `ureal` makes the same choice). It reduces to the
//!   affine map when u = l.
//! * **`ucomplex`** — complex parameter c = c₀ + r δ, |δ| ≤ 1, with a *real* nominal c₀ (the
//!   models of `statespace` are real). Its block is a complex scalar.
//! * **`ultidyn`** — an LTI uncertainty Δ(s) of size rows×cols with ‖Δ‖∞ ≤ `bound`,
//!   Δ = bound·Δ̂; with a weight W(s) (rows×rows, or SISO applied to each row) the atom's
//!   output is W·Δ, i.e. a frequency-shaped bound. Its block is a full complex block.
//!
//! A ureal or ucomplex used k times becomes one repeated scalar block δ·I_k. An ultidyn used k
//! times becomes k full blocks that are analysed as independent (μ has no repeated full
//! blocks; this is conservative) but substituted with one value.

use crate::error::{Result, UncertainError};
use crate::tol::ATOM_MATCH;
use dscale::Block;
use faer::Mat;
use statespace::Ss;

/// How the range of a [`ureal`](crate::ureal) is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// ± this many percent of |nominal| (nominal must be nonzero).
    Percent(f64),
    /// ± this absolute deviation.
    PlusMinus(f64),
    /// The interval `[lo, hi]`, which must contain the nominal value strictly inside.
    Interval(f64, f64),
}

/// What kind of uncertainty an atom is, with its defining numbers.
#[derive(Debug, Clone, PartialEq)]
pub enum AtomKind {
    /// A real parameter in `[lo, hi]` with nominal value `nominal` (`lo < nominal < hi`).
    Real {
        /// Nominal value (δ = 0).
        nominal: f64,
        /// Lower end of the range (δ = −1).
        lo: f64,
        /// Upper end of the range (δ = +1).
        hi: f64,
    },
    /// A complex parameter in the disc of `radius` around the real `nominal`.
    Complex {
        /// Nominal value (δ = 0).
        nominal: f64,
        /// Radius of the disc (δ on the unit circle).
        radius: f64,
    },
    /// Unknown stable LTI dynamics of size rows×cols with ‖Δ‖∞ ≤ bound, optionally shaped by
    /// a weight W (output W·Δ).
    Dynamics {
        /// Outputs of Δ.
        rows: usize,
        /// Inputs of Δ.
        cols: usize,
        /// H∞ bound.
        bound: f64,
        /// Optional rows×rows output weight.
        weight: Option<Box<Ss>>,
    },
}

/// A named uncertain element.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    name: String,
    kind: AtomKind,
}

fn bad(name: &str, problem: impl Into<String>) -> UncertainError {
    UncertainError::BadAtom { name: name.to_string(), problem: problem.into() }
}

fn close(x: f64, y: f64) -> bool {
    (x - y).abs() <= ATOM_MATCH * x.abs().max(y.abs()).max(1.0)
}

impl Atom {
    /// A real parameter (see the module documentation for the normalisation).
    ///
    /// # Errors
    /// [`UncertainError::BadAtom`] for an empty name, a non-finite number, a non-positive
    /// percentage or deviation, a percentage of a zero nominal, or an interval that does not
    /// contain the nominal strictly inside.
    pub fn real(name: &str, nominal: f64, range: Range) -> Result<Atom> {
        check_name(name)?;
        if !nominal.is_finite() {
            return Err(bad(name, format!("nominal value {nominal} is not finite")));
        }
        let (lo, hi) = match range {
            Range::Percent(p) => {
                if !(p.is_finite() && p > 0.0) {
                    return Err(bad(name, format!("percentage {p} must be finite and positive")));
                }
                if nominal == 0.0 {
                    return Err(bad(name, "a percentage range needs a nonzero nominal value"));
                }
                let h = nominal.abs() * p / 100.0;
                (nominal - h, nominal + h)
            }
            Range::PlusMinus(d) => {
                if !(d.is_finite() && d > 0.0) {
                    return Err(bad(name, format!("deviation {d} must be finite and positive")));
                }
                (nominal - d, nominal + d)
            }
            Range::Interval(lo, hi) => {
                if !(lo.is_finite() && hi.is_finite() && lo < nominal && nominal < hi) {
                    return Err(bad(
                        name,
                        format!(
                            "interval [{lo}, {hi}] must contain the nominal {nominal} strictly inside"
                        ),
                    ));
                }
                (lo, hi)
            }
        };
        Ok(Atom { name: name.to_string(), kind: AtomKind::Real { nominal, lo, hi } })
    }

    /// A complex parameter `nominal + radius·δ`, |δ| ≤ 1.
    ///
    /// # Errors
    /// [`UncertainError::BadAtom`] for an empty name, a non-finite nominal or a radius that is
    /// not finite and positive.
    pub fn complex(name: &str, nominal: f64, radius: f64) -> Result<Atom> {
        check_name(name)?;
        if !nominal.is_finite() {
            return Err(bad(name, format!("nominal value {nominal} is not finite")));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(bad(name, format!("radius {radius} must be finite and positive")));
        }
        Ok(Atom { name: name.to_string(), kind: AtomKind::Complex { nominal, radius } })
    }

    /// Unknown LTI dynamics, rows×cols, ‖Δ‖∞ ≤ `bound`, with an optional output weight that is
    /// rows×rows or SISO (then applied to every row).
    ///
    /// # Errors
    /// [`UncertainError::BadAtom`] for an empty name, a zero size, a bound that is not finite
    /// and positive, or a weight of the wrong size.
    pub fn dynamics(
        name: &str,
        rows: usize,
        cols: usize,
        bound: f64,
        weight: Option<&Ss>,
    ) -> Result<Atom> {
        check_name(name)?;
        if rows == 0 || cols == 0 {
            return Err(bad(name, format!("size {rows}×{cols} must be at least 1×1")));
        }
        if !(bound.is_finite() && bound > 0.0) {
            return Err(bad(name, format!("bound {bound} must be finite and positive")));
        }
        let weight = match weight {
            None => None,
            Some(w) if w.ninputs() == 1 && w.noutputs() == 1 && rows > 1 => {
                let copies: Vec<&Ss> = std::iter::repeat_n(w, rows).collect();
                Some(Box::new(statespace::interconnect::append(&copies)?))
            }
            Some(w) if w.ninputs() == rows && w.noutputs() == rows => Some(Box::new(w.clone())),
            Some(w) => {
                return Err(bad(
                    name,
                    format!(
                        "weight is {}×{} but must be SISO or {rows}×{rows}",
                        w.noutputs(),
                        w.ninputs()
                    ),
                ));
            }
        };
        Ok(Atom { name: name.to_string(), kind: AtomKind::Dynamics { rows, cols, bound, weight } })
    }

    /// The atom's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The atom's kind and defining numbers.
    pub fn kind(&self) -> &AtomKind {
        &self.kind
    }

    /// Rows of one copy of the atom's normalised block (outputs of Δ̂).
    pub fn rows(&self) -> usize {
        match self.kind {
            AtomKind::Dynamics { rows, .. } => rows,
            _ => 1,
        }
    }

    /// Columns of one copy of the atom's normalised block (inputs of Δ̂).
    pub fn cols(&self) -> usize {
        match self.kind {
            AtomKind::Dynamics { cols, .. } => cols,
            _ => 1,
        }
    }

    /// `true` for a scalar atom (real or complex), which repeats as δ·I_k.
    pub fn is_scalar(&self) -> bool {
        !matches!(self.kind, AtomKind::Dynamics { .. })
    }

    /// The μ blocks of this atom used `reps` times: one repeated scalar block, or `reps` full
    /// blocks for dynamics.
    pub fn blocks(&self, reps: usize) -> Vec<Block> {
        match self.kind {
            AtomKind::Real { .. } => vec![Block::RepeatedReal { size: reps }],
            AtomKind::Complex { .. } => vec![Block::RepeatedComplex { size: reps }],
            AtomKind::Dynamics { rows, cols, .. } => vec![Block::Full { rows, cols }; reps],
        }
    }

    /// Coefficients `(a, b)` of the bilinear map `p = p₀ + aδ/(1 − bδ)` of a real atom
    /// (`b = 0` for a symmetric range); `None` for other kinds.
    pub fn real_map(&self) -> Option<(f64, f64)> {
        match self.kind {
            AtomKind::Real { nominal, lo, hi } => {
                let (u, l) = (hi - nominal, nominal - lo);
                if close(u, l) {
                    Some((0.5 * (u + l), 0.0))
                } else {
                    Some((2.0 * u * l / (u + l), (u - l) / (u + l)))
                }
            }
            _ => None,
        }
    }

    /// The parameter value of a real or complex atom at the normalised real δ (own units).
    /// `None` for dynamics.
    pub fn value_at(&self, delta: f64) -> Option<f64> {
        match self.kind {
            AtomKind::Real { nominal, .. } => {
                let (a, b) = self.real_map()?;
                Some(nominal + a * delta / (1.0 - b * delta))
            }
            AtomKind::Complex { nominal, radius } => Some(nominal + radius * delta),
            AtomKind::Dynamics { .. } => None,
        }
    }

    /// The normalised δ of a real value in the atom's own units (inverse of
    /// [`Atom::value_at`]). `None` for dynamics or a value the bilinear map never reaches.
    pub fn normalize(&self, value: f64) -> Option<f64> {
        match self.kind {
            AtomKind::Real { nominal, .. } => {
                let (a, b) = self.real_map()?;
                let dp = value - nominal;
                let den = a + b * dp;
                (den != 0.0).then(|| dp / den)
            }
            AtomKind::Complex { nominal, radius } => Some((value - nominal) / radius),
            AtomKind::Dynamics { .. } => None,
        }
    }

    /// The LFT `M` of one copy of the atom, with inputs `(Δ̂ outputs, u)` and outputs
    /// `(Δ̂ inputs, y)`, so that the atom is `F_u(M, Δ̂)`.
    ///
    /// # Errors
    /// Only the errors of assembling the weight's realization ([`UncertainError::Ss`]).
    pub fn lft(&self) -> Result<Ss> {
        match &self.kind {
            AtomKind::Real { nominal, .. } => {
                let (a, b) = self.real_map().unwrap_or((0.0, 0.0));
                Ok(Ss::gain(faer::mat![[b, 1.0], [a, *nominal]]))
            }
            AtomKind::Complex { nominal, radius } => {
                Ok(Ss::gain(faer::mat![[0.0, 1.0], [*radius, *nominal]]))
            }
            AtomKind::Dynamics { rows, cols, bound, weight } => {
                let (r, c) = (*rows, *cols);
                // e = u (the Δ̂ input is the atom's input), y = bound·W·d.
                let mut d = Mat::<f64>::zeros(c + r, r + c);
                for i in 0..c {
                    d[(i, r + i)] = 1.0;
                }
                match weight {
                    None => {
                        for i in 0..r {
                            d[(c + i, i)] = *bound;
                        }
                        Ok(Ss::gain(d))
                    }
                    Some(w) => {
                        // States of W driven by d; y = bound·(C_w x + D_w d).
                        let n = w.nstates();
                        let mut b = Mat::<f64>::zeros(n, r + c);
                        let mut cc = Mat::<f64>::zeros(c + r, n);
                        for i in 0..n {
                            for j in 0..r {
                                b[(i, j)] = w.b()[(i, j)];
                            }
                        }
                        for i in 0..r {
                            for j in 0..n {
                                cc[(c + i, j)] = *bound * w.c()[(i, j)];
                            }
                            for j in 0..r {
                                d[(c + i, j)] = *bound * w.d()[(i, j)];
                            }
                        }
                        Ok(Ss::with_time(w.a().to_owned(), b, cc, d, w.time())?)
                    }
                }
            }
        }
    }

    /// `true` when `other` describes the same uncertainty (same kind and numbers to
    /// [`ATOM_MATCH`]); names are compared by the caller.
    pub fn same_as(&self, other: &Atom) -> bool {
        match (&self.kind, &other.kind) {
            (
                AtomKind::Real { nominal: n1, lo: l1, hi: h1 },
                AtomKind::Real { nominal: n2, lo: l2, hi: h2 },
            ) => close(*n1, *n2) && close(*l1, *l2) && close(*h1, *h2),
            (
                AtomKind::Complex { nominal: n1, radius: r1 },
                AtomKind::Complex { nominal: n2, radius: r2 },
            ) => close(*n1, *n2) && close(*r1, *r2),
            (
                AtomKind::Dynamics { rows: r1, cols: c1, bound: b1, weight: w1 },
                AtomKind::Dynamics { rows: r2, cols: c2, bound: b2, weight: w2 },
            ) => r1 == r2 && c1 == c2 && close(*b1, *b2) && w1 == w2,
            _ => false,
        }
    }
}

impl std::fmt::Display for Atom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.kind {
            AtomKind::Real { nominal, lo, hi } => {
                write!(f, "ureal `{}` = {nominal} in [{lo}, {hi}]", self.name)
            }
            AtomKind::Complex { nominal, radius } => {
                write!(f, "ucomplex `{}` = {nominal} ± {radius} (disc)", self.name)
            }
            AtomKind::Dynamics { rows, cols, bound, weight } => write!(
                f,
                "ultidyn `{}` {rows}×{cols}, ‖Δ‖∞ ≤ {bound}{}",
                self.name,
                if weight.is_some() { ", weighted" } else { "" }
            ),
        }
    }
}

fn check_name(name: &str) -> Result<()> {
    if name.trim().is_empty() {
        return Err(bad(name, "the name is empty"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symmetric_ranges_are_affine() {
        let a = Atom::real("k", 2.0, Range::Percent(50.0)).unwrap();
        assert_eq!(a.real_map(), Some((1.0, 0.0)));
        assert_eq!(a.value_at(-1.0), Some(1.0));
        assert_eq!(a.value_at(1.0), Some(3.0));
        let b = Atom::real("k", 2.0, Range::PlusMinus(1.0)).unwrap();
        assert!(a.same_as(&b));
    }

    #[test]
    fn asymmetric_interval_maps_ends_and_nominal() {
        let a = Atom::real("p", 1.0, Range::Interval(0.5, 3.0)).unwrap();
        let (_, b) = a.real_map().unwrap();
        assert!(b.abs() < 1.0 && b != 0.0);
        for (d, v) in [(-1.0, 0.5), (0.0, 1.0), (1.0, 3.0)] {
            assert!((a.value_at(d).unwrap() - v).abs() < 1e-14);
            assert!((a.normalize(v).unwrap() - d).abs() < 1e-14);
        }
        // The LFT reproduces the map.
        let m = a.lft().unwrap();
        let d = 0.3;
        let f = m.d()[(1, 1)] + m.d()[(1, 0)] * d / (1.0 - m.d()[(0, 0)] * d) * m.d()[(0, 1)];
        assert!((f - a.value_at(d).unwrap()).abs() < 1e-14);
    }

    #[test]
    fn bad_atoms_are_errors() {
        assert!(Atom::real("", 1.0, Range::Percent(10.0)).is_err());
        assert!(Atom::real("a", 0.0, Range::Percent(10.0)).is_err());
        assert!(Atom::real("a", 1.0, Range::PlusMinus(-1.0)).is_err());
        assert!(Atom::real("a", 1.0, Range::Interval(1.0, 2.0)).is_err());
        assert!(Atom::real("a", f64::NAN, Range::PlusMinus(1.0)).is_err());
        assert!(Atom::complex("c", 1.0, 0.0).is_err());
        assert!(Atom::dynamics("d", 0, 1, 1.0, None).is_err());
        let w = Ss::gain(faer::mat![[1.0, 0.0]]);
        assert!(Atom::dynamics("d", 2, 1, 1.0, Some(&w)).is_err());
    }
}
