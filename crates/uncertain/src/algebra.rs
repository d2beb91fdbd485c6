//! Algebra of uncertain systems: every operation combines the LFTs.
//!
//! For operands $F_u(M_i, \Delta_i)$ the result is $F_u(M, \operatorname{diag}(\Delta_i))$
//! with
//! $$ M = \operatorname{diag}(M_1, \dots, M_k) \star K, $$
//! where the channels of the block diagonal are reordered to `(d₁…d_k, u₁…u_k) →
//! (e₁…e_k, y₁…y_k)` and the static wiring K maps `(y₁…y_k, w)` to `(u₁…u_k, z)` (series,
//! sums, feedback, LFTs and concatenations are all such wirings; the star product is that of
//! [`statespace::star`], which checks well-posedness). Occurrences of one atom are then merged
//! into one repeated block ([`Uss::from_parts`]). The state of the result is the union of the
//! operands' states; no state or Δ channel is added by the wiring itself. Call
//! [`Uss::minreal`] to remove states made uncontrollable or unobservable by an interconnection.
//!
//! The inverse is the partial inversion of M in its external channels (Zhou, Doyle & Glover,
//! *Robust and Optimal Control*, 1996, §10.2: the inverse of an LFT is an LFT with the same Δ),
//! which needs the external feedthrough `D₂₂` of M to be invertible.
//!
//! Reference: K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall
//! 1996, ch. 10 (LFT algebra); the MATLAB Robust Control Toolbox (`uss` arithmetic).

use crate::error::{Result, UncertainError};
use crate::uss::{Occurrence, Uss};
use faer::Mat;
use statespace::interconnect::{Sum, append, select};
use statespace::{FeedbackSign, Ss};

/// One part of a wiring: an operand's external sizes and its offsets in `(y…, w)`/`(u…, z)`.
struct Part<'a> {
    uss: &'a Uss,
    /// Offset of this part's y in K's columns.
    y_off: usize,
    /// Offset of this part's u in K's rows.
    u_off: usize,
}

/// Closes `diag(parts)` with the static wiring `k` (rows `(u₁…u_k, z)`, columns
/// `(y₁…y_k, w)`), naming the new external channels.
fn wire(parts: &[&Uss], k: Mat<f64>, in_names: Vec<String>, out_names: Vec<String>) -> Result<Uss> {
    let ms: Vec<&Ss> = parts.iter().map(|u| u.lft_matrix()).collect();
    let p = append(&ms)?;
    // Reorder to (d…, u…) → (e…, y…).
    let (mut d_in, mut u_in, mut e_out, mut y_out) = (vec![], vec![], vec![], vec![]);
    let (mut ioff, mut ooff) = (0, 0);
    for u in parts {
        let (r, c) = (u.delta_rows(), u.delta_cols());
        let (mi, mo) = (u.lft_matrix().ninputs(), u.lft_matrix().noutputs());
        d_in.extend(ioff..ioff + r);
        u_in.extend(ioff + r..ioff + mi);
        e_out.extend(ooff..ooff + c);
        y_out.extend(ooff + c..ooff + mo);
        ioff += mi;
        ooff += mo;
    }
    let (ny, nu) = (y_out.len(), u_in.len());
    let inputs: Vec<usize> = d_in.into_iter().chain(u_in).collect();
    let outputs: Vec<usize> = e_out.into_iter().chain(y_out).collect();
    let p = select(&p, &outputs, &inputs)?;
    let (nw, nz) = (k.ncols() - ny, k.nrows() - nu);
    let kss = Ss::gain(k).with_input_names(
        (0..ny).map(|i| format!("y{i}")).chain(in_names.iter().cloned()).collect::<Vec<_>>(),
    )?;
    let kss = kss.with_output_names(
        (0..nu).map(|i| format!("u{i}")).chain(out_names.iter().cloned()).collect::<Vec<_>>(),
    )?;
    debug_assert_eq!((nw, nz), (in_names.len(), out_names.len()));
    let m = statespace::star(&p, &kss, ny, nu)?;
    let occ: Vec<Occurrence> = parts.iter().flat_map(|u| u.atoms().iter().cloned()).collect();
    Uss::from_parts(m, occ)
}

