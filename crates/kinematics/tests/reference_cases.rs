//! The public reference cases `primitives.json` (NearPt) and
//! `kinematics.json`, reproduced within their tolerances.

mod common;

use common::{check_field, flat, load_cases, vec2};
use manip_kinematics::{
    AngleConvention, ArmModel, PlanarChain, ProximityWorkspace, compute_link_clearances_to_points,
    distance_to_points, distance_to_polyline, project_on_segment,
};
use manip_testdata::cases_of;
use nalgebra::DMatrix;
use serde_json::Value;

fn arm(lengths: &Value, base: Option<&Value>) -> PlanarChain {
    let base = base.map_or(manip_kinematics::Vec2::zeros(), vec2);
    PlanarChain::new(&flat(lengths), base, AngleConvention::Absolute).unwrap()
}

#[test]
fn near_pt_cases() {
    let cases = load_cases("primitives.json");
    for case in cases_of(&cases, "near_pt") {
        let i = &case["inputs"];
        let p = vec2(&i["point_m"]);
        let r = project_on_segment(&p, &vec2(&i["seg_start_m"]), &vec2(&i["seg_end_m"]));
        let z = r.point - p;
        check_field(case, "z_point_to_segment_m", &[z.x, z.y]);
        check_field(case, "d_m", &[r.distance]);
        check_field(case, "k_fraction", &[r.fraction]);
    }
}

#[test]
fn get_arm_pos_cases() {
    let cases = load_cases("kinematics.json");
    for case in cases_of(&cases, "get_arm_pos") {
        let i = &case["inputs"];
        let arm = arm(&i["link_lengths_m"], Some(&i["base_m"]));
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &flat(&i["q_rad"])).unwrap();
        let xam: Vec<f64> = ws
            .joint_positions()
            .iter()
            .flat_map(|p| [p.x, p.y])
            .collect();
        check_field(case, "xam_m", &xam);
    }
}

#[test]
fn get_j_cases() {
    let cases = load_cases("kinematics.json");
    for case in cases_of(&cases, "get_j") {
        let i = &case["inputs"];
        let arm = arm(&i["link_lengths_m"], None);
        let q = flat(&i["q_rad"]);
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let k = i["k_link"].as_u64().unwrap() as usize;
        let s = i["s_fraction"].as_f64().unwrap();
        let n = arm.dof();
        let mut j = DMatrix::zeros(2, n);
        let p = arm.point_on_link(&ws, k, s);
        arm.point_jacobian(&ws, k, &p, j.as_view_mut());
        let row_major: Vec<f64> = (0..2)
            .flat_map(|r| (0..n).map(move |c| (r, c)))
            .map(|rc| j[rc])
            .collect();
        check_field(case, "J_m_per_rad", &row_major);
        // Our own central difference of the same point, like the case's.
        let h = 1e-6;
        let mut max_diff: f64 = 0.0;
        let mut wp = arm.new_workspace();
        for c in 0..n {
            let mut qp = q.clone();
            qp[c] += h;
            arm.update(&mut wp, &qp).unwrap();
            let plus = arm.point_on_link(&wp, k, s);
            qp[c] -= 2.0 * h;
            arm.update(&mut wp, &qp).unwrap();
            let minus = arm.point_on_link(&wp, k, s);
            let fd = (plus - minus) / (2.0 * h);
            max_diff = max_diff
                .max((fd.x - j[(0, c)]).abs())
                .max((fd.y - j[(1, c)]).abs());
        }
        assert!(
            max_diff <= 1e-7,
            "{}: finite differences differ by {max_diff:e}",
            case["id"]
        );
    }
}

#[test]
fn nearest_points_cases() {
    let cases = load_cases("kinematics.json");
    for case in cases_of(&cases, "nearest_points") {
        let i = &case["inputs"];
        let xam: Vec<_> = i["xam_m"].as_array().unwrap().iter().map(vec2).collect();
        // Rebuild the arm from the joint positions: lengths and absolute angles.
        let lengths: Vec<f64> = xam.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
        let q: Vec<f64> = xam
            .windows(2)
            .map(|w| (w[1].y - w[0].y).atan2(w[1].x - w[0].x))
            .collect();
        let arm = PlanarChain::new(&lengths, xam[0], AngleConvention::Absolute).unwrap();
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let obstacles: Vec<_> = i["obstacle_points_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(vec2)
            .collect();
        let mut prox = ProximityWorkspace::new(arm.link_count());
        compute_link_clearances_to_points(&arm, &ws, &obstacles, &mut prox);
        let order: Vec<f64> = prox.order().iter().map(|&l| l as f64).collect();
        assert_eq!(
            order,
            flat(&case["expected"]["iam_links_sorted_by_clearance"]),
            "{}",
            case["id"]
        );
        let c = prox.clearances();
        check_field(
            case,
            "sam_fraction",
            &c.iter().map(|c| c.fraction).collect::<Vec<_>>(),
        );
        check_field(
            case,
            "xco_arm_to_obstacle_m",
            &c.iter()
                .flat_map(|c| {
                    let v = c.arm_to_obstacle();
                    [v.x, v.y]
                })
                .collect::<Vec<_>>(),
        );
        check_field(
            case,
            "dmin_m",
            &c.iter().map(|c| c.distance).collect::<Vec<_>>(),
        );
        let nearest: Vec<f64> = c.iter().map(|c| c.obstacle.unwrap() as f64).collect();
        assert_eq!(
            nearest,
            flat(&case["expected"]["nearest_obstacle_index"]),
            "{}",
            case["id"]
        );
    }
}

#[test]
fn dist_end_obstacle_cases() {
    let cases = load_cases("kinematics.json");
    for case in cases_of(&cases, "dist_end_obstacle") {
        let i = &case["inputs"];
        let xe = vec2(&i["xe_m"]);
        let points: Vec<_> = i["obstacle_points_m"]
            .as_array()
            .unwrap()
            .iter()
            .map(vec2)
            .collect();
        let r = match case["options"]["ee_obstacle_model"].as_str().unwrap() {
            "polyline" => distance_to_polyline(&xe, &points),
            "points" => distance_to_points(&xe, &points),
            other => panic!("unknown model {other}"),
        };
        check_field(
            case,
            "xde_ee_to_obstacle_m",
            &[r.to_obstacle.x, r.to_obstacle.y],
        );
        check_field(case, "deo_m", &[r.distance]);
    }
}
