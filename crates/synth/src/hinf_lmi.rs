//! H∞ synthesis by the bounded-real-lemma LMIs of Gahinet & Apkarian, solved with clarabel.
//!
//! For `D22 = 0` (removed by the loop shift) a controller of order `n` with
//! `‖F_l(P, K)‖∞ < γ` exists iff there are symmetric `R`, `S` with
//! $$ \begin{bmatrix} N_R & 0\\ 0 & I\end{bmatrix}^\top
//!    \begin{bmatrix} AR + RA^\top & RC_1^\top & B_1\\ C_1R & -\gamma I & D_{11}\\
//!    B_1^\top & D_{11}^\top & -\gamma I\end{bmatrix}
//!    \begin{bmatrix} N_R & 0\\ 0 & I\end{bmatrix} \prec 0, \qquad
//!    \begin{bmatrix} N_S & 0\\ 0 & I\end{bmatrix}^\top
//!    \begin{bmatrix} A^\top S + SA & SB_1 & C_1^\top\\ B_1^\top S & -\gamma I & D_{11}^\top\\
//!    C_1 & D_{11} & -\gamma I\end{bmatrix}
//!    \begin{bmatrix} N_S & 0\\ 0 & I\end{bmatrix} \prec 0, \qquad
//!    \begin{bmatrix} R & I\\ I & S\end{bmatrix} \succeq 0, $$
//! where the columns of `N_R` span `ker [B2ᵀ D12ᵀ]` and those of `N_S` span `ker [C2 D21]`.
//! No rank or imaginary-axis assumption is needed. The LMIs are affine in `(R, S, γ)`:
//! one SDP minimises `γ`; at the returned `γ` (raised by the relative tolerance) a second SDP
//! finds the most strictly feasible `(R, S)`, the closed-loop Lyapunov matrix
//! `X_cl = [[S, N], [N, N]]`, `N = S − R⁻¹` (so `(X_cl⁻¹)₁₁ = R`) is formed, and a third SDP
//! solves the closed-loop bounded-real inequality, affine in `Θ = [[A_K, B_K], [C_K, D_K]]`
//! for fixed `X_cl`, for the controller (with a small norm penalty on `Θ`).
//!
//! References: P. Gahinet, P. Apkarian, "A linear matrix inequality approach to H∞ control",
//! *Int. J. Robust Nonlinear Control* 4 (1994) 421–448 (Theorem 4.3 and §5); T. Iwasaki,
//! R. E. Skelton, *Automatica* 30(8) (1994); clarabel: P. Goulart, Y. Chen (2024),
//! arXiv:2405.12762.
//!
//! Conditioning (issue #4): before the LMIs are formed the plant's states are balanced
//! (diagonal powers of 2 evening out the state rows and columns of `[[A, B], [C, 0]]`, after
//! SLICOT `TB01ID`). While the γ-minimisation stalls or its `R`, `S` press against the bound
//! `R, S ⪯ bound·I`, the plant is moved to the state coordinates in which that point's `R`
//! and `S` are equal and diagonal (the contragredient transformation of balanced
//! truncation, B. C. Moore, *IEEE TAC* 26 (1981) 17–32, with `R`, `S` as the Gramians) and
//! the SDP is solved again: the LMI solutions near the optimum then span fewer orders of
//! magnitude. γ is a variable of the γ-minimisation (the LMIs are affine in it); bisection
//! on the strictness SDP is only the fallback when that SDP returns no usable point.
//!
//! Exact-estimator special case (issue #4; Gahinet & Apkarian 1994, §special cases; the
//! disturbance-feedforward problem of Zhou, Doyle & Glover, *Robust and Optimal Control*
//! (1996), §16.4): when `D21` is square invertible and `A − B1·D21⁻¹·C2` is stable, the
//! injection `L = B1·D21⁻¹` reconstructs `x` and `w` exactly from `y`, `Y∞ = 0` and `S` is
//! unbounded at the optimum (no finite point attains it). The `S`-LMI is then dropped: `γ` is
//! minimised over the full-information bounded-real LMI in `(R, W = K1·R, K2)` alone, and the
//! controller is the observer `ẋ̂ = Ax̂ + B2u + L(y − C2x̂)` with `u = K1x̂ + K2·D21⁻¹(y −
//! C2x̂)`, whose closed loop is the full-information one (the error `ė = (A − LC2)e` is
//! unobservable from `w`), so the output-feedback optimum equals the full-information one.
//! The dual (`D12` square invertible, `A − B2·D12⁻¹·C1` stable: `X∞ = 0`, the `R`-LMI is
//! dropped) is solved on the transposed plant. `R` spans many orders of magnitude on these
//! plants (`γX∞⁻¹`); while the γ-minimisation's point is not verified, the states are moved
//! to the coordinates in which that point's `R` is the identity and the SDP is solved again.
//!
//! Robustness: no SDP status is trusted or rejected on its own. Every certificate is
//! verified on the returned point — the smallest cone eigenvalue of the slack `b − Az`
//! ([`SdpBuilder::min_slack`]) gives the strictness the point actually achieves — so stalled solves
//! (`InsufficientProgress`, `AlmostSolved`) whose points are good are used, and "solved" ones
//! whose points are not are not. The strictness variables are bounded on both sides
//! (`−γ ≤ t ≤ γ`), which keeps clarabel from stalling far from the feasible set. A point of
//! a stalled solve that still defines a positive definite `X_cl` is used too, but its
//! controller is only returned after the closed loop itself is certified: stable and
//! `‖F_l(P, K)‖∞ ≤ γ` by `statespace::norm::hinfnorm` (every returned closed loop is checked
//! for stability). A stalled γ-minimisation whose point violates the LMIs gives γ only as a
//! starting hint (then `gamma_lower` is 0); when it gives no point at all, γ is bisected on
//! the verified strictness SDP instead.
//!
//! The SDPs are assembled and solved with [`dscale::lmi::SdpBuilder`] (real symmetric LMIs,
//! clarabel at [`tol::LMI_SOLVER_TOL`]), so `dscale` stays the only crate that depends on
//! clarabel.

use dscale::lmi::{SdpBuilder, SdpOptions, SdpSolution};
use faer::linalg::solvers::DenseSolveCore;
use faer::{Mat, MatRef};
use statespace::interconnect::lft_lower;

use crate::error::{Result, SynthError};
use crate::hinf::{GammaStep, HinfMethod, HinfProblem, HinfSolution};
use crate::hinf_glover_doyle::{Infeasibility, hcat};
use crate::plant::{Controller, Parts, frob};
use crate::tol;

/// `F₀ + Σ zₖFₖ ⪰ 0` for symmetric `d×d` `F₀` and `terms = [(k, Fₖ)]`
/// ([`SdpBuilder::add_lmi_real`] on owned matrices).
fn add_lmi(sdp: &mut SdpBuilder, f0: MatRef<'_, f64>, terms: &[(usize, Mat<f64>)]) {
    let refs: Vec<(usize, MatRef<'_, f64>)> = terms.iter().map(|(k, f)| (*k, f.as_ref())).collect();
    sdp.add_lmi_real(Some(f0), &refs);
}

/// Solves `min qᵀz` at the LMI method's solver tolerance [`tol::LMI_SOLVER_TOL`]. The
/// returned point is verified by the callers ([`SdpBuilder::min_slack`], [`verified`]),
/// whatever its status.
fn solve(sdp: &SdpBuilder, q: &[f64]) -> Result<SdpSolution> {
    sdp.solve_with(q, &SdpOptions { tol: tol::LMI_SOLVER_TOL })
        .map_err(|e| SynthError::LmiSolver { detail: e.to_string() })
}

/// The strictness `t = z[t_var]` that the returned point certifies: `t + min(0, slack)`,
/// with `slack` the smallest cone eigenvalue of the SDP at `z` ([`SdpBuilder::min_slack`]); `−∞`
/// if the point is not finite.
fn verified(sdp: &SdpBuilder, res: &SdpSolution, t_var: usize) -> f64 {
    let slack = sdp.min_slack(&res.z);
    match res.z.get(t_var) {
        Some(&t) if slack.is_finite() && t.is_finite() => t + slack.min(0.0),
        _ => f64::NEG_INFINITY,
    }
}

/// Orthonormal basis of the null space of `m` (columns), by SVD with the rank tolerance
/// `LMI_NULLSPACE · σ_max`.
fn null_space(m: MatRef<'_, f64>) -> Result<Mat<f64>> {
    let (r, c) = (m.nrows(), m.ncols());
    if r == 0 {
        return Ok(Mat::identity(c, c));
    }
    let s = m.svd().map_err(|_| {
        SynthError::Linalg(linalg::LinalgError::NoConvergence {
            what: "SVD (LMI null space)",
            iterations: 0,
        })
    })?;
    let sv = s.S().column_vector();
    let smax = if r.min(c) > 0 { sv[0] } else { 0.0 };
    let rank = (0..r.min(c)).filter(|&i| sv[i] > tol::LMI_NULLSPACE * smax && sv[i] > 0.0).count();
    Ok(s.V().subcols(rank, c - rank).to_owned())
}

/// Symmetric unit matrices `E_ij + E_ji` (i ≤ j; `E_ii` on the diagonal), in the order of the
/// variables of a symmetric `n×n` unknown.
fn sym_basis(n: usize) -> Vec<(usize, usize)> {
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for j in 0..n {
        for i in 0..=j {
            v.push((i, j));
        }
    }
    v
}

fn sym_from(z: &[f64], n: usize, offset: usize) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(n, n);
    for (k, (i, j)) in sym_basis(n).into_iter().enumerate() {
        m[(i, j)] = z[offset + k];
        m[(j, i)] = z[offset + k];
    }
    m
}

