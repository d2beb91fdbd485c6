//! Log-Chebyshev fit of a magnitude-squared function by a ratio of polynomials in x = ω²:
//!
//! $$t^\star = \min_{N, M \in \mathbb R_r[x]}\ \max_k \Bigl|\ln \frac{N(x_k)}{M(x_k)} - \ln y_k\Bigr|,
//!   \qquad x_k = \omega_k^2,\ y_k = d(\omega_k)^2 .$$
//!
//! # Method
//! The problem is quasi-convex: for a fixed level t the set of feasible coefficients is the
//! polyhedron `e^{−t} y_k M(x_k) ≤ N(x_k) ≤ e^{t} y_k M(x_k)` (Boyd & Vandenberghe 2004,
//! "Convex Optimization", §6.5.4 and Example 6.5 "rational function fitting", solved there
//! by bisection on t). With λ = e^t it is the generalized linear-fractional program
//! `min max_j max(N_j/(u_j M_j), ℓ_j M_j/N_j)`, which we solve by the Dinkelbach-type method
//! of Crouzeix, Ferland & Schaible (1986, "A note on an algorithm for generalized
//! fractional programs", JOTA 50(1)): at the current solution (N⁰, M⁰) with value λ, the LP
//! $$\min s \ \text{s.t.}\ \frac{N_j/u_j - \lambda M_j}{M^0_j} \le s,\
//!   \frac{\ell_j M_j - \lambda N_j}{N^0_j} \le s,\ M_j \ge 0,\
//!   \textstyle\sum_k M_k/M^0_k = K$$
//! (clarabel, Goulart & Chen 2024) has s* < 0 exactly when every ratio can be brought
//! below λ, whatever the (positive) weights; its solution's value is the next upper end.
//! The weights 1/M⁰, 1/N⁰ make the rows relative errors: at λ = the current value this is
//! the Dinkelbach step, which gains a lot far from the optimum; once such steps gain less
//! than [`tol::FIT_DINKELBACH_GAIN`], λ is bisected between the largest level shown
//! infeasible and the current value (each feasible LP still moves the upper end to its
//! solution's value, not just to the trial λ). Polynomials are evaluated in the basis
//! `xⁱ/Σ_l x^l`, whose entries lie in [0, 1] at every x ≥ 0 (and tend to the leading
//! coefficient at x = ∞).
//!
//! A weighted fit gives each sample side its own weight w of the level, ratio bounds
//! `λ^{w}` in place of λ (so `ℓ e^{−w_l t} ≤ N/M ≤ u e^{w_u t}`); for a fixed level the rows
//! stay linear, so the bisection is unchanged and each feasible LP's solution still has a
//! level below the trial one.
//!
//! Besides the samples (`ℓ_k = u_k = y_k`), the constraint points include x = 0, x = ∞
//! (the leading coefficients) and a grid extending [`tol::FIT_RANGE_DECADES`] beyond the
//! data, with `[ℓ, u] = [min y/σ, σ·max y]` (σ = [`tol::FIT_RANGE_SLACK`]): |D|² stays
//! within a factor σ of the range of the data off the grid,
//! and D is biproper. N and M are kept positive at every point by the LP rows, and on all
//! of [0, ∞) by an exchange of points: a positive real root of N or M of an LP solution
//! (where |D|² would touch 0 or ∞ between points, putting a zero or pole of D on the jω
//! axis) is added to the point set and the step solved again (cutting planes, Hettich &
//! Kortanek 1993, "Semi-infinite programming", SIAM Review 35(3)). An earlier version
//! imposed positivity by sums-of-squares Gram matrices (Markov–Lukács); in the monomial
//! basis those are badly scaled for data over several decades, and clarabel then returned
//! "solved" steps worse than the known start, which the bisection took as proofs of
//! infeasibility (the fit stalled far from the optimum: dkit issue #8, seed
//! 860369309732275159). Each LP's coefficients are also scaled by the warm start's
//! ([`tol::FIT_COEFF_FLOOR`]), and an answer above the objective value of the start (which
//! is feasible) ends the order's iteration instead of moving the bracket.
//!
//! Frequencies are scaled by the geometric centre ω_c of the grid and magnitudes by their
//! geometric mean before the LP, so that the coefficients stay O(1) for moderate orders.

