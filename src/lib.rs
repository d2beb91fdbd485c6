//! # dkit — robust control design
//!
//! The facade crate: it re-exports dkit's layers so that one dependency gives the whole
//! toolkit, while each layer stays usable on its own.
//!
//! | module | layer |
//! |---|---|
//! | [`linalg`] | ordered real/complex Schur and QZ forms, `expm`, `logm`, balancing, condition estimates |
//! | [`riccati`] | Sylvester, Lyapunov, CARE/DARE, LQR, Gramians |
//! | [`statespace`] | `Ss`/`Tf` models, interconnection, analysis, frequency and time responses, H∞/H2 norms |
//! | [`reduce`] | Hankel singular values, balanced truncation, Hankel-norm approximation |
//! | [`dscale`] | block structures, μ upper bounds (fast and LMI), D-scale fitting |
//! | [`mu`] | μ lower bounds, `mussv`, frequency sweeps |
//! | [`uncertain`] | uncertain parameters and dynamics as LFTs, robust stability and performance |
//! | [`synth`] | hinfsyn, h2syn, mixed-sensitivity helpers, musyn |
//! | [`export`] | controller export: JSON, MATLAB, C99 and `no_std` Rust code |
//! | [`dsl`] | the `.mu` design language |
//!
//! See `docs/ARCHITECTURE.md` for the crate map and its invariants.

pub use dscale;
pub use dsl;
pub use export;
pub use linalg;
pub use mu;
pub use reduce;
pub use riccati;
pub use statespace;
pub use synth;
pub use uncertain;
