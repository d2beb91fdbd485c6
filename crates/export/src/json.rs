//! State-space JSON of a controller, in the report's schema.
//!
//! ```json
//! {"a": [[…], …], "b": [[…]], "c": [[…]], "d": [[…]],
//!  "ts": 0.001, "inputs": ["y1"], "outputs": ["u1"]}
//! ```
//!
//! Matrices are row-major nested arrays (one inner array per row), exactly as the `.mu`
//! report's `SystemData`; `"ts"` is present only for a discrete controller; `"inputs"` and
//! `"outputs"` are the signal names. The names also fix the sizes of empty matrices (a
//! controller without states has `"a": []` and `"b": []`). Numbers are written by serde_json's
//! shortest round-trip formatting and read back correctly rounded (the crate enables
//! `float_roundtrip`), so [`to_json`] followed by [`from_json`] is exact, bit for bit.

use faer::{Mat, MatRef};
use serde_json::{Map, Value, json};
use statespace::{Ss, Time};

use crate::error::{ExportError, Result};

fn rows(m: MatRef<'_, f64>) -> Value {
    Value::Array(
        (0..m.nrows())
            .map(|i| Value::Array((0..m.ncols()).map(|j| json!(m[(i, j)])).collect()))
            .collect(),
    )
}

/// The controller as a JSON value in the report's schema (see the module documentation).
///
/// # Example
/// ```
/// use faer::mat;
/// let k = statespace::Ss::new(mat![[-1.0]], mat![[2.0]], mat![[3.0]], mat![[0.5]]).unwrap();
/// let v = export::to_json(&k);
/// assert_eq!(v["a"][0][0], -1.0);
/// assert!(v.get("ts").is_none());
/// ```
pub fn to_json(sys: &Ss) -> Value {
    let mut obj = Map::new();
    obj.insert("a".into(), rows(sys.a()));
    obj.insert("b".into(), rows(sys.b()));
    obj.insert("c".into(), rows(sys.c()));
    obj.insert("d".into(), rows(sys.d()));
    if let Time::Discrete { ts } = sys.time() {
        obj.insert("ts".into(), json!(ts));
    }
    obj.insert("inputs".into(), json!(sys.input_names()));
    obj.insert("outputs".into(), json!(sys.output_names()));
    Value::Object(obj)
}

/// The controller as pretty-printed JSON text (see [`to_json`]).
pub fn to_json_string(sys: &Ss) -> String {
    // Serializing a `Value` built from finite numbers and strings cannot fail.
    serde_json::to_string_pretty(&to_json(sys)).unwrap_or_default()
}

fn names(v: &Value, key: &str) -> Result<Option<Vec<String>>> {
    match v.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(k, s)| {
                s.as_str().map(str::to_owned).ok_or_else(|| {
                    ExportError::Json(format!("\"{key}\"[{k}] is not a string: {s}"))
                })
            })
            .collect::<Result<Vec<_>>>()
            .map(Some),
        Some(other) => {
            Err(ExportError::Json(format!("\"{key}\" must be an array of strings, got {other}")))
        }
    }
}

/// Reads a row-major matrix; `cols` fixes the width when the matrix has no rows.
fn matrix(v: &Value, key: &str, cols_if_empty: Option<usize>) -> Result<Mat<f64>> {
    let rows = v
        .get(key)
        .ok_or_else(|| ExportError::Json(format!("missing key \"{key}\"")))?
        .as_array()
        .ok_or_else(|| ExportError::Json(format!("\"{key}\" must be an array of rows")))?;
    let mut data: Vec<Vec<f64>> = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter().enumerate() {
        let r = r
            .as_array()
            .ok_or_else(|| ExportError::Json(format!("\"{key}\"[{i}] must be an array (a row)")))?;
        let mut row = Vec::with_capacity(r.len());
        for (j, x) in r.iter().enumerate() {
            let x = x.as_f64().ok_or_else(|| {
                ExportError::Json(format!("\"{key}\"[{i}][{j}] is not a finite number: {x}"))
            })?;
            row.push(x);
        }
        if let Some(first) = data.first()
            && first.len() != row.len()
        {
            return Err(ExportError::Json(format!(
                "\"{key}\" is ragged: row 0 has {} entries but row {i} has {}",
                first.len(),
                row.len()
            )));
        }
        data.push(row);
    }
    let nr = data.len();
    let nc = data.first().map_or(cols_if_empty.unwrap_or(0), Vec::len);
    Ok(Mat::from_fn(nr, nc, |i, j| data[i][j]))
}

