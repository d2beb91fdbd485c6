//! Uncertain transfer functions from uncertain coefficients,
//! $$ G(s) = \frac{b_0 s^n + b_1 s^{n-1} + \dots + b_n}{a_0 s^n + a_1 s^{n-1} + \dots + a_n}, $$
//! each coefficient a certain number or a 1×1 uncertain matrix.
//!
//! # Method
//! The controllable canonical form with the coefficients pulled out as gains. With
//! ξ_k = x^{(k−1)} (k = 1…n) and r = x^{(n)},
//! $$ a_0 r = u - \sum_{i\ge1} a_i x^{(n-i)},\qquad y = \sum_{i\ge0} b_i x^{(n-i)}, $$
//! a certain system P with n integrators maps `(u, g)` to `(y, m)`, where each measurement
//! `m_j = x^{(n−i)}` goes to coefficient j and `g_j = coefficient_j · m_j` comes back. The
//! uncertain G is then the lower LFT `F_l(P, diag(coefficients))` ([`crate::lft_lower`]), so
//! every uncertain coefficient contributes exactly its own Δ channels (a coefficient built from
//! an atom k times, e.g. `a²`, contributes k) and repeated atoms across coefficients merge into
//! one repeated block. A certain leading coefficient a₀ is divided out; an uncertain one enters
//! as the loop gain `a₀ − 1` on r (well posed while a₀ ≠ 0). The realization has n = deg(den)
//! states, the minimum for a generic G.
//!
//! Reference: T. Kailath, *Linear Systems*, Prentice Hall 1980, §2.1 (controllable canonical
//! form); Zhou, Doyle & Glover 1996, §10.1 (pulling out parameters as an LFT).

use crate::algebra::lft_lower;
use crate::error::{Result, UncertainError};
use crate::uss::Uss;
use faer::Mat;
use statespace::Ss;

fn check_scalar(c: &Uss, what: &str, i: usize) -> Result<()> {
    if c.noutputs() != 1 || c.ninputs() != 1 || !c.is_static() {
        return Err(UncertainError::Dimension {
            op: "utf",
            detail: format!(
                "{what} coefficient {i} must be a static 1×1 uncertain matrix, but is {}×{} with {} states",
                c.noutputs(),
                c.ninputs(),
                c.nstates()
            ),
        });
    }
    Ok(())
}

/// The certain value of a coefficient without atoms.
fn certain_value(c: &Uss) -> Option<f64> {
    c.is_certain().then(|| c.lft_matrix().d()[(0, 0)])
}

