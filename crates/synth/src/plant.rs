//! The generalized plant, its partition and the standard assumptions of output-feedback
//! synthesis:
//!
//! $$ P = \left[\begin{array}{c|cc} A & B_1 & B_2 \\ \hline C_1 & D_{11} & D_{12} \\
//!    C_2 & D_{21} & D_{22} \end{array}\right], \qquad
//!    \begin{bmatrix} z \\ y \end{bmatrix} = P \begin{bmatrix} w \\ u \end{bmatrix},\quad u = K y. $$
//!
//! Checked assumptions (Doyle, Glover, Khargonekar, Francis 1989, (A1)–(A4); Zhou, Doyle,
//! Glover 1996 §17.1): `(A, B2)` stabilizable and `(C2, A)` detectable; `D12` full column
//! rank and `D21` full row rank; `[A − jωI, B2; C1, D12]` full column rank and
//! `[A − jωI, B1; C2, D21]` full row rank for all `ω` (no invariant zeros of `P12`, `P21` on
//! the imaginary axis).
//!
//! Normalisation (Safonov, Limebeer, Chiang 1989; SLICOT `SB10PD`): with the SVDs
//! `D12 = U₁₂ Σ₁₂ V₁₂ᵀ` and `D21 = U₂₁ Σ₂₁ V₂₁ᵀ`, the orthogonal changes `z̃ = Uᵀz`,
//! `w = V w̃` (columns reordered so the identity lands at the bottom/right) and the
//! nonsingular scalings `u = T_u ũ`, `ỹ = T_y y` with `T_u = V₁₂Σ₁₂⁻¹`, `T_y = Σ₂₁⁻¹U₂₁ᵀ` give
//! `D̃12 = [0; I]`, `D̃21 = [0 I]` without changing any closed-loop norm; a controller `K̃` of
//! the scaled plant is `K = T_u K̃ T_y` for the original one.

use faer::{Mat, MatRef, c64};
use statespace::{Ss, Time, analysis};

use crate::error::{Result, SynthError};
use crate::tol;

/// A synthesis problem: a generalized plant whose last `nmeas` outputs are the measurements
/// `y` and whose last `ncon` inputs are the controls `u`.
#[derive(Debug, Clone, Copy)]
pub struct SynthProblem<'a> {
    /// The generalized plant `P`, inputs `[w; u]`, outputs `[z; y]` (continuous time).
    pub plant: &'a Ss,
    /// Number of measurements (the last outputs of `plant`).
    pub nmeas: usize,
    /// Number of controls (the last inputs of `plant`).
    pub ncon: usize,
}

/// The blocks of a partitioned plant (owned).
#[derive(Debug, Clone)]
pub(crate) struct Parts {
    pub(crate) a: Mat<f64>,
    pub(crate) b1: Mat<f64>,
    pub(crate) b2: Mat<f64>,
    pub(crate) c1: Mat<f64>,
    pub(crate) c2: Mat<f64>,
    pub(crate) d11: Mat<f64>,
    pub(crate) d12: Mat<f64>,
    pub(crate) d21: Mat<f64>,
    pub(crate) d22: Mat<f64>,
}

impl Parts {
    pub(crate) fn n(&self) -> usize {
        self.a.nrows()
    }
    pub(crate) fn m1(&self) -> usize {
        self.b1.ncols()
    }
    pub(crate) fn m2(&self) -> usize {
        self.b2.ncols()
    }
    pub(crate) fn p1(&self) -> usize {
        self.c1.nrows()
    }
    pub(crate) fn p2(&self) -> usize {
        self.c2.nrows()
    }
}