use crate::error::DscaleError;
use crate::lmi::builder::{SdpBuilder, SdpOutcome};
use crate::tol;
use faer::c64;
use statespace::Poly;

/// A constraint point of the LP: where, the band `[lo, hi]` of admissible |D|² there, and
/// the weights of the level on each side: at level t the ratio may lie in
/// `[lo·e^{−wl·t}, hi·e^{wu·t}]` (weights 1 for a plain fit and for the range points).
#[derive(Debug, Clone, Copy)]
struct Point {
    /// Scaled x = (ω/ω_c)²; `f64::INFINITY` for the leading coefficients.
    x: f64,
    lo: f64,
    hi: f64,
    wl: f64,
    wu: f64,
}

/// The normalised data of one fit: scaled sample points and the extra range points.
#[derive(Debug, Clone)]
pub(crate) struct Problem {
    /// Sample points (band = the sample itself) followed by range points.
    points: Vec<Point>,
    /// Number of sample points (the first ones of `points`).
    samples: usize,
    /// Band of the range points inside the data's x range,
    /// `[min y / FIT_RANGE_SLACK, max y · FIT_RANGE_SLACK]`.
    y_range: (f64, f64),
    /// Scaled x of the first and last samples, and the bands of the range points below and
    /// above them: the end samples' y widened by [`tol::FIT_OFFGRID_SLACK`] (and kept inside
    /// `y_range`).
    ends: (f64, f64, (f64, f64), (f64, f64)),
    /// LP solves so far (all orders).
    lp_count: std::cell::Cell<usize>,
}

/// One LP's answer: ascending coefficients of N and M and the optimal excess s.
type LpStep = (Vec<f64>, Vec<f64>, f64);

/// A certified solution: ascending coefficients of N and M in the scaled x, and its error.
#[derive(Debug, Clone)]
pub(crate) struct RatioFit {
    /// Coefficients of N, lowest power first (scaled x).
    pub(crate) num: Vec<f64>,
    /// Coefficients of M, lowest power first (scaled x).
    pub(crate) den: Vec<f64>,
    /// `max_k |ln(N_k/M_k) − ln y_k|` over the samples (nepers of |D|²).
    #[allow(dead_code)] // kept for debugging and the unit tests
    pub(crate) level: f64,
    /// Largest level shown infeasible (a lower bound on the optimal level).
    #[allow(dead_code)] // kept for debugging and the unit tests
    pub(crate) lower: f64,
}

