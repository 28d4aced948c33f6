//! Kinematic trees: every branch of a tree is the chain to its leaf, the
//! Jacobians are the derivatives of the placements (with mimic joints
//! too), and bad trees are refused naming what is wrong.
#![cfg(feature = "urdf")]

use manip_kinematics::{
    ArmModel, FrameReference, KinematicsError, SpatialTree, UrdfChain, UrdfOptions, rotation_vector,
};
use nalgebra::DMatrix;
use proptest::prelude::*;

fn dual() -> SpatialTree {
    manip_models::dual_panda_tree()
}

fn random_q(tree: &SpatialTree, seed: u64) -> Vec<f64> {
    let mut state = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
    tree.joint_limits()
        .iter()
        .map(|l| {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            let (lo, hi) = (l.lower.max(-3.0), l.upper.min(3.0));
            lo + (hi - lo) * u
        })
        .collect()
}

#[test]
fn the_dual_panda_has_a_torso_and_two_arms() {
    let tree = dual();
    assert_eq!(tree.dof(), 15);
    assert_eq!(tree.parents()[0], None);
    // Both arms hang from the torso.
    assert_eq!(tree.parents()[1], Some(0));
    assert_eq!(tree.parents()[8], Some(0));
    assert_eq!(tree.leaves(), vec![7, 14]);
    assert!(tree.supports(0, 14) && !tree.supports(3, 14) && tree.supports(9, 14));
    for name in [
        "world_base",
        "torso",
        "left_mount",
        "left_panda_link8",
        "right_panda_link8",
        "right_panda_joint4",
    ] {
        tree.frame_id(name).unwrap();
    }
}

