//! Assembly of small dense SDPs `min qᵀz s.t. A z + s = b, s ∈ K` from linear (matrix)
//! inequalities in z, and their solution with clarabel (Goulart & Chen 2024, "Clarabel: an
//! interior-point solver for conic programs with quadratic objectives", arXiv:2405.12762).
//!
//! Each constraint appends rows to A and b and one cone to K, in order:
//! * `Σ aₖ zₖ = c` — zero cone, rows `a`, `b = c`;
//! * `Σ aₖ zₖ + c ≥ 0` — nonnegative cone, rows `−a`, `b = c`;
//! * `F₀ + Σ zₖ Fₖ ⪰ 0` (Hermitian) — PSD triangle cone of the real embedding, rows
//!   `−svec(Fₖ)`, `b = svec(F₀)` (see [`super::svec`]).

use super::svec::{is_real, svec_sparse, triangle_len};
use crate::error::DscaleError;
use crate::tol;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus as ClarabelStatus, SupportedConeT,
};
#[cfg(test)]
use faer::Mat;
use faer::{MatRef, c64};

/// An SDP under construction.
pub(crate) struct SdpBuilder {
    nvars: usize,
    rows: usize,
    ti: Vec<usize>,
    tj: Vec<usize>,
    tv: Vec<f64>,
    b: Vec<f64>,
    cones: Vec<SupportedConeT<f64>>,
}

/// How clarabel ended, reduced to what the bounds need.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SdpOutcome {
    /// `Solved`.
    Solved,
    /// `AlmostSolved`: reduced accuracy.
    AlmostSolved,
    /// Anything else.
    Failed(crate::bound::SdpFailure),
}

/// Primal solution and status of one SDP.
pub(crate) struct SdpSolution {
    pub(crate) z: Vec<f64>,
    pub(crate) outcome: SdpOutcome,
}

impl SdpBuilder {
    /// An SDP in `nvars` variables with no constraints.
    pub(crate) fn new(nvars: usize) -> SdpBuilder {
        SdpBuilder {
            nvars,
            rows: 0,
            ti: Vec::new(),
            tj: Vec::new(),
            tv: Vec::new(),
            b: Vec::new(),
            cones: Vec::new(),
        }
    }

    fn push(&mut self, col: usize, v: f64) {
        if v != 0.0 {
            self.ti.push(self.rows);
            self.tj.push(col);
            self.tv.push(v);
        }
    }

    /// `Σ aₖ z_{k} = c` for `a = [(k, aₖ)]`.
    pub(crate) fn add_equality(&mut self, a: &[(usize, f64)], c: f64) {
        for &(k, v) in a {
            self.push(k, v);
        }
        self.b.push(c);
        self.rows += 1;
        self.cones.push(SupportedConeT::ZeroConeT(1));
    }

    /// `Σ aₖ z_{k} + c ≥ 0`.
    pub(crate) fn add_nonnegative(&mut self, a: &[(usize, f64)], c: f64) {
        for &(k, v) in a {
            self.push(k, -v);
        }
        self.b.push(c);
        self.rows += 1;
        self.cones.push(SupportedConeT::NonnegativeConeT(1));
    }

