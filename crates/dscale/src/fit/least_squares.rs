//! A fast starting point for the log-Chebyshev fit: a linearised least-squares fit of
//! |D|² = N(x)/M(x) on the samples, refined towards the minimax solution,
//!
//! $$\min_{N, M}\ \sum_k \lambda_k\,
//!   \Bigl(\frac{N(x_k) - y_k M(x_k)}{y_k\,M^{(i-1)}(x_k)}\Bigr)^2 ,\qquad \|(N, M)\| = 1 .$$
//!
//! # Method
//! * Sanathanan & Koerner (1963, "Transfer function synthesis as a ratio of two complex
//!   polynomials", IEEE Trans. Autom. Control 8(1)): the nonlinear error `N/M − y` is
//!   linearised as `(N − yM)/M⁽ⁱ⁻¹⁾` with the previous iterate's denominator, so each step
//!   is a linear least-squares problem; dividing by `y_k` as well makes the residual the
//!   relative error of the ratio, i.e. to first order its log error.
//! * Lawson's algorithm (C. L. Lawson 1961, "Contributions to the theory of linear least
//!   maximum approximation", PhD thesis, UCLA; Rice & Usow 1968, Math. Comp. 22): the
//!   weights λ_k are multiplied by each point's error after every step, which drives the
//!   weighted least-squares solution towards the minimax (Chebyshev) one.
//! * The homogeneous problem is solved by the smallest right singular vector of the
//!   column-equilibrated matrix (total least squares normalisation), so no coefficient is
//!   singled out.
//!
//! Nothing certifies the result: the caller measures it on the full point set (samples and
//! range points) and checks N, M > 0 on [0, ∞) before it starts the Dinkelbach LPs from it.

use super::log_chebyshev::basis;
use crate::tol;
use faer::Mat;

/// The least-squares start of order r from samples `x_k` (scaled), `y_k` (normalised |D|²)
/// and band factors `slack_k ≥ 1`, linearised around `(num0, den0)` (ascending coefficients,
/// degree r). Returns the iterate with the smallest largest excess error over the bands
/// among those positive at every sample, or `None` when none is.
pub(crate) fn sk_lawson_start(
    x: &[f64],
    y: &[f64],
    slack: &[f64],
    r: usize,
    den0: &[f64],
) -> Option<(Vec<f64>, Vec<f64>)> {
    let k = x.len();
    let nc = 2 * r + 2;
    if k < nc || den0.len() != r + 1 {
        return None;
    }
    let phis: Vec<Vec<f64>> = x.iter().map(|&xk| basis(xk, r)).collect();
    let eval = |phi: &[f64], c: &[f64]| -> f64 { phi.iter().zip(c).map(|(a, b)| a * b).sum() };
    let mut m_prev: Vec<f64> = phis.iter().map(|p| eval(p, den0)).collect();
    if m_prev.iter().any(|m| !(m.is_finite() && *m > 0.0)) {
        return None;
    }
    let mut lawson = vec![1.0 / k as f64; k];
    let mut best: Option<(f64, Vec<f64>, Vec<f64>)> = None;
    let ln_slack: Vec<f64> = slack.iter().map(|s| s.ln()).collect();
    for _ in 0..tol::FIT_LS_ITERATIONS {
        let a = Mat::from_fn(k, nc, |i, j| {
            let w = lawson[i].sqrt() / (y[i] * m_prev[i]);
            if j <= r { w * phis[i][j] } else { -w * y[i] * phis[i][j - r - 1] }
        });
        // Equilibrate the columns; a column that vanishes on every sample is left as is.
        let norms: Vec<f64> = (0..nc)
            .map(|j| {
                let n = (0..k).map(|i| a[(i, j)] * a[(i, j)]).sum::<f64>().sqrt();
                if n > 0.0 && n.is_finite() { n } else { 1.0 }
            })
            .collect();
        let a = Mat::from_fn(k, nc, |i, j| a[(i, j)] / norms[j]);
        let svd = a.thin_svd().ok()?;
        let v = svd.V();
        let mut c: Vec<f64> = (0..nc).map(|j| v[(j, nc - 1)] / norms[j]).collect();
        // Sign: M positive on the samples.
        let msum: f64 = phis.iter().map(|p| eval(p, &c[r + 1..])).sum();
        if msum < 0.0 {
            c.iter_mut().for_each(|v| *v = -*v);
        }
        let (num, den) = (c[..=r].to_vec(), c[r + 1..].to_vec());
        let mut vals = Vec::with_capacity(k);
        for p in &phis {
            let (n, m) = (eval(p, &num), eval(p, &den));
            if !(n > 0.0 && m > 0.0 && n.is_finite() && m.is_finite()) {
                return best.map(|b| (b.1, b.2));
            }
            vals.push((n, m));
        }
        let excess: Vec<f64> = vals
            .iter()
            .zip(y)
            .zip(&ln_slack)
            .map(|((&(n, m), &yk), &ls)| ((n / m).ln() - yk.ln()).abs() - ls)
            .collect();
        let worst = excess.iter().copied().fold(0.0_f64, f64::max);
        if best.as_ref().is_none_or(|b| worst < b.0) {
            best = Some((worst, num, den.clone()));
        }
        if worst <= 0.0 {
            break;
        }
        // Lawson's update on the excess (floored, so that points inside their band keep a
        // little weight and the least-squares problem stays well posed).
        let floor = tol::FIT_LS_LAWSON_FLOOR * worst;
        let mut total = 0.0;
        for (l, e) in lawson.iter_mut().zip(&excess) {
            *l *= e.max(0.0) + floor;
            total += *l;
        }
        if !(total > 0.0 && total.is_finite()) {
            break;
        }
        lawson.iter_mut().for_each(|l| *l /= total);
        m_prev = vals.iter().map(|v| v.1).collect();
    }
    best.map(|b| (b.1, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_rational_data_is_recovered_by_the_linearised_fit() {
        // y = (2 + x)(0.5 + x)/((0.1 + x)(10 + x)): order 2 exact.
        let x: Vec<f64> = (0..41).map(|k| 10f64.powf(-3.0 + 0.15 * k as f64)).collect();
        let y: Vec<f64> =
            x.iter().map(|x| (2.0 + x) * (0.5 + x) / ((0.1 + x) * (10.0 + x))).collect();
        let (n, m) = sk_lawson_start(&x, &y, &vec![1.0; x.len()], 2, &[1.0, 2.0, 1.0]).unwrap();
        for (xk, yk) in x.iter().zip(&y) {
            let phi = basis(*xk, 2);
            let ratio: f64 = phi.iter().zip(&n).map(|(a, b)| a * b).sum::<f64>()
                / phi.iter().zip(&m).map(|(a, b)| a * b).sum::<f64>();
            assert!((ratio / yk).ln().abs() < 1e-8, "{xk}: {ratio} vs {yk}");
        }
    }
}