/// Each branch equals the chain the URDF loader makes to its leaf: the
/// same placements of every frame on the way and the same Jacobian
/// columns, the other branch's columns zero.
#[test]
fn every_branch_is_the_chain_to_its_leaf() {
    let tree = dual();
    let mut tws = tree.new_workspace();
    let mut jt = DMatrix::zeros(6, tree.dof());
    for leaf in ["left_panda_link8", "right_panda_link8"] {
        let options = UrdfOptions {
            tip_link: Some(leaf.to_owned()),
            ..UrdfOptions::default()
        };
        let chain = UrdfChain::from_urdf_str(manip_models::DUAL_PANDA_URDF, &options)
            .unwrap()
            .chain;
        let columns: Vec<usize> = chain
            .joint_names()
            .map(|n| tree.coordinate_names().position(|c| c == n).unwrap())
            .collect();
        let manip_kinematics::FrameParent::Body(leaf_body) =
            tree.frames()[tree.frame_id(leaf).unwrap().0].parent
        else {
            panic!("{leaf} is on a body");
        };
        let mut cws = chain.new_workspace();
        let mut jc = DMatrix::zeros(6, chain.dof());
        for seed in 0..20 {
            let q = random_q(&tree, seed);
            tree.update(&mut tws, &q).unwrap();
            let qc: Vec<f64> = columns.iter().map(|&c| q[c]).collect();
            chain.update(&mut cws, &qc).unwrap();
            for frame in chain.frames() {
                let Ok(id) = tree.frame_id(&frame.name) else {
                    continue; // the chain's `tip`
                };
                // The chain holds the other branch at zero: compare the
                // frames on the way to the leaf.
                if let manip_kinematics::FrameParent::Body(b) = tree.frames()[id.0].parent
                    && !tree.supports(b, leaf_body)
                {
                    continue;
                }
                let a = tree.frame_placement(&tws, id);
                let cid = chain.frame_id(&frame.name).unwrap();
                let b = chain.frame_placement(&cws, cid);
                assert!(
                    (a.to_homogeneous() - b.to_homogeneous()).amax() < 1e-12,
                    "{leaf} {}",
                    frame.name
                );
                for reference in [
                    FrameReference::WorldAligned,
                    FrameReference::Local,
                    FrameReference::World,
                ] {
                    tree.frame_jacobian(&tws, id, reference, jt.as_view_mut());
                    chain.frame_id_jacobian(&cws, cid, reference, jc.as_view_mut());
                    for c in 0..tree.dof() {
                        let expected = columns.iter().position(|&k| k == c);
                        for r in 0..6 {
                            let want = expected.map_or(0.0, |k| jc[(r, k)]);
                            assert!(
                                (jt[(r, c)] - want).abs() < 1e-12,
                                "{leaf} {} {reference:?} ({r}, {c})",
                                frame.name
                            );
                        }
                    }
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The world-aligned Jacobian of any frame is the derivative of its
    /// placement: central differences of the position and of the rotation.
    #[test]
    fn tree_jacobians_are_derivatives_of_the_placements(
        seed in any::<u64>(),
        pick in 0usize..1000,
        hand in any::<bool>(),
    ) {
        // The dual Panda, or the Panda with fingers (a mimic joint).
        let tree = if hand { manip_models::panda_hand_tree() } else { dual() };
        let q = random_q(&tree, seed);
        let id = manip_kinematics::FrameId(pick % tree.frames().len());
        let mut ws = tree.new_workspace();
        tree.update(&mut ws, &q).unwrap();
        let mut j = DMatrix::zeros(6, tree.dof());
        tree.frame_jacobian(&ws, id, FrameReference::WorldAligned, j.as_view_mut());
        let h = 1e-6;
        for c in 0..tree.dof() {
            let mut place = |dq: f64| {
                let mut q2 = q.clone();
                q2[c] += dq;
                tree.update(&mut ws, &q2).unwrap();
                tree.frame_placement(&ws, id)
            };
            let (plus, minus) = (place(h), place(-h));
            let v = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
            let w = rotation_vector(&(plus.rotation * minus.rotation.inverse())) / (2.0 * h);
            for r in 0..3 {
                prop_assert!((j[(r, c)] - v[r]).abs() < 1e-6, "v ({r}, {c})");
                prop_assert!((j[(r + 3, c)] - w[r]).abs() < 1e-6, "w ({r}, {c})");
            }
        }
    }
}

/// A floating-base configuration: the joints as [`random_q`], the base
/// anywhere in a 2 m cube with any orientation.
fn random_floating_q(tree: &SpatialTree, seed: u64) -> Vec<f64> {
    let joints = random_q(tree, seed);
    let mut extra = random_q(tree, seed ^ 0x9e37_79b9_7f4a_7c15);
    let quaternion = nalgebra::Vector4::new(extra[0], extra[1], extra[2], extra[3] + 0.1);
    let quaternion = quaternion / quaternion.norm();
    let mut q = vec![extra[4] / 3.0, extra[5] / 3.0, extra[6] / 3.0];
    q.extend(quaternion.iter());
    extra.clear();
    q.extend(joints);
    q
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// On a floating base, the Jacobian of any frame is the derivative of
    /// its placement along each velocity coordinate (`integrate` by ±h).
    #[test]
    fn floating_base_jacobians_are_derivatives_of_the_placements(
        seed in any::<u64>(),
        pick in 0usize..1000,
    ) {
        let tree = dual().with_floating_base();
        let q = random_floating_q(&tree, seed);
        let id = manip_kinematics::FrameId(pick % tree.frames().len());
        let mut ws = tree.new_workspace();
        tree.update(&mut ws, &q).unwrap();
        let mut j = DMatrix::zeros(6, tree.dof());
        tree.frame_jacobian(&ws, id, FrameReference::WorldAligned, j.as_view_mut());
        let h = 1e-6;
        let mut moved = vec![0.0; tree.nq()];
        for c in 0..tree.dof() {
            let mut v = vec![0.0; tree.dof()];
            v[c] = 1.0;
            let mut place = |dt: f64| {
                tree.integrate(&q, &v, dt, &mut moved).unwrap();
                tree.update(&mut ws, &moved).unwrap();
                tree.frame_placement(&ws, id)
            };
            let (plus, minus) = (place(h), place(-h));
            let v = (plus.translation.vector - minus.translation.vector) / (2.0 * h);
            let w = rotation_vector(&(plus.rotation * minus.rotation.inverse())) / (2.0 * h);
            for r in 0..3 {
                prop_assert!((j[(r, c)] - v[r]).abs() < 1e-6, "v ({r}, {c})");
                prop_assert!((j[(r + 3, c)] - w[r]).abs() < 1e-6, "w ({r}, {c})");
            }
        }
    }
}

#[test]
fn a_floating_base_moves_the_whole_tree_and_integrates_along_its_screw() {
    let fixed = dual();
    let tree = dual().with_floating_base();
    assert!(tree.has_floating_base() && !fixed.has_floating_base());
    assert_eq!(tree.neutral()[..7], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    // At the neutral base, every frame is where the fixed tree puts it.
    let joints = random_q(&fixed, 7);
    let mut q = tree.neutral();
    q[7..].copy_from_slice(&joints);
    let (mut ws, mut wf) = (tree.new_workspace(), fixed.new_workspace());
    tree.update(&mut ws, &q).unwrap();
    fixed.update(&mut wf, &joints).unwrap();
    for k in 0..tree.frames().len() {
        let id = manip_kinematics::FrameId(k);
        assert_eq!(
            tree.frame_placement(&ws, id),
            fixed.frame_placement(&wf, id)
        );
    }
    // A base moved up by 1 m and turned a quarter about z carries them.
    let (s, c) = std::f64::consts::FRAC_PI_4.sin_cos();
    q[..7].copy_from_slice(&[0.0, 0.0, 1.0, 0.0, 0.0, s, c]);
    tree.update(&mut ws, &q).unwrap();
    let hand = tree.frame_id("left_panda_link8").unwrap();
    let (p, pf) = (
        tree.frame_placement(&ws, hand).translation.vector,
        fixed.frame_placement(&wf, hand).translation.vector,
    );
    assert!((p - nalgebra::Vector3::new(-pf.y, pf.x, pf.z + 1.0)).norm() < 1e-14);
    // Integrating: a turn of π/2 about the local z in 1 s, with a local
    // forward speed, ends a quarter circle on, the joints moved by rate × t.
    let mut v = vec![0.0; tree.dof()];
    v[0] = 1.0;
    v[5] = std::f64::consts::FRAC_PI_2;
    v[6] = 0.5;
    let start = tree.neutral();
    let mut end = vec![0.0; tree.nq()];
    tree.integrate(&start, &v, 1.0, &mut end).unwrap();
    let radius = 1.0 / std::f64::consts::FRAC_PI_2;
    assert!((end[0] - radius).abs() < 1e-15 && (end[1] - radius).abs() < 1e-15);
    assert!((end[5] - s).abs() < 1e-15 && (end[6] - c).abs() < 1e-15);
    assert_eq!(end[7], 0.5);
    // Bad input: lengths, a quaternion far from unit.
    assert!(tree.update(&mut ws, &joints).is_err());
    let mut bad = tree.neutral();
    bad[6] = 0.5;
    let e = tree.update(&mut ws, &bad).unwrap_err().to_string();
    assert!(e.contains("quaternion"), "{e}");
    assert!(tree.integrate(&bad, &v, 0.1, &mut end).is_err());
    assert!(tree.integrate(&start, &v[1..], 0.1, &mut end).is_err());
}

fn refused(urdf: &str) -> KinematicsError {
    SpatialTree::from_urdf_str(urdf).unwrap_err()
}

const TWO_LINKS: &str = r#"<robot name="r">
  <link name="a"/><link name="b"/>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>"#;

#[test]
fn bad_trees_are_refused_naming_what_is_wrong() {
    SpatialTree::from_urdf_str(TWO_LINKS).unwrap();
    // A second root.
    let e =
        refused(&TWO_LINKS.replace(r#"<link name="b"/>"#, r#"<link name="b"/><link name="c"/>"#));
    assert!(matches!(e, KinematicsError::MalformedTree(_)), "{e}");
    // A closed loop: `b` gets a second parent.
    let looped = TWO_LINKS.replace(
        "</robot>",
        r#"<link name="c"/><joint name="k" type="fixed"><parent link="a"/><child link="c"/></joint>
        <joint name="back" type="fixed"><parent link="c"/><child link="b"/></joint></robot>"#,
    );
    let e = refused(&looped);
    assert!(e.to_string().contains('b'), "{e}");
    // Joint types a tree does not take, named.
    for kind in ["floating", "planar"] {
        let e = refused(&TWO_LINKS.replace(r#"type="revolute""#, &format!(r#"type="{kind}""#)));
        assert!(
            matches!(&e, KinematicsError::UnsupportedJoint { joint, .. } if joint == "j"),
            "{kind}: {e}"
        );
    }
    // A mimic joint follows its leader and has no coordinate; a cycle of
    // mimics and a mimic of no joint are refused.
    let mimic = |of: &str| {
        TWO_LINKS.replace(
            "</robot>",
            &format!(
                r#"<link name="c"/><joint name="m" type="revolute"><parent link="b"/><child link="c"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/><mimic joint="{of}" multiplier="2" offset="0.1"/></joint></robot>"#
            ),
        )
    };
    let tree = SpatialTree::from_urdf_str(&mimic("j")).unwrap();
    assert_eq!((tree.dof(), tree.joints().len()), (1, 2));
    assert_eq!(tree.coordinate_of(1), (0, 2.0, 0.1));
    let e = refused(&mimic("nothing"));
    assert!(
        matches!(&e, KinematicsError::UnknownJoint { name, .. } if name == "nothing"),
        "{e}"
    );
    let e = SpatialTree::from_urdf_str(&mimic("j"))
        .unwrap()
        .with_mimic("j", "m", 1.0, 0.0)
        .unwrap_err();
    assert!(e.to_string().contains("mimic cycle"), "{e}");
    let e = refused(&mimic("m"));
    assert!(e.to_string().contains("mimic cycle"), "{e}");
    // No moving joint at all.
    let e = refused(&TWO_LINKS.replace(r#"type="revolute""#, r#"type="fixed""#));
    assert!(matches!(e, KinematicsError::NoJoints), "{e}");
    // An unknown frame names the nearest.
    let e = dual().frame_id("left_panda_lnk8").unwrap_err();
    assert!(e.to_string().contains("left_panda_link8"), "{e}");
    // A parent list that does not come before its child.
    let tree = dual();
    let mut parents = tree.parents().to_vec();
    parents[1] = Some(5);
    let e = SpatialTree::new(tree.joints().to_vec(), parents, *tree.world_from_base()).unwrap_err();
    assert!(matches!(e, KinematicsError::MalformedTree(_)), "{e}");
}

#[test]
fn updating_a_tree_checks_q() {
    let tree = dual();
    let mut ws = tree.new_workspace();
    assert!(tree.update(&mut ws, &[0.0; 14]).is_err());
    let mut q = vec![0.0; 15];
    q[3] = f64::NAN;
    assert!(tree.update(&mut ws, &q).is_err());
}

/// A revolute joint that mimics another turns by `multiplier · q + offset`,
/// and so do the joints after it.
#[test]
fn a_revolute_mimic_turns_by_its_leaders_angle() {
    use manip_kinematics::{Pose3, SpatialJoint};
    let z = nalgebra::Unit::new_normalize(nalgebra::Vector3::z());
    let at =
        |x: f64| Pose3::from_parts(nalgebra::Translation3::new(x, 0.0, 0.0), Default::default());
    let joints = vec![
        SpatialJoint::revolute("a", Pose3::identity(), z),
        SpatialJoint::revolute("b", at(1.0), z),
        SpatialJoint::revolute("c", at(1.0), z),
    ];
    let parents = vec![None, Some(0), Some(1)];
    let free = SpatialTree::new(joints.clone(), parents.clone(), Pose3::identity())
        .unwrap()
        .with_frame("end", "c", at(1.0))
        .unwrap();
    let mimic = free.clone().with_mimic("b", "a", 2.0, 0.1).unwrap();
    let (mut wf, mut wm) = (free.new_workspace(), mimic.new_workspace());
    free.update(&mut wf, &[0.3, 0.7, -0.4]).unwrap();
    mimic.update(&mut wm, &[0.3, -0.4]).unwrap();
    let end = free.frame_id("end").unwrap();
    let (pf, pm) = (
        free.frame_placement(&wf, end),
        mimic.frame_placement(&wm, end),
    );
    assert!((pf.translation.vector - pm.translation.vector).norm() < 1e-15);
    assert!((pf.rotation.matrix() - pm.rotation.matrix()).norm() < 1e-15);
}

/// A frame's velocity is its Jacobian times the velocity, in each
/// convention: on the dual Panda, on a floating base and with a mimic joint.
#[test]
fn frame_velocities_are_the_jacobian_times_the_rates() {
    for tree in [
        dual(),
        dual().with_floating_base(),
        manip_models::panda_hand_tree(),
    ] {
        let q = if tree.has_floating_base() {
            random_floating_q(&tree, 11)
        } else {
            random_q(&tree, 11)
        };
        let v: Vec<f64> = (0..tree.dof()).map(|i| (0.7 * i as f64).sin()).collect();
        let mut ws = tree.new_workspace();
        tree.update(&mut ws, &q).unwrap();
        let mut j = DMatrix::zeros(6, tree.dof());
        for k in (0..tree.frames().len()).step_by(3) {
            let id = manip_kinematics::FrameId(k);
            for reference in [
                FrameReference::Local,
                FrameReference::WorldAligned,
                FrameReference::World,
            ] {
                tree.frame_jacobian(&ws, id, reference, j.as_view_mut());
                let twist = &j * nalgebra::DVector::from_column_slice(&v);
                let (lin, ang) = tree.frame_velocity(&ws, id, &v, reference);
                for r in 0..3 {
                    assert!((twist[r] - lin[r]).abs() < 1e-12, "{reference:?}");
                    assert!((twist[r + 3] - ang[r]).abs() < 1e-12, "{reference:?}");
                }
            }
        }
    }
}
