//! Trees in scenarios: the bundled dual Panda crossing its hands, a chain
//! with several goals, and what a tree's scenario refuses.

use std::path::Path;

use manip_kinematics::ArmModel;
use manip_sim::{Scenario, ScenarioArm};

const CROSS: &str = "dual-panda-cross";

fn scenario(text: &str) -> Scenario {
    Scenario::from_toml(text, Path::new(".")).unwrap()
}

/// The nearest pair of the tree's link capsules over a run.
fn closest_pair(scenario: &Scenario, run: &manip_sim::RunOutput) -> f64 {
    let ScenarioArm::Tree(arm, radius) = &scenario.arms[0].arm else {
        panic!("a tree");
    };
    let pairs = arm.link_pairs(*radius);
    let mut ws = arm.new_workspace();
    let trajectory = &run.arms[0].trajectory;
    let mut closest = f64::INFINITY;
    for r in 0..trajectory.rows() {
        arm.update(&mut ws, &trajectory.row(r)[1..=arm.dof()])
            .unwrap();
        for &(a, b) in &pairs {
            closest = closest.min(arm.link_pair_distance(&ws, a, b, *radius).distance);
        }
    }
    closest
}

#[test]
fn the_dual_panda_crosses_its_hands_without_touching_and_reaches_both_goals() {
    let text = manip_sim::bundled(CROSS).unwrap().text;
    let kept = scenario(text);
    let run = manip_sim::run(&kept).unwrap();
    let s = &run.arms[0].summary;
    assert!(s.reached && s.final_goal_distance < 1e-4, "{s:?}");
    let min_self = s.min_self_clearance.unwrap();
    assert!(min_self > 0.05, "{s:?}");
    assert!(s.min_self_clearance_pair.is_some());
    assert_eq!(s.max_limit_violation, 0.0);
    // The recorded nearest pair is the nearest of all pairs, step by step.
    assert_eq!(closest_pair(&kept, &run), min_self);
    // Every rate within its joint's speed limit (the Panda's and the torso's).
    let ScenarioArm::Tree(arm, _) = &kept.arms[0].arm else {
        panic!("a tree");
    };
    let trajectory = &run.arms[0].trajectory;
    for r in 0..trajectory.rows() {
        let dq = &trajectory.row(r)[16..31];
        for (rate, limit) in dq.iter().zip(arm.joint_limits()) {
            assert!(
                rate.abs() <= limit.velocity * (1.0 + 1e-12),
                "{rate} {limit:?}"
            );
        }
    }
    // Both tips end at their goals.
    let last = trajectory.rows() - 1;
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &trajectory.row(last)[1..=15]).unwrap();
    let goals = [
        &kept.arms[0].goal.position,
        &kept.arms[0].more_goals[0].position,
    ];
    for (k, goal) in goals.iter().enumerate() {
        let tip = arm.tip(&ws, k);
        let d = (tip - manip_kinematics::Vec3::from_column_slice(goal)).norm();
        assert!(d < 1e-4, "tip {k}: {d}");
    }
    // Without self-collision the arms pass through each other.
    let free = scenario(
        &text
            .replace("self_collision = true", "")
            .replace("self_influence = 0.15", ""),
    );
    let free_run = manip_sim::run(&free).unwrap();
    assert!(free_run.arms[0].summary.min_self_clearance.is_none());
    let closest = closest_pair(&free, &free_run);
    assert!(closest < 0.0, "{closest}");
}