/// `T ᵀ M T` for `T = diag(N, I_k)`.
fn project(m: &Mat<f64>, nb: MatRef<'_, f64>, k: usize) -> Mat<f64> {
    let (rn, cn) = (nb.nrows(), nb.ncols());
    let t = Mat::from_fn(rn + k, cn + k, |i, j| match (i < rn, j < cn) {
        (true, true) => nb[(i, j)],
        (false, false) if i - rn == j - cn => 1.0,
        _ => 0.0,
    });
    t.transpose() * m * &t
}

/// The data of the three LMIs in the variables `z = [svec(R), svec(S), γ or t]`: either
/// `γ` is a variable (index `2·nsym`) or it is fixed and that slot holds the strictness `t`;
/// plus the bounds `R, S ⪯ bound·I`.
struct GaLmis<'a> {
    p: &'a Parts,
    nr: Mat<f64>,
    ns: Mat<f64>,
}

impl GaLmis<'_> {
    fn nsym(&self) -> usize {
        let n = self.p.n();
        n * (n + 1) / 2
    }

    /// Adds `−Tᵀ M(R, γ) T − t I ⪰ 0` etc. `gamma`: `Some(γ)` fixes it, `None` makes it
    /// the variable `2·nsym`. `t_var`: index of the strictness variable, if any.
    fn build(
        &self,
        sdp: &mut SdpBuilder,
        gamma: Option<f64>,
        t_var: Option<usize>,
        margin: f64,
        bound: f64,
    ) {
        let p = self.p;
        let (n, m1, p1) = (p.n(), p.m1(), p.p1());
        let ns = self.nsym();
        let gvar = 2 * ns;
        // LMI (1) on (x, z | w): M = [[AR + RAᵀ, RC1ᵀ, B1], [C1R, −γI, D11], [B1ᵀ, D11ᵀ, −γI]].
        let (c1, g1) = brl_constant(p.b1.as_ref(), p.d11.as_ref());
        let d1 = c1.nrows();
        // LMI (2) on (x, w | z): [[AᵀS + SA, SB1, C1ᵀ], [B1ᵀS, −γI, D11ᵀ], [C1, D11, −γI]].
        let (c2, g2) = brl_constant(p.c1.transpose(), p.d11.transpose());
        let d2 = c2.nrows();
        let basis = sym_basis(n);
        let unit = |i: usize, j: usize| {
            let mut e = Mat::<f64>::zeros(n, n);
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            e
        };
        let (pc1, pg1) = (project(&c1, self.nr.as_ref(), m1), project(&g1, self.nr.as_ref(), m1));
        let (pc2, pg2) = (project(&c2, self.ns.as_ref(), p1), project(&g2, self.ns.as_ref(), p1));
        let k1 = pc1.nrows();
        let k2 = pc2.nrows();
        let mut terms1: Vec<(usize, Mat<f64>)> = Vec::new();
        let mut terms2: Vec<(usize, Mat<f64>)> = Vec::new();
        for (k, &(i, j)) in basis.iter().enumerate() {
            let e = unit(i, j);
            // R = E: AE + EAᵀ and E C1ᵀ in LMI (1); S = E: EA + AᵀE and E B1 in LMI (2).
            let m = brl_variable_term(&(&p.a * &e), &(&e * p.c1.transpose()), d1);
            terms1.push((k, -project(&m, self.nr.as_ref(), m1)));
            let m = brl_variable_term(&(&e * &p.a), &(&e * &p.b1), d2);
            terms2.push((ns + k, -project(&m, self.ns.as_ref(), p1)));
        }
        let (mut f01, mut f02) = match gamma {
            Some(g) => (-(&pc1 + &pg1 * g), -(&pc2 + &pg2 * g)),
            None => {
                terms1.push((gvar, -pg1));
                terms2.push((gvar, -pg2));
                (-pc1, -pc2)
            }
        };
        for i in 0..k1 {
            f01[(i, i)] -= margin;
        }
        for i in 0..k2 {
            f02[(i, i)] -= margin;
        }
        if let Some(t) = t_var {
            terms1.push((t, -Mat::<f64>::identity(k1, k1)));
            terms2.push((t, -Mat::<f64>::identity(k2, k2)));
        }
        add_lmi(sdp, f01.as_ref(), &terms1);
        add_lmi(sdp, f02.as_ref(), &terms2);
        // (3) [[R, I], [I, S]] ⪰ t I.
        let mut f03 = Mat::<f64>::zeros(2 * n, 2 * n);
        for i in 0..n {
            f03[(i, n + i)] = 1.0;
            f03[(n + i, i)] = 1.0;
        }
        for i in 0..2 * n {
            f03[(i, i)] -= margin;
        }
        let mut terms3: Vec<(usize, Mat<f64>)> = Vec::new();
        for (k, &(i, j)) in basis.iter().enumerate() {
            let mut e = Mat::<f64>::zeros(2 * n, 2 * n);
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            terms3.push((k, e));
            let mut e = Mat::<f64>::zeros(2 * n, 2 * n);
            e[(n + i, n + j)] = 1.0;
            e[(n + j, n + i)] = 1.0;
            terms3.push((ns + k, e));
        }
        if let Some(t) = t_var {
            terms3.push((t, -Mat::<f64>::identity(2 * n, 2 * n)));
        }
        add_lmi(sdp, f03.as_ref(), &terms3);
        // Bounds R ⪯ bound·I, S ⪯ bound·I keep the SDP away from infinite solutions.
        for off in [0, ns] {
            let f0 = Mat::<f64>::identity(n, n) * bound;
            let terms: Vec<(usize, Mat<f64>)> =
                basis.iter().enumerate().map(|(k, &(i, j))| (off + k, -unit(i, j))).collect();
            add_lmi(sdp, f0.as_ref(), &terms);
        }
    }
}

/// The constant part `C` and the `γ` coefficient `G` of a bounded-real LMI on `(x, z | w)`
/// with `x ∈ ℝⁿ`: `C = [[0, 0, X], [0, 0, D], [Xᵀ, Dᵀ, 0]]` for `X` (`n×w`) and `D` (`z×w`),
/// `G = −diag(0ₙ, I_z, I_w)` — the data of LMI (1) with `(X, D) = (B1, D11)`, and of its dual
/// (2) with `(C1ᵀ, D11ᵀ)` on `(x, w | z)`.
fn brl_constant(x: MatRef<'_, f64>, d: MatRef<'_, f64>) -> (Mat<f64>, Mat<f64>) {
    let (n, w, z) = (x.nrows(), x.ncols(), d.nrows());
    let dim = n + z + w;
    let mut c = Mat::<f64>::zeros(dim, dim);
    for i in 0..n {
        for j in 0..w {
            c[(i, n + z + j)] = x[(i, j)];
            c[(n + z + j, i)] = x[(i, j)];
        }
    }
    for i in 0..z {
        for j in 0..w {
            c[(n + i, n + z + j)] = d[(i, j)];
            c[(n + z + j, n + i)] = d[(i, j)];
        }
    }
    let g = Mat::from_fn(dim, dim, |i, j| if i == j && i >= n { -1.0 } else { 0.0 });
    (c, g)
}

/// The coefficient of one unit variable in a bounded-real LMI of order `dim`:
/// `[[X + Xᵀ, Y, 0], [Yᵀ, 0, 0], [0, 0, 0]]` for the `n×n` product `X` (`AE` or `EA`) and the
/// `n×k` coupling `Y` (`EC1ᵀ` or `EB1`).
fn brl_variable_term(x: &Mat<f64>, y: &Mat<f64>, dim: usize) -> Mat<f64> {
    let n = x.nrows();
    let mut m = Mat::<f64>::zeros(dim, dim);
    for r in 0..n {
        for c in 0..n {
            m[(r, c)] = x[(r, c)] + x[(c, r)];
        }
        for c in 0..y.ncols() {
            m[(r, n + c)] = y[(r, c)];
            m[(n + c, r)] = y[(r, c)];
        }
    }
    m
}

impl GaLmis<'_> {
    /// The LMI data of `p`: the null-space bases `N_R`, `N_S`.
    fn new(p: &Parts) -> Result<GaLmis<'_>> {
        let nr = null_space(hcat(p.b2.transpose(), p.d12.transpose()).as_ref())?;
        let ns = null_space(hcat(p.c2.as_ref(), p.d21.as_ref()).as_ref())?;
        Ok(GaLmis { p, nr, ns })
    }
}

/// The γ-minimisation SDP `min γ` s.t. the three LMIs and `R, S ⪯ bound·I`, and its
/// result (the SDP is returned to verify the point with [`SdpBuilder::min_slack`]).
fn gamma_min(lmis: &GaLmis<'_>, bound: f64) -> Result<(SdpBuilder, SdpSolution)> {
    let nsym = lmis.nsym();
    let mut sdp = SdpBuilder::new(2 * nsym + 1);
    lmis.build(&mut sdp, None, None, 0.0, bound);
    sdp.add_nonnegative(&[(2 * nsym, 1.0)], 0.0);
    let mut q = vec![0.0; 2 * nsym + 1];
    q[2 * nsym] = 1.0;
    let res = solve(&sdp, &q)?;
    Ok((sdp, res))
}

