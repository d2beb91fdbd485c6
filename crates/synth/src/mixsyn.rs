//! Mixed-sensitivity design helpers: the weighted plant `augw` and the loop functions
//! `loopsens`.
//!
//! `augw(G, W1, W2, W3)` (MATLAB semantics) builds
//! $$ P = \begin{bmatrix} W_1 & -W_1 G \\ 0 & W_2 \\ 0 & W_3 G \\ I & -G \end{bmatrix},
//!    \qquad \begin{bmatrix} z_1 \\ z_2 \\ z_3 \\ e \end{bmatrix}
//!    = P \begin{bmatrix} w \\ u \end{bmatrix}, $$
//! i.e. `e = w − G u` (`w` is the reference, `y = G u`), `z1 = W1 e`, `z2 = W2 u`,
//! `z3 = W3 y`; closing `u = K e` gives `F_l(P, K) = [W1 S; W2 K S; W3 T]` with
//! `S = (I + GK)⁻¹`, `T = GK(I + GK)⁻¹`.
//!
//! Reference: MathWorks Robust Control Toolbox `augw`, `loopsens`; S. Skogestad,
//! I. Postlethwaite, *Multivariable Feedback Control* (2005), §3.8 (mixed sensitivity) and
//! §4.7 (the loop transfer functions). The realization of `augw` has the state
//! `(x_G, x_W1, x_W2, x_W3)`.

use faer::{Mat, MatRef};
use statespace::Ss;
use statespace::interconnect::{FeedbackSign, feedback, series};

use crate::error::{Result, SynthError};

fn check_continuous(what: &'static str, s: &Ss) -> Result<()> {
    if s.time().is_discrete() {
        return Err(SynthError::DiscreteTime { what, time: s.time().to_string() });
    }
    Ok(())
}

fn dim_err(what: &'static str, detail: String) -> SynthError {
    SynthError::InvalidArgument { what, detail }
}

/// Writes `m` into `dst` at `(r, c)`.
fn put(dst: &mut Mat<f64>, r: usize, c: usize, m: MatRef<'_, f64>) {
    for j in 0..m.ncols() {
        for i in 0..m.nrows() {
            dst[(r + i, c + j)] += m[(i, j)];
        }
    }
}

