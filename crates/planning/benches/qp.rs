//! QP resolver benchmarks (`--features qp`). Ids are stable.
//!
//! - `planar8/qp_two_levels`: the thesis 8-link arm mid-run (limits-qp
//!   scenario), end-effector level + avoidance level, joint position and
//!   velocity limits, velocity dampers on the three nearest links; one whole
//!   planner step, active-set backend (the default).
//! - `panda/qp_two_levels`: the Panda reaching beside a ball, the same
//!   levels and limits; one whole planner step, active-set backend.
//! - `…/qp_two_levels_clarabel`: the same steps with the clarabel backend.
//! - `panda/qp_four_levels`: the Panda's kinematics, clearances, tasks and
//!   limits and one active-set solve of four levels: tip pose (6 rows),
//!   avoidance (3), posture (7), joint centring (7), under joint position and
//!   velocity limits and dampers on the three nearest links.
//! - `tree30/qp_three_levels`: `HierarchicalQp` alone at the scale of a
//!   30-coordinate tree: 120 inequality rows above three levels of 12, 12
//!   and 6 rows, bounds on every coordinate (seeded data, about a tenth of
//!   the rows active), warm-started as in a control loop;
//!   `tree30/qp_three_levels_cold` the same from a cold start.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{
    ArmModel, JointLimits, PlanarChain, Pose3, ProximityWorkspace, SpatialObstacle, Vec2, Vec3,
    compute_spatial_link_clearances,
};
use manip_planning::{
    AvoidanceTask, CollisionDampers, FrameTask, InverseMethod, JointCenteringTask, JointLimitRates,
    LimitRows, PlannerState, PostureTask, PseudoInverseGains, PseudoInverseOptions,
    PseudoInversePlanner, QpBackend, QpOptions, QpResolver, QpSettings, RateIntegration, Task,
    TaskResolver, TaskRows,
};
use nalgebra::{DMatrix, Rotation3, Translation3};

fn with_backend(backend: QpBackend) -> QpOptions {
    QpOptions {
        resolver: QpSettings {
            backend,
            ..QpSettings::default()
        },
        ..QpOptions::default()
    }
}

const BACKENDS: [(&str, QpBackend); 2] = [
    ("", QpBackend::ActiveSet),
    ("_clarabel", QpBackend::Clarabel),
];

const GAINS: PseudoInverseGains = PseudoInverseGains::THESIS_REFERENCE;

fn limited_8link() -> PlanarChain {
    let mut limits = vec![
        JointLimits {
            lower: -3.2,
            upper: 3.2,
            velocity: 1.0,
            effort: f64::INFINITY,
        };
        8
    ];
    limits[3].upper = 1.3;
    manip_models::thesis_8link().with_limits(&limits).unwrap()
}

fn planar8(c: &mut Criterion) {
    let arm = limited_8link();
    for (suffix, backend) in BACKENDS {
        let mut planner = PseudoInversePlanner::new(
            &arm,
            GAINS,
            PseudoInverseOptions {
                resolver: TaskResolver::Qp(with_backend(backend)),
                ..PseudoInverseOptions::default()
            },
            0.01,
        )
        .unwrap();
        let goal = Vec2::new(0.545, 0.94);
        let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
        let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
        for _ in 0..200 {
            planner
                .step_among_points(&mut state, &goal, &obstacles)
                .unwrap();
        }
        let mid = state.clone();
        c.bench_function(&format!("planar8/qp_two_levels{suffix}"), |b| {
            b.iter(|| {
                state.clone_from(&mid);
                planner
                    .step_among_points(&mut state, black_box(&goal), black_box(&obstacles))
                    .unwrap();
            });
        });
    }
}

fn panda(c: &mut Criterion) {
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..PseudoInverseOptions::default()
    };
    let gains = PseudoInverseGains {
        dta: 0.05,
        dug: 0.2,
        ..GAINS
    };
    let arm = manip_models::panda_chain();
    for (suffix, backend) in BACKENDS {
        let qp = QpOptions {
            influence_distance: 0.2,
            safety_distance: 0.02,
            ..with_backend(backend)
        };
        let options = PseudoInverseOptions {
            resolver: TaskResolver::Qp(qp),
            ..options.clone()
        };
        let mut planner = PseudoInversePlanner::new(&arm, gains, options, 0.01).unwrap();
        let ball = [SpatialObstacle::ball(Vec3::new(0.55, 0.0, 0.3), 0.08).unwrap()];
        let goal = Vec3::new(0.45, -0.25, 0.35);
        let mut state = PlannerState::at_rest(&[0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8]);
        for _ in 0..100 {
            planner
                .step_among_solids(&mut state, &goal, &ball, &[0.04; 7])
                .unwrap();
        }
        let mid = state.clone();
        c.bench_function(&format!("panda/qp_two_levels{suffix}"), |b| {
            b.iter(|| {
                state.clone_from(&mid);
                planner
                    .step_among_solids(&mut state, black_box(&goal), black_box(&ball), &[0.04; 7])
                    .unwrap();
            });
        });
    }
}

