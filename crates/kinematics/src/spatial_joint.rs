//! One moving joint of a spatial chain.

use crate::{JointLimits, Pose3, UnitVec3};

/// How a joint moves its child body.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the axis by `q` rad.
    Revolute,
    /// Translation along the axis by `q` m.
    Prismatic,
}

/// A moving joint: where it sits on its parent body, what it does, its limits.
///
/// The child body's frame is `parent_from_joint · motion(q)`, with `motion` a
/// rotation about, or a translation along, `axis` (a unit vector in the
/// joint frame).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialJoint {
    /// A name for messages and for URDF round trips.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Placement of the joint frame in the parent body's frame (the previous
    /// joint's child body, or the chain's base).
    pub parent_from_joint: Pose3,
    /// Motion axis in the joint frame (unit).
    pub axis: UnitVec3,
    /// Position, velocity and effort limits.
    pub limits: JointLimits,
}

impl SpatialJoint {
    /// A revolute joint about `axis` placed at `parent_from_joint`, unlimited.
    pub fn revolute(name: &str, parent_from_joint: Pose3, axis: UnitVec3) -> SpatialJoint {
        SpatialJoint {
            name: name.to_owned(),
            kind: JointKind::Revolute,
            parent_from_joint,
            axis,
            limits: JointLimits::UNBOUNDED,
        }
    }

    /// A prismatic joint along `axis` placed at `parent_from_joint`, unlimited.
    pub fn prismatic(name: &str, parent_from_joint: Pose3, axis: UnitVec3) -> SpatialJoint {
        SpatialJoint {
            name: name.to_owned(),
            kind: JointKind::Prismatic,
            parent_from_joint,
            axis,
            limits: JointLimits::UNBOUNDED,
        }
    }

    /// The same joint with limits.
    pub fn with_limits(mut self, limits: JointLimits) -> SpatialJoint {
        self.limits = limits;
        self
    }
}
