//! Code generation of a discrete-time controller step function.
//!
//! Every generated implementation computes, once per sample,
//!
//! $$ v = C x + D y,\qquad u = \operatorname{sat}(v),\qquad x \leftarrow A x + B y + L\,(u - v) $$
//!
//! where `y` is the controller input (the measurements, length `P` = controller inputs), `u`
//! its output (the commands, length `M` = controller outputs), `sat` clamps each output to its
//! optional `[lower, upper]` limits, and `L` is the optional back-calculation anti-windup gain
//! (Åström & Hägglund, *Advanced PID Control*, ISA 2006, §3.5; Åström & Wittenmark,
//! *Computer-Controlled Systems*, 3rd ed., §9.4): while an output saturates, the difference
//! `u − v` is fed back into the state so that the controller's state tracks what the plant
//! actually receives instead of winding up. `L` is expressed in the coordinates of the
//! system handed to the generator (map a gain designed for other coordinates with
//! [`Realized::transform_gain`](crate::Realized::transform_gain)); a common choice for a
//! controller with invertible `D` is the "observer" gain `L = B D⁻¹`, and `L = 0` (none)
//! leaves the linear law unchanged. Without saturation the recursion is exactly the
//! state-space model `x_{k+1} = A x_k + B y_k`, `u_k = C x_k + D y_k` that
//! `statespace::time::lsim` simulates.
//!
//! Structure exploited: for each row of `A` only the columns between its first and last
//! non-zero entry are visited (row bands). For a modal (block-diagonal) realization the band
//! of a row is its own 1×1 or 2×2 block, so the state update costs `O(n)` instead of `O(n²)`;
//! for a dense matrix the bands are the full rows and the loop is the plain product.
//!
//! The matrices are emitted as constant arrays with full precision: 17 significant digits for
//! `double`/`f64` (exact), 9 for `float`/`f32` (the exact `f32` rounding of each entry).
//! Nothing allocates; the state is a fixed-size array owned by the caller.

mod c99;
mod rust;

pub use c99::{CCode, generate_c};
pub use rust::{RustCode, generate_rust};

use faer::{Mat, MatRef};
use statespace::{Ss, Time};

use crate::error::{ExportError, Result, check_finite, check_shape};
use crate::ident::{check_identifier, f32_9, f64_17};

/// Arithmetic of the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// `double` / `f64`.
    #[default]
    Double,
    /// `float` / `f32` (coefficients rounded to single precision).
    Single,
}

/// Per-output saturation limits `lower[i] ≤ u[i] ≤ upper[i]`; use `±∞` for no limit on a side.
#[derive(Debug, Clone, PartialEq)]
pub struct Saturation {
    /// Lower limits, one per controller output.
    pub lower: Vec<f64>,
    /// Upper limits, one per controller output.
    pub upper: Vec<f64>,
}

impl Saturation {
    /// Symmetric limits `−limit[i] ≤ u[i] ≤ limit[i]`.
    pub fn symmetric(limit: &[f64]) -> Self {
        Saturation { lower: limit.iter().map(|l| -l).collect(), upper: limit.to_vec() }
    }
}

/// Back-calculation anti-windup gain `L` (`n×M`): `x ← Ax + By + L(u_sat − u)`.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiWindup {
    /// The gain, states × controller outputs, in the coordinates of the generated system.
    pub gain: Mat<f64>,
}

/// Options of [`generate_c`] and [`generate_rust`].
#[derive(Debug, Clone, PartialEq)]
pub struct CodegenOptions {
    /// Name of the controller: the C prefix (`<name>_step`, `struct <name>_state`) and the
    /// Rust module / file name. See [`check_identifier`](crate::check_identifier).
    pub name: String,
    /// `double` or `float`.
    pub precision: Precision,
    /// Optional output limits.
    pub saturation: Option<Saturation>,
    /// Optional anti-windup gain (needs `saturation`).
    pub anti_windup: Option<AntiWindup>,
    /// Provenance lines written as comments at the top (source file, design, reduction…).
    pub provenance: Vec<String>,
}