/// Splits the plant into its blocks after checking the partition and the time domain.
pub(crate) fn partition(p: &SynthProblem<'_>) -> Result<Parts> {
    let plant = p.plant;
    let (outputs, inputs) = (plant.noutputs(), plant.ninputs());
    let err =
        |detail| SynthError::Partition { outputs, inputs, nmeas: p.nmeas, ncon: p.ncon, detail };
    if p.nmeas == 0 || p.ncon == 0 {
        return Err(err("nmeas and ncon must be at least 1"));
    }
    if p.nmeas >= outputs {
        return Err(err("nmeas must be smaller than the number of outputs (z must not be empty)"));
    }
    if p.ncon >= inputs {
        return Err(err("ncon must be smaller than the number of inputs (w must not be empty)"));
    }
    if let Time::Discrete { .. } = plant.time() {
        return Err(SynthError::DiscreteTime { what: "plant", time: plant.time().to_string() });
    }
    let n = plant.nstates();
    let (p1, m1) = (outputs - p.nmeas, inputs - p.ncon);
    let (a, b, c, d) = (plant.a(), plant.b(), plant.c(), plant.d());
    Ok(Parts {
        a: a.to_owned(),
        b1: b.submatrix(0, 0, n, m1).to_owned(),
        b2: b.submatrix(0, m1, n, p.ncon).to_owned(),
        c1: c.submatrix(0, 0, p1, n).to_owned(),
        c2: c.submatrix(p1, 0, p.nmeas, n).to_owned(),
        d11: d.submatrix(0, 0, p1, m1).to_owned(),
        d12: d.submatrix(0, m1, p1, p.ncon).to_owned(),
        d21: d.submatrix(p1, 0, p.nmeas, m1).to_owned(),
        d22: d.submatrix(p1, m1, p.nmeas, p.ncon).to_owned(),
    })
}

/// Builds a model from blocks (continuous time).
pub(crate) fn ss_of(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
) -> Result<Ss> {
    Ok(Ss::new(a.to_owned(), b.to_owned(), c.to_owned(), d.to_owned())?)
}

/// `(A, B2)` stabilizable and `(C2, A)` detectable.
pub(crate) fn check_stabilizable_detectable(p: &Parts) -> Result<()> {
    let p22 = ss_of(p.a.as_ref(), p.b2.as_ref(), p.c2.as_ref(), p.d22.as_ref())?;
    let s = analysis::structure::stabilizability(&p22)?;
    if !s.passed {
        return Err(SynthError::NotStabilizable { modes: s.failing() });
    }
    let d = analysis::structure::detectability(&p22)?;
    if !d.passed {
        return Err(SynthError::NotDetectable { modes: d.failing() });
    }
    Ok(())
}

/// Frobenius norm.
pub(crate) fn frob(m: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            s += m[(i, j)] * m[(i, j)];
        }
    }
    s.sqrt()
}

/// The invariant zero of `(a, b, c, d)` closest to (and within tolerance of) the imaginary
/// axis, if any.
fn axis_zero(
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    c: MatRef<'_, f64>,
    d: MatRef<'_, f64>,
) -> Result<Option<c64>> {
    let sys = ss_of(a, b, c, d)?;
    let scale = (frob(a).powi(2) + frob(b).powi(2) + frob(c).powi(2) + frob(d).powi(2)).sqrt();
    let zeros = analysis::zeros(&sys)?;
    let mut best: Option<c64> = None;
    for z in zeros {
        let tol = tol::JW_ZERO_REL * z.norm() + tol::JW_ZERO_ABS * scale;
        if z.re.abs() <= tol && best.is_none_or(|b: c64| z.re.abs() < b.re.abs()) {
            best = Some(z);
        }
    }
    Ok(best)
}

/// No invariant zeros of `P12` or `P21` on the imaginary axis.
pub(crate) fn check_axis_zeros(p: &Parts) -> Result<()> {
    if let Some(z) = axis_zero(p.a.as_ref(), p.b2.as_ref(), p.c1.as_ref(), p.d12.as_ref())? {
        return Err(SynthError::P12ImaginaryAxisZero { zero: z, frequency: z.im.abs() });
    }
    if let Some(z) = axis_zero(p.a.as_ref(), p.b1.as_ref(), p.c2.as_ref(), p.d21.as_ref())? {
        return Err(SynthError::P21ImaginaryAxisZero { zero: z, frequency: z.im.abs() });
    }
    Ok(())
}

/// A plant scaled to `D12 = [0; I]`, `D21 = [0 I]`, with the transformations back.
#[derive(Debug, Clone)]
pub(crate) struct Normalized {
    /// The scaled blocks (`d22` is the scaled `D22`, not yet removed).
    pub(crate) parts: Parts,
    /// `u = T_u ũ` (`m2×m2`).
    pub(crate) tu: Mat<f64>,
    /// `ỹ = T_y y` (`p2×p2`).
    pub(crate) ty: Mat<f64>,
    /// `σ_min/σ_max` of `D12` (SB10FD `RCOND(1)`).
    pub(crate) rcond_tu: f64,
    /// `σ_min/σ_max` of `D21` (SB10FD `RCOND(2)`).
    pub(crate) rcond_ty: f64,
}

fn svd_err(what: &'static str) -> SynthError {
    SynthError::Linalg(linalg::LinalgError::NoConvergence { what, iterations: 0 })
}

