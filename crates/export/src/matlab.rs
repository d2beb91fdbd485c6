//! MATLAB/Octave script that rebuilds a controller with `ss(...)`.
//!
//! The script assigns `A`, `B`, `C`, `D` (every entry with 17 significant digits, the
//! precision of `%.17g`, so that each `f64` is reproduced exactly), then
//! `<name> = ss(A, B, C, D)` or `ss(A, B, C, D, ts)` for a discrete controller, and sets
//! `InputName` / `OutputName`. It runs unchanged in MATLAB (Control System Toolbox) and in
//! Octave (`pkg load control`). Empty matrices are written as `zeros(r, c)` so their sizes
//! survive.

use faer::MatRef;
use statespace::{Ss, Time};
use std::fmt::Write;

use crate::error::Result;
use crate::ident::{check_identifier, f64_17};

fn matrix(out: &mut String, var: &str, m: MatRef<'_, f64>) {
    if m.nrows() == 0 || m.ncols() == 0 {
        let _ = writeln!(out, "{var} = zeros({}, {});", m.nrows(), m.ncols());
        return;
    }
    let _ = writeln!(out, "{var} = [");
    for i in 0..m.nrows() {
        let row: Vec<String> = (0..m.ncols()).map(|j| f64_17(m[(i, j)])).collect();
        let sep = if i + 1 < m.nrows() { ";" } else { "" };
        let _ = writeln!(out, "  {}{sep}", row.join(", "));
    }
    let _ = writeln!(out, "];");
}

fn cell(names: &[String]) -> String {
    let quoted: Vec<String> =
        names.iter().map(|s| format!("'{}'", s.replace('\'', "''"))).collect();
    format!("{{{}}}", quoted.join(", "))
}

/// A MATLAB/Octave script defining the controller as the variable `name`.
///
/// # Arguments
/// * `sys` — the controller (continuous or discrete).
/// * `name` — the variable name (see [`check_identifier`](crate::check_identifier)).
/// * `comments` — provenance lines written as `%` comments at the top.
///
/// # Errors
/// [`ExportError::InvalidName`](crate::ExportError::InvalidName) for an unusable `name`.
///
/// # Example
/// ```
/// use faer::mat;
/// let k = statespace::Ss::new_discrete(mat![[0.5]], mat![[1.0]], mat![[2.0]], mat![[0.0]], 0.01).unwrap();
/// let m = export::to_matlab(&k, "K", &["from the docs".to_owned()]).unwrap();
/// assert!(m.contains("K = ss(A, B, C, D, 1.0000000000000000e-2);"));
/// ```
pub fn to_matlab(sys: &Ss, name: &str, comments: &[String]) -> Result<String> {
    check_identifier(name)?;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "% {name}: {} controller with {} states, {} inputs, {} outputs, exported by dkit.",
        sys.time(),
        sys.nstates(),
        sys.ninputs(),
        sys.noutputs()
    );
    for line in comments {
        for l in line.lines() {
            let _ = writeln!(out, "% {l}");
        }
    }
    let _ = writeln!(out, "% Entries carry 17 significant digits (exact double precision).");
    matrix(&mut out, "A", sys.a());
    matrix(&mut out, "B", sys.b());
    matrix(&mut out, "C", sys.c());
    matrix(&mut out, "D", sys.d());
    match sys.time() {
        Time::Continuous => {
            let _ = writeln!(out, "{name} = ss(A, B, C, D);");
        }
        Time::Discrete { ts } => {
            let _ = writeln!(out, "{name} = ss(A, B, C, D, {});", f64_17(ts));
        }
    }
    let _ = writeln!(out, "{name}.InputName = {};", cell(sys.input_names()));
    let _ = writeln!(out, "{name}.OutputName = {};", cell(sys.output_names()));
    Ok(out)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use faer::{Mat, mat};

    /// Reads back the matrix assigned to `var` in a script written by [`to_matlab`]: either
    /// `var = zeros(r, c);` or `var = [ … ];` with rows separated by `;` and entries by `,`.
    pub(crate) fn parse_matrix(script: &str, var: &str) -> Mat<f64> {
        let zeros = format!("{var} = zeros(");
        if let Some(pos) = script.find(&zeros) {
            let rest = &script[pos + zeros.len()..];
            let inner = &rest[..rest.find(')').unwrap()];
            let dims: Vec<usize> = inner.split(',').map(|s| s.trim().parse().unwrap()).collect();
            return Mat::zeros(dims[0], dims[1]);
        }
        let open = format!("{var} = [");
        let pos = script.find(&open).unwrap();
        let rest = &script[pos + open.len()..];
        let body = &rest[..rest.find("];").unwrap()];
        let rows: Vec<Vec<f64>> = body
            .split(';')
            .map(|r| r.split(',').map(|x| x.trim().parse::<f64>().unwrap()).collect())
            .collect();
        Mat::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
    }

    #[test]
    fn script_shape_and_numbers() {
        let k = Ss::new(
            mat![[-1.0, 0.1], [0.0, -1.0 / 3.0]],
            mat![[1.0], [0.0]],
            mat![[1e-300, 7.0]],
            mat![[0.25]],
        )
        .unwrap()
        .with_input_names(["it's"])
        .unwrap();
        let s = to_matlab(&k, "Kc", &["line one\nline two".into()]).unwrap();
        assert!(s.contains("% line two\n"));
        assert!(s.contains("Kc = ss(A, B, C, D);"));
        assert!(s.contains("Kc.InputName = {'it''s'};"));
        assert_eq!(parse_matrix(&s, "A"), k.a().to_owned());
        assert_eq!(parse_matrix(&s, "C"), k.c().to_owned());
        assert!(to_matlab(&k, "1K", &[]).is_err());
    }

    #[test]
    fn empty_matrices_keep_their_sizes() {
        let k = Ss::gain(mat![[1.0, 2.0]]);
        let s = to_matlab(&k, "G", &[]).unwrap();
        assert!(s.contains("A = zeros(0, 0);"));
        assert_eq!(parse_matrix(&s, "B").ncols(), 2);
        assert_eq!(parse_matrix(&s, "C").nrows(), 1);
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;
        use testkit::strategies::{random_mat, random_stable, rng, seed};

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(48))]
            #[test]
            fn script_numbers_parse_back_exactly(s in seed(), n in 0usize..7, m in 1usize..4, p in 1usize..4) {
                let mut r = rng(s);
                let scale = 10f64.powi((s % 17) as i32 - 8);
                let k = Ss::new_discrete(
                    random_stable(&mut r, n) * faer::Scale(scale),
                    random_mat(&mut r, n, m),
                    random_mat(&mut r, p, n) * faer::Scale(1.0 / 7.0),
                    random_mat(&mut r, p, m),
                    0.01,
                )
                .unwrap();
                let script = to_matlab(&k, "K", &[]).unwrap();
                prop_assert_eq!(parse_matrix(&script, "A"), k.a().to_owned());
                prop_assert_eq!(parse_matrix(&script, "B"), k.b().to_owned());
                prop_assert_eq!(parse_matrix(&script, "C"), k.c().to_owned());
                prop_assert_eq!(parse_matrix(&script, "D"), k.d().to_owned());
                prop_assert!(script.contains("K = ss(A, B, C, D, 1.0000000000000000e-2);"));
            }
        }
    }
}
