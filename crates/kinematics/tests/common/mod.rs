//! Shared helpers for the kinematics tests: reference-case loading and the
//! cases' comparison rule.
#![allow(dead_code)]

pub mod strategies;

use serde_json::Value;

/// Loads a reference case file from the repository's test data.
pub fn load_cases(file: &str) -> Vec<Value> {
    let path = format!(
        "{}/../../tests/data/thesis/{file}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let json: Value = serde_json::from_str(&text).expect("valid JSON");
    json["cases"].as_array().expect("cases array").clone()
}

/// `(abs, rel)` of a case for a field (per-field overrides first).
pub fn tolerance(case: &Value, field: &str) -> (f64, f64) {
    let t = &case["tolerance"];
    let f = &t["fields"][field];
    let pick = |v: &Value, k: &str| v[k].as_f64();
    (
        pick(f, "abs").or(pick(t, "abs")).unwrap_or(0.0),
        pick(f, "rel").or(pick(t, "rel")).unwrap_or(0.0),
    )
}

/// Asserts `|a − e| ≤ abs + rel |e|`.
pub fn assert_close(id: &str, field: &str, actual: f64, expected: f64, (abs, rel): (f64, f64)) {
    assert!(
        (actual - expected).abs() <= abs + rel * expected.abs(),
        "{id} {field}: got {actual:e}, expected {expected:e} (abs {abs:e}, rel {rel:e})"
    );
}

/// Flattens nested JSON arrays of numbers.
pub fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(flat).collect(),
        Value::Number(n) => vec![n.as_f64().unwrap()],
        other => panic!("not a number array: {other}"),
    }
}

/// Compares a field element-wise.
pub fn check_field(case: &Value, field: &str, actual: &[f64]) {
    let id = case["id"].as_str().unwrap();
    let expected = flat(&case["expected"][field]);
    assert_eq!(actual.len(), expected.len(), "{id} {field}: length");
    let tol = tolerance(case, field);
    for (a, e) in actual.iter().zip(&expected) {
        assert_close(id, field, *a, *e, tol);
    }
}

/// A 2D vector from a JSON pair.
pub fn vec2(v: &Value) -> manip_kinematics::Vec2 {
    let f = flat(v);
    manip_kinematics::Vec2::new(f[0], f[1])
}
