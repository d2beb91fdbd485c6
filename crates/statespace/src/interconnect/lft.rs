//! Linear fractional transformations and the Redheffer star product.
//!
//! With $P$ partitioned conformably with its exogenous and loop channels,
//! $$ F_l(P, K) = P_{11} + P_{12} K (I - P_{22} K)^{-1} P_{21}, \qquad
//!    F_u(P, \Delta) = P_{22} + P_{21} \Delta (I - P_{11} \Delta)^{-1} P_{12}, $$
//! and the star product $P_1 \star P_2$ connects the last outputs of $P_1$ to the first
//! inputs of $P_2$ and the first outputs of $P_2$ to the last inputs of $P_1$, keeping the
//! other channels ($F_l$ and $F_u$ are the special cases where one factor has only loop
//! channels).
//!
//! Method: the star product is the static loop closure of $\operatorname{diag}(P_1, P_2)$
//! (see [`super::feedback`](mod@super::feedback)); it is well posed iff $I - D_{1,22} D_{2,11}$ is invertible.
//!
//! Reference: R. Redheffer, "On a certain linear fractional transformation", J. Math. and
//! Physics 39 (1960); K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice
//! Hall 1996, §10.1–10.3 (LFTs, well-posedness, state-space star product). Channel
//! conventions follow MATLAB `lft(sys1, sys2, nu, ny)`.

use super::feedback::close_static_loop;
use super::util::{append_parts, assemble, check_loop_matrix, common_time, identity_minus};
use crate::error::{Result, SsError};
use crate::model::Ss;
use faer::Mat;

/// Redheffer star product (MATLAB `lft(p1, p2, nu, ny)`): the last `nu` outputs of `p1` drive
/// the first `nu` inputs of `p2`, and the first `ny` outputs of `p2` drive the last `ny`
/// inputs of `p1`.
///
/// The result has inputs `(w1, w2)` = (the first `m1 − ny` inputs of `p1`, the last
/// `m2 − nu` inputs of `p2`), outputs `(z1, z2)` = (the first `p1 − nu` outputs of `p1`, the
/// last `p2 − ny` outputs of `p2`), their names, and the state `(x1, x2)`.
///
/// # Tolerances
/// Ill posed when `rcond₁(I − D1_22·D2_11) ≤ SINGULAR_RCOND_FACTOR·nu·ε`
/// ([`crate::tol::SINGULAR_RCOND_FACTOR`]), where `D1_22` is the block of `D1` from the last
/// `ny` inputs to the last `nu` outputs and `D2_11` that of `D2` from the first `nu` inputs to
/// the first `ny` outputs.
///
/// # Errors
/// * [`SsError::Dimension`] when `nu` exceeds the outputs of `p1` or the inputs of `p2`, or
///   `ny` exceeds the inputs of `p1` or the outputs of `p2`.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
/// * [`SsError::IllPosed`] naming `I − D1_22·D2_11` when it is singular.
#[doc(alias = "redheffer")]
pub fn star(p1: &Ss, p2: &Ss, nu: usize, ny: usize) -> Result<Ss> {
    star_named(p1, p2, nu, ny, "I − D1_22·D2_11", "star")
}

/// The star product with the loop matrix named `name` in errors and `op` in size messages.
fn star_named(p1: &Ss, p2: &Ss, nu: usize, ny: usize, name: &str, op: &str) -> Result<Ss> {
    let (m1, q1, m2, q2) = (p1.ninputs(), p1.noutputs(), p2.ninputs(), p2.noutputs());
    if nu > q1 || nu > m2 || ny > m1 || ny > q2 {
        return Err(SsError::Dimension(format!(
            "{op}: cannot connect {nu} outputs of the first system (it has {q1}) to inputs of the \
             second (it has {m2}), and {ny} outputs of the second (it has {q2}) to inputs of the \
             first (it has {m1})"
        )));
    }
    let time = common_time(&[p1, p2])?;
    let d1_22 = p1.d().submatrix(q1 - nu, m1 - ny, nu, ny);
    let d2_11 = p2.d().submatrix(0, 0, ny, nu);
    check_loop_matrix(identity_minus((d1_22 * d2_11).as_ref()).as_ref(), name)?;

    // diag(P1, P2): inputs (w1, u1 | u2, w2), outputs (z1, y1 | v2, z2).
    let (a, b, c, d) = append_parts(&[p1, p2]);
    let mut q = Mat::<f64>::zeros(m1 + m2, q1 + q2);
    for i in 0..ny {
        q[(m1 - ny + i, q1 + i)] = 1.0; // u1 = v2
    }
    for j in 0..nu {
        q[(m1 + j, q1 - nu + j)] = 1.0; // u2 = y1
    }
    let cl =
        close_static_loop((a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()), q.as_ref(), &|| {
            name.to_string()
        })?;

    let ext_in: Vec<usize> = (0..m1 - ny).chain(m1 + nu..m1 + m2).collect();
    let ext_out: Vec<usize> = (0..q1 - nu).chain(q1 + ny..q1 + q2).collect();
    let n = cl.a.nrows();
    let b = Mat::from_fn(n, ext_in.len(), |i, j| cl.b[(i, ext_in[j])]);
    let c = Mat::from_fn(ext_out.len(), n, |i, j| cl.c[(ext_out[i], j)]);
    let d = Mat::from_fn(ext_out.len(), ext_in.len(), |i, j| cl.d[(ext_out[i], ext_in[j])]);
    let in_names: Vec<String> =
        p1.input_names()[..m1 - ny].iter().chain(&p2.input_names()[nu..]).cloned().collect();
    let out_names: Vec<String> =
        p1.output_names()[..q1 - nu].iter().chain(&p2.output_names()[ny..]).cloned().collect();
    assemble(time, (cl.a, b, c, d), in_names, out_names)
}