/// The contragredient transformation of a pair `R, S ≻ 0` (as in balanced truncation, with
/// `R`, `S` in the roles of the controllability and observability Gramians): `T` with
/// `T⁻¹ R T⁻ᵀ = Tᵀ S T = Σ = diag(σ)`, `σ² = eig(RS)`. With `R = LLᵀ` and
/// `LᵀSL = UΣ²Uᵀ`, `T = LUΣ^{-1/2}` and `T⁻¹ = Σ^{1/2}UᵀL⁻¹`. `None` unless both are
/// positive definite (Cholesky succeeds, `σ > 0`).
fn contragredient(r: &Mat<f64>, s: &Mat<f64>) -> Option<(Mat<f64>, Mat<f64>)> {
    let n = r.nrows();
    let l = r.llt(faer::Side::Lower).ok()?.L().to_owned();
    let m = l.transpose() * s * &l;
    let m = Mat::from_fn(n, n, |i, j| 0.5 * (m[(i, j)] + m[(j, i)]));
    let evd = m.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let u = evd.U().to_owned();
    let ev: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    if ev.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return None;
    }
    // σ = √λ; Σ^{-1/2} = λ^{-1/4}.
    let lu = &l * &u;
    let t = Mat::from_fn(n, n, |i, j| lu[(i, j)] * ev[j].powf(-0.25));
    let linv = l.partial_piv_lu().inverse();
    let ut_linv = u.transpose() * &linv;
    let tinv = Mat::from_fn(n, n, |i, j| ut_linv[(i, j)] * ev[i].powf(0.25));
    if !(frob(t.as_ref()).is_finite() && frob(tinv.as_ref()).is_finite()) {
        return None;
    }
    Some((t, tinv))
}

/// The plant in the state coordinates `x = T x̃`: `(T⁻¹AT, T⁻¹B, CT)`.
fn transform_states(p: &Parts, t: &Mat<f64>, tinv: &Mat<f64>) -> Parts {
    let mut q = p.clone();
    q.a = tinv * &p.a * t;
    q.b1 = tinv * &p.b1;
    q.b2 = tinv * &p.b2;
    q.c1 = &p.c1 * t;
    q.c2 = &p.c2 * t;
    q
}

/// A natural size for `R` and `S` bounds: `LMI_BOUND` times the data's magnitude.
fn bound_of(p: &Parts) -> f64 {
    let s = frob(p.a.as_ref())
        + frob(p.b1.as_ref())
        + frob(p.b2.as_ref())
        + frob(p.c1.as_ref())
        + frob(p.c2.as_ref())
        + frob(p.d11.as_ref())
        + 1.0;
    tol::LMI_BOUND * s
}

/// The plant in balanced state coordinates `x = D x_s` (`D` diagonal, powers of 2):
/// `A_s = D⁻¹AD`, `B_s = D⁻¹B`, `C_s = CD`. `D` balances the system matrix
/// `[[A, B], [C, 0]]` in the state rows and columns only (SLICOT `TB01ID`'s idea, the
/// Parlett–Reinsch/Osborne sweep of `dgebal` applied to a non-square pattern): for each state
/// `i`, the off-diagonal row norm `‖[A(i,:), B(i,:)]‖₂` and column norm `‖[A(:,i); C(:,i)]‖₂`
/// are brought within a factor 2 of each other. Including `B` and `C` keeps the scaling
/// bounded on (block-)triangular `A`, where balancing `A` alone diverges.
/// The input–output map, hence every controller and γ, is unchanged; the LMI variables map
/// back by `R = D R_s D`, `S = D⁻¹ S_s D⁻¹`. Balancing keeps the LMI data (and the size of
/// `R`, `S`) within a few orders of magnitude on plants whose states have very different
/// scales (weights with poles at −10⁻⁴ next to gains 10³).
fn balance_states(p: &Parts) -> (Parts, Vec<f64>) {
    let n = p.n();
    let mut d = vec![1.0f64; n];
    let mut q = p.clone();
    for _ in 0..tol::LMI_BALANCE_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let mut r2 = 0.0;
            let mut c2 = 0.0;
            for j in 0..n {
                if j != i {
                    r2 += q.a[(i, j)] * q.a[(i, j)];
                    c2 += q.a[(j, i)] * q.a[(j, i)];
                }
            }
            for j in 0..q.m1() {
                r2 += q.b1[(i, j)] * q.b1[(i, j)];
            }
            for j in 0..q.m2() {
                r2 += q.b2[(i, j)] * q.b2[(i, j)];
            }
            for j in 0..q.p1() {
                c2 += q.c1[(j, i)] * q.c1[(j, i)];
            }
            for j in 0..q.p2() {
                c2 += q.c2[(j, i)] * q.c2[(j, i)];
            }
            let (r, c) = (r2.sqrt(), c2.sqrt());
            if !(r > 0.0 && c > 0.0 && r.is_finite() && c.is_finite()) {
                continue;
            }
            // f = 2^k with c·f ≈ r/f; scale column i by f and row i by 1/f.
            let mut f = 1.0f64;
            while c * f * 2.0 < r / (f * 2.0) && f < tol::LMI_BALANCE_MAX_SCALE {
                f *= 2.0;
            }
            while c * f / 2.0 > r * 2.0 / f && f > 1.0 / tol::LMI_BALANCE_MAX_SCALE {
                f /= 2.0;
            }
            let di = d[i] * f;
            if f == 1.0
                || !(1.0 / tol::LMI_BALANCE_MAX_SCALE..=tol::LMI_BALANCE_MAX_SCALE).contains(&di)
            {
                continue;
            }
            changed = true;
            d[i] = di;
            for j in 0..n {
                q.a[(j, i)] *= f;
                q.a[(i, j)] /= f;
            }
            for j in 0..q.m1() {
                q.b1[(i, j)] /= f;
            }
            for j in 0..q.m2() {
                q.b2[(i, j)] /= f;
            }
            for j in 0..q.p1() {
                q.c1[(j, i)] *= f;
            }
            for j in 0..q.p2() {
                q.c2[(j, i)] *= f;
            }
        }
        if !changed {
            break;
        }
    }
    (q, d)
}

/// The LMI method of [`crate::hinfsyn`].
pub(crate) fn lmi_method(
    prob: &HinfProblem<'_>,
    parts: &Parts,
    gamma_range: Option<(f64, f64)>,
    rel_tol: f64,
    max_iter: usize,
) -> Result<HinfSolution> {
    // Exact-estimator (or dual) case: the S- (or R-) LMI is dropped, issue #4.
    if let Some(case) = exact_case(parts) {
        return exact_case_method(prob, parts, case, gamma_range, rel_tol, max_iter);
    }
    let (scaled, dscale) = balance_states(parts);
    let n = parts.n();
    // Total state transformation x = T x̃ of the working plant `cur`, and T⁻¹.
    let mut tt = Mat::from_fn(n, n, |i, j| if i == j { dscale[i] } else { 0.0 });
    let mut tt_inv = Mat::from_fn(n, n, |i, j| if i == j { 1.0 / dscale[i] } else { 0.0 });
    let mut cur = scaled;
    let fixed_gamma = matches!(gamma_range, Some((lo, hi)) if lo == hi);
    // Phase 0: recentring. While the γ-minimisation stalls or its point presses against the
    // bounds R, S ⪯ bound·I, move to the state coordinates in which that point's R and S
    // are equal and diagonal (contragredient transformation) and solve again there.
    let mut gmin_res: Option<(SdpBuilder, SdpSolution)> = None;
    if !fixed_gamma {
        for round in 0..=tol::LMI_RECENTER_ROUNDS {
            let lmis = GaLmis::new(&cur)?;
            let bound = bound_of(&cur);
            let (sdp, res) = gamma_min(&lmis, bound)?;
            let nsym = lmis.nsym();
            let stalled = !res.ok();
            let recentre = if round < tol::LMI_RECENTER_ROUNDS && res.z.len() == 2 * nsym + 1 {
                let r = sym_from(&res.z, n, 0);
                let s = sym_from(&res.z, n, nsym);
                let active = [&r, &s].iter().any(|m| {
                    m.self_adjoint_eigenvalues(faer::Side::Lower)
                        .ok()
                        .and_then(|ev| ev.last().copied())
                        .is_some_and(|l| l >= tol::LMI_BOUND_ACTIVE * bound)
                });
                // A stall is retried once in new coordinates (it usually comes from the
                // spread of R, S, as on the unstable augw plant); a stall that persists
                // after recentring is not cured by more rounds (random n = 20: four stalled
                // rounds of 4 s each), while an active bound keeps moving.
                if (stalled && round == 0) || active { contragredient(&r, &s) } else { None }
            } else {
                None
            };
            match recentre {
                Some((t, tinv)) => {
                    cur = transform_states(&cur, &t, &tinv);
                    tt = &tt * &t;
                    tt_inv = &tinv * &tt_inv;
                }
                None => {
                    gmin_res = Some((sdp, res));
                    break;
                }
            }
        }
    }
    let p = &cur;
    let (m2, p2) = (p.m2(), p.p2());
    let lmis = GaLmis::new(p)?;
    let nsym = lmis.nsym();
    let bound = bound_of(p);
    let mut history = Vec::new();
    let backoff = Backoff::new(gamma_range, rel_tol, max_iter, bound);
    // Phase 1: γ_min (or the given range's lower end as a floor).
    let (gamma_lower, gamma) = match gamma_range {
        Some((lo, hi)) if lo == hi => (lo, hi),
        _ => {
            let (sdp, res) = match gmin_res.take() {
                Some(v) => v,
                None => gamma_min(&lmis, bound)?,
            };
            // A stalled solve (`InsufficientProgress`, `NumericalError`) usually ends near the
            // optimum: its γ is a starting point, verified by the strictness SDP of each
            // controller attempt below (which raises γ while it is not certified).
            let gz = res.z.get(2 * nsym).copied().filter(|g| g.is_finite() && *g >= 0.0);
            let (gmin, lower) = match (res.ok(), gz) {
                (true, Some(g)) => (g, g),
                (false, Some(g)) if sdp.min_slack(&res.z) > -tol::LMI_SOLVER_SLACK * (1.0 + g) => {
                    (g, g)
                }
                // Stalled with a point that violates the LMIs: its γ is only a hint (it can
                // be below the optimum), not a lower bound; the attempts below raise it.
                (false, Some(g)) if g > 0.0 => (g, 0.0),
                _ => {
                    // The γ-minimisation failed outright: bisect γ on the verified strictness
                    // SDP instead (slower, one SDP per test, but every verdict is checked).
                    let test = |g: f64| -> Result<std::result::Result<(), Infeasibility>> {
                        Ok(strictness_at(&lmis, g, bound)?.map(|_| ()).map_err(|e| e.why))
                    };
                    let (lo, hi, (), steps) =
                        crate::hinf::bisect(gamma_range, 0.0, rel_tol, max_iter, test).map_err(
                            |e| SynthError::LmiSolver {
                                detail: format!("γ minimisation: {:?}; bisection: {e}", res.status),
                            },
                        )?;
                    history.extend(steps);
                    (hi / (1.0 + rel_tol), lo)
                }
            };
            first_gamma(gmin, lower, &backoff, &mut history)?
        }
    };
    // Phase 2/3 at γ, raised while the controller SDPs fail.
    let ((controller, closed_loop, r, s), gamma) = backoff.run(gamma, &mut history, |gamma| {
        Ok(match controller_at(&lmis, gamma, bound)? {
            Ok(LmiController { k, r, s, certified }) => certify_controller(
                prob,
                p.d22.as_ref(),
                k,
                gamma,
                certified,
                "uncertified controller",
            )?
            .map(|(controller, closed_loop)| (controller, closed_loop, r, s)),
            Err(why) => Err(why),
        })
    })?;
    // Back to the plant's state coordinates: R = T R̃ Tᵀ, S = T⁻ᵀ S̃ T⁻¹.
    let r = &tt * &r * tt.transpose();
    let s = tt_inv.transpose() * &s * &tt_inv;
    let rinv = r.partial_piv_lu().inverse();
    let sinv = s.partial_piv_lu().inverse();
    let x_inf = &rinv * gamma;
    let y_inf = &sinv * gamma;
    let xy = &x_inf * &y_inf;
    let rho_xy = xy
        .eigenvalues()
        .map_err(|_| {
            SynthError::Linalg(linalg::LinalgError::NoConvergence {
                what: "eigenvalues of X∞Y∞",
                iterations: 0,
            })
        })?
        .iter()
        .fold(0.0f64, |a, l| a.max(l.norm()));
    let rcond = [
        if m2 > 0 { singular_value_ratio(&p.d12) } else { 1.0 },
        if p2 > 0 { singular_value_ratio(&p.d21) } else { 1.0 },
        linalg::cond::rcond1(r.as_ref())?,
        linalg::cond::rcond1(s.as_ref())?,
    ];
    debug_assert_eq!(x_inf.nrows(), n);
    Ok(HinfSolution {
        controller,
        gamma,
        gamma_lower,
        closed_loop,
        x_inf,
        y_inf,
        rho_xy,
        history,
        rcond,
        rcond_coupling: linalg::cond::rcond1((&r * &s - Mat::<f64>::identity(n, n)).as_ref())?,
        method: HinfMethod::Lmi,
    })
}