/// Offsets of each part's y (columns of K) and u (rows of K).
fn layout<'a>(parts: &[&'a Uss]) -> (Vec<Part<'a>>, usize, usize) {
    let (mut y, mut u) = (0, 0);
    let mut out = Vec::new();
    for p in parts {
        out.push(Part { uss: p, y_off: y, u_off: u });
        y += p.noutputs();
        u += p.ninputs();
    }
    (out, y, u)
}

fn dim_err(op: &'static str, detail: String) -> UncertainError {
    UncertainError::Dimension { op, detail }
}

fn size(u: &Uss) -> String {
    format!("{}×{}", u.noutputs(), u.ninputs())
}

impl Uss {
    /// Sum `self + other` (MATLAB `+`, `parallel`): the inputs are shared, the outputs add.
    ///
    /// # Errors
    /// [`UncertainError::Dimension`] for different sizes; [`UncertainError::AtomConflict`] for
    /// clashing atom names; [`UncertainError::Ss`] for different time domains.
    pub fn plus(&self, other: &Uss) -> Result<Uss> {
        self.sum_with(other, 1.0, "plus")
    }

    /// Difference `self − other`.
    ///
    /// # Errors
    /// As [`Uss::plus`].
    pub fn minus(&self, other: &Uss) -> Result<Uss> {
        self.sum_with(other, -1.0, "minus")
    }

    fn sum_with(&self, other: &Uss, sign: f64, op: &'static str) -> Result<Uss> {
        if self.noutputs() != other.noutputs() || self.ninputs() != other.ninputs() {
            return Err(dim_err(op, format!("sizes {} and {} differ", size(self), size(other))));
        }
        let (p, m) = (self.noutputs(), self.ninputs());
        let (l, ny, nu) = layout(&[self, other]);
        let mut k = Mat::<f64>::zeros(nu + p, ny + m);
        for part in &l {
            for j in 0..m {
                k[(part.u_off + j, ny + j)] = 1.0;
            }
        }
        for i in 0..p {
            k[(nu + i, l[0].y_off + i)] = 1.0;
            k[(nu + i, l[1].y_off + i)] = sign;
        }
        wire(&[self, other], k, self.input_names().to_vec(), self.output_names().to_vec())
    }

    /// Product `self · other` (MATLAB `*`): `other` first, then `self`.
    ///
    /// # Errors
    /// [`UncertainError::Dimension`] when `self` has not as many inputs as `other` has
    /// outputs; otherwise as [`Uss::plus`].
    pub fn times(&self, other: &Uss) -> Result<Uss> {
        if self.ninputs() != other.noutputs() {
            return Err(dim_err(
                "times",
                format!(
                    "{} · {}: the left factor needs {} inputs, the right gives {} outputs",
                    size(self),
                    size(other),
                    self.ninputs(),
                    other.noutputs()
                ),
            ));
        }
        let (l, ny, nu) = layout(&[self, other]);
        let (m, p) = (other.ninputs(), self.noutputs());
        let mut k = Mat::<f64>::zeros(nu + p, ny + m);
        for i in 0..self.ninputs() {
            k[(l[0].u_off + i, l[1].y_off + i)] = 1.0; // u_self = y_other
        }
        for j in 0..m {
            k[(l[1].u_off + j, ny + j)] = 1.0; // u_other = w
        }
        for i in 0..p {
            k[(nu + i, l[0].y_off + i)] = 1.0; // z = y_self
        }
        wire(&[self, other], k, other.input_names().to_vec(), self.output_names().to_vec())
    }

