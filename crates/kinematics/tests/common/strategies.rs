//! proptest strategies for arms and configurations, shared by the tests.

use manip_kinematics::{
    AngleConvention, JointKind, PlanarChain, Pose3, SpatialChain, SpatialJoint, Vec2, Vec3,
};
use nalgebra::{Rotation3, Translation3, Unit};
use proptest::prelude::*;

/// A planar chain of 1..=9 links (lengths 0.05..1 m), any base, either convention.
pub fn planar_chain() -> impl Strategy<Value = PlanarChain> {
    (
        prop::collection::vec(0.05..1.0f64, 1..=9),
        (-1.0..1.0f64, -1.0..1.0f64),
        prop::bool::ANY,
    )
        .prop_map(|(lengths, (bx, by), relative)| {
            let convention = if relative {
                AngleConvention::Relative
            } else {
                AngleConvention::Absolute
            };
            PlanarChain::new(&lengths, Vec2::new(bx, by), convention).unwrap()
        })
}

/// A planar chain with a configuration of matching length.
pub fn planar_chain_and_q() -> impl Strategy<Value = (PlanarChain, Vec<f64>)> {
    planar_chain().prop_flat_map(|arm| {
        let n = arm.link_lengths().len();
        (Just(arm), prop::collection::vec(-3.2..3.2f64, n))
    })
}

fn unit_vector() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
        .prop_filter("not too short", |(x, y, z)| x * x + y * y + z * z > 0.05)
        .prop_map(|(x, y, z)| Vec3::new(x, y, z).normalize())
}

fn pose() -> impl Strategy<Value = Pose3> {
    (
        (-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64),
        unit_vector(),
        -3.0..3.0f64,
    )
        .prop_map(|((x, y, z), axis, angle)| {
            Pose3::from_parts(
                Translation3::new(x, y, z),
                Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle),
            )
        })
}

/// A spatial chain of 1..=8 revolute or prismatic joints with random placements and axes.
pub fn spatial_chain() -> impl Strategy<Value = SpatialChain> {
    (
        prop::collection::vec((pose(), unit_vector(), prop::bool::weighted(0.2)), 1..=8),
        pose(),
        pose(),
    )
        .prop_map(|(joints, base, tip)| {
            let joints = joints
                .into_iter()
                .enumerate()
                .map(|(i, (placement, axis, prismatic))| SpatialJoint {
                    name: format!("j{i}"),
                    kind: if prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    },
                    parent_from_joint: placement,
                    axis: Unit::new_normalize(axis),
                    limits: Default::default(),
                })
                .collect();
            SpatialChain::new(joints, base, tip).unwrap()
        })
}

/// A spatial chain with a configuration of matching length.
pub fn spatial_chain_and_q() -> impl Strategy<Value = (SpatialChain, Vec<f64>)> {
    spatial_chain().prop_flat_map(|arm| {
        let n = arm.joints().len();
        (Just(arm), prop::collection::vec(-3.0..3.0f64, n))
    })
}
