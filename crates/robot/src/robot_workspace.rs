//! The workspace of a robot: what its queries fill and reuse.

use manip_dynamics::SpatialDynamicsWorkspace;
use manip_kinematics::SpatialWorkspace;

/// The buffers of one [`crate::Robot`]'s queries (Pinocchio's `Data`):
/// forward kinematics and, when the robot has a rigid-body model, the
/// dynamics' scratch. Made by [`crate::Robot::new_workspace`].
#[derive(Debug, Clone)]
pub struct RobotWorkspace {
    pub(crate) kinematics: SpatialWorkspace,
    pub(crate) dynamics: Option<SpatialDynamicsWorkspace>,
}

impl RobotWorkspace {
    /// The kinematics workspace, for the lower-level
    /// [`manip_kinematics::SpatialChain`] queries of [`crate::Robot::chain`].
    pub fn kinematics(&self) -> &SpatialWorkspace {
        &self.kinematics
    }

    /// The same, writable.
    pub fn kinematics_mut(&mut self) -> &mut SpatialWorkspace {
        &mut self.kinematics
    }
}
