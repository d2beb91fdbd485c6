//! Transfer-function matrices $G(s) = [\,n_{ij}(s) / d_{ij}(s)\,]$ with real polynomial
//! entries (see [`Poly`]), in continuous (`s`) or discrete (`z`) time, with named signals.
//!
//! Each entry keeps its own denominator (MATLAB's `tf` and python-control's `TransferFunction`
//! do the same). Arithmetic is exact polynomial algebra without cancellation; call
//! [`Tf::minreal`] to cancel common zeros and poles, or convert to state space, whose
//! [`minreal`](crate::minreal::minreal) is the numerically reliable way to reduce a MIMO model.
//!
//! Invariant: every denominator is nonzero, all coefficients are finite, there are exactly
//! `m` input names and `p` output names.

use crate::error::{Result, SsError};
use crate::model::{Time, default_names};
use crate::poly::Poly;
use crate::tol::{CONJUGATE_PAIR, TF_CANCEL};
use faer::{Mat, MatRef, c64};
use std::fmt;

/// A `p × m` matrix of rational functions `num(i, j) / den(i, j)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Tf {
    num: Vec<Vec<Poly>>,
    den: Vec<Vec<Poly>>,
    ninputs: usize,
    time: Time,
    inputs: Vec<String>,
    outputs: Vec<String>,
}

/// Result of [`Tf::minreal`]: the reduced transfer function and what was cancelled.
#[derive(Debug, Clone)]
pub struct TfMinreal {
    /// The transfer function with common zero/pole factors removed entry by entry.
    pub tf: Tf,
    /// Number of zero–pole pairs cancelled, over all entries (a complex pair counts 2).
    pub cancelled: usize,
    /// Largest relative distance `|z − p| / max(1, |p|)` among the cancelled pairs (0 if none):
    /// how close the decision came to the tolerance.
    pub max_distance: f64,
    /// The relative tolerance that was used.
    pub tol: f64,
}

/// `names` as strings, checked to be `count` of them (`what` is "input" or "output").
fn checked_names<S: Into<String>>(
    names: impl IntoIterator<Item = S>,
    count: usize,
    what: &str,
) -> Result<Vec<String>> {
    let names: Vec<String> = names.into_iter().map(Into::into).collect();
    if names.len() != count {
        return Err(SsError::Dimension(format!(
            "{} {what} names given for a transfer matrix with {count} {what}s",
            names.len()
        )));
    }
    Ok(names)
}

fn check_time(time: Time) -> Result<()> {
    match time {
        Time::Discrete { ts } if !(ts.is_finite() && ts > 0.0) => Err(SsError::BadSampleTime(ts)),
        _ => Ok(()),
    }
}

/// `a/b + sign·c/d` without cancellation; a shared denominator is kept as is.
fn add_entries(a: &Poly, b: &Poly, c: &Poly, d: &Poly, sign: f64) -> (Poly, Poly) {
    if a.is_zero() {
        return (c.scale(sign), d.clone());
    }
    if c.is_zero() {
        return (a.clone(), b.clone());
    }
    if b == d {
        return (a + &c.scale(sign), b.clone());
    }
    (a * d + (c * b).scale(sign), b * d)
}

/// Text of `num / den` in the variable `var`, parenthesising multi-term polynomials.
fn rational_text(num: &Poly, den: &Poly, var: &str) -> String {
    let terms = |p: &Poly| p.coeffs().iter().filter(|&&c| c != 0.0).count();
    let n = num.to_string_in(var);
    if den.coeffs() == [1.0] {
        return n;
    }
    let d = den.to_string_in(var);
    let n = if terms(num) > 1 { format!("({n})") } else { n };
    let d = if terms(den) > 1 { format!("({d})") } else { d };
    format!("{n} / {d}")
}

/// Splits roots into real ones and one representative (`Im > 0`) per conjugate pair.
fn factor_roots(roots: &[c64]) -> Result<(Vec<f64>, Vec<c64>)> {
    let mut real = Vec::new();
    let mut upper = Vec::new();
    let mut lower = 0usize;
    for &r in roots {
        if r.im.abs() <= CONJUGATE_PAIR * r.norm() {
            real.push(r.re);
        } else if r.im > 0.0 {
            upper.push(r);
        } else {
            lower += 1;
        }
    }
    if lower != upper.len() {
        return Err(SsError::InvalidArgument(format!(
            "roots are not closed under conjugation: {} in the upper and {lower} in the lower half plane",
            upper.len()
        )));
    }
    Ok((real, upper))
}