/// The augmented plant of mixed-sensitivity design (MATLAB `augw(g, w1, w2, w3)`): inputs
/// `[w; u]`, outputs `[z1; z2; z3; e]` with `e = w − G u`, `z1 = W1 e`, `z2 = W2 u`,
/// `z3 = W3 G u` (module documentation). A missing weight (`None`) removes its outputs.
///
/// # Arguments
///
/// `g` — `p×m` plant; `w1` — weight with `p` inputs (on `S`); `w2` — weight with `m` inputs (on
/// `KS`); `w3` — weight with `p` inputs (on `T`). All continuous time.
///
/// # Errors
///
/// [`SynthError::InvalidArgument`] when a weight has the wrong number of inputs or all three
/// are missing; [`SynthError::DiscreteTime`] for a discrete model.
///
/// # Example
///
/// ```
/// use faer::mat;
/// use statespace::Ss;
/// let g = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]])?;
/// let w1 = synth::makeweight(100.0, 1.0, 0.5, 1)?;
/// let w2 = Ss::gain(mat![[0.1]]);
/// let p = synth::augw(&g, Some(&w1), Some(&w2), None)?;
/// assert_eq!((p.noutputs(), p.ninputs(), p.nstates()), (3, 2, 2));
/// # Ok::<(), synth::SynthError>(())
/// ```
pub fn augw(g: &Ss, w1: Option<&Ss>, w2: Option<&Ss>, w3: Option<&Ss>) -> Result<Ss> {
    check_continuous("g", g)?;
    let (p, m) = (g.noutputs(), g.ninputs());
    for (what, w, need) in [("w1", w1, p), ("w2", w2, m), ("w3", w3, p)] {
        if let Some(w) = w {
            check_continuous(what, w)?;
            if w.ninputs() != need {
                return Err(dim_err(
                    what,
                    format!("must have {need} inputs (G is {p}×{m}) but has {}", w.ninputs()),
                ));
            }
        }
    }
    if w1.is_none() && w2.is_none() && w3.is_none() {
        return Err(dim_err("w1/w2/w3", "at least one weight is needed".into()));
    }
    let empty = Ss::gain(Mat::zeros(0, 0));
    let (w1s, w2s, w3s) = (w1.unwrap_or(&empty), w2.unwrap_or(&empty), w3.unwrap_or(&empty));
    let (ng, n1, n2, n3) = (g.nstates(), w1s.nstates(), w2s.nstates(), w3s.nstates());
    let (q1, q2, q3) = (w1s.noutputs(), w2s.noutputs(), w3s.noutputs());
    let n = ng + n1 + n2 + n3;
    let (o1, o2, o3) = (ng, ng + n1, ng + n1 + n2);
    let (ag, bg, cg, dg) = (g.a(), g.b(), g.c(), g.d());
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, p + m);
    let mut c = Mat::<f64>::zeros(q1 + q2 + q3 + p, n);
    let mut d = Mat::<f64>::zeros(q1 + q2 + q3 + p, p + m);
    // G: ẋg = Ag xg + Bg u.
    put(&mut a, 0, 0, ag);
    put(&mut b, 0, p, bg);
    // e = w − Cg xg − Dg u.
    let (re, rz2, rz3) = (q1 + q2 + q3, q1, q1 + q2);
    put(&mut c, re, 0, (-cg).as_ref());
    put(&mut d, re, 0, Mat::<f64>::identity(p, p).as_ref());
    put(&mut d, re, p, (-dg).as_ref());
    if let Some(w) = w1 {
        // ẋ1 = A1 x1 + B1 e, z1 = C1 x1 + D1 e.
        put(&mut a, o1, o1, w.a());
        put(&mut a, o1, 0, (-(w.b() * cg)).as_ref());
        put(&mut b, o1, 0, w.b());
        put(&mut b, o1, p, (-(w.b() * dg)).as_ref());
        put(&mut c, 0, o1, w.c());
        put(&mut c, 0, 0, (-(w.d() * cg)).as_ref());
        put(&mut d, 0, 0, w.d());
        put(&mut d, 0, p, (-(w.d() * dg)).as_ref());
    }
    if let Some(w) = w2 {
        // ẋ2 = A2 x2 + B2 u, z2 = C2 x2 + D2 u.
        put(&mut a, o2, o2, w.a());
        put(&mut b, o2, p, w.b());
        put(&mut c, rz2, o2, w.c());
        put(&mut d, rz2, p, w.d());
    }
    if let Some(w) = w3 {
        // ẋ3 = A3 x3 + B3 y, z3 = C3 x3 + D3 y, y = Cg xg + Dg u.
        put(&mut a, o3, o3, w.a());
        put(&mut a, o3, 0, (w.b() * cg).as_ref());
        put(&mut b, o3, p, (w.b() * dg).as_ref());
        put(&mut c, rz3, o3, w.c());
        put(&mut c, rz3, 0, (w.d() * cg).as_ref());
        put(&mut d, rz3, p, (w.d() * dg).as_ref());
    }
    let inputs: Vec<String> =
        (1..=p).map(|i| format!("w{i}")).chain((1..=m).map(|i| format!("u{i}"))).collect();
    let outputs: Vec<String> = (1..=q1)
        .map(|i| format!("z1_{i}"))
        .chain((1..=q2).map(|i| format!("z2_{i}")))
        .chain((1..=q3).map(|i| format!("z3_{i}")))
        .chain((1..=p).map(|i| format!("e{i}")))
        .collect();
    Ok(Ss::new(a, b, c, d)?.with_input_names(inputs)?.with_output_names(outputs)?)
}

