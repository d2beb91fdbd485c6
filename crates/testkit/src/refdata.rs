//! Loader for the reference-value JSON files copied into `tests/data/`.
//!
//! The files came from SLICOT, scipy, python-control and Octave runs (see each file's
//! `description`, `conventions` and `versions` fields and `tests/data/README.md`).

use faer::Mat;
use serde_json::Value;
use std::path::PathBuf;

/// Path of a file in the workspace's `tests/data/` folder.
pub fn data_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/data").join(name)
}

/// Reads and parses `tests/data/<name>`.
pub fn load(name: &str) -> Value {
    let path = data_path(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read reference file {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("bad JSON in {}: {e}", path.display()))
}

/// A real matrix from a row-major nested list. A scalar becomes 1×1, a flat list a column,
/// and an empty list a 0×0 matrix.
pub fn mat(v: &Value) -> Mat<f64> {
    match v {
        Value::Number(x) => Mat::from_fn(1, 1, |_, _| x.as_f64().expect("number")),
        Value::Array(rows) if rows.is_empty() => Mat::zeros(0, 0),
        Value::Array(rows) if !rows[0].is_array() => {
            Mat::from_fn(rows.len(), 1, |i, _| num(&rows[i]))
        }
        Value::Array(rows) => {
            let ncols = rows[0].as_array().map_or(0, |r| r.len());
            Mat::from_fn(rows.len(), ncols, |i, j| num(&rows[i][j]))
        }
        other => panic!("expected a matrix, found {other}"),
    }
}

/// A number (JSON null and the strings "inf"/"nan" map to the IEEE values).
pub fn num(v: &Value) -> f64 {
    match v {
        Value::Number(x) => x.as_f64().expect("number"),
        Value::String(s) => s.parse::<f64>().unwrap_or(f64::NAN),
        Value::Null => f64::NAN,
        other => panic!("expected a number, found {other}"),
    }
}

/// A list of numbers.
pub fn vec(v: &Value) -> Vec<f64> {
    v.as_array().expect("array").iter().map(num).collect()
}
