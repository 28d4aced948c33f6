//! `sd_step.json` and the public run `run_sd_8link.json`.

mod common;

use common::{motion, points, sd_gains, sd_options, vec2};
use manip_kinematics::{AngleConvention, PlanarChain};
use manip_planning::{Environment, LinearMotion, PlannerState, SteepestDescentPlanner};
use manip_testdata::{
    assert_all_close, assert_close, cases_of, check_field, flat, load_cases, load_file, num,
    tolerance,
};

#[test]
fn sd_step_cases() {
    let cases = load_cases("sd_step.json");
    for case in cases_of(&cases, "") {
        let i = &case["inputs"];
        let arm = PlanarChain::new(
            &flat(&i["link_lengths_m"]),
            vec2(&i["base_m"]),
            AngleConvention::Absolute,
        )
        .unwrap();
        let mut planner = SteepestDescentPlanner::new(
            &arm,
            sd_gains(&i["params"]),
            sd_options(&case["options"]),
            num(&i["dt_s"]),
        )
        .unwrap();
        let mut state = PlannerState::at_rest(&flat(&i["qd_prev_rad"]));
        state.dq = flat(&i["dqd_prev_filtered_rad_per_s"]);
        state.raw_rate = flat(&i["dqd1_prev_raw_rad_per_s"]);
        state.ddq = flat(&i["ddqd_prev_rad_per_s2"]);
        let report = *planner
            .step_among_points(
                &mut state,
                &vec2(&i["goal_m"]),
                &points(&i["obstacle_points_m"]),
            )
            .unwrap();
        check_field(case, "qd_rad", &state.q);
        check_field(case, "dqd_rad_per_s", &state.dq);
        check_field(case, "dqd1_raw_rad_per_s", &state.raw_rate);
        check_field(case, "ddqd_rad_per_s2", &state.ddq);
        check_field(case, "deg_m", &[report.goal_distance]);
        check_field(case, "dco_m", &[report.clearance]);
        let tip = planner.workspace().joint_positions()[8];
        check_field(case, "xe_m", tip.as_slice());
        let inter = &case["expected"]["intermediate"];
        let id = case["id"].as_str().unwrap();
        let tol = tolerance(case, "intermediate");
        assert_close(
            id,
            "sat",
            report.goal_gain,
            num(&inter["goal_gain_sat"]),
            tol,
        );
        assert_close(
            id,
            "prox",
            report.obstacle_gain,
            num(&inter["obstacle_gain_prox"]),
            tol,
        );
    }
}

#[test]
fn sd_run_8link() {
    let file = "run_sd_8link.json";
    let run = load_file(file);
    let s = &run["scenario"];
    let arm = PlanarChain::new(
        &flat(&s["link_lengths_m"]),
        vec2(&s["base_m"]),
        AngleConvention::Absolute,
    )
    .unwrap();
    let dt = num(&s["dt_s"]);
    let mut planner = SteepestDescentPlanner::new(
        &arm,
        sd_gains(&run["params"]),
        sd_options(&run["options"]),
        dt,
    )
    .unwrap();
    let mut state = PlannerState::at_rest(&flat(&s["q0_rad"]));
    state.dq = flat(&s["dq0_rad_per_s"]);
    state.ddq = flat(&s["ddq0_rad_per_s2"]);
    state.raw_rate = flat(&s["dqd1_0_raw_rad_per_s"]);
    let obstacles: Vec<LinearMotion<2>> = s["cob_obstacle_coord_pos_vel"]
        .as_array()
        .unwrap()
        .iter()
        .map(motion)
        .collect();
    let mut env = Environment::new(motion(&s["cg_goal_coord_pos_vel"]), obstacles);
    let records = &run["records"];
    let check = |n: usize, actual: &[f64], field: &str| {
        let expected = flat(&records[field][n]);
        let tol = tolerance(&run, field);
        assert_all_close(file, &format!("step {n} {field}"), actual, &expected, tol);
    };
    let steps = s["steps"].as_u64().unwrap() as usize;
    let mut min_clearance = f64::INFINITY;
    for n in 0..steps {
        env.update(n as f64 * dt);
        let r = *planner
            .step_among_points(&mut state, &env.goal(), env.obstacles())
            .unwrap();
        min_clearance = min_clearance.min(r.clearance);
        check(n, &state.q, "qd_rad");
        check(n, &state.dq, "dqd_rad_per_s");
        check(n, &state.raw_rate, "dqd1_raw_rad_per_s");
        check(n, &state.ddq, "ddqd_rad_per_s2");
        check(n, &[r.goal_distance], "deg_m");
        check(n, &[r.clearance], "dco_m");
        check(
            n,
            planner.workspace().joint_positions()[8].as_slice(),
            "xe_m",
        );
        let expected_link = records["nearest_link"][n].as_u64().unwrap() as usize;
        let link = r.nearest_link.unwrap();
        if link != expected_link {
            let c = planner.proximity().clearances();
            assert!(
                (c[link].distance - c[expected_link].distance).abs() < 1e-12,
                "step {n}: nearest link {link} vs {expected_link}"
            );
        }
    }
    let summary = &run["summary"];
    assert_close(
        file,
        "final_deg",
        planner.report().goal_distance,
        num(&summary["final_deg_m"]),
        (1e-8, 1e-7),
    );
    assert_close(
        file,
        "min_dco",
        min_clearance,
        num(&summary["min_dco_m"]),
        (1e-8, 1e-7),
    );
}

#[test]
fn the_reference_gains_are_those_of_the_public_run() {
    let run = load_file("run_sd_8link.json");
    assert_eq!(
        sd_gains(&run["params"]),
        manip_planning::SteepestDescentGains::THESIS_REFERENCE
    );
}