    /// `k · self` for a real scalar k.
    ///
    /// # Errors
    /// [`UncertainError::InvalidArgument`] for a non-finite k.
    pub fn scale(&self, k: f64) -> Result<Uss> {
        if !k.is_finite() {
            return Err(UncertainError::InvalidArgument(format!("scale factor {k} is not finite")));
        }
        let (p, m) = (self.noutputs(), self.ninputs());
        let mut w = Mat::<f64>::zeros(m + p, p + m);
        for j in 0..m {
            w[(j, p + j)] = 1.0;
        }
        for i in 0..p {
            w[(m + i, i)] = k;
        }
        wire(&[self], w, self.input_names().to_vec(), self.output_names().to_vec())
    }

    /// `−self`.
    ///
    /// # Errors
    /// None in practice (as [`Uss::scale`]).
    pub fn neg(&self) -> Result<Uss> {
        self.scale(-1.0)
    }

    /// The inverse system (MATLAB `inv`): y = F_u(M, Δ) u ⇔ u = F_u(M̃, Δ) y, with M̃ the
    /// partial inverse of M in its external channels.
    ///
    /// # Errors
    /// [`UncertainError::Dimension`] for a non-square system; [`UncertainError::Ss`]
    /// (`NotInvertible`) when the external feedthrough `D₂₂` is singular.
    pub fn inverse(&self) -> Result<Uss> {
        let (p, m) = (self.noutputs(), self.ninputs());
        if p != m {
            return Err(dim_err("inverse", format!("the system is {} and not square", size(self))));
        }
        let mm = self.lft_matrix();
        let (r, c) = (self.delta_rows(), self.delta_cols());
        let n = mm.nstates();
        let (a, b, cc, d) = (mm.a(), mm.b(), mm.c(), mm.d());
        let d22 = d.submatrix(c, r, p, m).to_owned();
        let inv = statespace::interconnect::inverse(&Ss::gain(d22.clone())).map_err(|_| {
            UncertainError::Ss(statespace::SsError::NotInvertible(format!(
                "inverse: the external feedthrough D22 ({p}×{m}) of the LFT is singular"
            )))
        })?;
        let di = inv.d().to_owned();
        let b1 = b.subcols(0, r);
        let b2 = b.subcols(r, m);
        let c1 = cc.subrows(0, c);
        let c2 = cc.subrows(c, p);
        let d11 = d.submatrix(0, 0, c, r);
        let d12 = d.submatrix(0, r, c, m);
        let d21 = d.submatrix(c, 0, p, r);
        let b2di = b2 * &di;
        let d12di = d12 * &di;
        let na = a - &b2di * c2;
        let mut nb = Mat::<f64>::zeros(n, r + p);
        nb.as_mut().subcols_mut(0, r).copy_from(b1 - &b2di * d21);
        nb.as_mut().subcols_mut(r, p).copy_from(&b2di);
        let mut nc = Mat::<f64>::zeros(c + m, n);
        nc.as_mut().subrows_mut(0, c).copy_from(c1 - &d12di * c2);
        nc.as_mut().subrows_mut(c, m).copy_from(-(&di * c2));
        let mut nd = Mat::<f64>::zeros(c + m, r + p);
        nd.as_mut().submatrix_mut(0, 0, c, r).copy_from(d11 - &d12di * d21);
        nd.as_mut().submatrix_mut(0, r, c, p).copy_from(&d12di);
        nd.as_mut().submatrix_mut(c, 0, m, r).copy_from(-(&di * d21));
        nd.as_mut().submatrix_mut(c, r, m, p).copy_from(&di);
        let inv_m = Ss::with_time(na, nb, nc, nd, mm.time())?;
        let in_names: Vec<String> =
            mm.input_names()[..r].iter().chain(self.output_names()).cloned().collect();
        let out_names: Vec<String> =
            mm.output_names()[..c].iter().chain(self.input_names()).cloned().collect();
        let inv_m = inv_m.with_input_names(in_names)?.with_output_names(out_names)?;
        Uss::from_parts(inv_m, self.atoms().to_vec())
    }
}

