//! Choosing the reduced order from the Hankel singular values, and the a priori error bounds.
//!
//! $$\|G - G_r\|_\infty \le 2\sum_{i>r}^{\text{distinct}} \sigma_i \quad\text{(balanced
//!   truncation, singular perturbation)},\qquad
//!   \|G - G_r - D_0\|_\infty \le \sum_{i>r}^{\text{distinct}} \sigma_i
//!   \quad\text{(Hankel-norm approximation with the optimal } D_0\text{)}$$
//!
//! A value repeated `k` times is counted once in the tail sums (Enns 1984 / Glover 1984 state
//! the bounds over *distinct* σ; SLICOT `AB09AD` and `AB09CD` report them the same way). Two
//! values count as equal within [`crate::tol::HSV_EQUAL_FACTOR`]`·n·ε·σ₁`.
//!
//! An order `r` with `σ_r = σ_{r+1}` "splits a pair of equal values": the truncated model is
//! then not unique (any rotation inside the repeated block is a balanced realization too) and
//! Glover's `Σ₁² − σ²I` is singular. Such an `r` is moved down to the largest `r' < r` with
//! `σ_{r'} > σ_{r'+1}` (SLICOT `AB09CD` does the same). Because repeated values are counted
//! once, the bound is unchanged by the move. Every move is reported in [`OrderChoice::moves`].
//!
//! # References
//!
//! * D. F. Enns, "Model reduction with balanced realizations: an error bound and a frequency
//!   weighted generalization", *Proc. 23rd IEEE CDC*, 127–132, 1984.
//! * K. Glover, "All optimal Hankel-norm approximations of linear multivariable systems and
//!   their L∞-error bounds", *Int. J. Control* 39(6):1115–1193, 1984 (Theorem 9.7).

use crate::error::ReduceError;
use crate::tol::{EPS, HSV_EQUAL_FACTOR};

/// How the reduced order is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Order {
    /// Exactly this many states (for an unstable system: in total, antistable ones included).
    Fixed(usize),
    /// The smallest order whose a priori H∞ error bound is `≤` the given tolerance
    /// (MATLAB `balred(..., 'ErrorBound', …)` style).
    Tolerance(f64),
    /// The order `r ≤ max_order` with the largest ratio `σ_r / σ_{r+1}` (a gap in the Hankel
    /// singular values; `σ_{n+1} = 0`, so the minimal order wins if it is allowed).
    LargestGap {
        /// Largest admissible order.
        max_order: usize,
    },
}

/// Which a priori bound an order refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BoundKind {
    /// `2 Σ_{i>r} σᵢ` (balanced truncation and singular perturbation approximation).
    TwiceTailSum,
    /// `Σ_{i>r} σᵢ` (Hankel-norm approximation with the optimal `D₀`).
    TailSum,
}

/// Why the chosen order differs from the requested one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum OrderMove {
    /// The requested order exceeded the number of nonzero Hankel singular values; the
    /// remaining states are uncontrollable or unobservable to working precision.
    CappedAtMinimal {
        /// Order before the move.
        from: usize,
        /// The minimal order it was set to.
        to: usize,
    },
    /// The order split a group of equal Hankel singular values (`σ_r = σ_{r+1} = sigma`) and
    /// was moved down to the group's start.
    EqualPair {
        /// Order before the move.
        from: usize,
        /// Order after it.
        to: usize,
        /// The repeated value.
        sigma: f64,
    },
}

/// The outcome of [`select_order`].
#[derive(Debug, Clone, PartialEq)]
pub struct OrderChoice {
    /// The order that will be used (of the part whose values were given).
    pub order: usize,
    /// What was asked for.
    pub requested: Order,
    /// The adjustments made, in order (empty if the request was used as is).
    pub moves: Vec<OrderMove>,
    /// The a priori bound for `order` (distinct values counted once).
    pub bound: f64,
}

