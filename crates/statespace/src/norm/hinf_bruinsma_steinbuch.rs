//! H∞ norm by the quadratically convergent two-step Hamiltonian algorithm of Bruinsma and
//! Steinbuch:
//!
//! $$ \|G\|_\infty = \sup_{\omega} \bar\sigma\big(G(j\omega)\big), \qquad
//!    G(s) = C (sI - A)^{-1} B + D, $$
//!
//! using that `γ > σ̄(D)` is a singular value of `G(jω)` if and only if `jω` is an eigenvalue
//! of the Hamiltonian matrix
//!
//! $$ H(\gamma) = \begin{bmatrix} F & \gamma B R^{-1} B^\top \\
//!    -\gamma C^\top S^{-1} C & -F^\top \end{bmatrix},\quad
//!    F = A + B R^{-1} D^\top C,\quad R = \gamma^2 I - D^\top D,\quad S = \gamma^2 I - D D^\top. $$
//!
//! (This is the matrix of the zeros of `γ²I − G(−s)ᵀG(s)`; its lower-left block is
//! `−γ²CᵀS⁻¹C` before the similarity `diag(I, γI)` that balances the two off-diagonal blocks.)
//!
//! # Method
//!
//! N. A. Bruinsma and M. Steinbuch, "A fast algorithm to compute the H∞-norm of a transfer
//! function matrix", *Systems & Control Letters* 14(4):287–293, 1990; in the lineage of
//! S. Boyd and V. Balakrishnan, "A regularity result for the singular values of a transfer
//! matrix and a quadratically convergent algorithm for computing its L∞-norm", *Systems &
//! Control Letters* 15(1):1–7, 1990, and of SLICOT `AB13DD`.
//!
//! 1. Lower bound `γ_lb = max σ̄(G(jω))` over `ω ∈ {0, ∞}`, Bruinsma & Steinbuch's pole-based
//!    test frequency, and the damped frequencies `|Im λ|` of the most lightly damped poles (a
//!    test point on every dominant resonance); the best resonance is then refined by Brent's
//!    parabolic/golden-section search (Brent 1973) within its half-power width `|Re λ|`. A
//!    coarse logarithmic grid
//!    ([`tol::HINF_GRID_POINTS`] points) adds candidates for broad peaks away from resonances.
//! 2. With `γ = (1 + 2·tol)·γ_lb`, compute the eigenvalues of `H(γ)` and keep the purely
//!    imaginary ones `jω₁ < … < jω_k` (`ωᵢ ≥ 0`). None: `γ` is an upper bound, stop.
//! 3. Otherwise the intervals `[ωᵢ, ωᵢ₊₁]` contain the frequencies where `σ̄ > γ`; evaluate
//!    `σ̄` at all midpoints, set `γ_lb` to the largest value (refined by Brent's search
//!    inside its interval) and go to 2.
//!
//! Near a peak the midpoints converge quadratically to the peak frequency, so a few (2–5)
//! eigenvalue problems of order `2n` suffice; with the local refinement (cheap: `O(n²)` per
//! point on the Hessenberg form) the first or second one usually certifies the bound (on the
//! peer benchmark's random models, n = 50–200, the first one always did:
//! `examples/hinf_profile.rs`). The poles come from the Hessenberg form that the frequency
//! evaluations use anyway ([`linalg::schur::hessenberg_eigenvalues`]). `R⁻¹` and `S⁻¹` are
//! formed from the SVD of `D` with `γ² − σᵢ² = (γ − σᵢ)(γ + σᵢ)`, which is exact to rounding even when `γ ≈ σ̄(D)`.
//!
//! Discrete-time models are mapped to continuous time by the bilinear (Cayley) transform
//! `z = (1 + s)/(1 − s)`, which maps the unit circle onto the imaginary axis and preserves the
//! norm: `A_c = (A + I)⁻¹(A − I)`, `B_c = √2 (A + I)⁻¹B`, `C_c = √2 C(A + I)⁻¹`,
//! `D_c = D − C(A + I)⁻¹B`, with `ω_c = tan(ωT/2)`. (The alternative is the symplectic pencil
//! of the discrete Riccati equation; the transform gives a standard eigenvalue problem of the
//! same order.) Every `σ̄` is evaluated on the *original* discrete model at `z = e^{jωT}`, so the
//! transform only steers the search: the reported norm is an attained value of the model.
//!
//! # Numerical aspects
//!
//! `lower` is always an attained value `σ̄(G(jω_peak))` (computed by Laub's Hessenberg method
//! and an SVD, backward stable); `upper` is certified by the absence of imaginary eigenvalues
//! of `H(upper)` under the tolerance [`tol::HINF_IMAG_AXIS`]. The eigenvalues come from Van
//! Loan's square-reduced method ([`linalg::schur::hamiltonian_eigenvalues`]: `H²` reduced by
//! symplectic orthogonal transformations, then an `n×n` instead of a `2n×2n` Hessenberg QR;
//! measured 0.48–0.55× the time of the unstructured QR at n = 50–200), whose error on a small
//! eigenvalue is `ε‖H‖²κ(μ)/|λ|` instead of `ε‖H‖κ(λ)`. Where that error could move an
//! eigenvalue across the imaginary-axis band (the test of [`tol::HINF_SQUARE_REDUCED_BAND`],
//! with the eigenvalue condition numbers of `μ = λ²`), the eigenvalues are recomputed by the
//! backward-stable unstructured QR ([`linalg::schur::real_schur_eigenvalues`]), so the
//! certificate is as reliable as with the unstructured QR alone; [`HinfNorm::unstructured_solves`]
//! counts those fallbacks (none on the peer benchmark's models). Lightly damped modes are safe: the
//! Hamiltonian's eigenvalues near such a mode have `|Re λ| ≈ ζω`, far outside the rounding
//! band unless the mode is itself within rounding of the axis (which the stability test reports
//! as an infinite norm).

use crate::analysis::poles::{boundary_pole, poles};
use crate::error::{Result, SsError};
use crate::freq::HessenbergRealization;
use crate::model::{Ss, Time};
use crate::tol;
use faer::prelude::Solve;
use faer::{Mat, MatRef, c64};
use linalg::LinalgError;

