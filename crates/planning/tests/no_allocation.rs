//! The planner step and the resolver allocate nothing once made.
use manip_testdata::{CountingAllocator, allocations};

use manip_kinematics::{
    ArmModel, Pose3, ProximityWorkspace, SpatialObstacle, Vec2, Vec3,
    compute_spatial_link_clearances,
};
use manip_planning::{
    AvoidanceTask, DualArmPlanner, FrameTask, InverseMethod, JointCenteringTask, NullSpaceUpdate,
    PlannerState, PostureTask, Preset, PseudoInverseGains, PseudoInverseOptions,
    PseudoInversePlanner, Task, TaskPriority, TaskPrioritySettings, TaskRows,
};
use nalgebra::{Rotation3, Translation3};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

const GAINS: PseudoInverseGains = PseudoInverseGains::THESIS_REFERENCE;

#[test]
fn planner_steps_do_not_allocate() {
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    let inverses = [
        InverseMethod::THESIS,
        InverseMethod::Svd {
            rtol: 1e-12,
            atol: 1e-6,
        },
        InverseMethod::Damped { damping: 0.05 },
        InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
    ];
    for preset in [Preset::Corrected, Preset::ThesisCode] {
        for inverse in inverses {
            let options = PseudoInverseOptions {
                inverse,
                ..PseudoInverseOptions::preset(preset)
            };
            let arm = manip_models::thesis_8link();
            let mut planner = PseudoInversePlanner::new(&arm, GAINS, options, 0.01).unwrap();
            let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
            let before = allocations();
            for _ in 0..300 {
                planner
                    .step_among_points(&mut state, &goal, &obstacles)
                    .unwrap();
            }
            assert_eq!(
                allocations() - before,
                0,
                "{preset:?} {inverse:?} allocated"
            );
        }
    }
}

#[test]
fn dual_arm_steps_do_not_allocate_after_the_first() {
    let left_arm = manip_models::thesis_8link();
    let left =
        PseudoInversePlanner::new(&left_arm, GAINS, PseudoInverseOptions::default(), 0.01).unwrap();
    let right_arm =
        manip_kinematics::PlanarChain::new(&[0.3; 4], Vec2::new(1.5, 0.3), Default::default())
            .unwrap();
    let right = PseudoInversePlanner::new(&right_arm, GAINS, PseudoInverseOptions::default(), 0.01)
        .unwrap();
    let mut dual = DualArmPlanner::new([left, right], 2).unwrap();
    let mut states = [
        PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0),
        PlannerState::at_rest(&[2.2, 2.6, 2.9, -2.9]),
    ];
    let goals = [Vec2::new(0.545, 0.94), Vec2::new(1.0, 0.9)];
    let extra = [Vec2::new(0.865, 0.692)];
    dual.step_among_points(&mut states, [&goals[0], &goals[1]], [&extra, &[]])
        .unwrap();
    let before = allocations();
    for _ in 0..100 {
        dual.step_among_points(&mut states, [&goals[0], &goals[1]], [&extra, &[]])
            .unwrap();
    }
    assert_eq!(allocations() - before, 0);
}

