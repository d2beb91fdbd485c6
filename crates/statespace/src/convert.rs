//! Conversions between transfer functions and state space.
//!
//! **tf → ss** realises each column `j` of `G(s)` in controller canonical form over the
//! column's common denominator `d_j(s) = sⁿ + a₁sⁿ⁻¹ + … + aₙ` (the product of the column's
//! distinct monic denominators, equal within [`DEN_MATCH`](crate::tol::DEN_MATCH) counting as
//! the same):
//! $$ A_j = \begin{bmatrix} -a_1 & \cdots & -a_{n-1} & -a_n \\ 1 & & & \\ & \ddots & & \\ & & 1 & 0 \end{bmatrix},\quad
//!    b_j = e_1,\quad c_{ij} = \text{coefficients of } n_{ij}(s) - D_{ij}\, d_j(s), $$
//! stacks the columns block-diagonally and removes what is not minimal with
//! [`minreal`](crate::minreal::minreal) (Kailath, *Linear Systems*, 1980, §2.1 and §6.4).
//! Before that, each entry's common zero/pole factors are cancelled on the roots
//! ([`Tf::minreal`], relative tolerance [`TF_CANCEL`](crate::tol::TF_CANCEL)): the orthogonal
//! staircase finds a cancellation in a canonical form of degree `n` only to about
//! `ε·(‖A‖/σ)^n` (the Krylov chain of the companion matrix), which for degree ≈ 10 and poles
//! spread over two decades is above its `√ε` rank tolerance, while the roots of the
//! balanced companion matrices are accurate to `O(ε)` relative for simple roots. The staircase
//! then only removes what the columns' shared denominators and the MIMO structure leave.
//!
//! **ss → tf** works entry by entry: the minimal realization `(A_r, b, c, d)` of
//! `(A, b_j, c_i, d_ij)`, then `den = det(sI − A_r)` from the eigenvalues of `A_r`, and
//! $$ \text{num}(s) = \frac{\det(sI - A_r + t\,b c) - \det(sI - A_r)}{t} + d\cdot\text{den}(s), $$
//! which follows from `det(sI − A + t·bc) = det(sI − A)·(1 + t·c(sI − A)⁻¹b)` for any `t ≠ 0`
//! (Varga & Sima, "Numerically stable algorithm for transfer function matrix evaluation",
//! Int. J. Control 33, 1981, use the same determinant identity). We take
//! `t = ‖A_r‖_F / (‖b‖·‖c‖)` so the rank-one update is as large as `A_r` itself: the two
//! characteristic polynomials then have comparable coefficients and their difference loses
//! the least to cancellation. Both are computed from eigenvalues (backward stable), so each
//! numerator coefficient is accurate to about `r·ε` times the coefficients of `∏(s + |λᵢ|)`
//! divided by `t`; this was preferred to the transmission-zero route, which needs a rank
//! decision on infinite generalized eigenvalues and a separate gain computation.

use crate::error::{Result, SsError};
use crate::minreal::minreal;
use crate::model::Ss;
use crate::poly::Poly;
use crate::tf::Tf;
use crate::tol::{DEN_MATCH, SS2TF_COEFF};
use faer::{Mat, c64};

/// Characteristic polynomial `det(sI − M)` from the eigenvalues of `M`, and the coefficient
/// scale `max_k |[∏(s + |λᵢ|)]_k|` of its rounding errors.
fn charpoly(m: &Mat<f64>) -> Result<(Poly, f64)> {
    let n = m.nrows();
    if n == 0 {
        return Ok((Poly::one(), 1.0));
    }
    let ev = m.eigenvalues().map_err(|_| SsError::NoConvergence {
        what: format!("eigenvalues of a {n}×{n} state matrix"),
    })?;
    let p = Poly::from_roots(&ev)?;
    let mags: Vec<c64> = ev.iter().map(|z| c64::new(-z.norm(), 0.0)).collect();
    let scale = Poly::from_roots(&mags)?.norm_inf();
    Ok((p, scale))
}

/// Two monic polynomials equal within [`DEN_MATCH`].
fn same_den(p: &Poly, q: &Poly) -> bool {
    if p.degree() != q.degree() {
        return false;
    }
    let tol = DEN_MATCH * p.norm_inf().max(q.norm_inf()).max(1.0);
    p.coeffs().iter().zip(q.coeffs()).all(|(a, b)| (a - b).abs() <= tol)
}