/// Absolute tolerance under which two Hankel singular values count as equal.
pub(crate) fn equal_tol(hsv: &[f64]) -> f64 {
    HSV_EQUAL_FACTOR * hsv.len() as f64 * EPS * hsv.first().copied().unwrap_or(0.0)
}

/// The a priori H∞ error bound of reducing to order `r`: `2 Σ` (or `Σ`) of the distinct
/// values `σ_{r+1}, σ_{r+2}, …` (`hsv` sorted descending; `r ≥ hsv.len()` gives 0).
///
/// # Example
///
/// ```
/// use reduce::order::{BoundKind, error_bound};
/// let hsv = [3.0, 1.0, 1.0, 0.5];
/// assert_eq!(error_bound(&hsv, 1, BoundKind::TwiceTailSum), 3.0); // 2·(1 + 0.5)
/// assert_eq!(error_bound(&hsv, 2, BoundKind::TailSum), 1.5);
/// ```
pub fn error_bound(hsv: &[f64], r: usize, kind: BoundKind) -> f64 {
    let tol = equal_tol(hsv);
    let mut sum = 0.0;
    let mut last: Option<f64> = None;
    for &s in hsv.iter().skip(r) {
        if last.is_none_or(|l| (l - s).abs() > tol) {
            sum += s;
            last = Some(s);
        }
    }
    match kind {
        BoundKind::TwiceTailSum => 2.0 * sum,
        BoundKind::TailSum => sum,
    }
}