#[test]
fn spatial_tasks_and_resolver_do_not_allocate() {
    let arm = manip_models::panda_chain();
    let mut ws = arm.new_workspace();
    let target = Pose3::from_parts(
        Translation3::new(0.45, 0.1, 0.4),
        Rotation3::from_euler_angles(3.1, 0.0, 0.3),
    );
    let frame = FrameTask::pose(target, 1.0, 1.0);
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 0.9), 0.08).unwrap()];
    let mut proximity = ProximityWorkspace::new(7);
    let posture = PostureTask {
        reference: vec![0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8],
        gain: 0.5,
    };
    let centring = JointCenteringTask { gain: 0.2 };
    let mut tasks = [
        TaskRows::new(6, 7),
        TaskRows::new(3, 7),
        TaskRows::new(7, 7),
        TaskRows::new(7, 7),
    ];
    for update in [NullSpaceUpdate::Eq, NullSpaceUpdate::Code] {
        let settings = TaskPrioritySettings {
            null_update: update,
            inverse: InverseMethod::Adaptive {
                max_damping: 0.05,
                threshold: 0.05,
            },
            ..Default::default()
        };
        let mut solver = TaskPriority::new(7, &[6, 3, 7, 7], settings).unwrap();
        let mut q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7];
        let before = allocations();
        for _ in 0..100 {
            arm.update(&mut ws, &q).unwrap();
            compute_spatial_link_clearances(&arm, &ws, &[0.05; 7], &ball, &mut proximity);
            frame.write(&arm, &ws, &q, &mut tasks[0]);
            AvoidanceTask {
                clearance: *proximity.nearest(0),
                vmax: 0.2,
                dta: 0.08,
                dug: 0.25,
            }
            .write(&arm, &ws, &q, &mut tasks[1]);
            posture.write(&arm, &ws, &q, &mut tasks[2]);
            centring.write(&arm, &ws, &q, &mut tasks[3]);
            let qdot = solver.solve(&tasks);
            for (qi, v) in q.iter_mut().zip(qdot) {
                *qi += 0.01 * v;
            }
        }
        assert_eq!(allocations() - before, 0, "{update:?}");
    }
}

#[test]
fn steepest_descent_steps_do_not_allocate() {
    use Fig213Variant::{V1, V2, V3, V4, V5, V6};
    use manip_planning::{
        Fig213Variant, ObstaclePotential, SteepestDescentGains, SteepestDescentOptions,
        SteepestDescentPlanner,
    };
    let gains = SteepestDescentGains::THESIS_REFERENCE;
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    // Every variant and potential, on arms of both angle conventions.
    let absolute = manip_models::thesis_8link();
    let relative = manip_kinematics::PlanarChain::new(
        absolute.link_lengths(),
        Vec2::zeros(),
        manip_kinematics::AngleConvention::Relative,
    )
    .unwrap();
    for arm in [&absolute, &relative] {
        for variant in [V1, V2, V3, V4, V5, V6] {
            for potential in [ObstaclePotential::Code, ObstaclePotential::Inverse] {
                let options = SteepestDescentOptions {
                    obstacle_potential: potential,
                    ..SteepestDescentOptions::variant(variant)
                };
                let mut planner = SteepestDescentPlanner::new(arm, gains, options, 0.01).unwrap();
                let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
                let before = allocations();
                for _ in 0..300 {
                    planner
                        .step_among_points(&mut state, &goal, &obstacles)
                        .unwrap();
                }
                let made = allocations() - before;
                let convention = arm.angle_convention();
                assert_eq!(made, 0, "{convention:?} {variant:?} {potential:?}");
            }
        }
    }
    let spatial_arm = manip_models::panda_chain();
    let mut spatial =
        SteepestDescentPlanner::new(&spatial_arm, gains, SteepestDescentOptions::default(), 0.01)
            .unwrap();
    let mut state = PlannerState::at_rest(&[0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7]);
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 1.2), 0.08).unwrap()];
    let before = allocations();
    for _ in 0..100 {
        spatial
            .step_among_solids(&mut state, &Vec3::new(0.45, 0.1, 0.4), &ball, &[0.05; 7])
            .unwrap();
    }
    assert_eq!(allocations() - before, 0, "spatial");
}

#[test]
fn spatial_pseudo_inverse_steps_do_not_allocate() {
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..PseudoInverseOptions::preset(Preset::Corrected)
    };
    let gains = PseudoInverseGains {
        dta: 0.05,
        dug: 0.2,
        ..GAINS
    };
    let arm = manip_models::panda_chain();
    let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
    let ball = SpatialObstacle::ball(Vec3::new(0.55, 0.0, 0.3), 0.08).unwrap();
    let radii = [0.04; 7];
    let goal = Vec3::new(0.45, -0.25, 0.35);
    let mut state = PlannerState::at_rest(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
    planner
        .step_among_solids(&mut state, &goal, std::slice::from_ref(&ball), &radii)
        .unwrap();
    let before = allocations();
    for _ in 0..200 {
        planner
            .step_among_solids(&mut state, &goal, std::slice::from_ref(&ball), &radii)
            .unwrap();
    }
    assert_eq!(allocations() - before, 0);
    let report = planner.report();
    assert_eq!(report.task_count, 3);
    assert!(report.clearance > 0.0 && report.ee_clearance > 0.0);
}

