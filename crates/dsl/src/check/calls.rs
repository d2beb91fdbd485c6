//! Call rules of the time-response, signal, `codegen` and `musyn` built-ins: the checks that
//! depend on several arguments together (which form of `lsim`, signals per system input,
//! discretization options of an export, D-K iteration settings).

use super::builtins::Builtin;
use super::types::{Ty, Type};
use super::{ArgVal, Checker};
use crate::ast::{Call, ExprKind};
use crate::diagnostic::Diagnostic;
use crate::syntax::span::Span;

/// The accepted values of `codegen`'s string options, in the order the docs list them.
pub const METHODS: &[&str] = &["zoh", "foh", "tustin"];
/// `codegen(…, precision: …)` values.
pub const PRECISIONS: &[&str] = &["double", "single"];
/// `codegen(…, realization: …)` values.
pub const REALIZATIONS: &[&str] = &["balanced", "modal", "as_is"];
/// `codegen(…, formats: […])` values.
pub const FORMATS: &[&str] = &["json", "m", "c", "rust"];

/// Argument access by parameter name.
struct Args<'s, 'a> {
    b: &'s Builtin,
    a: &'s [Option<ArgVal<'a>>],
    call: &'s Call,
}

impl<'a> Args<'_, 'a> {
    fn get(&self, name: &str) -> Option<&ArgVal<'a>> {
        let i = self.b.params.iter().position(|p| p.name == name)?;
        self.a.get(i).and_then(Option::as_ref)
    }
    fn given(&self, name: &str) -> bool {
        self.get(name).is_some()
    }
    fn konst(&self, name: &str) -> Option<f64> {
        self.get(name).and_then(|v| v.konst)
    }
    fn span(&self, name: &str) -> Span {
        self.get(name).map_or(self.call.args_span, |v| v.arg.value.span)
    }
    fn ty(&self, name: &str) -> Option<&Type> {
        self.get(name).map(|v| &v.ty)
    }
    fn str_lit(&self, name: &str) -> Option<&str> {
        match &self.get(name)?.arg.value.kind {
            ExprKind::Str(s) => Some(s.as_str()),
            _ => None,
        }
    }
    fn whole(&self) -> Span {
        self.call.callee.span.join(self.call.args_span)
    }
}

fn one_of(list: &[&str]) -> String {
    let q: Vec<String> = list.iter().map(|s| format!("\"{s}\"")).collect();
    q.join(", ")
}

impl Checker {
    fn positive(&mut self, args: &Args<'_, '_>, name: &str) {
        if let Some(k) = args.konst(name)
            && k <= 0.0
        {
            self.err(args.span(name), format!("`{name}` must be positive, found {k}"));
        }
    }

    /// A string option that must be one of `allowed`.
    fn choice(&mut self, args: &Args<'_, '_>, name: &str, allowed: &[&str]) {
        if let Some(v) = args.str_lit(name)
            && !allowed.contains(&v)
        {
            let mut d = Diagnostic::error(
                args.span(name),
                format!(
                    "`{}` argument `{name}` must be one of {}, found \"{v}\"",
                    args.b.name,
                    one_of(allowed)
                ),
            );
            if let Some(best) = super::resolve::did_you_mean(v, allowed.iter().copied()) {
                d = d.with_hint(format!("did you mean \"{best}\"?"));
            }
            self.diags.push(d);
        }
    }

