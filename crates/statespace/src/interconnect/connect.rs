//! Interconnection of named blocks and summing junctions (MATLAB `connect` / `sysic`).
//!
//! Every block input is driven by the signal of the same name: the output of exactly one
//! block or summing junction, an external input, or both (an external input whose name is a
//! block output is added to that signal, as an injected disturbance). With all blocks
//! appended into $G = \operatorname{diag}(G_1, \dots, G_N)$ (inputs $u$, outputs $y$), the
//! wiring is a static matrix equation
//! $$ u = Q y + R w, \qquad z = S y + T w, $$
//! with 0/1 selection matrices $Q$, $R$, $S$, $T$ for the external inputs $w$ and the chosen
//! outputs $z$. Closing $u = Qy + v$ (one static loop closure, i.e. one LFT, as `sysic` does;
//! see [`super::feedback`](mod@super::feedback)) and then applying $R$, $S$, $T$ gives the result.
//!
//! Reference: G. J. Balas, J. C. Doyle, K. Glover, A. Packard, R. Smith, *μ-Analysis and
//! Synthesis Toolbox User's Guide*, MUSYN/The MathWorks 1995, `sysic`; MATLAB Control System
//! Toolbox `connect` and `sumblk` for the naming rules.

use super::feedback::close_static_loop;
use super::util::{append_parts, assemble, common_time};
use crate::error::{Result, SsError};
use crate::model::Ss;
use faer::Mat;
use std::collections::HashMap;

/// Sign of a term of a summing junction.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SumSign {
    /// The signal is added.
    Plus,
    /// The signal is subtracted.
    Minus,
}

impl SumSign {
    fn value(self) -> f64 {
        match self {
            SumSign::Plus => 1.0,
            SumSign::Minus => -1.0,
        }
    }
}

/// A summing junction `output = ± input₁ ± input₂ ± …` on scalar signals (MATLAB `sumblk`).
#[derive(Debug, Clone, PartialEq, Eq)]
#[doc(alias = "sumblk")]
pub struct Sum {
    output: String,
    terms: Vec<(SumSign, String)>,
}

/// `true` for a character that may appear in a signal name of [`Sum::parse`].
fn is_name_char(c: char) -> bool {
    !(c.is_whitespace() || matches!(c, '+' | '-' | '='))
}

impl Sum {
    /// A summing junction from its output name and signed input names.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] for an empty output name, an empty input name or no terms.
    pub fn new<S: Into<String>>(
        output: impl Into<String>,
        terms: impl IntoIterator<Item = (SumSign, S)>,
    ) -> Result<Sum> {
        let output = output.into();
        let terms: Vec<(SumSign, String)> = terms.into_iter().map(|(s, n)| (s, n.into())).collect();
        if output.is_empty() {
            return Err(SsError::InvalidArgument(
                "summing junction: the output name is empty".into(),
            ));
        }
        if terms.is_empty() {
            return Err(SsError::InvalidArgument(format!(
                "summing junction `{output}` has no inputs"
            )));
        }
        if terms.iter().any(|(_, n)| n.is_empty()) {
            return Err(SsError::InvalidArgument(format!(
                "summing junction `{output}` has an empty input name"
            )));
        }
        Ok(Sum { output, terms })
    }

    /// Parses `"e = r - y"` (MATLAB `sumblk('e = r - y')`): an output name, `=`, and signal
    /// names joined by `+` or `-` (a leading sign is optional). Names are runs of characters
    /// other than white space, `+`, `-` and `=`.
    ///
    /// # Errors
    /// [`SsError::InvalidArgument`] naming what is wrong (no `=`, a missing name, two signs in
    /// a row, …).
    ///
    /// # Example
    /// ```
    /// use statespace::interconnect::{Sum, SumSign};
    /// let e = Sum::parse("e = r - y")?;
    /// assert_eq!(e, Sum::new("e", [(SumSign::Plus, "r"), (SumSign::Minus, "y")])?);
    /// # Ok::<(), statespace::SsError>(())
    /// ```
    pub fn parse(spec: &str) -> Result<Sum> {
        let bad = |why: &str| SsError::InvalidArgument(format!("summing junction `{spec}`: {why}"));
        let (lhs, rhs) =
            spec.split_once('=').ok_or_else(|| bad("expected `output = ± input ± …`"))?;
        let output = lhs.trim();
        if output.is_empty() || !output.chars().all(is_name_char) {
            return Err(bad("the left-hand side must be one signal name"));
        }
        let mut terms = Vec::new();
        let mut sign: Option<SumSign> = None;
        let mut chars = rhs.chars().peekable();
        while let Some(&ch) = chars.peek() {
            if ch.is_whitespace() {
                chars.next();
            } else if ch == '+' || ch == '-' {
                if sign.is_some() {
                    return Err(bad("two signs in a row"));
                }
                sign = Some(if ch == '+' { SumSign::Plus } else { SumSign::Minus });
                chars.next();
            } else if ch == '=' {
                return Err(bad("more than one `=`"));
            } else {
                if sign.is_none() && !terms.is_empty() {
                    return Err(bad("missing `+` or `-` between two names"));
                }
                let mut name = String::new();
                while let Some(&c) = chars.peek() {
                    if !is_name_char(c) {
                        break;
                    }
                    name.push(c);
                    chars.next();
                }
                terms.push((sign.take().unwrap_or(SumSign::Plus), name));
            }
        }
        if sign.is_some() {
            return Err(bad("a sign is not followed by a signal name"));
        }
        if terms.is_empty() {
            return Err(bad("the right-hand side has no signal"));
        }
        Sum::new(output, terms)
    }

