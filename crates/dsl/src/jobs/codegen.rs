//! The `codegen` job of an `export` binding: discretize, realize and generate code for a
//! controller (`export::export_controller`), with an observer-based anti-windup gain when the
//! output is saturated.
//!
//! $$ x_{k+1} = A_d x_k + B_d y_k + L\,\bigl(\operatorname{sat}(u_k) - u_k\bigr),\qquad
//!    u_k = C_d x_k + D_d y_k $$
//!
//! While the output saturates, the state evolves as
//! `x⁺ = (A_d − L C_d) x + (B_d − L D_d) y + L·sat(u)`: an observer of the controller state
//! driven by the input the plant actually receives, so integrating (or unstable) controller
//! modes cannot wind up as long as `A_d − L C_d` is stable (Åström & Rundqwist, "Integrator
//! windup and how to avoid it", ACC 1989; the observer form of Åström & Wittenmark,
//! *Computer-Controlled Systems*, 3rd ed. 1997, §9.4).
//!
//! # Method
//! `L` is the steady-state Kalman (observer) gain of the discrete controller with unit
//! process and measurement covariances: `L = Kᵀ` where `K` is the LQR gain of the dual pair
//! `(A_dᵀ, C_dᵀ)` with `Q = I`, `R = I` (`riccati::dlqr`), so `A_d − L C_d` has the
//! stable closed-loop poles of that DARE whenever `(C_d, A_d)` is detectable (every minimal
//! controller). The gain is computed in the coordinates `c2d` returns and mapped to the
//! chosen realization by the export crate.

use std::collections::BTreeMap;

use faer::Mat;

use crate::check::calls::{FORMATS, METHODS, PRECISIONS, REALIZATIONS};
use crate::eval::{CallArgs, Failure, Value};
use crate::report::{CodegenResult, JobResult};

use super::run::JobOutput;

fn fail(a: &CallArgs, e: impl std::fmt::Display) -> Failure {
    Failure::new(a.span, format!("codegen: {e}"))
}

/// A string option restricted to `allowed` (the first entry is the default).
fn choice(a: &CallArgs, name: &str, allowed: &[&str], default: &str) -> Result<String, Failure> {
    match a.named(name) {
        None => Ok(default.to_owned()),
        Some(v) => match &v.value {
            Value::Str(s) if allowed.contains(&s.as_str()) => Ok(s.clone()),
            other => Err(Failure::new(
                v.span,
                format!("`{name}` must be one of {allowed:?}, found {}", other.describe()),
            )),
        },
    }
}

/// The observer-based anti-windup gain `L` (n × outputs) of the discrete controller `kd`.
///
/// # Errors
/// The DARE's reason when `(C_d, A_d)` is not detectable.
pub fn anti_windup_gain(kd: &statespace::Ss) -> Result<Mat<f64>, String> {
    let (n, m) = (kd.nstates(), kd.noutputs());
    let at = kd.a().transpose().to_owned();
    let ct = kd.c().transpose().to_owned();
    let s = riccati::dlqr(
        at.as_ref(),
        ct.as_ref(),
        Mat::identity(n, n).as_ref(),
        Mat::identity(m, m).as_ref(),
    )
    .map_err(|e| format!("anti-windup gain (observer DARE of the controller): {e}"))?;
    Ok(s.k.transpose().to_owned())
}