/// What a QP planner step allocates after warm-up: nothing with the
/// active-set backend; with clarabel, our side nothing and clarabel's
/// `solve` once per QP (2 per step of two levels, documented in
/// docs/qp.md). A change in either count shows up here.
#[cfg(feature = "qp")]
#[test]
fn qp_planner_steps_allocate_once_per_level() {
    for (backend, expected) in BACKENDS {
        assert_eq!(
            planar_qp_step_allocations(backend),
            vec![expected; 100],
            "{backend:?}"
        );
    }
}

/// `(backend, allocations per two-level QP step)`.
#[cfg(feature = "qp")]
const BACKENDS: [(manip_planning::QpBackend, usize); 2] = [
    (manip_planning::QpBackend::ActiveSet, 0),
    (manip_planning::QpBackend::Clarabel, 2),
];

#[cfg(feature = "qp")]
fn planar_qp_step_allocations(backend: manip_planning::QpBackend) -> Vec<usize> {
    use manip_planning::{QpOptions, QpSettings, TaskResolver};
    let arm = manip_models::thesis_8link();
    let qp = QpOptions {
        resolver: QpSettings {
            backend,
            ..QpSettings::default()
        },
        ..QpOptions::default()
    };
    let mut planner = PseudoInversePlanner::new(
        &arm,
        GAINS,
        PseudoInverseOptions {
            resolver: TaskResolver::Qp(qp),
            ..PseudoInverseOptions::default()
        },
        0.01,
    )
    .unwrap();
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    for _ in 0..10 {
        planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
    }
    allocations_per_call(0, 100, || {
        planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
    })
}

/// The allocations of each of `steps` calls of `step` after `warm_up` calls.
fn allocations_per_call(warm_up: usize, steps: usize, mut step: impl FnMut()) -> Vec<usize> {
    for _ in 0..warm_up {
        step();
    }
    (0..steps)
        .map(|_| {
            let before = allocations();
            step();
            allocations() - before
        })
        .collect()
}

