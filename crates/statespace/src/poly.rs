//! Real polynomials $p(s) = c_0 s^n + c_1 s^{n-1} + \dots + c_n$ in one variable.
//!
//! Coefficients are stored **highest power first**, as MATLAB's `poly`/`roots`/`tf` and
//! python-control do: `Poly::new(vec![1.0, 10.0, 0.0625])` is `s² + 10 s + 0.0625`.
//!
//! * Evaluation at complex points uses Horner's rule.
//! * [`Poly::roots`] computes the eigenvalues of the (balanced) companion matrix, the method of
//!   MATLAB's `roots` (Edelman & Murakami, "Polynomial roots from companion matrix
//!   eigenvalues", Math. Comp. 64, 1995, show it is backward stable in the coefficients up to
//!   the balancing). Balancing is the diagonal scaling of Parlett & Reinsch, "Balancing a
//!   matrix for calculation of eigenvalues and eigenvectors", Numer. Math. 13, 1969.
//! * [`Poly::from_roots`] multiplies real linear factors and real quadratic factors of
//!   conjugate pairs, so a conjugate-closed root set gives exactly real coefficients.
//!
//! Invariant: the leading coefficient is nonzero (exact zeros at the top are stripped by every
//! constructor and operation); the zero polynomial has no coefficients at all.

use crate::error::{Result, SsError};
use crate::tol::{CONJUGATE_PAIR, POLY_CANCEL, POLY_TRIM};
use faer::{Mat, c64};
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// A polynomial with real coefficients, highest power first.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Poly {
    coeffs: Vec<f64>,
}

/// Strips exact zeros at the top.
fn strip(mut c: Vec<f64>) -> Vec<f64> {
    let first = c.iter().position(|&x| x != 0.0).unwrap_or(c.len());
    c.drain(..first);
    c
}