/// Checks the ranks of `D12`, `D21` and scales the plant (see the module documentation).
pub(crate) fn normalize(p: &Parts) -> Result<Normalized> {
    let (n, m1, m2, p1, p2) = (p.n(), p.m1(), p.m2(), p.p1(), p.p2());
    // D12 = U Σ Vᵀ, p1×m2, needs rank m2.
    let s12 = p.d12.svd().map_err(|_| svd_err("SVD of D12"))?;
    let sv12: Vec<f64> = (0..m2.min(p1)).map(|i| s12.S().column_vector()[i]).collect();
    let smax12 = sv12.first().copied().unwrap_or(0.0);
    let tol12 = tol::D_RANK * smax12;
    let rank12 = sv12.iter().filter(|&&s| s > tol12 && s > 0.0).count();
    if rank12 < m2 {
        return Err(SynthError::D12RankDeficient {
            rank: rank12,
            rows: p1,
            cols: m2,
            sigma_min: sv12.last().copied().unwrap_or(0.0),
            tol: tol12,
        });
    }
    // D21 = U Σ Vᵀ, p2×m1, needs rank p2.
    let s21 = p.d21.svd().map_err(|_| svd_err("SVD of D21"))?;
    let sv21: Vec<f64> = (0..p2.min(m1)).map(|i| s21.S().column_vector()[i]).collect();
    let smax21 = sv21.first().copied().unwrap_or(0.0);
    let tol21 = tol::D_RANK * smax21;
    let rank21 = sv21.iter().filter(|&&s| s > tol21 && s > 0.0).count();
    if rank21 < p2 {
        return Err(SynthError::D21RankDeficient {
            rank: rank21,
            rows: p2,
            cols: m1,
            sigma_min: sv21.last().copied().unwrap_or(0.0),
            tol: tol21,
        });
    }
    // z̃ = U'ᵀ z with U' = [U(:, m2..p1), U(:, 0..m2)].
    let u12 = s12.U();
    let uz =
        Mat::from_fn(
            p1,
            p1,
            |i, j| if j < p1 - m2 { u12[(i, m2 + j)] } else { u12[(i, j - (p1 - m2))] },
        );
    let tu = Mat::from_fn(m2, m2, |i, j| s12.V()[(i, j)] / sv12[j]);
    // w = V' w̃ with V' = [V(:, p2..m1), V(:, 0..p2)].
    let v21 = s21.V();
    let vw =
        Mat::from_fn(
            m1,
            m1,
            |i, j| if j < m1 - p2 { v21[(i, p2 + j)] } else { v21[(i, j - (m1 - p2))] },
        );
    let ty = Mat::from_fn(p2, p2, |i, j| s21.U()[(j, i)] / sv21[i]);
    let mut d12 = Mat::<f64>::zeros(p1, m2);
    for i in 0..m2 {
        d12[(p1 - m2 + i, i)] = 1.0;
    }
    let mut d21 = Mat::<f64>::zeros(p2, m1);
    for i in 0..p2 {
        d21[(i, m1 - p2 + i)] = 1.0;
    }
    let parts = Parts {
        a: p.a.clone(),
        b1: &p.b1 * &vw,
        b2: &p.b2 * &tu,
        c1: uz.transpose() * &p.c1,
        c2: &ty * &p.c2,
        d11: uz.transpose() * &p.d11 * &vw,
        d12,
        d21,
        d22: &ty * &p.d22 * &tu,
    };
    debug_assert_eq!(parts.n(), n);
    let rcond = |sv: &[f64]| match (sv.first(), sv.last()) {
        (Some(&a), Some(&b)) if a > 0.0 => b / a,
        _ => 1.0,
    };
    Ok(Normalized { parts, tu, ty, rcond_tu: rcond(&sv12), rcond_ty: rcond(&sv21) })
}

/// A controller `(Ak, Bk, Ck, Dk)` as four matrices.
#[derive(Debug, Clone)]
pub(crate) struct Controller {
    pub(crate) a: Mat<f64>,
    pub(crate) b: Mat<f64>,
    pub(crate) c: Mat<f64>,
    pub(crate) d: Mat<f64>,
}

impl Controller {
    /// `K = T_u K̃ T_y`: the controller of the original plant from one of the scaled plant.
    pub(crate) fn unscale(self, tu: MatRef<'_, f64>, ty: MatRef<'_, f64>) -> Controller {
        Controller { a: self.a, b: &self.b * ty, c: tu * &self.c, d: tu * &self.d * ty }
    }