/// Series connection: `g1` first, then `g2` (the product `g2 · g1`, MATLAB `series`).
///
/// # Errors
/// As [`Uss::times`].
pub fn series(g1: &Uss, g2: &Uss) -> Result<Uss> {
    g2.times(g1)
}

/// Parallel connection `g1 + g2` (MATLAB `parallel`).
///
/// # Errors
/// As [`Uss::plus`].
pub fn parallel(g1: &Uss, g2: &Uss) -> Result<Uss> {
    g1.plus(g2)
}

/// Feedback loop `y = G (w ± K y)` (MATLAB `feedback(G, K)`, negative by default sign).
///
/// # Errors
/// [`UncertainError::Dimension`] unless K is (inputs of G)×(outputs of G);
/// [`UncertainError::Ss`] (`IllPosed`) for a singular algebraic loop at Δ = 0.
pub fn feedback(g: &Uss, k: &Uss, sign: FeedbackSign) -> Result<Uss> {
    let (p, m) = (g.noutputs(), g.ninputs());
    if k.noutputs() != m || k.ninputs() != p {
        return Err(dim_err(
            "feedback",
            format!("G is {} so K must be {m}×{p}, but K is {}", size(g), size(k)),
        ));
    }
    let (l, ny, nu) = layout(&[g, k]);
    let mut w = Mat::<f64>::zeros(nu + p, ny + m);
    for j in 0..m {
        w[(l[0].u_off + j, ny + j)] = 1.0; // u_G = w …
        w[(l[0].u_off + j, l[1].y_off + j)] = sign.value(); // … ± y_K
    }
    for i in 0..p {
        w[(l[1].u_off + i, l[0].y_off + i)] = 1.0; // u_K = y_G
        w[(nu + i, l[0].y_off + i)] = 1.0; // z = y_G
    }
    wire(&[g, k], w, g.input_names().to_vec(), g.output_names().to_vec())
}

/// Redheffer star product (MATLAB `lft(p1, p2, nu, ny)`): the last `nu` outputs of `p1`
/// drive the first `nu` inputs of `p2`, and the first `ny` outputs of `p2` drive the last `ny`
/// inputs of `p1`. See [`statespace::star`] for the channel order.
///
/// # Errors
/// [`UncertainError::Dimension`] when the counts exceed the channels;
/// [`UncertainError::Ss`] (`IllPosed`) for a singular loop at Δ = 0.
pub fn star(p1: &Uss, p2: &Uss, nu: usize, ny: usize) -> Result<Uss> {
    let (m1, q1, m2, q2) = (p1.ninputs(), p1.noutputs(), p2.ninputs(), p2.noutputs());
    if nu > q1 || nu > m2 || ny > m1 || ny > q2 {
        return Err(dim_err(
            "star",
            format!(
                "cannot connect {nu} outputs of P1 ({}) to P2 ({}) and {ny} outputs of P2 back",
                size(p1),
                size(p2)
            ),
        ));
    }
    let (l, nyt, nut) = layout(&[p1, p2]);
    let (nw, nz) = ((m1 - ny) + (m2 - nu), (q1 - nu) + (q2 - ny));
    let mut k = Mat::<f64>::zeros(nut + nz, nyt + nw);
    // P1 inputs: w1 (m1 − ny) from outside, then u1 (ny) = first ny outputs of P2.
    for j in 0..m1 - ny {
        k[(l[0].u_off + j, nyt + j)] = 1.0;
    }
    for j in 0..ny {
        k[(l[0].u_off + m1 - ny + j, l[1].y_off + j)] = 1.0;
    }
    // P2 inputs: u2 (nu) = last nu outputs of P1, then w2 from outside.
    for j in 0..nu {
        k[(l[1].u_off + j, l[0].y_off + q1 - nu + j)] = 1.0;
    }
    for j in 0..m2 - nu {
        k[(l[1].u_off + nu + j, nyt + (m1 - ny) + j)] = 1.0;
    }
    // Outputs: z1 = first q1 − nu outputs of P1, z2 = last q2 − ny outputs of P2.
    for i in 0..q1 - nu {
        k[(nut + i, l[0].y_off + i)] = 1.0;
    }
    for i in 0..q2 - ny {
        k[(nut + q1 - nu + i, l[1].y_off + ny + i)] = 1.0;
    }
    let in_names: Vec<String> =
        p1.input_names()[..m1 - ny].iter().chain(&p2.input_names()[nu..]).cloned().collect();
    let out_names: Vec<String> =
        p1.output_names()[..q1 - nu].iter().chain(&p2.output_names()[ny..]).cloned().collect();
    wire(&[p1, p2], k, in_names, out_names)
}

