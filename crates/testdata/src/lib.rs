//! Test support for the manip crates: loading the reference cases copied
//! from `shared/cases/` into `tests/data/thesis/`, and their comparison rule
//! `|actual − expected| ≤ abs + rel·|expected|` (per-field overrides first).
#![warn(missing_docs)]
#![allow(clippy::missing_panics_doc)]

use serde_json::Value;

/// The folder holding the reference case files.
pub fn data_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/thesis")
}

/// Parses a reference file.
pub fn load_file(file: &str) -> Value {
    let path = data_dir().join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).expect("valid JSON")
}

/// The `cases` array of a single-step reference file.
pub fn load_cases(file: &str) -> Vec<Value> {
    load_file(file)["cases"]
        .as_array()
        .expect("cases array")
        .clone()
}

/// The cases whose `function` starts with `prefix` (at least one).
pub fn cases_of<'a>(cases: &'a [Value], prefix: &str) -> Vec<&'a Value> {
    let found: Vec<&Value> = cases
        .iter()
        .filter(|c| c["function"].as_str().unwrap_or("").starts_with(prefix))
        .collect();
    assert!(!found.is_empty(), "no case for {prefix}");
    found
}

/// `(abs, rel)` for a field of a case or run (`tolerance.fields` first).
pub fn tolerance(holder: &Value, field: &str) -> (f64, f64) {
    let t = &holder["tolerance"];
    let f = &t["fields"][field];
    let pick = |v: &Value, k: &str| v[k].as_f64();
    (
        pick(f, "abs").or(pick(t, "abs")).unwrap_or(0.0),
        pick(f, "rel").or(pick(t, "rel")).unwrap_or(0.0),
    )
}

/// Whether `actual` matches `expected` within `(abs, rel)`.
pub fn close(actual: f64, expected: f64, (abs, rel): (f64, f64)) -> bool {
    (actual - expected).abs() <= abs + rel * expected.abs()
}

/// Asserts [`close`], naming the case and field.
pub fn assert_close(id: &str, field: &str, actual: f64, expected: f64, tol: (f64, f64)) {
    assert!(
        close(actual, expected, tol),
        "{id} {field}: got {actual:e}, expected {expected:e} (abs {:e}, rel {:e})",
        tol.0,
        tol.1
    );
}

/// Asserts that `actual` has as many entries as `expected` and that each is
/// [`close`] to its reference, naming the case, the field and the entry: a
/// short or long result fails instead of passing on the common prefix.
pub fn assert_all_close(id: &str, field: &str, actual: &[f64], expected: &[f64], tol: (f64, f64)) {
    assert_eq!(
        actual.len(),
        expected.len(),
        "{id} {field}: {} values, the reference has {}",
        actual.len(),
        expected.len()
    );
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert_close(id, &format!("{field}[{i}]"), *a, *e, tol);
    }
}

/// Flattens nested JSON arrays of numbers.
pub fn flat(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(flat).collect(),
        Value::Number(n) => vec![n.as_f64().expect("a number")],
        other => panic!("not a number array: {other}"),
    }
}

/// A number.
pub fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Compares an expected field of a case element-wise.
pub fn check_field(case: &Value, field: &str, actual: &[f64]) {
    let id = case["id"].as_str().unwrap_or("?");
    let expected = flat(&case["expected"][field]);
    assert_all_close(id, field, actual, &expected, tolerance(case, field));
}

/// A global allocator that counts allocations and the bytes held per thread
/// and forwards to the system allocator, for the "allocates nothing in the
/// loop" and "memory stays flat" tests:
///
/// ```ignore
/// #[global_allocator]
/// static GLOBAL: manip_testdata::CountingAllocator = manip_testdata::CountingAllocator;
/// let before = manip_testdata::allocations();
/// // … the loop …
/// assert_eq!(manip_testdata::allocations() - before, 0);
/// ```
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// Bytes this thread allocated minus the bytes it freed.
    /// (Memory freed here that another thread allocated counts as 0 below.)
    static LIVE: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
    /// The largest `LIVE` since the last [`reset_peak_bytes`].
    static PEAK: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

/// Adds `grown` bytes to the bytes held and takes `freed` away.
fn held(grown: usize, freed: usize) {
    let live = LIVE.with(|c| {
        c.set(c.get().saturating_add(grown).saturating_sub(freed));
        c.get()
    });
    PEAK.with(|p| p.set(p.get().max(live)));
}

/// Heap bytes this thread holds (allocated minus freed by it), when
/// [`CountingAllocator`] is the global allocator.
pub fn live_bytes() -> usize {
    LIVE.with(std::cell::Cell::get)
}

/// The most heap bytes this thread held since the last
/// [`reset_peak_bytes`].
pub fn peak_bytes() -> usize {
    PEAK.with(std::cell::Cell::get)
}

/// Starts a new peak at the bytes held now.
pub fn reset_peak_bytes() {
    PEAK.with(|p| p.set(live_bytes()));
}

/// Allocations (and reallocations) made by this thread so far, when
/// [`CountingAllocator`] is the global allocator.
pub fn allocations() -> usize {
    ALLOCATIONS.with(std::cell::Cell::get)
}

// A global allocator needs `unsafe impl GlobalAlloc`; this one only counts and
// forwards every call unchanged to the system allocator.
#[allow(unsafe_code)]
unsafe impl std::alloc::GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        held(layout.size(), 0);
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        held(0, layout.size());
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: std::alloc::Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        held(new_size, layout.size());
        unsafe { std::alloc::System.realloc(ptr, layout, new_size) }
    }
}