/// Chooses the reduced order from descending Hankel singular values.
///
/// # Arguments
///
/// * `hsv` — Hankel singular values, descending.
/// * `minimal_order` — how many of them are nonzero (the order is never above it).
/// * `order` — the request.
/// * `kind` — which bound [`Order::Tolerance`] refers to.
///
/// # Errors
///
/// [`ReduceError::InvalidOption`] for a tolerance that is negative or NaN, or
/// `LargestGap { max_order: 0 }`.
///
/// # Method
///
/// See the module documentation: requests above `minimal_order` are capped, and an order
/// splitting equal values is moved down.
///
/// # Example
///
/// ```
/// use reduce::order::{BoundKind, Order, OrderMove, select_order};
/// let hsv = [4.0, 2.0, 2.0, 0.1];
/// let c = select_order(&hsv, 4, Order::Fixed(2), BoundKind::TwiceTailSum).unwrap();
/// assert_eq!(c.order, 1);
/// assert!(matches!(c.moves[0], OrderMove::EqualPair { from: 2, to: 1, .. }));
/// let c = select_order(&hsv, 4, Order::LargestGap { max_order: 3 }, BoundKind::TailSum).unwrap();
/// assert_eq!(c.order, 3);
/// ```
pub fn select_order(
    hsv: &[f64],
    minimal_order: usize,
    order: Order,
    kind: BoundKind,
) -> Result<OrderChoice, ReduceError> {
    let nmin = minimal_order.min(hsv.len());
    let mut moves = Vec::new();
    let mut r = match order {
        Order::Fixed(r) => {
            if r > nmin {
                moves.push(OrderMove::CappedAtMinimal { from: r, to: nmin });
                nmin
            } else {
                r
            }
        }
        Order::Tolerance(tol) => {
            if tol.is_nan() || tol < 0.0 {
                return Err(ReduceError::InvalidOption {
                    what: "Order::Tolerance",
                    detail: format!("the error tolerance must be ≥ 0, got {tol}"),
                });
            }
            (0..=nmin).find(|&r| error_bound(hsv, r, kind) <= tol).unwrap_or(nmin)
        }
        Order::LargestGap { max_order } => {
            if max_order == 0 {
                return Err(ReduceError::InvalidOption {
                    what: "Order::LargestGap",
                    detail: "max_order must be at least 1".into(),
                });
            }
            let top = max_order.min(nmin);
            let mut best = (top, f64::NEG_INFINITY);
            for r in 1..=top {
                let next = hsv.get(r).copied().unwrap_or(0.0);
                let ratio =
                    if r >= nmin || next <= 0.0 { f64::INFINITY } else { hsv[r - 1] / next };
                if ratio > best.1 {
                    best = (r, ratio);
                }
            }
            best.0
        }
    };
    let tol = equal_tol(hsv);
    let from = r;
    while r > 0 && r < hsv.len() && (hsv[r - 1] - hsv[r]).abs() <= tol {
        r -= 1;
    }
    if r != from {
        moves.push(OrderMove::EqualPair { from, to: r, sigma: hsv[from] });
    }
    Ok(OrderChoice { order: r, requested: order, moves, bound: error_bound(hsv, r, kind) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bound_counts_repeated_values_once() {
        let hsv = [5.0, 2.0, 2.0, 2.0, 1.0];
        assert_eq!(error_bound(&hsv, 1, BoundKind::TwiceTailSum), 6.0);
        assert_eq!(error_bound(&hsv, 4, BoundKind::TailSum), 1.0);
        assert_eq!(error_bound(&hsv, 5, BoundKind::TailSum), 0.0);
        assert_eq!(error_bound(&hsv, 9, BoundKind::TailSum), 0.0);
        assert_eq!(error_bound(&[], 0, BoundKind::TailSum), 0.0);
    }

    #[test]
    fn tolerance_picks_smallest_order_within_bound() {
        let hsv = [10.0, 1.0, 0.1, 0.01];
        let c = select_order(&hsv, 4, Order::Tolerance(0.25), BoundKind::TwiceTailSum).unwrap();
        assert_eq!(c.order, 2); // 2·(0.1 + 0.01) = 0.22 ≤ 0.25 but 2·1.11 > 0.25
        assert!((c.bound - 0.22).abs() < 1e-15);
        let c = select_order(&hsv, 4, Order::Tolerance(0.0), BoundKind::TailSum).unwrap();
        assert_eq!(c.order, 4);
        assert!(c.moves.is_empty());
    }

    #[test]
    fn fixed_order_is_capped_and_moved() {
        let hsv = [4.0, 3.0, 3.0, 3.0, 0.0];
        let c = select_order(&hsv, 4, Order::Fixed(9), BoundKind::TailSum).unwrap();
        assert_eq!(c.order, 4);
        assert_eq!(c.moves, vec![OrderMove::CappedAtMinimal { from: 9, to: 4 }]);
        let c = select_order(&hsv, 4, Order::Fixed(3), BoundKind::TailSum).unwrap();
        assert_eq!(c.order, 1);
        assert_eq!(c.moves, vec![OrderMove::EqualPair { from: 3, to: 1, sigma: 3.0 }]);
        assert_eq!(c.bound, 3.0);
    }

    #[test]
    fn all_equal_moves_to_zero() {
        let hsv = [1.0, 1.0];
        let c = select_order(&hsv, 2, Order::Fixed(1), BoundKind::TwiceTailSum).unwrap();
        assert_eq!(c.order, 0);
        assert_eq!(c.bound, 2.0);
    }

    #[test]
    fn largest_gap() {
        let hsv = [10.0, 9.0, 0.5, 0.4, 0.3];
        let c =
            select_order(&hsv, 5, Order::LargestGap { max_order: 4 }, BoundKind::TailSum).unwrap();
        assert_eq!(c.order, 2);
        let c =
            select_order(&hsv, 5, Order::LargestGap { max_order: 5 }, BoundKind::TailSum).unwrap();
        assert_eq!(c.order, 5);
    }

    #[test]
    fn bad_options() {
        let hsv = [1.0];
        for o in
            [Order::Tolerance(-1.0), Order::Tolerance(f64::NAN), Order::LargestGap { max_order: 0 }]
        {
            assert!(matches!(
                select_order(&hsv, 1, o, BoundKind::TailSum),
                Err(ReduceError::InvalidOption { .. })
            ));
        }
    }
}
