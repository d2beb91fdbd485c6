//! Feedback connection, and the static loop closure every interconnection reduces to.
//!
//! Static loop closure: a system $(A, B, C, D)$ whose inputs are driven by its own outputs
//! through a constant matrix, $u = Q y + v$, has (when $I - QD$ is invertible, i.e. the
//! algebraic loop is well posed), with $F = (I - QD)^{-1}$,
//! $$ A_{cl} = A + B F Q C,\quad B_{cl} = B F,\quad C_{cl} = C + D F Q C,\quad D_{cl} = D F. $$
//! Feedback of `G` with `K` is the closure of $\operatorname{diag}(G, K)$ with
//! $Q = \begin{bmatrix} 0 & \pm I \\ I & 0 \end{bmatrix}$; LFTs, the star product and
//! `connect` are closures with other `Q`.
//!
//! Reference: K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control*, Prentice Hall
//! 1996, §3.6 (feedback connection) and §10.1 (well-posedness of LFTs); MATLAB `feedback`
//! for the sign convention.

use super::util::{append_parts, assemble, check_loop_matrix, common_time, identity_minus, invert};
use crate::error::{Result, SsError};
use crate::model::Ss;
use faer::{Mat, MatRef};

/// Sign of a feedback connection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FeedbackSign {
    /// `u = r − K y` (the usual case; MATLAB's default).
    #[default]
    Negative,
    /// `u = r + K y`.
    Positive,
}

impl FeedbackSign {
    /// `−1.0` or `+1.0`.
    pub fn value(self) -> f64 {
        match self {
            FeedbackSign::Negative => -1.0,
            FeedbackSign::Positive => 1.0,
        }
    }
}

/// The closed loop of a static output feedback `u = Q y + v`, from `v` to `y`.
pub(super) struct ClosedLoop {
    pub(super) a: Mat<f64>,
    pub(super) b: Mat<f64>,
    pub(super) c: Mat<f64>,
    pub(super) d: Mat<f64>,
}

/// Closes `u = Q y + v` around `(a, b, c, d)` (`q` is m×p).
///
/// # Errors
/// [`SsError::IllPosed`] naming `what` when `I − Q·D` is singular to working precision.
pub(super) fn close_static_loop(
    (a, b, c, d): (MatRef<'_, f64>, MatRef<'_, f64>, MatRef<'_, f64>, MatRef<'_, f64>),
    q: MatRef<'_, f64>,
    what: &dyn Fn() -> String,
) -> Result<ClosedLoop> {
    debug_assert_eq!((q.nrows(), q.ncols()), (d.ncols(), d.nrows()));
    let f = invert(identity_minus((q * d).as_ref()).as_ref())
        .map_err(|rcond| SsError::IllPosed { what: format!("{} (rcond = {rcond:.1e})", what()) })?;
    let fqc = &f * q * c;
    Ok(ClosedLoop { a: a + b * &fqc, b: b * &f, c: c + d * &fqc, d: d * &f })
}

/// Feedback connection (MATLAB `feedback(g, k, sign)`): `y = G u`, `u = r ∓ K y`, closed loop
/// from `r` to `y`:
/// $$ T = (I \pm G K)^{-1} G \quad (\text{`Negative`: } G (I + K G)^{-1}). $$
///
/// `k` must have as many inputs as `g` has outputs and as many outputs as `g` has inputs.
/// The result has the signal names of `g` and the state `(x_g, x_k)`.
///
/// # Tolerances
/// The loop is ill posed when `rcond₁(I ∓ D_K D_G) ≤ SINGULAR_RCOND_FACTOR·m·ε`
/// ([`crate::tol::SINGULAR_RCOND_FACTOR`]).
///
/// # Errors
/// * [`SsError::Dimension`] when the sizes of `k` do not fit.
/// * [`SsError::TimeDomainMismatch`] for different time domains.
/// * [`SsError::IllPosed`] naming `I + DK·DG` (or `I − DK·DG`) when it is singular.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::interconnect::{feedback, FeedbackSign};
/// use statespace::Ss;
/// let g = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]])?; // 1/s
/// let t = feedback(&g, &Ss::gain(mat![[2.0]]), FeedbackSign::Negative)?; // 1/(s+2)
/// assert_eq!(t.a()[(0, 0)], -2.0);
/// # Ok::<(), statespace::SsError>(())
/// ```
pub fn feedback(g: &Ss, k: &Ss, sign: FeedbackSign) -> Result<Ss> {
    let feedin: Vec<usize> = (0..g.ninputs()).collect();
    let feedout: Vec<usize> = (0..g.noutputs()).collect();
    feedback_channels(g, k, &feedin, &feedout, sign)
}

