//! A tree as an arm for the planners: its links, tips and point Jacobians.

use manip_kinematics::{ArmModel, KinematicsError, LinkEnd, PointForce, TreeArm, Vec3};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn dual_arm() -> TreeArm {
    TreeArm::new(
        manip_models::dual_panda_tree(),
        &["left_panda_link8", "right_panda_link8"],
    )
    .unwrap()
}

#[test]
fn the_dual_panda_has_a_segment_per_joint_pair_and_tip() {
    let arm = dual_arm();
    // The torso reaches both shoulders; each arm has six segments between
    // its seven joints and one to its tip.
    assert_eq!(arm.link_count(), 2 + 2 * 7);
    let torso: Vec<_> = arm.links().iter().filter(|l| l.body == 0).collect();
    assert_eq!(torso.len(), 2);
    assert!(matches!(arm.links()[15].end, LinkEnd::Frame(_)));
    let mut ws = arm.new_workspace();
    arm.update(&mut ws, &[0.0; 15]).unwrap();
    // The segments join up: each one starts where one of its body's parent's
    // segments ends.
    for link in 0..arm.link_count() {
        let body = arm.links()[link].body;
        let (start, _) = arm.link_segment(&ws, link);
        if let Some(parent) = arm.tree().parents()[body] {
            assert!((0..arm.link_count()).any(|k| {
                arm.links()[k].body == parent && (arm.link_segment(&ws, k).1 - start).norm() < 1e-15
            }));
        }
    }
    assert!(arm.adjacent(0, 1) && arm.adjacent(0, 2) && !arm.adjacent(3, 10));
}

#[test]
fn bad_tips_are_refused_naming_them() {
    let tree = manip_models::dual_panda_tree;
    let e = TreeArm::new(tree(), &["left_panda_lnk8"]).unwrap_err();
    assert!(e.to_string().contains("left_panda_link8"), "{e}");
    let e = TreeArm::new(tree(), &["left_panda_link8", "left_panda_link8"]).unwrap_err();
    assert!(e.to_string().contains("twice"), "{e}");
    let e = TreeArm::new(tree(), &["world_base"]).unwrap_err();
    assert!(e.to_string().contains("base"), "{e}");
    assert!(matches!(
        TreeArm::new(tree(), &[]),
        Err(KinematicsError::MalformedTree(_))
    ));
    let e = TreeArm::new(tree().with_floating_base(), &["left_panda_link8"]).unwrap_err();
    assert!(e.to_string().contains("float"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The Jacobian of a point on a link is the derivative of its position,
    /// `Jᵀ f` its transpose product, and the generalised force of several
    /// point forces their sum; with and without a mimic joint.
    #[test]
    fn point_jacobians_are_derivatives(
        q in proptest::collection::vec(-2.0f64..2.0, 15),
        link in 0usize..16,
        s in 0.0f64..1.0,
        hand in any::<bool>(),
    ) {
        let arm = if hand {
            TreeArm::new(manip_models::panda_hand_tree(), &["panda_leftfinger", "panda_rightfinger"]).unwrap()
        } else {
            dual_arm()
        };
        let n = arm.dof();
        let q = &q[..n];
        let link = link % arm.link_count();
        let mut ws = arm.new_workspace();
        arm.update(&mut ws, q).unwrap();
        let p = arm.point_on_link(&ws, link, s);
        let mut j = DMatrix::zeros(3, n);
        arm.point_jacobian(&ws, link, &p, j.as_view_mut());
        // The point moves with its link's body: its position in that body's
        // frame stays put.
        let body = arm.links()[link].body;
        let local = ws.world_from_body()[body].inverse_transform_point(&p.into());
        let h = 1e-6;
        for c in 0..n {
            let mut at = |d: f64| {
                let mut q2 = q.to_vec();
                q2[c] += d;
                arm.update(&mut ws, &q2).unwrap();
                ws.world_from_body()[body].transform_point(&local).coords
            };
            let v = (at(h) - at(-h)) / (2.0 * h);
            for r in 0..3 {
                prop_assert!((j[(r, c)] - v[r]).abs() < 1e-6, "({r}, {c})");
            }
        }
        arm.update(&mut ws, q).unwrap();
        let f = Vec3::new(0.3, -1.2, 0.7);
        let mut jt = vec![0.0; n];
        arm.jacobian_transpose_mul(&ws, link, &p, &f, &mut jt);
        let expected = j.transpose() * f;
        for c in 0..n {
            prop_assert!((jt[c] - expected[c]).abs() < 1e-12);
        }
        let forces = [
            PointForce { link, point: p, force: f },
            PointForce { link: 0, point: p, force: -f * 2.0 },
        ];
        let mut total = vec![0.0; n];
        arm.generalised_forces(&ws, &forces, &mut total);
        let mut other = vec![0.0; n];
        arm.jacobian_transpose_mul(&ws, 0, &p, &(-f * 2.0), &mut other);
        for c in 0..n {
            prop_assert!((total[c] - jt[c] - other[c]).abs() < 1e-12);
        }
    }
}

/// A chain as a tree: the same placements and Jacobian columns for every
/// frame of the chain, the tip among them.
#[test]
fn a_chain_as_a_tree_places_every_frame_alike() {
    use manip_kinematics::{FrameReference, SpatialTree};
    let chain = manip_models::panda_chain();
    let tree = SpatialTree::from_chain(&chain).unwrap();
    assert_eq!(tree.dof(), 7);
    let q = [0.3, -0.5, 0.2, -2.0, 0.4, 1.5, -0.6];
    let (mut wc, mut wt) = (chain.new_workspace(), tree.new_workspace());
    chain.update(&mut wc, &q).unwrap();
    tree.update(&mut wt, &q).unwrap();
    let (mut jc, mut jt) = (DMatrix::zeros(6, 7), DMatrix::zeros(6, 7));
    for frame in chain.frames() {
        let (a, b) = (
            chain.frame_id(&frame.name).unwrap(),
            tree.frame_id(&frame.name).unwrap(),
        );
        let (pc, pt) = (chain.frame_placement(&wc, a), tree.frame_placement(&wt, b));
        assert!(
            (pc.to_homogeneous() - pt.to_homogeneous()).norm() < 1e-12,
            "{}",
            frame.name
        );
        chain.frame_id_jacobian(&wc, a, FrameReference::WorldAligned, jc.as_view_mut());
        tree.frame_jacobian(&wt, b, FrameReference::WorldAligned, jt.as_view_mut());
        assert!((&jc - &jt).norm() < 1e-12, "{}", frame.name);
    }
}