/// The γ back-off shared by both LMI paths: the trial `γ` is raised while no controller is
/// certified, by the tolerance (`1 + BACKOFF_FACTOR·rel_tol·2ᵏ` at attempt `k`), or
/// geometrically (`LMI_ZERO_GAMMA_GROWTH`) at the floor of an optimum at zero, where the SDPs
/// are singular; a fixed `γ` (`gamma_range = Some((g, g))`) gets one attempt.
struct Backoff {
    gamma_range: Option<(f64, f64)>,
    rel_tol: f64,
    max_iter: usize,
    /// The smallest γ tried: `LMI_GAMMA_FLOOR · bound / LMI_BOUND` (see
    /// [`tol::LMI_GAMMA_FLOOR`]).
    floor: f64,
}

impl Backoff {
    fn new(gamma_range: Option<(f64, f64)>, rel_tol: f64, max_iter: usize, bound: f64) -> Backoff {
        Backoff {
            gamma_range,
            rel_tol,
            max_iter,
            floor: tol::LMI_GAMMA_FLOOR * bound / tol::LMI_BOUND,
        }
    }

    fn fixed(&self) -> bool {
        matches!(self.gamma_range, Some((lo, hi)) if lo == hi)
    }

    /// Runs `attempt(γ)` from `gamma` on, recording each trial in `history`, until it
    /// returns `Ok(Ok(v))`: then `(v, γ)`. Refused attempts raise γ; after the last one (or
    /// at a fixed γ, or past `max_iter + BACKOFF_STEPS` steps of history) the error is
    /// [`SynthError::InfeasibleAtUpperBound`] with the last reason.
    fn run<T>(
        &self,
        mut gamma: f64,
        history: &mut Vec<GammaStep>,
        mut attempt: impl FnMut(f64) -> Result<std::result::Result<T, Infeasibility>>,
    ) -> Result<(T, f64)> {
        for step in 0..=tol::BACKOFF_STEPS {
            if history.len() > self.max_iter + tol::BACKOFF_STEPS {
                break;
            }
            match attempt(gamma)? {
                Ok(v) => {
                    history.push(GammaStep { gamma, infeasibility: None });
                    return Ok((v, gamma));
                }
                Err(why) => {
                    history.push(GammaStep { gamma, infeasibility: Some(why.clone()) });
                    if self.fixed() || step == tol::BACKOFF_STEPS {
                        return Err(SynthError::InfeasibleAtUpperBound {
                            gamma,
                            reason: why.to_string(),
                        });
                    }
                    gamma *= if gamma <= self.floor * (1.0 + self.rel_tol) {
                        tol::LMI_ZERO_GAMMA_GROWTH
                    } else {
                        1.0 + tol::BACKOFF_FACTOR * self.rel_tol * (1u64 << step) as f64
                    };
                }
            }
        }
        Err(SynthError::InfeasibleAtUpperBound { gamma, reason: "iteration limit".into() })
    }
}

/// The pair `(gamma_lower, first trial γ)` from the γ-minimisation's `gmin` (and the lower
/// bound it proves, 0 if none), within `gamma_range`: `gmin` above the range's upper end is
/// [`SynthError::InfeasibleAtUpperBound`]. An optimum at (or numerically at) zero is not
/// attained and the controller SDPs at a γ of 10⁻⁸ are singular, so the first trial is at
/// least the floor. `gmin` is recorded in an empty `history`.
fn first_gamma(
    gmin: f64,
    lower: f64,
    backoff: &Backoff,
    history: &mut Vec<GammaStep>,
) -> Result<(f64, f64)> {
    let (lo, hi) = backoff.gamma_range.unwrap_or((0.0, f64::INFINITY));
    if gmin > hi {
        return Err(SynthError::InfeasibleAtUpperBound {
            gamma: hi,
            reason: format!("the LMI optimum is γ = {gmin:e}"),
        });
    }
    if history.is_empty() {
        history.push(GammaStep { gamma: gmin, infeasibility: None });
    }
    Ok((lower.max(lo), (gmin * (1.0 + backoff.rel_tol)).max(lo).max(backoff.floor)))
}

/// The final certificate of both LMI paths: the controller `k` of the working plant (with
/// `D22` shifted back in, named after the plant's measurements and controls) and the closed
/// loop `F_l(P, K)` on the user's plant, accepted when the loop is stable and, unless the
/// SDP certificate already holds (`certified`), `‖F_l(P, K)‖∞ ≤ γ` by
/// `statespace::norm::hinfnorm`; `label` names the controller in the refusal.
fn certify_controller(
    prob: &HinfProblem<'_>,
    d22: MatRef<'_, f64>,
    k: Controller,
    gamma: f64,
    certified: bool,
    label: &str,
) -> Result<std::result::Result<(statespace::Ss, statespace::Ss), Infeasibility>> {
    let (m1, p1) = (prob.plant.ninputs() - prob.ncon, prob.plant.noutputs() - prob.nmeas);
    let controller = k
        .shift_d22(d22)?
        .into_ss()?
        .with_input_names(prob.plant.output_names()[p1..].to_vec())?
        .with_output_names(prob.plant.input_names()[m1..].to_vec())?;
    let closed_loop = lft_lower(prob.plant, &controller, prob.nmeas, prob.ncon)?;
    if !statespace::analysis::is_stable(&closed_loop)? {
        return Ok(Err(Infeasibility::Lmi { detail: "closed loop unstable".into() }));
    }
    if !certified {
        let h = statespace::norm::hinfnorm(&closed_loop, tol::LMI_NORM_CHECK)?.norm;
        if h > gamma {
            return Ok(Err(Infeasibility::Lmi {
                detail: format!("{label}: ‖F_l‖∞ = {h:e} > γ")
            }));
        }
    }
    Ok(Ok((controller, closed_loop)))
}

/// `σ_min / σ_max` of `m` (0 for a zero or failed SVD): the `rcond` entries of `D12`, `D21`.
fn singular_value_ratio(m: &Mat<f64>) -> f64 {
    m.singular_values()
        .ok()
        .and_then(|s| match (s.first(), s.last()) {
            (Some(&a), Some(&b)) if a > 0.0 => Some(b / a),
            _ => None,
        })
        .unwrap_or(0.0)
}

/// Why [`strictness_at`] certified nothing, and the solver's (finite) point, if any.
struct NotStrict {
    why: Infeasibility,
    point: Option<SdpSolution>,
}

