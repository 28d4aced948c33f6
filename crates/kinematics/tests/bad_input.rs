//! Bad user input gives typed errors naming what is wrong, never a panic.

use manip_kinematics::{
    AngleConvention, ArmModel, JointLimits, KinematicsError, PlanarChain, PlanarObstacle, Pose3,
    SpatialChain, SpatialJoint, SpatialObstacle, Vec2, Vec3,
};
use nalgebra::Unit;

#[test]
fn planar_chain_rejects_bad_parameters() {
    assert_eq!(
        PlanarChain::new(&[], Vec2::zeros(), AngleConvention::Absolute),
        Err(KinematicsError::NoJoints)
    );
    let e = PlanarChain::new(&[0.3, -0.1], Vec2::zeros(), AngleConvention::Absolute).unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::InvalidParameter {
                what: "link_lengths",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e =
        PlanarChain::new(&[0.3, f64::NAN], Vec2::zeros(), AngleConvention::Absolute).unwrap_err();
    assert!(
        matches!(
            e,
            KinematicsError::NotFinite {
                what: "link_lengths",
                index: 1,
                ..
            }
        ),
        "{e}"
    );
    let e = PlanarChain::new(
        &[0.3],
        Vec2::new(f64::INFINITY, 0.0),
        AngleConvention::Absolute,
    )
    .unwrap_err();
    assert!(
        matches!(e, KinematicsError::NotFinite { what: "base", .. }),
        "{e}"
    );
}

#[test]
fn update_rejects_wrong_length_and_nan() {
    let arm = PlanarChain::new(&[0.3, 0.2], Vec2::zeros(), AngleConvention::Absolute).unwrap();
    let mut ws = arm.new_workspace();
    let e = arm.update(&mut ws, &[0.1]).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::WrongLength {
            what: "q",
            expected: 2,
            got: 1
        }
    );
    assert_eq!(e.to_string(), "q: expected 2 values, got 1");
    let e = arm.update(&mut ws, &[0.1, f64::NAN]).unwrap_err();
    assert!(matches!(
        e,
        KinematicsError::NotFinite {
            what: "q",
            index: 1,
            ..
        }
    ));
}

#[test]
fn limits_are_checked() {
    let arm = PlanarChain::new(&[0.3, 0.2], Vec2::zeros(), AngleConvention::Absolute).unwrap();
    let e = arm
        .clone()
        .with_limits(&[JointLimits::UNBOUNDED])
        .unwrap_err();
    assert!(matches!(
        e,
        KinematicsError::WrongLength {
            what: "joint limits",
            ..
        }
    ));
    let e = arm
        .with_limits(&[JointLimits::UNBOUNDED, JointLimits::position(1.0, -1.0)])
        .unwrap_err();
    assert!(
        matches!(e, KinematicsError::InvalidParameter { index: 1, .. }),
        "{e}"
    );
}

#[test]
fn spatial_chain_rejects_bad_axis_and_empty() {
    assert_eq!(
        SpatialChain::new(vec![], Pose3::identity(), Pose3::identity()),
        Err(KinematicsError::NoJoints)
    );
    let joint = SpatialJoint::revolute(
        "elbow",
        Pose3::identity(),
        Unit::new_unchecked(Vec3::zeros()),
    );
    let e = SpatialChain::new(vec![joint], Pose3::identity(), Pose3::identity()).unwrap_err();
    assert_eq!(
        e,
        KinematicsError::ZeroAxis {
            joint: "elbow".into()
        }
    );
}

#[test]
fn obstacles_are_validated() {
    assert!(
        PlanarObstacle::Circle {
            center: Vec2::zeros(),
            radius: -1.0
        }
        .validate()
        .is_err()
    );
    assert!(
        PlanarObstacle::Point(Vec2::new(f64::NAN, 0.0))
            .validate()
            .is_err()
    );
    assert!(
        PlanarObstacle::Polyline(vec![Vec2::zeros(), Vec2::new(1.0, 0.0)])
            .validate()
            .is_ok()
    );
    assert!(SpatialObstacle::ball(Vec3::zeros(), f64::NAN).is_err());
    assert!(SpatialObstacle::convex_hull(&[Vec3::zeros(), Vec3::x(), Vec3::y()]).is_err());
}

#[test]
fn a_non_finite_segment_gives_a_nan_clearance_instead_of_a_panic() {
    // parry's GJK asserts finite bounds; the query is not run for such input.
    let solids = [
        SpatialObstacle::ball(Vec3::zeros(), 0.1).unwrap(),
        SpatialObstacle::cuboid(
            &manip_kinematics::Pose3::identity(),
            Vec3::new(0.1, 0.1, 0.1),
        )
        .unwrap(),
    ];
    for solid in &solids {
        for bad in [f64::NAN, f64::INFINITY, -f64::INFINITY] {
            let a = Vec3::new(bad, 0.0, 0.0);
            let c = solid.clearance_to_capsule(3, &a, &Vec3::x(), 0.02);
            assert!(c.distance.is_nan() && c.link == 3);
            let c = solid.clearance_to_capsule(3, &Vec3::zeros(), &Vec3::x(), bad);
            assert!(c.distance.is_nan());
        }
    }
}
