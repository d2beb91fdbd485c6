//! Interconnection of state-space models.
//!
//! * [`algebra`] — [`series`], [`parallel`], [`difference`], [`append`] (block diagonal),
//!   [`hconcat`] / [`vconcat`], [`inverse`], [`transpose`] (dual), gains ([`scale`],
//!   [`scale_input`], [`scale_output`], [`negate`]) and sub-systems ([`select`],
//!   [`select_by_name`]).
//! * [`feedback`](mod@feedback) — [`feedback()`], [`feedback_channels`] and the static loop closure
//!   that every interconnection below reduces to.
//! * [`lft`] — lower and upper linear fractional transformations ([`lft_lower`],
//!   [`lft_upper`]) and the Redheffer star product ([`star`]).
//! * [`connect`](mod@connect) — [`connect()`] by signal names with summing junctions ([`Sum`]), as
//!   MATLAB `connect` / μ-Tools `sysic`.
//!
//! Conventions follow MATLAB: `series(g1, g2)` is `g1` then `g2`, i.e. `g2 * g1`; negative
//! feedback `feedback(g, k)` is `G (I + K G)⁻¹`; `lft_lower(p, k, …)` closes the last outputs
//! and inputs of `p`. Every function takes `&Ss` and returns [`Result<Ss>`](crate::error::Result);
//! the `std::ops` operators on `&Ss` ([`ops`]) return `Result<Ss>` too, because combining
//! models can fail and bad input never panics.
//!
//! Time domains must agree ([`SsError::TimeDomainMismatch`](crate::SsError::TimeDomainMismatch)
//! otherwise), except that continuous-time static gains (no states, as [`Ss::gain`](crate::Ss::gain)
//! builds them) fit any domain. Loop matrices are declared singular by the rule of
//! [`crate::tol::SINGULAR_RCOND_FACTOR`].

pub mod algebra;
pub mod connect;
pub mod feedback;
pub mod lft;
pub mod ops;
mod util;

pub use algebra::{
    append, difference, hconcat, inverse, negate, parallel, scale, scale_input, scale_output,
    select, select_by_name, series, transpose, vconcat,
};
pub use connect::{Sum, SumSign, connect};
pub use feedback::{FeedbackSign, feedback, feedback_channels};
pub use lft::{lft_lower, lft_upper, star};

#[cfg(test)]
mod tests;