/// Feedback on selected channels (MATLAB `feedback(g, k, feedin, feedout, sign)`): the
/// outputs `feedout` of `g` drive `k`, whose outputs are added (with `sign`) to the inputs
/// `feedin` of `g`. The other channels stay open; the result has the inputs and outputs of `g`.
///
/// # Errors
/// * [`SsError::Dimension`] for an index out of range, or when `k` is not
///   `feedin.len()` × `feedout.len()` (outputs × inputs).
/// * [`SsError::TimeDomainMismatch`] for different time domains.
/// * [`SsError::IllPosed`] when `I ∓ D_K·D_G(feedout, feedin)` is singular.
pub fn feedback_channels(
    g: &Ss,
    k: &Ss,
    feedin: &[usize],
    feedout: &[usize],
    sign: FeedbackSign,
) -> Result<Ss> {
    let (m, p) = (g.ninputs(), g.noutputs());
    if let Some(&i) = feedin.iter().find(|&&i| i >= m) {
        return Err(SsError::Dimension(format!(
            "feedback: feedin index {i} is out of range: G has {m} inputs"
        )));
    }
    if let Some(&i) = feedout.iter().find(|&&i| i >= p) {
        return Err(SsError::Dimension(format!(
            "feedback: feedout index {i} is out of range: G has {p} outputs"
        )));
    }
    if k.ninputs() != feedout.len() || k.noutputs() != feedin.len() {
        return Err(SsError::Dimension(format!(
            "feedback: K must be {}×{} (outputs × inputs) to close {} fed-back outputs onto {} inputs of G, but K is {}×{}",
            feedin.len(),
            feedout.len(),
            feedout.len(),
            feedin.len(),
            k.noutputs(),
            k.ninputs()
        )));
    }
    let time = common_time(&[g, k])?;
    let s = sign.value();
    // Compact loop matrix I − s·DK·DG(feedout, feedin), named in the error.
    let dg = Mat::from_fn(feedout.len(), feedin.len(), |i, j| g.d()[(feedout[i], feedin[j])]);
    let loop_matrix = identity_minus((k.d() * &dg * faer::Scale(s)).as_ref());
    let name = match sign {
        FeedbackSign::Negative => "I + DK·DG",
        FeedbackSign::Positive => "I − DK·DG",
    };
    check_loop_matrix(loop_matrix.as_ref(), name)?;

    let (a, b, c, d) = append_parts(&[g, k]);
    let mut q = Mat::<f64>::zeros(m + k.ninputs(), p + k.noutputs());
    for (i, &fi) in feedin.iter().enumerate() {
        q[(fi, p + i)] += s;
    }
    for (j, &fo) in feedout.iter().enumerate() {
        q[(m + j, fo)] = 1.0;
    }
    let cl =
        close_static_loop((a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()), q.as_ref(), &|| {
            name.to_string()
        })?;
    let n = cl.a.nrows();
    let b = cl.b.as_ref().submatrix(0, 0, n, m).to_owned();
    let c = cl.c.as_ref().submatrix(0, 0, p, n).to_owned();
    let d = cl.d.as_ref().submatrix(0, 0, p, m).to_owned();
    assemble(time, (cl.a, b, c, d), g.input_names().to_vec(), g.output_names().to_vec())
}

impl Ss {
    /// Feedback of `self` with `k` (see [`feedback`]).
    ///
    /// # Errors
    /// As [`feedback`].
    pub fn feedback(&self, k: &Ss, sign: FeedbackSign) -> Result<Ss> {
        feedback(self, k, sign)
    }
}
