//! Matrix equations of control: Sylvester, Lyapunov (continuous and discrete, and Hammarling's
//! Cholesky-factor form), and the algebraic Riccati equations CARE/DARE by ordered Schur forms
//! of Hamiltonian matrices and symplectic/extended pencils.
//!
//! * [`sylvester`] — `AX + XB = C` (Bartels–Stewart).
//! * [`lyap`], [`dlyap`] — `AX + XAᵀ + Q = 0`, `AXAᵀ − X + Q = 0` (Bartels–Stewart,
//!   Barraud/Kitagawa); [`lyap_cholesky`], [`dlyap_cholesky`] — the Cholesky factor of the
//!   solution for `Q = BBᵀ` without forming it (Hammarling).
//! * [`care`] — `AᵀX + XA − (XB+S)R⁻¹(BᵀX+Sᵀ) + Q = 0` (any nonsingular symmetric `R`,
//!   indefinite for H∞) by the Hamiltonian Schur method (Laub, with Benner's symplectic
//!   balancing) or the extended pencil (Van Dooren, SLICOT `SB02OD`), with Newton–Kleinman
//!   refinement and exact line search (Benner & Byers); [`care_hamiltonian`] —
//!   `AᵀX + XA + XGX + Q = 0` for any symmetric `G` (H∞); [`dare`] — the discrete equation
//!   on the extended symplectic pencil.
//! * [`lqr`], [`dlqr`] — regulator gains; [`gram_c`], [`gram_o`], [`dgram_c`], [`dgram_o`]
//!   and their `_cholesky` factors — Gramians of stable pairs.
//!
//! Every solver returns a struct with the solution and its diagnostics (relative residual,
//! condition or separation estimate, closed-loop poles). Errors are [`RiccatiError`];
//! tolerances are in [`tol`].
//!
//! Architecture invariant: `riccati` knows matrices, not systems (no `Ss` here).

mod care;
mod care_qz;
mod care_schur;
mod check;
mod dare;
pub mod error;
mod gram;
mod hamiltonian_balance;
mod lqr;
mod lyap_bartels_stewart;
mod lyap_hammarling;
mod newton;
mod small;
mod stein;
mod sylvester_bartels_stewart;
mod sylvester_recursive;
pub mod tol;

pub use care::{
    CareMethod, CareOptions, CareProblem, CareSolution, HamiltonianSolution, care, care_hamiltonian,
};
pub use dare::{DareOptions, DareProblem, DareSolution, dare};
pub use error::RiccatiError;
pub use gram::{
    dgram_c, dgram_c_cholesky, dgram_o, dgram_o_cholesky, gram_c, gram_c_cholesky, gram_o,
    gram_o_cholesky,
};
pub use lqr::{dlqr, lqr};
pub use lyap_bartels_stewart::{LyapunovSolution, lyap};
pub use lyap_hammarling::{LyapunovFactor, dlyap_cholesky, lyap_cholesky};
pub use stein::dlyap;
pub use sylvester_bartels_stewart::{SylvesterSolution, sylvester};
