//! Rigid-body algorithm benchmarks. Ids are stable: compare medians over
//! time, and with Pinocchio 4.1 on the same machine (issue #5's targets).
//!
//! - `panda/crba`, `panda/rnea`, `panda/coriolis`, `panda/gravity`,
//!   `panda/aba`, `panda/forward_dynamics_cholesky`: the bundled Panda with
//!   Franka's inertial data, at one fixed non-singular state; each includes
//!   its own forward kinematics, as Pinocchio's functions do.
//! - `planar4/thesis_plant_step`: one `exact` plant evaluation of the thesis'
//!   geared 4-link model (`H_eff q̈ = D diag(n) u − h`).
//! - `planar8/crba`: CRBA on the thesis 8-link arm as a chain of z-axis
//!   joints, links as uniform rods of 1 kg/m (the thesis gives no masses).
//! - `dual_panda/crba`, `dual_panda/rnea`, `dual_panda/aba`: the bundled
//!   dual Panda tree (a torso and two arms, 15 joints) at
//!   `q_i = 0.1 i − 0.6`, `q̇_i = 0.05 i − 0.3`, `q̈_i = τ_i = 0.5`
//!   (`tools/pinocchio_tree_bench.cpp` times Pinocchio on the same).
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use manip_dynamics::{BodyInertia, Plant, SpatialDynamics};
use manip_kinematics::nalgebra::{Translation3, Unit};
use manip_kinematics::{Mat3, Pose3, SpatialChain, SpatialJoint, Vec3};

const Q: [f64; 7] = [0.3, -0.5, 0.4, -1.9, 0.2, 1.6, 0.7];
const DQ: [f64; 7] = [0.8, -0.6, 0.5, 0.9, -1.2, 0.7, 1.5];
const DDQ: [f64; 7] = [1.1, 0.4, -0.7, 0.3, 2.0, -1.5, 0.6];

fn panda(c: &mut Criterion) {
    let model = manip_models::panda_dynamics();
    let mut ws = model.new_workspace();
    c.bench_function("panda/crba", |b| {
        b.iter(|| model.crba(&mut ws, black_box(&Q)).unwrap());
    });
    c.bench_function("panda/rnea", |b| {
        b.iter(|| {
            model
                .rnea(&mut ws, black_box(&Q), black_box(&DQ), black_box(&DDQ))
                .unwrap();
        });
    });
    c.bench_function("panda/coriolis", |b| {
        b.iter(|| {
            model
                .coriolis_matrix(&mut ws, black_box(&Q), black_box(&DQ))
                .unwrap();
        });
    });
    c.bench_function("panda/gravity", |b| {
        b.iter(|| model.gravity_torque(&mut ws, black_box(&Q)).unwrap());
    });
    model.rnea(&mut ws, &Q, &DQ, &DDQ).unwrap();
    let tau = ws.tau.clone();
    c.bench_function("panda/aba", |b| {
        b.iter(|| {
            model
                .aba(&mut ws, black_box(&Q), black_box(&DQ), black_box(&tau))
                .unwrap();
        });
    });
    c.bench_function("panda/forward_dynamics_cholesky", |b| {
        b.iter(|| {
            model
                .forward_dynamics_cholesky(&mut ws, black_box(&Q), black_box(&DQ), black_box(&tau))
                .unwrap();
        });
    });
}

fn planar4(c: &mut Criterion) {
    let model = manip_models::thesis_4link_dynamics();
    let mut ws = model.new_workspace();
    let (q, dq) = ([0.3, 0.9, 1.6, 2.0], [1.0, -0.8, 1.5, -2.0]);
    let u = [0.004, -0.003, 0.002, -0.001];
    c.bench_function("planar4/thesis_plant_step", |b| {
        b.iter(|| {
            model
                .acceleration(
                    &mut ws,
                    Plant::Exact,
                    black_box(&q),
                    black_box(&dq),
                    black_box(&u),
                    &[0.0; 4],
                )
                .unwrap();
        });
    });
}

fn planar8(c: &mut Criterion) {
    let lengths = manip_models::THESIS_8LINK_LENGTHS;
    let z = Unit::new_normalize(Vec3::z());
    let joints = (0..lengths.len())
        .map(|i| {
            let offset = if i == 0 { 0.0 } else { lengths[i - 1] };
            SpatialJoint::revolute(
                &format!("j{i}"),
                Pose3::from_parts(Translation3::new(offset, 0.0, 0.0), Default::default()),
                z,
            )
        })
        .collect();
    let last = lengths[lengths.len() - 1];
    let tip = Pose3::from_parts(Translation3::new(last, 0.0, 0.0), Default::default());
    let chain = SpatialChain::new(joints, Pose3::identity(), tip).unwrap();
    let bodies = lengths
        .iter()
        .map(|l| {
            let m = *l;
            let rod = m * l * l / 12.0;
            let inertia = Mat3::from_diagonal(&Vec3::new(1e-6, rod, rod));
            BodyInertia::new("rod", m, Vec3::new(l / 2.0, 0.0, 0.0), inertia).unwrap()
        })
        .collect();
    let model = SpatialDynamics::new(chain, bodies).unwrap();
    let mut ws = model.new_workspace();
    let q = manip_models::THESIS_8LINK_Q0;
    // The thesis arm works in absolute angles; CRBA takes relative ones.
    let mut theta = [0.0; 8];
    manip_kinematics::relative_from_absolute(&q, &mut theta);
    c.bench_function("planar8/crba", |b| {
        b.iter(|| model.crba(&mut ws, black_box(&theta)).unwrap());
    });
}

fn dual_panda(c: &mut Criterion) {
    let model = manip_dynamics::TreeDynamics::from_urdf_str(manip_models::DUAL_PANDA_URDF).unwrap();
    let mut ws = model.new_workspace();
    let q: Vec<f64> = (0..15).map(|i| 0.1 * f64::from(i) - 0.6).collect();
    let dq: Vec<f64> = (0..15).map(|i| 0.05 * f64::from(i) - 0.3).collect();
    let half = vec![0.5; 15];
    c.bench_function("dual_panda/crba", |b| {
        b.iter(|| model.crba(&mut ws, black_box(&q)).unwrap());
    });
    c.bench_function("dual_panda/rnea", |b| {
        b.iter(|| {
            model
                .rnea(&mut ws, black_box(&q), black_box(&dq), black_box(&half))
                .unwrap();
        });
    });
    c.bench_function("dual_panda/aba", |b| {
        b.iter(|| {
            model
                .aba(&mut ws, black_box(&q), black_box(&dq), black_box(&half))
                .unwrap();
        });
    });
}

criterion_group!(benches, panda, planar4, planar8, dual_panda);
criterion_main!(benches);
