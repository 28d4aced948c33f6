//! Reading planner settings from the reference cases.
#![allow(dead_code)]

use manip_kinematics::Vec2;
use manip_planning::{
    EndEffectorAvoidLaw, EndEffectorObstacleModel, GoalLaw, InverseMethod, NullSpaceUpdate,
    PseudoInverseGains, PseudoInverseOptions, TaskResolver,
};
use manip_testdata::{flat, num};
use serde_json::Value;

pub fn vec2(v: &Value) -> Vec2 {
    let f = flat(v);
    Vec2::new(f[0], f[1])
}

pub fn points(v: &Value) -> Vec<Vec2> {
    v.as_array().unwrap().iter().map(vec2).collect()
}

pub fn pi_options(o: &Value) -> PseudoInverseOptions {
    let text = |k: &str| o[k].as_str().unwrap_or_else(|| panic!("option {k}"));
    PseudoInverseOptions {
        null_update: match text("null_update") {
            "eq" => NullSpaceUpdate::Eq,
            "code" => NullSpaceUpdate::Code,
            other => panic!("{other}"),
        },
        ee_obstacle_model: match text("ee_obstacle_model") {
            "points" => EndEffectorObstacleModel::Points,
            "polyline" => EndEffectorObstacleModel::Polyline,
            other => panic!("{other}"),
        },
        goal_law: match text("goal_law") {
            "sqrt" => GoalLaw::Sqrt,
            "linear" => GoalLaw::Linear,
            other => panic!("{other}"),
        },
        ee_avoid_law: match text("ee_avoid_law") {
            "profile" => EndEffectorAvoidLaw::Profile,
            "inverse_square" => EndEffectorAvoidLaw::InverseSquare,
            other => panic!("{other}"),
        },
        inverse: match text("pinv") {
            "closed" => InverseMethod::Closed {
                det_tol: num(&o["pinv_closed_det_tol_m4"]),
            },
            "svd" => InverseMethod::Svd {
                rtol: num(&o["pinv_svd_rtol"]),
                atol: num(&o["pinv_svd_atol"]),
            },
            other => panic!("{other}"),
        },
        resolver: TaskResolver::PseudoInverse,
    }
}

pub fn pi_gains(p: &Value) -> PseudoInverseGains {
    PseudoInverseGains {
        k1: num(&p["k1_goal_gain"]),
        k2: num(&p["k2_ee_avoid_gain_m_per_s"]),
        k3: num(&p["k3_vmax_task2_m_per_s"]),
        k4: num(&p["k4_vmax_task3_m_per_s"]),
        dta: num(&p["dta_m"]),
        dug: num(&p["dug_m"]),
        dsoi: num(&p["dsoi_m_unused"]),
    }
}

pub fn sd_options(o: &Value) -> manip_planning::SteepestDescentOptions {
    use manip_planning::{ObstaclePotential, ObstacleTerms, SteepestDescentOptions};
    SteepestDescentOptions {
        obstacle_terms: match o["obstacle_terms"].as_str().unwrap() {
            "all_links" => ObstacleTerms::AllLinks,
            "nearest_link" => ObstacleTerms::NearestLink,
            other => panic!("{other}"),
        },
        obstacle_potential: match o["obstacle_potential"].as_str().unwrap() {
            "code" => ObstaclePotential::Code,
            "inverse" => ObstaclePotential::Inverse,
            other => panic!("{other}"),
        },
        gain_schedule: o["gain_schedule"].as_bool().unwrap(),
        use_filter: o["use_filter"].as_bool().unwrap(),
    }
}

pub fn sd_gains(p: &Value) -> manip_planning::SteepestDescentGains {
    manip_planning::SteepestDescentGains {
        k1: num(&p["k1_goal_gain_rad_per_s_per_m_per_rad"]),
        k2: num(&p["k2_obstacle_gain"]),
        d1: num(&p["d1_m"]),
        d2: num(&p["d2_m"]),
        a: num(&p["a_filter_rad_per_s"]),
    }
}

/// `cg[c] = [position, velocity]` of coordinate c (OutsideCondition) → a linear motion.
pub fn motion(v: &Value) -> manip_planning::LinearMotion<2> {
    let c: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(flat).collect();
    manip_planning::LinearMotion {
        position: Vec2::new(c[0][0], c[1][0]),
        velocity: Vec2::new(c[0][1], c[1][1]),
    }
}
