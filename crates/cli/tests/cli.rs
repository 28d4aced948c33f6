//! The `manip` binary: commands, outputs, exit codes, and a corpus of
//! malformed scenarios that must each exit 2 naming the key — never panic.

use std::path::PathBuf;
use std::process::{Command, Output};

fn manip(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(args)
        .output()
        .expect("manip runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("manip-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn template() -> String {
    let out = manip(&["show", "thesis-pi-corrected"]);
    assert!(out.status.success());
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn run_writes_the_trajectory_and_summary() {
    let dir = temp_dir("run");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, template()).unwrap();
    let out_dir = dir.join("out");
    let out = manip(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(out_dir.join("trajectory.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("t,q0,q1,"));
    assert!(header.ends_with("goal_distance,clearance,ee_clearance,nearest_link,det1,det2,det3"));
    assert_eq!(csv.lines().count(), 601);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    for key in [
        "scenario",
        "steps",
        "final_goal_distance",
        "min_goal_distance",
        "min_clearance",
        "max_joint_rate",
        "max_limit_violation",
        "reached",
        "collided",
        "wall_seconds",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks {key}");
    }
    assert_eq!(summary["reached"], true);
    assert_eq!(summary["steps"], 600);
}

#[test]
fn dual_arm_writes_one_trajectory_per_arm() {
    let dir = temp_dir("dual");
    let out = manip(&["run", "dual-arm", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("trajectory-arm0.csv").exists() && dir.join("trajectory-arm1.csv").exists());
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["arms"].as_array().unwrap().len(), 2);
}

#[test]
fn listing_commands_work() {
    let out = manip(&["scenarios"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("thesis-pi-code") && text.contains("thesis-sd-v1"));
    let out = manip(&["models"]);
    assert!(String::from_utf8(out.stdout).unwrap().contains("panda"));
    let out = manip(&["show", "nope"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8(out.stderr)
            .unwrap()
            .contains("thesis-pi-corrected")
    );
    for command in [
        "run",
        "check",
        "demo",
        "show",
        "models",
        "scenarios",
        "eval",
    ] {
        assert!(
            manip(&[command, "--help"]).status.success(),
            "{command} --help"
        );
    }
}

/// An edit of the template scenario.
type Edit = Box<dyn Fn(&str) -> String>;

/// (description, edit of the template, text the error must contain).
fn corpus() -> Vec<(&'static str, Edit, &'static str)> {
    vec![
        (
            "unknown key",
            Box::new(|t: &str| t.replace("dug = 0.25", "dug = 0.25\nnul_update = \"eq\"")),
            "planner.pseudo_inverse.nul_update",
        ),
        (
            "misspelt key suggests the right one",
            Box::new(|t: &str| t.replace("dug = 0.25", "dug = 0.25\nnul_update = \"eq\"")),
            "did you mean null_update",
        ),
        (
            "wrong type",
            Box::new(|t: &str| t.replace("dt = 0.01", "dt = \"fast\"")),
            "planner.dt",
        ),
        (
            "missing arm",
            Box::new(|t: &str| {
                t.replace("[arm]\nkind = \"planar\"", "[unused]\nkind = \"planar\"")
            }),
            "unused",
        ),
        (
            "no arm table at all",
            Box::new(|t: &str| {
                let start = t.find("[arm]").unwrap();
                let end = t.find("[initial]").unwrap();
                format!("{}{}", &t[..start], &t[end..])
            }),
            "arm",
        ),
        (
            "negative dt",
            Box::new(|t: &str| t.replace("dt = 0.01", "dt = -0.01")),
            "planner.dt",
        ),
        (
            "zero steps",
            Box::new(|t: &str| t.replace("steps = 600", "steps = 0")),
            "planner.steps",
        ),
        (
            "NaN in q",
            Box::new(|t: &str| t.replace("q = [1.82,", "q = [nan,")),
            "initial.q[0]",
        ),
        (
            "q shorter than the arm",
            Box::new(|t: &str| t.replace("q = [1.82, ", "q = [")),
            "initial.q",
        ),
        (
            "dq of the wrong length",
            Box::new(|t: &str| t.replace("[initial]\n", "[initial]\ndq = [0.0]\n")),
            "initial.dq",
        ),
        (
            "unknown model",
            Box::new(|t: &str| t.replace("kind = \"planar\"", "kind = \"pand\"")),
            "arm.kind",
        ),
        (
            "unknown method",
            Box::new(|t: &str| {
                t.replace("method = \"pseudo-inverse\"", "method = \"pseudoinverse\"")
            }),
            "planner.method",
        ),
        (
            "unknown option value",
            Box::new(|t: &str| t.replace("dug = 0.25", "dug = 0.25\npinv = \"magic\"")),
            "planner.pseudo_inverse.pinv",
        ),
        (
            "table of another method",
            Box::new(|t: &str| {
                format!(
                    "{t}\n[planner.steepest_descent]\nk1 = 1.0\nk2 = 0.02\nd1 = 0.05\nd2 = 0.3\na = 10.0\n"
                )
            }),
            "planner.steepest_descent",
        ),
        (
            "missing gain",
            Box::new(|t: &str| t.replace("k1 = 0.3\n", "")),
            "planner.pseudo_inverse.k1",
        ),
        (
            "dug below dta",
            Box::new(|t: &str| t.replace("dug = 0.25", "dug = 0.05")),
            "dug",
        ),
        (
            "goal with three coordinates on a planar arm",
            Box::new(|t: &str| {
                t.replace("position = [0.545, 0.94]", "position = [0.545, 0.94, 0.0]")
            }),
            "goal.position",
        ),
        (
            "negative link length",
            Box::new(|t: &str| t.replace("link_lengths = [0.35,", "link_lengths = [-0.35,")),
            "arm.link_lengths",
        ),
        (
            "tracking is not available",
            Box::new(|t: &str| format!("{t}\n[tracking]\ncontroller = \"sliding\"\n")),
            "tracking",
        ),
        (
            "unknown QP level",
            Box::new(|t: &str| {
                format!(
                    "{}\n[planner.qp]\nlevels = [\"goal\", \"obstacles\"]\n",
                    t.replace("method = \"pseudo-inverse\"", "method = \"qp\"")
                )
            }),
            "planner.qp.levels",
        ),
        (
            "QP safety distance above the influence distance",
            Box::new(|t: &str| {
                format!(
                    "{}\n[planner.qp]\ninfluence_distance = 0.1\nsafety_distance = 0.2\n",
                    t.replace("method = \"pseudo-inverse\"", "method = \"qp\"")
                )
            }),
            "safety_distance",
        ),
        (
            "QP level given twice",
            Box::new(|t: &str| {
                format!(
                    "{}\n[planner.qp]\nlevels = [\"goal\", \"goal\"]\n",
                    t.replace("method = \"pseudo-inverse\"", "method = \"qp\"")
                )
            }),
            "planner.qp",
        ),
        (
            "bad TOML syntax",
            Box::new(|t: &str| t.replace("steps = 600", "steps = = 600")),
            "line",
        ),
        (
            "obstacle without position",
            Box::new(|t: &str| t.replace("position = [0.865, 0.692]", "velocity = [0.0, 0.0]")),
            "position",
        ),
    ]
}

#[test]
fn malformed_scenarios_exit_2_naming_the_key() {
    let dir = temp_dir("corpus");
    let template = template();
    for (i, (what, edit, needle)) in corpus().into_iter().enumerate() {
        let text = edit(&template);
        assert_ne!(text, template, "{what}: the edit changed nothing");
        let file = dir.join(format!("bad{i}.toml"));
        std::fs::write(&file, &text).unwrap();
        for command in ["check", "run"] {
            let out = manip(
                &[
                    command,
                    file.to_str().unwrap(),
                    "--out",
                    dir.join("o").to_str().unwrap(),
                ][..if command == "check" { 2 } else { 4 }],
            );
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(2),
                "{what} ({command}): exit {:?}, stderr {stderr}",
                out.status.code()
            );
            assert!(
                stderr.contains(needle),
                "{what} ({command}): `{needle}` not in: {stderr}"
            );
            assert!(!stderr.contains("panicked"), "{what}: panic");
        }
    }
}

#[test]
fn check_accepts_every_bundled_name_that_run_accepts() {
    for name in ["thesis-pi-corrected", "dual-arm", "thesis-track-sliding-60"] {
        let out = manip(&["check", name]);
        assert_eq!(out.status.code(), Some(0), "check {name}: {out:?}");
        let stdout = String::from_utf8(out.stdout).unwrap();
        assert!(stdout.contains(": ok ("), "{stdout}");
    }
    // A name that is neither a file nor a bundled scenario is a missing file.
    let out = manip(&["check", "no-such-scenario"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn missing_file_is_bad_input() {
    let out = manip(&["check", "/no/such/scenario.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/scenario.toml"));
}

#[test]
fn tracking_scenarios_write_tracking_csv() {
    let dir = temp_dir("tracking");
    let out = manip(&[
        "run",
        "thesis-track-sliding-60",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("tracking.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t,q_des0,q_des1,q_des2,q_des3,q0,"),
        "{header}"
    );
    assert!(header.ends_with(",phi3,V"));
    assert_eq!(csv.lines().count(), 3001);
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let max = summary["max_tracking_error"].as_f64().unwrap();
    assert!(max > 1e-4 && max < 3e-3, "{max}");
    assert!(summary["rms_tracking_error"].as_f64().unwrap() < max);
}

#[test]
fn bad_tracking_values_exit_2() {
    let dir = temp_dir("bad-tracking");
    let good = String::from_utf8(manip(&["show", "thesis-track-sliding-0"]).stdout).unwrap();
    for (edit, needle) in [
        (
            good.replace("lambda = 10.0", "lambda = 2000.0"),
            "tracking.lambda",
        ),
        (
            good.replace("k = [1.0, 0.8, 0.4, 0.1]", "k = [1.0, 0.8]"),
            "tracking.k",
        ),
        (
            good.replace("model = \"thesis-4link\"", "model = \"thesis-9link\""),
            "tracking.model",
        ),
        (good.replace("dt = 0.001", "dt = -0.001"), "tracking.dt"),
        (
            good.replace("controller = \"sliding\"", "controller = \"slide\""),
            "tracking.controller",
        ),
    ] {
        let file = dir.join("bad.toml");
        std::fs::write(&file, &edit).unwrap();
        let out = manip(&["check", file.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{needle}: {stderr}");
        assert!(stderr.contains(needle), "`{needle}` not in {stderr}");
    }
}

/// `manip demo` through the binary: every bundled scenario writes its
/// summary.json with the outcome docs/thesis-notes.md §12 (and our docs) describe,
/// and the report embeds every figure.
#[test]
fn demo_writes_every_scenario_with_its_expected_outcome() {
    let dir = temp_dir("demo");
    let out = manip(&["demo", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Held off by design: the listing's polyline model near a drifting
    // obstacle (Q-D4, Q-P5), and the dual arm's second arm blocked by the first.
    let held_off = ["moving-obstacle-pi"];
    let listing = String::from_utf8(manip(&["scenarios"]).stdout).unwrap();
    let names: Vec<&str> = listing
        .lines()
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    assert!(names.len() >= 20, "{names:?}");
    for name in names {
        let summary = dir.join(name).join("summary.json");
        let text = std::fs::read_to_string(&summary).unwrap_or_else(|e| panic!("{name}: {e}"));
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let arms: Vec<&serde_json::Value> = match json.get("arms") {
            Some(list) => list.as_array().unwrap().iter().collect(),
            None => vec![&json],
        };
        for (k, arm) in arms.iter().enumerate() {
            if arm["reached"].is_null() {
                // A tracking-only summary: sliding control keeps 2 mrad, computed
                // torque with the listing's model 0.2 rad (Q-Y4).
                let error = arm["max_tracking_error"].as_f64().unwrap();
                let bound = if name.contains("sliding") { 2e-3 } else { 0.2 };
                assert!(error < bound, "{name}: {error}");
                continue;
            }
            assert_eq!(arm["collided"], false, "{name} arm {k}");
            let dual_blocked = name == "dual-arm" && k == 1;
            if !held_off.contains(&name) && !dual_blocked {
                assert_eq!(arm["reached"], true, "{name} arm {k}: {arm}");
            }
        }
    }
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(
        html.matches("<svg").count() >= 80,
        "{}",
        html.matches("<svg").count()
    );
    assert!(
        !html.contains("http://")
            || html.matches("http://www.w3.org/2000/svg").count()
                == html.matches("http://").count()
    );
}

#[test]
fn a_closed_stdout_ends_a_command_quietly() {
    // The reading end is closed before the command starts, so its first
    // write fails with a broken pipe (as with `manip models | head -0`).
    for args in [
        &["models"][..],
        &["scenarios"],
        &["show", "thesis-pi-corrected"],
    ] {
        let (reader, writer) = std::io::pipe().unwrap();
        drop(reader);
        let out = Command::new(env!("CARGO_BIN_EXE_manip"))
            .args(args)
            .stdout(writer)
            .stderr(std::process::Stdio::piped())
            .output()
            .expect("manip runs");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{args:?}: {:?}, {stderr}", out.status);
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
    }
}

#[test]
fn out_must_be_a_folder_and_foreign_files_are_kept() {
    let dir = temp_dir("out-guard");
    let file = dir.join("a-file");
    std::fs::write(&file, "mine").unwrap();
    let out = manip(&[
        "run",
        "thesis-pi-corrected",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a directory"));
    // A folder with a user's files is not replaced without --force.
    let foreign = dir.join("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "mine").unwrap();
    let out = manip(&[
        "run",
        "thesis-pi-corrected",
        "--out",
        foreign.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2), "{out:?}");
    assert!(String::from_utf8_lossy(&out.stderr).contains("--force"));
    assert_eq!(
        std::fs::read_to_string(foreign.join("notes.txt")).unwrap(),
        "mine"
    );
    let out = manip(&[
        "run",
        "thesis-pi-corrected",
        "--out",
        foreign.to_str().unwrap(),
        "--force",
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    assert!(foreign.join("trajectory.csv").exists() && !foreign.join("notes.txt").exists());
}

#[test]
fn a_new_run_replaces_the_earlier_output_whole() {
    let dir = temp_dir("out-replace");
    let out_dir = dir.join("run");
    let path = out_dir.to_str().unwrap();
    assert!(manip(&["run", "dual-arm", "--out", path]).status.success());
    assert!(out_dir.join("trajectory-arm0.csv").exists());
    assert!(
        manip(&["run", "thesis-track-sliding-0", "--out", path])
            .status
            .success()
    );
    assert!(out_dir.join("tracking.csv").exists());
    assert!(
        !out_dir.join("trajectory-arm0.csv").exists(),
        "a file of the earlier run was left beside the new ones"
    );
    // No staging folder is left beside it.
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

#[test]
fn a_failed_run_leaves_the_earlier_output_as_it_was() {
    let dir = temp_dir("out-failed");
    let out_dir = dir.join("run");
    let path = out_dir.to_str().unwrap();
    assert!(
        manip(&["run", "thesis-track-sliding-0", "--out", path])
            .status
            .success()
    );
    let before = std::fs::read_to_string(out_dir.join("summary.json")).unwrap();
    // PID gains too stiff for the distal link at 1 ms: the run diverges.
    let text = manip_sim::bundled("thesis-track-computed-torque-0")
        .unwrap()
        .text
        .replace("controller = \"computed-torque\"", "controller = \"pid\"");
    let scenario = dir.join("diverges.toml");
    std::fs::write(&scenario, text).unwrap();
    let out = manip(&["run", scenario.to_str().unwrap(), "--out", path]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("control step") && stderr.contains("left as it was"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(out_dir.join("summary.json")).unwrap(),
        before
    );
    assert!(!out_dir.join("trajectory.csv").exists());
}

#[test]
fn a_missed_goal_exits_0_unless_required() {
    // moving-obstacle-pi is held 2.9 cm from its goal.
    let dir = temp_dir("require-reached");
    let path = dir.join("run");
    let out = manip(&["run", "moving-obstacle-pi", "--out", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("\"reached\": false"));
    let out = manip(&[
        "run",
        "moving-obstacle-pi",
        "--out",
        path.to_str().unwrap(),
        "--require-reached",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("arm 0 ends 2.89"), "{stderr}");
    let out = manip(&[
        "run",
        "thesis-pi-corrected",
        "--out",
        path.to_str().unwrap(),
        "--require-reached",
    ]);
    assert_eq!(out.status.code(), Some(0));
}
