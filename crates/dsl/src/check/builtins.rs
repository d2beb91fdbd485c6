//! The built-in functions of `.mu`: names, parameters (positional order, keyword names,
//! required or optional) and what each argument must be.
//!
//! This table is the single source of truth for call checking (arity, unknown keyword
//! arguments, argument kinds) and is mirrored in `docs/dsl.md`. Functions marked `job` are
//! numerical computations that appear in the report by binding name; the others build values.

/// What a parameter accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgKind {
    /// A real scalar (a number or an expression of numbers).
    Real,
    /// A positive integer (checked when the value is known statically).
    PosInt,
    /// A real matrix of any size (scalars included).
    RealMatrix,
    /// A real or complex matrix of any size.
    Matrix,
    /// A system, or a matrix/scalar taken as a static gain.
    System,
    /// A generalized plant: an `interconnect` or a system.
    Plant,
    /// An `interconnect`, a system or a matrix (a static generalized plant).
    AnyPlant,
    /// A constant matrix or a system (e.g. `mussv`'s first argument).
    MatrixOrSystem,
    /// A string.
    Str,
    /// A block structure: a list `[full(1,1), rep(2)]` or a single block.
    Blocks,
    /// A real number or a percent literal (`15` or `15%`).
    Percent,
    /// A list of percents `[0%, 5%]` (or one percent).
    PercentList,
    /// `true` or `false`.
    Bool,
    /// A list of strings `["json", "c"]` (or one string).
    StrList,
    /// A logarithmic frequency grid `[min, max, points]` (rad/s, rad/s, count).
    Grid,
    /// A list of real numbers `[0.5, 2, 5]` (or one number).
    RealList,
    /// An order (an integer ≥ 0) or the string `"auto"`.
    FitOrder,
    /// An `lsim` input: a time signal, a list of signals (one per system input) or a matrix
    /// of samples (one row per time).
    Input,
}

impl ArgKind {
    /// How the kind is described in messages and docs.
    pub fn describe(self) -> &'static str {
        match self {
            ArgKind::Real => "a real scalar",
            ArgKind::PosInt => "a positive integer",
            ArgKind::RealMatrix => "a real matrix",
            ArgKind::Matrix => "a matrix",
            ArgKind::System => "a system",
            ArgKind::Plant => "an interconnect or a system",
            ArgKind::AnyPlant => "an interconnect, a system or a matrix",
            ArgKind::MatrixOrSystem => "a matrix or a system",
            ArgKind::Str => "a string",
            ArgKind::Blocks => "a block structure such as `[full(1,1), rep(2)]`",
            ArgKind::Percent => "a number or a percent such as `15%`",
            ArgKind::PercentList => "a list of percents such as `[0%, 5%]`",
            ArgKind::Bool => "`true` or `false`",
            ArgKind::StrList => "a list of strings such as `[\"json\", \"c\"]`",
            ArgKind::Grid => "a frequency grid `[min, max, points]` such as `[1e-3, 1e3, 61]`",
            ArgKind::RealList => "a list of real numbers such as `[0.5, 2, 5]`",
            ArgKind::FitOrder => "an order (an integer ≥ 0) or `\"auto\"`",
            ArgKind::Input => "a time signal, a list of signals `[r, d]` or a matrix of samples",
        }
    }
}

/// One parameter of a built-in function.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// Its name, also the keyword (`order: 1`).
    pub name: &'static str,
    /// What it accepts.
    pub kind: ArgKind,
    /// Must be given.
    pub required: bool,
    /// Can only be given as `name: value`, never positionally.
    pub keyword_only: bool,
}

const fn req(name: &'static str, kind: ArgKind) -> Param {
    Param { name, kind, required: true, keyword_only: false }
}

const fn opt(name: &'static str, kind: ArgKind) -> Param {
    Param { name, kind, required: false, keyword_only: false }
}

