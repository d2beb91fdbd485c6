//! The two-Riccati test of a given `γ` and the central H∞ controller, for a plant already
//! scaled to `D12 = [0; I]`, `D21 = [0 I]`, `D22 = 0`, with `D11` arbitrary.
//!
//! With `D1• = [D11 D12]`, `D•1 = [D11; D21]`, `B = [B1 B2]`, `C = [C1; C2]` and
//! $$ R = D_{1\bullet}^\top D_{1\bullet} - \begin{bmatrix}\gamma^2 I & 0\\ 0 & 0\end{bmatrix},
//!    \qquad
//!    \tilde R = D_{\bullet 1} D_{\bullet 1}^\top - \begin{bmatrix}\gamma^2 I & 0\\ 0 & 0\end{bmatrix}, $$
//! `X∞` is the stabilizing solution of the Riccati equation of
//! $$ H_\infty = \begin{bmatrix} A & 0\\ -C_1^\top C_1 & -A^\top\end{bmatrix} -
//!    \begin{bmatrix} B\\ -C_1^\top D_{1\bullet}\end{bmatrix} R^{-1}
//!      \begin{bmatrix} D_{1\bullet}^\top C_1 & B^\top\end{bmatrix} $$
//! and `Y∞` that of the dual `J∞`. A controller with `‖F_l(P, K)‖∞ < γ` exists iff
//! (i) `γ > max(σ̄[D1111 D1112], σ̄[D1111ᵀ D1121ᵀ])`, (ii) `X∞ ⪰ 0` exists, (iii) `Y∞ ⪰ 0`
//! exists and (iv) `ρ(X∞Y∞) < γ²`. With `F = −R⁻¹(D1•ᵀC1 + BᵀX∞)`,
//! `L = −(B1D•1ᵀ + Y∞Cᵀ)R̃⁻¹`, `Z = (I − γ⁻²Y∞X∞)⁻¹` and
//! `D̂11 = −D1121D1111ᵀ(γ²I − D1111D1111ᵀ)⁻¹D1112 − D1122`, the central controller is
//! $$ D_K = \hat D_{11},\quad B_K = Z\big(-L_2 + (B_2 + L_{12})\hat D_{11}\big),\quad
//!    C_K = F_2 - \hat D_{11}(C_2 + F_{12}),\quad A_K = A + BF - B_K (C_2 + F_{12}). $$
//!
//! References: K. Glover, J. C. Doyle, "State-space formulae for all stabilizing controllers
//! that satisfy an H∞-norm bound and relations to risk sensitivity", *Systems & Control
//! Letters* 11 (1988) 167–172; J. C. Doyle, K. Glover, P. P. Khargonekar, B. A. Francis,
//! "State-space solutions to standard H2 and H∞ control problems", *IEEE TAC* 34(8) (1989);
//! K. Zhou, J. C. Doyle, K. Glover, *Robust and Optimal Control* (1996), §17.3 (the
//! general-`D11` formulas used here, as SLICOT `SB10QD`/`SB10RD` implement them).

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef, Side};
use riccati::{CareOptions, CareProblem, RiccatiError, care};

use crate::error::Result;
use crate::plant::{Controller, Parts, frob};
use crate::tol;

/// Why a value of `γ` is not achievable (as far as the two-Riccati test can tell).
#[derive(Debug, Clone, PartialEq)]
pub enum Infeasibility {
    /// `γ ≤ max(σ̄[D1111 D1112], σ̄[D1111; D1121])` (Parrott's bound on the feedthrough).
    D11Bound {
        /// The bound.
        bound: f64,
    },
    /// The `X∞` Hamiltonian has imaginary-axis eigenvalues or its stable subspace is not a
    /// graph: no stabilizing `X∞`.
    XNoStabilizingSolution {
        /// The Riccati solver's explanation.
        detail: String,
    },
    /// The `Y∞` Hamiltonian has imaginary-axis eigenvalues or no graph stable subspace.
    YNoStabilizingSolution {
        /// The Riccati solver's explanation.
        detail: String,
    },
    /// `X∞` is not positive semidefinite.
    XIndefinite {
        /// `λ_min(X∞)`.
        min_eigenvalue: f64,
    },
    /// `Y∞` is not positive semidefinite.
    YIndefinite {
        /// `λ_min(Y∞)`.
        min_eigenvalue: f64,
    },
    /// The coupling condition `ρ(X∞Y∞) < γ²` fails.
    Coupling {
        /// `ρ(X∞Y∞)`.
        rho: f64,
        /// `γ²`.
        gamma_sq: f64,
    },
    /// The LMI solver found the LMIs infeasible at this `γ`.
    Lmi {
        /// Solver status.
        detail: String,
    },
}

