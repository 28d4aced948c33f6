//! Every planner through the one `Planner` interface: the same steps, bit
//! for bit, as its direct `step_among_*` calls; no allocation; clear errors
//! for slices that do not hold one entry per arm.
use manip_testdata::{CountingAllocator, allocations};

use manip_kinematics::{PlanarChain, SpatialObstacle, Vec2, Vec3};
use manip_planning::{
    DualArmPlanner, Environment, LinearMotion, Planner, PlannerState, PlanningError,
    PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner, SteepestDescentGains,
    SteepestDescentOptions, SteepestDescentPlanner,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const PI: PseudoInverseGains = PseudoInverseGains::THESIS_REFERENCE;
const SD: SteepestDescentGains = SteepestDescentGains::THESIS_REFERENCE;

/// The thesis' goal and two obstacles, one of them moving.
fn planar_environment() -> Environment<2> {
    Environment::new(
        LinearMotion::fixed(Vec2::new(0.545, 0.94)),
        vec![
            LinearMotion {
                position: Vec2::new(0.865, 0.692),
                velocity: Vec2::new(-0.05, 0.01),
            },
            LinearMotion::fixed(Vec2::new(0.325, 0.797)),
        ],
    )
}

fn assert_same_state(a: &PlannerState, b: &PlannerState, step: usize) {
    for (what, x, y) in [
        ("q", &a.q, &b.q),
        ("dq", &a.dq, &b.dq),
        ("ddq", &a.ddq, &b.ddq),
        ("raw_rate", &a.raw_rate, &b.raw_rate),
    ] {
        assert_eq!(x.len(), y.len());
        for (k, (u, v)) in x.iter().zip(y).enumerate() {
            assert_eq!(u.to_bits(), v.to_bits(), "step {step}: {what}[{k}]");
        }
    }
}

#[test]
fn planar_pseudo_inverse_through_the_trait_equals_the_direct_step() {
    let arm = manip_models::thesis_8link();
    let options = PseudoInverseOptions::default();
    let mut direct = PseudoInversePlanner::new(&arm, PI, options.clone(), 0.01).unwrap();
    let mut planner = PseudoInversePlanner::new(&arm, PI, options, 0.01).unwrap();
    let mut env = [planar_environment()];
    let mut a = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let mut states = [a.clone()];
    let mut last = None;
    for n in 0..300 {
        let t = n as f64 * 0.01;
        env[0].update(t);
        let expected = *direct
            .step_among_points(&mut a, &env[0].goal(), env[0].obstacles())
            .unwrap();
        let report = planner.step(&env, &mut states).unwrap()[0];
        assert_same_state(&a, &states[0], n);
        assert_eq!(report.goal_distance, expected.goal_distance);
        assert_eq!(report.clearance, expected.clearance);
        assert_eq!(report.end_effector_clearance, expected.ee_clearance);
        assert_eq!(report.nearest_link, expected.nearest_link);
        assert_eq!(report.determinants, Some(expected.dets));
        last = Some(report);
    }
    assert_eq!(planner.reports(), &[last.unwrap()]);
}

#[test]
fn planar_steepest_descent_through_the_trait_equals_the_direct_step() {
    let arm = manip_models::thesis_8link();
    let options = SteepestDescentOptions::default();
    let mut direct = SteepestDescentPlanner::new(&arm, SD, options, 0.01).unwrap();
    let mut planner = SteepestDescentPlanner::new(&arm, SD, options, 0.01).unwrap();
    let mut env = [planar_environment()];
    let mut a = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let mut states = [a.clone()];
    for n in 0..300 {
        env[0].update(n as f64 * 0.01);
        let expected = *direct
            .step_among_points(&mut a, &env[0].goal(), env[0].obstacles())
            .unwrap();
        let report = planner.step(&env, &mut states).unwrap()[0];
        assert_same_state(&a, &states[0], n);
        assert_eq!(report.goal_distance, expected.goal_distance);
        assert_eq!(report.clearance, expected.clearance);
        assert_eq!(report.nearest_link, expected.nearest_link);
        assert_eq!(report.determinants, None);
        // The end effector's clearance: its distance to the nearest point.
        let tip = manip_kinematics::ArmModel::tip_position(&arm, direct.workspace());
        let nearest = env[0]
            .obstacles()
            .iter()
            .map(|p| (p - tip).norm())
            .fold(f64::INFINITY, f64::min);
        assert_eq!(report.end_effector_clearance, nearest);
    }
}

#[test]
fn spatial_planners_see_the_environment_as_balls() {
    let arm = manip_models::panda_chain();
    let radii = [0.04; 7];
    let center = LinearMotion {
        position: Vec3::new(0.55, 0.0, 0.3),
        velocity: Vec3::new(0.0, 0.02, 0.0),
    };
    let goal = LinearMotion::fixed(Vec3::new(0.45, -0.25, 0.35));
    let mut env = [Environment::with_balls(goal, vec![(center, 0.08)]).unwrap()];
    let gains = PseudoInverseGains {
        dta: 0.05,
        dug: 0.2,
        ..PI
    };
    let mut direct =
        PseudoInversePlanner::new(&arm, gains, PseudoInverseOptions::default(), 0.01).unwrap();
    let mut planner = PseudoInversePlanner::new(&arm, gains, PseudoInverseOptions::default(), 0.01)
        .unwrap()
        .with_link_radii(&radii)
        .unwrap();
    let mut sd_direct =
        SteepestDescentPlanner::new(&arm, SD, SteepestDescentOptions::default(), 0.01).unwrap();
    let mut sd = SteepestDescentPlanner::new(&arm, SD, SteepestDescentOptions::default(), 0.01)
        .unwrap()
        .with_link_radii(&radii)
        .unwrap();
    let q0 = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
    let (mut a, mut b) = (PlannerState::at_rest(&q0), PlannerState::at_rest(&q0));
    let (mut states, mut sd_states) = ([a.clone()], [b.clone()]);
    for n in 0..100 {
        let t = n as f64 * 0.01;
        env[0].update(t);
        let ball = [SpatialObstacle::ball(center.at(t), 0.08).unwrap()];
        let expected = *direct
            .step_among_solids(&mut a, &env[0].goal(), &ball, &radii)
            .unwrap();
        let report = planner.step(&env, &mut states).unwrap()[0];
        assert_same_state(&a, &states[0], n);
        assert_eq!(report.clearance, expected.clearance);
        assert_eq!(report.end_effector_clearance, expected.ee_clearance);
        let expected = *sd_direct
            .step_among_solids(&mut b, &env[0].goal(), &ball, &radii)
            .unwrap();
        let report = sd.step(&env, &mut sd_states).unwrap()[0];
        assert_same_state(&b, &sd_states[0], n);
        assert_eq!(report.clearance, expected.clearance);
    }
}

fn right_arm() -> PlanarChain {
    PlanarChain::new(&[0.3; 4], Vec2::new(1.5, 0.3), Default::default()).unwrap()
}

#[test]
fn the_dual_arm_takes_one_environment_per_arm() {
    let (left_arm, right_arm) = (manip_models::thesis_8link(), right_arm());
    let make = || {
        let left = PseudoInversePlanner::new(&left_arm, PI, PseudoInverseOptions::default(), 0.01)
            .unwrap();
        let right =
            PseudoInversePlanner::new(&right_arm, PI, PseudoInverseOptions::default(), 0.01)
                .unwrap();
        DualArmPlanner::new([left, right], 2).unwrap()
    };
    let (mut direct, mut dual) = (make(), make());
    let starts = [
        PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0),
        PlannerState::at_rest(&[2.0, 2.5, 3.0, 3.5]),
    ];
    let (mut a, mut states) = (starts.clone(), starts);
    let goals = [Vec2::new(0.545, 0.94), Vec2::new(1.0, 0.9)];
    let extra = Vec2::new(0.865, 0.692);
    let env = [
        Environment::new(
            LinearMotion::fixed(goals[0]),
            vec![LinearMotion::fixed(extra)],
        ),
        Environment::new(LinearMotion::fixed(goals[1]), Vec::new()),
    ];
    assert_eq!((dual.arm_count(), dual.dof(0), dual.dof(1)), (2, 8, 4));
    for n in 0..200 {
        let expected = direct
            .step_among_points(&mut a, [&goals[0], &goals[1]], [&[extra], &[]])
            .unwrap();
        let reports = dual.step(&env, &mut states).unwrap();
        for k in 0..2 {
            assert_eq!(reports[k].goal_distance, expected[k].goal_distance);
            assert_eq!(reports[k].clearance, expected[k].clearance);
            assert_same_state(&a[k], &states[k], n);
        }
    }
    let before = allocations();
    for _ in 0..100 {
        dual.step(&env, &mut states).unwrap();
    }
    assert_eq!(
        allocations() - before,
        0,
        "dual-arm steps through the trait"
    );
}

