//! Matrix equations of control: Sylvester, Lyapunov (continuous and discrete, and Hammarling's
//! Cholesky-factor form), and the algebraic Riccati equations CARE/DARE by ordered Schur forms
//! of Hamiltonian matrices and symplectic/extended pencils.
//!
//! Architecture invariant: `riccati` knows matrices, not systems (no `Ss` here).
