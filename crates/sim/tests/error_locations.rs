//! Semantic errors (a value of the right type that is wrong for the
//! scenario) name the key and, where the key is written, its line and column.

use std::path::Path;

use manip_sim::{Scenario, ScenarioError};

fn invalid(text: &str) -> (String, String) {
    match Scenario::from_toml(text, Path::new(".")) {
        Err(ScenarioError::Invalid { key, message }) => (key, message),
        other => panic!("{other:?}"),
    }
}

#[test]
fn semantic_errors_carry_the_line_and_column_of_their_key() {
    let pi = manip_sim::bundled("thesis-pi-corrected").unwrap().text;
    let short = pi.replace(
        "q = [1.82, 1.426, 1.031, 0.637, 0.242, -0.152, -0.547, -0.941]",
        "q = [1.82, 1.426]",
    );
    let line = short.lines().position(|l| l.starts_with("q = ")).unwrap() + 1;
    let (key, message) = invalid(&short);
    assert_eq!(key, "initial.q");
    assert!(
        message.ends_with(&format!("(line {line}, column 4)")),
        "{message}"
    );

    let panda = manip_sim::bundled("panda-sphere-pi").unwrap().text;
    let wrong = panda.replace("kind = \"panda\"", "kind = \"iiwa\"");
    let line = wrong
        .lines()
        .position(|l| l.starts_with("kind = "))
        .unwrap()
        + 1;
    let (key, message) = invalid(&wrong);
    assert_eq!(key, "arm.kind");
    assert!(
        message.contains("iiwa14") && message.ends_with(&format!("(line {line}, column 7)")),
        "{message}"
    );

    // A key inside the second entry of an array of tables, at its header.
    let dual = manip_sim::bundled("dual-arm").unwrap().text;
    let second = dual.rfind("dug = 0.25").unwrap();
    let bad = format!(
        "{}dug = 0.01{}",
        &dual[..second],
        &dual[second + "dug = 0.25".len()..]
    );
    let (key, message) = invalid(&bad);
    assert_eq!(key, "arms[1].planner.pseudo_inverse");
    let header = bad
        .lines()
        .enumerate()
        .filter(|(_, l)| l.trim() == "[arms.planner.pseudo_inverse]")
        .nth(1)
        .unwrap()
        .0
        + 1;
    assert!(
        message.ends_with(&format!("(line {header}, column 1)")),
        "{message}"
    );
}