/// What every form of the QP resolver allocates per solve: clarabel's
/// `solve` allocates exactly once per QP it runs (the levels, the
/// minimum-norm QP, the relaxation and the attempt that found the limits in
/// conflict); our side nothing.
#[cfg(feature = "qp")]
#[test]
fn qp_solves_allocate_once_per_qp_they_run() {
    use manip_planning::{LimitRows, QpBackend, QpResolver, QpSettings};
    let n = 7;
    let mut first = TaskRows::new(3, n);
    let mut second = TaskRows::new(2, n);
    for (k, v) in first.jacobian.iter_mut().enumerate() {
        *v = ((k * 7 % 11) as f64 - 5.0) / 5.0;
    }
    for (k, v) in second.jacobian.iter_mut().enumerate() {
        *v = ((k * 5 % 13) as f64 - 6.0) / 6.0;
    }
    first.rate.fill(0.3);
    second.rate.fill(-0.2);
    let tasks = [first, second];
    let mut limits = LimitRows::new(n, 0);
    let (upper, lower) = (0..n, n..2 * n);
    for r in upper {
        limits.g[(r, r)] = 1.0;
        limits.h[r] = 1.0;
    }
    for r in lower {
        limits.g[(r, r - n)] = -1.0;
        limits.h[r] = 1.0;
    }
    let conflicting = {
        let mut l = limits.clone();
        // Joint 0 at most −0.5 and at least 0.5: no rate keeps both.
        l.h[0] = -0.5;
        l.h[n] = -0.5;
        l
    };
    let rows = [3, 2];
    for backend in [QpBackend::ActiveSet, QpBackend::Clarabel] {
        // clarabel allocates once per QP it runs; the active-set backend never.
        let per_qp = usize::from(backend == QpBackend::Clarabel);
        let plain = QpSettings {
            backend,
            ..QpSettings::default()
        };
        let minimum_norm = QpSettings {
            minimum_norm: true,
            ..plain
        };
        for (what, settings, limits, qps) in [
            ("two levels", plain, &limits, 2),
            ("two levels and the minimum norm", minimum_norm, &limits, 3),
            // The first level finds the limits infeasible, the relaxation finds
            // the least violation, then both levels run on the relaxed limits.
            ("two levels after a relaxation", plain, &conflicting, 4),
        ] {
            let mut resolver = QpResolver::new(n, &rows, &limits.kinds, settings).unwrap();
            let counts = allocations_per_call(3, 20, || {
                resolver.solve(&tasks, limits).unwrap();
            });
            assert!(
                counts.iter().all(|&c| c == qps * per_qp),
                "{backend:?}, {what}: {counts:?}"
            );
        }
        let mut weighted =
            QpResolver::weighted(n, &rows, &[1.0, 0.1], &limits.kinds, plain).unwrap();
        let counts = allocations_per_call(3, 20, || {
            weighted.solve(&tasks, &limits).unwrap();
        });
        assert!(
            counts.iter().all(|&c| c == per_qp),
            "{backend:?}, weighted: {counts:?}"
        );
    }
}

#[test]
fn pseudo_inverse_steps_on_a_relative_angle_arm_do_not_allocate() {
    let absolute = manip_models::thesis_8link();
    let arm = manip_kinematics::PlanarChain::new(
        absolute.link_lengths(),
        Vec2::zeros(),
        manip_kinematics::AngleConvention::Relative,
    )
    .unwrap();
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    for preset in [Preset::Corrected, Preset::ThesisCode] {
        let mut planner =
            PseudoInversePlanner::new(&arm, GAINS, PseudoInverseOptions::preset(preset), 0.01)
                .unwrap();
        let mut state =
            PlannerState::at_rest(&[1.82, -0.394, -0.395, -0.394, -0.395, -0.394, -0.395, -0.394]);
        let counts = allocations_per_call(1, 300, || {
            planner
                .step_among_points(&mut state, &goal, &obstacles)
                .unwrap();
        });
        assert!(counts.iter().all(|&c| c == 0), "{preset:?}");
    }
}

/// The Panda's QP planner step: as on the planar arm.
#[cfg(feature = "qp")]
#[test]
fn panda_qp_planner_steps_allocate_once_per_level() {
    for (backend, expected) in BACKENDS {
        assert_eq!(
            panda_qp_step_allocations(backend),
            vec![expected; 100],
            "{backend:?}"
        );
    }
}

#[cfg(feature = "qp")]
fn panda_qp_step_allocations(backend: manip_planning::QpBackend) -> Vec<usize> {
    use manip_planning::{QpOptions, QpSettings, TaskResolver};
    let arm = manip_models::panda_chain();
    let qp = QpOptions {
        resolver: QpSettings {
            backend,
            ..QpSettings::default()
        },
        ..QpOptions::default()
    };
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        resolver: TaskResolver::Qp(qp),
        ..PseudoInverseOptions::default()
    };
    let gains = PseudoInverseGains {
        dta: 0.05,
        dug: 0.2,
        ..GAINS
    };
    let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
    let ball = [SpatialObstacle::ball(Vec3::new(0.55, 0.0, 0.3), 0.08).unwrap()];
    let goal = Vec3::new(0.45, -0.25, 0.35);
    let mut state = PlannerState::at_rest(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
    allocations_per_call(5, 100, || {
        planner
            .step_among_solids(&mut state, &goal, &ball, &[0.04; 7])
            .unwrap();
    })
}

