//! Block-diagram algebra of state-space models: series, parallel, append (block diagonal),
//! horizontal and vertical concatenation, inverse, transpose (dual), gains and channel
//! selection.
//!
//! With $G_i = (A_i, B_i, C_i, D_i)$ and the stacked state $x = (x_1, x_2)$:
//!
//! * series $G_2 G_1$: $A = \begin{bmatrix} A_1 & 0 \\ B_2 C_1 & A_2 \end{bmatrix}$,
//!   $B = \begin{bmatrix} B_1 \\ B_2 D_1 \end{bmatrix}$, $C = [D_2 C_1 \;\; C_2]$, $D = D_2 D_1$;
//! * parallel $G_1 + G_2$: $A = \operatorname{diag}(A_1, A_2)$,
//!   $B = \begin{bmatrix} B_1 \\ B_2 \end{bmatrix}$, $C = [C_1 \;\; C_2]$, $D = D_1 + D_2$;
//! * inverse $G^{-1}$ (square invertible $D$): $(A - B D^{-1} C,\; B D^{-1},\; -D^{-1} C,\; D^{-1})$;
//! * transpose (dual) $G^T$: $(A^T, C^T, B^T, D^T)$.
//!
//! Reference: K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall
//! 1996, §3.6 "State-space operations" (the same realizations as MATLAB's `series`,
//! `parallel`, `append`, `inv`).
//!
//! Time domains: every operand must have the same time domain, except that continuous-time
//! static gains (no states, e.g. [`Ss::gain`]) combine with any domain, as a static gain means
//! the same in continuous and discrete time.

use super::util::{
    append_parts, assemble, blkdiag, common_time, hstack, invert, matrices, put, vstack,
};
use crate::error::{Result, SsError};
use crate::model::Ss;
use faer::{Mat, MatRef};

/// Series connection `y = G2·(G1·u)`: `g1` first, then `g2` (MATLAB `series(g1, g2)` and
/// `g2 * g1`).
///
/// The result has the inputs of `g1`, the outputs of `g2` and the state `(x1, x2)`.
///
/// # Errors
/// * [`SsError::Dimension`] when `g2` does not have as many inputs as `g1` has outputs.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{interconnect::series, Ss};
/// let g1 = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]])?;
/// let g2 = Ss::gain(mat![[3.0]]);
/// let g = series(&g1, &g2)?; // 3/(s+1)
/// assert_eq!(g.c()[(0, 0)], 3.0);
/// # Ok::<(), statespace::SsError>(())
/// ```
pub fn series(g1: &Ss, g2: &Ss) -> Result<Ss> {
    if g2.ninputs() != g1.noutputs() {
        return Err(SsError::Dimension(format!(
            "series: G1 has {} outputs but G2 has {} inputs",
            g1.noutputs(),
            g2.ninputs()
        )));
    }
    let time = common_time(&[g1, g2])?;
    let (n1, n2) = (g1.nstates(), g2.nstates());
    let mut a = blkdiag(&[g1.a(), g2.a()]);
    put(&mut a, n1, 0, (g2.b() * g1.c()).as_ref());
    let b = vstack(&[g1.b(), (g2.b() * g1.d()).as_ref()], g1.ninputs());
    let c = hstack(&[(g2.d() * g1.c()).as_ref(), g2.c()], g2.noutputs());
    let d = g2.d() * g1.d();
    debug_assert_eq!(a.nrows(), n1 + n2);
    assemble(time, (a, b, c, d), g1.input_names().to_vec(), g2.output_names().to_vec())
}

/// Parallel connection `y = G1·u + G2·u` (MATLAB `parallel(g1, g2)` and `g1 + g2`).
///
/// The result keeps the signal names of `g1` and has the state `(x1, x2)`.
///
/// # Errors
/// * [`SsError::Dimension`] when the input or output counts differ.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
pub fn parallel(g1: &Ss, g2: &Ss) -> Result<Ss> {
    if g1.ninputs() != g2.ninputs() || g1.noutputs() != g2.noutputs() {
        return Err(SsError::Dimension(format!(
            "parallel: G1 has {} outputs × {} inputs but G2 has {} outputs × {} inputs",
            g1.noutputs(),
            g1.ninputs(),
            g2.noutputs(),
            g2.ninputs()
        )));
    }
    let time = common_time(&[g1, g2])?;
    let a = blkdiag(&[g1.a(), g2.a()]);
    let b = vstack(&[g1.b(), g2.b()], g1.ninputs());
    let c = hstack(&[g1.c(), g2.c()], g1.noutputs());
    let d = g1.d() + g2.d();
    assemble(time, (a, b, c, d), g1.input_names().to_vec(), g1.output_names().to_vec())
}

