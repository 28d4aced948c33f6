//! IK front-end benchmarks (`--features qp`). Ids are stable.
//!
//! - `panda/ik_step`: one [`Ik::step`] of the Panda mid-way to a pose
//!   target past a ball: the tip pose task, the position, speed and
//!   acceleration limits, distance constraints on the nearest links to the
//!   ball (self-collision off, as in the hand-wired step); the default
//!   (hierarchical QP) resolver.
//! - `panda/ik_step_hand_wired`: the same step wired by hand from the
//!   lower-level pieces (kinematics, clearances, frame task, limit rows,
//!   dampers, QP resolver) as the front end replaces it.
//! - `panda/ik_step_task_priority`: the front-end step with the
//!   task-priority resolver (SNS limits).
//! - `panda/ik_step_self_collision`: the front-end step (QP) of the Panda
//!   folding its tip towards its shoulder, with self-collision distance
//!   constraints from its collision capsules (the tree query within 10 cm).
//! - `panda/ik_solve_pose`: one converged pose solve (1e-5 m, 1e-4 rad) from
//!   the middle of the joint ranges, cycling through 64 reachable targets.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::nalgebra::{DMatrix, Rotation3, Translation3};
use manip_kinematics::{
    ArmModel, Pose3, ProximityWorkspace, SpatialObstacle, Vec3, compute_spatial_link_clearances,
};
use manip_planning::{
    CollisionDampers, FrameTask, Ik, IkResolver, IkSettings, IkTask, JointLimitRates, LimitRows,
    PoseIk, PoseIkOptions, QpResolver, QpSettings, RateIntegration, Task, TaskRows,
};

const START: [f64; 7] = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
const DT: f64 = 0.01;

fn target() -> Pose3 {
    Pose3::from_parts(
        Translation3::new(0.5, -0.2, 0.3),
        Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.0),
    )
}

fn ball() -> SpatialObstacle {
    SpatialObstacle::ball(Vec3::new(0.35, -0.25, 0.45), 0.06).unwrap()
}

fn front_end(c: &mut Criterion) {
    for (id, resolver) in [
        ("panda/ik_step", IkResolver::Qp),
        ("panda/ik_step_task_priority", IkResolver::TaskPriority),
    ] {
        let robot = manip_models::panda();
        let mut ik = Ik::new(&robot)
            .unwrap()
            .with_settings(IkSettings {
                resolver,
                self_collision: false,
                ..IkSettings::default()
            })
            .unwrap();
        ik.add_task(0, IkTask::pose("tip", target())).unwrap();
        ik.add_obstacle("ball", ball()).unwrap();
        let mut ws = robot.new_workspace();
        let mut q = START.to_vec();
        for _ in 0..40 {
            ik.step(&mut ws, &q, DT).unwrap();
            ik.integrate(&mut q, DT).unwrap();
        }
        c.bench_function(id, |b| {
            b.iter(|| black_box(ik.step(&mut ws, black_box(&q), DT).unwrap()));
        });
    }
}

fn self_collision(c: &mut Criterion) {
    let robot = manip_models::panda();
    let mut ik = Ik::new(&robot).unwrap();
    ik.add_task(0, IkTask::position("tip", Vec3::new(0.15, 0.0, 0.2)))
        .unwrap();
    let mut ws = robot.new_workspace();
    let mut q = START.to_vec();
    // On until a self pair is within the influence distance.
    for _ in 0..400 {
        let report = ik.step(&mut ws, &q, DT).unwrap();
        if report.self_clearance < 0.05 {
            break;
        }
        ik.integrate(&mut q, DT).unwrap();
    }
    c.bench_function("panda/ik_step_self_collision", |b| {
        b.iter(|| black_box(ik.step(&mut ws, black_box(&q), DT).unwrap()));
    });
}

fn hand_wired(c: &mut Criterion) {
    let robot = manip_models::panda();
    let arm = robot.chain().clone();
    let n = arm.dof();
    let mut ws = arm.new_workspace();
    let ball = [ball()];
    let radii = robot.link_radii().to_vec();
    let task = FrameTask::pose(target(), 1.0 / DT, 1.0 / DT);
    let mut proximity = ProximityWorkspace::new(n);
    let mut tasks = [TaskRows::new(6, n)];
    let mut limits = LimitRows::new(n, 4);
    let rates = JointLimitRates {
        gain: 1.0,
        dt: DT,
        integration: RateIntegration::Euler,
    };
    let dampers = CollisionDampers {
        influence: 0.1,
        safety: 0.01,
        gain: 0.1,
    };
    let mut scratch = DMatrix::zeros(3, n);
    let mut resolver = QpResolver::new(n, &[6], &limits.kinds, QpSettings::default()).unwrap();
    let mut q = START.to_vec();
    let mut step = |q: &[f64]| -> Vec<f64> {
        arm.update(&mut ws, q).unwrap();
        compute_spatial_link_clearances(&arm, &ws, &radii, &ball, &mut proximity);
        task.write(&arm, &ws, q, &mut tasks[0]);
        rates.write(&arm, q, &mut limits);
        dampers.write(
            &arm,
            &ws,
            (0..4).map(|k| proximity.nearest(k)),
            &|_| Vec3::zeros(),
            &mut scratch,
            &mut limits,
        );
        resolver.solve(&tasks, &limits).unwrap().to_vec()
    };
    for _ in 0..40 {
        let v = step(&q);
        for (x, r) in q.iter_mut().zip(&v) {
            *x += DT * r;
        }
    }
    c.bench_function("panda/ik_step_hand_wired", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            compute_spatial_link_clearances(&arm, &ws, &radii, &ball, &mut proximity);
            task.write(&arm, &ws, &q, &mut tasks[0]);
            rates.write(&arm, &q, &mut limits);
            dampers.write(
                &arm,
                &ws,
                (0..4).map(|k| proximity.nearest(k)),
                &|_| Vec3::zeros(),
                &mut scratch,
                &mut limits,
            );
            black_box(resolver.solve(&tasks, &limits).unwrap()[0])
        });
    });
}

fn solve_pose(c: &mut Criterion) {
    let robot = manip_models::panda();
    let tip = robot.frame("tip").unwrap();
    let mut ws = robot.new_workspace();
    let mut state = 7u64;
    let targets: Vec<Pose3> = (0..64)
        .map(|_| {
            let q: Vec<f64> = robot
                .joint_limits()
                .iter()
                .map(|l| {
                    state = state
                        .wrapping_mul(6_364_136_223_846_793_005)
                        .wrapping_add(1_442_695_040_888_963_407);
                    l.lower + (l.upper - l.lower) * ((state >> 11) as f64 / (1u64 << 53) as f64)
                })
                .collect();
            robot.update(&mut ws, &q).unwrap();
            robot.frame_placement(&ws, tip)
        })
        .collect();
    let options = PoseIkOptions {
        position_tolerance: 1e-5,
        orientation_tolerance: 1e-4,
        ..PoseIkOptions::default()
    };
    let start = robot.neutral();
    let mut solver = PoseIk::new(robot.chain());
    let mut k = 0;
    c.bench_function("panda/ik_solve_pose", |b| {
        b.iter(|| {
            k = (k + 1) % targets.len();
            let report = solver
                .solve(robot.chain(), tip, &targets[k], &start, &options)
                .unwrap();
            black_box(report.success)
        });
    });
}

criterion_group!(benches, front_end, self_collision, hand_wired, solve_pose);
criterion_main!(benches);