/// Lower LFT `F_l(P, K) = P11 + P12 K (I − P22 K)⁻¹ P21` (MATLAB `lft(p, k)`): the last
/// `nmeas` outputs of `p` (measurements `y`) drive `k`, whose `ncon` outputs (controls `u`)
/// drive the last `ncon` inputs of `p`. The result maps the exogenous inputs `w` of `p` to
/// its regulated outputs `z`, with their names and the state `(x_p, x_k)`.
///
/// # Tolerances
/// Ill posed when `rcond₁(I − D22·DK) ≤ SINGULAR_RCOND_FACTOR·nmeas·ε`.
///
/// # Errors
/// * [`SsError::Dimension`] when `k` is not `ncon × nmeas` (outputs × inputs) or `p` has fewer
///   than `nmeas` outputs or `ncon` inputs.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
/// * [`SsError::IllPosed`] naming `I − D22·DK` when it is singular.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::interconnect::lft_lower;
/// use statespace::Ss;
/// // Static P with z = u and y = w − u, closed by K = 1: y = w/2, so z = w/2.
/// let p = Ss::gain(mat![[0.0, 1.0], [1.0, -1.0]]);
/// let cl = lft_lower(&p, &Ss::gain(mat![[1.0]]), 1, 1)?;
/// assert!((cl.d()[(0, 0)] - 0.5).abs() < 1e-15);
/// # Ok::<(), statespace::SsError>(())
/// ```
#[doc(alias = "lft")]
pub fn lft_lower(p: &Ss, k: &Ss, nmeas: usize, ncon: usize) -> Result<Ss> {
    if k.noutputs() != ncon || k.ninputs() != nmeas {
        return Err(SsError::Dimension(format!(
            "lft_lower: K must be {ncon}×{nmeas} (ncon outputs × nmeas inputs) but is {}×{}",
            k.noutputs(),
            k.ninputs()
        )));
    }
    if p.noutputs() < nmeas || p.ninputs() < ncon {
        return Err(SsError::Dimension(format!(
            "lft_lower: P has {} outputs and {} inputs, fewer than nmeas = {nmeas} measurements or ncon = {ncon} controls",
            p.noutputs(),
            p.ninputs()
        )));
    }
    star_named(p, k, nmeas, ncon, "I − D22·DK", "lft_lower")
}

/// Upper LFT `F_u(P, Δ) = P22 + P21 Δ (I − P11 Δ)⁻¹ P12` (MATLAB `lft(delta, p)`): the
/// outputs of `delta` drive the first inputs of `p`, and the first outputs of `p` drive
/// `delta`. The result maps the remaining inputs of `p` to its remaining outputs, with the
/// state `(x_Δ, x_p)`.
///
/// # Tolerances
/// Ill posed when `rcond₁(I − DΔ·D11) ≤ SINGULAR_RCOND_FACTOR·q·ε` (`q` outputs of `delta`).
///
/// # Errors
/// * [`SsError::Dimension`] when `p` has fewer inputs than `delta` has outputs, or fewer
///   outputs than `delta` has inputs.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
/// * [`SsError::IllPosed`] naming `I − DΔ·D11` when it is singular.
#[doc(alias = "lft")]
pub fn lft_upper(delta: &Ss, p: &Ss) -> Result<Ss> {
    if p.ninputs() < delta.noutputs() || p.noutputs() < delta.ninputs() {
        return Err(SsError::Dimension(format!(
            "lft_upper: Δ is {}×{} (outputs × inputs) but P has only {} inputs and {} outputs",
            delta.noutputs(),
            delta.ninputs(),
            p.ninputs(),
            p.noutputs()
        )));
    }
    star_named(delta, p, delta.noutputs(), delta.ninputs(), "I − DΔ·D11", "lft_upper")
}

impl Ss {
    /// Lower LFT `F_l(self, k)` (see [`lft_lower`]).
    ///
    /// # Errors
    /// As [`lft_lower`].
    pub fn lft_lower(&self, k: &Ss, nmeas: usize, ncon: usize) -> Result<Ss> {
        lft_lower(self, k, nmeas, ncon)
    }

    /// Upper LFT `F_u(self, delta)` (see [`lft_upper`]).
    ///
    /// # Errors
    /// As [`lft_upper`].
    pub fn lft_upper(&self, delta: &Ss) -> Result<Ss> {
        lft_upper(delta, self)
    }

    /// Star product `self ⋆ other` (see [`star`]).
    ///
    /// # Errors
    /// As [`star`].
    pub fn star(&self, other: &Ss, nu: usize, ny: usize) -> Result<Ss> {
        star(self, other, nu, ny)
    }
}