/// Self-collision pairs and solid obstacles (a box on a table) cost no
/// allocation per step, in the pseudo-inverse and steepest-descent planners.
#[test]
fn self_collision_steps_do_not_allocate() {
    use manip_planning::{
        Environment, LinearMotion, Planner, SelfCollision, SteepestDescentGains,
        SteepestDescentOptions, SteepestDescentPlanner,
    };
    let robot = manip_models::panda();
    let chain = robot.chain();
    let model = robot.collision().unwrap().clone();
    let table = SpatialObstacle::half_space(Vec3::new(0.0, 0.0, 0.05), Vec3::z()).unwrap();
    let block = SpatialObstacle::cuboid(
        &Pose3::translation(0.45, 0.1, 0.2),
        Vec3::new(0.05, 0.05, 0.15),
    )
    .unwrap();
    let moving = LinearMotion {
        position: Vec3::new(0.45, 0.1, 0.2),
        velocity: Vec3::new(0.0, 0.02, 0.0),
    };
    let mut env = [Environment::with_solids(
        LinearMotion::fixed(Vec3::new(-0.4, 0.0, 0.3)),
        vec![
            (LinearMotion::fixed(Vec3::new(0.0, 0.0, 0.05)), table),
            (moving, block),
        ],
    )];
    let gains = PseudoInverseGains {
        dta: 0.05,
        dug: 0.2,
        ..GAINS
    };
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..PseudoInverseOptions::preset(Preset::Corrected)
    };
    let pi = PseudoInversePlanner::new(chain, gains, options, 0.01)
        .and_then(|p| p.with_self_collision(SelfCollision::new(chain, model.clone(), 0.2)?))
        .unwrap();
    let sd_gains = SteepestDescentGains {
        k1: 1.0,
        k2: 0.01,
        d1: 0.05,
        d2: 0.3,
        a: 10.0,
    };
    let sd = SteepestDescentPlanner::new(chain, sd_gains, SteepestDescentOptions::default(), 0.01)
        .unwrap()
        .with_self_collision(SelfCollision::new(chain, model, 0.2).unwrap());
    let planners: [Box<dyn Planner<3> + '_>; 2] = [Box::new(pi), Box::new(sd)];
    for mut planner in planners {
        let mut states = [PlannerState::at_rest(&[
            0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8,
        ])];
        let mut n = 0;
        let per_step = allocations_per_call(5, 300, || {
            env[0].update(f64::from(n) * 0.01);
            planner.step(&env, &mut states).unwrap();
            n += 1;
        });
        assert_eq!(per_step, vec![0; 300]);
    }
}

/// The tree planner's step, with an obstacle and its own pairs in reach.
#[test]
fn tree_planner_steps_do_not_allocate() {
    use manip_planning::{Environment, LinearMotion, Planner, TreePlanner};
    let arm = manip_kinematics::TreeArm::new(
        manip_models::dual_panda_tree(),
        &["left_panda_link8", "right_panda_link8"],
    )
    .unwrap();
    let mut planner = TreePlanner::new(&arm, GAINS, PseudoInverseOptions::default(), 0.01)
        .unwrap()
        .with_link_radius(0.05)
        .unwrap()
        .with_self_influence(0.15)
        .unwrap();
    let ball = (LinearMotion::fixed(Vec3::new(0.5, 0.0, 1.0)), 0.1);
    let env =
        [
            Environment::with_balls(LinearMotion::fixed(Vec3::new(0.55, -0.2, 0.8)), vec![ball])
                .unwrap()
                .with_more_goals(vec![LinearMotion::fixed(Vec3::new(0.55, 0.2, 0.5))]),
        ];
    let mut q = vec![0.0; 15];
    q[4] = -2.0;
    q[11] = -2.0;
    let mut states = [PlannerState::at_rest(&q)];
    planner.step(&env, &mut states).unwrap();
    let before = allocations();
    for _ in 0..300 {
        planner.step(&env, &mut states).unwrap();
    }
    assert_eq!(allocations() - before, 0);
}
