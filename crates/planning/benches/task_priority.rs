//! Task-priority benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar8/thesis_step_corrected`, `planar8/thesis_step_code`: one full
//!   three-task thesis step (advance, kinematics, clearances, tasks, resolve)
//!   on the 8-link arm, from a mid-run state of the reference scenario.
//! - `planar8/two_tasks_closed`: the resolver alone, two 2-row tasks on 8
//!   coordinates, closed-form inverse.
//! - `panda/two_tasks_adaptive`: Panda, kinematics + 6-row tip frame task +
//!   3-row avoidance task at the closest point to a ball, adaptive inverse.
//!
//! - `dual_panda/tree_step`: one tree-planner step of the dual Panda
//!   crossing its hands (`dual-panda-cross`), at a state where its own link
//!   pairs are in reach: kinematics, the 93 link pairs, the two hands' task,
//!   two avoidance rows, the resolve and the speed scaling.
//!
//! Each timed step first restores its start state (a few 16-byte moves; see
//! `support/saved_state.rs`).
#![allow(missing_docs)]

mod support {
    pub mod saved_state;
}

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{
    ArmModel, PlanarChain, Pose3, ProximityWorkspace, SpatialObstacle, Vec2, Vec3,
    compute_spatial_link_clearances,
};
use manip_planning::{
    AvoidanceTask, FrameTask, InverseMethod, NullSpaceUpdate, PlannerState, Preset,
    PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner, Task, TaskPriority,
    TaskPrioritySettings, TaskRows,
};
use nalgebra::{Rotation3, Translation3};
use support::saved_state::SavedState;

const GAINS: PseudoInverseGains = PseudoInverseGains::THESIS_REFERENCE;

fn mid_run(arm: &PlanarChain, preset: Preset) -> (PseudoInversePlanner<'_>, PlannerState) {
    let mut planner =
        PseudoInversePlanner::new(arm, GAINS, PseudoInverseOptions::preset(preset), 0.01).unwrap();
    let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    for _ in 0..150 {
        planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
    }
    (planner, state)
}

fn planar8(c: &mut Criterion) {
    let arm = manip_models::thesis_8link();
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    for (id, preset) in [
        ("planar8/thesis_step_corrected", Preset::Corrected),
        ("planar8/thesis_step_code", Preset::ThesisCode),
    ] {
        let (mut planner, mut state) = mid_run(&arm, preset);
        let saved = SavedState::<8>::of(&state);
        c.bench_function(id, |b| {
            b.iter(|| {
                saved.restore(&mut state);
                black_box(
                    planner
                        .step_among_points(&mut state, black_box(&goal), black_box(&obstacles))
                        .unwrap()
                        .goal_distance,
                )
            });
        });
    }
    let (planner, _) = mid_run(&arm, Preset::Corrected);
    let tasks = [planner.task(0).clone(), planner.task(1).clone()];
    let settings = TaskPrioritySettings {
        null_update: NullSpaceUpdate::Eq,
        inverse: InverseMethod::THESIS,
        ..Default::default()
    };
    let mut solver = TaskPriority::new(8, &[2, 2], settings).unwrap();
    c.bench_function("planar8/two_tasks_closed", |b| {
        b.iter(|| black_box(solver.solve(black_box(&tasks))[0]));
    });
}

fn panda(c: &mut Criterion) {
    let arm = manip_models::panda_chain();
    let mut ws = arm.new_workspace();
    let q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7];
    let target = Pose3::from_parts(
        Translation3::new(0.45, 0.1, 0.4),
        Rotation3::from_euler_angles(std::f64::consts::PI, 0.0, 0.3),
    );
    let frame = FrameTask::pose(target, 1.0, 1.0);
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 0.5), 0.08).unwrap()];
    let radii = [0.05; 7];
    let mut proximity = ProximityWorkspace::new(7);
    let mut tasks = [TaskRows::new(6, 7), TaskRows::new(3, 7)];
    let settings = TaskPrioritySettings {
        null_update: NullSpaceUpdate::Eq,
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        ..Default::default()
    };
    let mut solver = TaskPriority::new(7, &[6, 3], settings).unwrap();
    c.bench_function("panda/two_tasks_adaptive", |b| {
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
            black_box(solver.solve(&tasks)[0])
        });
    });
}

fn dual_panda_tree(c: &mut Criterion) {
    use manip_planning::{Environment, LinearMotion, Planner, TreePlanner};
    let arm = manip_kinematics::TreeArm::new(
        manip_models::dual_panda_tree(),
        &["left_panda_link8", "right_panda_link8"],
    )
    .unwrap();
    let mut planner = TreePlanner::new(
        &arm,
        PseudoInverseGains::THESIS_REFERENCE,
        PseudoInverseOptions::default(),
        0.01,
    )
    .unwrap()
    .with_link_radius(0.05)
    .unwrap()
    .with_self_influence(0.15)
    .unwrap();
    let left = LinearMotion::fixed(Vec3::new(0.55, -0.2, 0.85));
    let right = LinearMotion::fixed(Vec3::new(0.55, 0.2, 0.55));
    let env = [Environment::new(left, vec![]).with_more_goals(vec![right])];
    let arm_q = [0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
    let q0: Vec<f64> = std::iter::once(0.0).chain(arm_q).chain(arm_q).collect();
    let mut states = [PlannerState::at_rest(&q0)];
    // 1.5 s in: the hands are passing each other.
    for _ in 0..150 {
        planner.step(&env, &mut states).unwrap();
    }
    assert!(planner.report().nearest_pair.is_some());
    let saved = states[0].clone();
    c.bench_function("dual_panda/tree_step", |b| {
        b.iter(|| {
            let state = &mut states[0];
            state.q.copy_from_slice(&saved.q);
            state.dq.copy_from_slice(&saved.dq);
            state.ddq.copy_from_slice(&saved.ddq);
            black_box(planner.step(&env, &mut states).unwrap());
        });
    });
}

criterion_group!(benches, planar8, panda, dual_panda_tree);
criterion_main!(benches);