/// A state-space realization of a proper transfer matrix.
///
/// # Arguments
/// * `tf` — a proper `p×m` transfer matrix (continuous or discrete).
///
/// # Errors
/// * [`SsError::Improper`] for an entry with `deg num > deg den`.
/// * [`SsError::NoConvergence`] if a root computation or the final minimal realization fails.
///
/// # Method
/// Common zero/pole factors of each entry cancelled by [`Tf::minreal`] (default tolerance),
/// controller canonical form per column over the column's common denominator (module
/// documentation), then [`minreal`] with its default tolerance (which equilibrates the
/// realization first). The time domain and the signal names are kept.
///
/// # Numerical aspects
/// Canonical forms are poorly conditioned for high degrees (their entries are polynomial
/// coefficients); the realization is exact for the given coefficients up to rounding.
///
/// # Example
/// ```
/// use statespace::{convert::tf_to_ss, poly::Poly, tf::Tf};
/// let g = Tf::siso(Poly::constant(1.2), Poly::new(vec![1.0, 10.0, 0.0625])).unwrap();
/// let sys = tf_to_ss(&g).unwrap();
/// assert_eq!(sys.nstates(), 2);
/// ```
#[doc(alias = "tf2ss")]
pub fn tf_to_ss(tf: &Tf) -> Result<Ss> {
    let (p, m) = (tf.noutputs(), tf.ninputs());
    for (i, j, n, d) in tf.entries() {
        if !n.is_zero() && n.degree() > d.degree() {
            return Err(SsError::Improper {
                row: i,
                col: j,
                num_degree: n.degree(),
                den_degree: d.degree(),
            });
        }
    }
    // Common zero/pole factors of an entry are cancelled on its roots first: the staircase
    // would have to find them in a canonical form whose Krylov chain amplifies rounding by
    // (‖A‖/σ)^k, while the roots of the (balanced) companion matrices are accurate.
    let reduced = tf.minreal(0.0)?.tf;
    let tf = &reduced;
    // Per column: (A_j, C_j (p×n_j), D column).
    let mut blocks: Vec<(Mat<f64>, Mat<f64>)> = Vec::with_capacity(m);
    let mut d = Mat::<f64>::zeros(p, m);
    for j in 0..m {
        // Distinct monic denominators of the nonzero entries of this column.
        let mut distinct: Vec<Poly> = Vec::new();
        let mut which = vec![usize::MAX; p];
        for i in 0..p {
            let (n, den) = (tf.num(i, j)?, tf.den(i, j)?);
            if n.is_zero() {
                continue;
            }
            let Some(md) = den.monic() else {
                return Err(SsError::ZeroDenominator { row: i, col: j });
            };
            which[i] = match distinct.iter().position(|q| same_den(q, &md)) {
                Some(k) => k,
                None => {
                    distinct.push(md);
                    distinct.len() - 1
                }
            };
        }
        let common = distinct.iter().fold(Poly::one(), |acc, q| &acc * q);
        let nj = common.degree();
        let dc = common.coeffs_padded(nj + 1);
        let mut c = Mat::<f64>::zeros(p, nj);
        for i in 0..p {
            if which[i] == usize::MAX {
                continue;
            }
            let (n, den) = (tf.num(i, j)?, tf.den(i, j)?);
            // n/den = n·(common/den_i)/common with den = lead·den_i.
            let cof = distinct
                .iter()
                .enumerate()
                .filter(|(k, _)| *k != which[i])
                .fold(Poly::one(), |acc, (_, q)| &acc * q);
            let full = (n * &cof).scale(1.0 / den.leading());
            let fc = full.coeffs_padded(nj + 1);
            let dij = fc[0];
            d[(i, j)] = dij;
            for k in 1..=nj {
                c[(i, k - 1)] = fc[k] - dij * dc[k];
            }
        }
        let mut a = Mat::<f64>::zeros(nj, nj);
        for k in 0..nj {
            a[(0, k)] = -dc[k + 1];
            if k + 1 < nj {
                a[(k + 1, k)] = 1.0;
            }
        }
        blocks.push((a, c));
    }
    let n: usize = blocks.iter().map(|(a, _)| a.nrows()).sum();
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, m);
    let mut c = Mat::<f64>::zeros(p, n);
    let mut off = 0;
    for (j, (aj, cj)) in blocks.iter().enumerate() {
        let nj = aj.nrows();
        a.as_mut().submatrix_mut(off, off, nj, nj).copy_from(aj);
        if nj > 0 {
            b[(off, j)] = 1.0;
        }
        c.as_mut().submatrix_mut(0, off, p, nj).copy_from(cj);
        off += nj;
    }
    let sys = Ss::with_time(a, b, c, d, tf.time())?
        .with_input_names(tf.input_names().iter().cloned())?
        .with_output_names(tf.output_names().iter().cloned())?;
    Ok(minreal(&sys, 0.0)?.system)
}