#[test]
fn slices_of_the_wrong_length_are_refused() {
    let arm = manip_models::thesis_8link();
    let mut planner =
        PseudoInversePlanner::new(&arm, PI, PseudoInverseOptions::default(), 0.01).unwrap();
    let env = [planar_environment(), planar_environment()];
    let mut states = [PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0)];
    assert_eq!(
        planner.step(&env, &mut states).unwrap_err(),
        PlanningError::WrongLength {
            what: "environments",
            expected: 1,
            got: 2
        }
    );
    let mut none: [PlannerState; 0] = [];
    assert_eq!(
        planner.step(&env[..1], &mut none).unwrap_err(),
        PlanningError::WrongLength {
            what: "states",
            expected: 1,
            got: 0
        }
    );
    let bad = planner.with_link_radii(&[0.1; 3]).unwrap_err();
    assert!(matches!(
        bad,
        PlanningError::WrongLength {
            what: "link_radii",
            ..
        }
    ));
}

#[test]
fn balls_need_a_finite_radius_of_at_least_zero() {
    let goal = LinearMotion::fixed(Vec3::zeros());
    for radius in [-0.1, f64::NAN, f64::INFINITY] {
        let err = Environment::with_balls(goal, vec![(goal, radius)]).unwrap_err();
        assert!(err.to_string().contains("obstacle radius"), "{err}");
    }
}

