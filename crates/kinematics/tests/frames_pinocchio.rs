//! Frame placements and Jacobians in the three conventions (local, local
//! world-aligned, world) against Pinocchio's, at 20 random states per arm:
//! the Panda from its URDF (every link and joint frame), the UR5 and the
//! iiwa 14 from their DH tables (a frame per joint and the tip).
//! `tools/frames_reference.py` made `tests/data/frames/*.json`.

use manip_kinematics::nalgebra::DMatrix;
use manip_kinematics::{ArmModel, FrameReference, SpatialChain, UrdfChain, UrdfOptions};

const TOLERANCE: f64 = 1e-12;

fn reference(robot: &str) -> serde_json::Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("../../tests/data/frames/{robot}.json"));
    serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn close(robot: &str, what: &str, ours: &[f64], theirs: &[f64]) {
    assert_eq!(ours.len(), theirs.len(), "{robot} {what}");
    for (a, b) in ours.iter().zip(theirs) {
        assert!(
            (a - b).abs() <= TOLERANCE * (1.0 + b.abs()),
            "{robot} {what}: {ours:?}\nPinocchio {theirs:?}"
        );
    }
}

fn compare(robot: &str, chain: &SpatialChain) {
    let data = reference(robot);
    let n = chain.dof();
    assert_eq!(data["nv"].as_u64().unwrap() as usize, n);
    let mut ws = chain.new_workspace();
    let mut jacobian = DMatrix::zeros(6, n);
    let mut checked = 0;
    for state in data["states"].as_array().unwrap() {
        let q = numbers(&state["q"]);
        chain.update(&mut ws, &q).unwrap();
        for (name, frame) in state["frames"].as_object().unwrap() {
            let id = chain
                .frame_id(name)
                .unwrap_or_else(|e| panic!("{robot}: {e}"));
            let placement = chain.frame_placement(&ws, id).to_homogeneous();
            let rows: Vec<f64> = (0..4)
                .flat_map(|r| (0..4).map(move |c| (r, c)))
                .map(|(r, c)| placement[(r, c)])
                .collect();
            close(
                robot,
                &format!("{name} placement"),
                &rows,
                &numbers(&frame["placement"]),
            );
            for (key, convention) in [
                ("local", FrameReference::Local),
                ("local_world_aligned", FrameReference::WorldAligned),
                ("world", FrameReference::World),
            ] {
                chain.frame_id_jacobian(&ws, id, convention, jacobian.as_view_mut());
                let rows: Vec<f64> = (0..6)
                    .flat_map(|r| (0..n).map(move |c| (r, c)))
                    .map(|(r, c)| jacobian[(r, c)])
                    .collect();
                close(
                    robot,
                    &format!("{name} {key} Jacobian"),
                    &rows,
                    &numbers(&frame[key]),
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20 * 7, "{robot}: {checked} frames checked");
}

#[test]
fn panda_urdf_frames_equal_pinocchios() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/urdf/panda.urdf");
    let urdf = UrdfChain::from_urdf_file(&path, &UrdfOptions::default()).unwrap();
    compare("panda", &urdf.chain);
}

#[test]
fn ur5_frames_equal_pinocchios() {
    compare("ur5", &manip_models::ur5_chain());
}

#[test]
fn iiwa14_frames_equal_pinocchios() {
    compare("iiwa14", &manip_models::iiwa14_chain());
}

#[test]
fn frames_added_by_the_user_follow_their_parent() {
    use manip_kinematics::nalgebra::{Rotation3, Translation3};
    use manip_kinematics::{Pose3, Vec3};
    let tool = Pose3::from_parts(
        Translation3::new(0.0, 0.0, 0.1034),
        Rotation3::from_euler_angles(0.0, 0.0, -std::f64::consts::FRAC_PI_4),
    );
    let chain = manip_models::panda_chain()
        .with_frame("tcp", "tip", tool)
        .unwrap()
        .with_frame(
            "probe",
            "tcp",
            Pose3::from_parts(Translation3::new(0.02, 0.0, 0.0), Default::default()),
        )
        .unwrap();
    let mut ws = chain.new_workspace();
    let q = [0.1, -0.4, 0.3, -2.0, 0.2, 1.8, 0.5];
    chain.update(&mut ws, &q).unwrap();
    let tcp = chain.frame_placement(&ws, chain.frame_id("tcp").unwrap());
    let expected = ws.world_from_tip() * tool;
    assert!((tcp.to_homogeneous() - expected.to_homogeneous()).amax() < 1e-15);
    // The probe's Jacobian by finite differences of its position.
    let probe = chain.frame_id("probe").unwrap();
    let mut j = DMatrix::zeros(6, 7);
    chain.frame_id_jacobian(&ws, probe, FrameReference::WorldAligned, j.as_view_mut());
    let position = |q: &[f64]| {
        let mut ws = chain.new_workspace();
        chain.update(&mut ws, q).unwrap();
        chain.frame_placement(&ws, probe).translation.vector
    };
    for c in 0..7 {
        let (mut plus, mut minus) = (q, q);
        plus[c] += 1e-6;
        minus[c] -= 1e-6;
        let fd: Vec3 = (position(&plus) - position(&minus)) / 2e-6;
        for r in 0..3 {
            assert!((fd[r] - j[(r, c)]).abs() < 1e-8, "column {c}");
        }
    }
    // Names are unique; an unknown parent lists the frames there are.
    let again = chain.clone().with_frame("tcp", "tip", tool).unwrap_err();
    assert!(again.to_string().contains("exists already"));
    let missing = chain
        .with_frame("x", "flange", tool)
        .unwrap_err()
        .to_string();
    assert!(
        missing.contains("no frame `flange`") && missing.contains("tcp"),
        "{missing}"
    );
}

/// The dual Panda as a tree: every link and joint frame's placement and
/// Jacobian (three conventions) equal Pinocchio's at 20 random states, the
/// coordinates matched by joint name.
#[test]
fn dual_panda_tree_frames_equal_pinocchios() {
    compare_tree("dual_panda", &manip_models::dual_panda_tree(), 35);
}

/// The Panda with its hand: a branch per finger, the second finger a mimic
/// of the first (Pinocchio's `mimic=True` model).
#[test]
fn panda_hand_tree_frames_equal_pinocchios() {
    let tree = manip_models::panda_hand_tree();
    assert_eq!(tree.dof(), 8);
    assert_eq!(tree.joints().len(), 9);
    compare_tree("panda_hand", &tree, 25);
}

/// The dual Panda on a floating base: the free-flyer's seven configuration
/// and six velocity coordinates first, as Pinocchio's `JointModelFreeFlyer`.
#[test]
fn floating_dual_panda_frames_equal_pinocchios() {
    let tree = manip_models::dual_panda_tree().with_floating_base();
    assert_eq!((tree.nq(), tree.dof()), (22, 21));
    compare_tree("dual_panda_floating", &tree, 20);
}

fn compare_tree(robot: &str, tree: &manip_kinematics::SpatialTree, frames: usize) {
    let data = reference(robot);
    let n = tree.dof();
    assert_eq!(data["nv"].as_u64().unwrap() as usize, n);
    // The floating base's coordinates come first in both.
    let (nb, vb) = (tree.base_coordinates(), tree.base_velocities());
    // Pinocchio's joint coordinate k is our joint coordinate order[k].
    let joint_order: Vec<usize> = data["joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|name| {
            let name = name.as_str().unwrap();
            tree.coordinate_names().position(|n| n == name).unwrap()
        })
        .collect();
    // Velocity columns in Pinocchio's order.
    let order: Vec<usize> = (0..vb).chain(joint_order.iter().map(|&i| vb + i)).collect();
    let mut ws = tree.new_workspace();
    let mut jacobian = DMatrix::zeros(6, n);
    let mut checked = 0;
    for state in data["states"].as_array().unwrap() {
        let theirs = numbers(&state["q"]);
        let mut q = vec![0.0; tree.nq()];
        q[..nb].copy_from_slice(&theirs[..nb]);
        for (k, &i) in joint_order.iter().enumerate() {
            q[nb + i] = theirs[nb + k];
        }
        tree.update(&mut ws, &q).unwrap();
        for (name, frame) in state["frames"].as_object().unwrap() {
            let id = tree
                .frame_id(name)
                .unwrap_or_else(|e| panic!("{robot}: {e}"));
            let placement = tree.frame_placement(&ws, id).to_homogeneous();
            let rows: Vec<f64> = (0..4)
                .flat_map(|r| (0..4).map(move |c| (r, c)))
                .map(|(r, c)| placement[(r, c)])
                .collect();
            close(
                robot,
                &format!("{name} placement"),
                &rows,
                &numbers(&frame["placement"]),
            );
            for (key, convention) in [
                ("local", FrameReference::Local),
                ("local_world_aligned", FrameReference::WorldAligned),
                ("world", FrameReference::World),
            ] {
                tree.frame_jacobian(&ws, id, convention, jacobian.as_view_mut());
                let rows: Vec<f64> = (0..6)
                    .flat_map(|r| order.iter().map(move |&c| (r, c)))
                    .map(|(r, c)| jacobian[(r, c)])
                    .collect();
                close(
                    robot,
                    &format!("{name} {key} Jacobian"),
                    &rows,
                    &numbers(&frame[key]),
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 20 * frames, "{robot}: {checked} frames checked");
}
