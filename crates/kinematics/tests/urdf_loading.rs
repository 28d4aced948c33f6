//! URDF loading: chains, merged and locked links, and every malformed input
//! as a typed error naming the offending item.

use std::path::{Path, PathBuf};

use manip_kinematics::{ArmModel, FrameReference, KinematicsError, UrdfChain, UrdfOptions, Vec3};
use nalgebra::DMatrix;

fn file(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/urdf")
        .join(name)
}

fn options(base: &str, tip: &str) -> UrdfOptions {
    UrdfOptions {
        base_link: Some(base.into()),
        tip_link: Some(tip.into()),
        locked_positions: vec![],
    }
}

fn gripper_text() -> String {
    std::fs::read_to_string(file("gripper_arm.urdf")).unwrap()
}

#[test]
fn loads_the_path_and_merges_fixed_links() {
    let arm =
        UrdfChain::from_urdf_file(&file("gripper_arm.urdf"), &options("world", "flange")).unwrap();
    let names: Vec<&str> = arm.chain.joint_names().collect();
    assert_eq!(names, ["shoulder", "elbow"]);
    let limits = arm.chain.joint_limits();
    assert_eq!(
        (
            limits[0].lower,
            limits[0].upper,
            limits[0].velocity,
            limits[0].effort
        ),
        (-2.0, 2.0, 1.5, 50.0)
    );
    assert!(
        limits[1].lower.is_infinite() && limits[1].upper.is_infinite(),
        "continuous joint is unbounded"
    );
    // Tip at q = (0.5, -0.3): hand-computed.
    let (a, b) = (0.5_f64, -0.3_f64);
    let mut ws = arm.chain.new_workspace();
    arm.chain.update(&mut ws, &[a, b]).unwrap();
    let elbow = Vec3::new(0.3 * a.cos(), 0.3 * a.sin(), 0.3);
    // Rotation about y by b maps x to (cos b, 0, −sin b), then about z by a.
    let fore_x = Vec3::new(b.cos() * a.cos(), b.cos() * a.sin(), -b.sin());
    let tip = elbow + fore_x * 0.4;
    assert!((arm.chain.tip_position(&ws) - tip).norm() < 1e-14);
    // The flange's z axis is the forearm's x axis (rpy pitch +90°: z → x).
    let z_tip = ws.world_from_tip().rotation * Vec3::z();
    assert!((z_tip - fore_x).norm() < 1e-12);
    let mut j = DMatrix::zeros(6, 2);
    arm.chain
        .tip_jacobian(&ws, FrameReference::WorldAligned, j.as_view_mut());
    assert!((j.fixed_view::<3, 1>(3, 0) - Vec3::z()).norm() < 1e-15);

    // Off-path links merged into their moving parent; fingers locked at 0.
    let locked: Vec<&str> = arm.locked_joints.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(locked, ["finger_left_joint", "finger_right_joint"]);
    let base_links: Vec<&str> = arm.base_links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(base_links, ["world", "base_link"]);
    let body0: Vec<&str> = arm.bodies[0].iter().map(|l| l.name.as_str()).collect();
    assert_eq!(body0, ["upper", "camera"]);
    let body1: Vec<&str> = arm.bodies[1].iter().map(|l| l.name.as_str()).collect();
    assert_eq!(body1, ["fore", "finger_left", "finger_right", "flange"]);
    let base = arm
        .base_links
        .iter()
        .find(|l| l.name == "base_link")
        .unwrap();
    assert!((base.body_from_link.translation.vector - Vec3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
    assert_eq!(base.inertial.unwrap().mass, 2.0);
}

#[test]
fn locked_positions_move_the_merged_links() {
    let mut opts = options("world", "flange");
    opts.locked_positions = vec![("finger_left_joint".into(), 0.03)];
    let arm = UrdfChain::from_urdf_str(&gripper_text(), &opts).unwrap();
    let finger = arm.bodies[1]
        .iter()
        .find(|l| l.name == "finger_left")
        .unwrap();
    // flange at x = 0.4 with pitch 90°: its y axis stays y, its z axis is the body's x.
    let expected = Vec3::new(0.4 + 0.05, 0.02 + 0.03, 0.0);
    assert!(
        (finger.body_from_link.translation.vector - expected).norm() < 1e-12,
        "{:?}",
        finger.body_from_link
    );
    assert_eq!(arm.locked_joints[0].position, 0.03);
}

#[test]
fn a_sub_chain_can_be_chosen() {
    let arm = UrdfChain::from_urdf_str(&gripper_text(), &options("upper", "fore")).unwrap();
    assert_eq!(arm.chain.dof(), 1);
    assert_eq!(arm.tip_link, "fore");
}

#[test]
fn missing_file_names_the_path() {
    let e = UrdfChain::from_urdf_file(Path::new("/no/such/arm.urdf"), &UrdfOptions::default())
        .unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UrdfParse { source_name, .. } if source_name == "/no/such/arm.urdf"),
        "{e}"
    );
}

#[test]
fn bad_xml_is_a_parse_error() {
    let e = UrdfChain::from_urdf_str(
        "<robot name='x'><link name='a'></robot",
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, KinematicsError::UrdfParse { .. }), "{e}");
}