/// Greedy cancellation of closest pairs within the relative tolerance; returns the kept
/// indices of each list, the number cancelled and the largest relative distance used.
fn cancel_pairs<T: Copy>(
    zs: &[T],
    ps: &[T],
    dist: impl Fn(T, T) -> f64,
    scale: impl Fn(T) -> f64,
    tol: f64,
) -> (Vec<bool>, Vec<bool>, usize, f64) {
    let mut pairs = Vec::new();
    for (i, &z) in zs.iter().enumerate() {
        for (j, &p) in ps.iter().enumerate() {
            let d = dist(z, p) / scale(p).max(1.0);
            if d <= tol {
                pairs.push((d, i, j));
            }
        }
    }
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut zk = vec![true; zs.len()];
    let mut pk = vec![true; ps.len()];
    let mut count = 0;
    let mut worst = 0.0_f64;
    for (d, i, j) in pairs {
        if zk[i] && pk[j] {
            zk[i] = false;
            pk[j] = false;
            count += 1;
            worst = worst.max(d);
        }
    }
    (zk, pk, count, worst)
}

fn poly_from_factors(real: &[f64], keep_r: &[bool], cplx: &[c64], keep_c: &[bool]) -> Result<Poly> {
    let mut roots = Vec::new();
    for (r, _) in real.iter().zip(keep_r).filter(|(_, k)| **k) {
        roots.push(c64::new(*r, 0.0));
    }
    for (r, _) in cplx.iter().zip(keep_c).filter(|(_, k)| **k) {
        roots.push(*r);
        roots.push(r.conj());
    }
    Poly::from_roots(&roots)
}

impl Tf {
    /// A continuous-time transfer matrix from rows of `(numerator, denominator)` entries.
    /// Inputs are named `u1, u2, …` and outputs `y1, y2, …`.
    ///
    /// # Errors
    /// * [`SsError::Dimension`] when the rows have different lengths.
    /// * [`SsError::ZeroDenominator`] for a zero denominator (at its row and column).
    /// * [`SsError::InvalidArgument`] for a non-finite coefficient.
    pub fn new(entries: Vec<Vec<(Poly, Poly)>>) -> Result<Tf> {
        Self::with_time(entries, Time::Continuous)
    }

    /// A transfer matrix in the given time domain.
    ///
    /// # Errors
    /// As [`Tf::new`], plus [`SsError::BadSampleTime`] for a bad sample time.
    pub fn with_time(entries: Vec<Vec<(Poly, Poly)>>, time: Time) -> Result<Tf> {
        check_time(time)?;
        let p = entries.len();
        let m = entries.first().map_or(0, Vec::len);
        let mut num = Vec::with_capacity(p);
        let mut den = Vec::with_capacity(p);
        for (i, row) in entries.into_iter().enumerate() {
            if row.len() != m {
                return Err(SsError::Dimension(format!(
                    "transfer matrix row {i} has {} entries but row 0 has {m}",
                    row.len()
                )));
            }
            let mut nr = Vec::with_capacity(m);
            let mut dr = Vec::with_capacity(m);
            for (j, (n, d)) in row.into_iter().enumerate() {
                if d.is_zero() {
                    return Err(SsError::ZeroDenominator { row: i, col: j });
                }
                if !n.is_finite() || !d.is_finite() {
                    return Err(SsError::InvalidArgument(format!(
                        "transfer function {i},{j} has a non-finite coefficient"
                    )));
                }
                nr.push(n);
                dr.push(d);
            }
            num.push(nr);
            den.push(dr);
        }
        Ok(Tf {
            num,
            den,
            ninputs: m,
            time,
            inputs: default_names("u", m),
            outputs: default_names("y", p),
        })
    }

    /// A transfer matrix from its parts (used by conversions that know `m` even when `p = 0`).
    pub(crate) fn from_parts(
        entries: Vec<Vec<(Poly, Poly)>>,
        ninputs: usize,
        time: Time,
        inputs: Vec<String>,
        outputs: Vec<String>,
    ) -> Result<Tf> {
        let mut t = Tf::with_time(entries, time)?;
        if t.noutputs() == 0 {
            t.ninputs = ninputs;
            t.inputs = default_names("u", ninputs);
        }
        t.with_input_names(inputs)?.with_output_names(outputs)
    }

