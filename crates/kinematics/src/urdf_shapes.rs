//! URDF collision geometry as parry shapes.

use nalgebra::{Rotation3, Translation3};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SharedShape};

use crate::{KinematicsError, Pose3, Vec3};

/// A parry shape for a URDF primitive and its placement in the element's
/// frame (parry's cylinders and capsules lie along y, URDF's along z);
/// `None` for a mesh, which [`crate::CollisionModel::from_urdf_with`] reads.
pub(crate) fn urdf_shape(
    link: &str,
    geometry: &crate::UrdfGeometry,
) -> Result<Option<(SharedShape, Pose3)>, KinematicsError> {
    use crate::UrdfGeometry;
    let positive = |what: &'static str, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(KinematicsError::InvalidCollision {
                link: link.to_owned(),
                what,
                value,
            })
        }
    };
    let y_to_z = Pose3::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vec3::x_axis(), std::f64::consts::FRAC_PI_2),
    );
    Ok(Some(match geometry {
        UrdfGeometry::Sphere { radius } => (
            SharedShape::new(Ball::new(positive("sphere radius", *radius)?)),
            Pose3::identity(),
        ),
        UrdfGeometry::Box { size } => {
            let half = Vec3::new(
                positive("box size", size.x)? / 2.0,
                positive("box size", size.y)? / 2.0,
                positive("box size", size.z)? / 2.0,
            );
            (SharedShape::new(Cuboid::new(half)), Pose3::identity())
        }
        UrdfGeometry::Cylinder { radius, length } => (
            SharedShape::new(Cylinder::new(
                positive("cylinder length", *length)? / 2.0,
                positive("cylinder radius", *radius)?,
            )),
            y_to_z,
        ),
        UrdfGeometry::Capsule { radius, length } => (
            SharedShape::new(Capsule::new_y(
                positive("capsule length", *length)? / 2.0,
                positive("capsule radius", *radius)?,
            )),
            y_to_z,
        ),
        UrdfGeometry::Mesh { .. } => return Ok(None),
    }))
}
