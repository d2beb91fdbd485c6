//! One function per job kind: evaluated arguments → the solver call → a typed report entry
//! and the job's value for later bindings.
//!
//! Solver errors become a [`Failure`] at the job's call span carrying the solver's own
//! message (`care: the Hamiltonian has 2 eigenvalues on the imaginary axis …`).
//! Jobs on uncertain values (built from `ureal`/`ucomplex`/`ultidyn`) run on the nominal
//! value, as MATLAB does for `hinfnorm(uss)`, except those that need the uncertainty model
//! itself (`robstab`, `robperf`, `musyn`, `step(…, perturb: …)`, `lsim(…, perturb: …)`),
//! which use the value's [`uncertain::Uss`] (see [`crate::eval::umodel`]). The `codegen`
//! job of `export` bindings is in [`super::codegen`].

use faer::Mat;
use statespace::Ss;

use crate::eval::{CallArgs, Failure, Value};
use crate::report::{
    GammaTest, H2Result, HinfResult, HsvResult, JobResult, LyapunovResult, MuResult, MusynGFitData,
    MusynIteration, MusynReductionData, MusynResult, MusynTimingData, PerturbedStep, PolesResult,
    ReductionResult, RiccatiResult, RobPerfResult, RobStabResult, SigmaCurve, SynthesisResult,
    SystemData, TimeResult, WorstData, complex, matrix,
};
use crate::tol;

/// What a successful job produced.
#[derive(Clone, Debug)]
pub struct JobOutput {
    /// The report entry.
    pub result: JobResult,
    /// The value later bindings see (e.g. the norm as a scalar, a controller as a system).
    pub value: Value,
}

fn fail(a: &CallArgs, e: impl std::fmt::Display) -> Failure {
    Failure::new(a.span, format!("{}: {e}", a.builtin.name))
}

/// The system argument `name` (nominal value for uncertain systems).
fn system(a: &CallArgs, name: &str) -> Result<Ss, Failure> {
    a.with(name, Value::as_ss)
}

/// Singular values of `sys` on its automatic frequency grid.
fn sigma_curve(sys: &Ss) -> Result<SigmaCurve, String> {
    if sys.ninputs() == 0 || sys.noutputs() == 0 {
        return Ok(SigmaCurve { omega: Vec::new(), values: Vec::new() });
    }
    let omega =
        statespace::freq::frequency_grid(sys, tol::POINTS_PER_DECADE).map_err(|e| e.to_string())?;
    let values = statespace::freq::sigma(sys, &omega).map_err(|e| e.to_string())?;
    Ok(SigmaCurve { omega, values })
}

/// Runs the job of `a.builtin`.
///
/// # Errors
/// The solver's reason at the call span.
pub fn run_job(a: &CallArgs) -> Result<JobOutput, Failure> {
    match a.builtin.name {
        "hinfnorm" => hinfnorm(a),
        "h2norm" => h2norm(a),
        "care" | "dare" => riccati_job(a),
        "lqr" => lqr(a),
        "lyap" => lyap(a),
        "mussv" => mussv(a),
        "hsvd" => hsvd(a),
        "balred" | "hankelmr" => reduction(a),
        "hinfsyn" | "h2syn" => synthesis(a),
        "step" => step(a),
        "lsim" => lsim(a),
        "musyn" => musyn(a),
        "robstab" => robstab(a),
        "robperf" => robperf(a),
        "poles" => poles(a),
        "codegen" => super::codegen::codegen(a),
        other => Err(Failure::new(a.span, format!("`{other}` is not a job"))),
    }
}

fn hinfnorm(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let h = statespace::norm::hinfnorm(&g, tol::HINF_REL_TOL).map_err(|e| fail(a, e))?;
    let sigma = sigma_curve(&g).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        value: Value::scalar(h.norm),
        result: JobResult::Hinf(HinfResult {
            norm: h.norm,
            peak_frequency: h.peak_frequency,
            lower: h.lower,
            upper: h.upper,
            sigma,
        }),
    })
}

fn h2norm(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let h = statespace::norm::h2norm(&g).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        value: Value::scalar(h.norm),
        result: JobResult::H2(H2Result { norm: h.norm, residual: h.residual }),
    })
}

fn riccati_job(a: &CallArgs) -> Result<JobOutput, Failure> {
    let am = a.with("a", Value::as_real)?;
    let bm = a.with("b", Value::as_real)?;
    let qm = a.with("q", Value::as_real)?;
    let rm = a.with("r", Value::as_real)?;
    let p = riccati::CareProblem {
        a: am.as_ref(),
        b: bm.as_ref(),
        q: qm.as_ref(),
        r: rm.as_ref(),
        s: None,
    };
    let res = if a.builtin.name == "care" {
        let s = riccati::care(&p, &riccati::CareOptions::default()).map_err(|e| fail(a, e))?;
        RiccatiResult {
            x: matrix(s.x.as_ref()),
            k: matrix(s.k.as_ref()),
            residual: s.residual,
            rcond: s.rcond,
            closed_loop_poles: complex(&s.closed_loop_poles),
        }
    } else {
        let s = riccati::dare(&p, &riccati::DareOptions::default()).map_err(|e| fail(a, e))?;
        RiccatiResult {
            x: matrix(s.x.as_ref()),
            k: matrix(s.k.as_ref()),
            residual: s.residual,
            rcond: s.rcond,
            closed_loop_poles: complex(&s.closed_loop_poles),
        }
    };
    Ok(JobOutput { result: JobResult::Riccati(res), value: Value::Opaque("Riccati solution") })
}

