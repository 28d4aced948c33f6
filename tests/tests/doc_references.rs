//! Every reference to a thesis quirk (`Q-xx`) or a section of the thesis
//! notes (`§N`) in the code, the docs and the bundled scenarios resolves to
//! an anchor of `docs/thesis-notes.md`, and nothing points to files a clone
//! does not contain.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The project's text files (sources, docs, scenarios, tools), without
/// build output and reference data.
fn files() -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack: Vec<PathBuf> = ["crates", "tests", "docs", "tools"]
        .iter()
        .map(|d| root().join(d))
        .collect();
    out.push(root().join("README.md"));
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            if path.is_dir() {
                if name != "target" && name != "data" && name != "figures" {
                    stack.push(path);
                }
            } else if [".rs", ".md", ".toml", ".py", ".cpp", ".sh"]
                .iter()
                .any(|e| name.ends_with(e))
            {
                out.push(path);
            }
        }
    }
    out.sort();
    out
}

/// `Q-` followed by capitals and digits, and `§` followed by digits.
fn references(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    for i in 0..chars.len() {
        if chars[i] == 'Q' && chars.get(i + 1) == Some(&'-') {
            let letters: String = chars[i + 2..]
                .iter()
                .take_while(|c| c.is_ascii_uppercase())
                .collect();
            let digits: String = chars[i + 2 + letters.len()..]
                .iter()
                .take_while(|c| c.is_ascii_digit())
                .collect();
            if !letters.is_empty() && !digits.is_empty() {
                found.push(format!("Q-{letters}{digits}"));
            }
        }
        if chars[i] == '§' {
            let digits: String = chars[i + 1..]
                .iter()
                .skip_while(|c| **c == ' ')
                .take_while(|c| c.is_ascii_digit())
                .collect();
            if !digits.is_empty() {
                found.push(format!("section-{digits}"));
            }
        }
    }
    found
}

#[test]
fn every_quirk_and_section_reference_has_an_anchor_in_the_thesis_notes() {
    let notes = std::fs::read_to_string(root().join("docs/thesis-notes.md")).unwrap();
    let anchors: BTreeSet<&str> = notes
        .split("<a id=\"")
        .skip(1)
        .map(|rest| rest.split('"').next().unwrap())
        .collect();
    let mut missing = Vec::new();
    let mut seen = 0;
    for file in files() {
        let text = std::fs::read_to_string(&file).unwrap();
        for reference in references(&text) {
            seen += 1;
            if !anchors.contains(reference.as_str()) {
                missing.push(format!("{}: {reference}", file.display()));
            }
        }
    }
    assert!(
        seen > 200,
        "only {seen} references found: the scan is broken"
    );
    assert!(missing.is_empty(), "no anchor for:\n{}", missing.join("\n"));
}

#[test]
fn nothing_points_to_notes_outside_the_repository() {
    // The notes and the format live in docs/; the names of the documents
    // they were written from are not part of a clone.
    let outside = [
        ["THESIS", "-NOTES"].concat(),
        ["SCENARIO", "-FORMAT"].concat(),
    ];
    let mut found = Vec::new();
    for file in files() {
        let text = std::fs::read_to_string(&file).unwrap();
        for name in &outside {
            if text.contains(name.as_str()) {
                found.push(format!("{}: {name}", file.display()));
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn the_reference_scan_finds_both_kinds() {
    assert_eq!(
        references("see Q-P2 and Q-P10, §11 and § 4; not Q- or Q-x1 or §"),
        ["Q-P2", "Q-P10", "section-11", "section-4"]
    );
}