/// Lower LFT `F_l(P, K)` (MATLAB `lft(P, K)`): the last `nmeas` outputs of P drive K, whose
/// `ncon` outputs drive the last `ncon` inputs of P.
///
/// # Errors
/// [`UncertainError::Dimension`] unless K is ncon×nmeas and P has enough channels; as
/// [`star`] otherwise.
pub fn lft_lower(p: &Uss, k: &Uss, nmeas: usize, ncon: usize) -> Result<Uss> {
    if k.noutputs() != ncon || k.ninputs() != nmeas {
        return Err(dim_err(
            "lft_lower",
            format!("K must be {ncon}×{nmeas} (ncon × nmeas) but is {}", size(k)),
        ));
    }
    star(p, k, nmeas, ncon)
}

/// Block-diagonal append `diag(g₁, g₂, …)` (MATLAB `append`/`blkdiag`).
///
/// # Errors
/// [`UncertainError::InvalidArgument`] for an empty list; as [`Uss::plus`] otherwise.
pub fn uappend(parts: &[&Uss]) -> Result<Uss> {
    if parts.is_empty() {
        return Err(UncertainError::InvalidArgument("uappend needs at least one system".into()));
    }
    let (l, ny, nu) = layout(parts);
    let mut k = Mat::<f64>::zeros(nu + ny, ny + nu);
    for part in &l {
        for j in 0..part.uss.ninputs() {
            k[(part.u_off + j, ny + part.u_off + j)] = 1.0;
        }
        for i in 0..part.uss.noutputs() {
            k[(nu + part.y_off + i, part.y_off + i)] = 1.0;
        }
    }
    let in_names = parts.iter().flat_map(|u| u.input_names().iter().cloned()).collect();
    let out_names = parts.iter().flat_map(|u| u.output_names().iter().cloned()).collect();
    wire(parts, k, in_names, out_names)
}

/// Horizontal concatenation `[g₁ g₂ …]`: inputs stacked, outputs summed.
///
/// # Errors
/// [`UncertainError::Dimension`] for different output counts; as [`uappend`].
pub fn uhconcat(parts: &[&Uss]) -> Result<Uss> {
    let Some(first) = parts.first() else {
        return Err(UncertainError::InvalidArgument("uhconcat needs at least one system".into()));
    };
    let p = first.noutputs();
    if let Some(bad) = parts.iter().find(|u| u.noutputs() != p) {
        return Err(dim_err(
            "uhconcat",
            format!("output counts {p} and {} differ", bad.noutputs()),
        ));
    }
    let (l, ny, nu) = layout(parts);
    let mut k = Mat::<f64>::zeros(nu + p, ny + nu);
    for part in &l {
        for j in 0..part.uss.ninputs() {
            k[(part.u_off + j, ny + part.u_off + j)] = 1.0;
        }
        for i in 0..p {
            k[(nu + i, part.y_off + i)] = 1.0;
        }
    }
    let in_names = parts.iter().flat_map(|u| u.input_names().iter().cloned()).collect();
    wire(parts, k, in_names, first.output_names().to_vec())
}