/// The H∞ norm of a model with the frequency where it is attained and the bracket that the
/// iteration certified.
#[derive(Debug, Clone, PartialEq)]
pub struct HinfNorm {
    /// `‖G‖∞`: equal to `lower`, the largest `σ̄(G(jω))` found (`f64::INFINITY` for a model
    /// that is not stable).
    pub norm: f64,
    /// Frequency in rad/s where `σ̄(G(jω)) = norm`: `0.0` for a pure gain (flat response),
    /// `f64::INFINITY` when the supremum is `σ̄(D)` at infinite frequency (continuous time; the
    /// Nyquist frequency `π/T` in discrete time). For an unstable model: the frequency of the
    /// pole on the stability boundary (`|Im λ|`, or `|arg λ|/T`), or `NaN` when the critical
    /// pole is strictly outside the stability region.
    pub peak_frequency: f64,
    /// Number of Hamiltonian eigenvalue problems solved (0 for a pure gain or an unstable
    /// model).
    pub iterations: usize,
    /// Certified lower bound: an attained value `σ̄(G(j·peak_frequency))`.
    pub lower: f64,
    /// Upper bound: the last `γ` whose Hamiltonian had no imaginary eigenvalue,
    /// `upper ≤ (1 + 2·rel_tol)·lower`.
    pub upper: f64,
    /// How many of the `iterations` eigenvalue problems were solved twice: the square-reduced
    /// method's verdict on the imaginary axis was doubtful (an eigenvalue within its error
    /// bound of the axis band, [`tol::HINF_SQUARE_REDUCED_BAND`]), so the eigenvalues were
    /// recomputed by the unstructured QR.
    pub unstructured_solves: usize,
}

/// H∞ norm `‖G‖∞ = sup_ω σ̄(G(jω))` (continuous) or `sup_θ σ̄(G(e^{jθ}))` (discrete) of a
/// stable model, with the peak frequency.
///
/// # Arguments
/// * `sys` — the model, `n` states, `m` inputs, `p` outputs, continuous or discrete; any `D`.
/// * `rel_tol` — relative accuracy: on return `lower ≤ ‖G‖∞ ≤ upper ≤ (1 + 2·rel_tol)·lower`.
///   `0.0` selects [`tol::HINF_REL_TOL`] (`1e-10`).
///
/// # Tolerances
/// Imaginary eigenvalues of `H(γ)`: `|Re λ| ≤ HINF_IMAG_AXIS · ‖H‖_F` ([`tol::HINF_IMAG_AXIS`],
/// `√ε`). Stability boundary: a pole is on the imaginary axis when
/// `|Re λ| ≤ STABILITY · max(1, |λ|)` (on the unit circle when
/// `||λ| − 1| ≤ STABILITY · max(1, |λ|)`), [`tol::STABILITY`] `= 1000·ε`, the per-pole test of
/// [`crate::analysis::poles::is_pole_on_boundary`] shared with `is_stable`. The test is
/// relative to each pole, not to `‖A‖`: a slow stable pole (an integrator approximated by
/// `−10⁻⁶`, next to fast modes) gives a finite, large norm, as in MATLAB's `hinfnorm`.
///
/// # Errors
/// * [`SsError::InvalidArgument`] when `rel_tol` is negative or not finite.
/// * [`SsError::NoConvergence`] when [`tol::HINF_MAX_ITERATIONS`] iterations did not close the
///   bracket (with both bounds in the message), or an eigenvalue/SVD computation failed.
/// * [`SsError::NotInvertible`] (discrete models only) if `A + I` is numerically singular.
///
/// A model that is not stable is *not* an error: its H∞ norm is infinite, and the result has
/// `norm = lower = upper = f64::INFINITY` (never a large finite number).
///
/// # Method
/// Bruinsma & Steinbuch (1990), see the module documentation; discrete models via the
/// bilinear transform.
///
/// # Numerical aspects
/// `norm` is an attained value `σ̄(G(j·peak_frequency))`; `upper/lower − 1` is the certified
/// relative gap (typically far below `rel_tol` thanks to quadratic convergence).
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, norm::hinfnorm};
/// // G(s) = 1/(s² + 0.2 s + 1): peak 1/(2ζ√(1−ζ²)) at ω = √(1−2ζ²), ζ = 0.1.
/// let g = Ss::new(mat![[0.0, 1.0], [-1.0, -0.2]], mat![[0.0], [1.0]], mat![[1.0, 0.0]], mat![[0.0]]).unwrap();
/// let h = hinfnorm(&g, 0.0).unwrap();
/// let z: f64 = 0.1;
/// assert!((h.norm - 1.0 / (2.0 * z * (1.0 - z * z).sqrt())).abs() < 1e-9);
/// assert!((h.peak_frequency - (1.0 - 2.0 * z * z).sqrt()).abs() < 1e-6);
/// ```
#[doc(alias = "norm_inf")]
#[doc(alias = "ab13dd")]
pub fn hinfnorm(sys: &Ss, rel_tol: f64) -> Result<HinfNorm> {
    if !rel_tol.is_finite() || rel_tol < 0.0 {
        return Err(SsError::InvalidArgument(format!(
            "hinfnorm: the relative tolerance must be finite and non-negative, got {rel_tol}"
        )));
    }
    let rel_tol = if rel_tol == 0.0 { tol::HINF_REL_TOL } else { rel_tol };
    let (n, m, p) = (sys.nstates(), sys.ninputs(), sys.noutputs());
    if m == 0 || p == 0 {
        return Ok(flat(0.0));
    }
    let d_svd = RealSvd::new(sys.d())?;
    let sd = d_svd.sigma.first().copied().unwrap_or(0.0);
    if n == 0 {
        return Ok(flat(sd));
    }
    // The poles from the Hessenberg form that the frequency evaluations need anyway: one
    // Hessenberg reduction instead of two, and dkit's QR kernel.
    let hr = HessenbergRealization::new(sys)?;
    let poles = match linalg::schur::hessenberg_eigenvalues(hr.h.as_ref()) {
        Ok(p) => p,
        Err(_) => poles(sys)?,
    };
    if let Some(peak_frequency) = boundary_pole(sys.time(), &poles) {
        return Ok(infinite(peak_frequency));
    }
    match sys.time() {
        Time::Continuous => {
            let eval = |w: f64| -> Result<f64> {
                if w.is_infinite() {
                    return Ok(sd);
                }
                sigma_at(&hr, c64::new(0.0, w))
            };
            let problem = Hamiltonian::new(sys.a(), sys.b(), sys.c(), &d_svd);
            iterate(&problem, &poles, eval, rel_tol, |w| w)
        }
        Time::Discrete { ts } => {
            let sc = cayley(sys.a(), sys.b(), sys.c(), sys.d())?;
            let dc_svd = RealSvd::new(sc.d())?;
            let poles_c: Vec<c64> = poles
                .iter()
                .map(|&z| (z - c64::new(1.0, 0.0)) / (z + c64::new(1.0, 0.0)))
                .collect();
            // σ̄ on the original model at z = e^{jθ}, θ = 2·atan(ω_c) (θ = π at ω_c = ∞).
            let eval = |w: f64| -> Result<f64> {
                let theta = 2.0 * w.atan();
                sigma_at(&hr, c64::new(theta.cos(), theta.sin()))
            };
            let problem = Hamiltonian::new(sc.a(), sc.b(), sc.c(), &dc_svd);
            iterate(&problem, &poles_c, eval, rel_tol, |w| 2.0 * w.atan() / ts)
        }
    }
}

