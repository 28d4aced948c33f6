//! docs/scenario-format.md against the parser: every table's documented keys
//! are exactly the keys the parser accepts, so the two cannot drift apart.

use std::collections::BTreeSet;
use std::path::Path;

use manip_sim::{Scenario, ScenarioError};

fn doc() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario-format.md");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The documented keys of the section headed "### `[table]`".
fn documented(doc: &str, table: &str) -> BTreeSet<String> {
    let heading = format!("### `[{table}]`");
    let start = doc
        .find(&heading)
        .unwrap_or_else(|| panic!("no section {heading}"));
    let section = &doc[start + heading.len()..];
    let section = &section[..section.find("\n### ").unwrap_or(section.len())];
    let keys: BTreeSet<String> = section
        .lines()
        .filter_map(|line| line.strip_prefix("| `"))
        .map(|rest| rest.split('`').next().unwrap().to_owned())
        .collect();
    assert!(!keys.is_empty(), "{heading} documents no key");
    keys
}

/// The keys the parser accepts in the table that starts after `header` in
/// bundled scenario `name` (at the top of the file for an empty header):
/// the list of its error for an unknown key there.
fn accepted(name: &str, header: &str) -> BTreeSet<String> {
    let text = manip_sim::bundled(name).unwrap().text;
    let bogus = "zzz_not_a_key = 1\n";
    let changed = if header.is_empty() {
        format!("{bogus}{text}")
    } else {
        let at = text
            .find(&format!("{header}\n"))
            .unwrap_or_else(|| panic!("{name} has no {header}"))
            + header.len()
            + 1;
        format!("{}{bogus}{}", &text[..at], &text[at..])
    };
    match Scenario::from_toml(&changed, Path::new(".")) {
        Err(ScenarioError::Parse { message, .. }) => {
            assert!(
                message.starts_with("unknown field `zzz_not_a_key`, expected"),
                "{name} {header}: {message}"
            );
            message
                .split('`')
                .skip(3)
                .step_by(2)
                .map(str::to_owned)
                .collect()
        }
        other => panic!("{name} {header}: the unknown key was accepted: {other:?}"),
    }
}

#[test]
fn every_table_documents_exactly_the_keys_the_parser_accepts() {
    let doc = doc();
    for (table, scenario, header) in [
        ("top", "thesis-pi-corrected", ""),
        ("arm", "thesis-pi-corrected", "[arm]"),
        ("initial", "thesis-pi-corrected", "[initial]"),
        ("goal", "thesis-pi-corrected", "[goal]"),
        // `[[goals]]` takes the keys of `[goal]`.
        ("goal", "dual-panda-cross", "[[goals]]"),
        ("[obstacles]", "thesis-pi-corrected", "[[obstacles]]"),
        ("planner", "thesis-pi-corrected", "[planner]"),
        (
            "planner.pseudo_inverse",
            "thesis-pi-corrected",
            "[planner.pseudo_inverse]",
        ),
        (
            "planner.steepest_descent",
            "thesis-sd-v6",
            "[planner.steepest_descent]",
        ),
        ("planner.qp", "limits-qp", "[planner.qp]"),
        ("[arms]", "dual-arm", "[[arms]]"),
        ("tracking", "thesis-track-sliding-60", "[tracking]"),
        (
            "tracking.controller",
            "panda-track-sliding-uncertain",
            "[tracking.controller]",
        ),
        (
            "tracking.uncertainty",
            "panda-track-sliding-uncertain",
            "[tracking.uncertainty]",
        ),
    ] {
        assert_eq!(
            documented(&doc, table),
            accepted(scenario, header),
            "[{table}]: documented (left) and accepted (right) keys differ"
        );
    }
}

/// A tracking-only scenario whose inline model and quintic have the given
/// keys (with the thesis' values).
fn inline_tracking(model: &[&str], quintic: &[&str]) -> String {
    let values = |key: &str| match key {
        "link_lengths" => "[0.25, 0.25, 0.25, 0.15]",
        "masses" => "[1.41, 1.41, 1.135, 0.756]",
        "com_distances" => "[0.1135, 0.1135, 0.1255, 0.0762]",
        "inertias" => "[0.0297, 0.0297, 0.0297, 0.0067]",
        "rotor_inertias" => "[5.02e-6, 5.02e-6, 5.02e-6, 1.89e-6]",
        "gear_ratios" => "[-146.0, -146.0, -98.5, -46.875]",
        "from" => "[0.3, 0.9, 1.5, 2.0]",
        "to" => "[1.1, 0.3, 2.4, 1.3]",
        "duration" => "2.0",
        other => panic!("no value for `{other}`"),
    };
    let pairs = |keys: &[&str]| {
        keys.iter()
            .map(|k| format!("{k} = {}", values(k)))
            .collect::<Vec<_>>()
    };
    format!(
        "name = \"inline\"\n[tracking]\ndt = 0.001\nsteps = 10\ncontroller = \"computed-torque\"\n\
         kp = 100.0\nkd = 20.0\ndesired = {{ quintic = {{ {} }} }}\n[tracking.model]\n{}\n",
        pairs(quintic).join(", "),
        pairs(model).join("\n"),
    )
}

#[test]
fn the_inline_model_and_the_quintic_take_exactly_their_documented_keys() {
    // Every key of these tables is required: the documented set parses, each
    // one left out fails, and one more fails.
    let doc = doc();
    let model = documented(&doc, "tracking.model");
    let quintic = documented(&doc, "tracking.desired.quintic");
    let model: Vec<&str> = model.iter().map(String::as_str).collect();
    let quintic: Vec<&str> = quintic.iter().map(String::as_str).collect();
    let text = inline_tracking(&model, &quintic);
    Scenario::from_toml(&text, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    for (k, key) in model.iter().enumerate() {
        let mut fewer = model.clone();
        fewer.remove(k);
        let text = inline_tracking(&fewer, &quintic);
        assert!(
            Scenario::from_toml(&text, Path::new(".")).is_err(),
            "[tracking.model] without `{key}` was accepted"
        );
    }
    for (k, key) in quintic.iter().enumerate() {
        let mut fewer = quintic.clone();
        fewer.remove(k);
        let text = inline_tracking(&model, &fewer);
        assert!(
            Scenario::from_toml(&text, Path::new(".")).is_err(),
            "the quintic without `{key}` was accepted"
        );
    }
    let extra = inline_tracking(&model, &quintic).replace(
        "[tracking.model]\n",
        "[tracking.model]\nzzz_not_a_key = 1\n",
    );
    assert!(Scenario::from_toml(&extra, Path::new(".")).is_err());
    let extra =
        inline_tracking(&model, &quintic).replace("duration = 2.0", "duration = 2.0, zzz = 1");
    assert!(Scenario::from_toml(&extra, Path::new(".")).is_err());
}