/// The transfer matrix of a state-space model, `G(s) = C(sI − A)⁻¹B + D`.
///
/// # Arguments
/// * `sys` — any model; the time domain and signal names are kept.
///
/// # Errors
/// [`SsError::NoConvergence`] if an SVD or eigenvalue computation fails.
///
/// # Method
/// Per entry: minimal realization of `(A, b_j, c_i, d_ij)` ([`minreal`]), denominator from its
/// eigenvalues, numerator by the scaled determinant identity (module documentation). Each
/// entry therefore comes out coprime (up to the rank tolerance) with a monic denominator.
///
/// # Numerical aspects
/// Leading numerator coefficients below
/// [`SS2TF_COEFF`](crate::tol::SS2TF_COEFF)`·r·max_k|[∏(s + |λᵢ|)]_k| / t` are rounding noise and
/// are dropped, so the relative degree is not underestimated.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::{Ss, convert::ss_to_tf};
/// let sys = Ss::new(mat![[-1.0]], mat![[2.0]], mat![[3.0]], mat![[1.0]]).unwrap();
/// let g = ss_to_tf(&sys).unwrap();
/// assert_eq!(g.to_string(), "(s + 7) / (s + 1)");
/// ```
#[doc(alias = "ss2tf")]
pub fn ss_to_tf(sys: &Ss) -> Result<Tf> {
    let (p, m) = (sys.noutputs(), sys.ninputs());
    let mut entries = Vec::with_capacity(p);
    for i in 0..p {
        let mut row = Vec::with_capacity(m);
        for j in 0..m {
            let siso = Ss::with_time(
                sys.a().to_owned(),
                sys.b().subcols(j, 1).to_owned(),
                sys.c().subrows(i, 1).to_owned(),
                sys.d().submatrix(i, j, 1, 1).to_owned(),
                sys.time(),
            )?;
            row.push(siso_tf(&minreal(&siso, 0.0)?.system)?);
        }
        entries.push(row);
    }
    Tf::from_parts(entries, m, sys.time(), sys.input_names().to_vec(), sys.output_names().to_vec())
}

/// `(num, den)` of a SISO minimal realization.
fn siso_tf(sys: &Ss) -> Result<(Poly, Poly)> {
    let d = sys.d()[(0, 0)];
    let r = sys.nstates();
    if r == 0 {
        return Ok((Poly::constant(d), Poly::one()));
    }
    let a = sys.a().to_owned();
    let (b, c) = (sys.b(), sys.c());
    let (den, s0) = charpoly(&a)?;
    let gain = b.norm_l2() * c.norm_l2();
    if gain == 0.0 {
        return Ok((den.scale(d), den));
    }
    let na = a.norm_l2();
    let t = if na > 0.0 { na / gain } else { 1.0 / gain };
    let updated = &a - (b * c) * t;
    let (pu, s1) = charpoly(&updated)?;
    let (cu, cd) = (pu.coeffs_padded(r + 1), den.coeffs_padded(r + 1));
    // Both are monic of degree r: the sⁿ terms cancel exactly.
    let mut nsp: Vec<f64> = (1..=r).map(|k| (cu[k] - cd[k]) / t).collect();
    let noise = SS2TF_COEFF * r as f64 * s0.max(s1) / t;
    let first = nsp.iter().position(|x| x.abs() > noise).unwrap_or(nsp.len());
    nsp.drain(..first);
    let num = &Poly::new(nsp) + &den.scale(d);
    Ok((num, den))
}

impl TryFrom<&Tf> for Ss {
    type Error = SsError;
    /// [`tf_to_ss`].
    fn try_from(tf: &Tf) -> Result<Ss> {
        tf_to_ss(tf)
    }
}

