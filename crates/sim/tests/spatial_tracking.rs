//! Tracking control on the Panda through scenarios: the bundled comparison
//! (sliding against computed torque, exact and uncertain), the plan tracked
//! by the arm that planned it, and errors that name the key.

use std::path::Path;

use manip_kinematics::ArmModel;
use manip_sim::{Scenario, ScenarioError};

fn tracked(name: &str) -> manip_control::TrackingSummary {
    let text = manip_sim::bundled(name).unwrap().text;
    let scenario = Scenario::from_toml(text, Path::new(".")).unwrap();
    manip_sim::run(&scenario).unwrap().tracking.unwrap().summary
}

#[test]
fn sliding_stays_accurate_where_computed_torque_degrades_on_the_panda() {
    let ct_exact = tracked("panda-track-computed-torque-exact").max_tracking_error;
    let ct_uncertain = tracked("panda-track-computed-torque-uncertain").max_tracking_error;
    let sliding_exact = tracked("panda-track-sliding-exact").max_tracking_error;
    let sliding_uncertain = tracked("panda-track-sliding-uncertain");
    // Both laws follow the plan within a few mrad with the exact model.
    assert!(
        ct_exact < 1e-2 && sliding_exact < 1e-2,
        "{ct_exact} {sliding_exact}"
    );
    // 20 % mass error and friction: computed torque loses two orders of
    // magnitude, sliding one; sliding ends several times more accurate.
    assert!(
        ct_uncertain > 20.0 * ct_exact,
        "{ct_uncertain} vs {ct_exact}"
    );
    assert!(
        sliding_uncertain.max_tracking_error < ct_uncertain / 4.0,
        "{} vs {ct_uncertain}",
        sliding_uncertain.max_tracking_error
    );
    // Franka's torque limits never bind on this reach.
    assert_eq!(sliding_uncertain.saturated_steps, 0);
}

fn panda_tracking(tracking: &str) -> String {
    let plan = manip_sim::bundled("panda-track-sliding-exact")
        .unwrap()
        .text;
    let at = plan.find("[tracking]").unwrap();
    format!("{}{tracking}", &plan[..at])
}

fn invalid_key(text: &str) -> (String, String) {
    match Scenario::from_toml(text, Path::new(".")) {
        Err(ScenarioError::Invalid { key, message }) => (key, message),
        other => panic!("expected an invalid key, got {other:?}"),
    }
}

const BASE: &str = "[tracking]\ndt = 0.001\nsteps = 50\ndesired = \"plan\"\n";

#[test]
fn bad_tracking_settings_name_their_key() {
    let cases = [
        (
            "controller = \"computed-torque\"\nkp = -1.0\nkd = 20.0\n",
            "tracking.kp",
        ),
        (
            "controller = \"sliding\"\nlambda = 10.0\nk = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]\nphi = [0.0, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\nadaptive_phi = false\n",
            "tracking.phi",
        ),
        (
            "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\ntorque_limits = [87.0, 87.0, 87.0, 0.0, 12.0, 12.0, 12.0]\n",
            "tracking.torque_limits",
        ),
        (
            "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\nplant = \"code\"\n",
            "tracking.plant",
        ),
        (
            "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\n[tracking.uncertainty]\nmass_error = 1.5\n",
            "tracking.uncertainty.mass_error",
        ),
        (
            "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\n[tracking.uncertainty]\ncoulomb_friction = [1.0]\n",
            "tracking.uncertainty.coulomb_friction",
        ),
        (
            "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\nmodel = \"thesis-4link\"\n",
            "tracking.desired",
        ),
    ];
    for (tracking, key) in cases {
        let (got, message) = invalid_key(&panda_tracking(&format!("{BASE}{tracking}")));
        assert_eq!(got, key, "{tracking}: {message}");
    }
}