/// Runs `codegen(sys, ts, …)`.
///
/// # Errors
/// Bad options at their argument; the export crate's reason (non-finite controller,
/// pre-warping above Nyquist, an invalid identifier, …) at the call.
pub fn codegen(a: &CallArgs) -> Result<JobOutput, Failure> {
    let sys = &a.req("sys")?.value;
    if !sys.atoms().is_empty() {
        return Err(Failure::new(
            a.req("sys")?.span,
            "codegen needs a controller without uncertain parameters",
        )
        .hint("export a designed controller (`design K = …`)"));
    }
    let k = a.with("sys", Value::as_ss)?;
    if k.time().is_discrete() {
        return Err(Failure::new(
            a.req("sys")?.span,
            "codegen: the controller is already discrete-time; export a continuous-time design",
        ));
    }
    let ts = a.with("ts", Value::as_f64)?;
    if !(ts.is_finite() && ts > 0.0) {
        return Err(Failure::new(a.req("ts")?.span, format!("`ts` must be positive, found {ts}")));
    }
    let method_name = choice(a, "method", METHODS, "zoh")?;
    let prewarp = a.opt("prewarp", Value::as_f64)?;
    let method = match (method_name.as_str(), prewarp) {
        ("tustin", w) => statespace::time::Discretization::Tustin { prewarp: w },
        (_, Some(_)) => {
            return Err(Failure::new(
                a.req("prewarp")?.span,
                "pre-warping only applies to `method: \"tustin\"`",
            ));
        }
        ("foh", None) => statespace::time::Discretization::Foh,
        _ => statespace::time::Discretization::Zoh,
    };
    let realization_name = choice(a, "realization", REALIZATIONS, "modal")?;
    let realization = match realization_name.as_str() {
        "balanced" => export::Realization::Balanced,
        "as_is" => export::Realization::AsIs,
        _ => export::Realization::Modal,
    };
    let precision_name = choice(a, "precision", PRECISIONS, "double")?;
    let precision = if precision_name == "single" {
        export::Precision::Single
    } else {
        export::Precision::Double
    };
    let formats: Vec<String> = match a.named("formats").map(|v| (&v.value, v.span)) {
        None => FORMATS.iter().map(|s| (*s).to_owned()).collect(),
        Some((Value::Str(s), _)) => vec![s.clone()],
        Some((Value::Strs(v), _)) => v.clone(),
        Some((other, span)) => {
            return Err(Failure::new(
                span,
                format!("`formats` must be a list of strings, found {}", other.describe()),
            ));
        }
    };
    if let Some(f) = formats.iter().find(|f| !FORMATS.contains(&f.as_str())) {
        return Err(Failure::new(a.req("formats")?.span, format!("unknown export format \"{f}\"")));
    }
    let name = match a.named("name").map(|v| &v.value) {
        Some(Value::Str(s)) => s.clone(),
        _ => a.binding.clone(),
    };
    let umin = a.opt("umin", Value::as_f64)?;
    let umax = a.opt("umax", Value::as_f64)?;
    let saturation = match (umin, umax) {
        (None, None) => None,
        (lo, hi) => {
            let (lo, hi) = (lo.unwrap_or(f64::NEG_INFINITY), hi.unwrap_or(f64::INFINITY));
            if lo >= hi || lo.is_nan() || hi.is_nan() {
                return Err(Failure::new(
                    a.span,
                    format!("`umin` = {lo} must be below `umax` = {hi}"),
                ));
            }
            Some((lo, hi))
        }
    };
    let discretization = export::DiscretizeOptions { method, ..Default::default() };
    let anti_windup = match saturation {
        Some(_) if k.nstates() > 0 => {
            let report = export::discretize(&k, ts, &discretization).map_err(|e| fail(a, e))?;
            let gain = anti_windup_gain(&report.discrete).map_err(|e| fail(a, e))?;
            Some(export::AntiWindup { gain })
        }
        _ => None,
    };
    let m = k.noutputs();
    let opts = export::ExportOptions {
        name: name.clone(),
        ts,
        discretization,
        realization,
        precision,
        saturation: saturation
            .map(|(lo, hi)| export::Saturation { lower: vec![lo; m], upper: vec![hi; m] }),
        anti_windup,
        provenance: vec![format!("Exported by dkit from the `.mu` binding `{}`.", a.binding)],
    };
    let bundle = export::export_controller(&k, &opts).map_err(|e| fail(a, e))?;
    let mut files = BTreeMap::new();
    let mut contents = BTreeMap::new();
    for f in &formats {
        match f.as_str() {
            "json" => {
                let file = format!("{name}.json");
                contents.insert(file.clone(), bundle.discrete_json.clone());
                files.insert("json".to_owned(), file);
            }
            "m" => {
                let file = format!("{name}.m");
                contents
                    .insert(file.clone(), format!("{}\n{}", bundle.matlab, bundle.discrete_matlab));
                files.insert("m".to_owned(), file);
            }
            "c" => {
                contents.insert(bundle.c.header_name.clone(), bundle.c.header.clone());
                contents.insert(bundle.c.source_name.clone(), bundle.c.source.clone());
                files.insert("h".to_owned(), bundle.c.header_name.clone());
                files.insert("c".to_owned(), bundle.c.source_name.clone());
            }
            _ => {
                contents.insert(bundle.rust.file_name.clone(), bundle.rust.source.clone());
                files.insert("rust".to_owned(), bundle.rust.file_name.clone());
            }
        }
    }
    let r = &bundle.report;
    let result = CodegenResult {
        name,
        ts,
        method: method_name,
        prewarp,
        realization: realization_name,
        realization_used: match bundle.realized.used {
            export::Realization::Balanced => "balanced",
            export::Realization::Modal => "modal",
            export::Realization::AsIs => "as_is",
        }
        .to_owned(),
        realization_fallback: bundle.realized.fallback.clone(),
        realization_condition: bundle.realized.condition,
        precision: precision_name,
        poles_discrete: crate::report::complex(&r.poles),
        nyquist_ok: r.sample_time_ok,
        fastest_pole_rad_s: r.fastest_pole,
        nyquist_rad_s: r.nyquist,
        deviation: r.max_relative_error_in_band,
        deviation_to_nyquist: r.max_relative_error,
        saturation: saturation.map(|(lo, hi)| [lo, hi]),
        warnings: r.warnings.clone(),
        files,
        contents,
    };
    Ok(JobOutput { result: JobResult::Codegen(result), value: Value::Ss(bundle.realized.system) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    #[test]
    fn anti_windup_gain_stabilizes_the_observer() {
        // A PI controller u = 2y + 5∫y discretized: the integrator pole sits at z = 1.
        let kd =
            statespace::Ss::new_discrete(mat![[1.0]], mat![[0.01]], mat![[5.0]], mat![[2.0]], 0.01)
                .unwrap();
        let l = anti_windup_gain(&kd).unwrap();
        let closed = kd.a()[(0, 0)] - l[(0, 0)] * kd.c()[(0, 0)];
        assert!(closed.abs() < 1.0, "A − LC = {closed}");
        assert!(l[(0, 0)] > 0.0);
    }
}
