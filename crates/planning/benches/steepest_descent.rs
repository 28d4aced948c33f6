//! Steepest-descent benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar8/thesis_step`: one full step of variant (6) (filter, schedule,
//!   all links) on the 8-link arm, from a mid-run state of the reference
//!   scenario: advance, kinematics, clearances, gradient, filter.
//! - `panda/step`: the same on the Panda with a ball obstacle and capsule links.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{SpatialObstacle, Vec2, Vec3};
use manip_planning::{
    PlannerState, SteepestDescentGains, SteepestDescentOptions, SteepestDescentPlanner,
};

const GAINS: SteepestDescentGains = SteepestDescentGains::THESIS_REFERENCE;

fn restore(state: &mut PlannerState, from: &PlannerState) {
    state.q.copy_from_slice(&from.q);
    state.dq.copy_from_slice(&from.dq);
    state.ddq.copy_from_slice(&from.ddq);
    state.raw_rate.copy_from_slice(&from.raw_rate);
}

fn planar8(c: &mut Criterion) {
    let mut planner = SteepestDescentPlanner::new(
        manip_models::thesis_8link(),
        GAINS,
        SteepestDescentOptions::default(),
        0.01,
    )
    .unwrap();
    let mut saved = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    for _ in 0..150 {
        planner.step(&mut saved, &goal, &obstacles).unwrap();
    }
    let mut state = saved.clone();
    c.bench_function("planar8/thesis_step", |b| {
        b.iter(|| {
            restore(&mut state, &saved);
            black_box(
                planner
                    .step(&mut state, black_box(&goal), black_box(&obstacles))
                    .unwrap()
                    .goal_distance,
            )
        });
    });
}

fn panda(c: &mut Criterion) {
    let mut planner = SteepestDescentPlanner::new(
        manip_models::panda(),
        GAINS,
        SteepestDescentOptions::default(),
        0.01,
    )
    .unwrap();
    let saved = PlannerState::at_rest(&[0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7]);
    let mut state = saved.clone();
    let goal = Vec3::new(0.45, 0.1, 0.4);
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 0.5), 0.08).unwrap()];
    let radii = [0.05; 7];
    c.bench_function("panda/step", |b| {
        b.iter(|| {
            restore(&mut state, &saved);
            black_box(
                planner
                    .step(&mut state, black_box(&goal), &ball, &radii)
                    .unwrap()
                    .goal_distance,
            )
        });
    });
}

criterion_group!(benches, planar8, panda);
criterion_main!(benches);