impl TryFrom<&Ss> for Tf {
    type Error = SsError;
    /// [`ss_to_tf`].
    fn try_from(sys: &Ss) -> Result<Tf> {
        ss_to_tf(sys)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minreal::tests::{freq, max_abs, max_diff};
    use crate::model::Time;
    use proptest::prelude::*;
    use rand::Rng;
    use testkit::strategies::{random_mat, random_stable, rng};

    fn p(c: &[f64]) -> Poly {
        Poly::new(c.to_vec())
    }

    fn sorted(mut v: Vec<c64>) -> Vec<c64> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    /// A random monic stable denominator of degree k whose roots stay at least 0.05 away from
    /// every root in `used` (so a random transfer matrix has no near pole cancellations).
    fn random_den(g: &mut impl Rng, k: usize, used: &mut Vec<c64>) -> Poly {
        let mut roots = Vec::new();
        while roots.len() < k {
            let pair = k - roots.len() >= 2 && g.random_bool(0.5);
            let r = if pair {
                c64::new(-g.random_range(0.2..3.0), g.random_range(0.3..3.0))
            } else {
                c64::new(-g.random_range(0.2..4.0), 0.0)
            };
            if used.iter().any(|u| (u - r).norm() < 0.05 || (u.conj() - r).norm() < 0.05) {
                continue;
            }
            used.push(r);
            roots.push(r);
            if pair {
                roots.push(r.conj());
            }
        }
        Poly::from_roots(&roots).unwrap_or_else(|_| Poly::one())
    }

    fn random_num(g: &mut impl Rng, deg: usize) -> Poly {
        Poly::new((0..=deg).map(|_| g.random_range(-2.0..2.0)).collect())
    }

    fn random_tf(seed: u64, p: usize, m: usize) -> Tf {
        let mut g = rng(seed);
        let mut used = Vec::new();
        let entries = (0..p)
            .map(|_| {
                (0..m)
                    .map(|_| {
                        let k = g.random_range(1..4);
                        let nd = g.random_range(0..=k);
                        let den = random_den(&mut g, k, &mut used);
                        // Keep the numerator away from zero at the poles (no near cancellation).
                        let poles = den.roots().unwrap_or_default();
                        let mut num = random_num(&mut g, nd);
                        while poles.iter().any(|&r| num.eval(r).norm() < 0.05) {
                            num = random_num(&mut g, nd);
                        }
                        (num, den)
                    })
                    .collect()
            })
            .collect();
        Tf::new(entries).unwrap()
    }

    fn tf_close(g: &Tf, h: &Tf, s: c64, tol: f64) -> bool {
        let (x, y) = (g.eval(s), h.eval(s));
        max_diff(&x, &y) <= tol * (1.0 + max_abs(&y))
    }

    #[test]
    fn joint_one_realization() {
        let g = Tf::siso(p(&[1.2]), p(&[1.0, 10.0, 0.0625])).unwrap();
        let sys = Ss::try_from(&g).unwrap();
        assert_eq!(sys.nstates(), 2);
        let ev = sorted(sys.a().to_owned().eigenvalues().unwrap());
        let disc = (25.0_f64 - 0.0625).sqrt();
        assert!((ev[0].re + 5.0 + disc).abs() < 1e-12);
        assert!((ev[1].re + 5.0 - disc).abs() < 1e-12);
        let back = Tf::try_from(&sys).unwrap();
        assert_eq!(back.num(0, 0).unwrap().degree(), 0);
        assert!((back.num(0, 0).unwrap().coeffs()[0] - 1.2).abs() < 1e-12);
        assert!((back.den(0, 0).unwrap().coeffs()[2] - 0.0625).abs() < 1e-13);
    }

    #[test]
    fn improper_is_an_error() {
        let g =
            Tf::new(vec![vec![(p(&[1.0]), p(&[1.0, 1.0])), (p(&[1.0, 0.0, 1.0]), p(&[1.0, 2.0]))]])
                .unwrap();
        assert_eq!(
            tf_to_ss(&g),
            Err(SsError::Improper { row: 0, col: 1, num_degree: 2, den_degree: 1 })
        );
        assert!(Ss::try_from(&Tf::s()).is_err());
    }

    #[test]
    fn static_gains_and_empty_systems() {
        let g = Tf::gain(faer::mat![[1.0, 2.0], [3.0, 4.0]].as_ref()).unwrap();
        let sys = tf_to_ss(&g).unwrap();
        assert_eq!(sys.nstates(), 0);
        assert_eq!(sys.d()[(1, 0)], 3.0);
        let empty = Ss::gain(Mat::zeros(0, 3));
        let t = ss_to_tf(&empty).unwrap();
        assert_eq!((t.noutputs(), t.ninputs()), (0, 3));
        let zero_col = Tf::new(vec![vec![(Poly::zero(), p(&[1.0, 1.0]))]]).unwrap();
        assert_eq!(tf_to_ss(&zero_col).unwrap().nstates(), 0);
    }

    #[test]
    fn names_and_time_survive_both_ways() {
        let g = Tf::siso(p(&[1.0, 0.5]), p(&[1.0, -0.3, 0.02]))
            .unwrap()
            .with_time_domain(Time::Discrete { ts: 0.01 })
            .unwrap()
            .with_input_names(["torque"])
            .unwrap()
            .with_output_names(["speed"])
            .unwrap();
        let sys = tf_to_ss(&g).unwrap();
        assert_eq!(sys.time(), Time::Discrete { ts: 0.01 });
        assert_eq!(sys.input_names(), &["torque".to_string()]);
        let back = ss_to_tf(&sys).unwrap();
        assert_eq!(back.output_names(), &["speed".to_string()]);
        assert_eq!(back.time(), Time::Discrete { ts: 0.01 });
        let z = c64::new(0.3, 0.8);
        assert!(tf_close(&back, &g, z, 1e-12));
    }

    #[test]
    fn relative_degree_is_kept() {
        // 1 / (s + 1)^3 has relative degree 3: the numerator must stay a constant.
        let g = Tf::siso(p(&[1.0]), p(&[1.0, 3.0, 3.0, 1.0])).unwrap();
        let back = ss_to_tf(&tf_to_ss(&g).unwrap()).unwrap();
        assert_eq!(back.num(0, 0).unwrap().degree(), 0);
        assert_eq!(back.den(0, 0).unwrap().degree(), 3);
    }

    #[test]
    fn shared_column_denominator_gives_minimal_order() {
        // Both entries of the column share (s + 1)(s + 2): order 2, not 4.
        let den = p(&[1.0, 3.0, 2.0]);
        let g =
            Tf::new(vec![vec![(p(&[1.0]), den.clone())], vec![(p(&[1.0, 0.0]), den.scale(2.0))]])
                .unwrap();
        let sys = tf_to_ss(&g).unwrap();
        assert_eq!(sys.nstates(), 2);
        let s = c64::new(0.2, 1.1);
        let h = freq(&sys, s);
        let e = g.eval(s);
        assert!(max_diff(&h, &e) < 1e-13);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(40))]

