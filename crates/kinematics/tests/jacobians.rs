//! Every Jacobian and gradient against central finite differences, over
//! random arms and configurations.

mod common;

use common::strategies::{planar_chain_and_q, spatial_chain_and_q};
use manip_kinematics::{
    ArmModel, FrameReference, PlanarChain, PlanarObstacle, ProximityWorkspace, SpatialChain, Vec2,
    Vec3, clearance_gradient, compute_link_clearances, goal_distance_gradient,
};
use nalgebra::{DMatrix, Matrix3};
use proptest::prelude::*;

const H: f64 = 1e-6;
const TOL: f64 = 1e-7;

/// Central difference of `f` (vector valued) at `q`, column `c`.
fn central<F: FnMut(&[f64]) -> Vec<f64>>(q: &[f64], c: usize, mut f: F) -> Vec<f64> {
    let mut qp = q.to_vec();
    qp[c] += H;
    let plus = f(&qp);
    qp[c] -= 2.0 * H;
    let minus = f(&qp);
    plus.iter()
        .zip(&minus)
        .map(|(p, m)| (p - m) / (2.0 * H))
        .collect()
}

/// A point rigidly attached to link `k` of a planar arm: fraction `s` along
/// it plus a perpendicular offset, in the link's frame.
fn planar_point(
    arm: &PlanarChain,
    ws: &<PlanarChain as ArmModel<2>>::Workspace,
    k: usize,
    s: f64,
    off: f64,
) -> Vec2 {
    let (a, b) = arm.link_segment(ws, k);
    let lambda = ws.absolute_angles()[k];
    a + (b - a) * s + Vec2::new(-lambda.sin(), lambda.cos()) * off
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn planar_point_jacobian_matches_finite_differences(
        (arm, q) in planar_chain_and_q(), k_seed in 0usize..100, s in 0.0..1.0f64, off in -0.3..0.3f64,
    ) {
        let n = arm.dof();
        let k = k_seed % n;
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let p = planar_point(&arm, &ws, k, s, off);
        let mut j = DMatrix::zeros(2, n);
        arm.point_jacobian(&ws, k, &p, j.as_view_mut());
        let mut frame = DMatrix::zeros(3, n);
        arm.frame_jacobian(&ws, k, &p, frame.as_view_mut());
        let mut wp = arm.new_workspace();
        for c in 0..n {
            let fd = central(&q, c, |qq| {
                arm.update(&mut wp, qq).unwrap();
                let p = planar_point(&arm, &wp, k, s, off);
                vec![p.x, p.y, wp.absolute_angles()[k]]
            });
            prop_assert!((fd[0] - j[(0, c)]).abs() < TOL && (fd[1] - j[(1, c)]).abs() < TOL,
                "column {c}: fd {fd:?} vs {:?}", j.column(c));
            prop_assert!((fd[0] - frame[(0, c)]).abs() < TOL && (fd[2] - frame[(2, c)]).abs() < TOL);
        }
        // Jᵀ f without forming J.
        let f = Vec2::new(0.3, -1.7);
        let mut jtf = vec![0.0; n];
        arm.jacobian_transpose_mul(&ws, k, &p, &f, &mut jtf);
        let expected = j.transpose() * nalgebra::DVector::from_column_slice(f.as_slice());
        for c in 0..n {
            prop_assert!((jtf[c] - expected[c]).abs() < 1e-14);
        }
    }

    #[test]
    fn spatial_jacobians_match_finite_differences(
        (arm, q) in spatial_chain_and_q(), k_seed in 0usize..100, local in (-0.3..0.3f64, -0.3..0.3f64, -0.3..0.3f64),
    ) {
        let n = arm.dof();
        let k = k_seed % n;
        let local = Vec3::new(local.0, local.1, local.2);
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let frame_of = |ws: &manip_kinematics::SpatialWorkspace| ws.world_from_body()[k] * nalgebra::Translation3::from(local);
        let frame = frame_of(&ws);
        let p = frame.translation.vector;
        let mut jp = DMatrix::zeros(3, n);
        arm.point_jacobian(&ws, k, &p, jp.as_view_mut());
        let mut jw = DMatrix::zeros(6, n);
        arm.frame_jacobian(&ws, k, &frame, FrameReference::WorldAligned, jw.as_view_mut());
        let mut jl = DMatrix::zeros(6, n);
        arm.frame_jacobian(&ws, k, &frame, FrameReference::Local, jl.as_view_mut());
        let r = *frame.rotation.matrix();
        let mut wp = arm.new_workspace();
        for c in 0..n {
            let fd = central(&q, c, |qq| {
                arm.update(&mut wp, qq).unwrap();
                let f = frame_of(&wp);
                let m = f.rotation.matrix();
                let mut out = f.translation.vector.as_slice().to_vec();
                out.extend_from_slice(m.as_slice());
                out
            });
            let v = Vec3::new(fd[0], fd[1], fd[2]);
            // ω× = Ṙ Rᵀ.
            let rdot = Matrix3::from_column_slice(&fd[3..12]);
            let w_hat = rdot * r.transpose();
            let w = Vec3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
            for i in 0..3 {
                prop_assert!((v[i] - jp[(i, c)]).abs() < TOL, "point column {c}");
                prop_assert!((v[i] - jw[(i, c)]).abs() < TOL, "linear column {c}");
                prop_assert!((w[i] - jw[(i + 3, c)]).abs() < TOL, "angular column {c}");
            }
            let v_local = r.transpose() * v;
            let w_local = r.transpose() * w;
            for i in 0..3 {
                prop_assert!((v_local[i] - jl[(i, c)]).abs() < TOL);
                prop_assert!((w_local[i] - jl[(i + 3, c)]).abs() < TOL);
            }
        }
        let f = Vec3::new(0.2, -0.4, 1.1);
        let mut jtf = vec![0.0; n];
        arm.jacobian_transpose_mul(&ws, k, &p, &f, &mut jtf);
        for c in 0..n {
            let e = jp.column(c).dot(&nalgebra::DVector::from_column_slice(f.as_slice()));
            prop_assert!((jtf[c] - e).abs() < 1e-13);
        }
    }

    #[test]
    fn goal_and_clearance_gradients_match_finite_differences(
        (arm, q) in planar_chain_and_q(),
        goal in (-2.0..2.0f64, -2.0..2.0f64),
        obstacle in (-2.0..2.0f64, -2.0..2.0f64),
        link_seed in 0usize..100,
    ) {
        let n = arm.dof();
        let goal = Vec2::new(goal.0, goal.1);
        let obstacles = [PlanarObstacle::Point(Vec2::new(obstacle.0, obstacle.1))];
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let mut grad = vec![0.0; n];
        let d = goal_distance_gradient(&arm, &ws, &goal, &mut grad);
        prop_assume!(d > 1e-3);
        let mut prox = ProximityWorkspace::new(n);
        compute_link_clearances(&arm, &ws, &obstacles, &mut prox);
        let link = link_seed % n;
        let clearance = prox.clearances()[link];
        prop_assume!(clearance.distance > 1e-3);
        // Away from the segment ends the witness moves smoothly; at an end it is a kink-free point too.
        let mut cgrad = vec![0.0; n];
        clearance_gradient(&arm, &ws, &clearance, &mut cgrad);
        let mut wp = arm.new_workspace();
        let mut pp = ProximityWorkspace::new(n);
        for c in 0..n {
            let fd = central(&q, c, |qq| {
                arm.update(&mut wp, qq).unwrap();
                compute_link_clearances(&arm, &wp, &obstacles, &mut pp);
                vec![(arm.tip_position(&wp) - goal).norm(), pp.clearances()[link].distance]
            });
            prop_assert!((fd[0] - grad[c]).abs() < 1e-6, "goal column {c}: {} vs {}", fd[0], grad[c]);
            prop_assert!((fd[1] - cgrad[c]).abs() < 1e-6, "clearance column {c}: {} vs {}", fd[1], cgrad[c]);
        }
    }
}

