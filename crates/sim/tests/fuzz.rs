//! Fuzzing on the stable toolchain, driven by proptest with a fixed seed: the
//! scenario parser and runner, and the URDF loader, take mutated copies of a
//! seed corpus (the bundled scenarios and URDFs, and `tests/data/bad/`)
//! without panicking. Scenario mutations also set every key the format
//! documents (docs/scenario-format.md) to hostile values. `cargo test` runs a bounded number of cases;
//! `MANIP_FUZZ_CASES=100000 cargo test -p manip-sim --test fuzz` runs more.
//! An input that ever crashed joins `tests/data/bad/` with its expectation.

use std::path::Path;

use manip_sim::{Scenario, ScenarioError};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn cases(default: u32) -> u32 {
    std::env::var("MANIP_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha))
}

fn bad_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bad")
}

/// The scenario texts the mutations start from.
fn scenario_seeds() -> Vec<String> {
    let mut seeds: Vec<String> = manip_sim::BUNDLED
        .iter()
        .map(|b| b.text.to_owned())
        .collect();
    let mut bad: Vec<_> = std::fs::read_dir(bad_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    bad.sort();
    seeds.extend(bad.iter().map(|p| std::fs::read_to_string(p).unwrap()));
    seeds
}

/// Values that have broken parsers and runners, and ordinary ones (so that
/// mutated scenarios also pass validation and run).
const HOSTILE: [&str; 24] = [
    "0.5",
    "1.0",
    "2",
    "10",
    "0.01",
    "false",
    "\"code\"",
    "\"eq\"",
    "[0.1, 0.2]",
    "[0.1, 0.2, 0.3]",
    "1e308",
    "-1e308",
    "nan",
    "inf",
    "-1",
    "0",
    "9223372036854775807",
    "4611686018427387904",
    "\"\"",
    "[]",
    "[[]]",
    "{}",
    "true",
    "\"x\"",
];

/// Every documented key of docs/scenario-format.md, as `(table, key)`:
/// "top" for the keys outside a table, "[obstacles]" and "[arms]" for the
/// arrays of tables.
fn documented_keys() -> Vec<(String, String)> {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md"),
    )
    .unwrap();
    let mut keys = Vec::new();
    let mut table = None;
    for line in doc.lines() {
        if let Some(rest) = line.strip_prefix("### `[") {
            table = rest.split("]`").next().map(str::to_owned);
        } else if let (Some(t), Some(rest)) = (&table, line.strip_prefix("| `")) {
            keys.push((t.clone(), rest.split('`').next().unwrap().to_owned()));
        }
    }
    assert!(keys.len() > 80, "{} documented keys", keys.len());
    keys
}

#[derive(Debug, Clone)]
enum Mutation {
    /// Set documented key `key` (an index into [`documented_keys`]) to a
    /// hostile value, in its table when the scenario has it.
    Key { key: usize, hostile: usize },
    /// Replace the value of line `line` (a `key = value` line) by a hostile one.
    Value { line: usize, hostile: usize },
    /// Flip byte `at` to `byte`.
    Byte { at: usize, byte: u8 },
    /// Delete `len` bytes at `at`.
    Delete { at: usize, len: usize },
    /// Duplicate line `line`.
    Duplicate { line: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(key, hostile)| Mutation::Key { key, hostile }),
        4 => (any::<usize>(), 0..HOSTILE.len()).prop_map(|(line, hostile)| Mutation::Value { line, hostile }),
        2 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::Byte { at, byte }),
        1 => (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        1 => any::<usize>().prop_map(|line| Mutation::Duplicate { line }),
    ]
}