/// The largest verified strictness `t*` of the three LMIs at `γ` (they hold with `⪯ −t*·I`)
/// and the SDP point achieving it; `Ok(Err(..))` when no positive strictness is certified.
fn strictness_at(
    lmis: &GaLmis<'_>,
    gamma: f64,
    bound: f64,
) -> Result<std::result::Result<(f64, SdpSolution), NotStrict>> {
    let t = 2 * lmis.nsym();
    let mut sdp = SdpBuilder::new(t + 1);
    lmis.build(&mut sdp, Some(gamma), Some(t), 0.0, bound);
    sdp.add_nonnegative(&[(t, -1.0)], gamma); // t ≤ γ keeps the objective bounded
    // t ≥ −γ keeps the feasible set bounded too: without it a far-infeasible start
    // (t ≪ 0 makes every LMI hold) lets the interior-point iteration stall
    // (`InsufficientProgress` at t ≈ −70 on plants with γ ≈ 0.3).
    sdp.add_nonnegative(&[(t, 1.0)], gamma);
    let mut q = vec![0.0; t + 1];
    q[t] = -1.0;
    let res = solve(&sdp, &q)?;
    // The strictness actually achieved by the returned point, whatever the status: the LMIs
    // hold with −(t + min(0, slack))·I.
    let tstar = verified(&sdp, &res, t);
    if tstar <= 0.0 {
        let why = Infeasibility::Lmi {
            detail: format!(
                "{:?}, strictness {:e}",
                res.status,
                res.z.get(t).copied().unwrap_or(f64::NAN)
            ),
        };
        let finite = res.z.len() == t + 1 && res.z.iter().all(|v| v.is_finite());
        return Ok(Err(NotStrict { why, point: finite.then_some(res) }));
    }
    Ok(Ok((tstar, res)))
}

/// A controller built from the LMI points at `γ`, and whether the SDPs certify it.
struct LmiController {
    k: Controller,
    r: Mat<f64>,
    s: Mat<f64>,
    /// Both the `(R, S)` strictness and the controller's closed-loop bounded-real
    /// inequality were verified positive on the returned points ([`verified`]). When
    /// `false` the controller comes from a stalled solve and must be checked on the closed
    /// loop itself (stability and `‖F_l‖∞ ≤ γ`) before it is returned.
    certified: bool,
}

/// The smallest eigenvalue of `[[R, I], [I, S]]`; `X_cl = [[S, N], [N, N]]`, `N = S − R⁻¹`,
/// is positive definite iff it is positive.
fn coupling_margin(r: &Mat<f64>, s: &Mat<f64>) -> f64 {
    let n = r.nrows();
    let m = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => r[(i, j)],
        (false, false) => s[(i - n, j - n)],
        _ if i % n == j % n => 1.0,
        _ => 0.0,
    });
    match m.self_adjoint_eigenvalues(faer::Side::Lower) {
        Ok(ev) if ev.iter().all(|v| v.is_finite()) => ev.first().copied().unwrap_or(0.0),
        _ => f64::NEG_INFINITY,
    }
}

/// The most strictly feasible `(R, S)` at `γ` and the controller from them; `Ok(Err(..))`
/// when no usable point exists at `γ`. A point from a stalled strictness or controller SDP
/// is still used when it defines a positive definite `X_cl` (then `certified` is `false`).
fn controller_at(
    lmis: &GaLmis<'_>,
    gamma: f64,
    bound: f64,
) -> Result<std::result::Result<LmiController, Infeasibility>> {
    let p = lmis.p;
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    let nsym = lmis.nsym();
    let t = 2 * nsym; // γ is fixed, so its slot holds the strictness t
    let (tstar, res, mut certified) = match strictness_at(lmis, gamma, bound)? {
        Ok((tstar, res)) => (tstar, res, true),
        Err(why) => match why.point {
            Some(res) => (0.0, res, false),
            None => return Ok(Err(why.why)),
        },
    };
    // The most strictly feasible (R, S) tend to be huge; at half that strictness take the
    // smallest trace(R) + trace(S), which keeps X_cl (and the controller) well scaled.
    let res = if certified {
        let margin = tol::LMI_MARGIN_FRACTION * tstar;
        let mut sdp = SdpBuilder::new(t + 1);
        lmis.build(&mut sdp, Some(gamma), None, margin, bound);
        let mut q = vec![0.0; t + 1];
        for (k, (i, j)) in sym_basis(n).into_iter().enumerate() {
            if i == j {
                q[k] = 1.0;
                q[nsym + k] = 1.0;
            }
        }
        let res2 = solve(&sdp, &q)?;
        // Kept if its point satisfies the LMIs with at least part of the margin.
        if sdp.min_slack(&res2.z) > -margin * tol::LMI_MARGIN_FRACTION { res2 } else { res }
    } else {
        res
    };
    let r = sym_from(&res.z, n, 0);
    let s = sym_from(&res.z, n, nsym);
    if coupling_margin(&r, &s) <= 0.0 {
        return Ok(Err(Infeasibility::Lmi {
            detail: format!("{:?}: [[R, I], [I, S]] is not positive definite", res.status),
        }));
    }
    // X_cl = [[S, N], [N, N]], N = S − R⁻¹.
    let rinv = r.partial_piv_lu().inverse();
    let nn = &s - &rinv;
    let xcl = Mat::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => s[(i, j)],
        (true, false) => nn[(i, j - n)],
        (false, true) => nn[(i - n, j)],
        (false, false) => nn[(i - n, j - n)],
    });
    // Closed-loop BRL affine in Θ = [[Ak, Bk], [Ck, Dk]] ((n+m2)×(n+p2)):
    // Ψ + Pᵀ Θᵀ Q + Qᵀ Θ P ≺ 0 with Q = [B̃ᵀX, 0, D̃12ᵀ], P = [C̃, D̃21, 0].
    let nc = 2 * n;
    let a0 = Mat::from_fn(nc, nc, |i, j| if i < n && j < n { p.a[(i, j)] } else { 0.0 });
    let b0 = Mat::from_fn(nc, m1, |i, j| if i < n { p.b1[(i, j)] } else { 0.0 });
    let c0 = Mat::from_fn(p1, nc, |i, j| if j < n { p.c1[(i, j)] } else { 0.0 });
    let bt = Mat::from_fn(nc, n + m2, |i, j| match (i < n, j < n) {
        (true, false) => p.b2[(i, j - n)],
        (false, true) if i - n == j => 1.0,
        _ => 0.0,
    });
    let ct = Mat::from_fn(n + p2, nc, |i, j| match (i < n, j < n) {
        (true, false) if i == j - n => 1.0,
        (false, true) => p.c2[(i - n, j)],
        _ => 0.0,
    });
    let d21t = Mat::from_fn(n + p2, m1, |i, j| if i < n { 0.0 } else { p.d21[(i - n, j)] });
    let d12t = Mat::from_fn(p1, n + m2, |i, j| if j < n { 0.0 } else { p.d12[(i, j - n)] });
    let dim = nc + m1 + p1;
    let xa = &xcl * &a0;
    let xb = &xcl * &b0;
    let mut psi = Mat::<f64>::zeros(dim, dim);
    for i in 0..nc {
        for j in 0..nc {
            psi[(i, j)] = xa[(i, j)] + xa[(j, i)];
        }
        for j in 0..m1 {
            psi[(i, nc + j)] = xb[(i, j)];
            psi[(nc + j, i)] = xb[(i, j)];
        }
        for j in 0..p1 {
            psi[(i, nc + m1 + j)] = c0[(j, i)];
            psi[(nc + m1 + j, i)] = c0[(j, i)];
        }
    }
    for i in 0..m1 {
        psi[(nc + i, nc + i)] = -gamma;
        for j in 0..p1 {
            psi[(nc + i, nc + m1 + j)] = p.d11[(j, i)];
            psi[(nc + m1 + j, nc + i)] = p.d11[(j, i)];
        }
    }
    for i in 0..p1 {
        psi[(nc + m1 + i, nc + m1 + i)] = -gamma;
    }
    let qm = bt.transpose() * &xcl;
    let qfull = Mat::from_fn(n + m2, dim, |i, j| {
        if j < nc {
            qm[(i, j)]
        } else if j >= nc + m1 {
            d12t[(j - nc - m1, i)]
        } else {
            0.0
        }
    });
    let pfull = Mat::from_fn(n + p2, dim, |i, j| {
        if j < nc {
            ct[(i, j)]
        } else if j < nc + m1 {
            d21t[(i, j - nc)]
        } else {
            0.0
        }
    });
    let (rows, cols) = (n + m2, n + p2);
    let nth = rows * cols;
    // Variables: Θ (column-major), t, s (norm bound of Θ).
    let (tv, sv) = (nth, nth + 1);
    let mut sdp = SdpBuilder::new(nth + 2);
    let mut terms: Vec<(usize, Mat<f64>)> = Vec::with_capacity(nth + 1);
    for jc in 0..cols {
        for ir in 0..rows {
            // Qᵀ E P + Pᵀ Eᵀ Q with E = e_ir e_jcᵀ.
            let qr = qfull.row(ir).transpose().to_owned();
            let pr = pfull.row(jc).transpose().to_owned();
            let m = &qr * pr.transpose() + &pr * qr.transpose();
            terms.push((jc * rows + ir, -m));
        }
    }
    terms.push((tv, -Mat::<f64>::identity(dim, dim)));
    add_lmi(&mut sdp, (-&psi).as_ref(), &terms);
    // ‖Θ‖₂ ≤ s: [[sI, Θ], [Θᵀ, sI]] ⪰ 0.
    let mut nterms: Vec<(usize, Mat<f64>)> = Vec::with_capacity(nth + 1);
    for jc in 0..cols {
        for ir in 0..rows {
            let mut e = Mat::<f64>::zeros(rows + cols, rows + cols);
            e[(ir, rows + jc)] = 1.0;
            e[(rows + jc, ir)] = 1.0;
            nterms.push((jc * rows + ir, e));
        }
    }
    nterms.push((sv, Mat::<f64>::identity(rows + cols, rows + cols)));
    add_lmi(&mut sdp, Mat::<f64>::zeros(rows + cols, rows + cols).as_ref(), &nterms);
    sdp.add_nonnegative(&[(tv, -1.0)], gamma);
    sdp.add_nonnegative(&[(tv, 1.0)], gamma); // t ≥ −γ: bounded feasible set, as above
    let mut q = vec![0.0; nth + 2];
    q[tv] = -1.0;
    q[sv] = tol::LMI_CONTROLLER_REG / bound;
    let res = solve(&sdp, &q)?;
    if verified(&sdp, &res, tv) <= 0.0 {
        if res.z.len() != nth + 2 || res.z.iter().any(|v| !v.is_finite()) {
            return Ok(Err(Infeasibility::Lmi {
                detail: format!("controller LMI: {:?}", res.status),
            }));
        }
        certified = false;
    }
    let th = Mat::from_fn(rows, cols, |i, j| res.z[j * rows + i]);
    let k = Controller {
        a: th.submatrix(0, 0, n, n).to_owned(),
        b: th.submatrix(0, n, n, p2).to_owned(),
        c: th.submatrix(n, 0, m2, n).to_owned(),
        d: th.submatrix(n, n, m2, p2).to_owned(),
    };
    Ok(Ok(LmiController { k, r, s, certified }))
}

