//! A run streamed to its files (`run_into`) writes exactly what the
//! in-memory run and `write_run` write, and keeps a bounded, evenly thinned
//! sample of its rows for the figures.

use std::path::{Path, PathBuf};

use manip_sim::{FIGURE_ROWS, RunOutput, Scenario, Trajectory};

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip-streamed-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Every file of `dir`, by name, with `summary.json`'s wall-clock time
/// taken out.
fn files(dir: &Path) -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let path = e.unwrap().path();
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&path).unwrap();
            let text = text
                .lines()
                .filter(|l| !l.contains("\"wall_seconds\""))
                .collect::<Vec<_>>()
                .join("\n");
            (name, text)
        })
        .collect();
    out.sort();
    out
}

/// Runs `scenario` both ways; returns the in-memory run and the streamed one.
fn both_ways(scenario: &Scenario, name: &str) -> (RunOutput, RunOutput) {
    let (memory_dir, streamed_dir) = (temp_dir(&format!("{name}-memory")), temp_dir(name));
    let memory = manip_sim::run(scenario).unwrap();
    manip_sim::write_run(&memory_dir, &memory).unwrap();
    let streamed = manip_sim::run_into(scenario, &streamed_dir, &|_, _| {}).unwrap();
    let (a, b) = (files(&memory_dir), files(&streamed_dir));
    assert_eq!(
        a.iter().map(|f| &f.0).collect::<Vec<_>>(),
        b.iter().map(|f| &f.0).collect::<Vec<_>>(),
        "{name}: the same files"
    );
    for ((file, x), (_, y)) in a.iter().zip(&b) {
        assert!(
            x == y,
            "{name}: {file} differs between run + write_run and run_into"
        );
    }
    std::fs::remove_dir_all(memory_dir).unwrap();
    std::fs::remove_dir_all(streamed_dir).unwrap();
    (memory, streamed)
}

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml(text, Path::new(".")).unwrap()
}

#[test]
fn every_bundled_run_streams_the_files_that_write_run_writes() {
    for b in manip_sim::BUNDLED {
        let (memory, streamed) = both_ways(&scenario(b.text), b.name);
        // Short runs keep every row for their figures.
        for (m, s) in memory.arms.iter().zip(&streamed.arms) {
            assert_eq!(
                (m.trajectory.values.len(), s.trajectory.stride),
                (s.trajectory.values.len(), 1)
            );
        }
    }
}

/// The kept rows are the full run's rows at every `stride`-th step, and its
/// last row.
fn assert_thinned(full: &Trajectory, kept: &Trajectory) {
    let stride = kept.stride;
    assert!(
        stride > 1 && kept.rows() <= FIGURE_ROWS,
        "stride {stride}, {} rows",
        kept.rows()
    );
    let mut expected: Vec<usize> = (0..full.rows()).step_by(stride).collect();
    if expected.last() != Some(&(full.rows() - 1)) {
        expected.push(full.rows() - 1);
    }
    assert_eq!(kept.rows(), expected.len());
    for (k, r) in expected.iter().enumerate() {
        assert_eq!(kept.row(k), full.row(*r), "kept row {k} is step {r}");
    }
}

#[test]
fn a_long_run_keeps_every_stride_th_row_for_its_figures_and_every_row_in_its_file() {
    let text = manip_sim::bundled("thesis-pi-corrected").unwrap().text;
    let long = scenario(&text.replace("steps = 600", "steps = 9001"));
    let (memory, streamed) = both_ways(&long, "long");
    assert_eq!(memory.arms[0].trajectory.rows(), 9001);
    assert_thinned(&memory.arms[0].trajectory, &streamed.arms[0].trajectory);
    let (mut m, mut s) = (
        memory.arms[0].summary.clone(),
        streamed.arms[0].summary.clone(),
    );
    (m.wall_seconds, s.wall_seconds) = (0.0, 0.0);
    assert_eq!(m, s, "the summary covers every step");
    assert!(!manip_sim::figures(&long, &streamed).is_empty());
}

#[test]
fn a_plan_is_tracked_from_its_file_bit_for_bit() {
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/plan-track.toml"),
    )
    .unwrap();
    let (memory, streamed) = both_ways(&scenario(&text), "plan-track");
    let (m, s) = (memory.tracking.unwrap(), streamed.tracking.unwrap());
    assert_eq!(m.summary, s.summary);
    assert_eq!((m.record.len(), m.stride), (6000, 1));
    // 6000 control steps: every second one and the last are kept.
    assert_eq!((s.record.len(), s.stride), (3001, 2));
    for k in 0..3000 {
        assert_eq!(s.record.row(k), m.record.row(2 * k), "kept row {k}");
    }
    assert_eq!(s.record.row(3000), m.record.row(5999));
    assert!(
        s.summary.max_tracking_error < 0.01,
        "{}",
        s.summary.max_tracking_error
    );
}

#[test]
fn a_file_that_cannot_be_written_is_an_error_naming_it() {
    let text = manip_sim::bundled("thesis-pi-corrected").unwrap().text;
    let dir = temp_dir("unwritable");
    // A folder where the trajectory file should go.
    std::fs::create_dir_all(dir.join("trajectory.csv")).unwrap();
    let error = manip_sim::run_into(&scenario(text), &dir, &|_, _| {}).unwrap_err();
    assert_eq!(error.exit_code(), 1);
    assert!(error.to_string().contains("trajectory.csv"), "{error}");
    std::fs::remove_dir_all(dir).unwrap();
}
