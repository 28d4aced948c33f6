//! Self-collision and solid obstacles in the thesis planners: a Panda target
//! that folds the arm into itself, with and without the arm's own shapes.
use manip_kinematics::{ArmModel, Pose3, SpatialObstacle, Vec3};
use manip_planning::{
    Environment, InverseMethod, LinearMotion, Planner, PlannerState, PseudoInverseGains,
    PseudoInverseOptions, PseudoInversePlanner, SelfCollision, SteepestDescentGains,
    SteepestDescentOptions, SteepestDescentPlanner, StepReport,
};

const START: [f64; 7] = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
const DT: f64 = 0.01;

fn pi_gains() -> PseudoInverseGains {
    PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.05,
        dug: 0.2,
        dsoi: 0.4,
    }
}

fn pi_options() -> PseudoInverseOptions {
    PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..PseudoInverseOptions::default()
    }
}

/// Runs `planner` in `env` for `steps`; returns the smallest self distance
/// over the run (all pairs, measured apart from the planner) and the last
/// report.
fn run(planner: &mut dyn Planner<3>, env: &mut Environment<3>, steps: usize) -> (f64, StepReport) {
    let robot = manip_models::panda();
    let model = robot.collision().unwrap();
    let mut cws = model.new_workspace();
    let mut ws = robot.chain().new_workspace();
    let mut states = [PlannerState::at_rest(&START)];
    let mut closest = f64::INFINITY;
    let mut last = StepReport::NONE;
    for n in 0..steps {
        env.update(n as f64 * DT);
        last = planner
            .step(std::slice::from_mut(env), &mut states)
            .unwrap()[0];
        robot.chain().update(&mut ws, &states[0].q).unwrap();
        let d = model
            .self_distances_all_pairs(robot.chain(), &ws, 1.0, &mut cws)
            .unwrap();
        closest = closest.min(d.first().map_or(f64::INFINITY, |p| p.distance));
    }
    (closest, last)
}

fn towards(goal: [f64; 3]) -> Environment<3> {
    Environment::new(LinearMotion::fixed(Vec3::from(goal)), Vec::new())
}

fn self_collision(influence: f64) -> SelfCollision {
    let robot = manip_models::panda();
    SelfCollision::new(robot.chain(), robot.collision().unwrap().clone(), influence).unwrap()
}

#[cfg(feature = "qp")]
fn qp_options() -> PseudoInverseOptions {
    use manip_planning::{QpLevel, QpOptions, TaskResolver};
    PseudoInverseOptions {
        resolver: TaskResolver::Qp(QpOptions {
            levels: vec![QpLevel::Goal, QpLevel::Avoidance],
            limit_gain: 0.5,
            influence_distance: 0.2,
            safety_distance: 0.02,
            damper_gain: 0.5,
            ..QpOptions::default()
        }),
        ..pi_options()
    }
}

/// Behind the base and high: the tip swings over the shoulder, and the
/// plain planner drags the hand through the upper arm.
const OVER_THE_SHOULDER: [f64; 3] = [-0.4, 0.0, 0.6];

#[test]
fn pseudo_inverse_self_tasks_keep_the_panda_off_itself() {
    let chain = manip_models::panda_chain();
    let mut free = PseudoInversePlanner::new(&chain, pi_gains(), pi_options(), DT).unwrap();
    let (free_closest, free_last) = run(&mut free, &mut towards(OVER_THE_SHOULDER), 1000);
    assert!(free_closest < 0.0, "{free_closest}");
    assert!(free_last.goal_distance < 1e-4);
    let mut kept = PseudoInversePlanner::new(&chain, pi_gains(), pi_options(), DT)
        .unwrap()
        .with_self_collision(self_collision(0.2))
        .unwrap();
    let (closest, last) = run(&mut kept, &mut towards(OVER_THE_SHOULDER), 1000);
    assert!(closest > 0.02, "{closest}");
    assert!(last.goal_distance < 1e-4, "{}", last.goal_distance);
    let pairs = kept.self_collision().unwrap().pairs();
    assert!(pairs.windows(2).all(|w| w[0].distance <= w[1].distance));
}

#[test]
fn steepest_descent_self_terms_keep_the_panda_off_itself() {
    let chain = manip_models::panda_chain();
    let gains = SteepestDescentGains {
        k1: 1.0,
        k2: 0.01,
        d1: 0.05,
        d2: 0.3,
        a: 10.0,
    };
    let options = SteepestDescentOptions::default();
    let low_behind = [-0.2, -0.2, 0.2];
    let mut free = SteepestDescentPlanner::new(&chain, gains, options, DT).unwrap();
    let (free_closest, _) = run(&mut free, &mut towards(low_behind), 2000);
    assert!(free_closest < -0.05, "{free_closest}");
    let mut kept = SteepestDescentPlanner::new(&chain, gains, options, DT)
        .unwrap()
        .with_self_collision(self_collision(0.1));
    let (closest, last) = run(&mut kept, &mut towards(low_behind), 2000);
    assert!(closest > 0.02, "{closest}");
    assert!(last.goal_distance < 2e-3, "{}", last.goal_distance);
}

#[cfg(feature = "qp")]
#[test]
fn qp_self_dampers_hold_the_safety_distance() {
    let chain = manip_models::panda_chain();
    let low_behind = [-0.4, 0.0, 0.2];
    let mut free = PseudoInversePlanner::new(&chain, pi_gains(), qp_options(), DT).unwrap();
    let (free_closest, _) = run(&mut free, &mut towards(low_behind), 1000);
    assert!(free_closest < -0.04, "{free_closest}");
    let mut kept = PseudoInversePlanner::new(&chain, pi_gains(), qp_options(), DT)
        .unwrap()
        .with_self_collision(self_collision(0.2))
        .unwrap();
    let (closest, last) = run(&mut kept, &mut towards(low_behind), 1000);
    // d_s = 2 cm, up to the dampers' first-order prediction over a step.
    assert!(closest >= 0.02 - 1e-3, "{closest}");
    assert!(last.goal_distance < 1e-4, "{}", last.goal_distance);
    let limits = kept.qp_limits().unwrap();
    assert!(
        limits
            .kinds
            .iter()
            .any(|k| matches!(k, manip_planning::LimitKind::SelfCollision { .. }))
    );
}