/// An uncertain SISO transfer function `num(s)/den(s)` from coefficient lists, highest power
/// first (as [`statespace::Poly::new`]).
///
/// # Arguments
/// * `num` — numerator coefficients `b_0 … b_m` (m ≤ n), each a number (`2.0.into()`) or a
///   1×1 static [`Uss`] such as a [`crate::ureal`] or an expression in ureals.
/// * `den` — denominator coefficients `a_0 … a_n`.
///
/// A numerator whose coefficients are all certain zeros (or empty) gives the certain zero
/// system (1×1, no states), after the denominator has been checked.
///
/// # Errors
/// * [`UncertainError::Dimension`] for a coefficient that is not a static 1×1 matrix.
/// * [`UncertainError::InvalidArgument`] for an empty denominator, a certain leading
///   denominator coefficient equal to zero, or a numerator of higher degree (improper).
/// * [`UncertainError::AtomConflict`] when coefficients use different atoms with one name.
///
/// # Example
/// ```
/// use uncertain::{Range, ureal, utf, usubs, AtomValue};
/// use faer::c64;
/// // G = b/(s² + 10 s + a), a = 1/16 ± 15 %, b = 1.2 ± 15 %.
/// let a = ureal("a", 1.0 / 16.0, Range::Percent(15.0))?;
/// let b = ureal("b", 1.2, Range::Percent(15.0))?;
/// let g = utf(&[b], &[1.0.into(), 10.0.into(), a])?;
/// assert_eq!((g.nstates(), g.atoms().len()), (2, 2));
/// let g0 = g.nominal()?; // DC gain b/a = 19.2
/// let dc = statespace::freq::evalfr(&g0, c64::new(0.0, 0.0)).unwrap()[(0, 0)].re;
/// assert!((dc - 19.2).abs() < 1e-10);
/// # Ok::<(), uncertain::UncertainError>(())
/// ```
pub fn utf(num: &[Uss], den: &[Uss]) -> Result<Uss> {
    if den.is_empty() {
        return Err(UncertainError::InvalidArgument("utf: the denominator is empty".into()));
    }
    for (i, c) in num.iter().enumerate() {
        check_scalar(c, "numerator", i)?;
    }
    for (i, c) in den.iter().enumerate() {
        check_scalar(c, "denominator", i)?;
    }
    // Strip certain zero leading coefficients of the numerator.
    let lead = num.iter().position(|c| certain_value(c) != Some(0.0)).unwrap_or(num.len());
    let num = &num[lead..];
    let n = den.len() - 1;
    if num.len() > den.len() {
        return Err(UncertainError::InvalidArgument(format!(
            "utf: improper transfer function: numerator degree {} > denominator degree {n}",
            num.len() - 1
        )));
    }
    // Normalise a certain leading denominator coefficient.
    let (den_coeffs, num_coeffs, lead_loop): (Vec<Uss>, Vec<Uss>, Option<Uss>) =
        match certain_value(&den[0]) {
            Some(0.0) => {
                return Err(UncertainError::InvalidArgument(
                    "utf: the leading denominator coefficient is zero".into(),
                ));
            }
            Some(a0) => (
                den[1..].iter().map(|c| c.scale(1.0 / a0)).collect::<Result<_>>()?,
                num.iter().map(|c| c.scale(1.0 / a0)).collect::<Result<_>>()?,
                None,
            ),
            None => (den[1..].to_vec(), num.to_vec(), Some(den[0].minus(&Uss::from(1.0))?)),
        };
    if num_coeffs.is_empty() {
        // A zero numerator: G ≡ 0 for every value of the atoms, so no coefficient channel and
        // no state is needed (and a constant denominator would leave nothing to append).
        return Ok(Uss::from(0.0));
    }
    // Coefficient channels in order: [a0 − 1]?, a_1..a_n, b_j (j over the numerator, padded).
    let pad = den.len() - num_coeffs.len(); // b_0 … b_{pad−1} are zero
    let nk = usize::from(lead_loop.is_some()) + n + num_coeffs.len();
    // Measurement of each coefficient: `None` is r = x^{(n)}, `Some(k)` is state ξ_k (0-based,
    // ξ_k = x^{(k)}).
    let mut meas: Vec<Option<usize>> = Vec::with_capacity(nk);
    let mut is_den: Vec<bool> = Vec::with_capacity(nk);
    if lead_loop.is_some() {
        meas.push(None);
        is_den.push(true);
    }
    for i in 1..=n {
        meas.push(Some(n - i));
        is_den.push(true);
    }
    for (j, _) in num_coeffs.iter().enumerate() {
        let power = n - (pad + j); // b_{pad+j} multiplies x^{(n − pad − j)}
        meas.push(if power == n { None } else { Some(power) });
        is_den.push(false);
    }
    // P: inputs (u, g_1..g_nk), outputs (y, m_1..m_nk); r = u − Σ_den g.
    let mut a = Mat::<f64>::zeros(n, n);
    let mut b = Mat::<f64>::zeros(n, 1 + nk);
    let mut c = Mat::<f64>::zeros(1 + nk, n);
    let mut d = Mat::<f64>::zeros(1 + nk, 1 + nk);
    for k in 0..n.saturating_sub(1) {
        a[(k, k + 1)] = 1.0;
    }
    // r as a row over the inputs (u, g): r = u − Σ_{den} g_j.
    let mut r_row = vec![0.0; 1 + nk];
    r_row[0] = 1.0;
    for j in 0..nk {
        if is_den[j] {
            r_row[1 + j] = -1.0;
        }
    }
    if n > 0 {
        for (col, &v) in r_row.iter().enumerate() {
            b[(n - 1, col)] = v;
        }
    }
    // y = Σ_num g_j.
    for j in 0..nk {
        if !is_den[j] {
            d[(0, 1 + j)] = 1.0;
        }
    }
    for (j, mj) in meas.iter().enumerate() {
        match mj {
            None => {
                for (col, &v) in r_row.iter().enumerate() {
                    d[(1 + j, col)] = v;
                }
            }
            Some(k) => c[(1 + j, *k)] = 1.0,
        }
    }
    let p = Ss::new(a, b, c, d)?;
    let coeffs: Vec<&Uss> =
        lead_loop.iter().chain(den_coeffs.iter()).chain(num_coeffs.iter()).collect();
    let k = crate::algebra::uappend(&coeffs)?;
    lft_lower(&Uss::certain(p), &k, nk, nk)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{AtomValue, Range, ureal, usubs};
    use faer::c64;
    use proptest::prelude::*;
    use statespace::freq::evalfr;
    use statespace::{Poly, Tf, tf_to_ss};

    fn resp(g: &Ss, w: f64) -> c64 {
        evalfr(g, c64::new(0.0, w)).unwrap()[(0, 0)]
    }

    #[test]
    fn certain_coefficients_give_the_tf() {
        let g = utf(&[2.0.into(), 1.0.into()], &[2.0.into(), 3.0.into(), 4.0.into()]).unwrap();
        let direct =
            tf_to_ss(&Tf::siso(Poly::new(vec![2.0, 1.0]), Poly::new(vec![2.0, 3.0, 4.0])).unwrap())
                .unwrap();
        let s = g.to_ss().unwrap();
        for w in [0.0, 0.3, 2.0, 17.0] {
            assert!((resp(&s, w) - resp(&direct, w)).norm() < 1e-12);
        }
        assert!(utf(&[1.0.into(), 0.0.into(), 0.0.into()], &[1.0.into(), 1.0.into()]).is_err());
        assert!(utf(&[1.0.into()], &[0.0.into(), 1.0.into()]).is_err());
        assert!(utf(&[1.0.into()], &[]).is_err());
    }

    /// Regression: a zero numerator used to reach `uappend` with no coefficient at all (for a
    /// constant denominator) and fail; it is the zero system.
    #[test]
    fn zero_numerator_is_the_zero_system() {
        let a = ureal("a", 2.0, Range::Percent(10.0)).unwrap();
        let dens: [Vec<Uss>; 4] = [
            vec![3.0.into()],
            vec![1.0.into(), a.clone()],
            vec![a.clone(), 1.0.into(), 4.0.into()],
            vec![a.clone()],
        ];
        for den in &dens {
            for num in [vec![], vec![0.0.into()], vec![0.0.into(), 0.0.into()]] {
                let g = utf(&num, den).unwrap();
                assert_eq!((g.noutputs(), g.ninputs(), g.nstates()), (1, 1, 0));
                assert!(g.is_certain());
                let s = g.to_ss().unwrap();
                assert_eq!(s.d()[(0, 0)], 0.0);
            }
        }
        // The denominator is still checked.
        assert!(utf(&[0.0.into()], &[0.0.into(), 1.0.into()]).is_err());
        assert!(utf(&[0.0.into()], &[]).is_err());
        // A nonzero numerator over a constant denominator is a gain.
        let g = utf(&[2.0.into()], &[4.0.into()]).unwrap();
        assert_eq!(g.to_ss().unwrap().d()[(0, 0)], 0.5);
    }

    #[test]
    fn repeated_parameter_in_two_coefficients() {
        // (s + a)/(s² + a s + 2): a appears twice → one real block of size 2.
        let a = ureal("a", 3.0, Range::Percent(20.0)).unwrap();
        let g = utf(&[1.0.into(), a.clone()], &[1.0.into(), a, 2.0.into()]).unwrap();
        assert_eq!(g.atoms().len(), 1);
        assert_eq!(g.structure().unwrap().blocks(), &[dscale::Block::RepeatedReal { size: 2 }]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        /// b1 s + b0 over s² + a1 s + a0 with uncertain coefficients (one with an asymmetric
        /// range and one uncertain leading coefficient), pulled out and substituted back,
        /// matches the directly built transfer function.
        #[test]
        fn pulled_out_and_substituted_back(
            da in -1.0f64..1.0, db in -1.0f64..1.0, dc in -1.0f64..1.0, dl in -1.0f64..1.0,
            w in 0.01f64..30.0,
        ) {
            let a1 = ureal("a1", 10.0, Range::Percent(15.0)).unwrap();
            let a0 = ureal("a0", 1.0 / 16.0, Range::Interval(0.05, 0.1)).unwrap();
            let b = ureal("b", 1.2, Range::PlusMinus(0.18)).unwrap();
            let lead = ureal("lead", 1.0, Range::PlusMinus(0.5)).unwrap();
            let b1 = b.scale(0.5).unwrap();
            let g = utf(&[b1, b.clone()], &[lead.clone(), a1.clone(), a0.clone()]).unwrap();
            prop_assert_eq!(g.nstates(), 2);
            let vals = [
                ("a1", AtomValue::Normalized(da)),
                ("a0", AtomValue::Normalized(db)),
                ("b", AtomValue::Normalized(dc)),
                ("lead", AtomValue::Normalized(dl)),
            ];
            let s = usubs(&g, &vals).unwrap().to_ss().unwrap();
            let (va1, va0, vb, vl) = (
                a1.atoms()[0].atom.value_at(da).unwrap(),
                a0.atoms()[0].atom.value_at(db).unwrap(),
                b.atoms()[0].atom.value_at(dc).unwrap(),
                lead.atoms()[0].atom.value_at(dl).unwrap(),
            );
            let direct = tf_to_ss(&Tf::siso(
                Poly::new(vec![0.5 * vb, vb]),
                Poly::new(vec![vl, va1, va0]),
            ).unwrap()).unwrap();
            let (x, y) = (resp(&s, w), resp(&direct, w));
            prop_assert!((x - y).norm() <= 1e-9 * (1.0 + y.norm()), "{x:?} vs {y:?}");
        }
    }
}
