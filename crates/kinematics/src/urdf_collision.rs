//! The `<collision>` elements of URDF links, as written.

use crate::{Pose3, Vec3};

/// The geometry of a URDF `<collision>` element (SI units; cylinders and
/// capsules along the element's z axis, as URDF has them).
#[derive(Debug, Clone, PartialEq)]
pub enum UrdfGeometry {
    /// A sphere.
    Sphere {
        /// Radius (m).
        radius: f64,
    },
    /// A box.
    Box {
        /// Edge lengths along x, y, z (m).
        size: Vec3,
    },
    /// A cylinder along z, centred on the origin.
    Cylinder {
        /// Radius (m).
        radius: f64,
        /// Length (m).
        length: f64,
    },
    /// A capsule along z: a cylinder of `length` with hemispherical caps.
    Capsule {
        /// Radius (m).
        radius: f64,
        /// Length of the cylindrical part (m).
        length: f64,
    },
    /// A mesh file.
    Mesh {
        /// The file name as written (`package://…` or a path).
        filename: String,
        /// Scale along x, y, z.
        scale: Vec3,
    },
}

/// One `<collision>` element of a link.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfCollision {
    /// The element's placement in the link frame (its `<origin>`).
    pub link_from_collision: Pose3,
    /// Its geometry.
    pub geometry: UrdfGeometry,
}