fn panda_four_levels(c: &mut Criterion) {
    let arm = manip_models::panda_chain();
    let n = arm.dof();
    let mut ws = arm.new_workspace();
    let q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7];
    let frame = FrameTask::pose(
        Pose3::from_parts(
            Translation3::new(0.45, 0.1, 0.4),
            Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.3),
        ),
        1.0,
        1.0,
    );
    let posture = PostureTask {
        reference: vec![0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8],
        gain: 0.5,
    };
    let centring = JointCenteringTask { gain: 0.2 };
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 0.5), 0.08).unwrap()];
    let radii = [0.05; 7];
    let mut proximity = ProximityWorkspace::new(7);
    let mut tasks = [
        TaskRows::new(6, n),
        TaskRows::new(3, n),
        TaskRows::new(n, n),
        TaskRows::new(n, n),
    ];
    let mut limits = LimitRows::new(n, 3);
    let rates = JointLimitRates {
        gain: 0.5,
        dt: 0.01,
        integration: RateIntegration::Euler,
    };
    let dampers = CollisionDampers {
        influence: 0.25,
        safety: 0.02,
        gain: 1.0,
    };
    let mut scratch = DMatrix::zeros(3, n);
    let mut resolver =
        QpResolver::new(n, &[6, 3, n, n], &limits.kinds, QpSettings::default()).unwrap();
    c.bench_function("panda/qp_four_levels", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            compute_spatial_link_clearances(&arm, &ws, &radii, &ball, &mut proximity);
            frame.write(&arm, &ws, &q, &mut tasks[0]);
            let avoid = AvoidanceTask {
                clearance: *proximity.nearest(0),
                vmax: 0.2,
                dta: 0.08,
                dug: 0.25,
            };
            avoid.write(&arm, &ws, &q, &mut tasks[1]);
            posture.write(&arm, &ws, &q, &mut tasks[2]);
            centring.write(&arm, &ws, &q, &mut tasks[3]);
            rates.write(&arm, &q, &mut limits);
            dampers.write(
                &arm,
                &ws,
                (0..3).map(|k| proximity.nearest(k)),
                &|_| Vec3::zeros(),
                &mut scratch,
                &mut limits,
            );
            black_box(resolver.solve(&tasks, &limits).unwrap()[0])
        });
    });
}

/// Seeded values in [−1, 1].
fn values(count: usize, seed: u64) -> Vec<f64> {
    let mut state = seed;
    (0..count)
        .map(|_| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
        .collect()
}

fn tree30(c: &mut Criterion) {
    use manip_planning::{HierarchicalQp, HqpLevel, HqpSettings};
    let n = 30;
    let rows = [12, 12, 6];
    let limits = DMatrix::from_row_slice(120, n, &values(120 * n, 1));
    // Rows at least as tight as the unconstrained optimum in some cases.
    let hi: Vec<f64> = values(120, 2).iter().map(|v| 0.6 + 0.5 * v).collect();
    let lo = vec![f64::NEG_INFINITY; 120];
    let tasks: Vec<(DMatrix<f64>, Vec<f64>)> = rows
        .iter()
        .enumerate()
        .map(|(k, &m)| {
            let a = DMatrix::from_row_slice(m, n, &values(m * n, 10 + k as u64));
            let b = values(m, 20 + k as u64).iter().map(|v| 3.0 * v).collect();
            (a, b)
        })
        .collect();
    let (x_lo, x_hi) = (vec![-0.4; n], vec![0.4; n]);
    let mut levels = vec![HqpLevel::inequalities(&limits, &lo, &hi)];
    levels.extend(tasks.iter().map(|(a, b)| HqpLevel::equalities(a, b)));
    let shapes = [(0, 120), (12, 0), (12, 0), (6, 0)];
    let mut hqp = HierarchicalQp::new(n, &shapes, HqpSettings::default()).unwrap();
    hqp.solve(&levels, Some((&x_lo, &x_hi))).unwrap();
    let active: Vec<usize> = hqp.report().levels.iter().map(|l| l.active).collect();
    assert!(
        active[1..].iter().all(|&a| a > 0),
        "active constraints per level: {active:?}"
    );
    eprintln!("tree30: active constraints per level {active:?}");
    c.bench_function("tree30/qp_three_levels", |b| {
        b.iter(|| black_box(hqp.solve(black_box(&levels), Some((&x_lo, &x_hi))).unwrap()[0]));
    });
    c.bench_function("tree30/qp_three_levels_cold", |b| {
        b.iter(|| {
            hqp.reset_warm_start();
            black_box(hqp.solve(black_box(&levels), Some((&x_lo, &x_hi))).unwrap()[0])
        });
    });
}

criterion_group!(benches, planar8, panda, panda_four_levels, tree30);
criterion_main!(benches);
