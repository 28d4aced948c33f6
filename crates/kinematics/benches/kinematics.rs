//! Kinematics benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar8/forward`: forward kinematics of the thesis 8-link arm.
//! - `planar8/point_jacobian`: 2×8 Jacobian of a point on link 6.
//! - `planar8/closest_points`: per-link clearances to two obstacle points, sorted.
//! - `panda/forward`: forward kinematics of the Panda (7 joints + flange).
//! - `panda/frame_jacobian`: forward kinematics + 6×7 flange Jacobian (world aligned).
//! - `panda/frame_jacobian_tcp`: the same for a frame that is not the tip:
//!   a tool centre point 0.1034 m beyond the flange, turned −45° (Franka's
//!   hand TCP), by name.
//! - `panda/self_distances`: signed distance and witness points of every
//!   checked pair of the Panda's collision capsules (URDF shapes, SRDF
//!   pairs), forward kinematics included.
//! - `panda/self_distances_near`: the same within 10 cm only, the pairs
//!   picked by the bounding-volume tree (what the IK step uses).
//! - `panda/obstacle_distances_10`: each link capsule's nearest point to ten
//!   obstacles (balls, boxes, capsules, cylinders, a half-space), sorted.
//! - `dual_panda/forward`: placements of the 15 bodies of the dual Panda
//!   tree (a torso and two arms).
//! - `dual_panda/frame_jacobians`: the same and the 6×15 local
//!   world-aligned Jacobians of both hands' flanges.
//! - `panda/qp_self_collision`: one step of the QP planner (the thesis'
//!   tasks under the Franka limits) with a velocity damper on every pair
//!   of the Panda's collision capsules within 20 cm, the arm reaching
//!   behind its base (`panda-self-qp`) where several pairs are near.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_kinematics::{
    ArmModel, FrameReference, ProximityWorkspace, Vec2, compute_link_clearances_to_points,
};
use nalgebra::DMatrix;

fn planar8(c: &mut Criterion) {
    let arm = manip_models::thesis_8link();
    let mut ws = arm.new_workspace();
    let q = manip_models::THESIS_8LINK_Q0;
    c.bench_function("planar8/forward", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            black_box(arm.tip_position(&ws))
        });
    });
    arm.update(&mut ws, &q).unwrap();
    let mut j = DMatrix::zeros(2, 8);
    let p = arm.point_on_link(&ws, 6, 0.4);
    c.bench_function("planar8/point_jacobian", |b| {
        b.iter(|| {
            arm.point_jacobian(&ws, black_box(6), black_box(&p), j.as_view_mut());
            black_box(j[(0, 0)])
        });
    });
    let points = [Vec2::new(0.865, 0.692), Vec2::new(0.325, 0.797)];
    let mut prox = ProximityWorkspace::new(8);
    c.bench_function("planar8/closest_points", |b| {
        b.iter(|| {
            compute_link_clearances_to_points(&arm, &ws, black_box(&points), &mut prox);
            black_box(prox.nearest(0).distance)
        });
    });
}

fn panda(c: &mut Criterion) {
    let arm = manip_models::panda_chain()
        .with_frame(
            "tcp",
            "tip",
            manip_kinematics::Pose3::from_parts(
                nalgebra::Translation3::new(0.0, 0.0, 0.1034),
                nalgebra::Rotation3::from_euler_angles(0.0, 0.0, -std::f64::consts::FRAC_PI_4),
            ),
        )
        .unwrap();
    let tcp = arm.frame_id("tcp").unwrap();
    let mut ws = arm.new_workspace();
    let q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.6, 0.7];
    c.bench_function("panda/forward", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            black_box(ws.world_from_tip().translation.x)
        });
    });
    let mut j = DMatrix::zeros(6, 7);
    c.bench_function("panda/frame_jacobian", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            arm.tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
            black_box(j[(0, 0)])
        });
    });
    c.bench_function("panda/frame_jacobian_tcp", |b| {
        b.iter(|| {
            arm.update(&mut ws, black_box(&q)).unwrap();
            arm.frame_id_jacobian(&ws, tcp, FrameReference::WorldAligned, j.as_view_mut());
            black_box(j[(0, 0)])
        });
    });
}

