//! # dkit — robust control design
//!
//! The facade crate: it re-exports dkit's layers so that one dependency gives the whole
//! toolkit, while each layer stays usable on its own.
//!
//! | module | layer |
//! |---|---|
//! | [`linalg`] | ordered real/complex Schur and QZ forms, `expm`, balancing, condition estimates |
//! | [`riccati`] | Sylvester, Lyapunov, CARE/DARE, LQR, Gramians |
//! | [`statespace`] | `Ss`/`Tf` models, interconnection, analysis, frequency and time responses |
//! | [`dsl`] | the `.mu` design language |
//!
//! See `docs/ARCHITECTURE.md` for the crate map and its invariants.

pub use dsl;
pub use linalg;
pub use riccati;
pub use statespace;
