//! The whole export pipeline in one call: discretize → realize → JSON, `.m`, C and Rust.

use statespace::Ss;

use crate::codegen::{AntiWindup, CCode, CodegenOptions, Precision, RustCode, Saturation};
use crate::discretize::{DiscretizationReport, DiscretizeOptions};
use crate::error::Result;
use crate::realization::{Realization, Realized};

/// Options of [`export_controller`].
#[derive(Debug, Clone, PartialEq)]
pub struct ExportOptions {
    /// Controller name: C prefix, Rust module, MATLAB variable.
    pub name: String,
    /// Sample time of the implementation, seconds.
    pub ts: f64,
    /// Discretization method and report settings.
    pub discretization: DiscretizeOptions,
    /// State coordinates of the generated code (of the *discrete* controller).
    pub realization: Realization,
    /// `double` or `float`.
    pub precision: Precision,
    /// Optional output limits.
    pub saturation: Option<Saturation>,
    /// Optional anti-windup gain acting on the state of the discretized controller as
    /// `c2d` returns it (for ZOH/FOH: the state of the continuous controller); it is mapped to
    /// the chosen realization with [`Realized::transform_gain`].
    pub anti_windup: Option<AntiWindup>,
    /// Provenance comments for every generated file.
    pub provenance: Vec<String>,
}

impl Default for ExportOptions {
    fn default() -> Self {
        ExportOptions {
            name: "controller".into(),
            ts: 1e-3,
            discretization: DiscretizeOptions::default(),
            realization: Realization::Modal,
            precision: Precision::Double,
            saturation: None,
            anti_windup: None,
            provenance: Vec::new(),
        }
    }
}

/// Everything [`export_controller`] produces; the caller (the CLI) writes the files.
#[derive(Debug, Clone)]
pub struct ExportBundle {
    /// JSON of the continuous controller as given.
    pub json: String,
    /// `.m` script of the continuous controller as given (variable `<name>`).
    pub matlab: String,
    /// JSON of the implemented discrete controller (after realization).
    pub discrete_json: String,
    /// `.m` script of the implemented discrete controller (variable `<name>_d`).
    pub discrete_matlab: String,
    /// Discretization report (poles, sample-time check, frequency-response deviation).
    pub report: DiscretizationReport,
    /// Realization of the discrete controller (condition number, fallback note).
    pub realized: Realized,
    /// C99 header and source.
    pub c: CCode,
    /// `no_std` Rust module.
    pub rust: RustCode,
}

/// Discretizes, realizes and exports the continuous controller `k` in every format.
///
/// # Errors
/// Those of [`discretize`](crate::discretize), [`realize`](crate::realize),
/// [`to_matlab`](crate::to_matlab), [`generate_c`](crate::generate_c) and
/// [`Realized::transform_gain`].
///
/// # Example
/// ```
/// use faer::mat;
/// use export::{export_controller, ExportOptions};
/// let k = statespace::Ss::new(mat![[-2.0, 0.0], [1.0, -3.0]], mat![[1.0], [0.0]], mat![[0.0, 4.0]], mat![[0.0]]).unwrap();
/// let out = export_controller(&k, &ExportOptions { name: "k".into(), ts: 0.01, ..Default::default() }).unwrap();
/// assert!(out.report.sample_time_ok);
/// assert!(out.c.source.contains("k_step"));
/// ```
pub fn export_controller(k: &Ss, opts: &ExportOptions) -> Result<ExportBundle> {
    crate::check_identifier(&opts.name)?;
    let report = crate::discretize(k, opts.ts, &opts.discretization)?;
    let realized = crate::realize(&report.discrete, opts.realization)?;
    let anti_windup = match &opts.anti_windup {
        None => None,
        Some(aw) => Some(AntiWindup { gain: realized.transform_gain(aw.gain.as_ref())? }),
    };
    let mut provenance = opts.provenance.clone();
    provenance.push(format!(
        "Discretized by {:?} at ts = {} s; realization: {} (cond(T) = {:.3e}){}.",
        report.method,
        report.ts,
        realized.used,
        realized.condition,
        realized.fallback.as_deref().map_or_else(String::new, |f| format!("; {f}"))
    ));
    let poles: Vec<String> = report.poles.iter().map(|z| format!("{z}")).collect();
    provenance.push(format!("Discrete poles: {}.", poles.join(", ")));
    let cg = CodegenOptions {
        name: opts.name.clone(),
        precision: opts.precision,
        saturation: opts.saturation.clone(),
        anti_windup,
        provenance: provenance.clone(),
    };
    let c = crate::generate_c(&realized.system, &cg)?;
    let rust = crate::generate_rust(&realized.system, &cg)?;
    Ok(ExportBundle {
        json: crate::to_json_string(k),
        matlab: crate::to_matlab(k, &opts.name, &opts.provenance)?,
        discrete_json: crate::to_json_string(&realized.system),
        discrete_matlab: crate::to_matlab(
            &realized.system,
            &format!("{}_d", opts.name),
            &provenance,
        )?,
        report,
        realized,
        c,
        rust,
    })
}