fn collision(c: &mut Criterion) {
    use manip_kinematics::{SpatialObstacle, Vec3, compute_spatial_link_clearances};
    let chain = manip_models::panda_chain();
    let model = manip_models::panda_collision();
    let mut ws = chain.new_workspace();
    let mut cws = model.new_workspace();
    let q = [0.3, -0.6, 0.2, -2.3, 0.4, 1.4, -0.3];
    c.bench_function("panda/self_distances", |b| {
        b.iter(|| {
            chain.update(&mut ws, black_box(&q)).unwrap();
            let d = model
                .self_distances_all_pairs(&chain, &ws, f64::MAX, &mut cws)
                .unwrap();
            black_box(d[0].distance)
        });
    });
    c.bench_function("panda/self_distances_near", |b| {
        b.iter(|| {
            chain.update(&mut ws, black_box(&q)).unwrap();
            let d = model.self_distances(&chain, &ws, 0.1, &mut cws).unwrap();
            black_box(d.len())
        });
    });
    let v = Vec3::new;
    let at = |x, y, z| {
        manip_kinematics::Pose3::from_parts(
            nalgebra::Translation3::new(x, y, z),
            nalgebra::Rotation3::from_euler_angles(0.1, 0.2, 0.3),
        )
    };
    let obstacles = [
        SpatialObstacle::ball(v(0.5, 0.2, 0.4), 0.05).unwrap(),
        SpatialObstacle::ball(v(-0.3, 0.4, 0.6), 0.08).unwrap(),
        SpatialObstacle::ball(v(0.2, -0.5, 0.2), 0.1).unwrap(),
        SpatialObstacle::cuboid(&at(0.6, -0.2, 0.1), v(0.1, 0.1, 0.1)).unwrap(),
        SpatialObstacle::cuboid(&at(-0.5, -0.4, 0.3), v(0.05, 0.2, 0.1)).unwrap(),
        SpatialObstacle::capsule(v(0.4, 0.4, 0.0), v(0.4, 0.4, 0.8), 0.04).unwrap(),
        SpatialObstacle::capsule(v(-0.4, 0.0, 0.9), v(0.4, 0.0, 0.9), 0.03).unwrap(),
        SpatialObstacle::cylinder(v(0.0, 0.6, 0.0), v(0.0, 0.6, 0.5), 0.06).unwrap(),
        SpatialObstacle::cylinder(v(0.7, 0.0, 0.0), v(0.7, 0.0, 0.3), 0.05).unwrap(),
        SpatialObstacle::half_space(v(0.0, 0.0, -0.05), v(0.0, 0.0, 1.0)).unwrap(),
    ];
    let radii = [0.06; 7];
    let mut prox = ProximityWorkspace::new(7);
    c.bench_function("panda/obstacle_distances_10", |b| {
        b.iter(|| {
            chain.update(&mut ws, black_box(&q)).unwrap();
            compute_spatial_link_clearances(&chain, &ws, &radii, &obstacles, &mut prox);
            black_box(prox.nearest(0).distance)
        });
    });
}

fn qp_self_collision(c: &mut Criterion) {
    use manip_kinematics::Vec3;
    use manip_planning::{
        Environment, InverseMethod, LinearMotion, Planner, PlannerState, PseudoInverseGains,
        PseudoInverseOptions, PseudoInversePlanner, QpLevel, QpOptions, SelfCollision,
        TaskResolver,
    };
    let chain = manip_models::panda_chain();
    let gains = PseudoInverseGains {
        k1: 0.3,
        k2: 0.2,
        k3: 0.2,
        k4: 0.2,
        dta: 0.05,
        dug: 0.2,
        dsoi: 0.4,
    };
    let options = PseudoInverseOptions {
        inverse: InverseMethod::Adaptive {
            max_damping: 0.05,
            threshold: 0.05,
        },
        resolver: TaskResolver::Qp(QpOptions {
            levels: vec![QpLevel::Goal, QpLevel::Avoidance],
            limit_gain: 0.5,
            influence_distance: 0.2,
            safety_distance: 0.02,
            damper_gain: 0.5,
            ..QpOptions::default()
        }),
        ..PseudoInverseOptions::default()
    };
    let pairs = SelfCollision::new(&chain, manip_models::panda_collision(), 0.2).unwrap();
    let mut planner = PseudoInversePlanner::new(&chain, gains, options, 0.01)
        .and_then(|p| p.with_self_collision(pairs))
        .unwrap();
    let env = [Environment::new(
        LinearMotion::fixed(Vec3::new(-0.4, 0.0, 0.2)),
        Vec::new(),
    )];
    let mut states = [PlannerState::at_rest(&[
        0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8,
    ])];
    // On the way, where the hand passes the upper arm.
    for _ in 0..400 {
        planner.step(&env, &mut states).unwrap();
        if planner.self_collision().unwrap().pairs().len() >= 3 {
            break;
        }
    }
    assert!(planner.self_collision().unwrap().pairs().len() >= 3);
    c.bench_function("panda/qp_self_collision", |b| {
        b.iter_batched_ref(
            || states.clone(),
            |s| black_box(planner.step(&env, s).unwrap()[0].goal_distance),
            criterion::BatchSize::SmallInput,
        );
    });
}

fn dual_panda(c: &mut Criterion) {
    let tree = manip_models::dual_panda_tree();
    let mut ws = tree.new_workspace();
    let q: Vec<f64> = (0..tree.dof()).map(|i| 0.1 * i as f64 - 0.6).collect();
    c.bench_function("dual_panda/forward", |b| {
        b.iter(|| {
            tree.update(&mut ws, black_box(&q)).unwrap();
            black_box(ws.world_from_body()[14].translation.x)
        });
    });
    let hands = [
        tree.frame_id("left_panda_link8").unwrap(),
        tree.frame_id("right_panda_link8").unwrap(),
    ];
    let mut j = [DMatrix::zeros(6, tree.dof()), DMatrix::zeros(6, tree.dof())];
    c.bench_function("dual_panda/frame_jacobians", |b| {
        b.iter(|| {
            tree.update(&mut ws, black_box(&q)).unwrap();
            for (hand, out) in hands.iter().zip(&mut j) {
                tree.frame_jacobian(&ws, *hand, FrameReference::WorldAligned, out.as_view_mut());
            }
            black_box(j[1][(0, 14)])
        });
    });
}

criterion_group!(
    benches,
    planar8,
    panda,
    collision,
    qp_self_collision,
    dual_panda
);
criterion_main!(benches);
