//! `primitives.json`: sat, prox, GetV0, GetVe, the pseudo-inverses,
//! OutsideCondition and the Tustin filter.

use manip_kinematics::Vec2;
use manip_planning::{
    EndEffectorAvoidLaw, Environment, GoalLaw, InverseMethod, InverseScratch, LinearMotion,
    avoidance_velocity, end_effector_avoidance, goal_velocity, prox, pseudo_inverse, sat,
    tustin_lowpass,
};
use manip_testdata::{cases_of, check_field, flat, load_cases, num};
use serde_json::Value;

fn vec2(v: &Value) -> Vec2 {
    let f = flat(v);
    Vec2::new(f[0], f[1])
}

#[test]
fn sat_and_prox() {
    let cases = load_cases("primitives.json");
    let case = cases_of(&cases, "sat")[0];
    let x = flat(&case["inputs"]["x"]);
    check_field(case, "sat", &x.iter().map(|&v| sat(v)).collect::<Vec<_>>());
    let case = cases_of(&cases, "prox")[0];
    let i = &case["inputs"];
    let (d1, d2) = (num(&i["d1_m"]), num(&i["d2_m"]));
    let values: Vec<f64> = flat(&i["d_m"]).iter().map(|&d| prox(d, d1, d2)).collect();
    check_field(case, "prox", &values);
}

#[test]
fn get_v0_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "get_v0") {
        let i = &case["inputs"];
        let v = avoidance_velocity(
            &vec2(&i["x1_arm_to_obstacle_m"]),
            num(&i["d_m"]),
            num(&i["vmax_m_per_s"]),
            num(&i["dta_m"]),
            num(&i["dug_m"]),
        );
        check_field(case, "v_m_per_s", v.as_slice());
    }
}

#[test]
fn get_ve_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "get_ve") {
        let i = &case["inputs"];
        let law = match case["options"]["goal_law"].as_str().unwrap() {
            "sqrt" => GoalLaw::Sqrt,
            "linear" => GoalLaw::Linear,
            other => panic!("{other}"),
        };
        let v = goal_velocity(&vec2(&i["xe_m"]), &vec2(&i["xg_m"]), num(&i["k1"]), law)
            + vec2(&i["v0"]) * num(&i["k2"]);
        check_field(case, "ve_m_per_s", v.as_slice());
    }
    // The profile law of GetVe is k2 · GetV0(Vmax = 1).
    let x = Vec2::new(0.03, -0.04);
    let expected = avoidance_velocity(&x, 0.05, 1.0, 0.08, 0.25) * 0.2;
    assert_eq!(
        end_effector_avoidance(&x, 0.05, 0.2, 0.08, 0.25, EndEffectorAvoidLaw::Profile),
        expected
    );
}

fn matrix_rows(v: &Value) -> Vec<Vec<f64>> {
    v.as_array().unwrap().iter().map(flat).collect()
}

/// Runs a pseudo-inverse case: input rows → (pinv row-major, report).
fn run_pinv(method: InverseMethod, rows: &[Vec<f64>]) -> (Vec<f64>, manip_planning::InverseReport) {
    let m = rows.len();
    let n = rows[0].len();
    let c_t: Vec<f64> = rows.iter().flatten().copied().collect();
    let mut out = vec![0.0; n * m];
    let mut scratch = InverseScratch::new(n, m);
    let report = pseudo_inverse(method, &c_t, m, (1e-12, 1e-6), &mut scratch, &mut out);
    // out is n × m column-major: entry (r, c) at c·n + r; row-major for the case.
    let row_major = (0..n)
        .flat_map(|r| (0..m).map(move |c| (r, c)))
        .map(|(r, c)| out[c * n + r])
        .collect();
    (row_major, report)
}

#[test]
fn pseudo_inverse_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "pinv_closed") {
        let rows = matrix_rows(&case["inputs"]["J"]);
        let det_tol = num(&case["options"]["det_tol_m4"]);
        let (pinv, report) = run_pinv(InverseMethod::Closed { det_tol }, &rows);
        check_field(case, "pinv", &pinv);
        // det_JJT is signed in the case; ours is its magnitude.
        let signed = num(&case["expected"]["det_JJT"]);
        assert!((report.det - signed.abs()).abs() <= 1e-10 + 1e-9 * signed.abs());
        check_field(case, "det_cct_abs", &[report.det]);
    }
    for case in cases_of(&cases, "pinv_svd") {
        let rows = matrix_rows(&case["inputs"]["A"]);
        let o = &case["options"];
        let (pinv, _) = run_pinv(
            InverseMethod::Svd {
                rtol: num(&o["rtol"]),
                atol: num(&o["atol"]),
            },
            &rows,
        );
        check_field(case, "pinv", &pinv);
    }
}

#[test]
fn outside_condition_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "outside_condition") {
        let i = &case["inputs"];
        // cg[c] = [position, velocity] of coordinate c.
        let cg = matrix_rows(&i["cg_goal_coord_pos_vel"]);
        let goal = LinearMotion {
            position: Vec2::new(cg[0][0], cg[1][0]),
            velocity: Vec2::new(cg[0][1], cg[1][1]),
        };
        let obstacles: Vec<LinearMotion<2>> = i["cob_obstacle_coord_pos_vel"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| {
                let c = matrix_rows(o);
                LinearMotion {
                    position: Vec2::new(c[0][0], c[1][0]),
                    velocity: Vec2::new(c[0][1], c[1][1]),
                }
            })
            .collect();
        let mut env = Environment::new(goal, obstacles);
        env.update(num(&i["t_s"]));
        check_field(case, "xg_m", env.goal().as_slice());
        let xob: Vec<f64> = env.obstacles().iter().flat_map(|p| [p.x, p.y]).collect();
        check_field(case, "xob_m", &xob);
    }
}

#[test]
fn tustin_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "tustin_lowpass") {
        let i = &case["inputs"];
        let (a, dt) = (num(&i["a_rad_per_s"]), num(&i["dt_s"]));
        let (y, u, up) = (flat(&i["y_prev"]), flat(&i["u"]), flat(&i["u_prev"]));
        let out: Vec<f64> = (0..y.len())
            .map(|k| tustin_lowpass(y[k], u[k], up[k], a, dt))
            .collect();
        check_field(case, "y", &out);
    }
}
