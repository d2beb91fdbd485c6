//! Running a checked program: the job graph ([`graph`]), executed level by level with the
//! independent bindings of a level in parallel (rayon), each job by its kind ([`run`]).
//!
//! A failing job is reported on that job with its span and the solver's reason; the others
//! still run. Bindings that depend on a failed one are not evaluated: jobs among them are
//! reported as "skipped: depends on failed `X`". A value binding that fails (a `load` of a
//! missing file, an improper transfer function used as a system, …) is returned as a
//! diagnostic, since the report lists jobs only.

pub mod graph;
pub mod run;

use std::collections::HashMap;
use std::time::Instant;

use rayon::prelude::*;

use crate::Analysis;
use crate::ast::{ExprKind, Item};
use crate::diagnostic::Diagnostic;
use crate::eval::{Ctx, Failure, Loader, Value, eval_args, eval_expr, interconnect};
use crate::report::{JobReport, Report, Status};

/// Everything a run produced.
#[derive(Clone, Debug)]
pub struct RunOutput {
    /// One entry per job, in source order.
    pub report: Report,
    /// Failures as diagnostics (failed jobs and failed value bindings), in source order.
    pub diagnostics: Vec<Diagnostic>,
}

impl RunOutput {
    /// `true` when every job and every value succeeded.
    pub fn success(&self) -> bool {
        self.report.all_ok() && !crate::has_errors(&self.diagnostics)
    }
}

/// How one binding ended.
enum Outcome {
    Value(Box<(Value, Option<crate::report::JobResult>)>),
    Failed(Failure),
    Skipped(String),
}

/// Runs every job of an analysed source. `file` names the source in the report; `loader`
/// provides the bytes of `load()`ed files; `progress` is called as each job finishes (from
/// worker threads).
///
/// The analysis must be free of errors (the caller checks); bindings the checker dropped are
/// not run.
pub fn run_program(
    analysis: &Analysis,
    file: &str,
    loader: &dyn Loader,
    progress: &(dyn Fn(&JobReport) + Sync),
) -> RunOutput {
    let program = &analysis.program;
    let g = graph::Graph::new(program);
    let items: Vec<Option<&Item>> = program
        .bindings
        .iter()
        .map(|b| analysis.file.items.iter().find(|it| it.span() == b.span))
        .collect();
    let n = program.bindings.len();
    let mut globals: HashMap<String, Value> = HashMap::new();
    let mut outcomes: Vec<Option<Outcome>> = (0..n).map(|_| None).collect();
    let mut reports: Vec<Option<JobReport>> = (0..n).map(|_| None).collect();
    let mut roots: Vec<Option<String>> = vec![None; n];
    for level in &g.levels {
        let done: Vec<(usize, Outcome, Option<JobReport>)> = level
            .par_iter()
            .map(|&i| {
                let b = &program.bindings[i];
                let name = b.name.name.as_str();
                let failed_dep = g.deps[i].iter().find_map(|&d| roots[d].clone());
                let start = Instant::now();
                let outcome = match (failed_dep, items[i]) {
                    (Some(root), _) => Outcome::Skipped(root),
                    (None, None) => {
                        Outcome::Failed(Failure::new(b.span, format!("`{name}` has no definition")))
                    }
                    (None, Some(item)) => {
                        let ctx = Ctx { globals: &globals, loader, binding: name };
                        match evaluate(&ctx, item) {
                            Ok(done) => Outcome::Value(Box::new(done)),
                            Err(f) => Outcome::Failed(f),
                        }
                    }
                };
                let seconds = start.elapsed().as_secs_f64();
                let report = b.job.map(|kind| job_report(name, kind, &outcome, seconds, b.span));
                if let Some(r) = &report {
                    progress(r);
                }
                (i, outcome, report)
            })
            .collect();
        for (i, outcome, report) in done {
            let name = program.bindings[i].name.name.clone();
            match &outcome {
                Outcome::Value(done) => {
                    globals.insert(name, done.0.clone());
                }
                Outcome::Failed(_) => roots[i] = Some(name),
                Outcome::Skipped(root) => roots[i] = Some(root.clone()),
            }
            outcomes[i] = Some(outcome);
            reports[i] = report;
        }
    }
    let mut diagnostics = Vec::new();
    for o in outcomes.iter().flatten() {
        if let Outcome::Failed(f) = o {
            diagnostics.push(f.to_diagnostic());
        }
    }
    diagnostics.sort_by_key(|d| (d.span.start, d.span.end));
    RunOutput {
        report: Report { file: file.to_owned(), jobs: reports.into_iter().flatten().collect() },
        diagnostics,
    }
}