    /// Loop shift back for `D22 ≠ 0`: `K0` was designed for `y₀ = y − D22 u`; the controller
    /// acting on `y` is `u = (I + D_K0 D22)⁻¹ (C_K0 x_K + D_K0 y)`,
    /// `ẋ_K = A_K0 x_K + B_K0 (y − D22 u)`.
    pub(crate) fn shift_d22(self, d22: MatRef<'_, f64>) -> Result<Controller> {
        if frob(d22) == 0.0 {
            return Ok(self);
        }
        let m2 = self.d.nrows();
        let mut e = &self.d * d22;
        for i in 0..m2 {
            e[(i, i)] += 1.0;
        }
        let rcond = linalg::cond::rcond1(e.as_ref())?;
        if rcond <= tol::SINGULAR_RCOND * (m2 as f64) * tol::EPS {
            return Err(SynthError::IllPosedLoop { rcond });
        }
        let lu = e.partial_piv_lu();
        use faer::linalg::solvers::Solve;
        let mc = lu.solve(&self.c); // M C_K
        let md = lu.solve(&self.d); // M D_K
        let a = &self.a - &self.b * d22 * &mc;
        let mut ib = -(d22 * &md);
        for i in 0..ib.nrows() {
            ib[(i, i)] += 1.0;
        }
        let b = &self.b * &ib;
        Ok(Controller { a, b, c: mc, d: md })
    }

