//! `manip eval` on the bundled Panda URDF: the JSON's shape, its internal
//! consistency, and bad input.

use std::process::{Command, Output};

fn manip(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_manip"))
        .args(args)
        .output()
        .expect("manip runs")
}

fn panda_urdf() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/../models/urdf/panda.urdf").to_owned()
}

fn rows(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn vector(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn eval_prints_consistent_kinematics_and_dynamics() {
    let urdf = panda_urdf();
    let out = manip(&[
        "eval",
        "--urdf",
        &urdf,
        "--q",
        "0.3,-0.5,0.4,-1.9,0.2,1.6,0.7",
        "--dq",
        "0.8,-0.6,0.5,0.9,-1.2,0.7,1.5",
        "--ddq",
        "1.1,0.4,-0.7,0.3,2.0,-1.5,0.6",
        "--gravity",
        "0,0,-9.81",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<&str> = json["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        (1..=7)
            .map(|i| format!("panda_joint{i}"))
            .collect::<Vec<_>>()
    );
    assert_eq!(json["joint_placements"].as_array().unwrap().len(), 7);
    assert_eq!(rows(&json["tip_placement"]).len(), 4);
    assert_eq!(rows(&json["tip_jacobian"]).len(), 6);
    let h = rows(&json["mass_matrix"]);
    let c = rows(&json["coriolis_matrix"]);
    let g = vector(&json["gravity_torque"]);
    let nle = vector(&json["nonlinear_effects"]);
    let tau = vector(&json["rnea_torque"]);
    let dq = [0.8, -0.6, 0.5, 0.9, -1.2, 0.7, 1.5];
    let ddq = [1.1, 0.4, -0.7, 0.3, 2.0, -1.5, 0.6];
    for i in 0..7 {
        let c_dq: f64 = (0..7).map(|j| c[i][j] * dq[j]).sum();
        let h_ddq: f64 = (0..7).map(|j| h[i][j] * ddq[j]).sum();
        assert!((c_dq + g[i] - nle[i]).abs() < 1e-10);
        assert!((h_ddq + nle[i] - tau[i]).abs() < 1e-10);
        assert!((0..7).all(|j| h[i][j] == h[j][i]));
    }
    let forward = vector(&json["forward_dynamics"]);
    for (a, b) in forward.iter().zip(ddq) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    // The flange of the Panda at this q (DH model) matches the URDF's tip.
    // The tip placement is the last joint's placement times the bundled
    // flange offset (0.107 m along joint 7's z axis).
    let tip = rows(&json["tip_placement"]);
    let last = rows(&json["joint_placements"][6]);
    for r in 0..3 {
        assert!((tip[r][3] - (last[r][3] + 0.107 * last[r][2])).abs() < 1e-12);
    }
    assert!(json["skew_symmetry_residual"].as_f64().unwrap() < 1e-12);
}

#[test]
fn eval_defaults_and_bad_input() {
    let urdf = panda_urdf();
    let out = manip(&["eval", "--urdf", &urdf, "--q", "0,0,0,-1.5,0,1.5,0"]);
    assert!(out.status.success());
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(vector(&json["dq"]), vec![0.0; 7]);
    assert_eq!(vector(&json["gravity"]), vec![0.0, 0.0, -9.81]);
    for (args, needle) in [
        (vec!["--q", "0,0,0"], "expected 7 values, got 3"),
        (vec!["--q", "0,0,0,x,0,0,0"], "entry 4 is `x`"),
        (vec!["--q", "0,0,0,0,0,0,0", "--dq", "1,2"], "--dq"),
        (
            vec!["--q", "0,0,0,0,0,0,0", "--gravity", "0,0"],
            "--gravity",
        ),
        (vec!["--q", "0,0,0,0,0,0,nan"], "not finite"),
        (vec!["--q", "0,0,0,0,0,0,0", "--tip", "nowhere"], "nowhere"),
    ] {
        let mut all = vec!["eval", "--urdf", urdf.as_str()];
        all.extend(args);
        let out = manip(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.contains(needle), "{all:?}: {stderr}");
        assert!(out.stdout.is_empty());
    }
    let out = manip(&["eval", "--urdf", "/no/such.urdf", "--q", "0"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such.urdf"));
}

#[test]
fn eval_reports_the_frames_asked_for() {
    let q = "0.1,0.2,0.3,-1.5,0.2,1.2,0.3";
    let out = manip(&[
        "eval",
        "--urdf",
        &panda_urdf(),
        "--q",
        q,
        "--frames",
        "panda_link8,panda_link0, panda_joint4",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let frames = json["frames"].as_object().unwrap();
    assert_eq!(frames.len(), 3);
    // The tip link is the tip: the same placement and Jacobian.
    assert_eq!(frames["panda_link8"]["placement"], json["tip_placement"]);
    assert_eq!(frames["panda_link8"]["jacobian"], json["tip_jacobian"]);
    // The base link never moves.
    let base = rows(&frames["panda_link0"]["jacobian"]);
    assert!(base.iter().flatten().all(|x| *x == 0.0));
    assert_eq!(rows(&frames["panda_joint4"]["jacobian"]).len(), 6);
    // Without --frames, none.
    let plain = manip(&["eval", "--urdf", &panda_urdf(), "--q", q]);
    let plain: serde_json::Value = serde_json::from_slice(&plain.stdout).unwrap();
    assert_eq!(plain["frames"], serde_json::json!({}));
    // An unknown frame is bad input naming the frames there are.
    let bad = manip(&[
        "eval",
        "--urdf",
        &panda_urdf(),
        "--q",
        q,
        "--frames",
        "flange",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    let message = String::from_utf8_lossy(&bad.stderr);
    assert!(
        message.contains("no frame `flange`") && message.contains("panda_link8"),
        "{message}"
    );
}

/// Without `--tip`, a URDF with several leaves is evaluated as a whole
/// tree; with the right arm at zero, its torso-and-left-arm block is the
/// chain to the left hand (which holds the right arm at zero).
#[test]
fn eval_of_a_tree_is_the_whole_tree() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/urdf/dual_panda.urdf"
    );
    let q = "0.3,0.1,-0.4,0.2,-1.8,0.3,1.2,0.5,0,0,0,0,0,0,0";
    let dq = "0.2,0.5,-0.3,0.1,0.4,-0.2,0.3,0.6,0,0,0,0,0,0,0";
    let out = manip(&[
        "eval",
        "--urdf",
        urdf,
        "--q",
        q,
        "--dq",
        dq,
        "--ddq",
        q,
        "--frames",
        "right_panda_link8",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names = tree["joint_names"].as_array().unwrap();
    assert_eq!(names.len(), 15);
    assert_eq!(names[0], "torso_joint");
    assert!(tree["tip_link"].is_null() && tree["tip_jacobian"].is_null());
    assert_eq!(tree["leaves"].as_array().unwrap().len(), 2);
    let h = rows(&tree["mass_matrix"]);
    // The arms do not couple; H is symmetric.
    for i in 1..8 {
        for j in 8..15 {
            assert_eq!(h[i][j], 0.0);
        }
    }
    for i in 0..15 {
        for j in 0..15 {
            assert_eq!(h[i][j], h[j][i]);
        }
    }
    // Forward dynamics of the RNEA torque gives back ddq.
    let ddq: Vec<f64> = q.split(',').map(|x| x.parse().unwrap()).collect();
    for (a, b) in vector(&tree["forward_dynamics"]).iter().zip(&ddq) {
        assert!((a - b).abs() < 1e-9, "{a} {b}");
    }
    let jacobian = rows(&tree["frames"]["right_panda_link8"]["jacobian"]);
    assert_eq!((jacobian.len(), jacobian[0].len()), (6, 15));
    assert!(jacobian.iter().all(|r| r[1..8].iter().all(|x| *x == 0.0)));
    // The chain to the left hand.
    let left_q = "0.3,0.1,-0.4,0.2,-1.8,0.3,1.2,0.5";
    let left_dq = "0.2,0.5,-0.3,0.1,0.4,-0.2,0.3,0.6";
    let out = manip(&[
        "eval",
        "--urdf",
        urdf,
        "--tip",
        "left_panda_link8",
        "--q",
        left_q,
        "--dq",
        left_dq,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let chain: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let hc = rows(&chain["mass_matrix"]);
    let gc = vector(&chain["gravity_torque"]);
    let gt = vector(&tree["gravity_torque"]);
    for i in 0..8 {
        assert!(
            (gc[i] - gt[i]).abs() <= 1e-12 * (1.0 + gc[i].abs()),
            "g {i}"
        );
        for j in 0..8 {
            assert!(
                (hc[i][j] - h[i][j]).abs() <= 1e-12 * (1.0 + hc[i][j].abs()),
                "H {i} {j}"
            );
        }
    }
}

/// A tree with a mimic joint: the hand's eight coordinates (the second
/// finger follows the first), its mass matrix Pinocchio's (`mimic=True`)
/// at the reference states of `tests/data/dynamics/panda_hand.json`.
#[test]
fn eval_of_a_tree_with_a_mimic_joint() {
    let urdf = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../models/urdf/panda_hand.urdf"
    );
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../tests/data/dynamics/panda_hand.json"
    );
    let data: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let state = &data["states"][0];
    let text = |key: &str| {
        vector(&state[key])
            .iter()
            .map(|x| format!("{x:e}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let out = manip(&[
        "eval",
        "--urdf",
        urdf,
        "--q",
        &text("q"),
        "--dq",
        &text("dq"),
        "--ddq",
        &text("ddq"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(tree["joint_names"].as_array().unwrap().len(), 8);
    let h = rows(&tree["mass_matrix"]);
    let theirs = vector(&state["mass_matrix"]);
    for i in 0..8 {
        for j in 0..8 {
            let b = theirs[i * 8 + j];
            assert!((h[i][j] - b).abs() <= 1e-9 * (1.0 + b.abs()), "H[{i}][{j}]");
        }
    }
    for (a, b) in vector(&tree["rnea_torque"])
        .iter()
        .zip(vector(&state["rnea"]))
    {
        assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{a} {b}");
    }
}
