//! Chains from Denavit–Hartenberg parameters.

use nalgebra::{Rotation3, Translation3, Unit, Vector3};

use crate::{JointKind, JointLimits, KinematicsError, Pose3, SpatialChain, SpatialJoint};

/// Which Denavit–Hartenberg convention a parameter table follows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DhConvention {
    /// Classic DH: `T_i = Rz(θ_i) · Tz(d_i) · Tx(a_i) · Rx(α_i)`.
    Standard,
    /// Craig's modified DH: `T_i = Rx(α_i) · Tx(a_i) · Rz(θ_i) · Tz(d_i)`
    /// (the row's `a` and `α` come before its joint).
    Modified,
}

/// One row of a DH table. For a revolute joint `θ_i = theta_offset + q_i`;
/// for a prismatic one `d_i = d + q_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct DhRow {
    /// Joint name.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Link length `a` (m).
    pub a: f64,
    /// Link twist `α` (rad).
    pub alpha: f64,
    /// Link offset `d` (m).
    pub d: f64,
    /// Joint angle offset (rad).
    pub theta_offset: f64,
    /// Joint limits.
    pub limits: JointLimits,
}

impl DhRow {
    /// A revolute row without limits.
    pub fn revolute(name: &str, a: f64, alpha: f64, d: f64, theta_offset: f64) -> DhRow {
        DhRow {
            name: name.to_owned(),
            kind: JointKind::Revolute,
            a,
            alpha,
            d,
            theta_offset,
            limits: JointLimits::UNBOUNDED,
        }
    }

    /// The same row with limits.
    pub fn with_limits(mut self, limits: JointLimits) -> DhRow {
        self.limits = limits;
        self
    }
}

fn rot_x(angle: f64) -> Pose3 {
    Pose3::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn rot_z(angle: f64) -> Pose3 {
    Pose3::from_parts(
        Translation3::identity(),
        Rotation3::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn shift(x: f64, z: f64) -> Pose3 {
    Pose3::from_parts(Translation3::new(x, 0.0, z), Rotation3::identity())
}

impl SpatialChain {
    /// A chain from a DH table. Every joint moves about (or along) its frame's
    /// z axis. `tip` is a fixed transform after the last row (for example a
    /// flange offset), in the last row's output frame.
    ///
    /// # Errors
    /// As [`SpatialChain::new`]; non-finite parameters are reported as
    /// [`KinematicsError::NotFinite`].
    pub fn from_dh(
        convention: DhConvention,
        rows: &[DhRow],
        world_from_base: Pose3,
        tip: Pose3,
    ) -> Result<SpatialChain, KinematicsError> {
        for (index, row) in rows.iter().enumerate() {
            for value in [row.a, row.alpha, row.d, row.theta_offset] {
                if !value.is_finite() {
                    return Err(KinematicsError::NotFinite {
                        what: "DH parameter",
                        index,
                        value,
                    });
                }
            }
        }
        let z = Unit::new_normalize(Vector3::z());
        let mut joints = Vec::with_capacity(rows.len());
        // The fixed part of the previous row that comes after its joint motion.
        let mut pending = Pose3::identity();
        for row in rows {
            // Revolute: motion is Rz(q) after the row's fixed θ offset and d;
            // prismatic: Tz(q) after them (z rotations and shifts commute).
            let (before, after) = match convention {
                DhConvention::Standard => (
                    rot_z(row.theta_offset) * shift(0.0, row.d),
                    shift(row.a, 0.0) * rot_x(row.alpha),
                ),
                DhConvention::Modified => (
                    rot_x(row.alpha)
                        * shift(row.a, 0.0)
                        * rot_z(row.theta_offset)
                        * shift(0.0, row.d),
                    Pose3::identity(),
                ),
            };
            let joint = SpatialJoint {
                name: row.name.clone(),
                kind: row.kind,
                parent_from_joint: pending * before,
                axis: z,
                limits: row.limits,
            };
            joints.push(joint);
            pending = after;
        }
        SpatialChain::new(joints, world_from_base, pending * tip)
    }
}