    /// The output signal's name.
    pub fn output(&self) -> &str {
        &self.output
    }

    /// The signed input signals.
    pub fn terms(&self) -> &[(SumSign, String)] {
        &self.terms
    }

    /// The junction as a static gain with named signals.
    fn to_ss(&self) -> Result<Ss> {
        let d = Mat::from_fn(1, self.terms.len(), |_, j| self.terms[j].0.value());
        Ss::gain(d)
            .with_input_names(self.terms.iter().map(|(_, n)| n.clone()))?
            .with_output_names([self.output.clone()])
    }
}

/// Connects named blocks and summing junctions into one model (MATLAB
/// `connect(blocks…, sums…, inputs, outputs)`, μ-Tools `sysic`).
///
/// * A block output (or summing-junction output) name defines a signal; it must be defined
///   once.
/// * Every block input is driven by the signal of the same name and/or by the external
///   input of that name. One signal may drive many block inputs.
/// * `inputs` are the external inputs of the result, in order. A name that is also a block
///   output is added to that signal (an injected disturbance). An input that drives nothing
///   gives a zero column.
/// * `outputs` are signal names (block outputs or external inputs), in order; repeats allowed.
///
/// The state of the result is the states of `blocks` in order (summing junctions have none).
/// Messages number blocks by their index in `blocks` and junctions by their index in `sums`.
///
/// # Tolerances
/// The algebraic loop `I − Q·D` is ill posed when its `rcond₁ ≤ SINGULAR_RCOND_FACTOR·M·ε`
/// (`M` = total number of block inputs; [`crate::tol::SINGULAR_RCOND_FACTOR`]).
///
/// # Errors
/// * [`SsError::Signal`]: a block input is never driven ("signal `e` is never driven: it is
///   an input of block 2 but no block or summing junction outputs it and it is not an external
///   input"); a signal is driven by two blocks (both named); an external input is listed
///   twice; an output is not a signal of the diagram.
/// * [`SsError::IllPosed`]: the algebraic loop is singular; the message lists the signals on
///   the loop(s).
/// * [`SsError::TimeDomainMismatch`] for blocks with different time domains (summing
///   junctions and continuous static gains fit any domain).
/// * [`SsError::InvalidArgument`] when there is neither a block nor a summing junction.
///
/// # Example
/// ```
/// use faer::mat;
/// use statespace::interconnect::{connect, Sum};
/// use statespace::Ss;
/// let g = Ss::new(mat![[0.0]], mat![[1.0]], mat![[1.0]], mat![[0.0]])?
///     .with_input_names(["u"])?.with_output_names(["y"])?; // 1/s
/// let k = Ss::gain(mat![[2.0]]).with_input_names(["e"])?.with_output_names(["u"])?;
/// let t = connect(&[g, k], &[Sum::parse("e = r - y")?], &["r"], &["y"])?; // 2/(s+2)
/// assert_eq!(t.a()[(0, 0)], -2.0);
/// # Ok::<(), statespace::SsError>(())
/// ```
#[doc(alias = "sysic")]
pub fn connect(blocks: &[Ss], sums: &[Sum], inputs: &[&str], outputs: &[&str]) -> Result<Ss> {
    if blocks.is_empty() && sums.is_empty() {
        return Err(SsError::InvalidArgument(
            "connect needs at least one block or summing junction".into(),
        ));
    }
    let sum_blocks: Vec<Ss> = sums.iter().map(Sum::to_ss).collect::<Result<_>>()?;
    let all: Vec<&Ss> = blocks.iter().chain(&sum_blocks).collect();
    let label = |i: usize| {
        if i < blocks.len() {
            format!("block {i}")
        } else {
            format!("summing junction {}", i - blocks.len())
        }
    };
    let time = common_time(&all)?;

    // Offsets of each block's inputs and outputs in diag(G1, …, GN).
    let mut in_off = Vec::with_capacity(all.len());
    let mut out_off = Vec::with_capacity(all.len());
    let (mut mt, mut pt) = (0, 0);
    for s in &all {
        in_off.push(mt);
        out_off.push(pt);
        mt += s.ninputs();
        pt += s.noutputs();
    }

    // Signals: name -> (block, global output index).
    let mut driver: HashMap<&str, (usize, usize)> = HashMap::new();
    for (bi, s) in all.iter().enumerate() {
        for (j, name) in s.output_names().iter().enumerate() {
            if let Some(&(other, _)) = driver.get(name.as_str()) {
                let problem = if other == bi {
                    format!("is driven twice: it is named by two outputs of {}", label(bi))
                } else {
                    format!("is driven by two blocks: {} and {}", label(other), label(bi))
                };
                return Err(SsError::Signal { name: name.clone(), problem });
            }
            driver.insert(name, (bi, out_off[bi] + j));
        }
    }
    let mut external: HashMap<&str, usize> = HashMap::new();
    for (e, &name) in inputs.iter().enumerate() {
        if external.insert(name, e).is_some() {
            return Err(SsError::Signal {
                name: name.to_string(),
                problem: "is listed twice as an external input".into(),
            });
        }
    }

    let next = inputs.len();
    let mut q = Mat::<f64>::zeros(mt, pt);
    let mut r = Mat::<f64>::zeros(mt, next);
    for (bi, s) in all.iter().enumerate() {
        for (j, name) in s.input_names().iter().enumerate() {
            let gi = in_off[bi] + j;
            let from_block = driver.get(name.as_str());
            let from_outside = external.get(name.as_str());
            if let Some(&(_, go)) = from_block {
                q[(gi, go)] = 1.0;
            }
            if let Some(&e) = from_outside {
                r[(gi, e)] = 1.0;
            }
            if from_block.is_none() && from_outside.is_none() {
                return Err(SsError::Signal {
                    name: name.clone(),
                    problem: format!(
                        "is never driven: it is an input of {} but no block or summing junction outputs it and it is not an external input",
                        label(bi)
                    ),
                });
            }
        }
    }
    let mut sel = Mat::<f64>::zeros(outputs.len(), pt);
    let mut thru = Mat::<f64>::zeros(outputs.len(), next);
    for (k, &name) in outputs.iter().enumerate() {
        let from_block = driver.get(name);
        let from_outside = external.get(name);
        if let Some(&(_, go)) = from_block {
            sel[(k, go)] = 1.0;
        }
        if let Some(&e) = from_outside {
            thru[(k, e)] = 1.0;
        }
        if from_block.is_none() && from_outside.is_none() {
            return Err(SsError::Signal {
                name: name.to_string(),
                problem: "is requested as an output but does not exist: no block or summing junction outputs it and it is not an external input".into(),
            });
        }
    }

    let (a, b, c, d) = append_parts(&all);
    let describe = || {
        let on_loop = algebraic_loop_signals(&all, &driver);
        if on_loop.is_empty() {
            "the algebraic loop I − Q·D".to_string()
        } else {
            let list: Vec<String> = on_loop.iter().map(|n| format!("`{n}`")).collect();
            format!("the algebraic loop through signals {} (I − Q·D)", list.join(", "))
        }
    };
    let cl =
        close_static_loop((a.as_ref(), b.as_ref(), c.as_ref(), d.as_ref()), q.as_ref(), &describe)?;
    let b = &cl.b * &r;
    let c = &sel * &cl.c;
    let d = &sel * &cl.d * &r + &thru;
    assemble(
        time,
        (cl.a, b, c, d),
        inputs.iter().map(|s| s.to_string()).collect(),
        outputs.iter().map(|s| s.to_string()).collect(),
    )
}