const fn kw(name: &'static str, kind: ArgKind) -> Param {
    Param { name, kind, required: false, keyword_only: true }
}

/// A built-in function signature.
#[derive(Clone, Copy, Debug)]
pub struct Builtin {
    /// The name as called.
    pub name: &'static str,
    /// Parameters in positional order.
    pub params: &'static [Param],
    /// `true` for numerical jobs (they appear in the report).
    pub job: bool,
    /// One-line description.
    pub summary: &'static str,
}

impl Builtin {
    /// `name(p1, p2, key: …)` as shown in hints.
    pub fn signature(&self) -> String {
        let ps: Vec<String> = self
            .params
            .iter()
            .map(|p| match (p.keyword_only, p.required) {
                (true, _) => format!("{}: …", p.name),
                (false, true) => p.name.to_owned(),
                (false, false) => format!("[{}]", p.name),
            })
            .collect();
        format!("{}({})", self.name, ps.join(", "))
    }
}

use ArgKind::*;

/// Every built-in function, alphabetically.
pub const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "balred",
        params: &[req("sys", System), req("order", PosInt)],
        job: true,
        summary: "balanced truncation of a stable system to `order` states",
    },
    Builtin {
        name: "care",
        params: &[
            req("a", RealMatrix),
            req("b", RealMatrix),
            req("q", RealMatrix),
            req("r", RealMatrix),
        ],
        job: true,
        summary: "continuous algebraic Riccati equation A'X + XA - XB R⁻¹ B'X + Q = 0",
    },
    Builtin {
        name: "codegen",
        params: &[
            req("sys", System),
            req("ts", Real),
            kw("method", Str),
            kw("formats", StrList),
            kw("precision", Str),
            kw("realization", Str),
            kw("prewarp", Real),
            kw("umin", Real),
            kw("umax", Real),
            kw("name", Str),
        ],
        job: true,
        summary: "discretize a controller and generate C, Rust, JSON and MATLAB code (an `export` binding)",
    },
    Builtin {
        name: "constant",
        params: &[req("value", Real)],
        job: false,
        summary: "constant time signal",
    },
    Builtin {
        name: "dare",
        params: &[
            req("a", RealMatrix),
            req("b", RealMatrix),
            req("q", RealMatrix),
            req("r", RealMatrix),
        ],
        job: true,
        summary: "discrete algebraic Riccati equation",
    },
    Builtin {
        name: "eye",
        params: &[req("rows", PosInt), opt("cols", PosInt)],
        job: false,
        summary: "identity matrix",
    },
    Builtin {
        name: "feedback",
        params: &[req("sys", System), opt("k", System), kw("sign", Real)],
        job: false,
        summary: "negative feedback loop sys/(1 + k·sys) (`sign: 1` for positive feedback)",
    },
    Builtin {
        name: "full",
        params: &[req("rows", PosInt), req("cols", PosInt)],
        job: false,
        summary: "full complex uncertainty block of size rows×cols (for `mussv`)",
    },
    Builtin {
        name: "h2norm",
        params: &[req("sys", System)],
        job: true,
        summary: "H2 norm of a stable system",
    },
    Builtin {
        name: "h2syn",
        params: &[req("plant", Plant), req("nmeas", PosInt), req("ncon", PosInt)],
        job: true,
        summary: "H2-optimal controller for a generalized plant",
    },
    Builtin {
        name: "hankelmr",
        params: &[req("sys", System), req("order", PosInt)],
        job: true,
        summary: "optimal Hankel-norm approximation (Glover) to `order` states",
    },
    Builtin {
        name: "hinfnorm",
        params: &[req("sys", System)],
        job: true,
        summary: "H∞ norm and peak frequency",
    },
    Builtin {
        name: "hinfsyn",
        params: &[req("plant", Plant), req("nmeas", PosInt), req("ncon", PosInt)],
        job: true,
        summary: "H∞ controller by γ-iteration (Glover–Doyle)",
    },
    Builtin {
        name: "hsvd",
        params: &[req("sys", System)],
        job: true,
        summary: "Hankel singular values",
    },
    Builtin {
        name: "lft",
        params: &[
            req("plant", AnyPlant),
            req("k", System),
            opt("nmeas", PosInt),
            opt("ncon", PosInt),
        ],
        job: false,
        summary: "lower LFT F_l(P, K): closes the last outputs/inputs of P with the controller K",
    },
    Builtin {
        name: "load",
        params: &[req("path", Str), opt("var", Str)],
        job: false,
        summary: "matrix from a CSV file, or variable `var` of a MATLAB v5 .mat file, next to the .mu file",
    },
    Builtin {
        name: "lqr",
        params: &[req("sys", System), req("q", RealMatrix), req("r", RealMatrix)],
        job: true,
        summary: "linear-quadratic regulator gain",
    },
    Builtin {
        name: "lsim",
        params: &[
            req("sys", System),
            req("u", Input),
            opt("t", RealMatrix),
            kw("t_final", Real),
            kw("dt", Real),
            kw("perturb", PercentList),
            kw("reference", PosInt),
        ],
        job: true,
        summary: "response to input signals (or samples `u` at times `t`), optionally tracking errors and perturbed responses",
    },
    Builtin {
        name: "lyap",
        params: &[req("a", RealMatrix), req("q", RealMatrix)],
        job: true,
        summary: "Lyapunov equation AX + XA' + Q = 0",
    },
    Builtin {
        name: "makeweight",
        params: &[req("dc", Real), req("crossover", Real), req("hf", Real)],
        job: false,
        summary: "first-order weight with gain `dc` at 0, 1 at `crossover` rad/s, `hf` at ∞",
    },
    Builtin {
        name: "multisine",
        params: &[req("omegas", RealList), opt("amplitudes", RealList)],
        job: false,
        summary: "sum of sines Σ aₖ·sin(ωₖ t) (ωₖ in rad/s; amplitudes default to 1)",
    },
    Builtin {
        name: "mussv",
        params: &[req("m", MatrixOrSystem), req("blocks", Blocks)],
        job: true,
        summary: "structured singular value bounds for a block structure",
    },
    Builtin {
        name: "musyn",
        params: &[
            req("plant", Plant),
            req("nmeas", PosInt),
            req("ncon", PosInt),
            kw("max_iter", PosInt),
            kw("fit_order", FitOrder),
            kw("omega", Grid),
            kw("target", Real),
            kw("tol", Real),
            kw("mixed", Bool),
            kw("beta_search", Bool),
            kw("d_fit", Str),
            kw("d_fit_slack", Real),
            kw("seed", Real),
            kw("reduce", PosInt),
        ],
        job: true,
        summary: "μ-synthesis by D-K iteration",
    },
    Builtin {
        name: "ones",
        params: &[req("rows", PosInt), opt("cols", PosInt)],
        job: false,
        summary: "matrix of ones",
    },
    Builtin {
        name: "pid",
        params: &[opt("kp", Real), opt("ki", Real), opt("kd", Real), kw("tf", Real)],
        job: false,
        summary: "PID controller Kp + Ki/s + Kd·s/(tf·s + 1)",
    },
    Builtin {
        name: "poles",
        params: &[req("sys", System)],
        job: true,
        summary: "poles of a system (nominal poles of an uncertain one) and stability",
    },
    Builtin {
        name: "pulses",
        params: &[req("times", RealList), req("width", Real), opt("amplitude", Real)],
        job: false,
        summary: "rectangular pulses of height `amplitude` and duration `width` starting at `times`",
    },
    Builtin {
        name: "real",
        params: &[req("size", PosInt)],
        job: false,
        summary: "real repeated scalar uncertainty block δ·I (for `mussv`)",
    },
    Builtin {
        name: "rep",
        params: &[req("size", PosInt)],
        job: false,
        summary: "complex repeated scalar uncertainty block δ·I (for `mussv`)",
    },
    Builtin {
        name: "robperf",
        params: &[req("sys", System), kw("omega", Grid)],
        job: true,
        summary: "robust performance margin of an uncertain closed loop (its inputs/outputs are the performance channels)",
    },
    Builtin {
        name: "robstab",
        params: &[req("sys", System), kw("omega", Grid)],
        job: true,
        summary: "robust stability margin of an uncertain system",
    },
    Builtin {
        name: "sine",
        params: &[req("omega", Real), opt("amplitude", Real)],
        job: false,
        summary: "sine signal amplitude·sin(ω t), ω in rad/s",
    },
    Builtin {
        name: "square",
        params: &[req("period", Real), opt("amplitude", Real)],
        job: false,
        summary: "square wave: +amplitude for the first half of each period, −amplitude for the second",
    },
    Builtin {
        name: "ss",
        params: &[
            req("a", RealMatrix),
            req("b", RealMatrix),
            req("c", RealMatrix),
            req("d", RealMatrix),
        ],
        job: false,
        summary: "state-space system ẋ = Ax + Bu, y = Cx + Du",
    },
    Builtin {
        name: "step",
        params: &[
            req("sys", System),
            kw("t_final", Real),
            kw("perturb", PercentList),
            kw("samples", PosInt),
            kw("amplitude", Real),
        ],
        job: true,
        summary: "step response and its metrics (optionally at perturbed uncertain values)",
    },
    Builtin {
        name: "tf",
        params: &[req("num", System), opt("den", System)],
        job: false,
        summary: "transfer function num/den, usually with polynomials in `s`",
    },
    Builtin {
        name: "triangle",
        params: &[req("period", Real), opt("amplitude", Real)],
        job: false,
        summary: "triangle wave between −amplitude and +amplitude, rising from 0 at t = 0",
    },
    Builtin {
        name: "ucomplex",
        params: &[req("nominal", Matrix), kw("radius", Real), kw("percent", Percent)],
        job: false,
        summary: "uncertain complex parameter in a disc around `nominal`",
    },
    Builtin {
        name: "ultidyn",
        params: &[req("rows", PosInt), req("cols", PosInt), kw("bound", Real)],
        job: false,
        summary: "uncertain linear time-invariant dynamics with ‖Δ‖∞ ≤ bound (default 1)",
    },
    Builtin {
        name: "ureal",
        params: &[req("nominal", Real), kw("percent", Percent), kw("plusminus", Real)],
        job: false,
        summary: "uncertain real parameter: nominal ± percent% or nominal ± plusminus",
    },
    Builtin {
        name: "zeros",
        params: &[req("rows", PosInt), opt("cols", PosInt)],
        job: false,
        summary: "matrix of zeros",
    },
];

/// Looks a built-in up by name.
pub fn builtin(name: &str) -> Option<&'static Builtin> {
    BUILTINS.iter().find(|b| b.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_sorted_unique_and_well_formed() {
        for w in BUILTINS.windows(2) {
            assert!(w[0].name < w[1].name, "{} before {}", w[0].name, w[1].name);
        }
        for b in BUILTINS {
            // Required positional parameters come first.
            let first_optional = b.params.iter().position(|p| !p.required);
            if let Some(i) = first_optional {
                assert!(b.params[i..].iter().all(|p| !p.required), "{}", b.name);
            }
            assert!(b.params.iter().all(|p| !(p.keyword_only && p.required)), "{}", b.name);
        }
        assert_eq!(builtin("ss").map(Builtin::signature).as_deref(), Some("ss(a, b, c, d)"));
        assert_eq!(
            builtin("step").map(Builtin::signature).as_deref(),
            Some("step(sys, t_final: …, perturb: …, samples: …, amplitude: …)")
        );
        assert!(builtin("nope").is_none());
    }
}