/// The result for a flat response `σ̄(G(jω)) = value` (no states, no inputs or outputs, or
/// `G ≡ 0`): known exactly, without iterations.
fn flat(value: f64) -> HinfNorm {
    HinfNorm {
        norm: value,
        peak_frequency: 0.0,
        iterations: 0,
        lower: value,
        upper: value,
        unstructured_solves: 0,
    }
}

/// The result for a model that is not stable.
fn infinite(peak_frequency: f64) -> HinfNorm {
    HinfNorm {
        norm: f64::INFINITY,
        peak_frequency,
        iterations: 0,
        lower: f64::INFINITY,
        upper: f64::INFINITY,
        unstructured_solves: 0,
    }
}

/// `σ̄(G(s))` for a model with no pole on the boundary. [`HessenbergRealization::evaluate`]
/// already falls back to a dense complex LU where the Hessenberg pivot is tiny but `s` is not
/// a pole (a slow stable pole next to fast ones); only an exact pole, or a non-finite value,
/// counts as `+∞`.
fn sigma_at(hr: &HessenbergRealization, s: c64) -> Result<f64> {
    match hr.evaluate(s) {
        Ok(g) => {
            let v = sigma_max_complex(&g)?;
            Ok(if v.is_finite() { v } else { f64::INFINITY })
        }
        Err(SsError::PoleAt { .. }) => Ok(f64::INFINITY),
        Err(e) => Err(e),
    }
}

/// Largest singular value of a complex matrix (the 2-norm of a vector).
fn sigma_max_complex(g: &Mat<c64>) -> Result<f64> {
    if g.nrows() == 0 || g.ncols() == 0 {
        return Ok(0.0);
    }
    if g.nrows() == 1 || g.ncols() == 1 {
        return Ok(g.norm_l2());
    }
    let s = g.singular_values().map_err(|_| SsError::NoConvergence {
        what: format!("SVD of G(jω) ({}×{})", g.nrows(), g.ncols()),
    })?;
    Ok(s.iter().fold(0.0_f64, |a, &b| a.max(b)))
}

/// Full SVD `D = U Σ Vᵀ` of a real matrix, singular values in decreasing order.
struct RealSvd {
    u: Mat<f64>,
    v: Mat<f64>,
    sigma: Vec<f64>,
}

impl RealSvd {
    fn new(d: MatRef<'_, f64>) -> Result<RealSvd> {
        let (p, m) = (d.nrows(), d.ncols());
        if p == 0 || m == 0 {
            return Ok(RealSvd {
                u: Mat::identity(p, p),
                v: Mat::identity(m, m),
                sigma: Vec::new(),
            });
        }
        let svd = d.svd().map_err(|_| {
            SsError::from(LinalgError::NoConvergence { what: "SVD of D", iterations: 0 })
        })?;
        let k = p.min(m);
        let sigma: Vec<f64> = (0..k).map(|i| svd.S()[i]).collect();
        Ok(RealSvd { u: svd.U().to_owned(), v: svd.V().to_owned(), sigma })
    }
}

/// The data of `H(γ)` in the singular-vector bases of `D`: `B̂ = BV`, `Ĉ = UᵀC`.
struct Hamiltonian {
    a: Mat<f64>,
    bv: Mat<f64>,
    uc: Mat<f64>,
    sigma: Vec<f64>,
}

impl Hamiltonian {
    fn new(a: MatRef<'_, f64>, b: MatRef<'_, f64>, c: MatRef<'_, f64>, d: &RealSvd) -> Hamiltonian {
        Hamiltonian {
            a: a.to_owned(),
            bv: b * &d.v,
            uc: d.u.transpose() * c,
            sigma: d.sigma.clone(),
        }
    }

    /// `1/(γ² − σᵢ²)` for the `len` directions (σᵢ = 0 beyond the rank part).
    fn inverse_weights(&self, gamma: f64, len: usize) -> Vec<f64> {
        (0..len)
            .map(|i| {
                let s = self.sigma.get(i).copied().unwrap_or(0.0);
                1.0 / ((gamma - s) * (gamma + s))
            })
            .collect()
    }