fn lqr(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let qm = a.with("q", Value::as_real)?;
    let rm = a.with("r", Value::as_real)?;
    if g.time().is_discrete() {
        let s = riccati::dlqr(g.a(), g.b(), qm.as_ref(), rm.as_ref()).map_err(|e| fail(a, e))?;
        return Ok(JobOutput {
            result: JobResult::Riccati(RiccatiResult {
                x: matrix(s.x.as_ref()),
                k: matrix(s.k.as_ref()),
                residual: s.residual,
                rcond: s.rcond,
                closed_loop_poles: complex(&s.closed_loop_poles),
            }),
            value: Value::Real(s.k),
        });
    }
    let s = riccati::lqr(g.a(), g.b(), qm.as_ref(), rm.as_ref()).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        result: JobResult::Riccati(RiccatiResult {
            x: matrix(s.x.as_ref()),
            k: matrix(s.k.as_ref()),
            residual: s.residual,
            rcond: s.rcond,
            closed_loop_poles: complex(&s.closed_loop_poles),
        }),
        value: Value::Real(s.k),
    })
}

fn lyap(a: &CallArgs) -> Result<JobOutput, Failure> {
    let am = a.with("a", Value::as_real)?;
    let qm = a.with("q", Value::as_real)?;
    let s = riccati::lyap(am.as_ref(), qm.as_ref()).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        result: JobResult::Lyapunov(LyapunovResult {
            x: matrix(s.x.as_ref()),
            residual: s.residual,
            sep: s.sep,
        }),
        value: Value::Real(s.x),
    })
}

fn mussv(a: &CallArgs) -> Result<JobOutput, Failure> {
    let blocks_span = a.req("blocks")?.span;
    let blocks = match &a.req("blocks")?.value {
        Value::Blocks(b) => b.clone(),
        v => {
            return Err(Failure::new(
                a.req("blocks")?.span,
                format!("`blocks` must be a block structure, found {}", v.describe()),
            ));
        }
    };
    let s = dscale::BlockStructure::new(blocks)
        .map_err(|e| Failure::new(blocks_span, e.to_string()))?;
    let m = &a.req("m")?.value;
    // Real blocks get the mixed (D, G) LMI bound, as in `robstab`/`robperf` (the fast bound
    // treats them as complex, which is conservative for real parameters).
    let upper = if s.has_real() { mu::UpperChoice::Lmi } else { mu::UpperChoice::Fast };
    let result = match m.nominal() {
        Value::Real(_) | Value::Complex(_) => {
            let mc = a.with("m", Value::as_complex)?;
            let opts = mu::MussvOptions { upper, ..mu::MussvOptions::default() };
            let b = mu::mussv(mc.as_ref(), &s, &opts).map_err(|e| fail(a, e))?;
            MuResult {
                upper: b.upper,
                lower: b.lower,
                peak_frequency: None,
                omega: None,
                upper_curve: None,
                lower_curve: None,
            }
        }
        _ => {
            let g = system(a, "m")?;
            // The automatic grid plus ω = 0, where low-frequency peaks sit.
            let mut omega = statespace::freq::frequency_grid(&g, tol::POINTS_PER_DECADE)
                .map_err(|e| fail(a, e))?;
            omega.insert(0, 0.0);
            let sopts = mu::SweepOptions { upper, ..mu::SweepOptions::default() };
            let r = mu::mussv_system(&g, &s, Some(&omega), &sopts).map_err(|e| fail(a, e))?;
            MuResult {
                upper: r.peak_upper,
                lower: r.peak_lower,
                peak_frequency: Some(r.peak_frequency),
                omega: Some(r.omega),
                upper_curve: Some(r.upper),
                lower_curve: Some(r.lower),
            }
        }
    };
    Ok(JobOutput { value: Value::scalar(result.upper), result: JobResult::Mu(result) })
}

fn hsvd(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let h = reduce::hsvd(&g, tol::HSV_ZERO_TOL).map_err(|e| fail(a, e))?;
    let col = Mat::from_fn(h.values.len(), 1, |i, _| h.values[i]);
    Ok(JobOutput { result: JobResult::Hsv(HsvResult { hsv: h.values }), value: Value::Real(col) })
}

fn reduction(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let order = a.with("order", Value::as_usize)?;
    let r = if a.builtin.name == "balred" {
        reduce::balanced_truncation(&g, &reduce::BalredOptions::order(order))
    } else {
        reduce::hankel_norm_approximation(&g, &reduce::HankelOptions::order(order))
    }
    .map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        result: JobResult::Reduction(ReductionResult {
            system: SystemData::of(&r.system),
            error_bound: r.error_bound,
            order: r.order,
            hsv: r.hsv.clone(),
        }),
        value: Value::Ss(r.system),
    })
}

