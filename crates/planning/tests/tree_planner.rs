//! The pseudo-inverse planner on a tree: the dual Panda's hands to their
//! goals, with obstacles, and crossing without touching each other.

use manip_kinematics::{ArmModel, TreeArm, Vec3, closest_points_of_segments};
use manip_planning::{
    Environment, LinearMotion, Planner, PlannerState, PseudoInverseGains, PseudoInverseOptions,
    TreePlanner,
};

fn dual_arm() -> TreeArm {
    TreeArm::new(
        manip_models::dual_panda_tree(),
        &["left_panda_link8", "right_panda_link8"],
    )
    .unwrap()
}

/// Both elbows bent, hands in front.
fn start() -> Vec<f64> {
    let mut q = vec![0.0; 15];
    for arm in [1, 8] {
        q[arm + 1] = -0.3;
        q[arm + 3] = -2.2;
        q[arm + 5] = 2.0;
        q[arm + 6] = 0.8;
    }
    q
}

/// The smallest distance between the two arms' capsules (links of the
/// left arm against links of the right one), over every pair.
fn arms_apart(arm: &TreeArm, ws: &manip_kinematics::TreeWorkspace, radius: f64) -> f64 {
    let side = |link: usize| {
        let name = &arm.tree().joints()[arm.links()[link].body].name;
        if name.starts_with("left") {
            1
        } else if name.starts_with("right") {
            2
        } else {
            0
        }
    };
    let mut best = f64::INFINITY;
    for a in 0..arm.link_count() {
        for b in 0..arm.link_count() {
            if side(a) == 1 && side(b) == 2 {
                let (p1, q1) = arm.link_segment(ws, a);
                let (p2, q2) = arm.link_segment(ws, b);
                let pair = closest_points_of_segments(&p1, &q1, &p2, &q2);
                best = best.min((pair.second - pair.first).norm() - 2.0 * radius);
            }
        }
    }
    best
}

fn crossing(self_influence: f64) -> (f64, f64) {
    let arm = dual_arm();
    let radius = 0.05;
    let mut planner = TreePlanner::new(
        &arm,
        PseudoInverseGains::THESIS_REFERENCE,
        PseudoInverseOptions::default(),
        0.01,
    )
    .unwrap()
    .with_link_radius(radius)
    .unwrap()
    .with_self_influence(self_influence)
    .unwrap();
    // Each hand to the other side, the left one over the right.
    let left = LinearMotion::fixed(Vec3::new(0.55, -0.2, 0.8));
    let right = LinearMotion::fixed(Vec3::new(0.55, 0.2, 0.5));
    let env = [Environment::new(left, vec![]).with_more_goals(vec![right])];
    let mut state = [PlannerState::at_rest(&start())];
    let mut apart = f64::INFINITY;
    for _ in 0..2000 {
        planner.step(&env, &mut state).unwrap();
        apart = apart.min(arms_apart(&arm, planner.workspace(), radius));
    }
    let goals = planner.report().goal_distances.clone();
    (apart, goals.iter().copied().fold(0.0, f64::max))
}

#[test]
fn crossing_hands_keep_apart_and_reach() {
    let (free, free_goal) = crossing(0.0);
    let (kept, kept_goal) = crossing(0.15);
    assert!(free_goal < 1e-4, "{free_goal}");
    assert!(free < 0.0, "without self-avoidance the arms meet: {free}");
    assert!(kept > 0.05, "with it they keep apart: {kept}");
    assert!(kept_goal < 1e-4, "{kept_goal}");
}

/// A ball between the hands' paths: the links keep off it, the hands
/// reach; the environment must give one goal per tip.
#[test]
fn the_tree_keeps_off_obstacles_and_wants_a_goal_per_tip() {
    let arm = dual_arm();
    let mut planner = TreePlanner::new(
        &arm,
        PseudoInverseGains::THESIS_REFERENCE,
        PseudoInverseOptions::default(),
        0.01,
    )
    .unwrap()
    .with_link_radius(0.05)
    .unwrap();
    let ball = (LinearMotion::fixed(Vec3::new(0.6, 0.32, 0.75)), 0.06);
    let goal = LinearMotion::fixed(Vec3::new(0.6, 0.35, 0.35));
    let other = LinearMotion::fixed(Vec3::new(0.5, -0.3, 0.6));
    let env = [Environment::with_balls(goal, vec![ball])
        .unwrap()
        .with_more_goals(vec![other])];
    let mut state = [PlannerState::at_rest(&start())];
    let mut clearance = f64::INFINITY;
    for _ in 0..3000 {
        let report = planner.step(&env, &mut state).unwrap()[0];
        clearance = clearance.min(report.clearance);
    }
    assert!(clearance > 0.0, "{clearance}");
    let reached = planner.reports()[0].goal_distance;
    assert!(reached < 1e-4, "{reached} {clearance}");
    let one_goal = [Environment::new(goal, vec![])];
    let e = planner.step(&one_goal, &mut state).unwrap_err().to_string();
    assert!(e.contains("goals"), "{e}");
    // The QP resolution is not offered on trees, and a self influence
    // within dta is refused.
    #[cfg(feature = "qp")]
    {
        let qp = PseudoInverseOptions {
            resolver: manip_planning::TaskResolver::Qp(Default::default()),
            ..PseudoInverseOptions::default()
        };
        assert!(TreePlanner::new(&arm, PseudoInverseGains::THESIS_REFERENCE, qp, 0.01).is_err());
    }
    let planner = TreePlanner::new(
        &arm,
        PseudoInverseGains::THESIS_REFERENCE,
        PseudoInverseOptions::default(),
        0.01,
    )
    .unwrap();
    assert!(planner.with_self_influence(0.01).is_err());
}