    /// `H(γ)` (order 2n) for `γ > σ̄(D)`, in the balanced form of the module docs.
    fn matrix(&self, gamma: f64) -> Mat<f64> {
        let n = self.a.nrows();
        let (m, p) = (self.bv.ncols(), self.uc.nrows());
        let r = self.inverse_weights(gamma, m);
        let s = self.inverse_weights(gamma, p);
        // F = A + Σᵢ (rᵢσᵢ) b̂ᵢ ĉᵢ over the rank part of D.
        let k = self.sigma.len();
        let mut f = self.a.clone();
        if k > 0 && self.sigma[0] > 0.0 {
            let bs = Mat::<f64>::from_fn(n, k, |i, j| self.bv[(i, j)] * r[j] * self.sigma[j]);
            f += &bs * self.uc.subrows(0, k);
        }
        let bg = Mat::<f64>::from_fn(n, m, |i, j| self.bv[(i, j)] * gamma * r[j]);
        let g = &bg * self.bv.transpose();
        let cg = Mat::<f64>::from_fn(p, n, |i, j| self.uc[(i, j)] * gamma * s[i]);
        let q = self.uc.transpose() * &cg;
        let mut h = Mat::<f64>::zeros(2 * n, 2 * n);
        for j in 0..n {
            for i in 0..n {
                h[(i, j)] = f[(i, j)];
                h[(i, n + j)] = 0.5 * (g[(i, j)] + g[(j, i)]);
                h[(n + i, j)] = -0.5 * (q[(i, j)] + q[(j, i)]);
                h[(n + i, n + j)] = -f[(j, i)];
            }
        }
        h
    }

    /// The nonnegative frequencies `ω` with `jω` an eigenvalue of `H(γ)`, sorted, and whether
    /// the unstructured QR had to be used.
    ///
    /// The eigenvalues come from Van Loan's square-reduced method
    /// ([`linalg::schur::hamiltonian_eigenvalues`], about half the time of the unstructured QR
    /// of order `2n`), whose error on an eigenvalue `λ = ±√μ` is about
    /// `ε‖H‖²·κ(μ)/|λ|` instead of `ε‖H‖·κ(λ)`. An eigenvalue counts as imaginary when
    /// `|Re λ| ≤ band = HINF_IMAG_AXIS·‖H‖_F`, as before. The verdict is *doubtful* when some
    /// eigenvalue outside the band is within its structured error bound of it:
    /// `band < |Re λ| ≤ band + HINF_SQUARE_REDUCED_BAND · δλ`, with
    /// `δλ = δμ/max(|λ|, √δμ)`, `δμ = ε‖H‖_F²·κ(μ)` and `κ(μ)` the eigenvalue condition number
    /// of `μ = λ²` in `W₁₁` ([`linalg::schur::HamiltonianEigenvalues::error_bound`]; the
    /// near-double `μ` pair at a peak is ill-conditioned, and `κ(μ)` says by how much; the
    /// `O(n²)` `κ(μ)` is only computed for eigenvalues that pass the screen with
    /// `κ = HINF_SQUARE_REDUCED_MAX_CONDITION`). Then a true
    /// imaginary eigenvalue may have been pushed off the axis, which would turn into a wrong
    /// certificate, so the eigenvalues are recomputed by the backward-stable unstructured QR
    /// ([`linalg::schur::real_schur_eigenvalues`]). Eigenvalues put *into* the band by the
    /// structured error are harmless: they only add test frequencies, and `σ̄` is evaluated
    /// exactly there.
    fn imaginary_frequencies(&self, gamma: f64) -> Result<(Vec<f64>, bool)> {
        let h = self.matrix(gamma);
        let n2 = h.nrows();
        let nh = h.norm_l2();
        let band = tol::HINF_IMAG_AXIS * nh;
        let structured = linalg::schur::hamiltonian_eigenvalues(h.as_ref())
            .ok()
            .filter(|s| !square_reduced_doubtful(s, band));
        let unstructured = structured.is_none();
        let eigs = match structured {
            Some(s) => s.eigenvalues,
            None => linalg::schur::real_schur_eigenvalues(h.as_ref()).map_err(|_| {
                SsError::NoConvergence {
                    what: format!("eigenvalues of the H∞ Hamiltonian ({n2}×{n2}, γ = {gamma})"),
                }
            })?,
        };
        let mut w: Vec<f64> =
            eigs.iter().filter(|l| l.re.abs() <= band && l.im >= 0.0).map(|l| l.im).collect();
        w.sort_by(f64::total_cmp);
        Ok((w, unstructured))
    }
}

/// `true` when the square-reduced eigenvalues `s` cannot decide the imaginary-axis test with
/// band `band` (see [`Hamiltonian::imaginary_frequencies`]).
fn square_reduced_doubtful(s: &linalg::schur::HamiltonianEigenvalues, band: f64) -> bool {
    let c = tol::HINF_SQUARE_REDUCED_BAND;
    s.eigenvalues.chunks(2).enumerate().any(|(k, pair)| {
        let dist = pair[0].re.abs();
        // Screen with κ = HINF_SQUARE_REDUCED_MAX_CONDITION before the O(n²) κ(μ).
        dist > band
            && dist <= band + c * s.error_bound_for(k, tol::HINF_SQUARE_REDUCED_MAX_CONDITION)
            && dist <= band + c * s.error_bound(k)
    })
}

/// Bilinear transform of a discrete model to a continuous one with the same norm (see the
/// module docs).
fn cayley(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
) -> Result<Ss> {
    let n = a.nrows();
    let mut api = a.to_owned();
    let mut ami = a.to_owned();
    for i in 0..n {
        api[(i, i)] += 1.0;
        ami[(i, i)] -= 1.0;
    }
    let rcond = linalg::cond::rcond1(api.as_ref())?;
    if rcond <= tol::SINGULAR_RCOND_FACTOR * n as f64 * tol::EPS {
        return Err(SsError::NotInvertible(format!(
            "hinfnorm: A + I ({n}×{n}) is singular to working precision (rcond = {rcond:e}); the model has a pole near z = −1"
        )));
    }
    let lu = api.partial_piv_lu();
    let r2 = std::f64::consts::SQRT_2;
    let ac = lu.solve(&ami);
    let mb = lu.solve(b);
    let cm = lu.solve_transpose(c.transpose()).transpose().to_owned();
    let bc = &mb * r2;
    let ccm = &cm * r2;
    let dc = d - c * &mb;
    Ss::new(ac, bc, ccm, dc)
}

