//! Fuzzing on the stable toolchain, driven by proptest with a fixed seed: the
//! scenario parser and runner, and the URDF loader, take mutated copies of a
//! seed corpus (the bundled scenarios and URDFs, and `tests/data/bad/`)
//! without panicking. Scenario mutations also set every key the format
//! documents (docs/scenario-format.md) to hostile values, and whole
//! scenarios are generated from the documented keys, their types and valid
//! ranges. `cargo test` runs a bounded number of cases;
//! `MANIP_FUZZ_CASES=100000 cargo test -p manip-sim --test fuzz` runs more.
//! An input that ever crashed joins `tests/data/bad/` with its expectation.

use std::fmt::Write as _;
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
    documented_key_rows()
        .into_iter()
        .map(|k| {
            let table = match k.table.as_str() {
                "obstacles" | "arms" => format!("[{}]", k.table),
                _ => k.table,
            };
            (table, k.key)
        })
        .collect()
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

/// One row of a key table of docs/scenario-format.md.
#[derive(Debug, Clone)]
struct DocKey {
    /// "top", "arm", "planner.qp", "obstacles", …
    table: String,
    key: String,
    kind: String,
    default: String,
    valid: String,
    meaning: String,
}

/// Every key table row of docs/scenario-format.md ("top" for the keys
/// outside a table; the arrays of tables without their brackets).
fn documented_key_rows() -> Vec<DocKey> {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md"),
    )
    .unwrap();
    let mut keys = Vec::new();
    let mut table = None;
    for line in doc.lines() {
        if let Some(rest) = line.strip_prefix("### `[") {
            table = rest
                .split("]`")
                .next()
                .map(|t| t.trim_matches(|c| c == '[' || c == ']').to_owned());
        } else if let (Some(t), true) = (&table, line.starts_with("| `")) {
            // Escaped pipes (`\|`) are text inside a cell.
            let cells: Vec<String> = line
                .replace("\\|", "¦")
                .split('|')
                .map(|c| c.trim().to_owned())
                .collect();
            keys.push(DocKey {
                table: t.clone(),
                key: cells[1].trim_matches('`').to_owned(),
                kind: cells[2].clone(),
                default: cells[4].clone(),
                valid: cells[5].clone(),
                meaning: cells[6].clone(),
            });
        }
    }
    assert!(keys.len() > 80, "{} documented keys", keys.len());
    keys
}

/// A small deterministic generator (SplitMix64) for the scenario builder.
struct Dice(u64);

