//! The public whole runs `run_pi_*.json`, step by step.

mod common;

use common::{motion, pi_gains, pi_options, vec2};
use manip_kinematics::{AngleConvention, PlanarChain};
use manip_planning::{Environment, LinearMotion, PlannerState, PseudoInversePlanner};
use manip_testdata::{assert_all_close, assert_close, flat, load_file, num, tolerance};

fn replay(file: &str) {
    let run = load_file(file);
    let s = &run["scenario"];
    let arm = PlanarChain::new(
        &flat(&s["link_lengths_m"]),
        vec2(&s["base_m"]),
        AngleConvention::Absolute,
    )
    .unwrap();
    let dt = num(&s["dt_s"]);
    let mut planner = PseudoInversePlanner::new(
        &arm,
        pi_gains(&run["params"]),
        pi_options(&run["options"]),
        dt,
    )
    .unwrap();
    let mut state = PlannerState::at_rest(&flat(&s["q0_rad"]));
    state.dq = flat(&s["dq0_rad_per_s"]);
    state.ddq = flat(&s["ddq0_rad_per_s2"]);
    let obstacles: Vec<LinearMotion<2>> = s["cob_obstacle_coord_pos_vel"]
        .as_array()
        .unwrap()
        .iter()
        .map(motion)
        .collect();
    let mut env = Environment::new(motion(&s["cg_goal_coord_pos_vel"]), obstacles);
    let records = &run["records"];
    let steps = s["steps"].as_u64().unwrap() as usize;
    let check = |name: &str, n: usize, actual: &[f64], field: &str| {
        let expected = flat(&records[field][n]);
        let tol = tolerance(&run, field);
        assert_all_close(
            file,
            &format!("step {n} {field} ({name})"),
            actual,
            &expected,
            tol,
        );
    };
    let mut min_clearance = f64::INFINITY;
    for n in 0..steps {
        let t = n as f64 * dt;
        env.update(t);
        assert_close(file, "t", t, num(&records["t_env_s"][n]), (1e-12, 0.0));
        let r = *planner
            .step_among_points(&mut state, &env.goal(), env.obstacles())
            .unwrap();
        min_clearance = min_clearance.min(r.clearance);
        check("qd", n, &state.q, "qd_rad");
        check("dqd", n, &state.dq, "dqd_rad_per_s");
        check("ddqd", n, &state.ddq, "ddqd_rad_per_s2");
        check("deg", n, &[r.goal_distance], "deg_m");
        check("dco", n, &[r.clearance], "dco_m");
        check("deo", n, &[r.ee_clearance], "deo_m");
        check("det1", n, &[r.dets[0]], "det1");
        check("det2", n, &[r.dets[1]], "det2");
        check("det3", n, &[r.dets[2]], "det3");
        check("xe", n, r.tip.as_slice(), "xe_m");
        let expected_link = records["nearest_link"][n].as_u64().unwrap() as usize;
        let link = r.nearest_link.unwrap();
        if link != expected_link {
            // Q-D3: two adjacent links whose nearest point is their shared joint.
            let c = planner.proximity().clearances();
            assert!(
                (c[link].distance - c[expected_link].distance).abs() < 1e-12,
                "{file} step {n}: nearest link {link} vs {expected_link}"
            );
        }
    }
    let summary = &run["summary"];
    let tol = (1e-8, 1e-7);
    assert_close(
        file,
        "final_deg",
        planner.report().goal_distance,
        num(&summary["final_deg_m"]),
        tol,
    );
    assert_close(
        file,
        "min_dco",
        min_clearance,
        num(&summary["min_dco_m"]),
        tol,
    );
}

#[test]
fn thesis_code_polyline_run() {
    replay("run_pi_8link_code_polyline.json");
}

#[test]
fn corrected_eq_points_run() {
    replay("run_pi_8link_eq_points.json");
}

#[test]
fn the_reference_gains_are_those_of_the_public_runs() {
    for file in [
        "run_pi_8link_code_polyline.json",
        "run_pi_8link_eq_points.json",
    ] {
        let run = load_file(file);
        assert_eq!(
            pi_gains(&run["params"]),
            manip_planning::PseudoInverseGains::THESIS_REFERENCE,
            "{file}"
        );
    }
}
