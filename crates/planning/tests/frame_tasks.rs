//! Tasks on any frame: row selection, Jacobians against finite differences,
//! and convergence of a position-only task and of a relative task.

use manip_kinematics::nalgebra::{DMatrix, DVector, Rotation3, Translation3};
use manip_kinematics::{ArmModel, Pose3, SpatialChain, Vec3};
use manip_planning::{FrameTask, RelativeFrameTask, Task, TaskRows};

fn panda_chain() -> SpatialChain {
    manip_models::panda_chain()
        .with_frame(
            "tcp",
            "tip",
            Pose3::from_parts(Translation3::new(0.0, 0.0, 0.1034), Rotation3::identity()),
        )
        .unwrap()
}

const Q: [f64; 7] = [0.1, -0.4, 0.3, -2.0, 0.2, 1.8, 0.5];

fn rows(task: &impl Task<3, SpatialChain>, arm: &SpatialChain, q: &[f64]) -> TaskRows {
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, q).unwrap();
    let mut out = TaskRows::new(task.rows(arm), arm.dof());
    task.write(arm, &ws, q, &mut out);
    out
}

#[test]
fn weights_pick_and_scale_rows() {
    let arm = panda_chain();
    let target = Pose3::from_parts(Translation3::new(0.4, 0.1, 0.5), Rotation3::identity());
    let full = FrameTask::pose(target, 1.0, 1.0);
    assert_eq!(full.rows(&arm), 6);
    assert_eq!(full.position_only().rows(&arm), 3);
    assert_eq!(full.orientation_only().rows(&arm), 3);
    let weighted = full.with_weights([0.0, 2.0, 0.0, 0.0, 0.0, 0.5]);
    assert_eq!(weighted.rows(&arm), 2);
    let (a, b) = (rows(&full, &arm, &Q), rows(&weighted, &arm, &Q));
    for j in 0..7 {
        assert_eq!(b.jacobian[(0, j)], 2.0 * a.jacobian[(1, j)]);
        assert_eq!(b.jacobian[(1, j)], 0.5 * a.jacobian[(5, j)]);
    }
    assert_eq!(b.rate[0], 2.0 * a.rate[1]);
}

/// The frame's world position at `q`.
fn position(arm: &SpatialChain, frame: &str, q: &[f64]) -> Vec3 {
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, q).unwrap();
    arm.frame_placement(&ws, arm.frame_id(frame).unwrap())
        .translation
        .vector
}

#[test]
fn position_rows_are_the_derivative_of_the_frame_position() {
    let arm = panda_chain();
    for frame in ["panda_joint4", "tcp"] {
        let task = FrameTask::pose(Pose3::identity(), 1.0, 1.0)
            .on(arm.frame_id(frame).unwrap())
            .position_only();
        let j = rows(&task, &arm, &Q).jacobian;
        for c in 0..7 {
            let (mut plus, mut minus) = (Q, Q);
            plus[c] += 1e-6;
            minus[c] -= 1e-6;
            let fd = (position(&arm, frame, &plus) - position(&arm, frame, &minus)) / 2e-6;
            for r in 0..3 {
                assert!((fd[r] - j[(r, c)]).abs() < 1e-8, "{frame} column {c}");
            }
        }
    }
}

#[test]
fn relative_rows_are_the_derivative_of_the_relative_pose() {
    let arm = panda_chain();
    let (a, b) = (
        arm.frame_id("panda_joint4").unwrap(),
        arm.frame_id("tcp").unwrap(),
    );
    let task = RelativeFrameTask {
        a,
        b,
        target: Pose3::identity(),
        linear_gain: 1.0,
        angular_gain: 1.0,
        weights: [1.0; 6],
    };
    let j = rows(&task, &arm, &Q).jacobian;
    let relative = |q: &[f64]| {
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, q).unwrap();
        arm.frame_placement(&ws, a).inverse() * arm.frame_placement(&ws, b)
    };
    for c in 0..7 {
        let (mut plus, mut minus) = (Q, Q);
        plus[c] += 1e-6;
        minus[c] -= 1e-6;
        let (p, m) = (relative(&plus), relative(&minus));
        let dt = (p.translation.vector - m.translation.vector) / 2e-6;
        // The relative angular velocity in a's axes: the skew part of
        // R(q+)·R(q−)ᵀ over 2h (accurate for small angles).
        let d = (p.rotation * m.rotation.inverse()).into_inner();
        let dw = Vec3::new(
            d[(2, 1)] - d[(1, 2)],
            d[(0, 2)] - d[(2, 0)],
            d[(1, 0)] - d[(0, 1)],
        ) / 4e-6;
        for r in 0..3 {
            assert!((dt[r] - j[(r, c)]).abs() < 1e-7, "linear column {c}");
            assert!((dw[r] - j[(r + 3, c)]).abs() < 1e-7, "angular column {c}");
        }
    }
}