/// Reads a controller written by [`to_json`] (or any object in the report's schema).
///
/// `"ts"` (optional) makes the model discrete; `"inputs"`/`"outputs"` (optional) name the
/// signals and fix the sizes of empty matrices.
///
/// # Errors
/// * [`ExportError::Json`] for text that is not JSON, a missing key, a non-numeric entry or a
///   ragged matrix.
/// * [`ExportError::Ss`] when the matrices do not fit together, `ts` is not positive, or the
///   name lists do not match the sizes.
pub fn from_json(v: &Value) -> Result<Ss> {
    if !v.is_object() {
        return Err(ExportError::Json(format!("expected an object with keys a, b, c, d, got {v}")));
    }
    let inputs = names(v, "inputs")?;
    let outputs = names(v, "outputs")?;
    let a = matrix(v, "a", Some(0))?;
    let n = a.nrows();
    let b0 = matrix(v, "b", None)?;
    let d0 = matrix(v, "d", None)?;
    let c0 = matrix(v, "c", Some(n))?;
    // Sizes of empty matrices come from the name lists, else from the non-empty partner:
    // B is n×m, C is p×n, D is p×m.
    let m = match &inputs {
        Some(names) => names.len(),
        None if b0.nrows() > 0 => b0.ncols(),
        None => d0.ncols(),
    };
    let p = match &outputs {
        Some(names) => names.len(),
        None if d0.nrows() > 0 => d0.nrows(),
        None => c0.nrows(),
    };
    let b = if b0.nrows() == 0 && b0.ncols() == 0 { Mat::zeros(0, m) } else { b0 };
    let c = if c0.nrows() == 0 && c0.ncols() == 0 { Mat::zeros(0, n) } else { c0 };
    let d = if d0.nrows() == 0 && d0.ncols() == 0 { Mat::zeros(p, m) } else { d0 };
    let time = match v.get("ts") {
        None | Some(Value::Null) => Time::Continuous,
        Some(t) => Time::Discrete {
            ts: t
                .as_f64()
                .ok_or_else(|| ExportError::Json(format!("\"ts\" must be a number, got {t}")))?,
        },
    };
    let mut sys = Ss::with_time(a, b, c, d, time)?;
    if let Some(names) = inputs {
        sys = sys.with_input_names(names)?;
    }
    if let Some(names) = outputs {
        sys = sys.with_output_names(names)?;
    }
    Ok(sys)
}

/// Parses JSON text and reads the controller (see [`from_json`]).
///
/// # Errors
/// [`ExportError::Json`] for malformed text, then as [`from_json`].
pub fn from_json_str(text: &str) -> Result<Ss> {
    let v: Value = serde_json::from_str(text).map_err(|e| ExportError::Json(e.to_string()))?;
    from_json(&v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::mat;

    #[test]
    fn round_trip_discrete_with_names() {
        let k = Ss::new_discrete(
            mat![[0.5, 0.1], [0.0, 0.25]],
            mat![[1.0], [0.1]],
            mat![[0.3, -1.0 / 3.0]],
            mat![[0.0]],
            1e-3,
        )
        .unwrap()
        .with_input_names(["e"])
        .unwrap()
        .with_output_names(["tau"])
        .unwrap();
        let back = from_json_str(&to_json_string(&k)).unwrap();
        assert_eq!(back, k);
    }

    #[test]
    fn static_gain_round_trip() {
        let k = Ss::gain(mat![[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]]);
        let back = from_json(&to_json(&k)).unwrap();
        assert_eq!(back, k);
    }

    #[test]
    fn bad_documents_are_errors() {
        assert!(matches!(from_json_str("[1, 2]"), Err(ExportError::Json(_))));
        assert!(matches!(from_json_str("{\"a\": [[1]]}"), Err(ExportError::Json(_))));
        let ragged = r#"{"a": [[1, 2], [3]], "b": [[1], [1]], "c": [[1, 1]], "d": [[0]]}"#;
        assert!(matches!(from_json_str(ragged), Err(ExportError::Json(m)) if m.contains("ragged")));
        let misfit = r#"{"a": [[1]], "b": [[1], [1]], "c": [[1]], "d": [[0]]}"#;
        assert!(matches!(from_json_str(misfit), Err(ExportError::Ss(_))));
        let bad_ts = r#"{"a": [[1]], "b": [[1]], "c": [[1]], "d": [[0]], "ts": -1}"#;
        assert!(matches!(from_json_str(bad_ts), Err(ExportError::Ss(_))));
        let bad_names = r#"{"a": [[1]], "b": [[1]], "c": [[1]], "d": [[0]], "inputs": ["a", "b"]}"#;
        assert!(matches!(from_json_str(bad_names), Err(ExportError::Ss(_))));
    }

    mod properties {
        use super::*;
        use proptest::prelude::*;
        use testkit::strategies::{random_mat, random_stable, rng, seed};

        proptest! {
            #![proptest_config(ProptestConfig::with_cases(48))]
            #[test]
            fn json_round_trip_is_exact(s in seed(), n in 0usize..7, m in 1usize..4, p in 1usize..4, discrete in any::<bool>()) {
                let mut r = rng(s);
                let scale = 10f64.powi((s % 13) as i32 - 6);
                let a = random_stable(&mut r, n) * faer::Scale(scale);
                let b = random_mat(&mut r, n, m);
                let c = random_mat(&mut r, p, n) * faer::Scale(1.0 / 3.0);
                let d = random_mat(&mut r, p, m);
                let k = if discrete {
                    Ss::new_discrete(a, b, c, d, 1e-3 * (1.0 + (s % 7) as f64 / 3.0)).unwrap()
                } else {
                    Ss::new(a, b, c, d).unwrap()
                };
                let back = from_json_str(&to_json_string(&k)).unwrap();
                prop_assert_eq!(back, k);
            }
        }
    }
}