    /// `step` and `lsim`: the two `lsim` forms, signals per input, `perturb:`, `reference:`.
    pub(super) fn time_rules(
        &mut self,
        b: &Builtin,
        call: &Call,
        a: &[Option<ArgVal<'_>>],
    ) -> Type {
        let args = Args { b, a, call };
        let sys = args.ty("sys").cloned().unwrap_or(Type::UNKNOWN);
        let inputs = sys.ty.shape().and_then(|s| s.cols);
        if args.given("perturb") && !sys.uncertain && !sys.ty.is_unknown() {
            self.diags.push(Diagnostic::warning(
                args.span("perturb"),
                "`perturb:` has no effect: the system has no uncertain parameters",
            ));
        }
        if let Some(ExprKind::Matrix(rows)) = args.get("perturb").map(|v| &v.arg.value.kind) {
            for e in rows.iter().flat_map(|r| &r.entries) {
                if let ExprKind::Percent(p) = e.kind
                    && !(0.0..=100.0).contains(&p)
                {
                    self.err(e.span, format!("perturbations are percents of each parameter's nominal value, between 0% and 100%, found {p}%"));
                }
            }
        }
        self.positive(&args, "t_final");
        if b.name == "step" {
            if args.konst("amplitude") == Some(0.0) {
                self.diags.push(
                    Diagnostic::error(args.span("amplitude"), "`amplitude` must not be 0")
                        .with_hint("the step height; metrics are relative to it"),
                );
            }
            return Type::of(Ty::Result("step response"));
        }
        // lsim: samples (`u` matrix + `t`) or signals (`u` signals + `t_final`, `dt`).
        let u = args.ty("u").map(|t| t.ty.clone()).unwrap_or(Ty::Unknown);
        match u {
            Ty::Num { .. } => {
                if !args.given("t") {
                    self.diags.push(
                        Diagnostic::error(args.whole(), "`lsim` with input samples needs their times `t`")
                            .with_hint("write `lsim(G, U, T)` with one row of `U` per entry of `T`, or pass signals: `lsim(G, u: sine(omega: 1), t_final: 10)`"),
                    );
                }
                for k in ["t_final", "dt"] {
                    if args.given(k) {
                        self.diags.push(
                            Diagnostic::error(
                                args.span(k),
                                format!("`{k}` only applies to signal inputs"),
                            )
                            .with_hint("with input samples the times come from `t`"),
                        );
                    }
                }
            }
            Ty::Waveform | Ty::Waveforms(_) => {
                if args.given("t") {
                    self.diags.push(
                        Diagnostic::error(
                            args.span("t"),
                            "a time vector only applies to input samples",
                        )
                        .with_hint("signals are simulated on `[0, t_final]` with step `dt`"),
                    );
                }
                if !args.given("t_final") {
                    self.diags.push(
                        Diagnostic::error(
                            args.whole(),
                            "`lsim` with signal inputs needs `t_final`",
                        )
                        .with_hint("e.g. `lsim(G, u: square(period: 4), t_final: 20, dt: 0.01)`"),
                    );
                }
                self.positive(&args, "dt");
                if let (Some(tf), Some(dt)) = (args.konst("t_final"), args.konst("dt"))
                    && tf > 0.0
                    && dt > 0.0
                {
                    let n = tf / dt;
                    if n < 1.0 {
                        self.err(
                            args.span("dt"),
                            format!("`dt` = {dt} is longer than `t_final` = {tf}"),
                        );
                    } else if n + 1.0 > crate::tol::LSIM_MAX_SAMPLES as f64 {
                        self.diags.push(
                            Diagnostic::error(
                                args.span("dt"),
                                format!(
                                    "{} samples are too many: at most {} per simulation",
                                    (n + 1.0).floor(),
                                    crate::tol::LSIM_MAX_SAMPLES
                                ),
                            )
                            .with_hint("use a larger `dt` or a shorter `t_final`"),
                        );
                    }
                }
                let given = if let Ty::Waveforms(n) = u { n } else { 1 };
                if let Some(m) = inputs
                    && m != given
                {
                    let hint = if m == 1 {
                        "give one signal, e.g. `u: r`".to_owned()
                    } else {
                        let names: Vec<String> = (1..=m).map(|i| format!("u{i}")).collect();
                        format!(
                            "give one signal per input, in order: `u: [{}]` (a constant `0` for an unused input)",
                            names.join(", ")
                        )
                    };
                    self.diags.push(
                        Diagnostic::error(
                            args.span("u"),
                            format!(
                                "the system has {m} input{} but `u` has {given} signal{}",
                                if m == 1 { "" } else { "s" },
                                if given == 1 { "" } else { "s" }
                            ),
                        )
                        .with_hint(hint),
                    );
                }
            }
            _ => {}
        }
        if let (Some(r), Some(m)) = (args.konst("reference"), inputs)
            && r.fract() == 0.0
            && r >= 1.0
            && r > f64::from(m)
        {
            self.diags.push(
                Diagnostic::error(
                    args.span("reference"),
                    format!(
                        "`reference` = {r} but the system has {m} input{}",
                        if m == 1 { "" } else { "s" }
                    ),
                )
                .with_hint(
                    "`reference: k` names the k-th input (from 1) as the signal the outputs track",
                ),
            );
        }
        Type::of(Ty::Result("time response"))
    }

    /// Signal built-ins: positive periods, widths and frequencies; list lengths.
    pub(super) fn signal_rules(&mut self, b: &Builtin, call: &Call, a: &[Option<ArgVal<'_>>]) {
        let args = Args { b, a, call };
        match b.name {
            "square" | "triangle" => self.positive(&args, "period"),
            "sine" => self.positive(&args, "omega"),
            "pulses" => self.positive(&args, "width"),
            "multisine" => {
                let len = |name: &str| {
                    args.ty(name)
                        .and_then(|t| t.ty.shape())
                        .and_then(|s| s.rows.zip(s.cols))
                        .map(|(r, c)| r * c)
                };
                if let (Some(n), Some(m)) = (len("omegas"), len("amplitudes"))
                    && n != m
                {
                    self.diags.push(
                        Diagnostic::error(
                            args.span("amplitudes"),
                            format!("{m} amplitudes for {n} frequencies"),
                        )
                        .with_label(args.span("omegas"), format!("{n} frequencies"))
                        .with_hint("give one amplitude per frequency (or none: all 1)"),
                    );
                }
                if let Some(ExprKind::Matrix(rows)) = args.get("omegas").map(|v| &v.arg.value.kind)
                {
                    for e in rows.iter().flat_map(|r| &r.entries) {
                        if let Some(w) = self.konst(e)
                            && w <= 0.0
                        {
                            self.err(e.span, format!("frequencies must be positive, found {w}"));
                        }
                    }
                }
            }
            _ => {}
        }
    }

    /// `codegen`: sample time, string options, pre-warping, limits, the identifier.
    pub(super) fn codegen_rules(&mut self, b: &Builtin, call: &Call, a: &[Option<ArgVal<'_>>]) {
        let args = Args { b, a, call };
        self.positive(&args, "ts");
        self.choice(&args, "method", METHODS);
        self.choice(&args, "precision", PRECISIONS);
        self.choice(&args, "realization", REALIZATIONS);
        if let Some(ExprKind::Matrix(rows)) = args.get("formats").map(|v| &v.arg.value.kind) {
            let mut seen: Vec<(&str, Span)> = Vec::new();
            for e in rows.iter().flat_map(|r| &r.entries) {
                let ExprKind::Str(f) = &e.kind else { continue };
                if !FORMATS.contains(&f.as_str()) {
                    let mut d = Diagnostic::error(
                        e.span,
                        format!(
                            "unknown export format \"{f}\": the formats are {}",
                            one_of(FORMATS)
                        ),
                    );
                    if let Some(best) = super::resolve::did_you_mean(f, FORMATS.iter().copied()) {
                        d = d.with_hint(format!("did you mean \"{best}\"?"));
                    }
                    self.diags.push(d);
                } else if let Some((_, first)) = seen.iter().find(|(g, _)| g == f) {
                    let first = *first;
                    self.diags.push(
                        Diagnostic::error(e.span, format!("format \"{f}\" listed twice"))
                            .with_label(first, "first listed here"),
                    );
                } else {
                    seen.push((f.as_str(), e.span));
                }
            }
        }
        if let Some(ExprKind::Str(f)) = args.get("formats").map(|v| &v.arg.value.kind)
            && !FORMATS.contains(&f.as_str())
        {
            self.err(
                args.span("formats"),
                format!("unknown export format \"{f}\": the formats are {}", one_of(FORMATS)),
            );
        }
        if args.given("prewarp") {
            self.positive(&args, "prewarp");
            if args.str_lit("method") != Some("tustin") {
                self.diags.push(
                    Diagnostic::error(
                        args.span("prewarp"),
                        "pre-warping only applies to `method: \"tustin\"`",
                    )
                    .with_hint("add `method: \"tustin\"` or drop `prewarp:`"),
                );
            } else if let (Some(w), Some(ts)) = (args.konst("prewarp"), args.konst("ts"))
                && w > 0.0
                && ts > 0.0
                && w * ts >= std::f64::consts::PI
            {
                self.diags.push(
                    Diagnostic::error(args.span("prewarp"), format!("the pre-warping frequency {w} rad/s is not below the Nyquist frequency π/ts = {:.6} rad/s", std::f64::consts::PI / ts))
                        .with_label(args.span("ts"), "sample time"),
                );
            }
        }
        if let (Some(lo), Some(hi)) = (args.konst("umin"), args.konst("umax"))
            && lo >= hi
        {
            self.diags.push(
                Diagnostic::error(
                    args.span("umin"),
                    format!("`umin` = {lo} must be below `umax` = {hi}"),
                )
                .with_label(args.span("umax"), "upper limit")
                .with_hint("the controller output is saturated to [umin, umax]"),
            );
        }
        if let Some(name) = args.str_lit("name")
            && let Err(e) = export::check_identifier(name)
        {
            self.diags.push(
                Diagnostic::error(args.span("name"), e.to_string())
                    .with_hint("the name prefixes the C functions and names the Rust module and MATLAB variable: ASCII letters, digits, `_`"),
            );
        }
    }

    /// `musyn`'s D-K options.
    pub(super) fn musyn_rules(&mut self, b: &Builtin, a: &[Option<ArgVal<'_>>]) {
        let get = |name: &str| {
            let i = b.params.iter().position(|p| p.name == name)?;
            a.get(i).and_then(Option::as_ref)
        };
        for name in ["target", "tol"] {
            if let Some(v) = get(name)
                && let Some(k) = v.konst
                && k <= 0.0
            {
                let span = v.arg.value.span;
                self.err(span, format!("`{name}` must be positive, found {k}"));
            }
        }
        if let Some(v) = get("tol")
            && let Some(k) = v.konst
            && k >= 1.0
        {
            let span = v.arg.value.span;
            self.diags.push(
                Diagnostic::error(
                    span,
                    format!("`tol` is a relative improvement and must be below 1, found {k}"),
                )
                .with_hint("e.g. `tol: 0.005` stops when the peak μ improves by less than 0.5 %"),
            );
        }
        if let Some(v) = get("seed")
            && let Some(k) = v.konst
            && (k.fract() != 0.0 || k < 0.0 || k > 2f64.powi(53))
        {
            let span = v.arg.value.span;
            self.err(span, format!("`seed` must be a non-negative integer, found {k}"));
        }
        if let Some(v) = get("d_fit")
            && let ExprKind::Str(text) = &v.arg.value.kind
            && !D_FIT_METHODS.contains(&text.as_str())
        {
            self.diags.push(
                Diagnostic::error(
                    v.arg.value.span,
                    format!("`d_fit` must be one of {}, found \"{text}\"", quoted(D_FIT_METHODS)),
                )
                .with_hint("`\"optimal\"` (default) fits the frequency-wise optimal D scalings; `\"band\"` any scalings within their sensitivity bands"),
            );
        }
        if let Some(v) = get("d_fit_slack")
            && let Some(k) = v.konst
            && !(k > 0.0 && k < 1.0)
        {
            let span = v.arg.value.span;
            self.err(
                span,
                format!("`d_fit_slack` is a relative excess of μ and must be in (0, 1), found {k}"),
            );
        }
    }
}

/// The values of `musyn`'s `d_fit` option (`synth::DFitMethod`).
pub(crate) const D_FIT_METHODS: &[&str] = &["optimal", "band", "band_centred"];

/// `"a"`, `"b"` or `"c"`.
fn quoted(words: &[&str]) -> String {
    let q: Vec<String> = words.iter().map(|w| format!("\"{w}\"")).collect();
    match q.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        Some((last, _)) => last.clone(),
        None => String::new(),
    }
}

#[cfg(test)]
mod tests {
    fn diags(src: &str) -> Vec<String> {
        let a = crate::analyze(src);
        a.diagnostics.iter().map(|d| d.message.clone()).collect()
    }

    fn clean(src: &str) {
        let a = crate::analyze(src);
        assert!(a.diagnostics.is_empty(), "{src}\n{:#?}", a.diagnostics);
    }

    const K: &str = "let K = ss(-1, 1, 1, 0)\n";

    #[test]
    fn export_bindings() {
        clean(&format!(
            "{K}export Kc = codegen(K, ts: 0.001, method: \"tustin\", formats: [\"json\", \"m\", \"c\", \"rust\"], precision: \"double\", realization: \"balanced\")\n"
        ));
        clean(&format!(
            "{K}export Kc = codegen(K, ts: 0.01, method: \"tustin\", prewarp: 10, umin: -1, umax: 1, name: \"ctrl\")\n"
        ));
        let a = crate::analyze(&format!("{K}export Kc = codegen(K, ts: 0.01)\n"));
        assert_eq!(a.program.get("Kc").and_then(|b| b.job), Some("codegen"));
        assert_eq!(
            diags(&format!("{K}let Kc = codegen(K, ts: 0.01)\n")),
            vec!["`codegen` must be bound with `export`, not `let`"]
        );
        assert_eq!(
            diags(&format!("{K}export Kc = K\n")),
            vec![
                "`export Kc` must be computed by `codegen`, found a system with 1 output and 1 input"
            ]
        );
        assert_eq!(
            diags(&format!("{K}export Kc = codegen(K, ts: 0.01, method: \"tustn\")\n")),
            vec![
                "`codegen` argument `method` must be one of \"zoh\", \"foh\", \"tustin\", found \"tustn\""
            ]
        );
        assert_eq!(
            diags(&format!(
                "{K}export Kc = codegen(K, ts: 0.01, formats: [\"c\", \"py\", \"c\"])\n"
            )),
            vec![
                "unknown export format \"py\": the formats are \"json\", \"m\", \"c\", \"rust\"",
                "format \"c\" listed twice"
            ]
        );
        assert_eq!(
            diags(&format!("{K}export Kc = codegen(K, ts: 0.01, prewarp: 5)\n")),
            vec!["pre-warping only applies to `method: \"tustin\"`"]
        );
        assert_eq!(
            diags(&format!(
                "{K}export Kc = codegen(K, ts: 0.1, method: \"tustin\", prewarp: 40)\n"
            ))
            .len(),
            1
        );
        assert_eq!(
            diags(&format!("{K}export Kc = codegen(K, ts: 0.01, umin: 1, umax: -1)\n")),
            vec!["`umin` = 1 must be below `umax` = -1"]
        );
        assert_eq!(
            diags(&format!("{K}export Kc = codegen(K, ts: -1)\n")),
            vec!["`ts` must be positive, found -1"]
        );
        assert!(
            diags(&format!("{K}export Kc = codegen(K, ts: 0.01, name: \"int\")\n"))[0]
                .contains("`int`")
        );
        assert!(
            diags(&format!("{K}export Kc = codegen(K, ts: 0.01, name: \"9x\")\n"))[0]
                .contains("`9x`")
        );
        let d = diags(
            "param a = ureal(nominal: 1, percent: 10)\nlet G = tf(1, s + a)\nexport Kc = codegen(G, ts: 0.01)\n",
        );
        assert_eq!(d, vec!["`codegen` needs a controller without uncertain parameters"]);
    }

    #[test]
    fn signals_and_lsim_forms() {
        clean(
            "let r = square(period: 4, amplitude: 1)\nlet d = 0.5 * sine(omega: 1.5) + triangle(period: 2, amplitude: 0.2)\nlet m = multisine(omegas: [0.5, 2, 5], amplitudes: [1, 0.3, 0.1])\nlet p = pulses(times: [3, 7.5], amplitude: 2, width: 0.05) - constant(1)\nlet G = ss(-eye(2), eye(2), eye(2), 0)\nlet y = lsim(G, u: [r + m, p], t_final: 20, dt: 0.01, reference: 1)\nlet z = lsim(G, [r, 0], t_final: 5)\n",
        );
        clean("let P = tf(1, s^2 + 0.8*s + 1)\nlet ls = lsim(P, [0 1 1 0]', [0 1 2 3])\n");
        let g = "let G = ss(-eye(2), eye(2), eye(2), 0)\n";
        assert_eq!(
            diags(&format!("{g}let y = lsim(G, u: sine(omega: 1), t_final: 2)\n")),
            vec!["the system has 2 inputs but `u` has 1 signal"]
        );
        assert_eq!(
            diags(&format!("{g}let y = lsim(G, u: [sine(omega: 1), constant(0)])\n")),
            vec!["`lsim` with signal inputs needs `t_final`"]
        );
        assert_eq!(
            diags(&format!("{g}let y = lsim(G, [1 2; 3 4])\n")),
            vec!["`lsim` with input samples needs their times `t`"]
        );
        assert_eq!(
            diags(&format!("{g}let y = lsim(G, [1 2; 3 4], [0 1], t_final: 3)\n")),
            vec!["`t_final` only applies to signal inputs"]
        );
        assert_eq!(
            diags(&format!(
                "{g}let y = lsim(G, u: [constant(1), constant(0)], t_final: 2, reference: 3)\n"
            )),
            vec!["`reference` = 3 but the system has 2 inputs"]
        );
        assert_eq!(
            diags(&format!(
                "{g}let y = lsim(G, u: [constant(1), constant(0)], t_final: 2, dt: 1e-9)\n"
            ))
            .len(),
            1
        );
        assert_eq!(
            diags("let r = square(period: 0)\n"),
            vec!["`period` must be positive, found 0"]
        );
        assert_eq!(
            diags("let m = multisine(omegas: [1, 2], amplitudes: [1])\n"),
            vec!["1 amplitudes for 2 frequencies"]
        );
        assert_eq!(
            diags("let m = multisine(omegas: [1, -2])\n"),
            vec!["frequencies must be positive, found -2"]
        );
        assert_eq!(
            diags("let G = tf(1, s + 1)\nlet r = G * sine(omega: 1)\n")[0],
            "`*` is not defined between a system with 1 output and 1 input and a time signal"
        );
        assert_eq!(
            diags("let r = [sine(omega: 1), eye(2)]\n")[0],
            "a list of time signals cannot contain a 2×2 matrix"
        );
    }

    #[test]
    fn pid_lft_poles_robperf_step_amplitude() {
        clean(
            "let C = pid(kp: 1, ki: 0.5, kd: 0.1, tf: 0.01)\nlet P = pid(2)\nlet G = tf(1, s + 1)\nlet T = feedback(G * C, 1)\nlet p = poles(T)\nlet st = step(T, t_final: 10, amplitude: 0.8)\n",
        );
        assert_eq!(
            diags("let C = pid(kp: 1, kd: 0.1)\n"),
            vec!["a derivative term needs the filter time constant `tf`"]
        );
        assert_eq!(
            diags("let C = pid(tf: 0.1)\n"),
            vec!["`pid` needs at least one of `kp`, `ki`, `kd`"]
        );
        assert_eq!(
            diags("let C = pid(kp: 1, kd: 1, tf: -1)\n"),
            vec!["`tf` must be positive, found -1"]
        );
        assert_eq!(
            diags("let st = step(tf(1, s + 1), amplitude: 0)\n"),
            vec!["`amplitude` must not be 0"]
        );
        let a = crate::analyze(
            "let P = ss(-1, [1 1], [1; 1], 0)\nlet K = tf(2, s + 3)\nlet L = lft(P, K)\nlet M = lft(P, K, nmeas: 1, ncon: 1)\n",
        );
        assert!(a.diagnostics.is_empty(), "{:?}", a.diagnostics);
        assert_eq!(
            a.program.get("L").unwrap().ty.ty,
            super::Ty::System(super::super::types::Shape::new(1, 1))
        );
        assert_eq!(
            diags(
                "let P = ss(-1, [1 1], [1; 1], 0)\nlet K = ss(-1, [1 1], 1, 0)\nlet L = lft(P, K, nmeas: 1)\n"
            ),
            vec!["the controller is 1×2 but `ncon` × `nmeas` is 1×1"]
        );
        assert_eq!(diags("let P = ss(-1, [1 1], [1; 1], 0)\nlet K = ss(-1, [1 1], [1; 1], 0)\nlet L = lft(P, K)\n").len(), 2);
        let d = diags(
            "param k = ureal(nominal: 1, percent: 10)\nlet r = robperf(tf(k, s + 1), omega: [1e-2, 1e2, 50])\nlet q = robperf(tf(1, s + 1))\n",
        );
        assert_eq!(d, vec!["`robperf` of a system without uncertain parameters"]);
    }

    #[test]
    fn grids_and_musyn_options() {
        let pre = "param a = ureal(nominal: 1, percent: 10)\nlet G = tf(1, s + a)\n";
        assert!(
            crate::analyze(&format!("{pre}let r = robstab(G, omega: [1e-3, 1e3, 200])\n"))
                .diagnostics
                .is_empty()
        );
        assert_eq!(
            diags(&format!("{pre}let r = robstab(G, omega: [0, 1e3, 200])\n")),
            vec!["the grid's lowest frequency must be positive, found 0"]
        );
        assert_eq!(
            diags(&format!("{pre}let r = robstab(G, omega: [10, 1, 200])\n")),
            vec!["the grid's highest frequency 1 must exceed its lowest, 10"]
        );
        assert_eq!(
            diags(&format!("{pre}let r = robstab(G, omega: [1, 10, 2.5])\n")),
            vec!["the grid's point count must be an integer from 2 to 10000, found 2.5"]
        );
        assert_eq!(
            diags(&format!("{pre}let r = robstab(G, omega: [1, 10])\n")),
            vec![
                "`robstab` argument `omega` must be a grid `[min, max, points]`, found a 1×2 matrix"
            ]
        );
        let ic = "interconnect P {\n  input w, u\n  output z = G * (w + u)\n  output y = G * (w + u)\n}\n";
        let a = crate::analyze(&format!(
            "{pre}{ic}design K = musyn(P, nmeas: 1, ncon: 1, max_iter: 6, fit_order: 3, omega: [1e-3, 1e3, 61], target: 0.99, tol: 0.005, mixed: false, seed: 7, reduce: 4)\ndesign K2 = musyn(P, nmeas: 1, ncon: 1, fit_order: \"auto\")\n"
        ));
        assert!(a.diagnostics.is_empty(), "{:#?}", a.diagnostics);
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, fit_order: \"best\")\n")),
            vec!["`fit_order` must be an integer or \"auto\", found \"best\""]
        );
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, fit_order: 9)\n")),
            vec!["`fit_order` must be an integer from 0 to 5, found 9"]
        );
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, tol: 2)\n")),
            vec!["`tol` is a relative improvement and must be below 1, found 2"]
        );
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, seed: -1)\n")),
            vec!["`seed` must be a non-negative integer, found -1"]
        );
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, mixed: 1)\n")),
            vec!["`musyn` argument `mixed` must be `true` or `false`, found a scalar"]
        );
        clean(&format!(
            "{pre}{ic}design K = musyn(P, 1, 1, d_fit: \"band\", d_fit_slack: 0.002, mixed: true, beta_search: true)\n"
        ));
        assert_eq!(
            diags(&format!("{pre}{ic}design K = musyn(P, 1, 1, d_fit: \"exact\")\n")),
            vec![
                "`d_fit` must be one of \"optimal\", \"band\" or \"band_centred\", found \"exact\""
            ]
        );
        assert_eq!(
            diags(&format!(
                "{pre}{ic}design K = musyn(P, 1, 1, d_fit: \"band\", d_fit_slack: 2)\n"
            )),
            vec!["`d_fit_slack` is a relative excess of μ and must be in (0, 1), found 2"]
        );
    }
}