/// Euler steps of the damped least-squares `q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ ṗ`
/// for `task` from `q`.
fn converge(arm: &SpatialChain, task: &impl Task<3, SpatialChain>, q: &mut [f64]) {
    for _ in 0..4000 {
        let out = rows(task, arm, q);
        let j = &out.jacobian;
        let m = j.nrows();
        let gram = j * j.transpose() + DMatrix::identity(m, m) * 1e-8;
        assert!(
            out.rate.iter().all(|x| x.is_finite()),
            "rate {} at {q:?}",
            out.rate
        );
        let y = gram.cholesky().unwrap().solve(&out.rate);
        let dq: DVector<f64> = j.transpose() * y;
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi += 0.005 * d;
        }
    }
}

#[test]
fn a_position_task_on_the_tcp_and_a_relative_task_converge() {
    let arm = panda_chain();
    let target = Pose3::from_parts(Translation3::new(0.45, -0.1, 0.35), Rotation3::identity());
    let tcp = arm.frame_id("tcp").unwrap();
    let task = FrameTask::pose(target, 2.0, 2.0).on(tcp).position_only();
    let mut q = Q;
    converge(&arm, &task, &mut q);
    let reached = position(&arm, "tcp", &q);
    assert!(
        (reached - target.translation.vector).norm() < 1e-6,
        "{reached}"
    );

    // Between the fifth body and the tcp only the last three joints act: a
    // target they can reach, the relative pose at other wrist angles.
    let (a, b) = (arm.frame_id("panda_joint5").unwrap(), tcp);
    let mut other = Q;
    other[4] += 0.4;
    other[5] -= 0.3;
    other[6] += 0.5;
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &other).unwrap();
    let want = arm.frame_placement(&ws, a).inverse() * arm.frame_placement(&ws, b);
    let relative = RelativeFrameTask {
        a,
        b,
        target: want,
        linear_gain: 2.0,
        angular_gain: 2.0,
        weights: [1.0; 6],
    };
    let mut q = Q;
    converge(&arm, &relative, &mut q);
    arm.update(&mut ws, &q).unwrap();
    let got = arm.frame_placement(&ws, a).inverse() * arm.frame_placement(&ws, b);
    let error = DMatrix::from_column_slice(
        4,
        4,
        (got.to_homogeneous() - want.to_homogeneous()).as_slice(),
    );
    assert!(error.amax() < 1e-6, "{error}");
}

#[test]
fn a_frame_on_its_target_asks_for_no_motion() {
    // The target is the frame's own pose: the orientation error is the log
    // of a rotation that rounds to the identity (finite, zero).
    let arm = panda_chain();
    let mut ws = arm.new_workspace();
    for k in 0..50u32 {
        let q: Vec<f64> = (0..7)
            .map(|i| (f64::from(k * 7 + i) * 0.61).sin() * 1.5)
            .collect();
        arm.update(&mut ws, &q).unwrap();
        let tcp = arm.frame_id("tcp").unwrap();
        let here = arm.frame_placement(&ws, tcp);
        let out = rows(&FrameTask::pose(here, 1.0, 1.0).on(tcp), &arm, &q);
        assert!(
            out.rate.iter().all(|x| x.is_finite() && x.abs() < 1e-12),
            "{}",
            out.rate
        );
    }
}