#[test]
fn gains_in_the_controller_table_are_named_there() {
    let table = "[tracking.controller]\nlaw = \"computed-torque\"\nkp = 100.0\nkd = -2.0\n";
    let (key, message) = invalid_key(&panda_tracking(&format!("{BASE}{table}")));
    assert_eq!(key, "tracking.controller.kd", "{message}");
    let twice = format!("{BASE}kp = 50.0\n{table}");
    let (key, message) = invalid_key(&panda_tracking(&twice));
    assert_eq!(key, "tracking.controller.kp", "{message}");
    assert!(message.contains("given twice"), "{message}");
    // The table and the flat keys give the same run.
    let flat = "controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\n";
    let tabled = "[tracking.controller]\nlaw = \"computed-torque\"\nkp = 100.0\nkd = 20.0\n";
    let run = |tracking: &str| {
        let scenario = Scenario::from_toml(
            &panda_tracking(&format!("{BASE}{tracking}")),
            Path::new("."),
        )
        .unwrap();
        manip_sim::run(&scenario).unwrap().tracking.unwrap().record
    };
    assert_eq!(run(flat), run(tabled));
}

#[test]
fn a_dof_mismatch_between_plan_and_tracking_model_is_refused() {
    let text = panda_tracking(&format!(
        "{BASE}controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\nmodel = \"thesis-4link\"\n"
    ));
    let (_, message) = invalid_key(&text);
    assert!(
        message.contains("7 coordinates") && message.contains("model 4"),
        "{message}"
    );
}

#[test]
fn an_arm_without_inertial_data_says_what_to_give() {
    let text = panda_tracking(&format!(
        "{BASE}controller = \"computed-torque\"\nkp = 100.0\nkd = 20.0\n"
    ))
    .replace(
        "kind = \"panda\"",
        "kind = \"dh\"\ndh = [[0.0, -1.5708, 0.33, 0.0], [0.0, 1.5708, 0.0, 0.0], \
         [0.08, 1.5708, 0.32, 0.0], [-0.08, -1.5708, 0.0, 0.0], [0.0, 1.5708, 0.38, 0.0], \
         [0.09, 1.5708, 0.0, 0.0], [0.0, 0.0, 0.1, 0.0]]",
    );
    let (key, message) = invalid_key(&text);
    assert_eq!(key, "tracking.model");
    assert!(
        message.contains("`dh`") && message.contains("urdf"),
        "{message}"
    );
}

