//! `pi_step.json`: single steps of the pseudo-inverse planner, with their
//! intermediate quantities.

mod common;

use common::{pi_gains, pi_options, points, vec2};
use manip_kinematics::{AngleConvention, ArmModel, PlanarChain};
use manip_planning::{
    PlannerState, PseudoInversePlanner, arm_as_obstacle_points, obstacle_point_count,
};
use manip_testdata::{
    assert_all_close, assert_close, cases_of, check_field, flat, load_cases, tolerance,
};
use nalgebra::DMatrix;
use serde_json::Value;

fn row_major<S: nalgebra::RawStorage<f64, nalgebra::Dyn, nalgebra::Dyn>>(
    m: &nalgebra::Matrix<f64, nalgebra::Dyn, nalgebra::Dyn, S>,
) -> Vec<f64> {
    (0..m.nrows())
        .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
        .collect()
}

fn check_intermediate(case: &Value, planner: &PseudoInversePlanner) {
    let id = case["id"].as_str().unwrap();
    let inter = &case["expected"]["intermediate"];
    let tol = tolerance(case, "intermediate");
    let compare = |name: &str, actual: &[f64], expected: &Value| {
        assert_all_close(id, name, actual, &flat(expected), tol);
    };
    let xam: Vec<f64> = planner
        .workspace()
        .joint_positions()
        .iter()
        .flat_map(|p| [p.x, p.y])
        .collect();
    compare("xam", &xam, &inter["xam_m"]);
    let c = planner.proximity().clearances();
    compare(
        "dmin",
        &c.iter().map(|c| c.distance).collect::<Vec<_>>(),
        &inter["nearest"]["dmin_m"],
    );
    compare(
        "sam",
        &c.iter().map(|c| c.fraction).collect::<Vec<_>>(),
        &inter["nearest"]["sam_fraction"],
    );
    let ee = planner.end_effector_clearance();
    compare(
        "xde",
        ee.to_obstacle.as_slice(),
        &inter["xde_ee_to_obstacle_m"],
    );
    compare("deo", &[ee.distance], &inter["deo_m"]);
    let tasks = inter["tasks"].as_array().unwrap();
    assert_eq!(tasks.len(), planner.report().task_count, "{id}: task count");
    for (i, t) in tasks.iter().enumerate() {
        let rows = planner.task(i);
        compare(&format!("task{i}.J"), &row_major(&rows.jacobian), &t["J"]);
        compare(
            &format!("task{i}.v"),
            rows.rate.as_slice(),
            &t["task_velocity_m_per_s"],
        );
        let mut cm = DMatrix::zeros(2, rows.dof());
        planner.solver().task_matrix(i, &mut cm);
        compare(&format!("task{i}.C"), &row_major(&cm), &t["C"]);
        if let Some(active) = t["active"].as_bool() {
            assert_eq!(planner.report().active[i], active, "{id} task {i} active");
        }
        let det_tol = tolerance(case, "ds1_m4");
        assert_close(
            id,
            &format!("task{i}.det"),
            planner.report().dets[i],
            t["det_CCT_m4"].as_f64().unwrap(),
            det_tol,
        );
        // The nearest point of the task: (link, s).
        if i > 0 {
            let link = t["point"]["link"].as_u64().unwrap() as usize;
            let nearest = planner.proximity().nearest(i - 1);
            // Q-D3: at a joint shared by two links either index may be reported.
            let same_point = (planner.arm().point_on_link(
                planner.workspace(),
                link,
                t["point"]["s"].as_f64().unwrap(),
            ) - nearest.arm_point)
                .norm()
                < 1e-9;
            assert!(nearest.link == link || same_point, "{id} task {i} point");
        }
    }
}

#[test]
fn pi_step_cases() {
    let cases = load_cases("pi_step.json");
    for case in cases_of(&cases, "pi_planner_step") {
        let i = &case["inputs"];
        let arm = PlanarChain::new(
            &flat(&i["link_lengths_m"]),
            vec2(&i["base_m"]),
            AngleConvention::Absolute,
        )
        .unwrap();
        let dt = i["dt_s"].as_f64().unwrap();
        let mut planner = PseudoInversePlanner::new(
            &arm,
            pi_gains(&i["params"]),
            pi_options(&case["options"]),
            dt,
        )
        .unwrap();
        let mut state = PlannerState::at_rest(&flat(&i["qd_prev_rad"]));
        state.dq = flat(&i["dqd_prev_rad_per_s"]);
        state.ddq = flat(&i["ddqd_prev_rad_per_s2"]);
        let obstacles = points(&i["obstacle_points_m"]);
        if let Some(other) = i.get("other_arm") {
            // The dual-arm helper makes exactly the case's obstacle points.
            let lengths = flat(&other["link_lengths_m"]);
            let other_arm =
                PlanarChain::new(&lengths, vec2(&other["base_m"]), AngleConvention::Absolute)
                    .unwrap();
            let mut ws = other_arm.new_workspace();
            other_arm.update(&mut ws, &flat(&other["q_rad"])).unwrap();
            let k = other["points_per_link"].as_u64().unwrap() as usize;
            let mut pts =
                vec![manip_kinematics::Vec2::zeros(); obstacle_point_count(lengths.len(), k)];
            arm_as_obstacle_points(&other_arm, &ws, k, &mut pts);
            let ours: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
            let theirs: Vec<f64> = obstacles.iter().flat_map(|p| [p.x, p.y]).collect();
            let id = case["id"].as_str().unwrap();
            assert_all_close(id, "dual-arm obstacle points", &ours, &theirs, (1e-12, 0.0));
        }
        let report = *planner
            .step_among_points(&mut state, &vec2(&i["goal_m"]), &obstacles)
            .unwrap();
        check_field(case, "qd_rad", &state.q);
        check_field(case, "dqd_rad_per_s", &state.dq);
        check_field(case, "ddqd_rad_per_s2", &state.ddq);
        check_field(case, "deg_m", &[report.goal_distance]);
        check_field(case, "dco_m", &[report.clearance]);
        check_field(case, "ds1_m4", &[report.dets[0]]);
        check_field(case, "ds2_m4", &[report.dets[1]]);
        check_field(case, "ds3_m4", &[report.dets[2]]);
        check_intermediate(case, &planner);
    }
}