fn synthesis(a: &CallArgs) -> Result<JobOutput, Failure> {
    let p = system(a, "plant")?;
    let nmeas = a.with("nmeas", Value::as_usize)?;
    let ncon = a.with("ncon", Value::as_usize)?;
    let prob = synth::SynthProblem { plant: &p, nmeas, ncon };
    let (gamma, controller, closed_loop, history) = if a.builtin.name == "hinfsyn" {
        let s = synth::hinfsyn(&prob, &synth::HinfOptions::default()).map_err(|e| fail(a, e))?;
        let history = s
            .history
            .iter()
            .map(|h| GammaTest { gamma: h.gamma, feasible: h.feasible() })
            .collect();
        (s.gamma, s.controller, s.closed_loop, history)
    } else {
        let s = synth::h2syn(&prob, &synth::H2Options::default()).map_err(|e| fail(a, e))?;
        (s.h2_norm, s.controller, s.closed_loop, Vec::new())
    };
    let cl = statespace::norm::hinfnorm(&closed_loop, tol::HINF_REL_TOL).map_err(|e| fail(a, e))?;
    let sigma = sigma_curve(&closed_loop).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        result: JobResult::Synthesis(SynthesisResult {
            gamma,
            controller: SystemData::of(&controller),
            closed_loop_norm: cl.norm,
            history,
            sigma,
        }),
        value: Value::Ss(controller),
    })
}

