//! `std::ops` on `&Ss`, with MATLAB meanings.
//!
//! * `&g2 * &g1` — series, `g1` first then `g2` ([`series`]`(g1, g2)`);
//! * `&g1 + &g2`, `&g1 - &g2` — parallel sum and difference;
//! * `-&g` — negation; `&g * k` and `k * &g` — scalar gain.
//!
//! Combining models can fail (sizes, time domains), and a library never panics on bad
//! input, so every operator returns [`Result<Ss>`](crate::error::Result): write
//! `(&g2 * &g1)?`. The named functions are the main API; the operators are shorthand.

use super::algebra::{difference, negate, parallel, scale, series};
use crate::error::Result;
use crate::model::Ss;
use std::ops::{Add, Mul, Neg, Sub};

impl Add<&Ss> for &Ss {
    type Output = Result<Ss>;
    /// `self + rhs` (see [`parallel`]).
    fn add(self, rhs: &Ss) -> Result<Ss> {
        parallel(self, rhs)
    }
}

impl Sub<&Ss> for &Ss {
    type Output = Result<Ss>;
    /// `self − rhs` (see [`difference`]).
    fn sub(self, rhs: &Ss) -> Result<Ss> {
        difference(self, rhs)
    }
}

impl Mul<&Ss> for &Ss {
    type Output = Result<Ss>;
    /// `self · rhs`: `rhs` first, then `self` (see [`series`]).
    fn mul(self, rhs: &Ss) -> Result<Ss> {
        series(rhs, self)
    }
}

impl Mul<f64> for &Ss {
    type Output = Result<Ss>;
    /// `k · self` (see [`scale`]).
    fn mul(self, k: f64) -> Result<Ss> {
        scale(self, k)
    }
}

impl Mul<&Ss> for f64 {
    type Output = Result<Ss>;
    /// `self · g` (see [`scale`]).
    fn mul(self, g: &Ss) -> Result<Ss> {
        scale(g, self)
    }
}

impl Neg for &Ss {
    type Output = Result<Ss>;
    /// `−self` (see [`negate`]).
    fn neg(self) -> Result<Ss> {
        negate(self)
    }
}