impl Default for CodegenOptions {
    fn default() -> Self {
        CodegenOptions {
            name: "controller".into(),
            precision: Precision::Double,
            saturation: None,
            anti_windup: None,
            provenance: Vec::new(),
        }
    }
}

/// Everything a generator needs, checked and in row-major form.
pub(crate) struct Plan {
    pub(crate) name: String,
    pub(crate) single: bool,
    pub(crate) n: usize,
    /// Controller inputs (measurements y).
    pub(crate) ny: usize,
    /// Controller outputs (commands u).
    pub(crate) nu: usize,
    pub(crate) ts: f64,
    pub(crate) a: Vec<Vec<f64>>,
    pub(crate) b: Vec<Vec<f64>>,
    pub(crate) c: Vec<Vec<f64>>,
    pub(crate) d: Vec<Vec<f64>>,
    /// Anti-windup gain (n×nu) if any.
    pub(crate) l: Option<Vec<Vec<f64>>>,
    /// Per output `(lower, upper)`, `None` for an infinite side.
    pub(crate) limits: Vec<(Option<f64>, Option<f64>)>,
    /// Row bands of `A`: columns `lo[i]..hi[i]` hold every non-zero of row `i`.
    pub(crate) band: Vec<(usize, usize)>,
    /// `true` when every band is the full row (plain dense loop).
    pub(crate) dense: bool,
    pub(crate) comments: Vec<String>,
    pub(crate) input_names: Vec<String>,
    pub(crate) output_names: Vec<String>,
}

fn rows(m: MatRef<'_, f64>) -> Vec<Vec<f64>> {
    (0..m.nrows()).map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect()).collect()
}

impl Plan {
    /// Checks `sys` and `opts` and lays the data out for the generators.
    pub(crate) fn new(sys: &Ss, opts: &CodegenOptions) -> Result<Plan> {
        check_identifier(&opts.name)?;
        let Time::Discrete { ts } = sys.time() else {
            return Err(ExportError::NotDiscrete);
        };
        let (n, ny, nu) = (sys.nstates(), sys.ninputs(), sys.noutputs());
        if ny == 0 || nu == 0 {
            return Err(ExportError::NoSignals { inputs: ny, outputs: nu });
        }
        let mut limits = vec![(None, None); nu];
        if let Some(s) = &opts.saturation {
            for (what, v) in
                [("saturation lower limits", &s.lower), ("saturation upper limits", &s.upper)]
            {
                if v.len() != nu {
                    return Err(ExportError::DimensionMismatch {
                        what,
                        rows: v.len(),
                        cols: 1,
                        expected_rows: nu,
                        expected_cols: 1,
                    });
                }
            }
            for i in 0..nu {
                let (lo, hi) = (s.lower[i], s.upper[i]);
                if lo.is_nan()
                    || hi.is_nan()
                    || lo > hi
                    || lo == f64::INFINITY
                    || hi == f64::NEG_INFINITY
                {
                    return Err(ExportError::BadLimits { index: i, lower: lo, upper: hi });
                }
                limits[i] = (lo.is_finite().then_some(lo), hi.is_finite().then_some(hi));
            }
        }
        let l = match &opts.anti_windup {
            None => None,
            Some(aw) => {
                if opts.saturation.is_none() {
                    return Err(ExportError::AntiWindupWithoutSaturation);
                }
                check_shape("anti-windup gain L", aw.gain.as_ref(), n, nu)?;
                check_finite("anti-windup gain L", aw.gain.as_ref())?;
                Some(rows(aw.gain.as_ref()))
            }
        };
        let a = rows(sys.a());
        let band: Vec<(usize, usize)> = a
            .iter()
            .map(|r| match (r.iter().position(|&v| v != 0.0), r.iter().rposition(|&v| v != 0.0)) {
                (Some(lo), Some(hi)) => (lo, hi + 1),
                _ => (0, 0),
            })
            .collect();
        let dense = band.iter().all(|&(lo, hi)| lo == 0 && hi == n);
        let mut comments = opts.provenance.clone();
        comments.push(format!(
            "{n} states, {ny} inputs y ({}), {nu} outputs u ({}), sample time {ts} s.",
            sys.input_names().join(", "),
            sys.output_names().join(", ")
        ));
        Ok(Plan {
            name: opts.name.clone(),
            single: opts.precision == Precision::Single,
            n,
            ny,
            nu,
            ts,
            a,
            b: rows(sys.b()),
            c: rows(sys.c()),
            d: rows(sys.d()),
            l,
            limits,
            band,
            dense,
            comments,
            input_names: sys.input_names().to_vec(),
            output_names: sys.output_names().to_vec(),
        })
    }

