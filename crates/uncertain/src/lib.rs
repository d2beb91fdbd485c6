//! Uncertain parameters and dynamics as linear fractional transformations (LFTs).
//!
//! A user says "the motor's R/L is 10 ± 15 %" and gets the pair (M, Δ) of
//! $$ y = F_u(M, \Delta)\,u = \bigl(M_{22} + M_{21}\Delta(I - M_{11}\Delta)^{-1}M_{12}\bigr)u,
//!    \qquad \Delta = \operatorname{diag}(\delta_1 I_{k_1}, \dots, \hat\Delta_j, \dots), $$
//! without doing LFT algebra by hand.
//!
//! * [`atom`] — named atoms [`ureal`], [`ucomplex`], [`ultidyn`] with their normalised
//!   blocks (|δ| ≤ 1 is the stated range; see the module for the affine/bilinear maps).
//! * [`uss`] — [`Uss`] (and [`Umat`], a static `Uss`): M as an [`statespace::Ss`] plus the atoms in Δ
//!   order with their repetitions; an atom used k times is one repeated block of size k.
//! * [`algebra`] — `plus`, `minus`, `times`, `scale`, `inverse`, [`series`], [`parallel`],
//!   [`feedback`], [`star`], [`lft_lower`], concatenations and [`uconnect`], all by
//!   combining the LFTs.
//! * [`utf`](mod@utf) — [`utf()`]: an uncertain transfer function from uncertain coefficients.
//! * [`lftdata`](mod@lftdata) — [`lftdata()`], [`usubs`], [`usample`].
//! * [`robstab`](mod@robstab) — [`robstab()`]: robust stability margin with the destabilising
//!   perturbation in the atoms' own units.
//! * [`wcgain`](mod@wcgain) — [`wcgain()`] (worst-case gain bounds by skewed-μ bisection) and
//!   [`robperf`] (robust performance margin with a full performance block).
//! * [`tol`] — every tolerance of the crate; errors are [`UncertainError`].
//!
//! Architecture invariant: `uncertain` builds on `statespace` (models), `dscale` (block
//! structures) and `mu` (bounds); it never prints and never touches the file system.
//!
//! # Example: the joint model with structural perturbation
//! The joint of the paper, G(s) = b/(s² + (R/L) s + a) with a = 1/16 ± 15 %, b = 1.2 ± 15 %
//! and the motor's R/L = 10 ± 15 %. Pulling out the three parameters gives
//! Δ = diag(δ_{R/L}, δ_a, δ_b) (three real 1×1 blocks, in the order the coefficients enter)
//! and, with the state (x, ẋ),
//! $$ M = \left[\begin{array}{cc|ccc|c}
//!   0 & 1 & 0 & 0 & 0 & 0 \\
//!   -\tfrac1{16} & -10 & -1.5 & -0.009375 & 0 & 1 \\ \hline
//!   0 & 1 & 0 & 0 & 0 & 0 \\
//!   1 & 0 & 0 & 0 & 0 & 0 \\
//!   1 & 0 & 0 & 0 & 0 & 0 \\ \hline
//!   1.2 & 0 & 0 & 0 & 0.18 & 0
//! \end{array}\right] $$
//! (blocks A, B = [B_Δ B_u], C = [C_Δ; C_y], D): each δ enters with half its range
//! (1.5 = 15 % of 10, 0.009375 = 15 % of 1/16, 0.18 = 15 % of 1.2).
//!
//! ```
//! use dscale::Block;
//! use faer::mat;
//! use testkit::approx::assert_mat_close;
//! use uncertain::{Range, lftdata, robstab, ureal, utf, RobustOptions};
//!
//! let a = ureal("a", 1.0 / 16.0, Range::Percent(15.0))?;
//! let b = ureal("b", 1.2, Range::Percent(15.0))?;
//! let rl = ureal("R/L", 10.0, Range::Percent(15.0))?;
//! let g = utf(&[b], &[1.0.into(), rl, a])?;
//!
//! let data = lftdata(&g)?;
//! let names: Vec<&str> = data.atoms.iter().map(|i| i.atom.name()).collect();
//! assert_eq!(names, ["R/L", "a", "b"]);
//! assert_eq!(data.structure.blocks(), &[Block::RepeatedReal { size: 1 }; 3]);
//! let m = &data.m;
//! assert_mat_close(m.a(), mat![[0.0, 1.0], [-1.0 / 16.0, -10.0]].as_ref(), 1e-14, 0.0);
//! assert_mat_close(m.b(), mat![[0.0, 0.0, 0.0, 0.0], [-1.5, -0.009375, 0.0, 1.0]].as_ref(), 1e-14, 0.0);
//! assert_mat_close(m.c(), mat![[0.0, 1.0], [1.0, 0.0], [1.0, 0.0], [1.2, 0.0]].as_ref(), 1e-14, 0.0);
//! let mut d = faer::Mat::<f64>::zeros(4, 4);
//! d[(3, 2)] = 0.18;
//! assert_mat_close(m.d(), d.as_ref(), 1e-14, 0.0);
//!
//! // Every plant in the box is stable; stability is lost when R/L or a reaches 0, i.e. at
//! // 1/0.15 ≈ 6.67 times the stated ranges.
//! let coarse = RobustOptions { points_per_decade: 3, ..RobustOptions::default() };
//! let r = robstab(&g, &coarse)?;
//! assert!((r.margin_upper - 1.0 / 0.15).abs() < 1e-4);
//! assert!(r.margin_lower > 1.0 && r.margin_lower <= r.margin_upper);
//! # Ok::<(), uncertain::UncertainError>(())
//! ```

pub mod algebra;
pub mod atom;
pub mod error;
pub mod lftdata;
pub mod robstab;
pub mod tol;
pub mod uss;
pub mod utf;
pub mod wcgain;

pub use algebra::{
    feedback, lft_lower, parallel, series, star, uappend, uconnect, uhconcat, uvconcat,
};
pub use atom::{Atom, AtomKind, Range};
pub use error::{Result, UncertainError};
pub use lftdata::{AtomInfo, AtomValue, LftData, lftdata, sample_values, usample, usubs};
pub use robstab::{RobStab, RobustOptions, WorstValue, robstab};
pub use uss::{Occurrence, Umat, Uss, ucomplex, ultidyn, ultidyn_weighted, ureal};
pub use utf::utf;
pub use wcgain::{GainPoint, RobPerf, WcGain, robperf, wcgain};