/// The signals on (or between) algebraic loops: the direct-feedthrough graph (signal `a` →
/// signal `b` when `b` is an output of a block whose `D` couples an input named `a` to it),
/// with every signal that has no predecessor or no successor removed repeatedly, so that
/// only the cycles and the paths joining them remain. Listed in order of definition.
fn algebraic_loop_signals(all: &[&Ss], driver: &HashMap<&str, (usize, usize)>) -> Vec<String> {
    // Signals in order of definition, indexed by global output index.
    let names: Vec<&str> =
        all.iter().flat_map(|s| s.output_names().iter().map(String::as_str)).collect();
    let n = names.len();
    let mut edges: Vec<(usize, usize)> = Vec::new();
    let mut off = 0;
    for s in all {
        for (j, input) in s.input_names().iter().enumerate() {
            if let Some(&(_, from)) = driver.get(input.as_str()) {
                for i in 0..s.noutputs() {
                    if s.d()[(i, j)] != 0.0 {
                        edges.push((from, off + i));
                    }
                }
            }
        }
        off += s.noutputs();
    }
    let mut alive = vec![true; n];
    loop {
        let mut indeg = vec![0usize; n];
        let mut outdeg = vec![0usize; n];
        for &(u, v) in edges.iter().filter(|&&(u, v)| alive[u] && alive[v]) {
            outdeg[u] += 1;
            indeg[v] += 1;
        }
        let mut changed = false;
        for k in 0..n {
            if alive[k] && (indeg[k] == 0 || outdeg[k] == 0) {
                alive[k] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    (0..n).filter(|&k| alive[k]).map(|k| names[k].to_string()).collect()
}