    /// `F₀ + Σ z_{k} Fₖ ⪰ 0` for Hermitian n×n `F₀` (`None` = 0) and `coeffs = [(k, Fₖ)]`.
    /// Kept real n×n when every matrix is real, embedded as 2n×2n otherwise; a real 1×1 LMI
    /// becomes a nonnegativity constraint.
    pub(crate) fn add_lmi(
        &mut self,
        f0: Option<MatRef<'_, c64>>,
        coeffs: &[(usize, MatRef<'_, c64>)],
    ) {
        let Some(n) = f0.map(|f| f.nrows()).or_else(|| coeffs.first().map(|(_, f)| f.nrows()))
        else {
            return;
        };
        let real = f0.is_none_or(is_real) && coeffs.iter().all(|(_, f)| is_real(*f));
        let dim = if real { n } else { 2 * n };
        let len = triangle_len(dim);
        let base = self.rows;
        for &(k, f) in coeffs {
            for (idx, v) in svec_sparse(f, real) {
                self.ti.push(base + idx);
                self.tj.push(k);
                self.tv.push(-v);
            }
        }
        let mut bb = vec![0.0; len];
        if let Some(f0) = f0 {
            for (idx, v) in svec_sparse(f0, real) {
                bb[idx] = v;
            }
        }
        self.b.extend(bb);
        self.rows += len;
        self.cones.push(if dim == 1 {
            SupportedConeT::NonnegativeConeT(1)
        } else {
            SupportedConeT::PSDTriangleConeT(dim)
        });
    }

    /// Solves `min qᵀz` over the constraints.
    ///
    /// # Errors
    /// [`DscaleError::SdpSetup`] when clarabel rejects the data (a bug of the caller).
    pub(crate) fn solve(&self, q: &[f64]) -> Result<SdpSolution, DscaleError> {
        let p = CscMatrix::<f64>::zeros((self.nvars, self.nvars));
        let a = CscMatrix::new_from_triplets(
            self.rows,
            self.nvars,
            self.ti.clone(),
            self.tj.clone(),
            self.tv.clone(),
        );
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .tol_gap_abs(tol::SDP_TOL)
            .tol_gap_rel(tol::SDP_TOL)
            .tol_feas(tol::SDP_TOL)
            .build()
            .map_err(|e| DscaleError::SdpSetup { detail: e.to_string() })?;
        let mut solver = DefaultSolver::new(&p, q, &a, &self.b, &self.cones, settings)
            .map_err(|e| DscaleError::SdpSetup { detail: e.to_string() })?;
        solver.solve();
        let sol = &solver.solution;
        use crate::bound::SdpFailure as F;
        let outcome = match sol.status {
            ClarabelStatus::Solved => SdpOutcome::Solved,
            ClarabelStatus::AlmostSolved => SdpOutcome::AlmostSolved,
            ClarabelStatus::PrimalInfeasible | ClarabelStatus::AlmostPrimalInfeasible => {
                SdpOutcome::Failed(F::PrimalInfeasible)
            }
            ClarabelStatus::DualInfeasible | ClarabelStatus::AlmostDualInfeasible => {
                SdpOutcome::Failed(F::DualInfeasible)
            }
            ClarabelStatus::MaxIterations | ClarabelStatus::MaxTime => {
                SdpOutcome::Failed(F::IterationLimit)
            }
            _ => SdpOutcome::Failed(F::NumericalError),
        };
        Ok(SdpSolution { z: sol.x.clone(), outcome })
    }
}

/// A Hermitian matrix from a real-valued closure.
#[cfg(test)]
pub(crate) fn real_mat(n: usize, f: impl Fn(usize, usize) -> f64) -> Mat<c64> {
    Mat::from_fn(n, n, |i, j| c64::new(f(i, j), 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use lapack_faer as _;

    #[test]
    fn smallest_eigenvalue_of_a_hermitian_matrix_as_an_sdp() {
        // max t s.t. H − t I ⪰ 0 has optimum λ_min(H); H = [[2, j], [−j, 2]] has λ = 1, 3.
        let h = Mat::from_fn(2, 2, |i, j| match (i, j) {
            (0, 1) => c64::new(0.0, 1.0),
            (1, 0) => c64::new(0.0, -1.0),
            _ => c64::new(2.0, 0.0),
        });
        let minus_i = real_mat(2, |i, j| if i == j { -1.0 } else { 0.0 });
        let mut b = SdpBuilder::new(1);
        b.add_lmi(Some(h.as_ref()), &[(0, minus_i.as_ref())]);
        let sol = b.solve(&[-1.0]).unwrap();
        assert_eq!(sol.outcome, SdpOutcome::Solved);
        assert!((sol.z[0] - 1.0).abs() < 1e-7, "{}", sol.z[0]);
    }

    #[test]
    fn equality_and_nonnegativity_rows() {
        // min z0 s.t. z0 + z1 = 1, z1 ≤ 0.25 (0.25 − z1 ≥ 0), z0 ≥ 0 → z0 = 0.75.
        let mut b = SdpBuilder::new(2);
        b.add_equality(&[(0, 1.0), (1, 1.0)], 1.0);
        b.add_nonnegative(&[(1, -1.0)], 0.25);
        b.add_nonnegative(&[(0, 1.0)], 0.0);
        let sol = b.solve(&[1.0, 0.0]).unwrap();
        assert_eq!(sol.outcome, SdpOutcome::Solved);
        assert!((sol.z[0] - 0.75).abs() < 1e-7);
        assert!((sol.z[1] - 0.25).abs() < 1e-7);
    }
}