/// The bundled-style DH and URDF arms are plain spatial chains; check one
/// fixed configuration of a hand-made 2-link arm against its closed form.
#[test]
fn two_link_spatial_chain_matches_closed_form() {
    use nalgebra::{Translation3, Unit};
    let z = Unit::new_normalize(Vec3::z());
    let shift = |x: f64| {
        manip_kinematics::Pose3::from_parts(Translation3::new(x, 0.0, 0.0), Default::default())
    };
    let arm = SpatialChain::new(
        vec![
            manip_kinematics::SpatialJoint::revolute("a", manip_kinematics::Pose3::identity(), z),
            manip_kinematics::SpatialJoint::revolute("b", shift(0.7), z),
        ],
        manip_kinematics::Pose3::identity(),
        shift(0.4),
    )
    .unwrap();
    let mut ws = arm.new_workspace();
    let (t1, t2) = (0.3_f64, -1.1_f64);
    arm.update(&mut ws, &[t1, t2]).unwrap();
    let tip = arm.tip_position(&ws);
    let expected = Vec3::new(
        0.7 * t1.cos() + 0.4 * (t1 + t2).cos(),
        0.7 * t1.sin() + 0.4 * (t1 + t2).sin(),
        0.0,
    );
    assert!((tip - expected).norm() < 1e-15);
    let mut j = DMatrix::zeros(6, 2);
    arm.tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
    assert!((j[(0, 1)] + 0.4 * (t1 + t2).sin()).abs() < 1e-15);
    assert!((j[(5, 0)] - 1.0).abs() < 1e-15 && (j[(5, 1)] - 1.0).abs() < 1e-15);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn generalised_forces_equal_summed_transpose_products(
        (arm, q) in planar_chain_and_q(),
        (spatial, qs) in spatial_chain_and_q(),
        picks in prop::collection::vec((0usize..100, 0.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64), 0..6),
    ) {
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, &q).unwrap();
        let n = arm.dof();
        let forces: Vec<manip_kinematics::PointForce<2>> = picks.iter().map(|&(l, s, fx, fy, _)| {
            let link = l % n;
            manip_kinematics::PointForce { link, point: arm.point_on_link(&ws, link, s), force: Vec2::new(fx, fy) }
        }).collect();
        let mut total = vec![0.0; n];
        arm.generalised_forces(&ws, &forces, &mut total);
        let mut expected = vec![0.0; n];
        let mut one = vec![0.0; n];
        for f in &forces {
            arm.jacobian_transpose_mul(&ws, f.link, &f.point, &f.force, &mut one);
            for (e, o) in expected.iter_mut().zip(&one) { *e += o; }
        }
        prop_assert_eq!(total.len(), expected.len());
        for (a, b) in total.iter().zip(&expected) {
            prop_assert!((a - b).abs() < 1e-12, "planar {a} vs {b}");
        }

        let mut sws = spatial.new_workspace();
        spatial.update(&mut sws, &qs).unwrap();
        let m = spatial.dof();
        let forces3: Vec<manip_kinematics::PointForce<3>> = picks.iter().map(|&(l, s, fx, fy, fz)| {
            let link = l % m;
            manip_kinematics::PointForce { link, point: spatial.point_on_link(&sws, link, s), force: Vec3::new(fx, fy, fz) }
        }).collect();
        let mut total = vec![0.0; m];
        spatial.generalised_forces(&sws, &forces3, &mut total);
        let mut expected = vec![0.0; m];
        let mut one = vec![0.0; m];
        for f in &forces3 {
            spatial.jacobian_transpose_mul(&sws, f.link, &f.point, &f.force, &mut one);
            for (e, o) in expected.iter_mut().zip(&one) { *e += o; }
        }
        prop_assert_eq!(total.len(), expected.len());
        for (a, b) in total.iter().zip(&expected) {
            prop_assert!((a - b).abs() < 1e-11, "spatial {a} vs {b}");
        }
    }
}