/// Which exact-estimator special case a plant falls in (Gahinet & Apkarian 1994, §special
/// cases; the disturbance-feedforward problem of Zhou, Doyle & Glover, *Robust and Optimal
/// Control* (1996), §16.4, and its dual, the output-estimation problem).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ExactCase {
    /// `D21` square invertible and `A − B1·D21⁻¹·C2` stable: `w` is recovered exactly from
    /// `y`, so `Y∞ = 0` and `S = γY∞⁻¹` is unbounded; the `S`-LMI is dropped.
    Estimator,
    /// `D12` square invertible and `A − B2·D12⁻¹·C1` stable (the dual): `X∞ = 0`, the
    /// `R`-LMI is dropped. Solved as [`ExactCase::Estimator`] on the transposed plant.
    Control,
}

/// `M` square and invertible to [`tol::LMI_EXACT_RCOND`] (`σ_min/σ_max`), and `A − B·M⁻¹·C`
/// stable with margin [`tol::LMI_EXACT_STABILITY`]`·(1 + ‖A − BM⁻¹C‖_F)`.
fn exact_inverse_stable(a: &Mat<f64>, b: &Mat<f64>, m: &Mat<f64>, c: &Mat<f64>) -> bool {
    let k = m.nrows();
    if k == 0 || m.ncols() != k || a.nrows() == 0 {
        return false;
    }
    let sv = match m.singular_values() {
        Ok(s) => s,
        Err(_) => return false,
    };
    match (sv.first(), sv.last()) {
        (Some(&hi), Some(&lo)) if hi > 0.0 && lo > tol::LMI_EXACT_RCOND * hi => {}
        _ => return false,
    }
    let minv = m.partial_piv_lu().inverse();
    let ae = a - b * &minv * c;
    let margin = tol::LMI_EXACT_STABILITY * (1.0 + frob(ae.as_ref()));
    match ae.eigenvalues() {
        Ok(ev) => ev.iter().all(|l| l.re.is_finite() && l.re < -margin),
        Err(_) => false,
    }
}

/// The exact-estimator case of `p`, if any ([`ExactCase`]).
fn exact_case(p: &Parts) -> Option<ExactCase> {
    if exact_inverse_stable(&p.a, &p.b1, &p.d21, &p.c2) {
        Some(ExactCase::Estimator)
    } else if exact_inverse_stable(&p.a, &p.b2, &p.d12, &p.c1) {
        Some(ExactCase::Control)
    } else {
        None
    }
}

/// `T` with `T⁻¹ R T⁻ᵀ = I` (`R = UΛUᵀ`, `T = UΛ^{1/2}`) and `T⁻¹ = Λ^{-1/2}Uᵀ`; `None`
/// unless `R` is positive definite with finite factors.
fn identity_transform(r: &Mat<f64>) -> Option<(Mat<f64>, Mat<f64>)> {
    let n = r.nrows();
    let m = Mat::from_fn(n, n, |i, j| 0.5 * (r[(i, j)] + r[(j, i)]));
    let evd = m.self_adjoint_eigen(faer::Side::Lower).ok()?;
    let u = evd.U().to_owned();
    let ev: Vec<f64> = (0..n).map(|i| evd.S()[i]).collect();
    let top = ev.iter().fold(0.0f64, |a, v| a.max(*v));
    if !(top.is_finite() && top > 0.0) || ev.iter().any(|v| !v.is_finite()) {
        return None;
    }
    // A stalled point's R can be slightly indefinite: its eigenvalues are clipped at
    // `LMI_NULLSPACE·λ_max` (only the coordinates are chosen from it, not a certificate).
    let ev: Vec<f64> = ev.iter().map(|v| v.max(tol::LMI_NULLSPACE * top)).collect();
    let t = Mat::from_fn(n, n, |i, j| u[(i, j)] * ev[j].sqrt());
    let tinv = Mat::from_fn(n, n, |i, j| u[(j, i)] / ev[i].sqrt());
    Some((t, tinv))
}

/// The dual plant `(Aᵀ, [C1ᵀ C2ᵀ], [B1ᵀ; B2ᵀ], Dᵀ)`: `F_l(Pᵀ, Kᵀ) = F_l(P, K)ᵀ`.
fn transpose_parts(p: &Parts) -> Parts {
    Parts {
        a: p.a.transpose().to_owned(),
        b1: p.c1.transpose().to_owned(),
        b2: p.c2.transpose().to_owned(),
        c1: p.b1.transpose().to_owned(),
        c2: p.b2.transpose().to_owned(),
        d11: p.d11.transpose().to_owned(),
        d12: p.d21.transpose().to_owned(),
        d21: p.d12.transpose().to_owned(),
        d22: p.d22.transpose().to_owned(),
    }
}

/// Variables of the full-information bounded-real LMI: `z = [svec(R), vec(W), vec(K2), γ|t]`
/// with `W = K1·R` (`m2×n`) and `K2` (`m2×m1`), column-major.
struct FiLmi<'a> {
    p: &'a Parts,
}

impl FiLmi<'_> {
    fn nsym(&self) -> usize {
        let n = self.p.n();
        n * (n + 1) / 2
    }
    fn w_off(&self) -> usize {
        self.nsym()
    }
    fn k2_off(&self) -> usize {
        self.nsym() + self.p.m2() * self.p.n()
    }
    /// Index of `γ` (or, with `γ` fixed, of the strictness `t`).
    fn last(&self) -> usize {
        self.k2_off() + self.p.m2() * self.p.m1()
    }

    /// The two SDPs of the full-information LMI (the γ-minimisation and, at a fixed γ, the
    /// most strictly feasible point), set up and solved: `gamma = None` is `min γ` with
    /// `γ ≥ 0`; `Some(γ)` is `max t` with `−γ ≤ t ≤ γ`. Returns the SDP (for
    /// [`SdpBuilder::min_slack`]) and its solution.
    fn solve(&self, gamma: Option<f64>, bound: f64) -> Result<(SdpBuilder, SdpSolution)> {
        let last = self.last();
        let mut sdp = SdpBuilder::new(last + 1);
        self.build(&mut sdp, gamma, bound);
        let mut qv = vec![0.0; last + 1];
        match gamma {
            None => {
                sdp.add_nonnegative(&[(last, 1.0)], 0.0);
                qv[last] = 1.0;
            }
            Some(g) => {
                sdp.add_nonnegative(&[(last, -1.0)], g);
                sdp.add_nonnegative(&[(last, 1.0)], g);
                qv[last] = -1.0;
            }
        }
        let res = solve(&sdp, &qv)?;
        Ok((sdp, res))
    }

    /// Adds, on `(x, z, w)`,
    /// `−[[AR + RAᵀ + B2W + WᵀB2ᵀ, RC1ᵀ + WᵀD12ᵀ, B1 + B2K2], [·, −γI, D11 + D12K2],
    /// [·, ·, −γI]] − tI ⪰ 0`, `R − tI ⪰ 0` and `R ⪯ bound·I`. `gamma`: `Some(γ)` fixes it
    /// (the last slot is then `t`), `None` makes it the last variable (then `t = 0`).
    fn build(&self, sdp: &mut SdpBuilder, gamma: Option<f64>, bound: f64) {
        let p = self.p;
        let (n, m1, m2, p1) = (p.n(), p.m1(), p.m2(), p.p1());
        let d = n + p1 + m1;
        let (zo, wo) = (n, n + p1);
        let last = self.last();
        let sym = |m: &mut Mat<f64>, i: usize, j: usize, v: f64| {
            m[(i, j)] += v;
            if i != j {
                m[(j, i)] += v;
            }
        };
        // Constant part C (its negative goes into F₀).
        let mut c = Mat::<f64>::zeros(d, d);
        for i in 0..n {
            for j in 0..m1 {
                sym(&mut c, i, wo + j, p.b1[(i, j)]);
            }
        }
        for i in 0..p1 {
            for j in 0..m1 {
                sym(&mut c, zo + i, wo + j, p.d11[(i, j)]);
            }
        }
        let mut terms: Vec<(usize, Mat<f64>)> = Vec::new();
        for (k, (i, j)) in sym_basis(n).into_iter().enumerate() {
            // R = E_ij + E_ji: AE + EAᵀ and E C1ᵀ.
            let mut e = Mat::<f64>::zeros(n, n);
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            let ae = &p.a * &e;
            let ec = &e * p.c1.transpose();
            let mut m = Mat::<f64>::zeros(d, d);
            for r in 0..n {
                for s in 0..n {
                    m[(r, s)] = ae[(r, s)] + ae[(s, r)];
                }
                for s in 0..p1 {
                    sym(&mut m, r, zo + s, ec[(r, s)]);
                }
            }
            terms.push((k, -m));
        }
        for col in 0..n {
            for row in 0..m2 {
                // W = e_row e_colᵀ: B2W + WᵀB2ᵀ (x, x) and WᵀD12ᵀ (x, z).
                let mut m = Mat::<f64>::zeros(d, d);
                for r in 0..n {
                    // (B2W)ᵣ,col = B2[r, row], plus its transpose (twice on the diagonal).
                    let v = p.b2[(r, row)];
                    sym(&mut m, r, col, if r == col { 2.0 * v } else { v });
                }
                for s in 0..p1 {
                    sym(&mut m, col, zo + s, p.d12[(s, row)]);
                }
                terms.push((self.w_off() + col * m2 + row, -m));
            }
        }
        for col in 0..m1 {
            for row in 0..m2 {
                // K2 = e_row e_colᵀ: B2K2 (x, w) and D12K2 (z, w).
                let mut m = Mat::<f64>::zeros(d, d);
                for r in 0..n {
                    sym(&mut m, r, wo + col, p.b2[(r, row)]);
                }
                for s in 0..p1 {
                    sym(&mut m, zo + s, wo + col, p.d12[(s, row)]);
                }
                terms.push((self.k2_off() + col * m2 + row, -m));
            }
        }
        let mut f0 = -c;
        match gamma {
            Some(g) => {
                for i in n..d {
                    f0[(i, i)] += g;
                }
                terms.push((last, -Mat::<f64>::identity(d, d)));
            }
            None => {
                let g = Mat::from_fn(d, d, |i, j| if i == j && i >= n { 1.0 } else { 0.0 });
                terms.push((last, g));
            }
        }
        add_lmi(sdp, f0.as_ref(), &terms);
        // R − tI ⪰ 0 and bound·I − R ⪰ 0.
        let mut rt: Vec<(usize, Mat<f64>)> = Vec::new();
        let mut rb: Vec<(usize, Mat<f64>)> = Vec::new();
        for (k, (i, j)) in sym_basis(n).into_iter().enumerate() {
            let mut e = Mat::<f64>::zeros(n, n);
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            rb.push((k, -&e));
            rt.push((k, e));
        }
        if gamma.is_some() {
            rt.push((last, -Mat::<f64>::identity(n, n)));
        }
        add_lmi(sdp, Mat::<f64>::zeros(n, n).as_ref(), &rt);
        add_lmi(sdp, (Mat::<f64>::identity(n, n) * bound).as_ref(), &rb);
    }

    /// `(R, K1 = W·R⁻¹, K2)` from a point.
    fn gains(&self, z: &[f64]) -> (Mat<f64>, Mat<f64>, Mat<f64>) {
        let p = self.p;
        let (n, m1, m2) = (p.n(), p.m1(), p.m2());
        let r = sym_from(z, n, 0);
        let w = Mat::from_fn(m2, n, |i, j| z[self.w_off() + j * m2 + i]);
        let k2 = Mat::from_fn(m2, m1, |i, j| z[self.k2_off() + j * m2 + i]);
        let k1 = &w * r.partial_piv_lu().inverse();
        (r, k1, k2)
    }
}