impl std::fmt::Display for Infeasibility {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Infeasibility::D11Bound { bound } => {
                write!(f, "γ is not above the D11 bound {bound:e}")
            }
            Infeasibility::XNoStabilizingSolution { detail } => {
                write!(f, "no stabilizing X∞: {detail}")
            }
            Infeasibility::YNoStabilizingSolution { detail } => {
                write!(f, "no stabilizing Y∞: {detail}")
            }
            Infeasibility::XIndefinite { min_eigenvalue } => {
                write!(f, "X∞ is indefinite (λ_min = {min_eigenvalue:e})")
            }
            Infeasibility::YIndefinite { min_eigenvalue } => {
                write!(f, "Y∞ is indefinite (λ_min = {min_eigenvalue:e})")
            }
            Infeasibility::Coupling { rho, gamma_sq } => {
                write!(f, "ρ(X∞Y∞) = {rho:e} is not below γ² = {gamma_sq:e}")
            }
            Infeasibility::Lmi { detail } => write!(f, "LMIs infeasible: {detail}"),
        }
    }
}

/// The certificate of a feasible `γ`: both Riccati solutions and the gains.
#[derive(Debug, Clone)]
pub(crate) struct Certificate {
    pub(crate) gamma: f64,
    pub(crate) x: Mat<f64>,
    pub(crate) y: Mat<f64>,
    pub(crate) rho: f64,
    pub(crate) rcond_x: f64,
    pub(crate) rcond_y: f64,
    /// `F = −R⁻¹(D1•ᵀC1 + BᵀX∞)`, `(m1+m2)×n`.
    f: Mat<f64>,
    /// `L = −(B1D•1ᵀ + Y∞Cᵀ)R̃⁻¹`, `n×(p1+p2)`.
    l: Mat<f64>,
}

/// Outcome of the test of one `γ`.
#[derive(Debug, Clone)]
pub(crate) enum Test {
    Feasible(Box<Certificate>),
    Infeasible(Infeasibility),
}

/// `max(σ̄[D1111 D1112], σ̄[D1111; D1121])` for a scaled plant.
pub(crate) fn d11_bound(p: &Parts) -> Result<f64> {
    let (m1, m2, p1, p2) = (p.m1(), p.m2(), p.p1(), p.p2());
    let top = p.d11.submatrix(0, 0, p1 - m2, m1); // [D1111 D1112]
    let left = p.d11.submatrix(0, 0, p1, m1 - p2); // [D1111; D1121]
    Ok(sigma_max(top)?.max(sigma_max(left)?))
}

fn sigma_max(m: MatRef<'_, f64>) -> Result<f64> {
    if m.nrows() == 0 || m.ncols() == 0 {
        return Ok(0.0);
    }
    let s = m.singular_values().map_err(|_| linalg::LinalgError::NoConvergence {
        what: "singular values of D11 blocks",
        iterations: 0,
    })?;
    Ok(s.first().copied().unwrap_or(0.0))
}