/// `G1 − G2` (parallel connection with `g2` negated).
///
/// # Errors
/// As [`parallel`].
#[doc(alias = "minus")]
pub fn difference(g1: &Ss, g2: &Ss) -> Result<Ss> {
    parallel(g1, &negate(g2)?)
}

/// Block-diagonal append `diag(G1, G2, …)` (MATLAB `append`, `blkdiag`): inputs, outputs and
/// states are stacked in order and no signal is connected.
///
/// # Errors
/// * [`SsError::InvalidArgument`] for an empty list.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
#[doc(alias = "blkdiag")]
pub fn append(systems: &[&Ss]) -> Result<Ss> {
    if systems.is_empty() {
        return Err(SsError::InvalidArgument("append needs at least one system".into()));
    }
    let time = common_time(systems)?;
    let (a, b, c, d) = append_parts(systems);
    let inputs = systems.iter().flat_map(|s| s.input_names().iter().cloned()).collect();
    let outputs = systems.iter().flat_map(|s| s.output_names().iter().cloned()).collect();
    assemble(time, (a, b, c, d), inputs, outputs)
}

/// Horizontal concatenation `[G1 G2 …]`: the outputs are shared (summed) and the inputs are
/// stacked, `y = G1·u1 + G2·u2 + …`. The output names are those of the first system.
///
/// # Errors
/// * [`SsError::InvalidArgument`] for an empty list.
/// * [`SsError::Dimension`] when the output counts differ.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
#[doc(alias = "horzcat")]
pub fn hconcat(systems: &[&Ss]) -> Result<Ss> {
    let first = systems
        .first()
        .ok_or_else(|| SsError::InvalidArgument("hconcat needs at least one system".into()))?;
    let p = first.noutputs();
    if let Some((i, s)) = systems.iter().enumerate().find(|(_, s)| s.noutputs() != p) {
        return Err(SsError::Dimension(format!(
            "hconcat: system 0 has {p} outputs but system {i} has {} (horizontal concatenation needs equal output counts)",
            s.noutputs()
        )));
    }
    let time = common_time(systems)?;
    let a = blkdiag(&systems.iter().map(|s| s.a()).collect::<Vec<_>>());
    let b = blkdiag(&systems.iter().map(|s| s.b()).collect::<Vec<_>>());
    let c = hstack(&systems.iter().map(|s| s.c()).collect::<Vec<_>>(), p);
    let d = hstack(&systems.iter().map(|s| s.d()).collect::<Vec<_>>(), p);
    let inputs = systems.iter().flat_map(|s| s.input_names().iter().cloned()).collect();
    assemble(time, (a, b, c, d), inputs, first.output_names().to_vec())
}

/// Vertical concatenation `[G1; G2; …]`: the inputs are shared and the outputs are stacked,
/// `(y1, y2, …) = (G1·u, G2·u, …)`. The input names are those of the first system.
///
/// # Errors
/// * [`SsError::InvalidArgument`] for an empty list.
/// * [`SsError::Dimension`] when the input counts differ.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
#[doc(alias = "vertcat")]
pub fn vconcat(systems: &[&Ss]) -> Result<Ss> {
    let first = systems
        .first()
        .ok_or_else(|| SsError::InvalidArgument("vconcat needs at least one system".into()))?;
    let m = first.ninputs();
    if let Some((i, s)) = systems.iter().enumerate().find(|(_, s)| s.ninputs() != m) {
        return Err(SsError::Dimension(format!(
            "vconcat: system 0 has {m} inputs but system {i} has {} (vertical concatenation needs equal input counts)",
            s.ninputs()
        )));
    }
    let time = common_time(systems)?;
    let a = blkdiag(&systems.iter().map(|s| s.a()).collect::<Vec<_>>());
    let b = vstack(&systems.iter().map(|s| s.b()).collect::<Vec<_>>(), m);
    let c = blkdiag(&systems.iter().map(|s| s.c()).collect::<Vec<_>>());
    let d = vstack(&systems.iter().map(|s| s.d()).collect::<Vec<_>>(), m);
    let outputs = systems.iter().flat_map(|s| s.output_names().iter().cloned()).collect();
    assemble(time, (a, b, c, d), first.input_names().to_vec(), outputs)
}