/// The observer-based controller of the exact-estimator case (`D22 = 0`): with the exact
/// injection `L = B1·D21⁻¹` the estimate `x̂` equals `x` and `ŵ = D21⁻¹(y − C2x̂) = w`, so
/// the full-information law `u = K1 x + K2 w` becomes
/// `ẋ̂ = A x̂ + B2 u + L(y − C2 x̂)`, `u = K1 x̂ + K2 D21⁻¹ (y − C2 x̂)`:
/// `A_K = A + B2 C_K − L C2`, `B_K = L + B2 D_K`, `C_K = K1 − K2 D21⁻¹ C2`, `D_K = K2 D21⁻¹`.
/// The closed loop is the full-information loop plus the estimation error `ė = (A − LC2)e`,
/// unobservable from `w`.
fn exact_estimator_controller(p: &Parts, k1: &Mat<f64>, k2: &Mat<f64>) -> Controller {
    let d21inv = p.d21.partial_piv_lu().inverse();
    let l = &p.b1 * &d21inv;
    let dk = k2 * &d21inv;
    let ck = k1 - &dk * &p.c2;
    let ak = &p.a + &p.b2 * &ck - &l * &p.c2;
    let bk = &l + &p.b2 * &dk;
    Controller { a: ak, b: bk, c: ck, d: dk }
}

/// The LMI method in an exact-estimator case ([`ExactCase`]): `min γ` over the
/// full-information bounded-real LMI in `(R, W, K2)` alone, then at each trial `γ` the most
/// strictly feasible point, its gains and the observer-based controller
/// ([`exact_estimator_controller`]), certified on the closed loop (stable,
/// `‖F_l(P, K)‖∞ ≤ γ` by `hinfnorm`).
fn exact_case_method(
    prob: &HinfProblem<'_>,
    parts: &Parts,
    case: ExactCase,
    gamma_range: Option<(f64, f64)>,
    rel_tol: f64,
    max_iter: usize,
) -> Result<HinfSolution> {
    let dual = case == ExactCase::Control;
    let work = if dual { transpose_parts(parts) } else { parts.clone() };
    let (balanced, dscale) = balance_states(&work);
    let n = balanced.n();
    let fixed_gamma = matches!(gamma_range, Some((lo, hi)) if lo == hi);
    // Total state transformation x = T x̃ of the working plant (R = T R̃ Tᵀ).
    let mut tt = Mat::from_fn(n, n, |i, j| if i == j { dscale[i] } else { 0.0 });
    let mut cur = balanced;
    // γ-minimisation, recentred while its point is not verified: the state coordinates
    // are moved to those in which that point's R is the identity (R = T Tᵀ,
    // T = U Λ^{1/2}) and the SDP is solved again; R of the output-estimation plants spans
    // many orders of magnitude (R = γX∞⁻¹, X∞ from 10⁻⁶ to 10⁷ on skogestad_ex2_11).
    let mut gmin_point: Option<(f64, bool)> = None;
    if !fixed_gamma {
        for round in 0..=tol::LMI_RECENTER_ROUNDS {
            let fi = FiLmi { p: &cur };
            let last = fi.last();
            let bound = bound_of(&cur);
            let (sdp, res) = fi.solve(None, bound)?;
            let g = res.z.get(last).copied().filter(|g| g.is_finite() && *g >= 0.0);
            let verified_point =
                g.is_some_and(|g| sdp.min_slack(&res.z) > -tol::LMI_SOLVER_SLACK * (1.0 + g));
            let recentre = match g {
                Some(_) if !(verified_point && res.ok()) && round < tol::LMI_RECENTER_ROUNDS => {
                    identity_transform(&sym_from(&res.z, n, 0))
                }
                _ => None,
            };
            match (recentre, g) {
                (Some((t, tinv)), _) => {
                    cur = transform_states(&cur, &t, &tinv);
                    tt = &tt * &t;
                }
                (None, Some(g)) => {
                    gmin_point = Some((g, verified_point));
                    break;
                }
                (None, None) => {
                    return Err(SynthError::InfeasibleAtUpperBound {
                        gamma: gamma_range.map_or(f64::INFINITY, |r| r.1),
                        reason: format!("full-information LMI: {:?}", res.status),
                    });
                }
            }
        }
    }
    let q = cur;
    let fi = FiLmi { p: &q };
    let bound = bound_of(&q);
    let backoff = Backoff::new(gamma_range, rel_tol, max_iter, bound);
    let last = fi.last();
    let mut history = Vec::new();
    let (gamma_lower, gamma) = match (gamma_range, gmin_point) {
        (Some((lo, hi)), _) if lo == hi => (lo, hi),
        (_, Some((gmin, verified_point))) => {
            let lower = if verified_point { gmin } else { 0.0 };
            first_gamma(gmin, lower, &backoff, &mut history)?
        }
        (_, None) => {
            return Err(SynthError::InfeasibleAtUpperBound {
                gamma: gamma_range.map_or(f64::INFINITY, |r| r.1),
                reason: "full-information LMI: no point".into(),
            });
        }
    };
    let ((controller, closed_loop, r), gamma) = backoff.run(gamma, &mut history, |gamma| {
        // Most strictly feasible point at γ: max t, −γ ≤ t ≤ γ.
        let (_, res) = fi.solve(Some(gamma), bound)?;
        let finite = res.z.len() == last + 1 && res.z.iter().all(|v| v.is_finite());
        if !finite {
            return Ok(Err(Infeasibility::Lmi {
                detail: format!("full-information LMI: {:?}", res.status),
            }));
        }
        let (r, k1, k2) = fi.gains(&res.z);
        let k = exact_estimator_controller(&q, &k1, &k2);
        let k = if dual {
            Controller {
                a: k.a.transpose().to_owned(),
                b: k.c.transpose().to_owned(),
                c: k.b.transpose().to_owned(),
                d: k.d.transpose().to_owned(),
            }
        } else {
            k
        };
        Ok(certify_controller(
            prob,
            parts.d22.as_ref(),
            k,
            gamma,
            false,
            "full-information controller",
        )?
        .map(|(controller, closed_loop)| (controller, closed_loop, r)))
    })?;
    // R of the plant's own (possibly transposed) coordinates: R = T R̃ Tᵀ.
    let r = &tt * &r * tt.transpose();
    let riccati = r.partial_piv_lu().inverse() * gamma;
    let zero = Mat::<f64>::zeros(n, n);
    let (x_inf, y_inf) = if dual { (zero, riccati) } else { (riccati, zero) };
    let rc = linalg::cond::rcond1(r.as_ref())?;
    // The dropped LMI's variable is infinite: its Riccati solution is exactly 0.
    let rcond = [
        if parts.m2() > 0 { singular_value_ratio(&parts.d12) } else { 1.0 },
        if parts.p2() > 0 { singular_value_ratio(&parts.d21) } else { 1.0 },
        if dual { 1.0 } else { rc },
        if dual { rc } else { 1.0 },
    ];
    Ok(HinfSolution {
        controller,
        gamma,
        gamma_lower,
        closed_loop,
        x_inf,
        y_inf,
        rho_xy: 0.0,
        history,
        rcond,
        rcond_coupling: 1.0,
        method: HinfMethod::Lmi,
    })
}