fn symmetrize(m: &mut Mat<f64>) {
    let n = m.nrows();
    for j in 0..n {
        for i in 0..j {
            let v = 0.5 * (m[(i, j)] + m[(j, i)]);
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
}

fn eig_sym(m: MatRef<'_, f64>) -> Result<Vec<f64>> {
    if m.nrows() == 0 {
        return Ok(Vec::new());
    }
    m.self_adjoint_eigenvalues(Side::Lower).map_err(|_| {
        linalg::LinalgError::NoConvergence { what: "symmetric eigenvalues", iterations: 0 }.into()
    })
}

/// Solves the H∞ Riccati equation of `(a, b, c, d)` at `γ`,
/// `AᵀX + XA − (XB + CᵀD)R⁻¹(BᵀX + DᵀC) + CᵀC = 0` with `R = DᵀD − diag(γ²I_{m1}, 0)`
/// (the Hamiltonian of the module documentation), as an indefinite-`R` CARE in factored
/// form. The first `m1` (exogenous) columns of `B` and `D` are scaled by `1/γ`, which leaves
/// `X` unchanged and makes `R` well conditioned (`R̃ = Γ⁻¹RΓ⁻¹`, `Γ = diag(γI, I)`: for the
/// normalised plant `R̃ = diag(D11ᵀD11/γ² − I, I)`-like instead of `diag(−γ²I, I)`).
/// Passing the factors `B̃`, `R̃` (after eliminating the cross term) rather than
/// `G = −B̃R̃⁻¹B̃ᵀ` lets the Newton refinement evaluate the quadratic term as
/// `(XB̃)R̃⁻¹(B̃ᵀX)`, exactly for the plant's data: when `‖X‖` is large (10¹⁰ and more for plants with many unstable modes and
/// few controls) the rounding of a formed `G` alone makes the residual ~10⁻⁵. Returns
/// `Ok(Err(reason))` when no stabilizing solution exists at this `γ`.
fn hinf_riccati(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
    gamma: f64,
    m1: usize,
    opts: &CareOptions,
) -> Result<std::result::Result<riccati::CareSolution, String>> {
    let inv = |j: usize| if j < m1 { 1.0 / gamma } else { 1.0 };
    let bs = Mat::from_fn(b.nrows(), b.ncols(), |i, j| b[(i, j)] * inv(j));
    let ds = Mat::from_fn(d.nrows(), d.ncols(), |i, j| d[(i, j)] * inv(j));
    let mut r = ds.transpose() * &ds;
    for i in 0..m1 {
        r[(i, i)] -= 1.0;
    }
    symmetrize(&mut r);
    // R̃ singular to working precision: γ is too close to a value where the problem
    // degenerates (e.g. γ → 0 for a plant whose optimum is 0); no certificate here.
    let rc = if r.nrows() == 0 { 1.0 } else { linalg::cond::rcond1(r.as_ref())? };
    if rc <= tol::SINGULAR_RCOND * r.nrows() as f64 * tol::EPS {
        return Ok(Err(format!(
            "R = D1•ᵀD1• − γ²I is singular to working precision at this γ (rcond = {rc:e})"
        )));
    }
    // The cross term is eliminated first, A_x = A − B̃R̃⁻¹D̃ᵀC and Q = Cᵀ(I − D̃R̃⁻¹D̃ᵀ)C with
    // the small inner factor formed before C: when Q vanishes in exact arithmetic (a square
    // D21 makes Y∞ = 0) it is then computed as 0 to rounding, where Q − SR̃⁻¹Sᵀ would leave a
    // noise of ε‖C‖² that the Riccati solution amplifies into a spuriously indefinite X.
    let lu = r.partial_piv_lu();
    let ax = a - &bs * lu.solve(ds.transpose() * c);
    let mut inner = -(&ds * lu.solve(ds.transpose()));
    for i in 0..inner.nrows() {
        inner[(i, i)] += 1.0;
    }
    let mut q = c.transpose() * &inner * c;
    symmetrize(&mut q);
    let prob =
        CareProblem { a: ax.as_ref(), b: bs.as_ref(), q: q.as_ref(), r: r.as_ref(), s: None };
    match care(&prob, opts) {
        Ok(sol) => {
            // Imaginary-axis eigenvalues of the H∞ Hamiltonian are defective where they
            // leave the axis, so they are computed off it by O(√ε)|λ|, which the riccati
            // test (relative to ‖H‖) does not catch: check the closed-loop poles' angle.
            if let Some(l) =
                sol.closed_loop_poles.iter().find(|l| -l.re <= tol::HAMILTONIAN_AXIS * l.norm())
            {
                let where_ = if l.re > 0.0 {
                    "is in the right half plane (the computed solution is not stabilizing)"
                } else {
                    "is on the imaginary axis to working accuracy"
                };
                return Ok(Err(format!("the closed-loop pole {l} of the Riccati solution {where_}")));
            }
            Ok(Ok(sol))
        }
        Err(
            e @ (RiccatiError::ImaginaryAxisEigenvalues { .. }
            | RiccatiError::NoStabilizingSolution { .. }
            | RiccatiError::SingularEquation { .. }
            // The stable subspace was found but its basis is so ill conditioned that the
            // refined solution is not stabilizing: at this γ the Riccati solution is beyond
            // working precision, which the bisection treats as infeasible.
            | RiccatiError::NotStabilizing { .. }
            // A rejected Schur swap means the stable and antistable eigenvalues cannot be
            // separated at working accuracy at this γ — the same verdict as eigenvalues on
            // the axis: no stabilizing solution here, so the bisection moves γ up.
            | RiccatiError::Linalg(linalg::LinalgError::SwapRejected { .. })),
        ) => Ok(Err(e.to_string())),
        Err(e) => Err(e.into()),
    }
}

/// Tests whether `γ` is achievable for the scaled plant `p` (`D22` ignored: it is removed by
/// the loop shift) and returns the certificate when it is.
pub(crate) fn test_gamma(
    p: &Parts,
    gamma: f64,
    d11_bound: f64,
    opts: &CareOptions,
) -> Result<Test> {
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    if gamma <= (1.0 + tol::D11_MARGIN) * d11_bound || gamma <= 0.0 {
        return Ok(Test::Infeasible(Infeasibility::D11Bound { bound: d11_bound }));
    }
    let g2 = gamma * gamma;
    // X∞ from D1• = [D11 D12], B = [B1 B2].
    let d1dot = hcat(p.d11.as_ref(), p.d12.as_ref());
    let bb = hcat(p.b1.as_ref(), p.b2.as_ref());
    let mut r = d1dot.transpose() * &d1dot;
    for i in 0..m1 {
        r[(i, i)] -= g2;
    }
    let xs = match hinf_riccati(
        p.a.as_ref(),
        bb.as_ref(),
        p.c1.as_ref(),
        d1dot.as_ref(),
        gamma,
        m1,
        opts,
    )? {
        Ok(s) => s,
        Err(detail) => {
            return Ok(Test::Infeasible(Infeasibility::XNoStabilizingSolution { detail }));
        }
    };
    // Y∞ by duality: Aᵀ, C = [C1; C2] for B, B1ᵀ for C, D•1ᵀ for D.
    let ddot1 = vcat(p.d11.as_ref(), p.d21.as_ref());
    let cc = vcat(p.c1.as_ref(), p.c2.as_ref());
    let mut rt = &ddot1 * ddot1.transpose();
    for i in 0..p1 {
        rt[(i, i)] -= g2;
    }
    let ys = match hinf_riccati(
        p.a.transpose(),
        cc.transpose(),
        p.b1.transpose(),
        ddot1.transpose(),
        gamma,
        p1,
        opts,
    )? {
        Ok(s) => s,
        Err(detail) => {
            return Ok(Test::Infeasible(Infeasibility::YNoStabilizingSolution { detail }));
        }
    };
    let (x, y) = (xs.x, ys.x);
    let fa = frob(p.a.as_ref());
    let ex = eig_sym(x.as_ref())?;
    let xnorm = ex.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let xscale = typical_magnitude(frob(p.c1.as_ref()), fa, frob(bb.as_ref()));
    if let Some(&lmin) = ex.first()
        && lmin < -tol::PSD_REL * xnorm.max(xscale)
    {
        return Ok(Test::Infeasible(Infeasibility::XIndefinite { min_eigenvalue: lmin }));
    }
    let ey = eig_sym(y.as_ref())?;
    let ynorm = ey.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    let yscale = typical_magnitude(frob(p.b1.as_ref()), fa, frob(cc.as_ref()));
    if let Some(&lmin) = ey.first()
        && lmin < -tol::PSD_REL * ynorm.max(yscale)
    {
        return Ok(Test::Infeasible(Infeasibility::YIndefinite { min_eigenvalue: lmin }));
    }
    let rho = spectral_radius_xy(x.as_ref(), y.as_ref())?;
    if rho >= (1.0 - tol::RHO_MARGIN) * g2 {
        return Ok(Test::Infeasible(Infeasibility::Coupling { rho, gamma_sq: g2 }));
    }
    // Gains.
    let f = -r.partial_piv_lu().solve(d1dot.transpose() * &p.c1 + bb.transpose() * &x);
    let lt = rt.partial_piv_lu().solve(&ddot1 * p.b1.transpose() + &cc * &y);
    let l = -lt.transpose().to_owned();
    debug_assert_eq!((f.nrows(), f.ncols(), l.nrows(), l.ncols()), (m1 + m2, n, n, p1 + p2));
    Ok(Test::Feasible(Box::new(Certificate {
        gamma,
        x,
        y,
        rho,
        rcond_x: xs.rcond,
        rcond_y: ys.rcond,
        f,
        l,
    })))
}

/// The magnitude a Riccati solution of this data has when it is not zero: `‖C‖²/‖A‖` (the
/// Lyapunov balance `AᵀX + XA ≈ −CᵀC`) or `‖C‖/‖B‖` (the quadratic balance `XBBᵀX ≈ CᵀC`),
/// whichever is smaller, i.e. `‖C‖² / max(‖A‖, ‖B‖‖C‖)`. A solution that is zero in exact
/// arithmetic is computed as noise of `ε` times this size, which the PSD test must accept.
fn typical_magnitude(c: f64, a: f64, b: f64) -> f64 {
    let den = a.max(b * c);
    if den > 0.0 { c * c / den } else { 0.0 }
}

/// `ρ(XY)` for `X, Y ⪰ 0`: the eigenvalues of `XY` are those of `Y^{1/2} X Y^{1/2}`; computed
/// as the largest eigenvalue modulus of the product (real nonnegative in exact arithmetic).
fn spectral_radius_xy(x: MatRef<'_, f64>, y: MatRef<'_, f64>) -> Result<f64> {
    if x.nrows() == 0 {
        return Ok(0.0);
    }
    let xy = x * y;
    let ev = xy.eigenvalues().map_err(|_| linalg::LinalgError::NoConvergence {
        what: "eigenvalues of X∞Y∞",
        iterations: 0,
    })?;
    Ok(ev.iter().fold(0.0f64, |s, l| s.max(l.norm())))
}

/// The central (`Q = 0`) controller for the scaled plant at the certificate's `γ`, and the
/// reciprocal condition number of `I − γ⁻²Y∞X∞`.
pub(crate) fn central_controller(p: &Parts, cert: &Certificate) -> Result<(Controller, f64)> {
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    let g2 = cert.gamma * cert.gamma;
    let (q1, r1) = (p1 - m2, m1 - p2); // sizes of D1111
    let d1111 = p.d11.submatrix(0, 0, q1, r1);
    let d1112 = p.d11.submatrix(0, r1, q1, p2);
    let d1121 = p.d11.submatrix(q1, 0, m2, r1);
    let d1122 = p.d11.submatrix(q1, r1, m2, p2);
    // D̂11 = −D1121 D1111ᵀ (γ²I − D1111 D1111ᵀ)⁻¹ D1112 − D1122.
    let mut w = -(d1111 * d1111.transpose());
    for i in 0..q1 {
        w[(i, i)] += g2;
    }
    let dk = if q1 > 0 {
        -(d1121 * d1111.transpose() * w.partial_piv_lu().solve(d1112)) - d1122
    } else {
        -d1122.to_owned()
    };
    let f12 = cert.f.submatrix(r1, 0, p2, n);
    let f2 = cert.f.submatrix(m1, 0, m2, n);
    let l12 = cert.l.submatrix(0, q1, n, m2);
    let l2 = cert.l.submatrix(0, p1, n, p2);
    // I − γ⁻²Y∞X∞.
    let mut zinv = -(&cert.y * &cert.x) * (1.0 / g2);
    for i in 0..n {
        zinv[(i, i)] += 1.0;
    }
    let rcond_z = linalg::cond::rcond1(zinv.as_ref())?;
    let bk = zinv.partial_piv_lu().solve(-l2 + (&p.b2 + l12) * &dk);
    let c2f12 = &p.c2 + f12;
    let ck = f2 - &dk * &c2f12;
    let bb = hcat(p.b1.as_ref(), p.b2.as_ref());
    let ak = &p.a + &bb * &cert.f - &bk * &c2f12;
    Ok((Controller { a: ak, b: bk, c: ck, d: dk }, rcond_z))
}

pub(crate) fn hcat(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let (r, ca) = (a.nrows(), a.ncols());
    Mat::from_fn(r, ca + b.ncols(), |i, j| if j < ca { a[(i, j)] } else { b[(i, j - ca)] })
}

pub(crate) fn vcat(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> Mat<f64> {
    let (ra, c) = (a.nrows(), a.ncols());
    Mat::from_fn(ra + b.nrows(), c, |i, j| if i < ra { a[(i, j)] } else { b[(i - ra, j)] })
}