#[test]
fn steps_through_the_trait_do_not_allocate() {
    let arm = manip_models::thesis_8link();
    let mut pi =
        PseudoInversePlanner::new(&arm, PI, PseudoInverseOptions::default(), 0.01).unwrap();
    let mut sd =
        SteepestDescentPlanner::new(&arm, SD, SteepestDescentOptions::default(), 0.01).unwrap();
    let mut env = [planar_environment()];
    let mut states = [PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0)];
    let mut sd_states = states.clone();
    let panda = manip_models::panda_chain();
    let mut spatial = PseudoInversePlanner::new(&panda, PI, PseudoInverseOptions::default(), 0.01)
        .unwrap()
        .with_link_radii(&[0.04; 7])
        .unwrap();
    let ball = (LinearMotion::fixed(Vec3::new(0.55, 0.0, 0.3)), 0.08);
    let spatial_env = [Environment::with_balls(
        LinearMotion::fixed(Vec3::new(0.45, -0.25, 0.35)),
        vec![ball],
    )
    .unwrap()];
    let mut spatial_states = [PlannerState::at_rest(&[
        0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8,
    ])];
    // The first spatial step makes the ball's solid.
    spatial.step(&spatial_env, &mut spatial_states).unwrap();
    let before = allocations();
    for n in 0..200_usize {
        env[0].update(n as f64 * 0.01);
        pi.step(&env, &mut states).unwrap();
        sd.step(&env, &mut sd_states).unwrap();
        spatial.step(&spatial_env, &mut spatial_states).unwrap();
    }
    assert_eq!(allocations() - before, 0);
}

#[test]
fn the_dual_arm_refuses_more_points_per_link_than_it_can_hold() {
    let (left_arm, right_arm) = (manip_models::thesis_8link(), right_arm());
    for points in [0, manip_planning::MAX_POINTS_PER_LINK + 1, usize::MAX / 4] {
        let left = PseudoInversePlanner::new(&left_arm, PI, PseudoInverseOptions::default(), 0.01)
            .unwrap();
        let right =
            PseudoInversePlanner::new(&right_arm, PI, PseudoInverseOptions::default(), 0.01)
                .unwrap();
        let err = DualArmPlanner::new([left, right], points).unwrap_err();
        assert!(
            matches!(
                err,
                PlanningError::InvalidSetting {
                    name: "points_per_link",
                    ..
                }
            ),
            "{err}"
        );
    }
    assert_eq!(
        manip_planning::obstacle_point_count(8, usize::MAX),
        usize::MAX
    );
}
