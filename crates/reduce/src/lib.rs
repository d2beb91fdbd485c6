//! Model and controller reduction.
//!
//! * [`hsvd`] — Hankel singular values by the square-root method (Cholesky factors of the
//!   Gramians, never their product).
//! * [`balanced_truncation`] (`balred`) — balanced truncation and singular perturbation
//!   approximation, square-root and balancing-free square-root projections, with the a
//!   priori bound `2Σσᵢ`.
//! * [`hankel_norm_approximation`] (`hankelmr`) — Glover's optimal Hankel-norm
//!   approximation with the `D₀` that attains the bound `Σσᵢ`.
//! * [`split`] — stable/antistable decomposition; unstable models are split, their stable
//!   part reduced and the antistable part kept (reported in [`Reduced`]).
//! * [`order`] — choosing the order (fixed, by error tolerance, by a gap), moving an order
//!   that splits equal Hankel singular values.
//! * [`controller`] — reduce a controller and check the closed loop it makes.
//!
//! Errors are [`ReduceError`]; tolerances are in [`tol`].
//!
//! Architecture invariant: `reduce` builds on `statespace` (models, interconnection) and
//! `riccati` (Gramian factors) and is used by synthesis; it never prints.

mod balanced_truncation;
pub mod controller;
pub mod error;
mod hankel_glover;
mod hsv;
pub mod order;
mod reduced;
pub mod split;
pub mod tol;

pub use balanced_truncation::{BalredOptions, Method, balanced_truncation};
pub use error::ReduceError;
pub use hankel_glover::{HankelOptions, hankel_norm_approximation};
pub use hsv::{HankelSingularValues, hsvd};
pub use order::{BoundKind, Order, OrderChoice, OrderMove};
pub use reduced::{Algorithm, Projection, Reduced, SplitInfo};
