//! System norms.
//!
//! * [`hinfnorm`] — `‖G‖∞ = sup_ω σ̄(G(jω))` with the peak frequency, by the quadratically
//!   convergent Hamiltonian iteration of Bruinsma & Steinbuch (1990) ([`hinf_bruinsma_steinbuch`]).
//! * [`h2norm`] — `‖G‖₂` from the Cholesky factor of a Gramian (Hammarling) ([`h2`]).
//!
//! Both work for continuous and discrete models. An unstable model has infinite norms, which
//! are returned as `f64::INFINITY` in an `Ok` result (an outcome, not bad input).

pub mod h2;
pub mod hinf_bruinsma_steinbuch;

pub use h2::{H2Norm, h2norm};
pub use hinf_bruinsma_steinbuch::{HinfNorm, hinfnorm};

use crate::model::Ss;
use faer::linalg::solvers::Solve;
use faer::{Mat, c64};

/// `G(s) = C(sI − A)⁻¹B + D` by a dense complex LU with partial pivoting (`O(n³)` per point).
/// The fallback where the Hessenberg path of [`crate::freq`] declares `s` a pole although the
/// model is stable, and the independent reference of the unit tests; entries are non-finite
/// when `sI − A` is exactly singular.
pub(crate) fn dense_response(sys: &Ss, s: c64) -> Mat<c64> {
    let n = sys.nstates();
    let cplx = |x: f64| c64::new(x, 0.0);
    let m = Mat::<c64>::from_fn(n, n, |i, j| {
        let diag = if i == j { s } else { c64::new(0.0, 0.0) };
        diag - cplx(sys.a()[(i, j)])
    });
    let b = Mat::<c64>::from_fn(n, sys.ninputs(), |i, j| cplx(sys.b()[(i, j)]));
    let x = m.partial_piv_lu().solve(&b);
    let c = Mat::<c64>::from_fn(sys.noutputs(), n, |i, j| cplx(sys.c()[(i, j)]));
    let d = Mat::<c64>::from_fn(sys.noutputs(), sys.ninputs(), |i, j| cplx(sys.d()[(i, j)]));
    &c * &x + d
}