/// The inverse system `G⁻¹` (MATLAB `inv`), defined when `D` is square and invertible:
/// `(A − B D⁻¹ C, B D⁻¹, −D⁻¹ C, D⁻¹)`. Its inputs are the outputs of `g` and vice versa.
///
/// # Tolerances
/// `D` is singular when `rcond₁(D) ≤ SINGULAR_RCOND_FACTOR·p·ε` ([`crate::tol::SINGULAR_RCOND_FACTOR`]).
///
/// # Errors
/// [`SsError::NotInvertible`] when `D` is not square or is singular (the inverse is then
/// improper, so it has no state-space realization).
#[doc(alias = "inv")]
pub fn inverse(g: &Ss) -> Result<Ss> {
    let (p, m) = (g.noutputs(), g.ninputs());
    if p != m {
        return Err(SsError::NotInvertible(format!(
            "the system is not invertible: it has {p} outputs and {m} inputs, so D ({p}×{m}) is not square"
        )));
    }
    let di = invert(g.d())
        .map_err(|rcond| {
            SsError::NotInvertible(format!(
                "the system has no proper inverse: D ({p}×{p}) is singular to working precision (rcond = {rcond:.1e})"
            ))
        })?;
    let bdi = g.b() * &di;
    let a = g.a() - &bdi * g.c();
    let c = -(&di * g.c());
    assemble(g.time(), (a, bdi, c, di), g.output_names().to_vec(), g.input_names().to_vec())
}

/// The transposed (dual) system `Gᵀ(s)` with realization `(Aᵀ, Cᵀ, Bᵀ, Dᵀ)`; inputs and
/// outputs swap roles and names.
///
/// # Errors
/// Never for a valid model (the `Result` is that of the model constructor).
pub fn transpose(g: &Ss) -> Result<Ss> {
    let t = |m: MatRef<'_, f64>| m.transpose().to_owned();
    assemble(
        g.time(),
        (t(g.a()), t(g.c()), t(g.b()), t(g.d())),
        g.output_names().to_vec(),
        g.input_names().to_vec(),
    )
}

/// `−G`: negates `C` and `D`.
///
/// # Errors
/// Never for a valid model (the `Result` is that of the model constructor).
pub fn negate(g: &Ss) -> Result<Ss> {
    scale(g, -1.0)
}

/// `k·G` for a scalar `k`: scales `C` and `D`.
///
/// # Errors
/// [`SsError::InvalidArgument`] for a non-finite `k`.
pub fn scale(g: &Ss, k: f64) -> Result<Ss> {
    if !k.is_finite() {
        return Err(SsError::InvalidArgument(format!("scale: the gain must be finite, got {k}")));
    }
    let (a, b, c, d) = matrices(g);
    g.rebuild(a, b, c * faer::Scale(k), d * faer::Scale(k))
}

/// `M·G`: the outputs are transformed by the matrix `m` (k×p), `y' = M y`. Output names are
/// kept when `m` is square, otherwise they become `y1, …, yk`.
///
/// # Errors
/// [`SsError::Dimension`] when `m` does not have `p` columns; non-finite entries are rejected
/// as in [`Ss::new`].
pub fn scale_output(g: &Ss, m: MatRef<'_, f64>) -> Result<Ss> {
    if m.ncols() != g.noutputs() {
        return Err(SsError::Dimension(format!(
            "scale_output: the matrix is {}×{} but the system has {} outputs",
            m.nrows(),
            m.ncols(),
            g.noutputs()
        )));
    }
    g.rebuild(g.a().to_owned(), g.b().to_owned(), m * g.c(), m * g.d())
}

/// `G·M`: the inputs are transformed by the matrix `m` (m×k), `u = M u'`. Input names are
/// kept when `m` is square, otherwise they become `u1, …, uk`.
///
/// # Errors
/// [`SsError::Dimension`] when `m` does not have `m` rows; non-finite entries are rejected
/// as in [`Ss::new`].
pub fn scale_input(g: &Ss, m: MatRef<'_, f64>) -> Result<Ss> {
    if m.nrows() != g.ninputs() {
        return Err(SsError::Dimension(format!(
            "scale_input: the matrix is {}×{} but the system has {} inputs",
            m.nrows(),
            m.ncols(),
            g.ninputs()
        )));
    }
    g.rebuild(g.a().to_owned(), g.b() * m, g.c().to_owned(), g.d() * m)
}