/// The transfer functions of the negative-feedback loop `u = −K y`, `y = P u` (MATLAB
/// `loopsens(P, C)`).
#[derive(Debug, Clone)]
pub struct LoopSens {
    /// Input sensitivity `Si = (I + K P)⁻¹`.
    pub si: Ss,
    /// Input complementary sensitivity `Ti = K P (I + K P)⁻¹`.
    pub ti: Ss,
    /// Input loop transfer `Li = K P`.
    pub li: Ss,
    /// Output sensitivity `So = (I + P K)⁻¹`.
    pub so: Ss,
    /// Output complementary sensitivity `To = P K (I + P K)⁻¹`.
    pub to: Ss,
    /// Output loop transfer `L = Lo = P K`.
    pub l: Ss,
    /// `P Si = P (I + K P)⁻¹` (disturbance at the plant input to `y`).
    pub ps: Ss,
    /// `K So = K (I + P K)⁻¹` (reference/noise to `u`).
    pub ks: Ss,
    /// `true` if the closed loop is internally stable (all poles of the loop's closed-loop
    /// realization in the open left half plane).
    pub stable: bool,
    /// Poles of the closed loop (of the realization of `[So, PSi; KSo, Si]`).
    pub poles: Vec<faer::c64>,
}

/// The sensitivity functions of the loop of plant `p` and controller `k` (negative feedback).
///
/// # Errors
///
/// [`SynthError::InvalidArgument`] when `k` is not `m×p` for a `p×m` plant;
/// [`SynthError::Ss`] when the loop is ill posed (`I + D_P D_K` singular).
///
/// # Example
///
/// ```
/// use faer::mat;
/// use statespace::Ss;
/// let p = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]])?; // 1/s
/// let ls = synth::loopsens(&p, &Ss::gain(mat![[2.0]]))?;
/// assert!(ls.stable); // S = s/(s + 2)
/// assert_eq!(ls.so.a()[(0, 0)], -2.0);
/// # Ok::<(), synth::SynthError>(())
/// ```
pub fn loopsens(p: &Ss, k: &Ss) -> Result<LoopSens> {
    if k.ninputs() != p.noutputs() || k.noutputs() != p.ninputs() {
        return Err(dim_err(
            "k",
            format!(
                "must be {}×{} (inputs of P × outputs of P) for a {}×{} plant, but is {}×{}",
                p.ninputs(),
                p.noutputs(),
                p.noutputs(),
                p.ninputs(),
                k.noutputs(),
                k.ninputs()
            ),
        ));
    }
    let (ny, nu) = (p.noutputs(), p.ninputs());
    let lo = series(k, p)?; // P K
    let li = series(p, k)?; // K P
    let iy = Ss::gain(Mat::identity(ny, ny));
    let iu = Ss::gain(Mat::identity(nu, nu));
    let so = feedback(&iy, &lo, FeedbackSign::Negative)?;
    let to = feedback(&lo, &iy, FeedbackSign::Negative)?;
    let si = feedback(&iu, &li, FeedbackSign::Negative)?;
    let ti = feedback(&li, &iu, FeedbackSign::Negative)?;
    let ps = feedback(p, k, FeedbackSign::Negative)?;
    let ks = feedback(k, p, FeedbackSign::Negative)?;
    // Internal stability: the closed loop of diag(P, K) has the poles of the four blocks.
    let cl = feedback(p, k, FeedbackSign::Negative)?;
    let poles = statespace::analysis::poles(&cl)?;
    let stable = statespace::analysis::is_stable(&cl)?;
    Ok(LoopSens { si, ti, li, so, to, l: lo, ps, ks, stable, poles })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::c64;
    use statespace::freq::evalfr;
    use statespace::interconnect::lft_lower;
    use testkit::strategies::{random_mat, random_stable, rng};

    fn close(a: &Mat<c64>, b: &Mat<c64>, tol: f64) {
        assert_eq!((a.nrows(), a.ncols()), (b.nrows(), b.ncols()));
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                assert!(
                    (a[(i, j)] - b[(i, j)]).norm() <= tol * (1.0 + b[(i, j)].norm()),
                    "({i},{j}): {} vs {}",
                    a[(i, j)],
                    b[(i, j)]
                );
            }
        }
    }

    fn rand_ss(seed: u64, n: usize, p: usize, m: usize) -> Ss {
        let mut r = rng(seed);
        Ss::new(
            random_stable(&mut r, n),
            random_mat(&mut r, n, m),
            random_mat(&mut r, p, n),
            random_mat(&mut r, p, m),
        )
        .unwrap()
    }

    #[test]
    fn augw_closed_loop_is_weighted_sensitivities() {
        let g = rand_ss(1, 3, 2, 2);
        let w1 = rand_ss(2, 2, 2, 2);
        let w2 = rand_ss(3, 1, 1, 2);
        let w3 = rand_ss(4, 1, 2, 2);
        let k = rand_ss(5, 2, 2, 2);
        let p = augw(&g, Some(&w1), Some(&w2), Some(&w3)).unwrap();
        assert_eq!((p.noutputs(), p.ninputs()), (2 + 1 + 2 + 2, 4));
        let cl = lft_lower(&p, &k, 2, 2).unwrap();
        let ls = loopsens(&g, &k).unwrap();
        let s = c64::new(0.2, 1.3);
        let h = evalfr(&cl, s).unwrap();
        let so = evalfr(&ls.so, s).unwrap();
        let kso = evalfr(&ls.ks, s).unwrap();
        let to = evalfr(&ls.to, s).unwrap();
        let hw1 = evalfr(&w1, s).unwrap();
        let hw2 = evalfr(&w2, s).unwrap();
        let hw3 = evalfr(&w3, s).unwrap();
        // u = K e with e = w − y: the closed loop from w is [W1 So; W2 K So; W3 To].
        close(&h.submatrix(0, 0, 2, 2).to_owned(), &(&hw1 * &so), 1e-10);
        close(&h.submatrix(2, 0, 1, 2).to_owned(), &(&hw2 * &kso), 1e-10);
        close(&h.submatrix(3, 0, 2, 2).to_owned(), &(&hw3 * &to), 1e-10);
    }

    #[test]
    fn loopsens_identities() {
        let g = rand_ss(11, 3, 2, 3);
        let k = rand_ss(12, 2, 3, 2);
        let ls = loopsens(&g, &k).unwrap();
        let s = c64::new(-0.1, 0.7);
        let so = evalfr(&ls.so, s).unwrap();
        let to = evalfr(&ls.to, s).unwrap();
        let si = evalfr(&ls.si, s).unwrap();
        let ti = evalfr(&ls.ti, s).unwrap();
        close(
            &(&so + &to),
            &Mat::<c64>::from_fn(2, 2, |i, j| c64::new(if i == j { 1.0 } else { 0.0 }, 0.0)),
            1e-10,
        );
        close(
            &(&si + &ti),
            &Mat::<c64>::from_fn(3, 3, |i, j| c64::new(if i == j { 1.0 } else { 0.0 }, 0.0)),
            1e-10,
        );
        let gp = evalfr(&g, s).unwrap();
        let kk = evalfr(&k, s).unwrap();
        close(&evalfr(&ls.ps, s).unwrap(), &(&gp * &si), 1e-10);
        close(&evalfr(&ls.ks, s).unwrap(), &(&kk * &so), 1e-10);
        close(&evalfr(&ls.l, s).unwrap(), &(&gp * &kk), 1e-10);
    }

    #[test]
    fn argument_errors() {
        let g = rand_ss(1, 2, 2, 1);
        let w = rand_ss(2, 1, 1, 1);
        assert!(matches!(
            augw(&g, Some(&w), None, None),
            Err(SynthError::InvalidArgument { what: "w1", .. })
        ));
        assert!(matches!(augw(&g, None, None, None), Err(SynthError::InvalidArgument { .. })));
        assert!(matches!(loopsens(&g, &w), Err(SynthError::InvalidArgument { what: "k", .. })));
    }
}