fn inf_norm(c: &[f64]) -> f64 {
    c.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

impl Poly {
    /// A polynomial from its coefficients, highest power first. Exact leading zeros are
    /// removed (`[0, 0, 1, 2]` is `s + 2`); an empty or all-zero vector is the zero polynomial.
    pub fn new(coeffs: Vec<f64>) -> Poly {
        Poly { coeffs: strip(coeffs) }
    }

    /// A polynomial from its coefficients, **lowest** power first (`[c_n, …, c_0]`).
    pub fn from_ascending(mut coeffs: Vec<f64>) -> Poly {
        coeffs.reverse();
        Poly::new(coeffs)
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { coeffs: Vec::new() }
    }

    /// The constant polynomial `1`.
    pub fn one() -> Poly {
        Poly::constant(1.0)
    }

    /// The constant polynomial `c`.
    pub fn constant(c: f64) -> Poly {
        Poly::new(vec![c])
    }

    /// The monomial `s` (the polynomial variable).
    pub fn s() -> Poly {
        Poly { coeffs: vec![1.0, 0.0] }
    }

    /// The monomial `c·s^k`.
    pub fn monomial(c: f64, k: usize) -> Poly {
        let mut v = vec![0.0; k + 1];
        v[0] = c;
        Poly::new(v)
    }

    /// Coefficients, highest power first (empty for the zero polynomial).
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// Coefficients, highest power first, padded with leading zeros to length `len`
    /// (unchanged when already at least that long).
    pub fn coeffs_padded(&self, len: usize) -> Vec<f64> {
        let mut v = vec![0.0; len.saturating_sub(self.coeffs.len())];
        v.extend_from_slice(&self.coeffs);
        v
    }

    /// Degree (0 for constants, and also 0 for the zero polynomial: test [`Poly::is_zero`]).
    pub fn degree(&self) -> usize {
        self.coeffs.len().saturating_sub(1)
    }

    /// `true` for the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.is_empty()
    }

    /// Leading coefficient (0 for the zero polynomial).
    pub fn leading(&self) -> f64 {
        self.coeffs.first().copied().unwrap_or(0.0)
    }

    /// `true` when every coefficient is finite.
    pub fn is_finite(&self) -> bool {
        self.coeffs.iter().all(|c| c.is_finite())
    }

    /// Largest absolute coefficient `‖p‖∞`.
    pub fn norm_inf(&self) -> f64 {
        inf_norm(&self.coeffs)
    }

    /// Value at a complex point, by Horner's rule.
    pub fn eval(&self, s: c64) -> c64 {
        self.coeffs.iter().fold(c64::new(0.0, 0.0), |acc, &c| acc * s + c64::new(c, 0.0))
    }

    /// Value at a real point, by Horner's rule.
    pub fn eval_real(&self, x: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * x + c)
    }

    /// Derivative `dp/ds`.
    pub fn derivative(&self) -> Poly {
        let n = self.degree();
        Poly::new(
            self.coeffs.iter().take(n).enumerate().map(|(k, &c)| c * (n - k) as f64).collect(),
        )
    }

    /// The polynomial divided by its leading coefficient, or `None` for the zero polynomial.
    pub fn monic(&self) -> Option<Poly> {
        let l = self.leading();
        if l == 0.0 {
            return None;
        }
        Some(Poly { coeffs: self.coeffs.iter().map(|c| c / l).collect() })
    }

    /// `c·p`.
    pub fn scale(&self, c: f64) -> Poly {
        Poly::new(self.coeffs.iter().map(|x| x * c).collect())
    }

    /// Drops leading coefficients with `|c_k| ≤ tol·‖p‖∞` (numerical noise at the top).
    ///
    /// # Tolerances
    /// `tol ≤ 0` → [`POLY_TRIM`](crate::tol::POLY_TRIM) = 100·ε.
    pub fn trim(&self, tol: f64) -> Poly {
        let tol = if tol > 0.0 { tol } else { POLY_TRIM };
        let thr = tol * self.norm_inf();
        let first = self.coeffs.iter().position(|x| x.abs() > thr).unwrap_or(self.coeffs.len());
        Poly { coeffs: self.coeffs[first..].to_vec() }
    }

    /// Polynomial division `self = q·divisor + r` with `deg r < deg divisor`.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] when `divisor` is the zero polynomial.
    pub fn div_rem(&self, divisor: &Poly) -> Result<(Poly, Poly)> {
        if divisor.is_zero() {
            return Err(SsError::InvalidArgument(
                "polynomial division by the zero polynomial".into(),
            ));
        }
        let n = self.coeffs.len();
        let m = divisor.coeffs.len();
        if n < m {
            return Ok((Poly::zero(), self.clone()));
        }
        let lead = divisor.coeffs[0];
        let mut r = self.coeffs.clone();
        let mut q = vec![0.0; n - m + 1];
        for k in 0..=n - m {
            let f = r[k] / lead;
            q[k] = f;
            r[k] = 0.0;
            for j in 1..m {
                r[k + j] -= f * divisor.coeffs[j];
            }
        }
        Ok((Poly::new(q), Poly::new(r[n - m + 1..].to_vec())))
    }

    /// The monic polynomial with the given roots, `∏ (s − rₖ)`.
    ///
    /// Real roots give linear factors, each conjugate pair `a ± jb` a real quadratic factor
    /// `s² − 2a s + a² + b²`, so the coefficients are real by construction.
    ///
    /// # Tolerances
    /// A root `r` is real when `|Im r| ≤ CONJUGATE_PAIR·|r|` and two roots are a pair when
    /// `|q − conj(r)| ≤ CONJUGATE_PAIR·|r|` ([`CONJUGATE_PAIR`](crate::tol::CONJUGATE_PAIR) = √ε).
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] when a non-real root has no conjugate partner or a root is
    /// not finite.
    ///
    /// # Example
    /// ```
    /// use faer::c64;
    /// use statespace::poly::Poly;
    /// let p = Poly::from_roots(&[c64::new(-1.0, 2.0), c64::new(-1.0, -2.0)]).unwrap();
    /// assert_eq!(p.coeffs(), &[1.0, 2.0, 5.0]);
    /// ```
    pub fn from_roots(roots: &[c64]) -> Result<Poly> {
        let mut used = vec![false; roots.len()];
        let mut p = Poly::one();
        for i in 0..roots.len() {
            if used[i] {
                continue;
            }
            let r = roots[i];
            if !(r.re.is_finite() && r.im.is_finite()) {
                return Err(SsError::InvalidArgument(format!("root {i} is not finite: {r}")));
            }
            used[i] = true;
            let tol = CONJUGATE_PAIR * r.norm();
            if r.im.abs() <= tol {
                p = &p * &Poly { coeffs: vec![1.0, -r.re] };
                continue;
            }
            let mut best: Option<(usize, f64)> = None;
            for j in i + 1..roots.len() {
                if used[j] {
                    continue;
                }
                let d = (roots[j] - r.conj()).norm();
                if d <= tol && best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((j, d));
                }
            }
            let Some((j, _)) = best else {
                return Err(SsError::InvalidArgument(format!(
                    "root {i} = {r} has no complex-conjugate partner among the {} roots, so the \
                     polynomial would not be real",
                    roots.len()
                )));
            };
            used[j] = true;
            let q = roots[j];
            let re = 0.5 * (r.re + q.re);
            let im = 0.5 * (r.im.abs() + q.im.abs());
            p = &p * &Poly { coeffs: vec![1.0, -2.0 * re, re * re + im * im] };
        }
        Ok(p)
    }

    /// The roots, as the eigenvalues of the balanced companion matrix.
    ///
    /// Exact zero trailing coefficients give exact zero roots; the remaining polynomial is made
    /// monic, its variable scaled so the product of the root moduli is 1, and the companion
    /// matrix balanced (Parlett–Reinsch) before faer's real eigenvalue solver runs. Complex
    /// roots come in exact conjugate pairs. A constant polynomial has no roots.
    ///
    /// # Errors
    /// * [`SsError::InvalidArgument`] for the zero polynomial or non-finite coefficients.
    /// * [`SsError::Linalg`] if the eigenvalue iteration does not converge.
    ///
    /// # Numerical aspects
    /// The computed roots are the exact roots of a polynomial whose coefficients are within a
    /// small multiple of `ε·‖p‖` of the given ones; a root of multiplicity `k` is therefore
    /// accurate to about `ε^{1/k}` only.
    pub fn roots(&self) -> Result<Vec<c64>> {
        if self.is_zero() {
            return Err(SsError::InvalidArgument(
                "the zero polynomial has no finite set of roots".into(),
            ));
        }
        if !self.is_finite() {
            return Err(SsError::InvalidArgument(format!(
                "polynomial coefficients must be finite, got {:?}",
                self.coeffs
            )));
        }
        let trailing = self.coeffs.iter().rev().take_while(|&&c| c == 0.0).count();
        let core = &self.coeffs[..self.coeffs.len() - trailing];
        let mut roots = vec![c64::new(0.0, 0.0); trailing];
        let d = core.len() - 1;
        if d == 0 {
            return Ok(roots);
        }
        let lead = core[0];
        let monic: Vec<f64> = core.iter().map(|c| c / lead).collect();
        if d == 1 {
            roots.push(c64::new(-monic[1], 0.0));
            return Ok(roots);
        }
        // Variable scaling s = α t with α = |c_d|^{1/d}: the roots t have unit geometric mean.
        let alpha = monic[d].abs().powf(1.0 / d as f64);
        let alpha = if alpha.is_finite() && alpha > 0.0 { alpha } else { 1.0 };
        let mut comp = Mat::<f64>::zeros(d, d);
        let mut scale = 1.0;
        for k in 1..=d {
            scale *= alpha;
            comp[(0, k - 1)] = -monic[k] / scale;
        }
        for i in 1..d {
            comp[(i, i - 1)] = 1.0;
        }
        // Parlett–Reinsch balancing by powers of two (exact: the eigenvalues are unchanged).
        let comp = linalg::balance::balance(comp.as_ref(), linalg::balance::BalanceJob::Scale)?.a;
        let ev = comp.eigenvalues().map_err(|_| SsError::NoConvergence {
            what: format!("eigenvalues of the {d}×{d} companion matrix"),
        })?;
        roots.extend(ev.into_iter().map(|z| z * alpha));
        Ok(roots)
    }

    /// The polynomial as text in the variable `var`, e.g. `s^2 + 10 s + 0.0625`.
    pub fn to_string_in(&self, var: &str) -> String {
        if self.is_zero() {
            return "0".into();
        }
        let n = self.degree();
        let mut out = String::new();
        for (k, &c) in self.coeffs.iter().enumerate() {
            if c == 0.0 {
                continue;
            }
            let pow = n - k;
            let mag = c.abs();
            if out.is_empty() {
                if c < 0.0 {
                    out.push('-');
                }
            } else {
                out.push_str(if c < 0.0 { " - " } else { " + " });
            }
            let term = match pow {
                0 => String::new(),
                1 => var.to_string(),
                _ => format!("{var}^{pow}"),
            };
            if pow == 0 {
                out.push_str(&format!("{mag}"));
            } else if mag == 1.0 {
                out.push_str(&term);
            } else {
                out.push_str(&format!("{mag} {term}"));
            }
        }
        out
    }
}