/// μ-synthesis on an uncertain plant: its Δ channels pulled out with `lftdata`, the
/// uncertainty blocks completed by a full performance block (#w × #z), D-K iteration.
fn musyn(a: &CallArgs) -> Result<JobOutput, Failure> {
    let u = uncertain_system(a, "plant")?;
    let nmeas = a.with("nmeas", Value::as_usize)?;
    let ncon = a.with("ncon", Value::as_usize)?;
    let max_iter = a.opt("max_iter", Value::as_usize)?;
    let (nz, nw) = (u.noutputs().checked_sub(nmeas), u.ninputs().checked_sub(ncon));
    let (Some(nz), Some(nw)) = (nz.filter(|&z| z > 0), nw.filter(|&w| w > 0)) else {
        return Err(Failure::new(
            a.span,
            format!(
                "musyn: the plant has {} outputs and {} inputs: it needs performance channels beyond nmeas = {nmeas} and ncon = {ncon}",
                u.noutputs(),
                u.ninputs()
            ),
        ));
    };
    let data = uncertain::lftdata(&u).map_err(|e| fail(a, e))?;
    let mut blocks = data.structure.blocks().to_vec();
    blocks.push(dscale::Block::Full { rows: nw, cols: nz });
    let structure = dscale::BlockStructure::new(blocks).map_err(|e| fail(a, e))?;
    let prob = synth::MusynProblem { plant: &data.m, structure: &structure, nmeas, ncon };
    let mut opts = synth::MusynOptions::default();
    if let Some(k) = max_iter {
        opts.max_iter = k;
    }
    if let Some(v) = a.named("fit_order") {
        opts.fit_order = match &v.value {
            Value::Str(s) if s == "auto" => {
                dscale::FitOrder::Auto { max: dscale::tol::FIT_MAX_ORDER }
            }
            other => {
                let k = other.as_f64("`fit_order`").map_err(|m| Failure::new(v.span, m))?;
                if k.fract() != 0.0 || !(0.0..=dscale::tol::FIT_MAX_ORDER as f64).contains(&k) {
                    return Err(Failure::new(
                        v.span,
                        format!(
                            "`fit_order` must be an integer from 0 to {} or \"auto\", found {k}",
                            dscale::tol::FIT_MAX_ORDER
                        ),
                    ));
                }
                dscale::FitOrder::Fixed(k as usize)
            }
        };
    }
    if let Some(w) = grid(a, "omega")? {
        opts.omega = synth::musyn::OmegaGrid::Given(w);
    }
    if let Some(t) = a.opt("target", positive)? {
        opts.target_mu = Some(t);
    }
    if let Some(t) = a.opt("tol", positive)? {
        opts.tol = t;
    }
    if let Some(v) = a.named("mixed") {
        opts.mixed_mu = matches!(v.value, Value::Bool(true));
    }
    if let Some(v) = a.named("beta_search") {
        opts.mixed_beta_search = matches!(v.value, Value::Bool(true));
    }
    let slack = a.opt("d_fit_slack", positive)?.unwrap_or(0.0);
    if let Some(v) = a.named("d_fit") {
        opts.d_fit = match &v.value {
            Value::Str(s) if s == "optimal" => synth::musyn::DFitMethod::Optimal,
            Value::Str(s) if s == "band" => synth::musyn::DFitMethod::Band { slack },
            Value::Str(s) if s == "band_centred" => synth::musyn::DFitMethod::BandCentred { slack },
            _ => {
                return Err(Failure::new(
                    v.span,
                    "`d_fit` must be \"optimal\", \"band\" or \"band_centred\"".to_owned(),
                ));
            }
        };
    }
    if let Some(seed) = a.opt("seed", Value::as_f64)? {
        if seed.fract() != 0.0 || !(0.0..=2f64.powi(53)).contains(&seed) {
            return Err(Failure::new(
                a.req("seed")?.span,
                format!("`seed` must be a non-negative integer, found {seed}"),
            ));
        }
        opts.seed = seed as u64;
    }
    opts.reduce_to = a.opt("reduce", Value::as_usize)?;
    let sol = synth::musyn(&prob, &opts).map_err(|e| fail(a, e))?;
    // The nominal performance loop w → z: Δ = 0 drops the Δ channels of F_l(M, K).
    let (r, c) = (u.delta_rows(), u.delta_cols());
    let outs: Vec<usize> = (c..c + nz).collect();
    let ins: Vec<usize> = (r..r + nw).collect();
    let nominal_loop =
        statespace::interconnect::select(&sol.closed_loop, &outs, &ins).map_err(|e| fail(a, e))?;
    let cl =
        statespace::norm::hinfnorm(&nominal_loop, tol::HINF_REL_TOL).map_err(|e| fail(a, e))?;
    let best = sol.history.iter().find(|h| h.iteration == sol.best_iteration);
    Ok(JobOutput {
        result: JobResult::Musyn(MusynResult {
            mu_peak: sol.mu_peak,
            mu_peak_frequency: sol.mu_peak_frequency,
            controller: SystemData::of(&sol.controller),
            closed_loop_norm: cl.norm,
            history: sol
                .history
                .iter()
                .map(|h| MusynIteration {
                    iteration: h.iteration,
                    gamma: h.gamma,
                    mu_peak: h.mu_peak,
                    mu_peak_frequency: h.mu_peak_frequency,
                    fit_orders: h.fit_orders.clone(),
                    controller_order: h.controller_order,
                    seconds: h.seconds,
                    omega: sol.omega.clone(),
                    mu: h.mu_curve.clone(),
                    timing: MusynTimingData {
                        k_step: h.timing.k_step,
                        mu_sweep: h.timing.mu_sweep,
                        fitting: h.timing.fitting,
                        total: h.timing.total,
                    },
                    k_step_failure: h.k_step_failure.clone(),
                    damping: h.damping,
                    g_fit: h.g_fit.as_ref().map(|g| MusynGFitData {
                        beta: g.beta,
                        real_blocks: g.real_blocks.clone(),
                        order: g.order,
                        poles: g.poles.clone(),
                        max_error: g.max_scaled_error,
                        max_weighted_error: g.max_weighted_error,
                        h_orders: g.h_orders.clone(),
                        h_max_log_error: g.h_max_log_error,
                        h_minimum_phase: g.h_minimum_phase,
                        scaled_peak: g.scaled_peak,
                        scaled_norm: g.scaled_norm,
                        recentred_points: g.recentred_points,
                    }),
                })
                .collect(),
            best_iteration: sol.best_iteration,
            converged: sol.converged,
            stop: format!("{:?}", sol.stop),
            robust_performance_margin: sol.robust_performance_margin,
            structure: structure.blocks().iter().map(ToString::to_string).collect(),
            omega: sol.omega.clone(),
            mu_curve: best.map(|h| h.mu_curve.clone()).unwrap_or_default(),
            timing: Some(MusynTimingData {
                k_step: sol.timing.k_step,
                mu_sweep: sol.timing.mu_sweep,
                fitting: sol.timing.fitting,
                total: sol.timing.total,
            }),
            k_step_failure: sol.k_step_failure.clone(),
            reduction: sol.reduction.as_ref().map(|r| MusynReductionData {
                order: r.order,
                mu_peak: r.mu_peak,
                stable: r.stable,
                accepted: r.accepted,
                failure: r.failure.clone(),
            }),
            mixed: opts.mixed_mu && structure.has_real(),
        }),
        value: Value::Ss(sol.controller),
    })
}

