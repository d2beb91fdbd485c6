//! Reading the report's JSON (`docs/report-schema.md`) leniently.
//!
//! The Markdown and SVG outputs are rendered from the serialized report rather than from the
//! `dsl` structs: the JSON schema is the documented contract, so the renderers need nothing
//! but it, and a field a renderer does not know is ignored instead of breaking the build.
//! `null` (a non-finite number) and missing numbers read as NaN, which the formatters show
//! as `—`.

use serde_json::Value;

/// A number, NaN for `null`, missing or non-numeric values.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// The number `v[key]` (NaN when absent or `null`).
pub fn field(v: &Value, key: &str) -> f64 {
    v.get(key).map_or(f64::NAN, num)
}

/// The number `v[key]`, with `null` read as +∞ (margins and norms use `null` for ∞).
pub fn field_or_inf(v: &Value, key: &str) -> f64 {
    match v.get(key) {
        Some(Value::Null) => f64::INFINITY,
        Some(x) => num(x),
        None => f64::NAN,
    }
}

/// An array of numbers (`null` entries → NaN); empty when `v` is not an array.
pub fn nums(v: &Value) -> Vec<f64> {
    v.as_array().map(|a| a.iter().map(num).collect()).unwrap_or_default()
}

/// The array of numbers `v[key]`.
pub fn nums_at(v: &Value, key: &str) -> Vec<f64> {
    v.get(key).map(nums).unwrap_or_default()
}

/// An array of arrays of numbers (rows of samples, a matrix).
pub fn rows_at(v: &Value, key: &str) -> Vec<Vec<f64>> {
    v.get(key).and_then(Value::as_array).map(|a| a.iter().map(nums).collect()).unwrap_or_default()
}

/// An array of `[re, im]` pairs.
pub fn complex_at(v: &Value, key: &str) -> Vec<(f64, f64)> {
    rows_at(v, key)
        .into_iter()
        .map(|z| (z.first().copied().unwrap_or(f64::NAN), z.get(1).copied().unwrap_or(0.0)))
        .collect()
}

/// The string `v[key]`.
pub fn text<'a>(v: &'a Value, key: &str) -> Option<&'a str> {
    v.get(key).and_then(Value::as_str)
}

/// The array `v[key]` (empty when absent).
pub fn list<'a>(v: &'a Value, key: &str) -> &'a [Value] {
    v.get(key).and_then(Value::as_array).map_or(&[], Vec::as_slice)
}

/// The jobs of a serialized report that succeeded, as `(name, kind, result)`.
pub fn ok_jobs(report: &Value) -> Vec<(&str, &str, &Value)> {
    list(report, "jobs")
        .iter()
        .filter(|j| j.get("status").and_then(Value::as_str) == Some("ok"))
        .filter_map(|j| {
            let r = j.get("result").filter(|r| !r.is_null())?;
            Some((text(j, "name")?, text(j, "kind")?, r))
        })
        .collect()
}

/// Turns a job name into a file-name stem (letters, digits and `_`).
pub fn file_stem(name: &str) -> String {
    name.chars().map(|c| if c.is_alphanumeric() || c == '_' { c } else { '_' }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn lenient_reads() {
        let v =
            json!({"a": 1.5, "n": null, "xs": [1, null, "x"], "m": [[1, 2], [3]], "z": [[1, -2]]});
        assert_eq!(field(&v, "a"), 1.5);
        assert!(field(&v, "n").is_nan() && field(&v, "missing").is_nan());
        assert_eq!(field_or_inf(&v, "n"), f64::INFINITY);
        assert!(field_or_inf(&v, "missing").is_nan());
        let xs = nums_at(&v, "xs");
        assert_eq!(xs[0], 1.0);
        assert!(xs[1].is_nan() && xs[2].is_nan());
        assert_eq!(rows_at(&v, "m"), vec![vec![1.0, 2.0], vec![3.0]]);
        assert_eq!(complex_at(&v, "z"), vec![(1.0, -2.0)]);
        assert!(list(&v, "a").is_empty() && nums_at(&v, "a").is_empty());
        assert_eq!(file_stem("K-r 2"), "K_r_2");
    }

    #[test]
    fn ok_jobs_skips_failures() {
        let r = json!({"jobs": [
            {"name": "a", "kind": "poles", "status": "ok", "result": {"stable": true}},
            {"name": "b", "kind": "poles", "status": "error", "result": null, "error": "x"}
        ]});
        let ok = ok_jobs(&r);
        assert_eq!(ok.len(), 1);
        assert_eq!((ok[0].0, ok[0].1), ("a", "poles"));
    }
}