        #[test]
        fn tf_ss_tf_round_trip(seed in any::<u64>(), pp in 1usize..3, mm in 1usize..3) {
            let g = random_tf(seed, pp, mm);
            let sys = tf_to_ss(&g).unwrap();
            // Distinct random denominators everywhere: the McMillan degree is their total degree.
            let total: usize = g.entries().map(|(_, _, n, d)| if n.is_zero() { 0 } else { d.degree() }).sum();
            prop_assert_eq!(sys.nstates(), total);
            let back = ss_to_tf(&sys).unwrap();
            let mut r = rng(seed ^ 1);
            for _ in 0..4 {
                let s = c64::new(r.random_range(-0.5..0.5), r.random_range(-4.0..4.0));
                prop_assert!(max_diff(&freq(&sys, s), &g.eval(s)) <= 1e-9 * (1.0 + max_abs(&g.eval(s))));
                prop_assert!(tf_close(&back, &g, s, 1e-8));
            }
            if pp == 1 && mm == 1 {
                let poles = sorted(g.den(0, 0).unwrap().roots().unwrap());
                let ev = sorted(sys.a().to_owned().eigenvalues().unwrap());
                prop_assert_eq!(poles.len(), ev.len());
                for (x, y) in poles.iter().zip(&ev) {
                    prop_assert!((x - y).norm() < 1e-7 * (1.0 + x.norm()), "{} vs {}", x, y);
                }
            }
        }

        #[test]
        fn ss_tf_ss_equivalence(seed in any::<u64>(), n in 1usize..5, pp in 1usize..3, mm in 1usize..3) {
            let mut g = rng(seed);
            let a = random_stable(&mut g, n);
            let sys = Ss::new(a, random_mat(&mut g, n, mm), random_mat(&mut g, pp, n), random_mat(&mut g, pp, mm)).unwrap();
            let t = ss_to_tf(&sys).unwrap();
            let back = tf_to_ss(&t).unwrap();
            for _ in 0..4 {
                let s = c64::new(g.random_range(-0.5..0.5), g.random_range(-4.0..4.0));
                let h = freq(&sys, s);
                prop_assert!(max_diff(&t.eval(s), &h) <= 1e-9 * (1.0 + max_abs(&h)));
                prop_assert!(max_diff(&freq(&back, s), &h) <= 1e-8 * (1.0 + max_abs(&h)));
            }
            // A generic system is minimal: the round trip keeps its order.
            prop_assert_eq!(back.nstates(), n);
            // Every SISO entry of a generic system keeps the full order.
            for (_, _, _, d) in t.entries() {
                prop_assert_eq!(d.degree(), n);
            }
        }
    }
}