/// Per-channel metrics of step responses (one response per input) of height `amplitude`.
fn step_result(
    a: &CallArgs,
    g: &Ss,
    responses: &[statespace::time::TimeResponse],
    amplitude: f64,
) -> Result<TimeResult, Failure> {
    // A stable loop whose DC gain is singular to working precision (a near pole-zero
    // cancellation at s = 0, e.g. an integrating weight in the controller) falls back to the
    // last sample, as an unstable one does.
    let dc = if statespace::analysis::is_stable(g).map_err(|e| fail(a, e))? {
        statespace::analysis::dcgain(g).ok()
    } else {
        None
    };
    let mut out = TimeResult {
        t: responses.first().map(|r| r.t.clone()).unwrap_or_default(),
        y: Vec::new(),
        channels: Vec::new(),
        rise_time: Vec::new(),
        overshoot: Vec::new(),
        settling_time: Vec::new(),
        final_value: Vec::new(),
        perturbations: None,
        amplitude: (amplitude != 1.0).then_some(amplitude),
        u: None,
        reference: None,
        error_rms: None,
        error_max: None,
    };
    for (j, r) in responses.iter().enumerate() {
        for i in 0..r.y.ncols() {
            let y: Vec<f64> = (0..r.y.nrows()).map(|k| amplitude * r.y[(k, i)]).collect();
            let final_value = dc.as_ref().map(|d| amplitude * d[(i, j)]).filter(|v| v.is_finite());
            let opts = statespace::time::StepInfoOptions { final_value, ..Default::default() };
            let info = statespace::time::stepinfo(&r.t, &y, &opts).map_err(|e| fail(a, e))?;
            out.channels.push(format!(
                "{}<-{}",
                g.output_names().get(i).map_or("y", String::as_str),
                g.input_names().get(j).map_or("u", String::as_str)
            ));
            out.rise_time.push(info.rise_time);
            out.overshoot.push(info.overshoot);
            out.settling_time.push(info.settling_time);
            out.final_value.push(info.final_value);
            out.y.push(y);
        }
    }
    Ok(out)
}

/// The uncertainty model of argument `name`.
fn uncertain_system(a: &CallArgs, name: &str) -> Result<uncertain::Uss, Failure> {
    a.with(name, Value::as_uss).map_err(|f| {
        let m = format!("{}: {}", a.builtin.name, f.message);
        Failure { message: m, ..f }
    })
}

fn robstab(a: &CallArgs) -> Result<JobOutput, Failure> {
    let u = uncertain_system(a, "sys")?;
    let opts = uncertain::RobustOptions { omega: grid(a, "omega")?, ..Default::default() };
    let r = uncertain::robstab(&u, &opts).map_err(|e| fail(a, e))?;
    let worst = r
        .worst
        .iter()
        .map(|(name, v)| {
            let d = match v {
                uncertain::WorstValue::Real(x) => WorstData::Real(*x),
                uncertain::WorstValue::Complex(z) => WorstData::Complex([z.re, z.im]),
                uncertain::WorstValue::Dynamics { at_frequency: m, .. } => WorstData::Dynamics(
                    (0..m.nrows())
                        .map(|i| (0..m.ncols()).map(|j| [m[(i, j)].re, m[(i, j)].im]).collect())
                        .collect(),
                ),
            };
            (name.clone(), d)
        })
        .collect();
    Ok(JobOutput {
        value: Value::scalar(r.margin_lower),
        result: JobResult::RobStab(RobStabResult {
            margin_lower: r.margin_lower,
            margin_upper: r.margin_upper,
            critical_frequency: r.critical_frequency,
            worst,
            destabilizing_pole: r.destabilizing_pole.map(|z| [z.re, z.im]),
            nominal_abscissa: r.nominal_abscissa,
            omega: r.sweep.omega.clone(),
            upper_curve: r.sweep.upper.clone(),
            lower_curve: r.sweep.lower.clone(),
        }),
    })
}

/// A positive finite real.
fn positive(v: &Value, what: &str) -> Result<f64, String> {
    let x = v.as_f64(what)?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{what} must be positive, found {x}"))
    }
}

/// The frequency grid `[min, max, points]` of argument `name`, logarithmically spaced.
fn grid(a: &CallArgs, name: &str) -> Result<Option<Vec<f64>>, Failure> {
    a.opt(name, |v, w| {
        let m = v.as_real(w)?;
        let g: Vec<f64> = (0..m.nrows())
            .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect();
        let [lo, hi, n] = g[..] else {
            return Err(format!(
                "{w} must be a grid [min, max, points], found {} numbers",
                g.len()
            ));
        };
        if !(lo > 0.0 && hi > lo && hi.is_finite()) {
            return Err(format!(
                "{w}: the frequencies must satisfy 0 < min < max, found [{lo}, {hi}]"
            ));
        }
        if n.fract() != 0.0 || n < 2.0 || n > tol::GRID_MAX_POINTS as f64 {
            return Err(format!(
                "{w}: the point count must be an integer from 2 to {}, found {n}",
                tol::GRID_MAX_POINTS
            ));
        }
        Ok(statespace::freq::logspace(lo.log10(), hi.log10(), n as usize))
    })
}

fn robperf(a: &CallArgs) -> Result<JobOutput, Failure> {
    let u = uncertain_system(a, "sys")?;
    let opts = uncertain::RobustOptions { omega: grid(a, "omega")?, ..Default::default() };
    let r = uncertain::robperf(&u, &opts).map_err(|e| fail(a, e))?;
    Ok(JobOutput {
        value: Value::scalar(r.margin_lower),
        result: JobResult::RobPerf(RobPerfResult {
            margin_lower: r.margin_lower,
            margin_upper: r.margin_upper,
            mu_peak_upper: r.sweep.peak_upper,
            mu_peak_lower: r.sweep.peak_lower,
            critical_frequency: r.critical_frequency,
            omega: r.sweep.omega.clone(),
            mu_upper: r.sweep.upper.clone(),
            mu_lower: r.sweep.lower.clone(),
        }),
    })
}