impl fmt::Display for Poly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.to_string_in("s"))
    }
}

/// Sum with cancellation-aware trimming of the top coefficients (see [`POLY_CANCEL`]).
fn add_coeffs(p: &[f64], q: &[f64], sign: f64) -> Poly {
    let n = p.len().max(q.len());
    let mut v = vec![0.0; n];
    for (k, &c) in p.iter().enumerate() {
        v[n - p.len() + k] += c;
    }
    for (k, &c) in q.iter().enumerate() {
        v[n - q.len() + k] += sign * c;
    }
    let thr = POLY_CANCEL * inf_norm(p).max(inf_norm(q));
    let first = v.iter().position(|x| x.abs() > thr).unwrap_or(n);
    Poly { coeffs: v[first..].to_vec() }
}

impl Add<&Poly> for &Poly {
    type Output = Poly;
    fn add(self, rhs: &Poly) -> Poly {
        add_coeffs(&self.coeffs, &rhs.coeffs, 1.0)
    }
}

impl Sub<&Poly> for &Poly {
    type Output = Poly;
    fn sub(self, rhs: &Poly) -> Poly {
        add_coeffs(&self.coeffs, &rhs.coeffs, -1.0)
    }
}

impl Mul<&Poly> for &Poly {
    type Output = Poly;
    fn mul(self, rhs: &Poly) -> Poly {
        if self.is_zero() || rhs.is_zero() {
            return Poly::zero();
        }
        let mut v = vec![0.0; self.coeffs.len() + rhs.coeffs.len() - 1];
        for (i, &a) in self.coeffs.iter().enumerate() {
            for (j, &b) in rhs.coeffs.iter().enumerate() {
                v[i + j] += a * b;
            }
        }
        Poly::new(v)
    }
}