    /// A number literal body in the plan's precision (without any suffix).
    pub(crate) fn num(&self, x: f64) -> String {
        if self.single { f32_9(x) } else { f64_17(x) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    fn kd() -> Ss {
        Ss::new_discrete(
            mat![[0.5, 0.0], [0.0, 0.25]],
            mat![[1.0], [1.0]],
            mat![[1.0, 1.0]],
            mat![[0.0]],
            0.01,
        )
        .unwrap()
    }

    #[test]
    fn plan_checks_arguments() {
        let ok = CodegenOptions { name: "k".into(), ..Default::default() };
        let p = Plan::new(&kd(), &ok).unwrap();
        assert_eq!(p.band, vec![(0, 1), (1, 2)]);
        assert!(!p.dense);
        let cont = Ss::new(mat![[-1.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]]).unwrap();
        assert!(matches!(Plan::new(&cont, &ok), Err(ExportError::NotDiscrete)));
        let bad_name = CodegenOptions { name: "int".into(), ..Default::default() };
        assert!(matches!(Plan::new(&kd(), &bad_name), Err(ExportError::InvalidName { .. })));
        let sat = |lo: f64, hi: f64| CodegenOptions {
            name: "k".into(),
            saturation: Some(Saturation { lower: vec![lo], upper: vec![hi] }),
            ..Default::default()
        };
        assert!(Plan::new(&kd(), &sat(-1.0, f64::INFINITY)).is_ok());
        assert!(matches!(
            Plan::new(&kd(), &sat(1.0, -1.0)),
            Err(ExportError::BadLimits { index: 0, .. })
        ));
        assert!(matches!(
            Plan::new(&kd(), &sat(f64::NAN, 1.0)),
            Err(ExportError::BadLimits { .. })
        ));
        let two = CodegenOptions {
            name: "k".into(),
            saturation: Some(Saturation::symmetric(&[1.0, 2.0])),
            ..Default::default()
        };
        assert!(matches!(
            Plan::new(&kd(), &two),
            Err(ExportError::DimensionMismatch { rows: 2, expected_rows: 1, .. })
        ));
        let aw_only = CodegenOptions {
            name: "k".into(),
            anti_windup: Some(AntiWindup { gain: Mat::zeros(2, 1) }),
            ..Default::default()
        };
        assert!(matches!(
            Plan::new(&kd(), &aw_only),
            Err(ExportError::AntiWindupWithoutSaturation)
        ));
        let aw_bad = CodegenOptions {
            anti_windup: Some(AntiWindup { gain: Mat::zeros(3, 1) }),
            ..sat(-1.0, 1.0)
        };
        assert!(matches!(
            Plan::new(&kd(), &aw_bad),
            Err(ExportError::DimensionMismatch { rows: 3, .. })
        ));
        let no_out =
            Ss::new_discrete(mat![[0.5]], mat![[1.0]], Mat::zeros(0, 1), Mat::zeros(0, 1), 0.1)
                .unwrap();
        assert!(matches!(
            Plan::new(&no_out, &ok),
            Err(ExportError::NoSignals { inputs: 1, outputs: 0 })
        ));
    }
}
