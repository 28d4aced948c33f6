//! Steepest-descent benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar8/thesis_step`: one full step of variant (6) (filter, schedule,
//!   all links) on the 8-link arm, from a mid-run state of the reference
//!   scenario: advance, kinematics, clearances, gradient, filter.
//! - `panda/step`: the same on the Panda with a ball obstacle and capsule links.
//!
//! Each timed step first restores its start state (a few 16-byte moves; see
//! `support/saved_state.rs`).
#![allow(missing_docs)]

mod support {
    pub mod saved_state;
}

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{SpatialObstacle, Vec2, Vec3};
use manip_planning::{
    PlannerState, SteepestDescentGains, SteepestDescentOptions, SteepestDescentPlanner,
};

use support::saved_state::SavedState;

const GAINS: SteepestDescentGains = SteepestDescentGains::THESIS_REFERENCE;

fn planar8(c: &mut Criterion) {
    let arm = manip_models::thesis_8link();
    let mut planner =
        SteepestDescentPlanner::new(&arm, GAINS, SteepestDescentOptions::default(), 0.01).unwrap();
    let mut state = PlannerState::at_rest(&manip_models::THESIS_8LINK_Q0);
    let goal = Vec2::new(0.545, 0.94);
    let obstacles = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    for _ in 0..150 {
        planner
            .step_among_points(&mut state, &goal, &obstacles)
            .unwrap();
    }
    let saved = SavedState::<8>::of(&state);
    c.bench_function("planar8/thesis_step", |b| {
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

fn panda(c: &mut Criterion) {
    let arm = manip_models::panda_chain();
    let mut planner =
        SteepestDescentPlanner::new(&arm, GAINS, SteepestDescentOptions::default(), 0.01).unwrap();
    let mut state = PlannerState::at_rest(&[0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7]);
    let saved = SavedState::<7>::of(&state);
    let goal = Vec3::new(0.45, 0.1, 0.4);
    let ball = [SpatialObstacle::ball(Vec3::new(0.3, -0.2, 0.5), 0.08).unwrap()];
    let radii = [0.05; 7];
    c.bench_function("panda/step", |b| {
        b.iter(|| {
            saved.restore(&mut state);
            black_box(
                planner
                    .step_among_solids(&mut state, black_box(&goal), &ball, &radii)
                    .unwrap()
                    .goal_distance,
            )
        });
    });
}

criterion_group!(benches, planar8, panda);
criterion_main!(benches);
