//! Kinematics benchmarks. Ids are stable: compare medians over time.
//!
//! - `planar8/forward`: forward kinematics of the thesis 8-link arm.
//! - `planar8/point_jacobian`: 2×8 Jacobian of a point on link 6.
//! - `planar8/closest_points`: per-link clearances to two obstacle points, sorted.
//! - `panda/forward`: forward kinematics of the Panda (7 joints + flange).
//! - `panda/frame_jacobian`: forward kinematics + 6×7 flange Jacobian (world aligned).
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
    let arm = manip_models::panda_chain();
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
}

criterion_group!(benches, planar8, panda);
criterion_main!(benches);