fn poles(a: &CallArgs) -> Result<JobOutput, Failure> {
    let g = system(a, "sys")?;
    let sm = statespace::analysis::stability_margin(&g).map_err(|e| fail(a, e))?;
    let max_real = sm.poles.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    let col = Mat::from_fn(sm.poles.len(), 1, |i, _| sm.poles[i]);
    Ok(JobOutput {
        value: Value::Complex(col),
        result: JobResult::Poles(PolesResult {
            poles: complex(&sm.poles),
            stable: sm.stable,
            max_real,
        }),
    })
}

/// The corners of a `p` % structural perturbation: for each corner, each real atom's value
/// `nominal ± p/100·|nominal|` (or `± p/100` of the half-range for a zero nominal). All
/// `2^k` sign patterns for `k ≤ tol::PERTURB_MAX_ATOMS` real atoms, else all-+ and all-−.
fn corners(u: &uncertain::Uss, p: f64) -> Vec<Vec<(String, f64)>> {
    let reals: Vec<(String, f64, f64)> = u
        .atoms()
        .iter()
        .filter_map(|o| match o.atom.kind() {
            uncertain::AtomKind::Real { nominal, lo, hi } => {
                let step = if *nominal == 0.0 { (hi - lo) / 2.0 } else { nominal.abs() };
                Some((o.atom.name().to_owned(), *nominal, step * p / 100.0))
            }
            _ => None,
        })
        .collect();
    let k = reals.len();
    let patterns: Vec<u64> =
        if k <= tol::PERTURB_MAX_ATOMS { (0..1u64 << k).collect() } else { vec![0, u64::MAX] };
    patterns
        .into_iter()
        .map(|bits| {
            reals
                .iter()
                .enumerate()
                .map(|(i, (n, nom, d))| {
                    let plus = (bits >> i.min(63)) & 1 == 1;
                    (n.clone(), if plus { nom + d } else { nom - d })
                })
                .collect()
        })
        .collect()
}

/// Simulates one corner's system (and whether it is stable): its score and report entry.
type CornerFn<'a> = dyn Fn(&Ss, bool) -> Result<(f64, PerturbedStep), Failure> + 'a;

/// The responses at every corner of each perturbation; the worst corner of each (the
/// largest `simulate` score, unstable corners scoring ∞) is reported.
fn perturbed(
    a: &CallArgs,
    u: &uncertain::Uss,
    percents: &[f64],
    simulate: &CornerFn<'_>,
) -> Result<Vec<PerturbedStep>, Failure> {
    let mut out = Vec::with_capacity(percents.len());
    for &p in percents {
        let cs = if p == 0.0 { vec![Vec::new()] } else { corners(u, p) };
        let mut best: Option<(f64, PerturbedStep)> = None;
        for c in &cs {
            let mut vals: Vec<(&str, uncertain::AtomValue)> =
                c.iter().map(|(n, v)| (n.as_str(), uncertain::AtomValue::Real(*v))).collect();
            for o in u.atoms() {
                if !c.iter().any(|(n, _)| n == o.atom.name()) {
                    vals.push((o.atom.name(), uncertain::AtomValue::Nominal));
                }
            }
            let g = uncertain::usubs(u, &vals)
                .and_then(|x| x.to_ss())
                .map_err(|e| fail(a, format!("at {p}% perturbation: {e}")))?;
            let stable = statespace::analysis::is_stable(&g).map_err(|e| fail(a, e))?;
            let (score, mut entry) = simulate(&g, stable)?;
            let score = if stable { score } else { f64::INFINITY };
            if best.as_ref().is_none_or(|(s, _)| score > *s) {
                entry.percent = p;
                entry.values = c.iter().cloned().collect();
                entry.corners = cs.len();
                entry.stable = stable;
                best = Some((score, entry));
            }
        }
        if let Some((_, e)) = best {
            out.push(e);
        }
    }
    Ok(out)
}

/// The `perturb:` percentages, if given.
fn percents(a: &CallArgs) -> Result<Option<Vec<f64>>, Failure> {
    Ok(match a.named("perturb").map(|v| (&v.value, v.span)) {
        None => None,
        Some((Value::Percents(p), _)) => Some(p.clone()),
        Some((Value::Percent(p), _)) => Some(vec![*p]),
        Some((v, span)) => {
            return Err(Failure::new(
                span,
                format!("`perturb` must be a list of percents, found {}", v.describe()),
            ));
        }
    })
}