#[cfg(test)]
mod tests {
    use crate::{HinfMethod, HinfOptions, HinfProblem, SynthError, hinfsyn};
    use faer::Mat;
    use statespace::Ss;
    use statespace::analysis::is_stable;
    use statespace::norm::hinfnorm;
    use testkit::approx::assert_mat_close;
    use testkit::strategies::{random_mat, random_stable, rng};

    fn plant(seed: u64, n: usize, d12: f64) -> Ss {
        let mut r = rng(seed);
        let a = random_stable(&mut r, n);
        let b = random_mat(&mut r, n, 3);
        let c = random_mat(&mut r, 3, n);
        let mut d = Mat::<f64>::zeros(3, 3);
        d[(1, 2)] = d12; // D12 = [0; d12]
        d[(2, 1)] = 1.0; // D21 = [0 1]
        d[(0, 0)] = 0.1; // D11 ≠ 0
        Ss::new(a, b, c, d).unwrap()
    }

    /// The LMI method's solution on `p` (one measurement, one control), checked against the
    /// Riccati method: γ within 1 % of it, a stable closed loop with `‖F_l‖∞ ≤ γ`.
    fn lmi_meets_riccati(p: &Ss, seed: u64) -> crate::HinfSolution {
        let prob = HinfProblem { plant: p, nmeas: 1, ncon: 1 };
        let ric = hinfsyn(&prob, &HinfOptions::default()).unwrap();
        let lmi =
            hinfsyn(&prob, &HinfOptions { method: HinfMethod::Lmi, ..HinfOptions::default() })
                .unwrap_or_else(|e| panic!("seed {seed}: {e} (Riccati γ = {})", ric.gamma));
        assert!(
            (lmi.gamma - ric.gamma).abs() <= 1e-2 * ric.gamma,
            "seed {seed}: LMI {} vs Riccati {}",
            lmi.gamma,
            ric.gamma
        );
        assert!(is_stable(&lmi.closed_loop).unwrap());
        let h = hinfnorm(&lmi.closed_loop, 1e-9).unwrap().norm;
        assert!(h <= lmi.gamma * (1.0 + 1e-6), "seed {seed}: ‖F_l‖∞ = {h} > γ = {}", lmi.gamma);
        lmi
    }

    #[test]
    fn lmi_agrees_with_riccati() {
        for seed in 0..3u64 {
            let lmi = lmi_meets_riccati(&plant(seed, 3, 1.0), seed);
            assert_eq!(lmi.method, HinfMethod::Lmi);
            assert!(lmi.rho_xy < lmi.gamma * lmi.gamma * (1.0 + 1e-6));
        }
    }

    /// A plant with `D21 = I` and `A − B1·C2` stable (disturbance feedforward): the exact
    /// estimator case. `D12 = [0; 1]`, `D11 ≠ 0`.
    fn df_plant(seed: u64, n: usize) -> Ss {
        let mut r = rng(seed);
        let a = random_stable(&mut r, n);
        let b1 = random_mat(&mut r, n, 1) * 0.1;
        let b2 = random_mat(&mut r, n, 1);
        let c = random_mat(&mut r, 3, n);
        let b = Mat::from_fn(n, 2, |i, j| if j == 0 { b1[(i, 0)] } else { b2[(i, 0)] });
        let mut d = Mat::<f64>::zeros(3, 2);
        d[(0, 0)] = 0.1;
        d[(1, 1)] = 1.0;
        d[(2, 0)] = 1.0;
        Ss::new(a, b, c, d).unwrap()
    }

    fn dual(p: &Ss) -> Ss {
        Ss::new(
            p.a().transpose().to_owned(),
            p.c().transpose().to_owned(),
            p.b().transpose().to_owned(),
            p.d().transpose().to_owned(),
        )
        .unwrap()
    }

    #[test]
    fn exact_cases_are_detected() {
        let p = df_plant(7, 4);
        let sp = crate::SynthProblem { plant: &p, nmeas: 1, ncon: 1 };
        let parts = crate::plant::partition(&sp).unwrap();
        assert_eq!(super::exact_case(&parts), Some(super::ExactCase::Estimator));
        let q = dual(&p);
        let sq = crate::SynthProblem { plant: &q, nmeas: 1, ncon: 1 };
        let parts = crate::plant::partition(&sq).unwrap();
        assert_eq!(super::exact_case(&parts), Some(super::ExactCase::Control));
        // D21 = [0 1] is not square: the general LMIs.
        let g = plant(0, 3, 1.0);
        let sg = crate::SynthProblem { plant: &g, nmeas: 1, ncon: 1 };
        let parts = crate::plant::partition(&sg).unwrap();
        assert_eq!(super::exact_case(&parts), None);
        // A − B1·D21⁻¹·C2 unstable (large B1): not exact either.
        let mut parts = crate::plant::partition(&sp).unwrap();
        parts.b1 = Mat::from_fn(4, 1, |i, _| 1e3 * (i as f64 + 1.0));
        parts.c2 = Mat::from_fn(1, 4, |_, j| -(j as f64 + 1.0));
        parts.b2 = Mat::zeros(4, 1);
        assert_eq!(super::exact_case(&parts), None);
    }

    #[test]
    fn exact_estimator_case_agrees_with_riccati() {
        for (seed, transpose) in [(1u64, false), (2, true)] {
            let p0 = df_plant(seed, 4);
            let p = if transpose { dual(&p0) } else { p0 };
            let parts =
                crate::plant::partition(&crate::SynthProblem { plant: &p, nmeas: 1, ncon: 1 })
                    .unwrap();
            assert!(super::exact_case(&parts).is_some(), "seed {seed}: not an exact case");
            let lmi = lmi_meets_riccati(&p, seed);
            // The dropped LMI's Riccati solution is exactly zero.
            let zero = if transpose { &lmi.x_inf } else { &lmi.y_inf };
            assert_eq!(super::frob(zero.as_ref()), 0.0);
            assert_eq!(lmi.rho_xy, 0.0);
        }
    }

    #[test]
    fn contragredient_makes_r_and_s_equal_and_diagonal() {
        let mut r = rng(11);
        for n in [1usize, 2, 5] {
            let g = random_mat(&mut r, n, n);
            let h = random_mat(&mut r, n, n);
            // R, S ≻ 0 with very different scales.
            let rr = &g * g.transpose() * 1e4 + Mat::<f64>::identity(n, n);
            let ss = &h * h.transpose() * 1e-3 + Mat::<f64>::identity(n, n) * 1e-2;
            let (t, tinv) = super::contragredient(&rr, &ss).unwrap();
            let id = &t * &tinv;
            assert_mat_close(id.as_ref(), Mat::<f64>::identity(n, n).as_ref(), 1e-9, 0.0);
            let rt = &tinv * &rr * tinv.transpose();
            let st = t.transpose() * &ss * &t;
            let scale = super::frob(rt.as_ref());
            assert_mat_close(rt.as_ref(), st.as_ref(), 1e-9 * scale, 0.0);
            for i in 0..n {
                for j in 0..n {
                    if i != j {
                        assert!(rt[(i, j)].abs() <= 1e-9 * scale, "n = {n}: off-diagonal");
                    }
                }
            }
        }
        // Not positive definite: no transformation.
        let m = Mat::<f64>::identity(2, 2) * -1.0;
        assert!(super::contragredient(&m, &Mat::<f64>::identity(2, 2)).is_none());
    }

    #[test]
    fn state_balancing_keeps_the_transfer_function() {
        let p = plant(3, 3, 1.0);
        let mut parts =
            crate::plant::partition(&crate::SynthProblem { plant: &p, nmeas: 1, ncon: 1 }).unwrap();
        // Badly scaled states: x₀ in micro-units.
        for j in 0..3 {
            parts.a[(0, j)] *= 1e6;
            parts.a[(j, 0)] *= 1e-6;
        }
        parts.a[(0, 0)] *= 1e6; // undo the double scaling of the diagonal entry
        for j in 0..parts.m1() {
            parts.b1[(0, j)] *= 1e6;
        }
        for j in 0..parts.m2() {
            parts.b2[(0, j)] *= 1e6;
        }
        for i in 0..parts.p1() {
            parts.c1[(i, 0)] *= 1e-6;
        }
        for i in 0..parts.p2() {
            parts.c2[(i, 0)] *= 1e-6;
        }
        let (q, d) = super::balance_states(&parts);
        assert!(d.iter().all(|v| *v > 0.0 && (v.log2() - v.log2().round()).abs() == 0.0));
        // x = D x_s: A_s = D⁻¹AD exactly (powers of 2).
        for i in 0..3 {
            for j in 0..3 {
                let want = parts.a[(i, j)] * d[j] / d[i];
                assert!((q.a[(i, j)] - want).abs() <= 1e-12 * want.abs().max(1.0));
            }
        }
        // The scaled rows and columns are within a few orders of magnitude again.
        let big = super::frob(q.b2.as_ref()) + super::frob(q.b1.as_ref());
        assert!(big < 1e3, "B after balancing: {big:e}");
    }

    #[test]
    fn lmi_handles_a_singular_d12() {
        // D12 = 0: the Riccati method refuses, the LMI method still finds a controller.
        let p = plant(5, 2, 0.0);
        let prob = HinfProblem { plant: &p, nmeas: 1, ncon: 1 };
        let e = hinfsyn(&prob, &HinfOptions::default()).unwrap_err();
        assert!(matches!(e, SynthError::D12RankDeficient { .. }), "{e}");
        let lmi =
            hinfsyn(&prob, &HinfOptions { method: HinfMethod::Lmi, ..HinfOptions::default() })
                .unwrap();
        assert!(is_stable(&lmi.closed_loop).unwrap());
        let h = hinfnorm(&lmi.closed_loop, 1e-9).unwrap().norm;
        assert!(h <= lmi.gamma * (1.0 + 1e-6), "‖F_l‖∞ = {h} > γ = {}", lmi.gamma);
    }
}
