//! The bundled thesis scenarios reproduce the public reference runs from
//! their CSV output alone (how independent scenarios are checked).

use std::path::Path;

use manip_testdata::{assert_close, flat, load_file, tolerance};

/// Parses `trajectory.csv` text into (header, rows).
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_owned)
        .collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

fn replay(scenario: &str, reference: &str, with_dets: bool) {
    let text = manip_sim::bundled(scenario).unwrap().text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    let csv = manip_sim::trajectory_csv(&run.arms[0].trajectory);
    let (header, rows) = parse_csv(&csv);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let reference_run = load_file(reference);
    let records = &reference_run["records"];
    assert_eq!(rows.len(), records["qd_rad"].as_array().unwrap().len());
    let n = 8;
    let mut groups: Vec<(&str, Vec<usize>)> = vec![
        ("qd_rad", (0..n).map(|i| col(&format!("q{i}"))).collect()),
        (
            "dqd_rad_per_s",
            (0..n).map(|i| col(&format!("dq{i}"))).collect(),
        ),
        (
            "ddqd_rad_per_s2",
            (0..n).map(|i| col(&format!("ddq{i}"))).collect(),
        ),
        ("deg_m", vec![col("goal_distance")]),
        ("dco_m", vec![col("clearance")]),
        ("t_env_s", vec![col("t")]),
    ];
    if with_dets {
        groups.push(("deo_m", vec![col("ee_clearance")]));
        groups.push(("det1", vec![col("det1")]));
        groups.push(("det2", vec![col("det2")]));
        groups.push(("det3", vec![col("det3")]));
    }
    for (field, columns) in groups {
        let tol = tolerance(&reference_run, field);
        for (step, row) in rows.iter().enumerate() {
            let expected = flat(&records[field][step]);
            for (k, c) in columns.iter().enumerate() {
                assert_close(
                    reference,
                    &format!("step {step} {field}[{k}]"),
                    row[*c],
                    expected[k],
                    tol,
                );
            }
        }
    }
}

#[test]
fn thesis_code_scenario_reproduces_its_reference_run() {
    replay("thesis-pi-code", "run_pi_8link_code_polyline.json", true);
}

#[test]
fn corrected_scenario_reproduces_its_reference_run() {
    replay("thesis-pi-corrected", "run_pi_8link_eq_points.json", true);
}

#[test]
fn steepest_descent_scenario_reproduces_its_reference_run() {
    replay("thesis-sd-v6", "run_sd_8link.json", false);
}

/// The bundled computed-torque scenario reproduces `run_track_thesis_computed_torque_noise0`
/// point by point from `tracking.csv` (every 10th step is recorded there).
#[test]
fn tracking_scenario_reproduces_its_reference_run() {
    let text = manip_sim::bundled("thesis-track-computed-torque-0")
        .unwrap()
        .text;
    let scenario = manip_sim::Scenario::from_toml(text, Path::new(".")).unwrap();
    let run = manip_sim::run(&scenario).unwrap();
    let csv = manip_sim::tracking_csv(&run.tracking.as_ref().unwrap().record);
    let (header, rows) = parse_csv(&csv);
    let col = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name}"))
    };
    let reference = load_file("run_track_thesis_computed_torque_noise0.json");
    let records = &reference["records"];
    let every = reference["records_every_steps"].as_u64().unwrap() as usize;
    for (row, t) in records["t_s"].as_array().unwrap().iter().enumerate() {
        let r = &rows[row * every];
        assert_close(
            "tracking",
            "t",
            r[col("t")],
            t.as_f64().unwrap(),
            (1e-12, 0.0),
        );
        for (field, prefix) in [
            ("q_rad", "q"),
            ("s_rad_per_s", "s"),
            ("u_motor_Nm", "u"),
            ("u1_motor_Nm", "u_applied"),
        ] {
            let expected = flat(&records[field][row]);
            for i in 0..4 {
                let a = r[col(&format!("{prefix}{i}"))];
                assert_close(
                    "tracking",
                    &format!("row {row} {prefix}{i}"),
                    a,
                    expected[i],
                    tolerance(&reference, field),
                );
            }
        }
        assert_close(
            "tracking",
            "V",
            r[col("V")],
            records["V"][row].as_f64().unwrap(),
            tolerance(&reference, "V"),
        );
    }
    let summary = manip_sim::summary_json(&run);
    let expected = reference["summary"]["max_abs_e_all_joints_rad"]
        .as_f64()
        .unwrap();
    assert_close(
        "tracking",
        "max_tracking_error",
        summary["max_tracking_error"].as_f64().unwrap(),
        expected,
        (1e-9, 1e-7),
    );
}