/// Pole-based test frequencies `(ω, half-width)`: `|Im λ|` of the
/// [`tol::HINF_TEST_POLES`] complex poles with the smallest damping ratio `−Re λ/|λ|` (the
/// resonances), and `|λ|` of the pole maximising Bruinsma & Steinbuch's
/// `|Im λ/(Re λ·|λ|)|` (or the largest real pole magnitude when all are real). The half-width
/// `|Re λ|` is the width of the resonance, used to bracket the local refinement.
fn test_frequencies(poles: &[c64]) -> Vec<(f64, f64)> {
    let finite: Vec<c64> =
        poles.iter().copied().filter(|l| l.re.is_finite() && l.im.is_finite()).collect();
    let mut complex: Vec<c64> = finite.iter().copied().filter(|l| l.im > 0.0).collect();
    complex.sort_by(|x, y| (-x.re / x.norm()).total_cmp(&(-y.re / y.norm())));
    let mut w: Vec<(f64, f64)> =
        complex.iter().take(tol::HINF_TEST_POLES).map(|l| (l.im, l.re.abs())).collect();
    let bs = if complex.is_empty() {
        finite.iter().copied().max_by(|x, y| x.norm().total_cmp(&y.norm()))
    } else {
        complex.iter().copied().max_by(|x, y| {
            (x.im / (x.re * x.norm())).abs().total_cmp(&(y.im / (y.re * y.norm())).abs())
        })
    };
    if let Some(l) = bs
        && l.norm() > 0.0
    {
        w.push((l.norm(), l.re.abs()));
    }
    w
}

