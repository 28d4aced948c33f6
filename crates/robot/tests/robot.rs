//! The robot model: URDF loading, frames by name with suggestions, limits,
//! integration within them, and the dynamics of the model it holds.

use manip_kinematics::nalgebra::{Rotation3, Translation3};
use manip_kinematics::{ArmModel, FrameReference, JointLimits, Pose3};
use manip_robot::{Robot, RobotError};

fn planar() -> Robot {
    Robot::from_urdf_str("planar", manip_robot::doc_urdf()).unwrap()
}

#[test]
fn a_urdf_robot_has_frames_limits_and_dynamics() {
    let robot = planar();
    assert_eq!(robot.dof(), 3);
    assert_eq!(robot.joint_names().collect::<Vec<_>>(), ["j1", "j2", "j3"]);
    let mut ws = robot.new_workspace();
    robot.update(&mut ws, &[0.0, 0.0, 0.0]).unwrap();
    let tip = robot.frame("tip").unwrap();
    let p = robot.frame_placement(&ws, tip).translation.vector;
    assert!((p.x - 0.8).abs() < 1e-15 && p.y.abs() < 1e-15);
    let mut j = manip_kinematics::nalgebra::DMatrix::zeros(6, 3);
    robot.frame_jacobian(&ws, tip, FrameReference::WorldAligned, j.as_view_mut());
    assert!((j[(1, 0)] - 0.8).abs() < 1e-15 && (j[(1, 2)] - 0.2).abs() < 1e-15);
    // Gravity along −z does no work on joints about z.
    let mut g = [1.0; 3];
    robot.gravity(&mut ws, &[0.1, 0.2, 0.3], &mut g).unwrap();
    assert!(g.iter().all(|v| v.abs() < 1e-12), "{g:?}");
    let mut h = [0.0; 9];
    robot
        .mass_matrix(&mut ws, &[0.1, 0.2, 0.3], &mut h)
        .unwrap();
    assert!(h[0] > h[4] && h[4] > h[8] && h[8] > 0.0);
    let (mut tau, mut ddq) = ([0.0; 3], [0.0; 3]);
    robot
        .inverse_dynamics(
            &mut ws,
            &[0.1, 0.2, 0.3],
            &[0.5, -0.2, 0.1],
            &[1.0, 2.0, 3.0],
            &mut tau,
        )
        .unwrap();
    robot
        .forward_dynamics(&mut ws, &[0.1, 0.2, 0.3], &[0.5, -0.2, 0.1], &tau, &mut ddq)
        .unwrap();
    for (a, b) in ddq.iter().zip([1.0, 2.0, 3.0]) {
        assert!((a - b).abs() < 1e-10, "{ddq:?}");
    }
}

#[test]
fn unknown_frames_name_the_nearest_ones() {
    let robot = manip_robot::Robot::new("panda", robot_chain());
    let e = robot.frame("panda_jiont4").unwrap_err();
    let RobotError::UnknownFrame { nearest, .. } = &e else {
        panic!("{e}");
    };
    assert_eq!(nearest[0], "panda_joint4", "{e}");
    assert!(e.to_string().contains("panda_joint4"));
}

fn robot_chain() -> manip_kinematics::SpatialChain {
    let urdf = manip_kinematics::UrdfChain::from_urdf_str(
        include_str!("../../models/urdf/panda.urdf"),
        &manip_kinematics::UrdfOptions::default(),
    )
    .unwrap();
    urdf.chain
}

#[test]
fn limits_are_checked_and_kept() {
    let robot = planar();
    assert_eq!(robot.neutral(), [0.0; 3]);
    assert!(robot.within_limits(&[2.9, -2.9, 0.0]));
    assert!(!robot.within_limits(&[3.1, 0.0, 0.0]));
    assert!(!robot.within_limits(&[0.0, 0.0]));
    let mut q = [2.9, 0.0, 0.0];
    robot.integrate(&mut q, &[100.0, -1.0, 0.0], 0.01).unwrap();
    assert_eq!(q, [3.0, -0.01, 0.0]);
    assert!(
        robot
            .integrate(&mut q, &[f64::NAN, 0.0, 0.0], 0.01)
            .is_err()
    );
    assert!(robot.integrate(&mut q, &[0.0; 2], 0.01).is_err());
    let inverted = JointLimits {
        lower: 1.0,
        upper: -1.0,
        velocity: 1.0,
        effort: 1.0,
    };
    let e = planar()
        .with_joint_limits(&[JointLimits::UNBOUNDED, inverted, JointLimits::UNBOUNDED])
        .unwrap_err();
    assert!(
        matches!(&e, RobotError::InvertedLimits { joint, .. } if joint == "j2"),
        "{e}"
    );
    assert!(planar().with_link_radii(&[0.1, -0.1, 0.1]).is_err());
    assert!(planar().with_acceleration_limits(&[1.0, 0.0, 1.0]).is_err());
    assert!(planar().with_acceleration_limits(&[1.0, 1.0]).is_err());
    let tighter = planar()
        .with_joint_limits(
            &[JointLimits {
                lower: -1.0,
                upper: 1.0,
                velocity: 1.0,
                effort: 1.0,
            }; 3],
        )
        .unwrap();
    assert_eq!(tighter.joint_limits()[0].upper, 1.0);
    assert_eq!(
        tighter.dynamics().unwrap().chain().joint_limits()[0].upper,
        1.0
    );
}

#[test]
fn tool_frames_and_a_robot_without_dynamics() {
    let tcp = Pose3::from_parts(Translation3::new(0.0, 0.0, 0.1), Rotation3::identity());
    let robot = planar().with_frame("tcp", "tip", tcp).unwrap();
    assert!(robot.frame("tcp").is_ok());
    assert!(planar().with_frame("tcp", "tpi", tcp).is_err());
    let bare = Robot::new("bare", robot.chain().clone());
    let mut ws = bare.new_workspace();
    let e = bare
        .mass_matrix(&mut ws, &[0.0; 3], &mut [0.0; 9])
        .unwrap_err();
    assert!(matches!(e, RobotError::NoDynamics { .. }), "{e}");
    assert!(Robot::from_urdf_str("x", "<robot").is_err());
    assert!(Robot::from_urdf_file(std::path::Path::new("/nonexistent.urdf")).is_err());
}