fn apply(text: &str, m: &Mutation, keys: &[(String, String)]) -> String {
    let lines: Vec<&str> = text.lines().collect();
    match *m {
        Mutation::Key { .. } if keys.is_empty() => text.to_owned(),
        Mutation::Key { key, hostile } => {
            let (table, name) = &keys[key % keys.len()];
            let header = match table.as_str() {
                "top" => String::new(),
                t if t.starts_with('[') => format!("[{t}]"),
                t => format!("[{t}]"),
            };
            let assignment = format!("{name} = {}", HOSTILE[hostile]);
            if header.is_empty() {
                return format!("{assignment}\n{text}");
            }
            match lines.iter().position(|l| l.trim() == header) {
                Some(i) => {
                    let mut out: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
                    out.insert(i + 1, assignment);
                    out.join("\n")
                }
                None => format!("{text}\n{header}\n{assignment}\n"),
            }
        }
        Mutation::Value { line, hostile } => {
            let values: Vec<usize> = (0..lines.len())
                .filter(|i| lines[*i].contains(" = "))
                .collect();
            if values.is_empty() {
                return text.to_owned();
            }
            let i = values[line % values.len()];
            let key = lines[i].split(" = ").next().unwrap();
            let mut out: Vec<String> = lines.iter().map(|l| (*l).to_owned()).collect();
            out[i] = format!("{key} = {}", HOSTILE[hostile]);
            out.join("\n")
        }
        Mutation::Byte { at, byte } => {
            let mut bytes = text.as_bytes().to_vec();
            if !bytes.is_empty() {
                let i = at % bytes.len();
                bytes[i] = byte;
            }
            String::from_utf8_lossy(&bytes).into_owned()
        }
        Mutation::Delete { at, len } => {
            let bytes = text.as_bytes();
            if bytes.is_empty() {
                return String::new();
            }
            let i = at % bytes.len();
            let j = (i + len).min(bytes.len());
            String::from_utf8_lossy(&[&bytes[..i], &bytes[j..]].concat()).into_owned()
        }
        Mutation::Duplicate { line } => {
            if lines.is_empty() {
                return text.to_owned();
            }
            let i = line % lines.len();
            let mut out: Vec<&str> = lines.clone();
            out.insert(i, lines[i]);
            out.join("\n")
        }
    }
}

/// Checks a mutated scenario: parsing never panics; a scenario that passes
/// validation runs (when short enough to run here) without panicking, and
/// fails, if at all, only as a run (`ScenarioError::Run`), never on
/// validation.
fn exercise(text: &str) -> Result<(), TestCaseError> {
    let Ok(scenario) = Scenario::from_toml(text, &bad_dir()) else {
        return Ok(());
    };
    if manip_sim::total_steps(&scenario) > 5_000 {
        return Ok(());
    }
    match manip_sim::run(&scenario) {
        Ok(_) | Err(ScenarioError::Run { .. }) => Ok(()),
        Err(other) => Err(TestCaseError::fail(format!(
            "validation passed, the run then refused it: {other}\n{text}"
        ))),
    }
}

#[test]
fn mutated_scenarios_never_panic_and_check_ok_means_the_run_validates() {
    let seeds = scenario_seeds();
    let keys = documented_keys();
    // Mostly the bundled scenarios (valid, so mutations reach the runner),
    // sometimes the bad corpus.
    let bundled = manip_sim::BUNDLED.len();
    let seed = prop_oneof![3 => 0..bundled, 1 => 0..seeds.len()];
    let strategy = (seed, prop::collection::vec(mutation(), 1..3));
    runner(cases(300))
        .run(&strategy, |(seed, mutations)| {
            let text = mutations
                .iter()
                .fold(seeds[seed].clone(), |t, m| apply(&t, m, &keys));
            exercise(&text)
        })
        .unwrap();
}

#[test]
fn mutated_urdfs_never_panic_the_loader() {
    use manip_kinematics::{UrdfChain, UrdfOptions};
    let seeds = [
        manip_models::PANDA_URDF.to_owned(),
        std::fs::read_to_string(bad_dir().join("negative-velocity.urdf")).unwrap(),
        std::fs::read_to_string(bad_dir().join("deep.urdf")).unwrap(),
    ];
    let strategy = (0..seeds.len(), prop::collection::vec(mutation(), 1..6));
    runner(cases(200))
        .run(&strategy, |(seed, mutations)| {
            let text = mutations
                .iter()
                .fold(seeds[seed].clone(), |t, m| apply(&t, m, &[]));
            let _ = UrdfChain::from_urdf_str(&text, &UrdfOptions::default());
            Ok(())
        })
        .unwrap();
}