impl Dice {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// What the values of one generated scenario must agree on.
struct Shape {
    /// The arm's `kind`.
    kind: &'static str,
    /// Its coordinates.
    dof: usize,
    /// 2 (planar) or 3 (spatial).
    space: usize,
    method: &'static str,
    controller: &'static str,
    /// Coordinates of the tracking model.
    tracking_dof: usize,
    /// A dual-arm scenario.
    dual: bool,
    /// The tracking model is a `[tracking.model]` table.
    model_table: bool,
    /// The planner's `dt` and `steps` (both arms of a dual-arm scenario
    /// share them).
    planner_dt: String,
    planner_steps: String,
}

impl Shape {
    /// Whether key `k` belongs in a scenario of this shape: the keys of
    /// another arm kind or controller are left out (nearly always).
    fn wants(&self, k: &DocKey) -> bool {
        let planar = matches!(self.kind, "planar" | "thesis-8link" | "thesis-4link");
        let meaning = k.meaning.to_lowercase();
        let fits = if let Some(rest) = k.default.split("required for ").nth(1) {
            // The backticked names after "required for".
            let names: Vec<&str> = rest.split('`').skip(1).step_by(2).collect();
            names.contains(&self.kind) || names.contains(&self.controller)
        } else if (k.table.as_str(), k.key.as_str()) == ("tracking", "model") {
            !self.model_table
        } else if meaning.starts_with("planar") {
            planar
        } else if meaning.starts_with("dh:") {
            self.kind == "dh"
        } else if meaning.starts_with("spatial") {
            !planar
        } else if meaning.starts_with("sliding:") {
            self.controller == "sliding"
        } else if meaning.starts_with("pid:") {
            self.controller == "pid"
        } else if matches!(k.key.as_str(), "base_link" | "tip_link") {
            self.kind == "urdf"
        } else if k.key == "points_per_link" {
            self.dual
        } else {
            true
        };
        // Planar obstacles are points; bundled arms give their own limits.
        let limits = matches!(k.key.as_str(), "position_limits" | "velocity_limits");
        // Keys that only go with another key's value (a shape's, or
        // self-collision's) come now and then only, as keys of another kind.
        let dependent = matches!(
            (k.table.as_str(), k.key.as_str()),
            ("obstacles", "shape" | "rpy" | "scale")
                | ("arm", "self_collision" | "collision" | "srdf")
                | ("planner", "self_influence")
        );
        fits && !dependent && (k.key != "radius" || !planar) && !(limits && self.kind != "planar")
    }
}

const KINDS: [(&str, usize, usize); 8] = [
    ("planar", 0, 2),
    ("thesis-8link", 8, 2),
    ("thesis-4link", 4, 2),
    ("panda", 7, 3),
    ("ur5", 6, 3),
    ("iiwa14", 7, 3),
    ("dh", 0, 3),
    ("urdf", 3, 3),
];

fn shape(dice: &mut Dice, planar_only: bool) -> Shape {
    let (kind, dof, space) = if planar_only {
        *dice.pick(&KINDS[..3])
    } else {
        *dice.pick(&KINDS)
    };
    let dof = if dof == 0 { 1 + dice.below(8) } else { dof };
    Shape {
        kind,
        dof,
        space,
        method: ["pseudo-inverse", "steepest-descent", "qp"][dice.below(3)],
        controller: ["sliding", "computed-torque", "pid"][dice.below(3)],
        tracking_dof: 4,
        dual: false,
        model_table: false,
        planner_dt: format!("{:?}", 1e-3 + 0.05 * dice.unit()),
        planner_steps: (1 + dice.below(300)).to_string(),
    }
}

/// A number as the `valid` column allows it (positive where it asks), now
/// and then a hostile one.
fn number(dice: &mut Dice, valid: &str) -> String {
    if dice.chance(0.002) {
        return (*dice.pick(&["nan", "inf", "-1", "0", "1e308", "-1e308"])).to_owned();
    }
    let positive = valid.contains('>') || valid.contains('≥') || valid.contains("in (0");
    let x = if positive {
        10f64.powf(-2.5 + 3.0 * dice.unit())
    } else {
        4.0 * dice.unit() - 2.0
    };
    format!("{x:?}")
}

fn numbers(dice: &mut Dice, valid: &str, len: usize) -> String {
    let values: Vec<String> = (0..len).map(|_| number(dice, valid)).collect();
    format!("[{}]", values.join(", "))
}

/// A length: mostly `right`, sometimes another.
fn length(dice: &mut Dice, right: usize) -> usize {
    if dice.chance(0.98) {
        right
    } else {
        dice.below(10)
    }
}

/// The value of documented key `k` for a scenario of shape `s`.
fn value(dice: &mut Dice, k: &DocKey, s: &Shape) -> String {
    if dice.chance(0.01) {
        return (*dice.pick(&HOSTILE)).to_owned();
    }
    let tracking = k.table.starts_with("tracking");
    let n = if tracking { s.tracking_dof } else { s.dof };
    match (k.table.as_str(), k.key.as_str()) {
        ("arm", "kind") => return format!("{:?}", s.kind),
        ("planner", "method") => return format!("{:?}", s.method),
        ("planner", "steps") => return s.planner_steps.clone(),
        ("planner", "dt") => return s.planner_dt.clone(),
        ("tracking.model", "com_distances") => {
            let values: Vec<String> = (0..length(dice, n))
                .map(|_| format!("{:?}", 0.05 + 0.25 * dice.unit()))
                .collect();
            return format!("[{}]", values.join(", "));
        }
        ("tracking.model", "inertias") => {
            let values: Vec<String> = (0..length(dice, n))
                .map(|_| format!("{:?}", 0.3 + dice.unit()))
                .collect();
            return format!("[{}]", values.join(", "));
        }
        ("tracking.model", "masses") => {
            let values: Vec<String> = (0..length(dice, n))
                .map(|_| format!("{:?}", 0.1 + 2.0 * dice.unit()))
                .collect();
            return format!("[{}]", values.join(", "));
        }
        ("tracking", "steps") => return (1 + dice.below(2000)).to_string(),
        ("tracking", "model") => return "\"thesis-4link\"".to_owned(),
        ("tracking", "controller") => return format!("{:?}", s.controller),
        // The influence distances lie beyond the full-speed ones.
        (_, "dta" | "d1") => return format!("{:?}", 0.01 + 0.09 * dice.unit()),
        (_, "dug" | "d2") => return format!("{:?}", 0.15 + 0.5 * dice.unit()),
        (_, "safety_distance") => return format!("{:?}", 0.05 * dice.unit()),
        (_, "influence_distance") => return format!("{:?}", 0.1 + 0.3 * dice.unit()),
        (_, "limit_gain") => return format!("{:?}", 0.05 + 0.95 * dice.unit()),
        ("tracking", "dt") => return format!("{:?}", 1e-4 + 0.01 * dice.unit()),
        ("arm", "urdf") => {
            return format!(
                "{:?}",
                dice.pick(&[
                    "../../../crates/models/urdf/planar3.urdf",
                    "../../../crates/models/urdf/panda.urdf",
                    "negative-velocity.urdf",
                    "missing.urdf",
                ])
            );
        }
        ("arm", "base_link" | "tip_link") => {
            return format!(
                "{:?}",
                dice.pick(&["base_link", "link3", "panda_link0", "panda_link8", "x"])
            );
        }
        ("goal" | "obstacles", "position" | "velocity") => {
            let len = length(dice, s.space);
            return numbers(dice, "", len);
        }
        _ => {}
    }
    let choices: Vec<&str> = k.valid.split('`').skip(1).step_by(2).collect();
    match k.kind.as_str() {
        "string" if !choices.is_empty() => format!("{:?}", dice.pick(&choices)),
        "string" => format!("{:?}", dice.pick(&["a", "scenario", "", "x y"])),
        "boolean" => dice.pick(&["true", "false"]).to_string(),
        "integer" => {
            let top = match k.valid.split(" to ").nth(1) {
                Some(t) if t.starts_with('6') => 7,
                _ => 6,
            };
            let low = usize::from(k.valid.starts_with('1'));
            (low + dice.below(top)).to_string()
        }
        "number" => number(dice, &k.valid),
        "[x, y]" => {
            let len = length(dice, 2);
            numbers(dice, &k.valid, len)
        }
        "array of numbers" => {
            let len = length(dice, n);
            numbers(dice, &k.valid, len)
        }
        "array of [lower, upper]" => {
            let rows: Vec<String> = (0..length(dice, n))
                .map(|_| {
                    let half = 0.5 + 3.0 * dice.unit();
                    format!("[{:?}, {:?}]", -half, half)
                })
                .collect();
            format!("[{}]", rows.join(", "))
        }
        "array of [a, alpha, d, theta_offset]" => {
            let rows: Vec<String> = (0..length(dice, n)).map(|_| numbers(dice, "", 4)).collect();
            format!("[{}]", rows.join(", "))
        }
        "array of strings" => (*dice.pick(&[
            "[\"goal\", \"avoidance\"]",
            "[\"avoidance\", \"goal\"]",
            "[\"goal\"]",
            "[]",
            "[\"goal\", \"goal\"]",
        ]))
        .to_owned(),
        _ => (*dice.pick(&HOSTILE)).to_owned(),
    }
}

/// The `header` section of documented table `table`: each of its keys
/// (required ones nearly always, the others now and then) with a value.
fn section(dice: &mut Dice, keys: &[DocKey], table: &str, header: &str, s: &Shape) -> String {
    let mut out = format!("{header}\n");
    for k in keys.iter().filter(|k| k.table == table) {
        if k.kind == "table"
            || k.kind.ends_with(" tables")
            || (table == "tracking" && k.key == "desired")
        {
            continue;
        }
        if !s.wants(k) {
            // Now and then a key of another arm kind or controller.
            if dice.chance(0.005) {
                let _ = writeln!(out, "{} = {}", k.key, value(dice, k, s));
            }
            continue;
        }
        let wanted = if k.default.contains("required") {
            0.995
        } else {
            0.3
        };
        if dice.chance(wanted) {
            let _ = writeln!(out, "{} = {}", k.key, value(dice, k, s));
        }
    }
    out
}

/// The planner sections of one arm under `prefix` ("" or "arms.").
fn planned_arm(dice: &mut Dice, keys: &[DocKey], prefix: &str, s: &Shape) -> String {
    let mut out = String::new();
    for table in ["arm", "initial", "goal"] {
        out += &section(dice, keys, table, &format!("[{prefix}{table}]"), s);
    }
    for _ in 0..dice.below(4) {
        out += &section(
            dice,
            keys,
            "obstacles",
            &format!("[[{prefix}obstacles]]"),
            s,
        );
    }
    out += &section(dice, keys, "planner", &format!("[{prefix}planner]"), s);
    let sub = match s.method {
        "steepest-descent" => "steepest_descent",
        _ => "pseudo_inverse",
    };
    out += &section(
        dice,
        keys,
        &format!("planner.{sub}"),
        &format!("[{prefix}planner.{sub}]"),
        s,
    );
    if s.method == "qp" && dice.chance(0.5) {
        out += &section(
            dice,
            keys,
            "planner.qp",
            &format!("[{prefix}planner.qp]"),
            s,
        );
    }
    out
}

/// A whole scenario built from the documented keys: a single arm, an arm
/// whose plan is tracked, a tracking-only run or a dual-arm scenario.
fn generated_scenario(seed: u64, keys: &[DocKey]) -> String {
    let mut dice = Dice(seed);
    let layout = dice.below(4);
    let mut s = shape(&mut dice, layout == 3);
    if layout == 1 || layout == 3 {
        s.method = "pseudo-inverse";
    }
    if layout == 1 {
        // The plan's arm is what the tracking model must match.
        s.tracking_dof = s.dof;
    }
    s.dual = layout == 3;
    let mut out = section(&mut dice, keys, "top", "", &s);
    match layout {
        0 | 1 => out += &planned_arm(&mut dice, keys, "", &s),
        3 => {
            for _ in 0..2 {
                out += "[[arms]]\n";
                out += &planned_arm(&mut dice, keys, "arms.", &s);
            }
        }
        _ => {}
    }
    if layout == 1 || layout == 2 {
        s.model_table = dice.chance(0.4) || (layout == 1 && s.dof != 4);
        if s.model_table && layout == 2 {
            s.tracking_dof = 1 + dice.below(6);
        }
        out += &section(&mut dice, keys, "tracking", "[tracking]", &s);
        if layout == 1 && dice.chance(0.7) {
            out += "desired = \"plan\"\n";
        } else {
            out += &section(
                &mut dice,
                keys,
                "tracking.desired.quintic",
                "[tracking.desired.quintic]",
                &s,
            );
        }
        if s.model_table {
            out += &section(&mut dice, keys, "tracking.model", "[tracking.model]", &s);
        }
    }
    out
}

#[test]
fn generated_scenarios_never_panic_stay_in_time_and_check_ok_means_the_run_validates() {
    let keys = documented_key_rows();
    let (valid, ran) = (std::cell::Cell::new(0u32), std::cell::Cell::new(0u32));
    let total = cases(1000);
    runner(total)
        .run(&any::<u64>(), |seed| {
            let text = generated_scenario(seed, &keys);
            let start = std::time::Instant::now();
            let Ok(scenario) = Scenario::from_toml(&text, &bad_dir()) else {
                return Ok(());
            };
            valid.set(valid.get() + 1);
            if manip_sim::total_steps(&scenario) > 5_000 {
                return Ok(());
            }
            match manip_sim::run(&scenario) {
                Ok(_) => ran.set(ran.get() + 1),
                Err(ScenarioError::Run { .. }) => {}
                Err(other) => {
                    return Err(TestCaseError::fail(format!(
                        "validation passed, the run then refused it: {other}\n{text}"
                    )));
                }
            }
            let seconds = start.elapsed().as_secs_f64();
            prop_assert!(seconds < 10.0, "{seconds} s for\n{text}");
            Ok(())
        })
        .unwrap();
    // The generator is worth its cases only if many of them validate and run.
    eprintln!(
        "{} of {total} generated scenarios validate, {} run",
        valid.get(),
        ran.get()
    );
    assert!(
        valid.get() * 5 >= total,
        "{} of {total} validate",
        valid.get()
    );
    assert!(ran.get() * 10 >= total, "{} of {total} run", ran.get());
}