/// The sub-system from the inputs `inputs` to the outputs `outputs` (indices, in the given
/// order; repeats allowed), MATLAB `G(outputs, inputs)`. The state is unchanged.
///
/// # Errors
/// [`SsError::Dimension`] for an index out of range.
pub fn select(g: &Ss, outputs: &[usize], inputs: &[usize]) -> Result<Ss> {
    for (what, idx, count) in [("output", outputs, g.noutputs()), ("input", inputs, g.ninputs())] {
        if let Some(&i) = idx.iter().find(|&&i| i >= count) {
            return Err(SsError::Dimension(format!(
                "select: {what} index {i} is out of range: the system has {count} {what}s"
            )));
        }
    }
    let b = Mat::from_fn(g.nstates(), inputs.len(), |i, j| g.b()[(i, inputs[j])]);
    let c = Mat::from_fn(outputs.len(), g.nstates(), |i, j| g.c()[(outputs[i], j)]);
    let d = Mat::from_fn(outputs.len(), inputs.len(), |i, j| g.d()[(outputs[i], inputs[j])]);
    assemble(
        g.time(),
        (g.a().to_owned(), b, c, d),
        inputs.iter().map(|&j| g.input_names()[j].clone()).collect(),
        outputs.iter().map(|&i| g.output_names()[i].clone()).collect(),
    )
}

/// Index of the signal `name` among `names`.
fn find_name(names: &[String], name: &str, what: &str) -> Result<usize> {
    let hits: Vec<usize> =
        names.iter().enumerate().filter(|(_, n)| *n == name).map(|(i, _)| i).collect();
    match hits.as_slice() {
        [i] => Ok(*i),
        [] => Err(SsError::Signal {
            name: name.to_string(),
            problem: format!(
                "is not an {what} of the system (its {what}s are {})",
                names.join(", ")
            ),
        }),
        many => Err(SsError::Signal {
            name: name.to_string(),
            problem: format!(
                "names {} {what}s of the system (indices {}); select by index or rename them",
                many.len(),
                many.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
            ),
        }),
    }
}

/// [`select`] by signal names.
///
/// # Errors
/// [`SsError::Signal`] for a name that is not a signal of `g`, or that names several of its
/// inputs (outputs).
pub fn select_by_name(g: &Ss, outputs: &[&str], inputs: &[&str]) -> Result<Ss> {
    let out: Vec<usize> =
        outputs.iter().map(|n| find_name(g.output_names(), n, "output")).collect::<Result<_>>()?;
    let inp: Vec<usize> =
        inputs.iter().map(|n| find_name(g.input_names(), n, "input")).collect::<Result<_>>()?;
    select(g, &out, &inp)
}

impl Ss {
    /// `self` followed by `next`: `next · self` (see [`series`]).
    ///
    /// # Errors
    /// As [`series`].
    pub fn then(&self, next: &Ss) -> Result<Ss> {
        series(self, next)
    }

    /// `self + other` (see [`parallel`]).
    ///
    /// # Errors
    /// As [`parallel`].
    pub fn parallel(&self, other: &Ss) -> Result<Ss> {
        parallel(self, other)
    }

    /// `diag(self, other)` (see [`append`]).
    ///
    /// # Errors
    /// As [`append`].
    pub fn append(&self, other: &Ss) -> Result<Ss> {
        append(&[self, other])
    }

    /// The inverse system (see [`inverse`]).
    ///
    /// # Errors
    /// As [`inverse`].
    pub fn inverse(&self) -> Result<Ss> {
        inverse(self)
    }

    /// The transposed (dual) system (see [`transpose`]).
    ///
    /// # Errors
    /// Never for a valid model (the `Result` is that of the model constructor).
    pub fn transpose(&self) -> Result<Ss> {
        transpose(self)
    }

    /// The sub-system `G(outputs, inputs)` by indices (see [`select`]).
    ///
    /// # Errors
    /// As [`select`].
    pub fn select(&self, outputs: &[usize], inputs: &[usize]) -> Result<Ss> {
        select(self, outputs, inputs)
    }

    /// The sub-system by signal names (see [`select_by_name`]).
    ///
    /// # Errors
    /// As [`select_by_name`].
    pub fn select_by_name(&self, outputs: &[&str], inputs: &[&str]) -> Result<Ss> {
        select_by_name(self, outputs, inputs)
    }
}
