//! The structured singular value μ: bounds for constant matrices and frequency sweeps.
//!
//! $$\mu_\Delta(M) = \bigl(\min\{\bar\sigma(\Delta) : \Delta \in \boldsymbol\Delta,\
//!   \det(I - M\Delta) = 0\}\bigr)^{-1}$$
//!
//! * [`lower_power_iteration`] — [`lower_bound_power`]: Packard–Doyle / Young–Doyle power
//!   iteration with a certified destabilising Δ.
//! * [`mussv`](mod@mussv) — [`mussv()`]: lower and upper bounds of a constant matrix (upper bounds from
//!   `dscale`), with scalings and gap.
//! * [`sweep`] — [`mussv_system`]: bounds over frequency for an `Ss`, rayon-parallel, with
//!   golden-section refinement of the peak.
//! * [`upper_power_scaling`] — the upper bound certified from the power iteration's fixed
//!   point (D with X bᵢ = wᵢ, Cholesky certificate), which lets `mussv` and sweeps skip the
//!   descent when the gap is closed.
//! * [`tol`] — every tolerance of the crate; errors are [`MuError`].
//!
//! Architecture invariant: `mu` computes bounds only; D-scale fitting and synthesis live in
//! `dscale` and `synth`. Conventions are MATLAB `mussv`'s (see [`dscale::BlockStructure`]).

pub mod error;
pub mod lower_power_iteration;
pub mod tol;

pub use error::MuError;
pub use lower_power_iteration::{LowerBound, LowerOptions, PowerVectors, lower_bound_power};
pub mod mussv;
pub mod sweep;
pub mod upper_power_scaling;

pub use mussv::{MuBounds, MussvOptions, UpperChoice, mussv};
pub use sweep::{MuSweep, Refinement, SweepOptions, mussv_system};