impl Mul<f64> for &Poly {
    type Output = Poly;
    fn mul(self, rhs: f64) -> Poly {
        self.scale(rhs)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        Poly { coeffs: self.coeffs.iter().map(|c| -c).collect() }
    }
}

macro_rules! by_value {
    ($tr:ident, $m:ident) => {
        impl $tr<Poly> for Poly {
            type Output = Poly;
            fn $m(self, rhs: Poly) -> Poly {
                (&self).$m(&rhs)
            }
        }
        impl $tr<&Poly> for Poly {
            type Output = Poly;
            fn $m(self, rhs: &Poly) -> Poly {
                (&self).$m(rhs)
            }
        }
        impl $tr<Poly> for &Poly {
            type Output = Poly;
            fn $m(self, rhs: Poly) -> Poly {
                self.$m(&rhs)
            }
        }
    };
}
by_value!(Add, add);
by_value!(Sub, sub);
by_value!(Mul, mul);

impl Mul<f64> for Poly {
    type Output = Poly;
    fn mul(self, rhs: f64) -> Poly {
        self.scale(rhs)
    }
}

impl Neg for Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        -&self
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::Rng;
    use testkit::strategies::rng;

    fn sort_roots(mut r: Vec<c64>) -> Vec<c64> {
        r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        r
    }

    #[test]
    fn display_matches_matlab_style() {
        let p = Poly::new(vec![1.0, 10.0, 0.0625]);
        assert_eq!(p.to_string(), "s^2 + 10 s + 0.0625");
        assert_eq!(Poly::new(vec![-1.0, 0.0, -2.5, 1.0]).to_string(), "-s^3 - 2.5 s + 1");
        assert_eq!(Poly::zero().to_string(), "0");
        assert_eq!(Poly::new(vec![2.0, 0.0]).to_string_in("z"), "2 z");
    }

    #[test]
    fn leading_zeros_are_stripped_and_degree() {
        let p = Poly::new(vec![0.0, 0.0, 3.0, 1.0]);
        assert_eq!(p.coeffs(), &[3.0, 1.0]);
        assert_eq!(p.degree(), 1);
        assert!(Poly::new(vec![0.0, 0.0]).is_zero());
        assert_eq!(Poly::new(vec![1e-20, 1.0, 2.0]).trim(0.0).coeffs(), &[1.0, 2.0]);
        assert_eq!(Poly::new(vec![1e-3, 1.0, 2.0]).trim(0.0).degree(), 2);
        assert_eq!(Poly::from_ascending(vec![1.0, 2.0]).coeffs(), &[2.0, 1.0]);
    }

    #[test]
    fn arithmetic_and_cancellation() {
        let p = Poly::new(vec![1.0, 2.0, 1.0]);
        let q = Poly::new(vec![1.0, 1.0]);
        assert_eq!((&q * &q).coeffs(), p.coeffs());
        assert_eq!((&p - &p).coeffs(), &[] as &[f64]);
        assert_eq!((&p - &Poly::new(vec![1.0, 0.0, 0.0])).coeffs(), &[2.0, 1.0]);
        assert_eq!((p.clone() + q.clone()).coeffs(), &[1.0, 3.0, 2.0]);
        assert_eq!((-q.clone()).coeffs(), &[-1.0, -1.0]);
        assert_eq!((q.clone() * 2.0).coeffs(), &[2.0, 2.0]);
        assert_eq!(p.derivative().coeffs(), &[2.0, 2.0]);
        assert_eq!(
            Poly::new(vec![2.0, 4.0]).monic().map(|m| m.coeffs().to_vec()),
            Some(vec![1.0, 2.0])
        );
        assert!(Poly::zero().monic().is_none());
        let (quo, rem) = Poly::new(vec![1.0, 0.0, 0.0, -1.0]).div_rem(&q).unwrap();
        assert_eq!(quo.coeffs(), &[1.0, -1.0, 1.0]);
        assert_eq!(rem.coeffs(), &[-2.0]);
        assert!(p.div_rem(&Poly::zero()).is_err());
    }

    #[test]
    fn horner_eval() {
        let p = Poly::new(vec![1.0, 0.0, 1.0]);
        let v = p.eval(c64::new(0.0, 1.0));
        assert!(v.norm() < 1e-15);
        assert_eq!(p.eval_real(2.0), 5.0);
    }

    #[test]
    fn roots_of_joint_denominator() {
        // The paper's joint 1: s² + 10 s + 1/16 has roots −5 ± √(25 − 1/16).
        let r = sort_roots(Poly::new(vec![1.0, 10.0, 0.0625]).roots().unwrap());
        let disc = (25.0_f64 - 0.0625).sqrt();
        assert!((r[0].re - (-5.0 - disc)).abs() < 1e-13);
        assert!((r[1].re - (-5.0 + disc)).abs() < 1e-15);
        assert!(r.iter().all(|z| z.im == 0.0));
    }

    #[test]
    fn roots_with_zero_roots_and_constants() {
        let r = Poly::new(vec![1.0, -1.0, 0.0, 0.0]).roots().unwrap();
        assert_eq!(r.iter().filter(|z| z.norm() == 0.0).count(), 2);
        assert!(r.iter().any(|z| (z.re - 1.0).abs() < 1e-15));
        assert!(Poly::constant(3.0).roots().unwrap().is_empty());
        assert!(Poly::zero().roots().is_err());
        assert!(Poly::new(vec![1.0, f64::NAN]).roots().is_err());
    }

    #[test]
    fn from_roots_rejects_unpaired_complex() {
        let e = Poly::from_roots(&[c64::new(1.0, 1.0)]);
        assert!(matches!(e, Err(SsError::InvalidArgument(_))));
        assert!(Poly::from_roots(&[c64::new(f64::INFINITY, 0.0)]).is_err());
        assert_eq!(Poly::from_roots(&[]).unwrap().coeffs(), &[1.0]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn roots_from_roots_round_trip(seed in any::<u64>(), nreal in 0usize..5, npairs in 0usize..4) {
            let mut g = rng(seed);
            let mut roots = Vec::new();
            for _ in 0..nreal {
                roots.push(c64::new(g.random_range(-3.0..3.0), 0.0));
            }
            for _ in 0..npairs {
                let (re, im) = (g.random_range(-3.0..3.0), g.random_range(0.1..3.0));
                roots.push(c64::new(re, im));
                roots.push(c64::new(re, -im));
            }
            let p = Poly::from_roots(&roots).unwrap();
            prop_assert_eq!(p.degree(), roots.len());
            let back = p.roots().unwrap();
            prop_assert_eq!(back.len(), roots.len());
            // Each computed root annihilates p up to rounding (backward error), and the
            // rebuilt polynomial matches the original coefficients.
            let q = Poly::from_roots(&back).unwrap();
            let scale = p.norm_inf();
            for (a, b) in p.coeffs().iter().zip(q.coeffs()) {
                prop_assert!((a - b).abs() <= 1e-9 * scale, "{} vs {}", p, q);
            }
            for r in &back {
                let mag: f64 = p.coeffs().iter().enumerate()
                    .map(|(k, c)| c.abs() * r.norm().powi((p.degree() - k) as i32)).sum();
                prop_assert!(p.eval(*r).norm() <= 1e-10 * mag.max(1.0));
            }
        }

        #[test]
        fn product_roots_are_union(seed in any::<u64>()) {
            let mut g = rng(seed);
            let p = Poly::new((0..3).map(|_| g.random_range(-1.0..1.0)).collect::<Vec<_>>()).scale(1.0) + Poly::monomial(1.0, 3);
            let q = Poly::new(vec![1.0, g.random_range(-1.0..1.0)]);
            let pq = &p * &q;
            for r in q.roots().unwrap() {
                prop_assert!(pq.eval(r).norm() < 1e-12);
            }
            prop_assert_eq!(pq.degree(), p.degree() + q.degree());
        }
    }
}