#[test]
fn pid_with_gravity_compensation_holds_the_plan_on_a_urdf_arm() {
    // The Panda loaded from its URDF (with its <inertial> links) tracks the
    // plan of a pseudo-inverse planner with PID.
    let urdf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/urdf/panda.urdf");
    let scenario = format!(
        "name = \"urdf-track\"\n[arm]\nkind = \"urdf\"\nurdf = \"{}\"\ntip_link = \"panda_link8\"\n\
         [initial]\nq = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]\n[goal]\nposition = [0.45, -0.25, 0.35]\n\
         [planner]\nmethod = \"pseudo-inverse\"\npreset = \"corrected\"\ndt = 0.01\nsteps = 200\n\
         [planner.pseudo_inverse]\nk1 = 0.3\nk2 = 0.2\nk3 = 0.2\nk4 = 0.2\ndta = 0.05\ndug = 0.2\ndsoi = 0.4\npinv = \"adaptive\"\n\
         [tracking]\ndt = 0.001\nsteps = 2000\ndesired = \"plan\"\ncontroller = \"pid\"\nkp = 60.0\nkd = 3.0\n",
        urdf.display()
    );
    let scenario = Scenario::from_toml(&scenario, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    let error = run.tracking.unwrap().summary.max_tracking_error;
    assert!(error < 0.01, "PID with gravity compensation: {error} rad");
    // Without the compensation the arm sags under gravity.
    let mut uncompensated = scenario.clone();
    if let Some(setup) = &mut uncompensated.tracking
        && let manip_sim::TrackingArm::Spatial(spatial) = &mut setup.arm
        && let manip_control::ArmLaw::Pid {
            gravity_compensation,
            ..
        } = &mut spatial.law
    {
        *gravity_compensation = false;
    }
    let sagging = manip_sim::run(&uncompensated)
        .unwrap()
        .tracking
        .unwrap()
        .summary
        .max_tracking_error;
    assert!(
        sagging > 0.1 && sagging > 20.0 * error,
        "{sagging} vs {error}"
    );
}

#[test]
fn the_documented_panda_tracking_errors_hold() {
    // docs/tracking-control.md's Panda table: scenario, controller, model,
    // largest and RMS error, to the printed digits.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/tracking-control.md");
    let text = std::fs::read_to_string(path).unwrap();
    let start = text
        .find("| scenario | controller | model |")
        .expect("the Panda results table");
    let number = |cell: &str| -> f64 { cell.split_whitespace().next().unwrap().parse().unwrap() };
    let rows: Vec<Vec<String>> = text[start..]
        .lines()
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|row| row.split('|').map(|c| c.trim().to_owned()).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for row in rows {
        let name = row[1].trim_matches('`');
        let summary = tracked(name);
        let (max, rms) = (number(&row[4]), number(&row[5]));
        let close = |a: f64, b: f64, digits: f64| {
            (a - b).abs() <= 0.5 * 10f64.powf(b.abs().log10().floor() - digits + 1.0)
        };
        assert!(
            close(summary.max_tracking_error, max, 3.0),
            "{name}: max {}",
            summary.max_tracking_error
        );
        assert!(
            close(summary.rms_tracking_error, rms, 2.0),
            "{name}: rms {}",
            summary.rms_tracking_error
        );
    }
}

#[test]
fn a_goal_drives_the_frame_it_names() {
    // A tool frame 10 cm past the Panda's flange; the goal is for it.
    let plan = manip_sim::bundled("panda-sphere-pi").unwrap().text;
    let with_tool = plan
        .replace(
            "link_radius = 0.04\n",
            "link_radius = 0.04\n\n[[arm.frames]]\nname = \"tool\"\nparent = \"tip\"\nxyz = [0.0, 0.0, 0.1]\n",
        )
        .replace("[goal]\n", "[goal]\nframe = \"tool\"\n");
    assert_ne!(with_tool, plan);
    let scenario = Scenario::from_toml(&with_tool, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    let summary = &run.arms[0].summary;
    assert!(summary.reached, "{summary:?}");
    // The tool is at the goal, the flange 10 cm short of it.
    let manip_sim::ScenarioArm::Spatial(arm, _) = &scenario.arms[0].arm else {
        panic!("a spatial arm");
    };
    let t = &run.arms[0].trajectory;
    let last = t.row(t.rows() - 1);
    let q = &last[1..=7];
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, q).unwrap();
    let goal = manip_kinematics::Vec3::from_column_slice(&scenario.arms[0].goal.position);
    assert!((arm.tip_position(&ws) - goal).norm() < 0.01);
    let flange = manip_models::panda_chain();
    let mut fws = flange.new_workspace();
    flange.update(&mut fws, q).unwrap();
    let gap = (flange.tip_position(&fws) - goal).norm();
    assert!(
        (gap - 0.1).abs() < 0.011,
        "the flange is {gap} m from the goal"
    );
    // Errors name the key.
    let far = with_tool.replace("frame = \"tool\"", "frame = \"panda_joint3\"");
    let (key, message) = invalid_key(&far);
    assert_eq!(key, "goal.frame");
    assert!(message.contains("last body"), "{message}");
    let unknown = with_tool.replace("frame = \"tool\"", "frame = \"gripper\"");
    let (key, message) = invalid_key(&unknown);
    assert_eq!(key, "goal.frame");
    assert!(
        message.contains("no frame `gripper`") && message.contains("tool"),
        "{message}"
    );
}