/// Brent's method (parabolic interpolation safeguarded by golden-section steps) for a local
/// maximum of `f` on `[lo, hi]`, returning the best point seen if it beats `(best, best_w)`.
/// Stops when the bracket around the best point is within `±2·tol₁`,
/// `tol₁ = `[`tol::HINF_REFINE_WIDTH`]` · (hi − lo) + 2ε|ω|`, or after
/// [`tol::HINF_REFINE_STEPS`] evaluations. The brackets are about as wide as the peak (a
/// resonance's `±2|Re λ|`, or an interval where `σ̄ > γ`), and `σ̄` is quadratic at a peak on
/// that scale, so `ω` to `√ε` of the bracket gives the peak value to `O(ε)` relative (a
/// tolerance relative to `|ω|` instead would leave `(√ε·ω/width)²`, i.e. `2·10⁻¹⁰` for a
/// resonance with `ζ = 10⁻³`); the `2ε|ω|` term keeps the steps above the spacing of floats.
/// The parabolic steps converge superlinearly (10–11 evaluations to the peak value's last
/// bits on resonances with `ζ = 10⁻³…0.3`, unit test below, where a golden-section search
/// needs about 37 to shrink the bracket by `√ε`).
/// Every value returned is an attained `σ̄`, so this only ever tightens the lower bound.
///
/// Reference: R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall
/// 1973, ch. 5 (procedure `localmin`), applied to `−σ̄`.
fn refine(
    f: &mut impl FnMut(f64) -> Result<f64>,
    lo: f64,
    hi: f64,
    best: f64,
    best_w: f64,
) -> Result<(f64, f64)> {
    let lo = lo.max(0.0);
    if !(hi.is_finite() && hi > lo) {
        return Ok((best, best_w));
    }
    // Golden-section fraction (3 − √5)/2.
    let golden = 0.5 * (3.0 - 5f64.sqrt());
    let abs_tol = tol::HINF_REFINE_WIDTH * (hi - lo);
    let (mut a, mut b) = (lo, hi);
    // Minimise g = −σ̄: x the best point, w the second best, v the previous w.
    let mut x = a + golden * (b - a);
    let (mut w, mut v) = (x, x);
    let mut gx = -f(x)?;
    let (mut gw, mut gv) = (gx, gx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..tol::HINF_REFINE_STEPS {
        let m = 0.5 * (a + b);
        let tol1 = abs_tol + 2.0 * tol::EPS * x.abs();
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden_step = true;
        if e.abs() > tol1 {
            // Parabola through (v, gv), (w, gw), (x, gx).
            let r = (x - w) * (gx - gv);
            let mut q = (x - v) * (gx - gw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let e_old = e;
            e = d;
            if p.abs() < (0.5 * q * e_old).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = if x < m { tol1 } else { -tol1 };
                }
                golden_step = false;
            }
        }
        if golden_step {
            e = if x < m { b - x } else { a - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let gu = -f(u)?;
        if gu <= gx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, gv, w, gw, x, gx) = (w, gw, x, gx, u, gu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if gu <= gw || w == x {
                (v, gv, w, gw) = (w, gw, u, gu);
            } else if gu <= gv || v == x || v == w {
                (v, gv) = (u, gu);
            }
        }
    }
    Ok(if -gx > best { (-gx, x) } else { (best, best_w) })
}

/// The γ iteration on the continuous-time problem; `eval(ω_c)` is `σ̄` at continuous
/// frequency `ω_c` (`∞` allowed) and `to_freq` maps `ω_c` to the model's frequency.
fn iterate(
    ham: &Hamiltonian,
    poles: &[c64],
    mut eval: impl FnMut(f64) -> Result<f64>,
    rel_tol: f64,
    to_freq: impl Fn(f64) -> f64,
) -> Result<HinfNorm> {
    let n = ham.a.nrows();
    // Step 1: lower bound from ω = ∞, ω = 0 and the pole frequencies.
    let mut lower = eval(f64::INFINITY)?;
    let mut peak = f64::INFINITY;
    let mut bracket = None;
    let mut candidates: Vec<(f64, f64, f64)> =
        test_frequencies(poles).into_iter().map(|(w, h)| (w, w - 2.0 * h, w + 2.0 * h)).collect();
    // A coarse logarithmic grid over the pole magnitudes, a decade beyond each end, catches
    // broad peaks away from any resonance; each point is bracketed by its neighbours.
    let mags: Vec<f64> =
        poles.iter().map(|l| l.norm()).filter(|r| r.is_finite() && *r > 0.0).collect();
    if let (Some(lo), Some(hi)) =
        (mags.iter().copied().reduce(f64::min), mags.iter().copied().reduce(f64::max))
    {
        let k = tol::HINF_GRID_POINTS;
        let (a, b) = (lo.log10() - 1.0, hi.log10() + 1.0);
        let grid: Vec<f64> =
            (0..k).map(|i| 10f64.powf(a + (b - a) * i as f64 / (k - 1) as f64)).collect();
        candidates.push((0.0, 0.0, grid[0]));
        // The slowest pole's frequency (peaks of near-integrators sit between 0 and it).
        candidates.push((lo, 0.0, 2.0 * lo));
        for i in 0..k {
            let left = if i == 0 { 0.0 } else { grid[i - 1] };
            let right = grid.get(i + 1).copied().unwrap_or(2.0 * grid[i]);
            candidates.push((grid[i], left, right));
        }
    } else {
        candidates.push((0.0, 0.0, 0.0));
    }
    for (w, lo, hi) in candidates {
        let s = eval(w)?;
        if s > lower {
            (lower, peak) = (s, w);
            bracket = Some((lo, hi));
        }
    }
    // Refine the best resonance locally, so that the first Hamiltonian usually certifies it.
    if let Some((lo, hi)) = bracket {
        (lower, peak) = refine(&mut eval, lo, hi, lower, peak)?;
    }
    if lower == 0.0 {
        // G vanished (to the last bit) at every test point. A nonzero strictly proper entry
        // has at most n − 1 zeros, so n more distinct points decide whether G ≡ 0.
        for k in 0..n {
            let w = (k + 1) as f64 / (n as f64);
            let s = eval(w)?;
            if s > lower {
                (lower, peak) = (s, w);
            }
        }
        if lower == 0.0 {
            return Ok(flat(0.0));
        }
    }
    let mut iterations = 0;
    let mut unstructured_solves = 0;
    loop {
        if lower.is_infinite() {
            return Ok(infinite(to_freq(peak)));
        }
        let gamma = (1.0 + 2.0 * rel_tol) * lower;
        if iterations == tol::HINF_MAX_ITERATIONS {
            return Err(SsError::NoConvergence {
                what: format!(
                    "hinfnorm: Bruinsma–Steinbuch iteration ({iterations} steps; bounds {lower} ≤ ‖G‖∞ ≤ {gamma}?)"
                ),
            });
        }
        iterations += 1;
        let (w, unstructured) = ham.imaginary_frequencies(gamma)?;
        unstructured_solves += usize::from(unstructured);
        let mut best = lower;
        let mut best_w = peak;
        let mut best_pair = None;
        for pair in w.windows(2) {
            let mid = 0.5 * (pair[0] + pair[1]);
            let s = eval(mid)?;
            if s > best {
                (best, best_w, best_pair) = (s, mid, Some((pair[0], pair[1])));
            }
        }
        if let Some((lo, hi)) = best_pair {
            (best, best_w) = refine(&mut eval, lo, hi, best, best_w)?;
        }
        if w.is_empty() || best <= lower {
            // No imaginary eigenvalue, or only rounding-level intervals that no midpoint
            // confirms: γ is an upper bound.
            return Ok(HinfNorm {
                norm: lower,
                peak_frequency: to_freq(peak),
                iterations,
                lower,
                upper: gamma,
                unstructured_solves,
            });
        }
        (lower, peak) = (best, best_w);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::freq::{evalfr, logspace};
    use faer::mat;
    use proptest::prelude::*;
    use testkit::strategies::{random_mat, random_stable, rng, with_spectrum};

    fn sigma_dense(sys: &Ss, w: f64) -> f64 {
        let s = match sys.time() {
            Time::Continuous => c64::new(0.0, w),
            Time::Discrete { ts } => c64::new((w * ts).cos(), (w * ts).sin()),
        };
        sigma_max_complex(&evalfr(sys, s).unwrap()).unwrap()
    }

    fn second_order(zeta: f64, wn: f64) -> Ss {
        Ss::new(
            mat![[0.0, 1.0], [-wn * wn, -2.0 * zeta * wn]],
            mat![[0.0], [1.0]],
            mat![[wn * wn, 0.0]],
            mat![[0.0]],
        )
        .unwrap()
    }

    #[test]
    fn first_order_peak_at_dc() {
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let h = hinfnorm(&g, 0.0).unwrap();
        assert!((h.norm - 1.0).abs() < 1e-14 && h.peak_frequency == 0.0, "{h:?}");
        assert!(
            h.lower <= h.upper
                && h.upper <= h.lower * (1.0 + 2.0 * tol::HINF_REL_TOL) * (1.0 + 1e-15)
        );
    }

    #[test]
    fn lightly_damped_second_order_is_analytic() {
        for (zeta, wn) in [(1e-4, 1.0), (1e-4, 250.0), (0.3, 2.0)] {
            let h = hinfnorm(&second_order(zeta, wn), 0.0).unwrap();
            let want = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
            let w_peak = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
            assert!((h.norm - want).abs() <= 1e-9 * want, "ζ = {zeta}: {} vs {want}", h.norm);
            assert!(
                (h.peak_frequency - w_peak).abs() <= 1e-5 * wn,
                "ζ = {zeta}: ω {} vs {w_peak}",
                h.peak_frequency
            );
            // The certified upper bound really bounds the analytic norm.
            assert!(
                h.upper >= want * (1.0 - 1e-15) && h.upper >= h.lower && h.iterations >= 1,
                "{h:?}"
            );
        }
    }

    #[test]
    fn pure_gain_and_empty_systems() {
        let d = mat![[3.0, 4.0], [0.0, 0.0]];
        let h = hinfnorm(&Ss::gain(d), 0.0).unwrap();
        assert!((h.norm - 5.0).abs() < 1e-14 && h.iterations == 0);
        let e = Ss::new(
            -Mat::<f64>::identity(2, 2),
            Mat::zeros(2, 0),
            Mat::zeros(1, 2),
            Mat::zeros(1, 0),
        )
        .unwrap();
        assert_eq!(hinfnorm(&e, 0.0).unwrap().norm, 0.0);
        // B = 0: G ≡ 0.
        let z = Ss::new(
            mat![[-1.0, 0.0], [0.0, -2.0]],
            Mat::zeros(2, 1),
            mat![[1.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        let h = hinfnorm(&z, 0.0).unwrap();
        assert_eq!((h.norm, h.upper), (0.0, 0.0));
    }

    #[test]
    fn peak_at_infinity_and_allpass() {
        // G(s) = 2 − 1/(s + 1): |G| rises from 1 to 2 as ω → ∞.
        let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[-1.0]], mat![[2.0]]).unwrap();
        let h = hinfnorm(&g, 0.0).unwrap();
        assert!((h.norm - 2.0).abs() < 1e-14 && h.peak_frequency.is_infinite(), "{h:?}");
        assert!(h.upper <= 2.0 * (1.0 + 3.0 * tol::HINF_REL_TOL));
        // All-pass (s − 1)/(s + 1): flat |G| = 1.
        let ap = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[-2.0]], mat![[1.0]]).unwrap();
        let h = hinfnorm(&ap, 0.0).unwrap();
        assert!((h.norm - 1.0).abs() < 1e-12 && h.upper < 1.0 + 1e-9, "{h:?}");
    }

    #[test]
    fn unstable_models_have_infinite_norm() {
        // Poles ±2j (undamped oscillator) plus a stable mode: infinite, peak at ω = 2.
        let osc = Ss::new(
            mat![[0.0, 1.0, 0.0], [-4.0, 0.0, 0.0], [1.0, 0.0, -1.0]],
            mat![[0.0], [1.0], [0.0]],
            mat![[0.0, 0.0, 1.0]],
            mat![[0.0]],
        )
        .unwrap();
        let h = hinfnorm(&osc, 0.0).unwrap();
        assert!(
            h.norm.is_infinite() && h.lower.is_infinite() && (h.peak_frequency - 2.0).abs() < 1e-12,
            "{h:?}"
        );
        // Right-half-plane pole: infinite, no boundary frequency.
        let rhp = Ss::new(mat![[0.5]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        let h = hinfnorm(&rhp, 0.0).unwrap();
        assert!(h.norm == f64::INFINITY && h.peak_frequency.is_nan());
        // Discrete pole at z = −1: peak at Nyquist.
        let d = Ss::new_discrete(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]], 0.5).unwrap();
        let h = hinfnorm(&d, 0.0).unwrap();
        assert!(
            h.norm.is_infinite() && (h.peak_frequency - std::f64::consts::PI / 0.5).abs() < 1e-12
        );
    }

    #[test]
    fn bad_tolerance_is_an_error() {
        let g = second_order(0.5, 1.0);
        assert!(matches!(hinfnorm(&g, -1.0), Err(SsError::InvalidArgument(m)) if m.contains("-1")));
        assert!(matches!(hinfnorm(&g, f64::NAN), Err(SsError::InvalidArgument(_))));
        // A loose tolerance still brackets the norm.
        let h = hinfnorm(&g, 1e-2).unwrap();
        let exact = hinfnorm(&g, 0.0).unwrap().norm;
        assert!(h.lower <= exact * (1.0 + 1e-12) && exact <= h.upper * (1.0 + 1e-12));
    }

    #[test]
    fn mimo_with_feedthrough_matches_dense_grid() {
        let mut r = rng(7);
        let a = with_spectrum(&mut r, &[-0.5, -3.0], &[(-0.05, 1.5), (-0.2, 7.0)]);
        let (b, c, d) =
            (random_mat(&mut r, 6, 3), random_mat(&mut r, 2, 6), random_mat(&mut r, 2, 3));
        let g = Ss::new(a, b, c, d).unwrap();
        let h = hinfnorm(&g, 0.0).unwrap();
        let grid = logspace(-3.0, 3.0, 4000);
        let grid_max = grid.iter().map(|&w| sigma_dense(&g, w)).fold(0.0, f64::max);
        assert!(h.norm >= grid_max * (1.0 - 1e-12), "{} < grid {grid_max}", h.norm);
        assert!(h.norm <= grid_max * 1.01, "grid should come close: {} vs {grid_max}", h.norm);
        assert!((sigma_dense(&g, h.peak_frequency) - h.norm).abs() <= 1e-10 * h.norm);
    }

    #[test]
    fn discrete_example_matches_unit_circle_grid() {
        // Lightly damped discrete resonance plus a real pole, sampled at T = 0.1, D ≠ 0.
        let ts = 0.1;
        let (rho, theta) = (0.995_f64, 0.6_f64);
        let a = mat![
            [rho * theta.cos(), -rho * theta.sin(), 0.0],
            [rho * theta.sin(), rho * theta.cos(), 0.0],
            [0.3, 0.0, 0.4]
        ];
        let g = Ss::new_discrete(
            a,
            mat![[1.0, 0.0], [0.0, 1.0], [1.0, -1.0]],
            mat![[1.0, 0.5, 0.0], [0.0, 1.0, 2.0]],
            mat![[0.1, 0.0], [0.0, -0.2]],
            ts,
        )
        .unwrap();
        let h = hinfnorm(&g, 0.0).unwrap();
        let nyq = std::f64::consts::PI / ts;
        let grid: Vec<f64> = (0..=20000).map(|k| nyq * k as f64 / 20000.0).collect();
        let (mut gm, mut gw) = (0.0, 0.0);
        for &w in &grid {
            let s = sigma_dense(&g, w);
            if s > gm {
                (gm, gw) = (s, w);
            }
        }
        assert!(
            h.norm >= gm * (1.0 - 1e-12) && h.norm <= gm * (1.0 + 1e-3),
            "{} vs grid {gm}",
            h.norm
        );
        assert!(
            (h.peak_frequency - gw).abs() <= 2.0 * nyq / 20000.0,
            "{} vs {gw}",
            h.peak_frequency
        );
        assert!((sigma_dense(&g, h.peak_frequency) - h.norm).abs() <= 1e-10 * h.norm);
        assert!(h.peak_frequency >= 0.0 && h.peak_frequency <= nyq);
    }

    fn stable_discrete(r: &mut impl rand::Rng, n: usize) -> Mat<f64> {
        let a = random_mat(r, n, n);
        let rho = crate::analysis::poles::eigenvalues(a.as_ref(), "test")
            .unwrap()
            .iter()
            .fold(0.0_f64, |x, l| x.max(l.norm()));
        let scale = r.random_range(0.3..0.97) / rho.max(1e-3);
        &a * scale
    }

    /// `diag(g₁, g₂, g₃)`: a dominant resonance `g₁` (ζ₁, ω₁), a second lightly damped
    /// resonance `g₂` (ζ₂, ω₂) below it, and a fast first-order lag `k/(s/p + 1)` that makes
    /// `‖H(γ)‖` large next to the slow eigenvalues.
    fn slow_and_fast(z1: f64, w1: f64, z2: f64, w2: f64, k: f64, p: f64) -> Ss {
        let a = Mat::from_fn(5, 5, |i, j| match (i, j) {
            (0, 1) => 1.0,
            (1, 0) => -w1 * w1,
            (1, 1) => -2.0 * z1 * w1,
            (2, 3) => 1.0,
            (3, 2) => -w2 * w2,
            (3, 3) => -2.0 * z2 * w2,
            (4, 4) => -p,
            _ => 0.0,
        });
        let b = Mat::from_fn(5, 3, |i, j| match (i, j) {
            (1, 0) | (3, 1) => 1.0,
            (4, 2) => p,
            _ => 0.0,
        });
        let c = Mat::from_fn(3, 5, |i, j| match (i, j) {
            (0, 0) => w1 * w1,
            (1, 2) => w2 * w2,
            (2, 4) => k,
            _ => 0.0,
        });
        Ss::new(a, b, c, Mat::zeros(3, 3)).unwrap()
    }

    /// Brent's search finds a resonance peak to the last bits with few evaluations, also for a
    /// peak at the end of the bracket (ω = 0).
    #[test]
    fn brent_refinement_is_accurate_and_cheap() {
        for (zeta, lo, hi) in [(0.05, 0.9, 1.1), (1e-3, 0.99, 1.01), (0.3, 0.5, 1.2)] {
            let mut count = 0;
            let mut f = |w: f64| -> Result<f64> {
                count += 1;
                Ok(1.0 / c64::new(1.0 - w * w, 2.0 * zeta * w).norm())
            };
            let (best, w) = refine(&mut f, lo, hi, 0.0, 0.0).unwrap();
            let want = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
            assert!((best - want).abs() <= 1e-13 * want, "ζ = {zeta}: {best} vs {want} at {w}");
            assert!(count <= 25, "ζ = {zeta}: {count} evaluations");
        }
        // Monotone decreasing from ω = 0: the maximum is at the left end.
        let mut count = 0;
        let mut f = |w: f64| -> Result<f64> {
            count += 1;
            Ok(1.0 / (1.0 + w * w).sqrt())
        };
        let (best, w) = refine(&mut f, 0.0, 2.0, 0.0, 0.0).unwrap();
        assert!((best - 1.0).abs() <= 1e-14 && w < 1e-7, "{best} at {w}");
        assert!(count <= 60, "{count} evaluations");
        // An empty or infinite bracket changes nothing.
        let mut g = |_: f64| -> Result<f64> { Ok(1.0) };
        assert_eq!(refine(&mut g, 1.0, 1.0, 0.5, 3.0).unwrap(), (0.5, 3.0));
        assert_eq!(refine(&mut g, 1.0, f64::INFINITY, 0.5, 3.0).unwrap(), (0.5, 3.0));
    }

    /// The square-reduced eigenvalues with the unstructured fallback: slow resonances next to
    /// a fast lag (‖H(γ)‖ ≫ the slow eigenvalues, where Van Loan's method loses accuracy).
    /// The norm is analytic, `max(peak(ζ₁), peak(ζ₂), k)`, whichever path decided the
    /// certificate; `p = 10³, ζ₂ = 0.03` pins a case whose square-reduced verdict is doubtful
    /// (measured: both eigenvalue problems fall back).
    #[test]
    fn square_reduced_with_fallback_is_exact_on_slow_and_fast_modes() {
        let peak = |z: f64| 1.0 / (2.0 * z * (1.0 - z * z).sqrt());
        let mut fallbacks = 0;
        for p in [1e2, 1e3, 1e5] {
            for z2 in [1e-3, 0.03] {
                let g = slow_and_fast(0.01, 0.01, z2, 0.02, 5.0, p);
                let h = hinfnorm(&g, 0.0).unwrap();
                let want = peak(0.01).max(peak(z2)).max(5.0);
                assert!((h.norm - want).abs() <= 1e-9 * want, "p = {p}, ζ₂ = {z2}: {h:?}");
                assert!(h.upper >= want * (1.0 - 1e-15), "p = {p}, ζ₂ = {z2}: {h:?}");
                assert!(h.unstructured_solves <= h.iterations);
                if p == 1e3 && z2 == 0.03 {
                    fallbacks = h.unstructured_solves;
                }
            }
        }
        assert!(fallbacks >= 1, "the doubtful case no longer falls back");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]
        /// ‖G‖∞ bounds σ̄(G(jω)) on a grid, and is attained at the returned peak.
        #[test]
        fn norm_bounds_grid_and_is_attained(seed in any::<u64>(), n in 1usize..9, m in 1usize..4, p in 1usize..4, with_d in any::<bool>(), disc in any::<bool>()) {
            let mut r = rng(seed);
            let a = if disc { stable_discrete(&mut r, n) } else { random_stable(&mut r, n) };
            let (b, c) = (random_mat(&mut r, n, m), random_mat(&mut r, p, n));
            let d = if with_d { random_mat(&mut r, p, m) } else { Mat::zeros(p, m) };
            let g = if disc { Ss::new_discrete(a, b, c, d, 0.2).unwrap() } else { Ss::new(a, b, c, d).unwrap() };
            let h = hinfnorm(&g, 0.0).unwrap();
            prop_assert!(h.norm.is_finite() && h.lower <= h.upper);
            prop_assert!(h.upper <= h.lower * (1.0 + 2.0 * tol::HINF_REL_TOL) * (1.0 + 1e-15));
            let grid = if disc { (0..=300).map(|k| std::f64::consts::PI / 0.2 * k as f64 / 300.0).collect() } else { logspace(-3.0, 3.0, 300) };
            for &w in &grid {
                let s = sigma_dense(&g, w);
                prop_assert!(s <= h.norm * (1.0 + 1e-10), "σ̄ = {s} at ω = {w} exceeds ‖G‖∞ = {}", h.norm);
            }
            let at_peak = if h.peak_frequency.is_infinite() {
                RealSvd::new(g.d()).unwrap().sigma[0]
            } else {
                sigma_dense(&g, h.peak_frequency)
            };
            prop_assert!((at_peak - h.norm).abs() <= 1e-10 * h.norm, "σ̄ at peak {at_peak} vs {}", h.norm);
        }
    }
}