/// Vertical concatenation `[g₁; g₂; …]`: inputs shared, outputs stacked.
///
/// # Errors
/// [`UncertainError::Dimension`] for different input counts; as [`uappend`].
pub fn uvconcat(parts: &[&Uss]) -> Result<Uss> {
    let Some(first) = parts.first() else {
        return Err(UncertainError::InvalidArgument("uvconcat needs at least one system".into()));
    };
    let m = first.ninputs();
    if let Some(bad) = parts.iter().find(|u| u.ninputs() != m) {
        return Err(dim_err("uvconcat", format!("input counts {m} and {} differ", bad.ninputs())));
    }
    let (l, ny, nu) = layout(parts);
    let mut k = Mat::<f64>::zeros(nu + ny, ny + m);
    for part in &l {
        for j in 0..m {
            k[(part.u_off + j, ny + j)] = 1.0;
        }
        for i in 0..part.uss.noutputs() {
            k[(nu + part.y_off + i, part.y_off + i)] = 1.0;
        }
    }
    let out_names = parts.iter().flat_map(|u| u.output_names().iter().cloned()).collect();
    wire(parts, k, first.input_names().to_vec(), out_names)
}

/// Connects named uncertain blocks and summing junctions (MATLAB `connect` on `uss`
/// blocks), by [`statespace::connect()`] on the LFT matrices with their Δ channels exposed
/// under private unique names; the atoms of all blocks are then merged.
///
/// # Errors
/// As [`statespace::connect()`] (undriven or doubly driven signals, ill-posed loops) and
/// [`UncertainError::AtomConflict`].
pub fn uconnect(blocks: &[Uss], sums: &[Sum], inputs: &[&str], outputs: &[&str]) -> Result<Uss> {
    let mut ms = Vec::with_capacity(blocks.len());
    let (mut d_names, mut e_names) = (Vec::new(), Vec::new());
    for (b, u) in blocks.iter().enumerate() {
        let m = u.lft_matrix();
        let (r, c) = (u.delta_rows(), u.delta_cols());
        let ins: Vec<String> = (0..r)
            .map(|i| format!("\u{394}#{b}.d{i}"))
            .chain(u.input_names().iter().cloned())
            .collect();
        let outs: Vec<String> = (0..c)
            .map(|i| format!("\u{394}#{b}.e{i}"))
            .chain(u.output_names().iter().cloned())
            .collect();
        d_names.extend(ins[..r].iter().cloned());
        e_names.extend(outs[..c].iter().cloned());
        ms.push(m.clone().with_input_names(ins)?.with_output_names(outs)?);
    }
    let all_in: Vec<&str> =
        d_names.iter().map(String::as_str).chain(inputs.iter().copied()).collect();
    let all_out: Vec<&str> =
        e_names.iter().map(String::as_str).chain(outputs.iter().copied()).collect();
    let m = statespace::connect(&ms, sums, &all_in, &all_out)?;
    let occ: Vec<Occurrence> = blocks.iter().flat_map(|u| u.atoms().iter().cloned()).collect();
    Uss::from_parts(m, occ)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Range, ureal};
    use faer::{c64, mat};
    use statespace::freq::evalfr;

    fn dc(u: &Uss) -> f64 {
        u.to_ss().unwrap().d()[(0, 0)]
    }

    #[test]
    fn repeated_atom_is_one_repeated_block() {
        let k = ureal("k", 2.0, Range::PlusMinus(1.0)).unwrap();
        let k2 = k.times(&k).unwrap();
        let k3 = k2.times(&k).unwrap().plus(&k).unwrap();
        assert_eq!(k3.atoms().len(), 1);
        assert_eq!(k3.atoms()[0].reps, 4);
        assert_eq!(k3.structure().unwrap().blocks(), &[dscale::Block::RepeatedReal { size: 4 }]);
        // k³ + k at k = 3 is 30.
        let v = crate::usubs(&k3, &[("k", crate::AtomValue::Real(3.0))]).unwrap();
        assert!((dc(&v) - 30.0).abs() < 1e-12);
    }

    #[test]
    fn inverse_and_feedback_of_uncertain_gain() {
        let k = ureal("k", 2.0, Range::PlusMinus(1.0)).unwrap();
        let inv = k.inverse().unwrap();
        let v = crate::usubs(&inv, &[("k", crate::AtomValue::Real(2.5))]).unwrap();
        assert!((dc(&v) - 0.4).abs() < 1e-14);
        // 1/s in feedback with k: k-independent pole at −k.
        let g = Uss::certain(Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap());
        let cl = feedback(&g, &k, FeedbackSign::Negative).unwrap();
        let s = crate::usubs(&cl, &[("k", crate::AtomValue::Real(1.5))]).unwrap().to_ss().unwrap();
        let h = evalfr(&s, c64::new(0.0, 0.0)).unwrap();
        assert!((h[(0, 0)].re - 1.0 / 1.5).abs() < 1e-12);
    }

    #[test]
    fn conflicting_atoms_are_rejected() {
        let a = ureal("k", 2.0, Range::PlusMinus(1.0)).unwrap();
        let b = ureal("k", 2.0, Range::PlusMinus(0.5)).unwrap();
        assert!(matches!(a.plus(&b), Err(UncertainError::AtomConflict { .. })));
        let c = Uss::constant(mat![[1.0, 2.0]]);
        assert!(matches!(a.plus(&c), Err(UncertainError::Dimension { .. })));
        assert!(a.times(&Uss::constant(mat![[1.0, 2.0]])).is_ok());
        assert!(matches!(
            Uss::constant(mat![[1.0, 2.0]]).times(&a),
            Err(UncertainError::Dimension { .. })
        ));
    }

    #[test]
    fn wrong_sizes_are_errors_with_sizes() {
        let a = ureal("a", 1.0, Range::PlusMinus(0.5)).unwrap();
        let m12 = Uss::constant(mat![[1.0, 2.0]]);
        let e = feedback(&a, &m12, FeedbackSign::Negative).unwrap_err();
        assert!(e.to_string().contains("1×2"), "{e}");
        assert!(matches!(star(&a, &a, 2, 0), Err(UncertainError::Dimension { .. })));
        assert!(matches!(lft_lower(&a, &m12, 1, 1), Err(UncertainError::Dimension { .. })));
        assert!(matches!(m12.inverse(), Err(UncertainError::Dimension { .. })));
        assert!(matches!(Uss::from(0.0).inverse(), Err(UncertainError::Ss(_))));
        assert!(matches!(a.scale(f64::NAN), Err(UncertainError::InvalidArgument(_))));
        assert!(uappend(&[]).is_err() && uhconcat(&[]).is_err() && uvconcat(&[]).is_err());
        assert!(matches!(
            uhconcat(&[
                &a,
                &m12.times(&Uss::constant(mat![[1.0], [1.0]])).unwrap(),
                &Uss::constant(mat![[1.0], [1.0]])
            ]),
            Err(UncertainError::Dimension { .. })
        ));
        assert!(matches!(uvconcat(&[&a, &m12]), Err(UncertainError::Dimension { .. })));
        assert!(matches!(
            a.clone().with_input_names(["x", "y"]),
            Err(UncertainError::Dimension { .. })
        ));
    }

    #[test]
    fn concatenations_star_and_connect() {
        let a = ureal("a", 1.0, Range::PlusMinus(0.5)).unwrap();
        let b = ureal("b", -2.0, Range::PlusMinus(0.5)).unwrap();
        let v = uvconcat(&[&a, &b]).unwrap();
        let h = uhconcat(&[&a, &b]).unwrap();
        let d = uappend(&[&a, &b]).unwrap();
        assert_eq!((v.noutputs(), v.ninputs(), h.noutputs(), h.ninputs()), (2, 1, 1, 2));
        assert_eq!((d.noutputs(), d.ninputs(), d.atoms().len()), (2, 2, 2));
        let hv = h.times(&v).unwrap(); // a² + b²
        assert_eq!(hv.atoms().len(), 2);
        let vals = [("a", crate::AtomValue::Real(1.2)), ("b", crate::AtomValue::Real(-2.1))];
        let x = crate::usubs(&hv, &vals).unwrap();
        assert!((dc(&x) - (1.44 + 4.41)).abs() < 1e-12);
        // F_l([[0, 1], [1, 0]], a) = a.
        let p = Uss::constant(mat![[0.0, 1.0], [1.0, 0.0]]);
        let f = lft_lower(&p, &a, 1, 1).unwrap();
        let x = crate::usubs(&f, &[("a", crate::AtomValue::Real(1.3))]).unwrap();
        assert!((dc(&x) - 1.3).abs() < 1e-14);
        // connect: y = a·(r − b·y) → y = a r/(1 + a b).
        let ab = a.clone().with_input_names(["e"]).unwrap().with_output_names(["y"]).unwrap();
        let bb = b.clone().with_input_names(["y"]).unwrap().with_output_names(["f"]).unwrap();
        let t = uconnect(&[ab, bb], &[Sum::parse("e = r - f").unwrap()], &["r"], &["y"]).unwrap();
        let x = crate::usubs(&t, &vals).unwrap();
        assert!((dc(&x) - 1.2 / (1.0 + 1.2 * -2.1)).abs() < 1e-12);
    }
    fn random_ss(seed: u64, n: usize) -> Ss {
        let mut rng = testkit::strategies::rng(seed);
        let a = testkit::strategies::random_stable(&mut rng, n);
        let b = testkit::strategies::random_mat(&mut rng, n, 1);
        let c = testkit::strategies::random_mat(&mut rng, 1, n);
        let d = testkit::strategies::random_mat(&mut rng, 1, 1);
        Ss::new(a, b, c, d).unwrap()
    }

    fn at(g: &Ss, w: f64) -> c64 {
        evalfr(g, c64::new(0.0, w)).unwrap()[(0, 0)]
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(40))]
        /// Substituting after the algebra equals doing the algebra on the substituted parts:
        /// ((k·G1 + G2) · inv(1 + a) ) in feedback with a·G1, by frequency response.
        #[test]
        fn algebra_commutes_with_substitution(
            seed in testkit::strategies::seed(), da in -1.0f64..1.0, dk in -1.0f64..1.0,
            w in 0.01f64..20.0,
        ) {
            let (g1, g2) = (random_ss(seed, 2), random_ss(seed ^ 0x5a5a, 3));
            let a = ureal("a", 1.0, Range::Interval(0.5, 3.0)).unwrap();
            let k = ureal("k", -0.7, Range::Percent(30.0)).unwrap();
            let (u1, u2) = (Uss::certain(g1.clone()), Uss::certain(g2.clone()));
            let fwd = k.times(&u1).unwrap().plus(&u2).unwrap()
                .times(&Uss::from(1.0).plus(&a).unwrap().inverse().unwrap()).unwrap();
            let back = a.times(&u1).unwrap();
            let Ok(cl) = feedback(&fwd, &back, FeedbackSign::Negative) else {
                return Ok(()); // ill posed at the nominal values: nothing to compare
            };
            let vals = [("a", crate::AtomValue::Normalized(da)), ("k", crate::AtomValue::Normalized(dk))];
            let Ok(sub) = crate::usubs(&cl, &vals) else { return Ok(()) };
            let sub = sub.to_ss().unwrap();
            let (va, vk) = (
                a.atoms()[0].atom.value_at(da).unwrap(),
                k.atoms()[0].atom.value_at(dk).unwrap(),
            );
            let s = c64::new(0.0, w);
            let (h1, h2) = (at(&g1, w), at(&g2, w));
            let f = (h1 * vk + h2) / (1.0 + va);
            let expect = f / (c64::new(1.0, 0.0) + f * (h1 * va));
            let got = at(&sub, s.im);
            proptest::prop_assert!((got - expect).norm() <= 1e-8 * (1.0 + expect.norm()),
                "{got:?} vs {expect:?}");
            proptest::prop_assert_eq!(cl.atoms().len(), 2);
            proptest::prop_assert_eq!(cl.atom("a").unwrap().reps, 2);
        }
    }
}