    /// A single-input single-output transfer function `num / den`.
    ///
    /// # Errors
    /// As [`Tf::new`].
    ///
    /// # Example
    /// ```
    /// use statespace::{poly::Poly, tf::Tf};
    /// let g = Tf::siso(Poly::constant(1.2), Poly::new(vec![1.0, 10.0, 0.0625])).unwrap();
    /// assert_eq!(g.to_string(), "1.2 / (s^2 + 10 s + 0.0625)");
    /// ```
    pub fn siso(num: Poly, den: Poly) -> Result<Tf> {
        Tf::new(vec![vec![(num, den)]])
    }

    /// The SISO transfer function `k·∏(s − zᵢ) / ∏(s − pᵢ)` from zeros, poles and gain.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] when the zeros or the poles are not closed under complex
    /// conjugation (within [`CONJUGATE_PAIR`](crate::tol::CONJUGATE_PAIR)) or the gain is not
    /// finite.
    pub fn zpk(zeros: &[c64], poles: &[c64], gain: f64) -> Result<Tf> {
        if !gain.is_finite() {
            return Err(SsError::InvalidArgument(format!("zpk gain must be finite, got {gain}")));
        }
        let num = Poly::from_roots(zeros)?.scale(gain);
        let den = Poly::from_roots(poles)?;
        Tf::siso(num, den)
    }

    /// The Laplace variable `s` as a transfer function (build others as `Tf::s()` algebra).
    pub fn s() -> Tf {
        Tf {
            num: vec![vec![Poly::s()]],
            den: vec![vec![Poly::one()]],
            ninputs: 1,
            time: Time::Continuous,
            inputs: default_names("u", 1),
            outputs: default_names("y", 1),
        }
    }

    /// The shift variable `z` of a discrete system with sample time `ts`.
    ///
    /// # Errors
    /// [`SsError::BadSampleTime`] unless `ts` is finite and positive.
    pub fn z(ts: f64) -> Result<Tf> {
        Tf::s().with_time_domain(Time::Discrete { ts })
    }

    /// The static gain matrix `D` as a (continuous-time) transfer matrix.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] for non-finite entries.
    pub fn gain(d: MatRef<'_, f64>) -> Result<Tf> {
        let mut t = Tf::new(
            (0..d.nrows())
                .map(|i| (0..d.ncols()).map(|j| (Poly::constant(d[(i, j)]), Poly::one())).collect())
                .collect(),
        )?;
        // Keep the column count of a 0×m gain.
        t.ninputs = d.ncols();
        t.inputs = default_names("u", d.ncols());
        Ok(t)
    }

    /// The same entries in another time domain (no conversion).
    ///
    /// # Errors
    /// [`SsError::BadSampleTime`] for a bad discrete sample time.
    pub fn with_time_domain(mut self, time: Time) -> Result<Tf> {
        check_time(time)?;
        self.time = time;
        Ok(self)
    }