    pub(crate) fn into_ss(self) -> Result<Ss> {
        Ok(Ss::new(self.a, self.b, self.c, self.d)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;
    use testkit::strategies::{random_mat, rng};

    fn plant(seed: u64, n: usize, m1: usize, m2: usize, p1: usize, p2: usize) -> Ss {
        let mut r = rng(seed);
        let a = testkit::strategies::random_stable(&mut r, n);
        let b = random_mat(&mut r, n, m1 + m2);
        let c = random_mat(&mut r, p1 + p2, n);
        let d = random_mat(&mut r, p1 + p2, m1 + m2);
        Ss::new(a, b, c, d).unwrap()
    }

    #[test]
    fn normalisation_gives_identity_blocks_and_preserves_loops() {
        let g = plant(3, 4, 3, 2, 3, 2);
        let prob = SynthProblem { plant: &g, nmeas: 2, ncon: 2 };
        let parts = partition(&prob).unwrap();
        let nz = normalize(&parts).unwrap();
        let q = &nz.parts;
        let mut e12 = Mat::<f64>::zeros(3, 2);
        e12[(1, 0)] = 1.0;
        e12[(2, 1)] = 1.0;
        testkit::assert_mat_close(q.d12.as_ref(), e12.as_ref(), 0.0, 0.0);
        // Scaled D12 really is U'ᵀ D12 T_u = [0; I] (check through the transformation).
        let d22_back = nz.ty.as_ref() * &parts.d22 * &nz.tu;
        testkit::assert_mat_close(q.d22.as_ref(), d22_back.as_ref(), 1e-14, 1e-12);
        // Orthogonal changes keep ‖C1‖_F and ‖B1‖_F.
        assert!((frob(q.c1.as_ref()) - frob(parts.c1.as_ref())).abs() < 1e-12);
        assert!((frob(q.b1.as_ref()) - frob(parts.b1.as_ref())).abs() < 1e-12);
        assert!(nz.rcond_tu > 0.0 && nz.rcond_tu <= 1.0);
    }

    #[test]
    fn rank_deficient_d12_and_d21_are_reported() {
        let a = mat![[-1.0]];
        let b = mat![[1.0, 1.0]];
        let c = mat![[1.0], [1.0]];
        let d0 = mat![[0.0, 0.0], [1.0, 0.0]];
        let g = Ss::new(a.clone(), b.clone(), c.clone(), d0).unwrap();
        let parts = partition(&SynthProblem { plant: &g, nmeas: 1, ncon: 1 }).unwrap();
        let e = normalize(&parts).unwrap_err();
        assert!(matches!(e, SynthError::D12RankDeficient { rank: 0, cols: 1, .. }), "{e}");
        assert!(e.to_string().contains("control-effort weight"));
        let d1 = mat![[0.0, 1.0], [0.0, 0.0]];
        let g = Ss::new(a, b, c, d1).unwrap();
        let parts = partition(&SynthProblem { plant: &g, nmeas: 1, ncon: 1 }).unwrap();
        let e = normalize(&parts).unwrap_err();
        assert!(matches!(e, SynthError::D21RankDeficient { rank: 0, rows: 1, .. }), "{e}");
    }

    #[test]
    fn bad_partitions_are_rejected() {
        let g = plant(1, 2, 1, 1, 1, 1);
        for (nmeas, ncon) in [(0, 1), (1, 0), (2, 1), (1, 2), (5, 5)] {
            let e = partition(&SynthProblem { plant: &g, nmeas, ncon }).unwrap_err();
            assert!(matches!(e, SynthError::Partition { .. }), "{e}");
        }
        let gd = g.clone().with_time_domain(Time::Discrete { ts: 0.1 }).unwrap();
        let e = partition(&SynthProblem { plant: &gd, nmeas: 1, ncon: 1 }).unwrap_err();
        assert!(matches!(e, SynthError::DiscreteTime { .. }));
    }

    #[test]
    fn unstabilizable_undetectable_and_axis_zeros_are_reported() {
        // Unstable mode at +1 not reached by u.
        let a = mat![[1.0, 0.0], [0.0, -1.0]];
        let b = mat![[1.0, 0.0], [0.0, 1.0]];
        let c = mat![[1.0, 1.0], [1.0, 1.0]];
        let d = mat![[0.0, 1.0], [1.0, 0.0]];
        let g = Ss::new(a, b, c, d).unwrap();
        let parts = partition(&SynthProblem { plant: &g, nmeas: 1, ncon: 1 }).unwrap();
        let e = check_stabilizable_detectable(&parts).unwrap_err();
        assert!(
            matches!(e, SynthError::NotStabilizable { ref modes } if (modes[0].re - 1.0).abs() < 1e-12)
        );
        // Unstable mode at +1 invisible to y.
        let a = mat![[1.0, 0.0], [0.0, -1.0]];
        let b = mat![[1.0, 1.0], [1.0, 1.0]];
        let c = mat![[1.0, 1.0], [0.0, 1.0]];
        let g = Ss::new(a, b, c, mat![[0.0, 1.0], [1.0, 0.0]]).unwrap();
        let parts = partition(&SynthProblem { plant: &g, nmeas: 1, ncon: 1 }).unwrap();
        let e = check_stabilizable_detectable(&parts).unwrap_err();
        assert!(matches!(e, SynthError::NotDetectable { .. }), "{e}");
        // P12 = (s² + 4)/(s+1)² has zeros at ±2j: A companion of (s+1)², B2 = e2,
        // C1 = [4 − 1, 0 − 2] and D12 = 1 give (s² + 4)/(s² + 2s + 1).
        let a = mat![[0.0, 1.0], [-1.0, -2.0]];
        let b = mat![[1.0, 0.0], [1.0, 1.0]];
        let c = mat![[3.0, -2.0], [1.0, 0.0]];
        let g = Ss::new(a, b, c, mat![[0.0, 1.0], [1.0, 0.0]]).unwrap();
        let parts = partition(&SynthProblem { plant: &g, nmeas: 1, ncon: 1 }).unwrap();
        let e = check_axis_zeros(&parts).unwrap_err();
        match e {
            SynthError::P12ImaginaryAxisZero { frequency, .. } => {
                assert!((frequency - 2.0).abs() < 1e-8, "{frequency}")
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn d22_shift_reproduces_the_loop() {
        // Closing u = K y around y = y0 + D22 u equals closing K0 around y0.
        let mut r = rng(7);
        let k0 = Controller {
            a: testkit::strategies::random_stable(&mut r, 3),
            b: random_mat(&mut r, 3, 2),
            c: random_mat(&mut r, 2, 3),
            d: random_mat(&mut r, 2, 2),
        };
        let d22 = random_mat(&mut r, 2, 2) * 0.3;
        let k = k0.clone().shift_d22(d22.as_ref()).unwrap().into_ss().unwrap();
        // u = K y with y = y0 + D22 u gives u = K(I − D22 K)⁻¹ y0: positive feedback of D22.
        let back = statespace::interconnect::feedback(
            &k,
            &Ss::gain(d22.clone()),
            statespace::interconnect::FeedbackSign::Positive,
        )
        .unwrap();
        let k0 = k0.into_ss().unwrap();
        let s = c64::new(0.3, 1.7);
        let h1 = statespace::freq::evalfr(&back, s).unwrap();
        let h0 = statespace::freq::evalfr(&k0, s).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                assert!((h1[(i, j)] - h0[(i, j)]).norm() < 1e-10);
            }
        }
    }
}