fn step(a: &CallArgs) -> Result<JobOutput, Failure> {
    let sys = &a.req("sys")?.value;
    let percents = percents(a)?;
    let model = match &percents {
        Some(_) if !sys.atoms().is_empty() => Some(uncertain_system(a, "sys")?),
        _ => None,
    };
    let g = system(a, "sys")?;
    let t_final = a.opt("t_final", Value::as_f64)?;
    let samples = a.opt("samples", Value::as_usize)?;
    let amplitude = a.opt("amplitude", Value::as_f64)?.unwrap_or(1.0);
    if !(amplitude.is_finite() && amplitude != 0.0) {
        return Err(Failure::new(
            a.req("amplitude")?.span,
            format!("`amplitude` must be finite and non-zero, found {amplitude}"),
        ));
    }
    let grid = match (t_final, samples) {
        (None, None) => None,
        (tf, n) => {
            let tf = match tf {
                Some(tf) => tf,
                None => {
                    *statespace::time::time_grid(&g).map_err(|e| fail(a, e))?.last().unwrap_or(&1.0)
                }
            };
            if !(tf > 0.0 && tf.is_finite()) {
                return Err(Failure::new(
                    a.span,
                    format!("`t_final` must be positive, found {tf}"),
                ));
            }
            Some(statespace::time::linspace(0.0, tf, n.unwrap_or(tol::STEP_SAMPLES).max(2)))
        }
    };
    let r = statespace::time::step(&g, grid.as_deref()).map_err(|e| fail(a, e))?;
    let mut res = step_result(a, &g, &r, amplitude)?;
    if let (Some(p), Some(u)) = (&percents, &model) {
        let t = res.t.clone();
        let simulate = |g: &Ss, stable: bool| -> Result<(f64, PerturbedStep), Failure> {
            let r = statespace::time::step(g, Some(&t)).map_err(|e| fail(a, e))?;
            let res = step_result(a, g, &r, amplitude)?;
            let score = if stable {
                res.overshoot.iter().copied().filter(|x| x.is_finite()).fold(0.0, f64::max)
            } else {
                f64::INFINITY
            };
            Ok((
                score,
                PerturbedStep {
                    percent: 0.0,
                    values: Default::default(),
                    corners: 0,
                    stable,
                    y: res.y,
                    rise_time: res.rise_time,
                    overshoot: res.overshoot,
                    settling_time: res.settling_time,
                    final_value: res.final_value,
                    error_rms: None,
                    error_max: None,
                },
            ))
        };
        res.perturbations = Some(perturbed(a, u, p, &simulate)?);
    }
    Ok(JobOutput { result: JobResult::Time(res), value: Value::Opaque("step response") })
}

/// The simulation grid and input samples (samples × inputs) of an `lsim` call.
fn lsim_input(a: &CallArgs, g: &Ss) -> Result<(Vec<f64>, Mat<f64>), Failure> {
    let m = g.ninputs();
    let u_arg = a.req("u")?;
    let signals = match u_arg.value.nominal() {
        Value::Signal(w) => Some(vec![w.clone()]),
        Value::Signals(ws) => Some(ws.clone()),
        _ => None,
    };
    let Some(signals) = signals else {
        // Samples at given times: `lsim(sys, U, T)`.
        let u = a.with("u", Value::as_real)?;
        let t = a
            .with("t", Value::as_real)
            .map_err(|f| f.hint("write `lsim(G, U, T)` with one row of `U` per entry of `T`"))?;
        if t.nrows() != 1 && t.ncols() != 1 {
            return Err(Failure::new(
                a.req("t")?.span,
                format!("`t` must be a vector, found {}×{}", t.nrows(), t.ncols()),
            ));
        }
        let t: Vec<f64> = (0..t.nrows())
            .flat_map(|i| (0..t.ncols()).map(move |j| (i, j)))
            .map(|(i, j)| t[(i, j)])
            .collect();
        // Accept u as samples×inputs or, for one input, as a row vector.
        let u = if u.nrows() == 1 && u.ncols() == t.len() && m == 1 {
            u.transpose().to_owned()
        } else {
            u
        };
        return Ok((t, u));
    };
    if signals.len() != m {
        return Err(Failure::new(
            u_arg.span,
            format!("the system has {m} input(s) but `u` has {} signal(s)", signals.len()),
        )
        .hint("give one signal per input, in order: `u: [r, d]`"));
    }
    if let Some(k) = signals.iter().position(|w| !w.is_finite()) {
        return Err(Failure::new(
            u_arg.span,
            format!("signal {} has a non-finite parameter", k + 1),
        ));
    }
    let t_final = a
        .with("t_final", Value::as_f64)
        .map_err(|f| f.hint("signals are simulated on [0, t_final]: add `t_final: …`"))?;
    if !(t_final.is_finite() && t_final > 0.0) {
        return Err(Failure::new(
            a.req("t_final")?.span,
            format!("`t_final` must be positive, found {t_final}"),
        ));
    }
    let steps = match (g.time(), a.opt("dt", Value::as_f64)?) {
        (statespace::Time::Discrete { ts }, _) => (t_final / ts).floor(),
        (_, Some(dt)) if dt.is_finite() && dt > 0.0 => (t_final / dt).round().max(1.0),
        (_, Some(dt)) => {
            return Err(Failure::new(
                a.req("dt")?.span,
                format!("`dt` must be positive, found {dt}"),
            ));
        }
        (_, None) => (tol::LSIM_SAMPLES - 1) as f64,
    };
    if steps + 1.0 > tol::LSIM_MAX_SAMPLES as f64 {
        return Err(Failure::new(
            a.span,
            format!(
                "{} samples are too many: at most {} per simulation",
                steps + 1.0,
                tol::LSIM_MAX_SAMPLES
            ),
        )
        .hint("use a larger `dt` or a shorter `t_final`"));
    }
    let t = match g.time() {
        statespace::Time::Discrete { ts } => (0..=steps as usize).map(|k| k as f64 * ts).collect(),
        _ => statespace::time::linspace(0.0, t_final, steps as usize + 1),
    };
    let u = Mat::from_fn(t.len(), m, |k, j| signals[j].at(t[k]));
    Ok((t, u))
}