    /// Renames the inputs.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when the number of names is not the number of inputs.
    pub fn with_input_names<S: Into<String>>(
        mut self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Tf> {
        self.inputs = checked_names(names, self.ninputs, "input")?;
        Ok(self)
    }

    /// Renames the outputs.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when the number of names is not the number of outputs.
    pub fn with_output_names<S: Into<String>>(
        mut self,
        names: impl IntoIterator<Item = S>,
    ) -> Result<Tf> {
        self.outputs = checked_names(names, self.noutputs(), "output")?;
        Ok(self)
    }

    /// Number of outputs `p` (rows).
    pub fn noutputs(&self) -> usize {
        self.num.len()
    }
    /// Number of inputs `m` (columns).
    pub fn ninputs(&self) -> usize {
        self.ninputs
    }
    /// `true` for a 1×1 transfer function.
    pub fn is_siso(&self) -> bool {
        self.noutputs() == 1 && self.ninputs == 1
    }
    /// Time domain.
    pub fn time(&self) -> Time {
        self.time
    }
    /// Input signal names.
    pub fn input_names(&self) -> &[String] {
        &self.inputs
    }
    /// Output signal names.
    pub fn output_names(&self) -> &[String] {
        &self.outputs
    }

    fn check_index(&self, i: usize, j: usize) -> Result<()> {
        if i >= self.noutputs() || j >= self.ninputs {
            return Err(SsError::Dimension(format!(
                "entry ({i}, {j}) requested from a {}×{} transfer matrix",
                self.noutputs(),
                self.ninputs
            )));
        }
        Ok(())
    }

    /// Numerator of entry `(i, j)` (from input `j` to output `i`).
    ///
    /// # Errors
    /// [`SsError::Dimension`] for an index outside the matrix.
    pub fn num(&self, i: usize, j: usize) -> Result<&Poly> {
        self.check_index(i, j)?;
        Ok(&self.num[i][j])
    }

    /// Denominator of entry `(i, j)`.
    ///
    /// # Errors
    /// [`SsError::Dimension`] for an index outside the matrix.
    pub fn den(&self, i: usize, j: usize) -> Result<&Poly> {
        self.check_index(i, j)?;
        Ok(&self.den[i][j])
    }

    /// Entry `(i, j)` as a SISO transfer function (keeping its signal names and time domain).
    ///
    /// # Errors
    /// [`SsError::Dimension`] for an index outside the matrix.
    pub fn entry(&self, i: usize, j: usize) -> Result<Tf> {
        self.check_index(i, j)?;
        Ok(Tf {
            num: vec![vec![self.num[i][j].clone()]],
            den: vec![vec![self.den[i][j].clone()]],
            ninputs: 1,
            time: self.time,
            inputs: vec![self.inputs[j].clone()],
            outputs: vec![self.outputs[i].clone()],
        })
    }

    /// `true` when every entry has `deg num ≤ deg den` (a state-space realization exists).
    pub fn is_proper(&self) -> bool {
        self.entries().all(|(_, _, n, d)| n.is_zero() || n.degree() <= d.degree())
    }

    /// `true` when every entry has `deg num < deg den` or a zero numerator (`D = 0`).
    pub fn is_strictly_proper(&self) -> bool {
        self.entries().all(|(_, _, n, d)| n.is_zero() || n.degree() < d.degree())
    }

    /// Iterates over `(i, j, num, den)`.
    pub fn entries(&self) -> impl Iterator<Item = (usize, usize, &Poly, &Poly)> {
        self.num.iter().zip(&self.den).enumerate().flat_map(|(i, (nr, dr))| {
            nr.iter().zip(dr).enumerate().map(move |(j, (n, d))| (i, j, n, d))
        })
    }

    fn map_entries(&self, f: impl Fn(&Poly, &Poly) -> (Poly, Poly)) -> Tf {
        let mut out = self.clone();
        for i in 0..self.noutputs() {
            for j in 0..self.ninputs {
                let (n, d) = f(&self.num[i][j], &self.den[i][j]);
                out.num[i][j] = n;
                out.den[i][j] = d;
            }
        }
        out
    }

    /// Sum `self + other` (parallel connection), entry by entry. Keeps `self`'s signal names.
    ///
    /// # Errors
    /// [`SsError::Dimension`] for different sizes, [`SsError::TimeDomainMismatch`] for
    /// different time domains.
    pub fn plus(&self, other: &Tf) -> Result<Tf> {
        self.combine(other, 1.0)
    }

    /// Difference `self − other`, entry by entry. Keeps `self`'s signal names.
    ///
    /// # Errors
    /// As [`Tf::plus`].
    pub fn minus(&self, other: &Tf) -> Result<Tf> {
        self.combine(other, -1.0)
    }

    fn combine(&self, other: &Tf, sign: f64) -> Result<Tf> {
        let time = self.time.check_same(other.time)?;
        if self.noutputs() != other.noutputs() || self.ninputs != other.ninputs {
            return Err(SsError::Dimension(format!(
                "cannot add a {}×{} and a {}×{} transfer matrix",
                self.noutputs(),
                self.ninputs,
                other.noutputs(),
                other.ninputs
            )));
        }
        let mut out = self.clone();
        out.time = time;
        for i in 0..self.noutputs() {
            for j in 0..self.ninputs {
                let (n, d) = add_entries(
                    &self.num[i][j],
                    &self.den[i][j],
                    &other.num[i][j],
                    &other.den[i][j],
                    sign,
                );
                out.num[i][j] = n;
                out.den[i][j] = d;
            }
        }
        Ok(out)
    }

    /// Product `self · other`: the series connection "`other` first, then `self`", a matrix
    /// product of rational entries. A 1×1 factor multiplies every entry of the other one.
    /// Keeps `self`'s output names and `other`'s input names.
    ///
    /// # Errors
    /// [`SsError::Dimension`] when `self.ninputs() ≠ other.noutputs()` (and neither is 1×1),
    /// [`SsError::TimeDomainMismatch`] for different time domains.
    pub fn times(&self, other: &Tf) -> Result<Tf> {
        let time = self.time.check_same(other.time)?;
        if self.is_siso() && !other.is_siso() {
            let (a, b) = (&self.num[0][0], &self.den[0][0]);
            let mut out = other.map_entries(|n, d| (a * n, b * d));
            out.time = time;
            return Ok(out);
        }
        if other.is_siso() && !self.is_siso() {
            let (a, b) = (&other.num[0][0], &other.den[0][0]);
            let mut out = self.map_entries(|n, d| (n * a, d * b));
            out.time = time;
            return Ok(out);
        }
        if self.ninputs != other.noutputs() {
            return Err(SsError::Dimension(format!(
                "cannot multiply a {}×{} by a {}×{} transfer matrix",
                self.noutputs(),
                self.ninputs,
                other.noutputs(),
                other.ninputs
            )));
        }
        let (p, m) = (self.noutputs(), other.ninputs);
        let mut num = vec![vec![Poly::zero(); m]; p];
        let mut den = vec![vec![Poly::one(); m]; p];
        for i in 0..p {
            for j in 0..m {
                let (mut n, mut d) = (Poly::zero(), Poly::one());
                for k in 0..self.ninputs {
                    let tn = &self.num[i][k] * &other.num[k][j];
                    if tn.is_zero() {
                        continue;
                    }
                    let td = &self.den[i][k] * &other.den[k][j];
                    (n, d) = add_entries(&n, &d, &tn, &td, 1.0);
                }
                num[i][j] = n;
                den[i][j] = d;
            }
        }
        Ok(Tf {
            num,
            den,
            ninputs: m,
            time,
            inputs: other.inputs.clone(),
            outputs: self.outputs.clone(),
        })
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Tf {
        self.map_entries(|n, d| (n.scale(k), d.clone()))
    }

    /// `−self`.
    pub fn neg(&self) -> Tf {
        self.map_entries(|n, d| (-n, d.clone()))
    }

    /// Value `G(s)` at a complex point: `num(s)/den(s)` entry by entry (infinite or NaN at a
    /// pole).
    pub fn eval(&self, s: c64) -> Mat<c64> {
        Mat::from_fn(self.noutputs(), self.ninputs, |i, j| {
            self.num[i][j].eval(s) / self.den[i][j].eval(s)
        })
    }

    /// Frequency response `G(jω)` (continuous) or `G(e^{jω·ts})` (discrete) at each `ω` in rad/s.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] for a non-finite frequency.
    pub fn freqresp(&self, w: &[f64]) -> Result<Vec<Mat<c64>>> {
        w.iter()
            .map(|&wk| {
                if !wk.is_finite() {
                    return Err(SsError::InvalidArgument(format!(
                        "frequency must be finite, got {wk}"
                    )));
                }
                let s = match self.time {
                    Time::Continuous => c64::new(0.0, wk),
                    Time::Discrete { ts } => c64::new((wk * ts).cos(), (wk * ts).sin()),
                };
                Ok(self.eval(s))
            })
            .collect()
    }

    /// Steady-state gain `G(0)` (continuous) or `G(1)` (discrete). Factors `(s − s₀)` common to
    /// an entry's numerator and denominator are divided out first when they are exact (e.g.
    /// `s/s`); an entry with a pole at `s₀` otherwise gives `±∞` (or NaN for `0/0`).
    pub fn dcgain(&self) -> Mat<f64> {
        let s0 = if self.time.is_discrete() { 1.0 } else { 0.0 };
        let root = Poly::new(vec![1.0, -s0]);
        Mat::from_fn(self.noutputs(), self.ninputs, |i, j| {
            let (mut n, mut d) = (self.num[i][j].clone(), self.den[i][j].clone());
            while !n.is_zero() && n.eval_real(s0) == 0.0 && d.eval_real(s0) == 0.0 && d.degree() > 0
            {
                match (n.div_rem(&root), d.div_rem(&root)) {
                    (Ok((qn, _)), Ok((qd, _))) => {
                        n = qn;
                        d = qd;
                    }
                    _ => break,
                }
            }
            n.eval_real(s0) / d.eval_real(s0)
        })
    }

    /// The same transfer matrix with every denominator made monic (leading coefficient 1).
    pub fn normalize(&self) -> Tf {
        self.map_entries(|n, d| {
            let l = d.leading();
            (n.scale(1.0 / l), d.scale(1.0 / l))
        })
    }

    /// Cancels zeros and poles that coincide within a relative tolerance, entry by entry.
    ///
    /// Real zeros cancel real poles and conjugate pairs cancel conjugate pairs, so the result
    /// keeps real coefficients. Denominators come out monic; each entry's high-frequency gain
    /// `lead(num)/lead(den)` is kept. Entries with nothing to cancel are only normalised.
    ///
    /// # Tolerances
    /// `z` and `p` cancel when `|z − p| ≤ tol · max(1, |p|)`; `tol ≤ 0` →
    /// [`TF_CANCEL`](crate::tol::TF_CANCEL) = √ε. Roots of multiplicity `k` are only accurate
    /// to `ε^{1/k}`: use a larger tolerance to cancel repeated factors.
    ///
    /// # Errors
    /// * [`SsError::InvalidArgument`] for a NaN or infinite tolerance.
    /// * [`SsError::NoConvergence`] if a root computation fails.
    ///
    /// # Method
    /// Roots of numerator and denominator (companion eigenvalues, [`Poly::roots`]), then
    /// greedy matching of the closest pairs, as MATLAB's `minreal` for `tf`/`zpk` models.
    pub fn minreal(&self, tol: f64) -> Result<TfMinreal> {
        if !tol.is_finite() {
            return Err(SsError::InvalidArgument(format!(
                "cancellation tolerance must be finite, got {tol}"
            )));
        }
        let tol = if tol > 0.0 { tol } else { TF_CANCEL };
        let mut out = self.normalize();
        let mut cancelled = 0;
        let mut max_distance = 0.0_f64;
        for i in 0..self.noutputs() {
            for j in 0..self.ninputs {
                let (n, d) = (&out.num[i][j], &out.den[i][j]);
                if n.is_zero() {
                    out.den[i][j] = Poly::one();
                    continue;
                }
                let (zr, zc) = factor_roots(&n.roots()?)?;
                let (pr, pc) = factor_roots(&d.roots()?)?;
                let (kzr, kpr, c1, w1) =
                    cancel_pairs(&zr, &pr, |a, b| (a - b).abs(), f64::abs, tol);
                let (kzc, kpc, c2, w2) =
                    cancel_pairs(&zc, &pc, |a, b| (a - b).norm(), |p| p.norm(), tol);
                if c1 + c2 == 0 {
                    continue;
                }
                cancelled += c1 + 2 * c2;
                max_distance = max_distance.max(w1).max(w2);
                let gain = n.leading();
                let new_n = poly_from_factors(&zr, &kzr, &zc, &kzc)?.scale(gain);
                let new_d = poly_from_factors(&pr, &kpr, &pc, &kpc)?;
                out.num[i][j] = new_n;
                out.den[i][j] = new_d;
            }
        }
        Ok(TfMinreal { tf: out, cancelled, max_distance, tol })
    }
}

impl std::ops::Neg for &Tf {
    type Output = Tf;
    fn neg(self) -> Tf {
        Tf::neg(self)
    }
}

impl std::ops::Mul<f64> for &Tf {
    type Output = Tf;
    fn mul(self, k: f64) -> Tf {
        self.scale(k)
    }
}

impl fmt::Display for Tf {
    /// A SISO model prints as `num / den`; a MIMO model prints one line per entry,
    /// `y1 ← u1: num / den`. Discrete models use the variable `z`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let var = if self.time.is_discrete() { "z" } else { "s" };
        if self.is_siso() {
            return f.write_str(&rational_text(&self.num[0][0], &self.den[0][0], var));
        }
        let mut first = true;
        for (i, j, n, d) in self.entries() {
            if !first {
                writeln!(f)?;
            }
            first = false;
            write!(f, "{} ← {}: {}", self.outputs[i], self.inputs[j], rational_text(n, d, var))?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::Rng;
    use testkit::strategies::rng;

    fn p(c: &[f64]) -> Poly {
        Poly::new(c.to_vec())
    }

    fn close(a: c64, b: c64, tol: f64) -> bool {
        (a - b).norm() <= tol * (1.0 + b.norm())
    }

    #[test]
    fn joint_one_zpk_matches_polynomial_form() {
        // G(s) = 1.2 / (s² + 10 s + 1/16), the paper's joint 1.
        let disc = (25.0_f64 - 0.0625).sqrt();
        let poles = [c64::new(-5.0 + disc, 0.0), c64::new(-5.0 - disc, 0.0)];
        let g = Tf::zpk(&[], &poles, 1.2).unwrap();
        let den = g.den(0, 0).unwrap();
        assert!((den.coeffs()[1] - 10.0).abs() < 1e-13);
        assert!((den.coeffs()[2] - 0.0625).abs() < 1e-13);
        assert_eq!(g.num(0, 0).unwrap().coeffs(), &[1.2]);
        let dc = g.dcgain();
        assert!((dc[(0, 0)] - 1.2 / 0.0625).abs() < 1e-10);
        let h = Tf::siso(p(&[1.2]), p(&[1.0, 10.0, 0.0625])).unwrap();
        assert_eq!(h.to_string(), "1.2 / (s^2 + 10 s + 0.0625)");
        let s = c64::new(0.3, 2.0);
        assert!(close(g.eval(s)[(0, 0)], h.eval(s)[(0, 0)], 1e-13));
    }

    #[test]
    fn zero_denominator_and_size_errors() {
        assert_eq!(
            Tf::siso(p(&[1.0]), Poly::zero()),
            Err(SsError::ZeroDenominator { row: 0, col: 0 })
        );
        let e = Tf::new(vec![
            vec![(p(&[1.0]), p(&[1.0])), (p(&[1.0]), p(&[1.0, 0.0, 0.0]))],
            vec![(p(&[1.0]), p(&[0.0]))],
        ]);
        assert!(matches!(e, Err(SsError::Dimension(_))));
        let e = Tf::new(vec![vec![(p(&[1.0]), p(&[1.0])), (p(&[1.0]), p(&[0.0]))]]);
        assert_eq!(e, Err(SsError::ZeroDenominator { row: 0, col: 1 }));
        assert!(matches!(Tf::siso(p(&[f64::NAN]), p(&[1.0])), Err(SsError::InvalidArgument(_))));
        let a = Tf::gain(Mat::<f64>::identity(2, 2).as_ref()).unwrap();
        let b = Tf::gain(Mat::<f64>::identity(3, 3).as_ref()).unwrap();
        assert!(matches!(a.plus(&b), Err(SsError::Dimension(_))));
        assert!(matches!(a.times(&b), Err(SsError::Dimension(_))));
        assert!(matches!(
            Tf::s().plus(&Tf::z(0.1).unwrap()),
            Err(SsError::TimeDomainMismatch { .. })
        ));
        assert!(matches!(Tf::z(-1.0), Err(SsError::BadSampleTime(_))));
        assert!(a.num(2, 0).is_err());
        assert!(matches!(a.clone().with_input_names(["x"]), Err(SsError::Dimension(_))));
        assert!(Tf::zpk(&[c64::new(0.0, 1.0)], &[], 1.0).is_err());
    }

    #[test]
    fn s_algebra_builds_rational_functions() {
        // 1 / (s + 1) built as scalar / (s + 1) through times/plus.
        let s = Tf::s();
        let one = Tf::gain(Mat::<f64>::identity(1, 1).as_ref()).unwrap();
        let sp1 = s.plus(&one).unwrap();
        assert_eq!(sp1.num(0, 0).unwrap().coeffs(), &[1.0, 1.0]);
        let sq = sp1.times(&sp1).unwrap();
        assert_eq!(sq.num(0, 0).unwrap().coeffs(), &[1.0, 2.0, 1.0]);
        let diff = sq.minus(&sq).unwrap();
        assert!(diff.num(0, 0).unwrap().is_zero());
        assert_eq!((&sp1 * 2.0).num(0, 0).unwrap().coeffs(), &[2.0, 2.0]);
        assert_eq!((-&sp1).num(0, 0).unwrap().coeffs(), &[-1.0, -1.0]);
        assert_eq!(Tf::z(0.5).unwrap().to_string(), "z");
    }

    #[test]
    fn mimo_product_and_display() {
        let g = Tf::new(vec![
            vec![(p(&[1.0]), p(&[1.0, 1.0])), (p(&[2.0]), p(&[1.0, 2.0]))],
            vec![(Poly::zero(), p(&[1.0])), (p(&[1.0, 0.0]), p(&[1.0, 3.0]))],
        ])
        .unwrap()
        .with_input_names(["a", "b"])
        .unwrap();
        let k =
            Tf::gain(faer::mat![[1.0], [-1.0]].as_ref()).unwrap().with_input_names(["r"]).unwrap();
        let gk = g.times(&k).unwrap();
        assert_eq!((gk.noutputs(), gk.ninputs()), (2, 1));
        assert_eq!(gk.input_names(), &["r".to_string()]);
        let s = c64::new(0.1, 0.7);
        let direct = g.eval(s);
        let kv = k.eval(s);
        for i in 0..2 {
            let expect = direct[(i, 0)] * kv[(0, 0)] + direct[(i, 1)] * kv[(1, 0)];
            assert!(close(gk.eval(s)[(i, 0)], expect, 1e-14));
        }
        let text = g.to_string();
        assert!(text.contains("y1 ← a: 1 / (s + 1)"), "{text}");
        assert!(text.contains("y2 ← b: s / (s + 3)"), "{text}");
        // A SISO factor scales every entry.
        let two = Tf::siso(p(&[2.0]), p(&[1.0])).unwrap();
        assert_eq!(two.times(&g).unwrap().num(1, 1).unwrap().coeffs(), &[2.0, 0.0]);
        let w = g.freqresp(&[0.0, 1.0]).unwrap();
        assert!(close(w[1][(1, 1)], c64::new(0.0, 1.0) / c64::new(3.0, 1.0), 1e-15));
        assert!(g.freqresp(&[f64::NAN]).is_err());
    }

    #[test]
    fn dcgain_divides_exact_common_factors() {
        let g = Tf::siso(p(&[1.0, 0.0]), p(&[1.0, 2.0, 0.0])).unwrap();
        assert_eq!(g.dcgain()[(0, 0)], 0.5);
        let integ = Tf::siso(p(&[1.0]), p(&[1.0, 0.0])).unwrap();
        assert!(integ.dcgain()[(0, 0)].is_infinite());
        let gd = Tf::siso(p(&[1.0]), p(&[1.0, -0.5]))
            .unwrap()
            .with_time_domain(Time::Discrete { ts: 1.0 })
            .unwrap();
        assert_eq!(gd.dcgain()[(0, 0)], 2.0);
    }

    #[test]
    fn minreal_cancels_real_and_complex_pairs() {
        // (s + 2)(s² + 2s + 5) / ((s + 2)(s² + 2s + 5)(s + 1)) = 1 / (s + 1), times gain 3.
        let common = &p(&[1.0, 2.0]) * &p(&[1.0, 2.0, 5.0]);
        let g = Tf::siso(common.scale(3.0), &common * &p(&[2.0, 2.0])).unwrap();
        let r = g.minreal(0.0).unwrap();
        assert_eq!(r.cancelled, 3);
        let n = r.tf.num(0, 0).unwrap();
        let d = r.tf.den(0, 0).unwrap();
        assert_eq!(n.degree(), 0);
        assert!((n.coeffs()[0] - 1.5).abs() < 1e-12);
        assert!((d.coeffs()[1] - 1.0).abs() < 1e-12);
        assert!(r.max_distance <= r.tol);
        // Nothing to cancel: unchanged up to normalisation.
        let h = Tf::siso(p(&[1.0, 3.0]), p(&[2.0, 2.0])).unwrap();
        let rh = h.minreal(0.0).unwrap();
        assert_eq!(rh.cancelled, 0);
        assert_eq!(rh.tf.den(0, 0).unwrap().coeffs(), &[1.0, 1.0]);
        assert!(h.minreal(f64::NAN).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        #[test]
        fn minreal_keeps_response(seed in any::<u64>(), k in 1usize..4) {
            let mut g = rng(seed);
            let roots: Vec<c64> = (0..k).map(|_| c64::new(-g.random_range(0.5..3.0), 0.0)).collect();
            let common = Poly::from_roots(&roots).unwrap();
            let num = &common * &p(&[g.random_range(-2.0..2.0), 1.0]);
            let den = &common * &p(&[1.0, g.random_range(4.0..6.0), 7.0]);
            let t = Tf::siso(num, den).unwrap();
            let r = t.minreal(1e-6).unwrap();
            prop_assert_eq!(r.tf.den(0, 0).unwrap().degree(), 2);
            for _ in 0..4 {
                let s = c64::new(g.random_range(-0.3..0.3), g.random_range(-4.0..4.0));
                prop_assert!(close(r.tf.eval(s)[(0, 0)], t.eval(s)[(0, 0)], 1e-7));
            }
        }
    }
}