/// Pairs that never come within the influence distance change nothing: the
/// runs are the same to the bit.
#[test]
fn far_pairs_leave_the_plan_unchanged() {
    let chain = manip_models::panda_chain();
    let ball = (LinearMotion::fixed(Vec3::new(0.55, 0.0, 0.3)), 0.08);
    let goal = LinearMotion::fixed(Vec3::new(0.45, -0.25, 0.35));
    let make = || Environment::with_balls(goal, vec![ball]).unwrap();
    let plain = PseudoInversePlanner::new(&chain, pi_gains(), pi_options(), DT).unwrap();
    let with = plain
        .clone()
        .with_self_collision(self_collision(1e-3))
        .unwrap();
    let mut planners: [Box<dyn Planner<3> + '_>; 2] = [Box::new(plain), Box::new(with)];
    let mut states = [
        [PlannerState::at_rest(&START)],
        [PlannerState::at_rest(&START)],
    ];
    let mut envs = [make(), make()];
    for n in 0..300 {
        for k in 0..2 {
            envs[k].update(f64::from(n) * DT);
            planners[k]
                .step(std::slice::from_ref(&envs[k]), &mut states[k])
                .unwrap();
        }
        let bits = |s: &PlannerState| s.q.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&states[0][0]), bits(&states[1][0]), "step {n}");
    }
}

/// Balls given as solids plan exactly as balls given by radius, in every
/// planner.
#[test]
fn solid_balls_plan_as_balls() {
    let chain = manip_models::panda_chain();
    let centre = LinearMotion {
        position: Vec3::new(0.55, 0.0, 0.3),
        velocity: Vec3::new(0.0, 0.05, 0.0),
    };
    let goal = LinearMotion::fixed(Vec3::new(0.45, -0.25, 0.35));
    let balls = Environment::with_balls(goal, vec![(centre, 0.08)]).unwrap();
    let solid = SpatialObstacle::ball(centre.position, 0.08).unwrap();
    let solids = Environment::with_solids(goal, vec![(centre, solid)]);
    let sd_gains = SteepestDescentGains {
        k1: 1.0,
        k2: 0.01,
        d1: 0.05,
        d2: 0.3,
        a: 10.0,
    };
    let pi = PseudoInversePlanner::new(&chain, pi_gains(), pi_options(), DT)
        .and_then(|p| p.with_link_radii(&[0.04; 7]))
        .unwrap();
    let sd = SteepestDescentPlanner::new(&chain, sd_gains, SteepestDescentOptions::default(), DT)
        .and_then(|p| p.with_link_radii(&[0.04; 7]))
        .unwrap();
    let pairs: Vec<[Box<dyn Planner<3> + '_>; 2]> = vec![
        [Box::new(pi.clone()), Box::new(pi)],
        [Box::new(sd.clone()), Box::new(sd)],
    ];
    for mut pair in pairs {
        let mut envs = [balls.clone(), solids.clone()];
        let mut states = [
            [PlannerState::at_rest(&START)],
            [PlannerState::at_rest(&START)],
        ];
        for n in 0..200 {
            let mut reports = Vec::new();
            for k in 0..2 {
                envs[k].update(f64::from(n) * DT);
                reports.push(
                    pair[k]
                        .step(std::slice::from_ref(&envs[k]), &mut states[k])
                        .unwrap()[0],
                );
            }
            assert_eq!(states[0][0].q, states[1][0].q, "step {n}");
            assert_eq!(reports[0].clearance, reports[1].clearance, "step {n}");
        }
    }
}

/// A table top and a box: the arm keeps off both while it reaches.
#[cfg(feature = "qp")]
#[test]
fn qp_planner_keeps_off_a_table_and_a_box() {
    let chain = manip_models::panda_chain();
    let table = SpatialObstacle::half_space(Vec3::new(0.0, 0.0, 0.05), Vec3::z()).unwrap();
    let box_centre = Vec3::new(0.45, 0.1, 0.2);
    let block = SpatialObstacle::cuboid(
        &Pose3::translation(box_centre.x, box_centre.y, box_centre.z),
        Vec3::new(0.05, 0.05, 0.15),
    )
    .unwrap();
    let goal = LinearMotion::fixed(Vec3::new(0.45, -0.2, 0.25));
    let mut env = Environment::with_solids(
        goal,
        vec![
            (LinearMotion::fixed(Vec3::new(0.0, 0.0, 0.05)), table),
            (LinearMotion::fixed(box_centre), block),
        ],
    );
    let mut planner = PseudoInversePlanner::new(&chain, pi_gains(), qp_options(), DT)
        .and_then(|p| p.with_link_radii(&[0.04; 7]))
        .unwrap();
    let mut states = [PlannerState::at_rest(&START)];
    let mut closest = f64::INFINITY;
    let mut last = StepReport::NONE;
    for n in 0..800 {
        env.update(f64::from(n) * DT);
        last = planner
            .step(std::slice::from_ref(&env), &mut states)
            .unwrap()[0];
        closest = closest.min(last.clearance);
    }
    assert!(closest >= 0.02 - 1e-3, "{closest}");
    assert!(last.goal_distance < 1e-3, "{}", last.goal_distance);
}