/// RMS and largest absolute value of `y_i − r` per output channel.
fn tracking_errors(y: &[Vec<f64>], r: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let mut rms = Vec::with_capacity(y.len());
    let mut max = Vec::with_capacity(y.len());
    for yi in y {
        let n = yi.len().max(1) as f64;
        let (sq, mx) = yi.iter().zip(r).fold((0.0, 0.0_f64), |(sq, mx), (y, r)| {
            let e = y - r;
            (sq + e * e, mx.max(e.abs()))
        });
        rms.push((sq / n).sqrt());
        max.push(mx);
    }
    (rms, max)
}

fn lsim(a: &CallArgs) -> Result<JobOutput, Failure> {
    let sys = &a.req("sys")?.value;
    let percents = percents(a)?;
    let model = match &percents {
        Some(_) if !sys.atoms().is_empty() => Some(uncertain_system(a, "sys")?),
        _ => None,
    };
    let g = system(a, "sys")?;
    let (t, u) = lsim_input(a, &g)?;
    let reference = a.opt("reference", Value::as_usize)?;
    if let Some(k) = reference
        && k > g.ninputs()
    {
        return Err(Failure::new(
            a.req("reference")?.span,
            format!("`reference` = {k} but the system has {} input(s)", g.ninputs()),
        ));
    }
    let r_samples: Option<Vec<f64>> =
        reference.map(|k| (0..u.nrows()).map(|i| u[(i, k - 1)]).collect());
    let simulate = |g: &Ss| -> Result<(Vec<f64>, Vec<Vec<f64>>), Failure> {
        let r = statespace::time::lsim(g, u.as_ref(), &t, None).map_err(|e| fail(a, e))?;
        let y = (0..r.y.ncols()).map(|i| (0..r.y.nrows()).map(|k| r.y[(k, i)]).collect()).collect();
        Ok((r.t, y))
    };
    let (t_out, y) = simulate(&g)?;
    let mut res = TimeResult {
        t: t_out,
        y: Vec::new(),
        channels: Vec::new(),
        rise_time: Vec::new(),
        overshoot: Vec::new(),
        settling_time: Vec::new(),
        final_value: Vec::new(),
        perturbations: None,
        amplitude: None,
        u: Some((0..u.ncols()).map(|j| (0..u.nrows()).map(|k| u[(k, j)]).collect()).collect()),
        reference,
        error_rms: None,
        error_max: None,
    };
    if let Some(r) = &r_samples {
        let (rms, max) = tracking_errors(&y, r);
        res.error_rms = Some(rms);
        res.error_max = Some(max);
    }
    for (i, yi) in y.into_iter().enumerate() {
        res.final_value.push(yi.last().copied().unwrap_or(f64::NAN));
        res.channels
            .push(g.output_names().get(i).cloned().unwrap_or_else(|| format!("y{}", i + 1)));
        res.y.push(yi);
    }
    if let (Some(p), Some(um)) = (&percents, &model) {
        let corner = |g: &Ss, stable: bool| -> Result<(f64, PerturbedStep), Failure> {
            let (_, y) = simulate(g)?;
            let (rms, max) = match &r_samples {
                Some(r) => {
                    let (rms, max) = tracking_errors(&y, r);
                    (Some(rms), Some(max))
                }
                None => (None, None),
            };
            // Worst corner: the largest tracking error, or without a reference the largest
            // output magnitude.
            let score = match &max {
                Some(m) => m.iter().copied().fold(0.0, f64::max),
                None => y.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs())),
            };
            let score = if stable && score.is_finite() { score } else { f64::INFINITY };
            Ok((
                score,
                PerturbedStep {
                    percent: 0.0,
                    values: Default::default(),
                    corners: 0,
                    stable,
                    final_value: y.iter().map(|v| v.last().copied().unwrap_or(f64::NAN)).collect(),
                    y,
                    rise_time: Vec::new(),
                    overshoot: Vec::new(),
                    settling_time: Vec::new(),
                    error_rms: rms,
                    error_max: max,
                },
            ))
        };
        res.perturbations = Some(perturbed(a, um, p, &corner)?);
    }
    Ok(JobOutput { result: JobResult::Time(res), value: Value::Opaque("time response") })
}
