//! The corpus of bad inputs in `tests/data/bad/`: every file is refused by
//! `manip check` and `manip run` with its documented exit code and a message
//! that names the key (or the joint), without a panic and without writing a
//! result. A file expecting exit 1 is valid but cannot start: `check` passes
//! it and `run` refuses it. Each file says what it once did and what is expected, in its
//! first lines: `# expect: CODE WORD`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn corpus() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/bad");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

/// The exit code and the word the message must name.
fn expectation(file: &Path) -> (i32, String) {
    let text = std::fs::read_to_string(file).unwrap();
    let line = text
        .lines()
        .find_map(|l| l.strip_prefix("# expect: "))
        .unwrap_or_else(|| panic!("{}: no `# expect:` line", file.display()));
    let (code, word) = line.split_once(' ').expect("# expect: CODE WORD");
    (code.parse().unwrap(), word.trim().to_owned())
}

#[test]
fn every_bad_input_is_refused_naming_what_is_wrong() {
    let files = corpus();
    assert!(
        files.len() >= 15,
        "only {} files in the corpus",
        files.len()
    );
    for file in files {
        let (code, word) = expectation(&file);
        let out = std::env::temp_dir().join(format!(
            "manip-bad-{}-{}",
            std::process::id(),
            file.file_stem().unwrap().to_string_lossy()
        ));
        let _ = std::fs::remove_dir_all(&out);
        let path = file.to_str().unwrap();
        for args in [
            vec!["check", path],
            vec!["run", path, "--out", out.to_str().unwrap()],
        ] {
            let result = Command::new(env!("CARGO_BIN_EXE_manip"))
                .args(&args)
                .output()
                .expect("manip runs");
            let stderr = String::from_utf8_lossy(&result.stderr);
            let name = file.file_name().unwrap().to_string_lossy();
            // Exit 1 is a valid file whose run cannot start: `check` passes it.
            if code == 1 && args[0] == "check" {
                assert_eq!(result.status.code(), Some(0), "check {name}: {stderr}");
                continue;
            }
            assert_eq!(
                result.status.code(),
                Some(code),
                "{} {name}: {stderr}",
                args[0]
            );
            assert!(!stderr.contains("panicked"), "{} {name}: {stderr}", args[0]);
            assert!(
                stderr.contains(&word),
                "{} {name}: `{word}` not named in: {stderr}",
                args[0]
            );
        }
        assert!(
            !out.join("trajectory.csv").exists() && !out.join("summary.json").exists(),
            "{}: a result was written",
            file.display()
        );
    }
}