/// `[x⁰, x¹, …, x^r] / Σᵢ xⁱ` at a point (the unit vector `e_r` at x = ∞).
pub(crate) fn basis(x: f64, r: usize) -> Vec<f64> {
    if x.is_infinite() {
        let mut v = vec![0.0; r + 1];
        v[r] = 1.0;
        return v;
    }
    let mut v = Vec::with_capacity(r + 1);
    let mut p = 1.0;
    for _ in 0..=r {
        v.push(p);
        p *= x;
    }
    let s: f64 = v.iter().sum();
    v.iter().map(|c| c / s).collect()
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Problem {
    /// The scaled problem from `x_k = (ω_k/ω_c)²`, normalised `y_k = (d_k/g)²` and the
    /// band factors `slack_k ≥ 1`: the ratio at sample k counts as exact anywhere in
    /// `[y_k/slack_k, y_k·slack_k]` (all 1 for a plain fit).
    #[cfg(test)]
    pub(crate) fn new(x: &[f64], y: &[f64], slack: &[f64]) -> Problem {
        Problem::new_weighted(x, y, slack, None)
    }

    /// As [`Problem::new`], with per-sample weights `(wl, wu)` of the level below and above
    /// the band (> 0): the level of a solution is `max_k max(ln(r_k/hi_k)/wu_k,
    /// ln(lo_k/r_k)/wl_k, 0)`, so that a sample with a small weight must be fitted closely.
    pub(crate) fn new_weighted(
        x: &[f64],
        y: &[f64],
        slack: &[f64],
        weights: Option<(&[f64], &[f64])>,
    ) -> Problem {
        let lo = y.iter().copied().fold(f64::INFINITY, f64::min) / tol::FIT_RANGE_SLACK;
        let hi = y.iter().copied().fold(0.0_f64, f64::max) * tol::FIT_RANGE_SLACK;
        let mut points: Vec<Point> = x
            .iter()
            .zip(y)
            .zip(slack)
            .enumerate()
            .map(|(k, ((&x, &y), &s))| {
                let (wl, wu) = weights.map_or((1.0, 1.0), |(l, u)| (l[k], u[k]));
                Point { x, lo: y / s, hi: y * s, wl, wu }
            })
            .collect();
        let samples = points.len();
        let xmin = x.iter().copied().fold(f64::INFINITY, f64::min);
        let xmax = x.iter().copied().fold(0.0_f64, f64::max);
        // Off the grid, |D|² stays near the end samples (not merely inside the data's range):
        // a D that drifts beyond the grid makes the scaled plant's H∞ norm, which the next
        // K-step minimises, peak where μ was never computed.
        let at =
            |target: f64| x.iter().zip(y).find(|(xk, _)| **xk == target).map_or(1.0, |(_, yk)| *yk);
        let end_band = |ye: f64| {
            ((ye / tol::FIT_OFFGRID_SLACK).max(lo), (ye * tol::FIT_OFFGRID_SLACK).min(hi))
        };
        let ends = (xmin, xmax, end_band(at(xmin)), end_band(at(xmax)));
        let mut problem = Problem {
            points: Vec::new(),
            samples,
            y_range: (lo, hi),
            ends,
            lp_count: std::cell::Cell::new(0),
        };
        // Range grid in ω (= √x): from FIT_RANGE_DECADES below to as many above the data.
        let (wlo, whi) = (xmin.sqrt().log10() - tol::FIT_RANGE_DECADES, {
            xmax.sqrt().log10() + tol::FIT_RANGE_DECADES
        });
        let n = ((whi - wlo) * tol::FIT_RANGE_POINTS_PER_DECADE as f64).ceil() as usize + 1;
        for i in 0..n {
            let w = 10f64.powf(wlo + (whi - wlo) * i as f64 / (n - 1).max(1) as f64);
            points.push(problem.range_point(w * w));
        }
        points.push(problem.range_point(0.0));
        points.push(problem.range_point(f64::INFINITY));
        problem.points = points;
        problem
    }

    /// LP solves so far, all orders (including those of fits that gained nothing).
    pub(crate) fn lp_solves(&self) -> usize {
        self.lp_count.get()
    }

    /// A range point at scaled x with its band: the data's range between the end samples,
    /// the nearer end sample's band outside them.
    fn range_point(&self, x: f64) -> Point {
        let (xmin, xmax, below, above) = self.ends;
        let (lo, hi) = if x < xmin {
            below
        } else if x > xmax {
            above
        } else {
            self.y_range
        };
        Point { x, lo, hi, wl: 1.0, wu: 1.0 }
    }

    /// The error of (N, M) on the samples and the excess over the band on the range points,
    /// `None` if N or M is not positive at some point.
    fn level_of(&self, num: &[f64], den: &[f64]) -> Option<f64> {
        let r = num.len() - 1;
        let mut level = 0.0_f64;
        for p in &self.points {
            let phi = basis(p.x, r);
            let (n, m) = (dot(&phi, num), dot(&phi, den));
            if !(n > 0.0 && m > 0.0 && n.is_finite() && m.is_finite()) {
                return None;
            }
            let ratio = n / m;
            let e = ((ratio / p.hi).ln() / p.wu).max((p.lo / ratio).ln() / p.wl).max(0.0);
            level = level.max(e);
        }
        Some(level)
    }

    /// Positive real roots of N or M (scaled x): points where |D|² would touch 0 or ∞.
    fn axis_roots(num: &[f64], den: &[f64]) -> Result<Vec<f64>, DscaleError> {
        let mut out = Vec::new();
        for c in [num, den] {
            let p = Poly::from_ascending(c.to_vec());
            if p.degree() == 0 {
                continue;
            }
            for z in p.roots()? {
                if z.re > 0.0 && z.im.abs() <= tol::FIT_AXIS_ROOT * z.norm() {
                    out.push(z.re);
                }
            }
        }
        Ok(out)
    }

    /// `(N_j, M_j)` of ascending coefficients at every point, floored for use as weights.
    fn weights(&self, num: &[f64], den: &[f64]) -> Vec<(f64, f64)> {
        let r = num.len() - 1;
        self.points
            .iter()
            .map(|p| {
                let phi = basis(p.x, r);
                let (n, m) = (dot(&phi, num), dot(&phi, den));
                // A cut point sits on a root of the previous N or M: weigh it as if the
                // ratio were inside its band there.
                let m = m.max(n / p.hi).max(f64::MIN_POSITIVE);
                let n = n.max(p.lo * m);
                (n, m)
            })
            .collect()
    }

    /// One Dinkelbach LP of the generalized fractional program at level t, ratio bound
    /// λ = e^{w·t} per point and side (w the point's level weight, 1 unless weighted),
    /// with the previous solution's values as weights (Crouzeix, Ferland & Schaible 1986):
    /// $$\min s\ \text{s.t.}\ \frac{N_j/u_j - \lambda M_j}{M^0_j} \le s,\
    ///   \frac{\ell_j M_j - \lambda N_j}{N^0_j} \le s,\ M_j \ge 0,\
    ///   \textstyle\sum_{k} M_k/M^0_k = K,$$
    /// in the coefficients scaled by `scale` (`c_i = scale_i ĉ_i`, N's then M's).
    /// `Some((num, den, s))` (unscaled coefficients), or `None` if clarabel failed.
    fn dinkelbach_lp(
        &self,
        t: f64,
        w: &[(f64, f64)],
        r: usize,
        scale: &[f64],
    ) -> Result<Option<LpStep>, DscaleError> {
        let si = 2 * r + 2;
        let nv = 2 * r + 3;
        let mut lp = SdpBuilder::new(nv);
        let mut norm_row = vec![0.0; r + 1];
        let mut row: Vec<(usize, f64)> = Vec::with_capacity(nv);
        for (j, (p, &(n0, m0))) in self.points.iter().zip(w).enumerate() {
            let phi = basis(p.x, r);
            let (lambda_u, lambda_l) = ((p.wu * t).exp(), (p.wl * t).exp());
            if j < self.samples {
                for (acc, v) in norm_row.iter_mut().zip(&phi) {
                    *acc += v / m0;
                }
            }
            // s − (N/u − λM)/M⁰ ≥ 0
            row.clear();
            for i in 0..=r {
                row.push((i, -phi[i] * scale[i] / (p.hi * m0)));
                row.push((r + 1 + i, lambda_u * phi[i] * scale[r + 1 + i] / m0));
            }
            row.push((si, 1.0));
            lp.add_nonnegative(&row, 0.0);
            // s − (ℓM − λN)/N⁰ ≥ 0
            row.clear();
            for i in 0..=r {
                row.push((i, lambda_l * phi[i] * scale[i] / n0));
                row.push((r + 1 + i, -p.lo * phi[i] * scale[r + 1 + i] / n0));
            }
            row.push((si, 1.0));
            lp.add_nonnegative(&row, 0.0);
            // M ≥ 0 and N ≥ 0 at the point
            row.clear();
            for i in 0..=r {
                row.push((r + 1 + i, phi[i] * scale[r + 1 + i] / m0));
            }
            lp.add_nonnegative(&row, 0.0);
            row.clear();
            for i in 0..=r {
                row.push((i, phi[i] * scale[i] / n0));
            }
            lp.add_nonnegative(&row, 0.0);
        }
        let norm: Vec<(usize, f64)> =
            norm_row.iter().enumerate().map(|(i, &v)| (r + 1 + i, v * scale[r + 1 + i])).collect();
        lp.add_equality(&norm, self.samples as f64);
        let mut q = vec![0.0; nv];
        q[si] = 1.0;
        self.lp_count.set(self.lp_count.get() + 1);
        let sol = lp.solve(&q)?;
        match sol.outcome {
            SdpOutcome::Solved | SdpOutcome::AlmostSolved => {
                let num = (0..=r).map(|i| sol.z[i] * scale[i]).collect();
                let den = (0..=r).map(|i| sol.z[r + 1 + i] * scale[r + 1 + i]).collect();
                Ok(Some((num, den, sol.z[si])))
            }
            SdpOutcome::Failed(_) => Ok(None),
        }
    }

    /// The value of the Dinkelbach LP's objective at `(num, den)` (the start, feasible for
    /// the LP): the optimum can only be lower, so a solver answer above it is a failed solve.
    fn lp_value_at(&self, t: f64, w: &[(f64, f64)], num: &[f64], den: &[f64]) -> f64 {
        let r = num.len() - 1;
        let mut s = f64::NEG_INFINITY;
        for (p, &(n0, m0)) in self.points.iter().zip(w) {
            let phi = basis(p.x, r);
            let (n, m) = (dot(&phi, num), dot(&phi, den));
            let (lambda_u, lambda_l) = ((p.wu * t).exp(), (p.wl * t).exp());
            s = s.max((n / p.hi - lambda_u * m) / m0).max((p.lo * m - lambda_l * n) / n0);
        }
        s
    }

    /// The error (nepers of |D|², over the bands) of `(num, den)` lifted to degree r on all
    /// points, `None` if N or M is not positive at every point or has a root on the positive
    /// real axis (a zero or pole of D on the jω axis).
    pub(crate) fn certified_level(&self, num: &[f64], den: &[f64]) -> Option<f64> {
        let level = self.level_of(num, den)?;
        match Self::axis_roots(num, den) {
            Ok(c) if c.is_empty() => Some(level),
            _ => None,
        }
    }

    /// The log-Chebyshev fit of order r by Dinkelbach steps and bisection from `start` (ascending
    /// coefficients of N, M of degree ≤ r, positive at every point; raised to degree r by
    /// the common factor (1 + x)ᵏ, which leaves N/M unchanged). The iteration stops early
    /// once every level below `give_up` is shown infeasible (the caller only needs to know
    /// that this order cannot reach it). `None` when no LP gave a better level than the
    /// start.
    pub(crate) fn fit(
        &mut self,
        r: usize,
        start: (&[f64], &[f64]),
        give_up: f64,
    ) -> Result<Option<RatioFit>, DscaleError> {
        let (mut num0, mut den0) = (lift(start.0, r), lift(start.1, r));
        let Some(mut level) = self.level_of(&num0, &den0) else { return Ok(None) };
        let level_start = level;
        let mut solves = 0;
        let mut cuts_left = tol::FIT_CUT_ROUNDS;
        // Levels below `lo` are shown infeasible; `level` (the current solution's) is feasible.
        let mut lo = 0.0_f64;
        // Pure Dinkelbach steps (t = level) while they gain much; bisection steps otherwise.
        let mut dinkelbach = true;
        while solves < tol::FIT_MAX_SOLVES
            && level - lo > tol::FIT_T_ABS + tol::FIT_T_REL * level
            && lo <= give_up
        {
            let t = if dinkelbach { level } else { 0.5 * (lo + level) };
            let w = self.weights(&num0, &den0);
            let scale = coefficient_scale(&num0, &den0);
            solves += 1;
            let sol = self.dinkelbach_lp(t, &w, r, &scale)?;
            let s_start = self.lp_value_at(t, &w, &num0, &den0);
            let Some((num, den, s)) = sol else {
                // A solver failure proves nothing: stop at the certified solution.
                break;
            };
            if s > s_start + tol::FIT_MARGIN_FLOOR {
                // Worse than a known feasible point: an inaccurate solve, not a proof.
                break;
            }
            if s >= -tol::FIT_MARGIN_FLOOR {
                // No solution with every ratio below e^t.
                lo = t;
                dinkelbach = false;
                continue;
            }
            let cuts = Self::axis_roots(&num, &den)?;
            if !cuts.is_empty() {
                if cuts_left == 0 {
                    break;
                }
                cuts_left -= 1;
                for x in cuts {
                    self.points.push(self.range_point(x));
                }
                continue;
            }
            let Some(new_level) = self.level_of(&num, &den) else { break };
            if new_level >= level {
                lo = lo.max(t.min(level));
                dinkelbach = false;
                continue;
            }
            dinkelbach = level - new_level > tol::FIT_DINKELBACH_GAIN * level;
            num0 = num;
            den0 = den;
            level = new_level;
        }
        if level < level_start {
            Ok(Some(RatioFit { num: num0, den: den0, level, lower: lo }))
        } else {
            Ok(None)
        }
    }
}

/// `c` raised to degree r by the factor (1 + x)ᵏ.
pub(crate) fn lift(c: &[f64], r: usize) -> Vec<f64> {
    let mut v = c.to_vec();
    while v.len() < r + 1 {
        let mut next = vec![0.0; v.len() + 1];
        for (i, x) in v.iter().enumerate() {
            next[i] += x;
            next[i + 1] += x;
        }
        v = next;
    }
    v
}

/// Magnitudes of the coefficients of N and M, floored at [`tol::FIT_COEFF_FLOOR`] times the
/// largest of each polynomial: the LP's variable scaling.
fn coefficient_scale(num: &[f64], den: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(num.len() + den.len());
    for c in [num, den] {
        let big = c.iter().map(|v| v.abs()).fold(0.0_f64, f64::max);
        let floor = if big > 0.0 && big.is_finite() { tol::FIT_COEFF_FLOOR * big } else { 1.0 };
        out.extend(c.iter().map(|v| v.abs().max(floor)));
    }
    out
}

/// Roots of the ascending-coefficient polynomial `c` (in the scaled x).
pub(crate) fn roots_ascending(c: &[f64]) -> Result<Vec<c64>, DscaleError> {
    let p = Poly::from_ascending(c.to_vec());
    if p.degree() == 0 {
        return Ok(Vec::new());
    }
    Ok(p.roots()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_rows_sum_to_one_and_infinity_is_the_leading_coefficient() {
        let b = basis(3.0, 2);
        assert!((b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert_eq!(basis(f64::INFINITY, 2), vec![0.0, 0.0, 1.0]);
        assert_eq!(basis(0.0, 2), vec![1.0, 0.0, 0.0]);
    }

    #[test]
    fn first_order_ratio_is_recovered_to_the_bisection_width() {
        // y = (1 + x)/(0.1 + x) on x ∈ [1e-2, 1e2]; order 1 is exact.
        let x: Vec<f64> = (0..21).map(|k| 10f64.powf(-2.0 + 0.2 * k as f64)).collect();
        let y: Vec<f64> = x.iter().map(|x| (1.0 + x) / (0.1 + x)).collect();
        let mut p = Problem::new(&x, &y, &vec![1.0; x.len()]);
        let f = p.fit(1, (&[1.0], &[1.0]), f64::INFINITY).unwrap().unwrap();
        assert!(f.level < 2e-3, "level {}", f.level);
    }
}