#[test]
fn unknown_links_are_listed() {
    let e = UrdfChain::from_urdf_str(&gripper_text(), &options("world", "flang")).unwrap_err();
    match &e {
        KinematicsError::UnknownLink { name, available } => {
            assert_eq!(name, "flang");
            assert!(available.iter().any(|l| l == "flange"));
        }
        other => panic!("unexpected {other}"),
    }
    assert!(e.to_string().contains("flange"));
}

#[test]
fn ambiguous_tip_lists_the_leaves() {
    let e = UrdfChain::from_urdf_str(&gripper_text(), &UrdfOptions::default()).unwrap_err();
    let message = e.to_string();
    assert!(
        message.contains("finger_left") && message.contains("camera"),
        "{message}"
    );
}

#[test]
fn tip_not_below_base() {
    let e = UrdfChain::from_urdf_str(&gripper_text(), &options("fore", "camera")).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::NoPath {
            base: "fore".into(),
            tip: "camera".into()
        }
    );
}

#[test]
fn mimic_on_the_path_is_an_error() {
    let e =
        UrdfChain::from_urdf_str(&gripper_text(), &options("world", "finger_right")).unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UnsupportedJoint { joint, kind: "mimic", .. } if joint == "finger_right_joint"),
        "{e}"
    );
}

#[test]
fn floating_and_planar_joints_on_the_path_are_errors() {
    for kind in ["floating", "planar"] {
        let text = gripper_text().replace(
            r#"name="elbow" type="continuous""#,
            &format!(r#"name="elbow" type="{kind}""#),
        );
        let e = UrdfChain::from_urdf_str(&text, &options("world", "flange")).unwrap_err();
        assert!(
            matches!(&e, KinematicsError::UnsupportedJoint { joint, kind: k, .. } if joint == "elbow" && *k == kind),
            "{e}"
        );
    }
}

#[test]
fn zero_axis_names_the_joint() {
    let text = gripper_text().replace(
        r#"<axis xyz="0 1 0"/>
  </joint>
  <joint name="flange_fixed""#,
        r#"<axis xyz="0 0 0"/>
  </joint>
  <joint name="flange_fixed""#,
    );
    let e = UrdfChain::from_urdf_str(&text, &options("world", "flange")).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::ZeroAxis {
            joint: "elbow".into()
        }
    );
}

#[test]
fn unknown_locked_joint_is_an_error() {
    let mut opts = options("world", "flange");
    opts.locked_positions = vec![("elbow".into(), 0.1)];
    let e = UrdfChain::from_urdf_str(&gripper_text(), &opts).unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UnknownJoint { name, available } if name == "elbow" && available.len() == 2),
        "{e}"
    );
}

#[test]
fn joint_to_an_undefined_link_is_an_error() {
    let text = gripper_text().replace(
        r#"<parent link="fore"/><child link="flange"/>"#,
        r#"<parent link="forearm"/><child link="flange"/>"#,
    );
    let e = UrdfChain::from_urdf_str(&text, &options("world", "flange")).unwrap_err();
    assert!(
        matches!(&e, KinematicsError::UnknownLink { name, .. } if name == "forearm"),
        "{e}"
    );
}

#[test]
fn a_link_with_two_parents_is_an_error() {
    let text = gripper_text().replace(
        r#"<parent link="upper"/><child link="camera"/>"#,
        r#"<parent link="upper"/><child link="fore"/>"#,
    );
    let e = UrdfChain::from_urdf_str(&text, &options("world", "flange")).unwrap_err();
    assert!(matches!(e, KinematicsError::MalformedTree(_)), "{e}");
}

#[test]
fn deep_or_oversized_xml_is_refused_before_the_parser() {
    // 20 000 nested elements once overflowed the XML parser's stack.
    let deep = format!(
        "<robot name=\"deep\">{}{}</robot>",
        "<link name=\"a\">".repeat(20_000),
        "</link>".repeat(20_000)
    );
    let err = UrdfChain::from_urdf_str(&deep, &UrdfOptions::default()).unwrap_err();
    assert!(err.to_string().contains("nested more than 64"), "{err}");
    let huge = " ".repeat(manip_kinematics::MAX_URDF_BYTES + 1);
    let err = UrdfChain::from_urdf_str(&huge, &UrdfOptions::default()).unwrap_err();
    assert!(err.to_string().contains("more than the"), "{err}");
    // A device or a folder is no URDF file.
    for path in ["/dev/zero", "."] {
        let err = UrdfChain::from_urdf_file(std::path::Path::new(path), &UrdfOptions::default())
            .unwrap_err();
        assert!(
            err.to_string().contains("not a regular file"),
            "{path}: {err}"
        );
    }
    // Comments, declarations and self-closing elements do not deepen it.
    let shallow = format!(
        "<?xml version=\"1.0\"?><!-- a -->{}<robot name=\"r\"><link name=\"base\"/></robot>",
        "<!-- <x> -->".repeat(100)
    );
    let err = UrdfChain::from_urdf_str(&shallow, &UrdfOptions::default()).unwrap_err();
    assert!(!err.to_string().contains("nested"), "{err}");
}