/// Evaluates one item: a job call, a value expression or an interconnect.
fn evaluate(
    ctx: &Ctx<'_>,
    item: &Item,
) -> Result<(Value, Option<crate::report::JobResult>), Failure> {
    match item {
        Item::Interconnect(ic) => interconnect::build(ctx, ic).map(|v| (v, None)),
        Item::Binding(b) => match &b.value.kind {
            ExprKind::Call(call) => {
                let args = eval_args(ctx, call, b.value.span)?;
                if args.builtin.job {
                    run::run_job(&args).map(|o| (o.value, Some(o.result)))
                } else {
                    crate::eval::call_value(ctx, &args).map(|v| (v, None))
                }
            }
            _ => eval_expr(ctx, &b.value).map(|v| (v, None)),
        },
    }
}

fn job_report(
    name: &str,
    kind: &str,
    outcome: &Outcome,
    seconds: f64,
    span: crate::Span,
) -> JobReport {
    let base = JobReport {
        name: name.to_owned(),
        kind: kind.to_owned(),
        status: Status::Error,
        result: None,
        error: None,
        seconds,
        span,
        hints: Vec::new(),
    };
    match outcome {
        Outcome::Value(done) => JobReport { status: Status::Ok, result: done.1.clone(), ..base },
        Outcome::Failed(f) => JobReport {
            error: Some(f.message.clone()),
            span: f.span,
            hints: f.hints.clone(),
            ..base
        },
        Outcome::Skipped(root) => {
            JobReport { error: Some(format!("skipped: depends on failed `{root}`")), ..base }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eval::NoLoader;
    use crate::report::JobResult;

    fn run(src: &str) -> RunOutput {
        let a = crate::analyze(src);
        assert!(!crate::has_errors(&a.diagnostics), "{:?}", a.diagnostics);
        run_program(&a, "t.mu", &NoLoader, &|_| {})
    }

    #[test]
    fn mussv_of_a_system_sweeps_frequency() {
        // G(s) = 1/(s + 1) with one 1×1 block: μ(G(jω)) = |G(jω)|, peak 1 at ω = 0.
        let out = run("let G = ss(-1, 1, 1, 0)\nlet m = mussv(G, full(1, 1))\n");
        assert!(out.success(), "{:?}", out.diagnostics);
        let Some(JobResult::Mu(m)) = &out.report.jobs[0].result else { panic!() };
        assert!((m.upper - 1.0).abs() < 1e-9 && m.peak_frequency.is_some_and(|w| w < 1e-3));
        let (w, u) = (m.omega.as_ref().unwrap(), m.upper_curve.as_ref().unwrap());
        for (w, u) in w.iter().zip(u) {
            assert!((u - 1.0 / (1.0 + w * w).sqrt()).abs() < 1e-8, "ω = {w}");
        }
    }

    #[test]
    fn failures_skip_dependents_and_keep_spans() {
        let src = "let A = [1 0; 0 2]\nlet K = lqr(ss(A, [1; 0], eye(2), 0), eye(2), 1)\nlet n = hinfnorm(ss(-2, 1, 1, 0))\n";
        let out = run(src);
        assert!(!out.success());
        let k = out.report.job("K").unwrap();
        assert_eq!(k.span.text(src), "lqr(ss(A, [1; 0], eye(2), 0), eye(2), 1)");
        assert!(k.error.as_deref().unwrap().starts_with("lqr: "));
        assert_eq!(out.diagnostics.len(), 1);
        let Some(JobResult::Hinf(h)) = &out.report.job("n").unwrap().result else { panic!() };
        assert!((h.norm - 0.5).abs() < 1e-12);
        // A job used by a later job: the later one is skipped, naming the root failure.
        let out = run(
            "let X = lyap([1 0; 0 -1], eye(2))\nlet A = [1 0; 0 2]\nlet r = care(A, [1; 0], eye(2), 1)\nlet y = 2 * hinfnorm(ss(-1, 1, 1, 0))\nlet z = h2norm(ss(-y, 1, 1, 0))\n",
        );
        assert_eq!(out.report.job("r").unwrap().status, Status::Error);
        assert_eq!(out.report.job("z").unwrap().status, Status::Ok);
    }
}