/// A chain with two goals plans as a tree: the Panda's hand moves while
/// its elbow holds where it is.
#[test]
fn a_chain_with_several_goals_plans_as_a_tree() {
    let text = r#"
name = "panda-two-goals"
[arm]
kind = "panda"
[initial]
q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]
[[goals]]
frame = "tip"
position = [0.45, 0.15, 0.45]
[[goals]]
frame = "panda_joint4"
position = [-0.0146, 0.0, 0.6593]
[planner]
method = "pseudo-inverse"
dt = 0.01
steps = 3000
[planner.pseudo_inverse]
k1 = 0.3
k2 = 0.2
k3 = 0.2
k4 = 0.2
dta = 0.08
dug = 0.25
dsoi = 0.4
"#;
    let s = scenario(text);
    let ScenarioArm::Tree(arm, _) = &s.arms[0].arm else {
        panic!("a tree");
    };
    assert_eq!(arm.tip_names(), ["tip", "panda_joint4"]);

    let run = manip_sim::run(&s).unwrap();
    let summary = &run.arms[0].summary;
    assert!(summary.final_goal_distance < 1e-3, "{summary:?}");
    // A frame on the base cannot be driven; a frame named twice is refused.
    let e = Scenario::from_toml(&text.replace("\"panda_joint4\"", "\"tip\""), Path::new("."))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("goals[1].frame") && e.contains("already"), "{e}");
    // The QP resolution is for chains.
    let qp = text.replace("method = \"pseudo-inverse\"", "method = \"qp\"");
    let e = Scenario::from_toml(&qp, Path::new("."))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("planner.method"), "{e}");
    // A planar arm has one goal.
    let planar = r#"
name = "planar-two-goals"
[arm]
kind = "thesis-8link"
[initial]
q = [1.82, 1.426, 1.031, 0.637, 0.242, -0.152, -0.547, -0.941]
[[goals]]
frame = "tip"
position = [0.5, 0.9]
[planner]
method = "pseudo-inverse"
dt = 0.01
steps = 10
[planner.pseudo_inverse]
k1 = 0.3
k2 = 0.2
k3 = 0.2
k4 = 0.2
dta = 0.08
dug = 0.25
dsoi = 0.4
"#;
    let e = Scenario::from_toml(planar, Path::new("."))
        .expect_err("refused")
        .to_string();
    assert!(e.contains("goals") && e.contains("planar"), "{e}");
}

/// A tree's self-collision is capsules: no URDF shapes, no SRDF, and an
/// influence beyond dta; a start with two links overlapping fails at step
/// 0 naming them.
#[test]
fn a_trees_self_collision_settings_are_checked() {
    let text = manip_sim::bundled(CROSS).unwrap().text;
    for (from, to, key) in [
        (
            "self_collision = true",
            "self_collision = true\ncollision = \"urdf\"",
            "arm.collision",
        ),
        (
            "self_collision = true",
            "self_collision = true\nsrdf = \"x.srdf\"",
            "arm.srdf",
        ),
        (
            "self_influence = 0.15",
            "self_influence = 0.05",
            "planner.self_influence",
        ),
        (
            "link_radius = 0.05",
            "link_radius = 0.05\nposition_limits = []",
            "arm.position_limits",
        ),
    ] {
        let e = Scenario::from_toml(&text.replace(from, to), Path::new("."))
            .expect_err("refused")
            .to_string();
        assert!(e.contains(key), "{key}: {e}");
    }
    // A start where the arms pass through each other: the deepest step of
    // the run without self-collision.
    let free = scenario(
        &text
            .replace("self_collision = true", "")
            .replace("self_influence = 0.15", ""),
    );
    let run = manip_sim::run(&free).unwrap();
    let ScenarioArm::Tree(arm, radius) = &free.arms[0].arm else {
        panic!("a tree");
    };
    let pairs = arm.link_pairs(*radius);
    let mut ws = arm.new_workspace();
    let trajectory = &run.arms[0].trajectory;
    let deepest = (0..trajectory.rows())
        .map(|r| {
            let q = &trajectory.row(r)[1..=15];
            arm.update(&mut ws, q).unwrap();
            let d = pairs
                .iter()
                .map(|&(a, b)| arm.link_pair_distance(&ws, a, b, *radius).distance)
                .fold(f64::INFINITY, f64::min);
            (d, q.to_vec())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    assert!(deepest.0 < 0.0);
    let start = format!("q = {:?}", deepest.1);
    let crossed = text.replace(
        "q = [0.0, 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8, 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]",
        &start,
    );
    let e = match manip_sim::run(&scenario(&crossed)) {
        Ok(_) => panic!("a start in collision ran"),
        Err(e) => e.to_string(),
    };
    assert!(
        e.contains("collision with itself") && e.contains("→"),
        "{e}"
    );
    let allowed = crossed.replace("[initial]", "[initial]\nallow_collision = true");
    assert!(manip_sim::run(&scenario(&allowed)).is_ok());
}
