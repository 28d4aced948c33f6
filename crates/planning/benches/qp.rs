//! QP resolver benchmarks (`--features qp`). Ids are stable.
//!
//! - `planar8/qp_two_levels`: the thesis 8-link arm mid-run (limits-qp
//!   scenario), end-effector level + avoidance level, joint position and
//!   velocity limits, velocity dampers on the three nearest links; one whole
//!   planner step.
//! - `panda/qp_two_levels`: the Panda reaching beside a ball, the same
//!   levels and limits; one whole planner step.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{JointLimits, PlanarChain, SpatialObstacle, Vec2, Vec3};
use manip_planning::{
    InverseMethod, PlannerState, PseudoInverseGains, PseudoInverseOptions, PseudoInversePlanner,
    QpOptions, TaskResolver,
};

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
    let mut planner = PseudoInversePlanner::new(
        &arm,
        GAINS,
        PseudoInverseOptions {
            resolver: TaskResolver::Qp(QpOptions::default()),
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
    c.bench_function("planar8/qp_two_levels", |b| {
        b.iter(|| {
            state.clone_from(&mid);
            planner
                .step_among_points(&mut state, black_box(&goal), black_box(&obstacles))
                .unwrap();
        });
    });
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
    let qp = QpOptions {
        influence_distance: 0.2,
        safety_distance: 0.02,
        ..QpOptions::default()
    };
    let arm = manip_models::panda();
    let options = PseudoInverseOptions {
        resolver: TaskResolver::Qp(qp),
        ..options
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
    c.bench_function("panda/qp_two_levels", |b| {
        b.iter(|| {
            state.clone_from(&mid);
            planner
                .step_among_solids(&mut state, black_box(&goal), black_box(&ball), &[0.04; 7])
                .unwrap();
        });
    });
}

criterion_group!(benches, planar8, panda);
criterion_main!(benches);
